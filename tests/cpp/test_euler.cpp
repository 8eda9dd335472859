// Tests of eigrot/euler.hpp: Euler angles in the 12 sequences, intrinsic and
// extrinsic, active and passive; omega-phi-kappa (Wolf's object-to-image
// matrix); gimbal lock (the angles reproduce the matrix at any distance from
// it, the third angle is 0 exactly at it, the flag inside the band); the
// canonical output ranges; the batch kernels' statuses. Against products of
// elementary matrices and quaternions written from the definitions
// (helpers.hpp), never against the kernels themselves. Float and double.
#include "eigrot/euler.hpp"
#include "eigrot/batch/euler.hpp"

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

#include "helpers.hpp"

using namespace eigrot_test;
using eigrot::BatchStatus;
using eigrot::EulerSequence;
using eigrot::index_t;
namespace kb = eigrot::batch;

namespace {

/// A tolerance given for double and for float.
template <class T>
T by_type(double for_double, double for_float) {
  return T(std::is_same_v<T, double> ? for_double : for_float);
}

/// All 24 forms: the 12 sequences, extrinsic (lower case) then intrinsic.
struct Form {
  std::string name;
  EulerSequence seq;
  int ax[3];
};
std::vector<Form> all_forms() {
  std::vector<Form> v;
  for (bool upper : {false, true})
    for (const char* s : euler_sequences) {
      Form f;
      f.name = s;
      for (std::size_t n = 0; n < 3; ++n) {
        f.ax[n] = s[n] - 'x';
        if (upper) f.name[n] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[n])));
      }
      f.seq = EulerSequence{f.ax[0], f.ax[1], f.ax[2], upper};
      v.push_back(f);
    }
  return v;
}

EulerSequence seq_of(const char* s) { return *eigrot::parse_sequence(s); }

bool proper(const Form& f) { return f.ax[0] == f.ax[2]; }

/// Random angles in the canonical ranges, the middle one at least `margin`
/// away from its singular values.
template <class T>
Vec3<T> canonical_angles(Rng& rng, bool is_proper, T margin) {
  const T a = uniform<T>(rng, -pi<T>() + margin, pi<T>());
  const T c = uniform<T>(rng, -pi<T>() + margin, pi<T>());
  const T b = is_proper ? uniform<T>(rng, margin, pi<T>() - margin)
                        : uniform<T>(rng, -pi<T>() / 2 + margin, pi<T>() / 2 - margin);
  return Vec3<T>(a, b, c);
}

/// First and third in (-pi, pi], middle in [-pi/2, pi/2] or [0, pi]; no -0.
template <class T>
bool in_canonical_ranges(const Vec3<T>& a, bool is_proper) {
  for (int n = 0; n < 3; ++n)
    if (a[n] == T(0) && std::signbit(a[n])) return false;
  const bool outer = a[0] > -pi<T>() && a[0] <= pi<T>() && a[2] > -pi<T>() && a[2] <= pi<T>();
  const bool middle = is_proper ? a[1] >= T(0) && a[1] <= pi<T>()
                                : a[1] >= -pi<T>() / 2 && a[1] <= pi<T>() / 2;
  return outer && middle;
}

/// |a - b| on the circle (2 pi periodic).
template <class T>
T angle_dist(T a, T b) {
  return std::abs(std::remainder(a - b, T(2) * pi<T>()));
}

/// The singular configurations of the middle angle, as (cos, sin) of the
/// middle angle at distance d from the singular value: Tait-Bryan +-pi/2,
/// proper 0 and pi. In long double (d = 0 gives exact 0 and +-1).
struct Middle {
  long double c, s, angle;
};
std::vector<Middle> near_lock(bool is_proper, long double d) {
  const long double sd = std::sin(d), cd = std::cos(d);
  const long double hp = 1.5707963267948966192313216916397514L;
  if (is_proper) return {{cd, sd, d}, {-cd, sd, 2 * hp - d}};
  return {{sd, cd, hp - d}, {sd, -cd, -(hp - d)}};
}

}  // namespace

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
        CHECK(a == eigrot::matrix_to_euler(eigrot::quat_to_matrix(q), f.seq, passive));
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
// Batch kernels

