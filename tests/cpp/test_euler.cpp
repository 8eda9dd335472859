// Tests of eigrot/euler.hpp: Euler angles in the 12 sequences, intrinsic and
// extrinsic, active and passive; omega-phi-kappa (Wolf's object-to-image
// matrix); gimbal lock (the angles reproduce the matrix at any distance from
// it, the third angle is 0 exactly at it, the flag inside the band); the
// canonical output ranges. Against products of
// elementary matrices and quaternions written from the definitions
// (helpers.hpp), never against the kernels themselves. Float and double.
#include "eigrot/euler.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "euler_helpers.hpp"
#include "helpers.hpp"

using namespace eigrot_test;
using eigrot::EulerSequence;

// ---------------------------------------------------------------------------
// Sequences

static_assert(eigrot::parse_sequence("XYZ").has_value());
static_assert(eigrot::parse_sequence("XYZ")->intrinsic);
static_assert(!eigrot::parse_sequence("xyz")->intrinsic);
static_assert(!eigrot::parse_sequence("xxz").has_value());
static_assert(eigrot::parse_sequence("ZXZ")->proper());

TEST_CASE("parse_sequence: the 24 valid forms") {
  const std::vector<Form> forms = all_forms();
  CHECK(forms.size() == 24);
  for (const Form& f : forms) {
    CAPTURE(f.name);
    const auto q = eigrot::parse_sequence(f.name);
    REQUIRE(q.has_value());
    CHECK(q->i == f.ax[0]);
    CHECK(q->j == f.ax[1]);
    CHECK(q->k == f.ax[2]);
    const bool upper = std::isupper(static_cast<unsigned char>(f.name[0])) != 0;
    CHECK(q->intrinsic == upper);
    CHECK(q->proper() == proper(f));
  }
  const auto opk = eigrot::opk_sequence;
  CHECK((opk.i == 0 && opk.j == 1 && opk.k == 2 && opk.intrinsic));
}

TEST_CASE("parse_sequence rejects invalid strings") {
  for (const char* s : {"xxz", "xyzw", "XyZ", "", "abc", "xyy", "XXY", "xy", "x y", "XYz",
                        "xYz", "yzz", "zz", "wxy", "XY Z"}) {
    CAPTURE(s);
    CHECK_FALSE(eigrot::parse_sequence(s).has_value());
  }
  CHECK_FALSE(eigrot::parse_sequence(std::string_view("xy\0", 3)).has_value());
}

// ---------------------------------------------------------------------------
// Angles -> matrix

TEST_CASE_TEMPLATE("euler_to_matrix equals the product of elementary matrices (24 forms, "
                   "active and passive)",
                   T, EIGROT_SCALARS) {
  Rng rng = make_rng(101);
  const T atol = by_type<T>(1e-15, 1e-6);
  for (const Form& f : all_forms()) {
    CAPTURE(f.name);
    for (int n = 0; n < 100; ++n) {
      const Vec3<T> a(uniform<T>(rng, -T(4), T(4)), uniform<T>(rng, -T(4), T(4)),
                      uniform<T>(rng, -T(4), T(4)));
      for (bool passive : {false, true}) {
        CAPTURE(passive);
        const Mat3<T> m = eigrot::euler_to_matrix(a, f.seq, passive);
        CHECK(max_abs_diff(m, ref_euler_matrix(a, f.ax, f.seq.intrinsic, passive)) <= atol);
        CHECK(is_rotation(m, tol<T>(8)));
      }
      // passive is exactly the transpose (the same entries, moved)
      CHECK(eigrot::euler_to_matrix(a, f.seq, true) ==
            eigrot::euler_to_matrix(a, f.seq, false).transpose());
    }
  }
}

