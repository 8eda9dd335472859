// Tests of eigrot/batch.hpp: the batch kernels over contiguous arrays that the
// bindings call. Each kernel equals the single-rotation function element by
// element; steps of 0 broadcast one element; outputs may alias inputs of the
// same element size; violated preconditions give NaN and are reported in
// BatchStatus (count and first index); n = 0 writes nothing. Float and double.
#include "eigrot/batch.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <vector>

#include "helpers.hpp"

using namespace eigrot_test;
using eigrot::BatchStatus;
using eigrot::index_t;
namespace kb = eigrot::batch;

namespace {
constexpr index_t N = 37;

template <class T>
std::vector<T> buffer(index_t n, int k, T fill = T(-7)) {
  return std::vector<T>(static_cast<std::size_t>(n * k), fill);
}
template <class T>
std::vector<T> random_quats(Rng& rng, index_t n, bool scale = false) {
  std::vector<T> v = buffer<T>(n, 4);
  for (index_t i = 0; i < n; ++i) {
    Quat<T> q = random_quat<T>(rng);
    if (scale) q.coeffs() *= uniform<T>(rng, T(0.5), T(2));
    eigrot::store_quat(q, v.data() + 4 * i);
  }
  return v;
}
template <class T>
std::vector<T> random_vecs(Rng& rng, index_t n, T scale = T(1)) {
  std::vector<T> v = buffer<T>(n, 3);
  for (index_t i = 0; i < n; ++i)
    eigrot::store_vec<T>(scale * random_unit<T>(rng), v.data() + 3 * i);
  return v;
}
template <class T>
std::vector<T> random_matrices(Rng& rng, index_t n) {
  std::vector<T> v = buffer<T>(n, 9);
  for (index_t i = 0; i < n; ++i)
    eigrot::store_mat(eigrot::quat_to_matrix(random_quat<T>(rng)), v.data() + 9 * i);
  return v;
}
template <class T>
std::vector<T> random_angles(Rng& rng, index_t n) {
  std::vector<T> v = buffer<T>(n, 1);
  for (auto& a : v) a = uniform<T>(rng, -T(4), T(4));
  return v;
}
template <class T>
bool all_nan(const T* p, int k) {
  for (int i = 0; i < k; ++i)
    if (!std::isnan(p[i])) return false;
  return true;
}
template <class T>
bool equal(const T* a, const T* b, int k) {
  for (int i = 0; i < k; ++i)
    if (!(a[i] == b[i])) return false;
  return true;
}
template <class T>
T& at(std::vector<T>& v, index_t i) {
  return v[static_cast<std::size_t>(i)];
}
template <class T>
const T& at(const std::vector<T>& v, index_t i) {
  return v[static_cast<std::size_t>(i)];
}
}  // namespace

// ---------------------------------------------------------------------------
// BatchStatus

TEST_CASE("BatchStatus counts, keeps the first index, merges with an offset") {
  BatchStatus st;
  CHECK_FALSE(bool(st));
  CHECK(st.count == 0);
  CHECK(st.first == -1);
  st.flag(4);
  st.flag(2);
  CHECK(bool(st));
  CHECK(st.count == 2);
  CHECK(st.first == 4);  // the first flagged, in order of processing
  BatchStatus a;
  a.merge(BatchStatus{}, 100);
  CHECK(a.count == 0);
  a.merge(st, 100);
  CHECK(a.count == 2);
  CHECK(a.first == 104);
  BatchStatus b;
  b.flag(1);
  a.merge(b, 200);
  CHECK(a.count == 3);
  CHECK(a.first == 104);
}

// ---------------------------------------------------------------------------
// Quaternion algebra

