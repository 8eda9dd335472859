// eigrot/quaternion.hpp - quaternion algebra and quaternion <-> matrix.
//
// Convention: q = s + i x + j y + k z with Hamilton's i^2 = j^2 = k^2 = ijk = -1
// (so ij = k, jk = i, ki = j). A non-zero q rotates a vector r as
// r' = q r q^-1 (= q r q* for unit q): the active rotation of r.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "types.hpp"

// Marks the single-rotation API (tests/cpp/CMakeLists.txt: no header of
// eigrot/detail/ may pull it in).
#define EIGROT_SINGLE_LAYER 1

namespace eigrot {

/// Hamilton product p q (Eigen's quaternion product; `(p q) r (p q)^-1`
/// rotates by q first, then by p).
template <class T>
inline Quat<T> quat_multiply(const Quat<T>& p, const Quat<T>& q) noexcept {
  return p * q;
}

/// Conjugate q* = s - i x - j y - k z.
template <class T>
inline Quat<T> quat_conjugate(const Quat<T>& q) noexcept {
  return q.conjugate();
}

/// Squared norm |q|^2 = s^2 + x^2 + y^2 + z^2.
template <class T>
inline T quat_squared_norm(const Quat<T>& q) noexcept {
  return q.coeffs().squaredNorm();
}

/// Norm |q|.
template <class T>
inline T quat_norm(const Quat<T>& q) noexcept {
  return std::sqrt(quat_squared_norm(q));
}

/// Four-dimensional dot product p . q = p_s q_s + p_x q_x + p_y q_y + p_z q_z.
template <class T>
inline T quat_dot(const Quat<T>& p, const Quat<T>& q) noexcept {
  return p.coeffs().dot(q.coeffs());
}

/// Inverse q^-1 = q* / |q|^2, computed as q* (1 / |q|^2): one division
/// instead of four (within 1 ulp of the quotients; the batch kernel is then
/// bound by memory, not by the divider). Precondition: q != 0.
template <class T>
inline Quat<T> quat_inverse(const Quat<T>& q) noexcept {
  const T r = T(1) / quat_squared_norm(q);
  Quat<T> c = q.conjugate();
  c.coeffs() *= r;
  return c;
}

/// q / |q|. Precondition: q != 0.
template <class T>
inline Quat<T> quat_normalize(const Quat<T>& q) noexcept {
  Quat<T> r = q;
  r.coeffs() /= quat_norm(q);
  return r;
}

namespace detail {
template <class T>
inline T rotate_entries(T w, T x, T y, T z, T vx, T vy, T vz, T& ox, T& oy, T& oz) noexcept;
}  // namespace detail

/// Rotate v by q: q v q^-1 = R(q) v, for any non-zero q.
///
/// Computed as R(q) v from R's entries times |q|^2 / 2, scaled once at the
/// end, or v + (R - I) v within 60 degrees of the identity
/// (detail::rotate_entries): max error ~5e-16 |v| for unit q (scipy's
/// matrix product ~6e-16), ~1e-16 near identity, where the expansion
/// v + 2 s (u x v) + 2 u x (u x v) loses up to ~9.9e-16 (its cross
/// products round on terms of size up to 2 |v|).
/// Precondition: q != 0.
template <class T>
inline Vec3<T> quat_rotate(const Quat<T>& q, const Vec3<T>& v) noexcept {
  Vec3<T> r;
  detail::rotate_entries(q.w(), q.x(), q.y(), q.z(), v.x(), v.y(), v.z(), r.x(), r.y(), r.z());
  return r;
}

/// Make the sign canonical: s > 0, or for s == 0 the first non-zero of
/// x, y, z positive (q and -q are the same rotation). Signed zeros become +0.
template <class T>
inline Quat<T> quat_canonical(const Quat<T>& q) noexcept {
  const T w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const bool flip =
      w < T(0) ||
      (w == T(0) && (x < T(0) || (x == T(0) && (y < T(0) || (y == T(0) && z < T(0))))));
  // `+ T(0)` turns -0 into +0 (IEEE: -0 + 0 = +0), so no output prints as -0.
  if (flip) return Quat<T>(-w + T(0), -x + T(0), -y + T(0), -z + T(0));
  return Quat<T>(w + T(0), x + T(0), y + T(0), z + T(0));
}

/// Rotation matrix of q: quat_to_matrix(q) v == quat_rotate(q, v), any q != 0.
///
/// With n = |q|^2 (so non-unit q give the same rotation as q/|q|):
///   [s^2+x^2-y^2-z^2   2(xy - sz)        2(xz + sy)     ]
///   [2(xy + sz)        s^2-x^2+y^2-z^2   2(yz - sx)     ] / n
///   [2(xz - sy)        2(yz + sx)        s^2-x^2-y^2+z^2]
/// The diagonal is written as a difference of two sums of squares, each at
/// most 1, rather than 1 - 2(y^2+z^2): it rounds about half as much (every
/// entry within ~3e-16 of the exact value for unit q, against ~8e-16);
/// except where the entry is above 1/2 (detail::quat_to_matrix_entries),
/// where 1 - 2(y^2+z^2)/n rounds once, on the small term: near identity
/// every entry within ~6e-17, where the difference gave 2.9e-16.
/// Precondition: q != 0.
namespace detail {
/// The off-diagonal entries of quat_to_matrix (e[1], e[2], e[3], e[5], e[6],
/// e[7]) and the sums of squares its diagonal is made of: a_i = w^2 plus
/// the square of component i, b_i = the other two squares (a_i + b_i =
/// |q|^2, diagonal entry i is (a_i - b_i) / |q|^2), in e[0], e[4], e[8]
/// (a) and d[0..2] (b). Returns |q|^2; r = 1 / |q|^2. (Used by
/// quat_to_matrix_entries.)
template <class T>
inline T quat_matrix_parts(T w, T x, T y, T z, T (&e)[9], T (&d)[3], T& r) noexcept {
  const T ww = w * w, xx = x * x, yy = y * y, zz = z * z;
  const T xy = x * y, xz = x * z, yz = y * z;
  const T wx = w * x, wy = w * y, wz = w * z;
  e[0] = ww + xx, d[0] = yy + zz;
  e[4] = ww + yy, d[1] = xx + zz;
  e[8] = ww + zz, d[2] = xx + yy;
  const T n2 = e[0] + d[0];
  r = T(1) / n2;
  const T r2 = r + r;
  e[1] = (xy - wz) * r2, e[2] = (xz + wy) * r2;
  e[3] = (xy + wz) * r2, e[5] = (yz - wx) * r2;
  e[6] = (xz - wy) * r2, e[7] = (yz + wx) * r2;
  return n2;
}

/// A diagonal entry of quat_to_matrix from a + b = n (quat_matrix_parts),
/// r = 1 / n, q = n / 4: 1 - 2 b / n where b < n / 4 (the entry is in
/// (1/2, 1]: near identity it is 1 minus a small term that rounds on its own
/// size, then once at the end: every entry within ~6e-17 there, where the
/// difference gave 2.9e-16), else the difference (a - b) / n, which rounds
/// least elsewhere. Branch-free (a select) for the blocked kernels.
template <class T>
inline T diagonal_entry(T a, T b, T r, T q) noexcept {
  const T hi = T(1) - b * (r + r), mid = (a - b) * r;
  return b < q ? hi : mid;
}

/// The entries of quat_to_matrix, row-major in e[0..8]; returns |q|^2.
/// (Shared by the single-rotation function and the blocked batch kernels.)
/// The diagonal: diagonal_entry.
template <class T>
inline T quat_to_matrix_entries(T w, T x, T y, T z, T (&e)[9]) noexcept {
  T d[3], r;
  const T n2 = quat_matrix_parts(w, x, y, z, e, d, r);
  const T q = T(0.25) * n2;
  e[0] = diagonal_entry(e[0], d[0], r, q);
  e[4] = diagonal_entry(e[4], d[1], r, q);
  e[8] = diagonal_entry(e[8], d[2], r, q);
  return n2;
}
}  // namespace detail

namespace detail {
/// quat_rotate's arithmetic (shared with its blocked kernel). With
/// n = |q|^2 and h = (|u|^2 - w^2) / 2, the matrix n R / 2 has the diagonal
/// x_i^2 - h and the off-diagonal entries x_i x_j -+ w x_k (ten products,
/// no doubling), and R v = ((n R / 2) v) (2 / n): one scaling, at the end.
/// Within 60 degrees of the identity (w^2 > 3 n / 4) h = |u|^2 instead: the
/// diagonal of n (R - I) / 2 is x_i^2 - |u|^2 (minus the other two
/// squares), small terms that round on their own size, and v is added once
/// at the end (v + (R - I) v: ~1e-16 there, where R v gives ~3.3e-16). One
/// select on h and one per component; 1.11x the instructions of the
/// cross-product expansion in the blocked kernel (benchmarks/README).
/// Returns n.
template <class T>
inline T rotate_entries(T w, T x, T y, T z, T vx, T vy, T vz, T& ox, T& oy, T& oz) noexcept {
  const T ww = w * w, xx = x * x, yy = y * y, zz = z * z;
  const T uu = (xx + yy) + zz;  // |u|^2
  const T n2 = ww + uu;
  const T r2 = T(2) / n2;
  const bool near = ww > T(0.75) * n2;
  const T h = near ? uu : (uu - ww) * T(0.5);
  const T d0 = xx - h, d1 = yy - h, d2 = zz - h;  // diagonal of n R / 2, or of n (R - I) / 2
  const T xy = x * y, xz = x * z, yz = y * z, wx = w * x, wy = w * y, wz = w * z;
  const T tx = (d0 * vx + ((xy - wz) * vy + (xz + wy) * vz)) * r2;
  const T ty = (d1 * vy + ((xy + wz) * vx + (yz - wx) * vz)) * r2;
  const T tz = (d2 * vz + ((xz - wy) * vx + (yz + wx) * vy)) * r2;
  ox = near ? vx + tx : tx, oy = near ? vy + ty : ty, oz = near ? vz + tz : tz;
  return n2;
}
}  // namespace detail

template <class T>
inline Mat3<T> quat_to_matrix(const Quat<T>& q) noexcept {
  T e[9];
  detail::quat_to_matrix_entries(q.w(), q.x(), q.y(), q.z(), e);
  Mat3<T> m;
  m << e[0], e[1], e[2], e[3], e[4], e[5], e[6], e[7], e[8];
  return m;
}

namespace detail {
/// Shepperd's quaternion from the nine entries, in Markley's one-square-root
/// form. The largest of the four radicands
///   4s^2 = 1 + tr, 4x^2 = 1 + m00 - m11 - m22, 4y^2 = 1 - m00 + m11 - m22,
///   4z^2 = 1 - m00 - m11 + m22
/// (equivalently the largest of tr, m00, m11, m22) picks the case k (the
/// first one on ties; NaN: the last); r = sqrt(radicand) = 2 |that
/// component|, the component is r / 2 (exact) and each of the other three is
/// a sum or difference of two off-diagonal entries divided by 2 r = 4 |that
/// component|: one rounding each (F. L. Markley, "Unit quaternion from
/// rotation matrix", J. Guidance, Control, and Dynamics 31(2), 2008). For a
/// rotation matrix the result is a unit quaternion to rounding, without the
/// second square root a normalisation would cost (and its two roundings:
/// max error 3.4e-16 -> 2.3e-16 on random rotations, 6.3e-16 -> 3.7e-16 in
/// the vector part near identity). Written as selects of values computed
/// unconditionally, so that the batch kernel's loop over it vectorises (GCC
/// needs -fno-trapping-math for that, see the README's C++ section; the
/// values are the same without it).
template <class T>
inline void shepperd(T m00, T m01, T m02, T m10, T m11, T m12, T m20, T m21, T m22, T& w, T& x,
                     T& y, T& z) noexcept {
  const T tr = m00 + m11 + m22;
  const T r0 = T(1) + tr;               // 4 s^2
  const T r1 = T(1) + m00 - m11 - m22;  // 4 x^2
  const T r2 = T(1) - m00 + m11 - m22;  // 4 y^2
  const T r3 = T(1) - m00 - m11 + m22;  // 4 z^2
  const T rad = std::max(std::max(r0, r1), std::max(r2, r3));
  T k = T(3);
  k = rad == r2 ? T(2) : k;
  k = rad == r1 ? T(1) : k;
  k = rad == r0 ? T(0) : k;
  const bool k0 = k == T(0), k1 = k == T(1), k2 = k == T(2), k3 = k == T(3);
  const T r = std::sqrt(rad);  // 2 |largest component|
  const T d = r + r;           // 4 |largest component|
  const T two = T(2);
  const T d21 = m21 - m12, d02 = m02 - m20, d10 = m10 - m01;  // 4 s x, 4 s y, 4 s z
  const T s01 = m01 + m10, s02 = m02 + m20, s12 = m12 + m21;  // 4 x y, 4 x z, 4 y z
  T vw = d10, vx = s02, vy = s12, vz = r;  // case 3
  vw = k2 ? d02 : vw, vx = k2 ? s01 : vx, vy = k2 ? r : vy, vz = k2 ? s12 : vz;
  vw = k1 ? d21 : vw, vx = k1 ? r : vx, vy = k1 ? s01 : vy, vz = k1 ? s02 : vz;
  vw = k0 ? r : vw, vx = k0 ? d21 : vx, vy = k0 ? d02 : vy, vz = k0 ? d10 : vz;
  w = vw / (k0 ? two : d);
  x = vx / (k1 ? two : d);
  y = vy / (k2 ? two : d);
  z = vz / (k3 ? two : d);
}

/// (w, x, y, z) / |(w, x, y, z)|.
template <class T>
inline void normalize4(T& w, T& x, T& y, T& z) noexcept {
  const T inv = T(1) / std::sqrt(w * w + x * x + y * y + z * z);
  w *= inv, x *= inv, y *= inv, z *= inv;
}

/// Sum of the absolute values of the six distinct entries of M M^T - I (rows
/// orthonormal): how far M is from a rotation, up to a reflection. NaN or
/// inf for non-finite input (a sum, not a max, so that NaN propagates).
template <class T>
inline T row_gram_deviation(const T (&m)[9]) noexcept {
  const T g00 = m[0] * m[0] + m[1] * m[1] + m[2] * m[2] - T(1);
  const T g11 = m[3] * m[3] + m[4] * m[4] + m[5] * m[5] - T(1);
  const T g22 = m[6] * m[6] + m[7] * m[7] + m[8] * m[8] - T(1);
  const T g01 = m[0] * m[3] + m[1] * m[4] + m[2] * m[5];
  const T g02 = m[0] * m[6] + m[1] * m[7] + m[2] * m[8];
  const T g12 = m[3] * m[6] + m[4] * m[7] + m[5] * m[8];
  return (std::abs(g00) + std::abs(g11) + std::abs(g22)) +
         (std::abs(g01) + std::abs(g02) + std::abs(g12));
}

/// Deviation (row_gram_deviation) above which a matrix_to_* conversion
/// first replaces M by its nearest rotation (nearest_rotation_steps):
/// 16 ulp. Rotation matrices computed in the working precision stay below
/// it (quat_to_matrix's: at most 11 ulp in 2e5 random ones, median 2.6;
/// scipy's: 2.5e-5 of them above 16), so they take the plain path and its
/// speed; matrices off a rotation by more (rounded to a few digits, float32
/// data in double) get the nearest rotation rather than some nearby one.
template <class T>
inline constexpr T nearest_rotation_threshold = T(16) * std::numeric_limits<T>::epsilon();

/// True when M needs nearest_rotation_steps: deviation above the threshold
/// and below 1/16. Further off (only with check=False: no rotation at all,
/// huge or tiny entries, where the Newton-Schulz steps would overflow) and
/// NaN: the plain path, finite but meaningless (NaN for NaN), as documented.
/// P: the precision of the data, whose rounding sets the threshold (T, or
/// float for float data computed in double: float32-rounded rotations are
/// rotations to their own precision).
template <class T, class P = T>
inline bool needs_nearest_rotation(const T (&m)[9]) noexcept {
  const T d = row_gram_deviation(m);
  return (d > T(nearest_rotation_threshold<P>)) & (d < T(0.0625));
}

/// M -> the nearest rotation (polar factor, the rotation closest in the
/// Frobenius norm, for det M > 0), by two Newton-Schulz steps
/// X <- X - (E X + X F) / 4 with E = X X^T - I and F = X^T X - I (for
/// X = U P, E X = X F = U P (P^2 - I): the usual step X - E X / 2, written
/// so that a symmetric X stays symmetric bit for bit, E X and X F being then
/// each other's transposes: a half turn keeps s = 0 exactly). Each step
/// squares the deviation (its error is 3/8 E^2), so two steps take an
/// accepted matrix (E up to ~1e-4) to the polar factor within rounding; the
/// correction is small, so subtracting it keeps the entries accurate.
/// (Bar-Itzhack's quaternion, the top eigenvector of his 4x4 matrix K(M),
/// is the quaternion of this same polar factor: I. Y. Bar-Itzhack, "New
/// method for extracting the quaternion from a rotation matrix",
/// J. Guidance, Control, and Dynamics 23(6), 2000.)
template <class T>
inline void nearest_rotation_steps(T (&m)[9]) noexcept {
  for (int step = 0; step < 2; ++step) {
    T e[9], f[9];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const T one = i == j ? T(1) : T(0);
        e[3 * i + j] = m[3 * i] * m[3 * j] + m[3 * i + 1] * m[3 * j + 1] +
                       m[3 * i + 2] * m[3 * j + 2] - one;
        f[3 * i + j] = m[i] * m[j] + m[3 + i] * m[3 + j] + m[6 + i] * m[6 + j] - one;
      }
    T c[9];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const T ex = e[3 * i] * m[j] + e[3 * i + 1] * m[3 + j] + e[3 * i + 2] * m[6 + j];
        const T xf = m[3 * i] * f[j] + m[3 * i + 1] * f[3 + j] + m[3 * i + 2] * f[6 + j];
        c[3 * i + j] = ex + xf;
      }
    for (int k = 0; k < 9; ++k) m[k] -= T(0.25) * c[k];
  }
}

