// eigrot/algebra.hpp - quaternion exp / log / power, slerp, distances between
// rotations, the shortest rotation between two vectors, sign continuity.
//
// Conventions as in quaternion.hpp: q = (w, v) = w + i x + j y + k z,
// Hamilton algebra. A general quaternion is q = |q| (cos phi, sin phi u) with
// phi = atan2(|v|, w) in [0, pi] and u = v / |v| (u is undefined for v = 0;
// where it matters, it is taken as [1, 0, 0], deterministic like the
// axis-angle convention). A unit quaternion with that phi rotates by 2 phi
// about u. Every function here takes well-scaled inputs (|q|^2 neither
// underflowing nor overflowing); the batch kernels (eigrot/batch/algebra.hpp)
// rescale by powers of two first so that any finite non-zero input works.
//
// Arctangents and sines/cosines come from eigrot/atan2.hpp and
// eigrot/sincos.hpp (the single-value forms of the vectorisable block
// versions; accurate to ~1 ulp).
#pragma once

// Marks the single-rotation API (tests/cpp/CMakeLists.txt: no header of
// eigrot/detail/ may pull it in).
#define EIGROT_SINGLE_LAYER 1

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "detail/atan2.hpp"
#include "quaternion.hpp"
#include "detail/sincos.hpp"
#include "types.hpp"

