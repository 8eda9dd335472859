// eigrot/batch/euler.hpp - batch kernels of eigrot/euler.hpp: Euler angles
// in all 12 sequences x intrinsic / extrinsic and omega-phi-kappa, to and
// from matrices and quaternions, and the gimbal-lock test.
//
// Conventions of eigrot/batch.hpp: n elements back to back in C order,
// angles as 3 scalars, matrices 9 (row-major), quaternions 4 [w, x, y, z];
// outputs dense; in-place safe; never throw or allocate.
// Conversions to angles also count, in `gimbal`, the elements whose middle
// angle is within `atol` of its singular value (NaN elements are not counted).
// Both directions are blocked (eigrot/batch/block.hpp): angles to matrices
// and quaternions around one vectorised sincos per block, matrices and
// quaternions to angles around the block atan2 of eigrot/detail/atan2.hpp
// (euler_detail::extract_block), with the rotation test of the matrices done
// a block at a time too, on the relabelled entries (detail::load_checked_block).
#pragma once

#include <algorithm>
#include <cstddef>
#include <type_traits>

#include "../detail/atan2.hpp"
#include "../detail/block_util.hpp"
#include "../detail/euler_extract.hpp"
#include "../detail/euler_relabel.hpp"
#include "../detail/sincos.hpp"
#include "../euler.hpp"
#include "../matrix.hpp"
#include "../quaternion.hpp"
#include "../types.hpp"
#include "block.hpp"
#include "elements.hpp"
// Marks the batch layer (tests/cpp/CMakeLists.txt: no single-rotation header
// may pull it in).
#define EIGROT_BATCH_LAYER 1

namespace eigrot::batch {

namespace euler_detail {
/// Blocked Euler conversions (see batch.hpp's file comment): load a block of
/// kBlock elements' angles (times `scale`: 1, or 0.5 for the half angles of
/// a quaternion) as three arrays, one vectorised sincos over the block's
/// 3 kBlock angles, then f(cnt, c, s) with c[k * kBlock + j] = cos of angle
/// k of element j (s: sin), which computes and stores the block. The block's
/// angles are all loaded before f stores anything (in-place safety).
/// NA: angles per element in the input (1 or 2 for scipy's short sequences,
/// eigrot::EulerAxes): the missing ones are 0, as the single-rotation
/// functions pad them. W: the precision of c and s (void: T; float kernels
/// pass eigrot::detail::work_t<T>, double).
template <index_t NA = 3, class W = void, class T, class F>
inline void for_each_sincos_block(const T* angles, index_t n, T scale, F&& f) noexcept {
  static_assert(NA >= 1 && NA <= 3, "1, 2 or 3 angles per element");
  using V = std::conditional_t<std::is_void_v<W>, T, W>;
  constexpr index_t B = detail::kBlock;
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    V a[3 * B], s[3 * B], c[3 * B];
    const T* in = angles + NA * i0;
    detail::prefetch_ahead<NA>(in);
    for (index_t j = 0; j < cnt; ++j)
      for (index_t k = 0; k < NA; ++k) a[k * B + j] = V(scale) * V(in[NA * j + k]);
    if constexpr (NA < 3) {
      for (index_t k = NA; k < 3; ++k)
        for (index_t j = 0; j < B; ++j) a[k * B + j] = V(0);
    }
    if (cnt < B) {  // the last block: pad it
      for (index_t j = cnt; j < B; ++j)
        for (index_t k = 0; k < 3; ++k) a[k * B + j] = V(0);
    }
    eigrot::detail::sincos(a, s, c);
    f(i0, cnt, c, s);
  }
}

/// The NA angles at p as three, zeros appended (the short batches' input to the
/// single-rotation functions, as for_each_sincos_block pads the block's).
template <index_t NA, class T>
inline Vec3<T> padded_angles(const T* p) noexcept {
  Vec3<T> a = Vec3<T>::Zero();
  for (index_t k = 0; k < NA; ++k) a[k] = p[k];
  return a;
}
}  // namespace euler_detail