TEST_CASE_TEMPLATE("quat_multiply: full batch, broadcast either side, in place", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(101);
  const std::vector<T> p = random_quats<T>(rng, N), q = random_quats<T>(rng, N);
  std::vector<T> out = buffer<T>(N, 4);
  kb::quat_multiply(p.data(), 4, q.data(), 4, out.data(), N);
  for (index_t i = 0; i < N; ++i) {
    T want[4];
    eigrot::store_quat(eigrot::quat_multiply(eigrot::load_quat(p.data() + 4 * i),
                                             eigrot::load_quat(q.data() + 4 * i)),
                       want);
    CHECK(equal(out.data() + 4 * i, want, 4));
  }
  // step 0: one p times every q, every p times one q
  std::vector<T> b1 = buffer<T>(N, 4), b2 = buffer<T>(N, 4);
  kb::quat_multiply(p.data(), 0, q.data(), 4, b1.data(), N);
  kb::quat_multiply(p.data(), 4, q.data(), 0, b2.data(), N);
  const Quat<T> p0 = eigrot::load_quat(p.data()), q0 = eigrot::load_quat(q.data());
  for (index_t i = 0; i < N; ++i) {
    T w1[4], w2[4];
    eigrot::store_quat(eigrot::quat_multiply(p0, eigrot::load_quat(q.data() + 4 * i)), w1);
    eigrot::store_quat(eigrot::quat_multiply(eigrot::load_quat(p.data() + 4 * i), q0), w2);
    CHECK(equal(b1.data() + 4 * i, w1, 4));
    CHECK(equal(b2.data() + 4 * i, w2, 4));
  }
  // in place: out is p, and out is q
  std::vector<T> ip = p, iq = q;
  kb::quat_multiply(ip.data(), 4, q.data(), 4, ip.data(), N);
  kb::quat_multiply(p.data(), 4, iq.data(), 4, iq.data(), N);
  CHECK(ip == out);
  CHECK(iq == out);
  // both the same array: q q
  std::vector<T> sq = q, want_sq = buffer<T>(N, 4);
  kb::quat_multiply(q.data(), 4, q.data(), 4, want_sq.data(), N);
  kb::quat_multiply(sq.data(), 4, sq.data(), 4, sq.data(), N);
  CHECK(sq == want_sq);
}

TEST_CASE_TEMPLATE("quat_conjugate, quat_norm, quat_dot, layout swaps", T, EIGROT_SCALARS) {
  Rng rng = make_rng(103);
  const std::vector<T> p = random_quats<T>(rng, N, true), q = random_quats<T>(rng, N, true);
  std::vector<T> c = buffer<T>(N, 4), nrm = buffer<T>(N, 1), dot = buffer<T>(N, 1),
                 dot0 = buffer<T>(N, 1);
  kb::quat_conjugate(p.data(), c.data(), N);
  kb::quat_norm(p.data(), nrm.data(), N);
  kb::quat_dot(p.data(), 4, q.data(), 4, dot.data(), N);
  kb::quat_dot(p.data(), 4, q.data(), 0, dot0.data(), N);
  const Quat<T> q0 = eigrot::load_quat(q.data());
  for (index_t i = 0; i < N; ++i) {
    const Quat<T> a = eigrot::load_quat(p.data() + 4 * i), b = eigrot::load_quat(q.data() + 4 * i);
    T want[4];
    eigrot::store_quat(eigrot::quat_conjugate(a), want);
    CHECK(equal(c.data() + 4 * i, want, 4));
    CHECK(at(nrm, i) == eigrot::quat_norm(a));
    CHECK(at(dot, i) == eigrot::quat_dot(a, b));
    CHECK(at(dot0, i) == eigrot::quat_dot(a, q0));
  }
  std::vector<T> ic = p;
  kb::quat_conjugate(ic.data(), ic.data(), N);
  CHECK(ic == c);

  std::vector<T> x = buffer<T>(N, 4), back = buffer<T>(N, 4);
  kb::wxyz_to_xyzw(p.data(), x.data(), N);
  kb::xyzw_to_wxyz(x.data(), back.data(), N);
  CHECK(back == p);
  for (index_t i = 0; i < N; ++i) {
    const Quat<T> a = eigrot::load_quat(p.data() + 4 * i);
    for (int k = 0; k < 4; ++k) CHECK(at(x, 4 * i + k) == a.coeffs()[k]);
  }
  std::vector<T> inplace = p;
  kb::wxyz_to_xyzw(inplace.data(), inplace.data(), N);
  CHECK(inplace == x);
  kb::xyzw_to_wxyz(inplace.data(), inplace.data(), N);
  CHECK(inplace == p);
}

