// eigrot/half_angle.hpp - cos(theta/2) and sin(theta/2)/theta from theta^2,
// the two numbers a rotation vector r (theta = |r|) needs for its quaternion
// (cos(theta/2), (sin(theta/2)/theta) r), without a square root, a division
// or an argument reduction: branch-free, so a loop over it vectorises.
//
// Both are entire functions of x = theta^2 / 4 = n2 / 4, and each is a
// polynomial of degree 9 on two pieces of [0, kMaxN2] (theta <= 4):
//  * x < x0/2, x0 = (pi/2)^2: their Taylor series in x, c = sum (-x)^k/(2k)!
//    and f = 1/2 sum (-x)^k/(2k+1)! (exactly 1 and 1/2 at x = 0);
//  * x >= x0/2, where the alternating series would lose c's relative
//    accuracy as c falls to 0 at theta = pi: their Taylor series in
//    d = x0 - x, c = d h(d) and f = g(d) (h(d) = cos(sqrt(x0 - d)) / d,
//    g(d) = sin(sqrt(x0 - d)) / (2 sqrt(x0 - d)); all coefficients
//    positive), with d computed in two parts: kX0Hi - x is exact there
//    (Sterbenz's lemma), then + kX0Lo. So c keeps its relative accuracy
//    through theta = pi: its sign is right, which decides the canonical sign
//    of a near half turn.
// One Horner chain per function serves both pieces (the coefficients chosen
// per element by a select). First omitted terms, relative: below 1e-17.
// tools/half_angle_coefficients.py derives the constants (mpmath) and
// evaluates this arithmetic in numpy: maximum relative error 1.42 eps for c
// and 1.09 eps for f (eps = 2^-52) relative to the exact values for the
// given n2. tests/cpp/test_half_angle.cpp measures the header against long
// double: at most 2.5 ulp for c and 1.9 ulp for f (ulps of the exact value),
// c's sign right next to theta = pi, exactly 1 and 1/2 at 0. (sqrt + the
// 1-ulp sincos + a division, the path beyond the range, has about the same
// errors.)
//
// Compared with sqrt + sincos: for the same n2 as accurate away from
// theta = pi and more accurate near it (there the rounding of sqrt(n2) moves
// cos(theta/2) by up to ~tan(theta/2) 1e-16 relative); the rounding of n2
// itself (from r's components) is carried either way.
//
// Outside [0, kMaxN2] (theta > 4, inf, NaN) the kernel says so and the
// callers use sqrt + sincos instead (eigrot/axis_angle.hpp, batch.hpp).
// Single and block evaluations run the same arithmetic in the same order, so
// they agree bit for bit (see the file comment of batch.hpp).
#pragma once

namespace eigrot::detail {

namespace half_angle_impl {

/// Largest n2 = theta^2 handled here (theta <= 4).
inline constexpr double kMaxN2 = 16.0;
/// x0 = (pi/2)^2 in two parts (kX0Hi + kX0Lo to ~1e-32).
inline constexpr double kX0Hi = 2.4674011002723395;
inline constexpr double kX0Lo = 1.5663238771849278e-16;
/// x below this: c from its series in x; at and above: from d = x0 - x,
/// where kX0Hi - x is exact (x >= kX0Hi / 2).
inline constexpr double kSplit = kX0Hi / 2;
/// 1 / (2k)!, k = 0..9: c = sum_k kC[k] (-x)^k.
inline constexpr double kC[10] = {1.0,
                                  0.5,
                                  0.041666666666666664,
                                  0.001388888888888889,
                                  2.48015873015873e-05,
                                  2.755731922398589e-07,
                                  2.08767569878681e-09,
                                  1.1470745597729725e-11,
                                  4.779477332387385e-14,
                                  1.5619206968586225e-16};
/// c = d sum_m kH[m] d^m, d = x0 - x (tools/half_angle_coefficients.py).
inline constexpr double kH[10] = {0.3183098861837907,
                                  0.03225153443319949,
                                  0.0011602715472401894,
                                  2.1586579361141086e-05,
                                  2.4609343500307713e-07,
                                  1.8975086413590033e-09,
                                  1.0560817112743302e-11,
                                  4.443670862395946e-14,
                                  1.4634290964462117e-16,
                                  3.8752169827667424e-19};
/// 1 / (2 (2k+1)!), k = 0..9: f = sum_k kF[k] (-x)^k.
inline constexpr double kF[10] = {0.5,
                                  0.08333333333333333,
                                  0.004166666666666667,
                                  9.92063492063492e-05,
                                  1.3778659611992946e-06,
                                  1.252605419272086e-08,
                                  8.029521918410807e-11,
                                  3.823581865909908e-13,
                                  1.4057286271727603e-15,
                                  4.110317623312165e-18};
/// f = sum_m kG[m] d^m (tools/half_angle_coefficients.py).
inline constexpr double kG[10] = {0.3183098861837907,
                                  0.06450306886639898,
                                  0.0034808146417205682,
                                  8.634631744456434e-05,
                                  1.2304671750153857e-06,
                                  1.138505184815402e-08,
                                  7.392571978920311e-11,
                                  3.5549366899167566e-13,
                                  1.3170861868015904e-15,
                                  3.875216982766743e-18};

}  // namespace half_angle_impl

/// c = cos(theta/2) and f = sin(theta/2)/theta (1/2 at theta = 0) for
/// n2 = theta^2 >= 0. Returns 0, or 1 where n2 is not in [0, kMaxN2] (NaN
/// included; c and f are then meaningless and the caller must not use them).
/// Branch-free: selects only (no arithmetic under a condition, which GCC
/// would not if-convert under -ftrapping-math).
inline double half_angle(double n2, double& c, double& f) noexcept {
  using namespace half_angle_impl;
  const double x = 0.25 * n2;
  const bool lo = x < kSplit;
  const double d = (kX0Hi - x) + kX0Lo;
  const double z = lo ? -x : d;
  double t = lo ? kC[9] : kH[9];
  for (int k = 8; k >= 0; --k) t = t * z + (lo ? kC[k] : kH[k]);
  const double dt = d * t;
  c = lo ? t : dt;
  double p = lo ? kF[9] : kG[9];
  for (int k = 8; k >= 0; --k) p = p * z + (lo ? kF[k] : kG[k]);
  f = p;
  return n2 <= kMaxN2 ? 0.0 : 1.0;
}

}  // namespace eigrot::detail
