// eigrot/rodrigues.hpp - modified Rodrigues parameters (MRP) and Gibbs
// vectors (classical Rodrigues / Cayley parameters).
//
// For the unit quaternion q = (w, v) = (cos(theta/2), sin(theta/2) n):
//  * MRP  p = v / (1 + w) = tan(theta/4) n. q and -q give the two sets
//    p and its shadow -p / |p|^2; the shadow set chosen here is |p| <= 1
//    (w >= 0), as scipy's Rotation.as_mrp. Exactly at |p| = 1 (w = 0, a half
//    turn) both sets have norm 1; like scipy, p = v / (1 + 0) = v for the
//    quaternion as given (w = +0 or -0). From MRP: q = (1 - |p|^2, 2 p) /
//    (1 + |p|^2); any p is accepted, |p| > 1 through its shadow (no
//    overflow for huge p; p -> inf is the identity).
//  * Gibbs g = v / w = tan(theta/2) n (the same for q and -q). A half turn
//    (w = 0) has no finite Gibbs vector: the components are +-inf where v is
//    non-zero and 0 where it is zero, with the signs of the canonical
//    quaternion (w = +0, first non-zero of v positive); never NaN from a
//    finite input. From Gibbs: q = (1, g) / sqrt(1 + |g|^2), w > 0; infinite
//    components give the half turn about the direction of the infinite ones
//    (so a half turn about an axis with two or three non-zero components
//    comes back as one about the nearest diagonal: the inf form keeps only
//    the signs).
// All conversions return quaternions in canonical sign (quat_canonical).
#pragma once

// Marks the single-rotation API (tests/cpp/CMakeLists.txt: no header of
// eigrot/detail/ may pull it in).
#define EIGROT_SINGLE_LAYER 1

#include <cmath>
#include <limits>
#include <type_traits>

#include "algebra.hpp"
#include "quaternion.hpp"
#include "types.hpp"

