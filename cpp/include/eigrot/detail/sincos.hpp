// eigrot/detail/sincos.hpp - sin and cos together, branch-free, for blocks of
// values that the compiler vectorises (SSE2 is enough), and for one value.
//
// Method (the classic one of Cephes' sin.c, S. L. Moshier, Cephes Math
// Library 2.8, 2000, with the reduced argument carried in two parts as in
// FDLIBM's __kernel_sin / __kernel_cos, Sun Microsystems 1993):
//  * q = round(x 2/pi), by adding and subtracting 1.5 2^52 (round to nearest
//    in double arithmetic: no integer conversion, so no UB for any x);
//  * Cody-Waite reduction z = x - q pi/2 in three parts, pi/2 = C1 + C2 + C3
//    with Cephes' constants DP1, DP2, DP3 (pi/4 in 23 + 21 + 53 bits) times 2.
//    For |q| < 2^30 (and we use |x| <= kMax, |q| <= 2^16), q C1 and q C2 are
//    exact and so are both subtractions (Sterbenz; both operands are
//    multiples of ulp(x) >= 2^-53 and the result is below 1). The last one,
//    z = r2 - q C3, rounds; its error is kept in dz = (r2 - z) - q C3 (exact,
//    Fast2Sum, since |r2| > |q C3|) and used to first order below. What is
//    left is the truncation of C1 + C2 + C3 (4.2e-32 per multiple of pi/4)
//    and the rounding of q C3: below 4e-26 in all for |q| <= 2^16;
//  * sin and cos of z + dz on [-pi/4, pi/4] from Cephes' minimax polynomials
//    (sincof, coscof of sin.c): sin = z + (z^3 P(z^2) + dz (1 - z^2/2)),
//    cos = w + (((1 - w) - z^2/2) + (z^4 Q(z^2) - z dz)), w = 1 - z^2/2
//    (FDLIBM's compensated 1 - z^2/2);
//  * quadrant q mod 4 (the low bits of x 2/pi + 1.5 2^52) selects and
//    negates, by integer masks on the bits.
// Where that is not accurate, the value goes to std::sin / std::cos in a
// scalar fix-up pass: |x| > kMax, inf and NaN (NaN in, NaN out; inf -> NaN),
// and x so close to a non-zero multiple of pi/2 that |z| < 2^-24, where the
// 4e-26 reduction error could reach 1e-18 relative (about 1 in 1e7 random
// angles). x = +-0 gives sin = x exactly (the sign kept), cos = 1.
//
// Accuracy: tests/cpp/test_sincos.cpp compares with long double sinl/cosl on
// tens of millions of values; the measured maximum error is below 1 ulp in
// double (see the test for the figure). float is computed in double by the
// same code and rounded once, so it is within 0.5 ulp of float plus ~1e-9.
//
// The block and the single-value functions run the same arithmetic in the
// same order, so they agree bit for bit (as the file comment of batch.hpp
// requires of the blocked kernels: no reassociation, no -ffast-math, no FMA
// contraction in the portable build).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "block_util.hpp"

