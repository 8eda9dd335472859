// eigrot/batch/algebra.hpp - batch kernels of eigrot/algebra.hpp.
//
// The conventions of the batch layer (eigrot/batch.hpp): raw pointers, an
// input `step` per broadcastable argument (its element size, or 0 to
// broadcast one element), dense outputs, no throwing, no allocation; inputs
// that violate a precondition (a zero quaternion or vector, a matrix that is
// no rotation) give NaN and are counted in the returned BatchStatus. Each
// element is loaded completely before its result is stored (in-place use is
// safe). Quaternions and vectors are rescaled by a power of two first when
// their squared norm would underflow or overflow (load_quat_scaled), so any
// finite non-zero input works.
//
// Element by element, calling the single-rotation functions: results are
// those of eigrot/algebra.hpp bit for bit (and the AVX2 copy of the
// extension runs the same IEEE operations).
#pragma once

// Marks the batch layer (tests/cpp/CMakeLists.txt: no single-rotation header
// may pull it in).
#define EIGROT_BATCH_LAYER 1

#include <algorithm>
#include <cmath>

#include "../algebra.hpp"
#include "block.hpp"
#include "elements.hpp"
#include "quaternion.hpp"  // batch::matrix_to_quat
#include "../types.hpp"

namespace eigrot::batch {

namespace detail {
/// 2^e exactly as a T factor for the exponent shifts of the log.
template <class T>
inline constexpr T kLn2 = T(0.693147180559945309417232121458176568L);

/// Flag element i of a two-argument kernel: `which` is 0 when the first
/// argument is bad, else 1; *first_arg gets it for the first bad element.
inline void flag2(BatchStatus& st, index_t i, int which, int* first_arg) noexcept {
  if (st.count == 0 && first_arg) *first_arg = which;
  st.flag(i);
}
}  // namespace detail

/// exp(q) for each element (any q; no precondition).
template <class T>
void quat_exp(const T* q, T* out, index_t n) noexcept {
  for (index_t i = 0; i < n; ++i) store_quat(eigrot::quat_exp(load_quat(q + 4 * i)), out + 4 * i);
}

/// log(q) for each element; zero q are reported (NaN out).
template <class T>
BatchStatus quat_log(const T* q, T* out, index_t n) noexcept {
  return detail::for_each_nonzero_quat<4>(q, 4, n, out, [out](index_t i, const Quat<T>& a, int e) {
    Quat<T> r = eigrot::quat_log(a);  // log(2^e a) = log(a) + (e ln 2, 0)
    if (e != 0) r.w() += T(e) * detail::kLn2<T>;
    store_quat(r, out + 4 * i);
  });
}

/// q^t for each element (q and t broadcast); zero q are reported. Blocked:
/// the fast path of eigrot::quat_power (detail::power_pre / power_post) for a
/// block of kBlock elements as vectorised loops, with the block forms of
/// atan2 and sincos in between; the elements it does not cover (|q| not near
/// 1, v = 0, zero, NaN, large t ln|q|) are redone one by one with the careful
/// path. Bit for bit eigrot::quat_power.
template <class T>
BatchStatus quat_power(const T* q, index_t q_step, const T* t, index_t t_step, T* out,
                       index_t n) noexcept {
  BatchStatus st;
  constexpr index_t B = detail::kBlock;
  constexpr std::size_t Bs = static_cast<std::size_t>(B);
  auto careful = [](const T* e, T tj, T* oj) {  // one element, eigrot::quat_power
    return detail::for_each_nonzero_quat<4>(e, 4, 1, oj, [=](index_t, const Quat<T>& a, int ex) {
      Quat<T> r = eigrot::quat_power(a, tj);
      if (ex != 0) r.coeffs() *= std::exp2(T(ex) * tj);
      store_quat(r, oj);
    });
  };
  if (n < B / 2) {
    // A short batch (one rotation, typically): element by element, the same
    // bits as the block (its fast path is eigrot::quat_power's) without a
    // block padded to B elements (B atan2 and sincos).
    for (index_t i = 0; i < n; ++i)
      st.merge(careful(q + i * q_step, t[i * t_step], out + 4 * i), i);
    return st;
  }
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T w[Bs], x[Bs], y[Bs], z[Bs], tt[Bs];
    for (index_t j = 0; j < cnt; ++j) {
      const T* a = q + (i0 + j) * q_step;
      w[j] = a[0], x[j] = a[1], y[j] = a[2], z[j] = a[3], tt[j] = t[(i0 + j) * t_step];
    }
    for (index_t j = cnt; j < B; ++j) w[j] = T(1), x[j] = y[j] = z[j] = tt[j] = T(0);
    T vn[Bs], rt[Bs], slow[Bs], phi[Bs], arg[Bs], sn[Bs], cs[Bs];
    for (index_t j = 0; j < B; ++j)
      slow[j] = eigrot::detail::power_pre(w[j], x[j], y[j], z[j], tt[j], vn[j], rt[j]);
    eigrot::detail::atan2(vn, w, phi);
    for (index_t j = 0; j < B; ++j) arg[j] = tt[j] * phi[j];
    eigrot::detail::sincos(arg, sn, cs);
    T o[4][Bs];
    for (index_t j = 0; j < B; ++j)
      eigrot::detail::power_post(x[j], y[j], z[j], vn[j], rt[j], sn[j], cs[j], o[0][j],
                                 o[1][j], o[2][j], o[3][j]);
    for (index_t j = 0; j < cnt; ++j)
      for (index_t k = 0; k < 4; ++k) out[4 * (i0 + j) + k] = o[k][j];
    if (eigrot::detail::any_flag(slow)) {
      for (index_t j = 0; j < cnt; ++j) {
        if (slow[j] == T(0)) continue;
        const T e[4] = {w[j], x[j], y[j], z[j]};
        st.merge(careful(e, tt[j], out + 4 * (i0 + j)), i0 + j);
      }
    }
  }
  return st;
}