TEST_CASE_TEMPLATE("quat_inverse and quat_normalize: in place, zero quaternions reported", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(107);
  std::vector<T> q = random_quats<T>(rng, N, true);
  for (index_t z : {index_t(5), index_t(2), index_t(30)})
    for (int k = 0; k < 4; ++k) at(q, 4 * z + k) = T(0);
  at(q, 4 * 30 + 2) = T(-0.0);  // -0 is zero too
  std::vector<T> inv = buffer<T>(N, 4), nor = buffer<T>(N, 4);
  const BatchStatus si = kb::quat_inverse(q.data(), inv.data(), N);
  const BatchStatus sn = kb::quat_normalize(q.data(), nor.data(), N);
  for (const BatchStatus& st : {si, sn}) {
    CHECK(st.count == 3);
    CHECK(st.first == 2);
  }
  for (index_t i = 0; i < N; ++i) {
    const bool zero = i == 2 || i == 5 || i == 30;
    if (zero) {
      CHECK(all_nan(inv.data() + 4 * i, 4));
      CHECK(all_nan(nor.data() + 4 * i, 4));
      continue;
    }
    const Quat<T> a = eigrot::load_quat(q.data() + 4 * i);
    T w1[4], w2[4];
    eigrot::store_quat(eigrot::quat_inverse(a), w1);
    eigrot::store_quat(eigrot::quat_normalize(a), w2);
    CHECK(equal(inv.data() + 4 * i, w1, 4));
    CHECK(equal(nor.data() + 4 * i, w2, 4));
  }
  std::vector<T> ip = q;
  CHECK(kb::quat_inverse(ip.data(), ip.data(), N).count == 3);
  for (index_t i = 0; i < 4 * N; ++i)
    CHECK((at(ip, i) == at(inv, i) || (std::isnan(at(ip, i)) && std::isnan(at(inv, i)))));
}

TEST_CASE_TEMPLATE("quat_rotate: broadcast q or v, in place on v, zero q reported", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(109);
  std::vector<T> q = random_quats<T>(rng, N, true);
  const std::vector<T> v = random_vecs<T>(rng, N, T(2));
  std::vector<T> out = buffer<T>(N, 3), oq = buffer<T>(N, 3), ov = buffer<T>(N, 3);
  CHECK_FALSE(kb::quat_rotate(q.data(), 4, v.data(), 3, out.data(), N));
  CHECK_FALSE(kb::quat_rotate(q.data(), 0, v.data(), 3, oq.data(), N));
  CHECK_FALSE(kb::quat_rotate(q.data(), 4, v.data(), 0, ov.data(), N));
  const Quat<T> q0 = eigrot::load_quat(q.data());
  const Vec3<T> v0 = eigrot::load_vec(v.data());
  for (index_t i = 0; i < N; ++i) {
    const Quat<T> a = eigrot::load_quat(q.data() + 4 * i);
    const Vec3<T> b = eigrot::load_vec(v.data() + 3 * i);
    T w[3], wq[3], wv[3];
    eigrot::store_vec(eigrot::quat_rotate(a, b), w);
    eigrot::store_vec(eigrot::quat_rotate(q0, b), wq);
    eigrot::store_vec(eigrot::quat_rotate(a, v0), wv);
    CHECK(equal(out.data() + 3 * i, w, 3));
    CHECK(equal(oq.data() + 3 * i, wq, 3));
    CHECK(equal(ov.data() + 3 * i, wv, 3));
  }
  std::vector<T> iv = v;
  kb::quat_rotate(q.data(), 4, iv.data(), 3, iv.data(), N);
  CHECK(iv == out);
  // zero quaternions at 7 and 3 (broadcast of a zero q flags every element)
  for (int k = 0; k < 4; ++k) at(q, 4 * 7 + k) = at(q, 4 * 3 + k) = T(0);
  const BatchStatus st = kb::quat_rotate(q.data(), 4, v.data(), 3, out.data(), N);
  CHECK(st.count == 2);
  CHECK(st.first == 3);
  CHECK(all_nan(out.data() + 3 * 3, 3));
  CHECK(all_nan(out.data() + 3 * 7, 3));
  CHECK_FALSE(std::isnan(at(out, 3 * 4)));
  const BatchStatus all = kb::quat_rotate(q.data() + 4 * 3, 0, v.data(), 3, out.data(), N);
  CHECK(all.count == N);
  CHECK(all.first == 0);
}

