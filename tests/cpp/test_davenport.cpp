// Tests of eigrot/davenport.hpp: Davenport angles against the product of
// axis rotations (Rodrigues, helpers.hpp), round trips, the Euler special
// case, gimbal lock. The batch kernels: batch/test_davenport.cpp. Float and
// double.
#include "eigrot/davenport.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "davenport_helpers.hpp"
#include "helpers.hpp"

using namespace eigrot_test;

TEST_CASE_TEMPLATE("Davenport angles: matrix, quaternion and back", T, EIGROT_SCALARS) {
  Rng rng = make_rng(21);
  for (int rep = 0; rep < 200; ++rep) {
    const Mat3<T> axes = random_axes<T>(rng);
    REQUIRE(eigrot::davenport_axes_valid(axes));
    const bool intrinsic = rep % 2 == 1;
    const Vec3<T> t(uniform(rng, T(-3), T(3)), uniform(rng, T(-3), T(3)),
                    uniform(rng, T(-3), T(3)));
    const Mat3<T> M = eigrot::davenport_to_matrix(axes, t, intrinsic);
    CHECK(max_abs_diff(M, ref_davenport(axes, t, intrinsic)) <= tol<T>());
    const Quat<T> q = eigrot::davenport_to_quat(axes, t, intrinsic);
    CHECK(is_canonical(q));
    CHECK(max_abs_diff(ref_quat_matrix(q4(q)), M) <= tol<T>());
    bool g = false;
    const Vec3<T> back = eigrot::matrix_to_davenport(M, axes, intrinsic, &g);
    CHECK(max_abs_diff(eigrot::davenport_to_matrix(axes, back, intrinsic), M) <= T(4) * tol<T>());
    const Vec3<T> backq = eigrot::quat_to_davenport(q, axes, intrinsic);
    CHECK(max_abs_diff(eigrot::davenport_to_matrix(axes, backq, intrinsic), M) <= T(4) * tol<T>());
  }
}

TEST_CASE_TEMPLATE("Davenport with coordinate axes equals Euler angles; gimbal lock", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(22);
  Mat3<T> axes = Mat3<T>::Identity();  // x, y, z
  const eigrot::EulerSequence xyz{0, 1, 2, false};
  for (int rep = 0; rep < 50; ++rep) {
    const Vec3<T> t(uniform(rng, T(-3), T(3)), uniform(rng, T(-1.5), T(1.5)),
                    uniform(rng, T(-3), T(3)));
    const Mat3<T> M = eigrot::euler_to_matrix(t, xyz);
    CHECK(max_abs_diff(eigrot::davenport_to_matrix(axes, t, false), M) <= tol<T>());
    CHECK(max_abs_diff(eigrot::matrix_to_davenport(M, axes, false),
                       eigrot::matrix_to_euler(M, xyz)) <= T(64) * tol<T>());
  }
  // at gimbal lock the angles reproduce the matrix, the third is 0, the flag is set
  const Mat3<T> M = eigrot::euler_to_matrix(Vec3<T>(T(0.3), pi<T>() / 2, T(0.2)), xyz);
  bool g = false;
  const Vec3<T> a = eigrot::matrix_to_davenport(M, axes, false, &g);
  CHECK(g);
  CHECK(a[2] == T(0));
  CHECK(max_abs_diff(eigrot::davenport_to_matrix(axes, a, false), M) <= T(4) * tol<T>());
  // invalid axes
  Mat3<T> bad = axes;
  bad.row(1) = Vec3<T>(1, 1, 0).transpose();
  CHECK_FALSE(eigrot::davenport_axes_valid(bad));
  bad.row(1) = Vec3<T>(0, 0, 0).transpose();
  CHECK_FALSE(eigrot::davenport_axes_valid(bad));
}

