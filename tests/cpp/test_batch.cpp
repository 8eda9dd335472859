// Tests of eigrot/batch.hpp, the umbrella of the batch layer: what every
// kernel shares (n = 0 writes nothing and reports nothing). The kernels
// themselves: tests/cpp/batch/test_<concept>.cpp, one file per header.
#include "eigrot/batch.hpp"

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

// ---------------------------------------------------------------------------
// Empty batches

TEST_CASE_TEMPLATE("n = 0 writes nothing and reports nothing", T, EIGROT_SCALARS) {
  const T in[9] = {};  // zeros: would be flagged
  T out[9] = {T(5), T(5), T(5), T(5), T(5), T(5), T(5), T(5), T(5)};
  T out2[3] = {T(5), T(5), T(5)};
  CHECK(kb::quat_inverse(in, out, 0).count == 0);
  CHECK(kb::quat_normalize(in, out, 0).count == 0);
  CHECK(kb::quat_rotate(in, 4, in, 3, out, 0).count == 0);
  CHECK(kb::quat_to_matrix(in, out, 0).count == 0);
  CHECK(kb::matrix_to_quat(in, out, 0).count == 0);
  CHECK(kb::axis_angle_to_matrix(in, 3, in + 3, 1, out, 0).count == 0);
  CHECK(kb::matrix_to_axis_angle(in, out, out2, 0).count == 0);
  CHECK(kb::quat_to_rotvec(in, out, 0).count == 0);
  kb::quat_multiply(in, 4, in, 4, out, 0);
  kb::rotvec_to_matrix(in, out, 0);
  kb::orthonormalize(in, out, 0);
  for (T v : out) CHECK(v == T(5));
  for (T v : out2) CHECK(v == T(5));
}
