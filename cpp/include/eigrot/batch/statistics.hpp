// eigrot/batch/statistics.hpp - batch kernels of the rotation statistics
// (eigrot/statistics.hpp): the accumulate steps of the quaternion mean and of
// align_vectors over groups of m elements, their finish steps, the rssd pass
// of align_vectors and uniform random quaternions.
//
// Layout: `groups` groups stored back to back, each of m elements (a
// quaternion: 4 scalars, a vector: 3, a weight: 1); an input's step is the
// distance in scalars between consecutive groups (m times the element size,
// or 0 to broadcast one group over all). Weights may be nullptr (all 1).
// The sums come out packed, kQuatMeanSums / kAlignSums per group, in the
// input's scalar type; they are accumulated in double and add up over
// disjoint sets (a tree reduction sums the packed arrays, then finishes).
//
// Speed: the accumulate kernels work on blocks of kStatBlock elements held as
// structure of arrays in double, with kStatBlock independent partial sums
// per entry, in loops the compiler vectorises; the rare elements whose
// squared norm is not safe to use as it is (tiny, huge, zero, inf, NaN) are
// masked out of the block and redone one by one with the single-element
// code (QuatMeanSums::add). Summing in lanes changes the order of the
// additions, so batch sums equal the single-element sums to rounding, not
// bit for bit.
#pragma once

// Marks the batch layer (tests/cpp/CMakeLists.txt: no single-rotation header
// may pull it in).
#define EIGROT_BATCH_LAYER 1

#include <cmath>
#include <cstddef>
#include <limits>

#include "../statistics.hpp"
#include "../types.hpp"