TEST_CASE_TEMPLATE("euler_to_matrix: single axes, intrinsic = reversed extrinsic", T,
                   EIGROT_SCALARS) {
  const T t = T(0.7);
  // one non-zero angle: the elementary rotation of that axis
  CHECK(max_abs_diff(eigrot::euler_to_matrix(Vec3<T>(t, T(0), T(0)), seq_of("xyz")), ref_Rx(t)) <=
        tol<T>(2));
  CHECK(max_abs_diff(eigrot::euler_to_matrix(Vec3<T>(T(0), t, T(0)), seq_of("XYZ")), ref_Ry(t)) <=
        tol<T>(2));
  CHECK(max_abs_diff(eigrot::euler_to_matrix(Vec3<T>(T(0), T(0), t), seq_of("zyz")), ref_Rz(t)) <=
        tol<T>(2));
  CHECK(max_abs_diff(eigrot::euler_to_matrix(Vec3<T>(t, T(0), T(0)), seq_of("xyz"), true),
                     Mat3<T>(ref_Rx(t).transpose())) <= tol<T>(2));
  // zero angles: the identity exactly
  for (const Form& f : all_forms())
    CHECK(eigrot::euler_to_matrix(Vec3<T>::Zero().eval(), f.seq) == Mat3<T>::Identity());
  // "ABC"(a, b, c) = "cba"(c, b, a): the same matrix
  Rng rng = make_rng(103);
  for (const Form& f : all_forms()) {
    if (!f.seq.intrinsic) continue;
    const EulerSequence rev{f.ax[2], f.ax[1], f.ax[0], false};
    const Vec3<T> a(uniform<T>(rng, -T(3), T(3)), uniform<T>(rng, -T(3), T(3)),
                    uniform<T>(rng, -T(3), T(3)));
    CHECK(eigrot::euler_to_matrix(a, f.seq) ==
          eigrot::euler_to_matrix(Vec3<T>(a[2], a[1], a[0]), rev));
  }
}

// ---------------------------------------------------------------------------
// Omega-phi-kappa

TEST_CASE_TEMPLATE("opk_to_matrix: M_z(kappa) M_y(phi) M_x(omega), Wolf's entries, passive XYZ",
                   T, EIGROT_SCALARS) {
  Rng rng = make_rng(107);
  const T atol = by_type<T>(1e-15, 1e-6);
  for (int n = 0; n < 300; ++n) {
    const Vec3<T> opk(uniform<T>(rng, -T(4), T(4)), uniform<T>(rng, -T(2), T(2)),
                      uniform<T>(rng, -T(4), T(4)));
    const Mat3<T> m = eigrot::opk_to_matrix(opk);
    CHECK(max_abs_diff(m, ref_opk_matrix(opk)) <= atol);
    CHECK(m == eigrot::euler_to_matrix(opk, seq_of("XYZ"), true));
    const T so = std::sin(opk[0]), co = std::cos(opk[0]);
    const T sp = std::sin(opk[1]), cp = std::cos(opk[1]);
    const T sk = std::sin(opk[2]), ck = std::cos(opk[2]);
    CHECK(std::abs(m(2, 0) - sp) <= atol);        // m31
    CHECK(std::abs(m(2, 1) + so * cp) <= atol);   // m32
    CHECK(std::abs(m(2, 2) - co * cp) <= atol);   // m33
    CHECK(std::abs(m(0, 0) - cp * ck) <= atol);   // m11
    CHECK(std::abs(m(1, 0) + cp * sk) <= atol);   // m21
  }
}

