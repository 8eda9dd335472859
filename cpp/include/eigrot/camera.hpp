// eigrot/camera.hpp - camera rotations and poses: omega-phi-kappa to the
// world-to-camera matrices of computer-vision tools, centres and translations.
//
// A pose is x_cam = R (X - C) = R X + t: R the world-to-camera rotation, C
// the projection centre in world coordinates, t = -R C (camera_translation),
// C = -R^T t (camera_center).
//
// Camera axes:
//   convention  x      y           z                 used by
//   patb        right  image top   backwards (-view) PATB, Pix4D, Metashape's
//                                                    omega-phi-kappa, OpenGL, Blender
//   opencv      right  image down  forwards (view)   OpenCV, COLMAP, OpenSfM, ODM
// The two differ by F = diag(1, -1, -1) (a half turn about x, F = F^T = F^-1):
// R_opencv = F R_patb for world-to-camera matrices, R_patb^T F for
// camera-to-world ones (flip_camera_axes).
//
// omega-phi-kappa (eigrot/euler.hpp): Wolf's object-to-image matrix
// M = opk_to_matrix(opk) = M_z(kappa) M_y(phi) M_x(omega) is the patb
// world-to-camera rotation (the transpose of Pix4D's C_EB = R_x R_y R_z).
#pragma once

// Marks the single-rotation API (tests/cpp/CMakeLists.txt: no header of
// eigrot/detail/ may pull it in).
#define EIGROT_SINGLE_LAYER 1

#include "euler.hpp"
#include "matrix.hpp"
#include "types.hpp"

namespace eigrot {

/// Axes of a camera frame (file comment).
enum class CameraConvention : int {
  opencv = 0,  ///< x right, y down, z forward (OpenCV, COLMAP, OpenSfM)
  patb = 1,    ///< x right, y up, z backward (PATB, OpenGL, Blender)
};

/// F R: negates rows 1 and 2 (exact). On a world-to-camera rotation it swaps
/// the camera axes between the patb and opencv conventions (either way).
template <class T>
inline Mat3<T> flip_camera_axes(const Mat3<T>& R) noexcept {
  Mat3<T> r = R;
  r.row(1) = -R.row(1);
  r.row(2) = -R.row(2);
  return r;
}

/// R F: negates columns 1 and 2 (exact): the same flip for camera-to-world
/// rotations (camera poses as OpenGL / Blender / NeRF "transform" matrices).
template <class T>
inline Mat3<T> flip_camera_axes_c2w(const Mat3<T>& R) noexcept {
  Mat3<T> r = R;
  r.col(1) = -R.col(1);
  r.col(2) = -R.col(2);
  return r;
}

/// World-to-camera rotation R (x_cam = R (X - C)) of omega-phi-kappa (radians):
/// patb: opk_to_matrix(opk); opencv: F opk_to_matrix(opk).
template <class T>
inline Mat3<T> opk_to_camera_matrix(const Vec3<T>& opk,
                                    CameraConvention conv = CameraConvention::opencv) noexcept {
  const Mat3<T> m = opk_to_matrix(opk);
  return conv == CameraConvention::patb ? m : flip_camera_axes(m);
}

/// [omega, phi, kappa] of a world-to-camera rotation in convention `conv`
/// (matrix_to_opk of R, or of F R for opencv; its gimbal policy at phi = +-90 deg).
/// Precondition: R is a rotation (off by rounding at most).
template <class T>
inline Vec3<T> camera_matrix_to_opk(const Mat3<T>& R,
                                    CameraConvention conv = CameraConvention::opencv,
                                    bool* gimbal_lock = nullptr,
                                    T atol = gimbal_atol<T>) noexcept {
  return matrix_to_opk(conv == CameraConvention::patb ? R : flip_camera_axes(R), gimbal_lock,
                       atol);
}

/// Projection centre C = -R^T t of the pose x_cam = R X + t (any convention:
/// the centre is where x_cam = 0). Precondition: R is a rotation.
template <class T>
inline Vec3<T> camera_center(const Mat3<T>& R, const Vec3<T>& t) noexcept {
  return -(R.transpose() * t);
}

/// Translation t = -R C of the pose x_cam = R (X - C) = R X + t.
template <class T>
inline Vec3<T> camera_translation(const Mat3<T>& R, const Vec3<T>& C) noexcept {
  return -(R * C);
}

}  // namespace eigrot