namespace eigrot::batch {

/// Elements per block (and partial sums per entry) of the accumulate kernels.
inline constexpr index_t kStatBlock = 16;

namespace detail {
/// Squared norms of double quaternions for which q q^T / |q|^2 is safe as
/// written (float input, computed in double, is always inside).
inline constexpr double kMeanLow = 0x1p-900;
inline constexpr double kMeanHigh = 0x1p900;

/// Add one full block of L quaternions at q (weights w, or all 1 without
/// HasW) to the partial sums acc (10 x L) and the negative-weight counts.
/// Returns whether some element's squared norm is outside [kMeanLow,
/// kMeanHigh] (those are masked out here, to be redone one by one).
template <bool HasW, class T, std::size_t L>
inline bool quat_mean_block(const T* q, const T* w, double (&acc)[10][L],
                           double (&neg)[L]) noexcept {
  double qw[L], qx[L], qy[L], qz[L], wt[L];
  for (std::size_t j = 0; j < L; ++j) {
    qw[j] = double(q[4 * j]), qx[j] = double(q[4 * j + 1]);
    qy[j] = double(q[4 * j + 2]), qz[j] = double(q[4 * j + 3]);
    wt[j] = HasW ? double(w[j]) : 1.0;
  }
  double n2s[L], f[L];
  for (std::size_t j = 0; j < L; ++j) {  // mask out the elements with unsafe |q|^2
    const double n2 = (qw[j] * qw[j] + qx[j] * qx[j]) + (qy[j] * qy[j] + qz[j] * qz[j]);
    const bool ok = (n2 >= kMeanLow) & (n2 <= kMeanHigh);  // not &&: no branch
    n2s[j] = n2;
    const double r = wt[j] / n2;  // computed for all lanes, then selected
    f[j] = ok ? r : 0.0;
    qw[j] = ok ? qw[j] : 0.0, qx[j] = ok ? qx[j] : 0.0;
    qy[j] = ok ? qy[j] : 0.0, qz[j] = ok ? qz[j] : 0.0;
  }
  for (std::size_t j = 0; j < L; ++j) {
    const double a = qw[j], b = qx[j], c = qy[j], d = qz[j];
    const double fa = f[j] * a, fb = f[j] * b, fc = f[j] * c, fd = f[j] * d;
    acc[0][j] += fa * a, acc[1][j] += fa * b, acc[2][j] += fa * c, acc[3][j] += fa * d;
    acc[4][j] += fb * b, acc[5][j] += fb * c, acc[6][j] += fb * d;
    acc[7][j] += fc * c, acc[8][j] += fc * d;
    acc[9][j] += fd * d;
    neg[j] += wt[j] < 0.0 ? 1.0 : 0.0;
  }
  bool bad = false;
  for (std::size_t j = 0; j < L; ++j) bad |= !((n2s[j] >= kMeanLow) & (n2s[j] <= kMeanHigh));
  return bad;
}

/// Accumulate the m quaternions at q (weights w, nullptr = 1) into s[0..10].
/// Returns false if one of them is zero.
template <bool HasW, class T>
inline bool quat_mean_group(const T* q, const T* w, index_t m, double* s) noexcept {
  constexpr std::size_t L = std::size_t(kStatBlock);
  constexpr index_t Li = kStatBlock;
  bool zero = false;
  QuatMeanSums redo;
  // the masked elements of the block at i0 (cnt of them), one by one, rescaled
  auto redo_block = [&](index_t i0, index_t cnt) {
    for (index_t j = 0; j < cnt; ++j) {
      const T* p = q + 4 * (i0 + j);
      const double a = double(p[0]), b = double(p[1]), c = double(p[2]), d = double(p[3]);
      const double n2 = (a * a + b * b) + (c * c + d * d);
      if (n2 >= kMeanLow && n2 <= kMeanHigh) continue;
      QuatMeanSums one;
      if (!one.add(load_quat(p), HasW ? w[i0 + j] : T(1))) {
        zero = true;
        continue;
      }
      one.s[10] = 0.0;  // counted in the block
      redo.add(one);
    }
  };
  if (m < Li) {
    // No full block (one quaternion, or a few): the elements one by one into
    // one lane. A padded block would add the same terms in the same order
    // (its lanes' sum is 0 + t_0 + t_1 + ...), so the sums are the same bit
    // for bit, without a block's 16 lanes (the cost of an N = 1 call).
    double acc1[10][1] = {};
    double neg1[1] = {};
    for (index_t j = 0; j < m; ++j)
      if (quat_mean_block<HasW, T, 1>(q + 4 * j, HasW ? w + j : nullptr, acc1, neg1))
        redo_block(j, 1);
    for (int k = 0; k < 10; ++k) s[k] = (0.0 + acc1[k][0]) + redo.s[k];
    s[10] = 0.0 + neg1[0];
    return !zero;
  }
  double acc[10][L] = {};
  double neg[L] = {};
  index_t i = 0;
  for (; i + Li <= m; i += Li)
    if (quat_mean_block<HasW, T, L>(q + 4 * i, HasW ? w + i : nullptr, acc, neg))
      redo_block(i, Li);
  if (i < m) {  // the tail, padded with identities of weight 0
    T tq[4 * L] = {}, tw[L] = {};
    for (std::size_t j = 0; j < L; ++j) tq[4 * j] = T(1);
    for (index_t j = 0; j < m - i; ++j) {
      for (int k = 0; k < 4; ++k) tq[4 * j + k] = q[4 * (i + j) + k];
      tw[j] = HasW ? w[i + j] : T(1);
    }
    if (quat_mean_block<true, T, L>(tq, tw, acc, neg)) redo_block(i, m - i);
  }
  for (int k = 0; k < 10; ++k) {
    double t = 0.0;
    for (std::size_t j = 0; j < L; ++j) t += acc[k][j];
    s[k] = t + redo.s[k];
  }
  double nn = 0.0;
  for (std::size_t j = 0; j < L; ++j) nn += neg[j];
  s[10] = nn;
  return !zero;
}

/// Number of align sums accumulated in lanes: all but N (counted directly).
inline constexpr int kAlignLanes = kAlignSums;

/// Add one full block of L pairs to the partial sums acc (kAlignSums x L;
/// entry 11, N, is left to the caller).
template <bool HasW, class T, std::size_t L>
inline void align_block(const T* a, const T* b, const T* w,
                        double (&acc)[kAlignLanes][L]) noexcept {
  constexpr double inf = std::numeric_limits<double>::infinity();
  double a0[L], a1[L], a2[L], b0[L], b1[L], b2[L], wt[L];
  for (std::size_t j = 0; j < L; ++j) {
    a0[j] = double(a[3 * j]), a1[j] = double(a[3 * j + 1]), a2[j] = double(a[3 * j + 2]);
    b0[j] = double(b[3 * j]), b1[j] = double(b[3 * j + 1]), b2[j] = double(b[3 * j + 2]);
    wt[j] = HasW ? double(w[j]) : 1.0;
  }
  for (std::size_t j = 0; j < L; ++j) {
    const double wf = wt[j] == inf ? 0.0 : wt[j];
    const double wa0 = wf * a0[j], wa1 = wf * a1[j], wa2 = wf * a2[j];
    acc[0][j] += wa0 * b0[j], acc[1][j] += wa0 * b1[j], acc[2][j] += wa0 * b2[j];
    acc[3][j] += wa1 * b0[j], acc[4][j] += wa1 * b1[j], acc[5][j] += wa1 * b2[j];
    acc[6][j] += wa2 * b0[j], acc[7][j] += wa2 * b1[j], acc[8][j] += wa2 * b2[j];
    acc[9][j] += wf * ((a0[j] * a0[j] + a1[j] * a1[j] + a2[j] * a2[j]) +
                       (b0[j] * b0[j] + b1[j] * b1[j] + b2[j] * b2[j]));
    acc[10][j] += wf;
    acc[20][j] += a0[j], acc[21][j] += a1[j], acc[22][j] += a2[j];
    acc[23][j] += b0[j], acc[24][j] += b1[j], acc[25][j] += b2[j];
  }
  if (HasW) {
    for (std::size_t j = 0; j < L; ++j) {
      const bool isinf = wt[j] == inf;
      acc[12][j] += isinf ? 1.0 : 0.0;
      acc[13][j] += wt[j] < 0.0 ? 1.0 : 0.0;
      acc[14][j] += isinf ? a0[j] : 0.0, acc[15][j] += isinf ? a1[j] : 0.0;
      acc[16][j] += isinf ? a2[j] : 0.0, acc[17][j] += isinf ? b0[j] : 0.0;
      acc[18][j] += isinf ? b1[j] : 0.0, acc[19][j] += isinf ? b2[j] : 0.0;
    }
  }
}

/// Accumulate the m pairs (a_i, b_i) (weights w, nullptr = 1) into s[0..25].
template <bool HasW, class T>
inline void align_group(const T* a, const T* b, const T* w, index_t m, double* s) noexcept {
  constexpr std::size_t L = std::size_t(kStatBlock);
  constexpr index_t Li = kStatBlock;
  if (m < Li) {  // no full block: one lane, the same sums (quat_mean_group)
    double acc1[kAlignLanes][1] = {};
    for (index_t j = 0; j < m; ++j)
      align_block<HasW, T, 1>(a + 3 * j, b + 3 * j, HasW ? w + j : nullptr, acc1);
    for (int k = 0; k < kAlignSums; ++k) s[k] = 0.0 + acc1[k][0];
    s[11] = double(m);
    return;
  }
  double acc[kAlignLanes][L] = {};
  index_t i = 0;
  for (; i + Li <= m; i += Li)
    align_block<HasW, T, L>(a + 3 * i, b + 3 * i, HasW ? w + i : nullptr, acc);
  if (i < m) {  // the tail, padded with zero vectors of weight 0
    T ta[3 * L] = {}, tb[3 * L] = {}, tw[L] = {};
    for (index_t j = 0; j < 3 * (m - i); ++j) ta[j] = a[3 * i + j], tb[j] = b[3 * i + j];
    for (index_t j = 0; j < m - i; ++j) tw[j] = HasW ? w[i + j] : T(1);
    align_block<true, T, L>(ta, tb, tw, acc);
  }
  for (int k = 0; k < kAlignSums; ++k) {
    double t = 0.0;
    for (std::size_t j = 0; j < L; ++j) t += acc[k][j];
    s[k] = t;
  }
  s[11] = double(m);
}
}  // namespace detail

/// Packed quaternion-mean sums (kQuatMeanSums per group) of `groups` groups
/// of m quaternions. A group with a zero quaternion gets NaN sums and is
/// counted in the returned status.
template <class T>
inline BatchStatus quat_mean_sums(const T* q, index_t q_step, const T* w, index_t w_step,
                                  index_t groups, index_t m, T* out) noexcept {
  BatchStatus st;
  for (index_t g = 0; g < groups; ++g) {
    double s[kQuatMeanSums];
    const bool ok = w ? detail::quat_mean_group<true>(q + g * q_step, w + g * w_step, m, s)
                      : detail::quat_mean_group<false>(q + g * q_step, w, m, s);
    T* o = out + kQuatMeanSums * g;
    if (!ok) {
      st.flag(g);
      for (int k = 0; k < kQuatMeanSums; ++k) o[k] = nan_v<T>;
      continue;
    }
    for (int k = 0; k < kQuatMeanSums; ++k) o[k] = T(s[k]);
  }
  return st;
}

/// Means from packed sums (quat_mean_from_sums), n of them.
template <class T>
inline void quat_mean_finish(const T* sums, T* out, index_t n) noexcept {
  for (index_t i = 0; i < n; ++i) {
    double s[kQuatMeanSums];
    for (int k = 0; k < kQuatMeanSums; ++k) s[k] = double(sums[kQuatMeanSums * i + k]);
    store_quat(quat_mean_from_sums<T>(s), out + 4 * i);
  }
}

/// Packed align_vectors sums (kAlignSums per group) of `groups` groups of m pairs.
template <class T>
inline void align_vectors_sums(const T* a, index_t a_step, const T* b, index_t b_step,
                               const T* w, index_t w_step, index_t groups, index_t m,
                               T* out) noexcept {
  for (index_t g = 0; g < groups; ++g) {
    double s[kAlignSums];
    if (w)
      detail::align_group<true>(a + g * a_step, b + g * b_step, w + g * w_step, m, s);
    else
      detail::align_group<false>(a + g * a_step, b + g * b_step, w, m, s);
    for (int k = 0; k < kAlignSums; ++k) out[kAlignSums * g + k] = T(s[k]);
  }
}

/// align_vectors_from_sums for n packed sums: the quaternions (4 each), the
/// rssd from the sums (1 each) and the sensitivity matrices (9 each,
/// row-major; sens may be nullptr). The status of each is not reported here
/// (the callers check the sums' counts first); such elements get NaN.
template <class T>
inline void align_vectors_finish(const T* sums, T* q, T* rssd, T* sens, index_t n) noexcept {
  for (index_t i = 0; i < n; ++i) {
    double s[kAlignSums];
    for (int k = 0; k < kAlignSums; ++k) s[k] = double(sums[kAlignSums * i + k]);
    const AlignResult<T> r = align_vectors_from_sums<T>(s);
    store_quat(r.q, q + 4 * i);
    rssd[i] = r.rssd;
    if (sens) store_mat(r.sensitivity, sens + 9 * i);
  }
}

/// rssd of align_vectors from the vectors: per group,
/// sqrt(sum_i w_i |a_i - R(q) b_i|^2) over the pairs of finite weight.
template <class T>
inline void align_vectors_rssd(const T* a, index_t a_step, const T* b, index_t b_step,
                               const T* w, index_t w_step, const T* q, index_t q_step,
                               index_t groups, index_t m, T* out) noexcept {
  constexpr double inf = std::numeric_limits<double>::infinity();
  constexpr std::size_t L = std::size_t(kStatBlock);
  constexpr index_t Li = kStatBlock;
  for (index_t g = 0; g < groups; ++g) {
    const Eigen::Matrix3d R = eigrot::quat_to_matrix(load_quat(q + g * q_step)).template cast<double>();
    const T* ag = a + g * a_step;
    const T* bg = b + g * b_step;
    const T* wg = w ? w + g * w_step : nullptr;
    // w_e |a_e - R b_e|^2 (0 for an infinite weight)
    auto term = [&](index_t e) {
      const double b0 = double(bg[3 * e]), b1 = double(bg[3 * e + 1]), b2 = double(bg[3 * e + 2]);
      const double d0 = double(ag[3 * e]) - (R(0, 0) * b0 + R(0, 1) * b1 + R(0, 2) * b2);
      const double d1 = double(ag[3 * e + 1]) - (R(1, 0) * b0 + R(1, 1) * b1 + R(1, 2) * b2);
      const double d2 = double(ag[3 * e + 2]) - (R(2, 0) * b0 + R(2, 1) * b1 + R(2, 2) * b2);
      const double wt = wg ? double(wg[e]) : 1.0;
      return wt == inf ? 0.0 : wt * (d0 * d0 + d1 * d1 + d2 * d2);
    };
    double t = 0.0;
    if (m < Li) {  // no full block: the lanes' sum of the block below, term by term
      for (index_t e = 0; e < m; ++e) t += term(e);
    } else {
      double acc[L] = {};
      for (index_t i0 = 0; i0 < m; i0 += Li) {
        const index_t cnt = m - i0 < Li ? m - i0 : Li;
        for (std::size_t j = 0; j < L; ++j) {
          const bool in = index_t(j) < cnt;
          const double x = term(i0 + (in ? index_t(j) : 0));
          acc[j] += in ? x : 0.0;
        }
      }
      for (std::size_t j = 0; j < L; ++j) t += acc[j];
    }
    out[g] = T(std::sqrt(t));
  }
}

/// Uniform random quaternions from uniform numbers in [0, 1), three per
/// quaternion (quat_from_uniforms).
template <class T>
inline void quat_from_uniforms(const T* u, T* out, index_t n) noexcept {
  for (index_t i = 0; i < n; ++i)
    store_quat(eigrot::quat_from_uniforms(u[3 * i], u[3 * i + 1], u[3 * i + 2]), out + 4 * i);
}

}  // namespace eigrot::batch
