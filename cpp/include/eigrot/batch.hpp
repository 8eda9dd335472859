// eigrot/batch.hpp - batch kernels over contiguous arrays.
//
// Each kernel processes n rotations stored back to back in C order:
// quaternions as 4 scalars [w, x, y, z], matrices as 9 scalars (row-major),
// vectors as 3, angles as 1. An input `step` is the distance in scalars
// between consecutive elements: its element size for a full batch, or 0 to
// broadcast one element over the batch. Outputs are always dense.
//
// Kernels load each element completely before storing its result, so an
// output may be the very same array as an input of the same element size
// (in-place use). They never throw and never allocate; elements whose input
// violates a precondition (zero quaternion, zero axis with a non-zero angle,
// a matrix that is no rotation) get NaN and are counted in the returned
// BatchStatus, with the first index, for the caller to report.
//
// Quaternions and axes are rescaled by a power of two before use when their
// squared norm would underflow or overflow (see detail::load_quat_scaled), so
// any finite non-zero input works (1e-300 and 1e300 included) and only an
// exactly zero quaternion or axis is reported as zero. The single-rotation
// functions they call assume a well-scaled |q|^2.
//
// Speed. The hot kernels (quat_to_matrix and quat_rotate in float, and the
// rotation test of the matrix_to_* kernels) work on blocks of kBlock elements: load the block
// into structure-of-arrays locals, run a branch-free loop over it that the
// compiler vectorises (the AoS layouts, 4 in and 9 out per element, defeat
// loop vectorisation otherwise), store it back, and only then deal with the
// rare bad elements in a scalar fix-up pass over the block. The vectorised
// loops do exactly the arithmetic of the scalar functions in the same order
// (no reassociation, no FMA contraction in the portable build), so results
// are bit for bit those of the element-wise code.
//
// The trigonometric conversions (axis-angle and rotation vector here, Euler
// and omega-phi-kappa in euler.hpp) are blocked the same way around their
// sines and cosines: a block's angles are loaded first, their sin and cos
// computed by one vectorised pass of eigrot/sincos.hpp (within 1 ulp; std::sin
// / std::cos for the rare values it does not cover), then the closed forms
// run per element. The single-rotation functions use the same sincos, so
// batch and single results agree bit for bit here too.
#pragma once

#include <algorithm>
#include <type_traits>

#include "axis_angle.hpp"
#include "matrix.hpp"
#include "quaternion.hpp"
#include "sincos.hpp"
#include "types.hpp"

#include <cmath>
#include <limits>
#include <type_traits>