/// Per element exactly eigrot::euler_to_matrix (the same closed form and
/// sincos), a block at a time: the entries of the relabelled matrix A in one
/// vectorised loop, then stored through the relabelling's index table.
/// (NA angles per element: see euler_detail::for_each_sincos_block.)
template <index_t NA, class T>
void euler_to_matrix_n(const T* angles, T* out, index_t n, EulerSequence seq,
                       bool passive) noexcept {
  constexpr index_t B = detail::kBlock;
  if (n < B / 2) {  // a short batch: element by element, as euler_to_quat_n
    for (index_t i = 0; i < n; ++i) {
      const Vec3<T> a = euler_detail::padded_angles<NA>(angles + NA * i);
      store_mat(eigrot::euler_to_matrix(a, seq, passive), out + 9 * i);
    }
    return;
  }
  using W = eigrot::detail::work_t<T>;  // float: in double, rounded once at the store
  const eigrot::detail::AngleForm f = eigrot::detail::angle_form(seq);
  const W sg = W(f.r.s);
  // A(row, col) is M(p[row], p[col]) (passive: M(p[col], p[row])).
  int dst[9];
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col)
      dst[3 * row + col] = passive ? 3 * f.r.p[col] + f.r.p[row] : 3 * f.r.p[row] + f.r.p[col];
  detail::BlockWriter<T> wr(out, 9 * n);
  euler_detail::for_each_sincos_block<NA, W>(angles, n, T(1), [&](index_t i0, index_t cnt,
                                                              const W* c, const W* s) {
    const W *c1 = c + f.k1 * B, *s1 = s + f.k1 * B, *c2 = c + B, *s2 = s + B;
    const W *c3 = c + f.k3 * B, *s3 = s + f.k3 * B;
    W a[9][B];
    if (f.r.proper) {
      for (index_t j = 0; j < B; ++j) {
        W e[9];
        eigrot::detail::xyx_entries(c1[j], sg * s1[j], c2[j], sg * s2[j], c3[j], sg * s3[j], e);
        for (int k = 0; k < 9; ++k) a[k][j] = e[k];
      }
    } else {
      for (index_t j = 0; j < B; ++j) {
        W e[9];
        eigrot::detail::xyz_entries(c1[j], sg * s1[j], c2[j], sg * s2[j], c3[j], sg * s3[j], e);
        for (int k = 0; k < 9; ++k) a[k][j] = e[k];
      }
    }
    const W* src[9];
    for (int k = 0; k < 9; ++k) src[dst[k]] = a[k];
    wr.template write<9>(i0, cnt, [&](T* o) {
      for (index_t j = 0; j < cnt; ++j)
        for (int k = 0; k < 9; ++k) o[9 * j + k] = static_cast<T>(src[k][j]);
    });
  });
}

/// Per element exactly eigrot::euler_to_quat, a block at a time.
template <index_t NA, class T>
void euler_to_quat_n(const T* angles, T* out, index_t n, EulerSequence seq,
                     bool passive) noexcept {
  constexpr index_t B = detail::kBlock;
  if (n < B / 2) {
    // A short batch (one rotation, typically): the single-rotation function,
    // element by element (the same results: its sincos and closed form are
    // the block's), instead of a block padded to B elements (3 B sincos).
    for (index_t i = 0; i < n; ++i) {
      const Vec3<T> a = euler_detail::padded_angles<NA>(angles + NA * i);
      store_quat(eigrot::euler_to_quat(a, seq, passive), out + 4 * i);
    }
    return;
  }
  using W = eigrot::detail::work_t<T>;  // float: in double, rounded once at the store
  const eigrot::detail::AngleForm f = eigrot::detail::angle_form(seq);
  const W sg = W(f.r.s);
  const W sv = passive ? -sg : sg;  // passive: the conjugate
  detail::BlockWriter<T> wr(out, 4 * n);
  euler_detail::for_each_sincos_block<NA, W>(angles, n, T(0.5), [&](index_t i0, index_t cnt,
                                                                const W* c, const W* s) {
    const W *c1 = c + f.k1 * B, *s1 = s + f.k1 * B, *c2 = c + B, *s2 = s + B;
    const W *c3 = c + f.k3 * B, *s3 = s + f.k3 * B;
    W o[4][B], v[3][B];
    const bool proper = f.r.proper;
    for (index_t j = 0; j < B; ++j) {
      W w, u[3];
      eigrot::detail::euler_quat_parts(proper, c1[j], sg * s1[j], c2[j], sg * s2[j], c3[j],
                                       sg * s3[j], w, u);
      o[0][j] = w;
      for (int k = 0; k < 3; ++k) v[k][j] = sv * u[k];
    }
    for (int k = 0; k < 3; ++k)
      for (index_t j = 0; j < B; ++j) o[1 + f.r.p[k]][j] = v[k][j];
    detail::canonical_block(o[0], o[1], o[2], o[3]);
    if constexpr (std::is_same_v<W, T>) {
      wr.write(i0, cnt, o);
    } else {
      T r[4][B];
      for (int k = 0; k < 4; ++k)
        for (index_t j = 0; j < B; ++j) r[k][j] = static_cast<T>(o[k][j]);
      wr.write(i0, cnt, r);
    }
  });
}

