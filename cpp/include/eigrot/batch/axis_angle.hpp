// eigrot/batch/axis_angle.hpp - batch kernels of eigrot/axis_angle.hpp:
// axis-angle and rotation vectors to and from quaternions and matrices
// (conventions: eigrot/batch.hpp). Blocked (eigrot/batch/block.hpp): the
// sines and cosines of a block's half angles in one vectorised pass of
// eigrot/detail/half_angle.hpp (from theta^2, no argument reduction), of
// eigrot/detail/sincos.hpp for what half_angle does not cover; the
// extractions their arctangents with eigrot/detail/atan2.hpp. Per element
// exactly the single-rotation functions.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>

#include "../axis_angle.hpp"
#include "../detail/atan2.hpp"
#include "../detail/block_util.hpp"
#include "../detail/half_angle.hpp"
#include "../detail/sincos.hpp"
#include "../matrix.hpp"
#include "../quaternion.hpp"
#include "../types.hpp"
#include "block.hpp"
#include "elements.hpp"
#include "quaternion.hpp"

// Marks the batch layer (tests/cpp/CMakeLists.txt: no single-rotation header
// may pull it in).
#define EIGROT_BATCH_LAYER 1

namespace eigrot::batch {

namespace detail {
/// The elements that the half-angle polynomials leave to sincos (slow[j] !=
/// 0; the angles of axis_angle_blocked, the norms of rotvec_blocked):
/// c[j], s[j] = cos, sin(t[j] / 2), the others untouched. Few of them: one by
/// one; more than a quarter of the block: a block sincos, taken where slow.
template <class T, std::size_t B>
EIGROT_COLD void half_angle_redo(const T (&t)[B], const T (&slow)[B], index_t cnt, T (&c)[B],
                                 T (&s)[B]) noexcept {
  index_t many = 0;
  for (index_t j = 0; j < cnt; ++j) many += slow[j] != T(0);
  if (4 * many <= static_cast<index_t>(B)) {
    for (index_t j = 0; j < cnt; ++j)
      if (slow[j] != T(0)) eigrot::detail::sincos(T(0.5) * t[j], s[j], c[j]);
    return;
  }
  T h[B], sb[B], cb[B];
  for (std::size_t j = 0; j < B; ++j) h[j] = T(0.5) * t[j];
  eigrot::detail::sincos(h, sb, cb);
  for (std::size_t j = 0; j < B; ++j) {
    const bool use = slow[j] != T(0);
    c[j] = use ? cb[j] : c[j];
    s[j] = use ? sb[j] : s[j];
  }
}

/// Blocked axis-angle conversions (see the file comment): load a block's
/// axes and angles; the axes' squared norms (the axes rescaled,
/// load_axis_scaled, where they are outside [sq_low, sq_high]); c and s of
/// the half angles by one vectorised sincos of the block; then the
/// quaternion (c, (s / |u|) u, detail::axis_scaled) of every
/// element in one vectorised loop, which `finish(q, o)` turns into the K
/// outputs (a matrix or the canonical quaternion). A zero axis gives the
/// identity for a zero angle, else NaN (reported unless the angle is NaN).
/// A block is loaded completely before anything is stored.
/// Per element exactly axis_angle_to_matrix / axis_angle_to_quat (for axes
/// that need no rescaling).
template <std::size_t K, class T, class F>
inline BatchStatus axis_angle_blocked(const T* axis, index_t axis_step, const T* angle,
                                      index_t angle_step, T* out, index_t n, F&& finish) noexcept {
  BatchStatus st;
  constexpr index_t B = kBlock;
  BlockWriter<T> wr(out, static_cast<index_t>(K) * n);
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T u[3][B], n2[B], t[B], c[B], s[B], odd[B];
    if (axis_step == 3) prefetch_ahead<3>(axis + 3 * i0);
    if (angle_step == 1) prefetch_ahead<1>(angle + i0);
    for (index_t j = 0; j < cnt; ++j) {
      const T* a = axis + (i0 + j) * axis_step;
      u[0][j] = a[0], u[1][j] = a[1], u[2][j] = a[2];
      t[j] = angle[(i0 + j) * angle_step];
    }
    if (cnt < B) {  // the last block: pad it
      for (index_t j = cnt; j < B; ++j) u[0][j] = T(1), u[1][j] = u[2][j] = t[j] = T(0);
    }
    for (index_t j = 0; j < B; ++j) {
      n2[j] = eigrot::detail::squared_norm3(u[0][j], u[1][j], u[2][j]);
      odd[j] = ((n2[j] >= sq_low<T>) & (n2[j] <= sq_high<T>)) ? T(0) : T(1);
    }
    if (eigrot::detail::any_flag(odd)) {  // tiny, huge, zero, inf, NaN: rescale
      for (index_t j = 0; j < cnt; ++j) {
        if (odd[j] == T(0)) continue;
        const Vec3<T> a = load_axis_scaled(axis + (i0 + j) * axis_step);
        u[0][j] = a[0], u[1][j] = a[1], u[2][j] = a[2];
        n2[j] = eigrot::detail::squared_norm3(a[0], a[1], a[2]);
      }
    }
    T h[B];
    for (index_t j = 0; j < B; ++j) h[j] = T(0.5) * t[j];
    eigrot::detail::sincos(h, s, c);
    T q[4][B];
    for (index_t j = 0; j < B; ++j) {
      q[0][j] = c[j];
      for (int k = 0; k < 3; ++k) q[1 + k][j] = eigrot::detail::axis_scaled(u[k][j], s[j], n2[j]);
    }
    T o[K][B];
    T(&res)[K][B] = finish(q, o);
    for (index_t j = 0; j < cnt; ++j) {
      if (n2[j] != T(0)) continue;
      // zero axis: the identity for a zero angle, else NaN
      const bool ident = t[j] == T(0);
      if (!ident && !(t[j] != t[j])) st.flag(i0 + j);  // a NaN angle is NaN in, NaN out
      for (std::size_t k = 0; k < K; ++k)  // identity: entries 0, 4, 8 or w = 1
        res[k][j] = ident ? (k % 4 == 0 ? T(1) : T(0)) : nan_v<T>;
    }
    wr.write(i0, cnt, res);
  }
  return st;
}

/// rotvec_blocked's elements outside half_angle's range (slow[j] != 0):
/// q[.][j] = detail::rotvec_quat's sqrt + sincos path (safe_norm, then
/// half_angle_redo's sincos of theta / 2).
template <class T, std::size_t B>
EIGROT_COLD void rotvec_redo(const T (&v)[3][B], const T (&slow)[B], index_t cnt,
                             T (&q)[4][B]) noexcept {
  T theta[B] = {}, c[B] = {}, s[B] = {};
  for (index_t j = 0; j < cnt; ++j)
    if (slow[j] != T(0)) theta[j] = eigrot::detail::safe_norm(Vec3<T>(v[0][j], v[1][j], v[2][j]));
  half_angle_redo(theta, slow, cnt, c, s);
  for (index_t j = 0; j < cnt; ++j) {
    if (slow[j] == T(0)) continue;
    const Quat<T> qj =
        eigrot::detail::rotvec_quat_cs(Vec3<T>(v[0][j], v[1][j], v[2][j]), theta[j], c[j], s[j]);
    q[0][j] = qj.w(), q[1][j] = qj.x(), q[2][j] = qj.y(), q[3][j] = qj.z();
  }
}

/// Blocked rotation-vector conversions: a block's vectors, their squared
/// norms and one vectorised half_angle pass (eigrot/detail/half_angle.hpp:
/// no sqrt, no division), giving the quaternion (c, f r) of every element,
/// which `finish(q, o)` turns into the K outputs. The elements half_angle
/// does not cover (|r| > 4, inf, NaN, a half turn) are redone by the sqrt +
/// sincos path (rotvec_redo).
/// Per element exactly detail::rotvec_quat (rotvec_to_quat / _matrix).
template <std::size_t K, class T, class F>
inline void rotvec_blocked(const T* r, T* out, index_t n, F&& finish) noexcept {
  constexpr index_t B = kRotvecBlock;
  BlockWriter<T> wr(out, static_cast<index_t>(K) * n);
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T v[3][B];
    const T* in = r + 3 * i0;
    prefetch_ahead<3 * kRotvecBlock / kBlock>(in);
    for (index_t j = 0; j < cnt; ++j)
      for (index_t k = 0; k < 3; ++k) v[k][j] = in[3 * j + k];
    if (cnt < B) {  // the last block: pad it
      for (index_t j = cnt; j < B; ++j) v[0][j] = v[1][j] = v[2][j] = T(0);
    }
    T c[B], f[B], slow[B];
    for (index_t j = 0; j < B; ++j)
      slow[j] = eigrot::detail::half_angle(
          eigrot::detail::squared_norm3(v[0][j], v[1][j], v[2][j]), c[j], f[j]);
    T q[4][B];
    for (index_t j = 0; j < B; ++j) {
      q[0][j] = c[j];
      for (int k = 0; k < 3; ++k) q[1 + k][j] = f[j] * v[k][j];
    }
    if (eigrot::detail::any_flag(slow)) rotvec_redo(v, slow, cnt, q);
    T o[K][B];
    wr.write(i0, cnt, finish(q, o));
  }
}

