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
// Speed. Most kernels work on blocks of kBlock elements: load the block
// into structure-of-arrays locals (the AoS layouts, 4 in and 9 out per
// element, defeat loop vectorisation otherwise), run branch-free loops over
// it that the compiler vectorises, store it back, and only then deal with
// the rare bad elements (zero, NaN, needing rescaling) in a scalar fix-up
// pass over the block, from the loaded copy (the output may be the input).
// The vectorised loops do exactly the arithmetic of the single-rotation
// functions in the same order, mostly through shared inline functions
// (quat_to_matrix_entries, shepperd, xyz_entries, ...), with no
// reassociation and no FMA contraction, so results are bit for bit those of
// the single-rotation functions. The trigonometric conversions compute a
// block's sines and cosines in one vectorised pass: of eigrot/detail/half_angle.hpp
// (the half angles from theta^2, no argument reduction) for axis-angle and
// rotation vectors here, of eigrot/detail/sincos.hpp for Euler angles and
// omega-phi-kappa in euler.hpp and for what half_angle does not cover; the
// extractions their arctangents with eigrot/detail/atan2.hpp. quat_multiply,
// quat_conjugate, quat_norm and
// quat_normalize stay element by element: Eigen's per-element SIMD code is
// faster there than transposing the blocks.
//
// For GCC to vectorise the loops, compile with -O3 -fno-math-errno
// -fno-trapping-math (the Python extension does; neither flag changes a
// result, see the README's C++ section). The extension also runs every kernel
// from a copy compiled for AVX2 when the CPU has it (cpp/bindings/simd.hpp).
// Large outputs are written with streaming stores (BlockWriter; see Streaming).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#define EIGROT_HAVE_SSE2 1
#else
#define EIGROT_HAVE_SSE2 0
#endif
#include <type_traits>

#include "axis_angle.hpp"
#include "detail/block_util.hpp"
#include "detail/sincos.hpp"
#include "matrix.hpp"
#include "quaternion.hpp"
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
/// The rotation-vector kernels' blocks (rotvec_blocked): twice as long, 20 %
/// faster there (more independent work per loop); slower in the others.
inline constexpr index_t kRotvecBlock = 2 * kBlock;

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

}  // namespace detail

/// Whether the blocked kernels may write large outputs with streaming stores
/// (see BlockWriter), per thread: `automatic` (the default: outputs of at
/// least BlockWriter::kStreamBytes) or `off`. Streaming pays for an output
/// whose pages exist (memory written before); into pages that are new, which
/// the OS zeroes on first touch (so they are in the cache when the kernel
/// writes them), it costs more than it saves. The Python bindings populate
/// the outputs they allocate first and turn streaming off where they cannot
/// (cpp/bindings/batching.hpp's fresh_output_streaming).
enum class Streaming { automatic, off };
inline Streaming& streaming() noexcept {
  thread_local Streaming policy = Streaming::automatic;
  return policy;
}
/// Set streaming() for the lifetime of the object (restoring it after).
class StreamingScope {
 public:
  explicit StreamingScope(Streaming p) noexcept : saved_(streaming()) { streaming() = p; }
  StreamingScope(const StreamingScope&) = delete;
  StreamingScope& operator=(const StreamingScope&) = delete;
  ~StreamingScope() { streaming() = saved_; }

 private:
  Streaming saved_;
};

