// Tests of eigrot/axis_angle.hpp: axis-angle and rotation vectors to and from
// matrices and quaternions. Canonical outputs: angle in [0, pi], axis
// [1, 0, 0] at angle 0, at angle pi the axis whose quaternion is canonical.
// Float and double.
#include "eigrot/axis_angle.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "helpers.hpp"

using namespace eigrot_test;

namespace {
template <class T>
Vec3<T> V(double x, double y, double z) {
  return Vec3<T>(T(x), T(y), T(z));
}
}  // namespace

// ---------------------------------------------------------------------------
// Axis-angle -> matrix / quaternion

TEST_CASE_TEMPLATE("axis_angle_to_matrix about x, y, z is the active elementary rotation", T,
                   EIGROT_SCALARS) {
  for (double a : {0.0, 0.3, -1.2, 1.5707963267948966, 3.141592653589793, 4.0}) {
    const T t = T(a);
    CHECK(max_abs_diff(eigrot::axis_angle_to_matrix(V<T>(1, 0, 0), t), ref_Rx(t)) <= tol<T>(4));
    CHECK(max_abs_diff(eigrot::axis_angle_to_matrix(V<T>(0, 1, 0), t), ref_Ry(t)) <= tol<T>(4));
    CHECK(max_abs_diff(eigrot::axis_angle_to_matrix(V<T>(0, 0, 1), t), ref_Rz(t)) <= tol<T>(4));
  }
  // right-hand rule, 90 degrees about z takes x to y
  const Mat3<T> m = eigrot::axis_angle_to_matrix(V<T>(0, 0, 1), pi<T>() / 2);
  CHECK(max_abs_diff((m * Vec3<T>::UnitX()).eval(), Vec3<T>::UnitY().eval()) <= tol<T>(4));
}

TEST_CASE_TEMPLATE("axis_angle_to_matrix equals F^T R_x F and Eigen's AngleAxis", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(41);
  for (int n = 0; n < 200; ++n) {
    const Vec3<T> u = random_unit<T>(rng);
    const T t = uniform<T>(rng, -T(2) * pi<T>(), T(2) * pi<T>());
    const Mat3<T> m = eigrot::axis_angle_to_matrix(u, t);
    CHECK(max_abs_diff(m, ref_axis_angle_matrix(u, t)) <= tol<T>(32));
    CHECK(max_abs_diff(m, Eigen::AngleAxis<T>(t, u).toRotationMatrix()) <= tol<T>(32));
    CHECK(is_rotation(m, tol<T>(16)));
    // the axis is normalised; (-u, -t) and (u, t + 2 pi) are the same rotation
    CHECK(max_abs_diff(eigrot::axis_angle_to_matrix((T(7.5) * u).eval(), t), m) <= tol<T>(32));
    CHECK(max_abs_diff(eigrot::axis_angle_to_matrix((-u).eval(), -t), m) <= tol<T>(32));
  }
}

TEST_CASE_TEMPLATE("axis_angle_to_matrix: angle 0 is the identity for any axis", T,
                   EIGROT_SCALARS) {
  CHECK(max_abs_diff(eigrot::axis_angle_to_matrix(V<T>(0.3, -2, 5), T(0)),
                     Mat3<T>::Identity().eval()) == T(0));
}

TEST_CASE_TEMPLATE("axis_angle_to_quat: canonical, identity, 180 degrees", T, EIGROT_SCALARS) {
  using eigrot::axis_angle_to_quat;
  CHECK(max_abs_diff(axis_angle_to_quat(V<T>(0, 0, 1), T(0)), Quat<T>::Identity()) == T(0));
  // 180 degrees about +-x, +-y, +-z. T(pi) is not exactly pi, so
  // s = cos(T(pi)/2) is a tiny number of either sign; whatever it is, the
  // result is canonical and is the half turn (0, u) up to sign.
  for (int a = 0; a < 3; ++a) {
    for (int s : {1, -1}) {
      const Vec3<T> u = T(s) * Vec3<T>::Unit(a);
      const Quat<T> q = axis_angle_to_quat(u, pi<T>());
      CHECK(is_canonical(q));
      CHECK(std::abs(q.w()) <= tol<T>(1));
      Quat<T> want(T(0), T(0), T(0), T(0));
      want.coeffs()[a] = T(1);  // coeffs() = [x y z w]
      CHECK(rotation_diff(q, want) <= tol<T>(2));
    }
  }
  // negative angle: s >= 0 is kept by flipping the vector part
  const Quat<T> q = axis_angle_to_quat(V<T>(0, 0, 1), -pi<T>() / 2);
  const T h = std::sqrt(T(0.5));
  CHECK(is_canonical(q));
  CHECK(max_abs_diff(q, Quat<T>(h, T(0), T(0), -h)) <= tol<T>(2));
  // angle > pi: s < 0 before canonicalisation, still the same rotation
  const Quat<T> q3 = axis_angle_to_quat(V<T>(1, 0, 0), T(1.5) * pi<T>());
  CHECK(is_canonical(q3));
  CHECK(max_abs_diff(q3, Quat<T>(h, -h, T(0), T(0))) <= tol<T>(4));
}

