// eigrot/photogrammetry.hpp - drone yaw-pitch-roll, DJI gimbal angles and
// omega-phi-kappa in a (projected) world frame.
//
// Frames (design.md, "Wave 2: Photogrammetry and cameras"):
//  * body b: x forward (nose), y right, z down;
//  * navigation n: north, east, down (NED);
//  * camera B, photogrammetric (PATB) axes: x right, y to the image top,
//    z backwards out of the lens (the camera looks along -z);
//  * world E: east, north, up, or a projected CRS's easting, northing, up.
//
// The chain (all matrices map vectors of the right-hand frame into the
// left-hand one, active, v_E = C_EB v_B):
//   C_nb = R_z(yaw) R_y(pitch) R_x(roll)              (intrinsic "ZYX")
//   C_bB = S,   C_En = R_z(gamma) S,   S = [[0,1,0],[1,0,0],[0,0,-1]]
//   C_EB = C_En C_nb C_bB = R_x(omega) R_y(phi) R_z(kappa)   (Pix4D's definition)
// with gamma the grid (meridian) convergence at the camera; Wolf's
// object-to-image matrix opk_to_matrix(opk) (eigrot/euler.hpp) is C_EB^T.
// With all three angles 0 the camera looks straight down, the image top
// towards the nose.
//
// S (NED <-> ENU, and the nadir camera's C_bB) is a half turn about
// (1, 1, 0) / sqrt 2: symmetric, S^2 = I, and conjugating by it relabels the
// elementary rotations: S R_x(t) S = R_y(t), S R_y(t) S = R_x(t),
// S R_z(t) S = R_z(-t). Hence, exactly (no approximation),
//   C_EB = R_z(gamma) S R_z(yaw) R_y(pitch) R_x(roll) S
//        = R_z(gamma - yaw) R_x(pitch) R_y(roll)               ("ZXY")
// and for another camera mount C_bB = C: C_EB = R_z(gamma - yaw) R_x(pitch)
// R_y(roll) (S C). The conversions therefore cost one Euler matrix (one
// sincos per angle, eigrot/euler.hpp's closed form) and one extraction, the
// same building blocks as euler_to_matrix / matrix_to_euler, which the
// batch kernels (eigrot/batch/photogrammetry.hpp) run a block at a time with
// the same results bit for bit.
//
// Gimbal lock: the extracted angles follow matrix_to_euler's policy
// (eigrot/euler.hpp): they always reproduce the rotation; at phi = +-90 deg
// (omega-phi-kappa) or pitch = +-90 deg (yaw-pitch-roll) only the sum or
// difference of the outer angles is determined, and where the split is
// undetermined to working precision the third angle (kappa, roll) is 0.
#pragma once

// Marks the single-rotation API (tests/cpp/CMakeLists.txt: no header of
// eigrot/detail/ may pull it in).
#define EIGROT_SINGLE_LAYER 1

#include <cmath>

#include "euler.hpp"
#include "matrix.hpp"
#include "types.hpp"

