// eigrot/batch/derivatives.hpp - batch kernels of eigrot/derivatives.hpp
// (conventions of the batch layer: n elements back to back in C order; an
// input step is the element size, or 0 to broadcast; outputs dense; each
// element loaded before its outputs are stored, so an output may be an input
// of the same element size; never throw or allocate; elements whose input
// violates a precondition (a zero quaternion) get NaN and are counted in the
// returned BatchStatus).
//
// Output layouts (row-major, as the Python arrays):
//  * Euler / omega-phi-kappa Jacobians: 27 scalars, J[i][j][k] = dM_ij/d angle_k;
//  * quat_to_matrix_jacobian: 36, J[i][j][k] = dR_ij/dq_k (k over w, x, y, z);
//  * quat_rotate_jacobian: d/dq 12 (3 x 4), d/dv 9 (3 x 3);
//  * quat_multiply_jacobian: d/dp and d/dq 16 each (4 x 4).
//
// euler_jacobian / opk_jacobian and quat_to_matrix_jacobian are blocked (the
// 27 and 36 outputs per element are the speed targets of issue #16); the
// others are plain loops over the single-rotation functions. Batch == single
// bit for bit; the bindings run them from an AVX2 copy where the CPU has it.
#pragma once

// Marks the batch layer (tests/cpp/CMakeLists.txt: no single-rotation header
// may pull it in).
#define EIGROT_BATCH_LAYER 1

#include <algorithm>

#include "block.hpp"
#include "elements.hpp"
#include "euler.hpp"  // euler_detail::for_each_sincos_block
#include "../derivatives.hpp"
#include "../euler.hpp"
#include "../types.hpp"