/// The blocks' finishers: the K outputs of a block of quaternions q, in o
/// or (quat_canonical) in q itself (no copy); returns the one holding them.
/// The matrices of a block of quaternions (eigrot::quat_to_matrix).
template <class T, std::size_t N>
inline T (&matrix_block(T (&q)[4][N], T (&o)[9][N]) noexcept)[9][N] {
  for (std::size_t j = 0; j < N; ++j) {
    T e[9];
    eigrot::detail::quat_to_matrix_entries(q[0][j], q[1][j], q[2][j], q[3][j], e);
    for (int k = 0; k < 9; ++k) o[k][j] = e[k];
  }
  return o;
}
/// The canonical quaternions of a block (eigrot::quat_canonical), in place.
template <class T, std::size_t N>
inline T (&canonical_quat_block(T (&q)[4][N], T (&)[4][N]) noexcept)[4][N] {
  canonical_block(q[0], q[1], q[2], q[3]);
  return q;
}
}  // namespace detail

namespace detail {
/// The axis-angle conversions: axis_angle_blocked with the finisher `fin` of
/// the working precision. float: computed in double (eigrot::detail::work_t,
/// as the single functions), chunks of kWideChunk axes and angles widened (a
/// broadcast one once), the double kernel run on them, its K outputs per
/// element of the chunk given to put(out, cnt, o) to round (out: the chunk's
/// first output).
template <std::size_t K, class T, class Fin, class Put>
inline BatchStatus axis_angle_any(const T* axis, index_t axis_step, const T* angle,
                                  index_t angle_step, T* out, index_t n, Fin&& fin,
                                  Put&& put) noexcept {
  using W = eigrot::detail::work_t<T>;
  if constexpr (std::is_same_v<W, T>) {
    static_cast<void>(put);
    return axis_angle_blocked<K>(axis, axis_step, angle, angle_step, out, n, fin);
  } else {
    constexpr index_t C = kWideChunk;
    BatchStatus st;
    for (index_t i0 = 0; i0 < n; i0 += C) {
      const index_t cnt = std::min(C, n - i0);
      W u[3 * static_cast<std::size_t>(C)], t[C], o[K * static_cast<std::size_t>(C)];
      const index_t nu = axis_step == 0 ? 3 : 3 * cnt, nt = angle_step == 0 ? 1 : cnt;
      const T* ai = axis + i0 * axis_step;  // (steps 0 or 3 and 0 or 1: dense)
      const T* ti = angle + i0 * angle_step;
      for (index_t j = 0; j < nu; ++j) u[j] = W(ai[j]);
      for (index_t j = 0; j < nt; ++j) t[j] = W(ti[j]);
      st.merge(axis_angle_blocked<K>(u, axis_step == 0 ? 0 : 3, t, angle_step == 0 ? 0 : 1, o,
                                     cnt, fin),
               i0);
      put(out + static_cast<index_t>(K) * i0, cnt, static_cast<const W*>(o));
    }
    return st;
  }
}
}  // namespace detail

