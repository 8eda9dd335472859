// Tests of eigrot/statistics.hpp: the quaternion mean (Markley),
// align_vectors (Kabsch, single pair, one infinite weight), Shoemake's random
// rotations. The batch kernels: batch/test_statistics.cpp. Float and double.
//
// References written here from the definitions: the chordal cost
// sum w |R_i - R|_F^2 (the mean must minimise it), the Wahba loss
// sum w |a_i - R b_i|^2 (the alignment must minimise it), rotations compared
// through the literal Hamilton-product rotation of helpers.hpp.
#include "eigrot/statistics.hpp"

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <vector>

#include "helpers.hpp"

using namespace eigrot_test;

namespace {
template <class T>
double chordal_cost(const std::vector<Quat<T>>& q, const std::vector<T>& w, const Quat<T>& m) {
  const Mat3<double> R = ref_quat_matrix(q4(m)).template cast<double>();
  double c = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    Quat<T> u = q[i];
    u.coeffs() /= u.coeffs().norm();
    c += double(w[i]) * (ref_quat_matrix(q4(u)).template cast<double>() - R).squaredNorm();
  }
  return c;
}

template <class T>
double wahba(const std::vector<Vec3<T>>& a, const std::vector<Vec3<T>>& b,
             const std::vector<T>& w, const Quat<T>& q) {
  double c = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (w[i] == std::numeric_limits<T>::infinity()) continue;
    const Vec3<T> rb = ref_rotate(q4(q), b[i]);
    c += double(w[i]) * (a[i] - rb).template cast<double>().squaredNorm();
  }
  return c;
}

template <class T>
Quat<T> perturbed(const Quat<T>& q, Rng& rng, T eps) {
  Quat<T> p(q.w() + uniform(rng, -eps, eps), q.x() + uniform(rng, -eps, eps),
            q.y() + uniform(rng, -eps, eps), q.z() + uniform(rng, -eps, eps));
  p.coeffs() /= p.coeffs().norm();
  return p;
}
}  // namespace

// ---------------------------------------------------------------------------
// Mean

TEST_CASE_TEMPLATE("quat_mean minimises the chordal cost and ignores signs and scales", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(11);
  for (int rep = 0; rep < 20; ++rep) {
    const int n = 1 + rep * 3;
    const Quat<T> c = random_quat<T>(rng);
    std::vector<Quat<T>> q;
    std::vector<T> w;
    for (int i = 0; i < n; ++i) {
      Quat<T> p = perturbed(c, rng, T(0.3));
      p.coeffs() *= (i % 2 ? T(-1) : T(1)) * uniform(rng, T(0.1), T(10));
      q.push_back(p);
      w.push_back(uniform(rng, T(0.1), T(2)));
    }
    const Quat<T> m = eigrot::quat_mean(q.data(), w.data(), n);
    CHECK(is_canonical(m));
    CHECK(std::abs(m.coeffs().norm() - T(1)) <= tol<T>());
    const double c0 = chordal_cost(q, w, m);
    for (int k = 0; k < 10; ++k)
      CHECK(chordal_cost(q, w, perturbed(m, rng, T(1e-2))) >= c0 - 1e-5 * (1 + c0));
    if (n == 1) {
      Quat<T> u = q[0];
      u.coeffs() /= u.coeffs().norm();
      CHECK(rotation_diff(m, u) <= tol<T>());
    }
  }
}

