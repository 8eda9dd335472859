// Tests of eigrot/algebra.hpp and eigrot/rodrigues.hpp and their batch
// kernels (eigrot/batch/algebra.hpp, batch/rodrigues.hpp), float and double:
// definitions (slerp = p (p^-1 q)^t, power laws, exp(log q) = q), edge cases
// (t = 0 and 1 exact, nearly equal and opposite inputs, half turns,
// anti-parallel vectors), and batch == single bit for bit.
#include "eigrot/algebra.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "eigrot/batch/algebra.hpp"
#include "eigrot/batch/rodrigues.hpp"
#include "eigrot/rodrigues.hpp"
#include "helpers.hpp"

using namespace eigrot_test;
using eigrot::index_t;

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

TEST_CASE_TEMPLATE("MRP and Gibbs: definitions and half turns", T, EIGROT_SCALARS) {
  Rng rng = make_rng(19);
  for (int k = 0; k < 200; ++k) {
    const Quat<T> q = random_quat<T>(rng);
    const Vec3<T> p = eigrot::quat_to_mrp(q);
    CHECK(p.norm() <= T(1) + tol<T>(4));
    CHECK(rotation_diff(eigrot::mrp_to_quat(p), q) <= tol<T>(16));
    // shadow: -p / |p|^2 is the same rotation
    const Vec3<T> s = -p / p.squaredNorm();
    CHECK(rotation_diff(eigrot::mrp_to_quat(s), q) <= tol<T>(16));
    const Vec3<T> g = eigrot::quat_to_gibbs(q);
    CHECK(max_abs_diff(Vec3<T>(g * q.w()), Vec3<T>(q.vec())) <= tol<T>(4) * g.norm() + tol<T>(4));
    CHECK(rotation_diff(eigrot::gibbs_to_quat(g), q) <= tol<T>(16));
    CHECK(max_abs_diff(eigrot::gibbs_to_matrix(g), eigrot::quat_to_matrix(q)) <= tol<T>(16));
  }
  const T inf = std::numeric_limits<T>::infinity();
  const Vec3<T> gh = eigrot::quat_to_gibbs(Quat<T>(T(0), T(0), T(-1), T(0)));
  CHECK(gh[0] == T(0));
  CHECK(gh[1] == inf);
  CHECK(gh[2] == T(0));
  const Quat<T> back = eigrot::gibbs_to_quat(gh);
  CHECK(back.y() == T(1));
  const Vec3<T> ph = eigrot::quat_to_mrp(Quat<T>(T(0), T(0), T(0), T(1)));
  CHECK(ph[2] == T(1));
}