/// float: computed in double and rounded once, as eigrot::axis_angle_to_matrix.
template <class T>
BatchStatus axis_angle_to_matrix(const T* axis, index_t axis_step, const T* angle,
                                 index_t angle_step, T* out, index_t n) noexcept {
  using W = eigrot::detail::work_t<T>;
  return detail::axis_angle_any<9>(
      axis, axis_step, angle, angle_step, out, n, detail::matrix_block<W, detail::kBlock>,
      [](T* o, index_t cnt, const W* w) { detail::store_rounded(w, o, 9 * cnt); });
}

/// float: computed in double and rounded once (eigrot::detail::rounded_quat),
/// as eigrot::axis_angle_to_quat.
template <class T>
BatchStatus axis_angle_to_quat(const T* axis, index_t axis_step, const T* angle,
                               index_t angle_step, T* out, index_t n) noexcept {
  using W = eigrot::detail::work_t<T>;
  return detail::axis_angle_any<4>(
      axis, axis_step, angle, angle_step, out, n, detail::canonical_quat_block<W, detail::kBlock>,
      [](T* o, index_t cnt, const W* w) { detail::store_rounded_quats(w, o, cnt); });
}


namespace detail {
/// Blocked quat_to_axis_angle (see the file comment): a block's quaternions
/// in structure-of-arrays locals, one vectorised pass that does
/// eigrot::quat_to_axis_angle's steps before its atan2 (quat_axis_parts) for
/// the common case, one vectorised atan2 of the block (eigrot/detail/atan2.hpp),
/// one vectorised pass of quat_axis_finish; then f(i, axis, angle) per
/// element. The common case is the one where those steps need no branch:
/// |q|^2 well inside [sq_low, sq_high] (load_quat_scaled does not rescale; a
/// factor 4 of margin covers the order of the sum), s != 0 (quat_canonical
/// only looks at its sign) and |v|^2 inside quat_axis_parts' direct range, or
/// v = 0.
/// The others (zero, NaN, tiny or huge q, s = 0, ...) take the element-wise
/// path, eigrot::quat_to_axis_angle of the rescaled q; zero quaternions go
/// to zero(i) instead and are counted in the returned status. Either way
/// per element exactly eigrot::quat_to_axis_angle (the same operations in
/// the same order); a block is loaded before anything is stored.
///
/// float: computed in double (eigrot::detail::work_t), as the single
/// function: chunks of the quaternions widened and the double steps run on
/// them, f receiving the double axis and angle (its outputs round them once).
template <class T, class G, class F>
inline BatchStatus quat_axis_angle_blocked(const T* q, index_t n, G&& zero, F&& f) noexcept {
  using W = eigrot::detail::work_t<T>;
  if constexpr (!std::is_same_v<W, T>) {
    BatchStatus st;
    for_each_widened_chunk<4>(q, n, [&](index_t i0, index_t cnt, const W* qd) {
      st.merge(quat_axis_angle_blocked(
                   qd, cnt, [&](index_t j) { zero(i0 + j); },
                   [&](index_t j, const Vec3<W>& u, W t) { f(i0 + j, u, t); }),
               i0);
    });
    return st;
  }
  using eigrot::detail::select_neg;
  BatchStatus st;
  constexpr index_t B = kBlock;
  // quat_axis_parts' direct range of |v|^2
  constexpr T lo = std::numeric_limits<T>::min() / std::numeric_limits<T>::epsilon();
  constexpr T hi = std::numeric_limits<T>::max() / T(8);
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T qw[B], qx[B], qy[B], qz[B];
    load_quat_block(q + 4 * i0, cnt, qw, qx, qy, qz);
    T vx[B], vy[B], vz[B], nv[B], w[B], slow[B];
    for (index_t j = 0; j < B; ++j) {
      const T n2 = (qw[j] * qw[j] + qx[j] * qx[j]) + (qy[j] * qy[j] + qz[j] * qz[j]);
      // quat_canonical for s != 0: negate (and + 0, as it does) when s < 0
      const T sg = select_neg(qw[j], T(-1), T(1));
      const T cx = sg * qx[j] + T(0), cy = sg * qy[j] + T(0), cz = sg * qz[j] + T(0);
      const T v2 = (cx * cx + cy * cy) + cz * cz;  // quat_axis_parts' order
      vx[j] = cx, vy[j] = cy, vz[j] = cz;
      w[j] = sg * qw[j] + T(0);
      nv[j] = std::sqrt(v2);
      const bool ok = (n2 >= T(4) * sq_low<T>) & (n2 <= T(0.25) * sq_high<T>) & (qw[j] != T(0)) &
                      (((v2 >= lo) & (v2 <= hi)) | ((cx == T(0)) & (cy == T(0)) & (cz == T(0))));
      slow[j] = ok ? T(0) : T(1);
    }
    T a[B];
    eigrot::detail::atan2_accurate(nv, w, a);
    T ux[B], uy[B], uz[B], t[B];
    for (index_t j = 0; j < B; ++j) {  // quat_axis_finish for finite s
      const T e = T(0) - nv[j];          // sign bit set iff |v| > 0
      ux[j] = select_neg(e, vx[j] / nv[j], T(1));
      uy[j] = select_neg(e, vy[j] / nv[j], T(0));
      uz[j] = select_neg(e, vz[j] / nv[j], T(0));
      t[j] = select_neg(e, T(2) * a[j], T(0));
    }
    for (index_t j = 0; j < cnt; ++j) {
      const index_t i = i0 + j;
      if (slow[j] == T(0)) {
        f(i, Vec3<T>(ux[j], uy[j], uz[j]), t[j]);
        continue;
      }
      const Quat<T> qj = load_quat_scaled(q + 4 * i);
      if (quat_squared_norm(qj) == T(0)) {
        st.flag(i);
        zero(i);
        continue;
      }
      Vec3<T> u;
      T tj;
      eigrot::quat_to_axis_angle(qj, u, tj);
      f(i, u, tj);
    }
  }
  return st;
}
}  // namespace detail