namespace {
template <class T>
std::vector<T> rotations(Rng& rng, index_t n) {
  std::vector<T> v(static_cast<std::size_t>(9 * n));
  for (index_t i = 0; i < n; ++i)
    eigrot::store_mat(eigrot::quat_to_matrix(random_quat<T>(rng)), v.data() + 9 * i);
  return v;
}
template <class T>
bool all_nan(const T* p, int k) {
  for (int i = 0; i < k; ++i)
    if (!std::isnan(p[i])) return false;
  return true;
}
template <class T>
bool all_finite(const T* p, int k) {
  for (int i = 0; i < k; ++i)
    if (!std::isfinite(p[i])) return false;
  return true;
}
template <class T>
Mat3<T> locked(T t1, T t3, const Form& f) {
  const long double l1 = static_cast<long double>(t1), l3 = static_cast<long double>(t3);
  const long double c[3] = {std::cos(l1), proper(f) ? 1.0L : 0.0L, std::cos(l3)};
  const long double s[3] = {std::sin(l1), proper(f) ? 0.0L : 1.0L, std::sin(l3)};
  return ref_euler_matrix_cs<T>(f.ax, f.seq.intrinsic, false, c, s);
}
}  // namespace

TEST_CASE_TEMPLATE("batch::euler_to_matrix / euler_to_quat / opk equal the single functions", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(157);
  constexpr index_t N = 23;
  std::vector<T> ang(static_cast<std::size_t>(3 * N));
  for (auto& x : ang) x = uniform<T>(rng, -T(4), T(4));
  for (const Form& f : all_forms()) {
    for (bool passive : {false, true}) {
      std::vector<T> m(static_cast<std::size_t>(9 * N), T(-7));
      std::vector<T> q(static_cast<std::size_t>(4 * N), T(-7));
      kb::euler_to_matrix(ang.data(), m.data(), N, f.seq, passive);
      kb::euler_to_quat(ang.data(), q.data(), N, f.seq, passive);
      for (index_t i = 0; i < N; ++i) {
        const Vec3<T> a = eigrot::load_vec(ang.data() + 3 * i);
        CHECK(eigrot::load_mat(m.data() + 9 * i) == eigrot::euler_to_matrix(a, f.seq, passive));
        CHECK(eigrot::load_quat(q.data() + 4 * i).coeffs() ==
              eigrot::euler_to_quat(a, f.seq, passive).coeffs());
      }
    }
  }
  std::vector<T> m(static_cast<std::size_t>(9 * N)), q(static_cast<std::size_t>(4 * N));
  kb::opk_to_matrix(ang.data(), m.data(), N);
  kb::opk_to_quat(ang.data(), q.data(), N);
  for (index_t i = 0; i < N; ++i) {
    const Vec3<T> a = eigrot::load_vec(ang.data() + 3 * i);
    CHECK(eigrot::load_mat(m.data() + 9 * i) == eigrot::opk_to_matrix(a));
    CHECK(eigrot::load_quat(q.data() + 4 * i).coeffs() == eigrot::opk_to_quat(a).coeffs());
  }
  // n = 0 writes nothing
  std::vector<T> untouched(9, T(-7));
  kb::euler_to_matrix(ang.data(), untouched.data(), 0, seq_of("xyz"), false);
  CHECK(untouched == std::vector<T>(9, T(-7)));
}

