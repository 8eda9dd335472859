// Tests of eigrot/so3.hpp: hat and vee; the SO(3) Jacobians against their
// series summed in long double, their identities (J_l(r) = J_r(-r) = J_r^T,
// inverses) and the first-order property exp(r + d) = exp(r) exp(J_r d).
// Float and double.
#include "eigrot/so3.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "eigrot/axis_angle.hpp"
#include "helpers.hpp"

using namespace eigrot_test;

namespace {

using LMat = Eigen::Matrix<long double, 3, 3>;

/// J_r = sum_k (-[r]_x)^k / (k+1)!, J_l with +[r]_x, in long double.
LMat series_jacobian(const Vec3<double>& r, bool right) {
  LMat k;
  const long double x = r[0], y = r[1], z = r[2];
  k << 0, -z, y, z, 0, -x, -y, x, 0;
  if (right) k = -k;
  LMat term = LMat::Identity(), sum = LMat::Identity();
  for (int n = 1; n < 200; ++n) {
    term = (term * k) / static_cast<long double>(n + 1);
    sum += term;
    if (term.cwiseAbs().maxCoeff() < 1e-30L) break;
  }
  return sum;
}

Vec3<double> direction(unsigned seed) {
  const auto v = uniform_values<double>(seed, 3, -1.0, 1.0);
  return Vec3<double>(v[0], v[1], v[2]).normalized();
}

}  // namespace

TEST_CASE_TEMPLATE("so3_hat and so3_vee", T, EIGROT_SCALARS) {
  const Vec3<T> v(T(1), T(-2), T(3)), w(T(0.5), T(4), T(-1));
  const Mat3<T> s = eigrot::so3_hat(v);
  CHECK((s * w - v.cross(w)).cwiseAbs().maxCoeff() == T(0));
  CHECK(eigrot::so3_vee(s) == v);
  Mat3<T> a = s;
  a(0, 0) = std::numeric_limits<T>::quiet_NaN();
  CHECK(eigrot::so3_vee(a).hasNaN());
}

TEST_CASE("SO(3) Jacobians match their series to 1e-14 of the terms from |r| = 1e-12 to 12") {
  double worst = 0;
  unsigned seed = 1;
  for (double t = 1e-12; t < 12.6; t *= 1.5) {
    const Vec3<double> r = t * direction(seed++);
    const LMat jr = series_jacobian(r, true), jl = series_jacobian(r, false);
    const Mat3<double> got[4] = {eigrot::so3_right_jacobian(r), eigrot::so3_left_jacobian(r),
                                 eigrot::so3_right_jacobian_inverse(r),
                                 eigrot::so3_left_jacobian_inverse(r)};
    const bool near_2pi = std::abs(t - 2 * M_PI) < 0.3 || std::abs(t - 4 * M_PI) < 0.3;
    const LMat want[4] = {jr, jl, near_2pi ? jr : LMat(jr.inverse()),
                          near_2pi ? jl : LMat(jl.inverse())};
    for (int k = 0; k < 4; ++k) {
      if (k >= 2 && near_2pi) continue;
      const LMat dev = want[k] - LMat::Identity();
      const long double scale = std::max(dev.cwiseAbs().maxCoeff(), 1e-300L);
      const long double err = (got[k].cast<long double>() - want[k]).cwiseAbs().maxCoeff();
      // the entries near 1 carry their own rounding (1.1e-16)
      worst = std::max(worst, double((err - 1.2e-16L * want[k].cwiseAbs().maxCoeff()) / scale));
    }
  }
  CHECK(worst <= 1e-14);
}

TEST_CASE_TEMPLATE("SO(3) Jacobians: identities and the first-order property", T, EIGROT_SCALARS) {
  const T tol = std::is_same_v<T, float> ? T(2e-6) : T(2e-14);
  for (unsigned seed = 0; seed < 20; ++seed) {
    const Vec3<T> r = (0.3 * double(seed) * direction(seed + 100)).template cast<T>();
    const Mat3<T> jr = eigrot::so3_right_jacobian(r), jl = eigrot::so3_left_jacobian(r);
    CHECK((jl - eigrot::so3_right_jacobian(Vec3<T>(-r))).cwiseAbs().maxCoeff() <= tol);
    CHECK((jl - jr.transpose()).cwiseAbs().maxCoeff() <= tol);
    if (std::abs(r.norm() - T(2 * M_PI)) > T(0.3)) {
      CHECK((jr * eigrot::so3_right_jacobian_inverse(r) - Mat3<T>::Identity()).cwiseAbs().maxCoeff()
            <= 10 * tol);
      CHECK((jl * eigrot::so3_left_jacobian_inverse(r) - Mat3<T>::Identity()).cwiseAbs().maxCoeff()
            <= 10 * tol);
    }
  }
  if constexpr (std::is_same_v<T, double>) {
    const Vec3<double> r(0.4, -1.7, 2.2), d(1e-5, -3e-5, 2e-5);
    const Mat3<double> lhs = eigrot::rotvec_to_matrix(Vec3<double>(r + d));
    const Mat3<double> right = eigrot::rotvec_to_matrix(r) *
                               eigrot::rotvec_to_matrix(Vec3<double>(eigrot::so3_right_jacobian(r) * d));
    const Mat3<double> left = eigrot::rotvec_to_matrix(Vec3<double>(eigrot::so3_left_jacobian(r) * d)) *
                              eigrot::rotvec_to_matrix(r);
    CHECK((lhs - right).cwiseAbs().maxCoeff() < 1e-9);  // O(|d|^2) ~ 1e-9
    CHECK((lhs - left).cwiseAbs().maxCoeff() < 1e-9);
  }
  // at 0: the identity; at 2 pi: finite, huge inverse
  CHECK(eigrot::so3_right_jacobian_inverse(Vec3<T>(Vec3<T>::Zero())) == Mat3<T>::Identity());
  const Mat3<T> big = eigrot::so3_right_jacobian_inverse(Vec3<T>(T(2 * M_PI), T(0), T(0)));
  CHECK(big.allFinite());
  CHECK(big.cwiseAbs().maxCoeff() > T(1e6));
}