/// The quaternion of matrix_to_quat before the canonical sign, from the
/// nine row-major entries: Markley's form of Shepperd's method for
/// rotations to rounding; for matrices further off, the same on their
/// nearest rotation, normalised.
/// P: the data's precision (needs_nearest_rotation).
template <class T, class P = T>
inline void matrix_quat_entries(const T (&e)[9], T& w, T& x, T& y, T& z) noexcept {
  if (!needs_nearest_rotation<T, P>(e)) {
    shepperd(e[0], e[1], e[2], e[3], e[4], e[5], e[6], e[7], e[8], w, x, y, z);
    return;
  }
  T m[9];
  for (int k = 0; k < 9; ++k) m[k] = e[k];
  nearest_rotation_steps(m);
  shepperd(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8], w, x, y, z);
  normalize4(w, x, y, z);
}

/// matrix_to_quat in precision T of a matrix whose data has precision P
/// (float data computed in double: P = float).
template <class P, class T>
inline Quat<T> matrix_to_quat_p(const Mat3<T>& m) noexcept {
  const T e[9] = {m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2)};
  T w, x, y, z;
  matrix_quat_entries<T, P>(e, w, x, y, z);
  return quat_canonical(Quat<T>(w, x, y, z));
}

/// The quaternion of matrix_to_quat in the working precision (detail::work_t:
/// double for float data, with float's nearest-rotation level), before the
/// rounding to T; what the float matrix extractions build on.
template <class T>
inline Quat<work_t<T>> matrix_to_quat_work(const Mat3<T>& m) noexcept {
  return matrix_to_quat_p<T>(Mat3<work_t<T>>(m.template cast<work_t<T>>()));
}