// ---------------------------------------------------------------------------
// Quaternion <-> matrix

TEST_CASE_TEMPLATE("quat_to_matrix and matrix_to_quat batches: zero q and non-rotations reported",
                   T, EIGROT_SCALARS) {
  Rng rng = make_rng(113);
  std::vector<T> q = random_quats<T>(rng, N, true);
  for (int k = 0; k < 4; ++k) at(q, 4 * 11 + k) = T(0);
  std::vector<T> m = buffer<T>(N, 9);
  const BatchStatus st = kb::quat_to_matrix(q.data(), m.data(), N);
  CHECK(st.count == 1);
  CHECK(st.first == 11);
  CHECK(all_nan(m.data() + 9 * 11, 9));
  for (index_t i = 0; i < N; ++i) {
    if (i == 11) continue;
    T w[9];
    eigrot::store_mat(eigrot::quat_to_matrix(eigrot::load_quat(q.data() + 4 * i)), w);
    CHECK(equal(m.data() + 9 * i, w, 9));
  }
  // back: the NaN matrix passes the check (NaN in, NaN out) and is not counted
  std::vector<T> back = buffer<T>(N, 4);
  CHECK(kb::matrix_to_quat(m.data(), back.data(), N).count == 0);
  CHECK(all_nan(back.data() + 4 * 11, 4));
  for (index_t i = 0; i < N; ++i) {
    if (i == 11) continue;
    T w[4];
    eigrot::store_quat(eigrot::matrix_to_quat(eigrot::load_mat(m.data() + 9 * i)), w);
    CHECK(equal(back.data() + 4 * i, w, 4));
    const Quat<T> a = eigrot::quat_normalize(eigrot::load_quat(q.data() + 4 * i));
    CHECK(rotation_diff(eigrot::load_quat(back.data() + 4 * i), a) <= tol<T>(16));
  }
  // a reflection at 4 and a scaled matrix at 9: reported with check, converted without
  for (int k = 0; k < 9; ++k) at(m, 9 * 4 + k) = -at(m, 9 * 4 + k);
  for (int k = 0; k < 9; ++k) at(m, 9 * 9 + k) *= T(1.5);
  const BatchStatus bad = kb::matrix_to_quat(m.data(), back.data(), N);
  CHECK(bad.count == 2);
  CHECK(bad.first == 4);
  CHECK(all_nan(back.data() + 4 * 4, 4));
  CHECK(all_nan(back.data() + 4 * 9, 4));
  const BatchStatus nocheck = kb::matrix_to_quat(m.data(), back.data(), N, false);
  CHECK(nocheck.count == 0);
  CHECK_FALSE(std::isnan(at(back, 4 * 4)));
  CHECK_FALSE(std::isnan(at(back, 4 * 9)));
}

// ---------------------------------------------------------------------------
// Axis-angle and rotation vectors

