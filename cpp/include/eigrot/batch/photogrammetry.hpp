// eigrot/batch/photogrammetry.hpp - batch kernels of eigrot/photogrammetry.hpp
// and eigrot/camera.hpp.
//
// Conventions of the batch layer (eigrot/batch.hpp): n elements back to back
// in C order (angles 3 scalars, matrices 9 row-major, vectors 3, scalars 1);
// every input has a `step` in scalars (its element size, or 0 to broadcast one
// element to all n); outputs dense; never throw or allocate; an element's
// inputs are all read before its output is written (in-place safe for an
// output that is exactly an input). Elements that are refused (a
// camera-to-body or camera matrix that is clearly no rotation) get NaN and are
// counted in the returned BatchStatus; conversions to angles count the
// elements within `atol` of gimbal lock in `gimbal`.
//
// The kernels work in chunks of kChunk elements: the Euler angles of the
// chain's closed form (photogrammetry.hpp's file comment) are gathered into a
// small buffer, turned into matrices by eigrot::batch::euler_to_matrix and
// extracted by eigrot::batch::matrix_to_euler, the blocked, vectorised Euler
// kernels. Those equal the single-rotation functions bit for bit, and so do
// these equal eigrot::ypr_to_opk, eigrot::opk_to_ypr, ... .
#pragma once

#include <algorithm>
#include <cmath>

#include "../camera.hpp"
#include "../euler.hpp"
#include "../matrix.hpp"
#include "../photogrammetry.hpp"
#include "../types.hpp"

