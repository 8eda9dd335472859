// eigrot/batch/quaternion.hpp - batch kernels of eigrot/quaternion.hpp:
// quaternion algebra, rotating vectors, quaternion <-> matrix, the layout
// swaps (conventions: eigrot/batch.hpp). Blocked where that is faster (see
// eigrot/batch/block.hpp); quat_multiply, quat_conjugate, quat_norm and
// quat_normalize stay element by element: Eigen's per-element SIMD code is
// faster there than transposing the blocks. Per element exactly the
// single-rotation functions.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "../detail/block_util.hpp"
#include "../matrix.hpp"
#include "../quaternion.hpp"
#include "../types.hpp"
#include "block.hpp"
#include "elements.hpp"

// Marks the batch layer (tests/cpp/CMakeLists.txt: no single-rotation header
// may pull it in).
#define EIGROT_BATCH_LAYER 1

namespace eigrot::batch {

template <class T>
void quat_multiply(const T* p, index_t p_step, const T* q, index_t q_step, T* out,
                   index_t n) noexcept {
  // Element by element (Eigen's product vectorises well per element; a
  // structure-of-arrays block was slower), a block at a time into the
  // BlockWriter, which streams large outputs (N = 1e6, double: out= 4.3 ->
  // 3.9 ns; float: out= 2.5 -> 2.9, but fresh outputs 5.5 -> ~3). Dense
  // operands are prefetched (float, N = 1e6: 8.3 -> 2.4 ns; without, the
  // loop waited on its loads).
  constexpr index_t B = detail::kBlock;
  detail::BlockWriter<T> wr(out, 4 * n);
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    if (p_step == 4) detail::prefetch_ahead<4>(p + 4 * i0);
    if (q_step == 4 && q != p) detail::prefetch_ahead<4>(q + 4 * i0);
    wr.template write<4>(i0, cnt, [&](T* d) {
      for (index_t j = 0; j < cnt; ++j) {
        const index_t i = i0 + j;
        store_quat(eigrot::quat_multiply(load_quat(p + i * p_step), load_quat(q + i * q_step)),
                   d + 4 * j);
      }
    });
  }
}

template <class T>
void quat_conjugate(const T* q, T* out, index_t n) noexcept {
  for (index_t i = 0; i < n; ++i) {
    const T* a = q + 4 * i;
    T* o = out + 4 * i;
    const T w = a[0], x = a[1], y = a[2], z = a[3];
    o[0] = w;
    o[1] = -x;
    o[2] = -y;
    o[3] = -z;
  }
}

namespace detail {
/// Element by element, with the rescaling and the zero test.
template <class T>
BatchStatus quat_inverse_each(const T* q, T* out, index_t n) noexcept {
  return for_each_nonzero_quat<4>(q, 4, n, out, [out](index_t i, const Quat<T>& a, int e) {
    Quat<T> r = eigrot::quat_inverse(a);  // (q 2^-e)^-1 = q^-1 2^e
    scale_by(r.coeffs(), -e);
    store_quat(r, out + 4 * i);
  });
}
}  // namespace detail

/// q* / |q|^2 for each element; zero q are reported (NaN out). Blocked (see
/// the file comment): per element exactly eigrot::quat_inverse; elements
/// whose |q|^2 is zero, NaN or needs rescaling are redone element-wise.
template <class T>
BatchStatus quat_inverse(const T* q, T* out, index_t n) noexcept {
  BatchStatus st;
  // float: 32 elements (four vectors of eight) per block, 0.87-0.93x of 16
  constexpr std::size_t Bs = std::is_same_v<T, float> ? 32 : std::size_t(detail::kBlock);
  constexpr index_t B = static_cast<index_t>(Bs);
  detail::BlockWriter<T> wr(out, 4 * n);
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T a[4][Bs];
    detail::prefetch_ahead<4 * B / detail::kBlock>(q + 4 * i0);
    for (index_t j = 0; j < cnt; ++j)
      for (index_t k = 0; k < 4; ++k) a[k][j] = q[4 * (i0 + j) + k];
    if (cnt < B) {  // the last block: pad it
      for (index_t j = cnt; j < B; ++j) a[0][j] = T(1), a[1][j] = a[2][j] = a[3][j] = T(0);
    }
    T o[4][Bs], slow[Bs];
    for (index_t j = 0; j < B; ++j) {
      const T w = a[0][j], x = a[1][j], y = a[2][j], z = a[3][j];
      const T n2 = detail::eigen_squared_norm(w, x, y, z);  // quat_squared_norm's order
      slow[j] = ((n2 >= detail::sq_low<T>) & (n2 <= detail::sq_high<T>)) ? T(0) : T(1);
      const T r = T(1) / n2;
      o[0][j] = w * r, o[1][j] = -x * r, o[2][j] = -y * r, o[3][j] = -z * r;
    }
    if (eigrot::detail::any_flag(slow)) {
      for (index_t j = 0; j < cnt; ++j)
        if (slow[j] != T(0)) {  // from the loaded copy: out may be q itself
          const T qj[4] = {a[0][j], a[1][j], a[2][j], a[3][j]};
          T r[4];
          st.merge(detail::quat_inverse_each(qj, r, 1), i0 + j);
          for (int k = 0; k < 4; ++k) o[k][j] = r[k];
        }
    }
    wr.write(i0, cnt, o);
  }
  return st;
}

