// Tests of eigrot/batch/quaternion.hpp: the quaternion batch kernels equal the
// single-rotation functions element by element; steps of 0 broadcast one
// element; outputs may alias inputs of the same element size; zero
// quaternions and non-rotations give NaN and are reported in BatchStatus
// (count and first index). Float and double.
#include "eigrot/batch/quaternion.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include "batch/batch_helpers.hpp"
#include "helpers.hpp"

using namespace eigrot_test;
using namespace eigrot_test::batch_test;
using eigrot::BatchStatus;
using eigrot::index_t;
namespace kb = eigrot::batch;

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
// Short batches (n < kBlock / 2) run element by element: the same bits and
// statuses as the same elements inside a long (blocked) batch.

namespace {
template <class T>
bool same_prefix(const std::vector<T>& a, const std::vector<T>& b, std::size_t k) {
  return std::memcmp(a.data(), b.data(), k * sizeof(T)) == 0;
}
}  // namespace

TEST_CASE_TEMPLATE("quat_rotate / quat_to_matrix / matrix_to_quat: short batches equal long ones",
                   T, EIGROT_SCALARS) {
  Rng rng = make_rng(211);
  std::vector<T> q = random_quats<T>(rng, N, true), v = random_vecs<T>(rng, N, T(3));
  std::vector<T> m = random_matrices<T>(rng, N);
  // the odd elements among the first few: a zero quaternion, a huge and a tiny
  // one (rescaled), NaN; a matrix that is no rotation
  for (std::size_t k = 0; k < 4; ++k) q[4 * 1 + k] = T(0);
  for (std::size_t k = 0; k < 4; ++k) q[4 * 2 + k] *= std::numeric_limits<T>::max() / T(4);
  for (std::size_t k = 0; k < 4; ++k) q[4 * 3 + k] *= std::numeric_limits<T>::min();
  q[4 * 4 + 2] = std::numeric_limits<T>::quiet_NaN();
  for (std::size_t k = 0; k < 9; ++k) m[9 * 2 + k] *= T(2);
  // matrices off a rotation by more than rounding but accepted (the nearest
  // rotation path, eigrot::detail::needs_nearest_rotation): ~1e-5 in every
  // entry, and in one entry only
  for (std::size_t k = 0; k < 9; ++k) m[9 * 3 + k] += T(1e-5) * T(int(k % 3) - 1);
  m[9 * 5 + 4] += T(3e-5);
  for (std::size_t i : {std::size_t(3), std::size_t(5)}) {
    T e[9];
    for (std::size_t k = 0; k < 9; ++k) e[k] = m[9 * i + k];
    REQUIRE(eigrot::detail::needs_nearest_rotation(e));
  }
  const index_t short_n = eigrot::batch::detail::kBlock / 2 - 1;
  for (index_t n = 1; n <= short_n; ++n) {
    const auto un = static_cast<std::size_t>(n);
    std::vector<T> rs = buffer<T>(n, 3), rl = buffer<T>(N, 3);
    const BatchStatus a = kb::quat_rotate(q.data(), 4, v.data(), 3, rs.data(), n);
    const BatchStatus b = kb::quat_rotate(q.data(), 4, v.data(), 3, rl.data(), N);
    CHECK(same_prefix(rs, rl, 3 * un));
    CHECK(a.count == (n > 1 ? 1 : 0));
    CHECK(a.first == (n > 1 ? 1 : -1));
    CHECK(b.first == 1);
    // broadcast quaternion (step 0)
    std::vector<T> bs = buffer<T>(n, 3), bl = buffer<T>(N, 3);
    kb::quat_rotate(q.data(), 0, v.data(), 3, bs.data(), n);
    kb::quat_rotate(q.data(), 0, v.data(), 3, bl.data(), N);
    CHECK(same_prefix(bs, bl, 3 * un));

    std::vector<T> ms = buffer<T>(n, 9), ml = buffer<T>(N, 9);
    const BatchStatus c = kb::quat_to_matrix(q.data(), ms.data(), n);
    kb::quat_to_matrix(q.data(), ml.data(), N);
    CHECK(same_prefix(ms, ml, 9 * un));
    CHECK(c.count == (n > 1 ? 1 : 0));

    for (bool check : {true, false}) {
      std::vector<T> qs = buffer<T>(n, 4), ql = buffer<T>(N, 4);
      const BatchStatus d = kb::matrix_to_quat(m.data(), qs.data(), n, check);
      const BatchStatus e = kb::matrix_to_quat(m.data(), ql.data(), N, check);
      CHECK(same_prefix(qs, ql, 4 * un));
      CHECK(d.count == (check && n > 2 ? 1 : 0));
      CHECK(d.first == (check && n > 2 ? 2 : -1));
      CHECK(e.count == (check ? 1 : 0));
    }
  }
}
