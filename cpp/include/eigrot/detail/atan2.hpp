// eigrot/detail/atan2.hpp - atan2, branch-free, for blocks of values that the
// compiler vectorises (SSE2 is enough), and for one value; the companion of
// eigrot/detail/sincos.hpp, built the same way.
//
// Method (the reduction of Cephes' atan.c, S. L. Moshier, Cephes Math
// Library 2.8, 2000, applied to the pair (y, x), so that one division gives the reduced t):
//  * ax = |x|, ay = |y|; mx, mn = the larger and the smaller (swap = ay > ax);
//  * big = mn > mx / 2: t = (mn - mx) / (mn + mx) in [-1/3, 0], else
//    t = mn / mx in [0, 1/2] (numerator and denominator selected, one
//    division; a zero denominator, x = y = 0, is replaced by 1 so that t = 0).
//    For big, mx / 2 <= mn <= mx, so mn - mx is exact (Sterbenz) and t carries
//    two roundings, else one. (Cephes switches at tan(pi/8) = 0.414 instead,
//    where mn - mx is not exact; the threshold 1/2 keeps t inside the range
//    [0, 0.66] on which Cephes' approximation is valid.)
//  * a = atan(t) = t + t (z P(z) / Q(z)), z = t^2, with the degree 4/5
//    rational P / Q of Cephes' atan.c (relative error 2.6e-18 on [0, 0.66]);
//  * atan(mn / mx) = a (+ pi/4 for big); swapped: pi/2 minus that; x < 0
//    (sign bit, so x = -0 counts): pi minus that. Together k pi/4 + sgn a with
//    k in {0, ..., 4}, sgn = +-1, with pi/4 = hi + lo, hi = double(pi/4)
//    (which has 50 significant bits, so k hi is exact for k <= 4) and
//    lo = pi/4 - hi = 3.06e-17 (Cephes' MOREBITS / 2): k hi + sgn t by
//    Fast2Sum (Dekker 1971; exact), its error added to the small terms
//    sgn (a - t) + k lo, then one rounding at the size of the result.
//  * the sign of y is copied onto the result. This gives IEEE's atan2 for
//    signed zeros too: atan2(+-0, +0) = +-0, atan2(+-0, -0) = +-pi.
// Where that is not accurate, the value goes to std::atan2 in a scalar
// fix-up pass: inf or NaN in either argument (NaN in, NaN out), and |x| or
// |y| above 2^1022, where mn + mx could overflow. Subnormal arguments need
// nothing special (their differences and sums are exact, and a tiny t is its
// own arctangent).
//
// Accuracy: tests/cpp/test_atan2.cpp compares with long double atan2l on
// 7 million (y, x) pairs from all quadrants (y / x over 1200 binades,
// arguments from subnormal to 2^1021) and on special values. Measured
// maximum error in double: 1.49 ulp (the test prints the figures and
// asserts < 2). The error budget: t carries up to two roundings (mn + mx, the
// division), about 1 ulp of t, which reaches the result scaled by at most
// |t| / ((1 + t^2) |result|) < 1, plus the final rounding. float is computed
// in double by the same code and rounded once, so it is within 0.5 ulp of
// float plus ~1e-9 ulp (measured: 0.5).
//
// atan2_accurate (kernel_acc) also carries the reduced argument's rounding
// (Dekker's exact product, no FMA) into the small terms: measured 0.85 ulp,
// 0.5 for small ratios, at ~25 more operations; the quaternion -> axis-angle
// / rotation-vector conversions use it, whose whole error is their atan2.
// atan2_accurate_res (kernel_acc_res) returns with it the result's rounding
// error (exact minus result, to ~3e-17, from the last addition by Fast2Sum),
// which the Euler extraction uses to make up for its third angle's rounding.
//
// The block and the single-value functions run the same arithmetic in the
// same order, so they agree bit for bit (no reassociation, no -ffast-math, no
// FMA contraction in the portable build; see batch.hpp's file comment).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "block_util.hpp"

