// eigrot/euler.hpp - Euler angles in all 12 sequences and omega-phi-kappa.
//
// Conventions (design.md, "Euler sequences"; the same as scipy's Rotation):
//  * a sequence is three axes from x, y, z with no two neighbours equal:
//    Tait-Bryan xyz xzy yxz yzx zxy zyx, proper Euler xyx xzx yxy yzy zxz zyz;
//  * intrinsic (upper case, about the moving axes): M = R_a1(t1) R_a2(t2) R_a3(t3);
//    extrinsic (lower case, about the fixed axes):  M = R_a3(t3) R_a2(t2) R_a1(t1);
//    with the active elementary rotations R_x(t) = [[1,0,0],[0,c,-s],[0,s,c]] etc.;
//  * passive = true gives the transpose, the product of the passive elementary
//    matrices M_a(t) = R_a(t)^T (intrinsic: M_a3(t3) M_a2(t2) M_a1(t1));
//  * omega-phi-kappa: M = M_z(kappa) M_y(phi) M_x(omega) (Wolf, Elements of
//    Photogrammetry), which is the passive intrinsic "XYZ" sequence;
//  * canonical outputs: first and third angle in (-pi, pi], the middle one in
//    [-pi/2, pi/2] (Tait-Bryan) or [0, pi] (proper Euler).
//
// One closed form per family. An extrinsic sequence is the intrinsic one with
// axes and angles reversed. Relabelling the axes by the permutation
// p = (a1, a2, a3) (Tait-Bryan) or p = (a1, a2, other) (proper Euler) maps
// the sequence onto XYZ or XYX: with P the permutation matrix (P e_r = e_p[r])
// and s = det P = +1 for cyclic p, -1 otherwise, an orthogonal change of basis
// gives P R_u(t) P^T = R_{Pu}(s t), hence
//   R_a1(t1) R_a2(t2) R_a3(t3) = P R_x(s t1) R_y(s t2) R_z(s t3) P^T   (or R_x, R_y, R_x)
// i.e. M(p[r], p[c]) = A(r, c) with A the XYZ (XYX) matrix of the angles s t.
// (Ken Shoemake, "Euler angle conversion", Graphics Gems IV, 1994, uses the
// same relabelling.) So conversions cost one sincos per angle and an index
// permutation; no 3x3 products.
//
// The relabelling and the closed forms: eigrot/detail/euler_relabel.hpp; the
// extraction of the angles (gimbal lock included): eigrot/detail/euler_extract.hpp;
// EulerSequence itself is in eigrot/types.hpp. Batch kernels: eigrot/batch/euler.hpp.
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>
#include <type_traits>

#include "detail/euler_extract.hpp"
#include "detail/euler_relabel.hpp"
#include "detail/sincos.hpp"
#include "matrix.hpp"
#include "quaternion.hpp"
#include "types.hpp"

// Marks the single-rotation API (tests/cpp/CMakeLists.txt: no header of
// eigrot/detail/ may pull it in).
#define EIGROT_SINGLE_LAYER 1

