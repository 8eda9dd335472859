// Tests of eigrot/detail/atan2.hpp: the block atan2 against long double atan2l on
// millions of (y, x) pairs from all four quadrants, over many binades of y / x
// and of the arguments themselves, and on special values (signed zeros, the
// octant boundaries, subnormals, the range limit, inf, NaN); the block and the
// single-value versions bit for bit equal; the std::atan2 fall-back.
#include "eigrot/detail/atan2.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "helpers.hpp"

using eigrot_test::same_bits;
using eigrot_test::sweep;
using eigrot_test::ulp_error;
using eigrot_test::wide_long_double;

namespace {

constexpr std::size_t B = 16;

template <class T>
struct Errors {
  long double max = 0;
  T y_at = 0, x_at = 0;
  std::size_t mismatches = 0;
  std::size_t count = 0;
};

/// Max ulp error over the pairs (run through the block version, and checked
/// bit for bit against the single-value version).
/// Accurate: eigrot::detail::atan2_accurate instead of atan2.
template <class T, bool Accurate = false>
void measure(const std::vector<T>& ys, const std::vector<T>& xs, Errors<T>& err) {
  for (std::size_t i0 = 0; i0 + B <= ys.size(); i0 += B) {
    T y[B], x[B], r[B];
    for (std::size_t j = 0; j < B; ++j) y[j] = ys[i0 + j], x[j] = xs[i0 + j];
    if constexpr (Accurate)
      eigrot::detail::atan2_accurate(y, x, r);
    else
      eigrot::detail::atan2(y, x, r);
    for (std::size_t j = 0; j < B; ++j) {
      const long double e = ulp_error(r[j], std::atan2(static_cast<long double>(y[j]),
                                                       static_cast<long double>(x[j])));
      if (e > err.max) err.max = e, err.y_at = y[j], err.x_at = x[j];
      const T one = Accurate ? eigrot::detail::atan2_accurate(y[j], x[j])
                             : eigrot::detail::atan2(y[j], x[j]);
      if (!same_bits(one, r[j])) ++err.mismatches;
      ++err.count;
    }
  }
}

/// n pairs: y = +-m1 2^e1, x = +-m2 2^e2 with mantissas uniform in [1, 2),
/// signs random (all quadrants) and exponents uniform in [-range, range]
/// around `center` (so y / x spans 2 range binades).
template <class T>
void random_pairs(unsigned seed, std::size_t n, int center, int range, std::vector<T>& ys,
                  std::vector<T>& xs) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> mant(1.0, 2.0);
  std::uniform_int_distribution<int> ex(-range, range);
  std::bernoulli_distribution sign(0.5);
  ys.resize(n);
  xs.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double y = std::ldexp(mant(rng), center + ex(rng));
    const double x = std::ldexp(mant(rng), center + ex(rng));
    ys[i] = static_cast<T>(sign(rng) ? -y : y);
    xs[i] = static_cast<T>(sign(rng) ? -x : x);
  }
}

/// Uniform in the square [-1, 1]^2 (the entries of rotation matrices).
template <class T>
void uniform_pairs(unsigned seed, std::size_t n, std::vector<T>& ys, std::vector<T>& xs) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  ys.resize(n);
  xs.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    ys[i] = static_cast<T>(d(rng)), xs[i] = static_cast<T>(d(rng));
}

/// Special values: signed zeros against everything, the octant boundaries
/// (|y| = |x|, |y| = |x| / 2 and their neighbours), subnormals, the range
/// limit kMax and beyond, inf, NaN; every combination, padded to B.
template <class T>
void special_pairs(std::vector<T>& ys, std::vector<T>& xs) {
  using L = std::numeric_limits<T>;
  std::vector<T> v = {T(0), L::denorm_min(), T(3) * L::denorm_min(), L::min(), T(1e-30),
                      T(0.5), T(1), T(2), T(3), L::infinity(), L::quiet_NaN(), L::max()};
  if (sizeof(T) == sizeof(double)) {
    const T lim = T(eigrot::detail::atan2_impl::kMax);
    v.push_back(lim);
    v.push_back(std::nextafter(lim, L::max()));
    v.push_back(std::nextafter(lim, T(0)));
  }
  for (T b : {T(1), T(0.5), T(0.75)})
    for (T c : {b, std::nextafter(b, T(0)), std::nextafter(b, T(2))}) v.push_back(c);
  std::vector<T> all;
  for (T a : v) {
    all.push_back(a);
    all.push_back(-a);
  }
  for (T y : all)
    for (T x : all) ys.push_back(y), xs.push_back(x);
  // |y| / |x| at and around the octant boundaries 1 and 1/2, at several scales
  for (T s : {T(1), T(1e-20), T(1e20), L::min()})
    for (T r : {T(1), T(0.5)})
      for (int d = -3; d <= 3; ++d) {
        T y = r * s;
        for (int k = 0; k < (d < 0 ? -d : d); ++k) y = std::nextafter(y, d < 0 ? T(0) : L::max());
        for (T sy : {T(1), T(-1)})
          for (T sx : {T(1), T(-1)}) ys.push_back(sy * y), xs.push_back(sx * s);
      }
  while (ys.size() % B != 0) ys.push_back(T(0.25)), xs.push_back(T(1));
}