template <class T>
void quat_norm(const T* q, T* out, index_t n) noexcept {
  for (index_t i = 0; i < n; ++i) {
    int e;
    const Quat<T> a = detail::load_quat_scaled(q + 4 * i, e);
    out[i] = std::scalbn(eigrot::quat_norm(a), e);
  }
}

template <class T>
BatchStatus quat_normalize(const T* q, T* out, index_t n) noexcept {
  return detail::for_each_nonzero_quat<4>(q, 4, n, out, [out](index_t i, const Quat<T>& a, int) {
    store_quat(eigrot::quat_normalize(a), out + 4 * i);
  });
}

template <class T>
void quat_dot(const T* p, index_t p_step, const T* q, index_t q_step, T* out,
              index_t n) noexcept {
  for (index_t i = 0; i < n; ++i)
    out[i] = eigrot::quat_dot(load_quat(p + i * p_step), load_quat(q + i * q_step));
}

namespace detail {
/// Element by element (the double version: with two doubles per SSE2
/// register, Eigen's SLP-vectorised per-element code is as fast at N = 1e6
/// as the blocked loop, whose scalar transposes then cost more than they save).
template <class T>
BatchStatus quat_rotate_each(const T* q, index_t q_step, const T* v, index_t v_step, T* out,
                             index_t n) noexcept {
  return for_each_nonzero_quat<3>(q, q_step, n, out, [=](index_t i, const Quat<T>& a, int) {
    store_vec(eigrot::quat_rotate(a, load_vec(v + i * v_step)), out + 3 * i);
  });
}

/// Blocked (see the file comment); per element exactly eigrot::quat_rotate.
/// QS, VS: index_t, or std::integral_constant for the dense case (whose
/// block loads then vectorise).
template <class T, class QS, class VS>
BatchStatus quat_rotate_blocked_steps(const T* q, QS q_step, const T* v, VS v_step, T* out,
                                      index_t n) noexcept {
  BatchStatus st;
  constexpr index_t B = detail::kBlock;
  BlockWriter<T> wr(out, 3 * n);
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T qw[B], qx[B], qy[B], qz[B], vx[B], vy[B], vz[B];
    if (q_step == 4) prefetch_ahead<4>(q + 4 * i0);
    if (v_step == 3) prefetch_ahead<3>(v + 3 * i0);
    for (index_t j = 0; j < cnt; ++j) {
      const T* a = q + (i0 + j) * q_step;
      const T* b = v + (i0 + j) * v_step;
      qw[j] = a[0], qx[j] = a[1], qy[j] = a[2], qz[j] = a[3];
      vx[j] = b[0], vy[j] = b[1], vz[j] = b[2];
    }
    if (cnt < B) {  // the last block: pad it
      for (index_t j = cnt; j < B; ++j) qw[j] = T(1), qx[j] = qy[j] = qz[j] = vx[j] = vy[j] = vz[j] = T(0);
    }
    T o[3][B], nz[B];
    T *ox = o[0], *oy = o[1], *oz = o[2];
#if defined(__GNUC__)
#pragma GCC unroll 4  // GCC leaves the vectorised loop rolled otherwise (2.5 instructions per element)
#endif
    for (index_t j = 0; j < B; ++j) {
      // eigrot::quat_rotate: R(q) v
      const T nn = eigrot::detail::rotate_entries(qw[j], qx[j], qy[j], qz[j], vx[j], vy[j], vz[j],
                                                  ox[j], oy[j], oz[j]);
      // zero, NaN, or needing load_quat_scaled's rescaling: redone element-wise below
      nz[j] = ((nn >= sq_low<T>) & (nn <= sq_high<T>)) ? T(0) : T(1);
    }
    if (eigrot::detail::any_flag(nz)) {
      for (index_t j = 0; j < cnt; ++j)
        if (nz[j] != T(0)) {  // from the loaded copies: out may be v itself
          const T qj[4] = {qw[j], qx[j], qy[j], qz[j]};
          const T vj[3] = {vx[j], vy[j], vz[j]};
          T r[3];
          st.merge(quat_rotate_each(qj, index_t(0), vj, index_t(0), r, 1), i0 + j);
          for (int k = 0; k < 3; ++k) o[k][j] = r[k];
        }
    }
    wr.write(i0, cnt, o);
  }
  return st;
}