namespace eigrot {

// --------------------------------------------------------------------------
// Sequences

// EulerSequence (an axis sequence and intrinsic / extrinsic): eigrot/types.hpp.

/// The sequence of omega-phi-kappa: intrinsic XYZ (used with passive = true).
inline constexpr EulerSequence opk_sequence{0, 1, 2, true};

/// Parse scipy's sequence string: three letters from "xyz" (extrinsic) or
/// from "XYZ" (intrinsic), no mixed case, no two neighbours equal.
/// Returns std::nullopt for anything else ("xxz", "xyzw", "XyZ", "").
constexpr std::optional<EulerSequence> parse_sequence(std::string_view s) noexcept {
  if (s.size() != 3) return std::nullopt;
  int ax[3] = {-1, -1, -1};
  int upper = 0;
  for (std::size_t n = 0; n < 3; ++n) {
    const char c = s[n];
    if (c >= 'x' && c <= 'z') {
      ax[n] = c - 'x';
    } else if (c >= 'X' && c <= 'Z') {
      ax[n] = c - 'X';
      ++upper;
    } else {
      return std::nullopt;
    }
  }
  if (upper != 0 && upper != 3) return std::nullopt;
  if (ax[0] == ax[1] || ax[1] == ax[2]) return std::nullopt;
  return EulerSequence{ax[0], ax[1], ax[2], upper == 3};
}

/// A sequence of one, two or three axes, as scipy's from_euler takes them
/// ("z", "XY", "xyz"): `count` axes, completed to the three-axis sequence
/// `seq` whose remaining angles are 0. Since R_c(0) = I,
///   R_a(t) = R_a(t) R_b(0) R_c(0),   R_a(t1) R_b(t2) = R_a(t1) R_b(t2) R_c(0)
/// (extrinsic likewise, in the other order), so the conversions of 1 and 2
/// axes are those of three with zero angles appended, and the derivatives
/// by the given angles are the first `count` of the three-axis ones. The
/// completion takes the axes not yet used in the order x, y, z, a
/// Tait-Bryan sequence ("z" -> "zxy", "XY" -> "XYZ"); which one does not
/// matter for the rotation. (Conversions to angles keep three axes, as
/// scipy's as_euler does.)
struct EulerAxes {
  EulerSequence seq;
  int count = 3;
};

/// Parse scipy's sequence string of one to three axes: letters from "xyz"
/// (extrinsic) or "XYZ" (intrinsic), no mixed case, no two neighbours equal.
/// Returns std::nullopt for anything else ("xx", "xY", "", "xyzx").
constexpr std::optional<EulerAxes> parse_axes(std::string_view s) noexcept {
  if (s.size() == 3) {
    const auto q = parse_sequence(s);
    if (!q) return std::nullopt;
    return EulerAxes{*q, 3};
  }
  if (s.size() != 1 && s.size() != 2) return std::nullopt;
  int ax[3] = {-1, -1, -1};
  int upper = 0;
  for (std::size_t n = 0; n < s.size(); ++n) {
    const char c = s[n];
    if (c >= 'x' && c <= 'z') {
      ax[n] = c - 'x';
    } else if (c >= 'X' && c <= 'Z') {
      ax[n] = c - 'X';
      ++upper;
    } else {
      return std::nullopt;
    }
  }
  const int k = static_cast<int>(s.size());
  if (upper != 0 && upper != k) return std::nullopt;
  if (k == 2 && ax[0] == ax[1]) return std::nullopt;
  for (int n = k, a = 0; n < 3; ++a) {  // the unused axes, in the order x, y, z
    if (a != ax[0] && a != ax[1]) ax[n++] = a;
  }
  return EulerAxes{EulerSequence{ax[0], ax[1], ax[2], upper == k}, k};
}

namespace detail {
/// Angles of a K-axis sequence with 3 - K zeros appended (EulerAxes).
template <class T, int K>
inline Vec3<T> pad_angles(const Eigen::Matrix<T, K, 1>& a) noexcept {
  static_assert(K >= 1 && K <= 3, "eigrot: 1, 2 or 3 Euler angles");
  Vec3<T> p = Vec3<T>::Zero();
  for (int k = 0; k < K; ++k) p[k] = a[k];
  return p;
}
}  // namespace detail

/// Band around gimbal lock, in radians of the middle angle, inside which
/// matrix_to_euler reports a rotation (Python: GIMBAL_ATOL, the same value).
///
/// Near the singularity the outer angles are ill-conditioned: their
/// sensitivity to the matrix entries grows like 1 / d, d the distance of the
/// middle angle from its singular value. At d = 1e-6 rad an entry error of
/// 1e-16 (float64 rounding) moves the outer angles by ~1e-10 rad, and an entry
/// error of 1e-6 (six significant digits, e.g. a matrix read from text)
/// cannot tell the rotation from a locked one at all. So inside 1e-6 rad the
/// individual outer angles are not trustworthy for typical data, even though
/// the returned triple still reproduces the matrix to rounding.
template <class T>
inline constexpr T gimbal_atol = T(1e-6);

// --------------------------------------------------------------------------
// Euler angles <-> matrix and quaternion

namespace detail {
/// euler_to_matrix from c[k] = cos(angles[k]), s[k] = sin(angles[k]) (k = 0,
/// 1, 2, in the order the angles are given): the closed form shared by the
/// single-rotation function and the batch kernel.
template <class T>
inline Mat3<T> euler_to_matrix_cs(const T* c, const T* s, const EulerSequence& seq,
                                  bool passive) noexcept {
  const AngleForm af = angle_form(seq);
  const Relabel& r = af.r;
  const T sg = T(r.s);  // sin(s t) = s sin(t) exactly
  const T c1 = c[af.k1], s1 = sg * s[af.k1];
  const T c2 = c[1], s2 = sg * s[1];
  const T c3 = c[af.k3], s3 = sg * s[af.k3];
  const Mat3<T> a = r.proper ? xyx_matrix(c1, s1, c2, s2, c3, s3) : xyz_matrix(c1, s1, c2, s2, c3, s3);
  Mat3<T> m;
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) {
      if (passive)
        m(r.p[col], r.p[row]) = a(row, col);
      else
        m(r.p[row], r.p[col]) = a(row, col);
    }
  return m;
}
}  // namespace detail