namespace eigrot::detail {

namespace atan2_impl {

/// Arguments above this (in absolute value) go to std::atan2: below it,
/// mn + mx <= 2^1023 cannot overflow.
inline constexpr double kMax = 0x1p1022;
/// pi/4 = kHi + kLo; kHi = double(pi/4) = 0x1.921fb54442d18p-1 has 50
/// significant bits (its last hex digit is 8), so k kHi is exact for k <= 4.
inline constexpr double kHi = 7.85398163397448278999e-1;
inline constexpr double kLo = 3.06161699786838294307e-17;
// Cephes atan.c: atan(t) = t + t^3 P(t^2) / Q(t^2), 0 <= t <= 0.66.
inline constexpr double kP0 = -8.750608600031904122785e-1;
inline constexpr double kP1 = -1.615753718733365076637e1;
inline constexpr double kP2 = -7.500855792314704667340e1;
inline constexpr double kP3 = -1.228866684490136173410e2;
inline constexpr double kP4 = -6.485021904942025371773e1;
// Q(z) = z^5 + kQ0 z^4 + ... + kQ4 (leading coefficient 1).
inline constexpr double kQ0 = 2.485846490142306297962e1;
inline constexpr double kQ1 = 1.650270098316988542046e2;
inline constexpr double kQ2 = 4.328810604912902668951e2;
inline constexpr double kQ3 = 4.853903996359136964868e2;
inline constexpr double kQ4 = 1.945506571482613964425e2;

// Branch-free, so that loops over these vectorise. The case flags are 0 / 1
// doubles from copysign (neg(e) = 0.5 - copysign(0.5, e) is 1 when the sign
// bit of e is set, else 0; a difference that is exactly zero is +0) and enter
// the arithmetic as factors, all exact (small integers; mx 0 = 0, mn - 0 = mn).
// Selects would not do: under -ftrapping-math GCC does not if-convert
// arithmetic under a condition, and it specialises arithmetic on a selected
// value per side (mn - (big ? mx : 0) -> big ? mn - mx : mn), which makes
// such a branch and keeps the loop from vectorising.

inline double neg(double e) noexcept { return 0.5 - std::copysign(0.5, e); }

/// The reduction's quotient num / den for ax = |x|, ay = |y| (mx, mn the
/// larger and the smaller; bg = 1 for big: then num = mn - mx, exact, and
/// den = mx + mn as den0 rounds it, else num = mn, den = mx; x = y = 0 gives
/// den = 1).
struct Quotient {
  double mx, mn, bg, num, den0, den;
};
inline Quotient quotient(double ax, double ay) noexcept {
  const bool swap = ay > ax;
  Quotient r;
  r.mx = swap ? ay : ax;
  r.mn = swap ? ax : ay;
  r.bg = neg(0.5 * r.mx - r.mn);                                // 1 iff big: mn > mx / 2
  r.num = r.mn - r.mx * r.bg;                                   // big: mn - mx, else mn
  r.den0 = r.mx + r.mn * r.bg;                                  // big: mn + mx, else mx
  r.den = r.den0 + (r.den0 == 0.0 ? 1.0 : 0.0);  // x = y = 0: t = 0 / 1
  return r;
}

/// atan(t) - t = t (z P(z) / Q(z)), z = t^2: the small part of atan(t).
inline double atan_small(double t) noexcept {
  const double z = t * t;
  const double p = (((kP0 * z + kP1) * z + kP2) * z + kP3) * z + kP4;
  const double q = ((((z + kQ0) * z + kQ1) * z + kQ2) * z + kQ3) * z + kQ4;
  return t * (z * p / q);
}

/// The reduction for ax = |x|, ay = |y|: atan(mn / mx) = bg pi/4 + t + c
/// (c the small part of atan(t)); bg = 1 for big.
inline void reduce(double ax, double ay, double& t, double& c, double& bg) noexcept {
  const Quotient r = quotient(ax, ay);
  bg = r.bg;
  t = r.num / r.den;
  c = atan_small(t);
}

/// k pi/4 + sgn (t + c), the angle of the octant flags: sw = 1 when |y| > |x|,
/// bg as from reduce, nx = 1 when x < 0 (sign bit). (swap, big) -> (k, sgn) =
/// (0, 0): (0, +), (0, 1): (1, +), (1, 0): (2, -), (1, 1): (1, -), i.e.
/// k = 2 sw + bg (1 - 2 sw), sgn = 1 - 2 sw; x < 0: (4 - k, -sgn). And r:
/// its rounding error, (k pi/4 + sgn (t + c)) - result, exact as far as the
/// terms go (Fast2Sum of the last addition: |s1| >= the small terms).
inline double assemble_res(double sw, double bg, double nx, double t, double c,
                           double& r) noexcept {
  const double k0 = 2.0 * sw + bg * (1.0 - 2.0 * sw);
  const double k = k0 + nx * (4.0 - 2.0 * k0);
  const double sgn = (1.0 - 2.0 * sw) * (1.0 - 2.0 * nx);
  // k hi + sgn t by Fast2Sum (exact: |k hi| >= pi/4 > |t| unless k = 0, where
  // s1 = sgn t and e1 = 0), then the small terms: one rounding at the size of
  // the result.
  const double kh = k * kHi, st = sgn * t;
  const double s1 = kh + st;
  const double e1 = (kh - s1) + st;
  const double sm = (sgn * c + k * kLo) + e1;
  const double a = s1 + sm;
  r = (s1 - a) + sm;
  return a;
}

/// assemble_res's result alone (r unused, so not computed).
inline double assemble(double sw, double bg, double nx, double t, double c) noexcept {
  double r;
  return assemble_res(sw, bg, nx, t, c, r);
}

/// Not covered (std::atan2 instead): inf, NaN, |x| or |y| > kMax.
inline bool slow(double ax, double ay) noexcept { return !(ax <= kMax) | !(ay <= kMax); }

/// out = atan2(y, x) from the reduction Reduce (reduce, or reduce_acc below)
/// and assemble; returns 1 where the result must be replaced by std::atan2,
/// else 0.
template <void (*Reduce)(double, double, double&, double&, double&)>
inline double kernel_of(double y, double x, double& out) noexcept {
  const double ax = std::abs(x), ay = std::abs(y);
  double t, c, bg;
  Reduce(ax, ay, t, c, bg);
  out = std::copysign(assemble(neg(ax - ay), bg, neg(x), t, c), y);
  return slow(ax, ay) ? 1.0 : 0.0;
}

/// out = atan2(y, x) by the method of the file comment; returns 1 where the
/// result must be replaced by std::atan2, else 0.
inline double kernel(double y, double x, double& out) noexcept {
  return kernel_of<reduce>(y, x, out);
}

/// out = atan2(y, x) and out2 = atan2(|x|, |y|) (Complement) or atan2(|y|,
/// |x|), from one reduction (the same mn, mx): exactly the values kernel
/// gives for those arguments. Returns 1 where both must be replaced by
/// std::atan2, else 0.
template <bool Complement>
inline double kernel_pair(double y, double x, double& out, double& out2) noexcept {
  const double ax = std::abs(x), ay = std::abs(y);
  double t, c, bg;
  reduce(ax, ay, t, c, bg);
  out = std::copysign(assemble(neg(ax - ay), bg, neg(x), t, c), y);
  const double sw2 = Complement ? neg(ay - ax) : neg(ax - ay);
  out2 = std::abs(assemble(sw2, bg, 0.0, t, c));
  return slow(ax, ay) ? 1.0 : 0.0;
}

}  // namespace atan2_impl

/// a where the sign bit of e is set (e < 0 or e = -0), else b; bit for bit
/// (signed zeros and NaN kept). A bit mask rather than e < 0 ? a : b: GCC
/// turns selects of computed values into branches (and then does not
/// vectorise the loop under -ftrapping-math), a mask made of e's sign bit it
/// cannot.
template <class T>
inline T select_neg(T e, T a, T b) noexcept {
  using U = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
  static_assert(sizeof(U) == sizeof(T), "float and double only");
  U ue, ua, ub;
  std::memcpy(&ue, &e, sizeof(T));
  std::memcpy(&ua, &a, sizeof(T));
  std::memcpy(&ub, &b, sizeof(T));
  const U m = U(0) - (ue >> (8 * sizeof(U) - 1));
  const U r = (ua & m) | (ub & ~m);
  T out;
  std::memcpy(&out, &r, sizeof(T));
  return out;
}

namespace atan2_impl {
/// The reduction of kernel_acc (for ax = |x|, ay = |y|: t, the small part c, bg
/// as from reduce), with the rounding of the reduced argument carried: t + tl
/// is the reduction's quotient num / (mx + mn) (big) or mn / mx to ~2^-100,
/// from Dekker's exact product t den (no FMA: the portable build must give the
/// same bits) and the rounding error of mx + mn (Fast2Sum, mx >= mn), and
/// atan(t + tl) = atan(t) + tl / (1 + t^2) enters the small terms (t itself
/// from one reciprocal, which the residual makes up for: no division more than
/// kernel). Where the splitting could overflow or the product's low part
/// underflow (mx outside [2^-450, 2^450], or 0 < mn < 2^-500) tl = 0: there t's
/// two roundings stand (~2 ulp).
inline void reduce_acc(double ax, double ay, double& t_out, double& c_out,
                       double& bg) noexcept {
  constexpr double kSplit = 134217729.0;  // 2^27 + 1
  const Quotient r = quotient(ax, ay);
  const double dd = r.bg * ((r.mx - r.den0) + r.mn);  // big: mx + mn - den0, exact
  // t from one reciprocal (two roundings: the residual below carries them)
  const double inv = 1.0 / r.den;
  const double t = r.num * inv;
  // t den = p + e exactly (Dekker)
  const double ct = kSplit * t, th = ct - (ct - t), tlo = t - th;
  const double cd = kSplit * r.den, dh = cd - (cd - r.den), dlo = r.den - dh;
  const double p = t * r.den;
  const double e = (((th * dh - p) + th * dlo) + tlo * dh) + tlo * dlo;
  // num - t (den + dd), with num - p exact (Sterbenz: p is within 2 ulp of num)
  const double tl = (((r.num - p) - e) - t * dd) * inv;
  const double z = t * t;
  // tl / (1 + z) to 1e-3 relative (z <= 1/4), at most 2 ulp of t: plenty
  const double corr = tl * (1.0 - z * (1.0 - z * (1.0 - z)));
  const bool in_range =
      (r.mx >= 0x1p-450) & (r.mx <= 0x1p450) & ((r.mn >= 0x1p-500) | (r.mn == 0.0));
  const double k = in_range ? -1.0 : 1.0;  // (a select of constants)
  c_out = atan_small(t) + select_neg(k, corr, 0.0);
  t_out = t;
  bg = r.bg;
}

/// kernel with the reduced argument's rounding carried (reduce_acc).
inline double kernel_acc(double y, double x, double& out) noexcept {
  return kernel_of<reduce_acc>(y, x, out);
}

/// kernel_acc, and res = atan2(y, x) - out to ~3e-17 (the final rounding,
/// by assemble_res; what is left is the small terms' own rounding and the
/// rational approximation's 2.6e-18 relative).
inline double kernel_acc_res(double y, double x, double& out, double& res) noexcept {
  const double ax = std::abs(x), ay = std::abs(y);
  double t, c, bg, r;
  reduce_acc(ax, ay, t, c, bg);
  out = std::copysign(assemble_res(neg(ax - ay), bg, neg(x), t, c, r), y);
  res = std::copysign(1.0, y) * r;
  return slow(ax, ay) ? 1.0 : 0.0;
}

/// f(y, x, out) over a value pair (Kernel: kernel or kernel_acc) for T =
/// float or double: in double, std::atan2 where it says so.
template <double (*Kernel)(double, double, double&), class T>
inline T one(T y, T x) noexcept {
  double r;
  if (Kernel(double(y), double(x), r) != 0.0) return std::atan2(y, x);
  return static_cast<T>(r);
}

/// The same for a block of N pairs: one vectorised branch-free pass, then
/// std::atan2 for the rare pairs the polynomial path does not cover.
template <double (*Kernel)(double, double, double&), class T, std::size_t N>
inline void block(const T (&y)[N], const T (&x)[N], T (&out)[N]) noexcept {
  double slow[N];
  if constexpr (std::is_same_v<T, double>) {
    for (std::size_t j = 0; j < N; ++j) slow[j] = Kernel(y[j], x[j], out[j]);
  } else {
    // In double, then rounded in a last loop (as in sincos.hpp: converting
    // inside the kernel's loop keeps GCC from vectorising it).
    double yd[N], xd[N], r[N];
    for (std::size_t j = 0; j < N; ++j) yd[j] = double(y[j]), xd[j] = double(x[j]);
    for (std::size_t j = 0; j < N; ++j) slow[j] = Kernel(yd[j], xd[j], r[j]);
    for (std::size_t j = 0; j < N; ++j) out[j] = static_cast<T>(r[j]);
  }
  if (any_flag(slow)) {
    for (std::size_t j = 0; j < N; ++j)
      if (slow[j] != 0.0) out[j] = std::atan2(y[j], x[j]);
  }
}
}  // namespace atan2_impl

/// atan2(y, x) for one value pair (float or double): the arithmetic of the
/// block version, so the same result bit for bit.
template <class T>
inline T atan2(T y, T x) noexcept {
  return atan2_impl::one<atan2_impl::kernel>(y, x);
}

/// out[j] = atan2(y[j], x[j]) for a block of N pairs (float or double): one
/// vectorised branch-free pass, then std::atan2 for the rare pairs the
/// polynomial path does not cover. out must not overlap y or x.
template <class T, std::size_t N>
inline void atan2(const T (&y)[N], const T (&x)[N], T (&out)[N]) noexcept {
  atan2_impl::block<atan2_impl::kernel>(y, x, out);
}

/// atan2(y, x) with the reduced argument's rounding carried
/// (atan2_impl::kernel_acc): measured within 0.85 ulp (atan2: 1.49), for the
/// conversions whose whole error is their arctangent (quaternion ->
/// axis-angle / rotation vector). The arithmetic of the block version.
template <class T>
inline T atan2_accurate(T y, T x) noexcept {
  return atan2_impl::one<atan2_impl::kernel_acc>(y, x);
}

/// atan2_accurate for a block of N pairs; out must not overlap y or x.
template <class T, std::size_t N>
inline void atan2_accurate(const T (&y)[N], const T (&x)[N], T (&out)[N]) noexcept {
  atan2_impl::block<atan2_impl::kernel_acc>(y, x, out);
}

/// atan2_accurate(y, x), and res: the exact atan2(y, x) minus the result, to
/// ~3e-17 (atan2_impl::kernel_acc_res; 0 where std::atan2 gives the result:
/// inf, NaN, |x| or |y| above 2^1022). For the Euler extraction, which makes
/// up for its direct angle's rounding. float: in double, the result rounded
/// once and res of the rounded result. The arithmetic of the block version
/// (double).
template <class T>
inline T atan2_accurate_res(T y, T x, T& res) noexcept {
  double r, rs;
  if (atan2_impl::kernel_acc_res(double(y), double(x), r, rs) != 0.0) {
    res = T(0);
    return std::atan2(y, x);
  }
  if constexpr (std::is_same_v<T, double>) {
    res = rs;
    return r;
  } else {
    const T out = static_cast<T>(r);
    res = static_cast<T>((r - double(out)) + rs);
    return out;
  }
}

/// atan2_accurate_res for a block of N pairs; the outputs must not overlap
/// the inputs.
template <std::size_t N>
inline void atan2_accurate_res(const double (&y)[N], const double (&x)[N], double (&out)[N],
                               double (&res)[N]) noexcept {
  double slow[N];
  for (std::size_t j = 0; j < N; ++j)
    slow[j] = atan2_impl::kernel_acc_res(y[j], x[j], out[j], res[j]);
  if (any_flag(slow)) {
    for (std::size_t j = 0; j < N; ++j)
      if (slow[j] != 0.0) {
        out[j] = std::atan2(y[j], x[j]);
        res[j] = 0.0;
      }
  }
}

/// atan2 of a pair of arguments and of their absolute values, swapped or not:
/// out = atan2(y, x), out2 = atan2(|x|, |y|) (Complement) or atan2(|y|, |x|),
/// for one value pair: the same results as atan2 of those arguments, bit for
/// bit, for one reduction. (Euler angles need the middle angle and its
/// distance from the singular one, which are such a pair.)
template <bool Complement, class T>
inline void atan2_pair(T y, T x, T& out, T& out2) noexcept {
  double r, r2;
  if (atan2_impl::kernel_pair<Complement>(double(y), double(x), r, r2) != 0.0) {
    out = std::atan2(y, x);
    out2 = Complement ? std::atan2(std::abs(x), std::abs(y)) : std::atan2(std::abs(y), std::abs(x));
    return;
  }
  out = static_cast<T>(r);
  out2 = static_cast<T>(r2);
}

/// atan2_pair for a block of N value pairs; the outputs must not overlap y or x.
template <bool Complement, class T, std::size_t N>
inline void atan2_pair(const T (&y)[N], const T (&x)[N], T (&out)[N], T (&out2)[N]) noexcept {
  double slow[N];
  if constexpr (std::is_same_v<T, double>) {
    for (std::size_t j = 0; j < N; ++j)
      slow[j] = atan2_impl::kernel_pair<Complement>(y[j], x[j], out[j], out2[j]);
  } else {
    double yd[N], xd[N], r[N], r2[N];
    for (std::size_t j = 0; j < N; ++j) yd[j] = double(y[j]), xd[j] = double(x[j]);
    for (std::size_t j = 0; j < N; ++j)
      slow[j] = atan2_impl::kernel_pair<Complement>(yd[j], xd[j], r[j], r2[j]);
    for (std::size_t j = 0; j < N; ++j)
      out[j] = static_cast<T>(r[j]), out2[j] = static_cast<T>(r2[j]);
  }
  if (any_flag(slow)) {
    for (std::size_t j = 0; j < N; ++j)
      if (slow[j] != 0.0) atan2_pair<Complement>(y[j], x[j], out[j], out2[j]);
  }
}

}  // namespace eigrot::detail