TEST_CASE_TEMPLATE("axis_angle_to_matrix / _quat: broadcast axis or angle, zero axis", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(127);
  std::vector<T> axis = random_vecs<T>(rng, N, T(3));
  std::vector<T> angle = random_angles<T>(rng, N);
  // zero axis with angle 0 is the identity; with a non-zero angle an error
  for (index_t z : {index_t(6), index_t(8), index_t(20)})
    for (int k = 0; k < 3; ++k) at(axis, 3 * z + k) = T(0);
  at(angle, 6) = T(0);
  std::vector<T> m = buffer<T>(N, 9), q = buffer<T>(N, 4);
  const BatchStatus sm = kb::axis_angle_to_matrix(axis.data(), 3, angle.data(), 1, m.data(), N);
  const BatchStatus sq = kb::axis_angle_to_quat(axis.data(), 3, angle.data(), 1, q.data(), N);
  for (const BatchStatus& st : {sm, sq}) {
    CHECK(st.count == 2);
    CHECK(st.first == 8);
  }
  CHECK(eigrot::load_mat(m.data() + 9 * 6) == Mat3<T>::Identity());
  CHECK(max_abs_diff(eigrot::load_quat(q.data() + 4 * 6), Quat<T>::Identity()) == T(0));
  CHECK(all_nan(m.data() + 9 * 8, 9));
  CHECK(all_nan(m.data() + 9 * 20, 9));
  CHECK(all_nan(q.data() + 4 * 8, 4));
  CHECK(all_nan(q.data() + 4 * 20, 4));
  for (index_t i = 0; i < N; ++i) {
    if (i == 6 || i == 8 || i == 20) continue;
    const Vec3<T> u = eigrot::load_vec(axis.data() + 3 * i);
    T wm[9], wq[4];
    eigrot::store_mat(eigrot::axis_angle_to_matrix(u, at(angle, i)), wm);
    eigrot::store_quat(eigrot::axis_angle_to_quat(u, at(angle, i)), wq);
    CHECK(equal(m.data() + 9 * i, wm, 9));
    CHECK(equal(q.data() + 4 * i, wq, 4));
  }
  // one axis, many angles; many axes, one angle
  std::vector<T> m1 = buffer<T>(N, 9), q2 = buffer<T>(N, 4);
  CHECK_FALSE(kb::axis_angle_to_matrix(axis.data(), 0, angle.data(), 1, m1.data(), N));
  const T one_angle = T(0.75);
  CHECK(kb::axis_angle_to_quat(axis.data(), 3, &one_angle, 0, q2.data(), N).count == 3);
  const Vec3<T> u0 = eigrot::load_vec(axis.data());
  for (index_t i = 0; i < N; ++i) {
    T wm[9];
    eigrot::store_mat(eigrot::axis_angle_to_matrix(u0, at(angle, i)), wm);
    CHECK(equal(m1.data() + 9 * i, wm, 9));
    if (i == 6 || i == 8 || i == 20) {
      CHECK(all_nan(q2.data() + 4 * i, 4));
      continue;
    }
    T wq[4];
    eigrot::store_quat(eigrot::axis_angle_to_quat(eigrot::load_vec(axis.data() + 3 * i), one_angle),
                       wq);
    CHECK(equal(q2.data() + 4 * i, wq, 4));
  }
}