TEST_CASE_TEMPLATE("batch::matrix_to_euler: non-rotations with check, gimbal count, NaN", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(163);
  constexpr index_t N = 16;
  for (const Form& f : all_forms()) {
    CAPTURE(f.name);
    std::vector<T> m = rotations<T>(rng, N);
    // non-rotations at 2 (reflection), 5 (scaled), 6 (garbage)
    Mat3<T> refl = Mat3<T>::Identity();
    refl(2, 2) = T(-1);
    eigrot::store_mat(refl, m.data() + 9 * 2);
    eigrot::store_mat(Mat3<T>(T(2) * Mat3<T>::Identity()), m.data() + 9 * 5);
    eigrot::store_mat(Mat3<T>(Mat3<T>::Constant(T(0.5))), m.data() + 9 * 6);
    // gimbal lock at 3 and 11
    eigrot::store_mat(locked(T(0.3), T(-1.1), f), m.data() + 9 * 3);
    eigrot::store_mat(locked(T(-2.0), T(0.4), f), m.data() + 9 * 11);
    // NaN at 8 (one entry) and 9 (all)
    std::fill(m.begin() + 9 * 9, m.begin() + 9 * 10, eigrot::nan_v<T>);
    m[9 * 8 + 4] = eigrot::nan_v<T>;

    std::vector<T> out(static_cast<std::size_t>(3 * N), T(-7));
    BatchStatus gimbal;
    const BatchStatus st = kb::matrix_to_euler(m.data(), out.data(), N, f.seq, false, true,
                                               eigrot::gimbal_atol<T>, gimbal);
    CHECK(st.count == 3);
    CHECK(st.first == 2);
    CHECK(gimbal.count == 2);
    CHECK(gimbal.first == 3);
    for (index_t i : {2, 5, 6, 8, 9}) {
      CAPTURE(i);
      CHECK(all_nan(out.data() + 3 * i, 3));
    }
    for (index_t i : {0, 1, 3, 4, 7, 10, 11, 12, 13, 14, 15}) {
      CAPTURE(i);
      CHECK(eigrot::load_vec(out.data() + 3 * i) ==
            eigrot::matrix_to_euler(eigrot::load_mat(m.data() + 9 * i), f.seq));
    }
    CHECK(out[3 * 3 + 2] == T(0));  // locked: third angle 0
    // check = false lets the non-rotations through (finite, meaningless)
    BatchStatus g2;
    const BatchStatus st2 = kb::matrix_to_euler(m.data(), out.data(), N, f.seq, false, false,
                                                eigrot::gimbal_atol<T>, g2);
    CHECK(st2.count == 0);
    CHECK(st2.first == -1);
    for (index_t i : {2, 5, 6}) CHECK(all_finite(out.data() + 3 * i, 3));
    for (index_t i : {8, 9}) CHECK(all_nan(out.data() + 3 * i, 3));
    // is_gimbal_lock over the batch
    bool mask[N];
    kb::is_gimbal_lock(m.data(), mask, N, f.seq, false, eigrot::gimbal_atol<T>);
    CHECK(mask[3]);
    CHECK(mask[11]);
    CHECK_FALSE(mask[0]);
    CHECK_FALSE(mask[9]);  // NaN is not locked
  }
}

TEST_CASE_TEMPLATE("batch::matrix_to_euler: NaN in any entry gives three NaN, not counted", T,
                   EIGROT_SCALARS) {
  const Mat3<T> r = eigrot::euler_to_matrix(Vec3<T>(T(0.3), T(0.2), T(0.1)), seq_of("xyz"));
  for (const Form& f : all_forms()) {
    std::vector<T> m(81);
    for (int e = 0; e < 9; ++e) {
      eigrot::store_mat(r, m.data() + 9 * e);
      m[static_cast<std::size_t>(9 * e + e)] = eigrot::nan_v<T>;
    }
    std::vector<T> out(27, T(-7));
    for (bool check : {true, false}) {
      BatchStatus gimbal;
      const BatchStatus st = kb::matrix_to_euler(m.data(), out.data(), 9, f.seq, true, check,
                                                 eigrot::gimbal_atol<T>, gimbal);
      CHECK(st.count == 0);
      CHECK(gimbal.count == 0);
      CHECK(all_nan(out.data(), 27));
    }
    BatchStatus gimbal;
    std::fill(out.begin(), out.end(), T(-7));
    CHECK(kb::matrix_to_opk(m.data(), out.data(), 9, true, eigrot::gimbal_atol<T>, gimbal)
              .count == 0);
    CHECK(all_nan(out.data(), 27));
  }
}

