// eigrot/derivatives.hpp - derivatives of rotations: dM/d(Euler angles) and
// dM/d(omega, phi, kappa), the derivatives of the quaternion functions,
// Euler rates <-> angular velocity, quaternion rates and their integration.
//
// Conventions (the same in Python; design.md "Wave 2: Derivatives"):
//  * Euler and omega-phi-kappa Jacobians: J[k] = dM / d angle_k, the matrix
//    M = euler_to_matrix(angles, seq, passive) differentiated entry by entry
//    (the Python array is J[..., i, j, k] = dM_ij / d angle_k).
//  * Angular velocity of a rotation M(t) (active: v_space = M v_body):
//    body frame  omega_b with dM/dt = M [omega_b]_x,
//    space frame omega_s with dM/dt = [omega_s]_x M (omega_s = M omega_b).
//    For a quaternion q(t) of M(t): q' = q (0, omega_b) / 2 = (0, omega_s) q / 2.
//  * Quaternion derivatives are with respect to the components in eigrot's
//    order [w, x, y, z].
//
// Method for Euler angles (no 3x3 products). With the sequence's axes
// (a1, a2, a3) and R_a the active elementary rotations, each partial
// derivative is a cross-product matrix times M: dM/dt_k = [s_k]_x M = M [b_k]_x
// with the rotation axes of the three angles in the space frame (s_k) and in
// the body frame (b_k = M^T s_k). Intrinsic, M = R_a1(t1) R_a2(t2) R_a3(t3):
//   s_1 = e_a1, s_2 = R_a1(t1) e_a2, s_3 = M e_a3;  b_1 = M^T e_a1,
//   b_2 = R_a3(t3)^T e_a2, b_3 = e_a3;
// extrinsic, M = R_a3(t3) R_a2(t2) R_a1(t1):
//   s_1 = M e_a1, s_2 = R_a3(t3) e_a2, s_3 = e_a3;  b_1 = e_a1,
//   b_2 = R_a1(t1)^T e_a2, b_3 = M^T e_a3,
// where R_a(t) e_b = cos t e_b + sin t (e_a x e_b) for b != a. The same
// vectors are the columns of the Euler rate matrix E (omega = E dt/dt): its
// columns s_k (space frame) or b_k (body frame). s_2 is a unit vector
// orthogonal to s_1 and s_3, and det E = eps cos t2 (Tait-Bryan; e_a2 x e_a3
// = eps e_a1), -sin t2 (proper Euler, intrinsic), sin t2 (proper, extrinsic).
#pragma once

// Marks the single-rotation API (tests/cpp/CMakeLists.txt: no header of
// eigrot/detail/ may pull it in).
#define EIGROT_SINGLE_LAYER 1

#include <array>
#include <cmath>
#include <limits>

#include "axis_angle.hpp"
#include "euler.hpp"
#include "quaternion.hpp"
#include "detail/sincos.hpp"
#include "so3.hpp"
#include "types.hpp"

