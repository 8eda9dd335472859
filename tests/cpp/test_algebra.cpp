// Tests of eigrot/algebra.hpp, float and double: definitions (slerp =
// p (p^-1 q)^t, power laws, exp(log q) = q), edge cases (t = 0 and 1 exact,
// nearly equal and opposite inputs, anti-parallel vectors). Rodrigues
// parameters: test_rodrigues.cpp; the batch kernels: batch/test_algebra.cpp.
#include "eigrot/algebra.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <type_traits>

#include "helpers.hpp"

using namespace eigrot_test;

namespace {
template <class T>
Quat<T> mul_n(const Quat<T>& q, int n) {
  Quat<T> r(T(1), T(0), T(0), T(0));
  const Quat<T> b = n >= 0 ? q : eigrot::quat_inverse(q);
  for (int i = 0; i < (n >= 0 ? n : -n); ++i) r = r * b;
  return r;
}
}  // namespace

TEST_CASE_TEMPLATE("slerp: exact endpoints, shortest path, geodesic", T, EIGROT_SCALARS) {
  Rng rng = make_rng(15);
  for (int k = 0; k < 200; ++k) {
    const Quat<T> p = random_quat<T>(rng), q = random_quat<T>(rng);
    const Quat<T> s0 = eigrot::quat_slerp(p, q, T(0));
    CHECK(max_abs_diff(s0, eigrot::quat_normalize(p)) == T(0));
    const Quat<T> s1 = eigrot::quat_slerp(p, q, T(1));
    const T sign = eigrot::quat_dot(p, q) < T(0) ? T(-1) : T(1);
    Quat<T> qs = eigrot::quat_normalize(q);
    qs.coeffs() *= sign;
    CHECK(max_abs_diff(s1, qs) == T(0));
    const T d = eigrot::quat_angle(p, q);
    CHECK(d <= pi<T>());
    for (T t : {T(0.25), T(0.5), T(0.8)}) {
      const Quat<T> s = eigrot::quat_slerp(p, q, t);
      CHECK(std::abs(eigrot::quat_angle(p, s) - t * d) <= tol<T>(64));
      CHECK(std::abs(eigrot::quat_angle(s, q) - (T(1) - t) * d) <= tol<T>(64));
      // definition: p (p^-1 q')^t with the general power
      const Quat<T> r = eigrot::quat_power(Quat<T>(p.conjugate() * qs), t);
      CHECK(max_abs_diff(s, Quat<T>(p * r)) <= tol<T>(32));
    }
  }
}

TEST_CASE_TEMPLATE("slerp: nearly equal inputs have no 0/0", T, EIGROT_SCALARS) {
  const Quat<T> p = eigrot::quat_normalize(Quat<T>(T(0.3), T(-0.2), T(0.9), T(0.1)));
  const Quat<T> d(T(1), T(1e-20), T(0), T(0));  // a relative rotation below rounding
  const Quat<T> q = p * d;
  const Quat<T> s = eigrot::quat_slerp(p, q, T(0.5));
  CHECK(std::isfinite(s.w()));
  CHECK(max_abs_diff(s, p) <= tol<T>(4));
  const Quat<T> same = eigrot::quat_slerp(p, p, T(0.3));
  CHECK(max_abs_diff(same, p) <= tol<T>(2));
}

TEST_CASE_TEMPLATE("power: integer exponents are repeated products, t = 0 exactly 1", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(16);
  for (int k = 0; k < 100; ++k) {
    Quat<T> q = random_quat<T>(rng);
    q.coeffs() *= uniform<T>(rng, T(0.5), T(1.5));
    const Quat<T> one = eigrot::quat_power(q, T(0));
    CHECK(one.w() == T(1));
    CHECK(one.vec().cwiseAbs().maxCoeff() == T(0));
    for (int n : {-3, -1, 1, 2, 4}) {
      const Quat<T> want = mul_n(q, n);
      const T scale = std::max(T(1), want.coeffs().cwiseAbs().maxCoeff());
      CHECK(max_abs_diff(eigrot::quat_power(q, T(n)), want) <= tol<T>(64) * scale);
    }
    const Quat<T> h = eigrot::quat_power(q, T(0.5));
    CHECK(max_abs_diff(Quat<T>(h * h), q) <= tol<T>(32));
  }
}

TEST_CASE_TEMPLATE("exp and log", T, EIGROT_SCALARS) {
  Rng rng = make_rng(17);
  for (int k = 0; k < 100; ++k) {
    Quat<T> q = random_quat<T>(rng);
    q.coeffs() *= uniform<T>(rng, T(0.1), T(5));
    CHECK(max_abs_diff(eigrot::quat_exp(eigrot::quat_log(q)), q) <= tol<T>(64));
  }
  const Quat<T> l = eigrot::quat_log(Quat<T>(T(-2), T(0), T(0), T(0)));
  CHECK(l.x() == doctest::Approx(double(pi<T>())));
  CHECK(l.w() == doctest::Approx(std::log(2.0)));
  const Quat<T> e = eigrot::quat_exp(Quat<T>(T(0), T(0), T(0), T(0)));
  CHECK(e.w() == T(1));
  CHECK(e.x() == T(0));
}

TEST_CASE_TEMPLATE("quat_angle: tiny angles resolved, acos would give 0", T, EIGROT_SCALARS) {
  const Quat<T> p(T(1), T(0), T(0), T(0));
  const T a = std::is_same_v<T, float> ? T(1e-6) : T(1e-12);
  const Quat<T> q(std::cos(a / 2), std::sin(a / 2), T(0), T(0));
  CHECK(eigrot::quat_angle(p, q) == doctest::Approx(double(a)).epsilon(1e-4));
  const Quat<T> h(T(0), T(0), T(1), T(0));
  CHECK(eigrot::quat_angle(p, h) == pi<T>());
  const Quat<T> mh(T(0), T(0), T(-3), T(0));
  CHECK(eigrot::quat_angle(h, mh) == T(0));
  const Mat3<T> A = eigrot::quat_to_matrix(q);
  CHECK(eigrot::matrix_angle(Mat3<T>(Mat3<T>::Identity()), A) ==
        doctest::Approx(double(a)).epsilon(1e-2));
}

TEST_CASE_TEMPLATE("quat_between: general, parallel, anti-parallel", T, EIGROT_SCALARS) {
  Rng rng = make_rng(18);
  for (int k = 0; k < 200; ++k) {
    const Vec3<T> u = random_unit<T>(rng) * uniform<T>(rng, T(0.1), T(10));
    const Vec3<T> v = random_unit<T>(rng);
    const Quat<T> q = eigrot::quat_between(u, v);
    CHECK(q.w() >= T(0));
    CHECK(max_abs_diff(Vec3<T>(eigrot::quat_rotate(q, u) / u.norm()), v) <= tol<T>(32));
  }
  const Vec3<T> x(T(1), T(0), T(0)), z(T(0), T(0), T(1));
  const Quat<T> qx = eigrot::quat_between(x, Vec3<T>(-x));
  CHECK(qx.w() == T(0));
  CHECK(qx.z() == T(1));
  const Quat<T> qz = eigrot::quat_between(z, Vec3<T>(-z));
  CHECK(qz.y() == T(1));
  const Quat<T> id = eigrot::quat_between(x, Vec3<T>(T(2) * x));
  CHECK(id.w() == T(1));
  CHECK(id.vec().cwiseAbs().maxCoeff() == T(0));
}

