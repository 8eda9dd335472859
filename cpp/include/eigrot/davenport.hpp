// eigrot/davenport.hpp - Davenport angles: rotations about three arbitrary
// unit axes n1, n2, n3 with n2 perpendicular to n1 and to n3 (scipy's
// Rotation.from_davenport / as_davenport). Euler angles are the special case
// of coordinate axes.
//
// Extrinsic (about the fixed axes): M = R_n3(t3) R_n2(t2) R_n1(t1);
// intrinsic (about the moving axes): M = R_n1(t1) R_n2(t2) R_n3(t3), which
// is the extrinsic product of the reversed sequence (n3, n2, n1), angles reversed.
//
// Extraction by a change of basis (P. B. Davenport, "Rotations about
// nonorthogonal axes", AIAA J. 11(6), 1973; the same angles as scipy's
// implementation of Bernardes & Viollet, PLoS ONE 17(11), 2022): in the
// orthonormal frame B = [e1, e2, e3] with e1 = n1, e2 = n2, e3 = n1 x n2 the
// third axis lies in the e1-e3 plane, n3 = cos(l) e1 + sin(l) e3 with
// l = atan2(n3 . e3, n3 . e1), so R_n3(t) = R_y(-l) R_x(t) R_y(l) in B and
//   R_y(l) B^T M B = R_x(t3) R_y(t2 + l) R_x(t1),
// the extrinsic proper Euler sequence "xyx" with angles (t1, t2 + l, t3). Its
// extraction (eigrot/euler.hpp: accurate everywhere, gimbal lock included)
// gives the Davenport angles; the middle one is in [-l, pi - l], singular at
// its ends. For l < 0, scipy's choice (the set compatible with its Euler
// angles) is kept: the frame is built on -n2 and t2 negated, so l > 0.
#pragma once

// Marks the single-rotation API (tests/cpp/CMakeLists.txt: no header of
// eigrot/detail/ may pull it in).
#define EIGROT_SINGLE_LAYER 1

#include <cmath>
#include <limits>
#include <utility>

#include "euler.hpp"
#include "matrix.hpp"
#include "quaternion.hpp"
#include "types.hpp"

