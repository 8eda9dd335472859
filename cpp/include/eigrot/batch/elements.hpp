// eigrot/batch/elements.hpp - what the batch kernels do per element around
// the single-rotation arithmetic: rescale badly scaled input, skip and report
// zero quaternions, test matrices for rotations (a block at a time), make a
// block of quaternions canonical.
//
// Quaternions and axes are rescaled by a power of two before use when their
// squared norm would underflow or overflow (load_quat_scaled,
// load_axis_scaled), so any finite non-zero input works (1e-300 and 1e300
// included) and only an exactly zero quaternion or axis is reported as zero.
// The single-rotation functions they call assume a well-scaled |q|^2.
// for_each_nonzero_quat is the loop of a plain (unblocked) kernel that needs
// a rotation quaternion: a new kernel can start as it and a call of the
// single-rotation function.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "../detail/block_util.hpp"
#include "../matrix.hpp"
#include "../quaternion.hpp"
#include "../types.hpp"
#include "block.hpp"

// Marks the batch layer (tests/cpp/CMakeLists.txt: no single-rotation header
// may pull it in).
#define EIGROT_BATCH_LAYER 1

namespace eigrot::batch {

namespace detail {
/// Range of squared norms for which the single-rotation formulas are safe
/// as written: [2^-500, 2^500] for double, [2^-60, 2^60] for float. Outside
/// it, |v|^2 would underflow to 0 (1e-300 taken for a zero quaternion) or
/// overflow to inf (1e300 giving the identity), so the kernels rescale first.
template <class T>
inline constexpr T sq_low = std::is_same_v<T, float> ? T(0x1p-60f) : T(0x1p-500);
template <class T>
inline constexpr T sq_high = std::is_same_v<T, float> ? T(0x1p60f) : T(0x1p500);

/// The rare part of scale_exponent, out of line so that the common path of
/// every kernel stays a compare and a branch (inlined, it cost the memory-bound
/// kernels a factor of several: quat_inverse 3 -> 24 ns per element).
template <class V>
EIGROT_COLD int scale_exponent_slow(const V& v) noexcept {
  using T = typename V::Scalar;
  const T m = v.cwiseAbs().maxCoeff();
  if (!(m > T(0)) || !(m <= std::numeric_limits<T>::max())) return 0;  // 0, inf, NaN
  return std::ilogb(m);
}
/// Exponent e with v 2^-e well scaled (largest |component| in [1, 2)) when
/// the squared norm `n2` of v is outside [sq_low, sq_high] and v is finite
/// and non-zero; 0 otherwise. Scaling by a power of two is exact, and leaves
/// a quaternion's rotation and an axis' direction unchanged.
template <class V>
inline int scale_exponent(const V& v, typename V::Scalar n2) noexcept {
  using T = typename V::Scalar;
  if (n2 >= sq_low<T> && n2 <= sq_high<T>) return 0;  // the common case
  return scale_exponent_slow(v);
}
template <class V>
EIGROT_COLD void scale_by_slow(V& v, int e) noexcept {
  for (Eigen::Index k = 0; k < v.size(); ++k) v[k] = std::scalbn(v[k], e);
}
template <class V>
inline void scale_by(V& v, int e) noexcept {
  if (e != 0) scale_by_slow(v, e);
}

/// The quaternion at p times 2^-e, e = scale_exponent (so any finite non-zero
/// q, subnormal or near overflow, has a usable |q|^2; only q = 0 has |q|^2 = 0).
template <class T>
inline Quat<T> load_quat_scaled(const T* p, int& e) noexcept {
  Quat<T> q = load_quat(p);
  e = scale_exponent(q.coeffs(), quat_squared_norm(q));
  scale_by(q.coeffs(), -e);
  return q;
}
template <class T>
inline Quat<T> load_quat_scaled(const T* p) noexcept {
  int e;
  return load_quat_scaled(p, e);
}
/// The axis at p, rescaled like load_quat_scaled (only a zero axis has norm 0).
template <class T>
inline Vec3<T> load_axis_scaled(const T* p) noexcept {
  Vec3<T> u = load_vec(p);
  scale_by(u, -scale_exponent(u, u.squaredNorm()));
  return u;
}

/// The loop of every kernel that needs a rotation quaternion: for i < n, the
/// quaternion at q + i q_step, rescaled (load_quat_scaled, exponent e). A zero
/// quaternion is counted in the returned status and its element's K outputs
/// at out + K i are set to NaN; every other one goes to f(i, q, e).
template <int K, class T, class F>
inline BatchStatus for_each_nonzero_quat(const T* q, index_t q_step, index_t n, T* out,
                                         F&& f) noexcept {
  BatchStatus st;
  for (index_t i = 0; i < n; ++i) {
    int e;
    const Quat<T> a = load_quat_scaled(q + i * q_step, e);
    if (quat_squared_norm(a) == T(0)) {
      st.flag(i);
      store_nan(out + K * i, K);
      continue;
    }
    f(i, a, e);
  }
  return st;
}

/// Eigen's quaternion squared norm, q.coeffs().squaredNorm(), written out in
/// the order Eigen's SSE reduction adds (coeffs are [x, y, z, w]; the packets
/// [x, y] + [z, w] are summed, then their two lanes): (x^2 + z^2) + (y^2 + w^2).
/// Only used where the result must match quat_squared_norm bit for bit.
template <class T>
inline T eigen_squared_norm(T w, T x, T y, T z) noexcept {
  return (x * x + z * z) + (y * y + w * w);
}

/// quat_canonical applied to a block of quaternions held as structure of
/// arrays, the same results bit for bit (NaN payloads aside). Branch-free
/// so that the loop vectorises wherever it is inlined: whether to negate is
/// the bit mask of a non-short-circuit & / | of the comparisons (a select
/// chain or && / || became branches in some kernels, 50 % mispredicted for
/// random rotations), and the negation is an xor of the sign bit (what -x
/// is), then `+ 0` as in quat_canonical.
template <class T, std::size_t N>
inline void canonical_block(T (&w)[N], T (&x)[N], T (&y)[N], T (&z)[N]) noexcept {
  using U = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
  static_assert(sizeof(U) == sizeof(T), "float and double only");
  constexpr U kSign = U(1) << (8 * sizeof(U) - 1);
  auto flip_sign = [](T v, U sign) noexcept {
    U u;
    std::memcpy(&u, &v, sizeof(T));
    u ^= sign;
    std::memcpy(&v, &u, sizeof(T));
    return v + T(0);
  };
  for (std::size_t j = 0; j < N; ++j) {
    const T a = w[j], b = x[j], c = y[j], d = z[j];
    const T zero = T(0);
    // quat_canonical's condition: the first non-zero of w, x, y, z is
    // negative (NaN is non-zero and not negative)
    const bool flip =
        (a < zero) |
        ((a == zero) & ((b < zero) | ((b == zero) & ((c < zero) | ((c == zero) & (d < zero))))));
    const U sign = flip ? kSign : U(0);
    w[j] = flip_sign(a, sign);
    x[j] = flip_sign(b, sign);
    y[j] = flip_sign(c, sign);
    z[j] = flip_sign(d, sign);
  }
}

/// A cheap vectorisable sufficient test of acceptable_rotation for a block,
/// computed in any order. With M = U S V^T (singular values s_i):
///  * d1, the largest |M M^T - I| entry, bounds E = M M^T - I = U (S^2 - I)
///    U^T: |E|_2 <= 3 d1 =: e (a symmetric 3x3 matrix's 2-norm is at most 3
///    times its largest entry), so |s_i^2 - 1| <= e and |s_i - 1| <= e;
///  * |M^T M - I| = V (S^2 - I) V^T has the same 2-norm, so its entries are
///    at most e: no need to compute it;
///  * cof(M) = det(M) M^-T = det(M) U S^-1 V^T, so cof(M) - M = U D V^T with
///    D_ii = sign(det U det V) s_j s_k - s_i ({i, j, k} = {0, 1, 2}); when
///    det M > 0 the sign is +1 and |D_ii| <= |s_j s_k - 1| + |s_i - 1| <=
///    3 e + e^2, which bounds every entry of cof(M) - M: no need to compute
///    its nine entries either, det M (three of them) is enough.
/// `accept[j]` is true when det M > 0 and 3 e + e^2 (hence e) is below half
/// the tolerance of acceptable_rotation; rounding differences between this
/// and the exact function are a few ulps of the entries, far below the
/// margin, so such an element is certainly accepted. Everything else (near
/// or above the tolerance, about d1 > 5e-6; NaN, inf) is decided by
/// acceptable_rotation itself.
/// In the same pass (the same Gram entries), slow[j] = 1 where the matrix
/// as loaded needs eigrot::detail::nearest_rotation_steps
/// (needs_nearest_rotation; P: the data's precision), else 0.
template <class T, class P = T>
inline void fast_accept_block(const T (&a)[9][kBlock], bool (&accept)[kBlock],
                              T (&slow)[kBlock]) noexcept {
  const T lim = T(0.5) * matrix_check_tolerance<T>;
  T ok[kBlock];
  for (index_t j = 0; j < kBlock; ++j) {
    const T m00 = a[0][j], m01 = a[1][j], m02 = a[2][j];
    const T m10 = a[3][j], m11 = a[4][j], m12 = a[5][j];
    const T m20 = a[6][j], m21 = a[7][j], m22 = a[8][j];
    const T ent[9] = {m00, m01, m02, m10, m11, m12, m20, m21, m22};
    slow[j] = eigrot::detail::needs_nearest_rotation<T, P>(ent) ? T(1) : T(0);
    T d = T(0);
    auto acc = [&d](T v) { d = std::max(d, std::abs(v)); };
    // M M^T - I (rows orthonormal)
    acc(m00 * m00 + m01 * m01 + m02 * m02 - T(1));
    acc(m10 * m10 + m11 * m11 + m12 * m12 - T(1));
    acc(m20 * m20 + m21 * m21 + m22 * m22 - T(1));
    acc(m00 * m10 + m01 * m11 + m02 * m12);
    acc(m00 * m20 + m01 * m21 + m02 * m22);
    acc(m10 * m20 + m11 * m21 + m12 * m22);
    const T e = T(3) * d;
    const T det = m00 * (m11 * m22 - m12 * m21) + m01 * (m12 * m20 - m10 * m22) +
                  m02 * (m10 * m21 - m11 * m20);
    // Non-finite input fails one of the two: std::max(d, NaN) keeps d, but a
    // NaN entry makes det NaN (every entry is in it); an infinite entry, or
    // products that overflow, make d infinite. And e < lim bounds every
    // entry by sqrt(1 + e), so the rounding of these sums stays far below lim.
    ok[j] = ((e * (T(3) + e) < lim) & (det > T(0))) ? T(1) : T(0);
  }
  for (index_t j = 0; j < kBlock; ++j) accept[j] = ok[j] != T(0);
}

/// Load a block of cnt <= kBlock row-major matrices at m as nine arrays,
/// a[k][j] = entry idx(k) of matrix j (the rest of the block is the
/// identity), and set accept[j] = !check || acceptable_rotation(M_j) (the
/// fast test first, the exact one where it is unsure). idx is the identity
/// or a relabelling of the axes, a[.][j] = P M P^T or P M^T P^T for a
/// permutation matrix P (euler_plan's index tables), which the test does not
/// see: such a matrix has the entries of M M^T - I (or M^T M - I), of
/// cof(M) - M and of M, permuted, and the determinant of M.
/// slow[j] = 1 where the loaded (relabelled) matrix needs the nearest
/// rotation first (eigrot::detail::needs_nearest_rotation), else 0: with
/// `check`, computed in fast_accept_block's pass, which has the same
/// Gram entries. P: the data's precision (needs_nearest_rotation).
template <class T, class Index, class P = T>
inline void load_checked_block(const T* m, index_t cnt, bool check, T (&a)[9][kBlock],
                               bool (&accept)[kBlock], T (&slow)[kBlock], Index idx) noexcept {
  prefetch_ahead<9>(m);
  load_matrices_soa(m, cnt, a, idx);
  if (cnt < kBlock) {  // the last block: pad it
    for (index_t j = cnt; j < kBlock; ++j)
      for (index_t k = 0; k < 9; ++k) a[k][j] = (k % 4 == 0) ? T(1) : T(0);
  }
  if (!check) {
    for (index_t j = 0; j < kBlock; ++j) {
      const T e[9] = {a[0][j], a[1][j], a[2][j], a[3][j], a[4][j],
                      a[5][j], a[6][j], a[7][j], a[8][j]};
      slow[j] = eigrot::detail::needs_nearest_rotation<T, P>(e) ? T(1) : T(0);
    }
    for (index_t j = 0; j < kBlock; ++j) accept[j] = true;
    return;
  }
  fast_accept_block<T, P>(a, accept, slow);
  for (index_t j = 0; j < cnt; ++j)
    if (!accept[j]) accept[j] = acceptable_rotation(load_mat(m + 9 * j));
}
/// The entries in their order. P: the data's precision.
template <class T, class P = T>
inline void load_checked_block(const T* m, index_t cnt, bool check, T (&a)[9][kBlock],
                               bool (&accept)[kBlock], T (&slow)[kBlock]) noexcept {
  const auto same = [](int k) { return k; };
  load_checked_block<T, decltype(same), P>(m, cnt, check, a, accept, slow, same);
}

}  // namespace detail

}  // namespace eigrot::batch