TEST_CASE_TEMPLATE("matrix_to_opk: Wolf's atan2 formulas, quadrants beyond 90 degrees", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(109);
  const T atol = by_type<T>(1e-13, 1e-5);
  for (int n = 0; n < 300; ++n) {
    const Vec3<T> opk(uniform<T>(rng, -pi<T>() + T(1e-3), pi<T>()),
                      uniform<T>(rng, -pi<T>() / 2 + T(0.05), pi<T>() / 2 - T(0.05)),
                      uniform<T>(rng, -pi<T>() + T(1e-3), pi<T>()));
    const Mat3<T> m = ref_opk_matrix(opk);
    bool lock = true;
    const Vec3<T> got = eigrot::matrix_to_opk(m, &lock);
    CHECK_FALSE(lock);
    // phi = atan2(m31, hypot(m11, m21)), omega = atan2(-m32, m33), kappa = atan2(-m21, m11)
    CHECK(std::abs(got[1] - std::atan2(m(2, 0), std::hypot(m(0, 0), m(1, 0)))) <= atol);
    CHECK(angle_dist(got[0], std::atan2(-m(2, 1), m(2, 2))) <= atol);
    CHECK(angle_dist(got[2], std::atan2(-m(1, 0), m(0, 0))) <= atol);
    CHECK(max_abs_diff(got, opk) <= atol);
  }
  // omega and kappa beyond 90 degrees in magnitude, all quadrants
  for (double o : {2.5, -2.5, 1.7, -1.7, 3.0})
    for (double k : {2.8, -2.8, 1.6, -1.6, -3.0}) {
      const Vec3<T> opk(T(o), T(0.3), T(k));
      const Vec3<T> got = eigrot::matrix_to_opk(eigrot::opk_to_matrix(opk));
      CHECK(max_abs_diff(got, opk) <= atol);
      CHECK(max_abs_diff(eigrot::quat_to_opk(eigrot::opk_to_quat(opk)), opk) <= atol);
    }
}

TEST_CASE_TEMPLATE("opk_to_quat is the quaternion of opk_to_matrix; phi = 90 degrees", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(113);
  const int xyz[3] = {0, 1, 2};
  for (int n = 0; n < 200; ++n) {
    const Vec3<T> opk(uniform<T>(rng, -T(4), T(4)), uniform<T>(rng, -T(2), T(2)),
                      uniform<T>(rng, -T(4), T(4)));
    const Quat<T> q = eigrot::opk_to_quat(opk);
    CHECK(is_canonical(q));
    CHECK(rotation_diff(q, ref_euler_quat(opk, xyz, true, true)) <= tol<T>(8));
    CHECK(max_abs_diff(eigrot::quat_to_matrix(q), eigrot::opk_to_matrix(opk)) <= tol<T>(16));
  }
  // phi = 90 degrees exactly (cos phi = 0): kappa = 0, omega carries omega + kappa
  const long double c[3] = {std::cos(0.4L), 0.0L, std::cos(0.3L)};
  const long double s[3] = {std::sin(0.4L), 1.0L, std::sin(0.3L)};
  const Mat3<T> m = ref_euler_matrix_cs<T>(xyz, true, true, c, s);
  bool lock = false;
  const Vec3<T> got = eigrot::matrix_to_opk(m, &lock);
  CHECK(lock);
  CHECK(got[2] == T(0));
  CHECK(got[1] == pi<T>() / 2);
  CHECK(max_abs_diff(eigrot::opk_to_matrix(got), m) <= by_type<T>(1e-14, 1e-6));
  CHECK(std::abs(got[0] - T(0.7)) <= by_type<T>(1e-14, 1e-6));
}

// ---------------------------------------------------------------------------
// Matrix -> angles

TEST_CASE_TEMPLATE("matrix_to_euler round trip for random rotations (24 forms, passive too)", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(127);
  const T atol = by_type<T>(1e-15, 1e-6);
  T worst = T(0);
  for (const Form& f : all_forms()) {
    CAPTURE(f.name);
    for (int n = 0; n < 200; ++n) {
      const Mat3<T> m = ref_quat_matrix(q4(random_quat<T>(rng)));
      for (bool passive : {false, true}) {
        CAPTURE(passive);
        bool lock = true;
        const Vec3<T> a = eigrot::matrix_to_euler(m, f.seq, passive, &lock);
        CHECK(in_canonical_ranges(a, proper(f)));
        const T e = max_abs_diff(eigrot::euler_to_matrix(a, f.seq, passive), m);
        worst = std::max(worst, e);
        CHECK(e <= atol);
        CHECK(lock == eigrot::is_gimbal_lock(m, f.seq, passive));
      }
    }
  }
  MESSAGE("worst round-trip error " << double(worst));
}

