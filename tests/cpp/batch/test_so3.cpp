// Tests of eigrot/batch/so3.hpp: the SO(3) Jacobian kernel equals the single
// function of eigrot/so3.hpp bit for bit. Float and double.
#include "eigrot/batch/so3.hpp"

#include <doctest/doctest.h>

#include <cstring>
#include <vector>

#include "eigrot/so3.hpp"
#include "helpers.hpp"

using namespace eigrot_test;
using eigrot::index_t;

TEST_CASE_TEMPLATE("batch kernels equal the single-rotation functions bit for bit", T,
                   EIGROT_SCALARS) {
  // the data of batch/test_derivatives.cpp's bit-for-bit case
  const index_t n = 37;
  const auto a = uniform_values<T>(11, 3 * n, -3.0, 3.0);
  std::vector<T> out(36 * n);

  eigrot::batch::so3_jacobian(a.data(), out.data(), n, eigrot::So3Jacobian::left_inverse);
  for (index_t i = 0; i < n; ++i) {
    const Mat3<T> m = eigrot::so3_left_jacobian_inverse(eigrot::load_vec(a.data() + 3 * i));
    CHECK(std::memcmp(m.data(), eigrot::load_mat(out.data() + 9 * i).data(), 9 * sizeof(T)) == 0);
  }
}
