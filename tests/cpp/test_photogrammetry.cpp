// Tests of eigrot/photogrammetry.hpp: the chain C_EB = C_En C_nb C_bB
// against explicit products of elementary matrices written from the frame
// definitions (helpers.hpp's ref_Rx, ref_Ry, ref_Rz; S typed in, in
// photo_helpers.hpp), the DJI rotation C_nb(dji) R_y(90 deg), the sanity facts
// of the issue, round trips as rotations. The camera matrices and poses:
// test_camera.cpp; the batch kernels: batch/test_photogrammetry.cpp.
// Float and double.
#include "eigrot/photogrammetry.hpp"

#include <doctest/doctest.h>

#include <cmath>

#include "helpers.hpp"
#include "photo_helpers.hpp"

using namespace eigrot_test;
using namespace eigrot_test::photo_test;

TEST_CASE_TEMPLATE("ypr_to_opk is the chain C_En C_nb C_bB (nadir and other mounts)", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(11);
  const T tl = by_type<T>(1e-14, 5e-6);
  for (int k = 0; k < 300; ++k) {
    const Vec3<T> ypr = random_angles<T>(rng, T(0.05));
    const T g = uniform<T>(rng, T(-0.1), T(0.1));
    const Vec3<T> opk = eigrot::ypr_to_opk(ypr, g);
    CHECK(max_abs_diff(ref_opk_c_eb(opk), ref_c_eb(ypr, g, S<T>())) <= tl);
    const Mat3<T> cam = random_rotation<T>(rng);
    const Vec3<T> opk2 = eigrot::ypr_to_opk(ypr, g, cam);
    CHECK(max_abs_diff(ref_opk_c_eb(opk2), ref_c_eb(ypr, g, cam)) <= tl);
    // Wolf's object-to-image matrix is C_EB^T
    CHECK(max_abs_diff(eigrot::opk_to_matrix(opk), Mat3<T>(ref_c_eb(ypr, g, S<T>()).transpose())) <=
          tl);
    // the matrix helpers are the same chain
    CHECK(max_abs_diff(eigrot::ypr_camera_to_world(ypr, g, cam), ref_c_eb(ypr, g, cam)) <= tl);
  }
}

TEST_CASE_TEMPLATE("ypr_to_opk sanity: yaw 90 -> kappa -90, pitch 90 -> omega 90, roll -> phi",
                   T, EIGROT_SCALARS) {
  const T tl = by_type<T>(1e-15, 1e-6);
  bool lock = false;
  CHECK(max_abs_diff(eigrot::ypr_to_opk(Vec3<T>(deg<T>(90), 0, 0)), Vec3<T>(0, 0, deg<T>(-90))) <=
        tl);
  const Vec3<T> a = eigrot::ypr_to_opk(Vec3<T>(0, deg<T>(90), 0), T(0), &lock);
  CHECK(max_abs_diff(a, Vec3<T>(deg<T>(90), 0, 0)) <= tl);
  CHECK(!lock);
  CHECK(max_abs_diff(eigrot::ypr_to_opk(Vec3<T>(0, 0, deg<T>(20))), Vec3<T>(0, deg<T>(20), 0)) <=
        tl);
  // convergence 0: the local ENU frame; gamma shifts kappa (nadir): kappa = gamma - yaw
  CHECK(max_abs_diff(eigrot::ypr_to_opk(Vec3<T>(deg<T>(10), 0, 0), deg<T>(-2)),
                     Vec3<T>(0, 0, deg<T>(-12))) <= tl);
  // phi = 90 deg (roll 90: camera axis horizontal) is omega-phi-kappa's gimbal lock
  eigrot::ypr_to_opk(Vec3<T>(0, 0, deg<T>(90)), T(0), &lock);
  CHECK(lock);
}

TEST_CASE_TEMPLATE("opk_to_ypr inverts ypr_to_opk as rotations", T, EIGROT_SCALARS) {
  Rng rng = make_rng(12);
  const T tl = by_type<T>(1e-14, 5e-6);
  for (int k = 0; k < 300; ++k) {
    const Vec3<T> ypr = random_angles<T>(rng, T(0.05));
    const T g = uniform<T>(rng, T(-3), T(3));
    const Mat3<T> cam = random_rotation<T>(rng);
    const Vec3<T> back = eigrot::opk_to_ypr(eigrot::ypr_to_opk(ypr, g), g);
    CHECK(max_abs_diff(ref_ypr(back), ref_ypr(ypr)) <= tl);
    CHECK(back[0] > -pi<T>());
    CHECK(back[0] <= pi<T>());
    const Vec3<T> back2 = eigrot::opk_to_ypr(eigrot::ypr_to_opk(ypr, g, cam), g, cam);
    CHECK(max_abs_diff(ref_ypr(back2), ref_ypr(ypr)) <= T(4) * tl);
  }
  const Vec3<T> nan = eigrot::opk_to_ypr(Vec3<T>(0, 0, 0), eigrot::nan_v<T>);
  CHECK((std::isnan(nan[0]) && std::isnan(nan[1]) && std::isnan(nan[2])));
}

TEST_CASE_TEMPLATE("dji_gimbal_to_ypr is C_nb(dji) R_y(90 deg); roll 180 nadir looks down",
                   T, EIGROT_SCALARS) {
  Rng rng = make_rng(13);
  const T tl = by_type<T>(1e-14, 5e-6);
  for (int k = 0; k < 300; ++k) {
    const Vec3<T> dji = random_angles<T>(rng, T(0));
    const Vec3<T> ypr = eigrot::dji_gimbal_to_ypr(dji[0], dji[1], dji[2]);
    CHECK(max_abs_diff(ref_ypr(ypr), Mat3<T>(ref_ypr(dji) * ref_Ry(pi<T>() / 2))) <= tl);
  }
  const T t2 = by_type<T>(1e-13, 2e-5);
  // roll 0: pitch + 90
  CHECK(max_abs_diff(eigrot::dji_gimbal_to_ypr(deg<T>(125.6), deg<T>(-89.9), T(0)),
                     Vec3<T>(deg<T>(125.6), deg<T>(0.1), 0)) <= t2);
  // nadir written with roll 180: looking down (camera z back = up), yaw + 180
  const Vec3<T> y = eigrot::dji_gimbal_to_ypr(deg<T>(30), deg<T>(-90), deg<T>(180));
  CHECK(max_abs_diff(y, Vec3<T>(deg<T>(-150), 0, 0)) <= t2);
  const Mat3<T> c_nB = ref_ypr(y) * S<T>();
  CHECK(c_nB(2, 2) == doctest::Approx(-1.0).epsilon(1e-6));  // camera +z (back) = -down = up
  // forward-looking frame: pitch +90 of the chain, flagged
  bool lock = false;
  eigrot::dji_gimbal_to_ypr(T(0.3), T(0), T(0), &lock);
  CHECK(lock);
}