namespace eigrot::batch {

namespace photo_detail {
/// Elements per chunk (buffers on the stack: 12 * kChunk scalars).
inline constexpr index_t kChunk = 64;

/// Refused element: NaN out, counted.
template <class T>
inline void refuse(T* o, index_t k, index_t i, BatchStatus& st) noexcept {
  for (index_t c = 0; c < k; ++c) o[c] = nan_v<T>;
  st.flag(i);
}

/// m (cnt row-major matrices) times S C_j (C_j the camera-to-body matrices at
/// cam with step cam_step, transposed first if `transpose`), as
/// photogrammetry.hpp's single functions compute it. Elements whose C_j is
/// clearly no rotation are marked in bad[] (when check).
template <class T>
inline void times_mount(T* m, index_t cnt, const T* cam, index_t cam_step, bool transpose,
                        bool* bad) noexcept {
  const auto mount = [transpose](const Mat3<T>& cj) {
    return eigrot::detail::swap_ned_enu_rows(transpose ? Mat3<T>(cj.transpose()) : cj);
  };
  Mat3<T> c = mount(load_mat(cam));  // broadcast (cam_step 0): once per chunk
  bool c_bad = !acceptable_rotation(load_mat(cam));
  for (index_t j = 0; j < cnt; ++j) {
    if (cam_step != 0 && j != 0) {
      const Mat3<T> cj = load_mat(cam + j * cam_step);
      c_bad = !acceptable_rotation(cj);
      c = mount(cj);
    }
    bad[j] = c_bad;
    store_mat(Mat3<T>(load_mat(m + 9 * j) * c), m + 9 * j);
  }
}
}  // namespace photo_detail

/// eigrot::ypr_to_opk per element: [omega, phi, kappa] of [yaw, pitch, roll]
/// with grid convergence conv (step 1 or 0) and, when cam != nullptr, the
/// camera-to-body rotations cam (step 9 or 0; those clearly no rotation are
/// refused and returned) instead of the nadir mount.
template <class T>
BatchStatus ypr_to_opk(const T* ypr, index_t ypr_step, const T* conv, index_t conv_step,
                       const T* cam, index_t cam_step, T* out, index_t n, T atol,
                       BatchStatus& gimbal) noexcept {
  using namespace photo_detail;
  BatchStatus st;
  for (index_t i0 = 0; i0 < n; i0 += kChunk) {
    const index_t cnt = std::min(kChunk, n - i0);
    T a[3 * kChunk], m[9 * kChunk];
    for (index_t j = 0; j < cnt; ++j) {
      const T* y = ypr + (i0 + j) * ypr_step;
      a[3 * j] = conv[(i0 + j) * conv_step] - y[0];
      a[3 * j + 1] = y[1];
      a[3 * j + 2] = y[2];
    }
    euler_to_matrix(a, m, cnt, eigrot::detail::ypr_opk_sequence, false);
    bool bad[kChunk] = {};
    if (cam) photo_detail::times_mount(m, cnt, cam + i0 * cam_step, cam_step, false, bad);
    BatchStatus g;
    matrix_to_euler(m, out + 3 * i0, cnt, eigrot::detail::opk_active_sequence, false, false, atol,
                    g);
    gimbal.merge(g, i0);
    if (cam)
      for (index_t j = 0; j < cnt; ++j)
        if (bad[j]) refuse(out + 3 * (i0 + j), 3, i0 + j, st);
  }
  return st;
}

/// eigrot::opk_to_ypr per element (arguments as ypr_to_opk).
template <class T>
BatchStatus opk_to_ypr(const T* opk, index_t opk_step, const T* conv, index_t conv_step,
                       const T* cam, index_t cam_step, T* out, index_t n, T atol,
                       BatchStatus& gimbal) noexcept {
  using namespace photo_detail;
  BatchStatus st;
  for (index_t i0 = 0; i0 < n; i0 += kChunk) {
    const index_t cnt = std::min(kChunk, n - i0);
    T a[3 * kChunk], m[9 * kChunk], g_conv[kChunk];
    for (index_t j = 0; j < cnt; ++j) {
      const T* x = opk + (i0 + j) * opk_step;
      a[3 * j] = x[0];
      a[3 * j + 1] = x[1];
      a[3 * j + 2] = -x[2];
      g_conv[j] = conv[(i0 + j) * conv_step];
    }
    euler_to_matrix(a, m, cnt, eigrot::detail::opk_ypr_sequence, false);
    bool bad[kChunk] = {};
    if (cam) photo_detail::times_mount(m, cnt, cam + i0 * cam_step, cam_step, true, bad);
    BatchStatus g;
    T* o = out + 3 * i0;
    matrix_to_euler(m, o, cnt, ypr_sequence, false, false, atol, g);
    gimbal.merge(g, i0);
    for (index_t j = 0; j < cnt; ++j) {
      if (bad[j]) {
        refuse(o + 3 * j, 3, i0 + j, st);
      } else if (std::isnan(g_conv[j])) {
        for (int k = 0; k < 3; ++k) o[3 * j + k] = nan_v<T>;
      } else {
        o[3 * j] = eigrot::detail::wrap_angle(o[3 * j] + g_conv[j]);
      }
    }
  }
  return st;
}

/// eigrot::dji_gimbal_to_ypr per element (yaw, pitch, roll: steps 1 or 0).
template <class T>
void dji_gimbal_to_ypr(const T* yaw, index_t yaw_step, const T* pitch, index_t pitch_step,
                       const T* roll, index_t roll_step, T* out, index_t n, T atol,
                       BatchStatus& gimbal) noexcept {
  using namespace photo_detail;
  for (index_t i0 = 0; i0 < n; i0 += kChunk) {
    const index_t cnt = std::min(kChunk, n - i0);
    T a[3 * kChunk], m[9 * kChunk];
    for (index_t j = 0; j < cnt; ++j) {
      const index_t i = i0 + j;
      a[3 * j] = yaw[i * yaw_step];
      a[3 * j + 1] = pitch[i * pitch_step] + pi_v<T> / T(2);
      a[3 * j + 2] = roll[i * roll_step];
    }
    euler_to_matrix(a, m, cnt, eigrot::detail::dji_sequence, false);
    BatchStatus g;
    matrix_to_euler(m, out + 3 * i0, cnt, ypr_sequence, false, false, atol, g);
    gimbal.merge(g, i0);
  }
}

/// eigrot::opk_to_camera_matrix per element.
template <class T>
void opk_to_camera_matrix(const T* opk, T* out, index_t n, CameraConvention conv) noexcept {
  using namespace photo_detail;
  for (index_t i0 = 0; i0 < n; i0 += kChunk) {
    const index_t cnt = std::min(kChunk, n - i0);
    T m[9 * kChunk];
    opk_to_matrix(opk + 3 * i0, m, cnt);
    T* o = out + 9 * i0;
    if (conv == CameraConvention::patb) {
      for (index_t k = 0; k < 9 * cnt; ++k) o[k] = m[k];
    } else {
      for (index_t j = 0; j < cnt; ++j)
        for (int k = 0; k < 9; ++k) o[9 * j + k] = k < 3 ? m[9 * j + k] : -m[9 * j + k];
    }
  }
}

/// eigrot::camera_matrix_to_opk per element; `check`: refuse (NaN, counted
/// in the returned status) matrices that are clearly no rotation.
template <class T>
BatchStatus camera_matrix_to_opk(const T* R, T* out, index_t n, CameraConvention conv, bool check,
                                 T atol, BatchStatus& gimbal) noexcept {
  if (conv == CameraConvention::patb) return matrix_to_opk(R, out, n, check, atol, gimbal);
  using namespace photo_detail;
  BatchStatus st;
  for (index_t i0 = 0; i0 < n; i0 += kChunk) {
    const index_t cnt = std::min(kChunk, n - i0);
    T m[9 * kChunk];
    const T* r = R + 9 * i0;
    for (index_t j = 0; j < cnt; ++j)
      for (int k = 0; k < 9; ++k) m[9 * j + k] = k < 3 ? r[9 * j + k] : -r[9 * j + k];
    BatchStatus g;
    st.merge(matrix_to_opk(m, out + 3 * i0, cnt, check, atol, g), i0);
    gimbal.merge(g, i0);
  }
  return st;
}

/// eigrot::flip_camera_axes (camera_to_world = false: F R) or
/// eigrot::flip_camera_axes_c2w (true: R F) per element.
template <class T>
void flip_camera_axes(const T* R, T* out, index_t n, bool camera_to_world) noexcept {
  for (index_t i = 0; i < n; ++i) {
    const Mat3<T> r = load_mat(R + 9 * i);
    store_mat(camera_to_world ? flip_camera_axes_c2w(r) : eigrot::flip_camera_axes(r),
              out + 9 * i);
  }
}

/// eigrot::camera_center per element (R step 9 or 0, t step 3 or 0);
/// `check`: refuse R that are clearly no rotation (R^T is no inverse then).
template <class T>
BatchStatus camera_center(const T* R, index_t R_step, const T* t, index_t t_step, T* out,
                          index_t n, bool check) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    const Mat3<T> r = load_mat(R + i * R_step);
    const Vec3<T> v = load_vec(t + i * t_step);
    if (check && !acceptable_rotation(r)) {
      photo_detail::refuse(out + 3 * i, 3, i, st);
      continue;
    }
    store_vec(eigrot::camera_center(r, v), out + 3 * i);
  }
  return st;
}

/// eigrot::camera_translation per element (as camera_center).
template <class T>
BatchStatus camera_translation(const T* R, index_t R_step, const T* C, index_t C_step, T* out,
                               index_t n, bool check) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    const Mat3<T> r = load_mat(R + i * R_step);
    const Vec3<T> c = load_vec(C + i * C_step);
    if (check && !acceptable_rotation(r)) {
      photo_detail::refuse(out + 3 * i, 3, i, st);
      continue;
    }
    store_vec(eigrot::camera_translation(r, c), out + 3 * i);
  }
  return st;
}

}  // namespace eigrot::batch
