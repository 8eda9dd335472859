// Tests of eigrot/batch/photogrammetry.hpp: the batch kernels of
// yaw-pitch-roll, DJI gimbal angles, omega-phi-kappa and camera matrices equal
// the single functions bit for bit (per-element and broadcast mounts and
// convergence, several chunks and a tail, a locked and a NaN element), and
// refuse mounts and camera matrices that are no rotation (NaN out, counted).
// Float and double.
#include "eigrot/batch/photogrammetry.hpp"

#include <doctest/doctest.h>

#include <cmath>

#include "eigrot/photogrammetry.hpp"
#include "helpers.hpp"
#include "photo_helpers.hpp"

using namespace eigrot_test;
using namespace eigrot_test::photo_test;
using eigrot::BatchStatus;
using eigrot::CameraConvention;
using eigrot::index_t;
namespace kb = eigrot::batch;

TEST_CASE_TEMPLATE("batch kernels equal the single functions bit for bit", T, EIGROT_SCALARS) {
  Rng rng = make_rng(15);
  const index_t n = 203;  // several chunks and a tail
  Buf<T> ypr(3 * n), g(n), cam(9 * n), out(3 * n), out2(9 * n);
  for (index_t i = 0; i < n; ++i) {
    const Vec3<T> a = random_angles<T>(rng, T(0));
    for (int k = 0; k < 3; ++k) ypr[3 * i + k] = a[k];
    g[i] = uniform<T>(rng, T(-0.05), T(0.05));
    eigrot::store_mat(random_rotation<T>(rng), &cam[9 * i]);
  }
  ypr[3 * 7 + 1] = pi<T>() / 2;  // locked ypr -> opk_to_ypr side
  ypr[3 * 9 + 2] = eigrot::nan_v<T>;
  const T atol = eigrot::gimbal_atol<T>;
  auto v3 = [](const T* p) { return eigrot::load_vec(p); };
  auto same3 = [](const Vec3<T>& a, const T* b) {
    return same_bits(a[0], b[0]) && same_bits(a[1], b[1]) && same_bits(a[2], b[2]);
  };
  for (int mount = 0; mount < 3; ++mount) {  // none, per element, broadcast
    const T* c = mount == 0 ? nullptr : cam.data();
    const index_t cs = mount == 1 ? 9 : 0;
    for (int fwd = 0; fwd < 2; ++fwd) {
      BatchStatus gl;
      const BatchStatus st =
          fwd ? kb::ypr_to_opk(ypr.data(), 3, g.data(), 1, c, cs, out.data(), n, atol, gl)
              : kb::opk_to_ypr(ypr.data(), 3, g.data(), 1, c, cs, out.data(), n, atol, gl);
      CHECK(!st);
      index_t locks = 0;
      for (index_t i = 0; i < n; ++i) {
        const Mat3<T> ci = eigrot::load_mat(&cam[9 * (mount == 1 ? i : 0)]);
        bool lk = false;
        Vec3<T> want;
        if (fwd)
          want = mount ? eigrot::ypr_to_opk(v3(&ypr[3 * i]), g[i], ci, &lk, atol)
                       : eigrot::ypr_to_opk(v3(&ypr[3 * i]), g[i], &lk, atol);
        else
          want = mount ? eigrot::opk_to_ypr(v3(&ypr[3 * i]), g[i], ci, &lk, atol)
                       : eigrot::opk_to_ypr(v3(&ypr[3 * i]), g[i], &lk, atol);
        CHECK(same3(want, &out[3 * i]));
        locks += lk;
      }
      CHECK(gl.count == locks);
    }
  }
  // broadcast convergence, DJI
  {
    BatchStatus gl;
    kb::ypr_to_opk(ypr.data(), 3, g.data(), 0, static_cast<const T*>(nullptr), 0, out.data(), n,
                   atol, gl);
    for (index_t i = 0; i < n; ++i) CHECK(same3(eigrot::ypr_to_opk(v3(&ypr[3 * i]), g[0]), &out[3 * i]));
    kb::dji_gimbal_to_ypr(&ypr[0], 3, &ypr[1], 3, &ypr[2], 3, out.data(), n, atol, gl);
    for (index_t i = 0; i < n; ++i)
      CHECK(same3(eigrot::dji_gimbal_to_ypr(ypr[3 * i], ypr[3 * i + 1], ypr[3 * i + 2]),
                  &out[3 * i]));
  }
  // camera matrices
  for (auto conv : {CameraConvention::opencv, CameraConvention::patb}) {
    kb::opk_to_camera_matrix(ypr.data(), out2.data(), n, conv);
    for (index_t i = 0; i < n; ++i) {
      const Mat3<T> want = eigrot::opk_to_camera_matrix(v3(&ypr[3 * i]), conv);
      for (int k = 0; k < 9; ++k) CHECK(same_bits(want(k / 3, k % 3), out2[9 * i + k]));
    }
    BatchStatus gl;
    const BatchStatus st =
        kb::camera_matrix_to_opk(cam.data(), out.data(), n, conv, true, atol, gl);
    CHECK(!st);
    for (index_t i = 0; i < n; ++i)
      CHECK(same3(eigrot::camera_matrix_to_opk(eigrot::load_mat(&cam[9 * i]), conv), &out[3 * i]));
  }
}

TEST_CASE_TEMPLATE("batch kernels refuse mounts and camera matrices that are no rotation", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(16);
  const index_t n = 70;
  Buf<T> ypr(3 * n, T(0.1)), g(n, T(0)), cam(9 * n), out(3 * n);
  for (index_t i = 0; i < n; ++i) eigrot::store_mat(random_rotation<T>(rng), &cam[9 * i]);
  for (int k = 0; k < 9; ++k) cam[9 * 5 + k] *= T(2);       // scaled
  for (int k = 0; k < 3; ++k) cam[9 * 66 + k] = -cam[9 * 66 + k];  // reflection
  BatchStatus gl;
  BatchStatus st = kb::ypr_to_opk(ypr.data(), 3, g.data(), 1, cam.data(), 9, out.data(), n,
                                  eigrot::gimbal_atol<T>, gl);
  CHECK(st.count == 2);
  CHECK(st.first == 5);
  CHECK(std::isnan(out[3 * 5]));
  CHECK(std::isnan(out[3 * 66 + 2]));
  CHECK(!std::isnan(out[3 * 6]));
  st = kb::camera_matrix_to_opk(cam.data(), out.data(), n, CameraConvention::opencv, true,
                                eigrot::gimbal_atol<T>, gl);
  CHECK(st.count == 2);
  CHECK(st.first == 5);
  Buf<T> t(3 * n, T(1));
  st = kb::camera_center(cam.data(), 9, t.data(), 3, out.data(), n, true);
  CHECK(st.count == 2);
  st = kb::camera_center(cam.data(), 9, t.data(), 0, out.data(), n, false);
  CHECK(!st);
}
