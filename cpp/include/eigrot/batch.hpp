// eigrot/batch.hpp - batch kernels over contiguous arrays.
//
// Each kernel processes n rotations stored back to back in C order:
// quaternions as 4 scalars [w, x, y, z], matrices as 9 scalars (row-major),
// vectors as 3, angles as 1. An input `step` is the distance in scalars
// between consecutive elements: its element size for a full batch, or 0 to
// broadcast one element over the batch. Outputs are always dense.
//
// Kernels load each element completely before storing its result, so an
// output may be the very same array as an input of the same element size
// (in-place use). They never throw and never allocate; elements whose input
// violates a precondition (zero quaternion, zero axis with a non-zero angle,
// a matrix that is no rotation) get NaN and are counted in the returned
// BatchStatus, with the first index, for the caller to report.
//
// Quaternions and axes are rescaled by a power of two before use when their
// squared norm would underflow or overflow (see detail::load_quat_scaled), so
// any finite non-zero input works (1e-300 and 1e300 included) and only an
// exactly zero quaternion or axis is reported as zero. The single-rotation
// functions they call assume a well-scaled |q|^2.
#pragma once

#include "axis_angle.hpp"
#include "matrix.hpp"
#include "quaternion.hpp"
#include "types.hpp"

#include <cmath>
#include <limits>
#include <type_traits>

namespace eigrot::batch {

namespace detail {
template <class T>
inline void store_nan(T* p, int k) noexcept {
  for (int i = 0; i < k; ++i) p[i] = nan_v<T>;
}

/// Range of squared norms for which the single-rotation formulas are safe
/// as written: [2^-500, 2^500] for double, [2^-60, 2^60] for float. Outside
/// it, |v|^2 would underflow to 0 (1e-300 taken for a zero quaternion) or
/// overflow to inf (1e300 giving the identity), so the kernels rescale first.
template <class T>
inline constexpr T sq_low = std::is_same_v<T, float> ? T(0x1p-60f) : T(0x1p-500);
template <class T>
inline constexpr T sq_high = std::is_same_v<T, float> ? T(0x1p60f) : T(0x1p500);

/// Exponent e with v 2^-e well scaled (largest |component| in [1, 2)) when
/// the squared norm `n2` of v is outside [sq_low, sq_high] and v is finite
/// and non-zero; 0 otherwise. Scaling by a power of two is exact, and leaves
/// a quaternion's rotation and an axis' direction unchanged.
template <class V>
inline int scale_exponent(const V& v, typename V::Scalar n2) noexcept {
  using T = typename V::Scalar;
  if (n2 >= sq_low<T> && n2 <= sq_high<T>) return 0;  // the common case
  const T m = v.cwiseAbs().maxCoeff();
  if (!(m > T(0)) || !(m <= std::numeric_limits<T>::max())) return 0;  // 0, inf, NaN
  return std::ilogb(m);
}
template <class V>
inline void scale_by(V& v, int e) noexcept {
  if (e != 0)
    for (Eigen::Index k = 0; k < v.size(); ++k) v[k] = std::scalbn(v[k], e);
}

/// The quaternion at p times 2^-e, e = scale_exponent (so any finite non-zero
/// q, subnormal or near overflow, has a usable |q|^2; only q = 0 has |q|^2 = 0).
template <class T>
inline Quat<T> load_quat_scaled(const T* p, int& e) noexcept {
  Quat<T> q = load_quat(p);
  e = scale_exponent(q.coeffs(), quat_squared_norm(q));
  scale_by(q.coeffs(), -e);
  return q;
}
template <class T>
inline Quat<T> load_quat_scaled(const T* p) noexcept {
  int e;
  return load_quat_scaled(p, e);
}
/// The axis at p, rescaled like load_quat_scaled (only a zero axis has norm 0).
template <class T>
inline Vec3<T> load_axis_scaled(const T* p) noexcept {
  Vec3<T> u = load_vec(p);
  scale_by(u, -scale_exponent(u, u.squaredNorm()));
  return u;
}
}  // namespace detail

// --------------------------------------------------------------------------
// Quaternion algebra

template <class T>
void quat_multiply(const T* p, index_t p_step, const T* q, index_t q_step, T* out,
                   index_t n) noexcept {
  for (index_t i = 0; i < n; ++i) {
    store_quat(eigrot::quat_multiply(load_quat(p + i * p_step), load_quat(q + i * q_step)),
               out + 4 * i);
  }
}

template <class T>
void quat_conjugate(const T* q, T* out, index_t n) noexcept {
  for (index_t i = 0; i < n; ++i) {
    const T* a = q + 4 * i;
    T* o = out + 4 * i;
    const T w = a[0], x = a[1], y = a[2], z = a[3];
    o[0] = w;
    o[1] = -x;
    o[2] = -y;
    o[3] = -z;
  }
}

template <class T>
BatchStatus quat_inverse(const T* q, T* out, index_t n) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    int e;
    const Quat<T> a = detail::load_quat_scaled(q + 4 * i, e);
    if (quat_squared_norm(a) == T(0)) {
      st.flag(i);
      detail::store_nan(out + 4 * i, 4);
      continue;
    }
    Quat<T> r = eigrot::quat_inverse(a);  // (q 2^-e)^-1 = q^-1 2^e
    detail::scale_by(r.coeffs(), -e);
    store_quat(r, out + 4 * i);
  }
  return st;
}