/// A sweep of random pairs (random_pairs); x_near_one: x replaced by its
/// significand in [1, 2) (sign kept), so that y / x follows y alone.
struct Range {
  const char* name;
  unsigned seed;
  std::size_t n;
  int center, range;
  bool x_near_one = false;
};

/// measure<double, Accurate> over the range's pairs, its max reported.
template <bool Accurate>
Errors<double> measure_range(const Range& r) {
  std::vector<double> ys, xs;
  random_pairs(r.seed, sweep(r.n), r.center, r.range, ys, xs);
  if (r.x_near_one)
    for (double& x : xs) {
      int ex = 0;
      x = 2 * std::frexp(x, &ex);
    }
  Errors<double> e;
  measure<double, Accurate>(ys, xs, e);
  MESSAGE(std::string(r.name) << ": max ulp " << double(e.max) << " (y = " << e.y_at
                              << ", x = " << e.x_at << ")");
  return e;
}

}  // namespace

TEST_CASE("atan2<double>: within 2 ulp of atan2l, block = single value") {
  if (!wide_long_double) {
    MESSAGE("long double is no wider than double here: accuracy not measured");
    return;
  }
  long double worst = 0;
  for (const Range& r : {Range{"y/x within 2^+-4, args near 1", 5, 3000000, 0, 2},
                         Range{"y/x within 2^+-60", 6, 1000000, 0, 30},
                         Range{"y/x within 2^+-600", 7, 500000, 0, 300},
                         Range{"args near 2^-1000 (subnormal results)", 8, 250000, -1000, 40},
                         Range{"args near 2^1000", 9, 250000, 1000, 20}}) {
    const std::string range_name = r.name;
    CAPTURE(range_name);
    const Errors<double> e = measure_range<false>(r);
    CHECK(e.count == sweep(r.n));
    CHECK(e.max < 2.0L);
    CHECK(e.mismatches == 0);
    worst = std::max(worst, e.max);
  }
  std::vector<double> ys, xs;
  uniform_pairs(10, sweep(2000000), ys, xs);
  Errors<double> e;
  measure(ys, xs, e);
  MESSAGE("uniform in [-1, 1]^2: max ulp " << double(e.max) << " (y = " << e.y_at << ", x = "
                                           << e.x_at << ")");
  CHECK(e.max < 2.0L);
  CHECK(e.mismatches == 0);
  worst = std::max(worst, e.max);
  ys.clear();
  xs.clear();
  special_pairs(ys, xs);
  Errors<double> s;
  measure(ys, xs, s);
  MESSAGE("special values: max ulp " << double(s.max) << " (y = " << s.y_at << ", x = " << s.x_at
                                     << ")");
  CHECK(s.max < 2.0L);
  CHECK(s.mismatches == 0);
  MESSAGE("atan2<double>: worst " << double(std::max(worst, s.max)) << " ulp");
}

