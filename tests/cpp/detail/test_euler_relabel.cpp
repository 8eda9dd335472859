// Tests of eigrot/detail/euler_relabel.hpp, against products of elementary
// matrices and quaternions written from the definitions (helpers.hpp): the
// relabelling P of each of the 12 axis sequences (a permutation with the
// sequence's first two axes, s = det P) maps the XYZ or XYX matrix of the
// angles s t onto the sequence's matrix, M(p[r], p[c]) = A(r, c); an
// extrinsic sequence is the intrinsic one reversed (intrinsic_form,
// angle_form); euler_plan's index table reads that A from a row-major M
// (from M^T when passive); the closed forms xyz_entries / xyx_entries and
// euler_quat_parts are the products they expand. All 24 forms, active and
// passive, float and double.
#include "eigrot/detail/euler_relabel.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "helpers.hpp"

using namespace eigrot_test;
using eigrot::EulerSequence;
namespace ed = eigrot::detail;

namespace {
/// The 24 forms: axes of the 12 sequences, extrinsic and intrinsic.
struct Form24 {
  int ax[3];
  bool intrinsic;
  EulerSequence seq() const { return EulerSequence{ax[0], ax[1], ax[2], intrinsic}; }
};
std::vector<Form24> forms24() {
  std::vector<Form24> v;
  for (bool intrinsic : {false, true})
    for (const char* s : euler_sequences)
      v.push_back(Form24{{s[0] - 'x', s[1] - 'x', s[2] - 'x'}, intrinsic});
  return v;
}
std::string name(const Form24& f) {
  std::string s;
  for (int a : f.ax) s += static_cast<char>((f.intrinsic ? 'X' : 'x') + a);
  return s;
}

/// The XYZ (Tait-Bryan) or XYX (proper) matrix of the angles t1 t2 t3.
template <class T>
Mat3<T> canonical_matrix(bool proper, T t1, T t2, T t3) {
  return proper ? ed::xyx_matrix(std::cos(t1), std::sin(t1), std::cos(t2), std::sin(t2),
                                 std::cos(t3), std::sin(t3))
                : ed::xyz_matrix(std::cos(t1), std::sin(t1), std::cos(t2), std::sin(t2),
                                 std::cos(t3), std::sin(t3));
}

// Compile-time: the relabelling is constexpr (the kernels build their tables so).
static_assert(ed::relabel(0, 1, 2).s == 1 && !ed::relabel(0, 1, 2).proper);
static_assert(ed::relabel(0, 2, 1).s == -1);  // xzy: an odd permutation
static_assert(ed::relabel(2, 0, 2).proper && ed::relabel(2, 0, 2).p[2] == 1);  // zxz: o = y
static_assert(ed::euler_plan(EulerSequence{0, 1, 2, true}, false).idx[5] == 5);
static_assert(ed::euler_plan(EulerSequence{0, 1, 2, true}, true).idx[5] == 7);  // transposed
}  // namespace

TEST_CASE("relabel: a permutation with the first two axes, s = det P, proper iff a1 == a3") {
  for (const char* s : euler_sequences) {
    const int a1 = s[0] - 'x', a2 = s[1] - 'x', a3 = s[2] - 'x';
    const ed::Relabel r = ed::relabel(a1, a2, a3);
    CAPTURE(s);
    CHECK(r.p[0] == a1);
    CHECK(r.p[1] == a2);
    CHECK(r.proper == (a1 == a3));
    if (!r.proper) CHECK(r.p[2] == a3);
    // P e_r = e_p[r]: a permutation matrix, whose determinant is the sign
    Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
    for (int c = 0; c < 3; ++c) P(r.p[c], c) = 1;
    CHECK((P.transpose() * P).isIdentity(0));
    CHECK(P.determinant() == double(r.s));
  }
}

