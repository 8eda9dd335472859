// eigrot/detail/half_angle.hpp - cos(theta/2) and sin(theta/2)/theta from theta^2,
// the two numbers a rotation vector r (theta = |r|) needs for its quaternion
// (cos(theta/2), (sin(theta/2)/theta) r), without a square root, a division
// or an argument reduction: branch-free, so a loop over it vectorises.
//
// Both are entire functions of x = theta^2 / 4 = n2 / 4, and each is a
// polynomial on two pieces of [0, kMaxN2] (theta <= 4), of degree 9 in
// double and 5 in float (computed in float: 8 lanes per AVX2 vector):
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
// per element by a select). First omitted terms: below 4e-18 relative in
// double, 2e-8 (0.14 float eps) in float.
// tools/half_angle_coefficients.py derives the constants (mpmath) and
// evaluates this arithmetic in numpy: maximum relative error 1.42 eps for c
// and 1.09 eps for f in double, 1.48 and 0.92 float eps in float, relative to
// the exact values for the given n2. tests/cpp/test_half_angle.cpp measures
// the header against long double: at most 2.5 ulp for c and 1.9 ulp for f
// (ulps of the exact value; float: 2.5 and 1.5), c's sign right next to
// theta = pi, exactly 1 and 1/2 at 0.
//
// Compared with sqrt + the 1-ulp sincos + a division (the path beyond the
// range, where float is computed in double): for the same n2 about as
// accurate away from theta = pi in double (float: ~2 ulp instead of ~1) and
// more accurate near it (there the rounding of sqrt(n2) moves cos(theta/2)
// by up to ~tan(theta/2) eps relative); the rounding of n2 itself (from r's
// components) is carried either way.
//
// Outside [0, kMaxN2] (theta > 4, inf, NaN) and within 64 ulps of a half
// turn (where the rounding of n2 would cost the tiny c its relative
// accuracy) the kernel says so and the callers use sqrt + sincos instead
// (eigrot/axis_angle.hpp, batch.hpp).
// Single and block evaluations run the same arithmetic in the same order, so
// they agree bit for bit (see the file comment of batch.hpp).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