namespace eigrot {

namespace detail {
/// |(x, y, z)| without spurious underflow or overflow: sqrt(x^2 + y^2 + z^2)
/// when that sum is comfortably inside the exponent range (the common case,
/// one compare), else from the components scaled by the largest one. NaN in
/// gives NaN, inf gives inf.
template <class T>
inline T norm3(T x, T y, T z) noexcept {
  constexpr T lo = std::is_same_v<T, float> ? T(0x1p-120f) : T(0x1p-960);
  constexpr T hi = std::is_same_v<T, float> ? T(0x1p120f) : T(0x1p960);
  const T n2 = x * x + y * y + z * z;
  if (n2 >= lo && n2 <= hi) return std::sqrt(n2);
  if (n2 != n2) return n2;  // NaN
  const T m = std::max(std::max(std::abs(x), std::abs(y)), std::abs(z));
  if (m == T(0) || m == std::numeric_limits<T>::infinity()) return m;
  const T a = x / m, b = y / m, c = z / m;
  return m * std::sqrt(a * a + b * b + c * c);
}
template <class T>
inline T norm3(const Vec3<T>& v) noexcept {
  return norm3(v[0], v[1], v[2]);
}
}  // namespace detail

/// Exponential of a general quaternion q = (w, v):
///   exp(q) = e^w (cos |v|, sin(|v|) v / |v|)
/// (sin(|v|) / |v| taken as 1 at v = 0: no 0/0). A pure quaternion (0, r/2)
/// gives the unit quaternion of the rotation vector r. e^w overflows to inf
/// for w > ~709 (double).
template <class T>
inline Quat<T> quat_exp(const Quat<T>& q) noexcept {
  const T n = detail::norm3(q.x(), q.y(), q.z());
  T s, c;
  detail::sincos(n, s, c);
  const T e = std::exp(q.w());
  const T f = n > T(0) ? e * (s / n) : e;
  return Quat<T>(e * c, f * q.x(), f * q.y(), f * q.z());
}

/// Principal logarithm of a general non-zero quaternion:
///   log(q) = (ln |q|, phi u),  phi = atan2(|v|, w) in [0, pi], u = v / |v|.
/// For v = 0: (ln w, 0) when w > 0; (ln |w|, pi, 0, 0) when w < 0 (the axis
/// is arbitrary there; [1, 0, 0] is the documented choice). exp(log(q)) = q;
/// log(exp(q)) = q when |v| < pi. Precondition: q != 0 and well scaled.
template <class T>
inline Quat<T> quat_log(const Quat<T>& q) noexcept {
  const T n = detail::norm3(q.x(), q.y(), q.z());
  const T phi = detail::atan2(n, q.w());
  const T lw = T(0.5) * std::log(quat_squared_norm(q));
  if (n > T(0)) {
    const T f = phi / n;
    return Quat<T>(lw, f * q.x(), f * q.y(), f * q.z());
  }
  // v = 0 (phi is 0 for w > 0, pi for w < 0): the axis [1, 0, 0]; +0 for w > 0
  return Quat<T>(lw, q.w() < T(0) ? phi : T(0), T(0), T(0));
}

namespace detail {
/// The fast path of quat_power, in two halves around the arctangent and the
/// sine/cosine (so that the batch kernel runs each half, and atan2 and sincos
/// of eigrot/atan2.hpp and sincos.hpp, as vectorised loops over a block):
/// for |q|^2 = 1 + d with |d| <= 2^-10 and |t ln|q|| <= 2^-10 (unit
/// quaternions, the common case), |q|^t = exp(t ln|q|) from the series
/// ln|q| = log1p(d) / 2 (five terms) and exp(x) (five terms), both below
/// 1e-18 relative there: no call to pow. pre() returns 1 where the fast path
/// does not apply (then the careful path with std::pow is used), else 0.
template <class T>
inline T power_pre(T w, T x, T y, T z, T t, T& vn, T& rt) noexcept {
  constexpr T lo = std::is_same_v<T, float> ? T(0x1p-120f) : T(0x1p-960);
  constexpr T lim = T(0x1p-10);
  const T n2v = x * x + y * y + z * z;
  vn = std::sqrt(n2v);
  const T d = (w * w + n2v) - T(1);
  const T l = T(0.5) * (d * (T(1) + d * (T(-0.5) + d * (T(1) / T(3) + d * (T(-0.25) +
                                                                          d * T(0.2))))));
  const T e = t * l;
  rt = T(1) + e * (T(1) + e * (T(0.5) + e * (T(1) / T(6) + e * (T(1) / T(24)))));
  // non-short-circuit & of plain bools (branch-free; clang's -Wbitwise-instead-of-logical
  // objects to & over comparisons that contain calls)
  const bool small_d = std::abs(d) <= lim, small_e = std::abs(e) <= lim, big = n2v >= lo;
  return (small_d & small_e & big) ? T(0) : T(1);
}
template <class T>
inline void power_post(T x, T y, T z, T vn, T rt, T s, T c, T& ow, T& ox, T& oy,
                       T& oz) noexcept {
  const T f = rt * (s / vn);
  ow = rt * c, ox = f * x, oy = f * y, oz = f * z;
}
}  // namespace detail

/// Principal power q^t = exp(t log q) = |q|^t (cos(t phi), sin(t phi) u) of a
/// general non-zero quaternion, any real t (fractional, negative). q^0 = 1
/// exactly; integer t give the repeated products q q ... q (q^-1 for t = -1)
/// to rounding, sign included. The power of the quaternion, not of the
/// rotation: q and -q have different fractional powers. For the rotation
/// whose angle is t times the angle of q's rotation (the shortest one, as
/// scipy's Rotation.__pow__), take the power of quat_canonical(q).
/// Precondition: q != 0 and well scaled.
template <class T>
inline Quat<T> quat_power(const Quat<T>& q, T t) noexcept {
  {
    T vn, rt;
    if (detail::power_pre(q.w(), q.x(), q.y(), q.z(), t, vn, rt) == T(0)) {
      const T phi = detail::atan2(vn, q.w());
      T s, c;
      detail::sincos(t * phi, s, c);
      Quat<T> r;
      detail::power_post(q.x(), q.y(), q.z(), vn, rt, s, c, r.w(), r.x(), r.y(), r.z());
      return r;
    }
  }
  // the careful path: any norm, v = 0, large t ln|q|
  const T n = detail::norm3(q.x(), q.y(), q.z());
  const T phi = detail::atan2(n, q.w());
  T s, c;
  detail::sincos(t * phi, s, c);
  const T r = std::pow(std::sqrt(quat_squared_norm(q)), t);  // |q|^t
  if (n > T(0)) {
    const T f = r * (s / n);
    return Quat<T>(r * c, f * q.x(), f * q.y(), f * q.z());
  }
  return Quat<T>(r * c, r * s, T(0), T(0));  // u = [1, 0, 0] (s = 0 unless w < 0)
}

/// The unit power (cos(t phi), sin(t phi) u) of a unit quaternion r with
/// r.w() >= 0, phi = atan2(|v|, w) in [0, pi/2]. Accurate for tiny |v| (no
/// 0/0: sin(t phi) / |v| -> t as v -> 0).
namespace detail {
template <class T>
inline Quat<T> unit_power(const Quat<T>& r, T t) noexcept {
  const T n = norm3(r.x(), r.y(), r.z());
  const T phi = atan2(n, r.w());
  T s, c;
  sincos(t * phi, s, c);
  const T f = n > T(0) ? s / n : T(0);
  return Quat<T>(c, f * r.x(), f * r.y(), f * r.z());
}
}  // namespace detail

/// Spherical linear interpolation along the shortest path:
///   slerp(p, q, t) = p (p^-1 q')^t,  q' = +-q with p . q' >= 0,
/// for the unit quaternions of p and q (non-unit inputs are normalised). Any
/// real t: t outside [0, 1] extrapolates along the same great circle. The
/// result is exactly p / |p| at t = 0 and exactly q' / |q| at t = 1 (the
/// rotation q, with the sign that continues the path). When p and q are half
/// a turn apart (p . q = 0) both paths are shortest; the one through
/// p^-1 q as given is taken. Accurate for nearly equal p and q (the relative
/// rotation's angle comes from atan2, not acos; there is no 0/0).
/// Precondition: p, q != 0 and well scaled.
template <class T>
inline Quat<T> quat_slerp(const Quat<T>& p, const Quat<T>& q, T t) noexcept {
  const Quat<T> a = quat_normalize(p);
  if (t == T(0)) return a;
  Quat<T> b = quat_normalize(q);
  if (quat_dot(a, b) < T(0)) b.coeffs() = -b.coeffs();
  if (t == T(1)) return b;
  const Quat<T> r = a.conjugate() * b;  // a^-1 b for unit a; r.w() = a . b >= 0
  return a * detail::unit_power(r, t);
}

/// Angle in [0, pi] of the rotation that takes the rotation of p to that of
/// q (the geodesic distance on SO(3)), for any non-zero p and q:
///   r = p* q, angle = 2 atan2(|vec(r)|, |w(r)|).
/// Scale-invariant and accurate to a few 1e-17 rad absolute also for nearly
/// equal rotations, where acos(|p . q|) returns 0 below ~1e-8 rad.
/// Precondition: p, q != 0 and well scaled.
template <class T>
inline T quat_angle(const Quat<T>& p, const Quat<T>& q) noexcept {
  const Quat<T> r = p.conjugate() * q;
  const T n = detail::norm3(r.x(), r.y(), r.z());
  return T(2) * detail::atan2(n, std::abs(r.w()));
}

/// Angle in [0, pi] of the rotation A^T B between two rotation matrices:
/// quat_angle of their quaternions (Shepperd's method, matrix_to_quat), so
/// as accurate as quat_angle for nearly equal and for opposite rotations.
/// Precondition: A and B are rotations (the batch kernel can check).
template <class T>
inline T matrix_angle(const Mat3<T>& A, const Mat3<T>& B) noexcept {
  return quat_angle(matrix_to_quat(A), matrix_to_quat(B));
}

/// The shortest rotation taking the direction of u to that of v:
/// quat_rotate(q, u) is parallel to v (same direction), the angle is
/// theta = atan2(|u x v|, u . v) in [0, pi] about (u x v) / |u x v|, and
/// w = cos(theta / 2) >= 0. Parallel vectors give the identity. Anti-parallel
/// vectors (and nearly anti-parallel ones, |u x v| <= 8 eps |u| |v| with
/// u . v < 0, whose axis is rounding noise) give the half turn about the
/// deterministic axis n = (u x e_k) / |u x e_k|, e_k the coordinate axis
/// along which u has the smallest |component| (the first on ties), in
/// canonical sign: quat_between(x, -x) turns about z, (y, -y) about z,
/// (z, -z) about y. Precondition: u, v != 0 and well scaled.
template <class T>
inline Quat<T> quat_between(const Vec3<T>& u, const Vec3<T>& v) noexcept {
  const Vec3<T> a = u / detail::norm3(u), b = v / detail::norm3(v);
  const T d = a.dot(b);
  // u x v, made perpendicular to u to rounding: near anti-parallel |u x v| is
  // small and its rounding (~eps) leaves a component along u of relative size
  // eps / |u x v|, which a half turn doubles into the image of u (1e-7 for
  // vectors 1e-9 from anti-parallel); removing it keeps quat_rotate(q, u)
  // parallel to v to ~eps there too.
  Vec3<T> c = a.cross(b);
  c -= c.dot(a) * a;
  const T cn = detail::norm3(c);
  if (d < T(0) && cn <= T(8) * std::numeric_limits<T>::epsilon()) {
    const T ax = std::abs(a[0]), ay = std::abs(a[1]), az = std::abs(a[2]);
    const int k = (ax <= ay && ax <= az) ? 0 : (ay <= az ? 1 : 2);
    Vec3<T> e = Vec3<T>::Zero();
    e[k] = T(1);
    Vec3<T> n = a.cross(e);
    n /= detail::norm3(n);
    return quat_canonical(Quat<T>(T(0), n[0], n[1], n[2]));
  }
  if (!(cn > T(0))) {  // parallel (or NaN: d, cn NaN)
    const T nan_or_one = d == d ? T(1) : d;
    return Quat<T>(nan_or_one, c[0] * T(0), c[1] * T(0), c[2] * T(0));
  }
  const T theta = detail::atan2(cn, d);
  T s, co;
  detail::sincos(T(0.5) * theta, s, co);
  const T f = s / cn;
  return Quat<T>(co, f * c[0], f * c[1], f * c[2]);
}

/// One step of quat_continuous: q, or -q when its dot product with the
/// previous quaternion of the series is negative (same rotation, no jump).
template <class T>
inline Quat<T> quat_continuous_step(const Quat<T>& prev, const Quat<T>& q) noexcept {
  if (quat_dot(prev, q) < T(0)) return Quat<T>(-q.w(), -q.x(), -q.y(), -q.z());
  return q;
}

}  // namespace eigrot