template <class T>
void euler_to_matrix(const T* angles, T* out, index_t n, EulerSequence seq,
                     bool passive) noexcept {
  euler_to_matrix_n<3>(angles, out, n, seq, passive);
}

/// Sequences of 1, 2 or 3 axes (eigrot::EulerAxes): `axes.count` angles per
/// element in the input; per element exactly eigrot::euler_to_matrix of them.
template <class T>
void euler_to_matrix(const T* angles, T* out, index_t n, const EulerAxes& axes,
                     bool passive) noexcept {
  if (axes.count == 1)
    euler_to_matrix_n<1>(angles, out, n, axes.seq, passive);
  else if (axes.count == 2)
    euler_to_matrix_n<2>(angles, out, n, axes.seq, passive);
  else
    euler_to_matrix_n<3>(angles, out, n, axes.seq, passive);
}

template <class T>
void euler_to_quat(const T* angles, T* out, index_t n, EulerSequence seq, bool passive) noexcept {
  euler_to_quat_n<3>(angles, out, n, seq, passive);
}

/// Sequences of 1, 2 or 3 axes (eigrot::EulerAxes), as euler_to_matrix.
template <class T>
void euler_to_quat(const T* angles, T* out, index_t n, const EulerAxes& axes,
                   bool passive) noexcept {
  if (axes.count == 1)
    euler_to_quat_n<1>(angles, out, n, axes.seq, passive);
  else if (axes.count == 2)
    euler_to_quat_n<2>(angles, out, n, axes.seq, passive);
  else
    euler_to_quat_n<3>(angles, out, n, axes.seq, passive);
}