TEST_CASE_TEMPLATE("matrix_to_axis_angle, quat_to_axis_angle: values and status", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(131);
  std::vector<T> m = random_matrices<T>(rng, N);
  std::vector<T> q = random_quats<T>(rng, N, true);
  eigrot::store_mat(Mat3<T>::Identity().eval(), m.data() + 9 * 1);
  for (int k = 0; k < 9; ++k) at(m, 9 * 12 + k) *= T(-1);  // reflection
  for (int k = 0; k < 4; ++k) at(q, 4 * 13 + k) = T(0);
  std::vector<T> ax = buffer<T>(N, 3), an = buffer<T>(N, 1);
  const BatchStatus sm = kb::matrix_to_axis_angle(m.data(), ax.data(), an.data(), N);
  CHECK(sm.count == 1);
  CHECK(sm.first == 12);
  CHECK(all_nan(ax.data() + 3 * 12, 3));
  CHECK(std::isnan(at(an, 12)));
  CHECK(at(an, 1) == T(0));
  CHECK(eigrot::load_vec(ax.data() + 3) == Vec3<T>::UnitX());
  for (index_t i = 0; i < N; ++i) {
    if (i == 12) continue;
    Vec3<T> u;
    T t;
    eigrot::matrix_to_axis_angle(eigrot::load_mat(m.data() + 9 * i), u, t);
    CHECK(eigrot::load_vec(ax.data() + 3 * i) == u);
    CHECK(at(an, i) == t);
  }
  CHECK(kb::matrix_to_axis_angle(m.data(), ax.data(), an.data(), N, false).count == 0);
  CHECK_FALSE(std::isnan(at(an, 12)));

  const BatchStatus sq = kb::quat_to_axis_angle(q.data(), ax.data(), an.data(), N);
  CHECK(sq.count == 1);
  CHECK(sq.first == 13);
  CHECK(all_nan(ax.data() + 3 * 13, 3));
  CHECK(std::isnan(at(an, 13)));
  for (index_t i = 0; i < N; ++i) {
    if (i == 13) continue;
    Vec3<T> u;
    T t;
    eigrot::quat_to_axis_angle(eigrot::load_quat(q.data() + 4 * i), u, t);
    CHECK(eigrot::load_vec(ax.data() + 3 * i) == u);
    CHECK(at(an, i) == t);
  }
}

TEST_CASE_TEMPLATE("rotation-vector batches: values, zero vector, in place, status", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(137);
  std::vector<T> r = random_vecs<T>(rng, N, T(2.5));
  for (int k = 0; k < 3; ++k) at(r, 3 * 0 + k) = T(0);
  std::vector<T> m = buffer<T>(N, 9), q = buffer<T>(N, 4);
  kb::rotvec_to_matrix(r.data(), m.data(), N);
  kb::rotvec_to_quat(r.data(), q.data(), N);
  CHECK(eigrot::load_mat(m.data()) == Mat3<T>::Identity());
  for (index_t i = 0; i < N; ++i) {
    const Vec3<T> v = eigrot::load_vec(r.data() + 3 * i);
    T wm[9], wq[4];
    eigrot::store_mat(eigrot::rotvec_to_matrix(v), wm);
    eigrot::store_quat(eigrot::rotvec_to_quat(v), wq);
    CHECK(equal(m.data() + 9 * i, wm, 9));
    CHECK(equal(q.data() + 4 * i, wq, 4));
  }
  std::vector<T> r1 = buffer<T>(N, 3), r2 = buffer<T>(N, 3);
  CHECK_FALSE(kb::matrix_to_rotvec(m.data(), r1.data(), N));
  CHECK_FALSE(kb::quat_to_rotvec(q.data(), r2.data(), N));
  for (int k = 0; k < 3; ++k) {
    CHECK(at(r1, k) == T(0));
    CHECK(at(r2, k) == T(0));
  }
  for (index_t i = 0; i < 3 * N; ++i) {
    CHECK(std::abs(at(r1, i) - at(r, i)) <= tol<T>(64));
    CHECK(std::abs(at(r2, i) - at(r, i)) <= tol<T>(64));
  }
  // a zero quaternion and a scaled matrix are reported
  for (int k = 0; k < 4; ++k) at(q, 4 * 9 + k) = T(0);
  const BatchStatus st = kb::quat_to_rotvec(q.data(), r2.data(), N);
  CHECK(st.count == 1);
  CHECK(st.first == 9);
  CHECK(all_nan(r2.data() + 3 * 9, 3));
  for (int k = 0; k < 9; ++k) at(m, 9 * 10 + k) *= T(2);
  const BatchStatus sm = kb::matrix_to_rotvec(m.data(), r1.data(), N);
  CHECK(sm.count == 1);
  CHECK(sm.first == 10);
  CHECK(all_nan(r1.data() + 3 * 10, 3));
}