TEST_CASE_TEMPLATE("axis_angle_to_quat matches axis_angle_to_matrix", T, EIGROT_SCALARS) {
  Rng rng = make_rng(43);
  for (int n = 0; n < 200; ++n) {
    const Vec3<T> u = random_unit<T>(rng) * uniform<T>(rng, T(0.1), T(10));
    const T t = uniform<T>(rng, -T(4), T(4));
    const Quat<T> q = eigrot::axis_angle_to_quat(u, t);
    CHECK(is_canonical(q));
    CHECK(max_abs_diff(eigrot::quat_to_matrix(q), eigrot::axis_angle_to_matrix(u, t)) <=
          tol<T>(32));
  }
}

// ---------------------------------------------------------------------------
// Quaternion / matrix -> axis-angle

TEST_CASE_TEMPLATE("quat_to_axis_angle: identity gives axis (1, 0, 0) and angle 0 exactly", T,
                   EIGROT_SCALARS) {
  Vec3<T> axis;
  T angle;
  for (double w : {1.0, -1.0, 3.0}) {
    eigrot::quat_to_axis_angle(Quat<T>(T(w), T(0), T(0), T(0)), axis, angle);
    CHECK(angle == T(0));
    CHECK(axis == Vec3<T>::UnitX());
  }
  eigrot::matrix_to_axis_angle(Mat3<T>::Identity().eval(), axis, angle);
  CHECK(angle == T(0));
  CHECK(axis == Vec3<T>::UnitX());
}

TEST_CASE_TEMPLATE("quat_to_axis_angle: 0 <= angle <= pi for non-unit and negative-s input", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(47);
  for (int n = 0; n < 300; ++n) {
    Quat<T> q = random_quat<T>(rng);
    q.coeffs() *= uniform<T>(rng, T(0.2), T(5));
    Vec3<T> axis;
    T angle;
    eigrot::quat_to_axis_angle(q, axis, angle);
    CHECK(angle >= T(0));
    CHECK(angle <= pi<T>());
    CHECK(std::abs(axis.norm() - T(1)) <= tol<T>(4));
    CHECK(max_abs_diff(eigrot::axis_angle_to_matrix(axis, angle), eigrot::quat_to_matrix(q)) <=
          tol<T>(32));
  }
}

TEST_CASE_TEMPLATE("quat_to_axis_angle at 180 degrees gives the canonical axis", T,
                   EIGROT_SCALARS) {
  Vec3<T> axis;
  T angle;
  eigrot::quat_to_axis_angle(Quat<T>(T(0), T(0), T(-1), T(0)), axis, angle);
  CHECK(angle == doctest::Approx(double(pi<T>())));
  CHECK(max_abs_diff(axis, V<T>(0, 1, 0)) == T(0));
  eigrot::quat_to_axis_angle(Quat<T>(T(0), T(0), T(-1), T(1)), axis, angle);
  const T h = std::sqrt(T(0.5));
  CHECK(max_abs_diff(axis, Vec3<T>(T(0), h, -h)) <= tol<T>(2));
}