namespace euler_detail {
/// extract_euler for a block of cnt <= kBlock matrices: A[k][j] is entry k of
/// the relabelled matrix A of element j (the plan's index table applied, as
/// detail::load_checked_block does with it; the rest of the block padded)
/// and m the row-major matrices themselves. One vectorised pass of
/// euler_args, the block atan2 (middle angle and distance as pairs, then the
/// direct and the other outer angles), one pass of euler_finish; then
/// extract_euler_fallback for the elements euler_args flagged, unless use[j]
/// is false (their outputs are not used). Angles go to ang[k][j], the
/// distance to dist[j]; without Angles only the distance is computed. The
/// same steps as eigrot::detail::extract_euler, so the same results bit for
/// bit. P: the data's precision (eigrot::detail::extract_euler_scalar).
template <bool Proper, bool ZeroFirst, bool Angles, class T, class P = T>
inline void extract_block(const eigrot::detail::EulerPlan& pl, const EulerSequence& seq,
                          bool passive, const T (&A)[9][detail::kBlock], const T* m,
                          index_t cnt, const bool* use, T (&ang)[3][detail::kBlock],
                          T (&dist)[detail::kBlock]) noexcept {
  constexpr index_t B = detail::kBlock;
  const T sg = T(pl.s);
  T my[B], mx[B], dy[B], dx[B], slow[B];
  for (index_t j = 0; j < B; ++j)
    slow[j] = eigrot::detail::euler_args<Proper, ZeroFirst, T, P>(
        A[0][j], A[1][j], A[2][j], A[3][j], A[4][j], A[5][j], A[6][j], A[7][j], A[8][j], sg,
        my[j], mx[j], dy[j], dx[j]);
  T mid[B];
  eigrot::detail::atan2_pair<!Proper>(my, mx, mid, dist);
  if constexpr (Angles) {
    // The direct angle and its rounding error, then the other from (cos, sin)
    // of it as returned (rounded to P), as eigrot::detail::extract_euler does.
    static_assert(std::is_same_v<T, double>, "extracted in double (float data too)");
    T direct[B], res[B], other[B], oy[B], ox[B];
    eigrot::detail::atan2_accurate_res(dy, dx, direct, res);
    for (index_t j = 0; j < B; ++j) {
      T cd, sd;
      eigrot::detail::direct_rotated<P>(direct[j], res[j], dx[j], dy[j], cd, sd);
      eigrot::detail::other_args<Proper, ZeroFirst>(sd, cd, A[3][j], A[4][j], A[5][j], A[6][j],
                                                    A[7][j], A[8][j], oy[j], ox[j]);
    }
    eigrot::detail::atan2(oy, ox, other);
    for (index_t j = 0; j < B; ++j)
      eigrot::detail::euler_finish(sg, other[j], mid[j], direct[j], ang[0][j], ang[1][j],
                                   ang[2][j]);
  }
  if (eigrot::detail::any_flag(slow)) {
    for (index_t j = 0; j < cnt; ++j)
      if (slow[j] != T(0) && use[j]) {
        const Vec3<T> v =
            eigrot::detail::extract_euler_fallback<T, P>(load_mat(m + 9 * j), seq, passive,
                                                         dist[j]);
        for (int k = 0; k < 3; ++k) ang[k][j] = v[k];
      }
  }
}

template <bool Angles, class T, class P = T>
inline void extract_block(const eigrot::detail::EulerPlan& pl, const EulerSequence& seq,
                          bool passive, const T (&A)[9][detail::kBlock], const T* m,
                          index_t cnt, const bool* use, T (&ang)[3][detail::kBlock],
                          T (&dist)[detail::kBlock]) noexcept {
  if (cnt < detail::kBlock / 2) {
    // A short batch (or tail): the single-rotation function (the same results)
    // costs less than a whole padded block.
    for (index_t j = 0; j < cnt; ++j)
      if (use[j]) {
        const Vec3<T> v =
            eigrot::detail::extract_euler<T, P>(load_mat(m + 9 * j), seq, passive, dist[j]);
        for (int k = 0; k < 3; ++k) ang[k][j] = v[k];
      }
    return;
  }
  if (!pl.proper) {
    if (pl.zero_first)
      extract_block<false, true, Angles, T, P>(pl, seq, passive, A, m, cnt, use, ang, dist);
    else
      extract_block<false, false, Angles, T, P>(pl, seq, passive, A, m, cnt, use, ang, dist);
  } else {
    if (pl.zero_first)
      extract_block<true, true, Angles, T, P>(pl, seq, passive, A, m, cnt, use, ang, dist);
    else
      extract_block<true, false, Angles, T, P>(pl, seq, passive, A, m, cnt, use, ang, dist);
  }
}

/// What extract_block needs of a block of cnt <= kBlock row-major matrices
/// at m: the relabelled entries (the plan's index table pl.idx) by
/// detail::load_checked_block and accept[j] = !check ||
/// acceptable_rotation(M_j); for a short block, which extract_block does
/// element by element, only accept, element by element too. slow[j]:
/// whether the relabelled matrix needs the nearest rotation first
/// (eigrot::detail::needs_nearest_rotation, as eigrot::matrix_to_euler
/// tests it; P: the data's precision).
template <class T, class P = T>
inline void load_block(const T* m, index_t cnt, bool check, const eigrot::detail::EulerPlan& pl,
                       T (&a)[9][detail::kBlock], bool (&accept)[detail::kBlock],
                       T (&slow)[detail::kBlock]) noexcept {
  if (cnt < detail::kBlock / 2) {
    for (index_t j = 0; j < cnt; ++j) {
      accept[j] = !check || acceptable_rotation(load_mat(m + 9 * j));
      T e[9];
      for (int k = 0; k < 9; ++k) e[k] = m[9 * j + pl.idx[k]];
      slow[j] = eigrot::detail::needs_nearest_rotation<T, P>(e) ? T(1) : T(0);
    }
    for (index_t j = cnt; j < detail::kBlock; ++j) slow[j] = T(0);
    return;
  }
  const auto idx = [&pl](int k) { return pl.idx[k]; };
  detail::load_checked_block<T, decltype(idx), P>(m, cnt, check, a, accept, slow, idx);
}

/// Store a block's angles: elements with use[j] false get NaN and are
/// counted in st, the others are stored and, within atol of gimbal lock,
/// counted in gimbal.
template <class T>
inline void store_block(const T (&ang)[3][detail::kBlock], const T (&dist)[detail::kBlock],
                        const bool* use, index_t i0, index_t cnt, T atol, T* out,
                        BatchStatus& st, BatchStatus& gimbal) noexcept {
  bool all_used = true, any_lock = false;
  for (index_t j = 0; j < cnt; ++j) {
    all_used &= use[j];
    any_lock |= use[j] && dist[j] <= atol;  // dist[j] is set only where use[j]
  }
  if (all_used && !any_lock) {  // the common case, without a branch per element
    detail::store_aos(out + 3 * i0, cnt, ang);
    return;
  }
  for (index_t j = 0; j < cnt; ++j) {
    const index_t i = i0 + j;
    if (!use[j]) {
      st.flag(i);
      detail::store_nan(out + 3 * i, 3);
      continue;
    }
    for (int k = 0; k < 3; ++k) out[3 * i + k] = ang[k][j];
    if (dist[j] <= atol) gimbal.flag(i);
  }
}
}  // namespace euler_detail

