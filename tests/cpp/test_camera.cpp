// Tests of eigrot/camera.hpp: the camera matrices of omega-phi-kappa (PATB
// and OpenCV axes) against the chain R_x(omega) R_y(phi) R_z(kappa) written
// from the definitions, the axis flips, camera centre and translation as
// inverse poses. Float and double.
#include "eigrot/camera.hpp"

#include <doctest/doctest.h>

#include "helpers.hpp"
#include "photo_helpers.hpp"

using namespace eigrot_test;
using namespace eigrot_test::photo_test;
using eigrot::CameraConvention;

TEST_CASE_TEMPLATE("camera matrices, flips and poses", T, EIGROT_SCALARS) {
  Rng rng = make_rng(14);
  const T tl = by_type<T>(1e-14, 5e-6);
  Mat3<T> F = Mat3<T>::Identity();
  F(1, 1) = F(2, 2) = T(-1);
  for (int k = 0; k < 200; ++k) {
    const Vec3<T> opk = random_angles<T>(rng, T(0.05));
    const Mat3<T> patb = eigrot::opk_to_camera_matrix(opk, CameraConvention::patb);
    const Mat3<T> cv = eigrot::opk_to_camera_matrix(opk, CameraConvention::opencv);
    CHECK(max_abs_diff(patb, Mat3<T>(ref_opk_c_eb(opk).transpose())) <= tl);
    CHECK(max_abs_diff(cv, Mat3<T>(F * patb)) == T(0));
    CHECK(max_abs_diff(eigrot::camera_matrix_to_opk(cv), opk) <= T(100) * tl);
    CHECK(max_abs_diff(eigrot::camera_matrix_to_opk(patb, CameraConvention::patb), opk) <=
          T(100) * tl);
    CHECK(max_abs_diff(eigrot::flip_camera_axes_c2w(Mat3<T>(patb.transpose())),
                       Mat3<T>(cv.transpose())) == T(0));
    const Vec3<T> C(uniform<T>(rng, -100, 100), uniform<T>(rng, -100, 100), uniform<T>(rng, 0, 50));
    const Vec3<T> t = eigrot::camera_translation(cv, C);
    CHECK(max_abs_diff(Vec3<T>(cv * C + t), Vec3<T>(Vec3<T>::Zero())) <= T(200) * tl);
    CHECK(max_abs_diff(eigrot::camera_center(cv, t), C) <= T(200) * tl);
  }
}