namespace detail {
/// Where the axis-angle and rotation-vector kernels put element i:
/// (i, axis, angle) stores it, nan(i) stores NaN.
template <class T>
struct AxisAngleOut {
  T* axis;
  T* angle;
  /// (S: T, or double for float computed in double, rounded here once)
  template <class S>
  void operator()(index_t i, const Vec3<S>& u, S t) const noexcept {
    store_vec(Vec3<T>(u.template cast<T>()), axis + 3 * i);
    angle[i] = static_cast<T>(t);
  }
  void nan(index_t i) const noexcept {
    store_nan(axis + 3 * i, 3);
    angle[i] = nan_v<T>;
  }
};
template <class T>
struct RotvecOut {
  T* out;
  /// (S: T, or double for float computed in double: the product t u in
  /// double, rounded once, as eigrot::quat_to_rotvec)
  template <class S>
  void operator()(index_t i, const Vec3<S>& u, S t) const noexcept {
    store_vec(Vec3<T>(eigrot::detail::rotvec_of(u, t).template cast<T>()), out + 3 * i);
  }
  void nan(index_t i) const noexcept { store_nan(out + 3 * i, 3); }
};
/// An Out whose element j is element i0 + j of `out` (a widened chunk's).
template <class Out>
struct OffsetOut {
  const Out& out;
  index_t i0;
  template <class S>
  void operator()(index_t j, const Vec3<S>& u, S t) const noexcept {
    out(i0 + j, u, t);
  }
  void nan(index_t j) const noexcept { out.nan(i0 + j); }
};
}  // namespace detail