/// Rotation matrix of Euler angles [t1, t2, t3] (radians) in sequence `seq`.
///
/// Intrinsic: R_a1(t1) R_a2(t2) R_a3(t3); extrinsic: R_a3(t3) R_a2(t2) R_a1(t1);
/// passive: the transpose. Equals scipy's Rotation.from_euler(seq, angles).as_matrix().
/// One sincos per angle (eigrot/detail/sincos.hpp, the one the batch kernels use),
/// then the closed-form product (see file comment). float: computed in
/// double and rounded once (detail::work_t; the batch kernel alike).
template <class T>
inline Mat3<T> euler_to_matrix(const Vec3<T>& angles, const EulerSequence& seq,
                               bool passive = false) noexcept {
  if constexpr (!std::is_same_v<detail::work_t<T>, T>) {  // float: in double, rounded once
    using W = detail::work_t<T>;
    return euler_to_matrix<W>(angles.template cast<W>(), seq, passive).template cast<T>();
  }
  T c[3], s[3];
  for (int k = 0; k < 3; ++k) detail::sincos(angles[k], s[k], c[k]);
  return detail::euler_to_matrix_cs(c, s, seq, passive);
}

/// Rotation matrix of K = 1, 2 or 3 angles in a sequence of as many axes
/// (scipy's from_euler("z", t), from_euler("XY", [t1, t2]); see EulerAxes):
/// the three-axis matrix of the angles with zeros appended, bit for bit.
/// Precondition: axes.count == K.
template <class T, int K>
inline Mat3<T> euler_to_matrix(const Eigen::Matrix<T, K, 1>& angles, const EulerAxes& axes,
                               bool passive = false) noexcept {
  eigen_assert(axes.count == K);
  return euler_to_matrix(detail::pad_angles(angles), axes.seq, passive);
}

namespace detail {
/// matrix_to_euler in precision T for data of precision P, and the distance d.
template <class T, class P>
inline Vec3<T> matrix_to_euler_impl(const Mat3<T>& M, const EulerSequence& seq, bool passive,
                                    T& d) noexcept {
  T e[9] = {M(0, 0), M(0, 1), M(0, 2), M(1, 0), M(1, 1), M(1, 2), M(2, 0), M(2, 1), M(2, 2)};
  // the test on the entries relabelled as the extraction reads them (the
  // batch kernel computes it there, with its rotation test's Gram entries)
  const EulerPlan pl = euler_plan(seq, passive);
  T rel[9];
  for (int k = 0; k < 9; ++k) rel[k] = e[pl.idx[k]];
  if (!needs_nearest_rotation<T, P>(rel)) return extract_euler<T, P>(M, seq, passive, d);
  nearest_rotation_steps(e);
  Mat3<T> r;
  r << e[0], e[1], e[2], e[3], e[4], e[5], e[6], e[7], e[8];
  return extract_euler<T, P>(r, seq, passive, d);
}
}  // namespace detail

