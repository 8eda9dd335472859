// eigrot/batch/block.hpp - the memory side of the blocked batch kernels:
// blocks of kBlock elements loaded as structure of arrays, stored back as
// arrays of structures, large outputs written with streaming stores, the
// input of later blocks prefetched.
//
// Most kernels work on blocks of kBlock elements: load the block into
// structure-of-arrays locals (the AoS layouts, 4 in and 9 out per element,
// defeat loop vectorisation otherwise), run branch-free loops over it that
// the compiler vectorises, store it back (store_aos, through a BlockWriter),
// and only then deal with the rare bad elements in a scalar fix-up pass over
// the block, from the loaded copy (the output may be the input); see
// eigrot/batch.hpp for the conventions and eigrot/batch/elements.hpp for the
// per-element checks. Streaming stores and the SSE2 transposes use SSE2
// (part of every x86-64); elsewhere the plain loops are used. With GCC or
// clang the streaming copy takes 32-byte AVX stores where the CPU has AVX,
// and so do the stores of the 27-output Jacobian blocks (store_aos_avx):
// separate target("avx") functions chosen at run time, whatever path the
// kernel itself runs (they move bytes only, so results are the same).
// -DEIGROT_NO_AVX_STREAM keeps both to SSE2.
// Needs only eigrot/types.hpp: the bindings' batching.hpp includes it alone.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#define EIGROT_HAVE_SSE2 1
#else
#define EIGROT_HAVE_SSE2 0
#endif
#if EIGROT_HAVE_SSE2 && defined(__GNUC__) && !defined(EIGROT_NO_AVX_STREAM)
#include <immintrin.h>
#define EIGROT_HAVE_AVX_STREAM 1
#else
#define EIGROT_HAVE_AVX_STREAM 0
#endif

#include "../types.hpp"

// Marks the batch layer (tests/cpp/CMakeLists.txt: no single-rotation header
// may pull it in).
#define EIGROT_BATCH_LAYER 1