namespace eigrot {

/// The frame an angular velocity is expressed in (see the file comment).
enum class Frame { body, space };

/// dM/d angle_k, k = 0, 1, 2.
template <class T>
using EulerJacobian = std::array<Mat3<T>, 3>;
/// dM/d q_k for k over [w, x, y, z].
template <class T>
using QuatMatrixJacobian = std::array<Mat3<T>, 4>;
template <class T>
using Mat34 = Eigen::Matrix<T, 3, 4>;
template <class T>
using Mat4 = Eigen::Matrix<T, 4, 4>;

namespace detail {

/// e_a x e_b = cross_sign(a, b) e_(3 - a - b) for a != b.
constexpr int cross_sign(int a, int b) noexcept { return b == (a + 1) % 3 ? 1 : -1; }

/// R_a(t) e_b (sign = +1) or R_a(t)^T e_b (sign = -1), a != b, from c = cos t, s = sin t.
template <class T>
inline Vec3<T> rotated_axis(int a, int b, T c, T s, T sign) noexcept {
  Vec3<T> v = Vec3<T>::Zero();
  v[b] = c;
  v[3 - a - b] = sign * T(cross_sign(a, b)) * s;
  return v;
}

/// The active matrix of the Euler angles from their cos and sin, and the
/// rotation axes of the three angles in the given frame (file comment).
template <class T>
inline void euler_axes(const T* c, const T* s, const EulerSequence& seq, Frame frame, Mat3<T>& m,
                       Vec3<T> (&ax)[3]) noexcept {
  m = euler_to_matrix_cs(c, s, seq, false);
  const int i = seq.i, j = seq.j, k = seq.k;
  const bool space = frame == Frame::space;
  if (seq.intrinsic) {
    if (space) {
      ax[0] = Vec3<T>::Unit(i);
      ax[1] = rotated_axis(i, j, c[0], s[0], T(1));
      ax[2] = m.col(k);
    } else {
      ax[0] = m.row(i).transpose();
      ax[1] = rotated_axis(k, j, c[2], s[2], T(-1));
      ax[2] = Vec3<T>::Unit(k);
    }
  } else {
    if (space) {
      ax[0] = m.col(i);
      ax[1] = rotated_axis(k, j, c[2], s[2], T(1));
      ax[2] = Vec3<T>::Unit(k);
    } else {
      ax[0] = Vec3<T>::Unit(i);
      ax[1] = rotated_axis(i, j, c[0], s[0], T(-1));
      ax[2] = m.row(k).transpose();
    }
  }
}

/// [w]_x m, column by column w x m_j.
template <class T>
inline Mat3<T> cross_times(const Vec3<T>& w, const Mat3<T>& m) noexcept {
  Mat3<T> r;
  for (int col = 0; col < 3; ++col) {
    const T x = m(0, col), y = m(1, col), z = m(2, col);
    r(0, col) = w[1] * z - w[2] * y;
    r(1, col) = w[2] * x - w[0] * z;
    r(2, col) = w[0] * y - w[1] * x;
  }
  return r;
}

/// det E of the Euler rate matrix (either frame) from cos t2, sin t2, and the
/// distance (radians) of t2 from its singular value.
template <class T>
inline T euler_rate_det(const EulerSequence& seq, T c2, T s2, T& distance) noexcept {
  if (seq.proper()) {
    distance = std::atan2(std::abs(s2), std::abs(c2));
    return seq.intrinsic ? -s2 : s2;
  }
  distance = std::atan2(std::abs(c2), std::abs(s2));
  return T(cross_sign(seq.j, seq.k)) * c2;
}

/// 2^-e q well scaled: e = 0 unless |q|^2 is outside [2^-500, 2^500]
/// ([2^-60, 2^60] for float) and q is finite and non-zero, where the largest
/// component's exponent is taken (exact; the rotation is unchanged).
template <class T>
inline int quat_scale_exponent(const Quat<T>& q) noexcept {
  constexpr T lo = std::is_same_v<T, float> ? T(0x1p-60f) : T(0x1p-500);
  constexpr T hi = std::is_same_v<T, float> ? T(0x1p60f) : T(0x1p500);
  const T n2 = quat_squared_norm(q);
  if (n2 >= lo && n2 <= hi) return 0;
  const T m = q.coeffs().cwiseAbs().maxCoeff();
  if (!(m > T(0)) || !(m <= std::numeric_limits<T>::max())) return 0;  // 0, inf, NaN
  return std::ilogb(m);
}
template <class T>
inline Quat<T> quat_scaled(const Quat<T>& q, int e) noexcept {
  if (e == 0) return q;
  return Quat<T>(std::scalbn(q.w(), -e), std::scalbn(q.x(), -e), std::scalbn(q.y(), -e),
                 std::scalbn(q.z(), -e));
}

/// The four matrices G_k = (1/2) dF/dq_k of the unnormalised quaternion
/// matrix F(q) = |q|^2 quat_to_matrix(q) (linear in q), k over [w, x, y, z].
template <class T>
inline void quat_matrix_generators(T w, T x, T y, T z, Mat3<T> (&g)[4]) noexcept {
  g[0] << w, -z, y, z, w, -x, -y, x, w;
  g[1] << x, y, z, y, -x, -w, z, w, -x;
  g[2] << -y, x, w, x, y, z, -w, z, -y;
  g[3] << -z, -w, x, w, -z, y, x, y, z;
}

}  // namespace detail

// --------------------------------------------------------------------------
// Euler angles and omega-phi-kappa

namespace detail {
/// The derivatives D_k = dA/dx_k of the relabelled intrinsic matrix A =
/// R_x(x1) R_y(x2) R_z(x3) (Tait-Bryan) or R_x(x1) R_y(x2) R_x(x3) (proper)
/// from c_k = cos x_k, s_k = sin x_k, times sg: d[9 k + 3 r + c] = sg D_k(r, c).
/// D_1 = [e_x]_x A, D_2 = [(0, c1, s1)]_x A, D_3 = A [e_z]_x (proper: A [e_x]_x)
/// (the file comment's s_k and b_k for A). Branch-free (shared with the
/// blocked batch kernel, whose loop over it vectorises).
template <bool Proper, class T>
inline void euler_jacobian_entries(T c1, T s1, T c2, T s2, T c3, T s3, T sg,
                                   T (&d)[27]) noexcept {
  T a[9];
  if constexpr (Proper)
    xyx_entries(c1, s1, c2, s2, c3, s3, a);
  else
    xyz_entries(c1, s1, c2, s2, c3, s3, a);
  for (int c = 0; c < 3; ++c) {
    const T a0 = a[c], a1 = a[3 + c], a2 = a[6 + c];
    d[c] = T(0);  // D_1 = [e_x]_x A: rows 0, -A_2, A_1
    d[3 + c] = -(sg * a2);
    d[6 + c] = sg * a1;
    d[9 + c] = sg * (c1 * a2 - s1 * a1);  // D_2 = [(0, c1, s1)]_x A
    d[12 + c] = sg * (s1 * a0);
    d[15 + c] = -(sg * (c1 * a0));
  }
  for (int r = 0; r < 3; ++r) {
    const T ar0 = a[3 * r], ar1 = a[3 * r + 1], ar2 = a[3 * r + 2];
    if constexpr (Proper) {  // D_3 = A [e_x]_x: columns 0, A_.2, -A_.1
      d[18 + 3 * r] = T(0);
      d[19 + 3 * r] = sg * ar2;
      d[20 + 3 * r] = -(sg * ar1);
    } else {  // D_3 = A [e_z]_x: columns A_.1, -A_.0, 0
      d[18 + 3 * r] = sg * ar1;
      d[19 + 3 * r] = -(sg * ar0);
      d[20 + 3 * r] = T(0);
    }
  }
}

/// Where euler_jacobian_entries' d[m] goes in the (3, 3, 3) row-major output
/// J[i][j][k] = dM_ij / d angle_k of the sequence (relabelling, angle order,
/// passive transpose): dst[m].
inline void euler_jacobian_targets(const EulerSequence& seq, bool passive, int (&dst)[27]) noexcept {
  const AngleForm f = angle_form(seq);
  const int src[3] = {f.k1, 1, f.k3};
  for (int k = 0; k < 3; ++k)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        const int row = passive ? f.r.p[c] : f.r.p[r], col = passive ? f.r.p[r] : f.r.p[c];
        dst[9 * k + 3 * r + c] = 9 * row + 3 * col + src[k];
      }
}

/// euler_jacobian's entries from the angles' cos and sin (in the order
/// given), stored as J[i][j][k] at out[0..27).
template <class T>
inline void euler_jacobian_cs(const T* c, const T* s, const EulerSequence& seq, bool passive,
                              T* out) noexcept {
  const AngleForm f = angle_form(seq);
  const T sg = T(f.r.s);
  T d[27];
  if (f.r.proper)
    euler_jacobian_entries<true>(c[f.k1], sg * s[f.k1], c[1], sg * s[1], c[f.k3], sg * s[f.k3],
                                 sg, d);
  else
    euler_jacobian_entries<false>(c[f.k1], sg * s[f.k1], c[1], sg * s[1], c[f.k3], sg * s[f.k3],
                                  sg, d);
  int dst[27];
  euler_jacobian_targets(seq, passive, dst);
  for (int m = 0; m < 27; ++m) out[dst[m]] = d[m];
}
}  // namespace detail