/// Euler angles [t1, t2, t3] of a rotation matrix in sequence `seq`, in the
/// canonical ranges: t1, t3 in (-pi, pi]; t2 in [-pi/2, pi/2] (Tait-Bryan)
/// or [0, pi] (proper Euler). `passive`: M is the passive (transposed) form.
///
/// Gimbal lock (t2 at +-pi/2, or 0 / pi): the angles still reproduce M to
/// rounding; where the split between t1 and t3 is undetermined to working
/// precision, t3 = 0 and t1 carries the sum or difference (method:
/// detail::extract_euler). If `gimbal_lock` is given it is set to whether t2
/// is within `atol` radians of its singular value.
/// A matrix off a rotation by more than rounding (an accepted one, say read
/// with 7 digits: detail::nearest_rotation_threshold) gives the angles of
/// its nearest rotation (the polar factor, detail::nearest_rotation_steps),
/// as matrix_to_quat does, rather than of some nearby rotation.
/// Precondition: M is a rotation (off by rounding at most); for other
/// matrices the result is finite but meaningless (NaN in, NaN out).
///
/// float: computed in double and rounded once (detail::work_t; the batch
/// kernel alike), with float's rounding level deciding the zeroed band and
/// the nearest-rotation test (so a float rotation needs no correction and
/// locked float input keeps t3 = 0): away from lock within about 1 ulp of
/// float, up to ~4 ulp near the band's edge (issue #14; float arithmetic gave
/// up to ~7).
template <class T>
inline Vec3<T> matrix_to_euler(const Mat3<T>& M, const EulerSequence& seq, bool passive = false,
                               bool* gimbal_lock = nullptr,
                               typename Mat3<T>::Scalar atol = gimbal_atol<T>) noexcept {
  using W = detail::work_t<T>;
  W d;
  const Vec3<W> a = detail::matrix_to_euler_impl<W, T>(M.template cast<W>(), seq, passive, d);
  if (gimbal_lock) *gimbal_lock = d <= W(atol);
  return a.template cast<T>();
}

/// Distance (radians) of the middle Euler angle of M from its singular value
/// (pi/2 - |t2| for Tait-Bryan, min(t2, pi - t2) for proper Euler sequences).
template <class T>
inline T gimbal_distance(const Mat3<T>& M, const EulerSequence& seq,
                         bool passive = false) noexcept {
  if constexpr (!std::is_same_v<detail::work_t<T>, T>) {  // float: in double, as matrix_to_euler
    using W = detail::work_t<T>;
    return static_cast<T>(gimbal_distance<W>(M.template cast<W>(), seq, passive));
  }
  T d;
  detail::extract_euler(M, seq, passive, d);
  return d;
}

/// True when the middle Euler angle of M is within atol of its singular value.
template <class T>
inline bool is_gimbal_lock(const Mat3<T>& M, const EulerSequence& seq, bool passive = false,
                           typename Mat3<T>::Scalar atol = gimbal_atol<T>) noexcept {
  if constexpr (!std::is_same_v<detail::work_t<T>, T>) {  // float: compared in double
    using W = detail::work_t<T>;
    return gimbal_distance<W>(M.template cast<W>(), seq, passive) <= W(atol);
  }
  return gimbal_distance(M, seq, passive) <= atol;
}

namespace detail {
/// euler_to_quat from c[k] = cos(angles[k] / 2), s[k] = sin(angles[k] / 2)
/// (half angles, in the order given; angles[k] / 2 computed as 0.5 * angles[k]).
template <class T>
inline Quat<T> euler_to_quat_cs(const T* c, const T* s, const EulerSequence& seq,
                                bool passive) noexcept {
  const AngleForm af = angle_form(seq);
  const Relabel& r = af.r;
  const T sg = T(r.s);
  const T c1 = c[af.k1], s1 = sg * s[af.k1];
  const T c2 = c[1], s2 = sg * s[1];
  const T c3 = c[af.k3], s3 = sg * s[af.k3];
  T w, v[3];
  euler_quat_parts(r.proper, c1, s1, c2, s2, c3, s3, w, v);
  T q[3];
  const T sv = passive ? -sg : sg;  // passive: conjugate
  for (int n = 0; n < 3; ++n) q[r.p[n]] = sv * v[n];
  return quat_canonical(Quat<T>(w, q[0], q[1], q[2]));
}
}  // namespace detail

/// Unit quaternion (canonical sign) of Euler angles in sequence `seq`.
///
/// The Hamilton product of the elementary quaternions
/// q_a(t) = (cos t/2, sin t/2 e_a) in the order of the matrices (intrinsic
/// q_a1 q_a2 q_a3, extrinsic q_a3 q_a2 q_a1), conjugated when passive; in
/// closed form through the relabelling of the file comment, under which a
/// quaternion (w, v) of A becomes (w, s P v).
template <class T>
inline Quat<T> euler_to_quat(const Vec3<T>& angles, const EulerSequence& seq,
                             bool passive = false) noexcept {
  if constexpr (!std::is_same_v<detail::work_t<T>, T>) {  // float: in double, rounded once
    using W = detail::work_t<T>;
    return euler_to_quat<W>(angles.template cast<W>(), seq, passive).template cast<T>();
  }
  T c[3], s[3];
  for (int k = 0; k < 3; ++k) detail::sincos(T(0.5) * angles[k], s[k], c[k]);
  return detail::euler_to_quat_cs(c, s, seq, passive);
}