template <class T>
void quat_norm(const T* q, T* out, index_t n) noexcept {
  for (index_t i = 0; i < n; ++i) {
    int e;
    const Quat<T> a = detail::load_quat_scaled(q + 4 * i, e);
    out[i] = std::scalbn(eigrot::quat_norm(a), e);
  }
}

template <class T>
BatchStatus quat_normalize(const T* q, T* out, index_t n) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    const Quat<T> a = detail::load_quat_scaled(q + 4 * i);
    if (quat_squared_norm(a) == T(0)) {
      st.flag(i);
      detail::store_nan(out + 4 * i, 4);
      continue;
    }
    store_quat(eigrot::quat_normalize(a), out + 4 * i);
  }
  return st;
}

template <class T>
void quat_dot(const T* p, index_t p_step, const T* q, index_t q_step, T* out,
              index_t n) noexcept {
  for (index_t i = 0; i < n; ++i)
    out[i] = eigrot::quat_dot(load_quat(p + i * p_step), load_quat(q + i * q_step));
}

template <class T>
BatchStatus quat_rotate(const T* q, index_t q_step, const T* v, index_t v_step, T* out,
                        index_t n) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    const Quat<T> a = detail::load_quat_scaled(q + i * q_step);
    if (quat_squared_norm(a) == T(0)) {
      st.flag(i);
      detail::store_nan(out + 3 * i, 3);
      continue;
    }
    store_vec(eigrot::quat_rotate(a, load_vec(v + i * v_step)), out + 3 * i);
  }
  return st;
}

template <class T>
void wxyz_to_xyzw(const T* q, T* out, index_t n) noexcept {
  for (index_t i = 0; i < n; ++i) eigrot::wxyz_to_xyzw(q + 4 * i, out + 4 * i);
}

template <class T>
void xyzw_to_wxyz(const T* q, T* out, index_t n) noexcept {
  for (index_t i = 0; i < n; ++i) eigrot::xyzw_to_wxyz(q + 4 * i, out + 4 * i);
}

// --------------------------------------------------------------------------
// Quaternion <-> matrix

template <class T>
BatchStatus quat_to_matrix(const T* q, T* out, index_t n) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    const Quat<T> a = detail::load_quat_scaled(q + 4 * i);
    if (quat_squared_norm(a) == T(0)) {
      st.flag(i);
      detail::store_nan(out + 9 * i, 9);
      continue;
    }
    store_mat(eigrot::quat_to_matrix(a), out + 9 * i);
  }
  return st;
}

/// `check`: count (and set to NaN) matrices that are clearly no rotation
/// (see eigrot::acceptable_rotation).
template <class T>
BatchStatus matrix_to_quat(const T* m, T* out, index_t n, bool check = true) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    const Mat3<T> a = load_mat(m + 9 * i);
    if (check && !acceptable_rotation(a)) {
      st.flag(i);
      detail::store_nan(out + 4 * i, 4);
      continue;
    }
    store_quat(eigrot::matrix_to_quat(a), out + 4 * i);
  }
  return st;
}

// --------------------------------------------------------------------------
// Axis-angle and rotation vectors

template <class T>
BatchStatus axis_angle_to_matrix(const T* axis, index_t axis_step, const T* angle,
                                 index_t angle_step, T* out, index_t n) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    const Vec3<T> u = detail::load_axis_scaled(axis + i * axis_step);
    const T t = angle[i * angle_step];
    if (u.squaredNorm() == T(0)) {
      if (t == T(0)) {
        store_mat(Mat3<T>::Identity().eval(), out + 9 * i);
      } else {
        if (!(t != t)) st.flag(i);  // a NaN angle is NaN in, NaN out, not an error
        detail::store_nan(out + 9 * i, 9);
      }
      continue;
    }
    store_mat(eigrot::axis_angle_to_matrix(u, t), out + 9 * i);
  }
  return st;
}