TEST_CASE("matrix_to_euler: the other angle makes up for the direct one's rounding (24 forms)") {
  // The other outer angle comes from the sine and cosine of the direct one as
  // returned, so the triple reproduces a rotation to about the rounding of
  // the angles themselves: 99 % of random rotations within 0.6 eps (0.50
  // measured), all within 1.3 eps (1.08). When the two were rounded
  // independently (the other from the sum or difference minus the direct
  // angle) the 99th percentile reached 0.88 eps and the max 1.70.
  if constexpr (std::numeric_limits<long double>::digits > 60) {
    Rng rng = make_rng(1409);
    const double eps = std::numeric_limits<double>::epsilon();
    double worst_p99 = 0, worst = 0;
    for (const Form& f : all_forms()) {
      CAPTURE(f.name);
      std::vector<double> err;
      for (int n = 0; n < 2000; ++n) {
        const Vec3<double> a = canonical_angles<double>(rng, proper(f), 0.0);
        const LMat3 exact = ref_euler_matrix<long double>(Vec3<long double>(a.cast<long double>()),
                                                          f.ax, f.seq.intrinsic, false);
        const Mat3<double> m = exact.cast<double>();
        const Vec3<double> got = eigrot::matrix_to_euler(m, f.seq);
        const LMat3 back = ref_euler_matrix<long double>(
            Vec3<long double>(got.cast<long double>()), f.ax, f.seq.intrinsic, false);
        err.push_back(double((back - exact).cwiseAbs().maxCoeff()));
      }
      std::sort(err.begin(), err.end());
      CHECK(err[err.size() * 99 / 100] < 0.6 * eps);
      CHECK(err.back() < 1.3 * eps);
      worst_p99 = std::max(worst_p99, err[err.size() * 99 / 100] / eps);
      worst = std::max(worst, err.back() / eps);
    }
    MESSAGE("99th percentile up to " << worst_p99 << " eps, max " << worst << " eps");
  }
}

TEST_CASE_TEMPLATE("matrix_to_euler: angles in the canonical ranges come back (away from lock)",
                   T, EIGROT_SCALARS) {
  Rng rng = make_rng(131);
  const T atol = by_type<T>(1e-13, 2e-5);
  for (const Form& f : all_forms()) {
    CAPTURE(f.name);
    for (int n = 0; n < 200; ++n) {
      const Vec3<T> a = canonical_angles<T>(rng, proper(f), T(1e-2));
      for (bool passive : {false, true}) {
        const Mat3<T> m = ref_euler_matrix(a, f.ax, f.seq.intrinsic, passive);
        const Vec3<T> got = eigrot::matrix_to_euler(m, f.seq, passive);
        CAPTURE(a);
        CAPTURE(got);
        CHECK(std::abs(got[1] - a[1]) <= atol);
        CHECK(angle_dist(got[0], a[0]) <= atol);
        CHECK(angle_dist(got[2], a[2]) <= atol);
      }
    }
  }
}