namespace eigrot::batch {

namespace detail {
template <class T>
inline void store_nan(T* p, int k) noexcept {
  for (int i = 0; i < k; ++i) p[i] = nan_v<T>;
}

/// Range of squared norms for which the single-rotation formulas are safe
/// as written: [2^-500, 2^500] for double, [2^-60, 2^60] for float. Outside
/// it, |v|^2 would underflow to 0 (1e-300 taken for a zero quaternion) or
/// overflow to inf (1e300 giving the identity), so the kernels rescale first.
template <class T>
inline constexpr T sq_low = std::is_same_v<T, float> ? T(0x1p-60f) : T(0x1p-500);
template <class T>
inline constexpr T sq_high = std::is_same_v<T, float> ? T(0x1p60f) : T(0x1p500);

/// Exponent e with v 2^-e well scaled (largest |component| in [1, 2)) when
/// the squared norm `n2` of v is outside [sq_low, sq_high] and v is finite
/// and non-zero; 0 otherwise. Scaling by a power of two is exact, and leaves
/// a quaternion's rotation and an axis' direction unchanged.
#if defined(__GNUC__)
#define EIGROT_COLD __attribute__((cold, noinline))
#else
#define EIGROT_COLD
#endif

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

/// Elements per block of the blocked kernels (see the file comment).
inline constexpr index_t kBlock = 16;

/// Eigen's quaternion squared norm, q.coeffs().squaredNorm(), written out in
/// the order Eigen's SSE reduction adds (coeffs are [x, y, z, w]; the packets
/// [x, y] + [z, w] are summed, then their two lanes): (x^2 + z^2) + (y^2 + w^2).
/// Only used where the result must match quat_squared_norm bit for bit.
template <class T>
inline T eigen_squared_norm(T w, T x, T y, T z) noexcept {
  return (x * x + z * z) + (y * y + w * w);
}

/// A cheap vectorisable upper estimate of rotation_deviation for a block: the
/// largest |M M^T - I|, |M^T M - I| and |cof(M) - M| entry, computed in any
/// order. `accept[j]` is true when that is below half the tolerance of
/// acceptable_rotation; rounding differences between this and the exact
/// function are a few ulps of the entries, far below the margin, so such an
/// element is certainly accepted. Everything else (near or above the
/// tolerance, NaN, inf) is decided by acceptable_rotation itself.
template <class T>
inline void fast_accept_block(const T (&a)[9][kBlock], bool (&accept)[kBlock]) noexcept {
  const T lim = T(0.5) * matrix_check_tolerance<T>;
  T ok[kBlock];
  for (index_t j = 0; j < kBlock; ++j) {
    const T m00 = a[0][j], m01 = a[1][j], m02 = a[2][j];
    const T m10 = a[3][j], m11 = a[4][j], m12 = a[5][j];
    const T m20 = a[6][j], m21 = a[7][j], m22 = a[8][j];
    T d = T(0);
    auto acc = [&d](T v) { d = std::max(d, std::abs(v)); };
    // M M^T - I (rows orthonormal)
    acc(m00 * m00 + m01 * m01 + m02 * m02 - T(1));
    acc(m10 * m10 + m11 * m11 + m12 * m12 - T(1));
    acc(m20 * m20 + m21 * m21 + m22 * m22 - T(1));
    acc(m00 * m10 + m01 * m11 + m02 * m12);
    acc(m00 * m20 + m01 * m21 + m02 * m22);
    acc(m10 * m20 + m11 * m21 + m12 * m22);
    // M^T M - I (columns orthonormal)
    acc(m00 * m00 + m10 * m10 + m20 * m20 - T(1));
    acc(m01 * m01 + m11 * m11 + m21 * m21 - T(1));
    acc(m02 * m02 + m12 * m12 + m22 * m22 - T(1));
    acc(m00 * m01 + m10 * m11 + m20 * m21);
    acc(m00 * m02 + m10 * m12 + m20 * m22);
    acc(m01 * m02 + m11 * m12 + m21 * m22);
    // cof(M) - M
    acc(m11 * m22 - m12 * m21 - m00);
    acc(m12 * m20 - m10 * m22 - m01);
    acc(m10 * m21 - m11 * m20 - m02);
    acc(m21 * m02 - m22 * m01 - m10);
    acc(m22 * m00 - m20 * m02 - m11);
    acc(m20 * m01 - m21 * m00 - m12);
    acc(m01 * m12 - m02 * m11 - m20);
    acc(m02 * m10 - m00 * m12 - m21);
    acc(m00 * m11 - m01 * m10 - m22);
    // NaN anywhere makes some term NaN, std::max(d, NaN) keeps d: so also
    // require every entry to be finite and small (|m| <= 2 compares false for NaN).
    T big = T(0);
    for (int k = 0; k < 9; ++k) big = std::max(big, std::abs(a[k][j]));
    ok[j] = (d < lim && big <= T(2)) ? T(1) : T(0);
  }
  for (index_t j = 0; j < kBlock; ++j) accept[j] = ok[j] != T(0);
}

/// acceptable_rotation for each element of a block of n <= kBlock matrices
/// stored row-major at m (the fast test first, the exact one where it is unsure).
template <class T>
inline void acceptable_block(const T* m, index_t cnt, bool (&accept)[kBlock]) noexcept {
  T a[9][kBlock];
  for (index_t j = 0; j < cnt; ++j)
    for (int k = 0; k < 9; ++k) a[k][j] = m[9 * j + k];
  for (index_t j = cnt; j < kBlock; ++j)
    for (int k = 0; k < 9; ++k) a[k][j] = (k % 4 == 0) ? T(1) : T(0);
  fast_accept_block(a, accept);
  for (index_t j = 0; j < cnt; ++j)
    if (!accept[j]) accept[j] = acceptable_rotation(load_mat(m + 9 * j));
}

/// Call f(i, M_i, ok_i) for i = 0..n-1 in order, ok_i = !check ||
/// acceptable_rotation(M_i), the tests done a block at a time. Each block's
/// matrices are loaded before f writes anything for them (in-place safety).
template <class T, class F>
inline void for_each_checked(const T* m, index_t n, bool check, F&& f) noexcept {
  constexpr index_t B = kBlock;
  bool accept[B];
  Mat3<T> a[B];
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    if (check) {
      acceptable_block(m + 9 * i0, cnt, accept);
    } else {
      for (index_t j = 0; j < B; ++j) accept[j] = true;
    }
    for (index_t j = 0; j < cnt; ++j) a[j] = load_mat(m + 9 * (i0 + j));
    for (index_t j = 0; j < cnt; ++j) f(i0 + j, a[j], accept[j]);
  }
}
}  // namespace detail