namespace euler_detail {
/// A float kernel computed in double (detail::for_each_widened_output): f(in,
/// out, cnt, status, gimbal), the double kernel, on each widened chunk, its
/// KO outputs per element rounded once, the statuses merged at the chunk's
/// offset.
template <std::size_t KI, std::size_t KO, class T, class F>
inline BatchStatus widened(const T* in, T* out, index_t n, BatchStatus& gimbal, F&& f) noexcept {
  using W = eigrot::detail::work_t<T>;
  BatchStatus st;
  detail::for_each_widened_output<KI, KO>(in, out, n,
                                          [&](index_t i0, index_t cnt, const W* a, W* o) {
                                            BatchStatus s, g;
                                            f(a, o, cnt, s, g);
                                            st.merge(s, i0);
                                            gimbal.merge(g, i0);
                                          });
  return st;
}

/// batch::matrix_to_euler in precision T for data of precision P.
template <class T, class P>
BatchStatus matrix_to_euler_impl(const T* m, T* out, index_t n, EulerSequence seq, bool passive,
                                 bool check, T atol, BatchStatus& gimbal) noexcept {
  BatchStatus st;
  constexpr index_t B = detail::kBlock;
  const eigrot::detail::EulerPlan pl = eigrot::detail::euler_plan(seq, passive);
  bool accept[B];
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T a[9][B];
    const T* mb = m + 9 * i0;
    // The rotation test on M itself; slow: matrices off a rotation by more
    // than rounding, which get the angles of their nearest rotation, as
    // eigrot::matrix_to_euler (the test on the relabelled entries, computed
    // with the rotation test's Gram entries; the rare matrices it flags are
    // corrected in a copy of the block, relabelled again).
    T slow[B];
    euler_detail::load_block<T, P>(mb, cnt, check, pl, a, accept, slow);
    T fixed[B][9];
    if (eigrot::detail::any_flag(slow)) {
      for (index_t i = 0; i < cnt; ++i)
        for (int k = 0; k < 9; ++k) fixed[i][k] = mb[9 * i + k];
      for (index_t j = 0; j < cnt; ++j)
        if (slow[j] != T(0)) eigrot::detail::nearest_rotation_steps(fixed[j]);
      mb = &fixed[0][0];
      if (cnt >= B / 2) detail::load_matrices_soa(mb, cnt, a, [&pl](int k) { return pl.idx[k]; });
    }
    T ang[3][B], dist[B];
    euler_detail::extract_block<true, T, P>(pl, seq, passive, a, mb, cnt, accept, ang, dist);
    euler_detail::store_block(ang, dist, accept, i0, cnt, atol, out, st, gimbal);
  }
  return st;
}
}  // namespace euler_detail