namespace eigrot::batch {

namespace deriv_detail {
// (the blocked kernels use batch.hpp's kBlock, BlockWriter and load_quat_block
// and euler.hpp's for_each_sincos_block)
template <class T>
inline bool is_zero_quat(const T* p) noexcept {
  return p[0] == T(0) && p[1] == T(0) && p[2] == T(0) && p[3] == T(0);
}
template <class T>
inline void fill_nan(T* p, index_t k) noexcept {
  for (index_t i = 0; i < k; ++i) p[i] = nan_v<T>;
}
}  // namespace deriv_detail

/// Blocked (batch.hpp's file comment): one vectorised sincos per block of
/// angles (euler.hpp's for_each_sincos_block), the relabelled matrix A in one
/// vectorised loop, then each of the 27 derivatives (the arithmetic of
/// euler_jacobian_entries, entry by entry) in a vectorised loop of its own
/// that writes it straight to its row of the output's order (the
/// relabelling's index table applied to the rows, not per element), and the
/// block stored by a BlockWriter (store_aos: with AVX 4x4 transposes, else
/// 2x2 ones; large outputs streamed).
/// Per element exactly eigrot::euler_jacobian.
/// NA = 1 or 2 (eigrot::EulerAxes): NA angles per element in, the first NA
/// of the 27 derivatives' parameter columns out (9 NA per element).
template <index_t NA, class T>
void euler_jacobian_n(const T* angles, T* out, index_t n, EulerSequence seq,
                      bool passive) noexcept {
  constexpr index_t B = detail::kBlock;
  constexpr std::size_t NO = 9 * static_cast<std::size_t>(NA);  // outputs per element
  if (n < B / 2) {
    // A short batch (one rotation, typically): element by element through the
    // single-rotation form (the same sincos and entries as the block's, so the
    // same bits), instead of a block padded to B elements (3 B sincos).
    for (index_t i = 0; i < n; ++i) {
      const Vec3<T> a = euler_detail::padded_angles<NA>(angles + NA * i);
      T c[3], s[3], o[27];
      for (int k = 0; k < 3; ++k) eigrot::detail::sincos(a[k], s[k], c[k]);
      eigrot::detail::euler_jacobian_cs(c, s, seq, passive, o);
      T* oi = out + NO * static_cast<std::size_t>(i);
      for (index_t rc = 0; rc < 9; ++rc)  // (3, 3, 3) -> (3, 3, NA)
        for (index_t k = 0; k < NA; ++k) oi[NA * rc + k] = o[3 * rc + k];
    }
    return;
  }
  const eigrot::detail::AngleForm f = eigrot::detail::angle_form(seq);
  const T sg = T(f.r.s);
  int dst[27];
  eigrot::detail::euler_jacobian_targets(seq, passive, dst);
  // dst[m] = 9 row + 3 col + k (k the angle): in the (3, 3, NA) output
  // NA (3 row + col) + k, or -1 for the angles k >= NA that are not there.
  for (int m = 0; m < 27; ++m) {
    const int k = dst[m] % 3, rc = dst[m] / 3;
    dst[m] = k < NA ? static_cast<int>(NA) * rc + k : -1;
  }
  // Large outputs streamed (block.hpp's BlockWriter). Which is faster
  // depends on the host: on one (2026-12-17) plain stores were (N = 1e6 into
  // an existing output, 57 against 71 ns per element); on the 32 MiB-L3
  // EPYC of 2026-12-18 streaming is, in bench.py's alternating A/B runs
  // (euler_jacobian out= 36-41 -> 26-29 ns, opk_jacobian 39 -> 29-32, and
  // a fresh output 58-65 -> 49-54: its pages populated, then streamed).
  detail::BlockWriter<T> wr(out, static_cast<index_t>(NO) * n, Streaming::automatic);
  euler_detail::for_each_sincos_block<NA>(angles, n, T(1), [&](index_t i0, index_t cnt, const T* c,
                                                           const T* s) {
    const T *c1 = c + f.k1 * B, *s1 = s + f.k1 * B, *c2 = c + B, *s2 = s + B;
    const T *c3 = c + f.k3 * B, *s3 = s + f.k3 * B;
    T a[9][B], t1[B];  // A's entries; t1 = sg sin x1 (euler_jacobian_entries' s1)
    if (f.r.proper) {
      for (index_t j = 0; j < B; ++j) {
        T e[9];
        eigrot::detail::xyx_entries(c1[j], sg * s1[j], c2[j], sg * s2[j], c3[j], sg * s3[j], e);
        for (int k = 0; k < 9; ++k) a[k][j] = e[k];
      }
    } else {
      for (index_t j = 0; j < B; ++j) {
        T e[9];
        eigrot::detail::xyz_entries(c1[j], sg * s1[j], c2[j], sg * s2[j], c3[j], sg * s3[j], e);
        for (int k = 0; k < 9; ++k) a[k][j] = e[k];
      }
    }
    for (index_t j = 0; j < B; ++j) t1[j] = sg * s1[j];
    T o[NO][B], unused[B];  // o: the outputs, in their order
    T* r[27];  // r[m]: where euler_jacobian_entries' d[m] goes
    for (int m = 0; m < 27; ++m) r[m] = dst[m] >= 0 ? o[dst[m]] : unused;
    for (int col = 0; col < 3; ++col) {
      const T *a0 = a[col], *a1 = a[3 + col], *a2 = a[6 + col];
      // D_1 = [e_x]_x A: rows 0, -A_2, A_1
      for (index_t j = 0; j < B; ++j) r[col][j] = T(0);
      for (index_t j = 0; j < B; ++j) r[3 + col][j] = -(sg * a2[j]);
      for (index_t j = 0; j < B; ++j) r[6 + col][j] = sg * a1[j];
      // D_2 = [(0, c1, s1)]_x A
      for (index_t j = 0; j < B; ++j) r[9 + col][j] = sg * (c1[j] * a2[j] - t1[j] * a1[j]);
      for (index_t j = 0; j < B; ++j) r[12 + col][j] = sg * (t1[j] * a0[j]);
      for (index_t j = 0; j < B; ++j) r[15 + col][j] = -(sg * (c1[j] * a0[j]));
    }
    for (int row = 0; row < 3; ++row) {
      const T *ar0 = a[3 * row], *ar1 = a[3 * row + 1], *ar2 = a[3 * row + 2];
      T *d0 = r[18 + 3 * row], *d1 = r[19 + 3 * row], *d2 = r[20 + 3 * row];
      if (f.r.proper) {  // D_3 = A [e_x]_x: columns 0, A_.2, -A_.1
        for (index_t j = 0; j < B; ++j) d0[j] = T(0);
        for (index_t j = 0; j < B; ++j) d1[j] = sg * ar2[j];
        for (index_t j = 0; j < B; ++j) d2[j] = -(sg * ar1[j]);
      } else {  // D_3 = A [e_z]_x: columns A_.1, -A_.0, 0
        for (index_t j = 0; j < B; ++j) d0[j] = sg * ar1[j];
        for (index_t j = 0; j < B; ++j) d1[j] = -(sg * ar0[j]);
        for (index_t j = 0; j < B; ++j) d2[j] = T(0);
      }
    }
    wr.write(i0, cnt, o);
  });
}

template <class T>
void euler_jacobian(const T* angles, T* out, index_t n, EulerSequence seq, bool passive) noexcept {
  euler_jacobian_n<3>(angles, out, n, seq, passive);
}

/// Sequences of 1, 2 or 3 axes (eigrot::EulerAxes): `axes.count` angles in,
/// (3, 3, axes.count) out per element; per element exactly
/// eigrot::euler_jacobian of them.
template <class T>
void euler_jacobian(const T* angles, T* out, index_t n, const EulerAxes& axes,
                    bool passive) noexcept {
  if (axes.count == 1)
    euler_jacobian_n<1>(angles, out, n, axes.seq, passive);
  else if (axes.count == 2)
    euler_jacobian_n<2>(angles, out, n, axes.seq, passive);
  else
    euler_jacobian_n<3>(angles, out, n, axes.seq, passive);
}

template <class T>
void opk_jacobian(const T* opk, T* out, index_t n) noexcept {
  euler_jacobian(opk, out, n, opk_sequence, true);
}

template <class T>
void euler_rate_matrix(const T* angles, T* out, index_t n, EulerSequence seq,
                       Frame frame) noexcept {
  for (index_t i = 0; i < n; ++i)
    store_mat(eigrot::euler_rate_matrix(load_vec(angles + 3 * i), seq, frame), out + 9 * i);
}

/// Rates E^-1 omega; elements within `atol` of gimbal lock are counted in
/// `gimbal` (those singular to working precision get NaN first and third rates).
template <class T>
void euler_rates(const T* angles, index_t a_step, const T* omega, index_t w_step, T* out,
                 index_t n, EulerSequence seq, Frame frame, T atol, BatchStatus& gimbal) noexcept {
  for (index_t i = 0; i < n; ++i) {
    T d;
    const Vec3<T> r = eigrot::euler_rates(load_vec(angles + a_step * i), load_vec(omega + w_step * i),
                                          seq, frame, &d);
    store_vec(r, out + 3 * i);
    if (d <= atol) gimbal.flag(i);
  }
}

/// Blocked: a block of quaternions loaded (in double for float, as the
/// single-rotation function computes), the 36 entries 2 (G_k - q_k R) / |q|^2
/// in one vectorised loop (the arithmetic of eigrot::quat_to_matrix_jacobian),
/// stored by a BlockWriter (store_aos's 2x2 / 4x4 transposes); quaternions
/// with |q|^2 outside [sq_low, sq_high] of the working type (to be rescaled;
/// zero, inf and NaN too) are redone by the single-rotation function, zero
/// ones reported. Per element exactly
/// eigrot::quat_to_matrix_jacobian.
template <class T>
BatchStatus quat_to_matrix_jacobian(const T* q, T* out, index_t n) noexcept {
  using W = eigrot::detail::work_t<T>;
  BatchStatus st;
  constexpr index_t B = detail::kBlock;
  // streamed, as euler_jacobian_n's (A/B there: out= 39-40 -> 23-25 ns)
  detail::BlockWriter<T> wr(out, 36 * n, Streaming::automatic);
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T tw[B], tx[B], ty[B], tz[B];
    detail::load_quat_block(q + 4 * i0, cnt, tw, tx, ty, tz);
    W qc[4][B], e[9][B], f[B], slow[B];  // q's components, R's entries, 2 / |q|^2
    for (index_t j = 0; j < B; ++j) {
      const W w = W(tw[j]), x = W(tx[j]), y = W(ty[j]), z = W(tz[j]);
      W ej[9];
      const W n2 = eigrot::detail::quat_to_matrix_entries(w, x, y, z, ej);
      slow[j] = ((n2 >= detail::sq_low<W>) & (n2 <= detail::sq_high<W>)) ? W(0) : W(1);
      f[j] = W(2) / n2;
      qc[0][j] = w, qc[1][j] = x, qc[2][j] = y, qc[3][j] = z;
      for (int m = 0; m < 9; ++m) e[m][j] = ej[m];
    }
    // G_k(m) = sign * component (quat_matrix_generators): component index and sign
    constexpr int gi[4][9] = {{0, 3, 2, 3, 0, 1, 2, 1, 0},
                              {1, 2, 3, 2, 1, 0, 3, 0, 1},
                              {2, 1, 0, 1, 2, 3, 0, 3, 2},
                              {3, 0, 1, 0, 3, 2, 1, 2, 3}};
    constexpr int gs[4][9] = {{1, -1, 1, 1, 1, -1, -1, 1, 1},
                              {1, 1, 1, 1, -1, -1, 1, 1, -1},
                              {-1, 1, 1, 1, 1, 1, -1, 1, -1},
                              {-1, -1, 1, 1, -1, 1, 1, 1, 1}};
    T o[36][B];  // one vectorised loop per entry (its sign times a component is exact)
    for (int m = 0; m < 9; ++m)
      for (int k = 0; k < 4; ++k) {
        const W* g = qc[gi[k][m]];
        const W sgn = W(gs[k][m]);
        const W* qk = qc[k];
        const W* em = e[m];
        T* om = o[4 * m + k];
        for (index_t j = 0; j < B; ++j) om[j] = T((sgn * g[j] - qk[j] * em[j]) * f[j]);
      }
    if (eigrot::detail::any_flag(slow)) {
      for (index_t j = 0; j < cnt; ++j) {
        if (slow[j] == W(0)) continue;
        if (tw[j] == T(0) && tx[j] == T(0) && ty[j] == T(0) && tz[j] == T(0)) {
          st.flag(i0 + j);
          for (int m = 0; m < 36; ++m) o[m][j] = nan_v<T>;
          continue;
        }
        const QuatMatrixJacobian<T> jac =
            eigrot::quat_to_matrix_jacobian(Quat<T>(tw[j], tx[j], ty[j], tz[j]));
        for (int m = 0; m < 9; ++m)
          for (std::size_t k = 0; k < 4; ++k) o[4 * m + static_cast<int>(k)][j] = jac[k](m / 3, m % 3);
      }
    }
    wr.write(i0, cnt, o);
  }
  return st;
}