TEST_CASE_TEMPLATE("batch::quat_to_euler / quat_to_opk: zero quaternion reported, NaN, gimbal",
                   T, EIGROT_SCALARS) {
  Rng rng = make_rng(167);
  constexpr index_t N = 10;
  std::vector<T> q(static_cast<std::size_t>(4 * N));
  for (index_t i = 0; i < N; ++i) eigrot::store_quat(random_quat<T>(rng), q.data() + 4 * i);
  std::fill(q.begin() + 4 * 4, q.begin() + 4 * 5, T(0));  // zero at 4
  std::fill(q.begin() + 4 * 7, q.begin() + 4 * 8, T(0));  // and 7
  q[4 * 6 + 2] = eigrot::nan_v<T>;                          // NaN at 6
  // a locked one at 2 (q of XYZ (0.4, pi/2, 0.3), passive = OPK phi = 90 degrees)
  const int xyz[3] = {0, 1, 2};
  eigrot::store_quat(ref_euler_quat(Vec3<T>(T(0.4), pi<T>() / 2, T(0.3)), xyz, true, true),
                     q.data() + 4 * 2);
  // a tiny but non-zero one at 9: not a zero quaternion
  eigrot::store_quat(Quat<T>(T(1e-30), T(0), T(0), T(0)), q.data() + 4 * 9);
  std::vector<T> out(static_cast<std::size_t>(3 * N), T(-7)), out2 = out;
  BatchStatus gimbal, gimbal2;
  const BatchStatus st = kb::quat_to_opk(q.data(), out.data(), N, eigrot::gimbal_atol<T>, gimbal);
  const BatchStatus st2 = kb::quat_to_euler(q.data(), out2.data(), N, seq_of("XYZ"), true,
                                            eigrot::gimbal_atol<T>, gimbal2);
  CHECK(st.count == 2);
  CHECK(st.first == 4);
  CHECK(gimbal.count == 1);
  CHECK(gimbal.first == 2);
  CHECK(st2.count == 2);
  CHECK(gimbal2.count == 1);
  for (index_t i = 0; i < N; ++i) {
    CAPTURE(i);
    if (i == 9) continue;  // (1e-30, 0, 0, 0): checked below
    if (i == 4 || i == 7 || i == 6) {
      CHECK(all_nan(out.data() + 3 * i, 3));
      CHECK(all_nan(out2.data() + 3 * i, 3));
      continue;
    }
    const Quat<T> qi = eigrot::load_quat(q.data() + 4 * i);
    const Vec3<T> a = eigrot::load_vec(out.data() + 3 * i);
    CHECK(a == eigrot::load_vec(out2.data() + 3 * i));
    CHECK(rotation_diff(eigrot::opk_to_quat(a), qi.normalized()) <= by_type<T>(1e-14, 2e-6));
  }
  CHECK(out[3 * 2 + 2] == T(0));  // kappa = 0 at phi = 90 degrees
  CHECK(max_abs_diff(eigrot::load_vec(out.data() + 3 * 9), Vec3<T>::Zero().eval()) == T(0));
}

// ---------------------------------------------------------------------------
// The vectorised extraction (euler_args + atan2.hpp) against the element-wise
// form it replaces (hypot and std::atan2), and its fall-back

