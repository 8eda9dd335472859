// Tests of eigrot/detail/half_angle.hpp: cos(theta/2) and sin(theta/2)/theta from
// n2 = theta^2 against long double cosl / sinl of sqrtl(n2) over the whole
// range and near its edges (theta = 0, the split between the two
// polynomial pieces, theta = pi, the range limit), the exact values at 0, the
// sign of c through theta = pi, and what lies outside the range. Then the
// rotation-vector conversions built on it: the sqrt + sincos path beyond the
// range; the axis-angle conversions' canonical sign next to a half turn.
// (The batch kernels with both paths in a block: tests/cpp/batch/test_axis_angle.cpp.)
#include "eigrot/detail/half_angle.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "eigrot/axis_angle.hpp"
#include "helpers.hpp"

using namespace eigrot_test;
using eigrot::index_t;
using eigrot::detail::half_angle;
namespace ha = eigrot::detail::half_angle_impl;

namespace {

/// cos(sqrt(n2)/2) in long double, accurate relative to itself near
/// n2 = pi^2 too: there cosl(sqrtl(n2)/2) is not (sqrtl's rounding alone is
/// 1e-19 absolute against c ~ 1e-16), so c = sin(delta) with
/// delta = pi/2 - theta/2 = (x0 - x) / (pi/2 + theta/2), x = n2/4 and
/// x0 = (pi/2)^2 in two long doubles (x0_hi - x exact, Sterbenz).
long double reference_c(long double n2) {
  const long double t = std::sqrt(n2);
  const long double x = n2 / 4;
  const long double pio2 = 1.570796326794896619231321691639751442L;
  const long double x0_hi = 2.467401100272339654708622749969037783L;
  const long double x0_lo = 7.3594011585953182746e-20L;  // (pi/2)^2 - x0_hi (mpmath)
  if (x < x0_hi / 2) return std::cos(t / 2);
  const long double d = (x0_hi - x) + x0_lo;
  return std::sin(d / (pio2 + t / 2));
}

/// Whether n2 lies within half_angle's gap around a half turn.
template <class T>
bool at_half_turn(T n2) {
  return std::abs(T(0.25) * n2 - ha::Constants<T>::kX0Hi) < ha::kHalfTurnGap<T>;
}

/// Max errors of c and f over n2s, in ulps of T (ulp_error against long
/// double); every value must be in the range, those at a half turn flagged.
template <class T>
struct HalfAngleErrors {
  long double c = 0, f = 0;
  T c_at = 0, f_at = 0;
};
template <class T>
void measure_half_angle(const std::vector<T>& n2s, HalfAngleErrors<T>& e) {
  for (const T n2 : n2s) {
    T c = 0, f = 0;
    if (at_half_turn(n2)) {
      CHECK(half_angle(n2, c, f) == T(1));
      continue;
    }
    REQUIRE(half_angle(n2, c, f) == T(0));
    const long double t = std::sqrt(static_cast<long double>(n2));
    const long double want_c = reference_c(n2);
    const long double want_f = t == 0 ? 0.5L : std::sin(t / 2) / t;
    const long double ec = ulp_error(c, want_c), ef = ulp_error(f, want_f);
    if (ec > e.c) e.c = ec, e.c_at = n2;
    if (ef > e.f) e.f = ef, e.f_at = n2;
  }
}

}  // namespace

TEST_CASE_TEMPLATE("half_angle: c and f within 3 ulp of cosl / sinl over [0, kMaxN2]", T,
                   EIGROT_SCALARS) {
  if (!wide_long_double) {
    MESSAGE("long double is no wider than double here: accuracy not measured");
    return;
  }
  const T max_n2 = T(ha::kMaxN2);
  const double split = 4 * double(ha::Constants<T>::kSplit), pi2 = 9.869604401089358;
  struct Range {
    const char* name;
    double lo, hi;
  };
  for (const Range& r : {Range{"[0, kMaxN2]", 0.0, ha::kMaxN2}, Range{"[0, 1e-6]", 0.0, 1e-6},
                         Range{"around the split", split - 1e-3, split + 1e-3},
                         Range{"around theta = pi", pi2 - 1e-3, pi2 + 1e-3},
                         Range{"below the limit", ha::kMaxN2 - 1e-3, ha::kMaxN2}}) {
    const std::string name = r.name;
    CAPTURE(name);
    HalfAngleErrors<T> e;
    measure_half_angle(uniform_values<T>(29, sweep(400000), r.lo, r.hi), e);
    MESSAGE(name << ": max ulp c " << double(e.c) << " (n2 = " << e.c_at << "), f " << double(e.f)
                 << " (n2 = " << e.f_at << ")");
    CHECK(e.c < 3.0L);
    CHECK(e.f < 3.0L);
  }
  // the values next to the split, to pi^2 and the limit themselves
  std::vector<T> edges;
  for (const T x : {T(split), T(pi2), max_n2, T(1e-30), std::numeric_limits<T>::denorm_min(),
                    T(1e-16), T(1)}) {
    T y = x;
    for (int k = 0; k < 4; ++k) y = std::nextafter(y, T(0));
    for (int k = 0; k < 9; ++k, y = std::nextafter(y, max_n2 + 1))
      if (y <= max_n2) edges.push_back(y);
  }
  HalfAngleErrors<T> e;
  measure_half_angle(edges, e);
  MESSAGE("edges: max ulp c " << double(e.c) << " (n2 = " << e.c_at << "), f " << double(e.f)
                              << " (n2 = " << e.f_at << ")");
  CHECK(e.c < 3.0L);
  CHECK(e.f < 3.0L);
}

