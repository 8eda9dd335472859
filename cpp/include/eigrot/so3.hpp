// eigrot/so3.hpp - the Lie algebra so(3): hat, vee, and the left and right
// Jacobians of the exponential map and their inverses.
//
// Conventions (J. Sola, J. Deray, D. Atchuthan, "A micro Lie theory for state
// estimation in robotics", arXiv:1812.01537, 2018-2021; manif uses the same):
//  * Exp(r) = rotvec_to_matrix(r), the rotation by |r| about r / |r|;
//  * [v]_x = so3_hat(v) is the skew matrix with [v]_x w = v x w;
//  * right Jacobian: Exp(r + d) = Exp(r) Exp(J_r(r) d) + O(|d|^2)
//    (the perturbation acts on the right, in the body frame);
//  * left Jacobian:  Exp(r + d) = Exp(J_l(r) d) Exp(r) + O(|d|^2)
//    (on the left, in the space frame);
//  * J_l(r) = J_r(-r) = J_r(r)^T = Exp(r) J_r(r);
//  * the inverses: Log(Exp(r) Exp(d)) = r + J_r^-1(r) d + O(|d|^2), and
//    Log(Exp(d) Exp(r)) = r + J_l^-1(r) d + O(|d|^2) (Sola eqs. 143-146).
//
// Closed forms, with t = |r|, K = [r]_x (Sola eqs. 143-146; Chirikjian,
// "Stochastic Models, Information Theory, and Lie Groups", vol. 2, 2011):
//   J_r    = I - (1 - cos t)/t^2 K + (t - sin t)/t^3 K^2
//   J_l    = I + (1 - cos t)/t^2 K + (t - sin t)/t^3 K^2
//   J_r^-1 = I + K/2 + (1/t^2 - (1 + cos t)/(2 t sin t)) K^2
//   J_l^-1 = I - K/2 + (1/t^2 - (1 + cos t)/(2 t sin t)) K^2
// Evaluated as I + A [w]_x + B [w]_x^2 with w = r up to t = 1e50 and w = r / t
// beyond (so that nothing overflows for huge r: [r]_x^2 ~ t^2), with
//   (1 - cos t)/t^2 = (sin(t/2)/(t/2))^2 / 2  (no cancellation at any t),
//   (t - sin t)/t^3 = sum_k (-1)^k t^2k/(2k+3)!          (t < 1, 10 terms)
//                   = (t - 2 sin(t/2) cos(t/2)) / t^3    (t >= 1: one sincos)
//   (1/t^2 - (1 + cos t)/(2 t sin t)) = (1 - (t/2) cot(t/2))/t^2
//                   = sum_n |B_2n| t^(2n-2)/(2n)!         (t < 1, 12 terms)
// (B_2n the Bernoulli numbers; the series of x cot x), which leave no 0/0 at
// t = 0 and keep every coefficient to a few ulps for all t: the direct forms
// are used only from t = 1 on, where their cancellation costs at most a
// factor 6 (12 for the inverse). [w]_x^2 = w w^T - |w|^2 I is written with
// diagonal -(w_j^2 + w_k^2) (no cancellation either).
//
// At t = 2 pi k (k >= 1) Exp(r) = I and J_r, J_l are singular (det J_r =
// (sin(t/2)/(t/2))^2 = 0): the inverses do not exist there. Their entries
// grow like 1/|t - 2 pi k|; in floating point sin(t/2) is never exactly 0 for
// t > 0, so the result is finite but huge (about 1e16 for the double nearest
// 2 pi), not NaN: test |r| against 2 pi before using them. Rotation vectors
// from matrix_to_rotvec have |r| <= pi, where all four are well conditioned
// (|J_r^-1| <= pi/2 / sin(pi/2) = 1.571 ... on the perpendicular plane).
//
// float: the coefficients are computed in double and rounded (the inverses'
// closed form near 2 pi amplifies the rounding of t by t / |2 pi - t|).
#pragma once

// Marks the single-rotation API (tests/cpp/CMakeLists.txt: no header of
// eigrot/detail/ may pull it in).
#define EIGROT_SINGLE_LAYER 1

#include <cmath>
#include <type_traits>

