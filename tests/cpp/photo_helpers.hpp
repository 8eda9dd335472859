// Helpers of the photogrammetry and camera tests (test_photogrammetry.cpp,
// test_camera.cpp, batch/test_photogrammetry.cpp): the frame chain written
// from the definitions with helpers.hpp's elementary matrices, random angles
// and mounts, an index_t-indexed buffer.
#pragma once

#include <cstddef>
#include <type_traits>
#include <vector>

#include "eigrot/types.hpp"
#include "helpers.hpp"

namespace eigrot_test::photo_test {
using eigrot::index_t;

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

}  // namespace eigrot_test::photo_test