TEST_CASE_TEMPLATE("matrix_to_axis_angle: 180 degrees about x, y, z and oblique axes", T,
                   EIGROT_SCALARS) {
  Vec3<T> axis;
  T angle;
  for (int a = 0; a < 3; ++a) {
    Vec3<T> d = -Vec3<T>::Ones();
    d[a] = T(1);
    eigrot::matrix_to_axis_angle(Mat3<T>(d.asDiagonal()), axis, angle);
    CHECK(angle == doctest::Approx(double(pi<T>())).epsilon(double(tol<T>())));
    CHECK(max_abs_diff(axis, Vec3<T>::Unit(a).eval()) == T(0));
  }
  // exact half turns about (1, -1, 0)/sqrt2 and its negative: both give the
  // axis with x > 0
  const T h = std::sqrt(T(0.5));
  for (int s : {1, -1}) {
    const Mat3<T> m = ref_half_turn(Vec3<T>(T(s), T(-s), T(0)));
    eigrot::matrix_to_axis_angle(m, axis, angle);
    CHECK(std::abs(angle - pi<T>()) <= tol<T>(8));
    CHECK(max_abs_diff(axis, Vec3<T>(h, -h, T(0))) <= tol<T>(8));
  }
  Rng rng = make_rng(53);
  for (int n = 0; n < 200; ++n) {
    const Vec3<T> u = random_unit<T>(rng);
    const Mat3<T> m = ref_half_turn(u);
    eigrot::matrix_to_axis_angle(m, axis, angle);
    CHECK(std::abs(angle - pi<T>()) <= tol<T>(16));
    // canonical: the first non-zero component of the axis is positive
    const Vec3<T> want = u[0] > T(0) ? u : (-u).eval();
    CHECK(max_abs_diff(axis, want) <= tol<T>(16));
  }
}

TEST_CASE_TEMPLATE("matrix_to_axis_angle round trip for 0 < angle <= pi", T, EIGROT_SCALARS) {
  Rng rng = make_rng(59);
  for (int n = 0; n < 300; ++n) {
    const Vec3<T> u = random_unit<T>(rng);
    const T t = uniform<T>(rng, T(1e-3), pi<T>());
    const Mat3<T> m = eigrot::axis_angle_to_matrix(u, t);
    Vec3<T> axis;
    T angle;
    eigrot::matrix_to_axis_angle(m, axis, angle);
    CHECK(std::abs(angle - t) <= tol<T>(64));
    CHECK(max_abs_diff(axis, u) <= tol<T>(64) / std::min(T(1), pi<T>() - t + T(1e-3)));
    CHECK(max_abs_diff(eigrot::axis_angle_to_matrix(axis, angle), m) <= tol<T>(32));
  }
}

TEST_CASE_TEMPLATE("axis-angle at tiny angles (1e-12, 1e-8) keeps relative accuracy", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(61);
  for (double theta : {1e-12, 1e-8}) {
    for (int n = 0; n < 20; ++n) {
      const Vec3<T> u = random_unit<T>(rng);
      const T t = T(theta);
      Vec3<T> axis;
      T angle;
      // from the quaternion (cos(t/2), sin(t/2) u)
      const Quat<T> q = eigrot::axis_angle_to_quat(u, t);
      eigrot::quat_to_axis_angle(q, axis, angle);
      CHECK(std::abs(angle - t) <= tol<T>(8) * t);
      CHECK(max_abs_diff(axis, u) <= tol<T>(8));
      // from the matrix
      const Mat3<T> m = eigrot::axis_angle_to_matrix(u, t);
      eigrot::matrix_to_axis_angle(m, axis, angle);
      CHECK(std::abs(angle - t) <= tol<T>(16) * t);
      CHECK(max_abs_diff(axis, u) <= tol<T>(16));
      // rotation vector
      const Vec3<T> r = eigrot::matrix_to_rotvec(m);
      CHECK(max_abs_diff(r, (t * u).eval()) <= tol<T>(16) * t);
    }
  }
}

TEST_CASE_TEMPLATE("axis-angle at pi - 1e-8 and pi - 1e-4", T, EIGROT_SCALARS) {
  Rng rng = make_rng(67);
  for (double d : {1e-8, 1e-4}) {
    for (int n = 0; n < 20; ++n) {
      const Vec3<T> u = random_unit<T>(rng);
      const T t = T(3.141592653589793 - d);  // float: pi - 1e-8 rounds to float(pi)
      const Mat3<T> m = eigrot::axis_angle_to_matrix(u, t);
      Vec3<T> axis;
      T angle;
      eigrot::matrix_to_axis_angle(m, axis, angle);
      CHECK(std::abs(angle - t) <= tol<T>(32));
      CHECK(angle <= pi<T>());
      CHECK(max_abs_diff(eigrot::axis_angle_to_matrix(axis, angle), m) <= tol<T>(32));
      const Quat<T> q = eigrot::axis_angle_to_quat(u, t);
      eigrot::quat_to_axis_angle(q, axis, angle);
      CHECK(std::abs(angle - t) <= tol<T>(8));
    }
  }
}