TEST_CASE_TEMPLATE("matrix_to_euler: identity, half turns and canonical signs", T,
                   EIGROT_SCALARS) {
  for (const Form& f : all_forms()) {
    CAPTURE(f.name);
    const Vec3<T> a = eigrot::matrix_to_euler(Mat3<T>::Identity().eval(), f.seq);
    CHECK(in_canonical_ranges(a, proper(f)));
    CHECK(a == Vec3<T>::Zero());
    // half turns about x, y, z: reproduced, and +pi rather than -pi
    for (int ax = 0; ax < 3; ++ax) {
      Vec3<T> d = -Vec3<T>::Ones();
      d[ax] = T(1);
      const Mat3<T> m(d.asDiagonal());
      const Vec3<T> b = eigrot::matrix_to_euler(m, f.seq);
      CAPTURE(ax);
      CAPTURE(b);
      CHECK(in_canonical_ranges(b, proper(f)));
      CHECK(max_abs_diff(eigrot::euler_to_matrix(b, f.seq), m) <= tol<T>(4));
      for (int n = 0; n < 3; ++n)  // multiples of pi/2
        CHECK(std::abs(std::remainder(b[n], pi<T>() / 2)) <= tol<T>(4));
    }
  }
  // a half turn about x in "xyz" is (pi, 0, 0), not (-pi, 0, 0)
  const Vec3<T> b = eigrot::matrix_to_euler(Mat3<T>(Vec3<T>(T(1), T(-1), T(-1)).asDiagonal()),
                                            seq_of("xyz"));
  CHECK(b[0] == pi<T>());
  CHECK(b[1] == T(0));
  CHECK(b[2] == T(0));
  // an angle of -pi in comes back as +pi
  const Vec3<T> c =
      eigrot::matrix_to_euler(eigrot::euler_to_matrix(Vec3<T>(-pi<T>(), T(0.2), T(0.1)),
                                                      seq_of("ZYX")),
                              seq_of("ZYX"));
  CHECK(c[0] == doctest::Approx(double(pi<T>())).epsilon(double(tol<T>(16))));
}

TEST_CASE_TEMPLATE("gimbal lock: at, 1e-9 and 1e-6 rad from it the angles reproduce M", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(137);
  const T atol = by_type<T>(1e-14, 2e-6);
  for (const Form& f : all_forms()) {
    CAPTURE(f.name);
    for (long double d : {0.0L, 1e-9L, 1e-6L}) {
      CAPTURE(double(d));
      for (const Middle& mid : near_lock(proper(f), d)) {
        CAPTURE(double(mid.angle));
        for (int n = 0; n < 20; ++n) {
          const long double t1 = uniform<long double>(rng, -3.1L, 3.1L);
          const long double t3 = uniform<long double>(rng, -3.1L, 3.1L);
          const long double c[3] = {std::cos(t1), mid.c, std::cos(t3)};
          const long double s[3] = {std::sin(t1), mid.s, std::sin(t3)};
          for (bool passive : {false, true}) {
            CAPTURE(passive);
            const Mat3<T> m = ref_euler_matrix_cs<T>(f.ax, f.seq.intrinsic, passive, c, s);
            bool lock = false;
            const Vec3<T> a = eigrot::matrix_to_euler(m, f.seq, passive, &lock);
            CAPTURE(a);
            REQUIRE(a.allFinite());
            CHECK(in_canonical_ranges(a, proper(f)));
            CHECK(max_abs_diff(eigrot::euler_to_matrix(a, f.seq, passive), m) <= atol);
            CHECK(std::abs(a[1] - T(mid.angle)) <= tol<T>(4));
            const T dist = eigrot::gimbal_distance(m, f.seq, passive);
            if (d == 0.0L) {
              CHECK(dist <= tol<T>(4));
              CHECK(lock);
              CHECK(a[2] == T(0));
              CHECK_FALSE(std::signbit(a[2]));
              CHECK(a[1] == T(mid.angle));  // the singular value exactly
            } else if (d == 1e-9L) {
              CHECK(lock);
              if (std::is_same_v<T, float>) CHECK(a[2] == T(0));  // 1e-9 < 4 eps(float)
            } else {
              // the distance itself is accurate (no cancellation); the flag follows atol
              CHECK(std::abs(dist - T(d)) <= T(1e-3) * T(d));
              CHECK(eigrot::is_gimbal_lock(m, f.seq, passive, T(2e-6)));
              CHECK_FALSE(eigrot::is_gimbal_lock(m, f.seq, passive, T(0.5e-6)));
            }
          }
        }
      }
    }
  }
}