TEST_CASE_TEMPLATE("R_a1 R_a2 R_a3 (t) = P A(s t) P^T, A the XYZ or XYX product", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(611);
  const T t_tol = tol<T>(16);
  for (const char* s : euler_sequences) {
    const int ax[3] = {s[0] - 'x', s[1] - 'x', s[2] - 'x'};
    const ed::Relabel r = ed::relabel(ax[0], ax[1], ax[2]);
    T worst = 0;
    for (int n = 0; n < 50; ++n) {
      const Vec3<T> t(uniform<T>(rng, -T(3), T(3)), uniform<T>(rng, -T(3), T(3)),
                      uniform<T>(rng, -T(3), T(3)));
      const Mat3<T> m = ref_euler_matrix<T>(t, ax, true, false);
      const T k = T(r.s);
      const Mat3<T> a = canonical_matrix(r.proper, k * t[0], k * t[1], k * t[2]);
      for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col)
          worst = std::max(worst, std::abs(m(r.p[row], r.p[col]) - a(row, col)));
    }
    CAPTURE(s);
    CHECK(worst <= t_tol);
  }
}

TEST_CASE_TEMPLATE("xyz_entries and xyx_entries are the expanded products, row-major", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(612);
  const int xyz[3] = {0, 1, 2}, xyx[3] = {0, 1, 0};
  T worst = 0;
  for (int n = 0; n < 100; ++n) {
    const Vec3<T> t(uniform<T>(rng, -T(4), T(4)), uniform<T>(rng, -T(4), T(4)),
                    uniform<T>(rng, -T(4), T(4)));
    const T c1 = std::cos(t[0]), s1 = std::sin(t[0]), c2 = std::cos(t[1]), s2 = std::sin(t[1]);
    const T c3 = std::cos(t[2]), s3 = std::sin(t[2]);
    T e[9], f[9];
    ed::xyz_entries(c1, s1, c2, s2, c3, s3, e);
    ed::xyx_entries(c1, s1, c2, s2, c3, s3, f);
    const Mat3<T> rz = ref_euler_matrix<T>(t, xyz, true, false);
    const Mat3<T> rx = ref_euler_matrix<T>(t, xyx, true, false);
    for (int k = 0; k < 9; ++k) {
      worst = std::max(worst, std::abs(e[k] - rz(k / 3, k % 3)));
      worst = std::max(worst, std::abs(f[k] - rx(k / 3, k % 3)));
    }
    // the matrix forms hold the same entries
    const Mat3<T> mz = ed::xyz_matrix(c1, s1, c2, s2, c3, s3);
    const Mat3<T> mx = ed::xyx_matrix(c1, s1, c2, s2, c3, s3);
    for (int k = 0; k < 9; ++k) {
      CHECK(mz(k / 3, k % 3) == e[k]);
      CHECK(mx(k / 3, k % 3) == f[k]);
    }
  }
  CHECK(worst <= tol<T>(16));
}

TEST_CASE_TEMPLATE("euler_quat_parts is the Hamilton product q_x q_y q_z (q_x q_y q_x)", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(613);
  const int xyz[3] = {0, 1, 2}, xyx[3] = {0, 1, 0};
  T worst = 0, worst_rot = 0;
  for (bool proper : {false, true}) {
    for (int n = 0; n < 100; ++n) {
      const Vec3<T> t(uniform<T>(rng, -T(4), T(4)), uniform<T>(rng, -T(4), T(4)),
                      uniform<T>(rng, -T(4), T(4)));
      T w, v[3];
      ed::euler_quat_parts(proper, std::cos(t[0] / 2), std::sin(t[0] / 2), std::cos(t[1] / 2),
                           std::sin(t[1] / 2), std::cos(t[2] / 2), std::sin(t[2] / 2), w, v);
      const Quat<T> q(w, v[0], v[1], v[2]);
      // the same product, the same sign
      const Quat<T> want = ref_euler_quat<T>(t, proper ? xyx : xyz, true, false);
      worst = std::max(worst, max_abs_diff(q, want));
      // and its rotation is the matrix of the same angles
      const Mat3<T> m = ref_euler_matrix<T>(t, proper ? xyx : xyz, true, false);
      worst_rot = std::max(worst_rot, max_abs_diff(ref_quat_matrix(q4(q)), m));
    }
  }
  CHECK(worst <= tol<T>(16));
  CHECK(worst_rot <= tol<T>(16));
}