/// Zero quaternions get NaN and are counted in the returned status.
template <class T>
BatchStatus quat_to_axis_angle(const T* q, T* axis_out, T* angle_out, index_t n) noexcept {
  const detail::AxisAngleOut<T> o{axis_out, angle_out};
  return detail::quat_axis_angle_blocked(q, n, [&o](index_t i) { o.nan(i); }, o);
}

/// float: computed in double and rounded once, as eigrot::rotvec_to_matrix
/// (rotvec_to_quat, memory-bound, keeps float arithmetic).
template <class T>
void rotvec_to_matrix(const T* r, T* out, index_t n) noexcept {
  using W = eigrot::detail::work_t<T>;
  if constexpr (!std::is_same_v<W, T>) {
    detail::for_each_widened_output<3, 9>(r, out, n, [](index_t, index_t cnt, const W* a, W* o) {
      detail::rotvec_blocked<9>(a, o, cnt, detail::matrix_block<W, detail::kRotvecBlock>);
    });
  } else {
    detail::rotvec_blocked<9>(r, out, n, detail::matrix_block<T, detail::kRotvecBlock>);
  }
}

template <class T>
void rotvec_to_quat(const T* r, T* out, index_t n) noexcept {
  detail::rotvec_blocked<4>(r, out, n, detail::canonical_quat_block<T, detail::kRotvecBlock>);
}