/// slerp(p, q, t) for each element (all three broadcast). Elements with a zero
/// p or q are reported; *first_arg (if given) says which of the two (0: p,
/// 1: q) was zero in the first one.
template <class T>
BatchStatus quat_slerp(const T* p, index_t p_step, const T* q, index_t q_step, const T* t,
                       index_t t_step, T* out, index_t n, int* first_arg = nullptr) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    const Quat<T> a = detail::load_quat_scaled(p + i * p_step);
    const Quat<T> b = detail::load_quat_scaled(q + i * q_step);
    const bool za = quat_squared_norm(a) == T(0), zb = quat_squared_norm(b) == T(0);
    if (za || zb) {
      detail::flag2(st, i, za ? 0 : 1, first_arg);
      detail::store_nan(out + 4 * i, 4);
      continue;
    }
    store_quat(eigrot::quat_slerp(a, b, t[i * t_step]), out + 4 * i);
  }
  return st;
}

/// Angle between the rotations of p and q for each element; zero p or q reported.
template <class T>
BatchStatus quat_angle(const T* p, index_t p_step, const T* q, index_t q_step, T* out,
                       index_t n, int* first_arg = nullptr) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    const Quat<T> a = detail::load_quat_scaled(p + i * p_step);
    const Quat<T> b = detail::load_quat_scaled(q + i * q_step);
    const bool za = quat_squared_norm(a) == T(0), zb = quat_squared_norm(b) == T(0);
    if (za || zb) {
      detail::flag2(st, i, za ? 0 : 1, first_arg);
      out[i] = nan_v<T>;
      continue;
    }
    out[i] = eigrot::quat_angle(a, b);
  }
  return st;
}

namespace detail {
/// Quaternions of `cnt` matrices (or of one, broadcast, for step 0) through
/// the batch matrix_to_quat with its rotation check; failures counted in st
/// at offset i0 (a failing broadcast matrix fails every element).
template <class T>
inline void block_quats(const T* m, index_t m_step, index_t i0, index_t cnt, bool check,
                        T (&qb)[4 * kBlock], bool (&bad)[kBlock]) noexcept {
  if (m_step == 0) {
    const BatchStatus s1 = eigrot::batch::matrix_to_quat(m, qb, 1, check);
    for (index_t j = 1; j < cnt; ++j)
      for (index_t k = 0; k < 4; ++k) qb[4 * j + k] = qb[k];
    for (index_t j = 0; j < cnt; ++j) bad[j] = s1.count != 0;
    return;
  }
  const BatchStatus s = eigrot::batch::matrix_to_quat(m + 9 * i0, qb, cnt, check);
  for (index_t j = 0; j < cnt; ++j) bad[j] = false;
  if (s.count == 0) return;
  for (index_t j = 0; j < cnt; ++j) {  // rare: which ones (NaN input is no failure)
    T one[4];
    bad[j] = eigrot::batch::matrix_to_quat(m + 9 * (i0 + j), one, 1, check).count != 0;
  }
}
}  // namespace detail

