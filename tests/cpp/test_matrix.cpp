// Tests of eigrot/matrix.hpp: elementary rotations (active and passive),
// rotation-matrix checks and orthonormalisation. Float and double.
#include "eigrot/matrix.hpp"

#include <doctest/doctest.h>

#include <cmath>

#include "eigrot/quaternion.hpp"
#include "helpers.hpp"

using namespace eigrot_test;
using eigrot::Axis;

TEST_CASE_TEMPLATE("elementary_matrix: active forms as printed in design.md", T, EIGROT_SCALARS) {
  for (double a : {0.0, 0.25, -0.7, 1.5707963267948966, 3.141592653589793, 5.0}) {
    const T t = T(a);
    CHECK(eigrot::elementary_matrix(Axis::x, t) == ref_Rx(t));
    CHECK(eigrot::elementary_matrix(Axis::y, t) == ref_Ry(t));
    CHECK(eigrot::elementary_matrix(Axis::z, t) == ref_Rz(t));
    CHECK(eigrot::elementary_matrix(Axis::x, t, false) == ref_Rx(t));
  }
  // literal values at t = 0.25: R_x = [[1,0,0],[0,c,-s],[0,s,c]]
  const T c = std::cos(T(0.25)), s = std::sin(T(0.25));
  const Mat3<T> rx = eigrot::elementary_matrix(Axis::x, T(0.25));
  CHECK(rx(1, 1) == c);
  CHECK(rx(1, 2) == -s);
  CHECK(rx(2, 1) == s);
  CHECK(rx(0, 0) == T(1));
  const Mat3<T> ry = eigrot::elementary_matrix(Axis::y, T(0.25));
  CHECK(ry(0, 2) == s);
  CHECK(ry(2, 0) == -s);
  const Mat3<T> rz = eigrot::elementary_matrix(Axis::z, T(0.25));
  CHECK(rz(0, 1) == -s);
  CHECK(rz(1, 0) == s);
}

TEST_CASE_TEMPLATE("elementary_matrix: passive is the transpose", T, EIGROT_SCALARS) {
  for (Axis a : {Axis::x, Axis::y, Axis::z}) {
    for (double d : {0.0, 0.25, -0.7, 2.0}) {
      const T t = T(d);
      const Mat3<T> act = eigrot::elementary_matrix(a, t);
      const Mat3<T> pas = eigrot::elementary_matrix(a, t, true);
      CHECK(pas == act.transpose());
      CHECK(pas == eigrot::elementary_matrix(a, -t));
    }
  }
  // M_x(t) = [[1,0,0],[0,c,s],[0,-s,c]]
  const Mat3<T> mx = eigrot::elementary_matrix(Axis::x, T(0.25), true);
  CHECK(mx(1, 2) == std::sin(T(0.25)));
  CHECK(mx(2, 1) == -std::sin(T(0.25)));
}

TEST_CASE_TEMPLATE("elementary_matrix: right-hand rule, composition, Eigen's AngleAxis", T,
                   EIGROT_SCALARS) {
  const T q = pi<T>() / 2;
  const T t = tol<T>(2);
  const Vec3<T> ex = Vec3<T>::UnitX(), ey = Vec3<T>::UnitY(), ez = Vec3<T>::UnitZ();
  CHECK(max_abs_diff((eigrot::elementary_matrix(Axis::x, q) * ey).eval(), ez) <= t);
  CHECK(max_abs_diff((eigrot::elementary_matrix(Axis::y, q) * ez).eval(), ex) <= t);
  CHECK(max_abs_diff((eigrot::elementary_matrix(Axis::z, q) * ex).eval(), ey) <= t);
  // passive: the coordinates of a fixed vector in axes rotated by +90 deg about z
  CHECK(max_abs_diff((eigrot::elementary_matrix(Axis::z, q, true) * ey).eval(), ex) <= t);
  Rng rng = make_rng(73);
  for (int n = 0; n < 50; ++n) {
    const T a = uniform<T>(rng, -T(3), T(3)), b = uniform<T>(rng, -T(3), T(3));
    for (int k = 0; k < 3; ++k) {
      const Axis ax = static_cast<Axis>(k);
      const Mat3<T> ab = eigrot::elementary_matrix(ax, a) * eigrot::elementary_matrix(ax, b);
      CHECK(max_abs_diff(ab, eigrot::elementary_matrix(ax, a + b)) <= tol<T>(16));
      CHECK(max_abs_diff(eigrot::elementary_matrix(ax, a),
                         Eigen::AngleAxis<T>(a, Vec3<T>::Unit(k)).toRotationMatrix()) <=
            tol<T>(4));
      CHECK(eigrot::is_rotation_matrix(eigrot::elementary_matrix(ax, a), tol<T>(8)));
    }
  }
}