namespace eigrot {

namespace detail {
/// Squared norms for which the branch-free fast paths below are exact as
/// written (no overflow, no subnormal loss); outside, the careful path.
template <class T>
inline constexpr T rod_lo = std::is_same_v<T, float> ? T(0x1p-120f) : T(0x1p-960);
template <class T>
inline constexpr T rod_hi = std::is_same_v<T, float> ? T(0x1p120f) : T(0x1p960);

// The fast paths compute from the components with selects only (so that the
// batch kernels' loops over them vectorise) and return 1 where the result is
// not valid and the careful single-rotation path must be used instead, else
// 0. The single-rotation functions are `fast, else careful`, so the blocked
// kernels give their results bit for bit.

/// quat_to_mrp for a well-scaled non-zero q: with w >= 0 after the sign
/// choice, (v / |q|) / (1 + w / |q|) = v / (|q| + w), one reciprocal (no
/// cancellation: both terms are >= 0).
template <class T>
inline T quat_to_mrp_fast(T w, T x, T y, T z, T& px, T& py, T& pz) noexcept {
  const T n2 = (w * w + x * x) + (y * y + z * z);
  const T n = std::sqrt(n2);
  const T f = (w < T(0) ? T(-1) : T(1)) / (n + std::abs(w));
  px = f * x;
  py = f * y;
  pz = f * z;
  return ((n2 >= rod_lo<T>) & (n2 <= rod_hi<T>)) ? T(0) : T(1);
}

/// mrp_to_quat for |p|^2 <= rod_hi giving w > 0 (so no canonical fix needed):
/// (1 - |p|^2, 2 p) / (1 + |p|^2), and for |p| > 1 the same of the shadow
/// s = -p / |p|^2, (1 - 1 / |p|^2, -2 p / |p|^2) / (1 + 1 / |p|^2)
/// = (|p|^2 - 1, -2 p) / (|p|^2 + 1): one reciprocal d = 1 / (1 + |p|^2)
/// for both, w = 1 - 2 d for |p| > 1 (exact to 0.5 ulp for huge p, where
/// (|p|^2 - 1) d is off by 3).
template <class T>
inline T mrp_to_quat_fast(T px, T py, T pz, T& w, T& x, T& y, T& z) noexcept {
  const T n2 = px * px + py * py + pz * pz;
  const bool big = n2 > T(1);
  const T d = T(1) / (T(1) + n2);
  const T f = (big ? T(-2) : T(2)) * d;
  w = (big ? T(1) - T(2) * d : (T(1) - n2) * d) + T(0);  // + 0: -0 -> +0, as quat_canonical
  x = f * px + T(0);
  y = f * py + T(0);
  z = f * pz + T(0);
  return ((n2 <= rod_hi<T>) & (w > T(0))) ? T(0) : T(1);
}

/// quat_to_gibbs for w != 0 (finite, well scaled): v / w, the same for -q.
template <class T>
inline T quat_to_gibbs_fast(T w, T x, T y, T z, T& gx, T& gy, T& gz) noexcept {
  const T n2 = (w * w + x * x) + (y * y + z * z);
  gx = x == T(0) ? T(0) : x / w;
  gy = y == T(0) ? T(0) : y / w;
  gz = z == T(0) ? T(0) : z / w;
  return ((std::abs(w) > T(0)) & (n2 >= rod_lo<T>) & (n2 <= rod_hi<T>)) ? T(0) : T(1);
}

/// gibbs_to_quat for |g|^2 <= rod_hi: (1, g) / sqrt(1 + |g|^2).
template <class T>
inline T gibbs_to_quat_fast(T gx, T gy, T gz, T& w, T& x, T& y, T& z) noexcept {
  const T n2 = gx * gx + gy * gy + gz * gz;
  const T s = T(1) / std::sqrt(T(1) + n2);
  w = s;
  x = s * gx;
  y = s * gy;
  z = s * gz;
  return n2 <= rod_hi<T> ? T(0) : T(1);
}
}  // namespace detail

/// MRP (shadow set |p| <= 1, scipy's choice) of the rotation of any non-zero
/// quaternion (normalised first). Precondition: q != 0 and well scaled.
template <class T>
inline Vec3<T> quat_to_mrp(const Quat<T>& q) noexcept {
  Vec3<T> p;
  if (detail::quat_to_mrp_fast(q.w(), q.x(), q.y(), q.z(), p[0], p[1], p[2]) == T(0)) return p;
  Quat<T> a = quat_normalize(q);
  if (a.w() < T(0)) a.coeffs() = -a.coeffs();
  const T d = T(1) + a.w();
  return Vec3<T>(a.x() / d, a.y() / d, a.z() / d);
}

/// Unit quaternion (canonical sign) of MRP p: (1 - |p|^2, 2 p) / (1 + |p|^2)
/// for |p| <= 1, and from the shadow -p / |p|^2 otherwise.
template <class T>
inline Quat<T> mrp_to_quat(const Vec3<T>& p) noexcept {
  T w, x, y, z;
  if (detail::mrp_to_quat_fast(p[0], p[1], p[2], w, x, y, z) == T(0)) return Quat<T>(w, x, y, z);
  const T n = detail::norm3(p);
  if (n <= T(1)) {
    const T n2 = p.squaredNorm();
    const T r = T(1) / (T(1) + n2);
    const T f = T(2) * r;
    return quat_canonical(Quat<T>((T(1) - n2) * r, f * p[0], f * p[1], f * p[2]));
  }
  if (n == std::numeric_limits<T>::infinity()) return Quat<T>(T(1), T(0), T(0), T(0));
  // shadow s = -p / n^2 = -(p / n) / n, |s| = 1 / n < 1
  const T inv = T(1) / n;
  const T s2 = inv * inv;
  const T r = T(1) / (T(1) + s2);
  // q = (1 - |s|^2, 2 s) / (1 + |s|^2); 2 s r = (p / n) (-2 r / n), finite for huge p
  const T g = -T(2) * r * inv;
  return quat_canonical(
      Quat<T>((T(1) - s2) * r, (p[0] * inv) * g, (p[1] * inv) * g, (p[2] * inv) * g));
}

/// MRP of a rotation matrix (through matrix_to_quat, canonical w >= 0).
template <class T>
inline Vec3<T> matrix_to_mrp(const Mat3<T>& m) noexcept {
  return quat_to_mrp(matrix_to_quat(m));
}

/// Rotation matrix of MRP p.
template <class T>
inline Mat3<T> mrp_to_matrix(const Vec3<T>& p) noexcept {
  return quat_to_matrix(mrp_to_quat(p));
}

/// Gibbs vector v / w of the rotation of any non-zero quaternion (scale
/// invariant, no normalisation needed); a half turn gives +-inf components
/// (see the file comment). Precondition: q != 0.
template <class T>
inline Vec3<T> quat_to_gibbs(const Quat<T>& q) noexcept {
  Vec3<T> f;
  if (detail::quat_to_gibbs_fast(q.w(), q.x(), q.y(), q.z(), f[0], f[1], f[2]) == T(0)) return f;
  const Quat<T> c = quat_canonical(q);
  const T w = c.w();
  Vec3<T> g;
  for (int k = 0; k < 3; ++k) {
    const T v = c.vec()[k];
    g[k] = v == T(0) ? T(0) : v / w;  // 0 / 0 at a half turn is 0, not NaN
  }
  return g;
}

/// Unit quaternion (w > 0, or w = 0 for infinite components) of Gibbs vector g.
template <class T>
inline Quat<T> gibbs_to_quat(const Vec3<T>& g) noexcept {
  {
    T w, x, y, z;
    if (detail::gibbs_to_quat_fast(g[0], g[1], g[2], w, x, y, z) == T(0))
      return Quat<T>(w, x, y, z);
  }
  constexpr T inf = std::numeric_limits<T>::infinity();
  const T n = detail::norm3(g);
  if (n == inf) {  // a half turn: the direction of the infinite components
    Vec3<T> u;
    for (int k = 0; k < 3; ++k) u[k] = std::abs(g[k]) == inf ? std::copysign(T(1), g[k]) : T(0);
    u /= detail::norm3(u);
    return quat_canonical(Quat<T>(T(0), u[0], u[1], u[2]));
  }
  if (n <= T(1)) {
    const T s = T(1) / std::sqrt(T(1) + g.squaredNorm());
    return Quat<T>(s, s * g[0], s * g[1], s * g[2]);
  }
  // large g: divide by |g| first so that nothing overflows
  const T inv = T(1) / n;
  const T s = T(1) / std::sqrt(inv * inv + T(1));  // |g| / sqrt(1 + |g|^2)
  return Quat<T>(inv * s, (g[0] * inv) * s, (g[1] * inv) * s, (g[2] * inv) * s);
}

/// Gibbs vector of a rotation matrix (through matrix_to_quat).
template <class T>
inline Vec3<T> matrix_to_gibbs(const Mat3<T>& m) noexcept {
  return quat_to_gibbs(matrix_to_quat(m));
}

/// Rotation matrix of Gibbs vector g.
template <class T>
inline Mat3<T> gibbs_to_matrix(const Vec3<T>& g) noexcept {
  return quat_to_matrix(gibbs_to_quat(g));
}

}  // namespace eigrot
