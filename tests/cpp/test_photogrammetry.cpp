// Tests of eigrot/photogrammetry.hpp, eigrot/camera.hpp and their batch
// kernels (eigrot/batch/photogrammetry.hpp): the chain C_EB = C_En C_nb C_bB
// against explicit products of elementary matrices written from the frame
// definitions (helpers.hpp's ref_Rx, ref_Ry, ref_Rz; S typed in here), the
// DJI rotation C_nb(dji) R_y(90 deg), the sanity facts of the issue, round
// trips as rotations, camera matrices and poses, and the batch kernels equal
// to the single functions bit for bit (broadcast steps, refused mounts, NaN).
// Float and double.
#include "eigrot/batch/photogrammetry.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <type_traits>
#include <vector>

#include "helpers.hpp"

using namespace eigrot_test;
using eigrot::BatchStatus;
using eigrot::CameraConvention;
using eigrot::index_t;
namespace kb = eigrot::batch;

namespace {

template <class T>
T by_type(double for_double, double for_float) {
  return T(std::is_same_v<T, double> ? for_double : for_float);
}

/// S = [[0,1,0],[1,0,0],[0,0,-1]] (design.md), typed in.
template <class T>
Mat3<T> S() {
  Mat3<T> s;
  s << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return s;
}

/// C_EB from the definitions: R_z(gamma) S R_z(yaw) R_y(pitch) R_x(roll) C_bB.
template <class T>
Mat3<T> ref_c_eb(const Vec3<T>& ypr, T gamma, const Mat3<T>& cbB) {
  return ref_Rz(gamma) * S<T>() * ref_Rz(ypr[0]) * ref_Ry(ypr[1]) * ref_Rx(ypr[2]) * cbB;
}

/// R_x(omega) R_y(phi) R_z(kappa) (Pix4D's C_EB of omega-phi-kappa).
template <class T>
Mat3<T> ref_opk_c_eb(const Vec3<T>& opk) {
  return ref_Rx(opk[0]) * ref_Ry(opk[1]) * ref_Rz(opk[2]);
}

template <class T>
Mat3<T> ref_ypr(const Vec3<T>& ypr) {
  return ref_Rz(ypr[0]) * ref_Ry(ypr[1]) * ref_Rx(ypr[2]);
}

template <class T>
Vec3<T> random_angles(Rng& rng, T mid_margin) {
  return Vec3<T>(uniform(rng, -pi<T>(), pi<T>()),
                 uniform(rng, -pi<T>() / 2 + mid_margin, pi<T>() / 2 - mid_margin),
                 uniform(rng, -pi<T>(), pi<T>()));
}

/// A rotation (camera mount) from a random quaternion.
template <class T>
Mat3<T> random_rotation(Rng& rng) {
  return random_quat<T>(rng).toRotationMatrix();
}

/// A buffer indexed by index_t (no sign conversions).
template <class T>
struct Buf {
  std::vector<T> v;
  explicit Buf(index_t n, T fill = T(0)) : v(static_cast<std::size_t>(n), fill) {}
  T& operator[](index_t i) { return v[static_cast<std::size_t>(i)]; }
  T* data() { return v.data(); }
};

template <class T>
T deg(double d) {
  return T(d * 3.14159265358979323846 / 180.0);
}

}  // namespace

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