// --------------------------------------------------------------------------
// Quaternion algebra

template <class T>
void quat_multiply(const T* p, index_t p_step, const T* q, index_t q_step, T* out,
                   index_t n) noexcept {
  for (index_t i = 0; i < n; ++i) {
    store_quat(eigrot::quat_multiply(load_quat(p + i * p_step), load_quat(q + i * q_step)),
               out + 4 * i);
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

template <class T>
BatchStatus quat_inverse(const T* q, T* out, index_t n) noexcept {
  return detail::for_each_nonzero_quat<4>(q, 4, n, out, [out](index_t i, const Quat<T>& a, int e) {
    Quat<T> r = eigrot::quat_inverse(a);  // (q 2^-e)^-1 = q^-1 2^e
    detail::scale_by(r.coeffs(), -e);
    store_quat(r, out + 4 * i);
  });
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
template <class T>
BatchStatus quat_rotate_blocked(const T* q, index_t q_step, const T* v, index_t v_step, T* out,
                                index_t n) noexcept {
  BatchStatus st;
  constexpr index_t B = detail::kBlock;
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T qw[B], qx[B], qy[B], qz[B], vx[B], vy[B], vz[B];
    for (index_t j = 0; j < cnt; ++j) {
      const T* a = q + (i0 + j) * q_step;
      const T* b = v + (i0 + j) * v_step;
      qw[j] = a[0], qx[j] = a[1], qy[j] = a[2], qz[j] = a[3];
      vx[j] = b[0], vy[j] = b[1], vz[j] = b[2];
    }
    for (index_t j = cnt; j < B; ++j) qw[j] = T(1), qx[j] = qy[j] = qz[j] = vx[j] = vy[j] = vz[j] = T(0);
    T ox[B], oy[B], oz[B], nz[B];
    for (index_t j = 0; j < B; ++j) {
      // eigrot::quat_rotate: t = 2 (u x v); v + (s t + u x t) / |q|^2
      const T x = qx[j], y = qy[j], z = qz[j], w = qw[j];
      const T nn = detail::eigen_squared_norm(w, x, y, z);
      const T tx = T(2) * (y * vz[j] - z * vy[j]);
      const T ty = T(2) * (z * vx[j] - x * vz[j]);
      const T tz = T(2) * (x * vy[j] - y * vx[j]);
      ox[j] = vx[j] + (w * tx + (y * tz - z * ty)) / nn;
      oy[j] = vy[j] + (w * ty + (z * tx - x * tz)) / nn;
      oz[j] = vz[j] + (w * tz + (x * ty - y * tx)) / nn;
      // zero, NaN, or needing load_quat_scaled's rescaling: redone element-wise below
      nz[j] = (nn >= sq_low<T> && nn <= sq_high<T>) ? T(0) : T(1);
    }
    T anyz = T(0);
    for (index_t j = 0; j < B; ++j) anyz += nz[j];
    for (index_t j = 0; j < cnt; ++j) {
      T* o = out + 3 * (i0 + j);
      o[0] = ox[j], o[1] = oy[j], o[2] = oz[j];
    }
    if (anyz != T(0)) {
      for (index_t j = 0; j < cnt; ++j)
        if (nz[j] != T(0))
          st.merge(quat_rotate_each(q + (i0 + j) * q_step, q_step, v + (i0 + j) * v_step, v_step,
                                    out + 3 * (i0 + j), 1),
                   i0 + j);
    }
  }
  return st;
}
}  // namespace detail

/// v' = q v q^-1 for each element; zero q are reported (NaN out).
/// float: blocked and vectorised 4-wide; double: element by element (faster there).
template <class T>
BatchStatus quat_rotate(const T* q, index_t q_step, const T* v, index_t v_step, T* out,
                        index_t n) noexcept {
  if constexpr (std::is_same<T, float>::value)
    return detail::quat_rotate_blocked(q, q_step, v, v_step, out, n);
  else
    return detail::quat_rotate_each(q, q_step, v, v_step, out, n);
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
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T qw[B], qx[B], qy[B], qz[B];
    for (index_t j = 0; j < cnt; ++j) {
      const T* a = q + 4 * (i0 + j);
      qw[j] = a[0], qx[j] = a[1], qy[j] = a[2], qz[j] = a[3];
    }
    for (index_t j = cnt; j < B; ++j) qw[j] = T(1), qx[j] = qy[j] = qz[j] = T(0);
    T o[9][B], slow[B];
    for (index_t j = 0; j < B; ++j) {
      const T w = qw[j], x = qx[j], y = qy[j], z = qz[j];
      // The arithmetic of eigrot::quat_to_matrix, in the same order.
      const T ww = w * w, xx = x * x, yy = y * y, zz = z * z;
      const T xy = x * y, xz = x * z, yz = y * z;
      const T wx = w * x, wy = w * y, wz = w * z;
      const T n2 = (ww + xx) + (yy + zz);
      slow[j] = (n2 >= sq_low<T> && n2 <= sq_high<T>) ? T(0) : T(1);
      const T r = T(1) / n2;
      const T r2 = r + r;
      o[0][j] = ((ww + xx) - (yy + zz)) * r, o[1][j] = (xy - wz) * r2, o[2][j] = (xz + wy) * r2;
      o[3][j] = (xy + wz) * r2, o[4][j] = ((ww + yy) - (xx + zz)) * r, o[5][j] = (yz - wx) * r2;
      o[6][j] = (xz - wy) * r2, o[7][j] = (yz + wx) * r2, o[8][j] = ((ww + zz) - (xx + yy)) * r;
    }
    T anyslow = T(0);
    for (index_t j = 0; j < B; ++j) anyslow += slow[j];
    for (index_t j = 0; j < cnt; ++j) {
      T* m = out + 9 * (i0 + j);
      for (int k = 0; k < 9; ++k) m[k] = o[k][j];
    }
    if (anyslow != T(0)) {
      for (index_t j = 0; j < cnt; ++j)
        if (slow[j] != T(0))
          st.merge(quat_to_matrix_each(q + 4 * (i0 + j), out + 9 * (i0 + j), 1), i0 + j);
    }
  }
  return st;
}
}  // namespace detail