TEST_CASE_TEMPLATE("gimbal flag: outside the band not set", T, EIGROT_SCALARS) {
  Rng rng = make_rng(139);
  for (const Form& f : all_forms()) {
    CAPTURE(f.name);
    for (long double d : {1e-4L, 1e-2L}) {
      for (const Middle& mid : near_lock(proper(f), d)) {
        const long double t1 = uniform<long double>(rng, -3.1L, 3.1L);
        const long double t3 = uniform<long double>(rng, -3.1L, 3.1L);
        const long double c[3] = {std::cos(t1), mid.c, std::cos(t3)};
        const long double s[3] = {std::sin(t1), mid.s, std::sin(t3)};
        const Mat3<T> m = ref_euler_matrix_cs<T>(f.ax, f.seq.intrinsic, false, c, s);
        bool lock = true;
        const Vec3<T> a = eigrot::matrix_to_euler(m, f.seq, false, &lock);
        CHECK_FALSE(lock);
        CHECK_FALSE(eigrot::is_gimbal_lock(m, f.seq));
        CHECK(a[2] != T(0));
        // and the outer angles are the ones put in
        CHECK(angle_dist(a[0], T(t1)) <= by_type<T>(1e-11, 1e-2));
        CHECK(angle_dist(a[2], T(t3)) <= by_type<T>(1e-11, 1e-2));
        // a larger atol takes it in
        bool lock2 = false;
        eigrot::matrix_to_euler(m, f.seq, false, &lock2, T(2) * T(d));
        CHECK(lock2);
      }
    }
  }
}

// The extraction reads only 7 of the 9 entries: a NaN in either of the other
// two must still give NaN out (it once gave finite angles).
TEST_CASE_TEMPLATE("matrix_to_euler: NaN in, NaN out (single-rotation function)",
                   T, EIGROT_SCALARS) {
  const Mat3<T> r = eigrot::euler_to_matrix(Vec3<T>(T(0.3), T(0.2), T(0.1)), seq_of("xyz"));
  for (const Form& f : all_forms())
    for (int e = 0; e < 9; ++e) {
      Mat3<T> m = r;
      m(e / 3, e % 3) = eigrot::nan_v<T>;
      CAPTURE(f.name);
      CAPTURE(e);
      CHECK(eigrot::matrix_to_euler(m, f.seq).hasNaN());
    }
}

// ---------------------------------------------------------------------------
// Quaternions

TEST_CASE_TEMPLATE("euler_to_quat: the Hamilton product of elementary quaternions, and the "
                   "quaternion of euler_to_matrix",
                   T, EIGROT_SCALARS) {
  Rng rng = make_rng(149);
  for (const Form& f : all_forms()) {
    CAPTURE(f.name);
    for (int n = 0; n < 100; ++n) {
      const Vec3<T> a(uniform<T>(rng, -T(4), T(4)), uniform<T>(rng, -T(4), T(4)),
                      uniform<T>(rng, -T(4), T(4)));
      for (bool passive : {false, true}) {
        CAPTURE(passive);
        const Quat<T> q = eigrot::euler_to_quat(a, f.seq, passive);
        CHECK(is_canonical(q));
        CHECK(std::abs(eigrot::quat_norm(q) - T(1)) <= tol<T>(4));
        CHECK(rotation_diff(q, ref_euler_quat(a, f.ax, f.seq.intrinsic, passive)) <= tol<T>(4));
        const Quat<T> qm = eigrot::matrix_to_quat(eigrot::euler_to_matrix(a, f.seq, passive));
        CHECK(rotation_diff(q, qm) <= tol<T>(8));
      }
    }
  }
}