/// `check`: count (and set to NaN) matrices that are clearly no rotation
/// (eigrot::acceptable_rotation, by detail::load_checked_block); returned.
/// Gimbal-lock elements: `gimbal`. Blocked (euler_detail::extract_block).
/// float: computed in double (euler_detail::widened), locked where float's
/// rounding level says so, rounded once, as eigrot::matrix_to_euler.
template <class T>
BatchStatus matrix_to_euler(const T* m, T* out, index_t n, EulerSequence seq, bool passive,
                            bool check, T atol, BatchStatus& gimbal) noexcept {
  using W = eigrot::detail::work_t<T>;
  if constexpr (!std::is_same_v<W, T>) {
    return euler_detail::widened<9, 3>(
        m, out, n, gimbal, [&](const W* a, W* o, index_t c, BatchStatus& s, BatchStatus& g) {
          s = euler_detail::matrix_to_euler_impl<W, T>(a, o, c, seq, passive, check, W(atol), g);
        });
  } else {
    return euler_detail::matrix_to_euler_impl<T, T>(m, out, n, seq, passive, check, atol, gimbal);
  }
}

namespace euler_detail {
/// batch::quat_to_euler in precision T for data of precision P. Each
/// block's matrices are computed in one vectorised pass of
/// quat_to_matrix_entries (the arithmetic of eigrot::quat_to_matrix); the
/// quaternions that need rescaling (|q|^2 outside [sq_low, sq_high]: 1e300,
/// 1e-300, zero, inf, NaN) are redone from load_quat_scaled. Then
/// euler_detail::extract_block, on the entries relabelled by the plan.
template <class T, class P>
BatchStatus quat_to_euler_impl(const T* q, T* out, index_t n, EulerSequence seq, bool passive,
                               T atol, BatchStatus& gimbal) noexcept {
  BatchStatus st;
  constexpr index_t B = detail::kBlock;
  if (n < B / 2) {
    // A short batch: element by element, as extract_block and store_block do
    // below B / 2, without the padded block's vectorised passes; the same
    // arithmetic (quat_to_matrix_entries, then detail::extract_euler).
    for (index_t j = 0; j < n; ++j) {
      const T* qj = q + 4 * j;
      T e[9];
      const T n2 = eigrot::detail::quat_to_matrix_entries(qj[0], qj[1], qj[2], qj[3], e);
      Mat3<T> M = load_mat(e);
      if (!((n2 >= detail::sq_low<T>) & (n2 <= detail::sq_high<T>))) {
        const Quat<T> a = detail::load_quat_scaled(qj);
        if (quat_squared_norm(a) == T(0)) {  // reported, NaN out
          st.flag(j);
          detail::store_nan(out + 3 * j, 3);
          continue;
        }
        M = eigrot::quat_to_matrix(a);
      }
      T dist;
      store_vec(eigrot::detail::extract_euler<T, P>(M, seq, passive, dist), out + 3 * j);
      if (dist <= atol) gimbal.flag(j);
    }
    return st;
  }
  const eigrot::detail::EulerPlan pl = eigrot::detail::euler_plan(seq, passive);
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T qw[B], qx[B], qy[B], qz[B];
    detail::load_quat_block(q + 4 * i0, cnt, qw, qx, qy, qz);
    T e[9][B], slow[B];
    for (index_t j = 0; j < B; ++j) {
      T ej[9];
      const T n2 = eigrot::detail::quat_to_matrix_entries(qw[j], qx[j], qy[j], qz[j], ej);
      slow[j] = ((n2 >= detail::sq_low<T>) & (n2 <= detail::sq_high<T>)) ? T(0) : T(1);
      for (int k = 0; k < 9; ++k) e[k][j] = ej[k];
    }
    bool nonzero[B];
    for (index_t j = 0; j < B; ++j) nonzero[j] = true;
    if (eigrot::detail::any_flag(slow)) {
      for (index_t j = 0; j < cnt; ++j) {
        if (slow[j] == T(0)) continue;
        // 1e300 and 1e-300 quaternions are rescaled (the rotation is unchanged)
        const Quat<T> a = detail::load_quat_scaled(q + 4 * (i0 + j));
        nonzero[j] = quat_squared_norm(a) != T(0);
        const Mat3<T> mj = nonzero[j] ? eigrot::quat_to_matrix(a) : Mat3<T>::Identity().eval();
        for (int k = 0; k < 9; ++k) e[k][j] = mj(k / 3, k % 3);
      }
    }
    T mats[9 * B];  // row-major, for extract_block's element-by-element paths
    for (index_t j = 0; j < cnt; ++j)
      for (int k = 0; k < 9; ++k) mats[9 * j + k] = e[k][j];
    T a[9][B];
    for (int k = 0; k < 9; ++k)
      for (index_t j = 0; j < B; ++j) a[k][j] = e[pl.idx[k]][j];
    T ang[3][B], dist[B];
    euler_detail::extract_block<true, T, P>(pl, seq, passive, a, mats, cnt, nonzero, ang, dist);
    euler_detail::store_block(ang, dist, nonzero, i0, cnt, atol, out, st, gimbal);
  }
  return st;
}
}  // namespace euler_detail

