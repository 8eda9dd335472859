// Helpers of the Davenport-angle tests (test_davenport.cpp,
// batch/test_davenport.cpp): random non-orthogonal axis triples (each axis
// orthogonal to its neighbour, scaled) and the product of the axis rotations
// by Rodrigues' formula (helpers.hpp's ref_rodrigues).
#pragma once

#include "eigrot/types.hpp"
#include "helpers.hpp"

namespace eigrot_test {
template <class T>
Mat3<T> random_axes(Rng& rng) {
  const Vec3<T> n1 = random_unit<T>(rng);
  const Vec3<T> n2 = n1.cross(random_unit<T>(rng)).normalized();
  const Vec3<T> n3 = n2.cross(random_unit<T>(rng)).normalized();
  Mat3<T> a;
  a.row(0) = n1.transpose() * uniform(rng, T(0.5), T(2));
  a.row(1) = n2.transpose() * uniform(rng, T(0.5), T(2));
  a.row(2) = n3.transpose() * uniform(rng, T(0.5), T(2));
  return a;
}
template <class T>
Mat3<T> ref_davenport(const Mat3<T>& axes, const Vec3<T>& t, bool intrinsic) {
  Mat3<T> R[3];
  for (int k = 0; k < 3; ++k) R[k] = ref_rodrigues(Vec3<T>(axes.row(k).transpose()), t[k]);
  return intrinsic ? Mat3<T>(R[0] * R[1] * R[2]) : Mat3<T>(R[2] * R[1] * R[0]);
}
}  // namespace eigrot_test
