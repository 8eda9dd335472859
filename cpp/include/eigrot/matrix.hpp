// eigrot/matrix.hpp - elementary rotations, rotation-matrix tests, orthonormalisation.
#pragma once

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "types.hpp"

// Marks the single-rotation API (tests/cpp/CMakeLists.txt: no header of
// eigrot/detail/ may pull it in).
#define EIGROT_SINGLE_LAYER 1

namespace eigrot {

/// Coordinate axis of an elementary rotation.
enum class Axis : int { x = 0, y = 1, z = 2 };

/// Elementary rotation by t about a coordinate axis.
///
/// Active (passive = false) rotates a vector by t, right-hand rule:
///   R_x(t) = [[1,0,0],[0,c,-s],[0,s,c]], R_y(t) = [[c,0,s],[0,1,0],[-s,0,c]],
///   R_z(t) = [[c,-s,0],[s,c,0],[0,0,1]].
/// Passive (passive = true) rotates the axes instead: M_a(t) = R_a(t)^T
/// (the lecture-note and photogrammetry form, M_x(t) = [[1,0,0],[0,c,s],[0,-s,c]]).
template <class T>
inline Mat3<T> elementary_matrix(Axis axis, T t, bool passive = false) noexcept {
  const T c = std::cos(t);
  const T s = passive ? -std::sin(t) : std::sin(t);
  Mat3<T> m = Mat3<T>::Identity();
  const int a = static_cast<int>(axis);
  const int i = (a + 1) % 3, j = (a + 2) % 3;  // the rotated plane (i, j), cyclic
  m(i, i) = c;
  m(i, j) = -s;
  m(j, i) = s;
  m(j, j) = c;
  return m;
}

/// Largest deviation of M from a rotation matrix: max over the entries of
/// |M M^T - I|, |M^T M - I| and |cof(M) - M| (a rotation equals its cofactor
/// matrix, which with orthonormality means det M = +1). NaN for NaN input.
template <class T>
inline T rotation_deviation(const Mat3<T>& m) noexcept {
  const Mat3<T> I = Mat3<T>::Identity();
  Mat3<T> cof;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const int r1 = (r + 1) % 3, r2 = (r + 2) % 3, c1 = (c + 1) % 3, c2 = (c + 2) % 3;
      cof(r, c) = m(r1, c1) * m(r2, c2) - m(r1, c2) * m(r2, c1);
    }
  const T d1 = (m * m.transpose() - I).cwiseAbs().maxCoeff();
  const T d2 = (m.transpose() * m - I).cwiseAbs().maxCoeff();
  const T d3 = (cof - m).cwiseAbs().maxCoeff();
  if (!(d1 == d1) || !(d2 == d2) || !(d3 == d3)) return nan_v<T>;
  return std::max(d1, std::max(d2, d3));
}

/// True when M is a rotation within atol: rows and columns orthonormal and
/// every element equal to its cofactor (det +1), each to atol. False for NaN.
template <class T>
inline bool is_rotation_matrix(const Mat3<T>& m, T atol) noexcept {
  return rotation_deviation(m) <= atol;  // NaN compares false
}

/// Tolerance the `matrix_to_*` conversions accept before calling a matrix
/// "not a rotation": 1e-4 in the entries of M M^T - I and cof(M) - M. It lets
/// through everything off a rotation by rounding (float32 arithmetic, or six
/// significant digits read from a text file, ~1e-6), and rejects reflections
/// (deviation 2), scaled rotations by more than 1e-4 and garbage.
template <class T>
inline constexpr T matrix_check_tolerance = T(1e-4);

/// Cheap test used by the `matrix_to_*` kernels: false when M is clearly no
/// rotation (see matrix_check_tolerance); true for rotations up to rounding
/// and for NaN input (NaN in, NaN out).
template <class T>
inline bool acceptable_rotation(const Mat3<T>& m) noexcept {
  return !(rotation_deviation(m) > matrix_check_tolerance<T>);
}

/// Nearest rotation matrix to M in the Frobenius norm (orthogonal Procrustes):
/// with M = U S V^T, R = U diag(1, 1, det(U V^T)) V^T, so det R = +1 even when
/// M is closer to a reflection. Non-finite input gives NaN.
template <class T>
inline Mat3<T> orthonormalize(const Mat3<T>& m) noexcept {
  if (!m.allFinite()) return Mat3<T>::Constant(nan_v<T>);
  const Eigen::JacobiSVD<Mat3<T>> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Mat3<T> U = svd.matrixU();
  const Mat3<T> V = svd.matrixV();
  Vec3<T> d(T(1), T(1), (U * V.transpose()).determinant() < T(0) ? T(-1) : T(1));
  return U * d.asDiagonal() * V.transpose();
}

}  // namespace eigrot