TEST_CASE_TEMPLATE("quat_to_euler round trip, and equals matrix_to_euler of its matrix", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(151);
  for (const Form& f : all_forms()) {
    CAPTURE(f.name);
    for (int n = 0; n < 100; ++n) {
      Quat<T> q = random_quat<T>(rng);
      for (bool passive : {false, true}) {
        bool lock = true;
        const Vec3<T> a = eigrot::quat_to_euler(q, f.seq, passive, &lock);
        CHECK(in_canonical_ranges(a, proper(f)));
        if constexpr (std::is_same_v<T, float>) {
          // float: in double from the quaternion on (its matrix too), rounded once
          double d = 0;
          const Quat<double> qd = q.template cast<double>();
          CHECK(a == eigrot::detail::matrix_to_euler_impl<double, float>(
                         eigrot::quat_to_matrix(qd), f.seq, passive, d)
                         .template cast<T>());
        } else {
          CHECK(a == eigrot::matrix_to_euler(eigrot::quat_to_matrix(q), f.seq, passive));
        }
        CHECK(rotation_diff(eigrot::euler_to_quat(a, f.seq, passive), q) <= tol<T>(16));
        // a non-unit quaternion is the rotation of q / |q|
        Quat<T> q3 = q;
        q3.coeffs() *= T(3);
        CHECK(max_abs_diff(eigrot::euler_to_matrix(eigrot::quat_to_euler(q3, f.seq, passive),
                                                   f.seq, passive),
                           eigrot::quat_to_matrix(q)) <= tol<T>(16));
      }
    }
  }
  // at lock: q of "xyz" (0.5, pi/2, -0.2): third angle 0, reproduced
  const int xyz[3] = {0, 1, 2};
  const Quat<T> ql = ref_euler_quat(Vec3<T>(T(0.5), pi<T>() / 2, T(-0.2)), xyz, false, false);
  bool lock = false;
  const Vec3<T> a = eigrot::quat_to_euler(ql, seq_of("xyz"), false, &lock);
  CHECK(lock);
  CHECK(rotation_diff(eigrot::euler_to_quat(a, seq_of("xyz")), ql) <= by_type<T>(1e-14, 2e-6));
}

// ---------------------------------------------------------------------------
// Sequences of one and two axes (scipy's from_euler "z", "XY": EulerAxes)

static_assert(eigrot::parse_axes("z")->count == 1);
static_assert(eigrot::parse_axes("XY")->count == 2);
static_assert(eigrot::parse_axes("XY")->seq.intrinsic);
static_assert(eigrot::parse_axes("xyz")->count == 3);
static_assert(!eigrot::parse_axes("xx").has_value());
static_assert(!eigrot::parse_axes("xY").has_value());
static_assert(!eigrot::parse_axes("").has_value());
static_assert(!eigrot::parse_axes("xyzx").has_value());
static_assert(!eigrot::parse_axes("w").has_value());

TEST_CASE("parse_axes: the 1- and 2-axis sequences are completed to valid 3-axis ones") {
  const char* names[] = {"x", "y", "z", "X", "Y", "Z", "xy", "xz", "yx", "yz", "zx", "zy",
                         "XY", "XZ", "YX", "YZ", "ZX", "ZY"};
  for (const char* name : names) {
    CAPTURE(name);
    const auto a = eigrot::parse_axes(name);
    REQUIRE(a.has_value());
    const int k = static_cast<int>(std::strlen(name));
    CHECK(a->count == k);
    const int ax[3] = {a->seq.i, a->seq.j, a->seq.k};
    for (int n = 0; n < k; ++n) CHECK(ax[n] == std::tolower(name[n]) - 'x');
    CHECK(ax[0] != ax[1]);
    CHECK(ax[1] != ax[2]);
    CHECK(a->seq.intrinsic == (std::isupper(static_cast<unsigned char>(name[0])) != 0));
  }
  // three letters: exactly parse_sequence
  for (const Form& f : all_forms()) {
    const auto a = eigrot::parse_axes(f.name);
    REQUIRE(a.has_value());
    CHECK(a->count == 3);
    CHECK(a->seq.i == f.seq.i);
    CHECK(a->seq.j == f.seq.j);
    CHECK(a->seq.k == f.seq.k);
    CHECK(a->seq.intrinsic == f.seq.intrinsic);
  }
}