TEST_CASE_TEMPLATE("rotation_deviation and is_rotation_matrix", T, EIGROT_SCALARS) {
  using eigrot::is_rotation_matrix;
  using eigrot::rotation_deviation;
  const Mat3<T> I = Mat3<T>::Identity();
  CHECK(rotation_deviation(I) == T(0));
  CHECK(is_rotation_matrix(I, T(0)));
  // a reflection: orthonormal, det -1, deviation 2
  const Mat3<T> refl = Vec3<T>(T(1), T(1), T(-1)).asDiagonal();
  CHECK(rotation_deviation(refl) == T(2));
  CHECK_FALSE(is_rotation_matrix(refl, T(0.5)));
  // -I: det -1
  CHECK_FALSE(is_rotation_matrix((-I).eval(), T(0.5)));
  // a cyclic permutation is a rotation, a swap is not
  Mat3<T> cyc;
  cyc << T(0), T(0), T(1), T(1), T(0), T(0), T(0), T(1), T(0);
  CHECK(is_rotation_matrix(cyc, T(0)));
  Mat3<T> swap;
  swap << T(0), T(1), T(0), T(1), T(0), T(0), T(0), T(0), T(1);
  CHECK_FALSE(is_rotation_matrix(swap, T(0.5)));
  // scaled rotation: deviation ~ 2e for a scale 1 + e
  Rng rng = make_rng(79);
  const Mat3<T> r = eigrot::quat_to_matrix(random_quat<T>(rng));
  CHECK(is_rotation_matrix(r, tol<T>(8)));
  const Mat3<T> scaled = T(1.001) * r;
  CHECK(rotation_deviation(scaled) == doctest::Approx(0.002001).epsilon(1e-3));
  CHECK_FALSE(is_rotation_matrix(scaled, T(1e-3)));
  CHECK(is_rotation_matrix(scaled, T(1e-2)));
  // zero and garbage
  CHECK_FALSE(is_rotation_matrix(Mat3<T>::Zero().eval(), T(0.5)));
  // NaN: deviation NaN, never a rotation
  Mat3<T> nanm = I;
  nanm(1, 2) = eigrot::nan_v<T>;
  CHECK(std::isnan(rotation_deviation(nanm)));
  CHECK_FALSE(is_rotation_matrix(nanm, T(1)));
}

TEST_CASE_TEMPLATE("acceptable_rotation: rounding passes, reflections and garbage fail, NaN passes",
                   T, EIGROT_SCALARS) {
  CHECK(eigrot::matrix_check_tolerance<T> == T(1e-4));
  Rng rng = make_rng(83);
  for (int n = 0; n < 50; ++n) {
    Mat3<T> m = eigrot::quat_to_matrix(random_quat<T>(rng));
    CHECK(eigrot::acceptable_rotation(m));
    // six significant digits, as read from a text file
    for (int i = 0; i < 9; ++i) m(i / 3, i % 3) += uniform<T>(rng, T(-1e-6), T(1e-6));
    CHECK(eigrot::acceptable_rotation(m));
    CHECK_FALSE(eigrot::acceptable_rotation((-m).eval()));
    CHECK_FALSE(eigrot::acceptable_rotation((T(1.01) * m).eval()));
  }
  CHECK_FALSE(eigrot::acceptable_rotation(Mat3<T>::Ones().eval()));
  CHECK(eigrot::acceptable_rotation(Mat3<T>::Constant(eigrot::nan_v<T>).eval()));
}

TEST_CASE_TEMPLATE("orthonormalize: nearest rotation, det +1", T, EIGROT_SCALARS) {
  Rng rng = make_rng(89);
  for (int n = 0; n < 50; ++n) {
    const Mat3<T> r = eigrot::quat_to_matrix(random_quat<T>(rng));
    // a rotation is its own nearest rotation
    CHECK(max_abs_diff(eigrot::orthonormalize(r), r) <= tol<T>(16));
    // scaling does not change the nearest rotation
    CHECK(max_abs_diff(eigrot::orthonormalize((T(2.5) * r).eval()), r) <= tol<T>(16));
    // R diag(3, 2, -1): U V^T has det -1, the nearest rotation is R
    const Mat3<T> d = Vec3<T>(T(3), T(2), T(-1)).asDiagonal();
    CHECK(max_abs_diff(eigrot::orthonormalize((r * d).eval()), r) <= tol<T>(32));
    // small noise: the result is a rotation close to r
    Mat3<T> m = r;
    for (int i = 0; i < 9; ++i) m(i / 3, i % 3) += uniform<T>(rng, T(-1e-3), T(1e-3));
    const Mat3<T> o = eigrot::orthonormalize(m);
    CHECK(is_rotation(o, tol<T>(16)));
    CHECK(max_abs_diff(o, r) <= T(3e-3));
    // a reflection comes out as a rotation
    CHECK(is_rotation(eigrot::orthonormalize((-r).eval()), tol<T>(16)));
  }
}

TEST_CASE_TEMPLATE("orthonormalize: non-finite input gives NaN", T, EIGROT_SCALARS) {
  Mat3<T> m = Mat3<T>::Identity();
  m(0, 1) = eigrot::nan_v<T>;
  CHECK(eigrot::orthonormalize(m).array().isNaN().all());
  m(0, 1) = std::numeric_limits<T>::infinity();
  CHECK(eigrot::orthonormalize(m).array().isNaN().all());
}