template <class T>
BatchStatus quat_rotate_jacobian(const T* q, index_t q_step, const T* v, index_t v_step, T* d_q,
                                 T* d_v, index_t n) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    if (deriv_detail::is_zero_quat(q + q_step * i)) {
      st.flag(i);
      deriv_detail::fill_nan(d_q + 12 * i, 12);
      deriv_detail::fill_nan(d_v + 9 * i, 9);
      continue;
    }
    Mat34<T> jq;
    Mat3<T> jv;
    eigrot::quat_rotate_jacobian(load_quat(q + q_step * i), load_vec(v + v_step * i), jq, jv);
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 4; ++k) d_q[12 * i + 4 * r + k] = jq(r, k);
    store_mat(jv, d_v + 9 * i);
  }
  return st;
}

template <class T>
void quat_multiply_jacobian(const T* p, index_t p_step, const T* q, index_t q_step, T* d_p, T* d_q,
                            index_t n) noexcept {
  for (index_t i = 0; i < n; ++i) {
    Mat4<T> jp, jq;
    eigrot::quat_multiply_jacobian(load_quat(p + p_step * i), load_quat(q + q_step * i), jp, jq);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) {
        d_p[16 * i + 4 * r + c] = jp(r, c);
        d_q[16 * i + 4 * r + c] = jq(r, c);
      }
  }
}

