// Tests of eigrot/detail/sincos.hpp: the block sincos against long double sinl /
// cosl on millions of values over the polynomial path's range and on special
// values, the block and single-value versions bit for bit equal, and the
// std::sin / std::cos fall-back for what the polynomial path does not cover.
#include "eigrot/detail/sincos.hpp"

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "helpers.hpp"

using eigrot_test::same_bits;
using eigrot_test::sweep;
using eigrot_test::ulp_error;
using eigrot_test::uniform_values;
using eigrot_test::wide_long_double;

namespace {

constexpr std::size_t kSincosBlock = 16;

/// Max ulp errors of sin and cos over xs (run through the block version,
/// and checked bit for bit against the single-value version).
template <class T>
struct SincosErrors {
  long double sin = 0, cos = 0;
  T sin_at = 0, cos_at = 0;
  std::size_t mismatches = 0;
};
template <class T>
void measure_sincos(const std::vector<T>& xs, SincosErrors<T>& err) {
  for (std::size_t i0 = 0; i0 + kSincosBlock <= xs.size(); i0 += kSincosBlock) {
    T x[kSincosBlock], s[kSincosBlock], c[kSincosBlock];
    for (std::size_t j = 0; j < kSincosBlock; ++j) x[j] = xs[i0 + j];
    eigrot::detail::sincos(x, s, c);
    for (std::size_t j = 0; j < kSincosBlock; ++j) {
      const long double xl = x[j];
      const long double es = ulp_error(s[j], std::sin(xl));
      const long double ec = ulp_error(c[j], std::cos(xl));
      if (es > err.sin) err.sin = es, err.sin_at = x[j];
      if (ec > err.cos) err.cos = ec, err.cos_at = x[j];
      T s1, c1;
      eigrot::detail::sincos(x[j], s1, c1);
      if (!same_bits(s1, s[j]) || !same_bits(c1, c[j])) ++err.mismatches;
    }
  }
}

/// Special values: zeros, tiny and subnormal, the doubles nearest to k pi/2
/// (the worst cancellation in the reduction), around the range limit and
/// beyond it, padded to a multiple of kSincosBlock.
template <class T>
std::vector<T> special_values() {
  using L = std::numeric_limits<T>;
  std::vector<T> v = {T(0), -T(0), L::denorm_min(), -L::denorm_min(), L::min(), -L::min(),
                      T(1e-30), T(-1e-20), T(1e-8), T(0.5), T(1), T(2), T(3), T(4)};
  const T lim = T(eigrot::detail::sincos_impl::kMax);
  for (T x : {lim, T(0.999999) * lim, T(1.000001) * lim, T(2) * lim, T(1e7), T(1e15), L::max()})
    for (T y : {x, std::nextafter(x, T(0)), std::nextafter(x, L::max())}) {
      v.push_back(y);
      v.push_back(-y);
    }
  const long double pio2 = 1.570796326794896619231321691639751442L;
  for (long k = 1; k <= 60000; k = k < 64 ? k + 1 : k * 5 / 4)
    for (int d = -2; d <= 2; ++d) {
      const T x = static_cast<T>(static_cast<long double>(k) * pio2);
      T y = x;
      for (int n = 0; n < (d < 0 ? -d : d); ++n) y = std::nextafter(y, d < 0 ? -L::max() : L::max());
      v.push_back(y);
      v.push_back(-y);
    }
  while (v.size() % kSincosBlock != 0) v.push_back(T(0.25));
  return v;
}

}  // namespace

