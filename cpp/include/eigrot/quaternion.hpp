// eigrot/quaternion.hpp - quaternion algebra and quaternion <-> matrix.
//
// Convention: q = s + i x + j y + k z with Hamilton's i^2 = j^2 = k^2 = ijk = -1
// (so ij = k, jk = i, ki = j). A non-zero q rotates a vector r as
// r' = q r q^-1 (= q r q* for unit q): the active rotation of r.
#pragma once

#include <algorithm>
#include <cmath>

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

/// Rotate v by q: q v q^-1, for any non-zero q.
///
/// With q = (s, u) and n = |q|^2, expanding the Hamilton products gives
/// q v q^-1 = v + (2 s (u x v) + 2 u x (u x v)) / n, written here with
/// t = 2 (u x v): v + (s t + u x t) / n. Precondition: q != 0.
template <class T>
inline Vec3<T> quat_rotate(const Quat<T>& q, const Vec3<T>& v) noexcept {
  const Vec3<T> u = q.vec();
  const T n = quat_squared_norm(q);
  const Vec3<T> t = T(2) * u.cross(v);
  return v + (q.w() * t + u.cross(t)) * (T(1) / n);  // one division, not three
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
/// entry within ~3e-16 of the exact value for unit q, against ~8e-16).
/// Precondition: q != 0.
namespace detail {
/// The entries of quat_to_matrix, row-major in e[0..8]; returns |q|^2.
/// (Shared by the single-rotation function and the blocked batch kernels.)
template <class T>
inline T quat_to_matrix_entries(T w, T x, T y, T z, T (&e)[9]) noexcept {
  const T ww = w * w, xx = x * x, yy = y * y, zz = z * z;
  const T xy = x * y, xz = x * z, yz = y * z;
  const T wx = w * x, wy = w * y, wz = w * z;
  const T n2 = (ww + xx) + (yy + zz);
  const T r = T(1) / n2;
  const T r2 = r + r;
  e[0] = ((ww + xx) - (yy + zz)) * r, e[1] = (xy - wz) * r2, e[2] = (xz + wy) * r2;
  e[3] = (xy + wz) * r2, e[4] = ((ww + yy) - (xx + zz)) * r, e[5] = (yz - wx) * r2;
  e[6] = (xz - wy) * r2, e[7] = (yz + wx) * r2, e[8] = ((ww + zz) - (xx + yy)) * r;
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
/// Shepperd's (unnormalised) quaternion from the nine entries. The largest
/// of the four radicands
///   4s^2 = 1 + tr, 4x^2 = 1 + m00 - m11 - m22, 4y^2 = 1 - m00 + m11 - m22,
///   4z^2 = 1 - m00 - m11 + m22
/// picks the case k (the first one on ties; NaN: the last), r = 2 |that
/// component| = sqrt(radicand), the component is r / 2 and the other three
/// are sums or differences of off-diagonal entries times 1 / (2 r).
/// Written as selects of values computed unconditionally, so that the batch
/// kernel's loop over it vectorises (GCC needs -fno-trapping-math for that,
/// see the README's C++ section; the values are the same without it).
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
  const T f = T(0.5) / r;
  const T h = T(0.5);
  const T d21 = m21 - m12, d02 = m02 - m20, d10 = m10 - m01;  // 4 s x, 4 s y, 4 s z
  const T s01 = m01 + m10, s02 = m02 + m20, s12 = m12 + m21;  // 4 x y, 4 x z, 4 y z
  T vw = d10, vx = s02, vy = s12, vz = r;  // case 3
  vw = k2 ? d02 : vw, vx = k2 ? s01 : vx, vy = k2 ? r : vy, vz = k2 ? s12 : vz;
  vw = k1 ? d21 : vw, vx = k1 ? r : vx, vy = k1 ? s01 : vy, vz = k1 ? s02 : vz;
  vw = k0 ? r : vw, vx = k0 ? d21 : vx, vy = k0 ? d02 : vy, vz = k0 ? d10 : vz;
  w = vw * (k0 ? h : f);
  x = vx * (k1 ? h : f);
  y = vy * (k2 ? h : f);
  z = vz * (k3 ? h : f);
}

/// (w, x, y, z) / |(w, x, y, z)|, the last step of matrix_to_quat.
template <class T>
inline void normalize4(T& w, T& x, T& y, T& z) noexcept {
  const T inv = T(1) / std::sqrt(w * w + x * x + y * y + z * z);
  w *= inv, x *= inv, y *= inv, z *= inv;
}
}  // namespace detail

/// Unit quaternion of a rotation matrix, canonical sign (see quat_canonical).
///
/// Shepperd's method (S. W. Shepperd, "Quaternion from rotation matrix",
/// J. Guidance and Control 1(3), 1978): of the four quantities
/// 4s^2 = 1 + tr, 4x^2 = 1 + 2 m00 - tr, 4y^2 = 1 + 2 m11 - tr,
/// 4z^2 = 1 + 2 m22 - tr, take the square root of the largest (it is at least
/// 1/4, so the root is well conditioned) and get the other three components
/// from the off-diagonal sums and differences divided by it. Exact for every
/// rotation, 180 degrees included, where trace-only methods divide by ~0.
/// The result is normalised, so matrices off a rotation by rounding give a
/// unit quaternion of the nearby rotation.
template <class T>
inline Quat<T> matrix_to_quat(const Mat3<T>& m) noexcept {
  T w, x, y, z;
  detail::shepperd(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1),
                   m(2, 2), w, x, y, z);
  detail::normalize4(w, x, y, z);
  return quat_canonical(Quat<T>(w, x, y, z));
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