template <class T>
void quat_rate(const T* q, index_t q_step, const T* omega, index_t w_step, T* out, index_t n,
               Frame frame) noexcept {
  for (index_t i = 0; i < n; ++i)
    store_quat(eigrot::quat_rate(load_quat(q + q_step * i), load_vec(omega + w_step * i), frame),
               out + 4 * i);
}

template <class T>
BatchStatus angular_velocity(const T* q, index_t q_step, const T* q_dot, index_t d_step, T* out,
                             index_t n, Frame frame) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    if (deriv_detail::is_zero_quat(q + q_step * i)) {
      st.flag(i);
      deriv_detail::fill_nan(out + 3 * i, 3);
      continue;
    }
    store_vec(eigrot::angular_velocity(load_quat(q + q_step * i), load_quat(q_dot + d_step * i),
                                       frame),
              out + 3 * i);
  }
  return st;
}

template <class T>
BatchStatus quat_integrate(const T* q, index_t q_step, const T* omega, index_t w_step,
                           const T* dt, index_t dt_step, T* out, index_t n, Frame frame) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    if (deriv_detail::is_zero_quat(q + q_step * i)) {
      st.flag(i);
      deriv_detail::fill_nan(out + 4 * i, 4);
      continue;
    }
    store_quat(eigrot::quat_integrate(load_quat(q + q_step * i), load_vec(omega + w_step * i),
                                      dt[dt_step * i], frame),
               out + 4 * i);
  }
  return st;
}

}  // namespace eigrot::batch