/// dM/d angle_k of M = euler_to_matrix(angles, seq, passive), k = 0, 1, 2.
///
/// dM/dt_k = [s_k]_x M with the space-frame rotation axes s_k of the file
/// comment (passive: the transposes), evaluated on the relabelled XYZ / XYX
/// form of euler.hpp: for A = R_x(x1) R_y(x2) R_z(x3) (or R_x(x3)),
/// dA/dx1 = [e_x]_x A, dA/dx2 = [(0, cos x1, sin x1)]_x A, dA/dx3 = A [e_z]_x
/// (A [e_x]_x), then dM/dt = s P (dA/dx) P^T. All 24 forms (12 sequences,
/// intrinsic and extrinsic; passive or not).
template <class T>
inline EulerJacobian<T> euler_jacobian(const Vec3<T>& angles, const EulerSequence& seq,
                                       bool passive = false) noexcept {
  T c[3], s[3];
  for (int k = 0; k < 3; ++k) detail::sincos(angles[k], s[k], c[k]);
  T o[27];
  detail::euler_jacobian_cs(c, s, seq, passive, o);
  EulerJacobian<T> j;
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col)
      for (std::size_t k = 0; k < 3; ++k) j[k](r, col) = o[9 * r + 3 * col + static_cast<int>(k)];
  return j;
}

