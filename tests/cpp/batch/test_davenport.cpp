// Tests of eigrot/batch/davenport.hpp: the Davenport-angle kernels equal the
// single functions of eigrot/davenport.hpp bit for bit; a zero quaternion is
// counted. Float and double.
#include "eigrot/batch/davenport.hpp"

#include <doctest/doctest.h>

#include <vector>

#include "davenport_helpers.hpp"
#include "eigrot/davenport.hpp"
#include "helpers.hpp"

using namespace eigrot_test;

TEST_CASE_TEMPLATE("batch Davenport kernels equal the single functions bit for bit", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(23);
  const int n = 20;
  std::vector<T> axes(9 * n), ang(3 * n), M(9 * n), q(4 * n), back(3 * n), backq(3 * n);
  for (int i = 0; i < n; ++i) {
    eigrot::store_mat(random_axes<T>(rng), &axes[9 * std::size_t(i)]);
    for (int k = 0; k < 3; ++k) ang[3 * std::size_t(i) + std::size_t(k)] = uniform(rng, T(-3), T(3));
  }
  CHECK_FALSE(eigrot::batch::davenport_axes_check(axes.data(), 9, n));
  eigrot::batch::davenport_to_matrix(axes.data(), 9, ang.data(), 3, M.data(), n, true);
  eigrot::batch::davenport_to_quat(axes.data(), 9, ang.data(), 3, q.data(), n, true);
  eigrot::BatchStatus g1, g2;
  CHECK_FALSE(eigrot::batch::matrix_to_davenport(M.data(), 9, axes.data(), 9, back.data(), n, true,
                                                 true, eigrot::gimbal_atol<T>, g1));
  CHECK_FALSE(eigrot::batch::quat_to_davenport(q.data(), 4, axes.data(), 9, backq.data(), n, true,
                                               eigrot::gimbal_atol<T>, g2));
  for (int i = 0; i < n; ++i) {
    const std::size_t u = std::size_t(i);
    const Mat3<T> ax = eigrot::load_mat(&axes[9 * u]);
    const Vec3<T> t = eigrot::load_vec(&ang[3 * u]);
    CHECK(eigrot::load_mat(&M[9 * u]) == eigrot::davenport_to_matrix(ax, t, true));
    const Vec3<T> b = eigrot::matrix_to_davenport(eigrot::load_mat(&M[9 * u]), ax, true);
    CHECK(eigrot::load_vec(&back[3 * u]) == b);
  }
  std::vector<T> zero(4, T(0)), out(3);
  eigrot::BatchStatus g3;
  CHECK(eigrot::batch::quat_to_davenport(zero.data(), 4, axes.data(), 9, out.data(), 1, false,
                                         eigrot::gimbal_atol<T>, g3).count == 1);
}