TEST_CASE_TEMPLATE("angle_form: every form's matrix is P A(s t_k1, s t2, s t_k3) P^T", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(614);
  for (const Form24& f : forms24()) {
    const EulerSequence q = f.seq();
    const ed::IntrinsicForm in = ed::intrinsic_form(q);
    // an extrinsic sequence is the intrinsic one with axes (and angles) reversed
    CHECK(in.reversed == !f.intrinsic);
    for (int n = 0; n < 3; ++n) CHECK(in.a[n] == (f.intrinsic ? f.ax[n] : f.ax[2 - n]));
    const ed::AngleForm af = ed::angle_form(q);
    const ed::Relabel r = ed::relabel(in.a[0], in.a[1], in.a[2]);
    CHECK((af.r.p[0] == r.p[0] && af.r.p[1] == r.p[1] && af.r.p[2] == r.p[2]));
    CHECK(af.r.s == r.s);
    T worst = 0;
    for (int n = 0; n < 20; ++n) {
      const Vec3<T> t(uniform<T>(rng, -T(3), T(3)), uniform<T>(rng, -T(3), T(3)),
                      uniform<T>(rng, -T(3), T(3)));
      const Mat3<T> m = ref_euler_matrix<T>(t, f.ax, f.intrinsic, false);
      const T k = T(af.r.s);
      const Mat3<T> a = canonical_matrix(af.r.proper, k * t[af.k1], k * t[1], k * t[af.k3]);
      for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col)
          worst = std::max(worst, std::abs(m(af.r.p[row], af.r.p[col]) - a(row, col)));
    }
    CAPTURE(name(f));
    CHECK(worst <= tol<T>(16));
  }
}

TEST_CASE_TEMPLATE("euler_plan reads A from a row-major M (passive: from M^T)", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(615);
  for (const Form24& f : forms24()) {
    for (bool passive : {false, true}) {
      const ed::EulerPlan pl = ed::euler_plan(f.seq(), passive);
      const ed::AngleForm af = ed::angle_form(f.seq());
      CHECK(pl.s == af.r.s);
      CHECK(pl.proper == (f.ax[0] == f.ax[2]));
      // the sequence's third angle is the intrinsic form's first when reversed
      CHECK(pl.zero_first == !f.intrinsic);
      // idx is a permutation of 0..8
      int seen[9] = {};
      for (int c : pl.idx) ++seen[c];
      for (int c : seen) CHECK(c == 1);
      T worst = 0;
      for (int n = 0; n < 20; ++n) {
        const Vec3<T> t(uniform<T>(rng, -T(3), T(3)), uniform<T>(rng, -T(3), T(3)),
                        uniform<T>(rng, -T(3), T(3)));
        const Mat3<T> m = ref_euler_matrix<T>(t, f.ax, f.intrinsic, passive);
        T rm[9];
        for (int k = 0; k < 9; ++k) rm[k] = m(k / 3, k % 3);  // row-major
        const T k = T(pl.s);
        const T t1 = pl.zero_first ? t[2] : t[0], t3 = pl.zero_first ? t[0] : t[2];
        const Mat3<T> a = canonical_matrix(pl.proper, k * t1, k * t[1], k * t3);
        for (int e = 0; e < 9; ++e)
          worst = std::max(worst, std::abs(rm[pl.idx[e]] - a(e / 3, e % 3)));
      }
      CAPTURE(name(f));
      CAPTURE(passive);
      CHECK(worst <= tol<T>(16));
    }
  }
}