namespace eigrot {

/// Tolerance of the perpendicularity test of Davenport axes: |n1 . n2| and
/// |n2 . n3| of the normalised axes at most this (scipy's 1e-7).
template <class T>
inline constexpr T davenport_axes_atol = std::is_same_v<T, float> ? T(1e-6) : T(1e-7);

/// Whether the rows of `axes` are valid Davenport axes: finite, non-zero,
/// the middle one perpendicular to the other two (to davenport_axes_atol).
template <class T>
inline bool davenport_axes_valid(const Mat3<T>& axes) noexcept {
  if (!axes.allFinite()) return false;
  Vec3<T> n[3];
  for (int k = 0; k < 3; ++k) {
    n[k] = axes.row(k).transpose();
    const T len = n[k].norm();
    if (!(len > T(0))) return false;
    n[k] /= len;
  }
  return std::abs(n[0].dot(n[1])) <= davenport_axes_atol<T> &&
         std::abs(n[1].dot(n[2])) <= davenport_axes_atol<T>;
}

/// Rotation matrix of Davenport angles about the rows of `axes` (normalised
/// here). Precondition: davenport_axes_valid(axes).
template <class T>
inline Mat3<T> davenport_to_matrix(const Mat3<T>& axes, const Vec3<T>& angles,
                                   bool intrinsic) noexcept {
  Mat3<T> R[3];
  for (int k = 0; k < 3; ++k)
    R[k] = Eigen::AngleAxis<T>(angles[k], axes.row(k).transpose().normalized()).toRotationMatrix();
  return intrinsic ? Mat3<T>(R[0] * R[1] * R[2]) : Mat3<T>(R[2] * R[1] * R[0]);
}

/// Unit quaternion (canonical sign) of Davenport angles: the Hamilton
/// product of q_k = (cos t_k/2, sin t_k/2 n_k) in the order of the matrices.
template <class T>
inline Quat<T> davenport_to_quat(const Mat3<T>& axes, const Vec3<T>& angles,
                                 bool intrinsic) noexcept {
  Quat<T> q[3];
  for (int k = 0; k < 3; ++k) {
    const Vec3<T> n = axes.row(k).transpose().normalized();
    const T h = T(0.5) * angles[k];
    const T s = std::sin(h);
    q[k] = Quat<T>(std::cos(h), s * n[0], s * n[1], s * n[2]);
  }
  Quat<T> r = intrinsic ? Quat<T>(q[0] * q[1] * q[2]) : Quat<T>(q[2] * q[1] * q[0]);
  return quat_canonical(r);
}

/// Davenport angles of a rotation matrix (see the file comment): t1, t3 in
/// (-pi, pi], t2 in [-l, pi - l] (l as above, after scipy's sign choice).
/// At gimbal lock (t2 + l at 0 or pi) t3 = 0 and t1 carries the determined
/// combination; `gimbal_lock`, if given, says whether t2 + l is within atol
/// of 0 or pi. Precondition: M a rotation, davenport_axes_valid(axes).
template <class T>
inline Vec3<T> matrix_to_davenport(const Mat3<T>& M, const Mat3<T>& axes, bool intrinsic,
                                   bool* gimbal_lock = nullptr,
                                   T atol = gimbal_atol<T>) noexcept {
  Vec3<T> n1 = axes.row(intrinsic ? 2 : 0).transpose().normalized();
  Vec3<T> n2 = axes.row(1).transpose().normalized();
  const Vec3<T> n3 = axes.row(intrinsic ? 0 : 2).transpose().normalized();
  // an orthonormal frame: n2 made exactly perpendicular to n1 (it is to 1e-7)
  n2 = (n2 - n2.dot(n1) * n1).normalized();
  Vec3<T> e3 = n1.cross(n2);
  T lam = std::atan2(n3.dot(e3), n3.dot(n1));
  const bool flip = lam < T(0);
  if (flip) {
    n2 = -n2;
    e3 = -e3;
    lam = -lam;
  }
  Mat3<T> B;
  B.col(0) = n1;
  B.col(1) = n2;
  B.col(2) = e3;
  const Mat3<T> Mp = elementary_matrix(Axis::y, lam) * (B.transpose() * M * B);
  const EulerSequence xyx{0, 1, 0, false};
  bool g = false;
  Vec3<T> a = matrix_to_euler(Mp, xyx, false, &g, atol);
  if (gimbal_lock) *gimbal_lock = g;
  if (intrinsic && g && a[2] == T(0)) {
    // Locked: the extraction put the determined combination into the first
    // angle of the reversed sequence, the user's third. Move it to the
    // user's first (eigrot's rule: the third angle is 0): at middle 0 only
    // u1 + u3 is fixed, at middle pi only u1 - u3; keep the move only if it
    // reproduces the matrix as well (i.e. this really was the locked case).
    const bool at_zero = std::abs(a[1]) < pi_v<T> / 2;
    const Vec3<T> moved(T(0), a[1], at_zero ? a[0] : -a[0]);
    const T e0 = (euler_to_matrix(a, xyx) - Mp).cwiseAbs().maxCoeff();
    const T e1 = (euler_to_matrix(moved, xyx) - Mp).cwiseAbs().maxCoeff();
    if (e1 <= e0 + T(8) * std::numeric_limits<T>::epsilon()) a = moved;
  }
  a[1] -= lam;
  if (flip) a[1] = -a[1];
  if (intrinsic) std::swap(a[0], a[2]);
  return a;
}

/// Davenport angles of a quaternion (any q != 0).
template <class T>
inline Vec3<T> quat_to_davenport(const Quat<T>& q, const Mat3<T>& axes, bool intrinsic,
                                 bool* gimbal_lock = nullptr, T atol = gimbal_atol<T>) noexcept {
  return matrix_to_davenport(quat_to_matrix(q), axes, intrinsic, gimbal_lock, atol);
}

}  // namespace eigrot