/// Rotation matrix of each quaternion; zero q are reported (NaN out).
/// float: blocked and vectorised 4-wide; double: element by element (faster there).
template <class T>
BatchStatus quat_to_matrix(const T* q, T* out, index_t n) noexcept {
  if constexpr (std::is_same<T, float>::value)
    return detail::quat_to_matrix_blocked(q, out, n);
  else
    return detail::quat_to_matrix_each(q, out, n);
}

/// `check`: count (and set to NaN) matrices that are clearly no rotation
/// (see eigrot::acceptable_rotation).
template <class T>
BatchStatus matrix_to_quat(const T* m, T* out, index_t n, bool check = true) noexcept {
  BatchStatus st;
  detail::for_each_checked(m, n, check, [&](index_t i, const Mat3<T>& a, bool ok) {
    if (!ok) {
      st.flag(i);
      detail::store_nan(out + 4 * i, 4);
      return;
    }
    store_quat(eigrot::matrix_to_quat(a), out + 4 * i);
  });
  return st;
}

// --------------------------------------------------------------------------
// Axis-angle and rotation vectors

namespace detail {
/// Blocked axis-angle conversions (see the file comment): load a block's
/// axes (rescaled, load_axis_scaled) and angles, one vectorised sincos of
/// the half angles, then per element: a zero axis gives `identity` for a
/// zero angle, else NaN (reported unless the angle is NaN); any other
/// element f(i, u, c, s). A block is loaded completely before anything is
/// stored.
template <class T, class F, class G>
inline BatchStatus axis_angle_blocked(const T* axis, index_t axis_step, const T* angle,
                                      index_t angle_step, T* out, int out_size, index_t n,
                                      G&& identity, F&& f) noexcept {
  BatchStatus st;
  constexpr index_t B = kBlock;
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    Vec3<T> u[B];
    T t[B], h[B], s[B], c[B];
    for (index_t j = 0; j < cnt; ++j) {
      u[j] = load_axis_scaled(axis + (i0 + j) * axis_step);
      t[j] = angle[(i0 + j) * angle_step];
      h[j] = T(0.5) * t[j];
    }
    for (index_t j = cnt; j < B; ++j) h[j] = T(0);
    eigrot::detail::sincos(h, s, c);
    for (index_t j = 0; j < cnt; ++j) {
      const index_t i = i0 + j;
      if (u[j].squaredNorm() == T(0)) {
        if (t[j] == T(0)) {
          identity(i);
        } else {
          if (!(t[j] != t[j])) st.flag(i);  // a NaN angle is NaN in, NaN out, not an error
          store_nan(out + out_size * i, out_size);
        }
        continue;
      }
      f(i, u[j], c[j], s[j]);
    }
  }
  return st;
}

