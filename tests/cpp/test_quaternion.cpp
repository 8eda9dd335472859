// Tests of eigrot/quaternion.hpp (the load / store helpers: test_types.cpp):
// Hamilton algebra, rotation of vectors, quaternion <-> matrix, canonical
// signs, the [w, x, y, z] vs Eigen [x, y, z, w] layout. Float and double.
#include "eigrot/quaternion.hpp"

#include "eigrot/matrix.hpp"  // orthonormalize, the nearest-rotation reference

#include <doctest/doctest.h>

#include <cmath>

#include "helpers.hpp"

using namespace eigrot_test;

namespace {
template <class T>
Quat<T> Q(double w, double x, double y, double z) {
  return Quat<T>(T(w), T(x), T(y), T(z));
}
}  // namespace

// ---------------------------------------------------------------------------
// Layout

TEST_CASE_TEMPLATE("wxyz_to_xyzw and xyzw_to_wxyz agree with Eigen's coeffs() and work in place",
                   T, EIGROT_SCALARS) {
  const T wxyz[4] = {T(1), T(2), T(3), T(4)};
  T xyzw[4];
  eigrot::wxyz_to_xyzw(wxyz, xyzw);
  const Quat<T> q(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
  for (int i = 0; i < 4; ++i) CHECK(xyzw[i] == q.coeffs()[i]);
  T back[4];
  eigrot::xyzw_to_wxyz(xyzw, back);
  for (int i = 0; i < 4; ++i) CHECK(back[i] == wxyz[i]);

  T buf[4] = {T(1), T(2), T(3), T(4)};
  eigrot::wxyz_to_xyzw(buf, buf);
  CHECK(buf[0] == T(2));
  CHECK(buf[1] == T(3));
  CHECK(buf[2] == T(4));
  CHECK(buf[3] == T(1));
  eigrot::xyzw_to_wxyz(buf, buf);
  for (int i = 0; i < 4; ++i) CHECK(buf[i] == wxyz[i]);
}

// ---------------------------------------------------------------------------
// Hamilton algebra

TEST_CASE_TEMPLATE("Hamilton units: i^2 = j^2 = k^2 = ijk = -1, ij = k, jk = i, ki = j", T,
                   EIGROT_SCALARS) {
  const Quat<T> one = Q<T>(1, 0, 0, 0), i = Q<T>(0, 1, 0, 0), j = Q<T>(0, 0, 1, 0),
                k = Q<T>(0, 0, 0, 1);
  const Quat<T> m1 = Q<T>(-1, 0, 0, 0);
  using eigrot::quat_multiply;
  CHECK(max_abs_diff(quat_multiply(i, i), m1) == T(0));
  CHECK(max_abs_diff(quat_multiply(j, j), m1) == T(0));
  CHECK(max_abs_diff(quat_multiply(k, k), m1) == T(0));
  CHECK(max_abs_diff(quat_multiply(quat_multiply(i, j), k), m1) == T(0));
  CHECK(max_abs_diff(quat_multiply(i, j), k) == T(0));
  CHECK(max_abs_diff(quat_multiply(j, k), i) == T(0));
  CHECK(max_abs_diff(quat_multiply(k, i), j) == T(0));
  CHECK(max_abs_diff(quat_multiply(j, i), Q<T>(0, 0, 0, -1)) == T(0));
  CHECK(max_abs_diff(quat_multiply(k, j), Q<T>(0, -1, 0, 0)) == T(0));
  CHECK(max_abs_diff(quat_multiply(i, k), Q<T>(0, 0, -1, 0)) == T(0));
  CHECK(max_abs_diff(quat_multiply(one, k), k) == T(0));
  CHECK(max_abs_diff(quat_multiply(k, one), k) == T(0));
}

TEST_CASE_TEMPLATE("quat_multiply equals the product from the unit table", T, EIGROT_SCALARS) {
  Rng rng = make_rng();
  for (int n = 0; n < 200; ++n) {
    const Quat<T> p = random_quat<T>(rng), q = random_quat<T>(rng);
    const Quat<T> got = eigrot::quat_multiply(p, q);
    const Quat<T> want = from_q4(ref_hamilton(q4(p), q4(q)));
    CHECK(max_abs_diff(got, want) <= tol<T>(8));
  }
}

TEST_CASE_TEMPLATE("quaternion algebra laws", T, EIGROT_SCALARS) {
  using namespace eigrot;
  Rng rng = make_rng(7);
  for (int n = 0; n < 200; ++n) {
    // non-unit operands, norms in [0.5, 2]
    Quat<T> p = random_quat<T>(rng), q = random_quat<T>(rng), r = random_quat<T>(rng);
    p.coeffs() *= uniform<T>(rng, T(0.5), T(2));
    q.coeffs() *= uniform<T>(rng, T(0.5), T(2));
    const T t = tol<T>(32);
    // |pq| = |p||q|
    CHECK(std::abs(quat_norm(quat_multiply(p, q)) - quat_norm(p) * quat_norm(q)) <= T(4) * t);
    // (pq)* = q* p*
    CHECK(max_abs_diff(quat_conjugate(quat_multiply(p, q)),
                       quat_multiply(quat_conjugate(q), quat_conjugate(p))) <= t);
    // associativity
    CHECK(max_abs_diff(quat_multiply(quat_multiply(p, q), r),
                       quat_multiply(p, quat_multiply(q, r))) <= T(4) * t);
    // q q^-1 = q^-1 q = 1 for non-unit q
    CHECK(max_abs_diff(quat_multiply(q, quat_inverse(q)), Q<T>(1, 0, 0, 0)) <= t);
    CHECK(max_abs_diff(quat_multiply(quat_inverse(q), q), Q<T>(1, 0, 0, 0)) <= t);
    // q^-1 = q* / |q|^2, and for unit r, r^-1 = r*
    CHECK(max_abs_diff(quat_inverse(r), quat_conjugate(r)) <= t);
    // p . q = Re(p q*)
    CHECK(std::abs(quat_dot(p, q) - quat_multiply(p, quat_conjugate(q)).w()) <= T(4) * t);
    CHECK(std::abs(quat_dot(p, p) - quat_squared_norm(p)) <= T(4) * t);
    // R(pq) = R(p) R(q): pq rotates by q first, then by p
    CHECK(max_abs_diff(quat_to_matrix(quat_multiply(p, q)),
                       (quat_to_matrix(p) * quat_to_matrix(q)).eval()) <= T(2) * t);
    // normalize gives |q| = 1 and the same rotation
    const Quat<T> u = quat_normalize(q);
    CHECK(std::abs(quat_norm(u) - T(1)) <= t);
    CHECK(max_abs_diff(quat_to_matrix(u), quat_to_matrix(q)) <= t);
  }
}

TEST_CASE_TEMPLATE("norm, dot, conjugate and inverse of fixed values", T, EIGROT_SCALARS) {
  const Quat<T> q = Q<T>(1, 2, 3, 4);  // |q|^2 = 30
  CHECK(eigrot::quat_squared_norm(q) == T(30));
  CHECK(eigrot::quat_norm(q) == doctest::Approx(std::sqrt(30.0)).epsilon(double(tol<T>())));
  CHECK(eigrot::quat_dot(q, Q<T>(1, -1, 1, 2)) == T(1 - 2 + 3 + 8));
  CHECK(max_abs_diff(eigrot::quat_conjugate(q), Q<T>(1, -2, -3, -4)) == T(0));
  CHECK(max_abs_diff(eigrot::quat_inverse(q), Q<T>(1.0 / 30, -2.0 / 30, -3.0 / 30, -4.0 / 30)) <=
        tol<T>());
  CHECK(max_abs_diff(eigrot::quat_normalize(Q<T>(0, 0, 3, 4)), Q<T>(0, 0, 0.6, 0.8)) <= tol<T>());
}

// ---------------------------------------------------------------------------
// Rotation of vectors

TEST_CASE_TEMPLATE("quat_rotate(q, v) = q (0,v) q^-1 = quat_to_matrix(q) v, also for non-unit q",
                   T, EIGROT_SCALARS) {
  Rng rng = make_rng(11);
  for (int n = 0; n < 200; ++n) {
    Quat<T> q = random_quat<T>(rng);
    q.coeffs() *= uniform<T>(rng, T(0.1), T(10));
    const Vec3<T> v = random_unit<T>(rng) * uniform<T>(rng, T(0.5), T(3));
    const Vec3<T> want = ref_rotate(q4(q), v);
    const T t = tol<T>(32) * v.norm();
    CHECK(max_abs_diff(eigrot::quat_rotate(q, v), want) <= t);
    CHECK(max_abs_diff((eigrot::quat_to_matrix(q) * v).eval(), want) <= t);
    // q and -q are the same rotation
    const Quat<T> mq(-q.w(), -q.x(), -q.y(), -q.z());
    CHECK(max_abs_diff(eigrot::quat_rotate(mq, v), want) <= t);
  }
}

TEST_CASE_TEMPLATE("quat_rotate by 90 degrees follows the right-hand rule", T, EIGROT_SCALARS) {
  const T h = std::sqrt(T(0.5));
  const Quat<T> qx(h, h, T(0), T(0)), qy(h, T(0), h, T(0)), qz(h, T(0), T(0), h);
  const T t = tol<T>(4);
  CHECK(max_abs_diff(eigrot::quat_rotate(qx, Vec3<T>::UnitY().eval()), Vec3<T>::UnitZ().eval()) <=
        t);
  CHECK(max_abs_diff(eigrot::quat_rotate(qy, Vec3<T>::UnitZ().eval()), Vec3<T>::UnitX().eval()) <=
        t);
  CHECK(max_abs_diff(eigrot::quat_rotate(qz, Vec3<T>::UnitX().eval()), Vec3<T>::UnitY().eval()) <=
        t);
}

// ---------------------------------------------------------------------------
// Quaternion -> matrix

TEST_CASE_TEMPLATE("quat_to_matrix: identity, 180 degrees about each axis, 90 about z", T,
                   EIGROT_SCALARS) {
  CHECK(max_abs_diff(eigrot::quat_to_matrix(Q<T>(1, 0, 0, 0)), Mat3<T>::Identity().eval()) ==
        T(0));
  CHECK(max_abs_diff(eigrot::quat_to_matrix(Q<T>(-1, 0, 0, 0)), Mat3<T>::Identity().eval()) ==
        T(0));
  CHECK(max_abs_diff(eigrot::quat_to_matrix(Q<T>(5, 0, 0, 0)), Mat3<T>::Identity().eval()) ==
        T(0));
  const Mat3<T> dx = Vec3<T>(T(1), T(-1), T(-1)).asDiagonal();
  const Mat3<T> dy = Vec3<T>(T(-1), T(1), T(-1)).asDiagonal();
  const Mat3<T> dz = Vec3<T>(T(-1), T(-1), T(1)).asDiagonal();
  CHECK(max_abs_diff(eigrot::quat_to_matrix(Q<T>(0, 1, 0, 0)), dx) == T(0));
  CHECK(max_abs_diff(eigrot::quat_to_matrix(Q<T>(0, 0, 1, 0)), dy) == T(0));
  CHECK(max_abs_diff(eigrot::quat_to_matrix(Q<T>(0, 0, 0, 1)), dz) == T(0));
  CHECK(max_abs_diff(eigrot::quat_to_matrix(Q<T>(0, 0, 0, -2)), dz) == T(0));
  const T h = std::sqrt(T(0.5));
  CHECK(max_abs_diff(eigrot::quat_to_matrix(Quat<T>(h, T(0), T(0), h)), ref_Rz<T>(pi<T>() / 2)) <=
        tol<T>(4));
}

TEST_CASE_TEMPLATE("quat_to_matrix equals the reference and Eigen's toRotationMatrix", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(13);
  for (int n = 0; n < 200; ++n) {
    const Quat<T> q = random_quat<T>(rng);
    const Mat3<T> m = eigrot::quat_to_matrix(q);
    CHECK(max_abs_diff(m, ref_quat_matrix(q4(q))) <= tol<T>(16));
    CHECK(max_abs_diff(m, q.toRotationMatrix()) <= tol<T>(16));
    CHECK(is_rotation(m, tol<T>(16)));
    // a scaled quaternion is the same rotation
    Quat<T> s = q;
    s.coeffs() *= T(3.5);
    CHECK(max_abs_diff(eigrot::quat_to_matrix(s), m) <= tol<T>(16));
  }
}

// ---------------------------------------------------------------------------
// Canonical sign

TEST_CASE_TEMPLATE("quat_canonical: s > 0, else the first non-zero of x, y, z positive", T,
                   EIGROT_SCALARS) {
  using eigrot::quat_canonical;
  CHECK(max_abs_diff(quat_canonical(Q<T>(-0.5, 0.5, -0.5, 0.5)), Q<T>(0.5, -0.5, 0.5, -0.5)) ==
        T(0));
  CHECK(max_abs_diff(quat_canonical(Q<T>(0.5, -0.5, -0.5, 0.5)), Q<T>(0.5, -0.5, -0.5, 0.5)) ==
        T(0));
  CHECK(max_abs_diff(quat_canonical(Q<T>(0, -1, 2, 3)), Q<T>(0, 1, -2, -3)) == T(0));
  CHECK(max_abs_diff(quat_canonical(Q<T>(0, 0, -1, 2)), Q<T>(0, 0, 1, -2)) == T(0));
  CHECK(max_abs_diff(quat_canonical(Q<T>(0, 0, 0, -1)), Q<T>(0, 0, 0, 1)) == T(0));
  CHECK(max_abs_diff(quat_canonical(Q<T>(0, 0, 1, -2)), Q<T>(0, 0, 1, -2)) == T(0));
  CHECK(max_abs_diff(quat_canonical(Q<T>(-1, 0, 0, 0)), Q<T>(1, 0, 0, 0)) == T(0));
  // signed zeros: -0 counts as 0 and comes out as +0
  const Quat<T> z = quat_canonical(Quat<T>(T(-0.0), T(-0.0), T(-1), T(-0.0)));
  CHECK(is_canonical(z));
  CHECK(z.y() == T(1));
  const Quat<T> z2 = quat_canonical(Quat<T>(T(1), T(-0.0), T(-0.0), T(-0.0)));
  CHECK(is_canonical(z2));
  Rng rng = make_rng(17);
  for (int n = 0; n < 100; ++n) CHECK(is_canonical(quat_canonical(random_quat<T>(rng))));
}

// ---------------------------------------------------------------------------
// Matrix -> quaternion

TEST_CASE_TEMPLATE("matrix_to_quat: identity and 180 degrees about x, y, z (canonical)", T,
                   EIGROT_SCALARS) {
  CHECK(max_abs_diff(eigrot::matrix_to_quat(Mat3<T>::Identity().eval()), Q<T>(1, 0, 0, 0)) ==
        T(0));
  const Mat3<T> dx = Vec3<T>(T(1), T(-1), T(-1)).asDiagonal();
  const Mat3<T> dy = Vec3<T>(T(-1), T(1), T(-1)).asDiagonal();
  const Mat3<T> dz = Vec3<T>(T(-1), T(-1), T(1)).asDiagonal();
  const Quat<T> qx = eigrot::matrix_to_quat(dx), qy = eigrot::matrix_to_quat(dy),
                qz = eigrot::matrix_to_quat(dz);
  CHECK(max_abs_diff(qx, Q<T>(0, 1, 0, 0)) == T(0));
  CHECK(max_abs_diff(qy, Q<T>(0, 0, 1, 0)) == T(0));
  CHECK(max_abs_diff(qz, Q<T>(0, 0, 0, 1)) == T(0));
  CHECK(is_canonical(qx));
  CHECK(is_canonical(qy));
  CHECK(is_canonical(qz));
}

TEST_CASE_TEMPLATE("matrix_to_quat at 180 degrees about oblique axes: canonical sign", T,
                   EIGROT_SCALARS) {
  const T h = std::sqrt(T(0.5));
  // axis (0, -1, 1)/sqrt2: s = 0 and x = 0, so y must come out positive
  const Mat3<T> m1 = ref_half_turn(Vec3<T>(T(0), T(-1), T(1)));
  const Quat<T> q1 = eigrot::matrix_to_quat(m1);
  CHECK(is_canonical(q1));
  CHECK(max_abs_diff(q1, Quat<T>(T(0), T(0), h, -h)) <= tol<T>(8));
  // axis (-1, 1, 1)/sqrt3: x must come out positive
  const T r = T(1) / std::sqrt(T(3));
  const Mat3<T> m2 = ref_half_turn(Vec3<T>(T(-1), T(1), T(1)));
  const Quat<T> q2 = eigrot::matrix_to_quat(m2);
  CHECK(is_canonical(q2));
  CHECK(max_abs_diff(q2, Quat<T>(T(0), r, -r, -r)) <= tol<T>(8));
  // random axes, exact half turns: w = 0 and the vector part is canonical
  Rng rng = make_rng(19);
  for (int n = 0; n < 200; ++n) {
    const Vec3<T> u = random_unit<T>(rng);
    const Mat3<T> m = ref_half_turn(u);
    const Quat<T> q = eigrot::matrix_to_quat(m);
    CHECK(q.w() == T(0));
    CHECK(is_canonical(q));
    CHECK(rotation_diff(q, Quat<T>(T(0), u[0], u[1], u[2])) <= tol<T>(16));
    CHECK(max_abs_diff(eigrot::quat_to_matrix(q), m) <= tol<T>(16));
  }
}

TEST_CASE_TEMPLATE("matrix_to_quat round trip, every branch of Shepperd's method", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(23);
  int branch[4] = {0, 0, 0, 0};
  for (int n = 0; n < 1000; ++n) {
    const Quat<T> q = random_quat<T>(rng);
    const Mat3<T> m = eigrot::quat_to_matrix(q);
    // which of 4s^2, 4x^2, 4y^2, 4z^2 is largest
    const T c[4] = {std::abs(q.w()), std::abs(q.x()), std::abs(q.y()), std::abs(q.z())};
    ++branch[std::max_element(c, c + 4) - c];
    const Quat<T> back = eigrot::matrix_to_quat(m);
    CHECK(is_canonical(back));
    CHECK(std::abs(eigrot::quat_norm(back) - T(1)) <= tol<T>(4));
    CHECK(max_abs_diff(back, eigrot::quat_canonical(q)) <= tol<T>(16));
  }
  for (int b : branch) CHECK(b > 100);
}

TEST_CASE_TEMPLATE("matrix_to_quat keeps relative accuracy at tiny angles", T, EIGROT_SCALARS) {
  Rng rng = make_rng(29);
  for (double theta : {1e-12, 1e-8, 1e-5}) {
    for (int n = 0; n < 20; ++n) {
      const Vec3<T> u = random_unit<T>(rng);
      const T t = T(theta);
      const Mat3<T> m = ref_rodrigues(u, t);
      const Quat<T> q = eigrot::matrix_to_quat(m);
      // v = sin(t/2) u ~ (t/2) u to relative accuracy ~ eps: Shepperd's
      // off-diagonal differences m21 - m12 = 2 sin(t) u_x lose nothing
      const Vec3<T> want = std::sin(t / 2) * u;
      CHECK(max_abs_diff(q.vec().eval(), want) <= T(8) * eps<T>() * t);
      CHECK(q.w() == doctest::Approx(1.0));
    }
  }
}

TEST_CASE_TEMPLATE("matrix_to_quat near 180 degrees (pi - 1e-8, pi - 1e-4)", T, EIGROT_SCALARS) {
  Rng rng = make_rng(31);
  for (double d : {1e-8, 1e-4}) {
    for (int n = 0; n < 20; ++n) {
      const Vec3<T> u = random_unit<T>(rng);
      const T t = T(3.141592653589793 - d);
      const Mat3<T> m = ref_axis_angle_matrix(u, t);
      const Quat<T> q = eigrot::matrix_to_quat(m);
      CHECK(is_canonical(q));
      const Quat<T> want(std::cos(t / 2), std::sin(t / 2) * u[0], std::sin(t / 2) * u[1],
                         std::sin(t / 2) * u[2]);
      CHECK(rotation_diff(q, want) <= tol<T>(32));
      CHECK(max_abs_diff(eigrot::quat_to_matrix(q), m) <= tol<T>(32));
    }
  }
}

TEST_CASE_TEMPLATE("matrix_to_quat of a rounded rotation gives a unit quaternion", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(37);
  for (int n = 0; n < 50; ++n) {
    const Quat<T> q = random_quat<T>(rng);
    Mat3<T> m = eigrot::quat_to_matrix(q);
    for (int i = 0; i < 9; ++i) m(i / 3, i % 3) += uniform<T>(rng, T(-1e-6), T(1e-6));
    const Quat<T> back = eigrot::matrix_to_quat(m);
    CHECK(std::abs(eigrot::quat_norm(back) - T(1)) <= tol<T>(4));
    CHECK(rotation_diff(back, q) <= T(1e-5));
  }
}

TEST_CASE_TEMPLATE("NaN in, NaN out (no crash)", T, EIGROT_SCALARS) {
  const T nan = eigrot::nan_v<T>;
  const Mat3<T> m = Mat3<T>::Constant(nan);
  const Quat<T> q = eigrot::matrix_to_quat(m);
  CHECK(std::isnan(q.w()));
  const Mat3<T> r = eigrot::quat_to_matrix(Quat<T>(nan, T(0), T(0), T(0)));
  CHECK(std::isnan(r(0, 0)));
  const Vec3<T> v = eigrot::quat_rotate(Quat<T>(T(1), nan, T(0), T(0)), Vec3<T>::UnitY().eval());
  CHECK(std::isnan(v[1]));
}

// ---------------------------------------------------------------------------
// Accuracy (issue #14), against long double references

TEST_CASE_TEMPLATE("quat_rotate and quat_to_matrix: max errors in ulps, random and near identity",
                   T, EIGROT_SCALARS) {
  if (!wide_long_double) return;
  using L = long double;
  Rng rng = make_rng(1401);
  L rot = 0, rot_id = 0, mat_id = 0;
  for (int n = 0; n < 4000; ++n) {
    const bool near = n % 2 == 1;  // every other one within 0.1 rad of the identity
    Quat<T> q = random_quat<T>(rng);
    if (near) {
      const Vec3<T> u = random_unit<T>(rng);
      const T t = T(std::pow(10.0, uniform<double>(rng, -15, -1)));
      q = Quat<T>(std::cos(t / 2), std::sin(t / 2) * u[0], std::sin(t / 2) * u[1],
                  std::sin(t / 2) * u[2]);
    }
    const Vec3<T> v = random_unit<T>(rng);
    const Q4<L> ql{L(q.w()), L(q.x()), L(q.y()), L(q.z())};
    const Vec3<L> want = ref_rotate(ql, Vec3<L>(L(v[0]), L(v[1]), L(v[2])));
    const Vec3<T> got = eigrot::quat_rotate(q, v);
    const L e = (Vec3<L>(L(got[0]), L(got[1]), L(got[2])) - want).norm() / L(eps<T>());
    (near ? rot_id : rot) = std::max(near ? rot_id : rot, e);
    if (near) {
      const Mat3<L> mw = ref_quat_matrix(ql);
      const Mat3<T> m = eigrot::quat_to_matrix(q);
      for (int k = 0; k < 9; ++k)
        mat_id = std::max(mat_id, std::fabs(L(m(k / 3, k % 3)) - mw(k / 3, k % 3)) / L(eps<T>()));
    }
  }
  // R(q) v, and v + (R - I) v within 60 degrees of the identity: ~1.9 and
  // ~0.4 eps (the cross-product expansion reached ~2.9 eps on random q); the
  // diagonal near identity as 1 - 2 (y^2 + z^2) / n: ~0.1 eps (was ~1.5)
  CHECK(rot <= L(2.3));
  CHECK(rot_id <= L(0.8));
  CHECK(mat_id <= L(0.6));
}

TEST_CASE_TEMPLATE("matrix_to_quat of a matrix off a rotation: the nearest rotation's quaternion",
                   T, EIGROT_SCALARS) {
  // Deviations from rounding up to 1e-5 (accepted: matrix_check_tolerance):
  // the quaternion of the polar factor (orthonormalize, by SVD), to rounding,
  // not just some nearby rotation (which was off by ~ the deviation).
  Rng rng = make_rng(1402);
  for (int n = 0; n < 200; ++n) {
    const Quat<T> q = random_quat<T>(rng);
    Mat3<T> m = eigrot::quat_to_matrix(q);
    const T d = T(std::pow(10.0, uniform<double>(rng, std::is_same_v<T, float> ? -5.5 : -12, -5)));
    for (int i = 0; i < 9; ++i) m(i / 3, i % 3) += uniform<T>(rng, -d, d);
    const Quat<T> got = eigrot::matrix_to_quat(m);
    const Quat<T> want = eigrot::matrix_to_quat(eigrot::orthonormalize(m));
    CHECK(rotation_diff(got, want) <= tol<T>(8));
    CHECK(std::abs(eigrot::quat_norm(got) - T(1)) <= tol<T>(2));
  }
  // the example: [1, 1, 1, 6] / sqrt(39) (w, x, y, z = 1, 1, 1, 6
  // scaled) rounded to 7 digits; the nearest rotation is 6.0e-8 rad from the
  // exact one (scipy's answer too), the plain Shepperd quaternion 7.2e-8
  if (std::is_same_v<T, double>) {
    Mat3<T> m;
    m << T(-0.8974359), T(-0.2564103), T(0.3589744), T(0.3589744), T(-0.8974359), T(0.2564103),
        T(0.2564103), T(0.3589744), T(0.8974359);
    const Quat<T> got = eigrot::matrix_to_quat(m);
    const Quat<T> want = eigrot::matrix_to_quat(eigrot::orthonormalize(m));
    CHECK(rotation_diff(got, want) <= tol<T>(4));
    const T s = T(1) / std::sqrt(T(39));
    const Quat<T> exact(s, s, s, 6 * s);
    const Quat<T> d = got.conjugate() * exact;
    const T angle = T(2) * std::atan2(d.vec().norm(), std::abs(d.w()));
    CHECK(std::abs(angle - T(5.9956e-8)) <= T(1e-12));
  }
}