TEST_CASE_TEMPLATE("quat_mean: sums add up, errors give NaN", T, EIGROT_SCALARS) {
  Rng rng = make_rng(12);
  std::vector<Quat<T>> q;
  for (int i = 0; i < 100; ++i) q.push_back(perturbed(random_quat<T>(rng), rng, T(0.1)));
  eigrot::QuatMeanSums all, a, b;
  for (std::size_t i = 0; i < 100; ++i) {
    CHECK(all.add(q[i], T(1)));
    CHECK((i < 37 ? a : b).add(q[i], T(1)));
  }
  a.add(b);
  for (int k = 0; k < eigrot::kQuatMeanSums; ++k) CHECK(a.s[k] == doctest::Approx(all.s[k]));
  CHECK(all.weight() == doctest::Approx(100.0));
  CHECK(rotation_diff(eigrot::quat_mean_from_sums<T>(a), eigrot::quat_mean_from_sums<T>(all)) <=
        tol<T>());
  eigrot::QuatMeanSums z;
  CHECK_FALSE(z.add(Quat<T>(0, 0, 0, 0)));
  CHECK(std::isnan(eigrot::quat_mean_from_sums<T>(z).w()));  // no weight
  const T negw[2] = {T(1), T(-1)};
  CHECK(std::isnan(eigrot::quat_mean(q.data(), negw, 2).w()));
  const T zw[2] = {T(0), T(0)};
  CHECK(std::isnan(eigrot::quat_mean(q.data(), zw, 2).w()));
  Quat<T> qn[2] = {q[0], Quat<T>(std::numeric_limits<T>::quiet_NaN(), 0, 0, 0)};
  CHECK(std::isnan(eigrot::quat_mean(qn, static_cast<const T*>(nullptr), 2).w()));
  // tiny and huge quaternions count as their directions
  Quat<T> s[2] = {q[0], q[1]};
  s[0].coeffs() *= std::is_same_v<T, float> ? T(1e-30) : T(1e-300);
  s[1].coeffs() *= std::is_same_v<T, float> ? T(1e30) : T(1e300);
  CHECK(rotation_diff(eigrot::quat_mean(s, static_cast<const T*>(nullptr), 2),
                      eigrot::quat_mean(q.data(), static_cast<const T*>(nullptr), 2)) <=
        tol<T>());
}

// ---------------------------------------------------------------------------
// align_vectors

TEST_CASE_TEMPLATE("align_vectors minimises the Wahba loss (Kabsch) and gives scipy's sensitivity",
                   T, EIGROT_SCALARS) {
  Rng rng = make_rng(14);
  for (int rep = 0; rep < 20; ++rep) {
    const int n = 2 + rep;
    const Quat<T> qt = random_quat<T>(rng);
    std::vector<Vec3<T>> a, b;
    std::vector<T> w;
    for (int i = 0; i < n; ++i) {
      const Vec3<T> bi = random_unit<T>(rng) * uniform(rng, T(0.5), T(2));
      b.push_back(bi);
      a.push_back(ref_rotate(q4(qt), bi) + T(0.05) * random_unit<T>(rng));
      w.push_back(uniform(rng, T(0.1), T(2)));
    }
    const auto r = eigrot::align_vectors(a.data(), b.data(), w.data(), n);
    CHECK(r.status == eigrot::AlignStatus::ok);
    CHECK(is_canonical(r.q));
    const double l0 = wahba(a, b, w, r.q);
    for (int k = 0; k < 10; ++k)
      CHECK(wahba(a, b, w, perturbed(r.q, rng, T(1e-2))) >= l0 - 1e-5 * (1 + l0));
    CHECK(double(r.rssd) == doctest::Approx(std::sqrt(l0)).epsilon(1e-4));
    if (n >= 3) CHECK(rotation_diff(r.q, qt) <= T(0.1));
    // the sensitivity is symmetric positive definite
    CHECK(max_abs_diff(r.sensitivity, Mat3<T>(r.sensitivity.transpose())) <= tol<T>());
    if (n >= 3) CHECK(r.sensitivity.determinant() > T(0));
  }
}