/// dM/d angle_k, k < K, of M = euler_to_matrix(angles, axes, passive) for a
/// sequence of K = 1, 2 or 3 axes (scipy's "z", "XY"; see EulerAxes): the
/// first K of the three-axis derivatives at the angles with zeros appended
/// (M(t1, t2) = M(t1, t2, 0) for all t1, t2, so their partials by t1 and t2
/// agree). Precondition: axes.count == K.
template <class T, int K>
inline std::array<Mat3<T>, static_cast<std::size_t>(K)> euler_jacobian(
    const Eigen::Matrix<T, K, 1>& angles, const EulerAxes& axes, bool passive = false) noexcept {
  eigen_assert(axes.count == K);
  const EulerJacobian<T> j3 = euler_jacobian(detail::pad_angles(angles), axes.seq, passive);
  std::array<Mat3<T>, static_cast<std::size_t>(K)> j;
  for (std::size_t k = 0; k < static_cast<std::size_t>(K); ++k) j[k] = j3[k];
  return j;
}

/// dM/d(omega, phi, kappa) of Wolf's M = M_z(kappa) M_y(phi) M_x(omega)
/// (euler_jacobian(opk, "XYZ", passive = true)). It reproduces the partial
/// derivatives of Wolf, Elements of Photogrammetry (linearised collinearity):
///   dM/domega: column 1 zero, dm_i2/domega = -m_i3, dm_i3/domega = m_i2;
///   dM/dphi = [[-sp ck,  so cp ck, -co cp ck],
///              [ sp sk, -so cp sk,  co cp sk],
///              [ cp,     so sp,    -co sp   ]];
///   dM/dkappa: dm_1j/dkappa = m_2j, dm_2j/dkappa = -m_1j, row 3 zero.
template <class T>
inline EulerJacobian<T> opk_jacobian(const Vec3<T>& opk) noexcept {
  return euler_jacobian(opk, opk_sequence, true);
}

/// The Euler rate matrix E: omega = E d(angles)/dt, omega in `frame` (body:
/// dM/dt = M [omega]_x; space: dM/dt = [omega]_x M) for the active
/// M = euler_to_matrix(angles, seq). Columns: the rotation axes of the three
/// angles in that frame (file comment). det E = +-cos t2 (Tait-Bryan) or
/// +-sin t2 (proper Euler): singular at gimbal lock. A NaN angle gives a NaN
/// matrix (some columns do not depend on every angle).
template <class T>
inline Mat3<T> euler_rate_matrix(const Vec3<T>& angles, const EulerSequence& seq,
                                 Frame frame = Frame::body) noexcept {
  if (angles.hasNaN()) return Mat3<T>::Constant(nan_v<T>);
  T c[3], s[3];
  for (int k = 0; k < 3; ++k) detail::sincos(angles[k], s[k], c[k]);
  Mat3<T> m;
  Vec3<T> ax[3];
  detail::euler_axes(c, s, seq, frame, m, ax);
  Mat3<T> e;
  e << ax[0], ax[1], ax[2];
  return e;
}

/// Euler angle rates E^-1 omega (E = euler_rate_matrix(angles, seq, frame)).
///
/// By Cramer's rule with E's columns e1, e2, e3 and det E from cos t2 and
/// sin t2: rate_1 = (e2 x e3) . omega / det, rate_2 = e2 . omega (e2 is a
/// unit vector orthogonal to e1 and e3, so this one is always determined),
/// rate_3 = (e1 x e2) . omega / det. Where |det E| <= 4 eps (gimbal lock to
/// working precision, e.g. t2 = pi/2 rounded) rate_1 and rate_3 are NaN
/// rather than huge: only their sum or difference is determined. If
/// `distance` is given it is set to the distance (radians) of t2 from its
/// singular value (NaN for NaN input). float: the angles' sines and cosines
/// are float's (so the singular band is float's), the rest in double.
template <class T>
inline Vec3<T> euler_rates(const Vec3<T>& angles, const Vec3<T>& omega_in,
                           const EulerSequence& seq, Frame frame = Frame::body,
                           T* distance = nullptr) noexcept {
  using W = detail::work_t<T>;
  T ct[3], st[3];
  for (int k = 0; k < 3; ++k) detail::sincos(angles[k], st[k], ct[k]);
  const W c[3] = {W(ct[0]), W(ct[1]), W(ct[2])}, s[3] = {W(st[0]), W(st[1]), W(st[2])};
  const Vec3<W> omega = omega_in.template cast<W>();
  Mat3<W> m;
  Vec3<W> ax[3];
  detail::euler_axes(c, s, seq, frame, m, ax);
  T d;
  const T det_t = detail::euler_rate_det(seq, ct[1], st[1], d);
  if (distance) *distance = d;
  const W det = W(det_t);
  const W mid = ax[1].dot(omega);
  if (!(std::abs(det_t) > T(4) * std::numeric_limits<T>::epsilon()))
    return Vec3<W>(nan_v<W>, mid, nan_v<W>).template cast<T>();
  const W inv = W(1) / det;
  return Vec3<W>(ax[1].cross(ax[2]).dot(omega) * inv, mid, ax[0].cross(ax[1]).dot(omega) * inv)
      .template cast<T>();
}