TEST_CASE_TEMPLATE("batch kernels equal the single functions bit for bit, broadcasting included",
                   T, EIGROT_SCALARS) {
  Rng rng = make_rng(20);
  constexpr index_t n = 37;
  T p[4 * n], q[4 * n], t[n], v[3 * n], m[9 * n], o[4 * n], o2[9 * n];
  for (index_t i = 0; i < n; ++i) {
    const Quat<T> a = random_quat<T>(rng), b = random_quat<T>(rng);
    eigrot::store_quat(a, &p[4 * i]);
    eigrot::store_quat(b, &q[4 * i]);
    t[i] = uniform<T>(rng, T(-1), T(2));
    eigrot::store_vec(Vec3<T>(random_unit<T>(rng)), &v[3 * i]);
    eigrot::store_mat(eigrot::quat_to_matrix(b), &m[9 * i]);
  }
  auto same4 = [&](const Quat<T>& want, index_t i) {
    T w[4];
    eigrot::store_quat(want, w);
    return std::memcmp(w, &o[4 * i], sizeof w) == 0;
  };
  CHECK(!eigrot::batch::quat_slerp(p, 4, q, 4, t, 1, o, n));
  for (index_t i = 0; i < n; ++i)
    CHECK(same4(eigrot::quat_slerp(eigrot::load_quat(&p[4 * i]), eigrot::load_quat(&q[4 * i]),
                                   t[i]), i));
  CHECK(!eigrot::batch::quat_slerp(p, 0, q, 4, t, 0, o, n));
  for (index_t i = 0; i < n; ++i)
    CHECK(same4(eigrot::quat_slerp(eigrot::load_quat(&p[0]), eigrot::load_quat(&q[4 * i]), t[0]),
                i));
  CHECK(!eigrot::batch::quat_power(q, 4, t, 1, o, n));
  for (index_t i = 0; i < n; ++i)
    CHECK(same4(eigrot::quat_power(eigrot::load_quat(&q[4 * i]), t[i]), i));
  CHECK(!eigrot::batch::quat_log(q, o, n));
  for (index_t i = 0; i < n; ++i) CHECK(same4(eigrot::quat_log(eigrot::load_quat(&q[4 * i])), i));
  eigrot::batch::quat_exp(q, o, n);
  for (index_t i = 0; i < n; ++i) CHECK(same4(eigrot::quat_exp(eigrot::load_quat(&q[4 * i])), i));
  CHECK(!eigrot::batch::quat_between(v, 3, v + 3, 0, o, n));
  for (index_t i = 0; i < n; ++i)
    CHECK(same4(eigrot::quat_between(eigrot::load_vec(&v[3 * i]), eigrot::load_vec(&v[3])), i));
  T a[n];
  CHECK(!eigrot::batch::quat_angle(p, 4, q, 4, a, n));
  for (index_t i = 0; i < n; ++i)
    CHECK(a[i] == eigrot::quat_angle(eigrot::load_quat(&p[4 * i]), eigrot::load_quat(&q[4 * i])));
  CHECK(!eigrot::batch::matrix_angle(m, 0, m, 9, a, n, true));
  for (index_t i = 0; i < n; ++i)
    CHECK(a[i] == eigrot::matrix_angle(eigrot::load_mat(&m[0]), eigrot::load_mat(&m[9 * i])));
  CHECK(!eigrot::batch::quat_to_mrp(q, o, n));
  for (index_t i = 0; i < n; ++i) {
    const Vec3<T> want = eigrot::quat_to_mrp(eigrot::load_quat(&q[4 * i]));
    for (int k = 0; k < 3; ++k) CHECK(same_bits(o[3 * i + k], want[k]));
  }
  eigrot::batch::mrp_to_matrix(v, o2, n);
  for (index_t i = 0; i < n; ++i) {
    const Mat3<T> want = eigrot::mrp_to_matrix(eigrot::load_vec(&v[3 * i]));
    CHECK(max_abs_diff(eigrot::load_mat(&o2[9 * i]), want) == T(0));
  }
  CHECK(!eigrot::batch::matrix_to_gibbs(m, o, n));
  for (index_t i = 0; i < n; ++i) {
    const Vec3<T> want = eigrot::matrix_to_gibbs(eigrot::load_mat(&m[9 * i]));
    for (int k = 0; k < 3; ++k) CHECK(same_bits(o[3 * i + k], want[k]));
  }
}

TEST_CASE_TEMPLATE("batch kernels report zero inputs, name the argument, and rescale", T,
                   EIGROT_SCALARS) {
  T p[8] = {T(1), T(0), T(0), T(0), T(0), T(0), T(0), T(0)};
  T q[8] = {T(0), T(0), T(0), T(0), T(1), T(2), T(3), T(4)};
  T t[1] = {T(0.5)};
  T o[8];
  int which = -1;
  const eigrot::BatchStatus st =
      eigrot::batch::quat_slerp(p, 4, q, 4, t, 0, o, 2, &which);
  CHECK(st.count == 2);
  CHECK(st.first == 0);
  CHECK(which == 1);  // element 0: q is zero
  CHECK(std::isnan(o[0]));
  const T big = std::is_same_v<T, float> ? T(1e30) : T(1e300);
  T h[4] = {big, big, T(0), T(0)};
  T r[4];
  CHECK(!eigrot::batch::quat_log(h, r, 1));
  CHECK(r[1] == doctest::Approx(double(pi<T>()) / 4));
  T s[3];
  CHECK(!eigrot::batch::quat_to_gibbs(h, s, 1));
  CHECK(s[0] == T(1));
  // quat_continuous over series of 3
  T series[24] = {1, 0, 0, 0, -1, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0};
  T out[24];
  eigrot::batch::quat_continuous(series, out, 2, 3);
  CHECK(out[4] == T(1));
  CHECK(out[8] == T(1));
  CHECK(out[12] == T(0));
  CHECK(out[17] == T(1));
}