TEST_CASE_TEMPLATE("align_vectors: one pair is the shortest arc, anti-parallel included", T,
                   EIGROT_SCALARS) {
  const Vec3<T> cases[][2] = {
      {Vec3<T>(1, 0, 0), Vec3<T>(0, 1, 0)},  {Vec3<T>(1, 0, 0), Vec3<T>(1, 0, 0)},
      {Vec3<T>(1, 0, 0), Vec3<T>(-1, 0, 0)}, {Vec3<T>(1, 2, 3), Vec3<T>(-2, -4, -6)},
      {Vec3<T>(0, 0, 1), Vec3<T>(0, 0, -1)}, {Vec3<T>(3, -1, 2), Vec3<T>(0.5, 4, -1)}};
  for (const auto& c : cases) {
    const auto r = eigrot::align_vectors(&c[0], &c[1], static_cast<const T*>(nullptr), 1);
    CHECK(r.status == eigrot::AlignStatus::ok);
    const Vec3<T> rb = ref_rotate(q4(r.q), Vec3<T>(c[1].normalized()));
    CHECK(max_abs_diff(rb, Vec3<T>(c[0].normalized())) <= tol<T>());
    // shortest: the rotation axis is perpendicular to both vectors
    CHECK(std::abs(r.q.vec().dot(c[0])) <= tol<T>() * c[0].norm());
    CHECK(std::abs(r.q.vec().dot(c[1])) <= tol<T>() * c[1].norm());
    CHECK(std::isnan(r.sensitivity(0, 0)));
  }
  // exactly anti-parallel: a half turn about e_i x a, i = argmin |a_i| (scipy's axis)
  const Vec3<T> a(0.6f, 0.0f, 0.8f), b(-0.6f, 0.0f, -0.8f);
  const auto r = eigrot::align_vectors(&a, &b, static_cast<const T*>(nullptr), 1);
  const Vec3<T> axis = Vec3<T>::UnitY().cross(a).normalized();
  CHECK(rotation_diff(r.q, Quat<T>(0, axis[0], axis[1], axis[2])) <= tol<T>());
}

TEST_CASE_TEMPLATE("align_vectors: an infinite weight aligns that pair exactly", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(15);
  const T inf = std::numeric_limits<T>::infinity();
  for (int rep = 0; rep < 10; ++rep) {
    const int n = 2 + rep;
    std::vector<Vec3<T>> a, b;
    std::vector<T> w;
    for (int i = 0; i < n; ++i) {
      a.push_back(random_unit<T>(rng) * uniform(rng, T(0.5), T(2)));
      b.push_back(random_unit<T>(rng));
      w.push_back(uniform(rng, T(0.1), T(2)));
    }
    const int k = rep % n;
    w[static_cast<std::size_t>(k)] = inf;
    const auto r = eigrot::align_vectors(a.data(), b.data(), w.data(), n);
    CHECK(r.status == eigrot::AlignStatus::ok);
    const Vec3<T> rb = ref_rotate(q4(r.q), b[static_cast<std::size_t>(k)]);
    CHECK(max_abs_diff(rb, Vec3<T>(a[static_cast<std::size_t>(k)].normalized())) <=
          T(4) * tol<T>());
    // best among the rotations that keep the primary pair aligned: R_p(phi) R
    const Vec3<T> p = a[static_cast<std::size_t>(k)].normalized();
    const double l0 = wahba(a, b, w, r.q);
    for (T phi : {T(-1e-2), T(1e-2), T(0.5)}) {
      const Quat<T> qp(Eigen::AngleAxis<T>(phi, p));
      CHECK(wahba(a, b, w, Quat<T>(qp * r.q)) >= l0 - 1e-5 * (1 + l0));
    }
    CHECK(double(r.rssd) == doctest::Approx(std::sqrt(l0)).epsilon(1e-4));
  }
  // errors
  const Vec3<T> a2[2] = {Vec3<T>(1, 0, 0), Vec3<T>(0, 1, 0)};
  const T two_inf[2] = {inf, inf}, neg[2] = {T(1), T(-1)}, zinf[2] = {inf, T(1)};
  CHECK(eigrot::align_vectors(a2, a2, two_inf, 2).status ==
        eigrot::AlignStatus::several_infinite);
  CHECK(eigrot::align_vectors(a2, a2, neg, 2).status == eigrot::AlignStatus::negative_weight);
  const Vec3<T> z2[2] = {Vec3<T>(0, 0, 0), Vec3<T>(0, 1, 0)};
  CHECK(eigrot::align_vectors(z2, a2, zinf, 2).status == eigrot::AlignStatus::zero_primary);
  const Vec3<T> nan2[2] = {Vec3<T>(std::numeric_limits<T>::quiet_NaN(), 0, 0), Vec3<T>(0, 1, 0)};
  CHECK(std::isnan(eigrot::align_vectors(nan2, a2, static_cast<const T*>(nullptr), 2).q.w()));
}