/// quat_rotate_blocked_steps with the steps of the dense case known at compile time.
template <class T>
BatchStatus quat_rotate_blocked(const T* q, index_t q_step, const T* v, index_t v_step, T* out,
                                index_t n) noexcept {
  if (q_step == 4 && v_step == 3)
    return quat_rotate_blocked_steps(q, std::integral_constant<index_t, 4>{}, v,
                                     std::integral_constant<index_t, 3>{}, out, n);
  return quat_rotate_blocked_steps(q, q_step, v, v_step, out, n);
}
}  // namespace detail

/// v' = q v q^-1 for each element; zero q are reported (NaN out).
/// float: blocked and vectorised 4-wide; double: element by element (faster there).
template <class T>
BatchStatus quat_rotate(const T* q, index_t q_step, const T* v, index_t v_step, T* out,
                        index_t n) noexcept {
  // A short batch (one rotation, typically): element by element, the same
  // results without a block padded to kBlock elements.
  if (n < detail::kBlock / 2) return detail::quat_rotate_each(q, q_step, v, v_step, out, n);
  return detail::quat_rotate_blocked(q, q_step, v, v_step, out, n);
}

template <class T>
void wxyz_to_xyzw(const T* q, T* out, index_t n) noexcept {
  for (index_t i = 0; i < n; ++i) eigrot::wxyz_to_xyzw(q + 4 * i, out + 4 * i);
}

template <class T>
void xyzw_to_wxyz(const T* q, T* out, index_t n) noexcept {
  for (index_t i = 0; i < n; ++i) eigrot::xyzw_to_wxyz(q + 4 * i, out + 4 * i);
}

// --------------------------------------------------------------------------
// Quaternion <-> matrix

namespace detail {
/// Element by element (used for double, see quat_rotate_each).
template <class T>
BatchStatus quat_to_matrix_each(const T* q, T* out, index_t n) noexcept {
  return for_each_nonzero_quat<9>(q, 4, n, out, [out](index_t i, const Quat<T>& a, int) {
    store_mat(eigrot::quat_to_matrix(a), out + 9 * i);
  });
}

/// Blocked (see the file comment); per element exactly eigrot::quat_to_matrix.
/// Elements whose |q|^2 is zero, NaN or outside [sq_low, sq_high] (they need
/// the rescaling of load_quat_scaled, or are reported) are redone by
/// quat_to_matrix_each in the fix-up pass.
template <class T>
BatchStatus quat_to_matrix_blocked(const T* q, T* out, index_t n) noexcept {
  BatchStatus st;
  constexpr index_t B = detail::kBlock;
  BlockWriter<T> wr(out, 9 * n);
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T qw[B], qx[B], qy[B], qz[B];
    load_quat_block(q + 4 * i0, cnt, qw, qx, qy, qz);
    T o[9][B], slow[B];
    for (index_t j = 0; j < B; ++j) {
      T e[9];  // the arithmetic of eigrot::quat_to_matrix
      const T n2 = eigrot::detail::quat_to_matrix_entries(qw[j], qx[j], qy[j], qz[j], e);
      slow[j] = ((n2 >= sq_low<T>) & (n2 <= sq_high<T>)) ? T(0) : T(1);
      for (int k = 0; k < 9; ++k) o[k][j] = e[k];
    }
    if (eigrot::detail::any_flag(slow)) {
      for (index_t j = 0; j < cnt; ++j)
        if (slow[j] != T(0)) {  // from the loaded copy, like the other blocked kernels
          const T qj[4] = {qw[j], qx[j], qy[j], qz[j]};
          T r[9];
          st.merge(quat_to_matrix_each(qj, r, 1), i0 + j);
          for (int k = 0; k < 9; ++k) o[k][j] = r[k];
        }
    }
    wr.write(i0, cnt, o);
  }
  return st;
}
}  // namespace detail

/// Rotation matrix of each quaternion; zero q are reported (NaN out).
/// float: blocked and vectorised 4-wide; double: element by element (faster there).
template <class T>
BatchStatus quat_to_matrix(const T* q, T* out, index_t n) noexcept {
  if (n < detail::kBlock / 2) return detail::quat_to_matrix_each(q, out, n);  // short: as quat_rotate
  return detail::quat_to_matrix_blocked(q, out, n);
}