/// Zero quaternions get NaN and are counted in the returned status (see
/// euler_detail::quat_to_euler_impl). float: computed in double, rounded
/// once (as matrix_to_euler).
template <class T>
BatchStatus quat_to_euler(const T* q, T* out, index_t n, EulerSequence seq, bool passive, T atol,
                          BatchStatus& gimbal) noexcept {
  using W = eigrot::detail::work_t<T>;
  if constexpr (!std::is_same_v<W, T>) {
    return euler_detail::widened<4, 3>(
        q, out, n, gimbal, [&](const W* a, W* o, index_t c, BatchStatus& s, BatchStatus& g) {
          s = euler_detail::quat_to_euler_impl<W, T>(a, o, c, seq, passive, W(atol), g);
        });
  } else {
    return euler_detail::quat_to_euler_impl<T, T>(q, out, n, seq, passive, atol, gimbal);
  }
}

/// Blocked like matrix_to_euler, the distance only.
template <class T>
void is_gimbal_lock(const T* m, bool* out, index_t n, EulerSequence seq, bool passive,
                    T atol) noexcept {
  using W = eigrot::detail::work_t<T>;
  if constexpr (!std::is_same_v<W, T>) {  // float: in double, as matrix_to_euler
    detail::for_each_widened_chunk<9>(m, n, [&](index_t i0, index_t cnt, const W* a) {
      is_gimbal_lock<W>(a, out + i0, cnt, seq, passive, W(atol));
    });
    return;
  }
  constexpr index_t B = detail::kBlock;
  const eigrot::detail::EulerPlan pl = eigrot::detail::euler_plan(seq, passive);
  bool use[B];
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T a[9][B];
    T slow[B];  // (unused: the distance of M itself)
    euler_detail::load_block(m + 9 * i0, cnt, false, pl, a, use, slow);  // (use: all true)
    T ang[3][B], dist[B];
    euler_detail::extract_block<false>(pl, seq, passive, a, m + 9 * i0, cnt, use, ang, dist);
    for (index_t j = 0; j < cnt; ++j) out[i0 + j] = dist[j] <= atol;
  }
}

template <class T>
void opk_to_matrix(const T* opk, T* out, index_t n) noexcept {
  euler_to_matrix(opk, out, n, opk_sequence, true);
}

template <class T>
void opk_to_quat(const T* opk, T* out, index_t n) noexcept {
  euler_to_quat(opk, out, n, opk_sequence, true);
}

template <class T>
BatchStatus matrix_to_opk(const T* m, T* out, index_t n, bool check, T atol,
                          BatchStatus& gimbal) noexcept {
  return matrix_to_euler(m, out, n, opk_sequence, true, check, atol, gimbal);
}

template <class T>
BatchStatus quat_to_opk(const T* q, T* out, index_t n, T atol, BatchStatus& gimbal) noexcept {
  return quat_to_euler(q, out, n, opk_sequence, true, atol, gimbal);
}

}  // namespace eigrot::batch