TEST_CASE("quat_mean_sums_ok and align_sums_status: the callers' tests of packed sums") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // quat_mean: a mean exists for no negative weight and a non-zero total weight
  eigrot::QuatMeanSums m;
  CHECK_FALSE(eigrot::quat_mean_sums_ok(m.s));  // no weight at all
  CHECK(m.add(Quat<double>(1, 2, 3, 4), 0.0));
  CHECK_FALSE(eigrot::quat_mean_sums_ok(m.s));  // all weights zero
  CHECK(m.add(Quat<double>(0, 1, 0, 0), 2.0));
  CHECK(eigrot::quat_mean_sums_ok(m.s));
  CHECK(m.add(Quat<double>(0, 0, 1, 0), -1.0));
  CHECK_FALSE(eigrot::quat_mean_sums_ok(m.s));  // a negative weight, whatever the total
  eigrot::QuatMeanSums n;
  CHECK(n.add(Quat<double>(nan, 0, 0, 0)));
  CHECK(eigrot::quat_mean_sums_ok(n.s));  // NaN passes: its mean is NaN
  // align_vectors: the errors of align_vectors_from_sums, zero primary vectors
  // also where other sums are not finite
  using S = eigrot::AlignStatus;
  const auto status = [](std::initializer_list<std::array<double, 7>> pairs) {
    eigrot::AlignSums a;  // each pair: a (3), b (3), weight
    for (const auto& p : pairs)
      a.add(Vec3<double>(p[0], p[1], p[2]), Vec3<double>(p[3], p[4], p[5]), p[6]);
    CHECK(eigrot::align_vectors_from_sums<double>(a.s).status ==
          (eigrot::align_sums_status(a.s) == S::zero_primary && !std::isfinite(a.s[0])
               ? S::ok : eigrot::align_sums_status(a.s)));
    return eigrot::align_sums_status(a.s);
  };
  CHECK(status({{1, 0, 0, 0, 1, 0, 1}, {0, 1, 0, 1, 0, 0, 1}}) == S::ok);
  CHECK(status({{1, 0, 0, 0, 1, 0, 1}}) == S::ok);                          // one pair
  CHECK(status({{0, 0, 0, 0, 1, 0, 1}}) == S::zero_primary);                // its a is zero
  CHECK(status({{1, 0, 0, 0, 0, 0, 1}}) == S::zero_primary);                // its b is zero
  CHECK(status({{0, 0, 0, 0, 1, 0, 1}, {0, 1, 0, 1, 0, 0, 1}}) == S::ok);   // not primary
  CHECK(status({{0, 0, 0, 0, 1, 0, inf}, {0, 1, 0, 1, 0, 0, 1}}) == S::zero_primary);
  CHECK(status({{1, 0, 0, 0, 1, 0, inf}, {0, 1, 0, 1, 0, 0, inf}}) == S::several_infinite);
  CHECK(status({{1, 0, 0, 0, 1, 0, -1}, {0, 1, 0, 1, 0, 0, inf}}) == S::negative_weight);
  CHECK(status({{0, 0, 0, 0, 1, 0, inf}, {nan, 1, 0, 1, 0, 0, 1}}) == S::zero_primary);
  CHECK(status({{nan, 0, 0, 0, 1, 0, 1}}) == S::ok);  // NaN: no error, NaN results
}

// ---------------------------------------------------------------------------
// Random rotations

TEST_CASE_TEMPLATE("quat_from_uniforms: unit, canonical, uniform angle law", T, EIGROT_SCALARS) {
  Rng rng = make_rng(17);
  const int n = 20000;
  int below_half_pi = 0;
  for (int i = 0; i < n; ++i) {
    const Quat<T> q = eigrot::quat_from_uniforms(uniform(rng, T(0), T(1)), uniform(rng, T(0), T(1)),
                                                 uniform(rng, T(0), T(1)));
    CHECK(std::abs(q.coeffs().norm() - T(1)) <= tol<T>());
    CHECK(is_canonical(q));
    const T angle = T(2) * std::atan2(q.vec().norm(), q.w());
    below_half_pi += angle < pi<T>() / 2 ? 1 : 0;
  }
  // P(angle < pi/2) = (pi/2 - 1) / pi = 0.18169...; 5 standard deviations of a binomial
  const double p = (M_PI / 2 - 1) / M_PI;
  CHECK(std::abs(below_half_pi / double(n) - p) <= 5 * std::sqrt(p * (1 - p) / n));
}