TEST_CASE_TEMPLATE("quat_to_axis_angle: NaN in, NaN out", T, EIGROT_SCALARS) {
  Vec3<T> axis;
  T angle;
  eigrot::quat_to_axis_angle(Quat<T>(T(1), eigrot::nan_v<T>, T(0), T(0)), axis, angle);
  CHECK(std::isnan(angle));
  CHECK(std::isnan(axis[0]));
}

// ---------------------------------------------------------------------------
// Rotation vectors

TEST_CASE_TEMPLATE("rotation vector zero: identity, and back to exactly zero", T,
                   EIGROT_SCALARS) {
  const Vec3<T> zero = Vec3<T>::Zero();
  CHECK(eigrot::rotvec_to_matrix(zero) == Mat3<T>::Identity());
  CHECK(max_abs_diff(eigrot::rotvec_to_quat(zero), Quat<T>::Identity()) == T(0));
  CHECK(eigrot::matrix_to_rotvec(Mat3<T>::Identity().eval()) == zero);
  CHECK(eigrot::quat_to_rotvec(Quat<T>(T(-1), T(0), T(0), T(0))) == zero);
}

TEST_CASE_TEMPLATE("rotvec conversions agree with axis-angle, |r| > pi wraps", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(71);
  for (int n = 0; n < 300; ++n) {
    const Vec3<T> u = random_unit<T>(rng);
    const T t = uniform<T>(rng, T(1e-3), T(3) * pi<T>());
    const Vec3<T> r = t * u;
    const Mat3<T> m = eigrot::rotvec_to_matrix(r);
    CHECK(max_abs_diff(m, eigrot::axis_angle_to_matrix(u, t)) <= tol<T>(64));
    const Quat<T> q = eigrot::rotvec_to_quat(r);
    CHECK(is_canonical(q));
    CHECK(rotation_diff(q, eigrot::axis_angle_to_quat(u, t)) <= tol<T>(64));
    // back: |r'| in [0, pi] and the same rotation
    const Vec3<T> r1 = eigrot::matrix_to_rotvec(m);
    const Vec3<T> r2 = eigrot::quat_to_rotvec(q);
    CHECK(r1.norm() <= pi<T>() + tol<T>());
    CHECK(r2.norm() <= pi<T>() + tol<T>());
    CHECK(max_abs_diff(eigrot::rotvec_to_matrix(r1), m) <= tol<T>(64));
    CHECK(max_abs_diff(eigrot::rotvec_to_matrix(r2), m) <= tol<T>(64));
    if (t < pi<T>() - T(1e-2)) {
      CHECK(max_abs_diff(r1, r) <= tol<T>(64));
    }
  }
  // 1.5 pi about z is 0.5 pi about -z
  const Mat3<T> m = eigrot::rotvec_to_matrix(V<T>(0, 0, 1.5 * 3.141592653589793));
  const Vec3<T> r = eigrot::matrix_to_rotvec(m);
  CHECK(max_abs_diff(r, V<T>(0, 0, -0.5 * 3.141592653589793)) <= tol<T>(16));
}

TEST_CASE_TEMPLATE("rotvec of tiny norm: q = (1, r/2)", T, EIGROT_SCALARS) {
  for (double s : {1e-12, 1e-8, 1e-20}) {
    const Vec3<T> r = V<T>(s, -2 * s, 0.5 * s);
    const Quat<T> q = eigrot::rotvec_to_quat(r);
    CHECK(std::abs(q.w() - T(1)) <= eps<T>());
    CHECK(max_abs_diff(q.vec().eval(), (r / T(2)).eval()) <= tol<T>(2) * T(s));
    const Vec3<T> back = eigrot::quat_to_rotvec(q);
    CHECK(max_abs_diff(back, r) <= tol<T>(8) * T(s));
  }
}

TEST_CASE("rotvec of extreme norm (double): 1e300 and subnormal stay finite") {
  using T = double;
  const Vec3<T> big(1e300, -1e300, 2e300);
  const Quat<T> qb = eigrot::rotvec_to_quat(big);
  CHECK(qb.coeffs().allFinite());
  CHECK(std::abs(eigrot::quat_norm(qb) - 1.0) <= tol<T>(4));
  CHECK(eigrot::rotvec_to_matrix(big).allFinite());
  const Vec3<T> tiny(1e-310, 0.0, -3e-310);
  const Quat<T> qt = eigrot::rotvec_to_quat(tiny);
  CHECK(qt.w() == 1.0);
  CHECK(qt.x() > 0.0);
  CHECK(qt.z() < 0.0);
  CHECK(eigrot::rotvec_to_matrix(tiny).allFinite());
}