namespace eigrot::detail {

namespace sincos_impl {

/// Largest |x| handled by the polynomial path; beyond it std::sin / std::cos.
/// The error analysis above holds for |q| <= 2^16 (|x| < 1.03e5).
inline constexpr double kMax = 1e5;
/// Reduced arguments below this (for q != 0) go to the fix-up pass.
inline constexpr double kTiny = 0x1p-24;
inline constexpr double k2OverPi = 6.36619772367581343076e-1;
inline constexpr double kRound = 0x1.8p52;  // x + kRound - kRound rounds x to an integer
// Cephes sin.c: DP1 + DP2 + DP3 = pi/4 (to 4.2e-32); doubled (exactly) for pi/2.
inline constexpr double kC1 = 2.0 * 7.85398125648498535156e-1;
inline constexpr double kC2 = 2.0 * 3.77489470793079817668e-8;
inline constexpr double kC3 = 2.0 * 2.69515142907905952645e-15;
// Cephes sin.c: sin z = z + z^3 P(z^2), cos z = 1 - z^2/2 + z^4 Q(z^2) on [0, pi/4].
inline constexpr double kS0 = 1.58962301576546568060e-10;
inline constexpr double kS1 = -2.50507477628578072866e-8;
inline constexpr double kS2 = 2.75573136213857245213e-6;
inline constexpr double kS3 = -1.98412698295895385996e-4;
inline constexpr double kS4 = 8.33333333332211858878e-3;
inline constexpr double kS5 = -1.66666666666666307295e-1;
inline constexpr double kQ0 = -1.13585365213876817300e-11;
inline constexpr double kQ1 = 2.08757008419747316778e-9;
inline constexpr double kQ2 = -2.75573141792967388112e-7;
inline constexpr double kQ3 = 2.48015872888517045348e-5;
inline constexpr double kQ4 = -1.38888888888730564116e-3;
inline constexpr double kQ5 = 4.16666666666665929218e-2;

/// sin and cos of x by the polynomial path; returns 1 where the result must
/// be replaced by std::sin / std::cos (see the file comment), else 0.
/// Branch-free (selects only; note the non-short-circuit | and &), so a loop
/// over it vectorises.
inline double kernel(double x, double& s_out, double& c_out) noexcept {
  const double qr = x * k2OverPi + kRound;  // 1.5 2^52 + q: q's low bits are qr's
  const double q = qr - kRound;
  const double r1 = x - q * kC1;
  const double r2 = r1 - q * kC2;
  const double p3 = q * kC3;
  const double z = r2 - p3;
  const double dz = (r2 - z) - p3;
  const double zz = z * z;
  const double ps = ((((kS0 * zz + kS1) * zz + kS2) * zz + kS3) * zz + kS4) * zz + kS5;
  const double pc = ((((kQ0 * zz + kQ1) * zz + kQ2) * zz + kQ3) * zz + kQ4) * zz + kQ5;
  const double hz = 0.5 * zz;
  const double w = 1.0 - hz;
  const double sz = z + ((zz * z) * ps + dz * w);
  const double cz = w + (((1.0 - w) - hz) + ((zz * zz) * pc - z * dz));
  // quadrant q mod 4 from the low bits of qr's significand (1.5 2^52 + q is
  // 2^51 + q there, and 2^51 = 0 mod 4, for |q| < 2^51): bit 0 swaps sin and
  // cos, bit 1 negates sin, bit 0 xor bit 1 negates cos. Masks and sign bits
  // only (integer ops on the doubles' bits, which vectorise in SSE2).
  std::uint64_t qb, sb, cb;
  std::memcpy(&qb, &qr, 8);
  std::memcpy(&sb, &sz, 8);
  std::memcpy(&cb, &cz, 8);
  const std::uint64_t swap = std::uint64_t(0) - (qb & 1);  // all ones: swap
  const std::uint64_t s1 = (cb & swap) | (sb & ~swap);
  const std::uint64_t c1 = (sb & swap) | (cb & ~swap);
  const std::uint64_t s2 = s1 ^ ((qb & 2) << 62);
  const std::uint64_t c2 = c1 ^ (((qb ^ (qb >> 1)) & 1) << 63);
  double s, c;
  std::memcpy(&s, &s2, 8);
  std::memcpy(&c, &c2, 8);
  s_out = x == 0.0 ? x : s;  // sin(-0) = -0
  c_out = c;
  const bool out_of_range = !(std::abs(x) <= kMax);  // also inf and NaN
  const bool near_multiple = (std::abs(z) < kTiny) & (q != 0.0);
  return (out_of_range | near_multiple) ? 1.0 : 0.0;
}

}  // namespace sincos_impl

/// s = sin(x), c = cos(x) for one value (float or double): the arithmetic of
/// the block version, so the same results bit for bit.
template <class T>
inline void sincos(T x, T& s, T& c) noexcept {
  double sd, cd;
  if (sincos_impl::kernel(double(x), sd, cd) != 0.0) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  s = static_cast<T>(sd);
  c = static_cast<T>(cd);
}

/// s[j] = sin(x[j]), c[j] = cos(x[j]) for a block of N values (float or
/// double): one vectorised branch-free pass, then std::sin / std::cos for the
/// rare values the polynomial path does not cover. x, s and c must not overlap.
template <class T, std::size_t N>
inline void sincos(const T (&x)[N], T (&s)[N], T (&c)[N]) noexcept {
  double slow[N];
  if constexpr (std::is_same_v<T, double>) {
    for (std::size_t j = 0; j < N; ++j) slow[j] = sincos_impl::kernel(x[j], s[j], c[j]);
  } else {
    // In double, then rounded in a second loop (converting inside the first
    // keeps GCC from if-converting, hence from vectorising, it).
    double sd[N], cd[N];
    for (std::size_t j = 0; j < N; ++j) slow[j] = sincos_impl::kernel(double(x[j]), sd[j], cd[j]);
    for (std::size_t j = 0; j < N; ++j) {
      s[j] = static_cast<T>(sd[j]);
      c[j] = static_cast<T>(cd[j]);
    }
  }
  if (any_flag(slow)) {
    for (std::size_t j = 0; j < N; ++j)
      if (slow[j] != 0.0) {
        s[j] = std::sin(x[j]);
        c[j] = std::cos(x[j]);
      }
  }
}

}  // namespace eigrot::detail
