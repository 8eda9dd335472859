// eigrot/batch/davenport.hpp - batch kernels of eigrot/davenport.hpp, plain
// loops over the single-rotation functions (so batch == single bit for bit).
// Axes are (3, 3) per element (rows n1, n2, n3), with a step like any input
// (0: one set of axes for the whole batch).
#pragma once

// Marks the batch layer (tests/cpp/CMakeLists.txt: no single-rotation header
// may pull it in).
#define EIGROT_BATCH_LAYER 1

#include <cmath>

#include "../davenport.hpp"
#include "../types.hpp"

namespace eigrot::batch {

/// Count the elements whose axes are no valid Davenport axes (the bindings
/// report them before converting).
template <class T>
inline BatchStatus davenport_axes_check(const T* axes, index_t a_step, index_t n) noexcept {
  BatchStatus st;
  if (a_step == 0) {
    if (n > 0 && !davenport_axes_valid(load_mat(axes)))
      for (index_t i = 0; i < n; ++i) st.flag(i);
    return st;
  }
  for (index_t i = 0; i < n; ++i)
    if (!davenport_axes_valid(load_mat(axes + i * a_step))) st.flag(i);
  return st;
}

template <class T>
inline void davenport_to_matrix(const T* axes, index_t a_step, const T* angles, index_t g_step,
                                T* out, index_t n, bool intrinsic) noexcept {
  for (index_t i = 0; i < n; ++i)
    store_mat(eigrot::davenport_to_matrix(load_mat(axes + i * a_step),
                                          load_vec(angles + i * g_step), intrinsic),
              out + 9 * i);
}

template <class T>
inline void davenport_to_quat(const T* axes, index_t a_step, const T* angles, index_t g_step,
                              T* out, index_t n, bool intrinsic) noexcept {
  for (index_t i = 0; i < n; ++i)
    store_quat(eigrot::davenport_to_quat(load_mat(axes + i * a_step),
                                         load_vec(angles + i * g_step), intrinsic),
               out + 4 * i);
}

/// Angles of matrices; `check`: matrices off a rotation by more than 1e-4
/// (rotation_deviation) get NaN and are counted in the returned status.
/// Rotations within atol of gimbal lock are counted in `gimbal`.
template <class T>
inline BatchStatus matrix_to_davenport(const T* M, index_t m_step, const T* axes, index_t a_step,
                                       T* out, index_t n, bool intrinsic, bool check, T atol,
                                       BatchStatus& gimbal) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    const Mat3<T> m = load_mat(M + i * m_step);
    if (check && !(rotation_deviation(m) <= T(1e-4))) {
      if (!std::isnan(m.sum())) {
        st.flag(i);
        for (int k = 0; k < 3; ++k) out[3 * i + k] = nan_v<T>;
        continue;
      }
    }
    bool g = false;
    store_vec(eigrot::matrix_to_davenport(m, load_mat(axes + i * a_step), intrinsic, &g, atol),
              out + 3 * i);
    if (g) gimbal.flag(i);
  }
  return st;
}

/// Angles of quaternions; zero quaternions get NaN and are counted.
template <class T>
inline BatchStatus quat_to_davenport(const T* q, index_t q_step, const T* axes, index_t a_step,
                                     T* out, index_t n, bool intrinsic, T atol,
                                     BatchStatus& gimbal) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    Eigen::Matrix<T, 4, 1> v(q[i * q_step], q[i * q_step + 1], q[i * q_step + 2],
                             q[i * q_step + 3]);
    {  // scaled by its largest component: |q|^2 neither under- nor overflows
      const T mx = v.cwiseAbs().maxCoeff();
      if (mx == T(0)) {
        st.flag(i);
        for (int k = 0; k < 3; ++k) out[3 * i + k] = nan_v<T>;
        continue;
      }
      if (std::isfinite(mx)) v /= mx;  // exact enough: the rotation does not change
    }
    bool g = false;
    store_vec(eigrot::quat_to_davenport(Quat<T>(v[0], v[1], v[2], v[3]),
                                        load_mat(axes + i * a_step), intrinsic, &g, atol),
              out + 3 * i);
    if (g) gimbal.flag(i);
  }
  return st;
}

}  // namespace eigrot::batch