namespace eigrot::detail {

namespace half_angle_impl {

/// Largest n2 = theta^2 handled here (theta <= 4).
inline constexpr double kMaxN2 = 16.0;
/// |x - x0| below which (x = n2 / 4: within 64 ulps of a half turn) the
/// callers use sqrt + sincos instead: there c is tiny and carries the
/// rounding of n2 (~1e-16 absolute), while sincos, which reduces theta
/// itself, gives it to full relative accuracy (cos(T(pi)/2) exactly for the
/// half turns about the axes).
template <class T>
inline constexpr T kHalfTurnGap = T(64) * std::numeric_limits<T>::epsilon() * T(2.4674011);

/// The constants for T (tools/half_angle_coefficients.py prints the double
/// ones; float's are derived from them below):
/// x0 = (pi/2)^2 in two parts (kX0Hi + kX0Lo); the split (x below it: the
/// series in x; at and above: in d = x0 - x, where kX0Hi - x is exact);
/// the coefficients, lowest degree first, of c = sum kC[k] (-x)^k
/// (kC[k] = 1/(2k)!), c = d sum kH[m] d^m, f = sum kF[k] (-x)^k
/// (kF[k] = 1/(2 (2k+1)!)) and f = sum kG[m] d^m.
template <class T>
struct Constants;
template <>
struct Constants<double> {
  // degree 9: first omitted terms below 4e-18 relative
  static constexpr std::size_t kDegree = 9;
  static constexpr double kX0Hi = 2.4674011002723395;
  static constexpr double kX0Lo = 1.5663238771849278e-16;
  static constexpr double kSplit = kX0Hi / 2;
  static constexpr double kC[10] = {1.0,
                                    0.5,
                                    0.041666666666666664,
                                    0.001388888888888889,
                                    2.48015873015873e-05,
                                    2.755731922398589e-07,
                                    2.08767569878681e-09,
                                    1.1470745597729725e-11,
                                    4.779477332387385e-14,
                                    1.5619206968586225e-16};
  static constexpr double kH[10] = {0.3183098861837907,
                                    0.03225153443319949,
                                    0.0011602715472401894,
                                    2.1586579361141086e-05,
                                    2.4609343500307713e-07,
                                    1.8975086413590033e-09,
                                    1.0560817112743302e-11,
                                    4.443670862395946e-14,
                                    1.4634290964462117e-16,
                                    3.8752169827667424e-19};
  static constexpr double kF[10] = {0.5,
                                    0.08333333333333333,
                                    0.004166666666666667,
                                    9.92063492063492e-05,
                                    1.3778659611992946e-06,
                                    1.252605419272086e-08,
                                    8.029521918410807e-11,
                                    3.823581865909908e-13,
                                    1.4057286271727603e-15,
                                    4.110317623312165e-18};
  static constexpr double kG[10] = {0.3183098861837907,
                                    0.06450306886639898,
                                    0.0034808146417205682,
                                    8.634631744456434e-05,
                                    1.2304671750153857e-06,
                                    1.138505184815402e-08,
                                    7.392571978920311e-11,
                                    3.5549366899167566e-13,
                                    1.3170861868015904e-15,
                                    3.875216982766743e-18};
};
/// The first N of double coefficients, rounded to float (at compile time).
template <std::size_t N, std::size_t M>
constexpr std::array<float, N> rounded(const double (&a)[M]) noexcept {
  static_assert(N <= M, "fewer coefficients than asked for");
  std::array<float, N> r{};
  for (std::size_t k = 0; k < N; ++k) r[k] = static_cast<float>(a[k]);
  return r;
}
template <>
struct Constants<float> {
  // degree 5: first omitted terms below 2e-8 relative (0.14 float eps); the
  // same series, so the first six double coefficients rounded to float
  // (which tools/half_angle_coefficients.py finds equal to the exact values
  // rounded to float), and x0 split again for float
  using D = Constants<double>;
  static constexpr std::size_t kDegree = 5;
  static constexpr float kX0Hi = static_cast<float>(D::kX0Hi);
  static constexpr float kX0Lo = static_cast<float>((D::kX0Hi - double(kX0Hi)) + D::kX0Lo);
  static constexpr float kSplit = kX0Hi / 2;
  static constexpr std::array<float, kDegree + 1> kC = rounded<kDegree + 1>(D::kC);
  static constexpr std::array<float, kDegree + 1> kH = rounded<kDegree + 1>(D::kH);
  static constexpr std::array<float, kDegree + 1> kF = rounded<kDegree + 1>(D::kF);
  static constexpr std::array<float, kDegree + 1> kG = rounded<kDegree + 1>(D::kG);
};

}  // namespace half_angle_impl

/// c = cos(theta/2) and f = sin(theta/2)/theta (1/2 at theta = 0) for
/// n2 = theta^2 >= 0, in T (float or double) arithmetic. Returns 0, or 1
/// where n2 is not in [0, kMaxN2] (NaN included) or within kHalfTurnGap of
/// a half turn (c and f are then meaningless and the caller must use sqrt +
/// sincos). Branch-free: selects only
/// (no arithmetic under a condition, which GCC would not if-convert under
/// -ftrapping-math).
template <class T>
inline T half_angle(T n2, T& c, T& f) noexcept {
  using K = half_angle_impl::Constants<T>;
  const T x = T(0.25) * n2;
  const bool lo = x < K::kSplit;
  const T d = (K::kX0Hi - x) + K::kX0Lo;
  const T z = lo ? -x : d;
  T t = lo ? K::kC[K::kDegree] : K::kH[K::kDegree];
  for (std::size_t k = K::kDegree; k-- > 0;) t = t * z + (lo ? K::kC[k] : K::kH[k]);
  const T dt = d * t;
  c = lo ? t : dt;
  T p = lo ? K::kF[K::kDegree] : K::kG[K::kDegree];
  for (std::size_t k = K::kDegree; k-- > 0;) p = p * z + (lo ? K::kF[k] : K::kG[k]);
  f = p;
  const bool half_turn = std::abs(x - K::kX0Hi) < half_angle_impl::kHalfTurnGap<T>;
  return ((n2 <= T(half_angle_impl::kMaxN2)) & !half_turn) ? T(0) : T(1);
}

}  // namespace eigrot::detail
