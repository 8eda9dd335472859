// Tests of eigrot/batch/rodrigues.hpp: the modified Rodrigues parameter and
// Gibbs vector kernels equal the single functions of eigrot/rodrigues.hpp bit
// for bit; a huge quaternion is rescaled. Float and double.
#include "eigrot/batch/rodrigues.hpp"

#include <doctest/doctest.h>

#include <type_traits>

#include "eigrot/rodrigues.hpp"
#include "helpers.hpp"

using namespace eigrot_test;
using eigrot::index_t;

TEST_CASE_TEMPLATE("batch kernels equal the single functions bit for bit", T, EIGROT_SCALARS) {
  // the data of batch/test_algebra.cpp's bit-for-bit case (the same draws)
  Rng rng = make_rng(20);
  constexpr index_t n = 37;
  T q[4 * n], v[3 * n], m[9 * n], o[4 * n], o2[9 * n];
  for (index_t i = 0; i < n; ++i) {
    random_quat<T>(rng);
    const Quat<T> b = random_quat<T>(rng);
    eigrot::store_quat(b, &q[4 * i]);
    uniform<T>(rng, T(-1), T(2));
    eigrot::store_vec(Vec3<T>(random_unit<T>(rng)), &v[3 * i]);
    eigrot::store_mat(eigrot::quat_to_matrix(b), &m[9 * i]);
  }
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

TEST_CASE_TEMPLATE("quat_to_gibbs rescales a huge quaternion", T, EIGROT_SCALARS) {
  const T big = std::is_same_v<T, float> ? T(1e30) : T(1e300);
  T h[4] = {big, big, T(0), T(0)};
  T s[3];
  CHECK(!eigrot::batch::quat_to_gibbs(h, s, 1));
  CHECK(s[0] == T(1));
}