namespace eigrot::batch {

/// Asks GCC and clang to unroll the loop that follows completely (a loop
/// over the components of an element, whose trip count is a constant that
/// GCC's heuristics leave rolled above 16: store_aos's transposes of 27 and
/// 36 components ran at 2.6x their instructions rolled).
#if defined(__GNUC__)
#define EIGROT_UNROLL _Pragma("GCC unroll 64")
#else
#define EIGROT_UNROLL
#endif
/// Keeps a function called once per block out of its caller (so that the
/// caller stays small enough to be inlined into the kernels' loops).
#if defined(__GNUC__)
#define EIGROT_NOINLINE __attribute__((noinline))
#elif defined(_MSC_VER)
#define EIGROT_NOINLINE __declspec(noinline)
#else
#define EIGROT_NOINLINE
#endif

namespace detail {
/// Set the k values at p to NaN (the outputs of a bad element).
template <class T>
inline void store_nan(T* p, int k) noexcept {
  for (int i = 0; i < k; ++i) p[i] = nan_v<T>;
}

/// Elements per block of the blocked kernels (see the file comment).
inline constexpr index_t kBlock = 16;
/// The rotation-vector kernels' blocks (rotvec_blocked): twice as long, 20 %
/// faster there (more independent work per loop); slower in the others.
inline constexpr index_t kRotvecBlock = 2 * kBlock;

/// Elements per chunk of for_each_widened_chunk.
inline constexpr index_t kWideChunk = 4 * kBlock;

/// float data computed in double (eigrot::detail::work_t, issue #14): the n
/// elements of K scalars at `in` in chunks of kWideChunk, each widened into a
/// local array `a`, then f(i0, cnt, a) (i0: the chunk's first element). The
/// float kernels that run their double form this way (the Euler extraction,
/// the matrix and quaternion extractions of axis-angle, rotation vector and
/// quaternion, rotation vector -> matrix) give per element the double
/// result, so their batch == single holds for any chunk.
template <std::size_t K, class T, class F>
inline void for_each_widened_chunk(const T* in, index_t n, F&& f) noexcept {
  using W = eigrot::detail::work_t<T>;
  constexpr index_t k = static_cast<index_t>(K);
  for (index_t i0 = 0; i0 < n; i0 += kWideChunk) {
    const index_t cnt = std::min(kWideChunk, n - i0);
    W a[K * static_cast<std::size_t>(kWideChunk)];
    for (index_t j = 0; j < k * cnt; ++j) a[j] = W(in[k * i0 + j]);
    f(i0, cnt, static_cast<const W*>(a));
  }
}

/// out[j] = w[j] rounded to T, j < count (the outputs of a kernel computed
/// in double for float data).
template <class T, class W>
inline void store_rounded(const W* w, T* out, index_t count) noexcept {
  for (index_t j = 0; j < count; ++j) out[j] = static_cast<T>(w[j]);
}

/// for_each_widened_chunk for a kernel with KO dense outputs per element:
/// f(i0, cnt, a, o) writes the chunk's KO cnt outputs in double to o, which
/// are then rounded once into out (store_rounded).
template <std::size_t KI, std::size_t KO, class T, class F>
inline void for_each_widened_output(const T* in, T* out, index_t n, F&& f) noexcept {
  using W = eigrot::detail::work_t<T>;
  constexpr index_t ko = static_cast<index_t>(KO);
  for_each_widened_chunk<KI>(in, n, [&](index_t i0, index_t cnt, const W* a) {
    W o[KO * static_cast<std::size_t>(kWideChunk)];
    f(i0, cnt, a, static_cast<W*>(o));
    store_rounded(static_cast<const W*>(o), out + ko * i0, ko * cnt);
  });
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
#if EIGROT_HAVE_AVX_STREAM
/// Whether the CPU has AVX (the run-time choice of the AVX data movement
/// below and of BlockWriter's streaming copy).
inline bool avx_ok() noexcept {
  static const bool ok = __builtin_cpu_supports("avx");
  return ok;
}
/// store_aos for 27 doubles per element where the CPU has AVX, four
/// elements at a time: 4x4 transposes of components k..k+3 (k < 24) in
/// 32-byte registers, then components 24..26 by 2x2 transposes of pairs.
/// A separate target("avx") function, chosen at run time whatever path the
/// kernel itself runs (it moves bytes only, so results are the same; GCC
/// cannot inline AVX intrinsics into the portable header, and its generic
/// 32-byte vectors lowered to SSE2 ran 2.7x slower). Returns the elements
/// stored (cnt rounded down to a multiple of 4).
template <std::size_t K, std::size_t Bs>
__attribute__((target("avx"), noinline)) index_t store_aos_avx(double* d, index_t cnt,
                                                               const double (&o)[K][Bs]) noexcept {
  static_assert(K % 4 == 3 && K >= 7, "the tail below is that of K % 4 = 3");
  constexpr std::size_t K4 = K / 4 * 4;
  index_t j = 0;
  for (; j + 4 <= cnt; j += 4) {
    double* e = d + K * static_cast<std::size_t>(j);
    EIGROT_UNROLL
    for (std::size_t k = 0; k < K4; k += 4) {
      const __m256d r0 = _mm256_loadu_pd(&o[k][j]), r1 = _mm256_loadu_pd(&o[k + 1][j]);
      const __m256d r2 = _mm256_loadu_pd(&o[k + 2][j]), r3 = _mm256_loadu_pd(&o[k + 3][j]);
      const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
      const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
      _mm256_storeu_pd(e + k, _mm256_permute2f128_pd(t0, t2, 0x20));
      _mm256_storeu_pd(e + K + k, _mm256_permute2f128_pd(t1, t3, 0x20));
      _mm256_storeu_pd(e + 2 * K + k, _mm256_permute2f128_pd(t0, t2, 0x31));
      _mm256_storeu_pd(e + 3 * K + k, _mm256_permute2f128_pd(t1, t3, 0x31));
    }
    // The last three components of two elements i, i + 1 at a time by 2x2
    // transposes of pairs: (K-3, K-2) of i, (K-1 of i, 0 of i + 1), (K-4,
    // K-3) of i + 1 and (K-2, K-1) of i + 1 (0 and K-4 again: the same
    // values).
    EIGROT_UNROLL
    for (std::size_t i = 0; i < 4; i += 2) {
      const index_t jj = j + static_cast<index_t>(i);
      double* f = e + K * i;
      const __m128d a0 = _mm_loadu_pd(&o[0][jj]), a4 = _mm_loadu_pd(&o[K - 4][jj]);
      const __m128d a3 = _mm_loadu_pd(&o[K - 3][jj]), a2 = _mm_loadu_pd(&o[K - 2][jj]);
      const __m128d a1 = _mm_loadu_pd(&o[K - 1][jj]);
      _mm_storeu_pd(f + K - 3, _mm_unpacklo_pd(a3, a2));
      _mm_storeu_pd(f + K - 1, _mm_shuffle_pd(a1, a0, 2));
      _mm_storeu_pd(f + 2 * K - 4, _mm_unpackhi_pd(a4, a3));
      _mm_storeu_pd(f + 2 * K - 2, _mm_unpackhi_pd(a2, a1));
    }
  }
  return j;
}
#endif

#if EIGROT_HAVE_SSE2
/// The 16-byte pairs of the dense AoS form of elements j, j + 1 of a block
/// of doubles held as K arrays, by 2x2 transposes, for store_aos and
/// BlockWriter's streamed whole blocks: put(m, v) gets the m-th (m < K),
/// doubles 2m, 2m + 1 of the two elements' 2K (16-byte aligned when the
/// first element's are). Row k of o is loaded once and combined with row
/// k + 1 (put's stores may alias o as far as the compiler knows, so a value
/// to be reused must be held in a register): for even K, rows 2i, 2i + 1
/// give pair i (unpacklo) and pair K/2 + i (unpackhi); for odd K, rows k,
/// k + 1 give pair k/2 of element j for even k (unpacklo) and pair
/// (K + k)/2 of element j + 1 for odd k (unpackhi), and rows K - 1, 0 the
/// pair between the two.
template <std::size_t K, std::size_t Bs, class Put>
inline void aos_pairs(const double (&o)[K][Bs], index_t j, Put&& put) noexcept {
  const auto at = [&](std::size_t k) { return _mm_loadu_pd(&o[k][j]); };
  if constexpr (K % 2 == 0) {
    EIGROT_UNROLL
    for (std::size_t k = 0; k < K; k += 2) {
      const __m128d a = at(k), b = at(k + 1);
      put(k / 2, _mm_unpacklo_pd(a, b));
      put((K + k) / 2, _mm_unpackhi_pd(a, b));
    }
  } else {
    const __m128d first = at(0);
    __m128d prev = first;
    EIGROT_UNROLL
    for (std::size_t k = 0; k + 1 < K; ++k) {
      const __m128d next = at(k + 1);
      if (k % 2 == 0)
        put(k / 2, _mm_unpacklo_pd(prev, next));
      else
        put((K + k) / 2, _mm_unpackhi_pd(prev, next));
      prev = next;
    }
    put(K / 2, _mm_shuffle_pd(prev, first, 2));  // (K-1 of j, 0 of j + 1)
  }
}
#endif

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
  } else if constexpr (K >= 16 && std::is_same_v<T, double>) {
    // The derivative kernels' 18, 27 and 36 outputs: K pairs per two
    // elements (aos_pairs; odd K: the middle pair straddles them). (For
    // K = 9 aos_pairs' order of stores, alternating between the two
    // elements, ran 4-45 % slower in cache than the sequential one above.)
#if EIGROT_HAVE_AVX_STREAM
    // K = 27 (the Euler and omega-phi-kappa Jacobians) with AVX: 4x4
    // transposes (store_aos_avx). For K = 36 (quat_to_matrix_jacobian) they
    // were 8 % faster in cache but 4-14 % slower at N = 1e6, so not there.
    if constexpr (K == 27)
      if (avx_ok()) j = store_aos_avx(d, cnt, o);
#endif
    for (; j + 2 <= cnt; j += 2) {
      double* const e = d + K * static_cast<std::size_t>(j);
      aos_pairs(o, j, [e](std::size_t m, __m128d v) { _mm_storeu_pd(e + 2 * m, v); });
    }
  } else if constexpr (K >= 16 && std::is_same_v<T, float>) {
    // 4x4 transposes of components k..k+3 of elements j..j+3; the last K % 4
    // components one by one.
    for (; j + 4 <= cnt; j += 4) {
      float* e = d + K * static_cast<std::size_t>(j);
      EIGROT_UNROLL
      for (std::size_t k = 0; k + 4 <= K; k += 4) {
        __m128 r0 = _mm_loadu_ps(&o[k][j]), r1 = _mm_loadu_ps(&o[k + 1][j]);
        __m128 r2 = _mm_loadu_ps(&o[k + 2][j]), r3 = _mm_loadu_ps(&o[k + 3][j]);
        _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
        _mm_storeu_ps(e + k, r0), _mm_storeu_ps(e + K + k, r1);
        _mm_storeu_ps(e + 2 * K + k, r2), _mm_storeu_ps(e + 3 * K + k, r3);
      }
      for (std::size_t k = K / 4 * 4; k < K; ++k)
        for (std::size_t i = 0; i < 4; ++i) e[K * i + k] = o[k][j + static_cast<index_t>(i)];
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
/// a local buffer at the output's offset within a line (or, for whole blocks
/// of doubles, 16-byte aligned, its whole lines streamed straight from the
/// block: write_whole_block), the part of its last line that it does not
/// fill is held back and completed by the next block,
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

  /// Streams when both decisions allow it: the kernel's (`policy` off: plain
  /// stores always, for the kernels whose arithmetic outweighs their stores,
  /// where streaming measured slower whatever the output) and the caller's
  /// (the thread's streaming(): off for outputs whose pages are new), and the
  /// output is at least kStreamBytes.
  BlockWriter(T* out, index_t n_scalars, Streaming policy = Streaming::automatic) noexcept
      : out_(out),
        stream_(kCanStream && policy == Streaming::automatic &&
                streaming() == Streaming::automatic &&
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
#if EIGROT_HAVE_SSE2
    if constexpr (std::is_same_v<T, double> && K >= 3 && Bs >= 4 && Bs % 2 == 0 &&
                  K * Bs * sizeof(T) % 64 == 0) {  // (write_pairs' preconditions)
      auto* const dst = reinterpret_cast<unsigned char*>(out_ + static_cast<index_t>(K) * i0);
      if (stream_ && cnt == static_cast<index_t>(Bs) &&
          reinterpret_cast<std::uintptr_t>(dst) % 16 == 0) {
        // (out of line for the small elements, whose kernels GCC otherwise
        // compiles an instruction per element longer in their plain-store
        // path; inline for the derivatives', where out of line measured 2-10
        // more per element)
        if constexpr (K >= 16)
          write_whole_block(dst, o);
        else
          write_whole_block_noinline(dst, o);
        return;
      }
    }
#endif
    write<K, Bs>(i0, cnt, [&](T* d) { store_aos(d, cnt, o); });
  }

 private:
#if EIGROT_HAVE_SSE2
  /// write() of a whole block (Bs elements) of doubles that fills whole
  /// lines (K Bs 8 bytes a multiple of 64: every K for Bs = kBlock), streamed,
  /// its start 16-byte aligned (numpy's large arrays are, and the kernels'
  /// blocks start at multiples of Bs elements): aos_pairs gives the
  /// block's 16-byte pairs in memory order, each aligned, and those in the
  /// block's whole lines are streamed straight to the output instead of
  /// through write()'s local buffer (whose copy was 27 of opk_jacobian's 161
  /// instructions per element; kernels_ab.sh, N = 1e6 into an existing
  /// output: opk_jacobian and euler_jacobian 0.90x, quat_to_matrix_jacobian
  /// 0.84x, the rotation and quaternion kernels 0.93-1.0x). The lines the
  /// block shares with its neighbours are handled as write()'s: the rest of
  /// the line the previous block began is completed in carry_ and streamed
  /// (plain stores at the output's start), the start of the line the next
  /// block completes is held back (Off bytes, as the block is whole lines
  /// long). Off, dst's offset in its line, is a template constant
  /// (write_whole_block dispatches on it), so which pairs fall in those lines
  /// is known at compile time and the stores have no branches.
  template <std::size_t K, std::size_t Bs>
  void write_whole_block(unsigned char* dst, const double (&o)[K][Bs]) noexcept {
    switch (reinterpret_cast<std::uintptr_t>(dst) % 64) {
      case 0: return write_pairs<0>(dst, o);
      case 16: return write_pairs<16>(dst, o);
      case 32: return write_pairs<32>(dst, o);
      default: return write_pairs<48>(dst, o);
    }
  }
  template <std::size_t K, std::size_t Bs>
  EIGROT_NOINLINE void write_whole_block_noinline(unsigned char* dst,
                                                  const double (&o)[K][Bs]) noexcept {
    write_whole_block(dst, o);
  }
  template <std::size_t Off, std::size_t K, std::size_t Bs>
  void write_pairs(unsigned char* dst, const double (&o)[K][Bs]) noexcept {
    constexpr std::size_t bytes = K * Bs * sizeof(double);
    static_assert(bytes % 64 == 0 && Bs % 2 == 0 && Bs >= 4 && Off % 16 == 0 && Off < 64);
    constexpr std::size_t hb = (64 - Off) % 64;  // [0, hb): the rest of a line begun before
    constexpr std::size_t tb = bytes - Off;      // [tb, bytes): the start of the next one
    constexpr std::size_t pair_bytes = 2 * K * sizeof(double);  // of two elements
    constexpr index_t np = static_cast<index_t>(Bs / 2);
    static_assert(hb <= pair_bytes && bytes - tb <= pair_bytes);
    unsigned char* const line = dst - Off;
    if (held_ != 0 && (line_ != line || held_ != Off)) flush();  // (not contiguous)
    unsigned char* const head = held_ != 0 ? carry_ + Off : dst;  // (the output's first line: plain)
    alignas(16) unsigned char tail[64] = {};
    aos_pairs(o, 0, [&](std::size_t m, __m128d v) {
      const std::size_t b = 16 * m;  // (constant once unrolled: no branch left)
      if (b < hb)
        _mm_store_pd(reinterpret_cast<double*>(head + b), v);
      else
        _mm_stream_pd(reinterpret_cast<double*>(dst + b), v);
    });
    if (held_ != 0) stream_lines(carry_, line, 1);
    for (index_t p = 1; p + 1 < np; ++p) {
      auto* const e = reinterpret_cast<double*>(dst + pair_bytes * static_cast<std::size_t>(p));
      aos_pairs(o, 2 * p, [e](std::size_t m, __m128d v) { _mm_stream_pd(e + 2 * m, v); });
    }
    aos_pairs(o, 2 * (np - 1), [&](std::size_t m, __m128d v) {
      const std::size_t b = pair_bytes * static_cast<std::size_t>(np - 1) + 16 * m;
      if (b >= tb)
        _mm_store_pd(reinterpret_cast<double*>(tail + (b - tb)), v);
      else
        _mm_stream_pd(reinterpret_cast<double*>(dst + b), v);
    });
    held_ = bytes - tb;
    line_ = dst + tb;
    std::memcpy(carry_, tail, 64);
  }
#endif
#if EIGROT_HAVE_SSE2
  static constexpr bool kCanStream = true;
  /// Stream `lines` 64-byte lines from src to dst (both 64-byte aligned).
  static void stream_lines(const unsigned char* src, unsigned char* dst,
                           std::size_t lines) noexcept {
#if EIGROT_HAVE_AVX_STREAM
    if (avx_ok()) {
      stream_lines_avx(src, dst, lines);
      return;
    }
#endif
    // a line per iteration, pointers stepped (GCC kept an index shift in a
    // loop over 16-byte chunks)
    for (; lines != 0; --lines, src += 64, dst += 64) {
      const auto* sv = reinterpret_cast<const __m128i*>(src);
      auto* dv = reinterpret_cast<__m128i*>(dst);
      const __m128i a = _mm_load_si128(sv), b = _mm_load_si128(sv + 1);
      const __m128i c = _mm_load_si128(sv + 2), d = _mm_load_si128(sv + 3);
      _mm_stream_si128(dv, a), _mm_stream_si128(dv + 1, b);
      _mm_stream_si128(dv + 2, c), _mm_stream_si128(dv + 3, d);
    }
  }
#if EIGROT_HAVE_AVX_STREAM
  // Two 32-byte streaming stores per line instead of four 16-byte ones
  // (kernels_ab.sh, N = 1e6 into an existing output: 2-15 % less time for
  // the streamed kernels, e.g. opk_jacobian 28.4 -> 26.3 ns, quat_to_matrix
  // float32 5.5 -> 4.7).
  __attribute__((target("avx"), noinline)) static void stream_lines_avx(
      const unsigned char* src, unsigned char* dst, std::size_t lines) noexcept {
    // two lines per iteration (one: 8 instructions per line, two: 6)
    for (; lines >= 2; lines -= 2, src += 128, dst += 128) {
      const __m256i a = _mm256_load_si256(reinterpret_cast<const __m256i*>(src));
      const __m256i b = _mm256_load_si256(reinterpret_cast<const __m256i*>(src + 32));
      const __m256i c = _mm256_load_si256(reinterpret_cast<const __m256i*>(src + 64));
      const __m256i d = _mm256_load_si256(reinterpret_cast<const __m256i*>(src + 96));
      _mm256_stream_si256(reinterpret_cast<__m256i*>(dst), a);
      _mm256_stream_si256(reinterpret_cast<__m256i*>(dst + 32), b);
      _mm256_stream_si256(reinterpret_cast<__m256i*>(dst + 64), c);
      _mm256_stream_si256(reinterpret_cast<__m256i*>(dst + 96), d);
    }
    if (lines != 0) {
      const __m256i a = _mm256_load_si256(reinterpret_cast<const __m256i*>(src));
      const __m256i b = _mm256_load_si256(reinterpret_cast<const __m256i*>(src + 32));
      _mm256_stream_si256(reinterpret_cast<__m256i*>(dst), a);
      _mm256_stream_si256(reinterpret_cast<__m256i*>(dst + 32), b);
    }
  }
#endif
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

}  // namespace detail

}  // namespace eigrot::batch