// --------------------------------------------------------------------------
// Quaternions

/// dR/dq_k of R = quat_to_matrix(q) (which normalises), k over [w, x, y, z]:
///   dR/dq_k = 2 (G_k - q_k R) / |q|^2,
/// G_k = (1/2) dF/dq_k for the unnormalised F = |q|^2 R (so dR/dq . q = 0:
/// scaling q does not change R). Any q != 0 (huge and tiny q are rescaled
/// exactly by a power of two first; derivatives beyond the largest finite
/// number, |q| < ~1e-308, overflow to inf). float: computed in double and
/// rounded (the subtraction can cancel). Precondition: q != 0.
template <class T>
inline QuatMatrixJacobian<T> quat_to_matrix_jacobian(const Quat<T>& q_in) noexcept {
  using W = detail::work_t<T>;
  const Quat<W> qw = q_in.template cast<W>();
  const int e = detail::quat_scale_exponent(qw);
  const Quat<W> q = detail::quat_scaled(qw, e);
  W ent[9];
  const W n2 = detail::quat_to_matrix_entries(q.w(), q.x(), q.y(), q.z(), ent);
  Mat3<W> r;
  r << ent[0], ent[1], ent[2], ent[3], ent[4], ent[5], ent[6], ent[7], ent[8];
  Mat3<W> g[4];
  detail::quat_matrix_generators(q.w(), q.x(), q.y(), q.z(), g);
  const W f = std::scalbn(W(2) / n2, -e);
  const W qk[4] = {q.w(), q.x(), q.y(), q.z()};
  QuatMatrixJacobian<T> j;
  for (std::size_t k = 0; k < 4; ++k) j[k] = ((g[k] - qk[k] * r) * f).template cast<T>();
  return j;
}

/// Derivatives of quat_rotate(q, v) = R(q) v: d/dv = R(q) (3x3) and d/dq
/// (3x4, columns over [w, x, y, z]) = dR/dq_k v (quat_to_matrix_jacobian).
/// A NaN in q or v gives NaN in both (the point is undefined). float:
/// computed in double and rounded. Precondition: q != 0.
template <class T>
inline void quat_rotate_jacobian(const Quat<T>& q_in, const Vec3<T>& v_in, Mat34<T>& d_q,
                                 Mat3<T>& d_v) noexcept {
  using W = detail::work_t<T>;
  if (q_in.coeffs().hasNaN() || v_in.hasNaN()) {
    d_q.setConstant(nan_v<T>);
    d_v.setConstant(nan_v<T>);
    return;
  }
  const Quat<W> qw = q_in.template cast<W>();
  const Vec3<W> v = v_in.template cast<W>();
  const int e = detail::quat_scale_exponent(qw);
  const Quat<W> q = detail::quat_scaled(qw, e);
  W ent[9];
  const W n2 = detail::quat_to_matrix_entries(q.w(), q.x(), q.y(), q.z(), ent);
  Mat3<W> r;
  r << ent[0], ent[1], ent[2], ent[3], ent[4], ent[5], ent[6], ent[7], ent[8];
  Mat3<W> g[4];
  detail::quat_matrix_generators(q.w(), q.x(), q.y(), q.z(), g);
  const W f = std::scalbn(W(2) / n2, -e);
  const Vec3<W> rv = r * v;
  const W qk[4] = {q.w(), q.x(), q.y(), q.z()};
  for (int k = 0; k < 4; ++k) d_q.col(k) = ((g[k] * v - qk[k] * rv) * f).template cast<T>();
  d_v = r.template cast<T>();
}