TEST_CASE("sincos<double>: within 1 ulp of sinl / cosl, block = single value") {
  if (!wide_long_double) {
    MESSAGE("long double is no wider than double here: accuracy not measured");
    return;
  }
  struct Range {
    const char* name;
    std::size_t n;
    double lo, hi;
  };
  for (const Range& r : {Range{"[-pi, pi]", 3000000, -3.2, 3.2},
                         Range{"[-20, 20]", 1000000, -20.0, 20.0},
                         Range{"[-1e5, 1e5]", 2000000, -1e5, 1e5},
                         Range{"[-1e-3, 1e-3]", 250000, -1e-3, 1e-3}}) {
    const std::string range_name = r.name;
    CAPTURE(range_name);
    SincosErrors<double> e;
    measure_sincos(uniform_values<double>(17, sweep(r.n), r.lo, r.hi), e);
    MESSAGE(range_name << ": max ulp sin " << double(e.sin) << " (x = " << e.sin_at << "), cos "
                   << double(e.cos) << " (x = " << e.cos_at << ")");
    CHECK(e.sin < 1.0L);
    CHECK(e.cos < 1.0L);
    CHECK(e.mismatches == 0);
  }
  SincosErrors<double> e;
  measure_sincos(special_values<double>(), e);
  MESSAGE("special values: max ulp sin " << double(e.sin) << " (x = " << e.sin_at << "), cos "
                                         << double(e.cos) << " (x = " << e.cos_at << ")");
  CHECK(e.sin < 1.0L);
  CHECK(e.cos < 1.0L);
  CHECK(e.mismatches == 0);
}

TEST_CASE("sincos<float>: computed in double, within 0.5 ulp (+ rounding of the double)") {
  if (!wide_long_double) {
    MESSAGE("long double is no wider than double here: accuracy not measured");
    return;
  }
  for (double hi : {3.2, 1e5}) {
    CAPTURE(hi);
    SincosErrors<float> e;
    measure_sincos(uniform_values<float>(19, sweep(1000000), -hi, hi), e);
    MESSAGE("float [-" << hi << ", " << hi << "]: max ulp sin " << double(e.sin) << ", cos "
                       << double(e.cos));
    CHECK(e.sin <= 0.5001L);
    CHECK(e.cos <= 0.5001L);
    CHECK(e.mismatches == 0);
  }
  SincosErrors<float> e;
  measure_sincos(special_values<float>(), e);
  CHECK(e.sin <= 0.5001L);
  CHECK(e.cos <= 0.5001L);
  CHECK(e.mismatches == 0);
}

TEST_CASE_TEMPLATE("sincos: signed zeros, NaN, infinities, fall-back beyond the range", T, float,
                   double) {
  using L = std::numeric_limits<T>;
  const T big = T(2) * T(eigrot::detail::sincos_impl::kMax);
  T x[kSincosBlock] = {T(0), -T(0), L::quiet_NaN(), -L::quiet_NaN(), L::infinity(), -L::infinity(),
            big, -big, L::max(), T(0.5), T(-0.5), T(1), L::denorm_min(), -L::denorm_min(),
            T(3), T(-3)};
  T s[kSincosBlock], c[kSincosBlock];
  eigrot::detail::sincos(x, s, c);
  CHECK(same_bits(s[0], T(0)));
  CHECK(same_bits(s[1], -T(0)));  // sin(-0) = -0
  CHECK(c[0] == T(1));
  CHECK(c[1] == T(1));
  for (int j = 2; j < 6; ++j) {
    CHECK(std::isnan(s[j]));
    CHECK(std::isnan(c[j]));
  }
  for (int j = 6; j < 9; ++j) {  // beyond kMax: std::sin / std::cos exactly
    CHECK(same_bits(s[j], std::sin(x[j])));
    CHECK(same_bits(c[j], std::cos(x[j])));
  }
  CHECK(same_bits(s[12], L::denorm_min()));
  CHECK(same_bits(s[13], -L::denorm_min()));
  for (std::size_t j = 0; j < kSincosBlock; ++j) {
    T s1, c1;
    eigrot::detail::sincos(x[j], s1, c1);
    CHECK((same_bits(s1, s[j]) || (std::isnan(s1) && std::isnan(s[j]))));
    CHECK((same_bits(c1, c[j]) || (std::isnan(c1) && std::isnan(c[j]))));
  }
}