TEST_CASE_TEMPLATE("extract_euler agrees with extract_euler_scalar (hypot, std::atan2)", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(181);
  const T e = eps<T>();
  for (const Form& f : all_forms()) {
    CAPTURE(f.name);
    for (bool passive : {false, true}) {
      CAPTURE(passive);
      std::vector<Mat3<T>> ms;
      for (int n = 0; n < 200; ++n) ms.push_back(eigrot::quat_to_matrix(random_quat<T>(rng)));
      for (int n = 0; n < 20; ++n) {  // exactly locked, and 1e-4 rad from it
        const T t1 = uniform<T>(rng, -T(3), T(3)), t3 = uniform<T>(rng, -T(3), T(3));
        ms.push_back(locked(t1, t3, f));
        const Middle mid = near_lock(proper(f), 1e-4L)[static_cast<std::size_t>(n % 2)];
        const long double l1 = static_cast<long double>(t1), l3 = static_cast<long double>(t3);
        const long double c[3] = {std::cos(l1), mid.c, std::cos(l3)};
        const long double s[3] = {std::sin(l1), mid.s, std::sin(l3)};
        ms.push_back(ref_euler_matrix_cs<T>(f.ax, f.seq.intrinsic, false, c, s));
      }
      T worst_mid = 0, worst_dist = 0, worst_outer = 0;
      for (const Mat3<T>& m0 : ms) {
        const Mat3<T> m = passive ? Mat3<T>(m0.transpose()) : m0;
        T d, d_ref;
        const Vec3<T> a = eigrot::detail::extract_euler(m, f.seq, passive, d);
        const Vec3<T> r = eigrot::detail::extract_euler_scalar(m, f.seq, passive, d_ref);
        worst_mid = std::max(worst_mid, std::abs(a[1] - r[1]));
        worst_dist = std::max(worst_dist, std::abs(d - d_ref));
        // outer angles: ill-conditioned like 1 / d near lock (both set the third to 0 at it)
        const T scale = std::max(d_ref, T(1e-4));
        const T outer = std::max(angle_dist(a[0], r[0]), angle_dist(a[2], r[2]));
        worst_outer = std::max(worst_outer, outer * scale);
        CHECK(in_canonical_ranges(a, proper(f)));
        if (d_ref == T(0)) CHECK(a[2] == T(0));
      }
      CHECK(worst_mid <= T(8) * e);
      CHECK(worst_dist <= T(8) * e);
      CHECK(worst_outer <= T(16) * e);
    }
  }
}

TEST_CASE_TEMPLATE("batch::matrix_to_euler, check = false: any finite matrix, tiny to huge, gives "
                   "finite angles, batch = single bit for bit",
                   T, EIGROT_SCALARS) {
  using L = std::numeric_limits<T>;
  Rng rng = make_rng(191);
  const std::vector<T> scales =
      std::is_same_v<T, double>
          ? std::vector<T>{T(1), T(1e-3), T(1e3), T(1e-170), T(1e170), T(1e-300), T(1e300),
                           T(1e-310), L::max() / T(4)}
          : std::vector<T>{T(1), T(1e-3), T(1e3), T(1e-20), T(1e20), T(1e-40), L::max() / T(4)};
  constexpr index_t N = 40;
  for (const Form& f : all_forms()) {
    CAPTURE(f.name);
    for (T scale : scales) {
      CAPTURE(scale);
      std::vector<T> m(9 * N);
      for (auto& x : m) x = scale * uniform<T>(rng, -T(1), T(1));
      // a rotation with one huge or tiny entry, and a scaled rotation
      eigrot::store_mat(eigrot::quat_to_matrix(random_quat<T>(rng)), m.data() + 9 * 3);
      m[9 * 3 + 4] = scale;
      eigrot::store_mat(Mat3<T>(scale * eigrot::quat_to_matrix(random_quat<T>(rng))),
                        m.data() + 9 * 7);
      for (bool passive : {false, true})
        for (index_t n : {N, index_t(5)}) {  // whole blocks, and a short batch
          std::vector<T> out(3 * N);
          BatchStatus gimbal;
          const BatchStatus st = kb::matrix_to_euler(m.data(), out.data(), n, f.seq, passive,
                                                     false, eigrot::gimbal_atol<T>, gimbal);
          CHECK(st.count == 0);
          bool mask[N];
          kb::is_gimbal_lock(m.data(), mask, n, f.seq, passive, eigrot::gimbal_atol<T>);
          index_t n_lock = 0;
          for (index_t i = 0; i < n; ++i) {
            CAPTURE(i);
            const Mat3<T> mi = eigrot::load_mat(m.data() + 9 * i);
            bool lock = false;
            const Vec3<T> one = eigrot::matrix_to_euler(mi, f.seq, passive, &lock);
            CHECK(all_finite(out.data() + 3 * i, 3));
            CHECK(std::memcmp(one.data(), out.data() + 3 * i, 3 * sizeof(T)) == 0);
            CHECK(mask[i] == lock);
            n_lock += lock ? 1 : 0;
          }
          CHECK(gimbal.count == n_lock);
        }
    }
  }
}

