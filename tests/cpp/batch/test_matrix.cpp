// Tests of eigrot/batch/matrix.hpp: elementary matrices, the rotation test
// and orthonormalisation in batches equal the single-rotation functions.
// Float and double.
#include "eigrot/batch/matrix.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include "batch/batch_helpers.hpp"
#include "helpers.hpp"

using namespace eigrot_test;
using namespace eigrot_test::batch_test;
using eigrot::BatchStatus;
using eigrot::index_t;
namespace kb = eigrot::batch;
#include "eigrot/matrix.hpp"

// ---------------------------------------------------------------------------
// Matrices

TEST_CASE_TEMPLATE("elementary_matrix, is_rotation_matrix, orthonormalize batches", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(139);
  const std::vector<T> angle = random_angles<T>(rng, N);
  for (bool passive : {false, true}) {
    for (int a = 0; a < 3; ++a) {
      const auto ax = static_cast<eigrot::Axis>(a);
      std::vector<T> m = buffer<T>(N, 9);
      kb::elementary_matrix(ax, angle.data(), m.data(), N, passive);
      for (index_t i = 0; i < N; ++i)
        CHECK(eigrot::load_mat(m.data() + 9 * i) ==
              eigrot::elementary_matrix(ax, at(angle, i), passive));
    }
  }
  std::vector<T> m = random_matrices<T>(rng, N);
  for (int k = 0; k < 9; ++k) at(m, 9 * 2 + k) *= T(-1);
  at(m, 9 * 3 + 4) = eigrot::nan_v<T>;
  bool ok[N];
  kb::is_rotation_matrix(m.data(), ok, N, tol<T>(16));
  for (index_t i = 0; i < N; ++i) CHECK(ok[i] == (i != 2 && i != 3));

  std::vector<T> noisy = m;
  for (auto& x : noisy) x += uniform<T>(rng, T(-1e-3), T(1e-3));
  std::vector<T> o = buffer<T>(N, 9);
  kb::orthonormalize(noisy.data(), o.data(), N);
  for (index_t i = 0; i < N; ++i) {
    const Mat3<T> oi = eigrot::load_mat(o.data() + 9 * i);
    if (i == 3) {
      CHECK(oi.array().isNaN().all());
      continue;
    }
    CHECK(oi == eigrot::orthonormalize(eigrot::load_mat(noisy.data() + 9 * i)));
    CHECK(eigrot::rotation_deviation(oi) <= tol<T>(16));
  }
  kb::orthonormalize(noisy.data(), noisy.data(), N);  // in place
  for (index_t i = 0; i < 9 * N; ++i)
    CHECK((at(noisy, i) == at(o, i) || (std::isnan(at(noisy, i)) && std::isnan(at(o, i)))));
}
