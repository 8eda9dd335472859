// Tests of eigrot/types.hpp: BatchStatus (what batch kernels report) and the
// load / store helpers of the [w, x, y, z] and row-major layouts.
#include "eigrot/types.hpp"

#include <doctest/doctest.h>

#include "helpers.hpp"

using namespace eigrot_test;
using eigrot::BatchStatus;
// ---------------------------------------------------------------------------
// BatchStatus

TEST_CASE("BatchStatus counts, keeps the first index, merges with an offset") {
  BatchStatus st;
  CHECK_FALSE(bool(st));
  CHECK(st.count == 0);
  CHECK(st.first == -1);
  st.flag(4);
  st.flag(2);
  CHECK(bool(st));
  CHECK(st.count == 2);
  CHECK(st.first == 4);  // the first flagged, in order of processing
  BatchStatus a;
  a.merge(BatchStatus{}, 100);
  CHECK(a.count == 0);
  a.merge(st, 100);
  CHECK(a.count == 2);
  CHECK(a.first == 104);
  BatchStatus b;
  b.flag(1);
  a.merge(b, 200);
  CHECK(a.count == 3);
  CHECK(a.first == 104);
}

// ---------------------------------------------------------------------------
// Layout

TEST_CASE_TEMPLATE("load_quat and store_quat use (w x y z) while Eigen coeffs() are (x y z w)", T,
                   EIGROT_SCALARS) {
  const T a[4] = {T(1), T(2), T(3), T(4)};
  const Quat<T> q = eigrot::load_quat(a);
  CHECK(q.w() == T(1));
  CHECK(q.x() == T(2));
  CHECK(q.y() == T(3));
  CHECK(q.z() == T(4));
  CHECK(q.coeffs()[0] == T(2));  // Eigen stores w last
  CHECK(q.coeffs()[3] == T(1));
  T b[4] = {};
  eigrot::store_quat(q, b);
  for (int i = 0; i < 4; ++i) CHECK(b[i] == a[i]);
}

TEST_CASE_TEMPLATE("load_mat and store_mat are row-major", T, EIGROT_SCALARS) {
  const T a[9] = {T(1), T(2), T(3), T(4), T(5), T(6), T(7), T(8), T(9)};
  const Mat3<T> m = eigrot::load_mat(a);
  CHECK(m(0, 1) == T(2));
  CHECK(m(1, 0) == T(4));
  CHECK(m(2, 1) == T(8));
  T b[9] = {};
  eigrot::store_mat(m, b);
  for (int i = 0; i < 9; ++i) CHECK(b[i] == a[i]);
}