namespace detail {
/// d[K j + k] = o[k][j] for j < cnt: a block held as K arrays, stored as
/// dense AoS. GCC vectorises the plain loop by gathering each element's
/// values one at a time (a load and a shuffle each), which made the store
/// of a float matrix block cost more than its arithmetic; so, in SSE2
/// registers, float matrices by 4x4 transposes and double matrices,
/// quaternions and 3-vectors by 2x2 ones (benchmarks/README.md item 21: with
/// AVX2, in cache, quat_to_matrix ~4.5 -> 3.1-3.4 ns float64, 3.3 -> 2.5
/// float32; the portable SSE2 build's float64 matrix stores are 4-21 %
/// slower than its plain loop, its other cases faster). Float quaternions keep the plain
/// loop, which GCC vectorises well for four components.
template <std::size_t K, std::size_t Bs, class T>
inline void store_aos(T* d, index_t cnt, const T (&o)[K][Bs]) noexcept {
  index_t j = 0;
#if EIGROT_HAVE_SSE2
  if constexpr (K == 9 && std::is_same_v<T, float>) {
    for (; j + 4 <= cnt; j += 4) {
      float* e = d + 9 * j;
      for (std::size_t k = 0; k < 8; k += 4) {
        __m128 r0 = _mm_loadu_ps(&o[k][j]), r1 = _mm_loadu_ps(&o[k + 1][j]);
        __m128 r2 = _mm_loadu_ps(&o[k + 2][j]), r3 = _mm_loadu_ps(&o[k + 3][j]);
        _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
        _mm_storeu_ps(e + k, r0), _mm_storeu_ps(e + 9 + k, r1);
        _mm_storeu_ps(e + 18 + k, r2), _mm_storeu_ps(e + 27 + k, r3);
      }
      e[8] = o[8][j], e[17] = o[8][j + 1], e[26] = o[8][j + 2], e[35] = o[8][j + 3];
    }
  } else if constexpr (K == 4 && std::is_same_v<T, double>) {
    for (; j + 2 <= cnt; j += 2) {
      double* e = d + 4 * j;
      for (std::size_t k = 0; k < 4; k += 2) {
        const __m128d a = _mm_loadu_pd(&o[k][j]), b = _mm_loadu_pd(&o[k + 1][j]);
        _mm_storeu_pd(e + k, _mm_unpacklo_pd(a, b));
        _mm_storeu_pd(e + 4 + k, _mm_unpackhi_pd(a, b));
      }
    }
  } else if constexpr (K == 3 && std::is_same_v<T, double>) {
    // Two elements are three pairs: (j.0, j.1), (j.2, j+1.0), (j+1.1, j+1.2).
    for (; j + 2 <= cnt; j += 2) {
      double* e = d + 3 * j;
      const __m128d a0 = _mm_loadu_pd(&o[0][j]), a1 = _mm_loadu_pd(&o[1][j]);
      const __m128d a2 = _mm_loadu_pd(&o[2][j]);
      _mm_storeu_pd(e, _mm_unpacklo_pd(a0, a1));
      _mm_storeu_pd(e + 2, _mm_shuffle_pd(a2, a0, 2));
      _mm_storeu_pd(e + 4, _mm_unpackhi_pd(a1, a2));
    }
  } else if constexpr (K == 9 && std::is_same_v<T, double>) {
    // Two elements are 18 doubles, nine pairs (16-byte aligned when d is):
    // (j.0, j.1) .. (j.6, j.7), (j.8, j+1.0), (j+1.1, j+1.2) .. (j+1.7, j+1.8).
    for (; j + 2 <= cnt; j += 2) {
      double* e = d + 9 * j;
      __m128d a[9];
      for (std::size_t k = 0; k < 9; ++k) a[k] = _mm_loadu_pd(&o[k][j]);
      for (std::size_t k = 0; k < 8; k += 2) _mm_storeu_pd(e + k, _mm_unpacklo_pd(a[k], a[k + 1]));
      _mm_storeu_pd(e + 8, _mm_shuffle_pd(a[8], a[0], 2));
      for (std::size_t k = 1; k < 9; k += 2)
        _mm_storeu_pd(e + 9 + k, _mm_unpackhi_pd(a[k], a[k + 1]));
    }
  }
#endif
  for (; j < cnt; ++j) {
    T* e = d + static_cast<index_t>(K) * j;
    for (std::size_t k = 0; k < K; ++k) e[k] = o[k][j];
  }
}

/// a[k][j] = entry idx(k) of the j-th row-major matrix at m, j < cnt (idx: a
/// permutation of 0..8, the identity or euler_plan's relabelling). For
/// double the inverse of store_aos's 2x2 transposes, two matrices (nine
/// 16-byte pairs, aligned when m is) at a time, each entry stored to its
/// row: with AVX2 matrix_to_quat 0.89-0.96x, matrix_to_rotvec 0.87-0.95x,
/// matrix_to_euler unchanged. For float the plain loop (store_aos's float
/// transposes do not invert as simply; with a row table instead of idx GCC
/// did not vectorise it).
template <class T, std::size_t Bs, class Index>
inline void load_matrices_soa(const T* m, index_t cnt, T (&a)[9][Bs], Index idx) noexcept {
#if EIGROT_HAVE_SSE2
  if constexpr (std::is_same_v<T, double>) {
    int row[9];  // entry c goes to row row[c]
    for (int k = 0; k < 9; ++k) row[idx(k)] = k;
    index_t j = 0;
    for (; j + 2 <= cnt; j += 2) {
      // p: (j.0, j.1) .. (j.6, j.7), (j.8, j+1.0), (j+1.1, j+1.2) .. (j+1.7, j+1.8)
      __m128d p[9];
      const double* e = m + 9 * j;
      for (std::size_t k = 0; k < 9; ++k) p[k] = _mm_loadu_pd(e + 2 * k);
      // r[c] = (entry c of matrix j, of matrix j + 1)
      __m128d r[9];
      for (std::size_t c = 0; c < 8; c += 2) {
        r[c] = _mm_shuffle_pd(p[c / 2], p[4 + c / 2], 2);
        r[c + 1] = _mm_shuffle_pd(p[c / 2], p[5 + c / 2], 1);
      }
      r[8] = _mm_shuffle_pd(p[4], p[8], 2);
      for (std::size_t c = 0; c < 9; ++c) _mm_storeu_pd(&a[row[c]][j], r[c]);
    }
    for (; j < cnt; ++j)
      for (int k = 0; k < 9; ++k) a[k][j] = m[9 * j + idx(k)];
    return;
  }
#endif
  for (index_t j = 0; j < cnt; ++j)
    for (int k = 0; k < 9; ++k) a[k][j] = m[9 * j + idx(k)];
}

/// Where the blocked kernels write their results: out, dense, K scalars per
/// element, one block after the other (each write continuing where the
/// previous one ended, as the kernels do). Large outputs are written with
/// non-temporal (streaming) stores: a normal store first reads the cache line
/// it writes into (read for ownership), so a kernel that writes more than it
/// reads moves up to twice the bytes of the output; streaming stores write
/// whole lines without that, as memcpy does, and keep the output from
/// evicting the input from the caches. They pay only for outputs much larger
/// than the caches; for smaller ones (which the caller will likely read
/// again soon) the stores are plain.
/// Only whole 64-byte lines are streamed: a line streamed in two pieces at
/// different times (a block's output seldom ends on a line boundary, and
/// numpy's large arrays start at 16 mod 64) can reach memory as two partial
/// writes, which cost more than plain stores. So each block is assembled in
/// a local buffer at the output's offset within a line, the part of its last
/// line that it does not fill is held back and completed by the next block,
/// and only the first and the last line of the whole output, which other
/// data may share, get plain stores (the last one in the destructor, whose
/// sfence then orders the streamed stores before anything the caller does
/// next). Streaming uses SSE2, part of every x86-64. A block must be written
/// after every input it reads was loaded (in place: out = in), as the
/// kernels do; the held-back bytes are outputs of elements already loaded.
template <class T>
class BlockWriter {
 public:
  /// Outputs of at least this many bytes are streamed.
  static constexpr std::size_t kStreamBytes = std::size_t(8) << 20;