// ---------------------------------------------------------------------------
// Matrices

TEST_CASE_TEMPLATE("elementary_matrix, is_rotation_matrix, orthonormalize batches", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(139);
  const std::vector<T> angle = random_angles<T>(rng, N);
  for (bool passive : {false, true}) {
    for (int a = 0; a < 3; ++a) {
      const auto ax = static_cast<eigrot::Axis>(a);
      std::vector<T> m = buffer<T>(N, 9);
      kb::elementary_matrix(ax, angle.data(), m.data(), N, passive);
      for (index_t i = 0; i < N; ++i)
        CHECK(eigrot::load_mat(m.data() + 9 * i) ==
              eigrot::elementary_matrix(ax, at(angle, i), passive));
    }
  }
  std::vector<T> m = random_matrices<T>(rng, N);
  for (int k = 0; k < 9; ++k) at(m, 9 * 2 + k) *= T(-1);
  at(m, 9 * 3 + 4) = eigrot::nan_v<T>;
  bool ok[N];
  kb::is_rotation_matrix(m.data(), ok, N, tol<T>(16));
  for (index_t i = 0; i < N; ++i) CHECK(ok[i] == (i != 2 && i != 3));

  std::vector<T> noisy = m;
  for (auto& x : noisy) x += uniform<T>(rng, T(-1e-3), T(1e-3));
  std::vector<T> o = buffer<T>(N, 9);
  kb::orthonormalize(noisy.data(), o.data(), N);
  for (index_t i = 0; i < N; ++i) {
    const Mat3<T> oi = eigrot::load_mat(o.data() + 9 * i);
    if (i == 3) {
      CHECK(oi.array().isNaN().all());
      continue;
    }
    CHECK(oi == eigrot::orthonormalize(eigrot::load_mat(noisy.data() + 9 * i)));
    CHECK(eigrot::rotation_deviation(oi) <= tol<T>(16));
  }
  kb::orthonormalize(noisy.data(), noisy.data(), N);  // in place
  for (index_t i = 0; i < 9 * N; ++i)
    CHECK((at(noisy, i) == at(o, i) || (std::isnan(at(noisy, i)) && std::isnan(at(o, i)))));
}

// ---------------------------------------------------------------------------
// Empty batches

TEST_CASE_TEMPLATE("n = 0 writes nothing and reports nothing", T, EIGROT_SCALARS) {
  const T in[9] = {};  // zeros: would be flagged
  T out[9] = {T(5), T(5), T(5), T(5), T(5), T(5), T(5), T(5), T(5)};
  T out2[3] = {T(5), T(5), T(5)};
  CHECK(kb::quat_inverse(in, out, 0).count == 0);
  CHECK(kb::quat_normalize(in, out, 0).count == 0);
  CHECK(kb::quat_rotate(in, 4, in, 3, out, 0).count == 0);
  CHECK(kb::quat_to_matrix(in, out, 0).count == 0);
  CHECK(kb::matrix_to_quat(in, out, 0).count == 0);
  CHECK(kb::axis_angle_to_matrix(in, 3, in + 3, 1, out, 0).count == 0);
  CHECK(kb::matrix_to_axis_angle(in, out, out2, 0).count == 0);
  CHECK(kb::quat_to_rotvec(in, out, 0).count == 0);
  kb::quat_multiply(in, 4, in, 4, out, 0);
  kb::rotvec_to_matrix(in, out, 0);
  kb::orthonormalize(in, out, 0);
  for (T v : out) CHECK(v == T(5));
  for (T v : out2) CHECK(v == T(5));
}