namespace eigrot {

/// Yaw-pitch-roll: intrinsic Z-Y-X, C_nb = R_z(yaw) R_y(pitch) R_x(roll).
inline constexpr EulerSequence ypr_sequence{2, 1, 0, true};

namespace detail {
/// C_EB of the default (nadir) camera as one Euler sequence: R_z R_x R_y.
inline constexpr EulerSequence ypr_opk_sequence{2, 0, 1, true};
/// S C_EB S of the inverse: R_y(omega) R_x(phi) R_z(-kappa).
inline constexpr EulerSequence opk_ypr_sequence{1, 0, 2, true};
/// DJI: C_nb(dji) R_y(90 deg) = R_z(yaw) R_y(pitch + 90 deg) R_z(roll).
inline constexpr EulerSequence dji_sequence{2, 1, 2, true};
/// omega-phi-kappa as an active sequence: C_EB = R_x R_y R_z.
inline constexpr EulerSequence opk_active_sequence{0, 1, 2, true};

/// S M: rows 0 and 1 swapped, row 2 negated (exact).
template <class T>
inline Mat3<T> swap_ned_enu_rows(const Mat3<T>& m) noexcept {
  Mat3<T> r;
  r.row(0) = m.row(1);
  r.row(1) = m.row(0);
  r.row(2) = -m.row(2);
  return r;
}

/// t in (-pi, pi] (t + s for the yaw shift of opk_to_ypr; NaN stays NaN).
template <class T>
inline T wrap_angle(T t) noexcept {
  T r = std::remainder(t, T(2) * pi_v<T>);
  return r <= -pi_v<T> ? r + T(2) * pi_v<T> : r + T(0);
}
}  // namespace detail

/// S = [[0,1,0],[1,0,0],[0,0,-1]]: NED to ENU (and ENU to NED, S = S^T = S^-1),
/// and C_bB of a camera looking straight down with the image top towards the nose.
template <class T>
inline Mat3<T> ned_to_enu() noexcept {
  Mat3<T> s;
  s << T(0), T(1), T(0), T(1), T(0), T(0), T(0), T(0), T(-1);
  return s;
}

/// C_nb = R_z(yaw) R_y(pitch) R_x(roll) of [yaw, pitch, roll] (radians):
/// body (x forward, y right, z down) to navigation (north, east, down).
template <class T>
inline Mat3<T> ypr_to_matrix(const Vec3<T>& ypr) noexcept {
  return euler_to_matrix(ypr, ypr_sequence, false);
}

/// C_En = R_z(gamma) S: navigation (NED) to world (easting, northing, up of a
/// grid). gamma (radians) is the grid convergence: the angle from grid north
/// to true north, counter-clockwise positive, so true north is the grid
/// direction (-sin gamma, cos gamma). As pyproj's meridian_convergence it is
/// positive east of a Transverse Mercator's central meridian in the northern
/// hemisphere (there the meridians lean west towards the pole), negative west.
template <class T>
inline Mat3<T> navigation_to_world(T convergence) noexcept {
  return elementary_matrix(Axis::z, convergence) * ned_to_enu<T>();
}

/// C_EB = C_En C_nb C_bB: camera (PATB axes) to world, for a camera mounted
/// with camera-to-body rotation `camera_to_body` (ned_to_enu() for nadir).
template <class T>
inline Mat3<T> ypr_camera_to_world(const Vec3<T>& ypr, T convergence,
                                   const Mat3<T>& camera_to_body) noexcept {
  return navigation_to_world(convergence) * ypr_to_matrix(ypr) * camera_to_body;
}

// --------------------------------------------------------------------------
// Yaw-pitch-roll <-> omega-phi-kappa

/// [omega, phi, kappa] of a camera looking down (C_bB = S) from the body
/// attitude [yaw, pitch, roll] (radians, C_nb = R_z R_y R_x, NED) at a point
/// whose grid convergence is `convergence` (radians; 0 for a local ENU frame).
/// C_EB = R_x(omega) R_y(phi) R_z(kappa) = C_En C_nb C_bB, computed as
/// R_z(gamma - yaw) R_x(pitch) R_y(roll) (file comment) and extracted by
/// matrix_to_euler. `gimbal_lock` (if given): phi within atol of +-90 deg.
/// Sanity: yaw 90 deg -> kappa -90 deg; pitch 90 deg -> omega 90 deg.
template <class T>
inline Vec3<T> ypr_to_opk(const Vec3<T>& ypr, T convergence = T(0), bool* gimbal_lock = nullptr,
                          T atol = gimbal_atol<T>) noexcept {
  const Vec3<T> a(convergence - ypr[0], ypr[1], ypr[2]);
  return matrix_to_euler(euler_to_matrix(a, detail::ypr_opk_sequence, false),
                         detail::opk_active_sequence, false, gimbal_lock, atol);
}

/// The same for a camera mounted with camera-to-body rotation C (C_bB = C,
/// the camera's PATB axes in body coordinates; ned_to_enu() is the nadir
/// camera): C_EB = R_z(gamma - yaw) R_x(pitch) R_y(roll) (S C).
/// Precondition: C is a rotation.
template <class T>
inline Vec3<T> ypr_to_opk(const Vec3<T>& ypr, T convergence, const Mat3<T>& camera_to_body,
                          bool* gimbal_lock = nullptr, T atol = gimbal_atol<T>) noexcept {
  const Vec3<T> a(convergence - ypr[0], ypr[1], ypr[2]);
  const Mat3<T> m = euler_to_matrix(a, detail::ypr_opk_sequence, false);
  const Mat3<T> c = detail::swap_ned_enu_rows(camera_to_body);
  return matrix_to_euler(Mat3<T>(m * c), detail::opk_active_sequence, false, gimbal_lock, atol);
}

/// [yaw, pitch, roll] (radians, canonical ZYX ranges) of the body carrying a
/// nadir camera with [omega, phi, kappa] at grid convergence `convergence`:
/// C_nb = C_En^T C_EB C_bB^T = R_z(gamma) R_y(omega) R_x(phi) R_z(-kappa), i.e.
/// the ZYX angles of R_y(omega) R_x(phi) R_z(-kappa) with gamma added to yaw
/// (wrapped to (-pi, pi]). `gimbal_lock`: pitch within atol of +-90 deg.
/// NaN anywhere gives NaN in all three.
template <class T>
inline Vec3<T> opk_to_ypr(const Vec3<T>& opk, T convergence = T(0), bool* gimbal_lock = nullptr,
                          T atol = gimbal_atol<T>) noexcept {
  const Vec3<T> a(opk[0], opk[1], -opk[2]);
  Vec3<T> y = matrix_to_euler(euler_to_matrix(a, detail::opk_ypr_sequence, false), ypr_sequence,
                              false, gimbal_lock, atol);
  if (std::isnan(convergence)) return Vec3<T>::Constant(nan_v<T>);
  y[0] = detail::wrap_angle(y[0] + convergence);
  return y;
}

/// The same for a camera mounted with camera-to-body rotation C:
/// C_nb = R_z(gamma) [R_y(omega) R_x(phi) R_z(-kappa)] (S C^T).
/// Precondition: C is a rotation.
template <class T>
inline Vec3<T> opk_to_ypr(const Vec3<T>& opk, T convergence, const Mat3<T>& camera_to_body,
                          bool* gimbal_lock = nullptr, T atol = gimbal_atol<T>) noexcept {
  const Vec3<T> a(opk[0], opk[1], -opk[2]);
  const Mat3<T> m = euler_to_matrix(a, detail::opk_ypr_sequence, false);
  const Mat3<T> c = detail::swap_ned_enu_rows(Mat3<T>(camera_to_body.transpose()));
  Vec3<T> y = matrix_to_euler(Mat3<T>(m * c), ypr_sequence, false, gimbal_lock, atol);
  if (std::isnan(convergence)) return Vec3<T>::Constant(nan_v<T>);
  y[0] = detail::wrap_angle(y[0] + convergence);
  return y;
}

// --------------------------------------------------------------------------
// DJI gimbal angles

/// [yaw, pitch, roll] of the looking-down chain from DJI's gimbal angles
/// (XMP drone-dji:GimbalYawDegree, GimbalPitchDegree, GimbalRollDegree, here
/// in radians): Z-Y-X angles in NED of a camera frame whose zero attitude
/// looks forward (x along the optical axis, y right, z towards the image
/// bottom), so gimbal pitch is -90 deg at nadir. The looking-down body of the
/// chain is that frame turned by R_y(90 deg):
///   C_nb = C_nb(dji) R_y(90 deg) = R_z(yaw) R_y(pitch + 90 deg) R_z(roll)
/// (R_x(roll) R_y(90 deg) = R_y(90 deg) R_z(roll)), re-expressed as ZYX
/// angles. This is "pitch + 90" only when roll = 0: the nadir frames written
/// as pitch -90, roll +-180 come out looking down with yaw + 180 deg.
/// A forward-looking frame (gimbal pitch 0) is at pitch +90 deg of the chain,
/// its gimbal lock (`gimbal_lock`, within atol).
template <class T>
inline Vec3<T> dji_gimbal_to_ypr(T yaw, T pitch, T roll, bool* gimbal_lock = nullptr,
                                 T atol = gimbal_atol<T>) noexcept {
  const Vec3<T> a(yaw, pitch + pi_v<T> / T(2), roll);
  return matrix_to_euler(euler_to_matrix(a, detail::dji_sequence, false), ypr_sequence, false,
                         gimbal_lock, atol);
}

}  // namespace eigrot