  BlockWriter(T* out, index_t n_scalars) noexcept
      : out_(out),
        stream_(kCanStream && streaming() == Streaming::automatic &&
                static_cast<std::size_t>(n_scalars) * sizeof(T) >= kStreamBytes &&
                reinterpret_cast<std::uintptr_t>(out) % sizeof(T) == 0) {}
  BlockWriter(const BlockWriter&) = delete;
  BlockWriter& operator=(const BlockWriter&) = delete;
  ~BlockWriter() {
    if (!stream_) return;
    flush();
#if EIGROT_HAVE_SSE2
    _mm_sfence();
#endif
  }

  /// Write the cnt elements of the block starting at element i0: fill(dst)
  /// stores them as dense AoS at dst (K scalars each).
  template <std::size_t K, std::size_t Bs = std::size_t(kBlock), class F>
  void write(index_t i0, index_t cnt, F&& fill) noexcept {
    T* dst = out_ + static_cast<index_t>(K) * i0;
    if (!stream_) {
      fill(dst);
      return;
    }
    const auto d = reinterpret_cast<std::uintptr_t>(dst);
    const std::size_t off = d % 64;  // the block's bytes go to buf[off, end)
    const std::size_t end =
        off + static_cast<std::size_t>(K) * static_cast<std::size_t>(cnt) * sizeof(T);
    auto* const line = reinterpret_cast<unsigned char*>(d - off);
    if (held_ != 0 && (line_ != line || held_ != off)) flush();  // (not contiguous)
    alignas(64) unsigned char buf[64 + K * Bs * sizeof(T) + 64];
    std::memcpy(buf, carry_, 64);  // (fixed size: no call) the held-back start of the line
    fill(reinterpret_cast<T*>(buf + off));
    std::size_t from = 0;  // the first byte of buf to stream, a line boundary
    if (held_ == 0 && off != 0) {
      // the line holds bytes that are not ours: plain stores of our part
      const std::size_t first = std::min<std::size_t>(end, 64);
      std::memcpy(line + off, buf + off, first - off);
      from = 64;
    }
    const std::size_t full = std::max(from, end / 64 * 64);  // the end of the last whole line
    if (full > from) stream_lines(buf + from, line + from, (full - from) / 64);
    // the part of the last line this block fills waits for the next one
    held_ = end > full ? end - full : 0;
    line_ = line + full;
    std::memcpy(carry_, buf + full, 64);
  }