TEST_CASE_TEMPLATE(
    "half_angle: exact at 0, c > 0 below pi^2 and < 0 above, outside the range flagged", T,
    EIGROT_SCALARS) {
  T c = 0, f = 0;
  for (const T tiny : {T(0), std::numeric_limits<T>::denorm_min(), T(1e-30)}) {
    CHECK(half_angle(tiny, c, f) == T(0));
    CHECK(c == T(1));
    CHECK(f == T(0.5));
  }
  // at a half turn the caller is sent to sincos; around it (the 64 values
  // on either side of the gap), c has the sign of pi^2 - n2
  const long double pi2 = 9.869604401089358618834490999876151135L;
  CHECK(half_angle(T(9.869604401089358), c, f) == T(1));
  int outside = 0;
  for (const T dir : {T(0), T(100)}) {
    T n2 = T(9.869604401089358);
    for (int k = 0; k < 400 && outside < (dir == T(0) ? 64 : 128); ++k) {
      n2 = std::nextafter(n2, dir);
      if (at_half_turn(n2)) {
        CHECK(half_angle(n2, c, f) == T(1));
        continue;
      }
      ++outside;
      CAPTURE(n2);
      REQUIRE(half_angle(n2, c, f) == T(0));
      CHECK((c > 0) == (static_cast<long double>(n2) < pi2));
      CHECK(c != T(0));
    }
  }
  CHECK(outside == 128);
  const T max_n2 = T(ha::kMaxN2);
  CHECK(half_angle(max_n2, c, f) == T(0));
  for (const T bad : {std::nextafter(max_n2, T(100)), std::numeric_limits<T>::max(),
                      std::numeric_limits<T>::infinity(), std::numeric_limits<T>::quiet_NaN()})
    CHECK(half_angle(bad, c, f) == T(1));
}

TEST_CASE_TEMPLATE("rotvec_to_quat: both paths accurate, half turns about the axes canonical", T,
                   EIGROT_SCALARS) {
  // |r| from 0 to 12 (the sqrt + sincos path beyond 4) against the
  // reference quaternion (cos(t/2), sin(t/2) u) in long double
  Rng rng = make_rng(71);
  for (int n = 0; n < 4000; ++n) {
    const Vec3<T> u = random_unit<T>(rng);
    const T t = uniform<T>(rng, T(0), T(12));
    const Vec3<T> r = t * u;
    const Quat<T> q = eigrot::detail::rotvec_quat(r);
    const long double tl = std::sqrt(static_cast<long double>(r[0]) * r[0] +
                                     static_cast<long double>(r[1]) * r[1] +
                                     static_cast<long double>(r[2]) * r[2]);
    const long double s = tl == 0 ? 0.5L : std::sin(tl / 2) / tl;
    // beyond |r| = 4 the rounding of theta = |r| in T adds ~|r| eps / 2
    const long double bound = (tl <= 4 ? 3 : 2 + tl) * static_cast<long double>(eps<T>());
    CHECK(std::abs(q.w() - std::cos(tl / 2)) <= bound);
    for (int k = 0; k < 3; ++k) CHECK(std::abs(q.vec()[k] - s * r[k]) <= bound);
  }
  // T(pi) * e_a: a rotation by T(pi), which is below pi in double (so
  // w > 0 and v = +-e_a as given) and above it in float (w < 0 before
  // canonicalising: v = -+e_a)
  const bool below = static_cast<long double>(pi<T>()) < 3.141592653589793238462643383279503L;
  for (int a = 0; a < 3; ++a)
    for (const T s : {T(1), T(-1)}) {
      const Vec3<T> r = s * pi<T>() * Vec3<T>::Unit(a);
      const Quat<T> q = eigrot::rotvec_to_quat(r);
      CHECK(is_canonical(q));
      CHECK(q.w() > T(0));
      // (through sqrt + sincos: T(pi) is exactly |r|) the tiny w to 1 ulp
      CHECK(ulp_error(q.w(), std::abs(std::cos(static_cast<long double>(pi<T>()) / 2))) <= 1.0L);
      CHECK(q.vec()[a] == doctest::Approx(double(below ? s : -s)).epsilon(double(tol<T>(1))));
    }
}

TEST_CASE_TEMPLATE("axis_angle_to_quat: the canonical sign right at every angle next to pi", T,
                   EIGROT_SCALARS) {
  // cos(t/2) > 0 exactly when t < pi: the quaternion keeps the axis' direction
  // below pi and reverses it above. half_angle works from t^2, whose rounding
  // (2e-16 in x = t^2/4 in double) is larger than c at t = T(pi)
  // (c ~ 6e-17): it leaves a gap around the half turn to sincos
  const long double pi_l = 3.141592653589793238462643383279503L;
  for (const T s : {T(1), T(-1)}) {
    T t = s * pi<T>();
    for (int k = 0; k < 40; ++k) t = std::nextafter(t, T(0));
    for (int k = 0; k < 80; ++k, t = std::nextafter(t, s * T(4))) {
      CAPTURE(t);
      const Quat<T> q = eigrot::axis_angle_to_quat(Vec3<T>(T(0), T(0), T(2)), t);
      CHECK(is_canonical(q));
      const bool below = std::abs(static_cast<long double>(t)) < pi_l;
      // the rotation by t about +z: (cos(t/2), 0, 0, sin(t/2)), negated when cos < 0
      CHECK((q.z() * s > T(0)) == below);
      // and the tiny w accurate relative to itself: these angles (40 ulps on
      // either side of T(pi)) all lie in the gap (~50 ulps), so sincos of t/2
      CHECK(ulp_error(q.w(), std::abs(std::cos(static_cast<long double>(t) / 2))) <= 1.0L);
    }
  }
}