namespace detail {
/// matrix_to_axis_angle and matrix_to_rotvec, blocked: a block's quaternions
/// (matrix_quat_block), then the blocked quat_to_axis_angle steps on them,
/// out(i, axis, angle) per element; matrices that fail the rotation test go
/// to out.nan(i) instead and are counted. Per element exactly
/// quat_to_axis_angle(matrix_to_quat(M)), as the single-rotation functions.
/// T: the working precision; P: the data's (float data computed in double).
template <class P, class T, class Out>
inline BatchStatus matrix_axis_angle_impl(const T* m, index_t n, bool check,
                                          const Out& out) noexcept {
  BatchStatus st;
  constexpr index_t B = kBlock;
  auto one = [&out](index_t i, const Quat<T>& q) {
    Vec3<T> u;
    T t;
    eigrot::quat_to_axis_angle(q, u, t);
    out(i, u, t);
  };
  if (n < B / 2) {
    // A short batch: the single-rotation functions' steps (the same results)
    // cost less than a whole padded block.
    for (index_t i = 0; i < n; ++i) {
      const Mat3<T> a = load_mat(m + 9 * i);
      if (check && !acceptable_rotation(a)) {
        st.flag(i);
        out.nan(i);
        continue;
      }
      one(i, eigrot::detail::matrix_to_quat_p<P>(a));
    }
    return st;
  }
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T o[4][B];
    bool accept[B];
    matrix_quat_block<T, P>(m + 9 * i0, cnt, check, o, accept);
    T q[4 * B];
    for (index_t j = 0; j < cnt; ++j)
      for (index_t k = 0; k < 4; ++k) q[4 * j + k] = o[k][j];
    // A quaternion of a rotation is never zero, but with check = false the
    // normalisation of a garbage matrix can give 0 (e.g. 1e300 entries):
    // that is no error here, and gets what eigrot::quat_to_axis_angle gives.
    quat_axis_angle_blocked(
        q, cnt,
        [&](index_t j) { one(i0 + j, load_quat(q + 4 * j)); },
        [&](index_t j, const auto& u, auto t) { out(i0 + j, u, t); });
    for (index_t j = 0; j < cnt; ++j)
      if (!accept[j]) {
        st.flag(i0 + j);
        out.nan(i0 + j);
      }
  }
  return st;
}

/// The same for data of type T; float computed in double throughout
/// (for_each_widened_chunk; out rounds the double axis and angle once), as
/// the single functions.
template <class T, class Out>
inline BatchStatus matrix_axis_angle_blocked(const T* m, index_t n, bool check,
                                             const Out& out) noexcept {
  using W = eigrot::detail::work_t<T>;
  if constexpr (!std::is_same_v<W, T>) {
    BatchStatus st;
    for_each_widened_chunk<9>(m, n, [&](index_t i0, index_t cnt, const W* a) {
      const OffsetOut<Out> o{out, i0};
      st.merge(matrix_axis_angle_impl<T>(a, cnt, check, o), i0);
    });
    return st;
  } else {
    return matrix_axis_angle_impl<T>(m, n, check, out);
  }
}
}  // namespace detail

template <class T>
BatchStatus matrix_to_axis_angle(const T* m, T* axis_out, T* angle_out, index_t n,
                                 bool check = true) noexcept {
  return detail::matrix_axis_angle_blocked(m, n, check,
                                           detail::AxisAngleOut<T>{axis_out, angle_out});
}

template <class T>
BatchStatus matrix_to_rotvec(const T* m, T* out, index_t n, bool check = true) noexcept {
  return detail::matrix_axis_angle_blocked(m, n, check, detail::RotvecOut<T>{out});
}

/// Zero quaternions get NaN and are counted in the returned status. Blocked
/// like quat_to_axis_angle; per element exactly eigrot::quat_to_rotvec.
template <class T>
BatchStatus quat_to_rotvec(const T* q, T* out, index_t n) noexcept {
  const detail::RotvecOut<T> o{out};
  return detail::quat_axis_angle_blocked(q, n, [&o](index_t i) { o.nan(i); }, o);
}

}  // namespace eigrot::batch