/// A canonical quaternion computed in double for float data, rounded to T
/// once and made canonical in T (rounding keeps the sign of every component
/// but can turn a tiny one into 0, which moves the sign test to the next).
template <class T, class W>
inline Quat<T> rounded_quat(const Quat<W>& q) noexcept {
  return quat_canonical(Quat<T>(q.template cast<T>()));
}
}  // namespace detail

/// Unit quaternion of a rotation matrix, canonical sign (see quat_canonical).
///
/// Shepperd's method (S. W. Shepperd, "Quaternion from rotation matrix",
/// J. Guidance and Control 1(3), 1978) in Markley's one-square-root form
/// (detail::shepperd): of the four quantities 4s^2 = 1 + tr,
/// 4x^2 = 1 + 2 m00 - tr, 4y^2 = 1 + 2 m11 - tr, 4z^2 = 1 + 2 m22 - tr, take
/// the square root of the largest (it is at least 1/4, so the root is well
/// conditioned) and get the other three components from the off-diagonal
/// sums and differences divided by it. Exact for every rotation, 180 degrees
/// included, where trace-only methods divide by ~0. A matrix off a rotation
/// by more than rounding (detail::nearest_rotation_threshold; accepted
/// matrices, say read with 7 digits) gives the quaternion of its nearest
/// rotation (the polar factor, as scipy's and Bar-Itzhack's methods do).
/// float: computed in double (detail::work_t; the nearest-rotation test at
/// float's rounding level) and rounded once, as the batch kernel.
template <class T>
inline Quat<T> matrix_to_quat(const Mat3<T>& m) noexcept {
  if constexpr (!std::is_same_v<detail::work_t<T>, T>) {
    return detail::rounded_quat<T>(detail::matrix_to_quat_work(m));
  } else {
    return detail::matrix_to_quat_p<T>(m);
  }
}

/// Scalar-first [w, x, y, z] to scalar-last [x, y, z, w] (scipy, Eigen's coeffs()).
template <class T>
inline void wxyz_to_xyzw(const T* in, T* out) noexcept {
  const T w = in[0], x = in[1], y = in[2], z = in[3];
  out[0] = x;
  out[1] = y;
  out[2] = z;
  out[3] = w;
}
/// Scalar-last [x, y, z, w] to scalar-first [w, x, y, z].
template <class T>
inline void xyzw_to_wxyz(const T* in, T* out) noexcept {
  const T x = in[0], y = in[1], z = in[2], w = in[3];
  out[0] = w;
  out[1] = x;
  out[2] = y;
  out[3] = z;
}

}  // namespace eigrot