TEST_CASE_TEMPLATE("batch::matrix_to_euler: blocks of every length, odd ones too, give the "
                   "angles of one-element calls (the block load's relabelling and its tail)",
                   T, EIGROT_SCALARS) {
  Rng rng = make_rng(211);
  constexpr index_t N = 2 * eigrot::batch::detail::kBlock;
  const std::vector<T> m = rotations<T>(rng, N);
  for (const Form& f : all_forms()) {
    CAPTURE(f.name);
    std::vector<T> one(3 * N);
    for (index_t i = 0; i < N; ++i) {
      BatchStatus g;
      kb::matrix_to_euler(m.data() + 9 * i, one.data() + 3 * i, 1, f.seq, false, true,
                          eigrot::gimbal_atol<T>, g);
    }
    for (index_t n = eigrot::batch::detail::kBlock / 2; n <= N; ++n) {
      CAPTURE(n);
      std::vector<T> out(static_cast<std::size_t>(3 * n), T(-7));
      BatchStatus g;
      kb::matrix_to_euler(m.data(), out.data(), n, f.seq, false, true, eigrot::gimbal_atol<T>, g);
      CHECK(std::memcmp(out.data(), one.data(), out.size() * sizeof(T)) == 0);
    }
  }
}

TEST_CASE_TEMPLATE("batch::matrix_to_euler: a short batch (element by element) and the same "
                   "matrices in a whole block give the same angles and statuses",
                   T, EIGROT_SCALARS) {
  Rng rng = make_rng(197);
  constexpr index_t N = 16;
  for (const Form& f : all_forms()) {
    CAPTURE(f.name);
    std::vector<T> m = rotations<T>(rng, N);
    Mat3<T> refl = Mat3<T>::Identity();
    refl(1, 1) = T(-1);
    eigrot::store_mat(refl, m.data() + 9 * 1);                                // rejected
    eigrot::store_mat(Mat3<T>(Mat3<T>::Constant(T(0.5))), m.data() + 9 * 3);  // rejected
    eigrot::store_mat(locked(T(0.7), T(-0.2), f), m.data() + 9 * 4);          // locked
    m[9 * 5 + 7] = eigrot::nan_v<T>;                                           // NaN
    for (bool check : {true, false}) {
      CAPTURE(check);
      std::vector<T> short_out(3 * 6, T(-7)), long_out(3 * N, T(-7));
      BatchStatus g_short, g_long;
      const BatchStatus s_short = kb::matrix_to_euler(m.data(), short_out.data(), 6, f.seq, false,
                                                      check, eigrot::gimbal_atol<T>, g_short);
      const BatchStatus s_long = kb::matrix_to_euler(m.data(), long_out.data(), N, f.seq, false,
                                                     check, eigrot::gimbal_atol<T>, g_long);
      CHECK(s_short.count == (check ? 2 : 0));
      CHECK(s_long.count == s_short.count);
      CHECK(s_short.first == (check ? 1 : -1));
      CHECK(s_long.first == s_short.first);
      if (check) {  // (unchecked, the reflection can be locked too)
        CHECK(g_short.count == 1);
        CHECK(g_short.first == 4);
      }
      CHECK(g_long.first == g_short.first);
      CHECK(short_out[3 * 4 + 2] == T(0));  // locked: third angle 0
      for (index_t i = 0; i < 6; ++i) {
        CAPTURE(i);
        const bool nan_expected = i == 5 || (check && (i == 1 || i == 3));
        CHECK(all_nan(short_out.data() + 3 * i, 3) == nan_expected);
        if (!nan_expected)
          CHECK(std::memcmp(short_out.data() + 3 * i, long_out.data() + 3 * i, 3 * sizeof(T)) ==
                0);
      }
    }
  }
}