namespace detail {
/// The quaternions (eigrot::matrix_to_quat) of the block of cnt <= kBlock
/// matrices at m, as four arrays, and whether each passed the rotation test
/// (always, without `check`). P: the data's precision (T, or float for
/// float data computed in double): the nearest-rotation test's level.
template <class T, class P = T>
inline void matrix_quat_block(const T* m, index_t cnt, bool check, T (&o)[4][kBlock],
                              bool (&accept)[kBlock]) noexcept {
  T a[9][kBlock], slow[kBlock];
  load_checked_block<T, P>(m, cnt, check, a, accept, slow);
  for (index_t j = 0; j < kBlock; ++j) {
    T w, x, y, z;
    eigrot::detail::shepperd(a[0][j], a[1][j], a[2][j], a[3][j], a[4][j], a[5][j], a[6][j],
                             a[7][j], a[8][j], w, x, y, z);
    o[0][j] = w, o[1][j] = x, o[2][j] = y, o[3][j] = z;
  }
  // Matrices off a rotation by more than rounding (not NaN: plain path):
  // their nearest rotation's quaternion, as eigrot::matrix_to_quat does.
  if (eigrot::detail::any_flag(slow)) {
    for (index_t j = 0; j < cnt; ++j)
      if (slow[j] != T(0)) {
        const T e[9] = {a[0][j], a[1][j], a[2][j], a[3][j], a[4][j],
                        a[5][j], a[6][j], a[7][j], a[8][j]};
        eigrot::detail::matrix_quat_entries<T, P>(e, o[0][j], o[1][j], o[2][j], o[3][j]);
      }
  }
  canonical_block(o[0], o[1], o[2], o[3]);
}
}  // namespace detail

namespace detail {
/// The cnt canonical quaternions at q (computed in double for float data)
/// rounded to T at out: eigrot::detail::rounded_quat of each, vectorised
/// (rounding keeps every sign and adding 0 turns a -0 into +0, so only a
/// scalar part that rounds to 0 leaves the sign to the next component).
template <class T, class W>
inline void store_rounded_quats(const W* q, T* out, index_t cnt) noexcept {
  for (index_t j = 0; j < 4 * cnt; ++j) out[j] = static_cast<T>(q[j]) + T(0);
  for (index_t j = 0; j < cnt; ++j)
    if (out[4 * j] == T(0)) store_quat(quat_canonical(load_quat(out + 4 * j)), out + 4 * j);
}

/// batch::matrix_to_quat in precision T for data of precision P.
template <class T, class P>
BatchStatus matrix_to_quat_impl(const T* m, T* out, index_t n, bool check) noexcept {
  BatchStatus st;
  constexpr index_t B = kBlock;
  if (n < B / 2) {  // a short batch: element by element (as quat_rotate), the same results
    for (index_t i = 0; i < n; ++i) {
      const Mat3<T> M = load_mat(m + 9 * i);
      if (check && !acceptable_rotation(M)) {
        st.flag(i);
        store_nan(out + 4 * i, 4);
        continue;
      }
      store_quat(eigrot::detail::matrix_to_quat_p<P>(M), out + 4 * i);
    }
    return st;
  }
  BlockWriter<T> wr(out, 4 * n);
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T o[4][B];
    bool accept[B];
    matrix_quat_block<T, P>(m + 9 * i0, cnt, check, o, accept);
    for (index_t j = 0; j < cnt; ++j)
      if (!accept[j]) {
        st.flag(i0 + j);
        for (int k = 0; k < 4; ++k) o[k][j] = nan_v<T>;
      }
    wr.write(i0, cnt, o);
  }
  return st;
}
}  // namespace detail

/// `check`: count (and set to NaN) matrices that are clearly no rotation
/// (see eigrot::acceptable_rotation). Blocked: per element exactly
/// eigrot::matrix_to_quat (detail::shepperd's selects vectorise;
/// matrices off a rotation by more than rounding are redone element-wise).
/// float: computed in double (detail::for_each_widened_chunk, the
/// nearest-rotation test at float's level) and rounded once
/// (eigrot::detail::rounded_quat), as eigrot::matrix_to_quat.
template <class T>
BatchStatus matrix_to_quat(const T* m, T* out, index_t n, bool check = true) noexcept {
  using W = eigrot::detail::work_t<T>;
  if constexpr (!std::is_same_v<W, T>) {
    BatchStatus st;
    detail::for_each_widened_chunk<9>(m, n, [&](index_t i0, index_t cnt, const W* a) {
      W o[4 * static_cast<std::size_t>(detail::kWideChunk)];
      st.merge(detail::matrix_to_quat_impl<W, T>(a, o, cnt, check), i0);
      detail::store_rounded_quats(o, out + 4 * i0, cnt);
    });
    return st;
  } else {
    return detail::matrix_to_quat_impl<T, T>(m, out, n, check);
  }
}

}  // namespace eigrot::batch