/// Unit quaternion (canonical sign) of K = 1, 2 or 3 angles in a sequence of
/// as many axes (see EulerAxes): that of the angles with zeros appended.
/// Precondition: axes.count == K.
template <class T, int K>
inline Quat<T> euler_to_quat(const Eigen::Matrix<T, K, 1>& angles, const EulerAxes& axes,
                             bool passive = false) noexcept {
  eigen_assert(axes.count == K);
  return euler_to_quat(detail::pad_angles(angles), axes.seq, passive);
}

/// Euler angles of a quaternion (any q != 0; non-unit q are the rotation of
/// q / |q|), as matrix_to_euler(quat_to_matrix(q), ...).
/// Precondition: q != 0.
template <class T>
inline Vec3<T> quat_to_euler(const Quat<T>& q, const EulerSequence& seq, bool passive = false,
                             bool* gimbal_lock = nullptr,
                             typename Mat3<T>::Scalar atol = gimbal_atol<T>) noexcept {
  using W = detail::work_t<T>;  // float: in double, rounded once (as matrix_to_euler)
  W d;
  const Mat3<W> m = quat_to_matrix(Quat<W>(q.template cast<W>()));
  const Vec3<W> a = detail::matrix_to_euler_impl<W, T>(m, seq, passive, d);
  if (gimbal_lock) *gimbal_lock = d <= W(atol);
  return a.template cast<T>();
}

// --------------------------------------------------------------------------
// Omega-phi-kappa

/// Object-to-image matrix of [omega, phi, kappa]:
/// M = M_z(kappa) M_y(phi) M_x(omega) with passive elementary matrices, i.e.
///   [ cp ck   co sk + so sp ck   so sk - co sp ck ]
///   [-cp sk   co ck - so sp sk   so ck + co sp sk ]
///   [ sp     -so cp              co cp            ]
/// (Wolf, Elements of Photogrammetry: m31 = sin phi, m32 = -sin omega cos phi,
/// m33 = cos omega cos phi, m11 = cos phi cos kappa, m21 = -cos phi sin kappa).
/// Equal to euler_to_matrix(opk, "XYZ", passive = true).
template <class T>
inline Mat3<T> opk_to_matrix(const Vec3<T>& opk) noexcept {
  return euler_to_matrix(opk, opk_sequence, true);
}

/// [omega, phi, kappa] of an object-to-image matrix: atan2 for all three,
/// phi = atan2(m31, hypot(m11, m21)) in [-pi/2, pi/2], kappa = atan2(-m21, m11)
/// and omega in (-pi, pi] (so no quadrant is lost); omega is taken as
/// (omega + kappa) - kappa, which equals atan2(-m32, m33) away from phi = +-90
/// degrees and stays accurate near it (see detail::extract_euler). At
/// phi = +-90 degrees to working precision, kappa = 0.
template <class T>
inline Vec3<T> matrix_to_opk(const Mat3<T>& M, bool* gimbal_lock = nullptr,
                             typename Mat3<T>::Scalar atol = gimbal_atol<T>) noexcept {
  return matrix_to_euler(M, opk_sequence, true, gimbal_lock, atol);
}

/// Quaternion of [omega, phi, kappa] (of the matrix opk_to_matrix(opk)).
template <class T>
inline Quat<T> opk_to_quat(const Vec3<T>& opk) noexcept {
  return euler_to_quat(opk, opk_sequence, true);
}

/// [omega, phi, kappa] of a quaternion (of its matrix). Precondition: q != 0.
template <class T>
inline Vec3<T> quat_to_opk(const Quat<T>& q, bool* gimbal_lock = nullptr,
                           typename Mat3<T>::Scalar atol = gimbal_atol<T>) noexcept {
  return quat_to_euler(q, opk_sequence, true, gimbal_lock, atol);
}

}  // namespace eigrot
