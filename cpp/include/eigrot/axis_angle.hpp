// eigrot/axis_angle.hpp - axis-angle and rotation vectors.
//
// Euler's rotation theorem: every rotation is a single rotation by an angle
// theta about a unit axis u. The rotation vector is r = theta u.
// Outputs are canonical: theta in [0, pi]; at theta = 0 the axis is [1, 0, 0];
// at theta = pi the axis is the one whose quaternion is canonical (first
// non-zero component positive).
#pragma once

#include <cmath>
#include <limits>

#include "detail/atan2.hpp"
#include "detail/half_angle.hpp"
#include "detail/sincos.hpp"
#include "quaternion.hpp"

// Marks the single-rotation API (tests/cpp/CMakeLists.txt: no header of
// eigrot/detail/ may pull it in).
#define EIGROT_SINGLE_LAYER 1

namespace eigrot {

namespace detail {
/// |r| without overflow or underflow for any finite r (1e300 and 1e-300
/// included): outside the range where r.squaredNorm() is safe, r is scaled by
/// a power of two (exact) before the norm and the norm scaled back, so a
/// vector with one non-zero component gets exactly that component's magnitude.
/// Range of |r|^2 in which sqrt(x^2 + y^2 + z^2) is safe as written.
template <class T>
inline constexpr T safe_norm_lo = std::numeric_limits<T>::min() / std::numeric_limits<T>::epsilon();
template <class T>
inline constexpr T safe_norm_hi = std::numeric_limits<T>::max() / T(8);
/// x^2 + y^2 + z^2 in the order the batch kernels use too.
template <class T>
inline T squared_norm3(T x, T y, T z) noexcept {
  return (x * x + y * y) + z * z;
}
template <class T>
inline T safe_norm(const Vec3<T>& r) noexcept {
  const T n2 = squared_norm3(r[0], r[1], r[2]);
  if (n2 >= safe_norm_lo<T> && n2 <= safe_norm_hi<T>) return std::sqrt(n2);  // the common case
  const T m = r.cwiseAbs().maxCoeff();
  if (!(m > T(0)) || !(m <= std::numeric_limits<T>::max())) return std::sqrt(n2);  // 0, inf, NaN
  const int e = std::ilogb(m);
  const Vec3<T> s(std::scalbn(r[0], -e), std::scalbn(r[1], -e), std::scalbn(r[2], -e));
  return std::scalbn(s.norm(), e);
}

// The closed forms of the conversions below from c = cos(theta/2) and
// s = sin(theta/2), shared by the single-rotation functions and the batch
// kernels, which compute the half-angle functions of a whole block at once.

/// c = cos(t/2) and s = sin(t/2) of an angle t by half_angle of t^2 (no
/// argument reduction; s = t sin(|t|/2)/|t|); returns 1 where that does not
/// apply (|t| > 4, inf, NaN, a half turn to 64 ulps; c and s are then
/// meaningless), else 0. Branch-free, for the batch kernels. Near a half
/// turn (beyond those 64 ulps) c carries the rounding of t^2: ~1e-16
/// absolute, not relative to the tiny c as sincos of t/2 would be; its sign,
/// which picks the canonical quaternion, is right.
template <class T>
inline T half_angle_of(T t, T& c, T& s) noexcept {
  T f;
  const T out = half_angle(t * t, c, f);
  s = f * t;
  return out;
}
/// c = cos(t/2), s = sin(t/2): half_angle_of, else sincos(t/2).
template <class T>
inline void half_angle_cs(T t, T& c, T& s) noexcept {
  if (half_angle_of(t, c, s) != T(0)) sincos(T(0.5) * t, s, c);
}
/// (s / |axis|) a for one component a of an axis with n2 = |axis|^2.
/// For an axis that is unit to within 2^-20 (the common case: unit axes
/// rounded to the working precision), with p = s a and h = (n2 - 1) / 2
/// (exact there, Sterbenz), 1 / sqrt(n2) = 1 - h + 3/2 h^2 - ... gives
/// p - p (h - 3/2 h^2): one rounding of p and one of the subtraction of a
/// correction below 1e-6 p (none at all for n2 == 1, the result is then s a
/// as Eigen's AngleAxis computes it), against three roundings (sqrt,
/// division, product) of s / sqrt(n2) times a. The dropped 5/2 h^3 is below
/// 2^-61. Otherwise (s / sqrt(n2)) a. Branch-free (a select).
template <class T>
inline T axis_scaled(T a, T s, T n2) noexcept {
  const T h = T(0.5) * (n2 - T(1));
  const T p = s * a;
  const T near = p - p * (h - T(1.5) * (h * h));
  const T far = (s / std::sqrt(n2)) * a;
  return std::abs(h) < T(0x1p-20) ? near : far;
}
/// The quaternion (c, (s / |axis|) axis), not canonicalised (axis_scaled).
/// Precondition: axis != 0 (and |axis|^2 does not overflow).
template <class T>
inline Quat<T> axis_angle_quat_cs(const Vec3<T>& axis, T c, T s) noexcept {
  const T n2 = squared_norm3(axis[0], axis[1], axis[2]);
  return Quat<T>(c, axis_scaled(axis[0], s, n2), axis_scaled(axis[1], s, n2),
                 axis_scaled(axis[2], s, n2));
}
/// The quaternion (c, (s / theta) r) of rotvec_to_quat / _matrix, theta = |r|
/// (safe_norm); at theta = 0 the factor is its limit 1/2. Not canonicalised.
/// The path for |r|^2 beyond half_angle's range (and inf / NaN).
template <class T>
inline Quat<T> rotvec_quat_cs(const Vec3<T>& r, T theta, T c, T s) noexcept {
  const T f = theta > T(0) ? s / theta : T(0.5);
  return Quat<T>(c, f * r[0], f * r[1], f * r[2]);
}
/// The quaternion (cos(theta/2), (sin(theta/2)/theta) r) of a rotation
/// vector, theta = |r|, not canonicalised: from n2 = |r|^2 by half_angle
/// (no sqrt, no division; in T arithmetic) where it applies (theta <= 4),
/// else by safe_norm, sincos and a division.
template <class T>
inline Quat<T> rotvec_quat(const Vec3<T>& r) noexcept {
  T c = 0, f = 0;
  if (half_angle(squared_norm3(r[0], r[1], r[2]), c, f) == T(0))
    return Quat<T>(c, f * r[0], f * r[1], f * r[2]);
  const T theta = safe_norm(r);
  T s, cs;
  sincos(T(0.5) * theta, s, cs);
  return rotvec_quat_cs(r, theta, cs, s);
}
}  // namespace detail

/// Rotation matrix of a rotation by `angle` about `axis` (normalised here).
///
/// The closed form that M_u^T R_x(theta) M_u (change to a frame whose x is u,
/// rotate about x, change back) simplifies to is Rodrigues' formula
///   M = I + sin(theta) [u]_x + (1 - cos(theta)) [u]_x^2.
/// It is evaluated in half angles, sin(theta) = 2 s c and 1 - cos(theta) = 2 s^2
/// with (c, s) = (cos, sin)(theta/2), which is exactly quat_to_matrix of the
/// quaternion (c, s u): c and s from theta^2 (eigrot/detail/half_angle.hpp, for
/// |theta| <= 4; else one sincos), no cancellation in
/// 1 - cos for small theta, and every entry within a few 1e-16 of the exact
/// value.
/// Precondition: axis != 0 (for a zero axis with angle 0 the batch kernel
/// returns the identity; with a non-zero angle it reports an error).
/// float: computed in double and rounded once (detail::work_t), as the batch
/// kernel.
template <class T>
inline Mat3<T> axis_angle_to_matrix(const Vec3<T>& axis, T angle) noexcept {
  if constexpr (!std::is_same_v<detail::work_t<T>, T>) {
    using W = detail::work_t<T>;
    return axis_angle_to_matrix(Vec3<W>(axis.template cast<W>()), W(angle)).template cast<T>();
  }
  T c, s;
  detail::sincos(T(0.5) * angle, s, c);
  return quat_to_matrix(detail::axis_angle_quat_cs(axis, c, s));
}

/// Quaternion of a rotation by `angle` about `axis` (normalised here):
/// s = cos(theta/2), v = sin(theta/2) u, canonical sign. Precondition: axis != 0.
/// The half-angle sine and cosine are eigrot/detail/sincos.hpp's (below
/// 1 ulp, the angle halved exactly), and the axis is normalised by
/// detail::axis_scaled: max error 2.4e-16 where the half-angle polynomials
/// of t^2 (used for rotation vectors, whose norm is a square root anyway)
/// and s / sqrt(|u|^2) gave 4.3e-16.
/// float: computed in double and rounded once (detail::rounded_quat).
template <class T>
inline Quat<T> axis_angle_to_quat(const Vec3<T>& axis, T angle) noexcept {
  if constexpr (!std::is_same_v<detail::work_t<T>, T>) {
    using W = detail::work_t<T>;
    return detail::rounded_quat<T>(axis_angle_to_quat(Vec3<W>(axis.template cast<W>()), W(angle)));
  }
  T c, s;
  detail::sincos(T(0.5) * angle, s, c);
  return quat_canonical(detail::axis_angle_quat_cs(axis, c, s));
}

namespace detail {
// quat_to_axis_angle in the steps before and after its atan2, shared with the
// batch kernels, which do the atan2 of a whole block at once
// (eigrot/detail/atan2.hpp, the same atan2 as here, so the same results).

/// The canonical q's vector part v, its norm nv = |v| and its scalar part
/// w >= 0 (so theta in [0, pi]). |v| is sqrt((x^2 + y^2) + z^2), summed in
/// that order (written out: Eigen's squaredNorm sums a 3-vector of floats in
/// another order than one of doubles, and the blocked kernels must repeat
/// it), in the range where that neither underflows nor overflows, else
/// safe_norm (|v| ~ 1e-160 must not underflow).
template <class T>
inline void quat_axis_parts(const Quat<T>& q_in, Vec3<T>& v, T& nv, T& w) noexcept {
  constexpr T lo = std::numeric_limits<T>::min() / std::numeric_limits<T>::epsilon();
  constexpr T hi = std::numeric_limits<T>::max() / T(8);
  const Quat<T> q = quat_canonical(q_in);
  v = q.vec();
  const T n2 = (v[0] * v[0] + v[1] * v[1]) + v[2] * v[2];
  nv = (n2 >= lo && n2 <= hi) ? std::sqrt(n2) : safe_norm(v);
  w = q.w();
}
/// Axis and angle from quat_axis_parts and a = atan2(nv, w).
template <class T>
inline void quat_axis_finish(const Vec3<T>& v, T nv, T w, T a, Vec3<T>& axis, T& angle) noexcept {
  if (!(std::isfinite(w) && std::isfinite(nv))) {
    // NaN or infinite input: NaN out, as every other conversion gives a
    // non-finite result for it (an infinite scalar part with v = 0 gave the
    // identity, an infinite vector part the axis inf / inf = NaN with angle pi)
    axis = Vec3<T>::Constant(nan_v<T>);
    angle = nan_v<T>;
  } else if (nv > T(0)) {
    axis = v / nv;
    angle = T(2) * a;
  } else if (nv == T(0)) {
    axis = Vec3<T>(T(1), T(0), T(0));
    angle = T(0);
  } else {  // NaN in, NaN out
    axis = Vec3<T>::Constant(nan_v<T>);
    angle = nan_v<T>;
  }
}
/// The rotation vector theta u of an axis and angle from quat_to_axis_angle.
template <class T>
inline Vec3<T> rotvec_of(const Vec3<T>& axis, T angle) noexcept {
  if (angle == T(0)) return Vec3<T>::Zero();
  return angle * axis;
}
}  // namespace detail

/// Axis and angle of a quaternion (any q != 0): theta = 2 atan2(|v|, |s|) in
/// [0, pi], accurate at every angle (no acos of a value near 1). The atan2 is
/// eigrot/detail/atan2.hpp's atan2_accurate (the reduced argument's rounding
/// carried: measured within 0.85 ulp, 0.5 for small angles), as in the batch
/// kernels.
/// float: computed in double and rounded once (detail::work_t; the batch
/// kernels alike): within ~1 ulp of float where float arithmetic gave 2-3.
template <class T>
inline void quat_to_axis_angle(const Quat<T>& q_in, Vec3<T>& axis, T& angle) noexcept {
  if constexpr (!std::is_same_v<detail::work_t<T>, T>) {
    using W = detail::work_t<T>;
    Vec3<W> u;
    W t;
    quat_to_axis_angle(Quat<W>(q_in.template cast<W>()), u, t);
    axis = u.template cast<T>();
    angle = static_cast<T>(t);
    return;
  }
  Vec3<T> v;
  T nv, w;
  detail::quat_axis_parts(q_in, v, nv, w);
  detail::quat_axis_finish(v, nv, w, detail::atan2_accurate(nv, w), axis, angle);
}

/// Axis and angle of a rotation matrix, through Shepperd's quaternion: the
/// angle is 2 atan2(|v|, s), accurate near 0 (where acos((tr-1)/2) loses
/// half the digits) and near pi (where the antisymmetric part vanishes).
/// float: computed in double throughout (the quaternion in between too) and
/// rounded once.
template <class T>
inline void matrix_to_axis_angle(const Mat3<T>& m, Vec3<T>& axis, T& angle) noexcept {
  using W = detail::work_t<T>;
  Vec3<W> u;
  W t;
  quat_to_axis_angle(detail::matrix_to_quat_work(m), u, t);
  axis = u.template cast<T>();
  angle = static_cast<T>(t);
}

/// Rotation vector theta u of a quaternion (any q != 0), theta in [0, pi].
/// float: computed in double (the product too) and rounded once.
template <class T>
inline Vec3<T> quat_to_rotvec(const Quat<T>& q) noexcept {
  if constexpr (!std::is_same_v<detail::work_t<T>, T>) {
    using W = detail::work_t<T>;
    return quat_to_rotvec(Quat<W>(q.template cast<W>())).template cast<T>();
  }
  Vec3<T> axis;
  T angle;
  quat_to_axis_angle(q, axis, angle);
  return detail::rotvec_of(axis, angle);
}

/// Rotation vector of a rotation matrix, theta in [0, pi].
/// float: computed in double throughout and rounded once.
template <class T>
inline Vec3<T> matrix_to_rotvec(const Mat3<T>& m) noexcept {
  return quat_to_rotvec(detail::matrix_to_quat_work(m)).template cast<T>();
}


/// Quaternion of a rotation vector r = theta u: s = cos(theta/2),
/// v = (sin(theta/2)/theta) r; at theta = 0 the factor is its limit 1/2.
/// Canonical sign. (Computed from |r|^2 without a square root for
/// theta <= 4: eigrot/detail/half_angle.hpp.)
template <class T>
inline Quat<T> rotvec_to_quat(const Vec3<T>& r) noexcept {
  return quat_canonical(detail::rotvec_quat(r));
}

/// Rotation matrix of a rotation vector (identity for r = 0): the matrix of
/// rotvec_to_quat(r), see axis_angle_to_matrix for why the half-angle form.
/// float: computed in double and rounded once (rotvec_to_quat, memory-bound
/// in its batch form, keeps float arithmetic).
template <class T>
inline Mat3<T> rotvec_to_matrix(const Vec3<T>& r) noexcept {
  using W = detail::work_t<T>;
  return quat_to_matrix(detail::rotvec_quat(Vec3<W>(r.template cast<W>()))).template cast<T>();
}

}  // namespace eigrot