TEST_CASE("atan2_accurate<double>: within 0.9 ulp of atan2l in its range, 2.5 outside") {
  if (!wide_long_double) {
    MESSAGE("long double is no wider than double here: accuracy not measured");
    return;
  }
  struct Bounded {
    Range r;
    long double bound;
  };
  // in range (2^-450 <= max(|x|, |y|) <= 2^450): the reduced argument's
  // rounding carried; outside, t's two roundings stand
  for (const Bounded& b :
       {Bounded{{"y/x within 2^+-4, args near 1", 15, 3000000, 0, 2}, 0.9L},
        Bounded{{"y/x within 2^+-60", 16, 1000000, 0, 30}, 0.9L},
        Bounded{{"y/x within 2^+-400", 17, 500000, 0, 200}, 0.9L},
        Bounded{{"x in [1, 2), y/x within 2^-61..2^-10 (small angles)", 18, 500000, -35, 25, true},
                0.9L},
        Bounded{{"args near 2^-1000 (outside)", 19, 250000, -1000, 40}, 2.5L},
        Bounded{{"args near 2^1000 (outside)", 20, 250000, 1000, 20}, 2.5L}}) {
    const std::string range_name = b.r.name;
    CAPTURE(range_name);
    const Errors<double> e = measure_range<true>(b.r);
    CHECK(e.max < b.bound);
    CHECK(e.mismatches == 0);
  }
  std::vector<double> ys, xs;
  uniform_pairs(21, sweep(2000000), ys, xs);
  Errors<double> e;
  measure<double, true>(ys, xs, e);
  MESSAGE("uniform in [-1, 1]^2: max ulp " << double(e.max));
  CHECK(e.max < 0.9L);
  CHECK(e.mismatches == 0);
  ys.clear();
  xs.clear();
  special_pairs(ys, xs);
  Errors<double> sp;
  measure<double, true>(ys, xs, sp);
  MESSAGE("special values: max ulp " << double(sp.max) << " (y = " << sp.y_at << ", x = " << sp.x_at
                                     << ")");
  CHECK(sp.max < 2.5L);
  CHECK(sp.mismatches == 0);
}

TEST_CASE("atan2<float>: computed in double, within 0.5 ulp (+ rounding of the double)") {
  if (!wide_long_double) {
    MESSAGE("long double is no wider than double here: accuracy not measured");
    return;
  }
  std::vector<float> ys, xs;
  for (int range : {2, 30, 60}) {
    CAPTURE(range);
    random_pairs(11u + unsigned(range), sweep(1000000), 0, range, ys, xs);
    Errors<float> e;
    measure(ys, xs, e);
    MESSAGE("float, y/x within 2^+-" << 2 * range << ": max ulp " << double(e.max));
    CHECK(e.max <= 0.5001L);
    CHECK(e.mismatches == 0);
  }
  uniform_pairs(12, sweep(1000000), ys, xs);
  Errors<float> e;
  measure(ys, xs, e);
  MESSAGE("float, uniform in [-1, 1]^2: max ulp " << double(e.max));
  CHECK(e.max <= 0.5001L);
  CHECK(e.mismatches == 0);
  ys.clear();
  xs.clear();
  special_pairs(ys, xs);
  Errors<float> s;
  measure(ys, xs, s);
  CHECK(s.max <= 0.5001L);
  CHECK(s.mismatches == 0);
}

TEST_CASE_TEMPLATE("atan2: IEEE signed zeros, exact octant values, inf, NaN, fall-back", T, float,
                   double) {
  using L = std::numeric_limits<T>;
  const T pi = T(3.141592653589793238462643383279502884L);
  const T inf = L::infinity(), nan = L::quiet_NaN();
  T y[B] = {T(0), -T(0), T(0), -T(0), T(1), T(-1), T(1), T(-1),
            T(0), -T(0), T(2), T(-2), inf, T(1), nan, L::max()};
  T x[B] = {T(0), T(0), -T(0), -T(0), T(1), T(1), T(-1), T(-1),
            T(5), T(5), -T(0), T(0), inf, -inf, T(1), L::max()};
  T r[B];
  eigrot::detail::atan2(y, x, r);
  CHECK(same_bits(r[0], T(0)));
  CHECK(same_bits(r[1], -T(0)));
  CHECK(same_bits(r[2], pi));
  CHECK(same_bits(r[3], -pi));
  CHECK(same_bits(r[4], T(pi / 4)));  // pi / 4 correctly rounded: atan2(1, 1) exactly
  CHECK(same_bits(r[5], T(-pi / 4)));
  CHECK(same_bits(r[6], T(3.141592653589793238462643383279502884L * 3 / 4)));
  CHECK(same_bits(r[7], T(-3.141592653589793238462643383279502884L * 3 / 4)));
  CHECK(same_bits(r[8], T(0)));
  CHECK(same_bits(r[9], -T(0)));
  CHECK(same_bits(r[10], T(pi / 2)));
  CHECK(same_bits(r[11], T(-pi / 2)));
  for (int j = 12; j < 16; ++j) CHECK(same_bits(r[j], std::atan2(y[j], x[j])));  // fix-up pass
  CHECK(std::isnan(r[14]));
  for (std::size_t j = 0; j < B; ++j) {
    const T one = eigrot::detail::atan2(y[j], x[j]);
    CHECK((same_bits(one, r[j]) || (std::isnan(one) && std::isnan(r[j]))));
  }
}

