// Tests of eigrot/batch/algebra.hpp: slerp, power, exp / log, between,
// angles and quat_continuous in batches equal the single functions of
// eigrot/algebra.hpp bit for bit (broadcasting included); zero inputs are
// reported with the argument they came in, huge ones rescaled. Float and double.
#include "eigrot/batch/algebra.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <type_traits>

#include "eigrot/algebra.hpp"
#include "helpers.hpp"

using namespace eigrot_test;
using eigrot::index_t;

TEST_CASE_TEMPLATE("batch kernels equal the single functions bit for bit, broadcasting included",
                   T, EIGROT_SCALARS) {
  Rng rng = make_rng(20);
  constexpr index_t n = 37;
  T p[4 * n], q[4 * n], t[n], v[3 * n], m[9 * n], o[4 * n];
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
  // quat_continuous over series of 3
  T series[24] = {1, 0, 0, 0, -1, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0};
  T out[24];
  eigrot::batch::quat_continuous(series, out, 2, 3);
  CHECK(out[4] == T(1));
  CHECK(out[8] == T(1));
  CHECK(out[12] == T(0));
  CHECK(out[17] == T(1));
}
