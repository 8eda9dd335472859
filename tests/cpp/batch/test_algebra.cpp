// Tests of eigrot/batch/algebra.hpp: slerp, power, exp / log, between,
// angles and quat_continuous in batches equal the single functions of
// eigrot/algebra.hpp bit for bit (broadcasting included); zero inputs are
// reported with the argument they came in, huge ones rescaled. Float and double.
#include "eigrot/batch/algebra.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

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

TEST_CASE_TEMPLATE("quat_power: short batches (element by element) equal long ones bit for bit",
                   T, EIGROT_SCALARS) {
  Rng rng = make_rng(29);
  constexpr index_t num = 2 * eigrot::batch::detail::kBlock + 5;
  std::vector<T> q(4 * num), t(num);
  for (index_t i = 0; i < num; ++i) {
    eigrot::store_quat(random_quat<T>(rng), &q[static_cast<std::size_t>(4 * i)]);
    t[static_cast<std::size_t>(i)] = uniform<T>(rng, T(-3), T(3));
  }
  // the odd elements among the first few: zero, huge, tiny, non-unit, NaN, v = 0, large t
  for (std::size_t k = 0; k < 4; ++k) q[4 * 1 + k] = T(0);
  for (std::size_t k = 0; k < 4; ++k) q[4 * 2 + k] *= std::numeric_limits<T>::max() / T(4);
  for (std::size_t k = 0; k < 4; ++k) q[4 * 3 + k] *= std::numeric_limits<T>::min();
  for (std::size_t k = 0; k < 4; ++k) q[4 * 4 + k] *= T(3);
  q[4 * 5 + 2] = std::numeric_limits<T>::quiet_NaN();
  q[4 * 6 + 1] = q[4 * 6 + 2] = q[4 * 6 + 3] = T(0);
  t[0] = T(1e6);
  const index_t short_n = eigrot::batch::detail::kBlock / 2 - 1;
  for (index_t t_step : {index_t(1), index_t(0)}) {
    std::vector<T> lng(4 * num, T(-7));
    const eigrot::BatchStatus b = eigrot::batch::quat_power(q.data(), 4, t.data(), t_step,
                                                            lng.data(), num);
    CHECK(b.count == 1);
    CHECK(b.first == 1);
    for (index_t n = 1; n <= short_n; ++n) {
      CAPTURE(n);
      CAPTURE(t_step);
      const auto m = static_cast<std::size_t>(4 * n);
      std::vector<T> sht(m + 1, T(-7));
      const eigrot::BatchStatus a = eigrot::batch::quat_power(q.data(), 4, t.data(), t_step,
                                                              sht.data(), n);
      CHECK(std::memcmp(sht.data(), lng.data(), m * sizeof(T)) == 0);
      CHECK(sht[m] == T(-7));
      CHECK(a.count == (n > 1 ? 1 : 0));
      CHECK(a.first == (n > 1 ? 1 : -1));
    }
    // a broadcast quaternion (step 0)
    std::vector<T> l0(4 * num), s0(4 * 3);
    eigrot::batch::quat_power(q.data() + 4 * 4, 0, t.data(), 1, l0.data(), num);
    eigrot::batch::quat_power(q.data() + 4 * 4, 0, t.data(), 1, s0.data(), 3);
    CHECK(std::memcmp(s0.data(), l0.data(), s0.size() * sizeof(T)) == 0);
  }
}
