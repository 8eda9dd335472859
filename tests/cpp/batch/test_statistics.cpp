// Tests of eigrot/batch/statistics.hpp: the grouped sums of the quaternion
// mean and of align_vectors equal the single-set sums (every length, several
// groups, a rescaled element, a zero quaternion flagging its group), the
// finished results equal the single-set function, and the sums of two halves
// add up to the sums of the whole. Float and double.
#include "eigrot/batch/statistics.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include "eigrot/statistics.hpp"
#include "helpers.hpp"

using namespace eigrot_test;

TEST_CASE_TEMPLATE("batch quat_mean_sums equals the single-set sums, every length and group",
                   T, EIGROT_SCALARS) {
  Rng rng = make_rng(13);
  for (int m : {1, 2, 15, 16, 17, 33, 100}) {
    const int groups = 3;
    std::vector<T> q(static_cast<std::size_t>(4 * m * groups)), w(static_cast<std::size_t>(m * groups));
    for (auto& v : q) v = uniform(rng, T(-1), T(1));
    for (auto& v : w) v = uniform(rng, T(0), T(2));
    q[5] = std::is_same_v<T, float> ? T(1e-35) : T(1e-200);  // one rescaled element
    std::vector<T> out(static_cast<std::size_t>(eigrot::kQuatMeanSums * groups));
    const auto st =
        eigrot::batch::quat_mean_sums(q.data(), 4 * m, w.data(), m, groups, m, out.data());
    CHECK_FALSE(st);
    for (int g = 0; g < groups; ++g) {
      eigrot::QuatMeanSums s;
      for (int i = 0; i < m; ++i)
        s.add(eigrot::load_quat(&q[static_cast<std::size_t>(4 * (g * m + i))]),
              w[static_cast<std::size_t>(g * m + i)]);
      for (int k = 0; k < eigrot::kQuatMeanSums; ++k)
        CHECK(double(out[static_cast<std::size_t>(eigrot::kQuatMeanSums * g + k)]) ==
              doctest::Approx(s.s[k]).epsilon(std::is_same_v<T, float> ? 1e-6 : 1e-13));
    }
    T mq[4 * 3];
    eigrot::batch::quat_mean_finish(out.data(), mq, groups);
    CHECK(std::abs(Eigen::Map<Eigen::Matrix<T, 4, 1>>(mq).norm() - T(1)) <= tol<T>());
  }
  // a zero quaternion flags its group and sets its sums to NaN
  std::vector<T> q(8 * 2, T(0.5));
  for (int k = 0; k < 4; ++k) q[static_cast<std::size_t>(8 + 4 + k)] = T(0);
  std::vector<T> out(static_cast<std::size_t>(2 * eigrot::kQuatMeanSums));
  const auto st = eigrot::batch::quat_mean_sums(q.data(), 8, static_cast<const T*>(nullptr), 0,
                                                2, 2, out.data());
  CHECK(st.count == 1);
  CHECK(st.first == 1);
  CHECK(std::isnan(out[static_cast<std::size_t>(eigrot::kQuatMeanSums)]));
  CHECK_FALSE(std::isnan(out[0]));
}

TEST_CASE_TEMPLATE("batch align kernels equal the single-set function; sums add up", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(16);
  for (int m : {1, 3, 16, 17, 40}) {
    const int groups = 3;
    std::vector<T> a(static_cast<std::size_t>(3 * m * groups)), b(a.size()),
        w(static_cast<std::size_t>(m * groups));
    for (auto& v : a) v = uniform(rng, T(-2), T(2));
    for (auto& v : b) v = uniform(rng, T(-2), T(2));
    for (auto& v : w) v = uniform(rng, T(0), T(2));
    if (m > 2) w[1] = std::numeric_limits<T>::infinity();  // group 0: one infinite weight
    std::vector<T> sums(static_cast<std::size_t>(eigrot::kAlignSums * groups));
    eigrot::batch::align_vectors_sums(a.data(), 3 * m, b.data(), 3 * m, w.data(), m, groups, m,
                                      sums.data());
    std::vector<T> q(static_cast<std::size_t>(4 * groups)), rs(static_cast<std::size_t>(groups)),
        sens(static_cast<std::size_t>(9 * groups)), rssd(static_cast<std::size_t>(groups));
    eigrot::batch::align_vectors_finish(sums.data(), q.data(), rs.data(), sens.data(), groups);
    eigrot::batch::align_vectors_rssd(a.data(), 3 * m, b.data(), 3 * m, w.data(), m, q.data(), 4,
                                      groups, m, rssd.data());
    for (int g = 0; g < groups; ++g) {
      std::vector<Vec3<T>> av, bv;
      for (int i = 0; i < m; ++i) {
        av.push_back(eigrot::load_vec(&a[static_cast<std::size_t>(3 * (g * m + i))]));
        bv.push_back(eigrot::load_vec(&b[static_cast<std::size_t>(3 * (g * m + i))]));
      }
      const auto r = eigrot::align_vectors(av.data(), bv.data(), &w[static_cast<std::size_t>(g * m)], m);
      const Quat<T> qb = eigrot::load_quat(&q[static_cast<std::size_t>(4 * g)]);
      CHECK(rotation_diff(qb, r.q) <= T(10) * tol<T>());
      CHECK(double(rssd[static_cast<std::size_t>(g)]) ==
            doctest::Approx(double(r.rssd)).epsilon(std::is_same_v<T, float> ? 1e-4 : 1e-10));
    }
    // the sums of two halves add up to the sums of the whole (group 2)
    if (m >= 2) {
      const int h = m / 2;
      const std::size_t off = static_cast<std::size_t>(2 * m);
      std::vector<T> s1(eigrot::kAlignSums), s2(eigrot::kAlignSums);
      eigrot::batch::align_vectors_sums(&a[3 * off], 0, &b[3 * off], 0, &w[off], 0, 1, h,
                                        s1.data());
      eigrot::batch::align_vectors_sums(&a[3 * off + 3 * std::size_t(h)], 0,
                                        &b[3 * off + 3 * std::size_t(h)], 0, &w[off + std::size_t(h)],
                                        0, 1, m - h, s2.data());
      for (int k = 0; k < eigrot::kAlignSums; ++k)
        CHECK(double(s1[std::size_t(k)] + s2[std::size_t(k)]) ==
              doctest::Approx(double(sums[std::size_t(eigrot::kAlignSums * 2 + k)]))
                  .epsilon(std::is_same_v<T, float> ? 1e-5 : 1e-12));
    }
  }
}

