// eigrot/batch/derivatives.hpp - batch kernels of eigrot/derivatives.hpp
// (conventions of the batch layer: n elements back to back in C order; an
// input step is the element size, or 0 to broadcast; outputs dense; each
// element loaded before its outputs are stored, so an output may be an input
// of the same element size; never throw or allocate; elements whose input
// violates a precondition (a zero quaternion) get NaN and are counted in the
// returned BatchStatus).
//
// Output layouts (row-major, as the Python arrays):
//  * Euler / omega-phi-kappa Jacobians: 27 scalars, J[i][j][k] = dM_ij/d angle_k;
//  * quat_to_matrix_jacobian: 36, J[i][j][k] = dR_ij/dq_k (k over w, x, y, z);
//  * quat_rotate_jacobian: d/dq 12 (3 x 4), d/dv 9 (3 x 3);
//  * quat_multiply_jacobian: d/dp and d/dq 16 each (4 x 4).
//
// Plain loops over the single-rotation functions (batch == single bit for
// bit); the bindings run them from an AVX2 copy where the CPU has it.
#pragma once

#include "../derivatives.hpp"
#include "../types.hpp"

namespace eigrot::batch {

namespace deriv_detail {
template <class T>
inline bool is_zero_quat(const T* p) noexcept {
  return p[0] == T(0) && p[1] == T(0) && p[2] == T(0) && p[3] == T(0);
}
template <class T>
inline void fill_nan(T* p, index_t k) noexcept {
  for (index_t i = 0; i < k; ++i) p[i] = nan_v<T>;
}
/// Store dM/d angle_k (k = 0..2) as J[i][j][k].
template <class T>
inline void store_euler_jacobian(const EulerJacobian<T>& j, T* o) noexcept {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) o[9 * r + 3 * c + k] = j[static_cast<std::size_t>(k)](r, c);
}
}  // namespace deriv_detail

template <class T>
void euler_jacobian(const T* angles, T* out, index_t n, EulerSequence seq, bool passive) noexcept {
  for (index_t i = 0; i < n; ++i)
    deriv_detail::store_euler_jacobian(eigrot::euler_jacobian(load_vec(angles + 3 * i), seq, passive),
                                       out + 27 * i);
}

template <class T>
void opk_jacobian(const T* opk, T* out, index_t n) noexcept {
  euler_jacobian(opk, out, n, opk_sequence, true);
}

template <class T>
void euler_rate_matrix(const T* angles, T* out, index_t n, EulerSequence seq,
                       Frame frame) noexcept {
  for (index_t i = 0; i < n; ++i)
    store_mat(eigrot::euler_rate_matrix(load_vec(angles + 3 * i), seq, frame), out + 9 * i);
}

/// Rates E^-1 omega; elements within `atol` of gimbal lock are counted in
/// `gimbal` (those singular to working precision get NaN first and third rates).
template <class T>
void euler_rates(const T* angles, index_t a_step, const T* omega, index_t w_step, T* out,
                 index_t n, EulerSequence seq, Frame frame, T atol, BatchStatus& gimbal) noexcept {
  for (index_t i = 0; i < n; ++i) {
    T d;
    const Vec3<T> r = eigrot::euler_rates(load_vec(angles + a_step * i), load_vec(omega + w_step * i),
                                          seq, frame, &d);
    store_vec(r, out + 3 * i);
    if (d <= atol) gimbal.flag(i);
  }
}

template <class T>
BatchStatus quat_to_matrix_jacobian(const T* q, T* out, index_t n) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    T* o = out + 36 * i;
    if (deriv_detail::is_zero_quat(q + 4 * i)) {
      st.flag(i);
      deriv_detail::fill_nan(o, 36);
      continue;
    }
    const QuatMatrixJacobian<T> j = eigrot::quat_to_matrix_jacobian(load_quat(q + 4 * i));
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 4; ++k) o[12 * r + 4 * c + k] = j[static_cast<std::size_t>(k)](r, c);
  }
  return st;
}

template <class T>
BatchStatus quat_rotate_jacobian(const T* q, index_t q_step, const T* v, index_t v_step, T* d_q,
                                 T* d_v, index_t n) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    if (deriv_detail::is_zero_quat(q + q_step * i)) {
      st.flag(i);
      deriv_detail::fill_nan(d_q + 12 * i, 12);
      deriv_detail::fill_nan(d_v + 9 * i, 9);
      continue;
    }
    Mat34<T> jq;
    Mat3<T> jv;
    eigrot::quat_rotate_jacobian(load_quat(q + q_step * i), load_vec(v + v_step * i), jq, jv);
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 4; ++k) d_q[12 * i + 4 * r + k] = jq(r, k);
    store_mat(jv, d_v + 9 * i);
  }
  return st;
}

template <class T>
void quat_multiply_jacobian(const T* p, index_t p_step, const T* q, index_t q_step, T* d_p, T* d_q,
                            index_t n) noexcept {
  for (index_t i = 0; i < n; ++i) {
    Mat4<T> jp, jq;
    eigrot::quat_multiply_jacobian(load_quat(p + p_step * i), load_quat(q + q_step * i), jp, jq);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) {
        d_p[16 * i + 4 * r + c] = jp(r, c);
        d_q[16 * i + 4 * r + c] = jq(r, c);
      }
  }
}

template <class T>
void quat_rate(const T* q, index_t q_step, const T* omega, index_t w_step, T* out, index_t n,
               Frame frame) noexcept {
  for (index_t i = 0; i < n; ++i)
    store_quat(eigrot::quat_rate(load_quat(q + q_step * i), load_vec(omega + w_step * i), frame),
               out + 4 * i);
}

template <class T>
BatchStatus angular_velocity(const T* q, index_t q_step, const T* q_dot, index_t d_step, T* out,
                             index_t n, Frame frame) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    if (deriv_detail::is_zero_quat(q + q_step * i)) {
      st.flag(i);
      deriv_detail::fill_nan(out + 3 * i, 3);
      continue;
    }
    store_vec(eigrot::angular_velocity(load_quat(q + q_step * i), load_quat(q_dot + d_step * i),
                                       frame),
              out + 3 * i);
  }
  return st;
}

template <class T>
BatchStatus quat_integrate(const T* q, index_t q_step, const T* omega, index_t w_step,
                           const T* dt, index_t dt_step, T* out, index_t n, Frame frame) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    if (deriv_detail::is_zero_quat(q + q_step * i)) {
      st.flag(i);
      deriv_detail::fill_nan(out + 4 * i, 4);
      continue;
    }
    store_quat(eigrot::quat_integrate(load_quat(q + q_step * i), load_vec(omega + w_step * i),
                                      dt[dt_step * i], frame),
               out + 4 * i);
  }
  return st;
}

}  // namespace eigrot::batch