TEST_CASE_TEMPLATE("atan2_pair: atan2(y, x) and atan2(|x|, |y|) or atan2(|y|, |x|), bit for bit",
                   T, float, double) {
  std::vector<T> ys, xs;
  random_pairs(13, sweep(200000), 0, 30, ys, xs);
  special_pairs(ys, xs);
  std::size_t bad = 0;
  auto same = [](T a, T b) { return same_bits(a, b) || (std::isnan(a) && std::isnan(b)); };
  for (std::size_t i0 = 0; i0 + B <= ys.size(); i0 += B) {
    T y[B], x[B], r[B], rc[B], ra[B];
    for (std::size_t j = 0; j < B; ++j) y[j] = ys[i0 + j], x[j] = xs[i0 + j];
    eigrot::detail::atan2_pair<true>(y, x, r, rc);
    eigrot::detail::atan2_pair<false>(y, x, r, ra);
    for (std::size_t j = 0; j < B; ++j) {
      const T ax = std::abs(x[j]), ay = std::abs(y[j]);
      T r1, rc1, ra1;
      eigrot::detail::atan2_pair<true>(y[j], x[j], r1, rc1);
      eigrot::detail::atan2_pair<false>(y[j], x[j], r1, ra1);
      if (!same(r[j], eigrot::detail::atan2(y[j], x[j])) ||
          !same(rc[j], eigrot::detail::atan2(ax, ay)) ||
          !same(ra[j], eigrot::detail::atan2(ay, ax)) || !same(r1, r[j]) || !same(rc1, rc[j]) ||
          !same(ra1, ra[j]))
        ++bad;
    }
  }
  CHECK(ys.size() > sweep(200000));
  CHECK(bad == 0);
}

TEST_CASE("atan2_accurate_res: atan2_accurate's result, and its error to ~3e-17") {
  // The Euler extraction makes up for its direct angle's rounding with res:
  // out + res must be the exact angle far below the rounding of out (half an
  // ulp of an angle near pi is 2.2e-16), and out must be atan2_accurate's,
  // bit for bit (block and single value alike).
  std::vector<double> ys, xs;
  uniform_pairs(31, sweep(1000000), ys, xs);
  {
    std::vector<double> y2, x2;
    random_pairs(32, sweep(200000), 0, 60, y2, x2);
    ys.insert(ys.end(), y2.begin(), y2.end());
    xs.insert(xs.end(), x2.begin(), x2.end());
  }
  long double worst = 0, worst_plain = 0;
  std::size_t mismatches = 0;
  for (std::size_t i0 = 0; i0 + B <= ys.size(); i0 += B) {
    double y[B], x[B], r[B], res[B], acc[B];
    for (std::size_t j = 0; j < B; ++j) y[j] = ys[i0 + j], x[j] = xs[i0 + j];
    eigrot::detail::atan2_accurate_res(y, x, r, res);
    eigrot::detail::atan2_accurate(y, x, acc);
    for (std::size_t j = 0; j < B; ++j) {
      double res1;
      const double one = eigrot::detail::atan2_accurate_res(y[j], x[j], res1);
      if (!same_bits(one, r[j]) || !same_bits(res1, res[j]) || !same_bits(acc[j], r[j]))
        ++mismatches;
      if (wide_long_double) {
        const long double exact =
            std::atan2(static_cast<long double>(y[j]), static_cast<long double>(x[j]));
        worst = std::max(worst, std::abs(static_cast<long double>(r[j]) + res[j] - exact));
        worst_plain = std::max(worst_plain, std::abs(static_cast<long double>(r[j]) - exact));
      }
    }
  }
  CHECK(mismatches == 0);
  if (wide_long_double) {
    MESSAGE("max |out + res - atan2l| " << double(worst) << " (|out - atan2l| "
                                        << double(worst_plain) << ")");
    CHECK(worst < 4e-17L);
    CHECK(worst_plain > 2e-16L);  // the rounding res makes up for is really there
  }
  // the fall-back: res is 0 where std::atan2 gives the result
  double res = 1.0;
  CHECK(std::isnan(eigrot::detail::atan2_accurate_res(std::nan(""), 1.0, res)));
  CHECK(res == 0.0);
  float resf = 1.0f;
  const float f = eigrot::detail::atan2_accurate_res(1.0f, 3.0f, resf);
  CHECK(std::abs(static_cast<long double>(f) + resf - std::atan2(1.0L, 3.0L)) < 1e-15L);
}