  /// Write a block held as K arrays (o[k][j] is component k of element j).
  template <std::size_t K, std::size_t Bs>
  void write(index_t i0, index_t cnt, const T (&o)[K][Bs]) noexcept {
    write<K, Bs>(i0, cnt, [&](T* d) { store_aos(d, cnt, o); });
  }

 private:
#if EIGROT_HAVE_SSE2
  static constexpr bool kCanStream = true;
  /// Stream `lines` 64-byte lines from src to dst (both 64-byte aligned).
  static void stream_lines(const unsigned char* src, unsigned char* dst,
                           std::size_t lines) noexcept {
    auto* dv = reinterpret_cast<__m128i*>(dst);
    const auto* sv = reinterpret_cast<const __m128i*>(src);
    for (std::size_t c = 0; c < 4 * lines; ++c) _mm_stream_si128(dv + c, _mm_load_si128(sv + c));
  }
#else
  static constexpr bool kCanStream = false;
  static void stream_lines(const unsigned char*, unsigned char*, std::size_t) noexcept {}
#endif
  /// The held-back bytes: plain stores.
  void flush() noexcept {
    if (held_ != 0) std::memcpy(line_, carry_, held_);
    held_ = 0;
  }
  T* out_;
  bool stream_;
  unsigned char* line_ = nullptr;  // the line the held-back bytes start
  std::size_t held_ = 0;           // how many bytes are held back
  alignas(64) unsigned char carry_[64] = {};
};

/// Ask for the input of the block kPrefetchBlocks ahead of the one at p
/// (K scalars per element) to be brought into the cache: the hardware
/// prefetcher alone leaves the blocked matrix kernels waiting for memory
/// (matrix_to_quat at N = 1e6: 18.5 -> 16 ns per rotation with it; one to
/// two blocks ahead measured best). A hint only: no fault for addresses
/// past the end.
inline constexpr index_t kPrefetchBlocks = 2;
template <index_t K, class T>
inline void prefetch_ahead(const T* p) noexcept {
#if defined(__GNUC__)
  constexpr std::size_t bytes = std::size_t(K) * kBlock * sizeof(T);
  // (integer arithmetic: the address may lie past the end of the array)
  const std::uintptr_t b = reinterpret_cast<std::uintptr_t>(p) + bytes * kPrefetchBlocks;
  for (std::size_t off = 0; off < bytes; off += 64)
    __builtin_prefetch(reinterpret_cast<const void*>(b + off));
#else
  static_cast<void>(p);
#endif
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
template <class T, class Index>
inline void load_checked_block(const T* m, index_t cnt, bool check, T (&a)[9][kBlock],
                               bool (&accept)[kBlock], Index idx) noexcept {
  prefetch_ahead<9>(m);
  load_matrices_soa(m, cnt, a, idx);
  if (cnt < kBlock) {  // the last block: pad it
    for (index_t j = cnt; j < kBlock; ++j)
      for (index_t k = 0; k < 9; ++k) a[k][j] = (k % 4 == 0) ? T(1) : T(0);
  }
  if (!check) {
    for (index_t j = 0; j < kBlock; ++j) accept[j] = true;
    return;
  }
  fast_accept_block(a, accept);
  for (index_t j = 0; j < cnt; ++j)
    if (!accept[j]) accept[j] = acceptable_rotation(load_mat(m + 9 * j));
}
template <class T>
inline void load_checked_block(const T* m, index_t cnt, bool check, T (&a)[9][kBlock],
                               bool (&accept)[kBlock]) noexcept {
  load_checked_block(m, cnt, check, a, accept, [](int k) { return k; });
}

}  // namespace detail

// --------------------------------------------------------------------------
// Quaternion algebra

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
    for (index_t j = 0; j < B; ++j) {
      // eigrot::quat_rotate: t = 2 (u x v); v + (s t + u x t) (1 / |q|^2)
      const T x = qx[j], y = qy[j], z = qz[j], w = qw[j];
      const T nn = detail::eigen_squared_norm(w, x, y, z);
      const T tx = T(2) * (y * vz[j] - z * vy[j]);
      const T ty = T(2) * (z * vx[j] - x * vz[j]);
      const T tz = T(2) * (x * vy[j] - y * vx[j]);
      const T rn = T(1) / nn;
      ox[j] = vx[j] + (w * tx + (y * tz - z * ty)) * rn;
      oy[j] = vy[j] + (w * ty + (z * tx - x * tz)) * rn;
      oz[j] = vz[j] + (w * tz + (x * ty - y * tx)) * rn;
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

/// The cnt <= kBlock dense quaternions at q as four arrays, the rest of the
/// block padded with the identity; asks for the block kPrefetchBlocks ahead.
template <class T>
inline void load_quat_block(const T* q, index_t cnt, T (&w)[kBlock], T (&x)[kBlock],
                            T (&y)[kBlock], T (&z)[kBlock]) noexcept {
  prefetch_ahead<4>(q);
  for (index_t j = 0; j < cnt; ++j) {
    const T* a = q + 4 * j;
    w[j] = a[0], x[j] = a[1], y[j] = a[2], z[j] = a[3];
  }
  for (index_t j = cnt; j < kBlock; ++j) w[j] = T(1), x[j] = y[j] = z[j] = T(0);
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
  return detail::quat_to_matrix_blocked(q, out, n);
}

/// `check`: count (and set to NaN) matrices that are clearly no rotation
/// (see eigrot::acceptable_rotation). Blocked: per element exactly
/// eigrot::matrix_to_quat (detail::shepperd's selects vectorise).
namespace detail {
/// The quaternions (eigrot::matrix_to_quat) of the block of cnt <= kBlock
/// matrices at m, as four arrays, and whether each passed the rotation test
/// (always, without `check`).
template <class T>
inline void matrix_quat_block(const T* m, index_t cnt, bool check, T (&o)[4][kBlock],
                              bool (&accept)[kBlock]) noexcept {
  T a[9][kBlock];
  load_checked_block(m, cnt, check, a, accept);
  for (index_t j = 0; j < kBlock; ++j) {
    T w, x, y, z;
    eigrot::detail::shepperd(a[0][j], a[1][j], a[2][j], a[3][j], a[4][j], a[5][j], a[6][j],
                             a[7][j], a[8][j], w, x, y, z);
    eigrot::detail::normalize4(w, x, y, z);
    o[0][j] = w, o[1][j] = x, o[2][j] = y, o[3][j] = z;
  }
  canonical_block(o[0], o[1], o[2], o[3]);
}
}  // namespace detail

template <class T>
BatchStatus matrix_to_quat(const T* m, T* out, index_t n, bool check = true) noexcept {
  BatchStatus st;
  constexpr index_t B = detail::kBlock;
  detail::BlockWriter<T> wr(out, 4 * n);
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T o[4][B];
    bool accept[B];
    detail::matrix_quat_block(m + 9 * i0, cnt, check, o, accept);
    for (index_t j = 0; j < cnt; ++j)
      if (!accept[j]) {
        st.flag(i0 + j);
        for (int k = 0; k < 4; ++k) o[k][j] = nan_v<T>;
      }
    wr.write(i0, cnt, o);
  }
  return st;
}

// --------------------------------------------------------------------------
// Axis-angle and rotation vectors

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
/// the half angles by one vectorised half_angle_of pass (the rest by
/// sincos, half_angle_redo); then the quaternion (c, (s / |u|) u) of every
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
    T u[3][B], n2[B], t[B], c[B], s[B], odd[B], slow[B];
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
    for (index_t j = 0; j < B; ++j) slow[j] = eigrot::detail::half_angle_of(t[j], c[j], s[j]);
    if (eigrot::detail::any_flag(slow)) half_angle_redo(t, slow, cnt, c, s);
    T q[4][B];
    for (index_t j = 0; j < B; ++j) {
      const T g = s[j] / std::sqrt(n2[j]);
      q[0][j] = c[j];
      for (int k = 0; k < 3; ++k) q[1 + k][j] = g * u[k][j];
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

template <class T>
BatchStatus axis_angle_to_matrix(const T* axis, index_t axis_step, const T* angle,
                                 index_t angle_step, T* out, index_t n) noexcept {
  return detail::axis_angle_blocked<9>(axis, axis_step, angle, angle_step, out, n,
                                       detail::matrix_block<T, detail::kBlock>);
}

template <class T>
BatchStatus axis_angle_to_quat(const T* axis, index_t axis_step, const T* angle,
                               index_t angle_step, T* out, index_t n) noexcept {
  return detail::axis_angle_blocked<4>(axis, axis_step, angle, angle_step, out, n,
                                       detail::canonical_quat_block<T, detail::kBlock>);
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

namespace detail {
/// Where the axis-angle and rotation-vector kernels put element i:
/// (i, axis, angle) stores it, nan(i) stores NaN.
template <class T>
struct AxisAngleOut {
  T* axis;
  T* angle;
  void operator()(index_t i, const Vec3<T>& u, T t) const noexcept {
    store_vec(u, axis + 3 * i);
    angle[i] = t;
  }
  void nan(index_t i) const noexcept {
    store_nan(axis + 3 * i, 3);
    angle[i] = nan_v<T>;
  }
};
template <class T>
struct RotvecOut {
  T* out;
  void operator()(index_t i, const Vec3<T>& u, T t) const noexcept {
    store_vec(eigrot::detail::rotvec_of(u, t), out + 3 * i);
  }
  void nan(index_t i) const noexcept { store_nan(out + 3 * i, 3); }
};
}  // namespace detail

/// Zero quaternions get NaN and are counted in the returned status.
template <class T>
BatchStatus quat_to_axis_angle(const T* q, T* axis_out, T* angle_out, index_t n) noexcept {
  const detail::AxisAngleOut<T> o{axis_out, angle_out};
  return detail::quat_axis_angle_blocked(q, n, [&o](index_t i) { o.nan(i); }, o);
}

template <class T>
void rotvec_to_matrix(const T* r, T* out, index_t n) noexcept {
  detail::rotvec_blocked<9>(r, out, n, detail::matrix_block<T, detail::kRotvecBlock>);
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
template <class T, class Out>
inline BatchStatus matrix_axis_angle_blocked(const T* m, index_t n, bool check,
                                             const Out& out) noexcept {
  BatchStatus st;
  constexpr index_t B = kBlock;
  if (n < B / 2) {
    // A short batch: the single-rotation functions (the same results) cost
    // less than a whole padded block.
    for (index_t i = 0; i < n; ++i) {
      const Mat3<T> a = load_mat(m + 9 * i);
      if (check && !acceptable_rotation(a)) {
        st.flag(i);
        out.nan(i);
        continue;
      }
      Vec3<T> u;
      T t;
      eigrot::matrix_to_axis_angle(a, u, t);
      out(i, u, t);
    }
    return st;
  }
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T o[4][B];
    bool accept[B];
    matrix_quat_block(m + 9 * i0, cnt, check, o, accept);
    T q[4 * B];
    for (index_t j = 0; j < cnt; ++j)
      for (index_t k = 0; k < 4; ++k) q[4 * j + k] = o[k][j];
    // A quaternion of a rotation is never zero, but with check = false the
    // normalisation of a garbage matrix can give 0 (e.g. 1e300 entries):
    // that is no error here, and gets what eigrot::quat_to_axis_angle gives.
    quat_axis_angle_blocked(
        q, cnt,
        [&](index_t j) {
          Vec3<T> u;
          T t;
          eigrot::quat_to_axis_angle(load_quat(q + 4 * j), u, t);
          out(i0 + j, u, t);
        },
        [&](index_t j, const Vec3<T>& u, T t) { out(i0 + j, u, t); });
    for (index_t j = 0; j < cnt; ++j)
      if (!accept[j]) {
        st.flag(i0 + j);
        out.nan(i0 + j);
      }
  }
  return st;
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