template <class T>
BatchStatus axis_angle_to_quat(const T* axis, index_t axis_step, const T* angle,
                               index_t angle_step, T* out, index_t n) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    const Vec3<T> u = detail::load_axis_scaled(axis + i * axis_step);
    const T t = angle[i * angle_step];
    if (u.squaredNorm() == T(0)) {
      if (t == T(0)) {
        store_quat(Quat<T>(T(1), T(0), T(0), T(0)), out + 4 * i);
      } else {
        if (!(t != t)) st.flag(i);  // a NaN angle is NaN in, NaN out, not an error
        detail::store_nan(out + 4 * i, 4);
      }
      continue;
    }
    store_quat(eigrot::axis_angle_to_quat(u, t), out + 4 * i);
  }
  return st;
}

template <class T>
BatchStatus matrix_to_axis_angle(const T* m, T* axis_out, T* angle_out, index_t n,
                                 bool check = true) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    const Mat3<T> a = load_mat(m + 9 * i);
    if (check && !acceptable_rotation(a)) {
      st.flag(i);
      detail::store_nan(axis_out + 3 * i, 3);
      angle_out[i] = nan_v<T>;
      continue;
    }
    Vec3<T> u;
    T t;
    eigrot::matrix_to_axis_angle(a, u, t);
    store_vec(u, axis_out + 3 * i);
    angle_out[i] = t;
  }
  return st;
}

template <class T>
BatchStatus quat_to_axis_angle(const T* q, T* axis_out, T* angle_out, index_t n) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    const Quat<T> a = detail::load_quat_scaled(q + 4 * i);
    if (quat_squared_norm(a) == T(0)) {
      st.flag(i);
      detail::store_nan(axis_out + 3 * i, 3);
      angle_out[i] = nan_v<T>;
      continue;
    }
    Vec3<T> u;
    T t;
    eigrot::quat_to_axis_angle(a, u, t);
    store_vec(u, axis_out + 3 * i);
    angle_out[i] = t;
  }
  return st;
}

template <class T>
void rotvec_to_matrix(const T* r, T* out, index_t n) noexcept {
  for (index_t i = 0; i < n; ++i)
    store_mat(eigrot::rotvec_to_matrix(load_vec(r + 3 * i)), out + 9 * i);
}

template <class T>
void rotvec_to_quat(const T* r, T* out, index_t n) noexcept {
  for (index_t i = 0; i < n; ++i)
    store_quat(eigrot::rotvec_to_quat(load_vec(r + 3 * i)), out + 4 * i);
}

template <class T>
BatchStatus matrix_to_rotvec(const T* m, T* out, index_t n, bool check = true) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    const Mat3<T> a = load_mat(m + 9 * i);
    if (check && !acceptable_rotation(a)) {
      st.flag(i);
      detail::store_nan(out + 3 * i, 3);
      continue;
    }
    store_vec(eigrot::matrix_to_rotvec(a), out + 3 * i);
  }
  return st;
}

template <class T>
BatchStatus quat_to_rotvec(const T* q, T* out, index_t n) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    const Quat<T> a = detail::load_quat_scaled(q + 4 * i);
    if (quat_squared_norm(a) == T(0)) {
      st.flag(i);
      detail::store_nan(out + 3 * i, 3);
      continue;
    }
    store_vec(eigrot::quat_to_rotvec(a), out + 3 * i);
  }
  return st;
}

// --------------------------------------------------------------------------
// Matrices

template <class T>
void elementary_matrix(Axis axis, const T* angle, T* out, index_t n, bool passive) noexcept {
  for (index_t i = 0; i < n; ++i)
    store_mat(eigrot::elementary_matrix(axis, angle[i], passive), out + 9 * i);
}

template <class T>
void is_rotation_matrix(const T* m, bool* out, index_t n, T atol) noexcept {
  for (index_t i = 0; i < n; ++i) out[i] = eigrot::is_rotation_matrix(load_mat(m + 9 * i), atol);
}

template <class T>
void orthonormalize(const T* m, T* out, index_t n) noexcept {
  for (index_t i = 0; i < n; ++i)
    store_mat(eigrot::orthonormalize(load_mat(m + 9 * i)), out + 9 * i);
}

}  // namespace eigrot::batch