TEST_CASE_TEMPLATE("euler_to_matrix / euler_to_quat of 1 and 2 axes: products of as many "
                   "elementary rotations", T, EIGROT_SCALARS) {
  Rng rng = make_rng(163);
  const char* names[] = {"x", "Y", "z", "xy", "YZ", "zx", "XZ", "yx", "ZY"};
  for (const char* name : names) {
    CAPTURE(name);
    const eigrot::EulerAxes ax = *eigrot::parse_axes(name);
    for (int n = 0; n < 50; ++n) {
      const T t1 = uniform<T>(rng, -T(4), T(4)), t2 = uniform<T>(rng, -T(4), T(4));
      for (bool passive : {false, true}) {
        // the reference: the literal product, in long double (helpers.hpp)
        const int a1 = std::tolower(name[0]) - 'x';
        const LMat3 e1 = ref_elementary_cs(a1, std::cos(static_cast<long double>(t1)),
                                           std::sin(static_cast<long double>(t1)));
        LMat3 want = e1;
        Mat3<T> got, gotq;
        if (ax.count == 1) {
          const Eigen::Matrix<T, 1, 1> a(t1);
          got = eigrot::euler_to_matrix(a, ax, passive);
          gotq = eigrot::quat_to_matrix(eigrot::euler_to_quat(a, ax, passive));
        } else {
          const int a2 = std::tolower(name[1]) - 'x';
          const LMat3 e2 = ref_elementary_cs(a2, std::cos(static_cast<long double>(t2)),
                                             std::sin(static_cast<long double>(t2)));
          want = ax.seq.intrinsic ? LMat3(e1 * e2) : LMat3(e2 * e1);
          const Eigen::Matrix<T, 2, 1> a(t1, t2);
          got = eigrot::euler_to_matrix(a, ax, passive);
          gotq = eigrot::quat_to_matrix(eigrot::euler_to_quat(a, ax, passive));
        }
        if (passive) want.transposeInPlace();
        CHECK(max_abs_diff(got, Mat3<T>(want.cast<T>())) <= tol<T>(8));
        CHECK(max_abs_diff(gotq, Mat3<T>(want.cast<T>())) <= tol<T>(16));
      }
    }
  }
}

TEST_CASE_TEMPLATE("matrix_to_euler of a matrix off a rotation: the angles of its nearest rotation",
                   T, EIGROT_SCALARS) {
  // deviations up to 1e-5 (accepted): the angles reproduce the polar factor
  // (orthonormalize, by SVD) to rounding, not some nearby rotation (which was
  // off by ~ the deviation); every form, active and passive
  Rng rng = make_rng(1403);
  const T atol = by_type<T>(4e-15, 2e-6);
  for (const Form& f : all_forms()) {
    CAPTURE(f.name);
    for (int n = 0; n < 20; ++n) {
      Mat3<T> m = eigrot::quat_to_matrix(random_quat<T>(rng));
      const bool f32 = std::is_same_v<T, float>;
      const T d = T(std::pow(10.0, f32 ? uniform<double>(rng, -5, -4.7) : uniform<double>(rng, -12, -5)));
      for (int i = 0; i < 9; ++i) m(i / 3, i % 3) += uniform<T>(rng, -d, d);
      const Mat3<T> want = eigrot::orthonormalize(m);
      for (bool passive : {false, true}) {
        const Vec3<T> a = eigrot::matrix_to_euler(m, f.seq, passive);
        CHECK(max_abs_diff(ref_euler_matrix(a, f.ax, f.seq.intrinsic, passive), want) <= atol);
      }
    }
  }
}