/// Derivatives of the Hamilton product p q (4x4 each, rows and columns over
/// [w, x, y, z]): d(pq)/dq = L(p), the left-multiplication matrix of p, and
/// d(pq)/dp = R(q), the right-multiplication matrix of q (pq = L(p) q = R(q) p):
///   L(p) = [[pw,-px,-py,-pz],[px,pw,-pz,py],[py,pz,pw,-px],[pz,-py,px,pw]]
///   R(q) = [[qw,-qx,-qy,-qz],[qx,qw,qz,-qy],[qy,-qz,qw,qx],[qz,qy,-qx,qw]].
/// A NaN in p or q gives NaN in both (the point is undefined).
template <class T>
inline void quat_multiply_jacobian(const Quat<T>& p, const Quat<T>& q, Mat4<T>& d_p,
                                   Mat4<T>& d_q) noexcept {
  if (p.coeffs().hasNaN() || q.coeffs().hasNaN()) {
    d_p.setConstant(nan_v<T>);
    d_q.setConstant(nan_v<T>);
    return;
  }
  const T pw = p.w(), px = p.x(), py = p.y(), pz = p.z();
  const T qw = q.w(), qx = q.x(), qy = q.y(), qz = q.z();
  d_q << pw, -px, -py, -pz, px, pw, -pz, py, py, pz, pw, -px, pz, -py, px, pw;
  d_p << qw, -qx, -qy, -qz, qx, qw, qz, -qy, qy, -qz, qw, qx, qz, qy, -qx, qw;
}

/// Time derivative of q for the angular velocity omega: body frame
/// q' = q (0, omega) / 2, space frame q' = (0, omega) q / 2 (any q; linear).
template <class T>
inline Quat<T> quat_rate(const Quat<T>& q, const Vec3<T>& omega,
                         Frame frame = Frame::body) noexcept {
  const Quat<T> o(T(0), T(0.5) * omega[0], T(0.5) * omega[1], T(0.5) * omega[2]);
  return frame == Frame::body ? Quat<T>(q * o) : Quat<T>(o * q);
}

/// Angular velocity of q(t) from q and q' = dq/dt: body frame
/// omega = 2 vec(q^-1 q'), space frame omega = 2 vec(q' q^-1). For any
/// q != 0 this is the angular velocity of the rotation q / |q| (the scalar
/// part, d log|q| / dt, is dropped); quat_rate is its inverse for unit q.
/// float: computed in double and rounded. Precondition: q != 0.
template <class T>
inline Vec3<T> angular_velocity(const Quat<T>& q_in, const Quat<T>& q_dot_in,
                                Frame frame = Frame::body) noexcept {
  using W = detail::work_t<T>;
  const Quat<W> qw = q_in.template cast<W>();
  const Quat<W> q_dot = q_dot_in.template cast<W>();
  const int e = detail::quat_scale_exponent(qw);
  const Quat<W> q = detail::quat_scaled(qw, e);
  const Quat<W> p = frame == Frame::body ? Quat<W>(q.conjugate() * q_dot)
                                         : Quat<W>(q_dot * q.conjugate());
  const W f = std::scalbn(W(2) / quat_squared_norm(q), -e);
  return Vec3<W>(p.x() * f, p.y() * f, p.z() * f).template cast<T>();
}

/// q advanced by dt under the constant angular velocity omega, normalised:
/// body frame q Exp(omega dt), space frame Exp(omega dt) q, with
/// Exp(phi) = (cos(|phi|/2), sin(|phi|/2) phi / |phi|) (rotvec_to_quat, not
/// sign-canonicalised, so a trajectory stays continuous). Exact for constant
/// omega (the solution of quat_rate's equation); the result is divided by its
/// norm, so |q| stays 1 to rounding over any number of steps. Precondition: q != 0.
template <class T>
inline Quat<T> quat_integrate(const Quat<T>& q_in, const Vec3<T>& omega, T dt,
                              Frame frame = Frame::body) noexcept {
  const Quat<T> q = detail::quat_scaled(q_in, detail::quat_scale_exponent(q_in));
  const Quat<T> x = detail::rotvec_quat(Vec3<T>(omega * dt));
  Quat<T> r = frame == Frame::body ? Quat<T>(q * x) : Quat<T>(x * q);
  r = detail::quat_scaled(r, detail::quat_scale_exponent(r));
  r.coeffs() *= T(1) / std::sqrt(quat_squared_norm(r));
  return r;
}

}  // namespace eigrot