#include "axis_angle.hpp"
#include "detail/sincos.hpp"
#include "types.hpp"

namespace eigrot {

/// The skew-symmetric matrix [v]_x with [v]_x w = v x w:
///   [[0, -v2, v1], [v2, 0, -v0], [-v1, v0, 0]].
template <class T>
inline Mat3<T> so3_hat(const Vec3<T>& v) noexcept {
  Mat3<T> m;
  m << T(0), -v[2], v[1], v[2], T(0), -v[0], -v[1], v[0], T(0);
  return m;
}

/// The vector of the antisymmetric part of S: vee((S - S^T) / 2), i.e.
/// [(S21 - S12)/2, (S02 - S20)/2, (S10 - S01)/2]. so3_vee(so3_hat(v)) == v
/// exactly; for any S it is the v whose [v]_x is nearest to S (Frobenius).
/// A NaN anywhere in S (the diagonal included) gives NaN.
template <class T>
inline Vec3<T> so3_vee(const Mat3<T>& s) noexcept {
  if (s.hasNaN()) return Vec3<T>::Constant(nan_v<T>);
  const T h = T(0.5);
  return Vec3<T>(h * (s(2, 1) - s(1, 2)), h * (s(0, 2) - s(2, 0)), h * (s(1, 0) - s(0, 1)));
}

/// Which of the four Jacobians (so3_jacobian).
enum class So3Jacobian { right, left, right_inverse, left_inverse };

namespace detail {

/// (t - sin t) / t^3 for 0 <= t < 1: its Taylor series, 10 terms (the next
/// is below 1e-20 relative).
template <class T>
inline T so3_b_series(T t2) noexcept {
  T b = T(-1.9572941063391263e-20);
  b = b * t2 + T(8.22063524662433e-18);
  b = b * t2 + T(-2.8114572543455206e-15);
  b = b * t2 + T(7.647163731819816e-13);
  b = b * t2 + T(-1.6059043836821613e-10);
  b = b * t2 + T(2.505210838544172e-08);
  b = b * t2 + T(-2.7557319223985893e-06);
  b = b * t2 + T(0.0001984126984126984);
  b = b * t2 + T(-0.008333333333333333);
  b = b * t2 + T(1.0 / 6.0);
  return b;
}

/// (1 - (t/2) cot(t/2)) / t^2 for 0 <= t < 1: sum_n |B_2n| t^(2n-2)/(2n)!,
/// 12 terms (the next is below 1e-20 relative).
template <class T>
inline T so3_c_series(T t2) noexcept {
  T c = T(1.3954464685812522e-19);
  c = c * t2 + T(5.5090028283602295e-18);
  c = c * t2 + T(2.174868698558062e-16);
  c = c * t2 + T(8.586062056277845e-15);
  c = c * t2 + T(3.3896802963225827e-13);
  c = c * t2 + T(1.3382536530684679e-11);
  c = c * t2 + T(5.284190138687493e-10);
  c = c * t2 + T(2.08767569878681e-08);
  c = c * t2 + T(8.267195767195768e-07);
  c = c * t2 + T(3.306878306878307e-05);
  c = c * t2 + T(0.001388888888888889);
  c = c * t2 + T(1.0 / 12.0);
  return c;
}

/// I + a [w]_x + b [w]_x^2.
template <class T>
inline Mat3<T> so3_compose(const Vec3<T>& w, T a, T b) noexcept {
  const T x = w[0], y = w[1], z = w[2];
  const T xx = x * x, yy = y * y, zz = z * z;
  const T xy = b * (x * y), xz = b * (x * z), yz = b * (y * z);
  const T ax = a * x, ay = a * y, az = a * z;
  Mat3<T> m;
  m << T(1) - b * (yy + zz), xy - az, xz + ay,  //
      xy + az, T(1) - b * (xx + zz), yz - ax,   //
      xz - ay, yz + ax, T(1) - b * (xx + yy);
  return m;
}

/// Up to this t^2 the Jacobians are composed from [r]_x itself (w = r, both
/// branches below); beyond it (and for inf and NaN) from [r / t]_x, so that
/// nothing overflows or underflows: [r]_x^2 ~ t^2 and B ~ 1 / t^2.
template <class W>
inline constexpr W so3_direct_max = W(1e100);

/// The Jacobian `which` of a rotation vector, in working precision W.
template <class W>
inline Mat3<W> so3_jacobian_w(const Vec3<W>& r, So3Jacobian which) noexcept {
  const W t = safe_norm(r);
  const bool inverse = which == So3Jacobian::right_inverse || which == So3Jacobian::left_inverse;
  const W sign = (which == So3Jacobian::right || which == So3Jacobian::left_inverse) ? W(-1) : W(1);
  const W t2 = t * t;
  if (t < W(1) || t2 <= so3_direct_max<W>) {  // w = r (the batch kernel's arithmetic)
    const W h = W(0.5) * t;
    if (inverse) {
      if (t < W(1)) return so3_compose(r, sign * W(0.5), so3_c_series(t2));
      W s, c;
      sincos(h, s, c);
      return so3_compose(r, sign * W(0.5), (W(1) - h * c / s) / t2);
    }
    W s, c;
    sincos(h, s, c);
    const W sh = h > W(0) ? s / h : W(1);  // sin(t/2) / (t/2)
    // (t - sin t) / t^3 with sin t = 2 sin(t/2) cos(t/2): one sincos for both
    const W b = t < W(1) ? so3_b_series(t2) : (t - W(2) * s * c) / (t * t2);
    return so3_compose(r, sign * (W(0.5) * (sh * sh)), b);
  }
  // huge t (and inf, NaN): w = r / t; [r]_x = t [w]_x, [r]_x^2 = t^2 [w]_x^2
  const Vec3<W> u = r / t;
  if (inverse) {
    const W h = W(0.5) * t;
    W s, c;
    sincos(h, s, c);
    return so3_compose(u, sign * h, W(1) - h * c / s);
  }
  W s, c;
  sincos(t, s, c);
  W sh, ch;
  sincos(W(0.5) * t, sh, ch);
  // (1 - cos t) / t = 2 sin^2(t/2) / t;  1 - sin t / t
  return so3_compose(u, sign * (W(2) * sh * sh / t), W(1) - s / t);
}

}  // namespace detail

/// The Jacobian `which` of the exponential map at the rotation vector r (see
/// the file comment for conventions, formulas and the behaviour at 2 pi k).
template <class T>
inline Mat3<T> so3_jacobian(const Vec3<T>& r, So3Jacobian which) noexcept {
  using W = detail::work_t<T>;
  return detail::so3_jacobian_w<W>(r.template cast<W>(), which).template cast<T>();
}

/// Right Jacobian J_r(r): Exp(r + d) = Exp(r) Exp(J_r(r) d) to first order in d.
///   J_r = I - (1 - cos t)/t^2 [r]_x + (t - sin t)/t^3 [r]_x^2,  t = |r|.
template <class T>
inline Mat3<T> so3_right_jacobian(const Vec3<T>& r) noexcept {
  return so3_jacobian(r, So3Jacobian::right);
}

/// Left Jacobian J_l(r) = J_r(-r): Exp(r + d) = Exp(J_l(r) d) Exp(r) to first order.
template <class T>
inline Mat3<T> so3_left_jacobian(const Vec3<T>& r) noexcept {
  return so3_jacobian(r, So3Jacobian::left);
}

/// Inverse right Jacobian: Log(Exp(r) Exp(d)) = r + J_r^-1(r) d to first order
///   J_r^-1 = I + [r]_x / 2 + (1/t^2 - (1 + cos t)/(2 t sin t)) [r]_x^2.
/// Singular at |r| = 2 pi k, k >= 1 (see the file comment).
template <class T>
inline Mat3<T> so3_right_jacobian_inverse(const Vec3<T>& r) noexcept {
  return so3_jacobian(r, So3Jacobian::right_inverse);
}

/// Inverse left Jacobian: Log(Exp(d) Exp(r)) = r + J_l^-1(r) d to first order;
/// J_l^-1(r) = J_r^-1(-r). Singular at |r| = 2 pi k, k >= 1.
template <class T>
inline Mat3<T> so3_left_jacobian_inverse(const Vec3<T>& r) noexcept {
  return so3_jacobian(r, So3Jacobian::left_inverse);
}

}  // namespace eigrot