/// Blocked rotation-vector conversions: a block's vectors and their norms
/// (safe_norm), one vectorised sincos of the half angles, then f(i, r, theta,
/// c, s) per element; a block is loaded completely before anything is stored.
template <class T, class F>
inline void rotvec_blocked(const T* r, index_t n, F&& f) noexcept {
  constexpr index_t B = kBlock;
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    Vec3<T> v[B];
    T theta[B], h[B], s[B], c[B];
    for (index_t j = 0; j < cnt; ++j) {
      v[j] = load_vec(r + 3 * (i0 + j));
      theta[j] = eigrot::detail::safe_norm(v[j]);
      h[j] = T(0.5) * theta[j];
    }
    for (index_t j = cnt; j < B; ++j) h[j] = T(0);
    eigrot::detail::sincos(h, s, c);
    for (index_t j = 0; j < cnt; ++j) f(i0 + j, v[j], theta[j], c[j], s[j]);
  }
}
}  // namespace detail

template <class T>
BatchStatus axis_angle_to_matrix(const T* axis, index_t axis_step, const T* angle,
                                 index_t angle_step, T* out, index_t n) noexcept {
  return detail::axis_angle_blocked(
      axis, axis_step, angle, angle_step, out, 9, n,
      [&](index_t i) { store_mat(Mat3<T>::Identity().eval(), out + 9 * i); },
      [&](index_t i, const Vec3<T>& u, T c, T s) {
        store_mat(eigrot::detail::axis_angle_to_matrix_cs(u, c, s), out + 9 * i);
      });
}

template <class T>
BatchStatus axis_angle_to_quat(const T* axis, index_t axis_step, const T* angle,
                               index_t angle_step, T* out, index_t n) noexcept {
  return detail::axis_angle_blocked(
      axis, axis_step, angle, angle_step, out, 4, n,
      [&](index_t i) { store_quat(Quat<T>(T(1), T(0), T(0), T(0)), out + 4 * i); },
      [&](index_t i, const Vec3<T>& u, T c, T s) {
        store_quat(eigrot::detail::axis_angle_to_quat_cs(u, c, s), out + 4 * i);
      });
}

template <class T>
BatchStatus matrix_to_axis_angle(const T* m, T* axis_out, T* angle_out, index_t n,
                                 bool check = true) noexcept {
  BatchStatus st;
  detail::for_each_checked(m, n, check, [&](index_t i, const Mat3<T>& a, bool ok) {
    if (!ok) {
      st.flag(i);
      detail::store_nan(axis_out + 3 * i, 3);
      angle_out[i] = nan_v<T>;
      return;
    }
    Vec3<T> u;
    T t;
    eigrot::matrix_to_axis_angle(a, u, t);
    store_vec(u, axis_out + 3 * i);
    angle_out[i] = t;
  });
  return st;
}