/// Angle between rotation matrices A and B (both broadcast). With `check`,
/// matrices that are clearly no rotation (matrix_to_quat's test) get NaN and
/// are reported; *first_arg says which of the two in the first failure.
template <class T>
BatchStatus matrix_angle(const T* A, index_t a_step, const T* B, index_t b_step, T* out,
                         index_t n, bool check, int* first_arg = nullptr) noexcept {
  BatchStatus st;
  constexpr index_t Bk = detail::kBlock;
  for (index_t i0 = 0; i0 < n; i0 += Bk) {
    const index_t cnt = std::min(Bk, n - i0);
    T qa[4 * Bk], qb[4 * Bk];
    bool ba[Bk], bb[Bk];
    detail::block_quats(A, a_step, i0, cnt, check, qa, ba);
    detail::block_quats(B, b_step, i0, cnt, check, qb, bb);
    for (index_t j = 0; j < cnt; ++j) {
      if (ba[j] || bb[j]) {
        detail::flag2(st, i0 + j, ba[j] ? 0 : 1, first_arg);
        out[i0 + j] = nan_v<T>;
        continue;
      }
      out[i0 + j] = eigrot::quat_angle(load_quat(qa + 4 * j), load_quat(qb + 4 * j));
    }
  }
  return st;
}

/// Shortest rotation from u to v for each element (both broadcast); zero
/// vectors are reported (*first_arg: 0 for u, 1 for v in the first one).
template <class T>
BatchStatus quat_between(const T* u, index_t u_step, const T* v, index_t v_step, T* out,
                         index_t n, int* first_arg = nullptr) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    const Vec3<T> a = detail::load_axis_scaled(u + i * u_step);
    const Vec3<T> b = detail::load_axis_scaled(v + i * v_step);
    const bool za = a.squaredNorm() == T(0), zb = b.squaredNorm() == T(0);
    if (za || zb) {
      detail::flag2(st, i, za ? 0 : 1, first_arg);
      detail::store_nan(out + 4 * i, 4);
      continue;
    }
    store_quat(eigrot::quat_between(a, b), out + 4 * i);
  }
  return st;
}

/// quat_canonical of each element (zero stays zero, NaN stays NaN).
template <class T>
void quat_canonical(const T* q, T* out, index_t n) noexcept {
  for (index_t i = 0; i < n; ++i)
    store_quat(eigrot::quat_canonical(load_quat(q + 4 * i)), out + 4 * i);
}

/// Sign continuity of `n_series` series of `len` quaternions each, stored
/// back to back (series s at q + 4 len s): the first quaternion of a series
/// is kept, every later one is negated when its dot product with the last
/// usable output before it is negative. A quaternion with a NaN or a zero
/// norm is copied as it is and not used as the reference (the series
/// continues from the quaternion before it).
template <class T>
void quat_continuous(const T* q, T* out, index_t n_series, index_t len) noexcept {
  for (index_t s = 0; s < n_series; ++s) {
    const T* a = q + 4 * len * s;
    T* o = out + 4 * len * s;
    Quat<T> ref(T(0), T(0), T(0), T(0));
    bool have = false;
    for (index_t i = 0; i < len; ++i) {
      const Quat<T> x = load_quat(a + 4 * i);
      const Quat<T> y = have ? eigrot::quat_continuous_step(ref, x) : x;
      store_quat(y, o + 4 * i);
      const T n2 = quat_squared_norm(y);
      if (n2 > T(0)) {  // false for NaN and for zero
        ref = y;
        have = true;
      }
    }
  }
}

}  // namespace eigrot::batch
