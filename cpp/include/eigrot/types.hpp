// eigrot/types.hpp - the vocabulary of every layer: the fixed-size Eigen types
// eigrot works with, an Euler axis sequence, and the status that batch
// kernels report. The numerical building blocks (eigrot/detail/), the
// single-rotation API and the batch layer all use it; it includes only Eigen.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <limits>
#include <type_traits>

namespace eigrot {

/// 3x3 matrix; a rotation matrix maps a vector v to M v (active, column vectors).
template <class T>
using Mat3 = Eigen::Matrix<T, 3, 3>;
/// 3-vector.
template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
/// Quaternion with Hamilton algebra.
///
/// \warning Eigen's constructor takes `(w, x, y, z)` but its storage and
/// `coeffs()` are `[x, y, z, w]`. eigrot's arrays are `[w, x, y, z]`
/// (scalar first); use `load_quat` / `store_quat` to move between the two.
template <class T>
using Quat = Eigen::Quaternion<T>;

/// An Euler axis sequence (eigrot/euler.hpp: parse_sequence, the conversions): the axes (0 = x, 1 = y, 2 = z) of the first,
/// second and third rotation as written, and whether the rotations are
/// intrinsic (about the moving axes, upper-case string) or extrinsic (about
/// the fixed axes, lower-case string). Invariant: i != j and j != k.
struct EulerSequence {
  int i = 0;
  int j = 1;
  int k = 2;
  bool intrinsic = true;

  /// Proper Euler sequence (first axis repeated: "xyx", "ZXZ", ...); middle
  /// angle in [0, pi], singular at 0 and pi. Otherwise Tait-Bryan (all
  /// three axes different), middle angle in [-pi/2, pi/2], singular at +-pi/2.
  constexpr bool proper() const noexcept { return i == k; }
};

/// Index type of batch kernels.
using index_t = std::ptrdiff_t;

/// What a batch kernel found wrong: how many elements and the first one.
/// Kernels never throw; they write NaN into the affected outputs and report here.
struct BatchStatus {
  index_t count = 0;
  index_t first = -1;
  void flag(index_t i) noexcept {
    if (count++ == 0) first = i;
  }
  void merge(const BatchStatus& o, index_t offset) noexcept {
    if (o.count == 0) return;
    if (count == 0) first = o.first + offset;
    count += o.count;
  }
  explicit operator bool() const noexcept { return count != 0; }
};

template <class T>
inline constexpr T nan_v = std::numeric_limits<T>::quiet_NaN();

template <class T>
inline constexpr T pi_v = T(3.141592653589793238462643383279502884L);

/// Quaternion from 4 scalars in eigrot order [w, x, y, z].
template <class T>
inline Quat<T> load_quat(const T* p) noexcept {
  return Quat<T>(p[0], p[1], p[2], p[3]);
}
/// Store a quaternion as [w, x, y, z].
template <class T>
inline void store_quat(const Quat<T>& q, T* p) noexcept {
  p[0] = q.w();
  p[1] = q.x();
  p[2] = q.y();
  p[3] = q.z();
}
/// Row-major 3x3 load/store (numpy's C order).
template <class T>
inline Mat3<T> load_mat(const T* p) noexcept {
  Mat3<T> m;
  m << p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8];
  return m;
}
template <class T>
inline void store_mat(const Mat3<T>& m, T* p) noexcept {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p[3 * r + c] = m(r, c);
}
template <class T>
inline Vec3<T> load_vec(const T* p) noexcept {
  return Vec3<T>(p[0], p[1], p[2]);
}
template <class T>
inline void store_vec(const Vec3<T>& v, T* p) noexcept {
  p[0] = v[0];
  p[1] = v[1];
  p[2] = v[2];
}

namespace detail {
/// The working precision of the conversions that compute float in double and
/// round once at the end (issue #14: within ~0.5 ulp of float where float
/// arithmetic gave 2-10 ulp): double for float, T itself otherwise. Used where
/// the float kernel is compute-bound, not where float's halved memory traffic
/// is the point (quat_to_matrix, rotvec_to_quat, the quaternion algebra keep
/// float arithmetic). A building block that a single-rotation function and
/// its batch kernel share widens in one place, so that both stay bit for bit
/// the same.
template <class T>
using work_t = std::conditional_t<std::is_same_v<T, float>, double, T>;
}  // namespace detail

}  // namespace eigrot