namespace detail {
/// Blocked quat_to_axis_angle (see the file comment): a block's quaternions
/// in structure-of-arrays locals, one vectorised pass that does
/// eigrot::quat_to_axis_angle's steps before its atan2 (quat_axis_parts) for
/// the common case, one vectorised atan2 of the block (eigrot/atan2.hpp),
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
template <class T, class G, class F>
inline BatchStatus quat_axis_angle_blocked(const T* q, index_t n, G&& zero, F&& f) noexcept {
  using eigrot::detail::select_neg;
  BatchStatus st;
  constexpr index_t B = kBlock;
  // quat_axis_parts' direct range of |v|^2
  constexpr T lo = std::numeric_limits<T>::min() / std::numeric_limits<T>::epsilon();
  constexpr T hi = std::numeric_limits<T>::max() / T(8);
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T qw[B], qx[B], qy[B], qz[B];
    for (index_t j = 0; j < cnt; ++j) {
      const T* p = q + 4 * (i0 + j);
      qw[j] = p[0], qx[j] = p[1], qy[j] = p[2], qz[j] = p[3];
    }
    for (index_t j = cnt; j < B; ++j) qw[j] = T(1), qx[j] = qy[j] = qz[j] = T(0);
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
    eigrot::detail::atan2(nv, w, a);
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

/// Zero quaternions get NaN and are counted in the returned status.
template <class T>
BatchStatus quat_to_axis_angle(const T* q, T* axis_out, T* angle_out, index_t n) noexcept {
  return detail::quat_axis_angle_blocked(
      q, n,
      [&](index_t i) {
        detail::store_nan(axis_out + 3 * i, 3);
        angle_out[i] = nan_v<T>;
      },
      [&](index_t i, const Vec3<T>& u, T t) {
        store_vec(u, axis_out + 3 * i);
        angle_out[i] = t;
      });
}

template <class T>
void rotvec_to_matrix(const T* r, T* out, index_t n) noexcept {
  detail::rotvec_blocked(r, n, [&](index_t i, const Vec3<T>& v, T theta, T c, T s) {
    store_mat(eigrot::detail::rotvec_to_matrix_cs(v, theta, c, s), out + 9 * i);
  });
}

template <class T>
void rotvec_to_quat(const T* r, T* out, index_t n) noexcept {
  detail::rotvec_blocked(r, n, [&](index_t i, const Vec3<T>& v, T theta, T c, T s) {
    store_quat(eigrot::detail::rotvec_to_quat_cs(v, theta, c, s), out + 4 * i);
  });
}

template <class T>
BatchStatus matrix_to_rotvec(const T* m, T* out, index_t n, bool check = true) noexcept {
  BatchStatus st;
  detail::for_each_checked(m, n, check, [&](index_t i, const Mat3<T>& a, bool ok) {
    if (!ok) {
      st.flag(i);
      detail::store_nan(out + 3 * i, 3);
      return;
    }
    store_vec(eigrot::matrix_to_rotvec(a), out + 3 * i);
  });
  return st;
}

/// Zero quaternions get NaN and are counted in the returned status. Blocked
/// like quat_to_axis_angle; per element exactly eigrot::quat_to_rotvec.
template <class T>
BatchStatus quat_to_rotvec(const T* q, T* out, index_t n) noexcept {
  return detail::quat_axis_angle_blocked(
      q, n, [&](index_t i) { detail::store_nan(out + 3 * i, 3); },
      [&](index_t i, const Vec3<T>& u, T t) {
        store_vec(eigrot::detail::rotvec_of(u, t), out + 3 * i);
      });
}

// --------------------------------------------------------------------------
// Matrices

template <class T>
void elementary_matrix(Axis axis, const T* angle, T* out, index_t n, bool passive) noexcept {
  for (index_t i = 0; i < n; ++i)
    store_mat(eigrot::elementary_matrix(axis, angle[i], passive), out + 9 * i);
}

template <class T>
void is_rotation_matrix(const T* m, bool* out, index_t n, T atol) noexcept {
  for (index_t i = 0; i < n; ++i) out[i] = eigrot::is_rotation_matrix(load_mat(m + 9 * i), atol);
}

template <class T>
void orthonormalize(const T* m, T* out, index_t n) noexcept {
  for (index_t i = 0; i < n; ++i)
    store_mat(eigrot::orthonormalize(load_mat(m + 9 * i)), out + 9 * i);
}

}  // namespace eigrot::batch
