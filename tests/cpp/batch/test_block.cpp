// Tests of eigrot/batch/block.hpp, the memory side of the blocked kernels:
// structure-of-arrays loads and array-of-structures stores (every tail length,
// unaligned buffers, relabelled matrix entries), the identity padding of a
// short block, BlockWriter's plain and streaming writes (outputs above
// kStreamBytes, at every offset within a cache line, in place, with gaps) and
// the per-thread streaming policy. Every result is compared with the layout's
// definition (d[K j + k] = o[k][j]), and every byte outside what a function
// may write is checked to be untouched. Float and double.
#include "eigrot/batch/block.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "helpers.hpp"

using namespace eigrot_test;
using eigrot::index_t;
namespace kb = eigrot::batch;
namespace kbd = eigrot::batch::detail;

namespace {
constexpr std::size_t kB = static_cast<std::size_t>(kbd::kBlock);

/// A value for component k of element i: distinct, exact in float up to 2^24.
template <class T>
T value(index_t i, std::size_t k, std::size_t K) {
  return static_cast<T>(static_cast<double>(i) * static_cast<double>(K) +
                        static_cast<double>(k) + 1.0);
}
template <class T>
constexpr T kSentinel = T(-7.25);

template <class T, std::size_t K>
void check_store_aos() {
  for (std::size_t shift : {std::size_t(0), std::size_t(1)}) {  // aligned and not
    for (index_t cnt = 0; cnt <= kbd::kBlock; ++cnt) {
      T o[K][kB];
      for (std::size_t k = 0; k < K; ++k)
        for (std::size_t j = 0; j < kB; ++j) o[k][j] = value<T>(index_t(j), k, K);
      std::vector<T> d(K * kB + 8, kSentinel<T>);
      kbd::store_aos(d.data() + shift, cnt, o);
      int wrong = 0;
      for (std::size_t i = 0; i < d.size(); ++i) {
        const std::ptrdiff_t p = std::ptrdiff_t(i) - std::ptrdiff_t(shift);
        const bool ours = p >= 0 && p < std::ptrdiff_t(K) * cnt;
        const T want = ours ? o[std::size_t(p) % K][std::size_t(p) / K] : kSentinel<T>;
        wrong += !same_bits(d[i], want);
      }
      CAPTURE(K);
      CAPTURE(cnt);
      CAPTURE(shift);
      CHECK(wrong == 0);
    }
  }
}

/// Write n elements of K components through a BlockWriter, in writes of
/// counts taken in turn from `counts` (a negative count -g: skip g elements, a
/// gap left unwritten), into a buffer whose output starts `shift` scalars after a
/// 64-byte boundary; the number of wrong scalars, inside and around the output.
template <class T, std::size_t K, std::size_t Bs = kB>
int writer_errors(index_t n, std::size_t shift, kb::Streaming policy,
                  const std::vector<index_t>& counts, bool in_place = false) {
  const std::size_t line = 64 / sizeof(T);
  std::vector<T> mem(K * static_cast<std::size_t>(n) + shift + 3 * line, kSentinel<T>);
  std::size_t base = 0;
  while (reinterpret_cast<std::uintptr_t>(mem.data() + base) % 64 != 0) ++base;
  T* out = mem.data() + base + line + shift;  // a line of sentinels before the output
  std::vector<bool> written(static_cast<std::size_t>(n), false);
  if (in_place)  // the input is the output: element i holds value(i) / 2, exactly
    for (index_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < K; ++k) out[index_t(K) * i + index_t(k)] = value<T>(i, k, K) / 2;
  {
    kb::StreamingScope scope(policy);
    kbd::BlockWriter<T> w(out, index_t(K) * n);
    index_t i0 = 0;
    for (std::size_t c = 0; i0 < n; ++c) {
      const index_t want = counts[c % counts.size()];
      if (want < 0) {  // a gap of -want elements
        i0 += -want;
        continue;
      }
      const index_t cnt = std::min<index_t>(want, n - i0);
      T o[K][Bs];
      for (std::size_t j = 0; j < Bs; ++j)
        for (std::size_t k = 0; k < K; ++k) {
          const index_t i = i0 + index_t(j);
          // in place: read the input as the kernels do, before the block is written
          o[k][j] = in_place ? (i < n ? T(2) * out[index_t(K) * i + index_t(k)] : T(0))
                             : value<T>(i, k, K);
        }
      w.write(i0, cnt, o);
      for (index_t j = 0; j < cnt; ++j) written[static_cast<std::size_t>(i0 + j)] = true;
      i0 += cnt;
    }
  }  // the destructor writes the held-back end of the output
  int wrong = 0;
  const T* const first = mem.data();
  for (std::size_t a = 0; a < mem.size(); ++a) {
    const std::ptrdiff_t p = (first + a) - out;
    T want = kSentinel<T>;
    if (p >= 0 && p < std::ptrdiff_t(K) * n) {
      const index_t i = index_t(p) / index_t(K);
      const std::size_t k = std::size_t(p) % K;
      if (written[static_cast<std::size_t>(i)])
        want = value<T>(i, k, K);
      else
        want = in_place ? value<T>(i, k, K) / 2 : kSentinel<T>;
    }
    wrong += !same_bits(mem[a], want);
  }
  return wrong;
}
}  // namespace

// ---------------------------------------------------------------------------
// Structure of arrays in, arrays of structures out

TEST_CASE_TEMPLATE("store_aos writes d[K j + k] = o[k][j] for j < cnt and nothing else", T,
                   EIGROT_SCALARS) {
  // K = 3, 4, 9: the vectors, quaternions and matrices (each with its own
  // SSE2 transpose for some type), every count of a block (odd tails too).
  check_store_aos<T, 3>();
  check_store_aos<T, 4>();
  check_store_aos<T, 9>();
  check_store_aos<T, 1>();  // the plain loop only
  // The derivative kernels' 18, 27 and 36 (2x2 transposes; for double
  // K = 27 the AVX 4x4 ones of store_aos_avx where the CPU has AVX, whose
  // overlapping stores of the last three components this checks too).
  check_store_aos<T, 18>();
  check_store_aos<T, 27>();
  check_store_aos<T, 36>();
}

TEST_CASE_TEMPLATE("load_matrices_soa reads entry idx(k) of each matrix, only cnt of them", T,
                   EIGROT_SCALARS) {
  const auto identity = [](int k) { return k; };
  const auto transpose = [](int k) { return 3 * (k % 3) + k / 3; };
  // an Euler relabelling (euler_plan of zxz, passive): a permutation of 0..8
  const int perm[9] = {8, 6, 7, 2, 0, 1, 5, 3, 4};
  const auto permuted = [&perm](int k) { return perm[k]; };
  for (std::size_t shift : {std::size_t(0), std::size_t(1)}) {
    std::vector<T> m(9 * kB + 1);
    for (std::size_t i = 0; i < m.size(); ++i) m[i] = static_cast<T>(i) + T(0.5);
    const T* src = m.data() + shift;
    for (index_t cnt = 0; cnt <= kbd::kBlock; ++cnt) {
      int wrong = 0;
      auto run = [&](auto idx) {
        T a[9][kB];
        for (auto& row : a)
          for (auto& x : row) x = kSentinel<T>;
        kbd::load_matrices_soa(src, cnt, a, idx);
        for (int k = 0; k < 9; ++k)
          for (index_t j = 0; j < kbd::kBlock; ++j) {
            const T want = j < cnt ? src[9 * j + idx(k)] : kSentinel<T>;
            wrong += !same_bits(a[k][std::size_t(j)], want);
          }
      };
      run(identity);
      run(transpose);
      run(permuted);
      CAPTURE(cnt);
      CAPTURE(shift);
      CHECK(wrong == 0);
    }
  }
}

TEST_CASE_TEMPLATE("load_quat_block: cnt quaternions as four arrays, padded with the identity", T,
                   EIGROT_SCALARS) {
  for (index_t cnt = 0; cnt <= kbd::kBlock; ++cnt) {
    // exactly cnt quaternions: the reads (and the prefetch hint) end at the buffer
    std::vector<T> q(static_cast<std::size_t>(4 * cnt) + 1);
    for (std::size_t i = 0; i < q.size(); ++i) q[i] = -static_cast<T>(i) - T(1);
    T w[kB], x[kB], y[kB], z[kB];
    kbd::load_quat_block(q.data(), cnt, w, x, y, z);
    int wrong = 0;
    for (index_t j = 0; j < kbd::kBlock; ++j) {
      const std::size_t u = std::size_t(j);
      if (j < cnt) {
        const T* a = q.data() + 4 * j;
        wrong += !(w[u] == a[0] && x[u] == a[1] && y[u] == a[2] && z[u] == a[3]);
      } else {
        wrong += !(w[u] == T(1) && x[u] == T(0) && y[u] == T(0) && z[u] == T(0));
      }
    }
    CAPTURE(cnt);
    CHECK(wrong == 0);
  }
}

TEST_CASE_TEMPLATE("store_nan sets exactly k values to NaN", T, EIGROT_SCALARS) {
  T v[11];
  for (auto& x : v) x = kSentinel<T>;
  kbd::store_nan(v + 1, 9);
  CHECK(v[0] == kSentinel<T>);
  for (int i = 1; i < 10; ++i) CHECK(std::isnan(v[i]));
  CHECK(v[10] == kSentinel<T>);
}

// ---------------------------------------------------------------------------
// BlockWriter

TEST_CASE("the streaming policy is scoped") {
  CHECK((kb::streaming() == kb::Streaming::automatic));  // the default
  {
    kb::StreamingScope off(kb::Streaming::off);
    CHECK((kb::streaming() == kb::Streaming::off));
    {
      kb::StreamingScope on(kb::Streaming::automatic);
      CHECK((kb::streaming() == kb::Streaming::automatic));
    }
    CHECK((kb::streaming() == kb::Streaming::off));  // restored, not reset to the default
  }
  CHECK((kb::streaming() == kb::Streaming::automatic));
}

TEST_CASE_TEMPLATE("BlockWriter, small outputs: every element where it belongs, tails included",
                   T, EIGROT_SCALARS) {
  // Below kStreamBytes: plain stores, whatever the policy.
  for (index_t n : {index_t(0), index_t(1), index_t(15), index_t(16), index_t(17), index_t(100)})
    for (std::size_t shift : {std::size_t(0), std::size_t(1), std::size_t(3)})
      for (auto policy : {kb::Streaming::automatic, kb::Streaming::off}) {
        CAPTURE(n);
        CAPTURE(shift);
        CHECK(writer_errors<T, 4>(n, shift, policy, {kbd::kBlock}) == 0);
        CHECK(writer_errors<T, 9>(n, shift, policy, {kbd::kBlock}) == 0);
        CHECK(writer_errors<T, 3>(n, shift, policy, {kbd::kBlock}) == 0);
      }
}

TEST_CASE_TEMPLATE("BlockWriter, streamed outputs: exact at every offset in a cache line", T,
                   EIGROT_SCALARS) {
  // Matrices (K = 9) above kStreamBytes, so the writer streams whole lines and
  // holds back the partial ones: every offset of the output within a line,
  // a length that ends mid-block and mid-line, in blocks of kBlock.
  const index_t n = index_t(kbd::BlockWriter<T>::kStreamBytes / (9 * sizeof(T))) + 21;
  REQUIRE(std::size_t(9 * n) * sizeof(T) >= kbd::BlockWriter<T>::kStreamBytes);
  // Under the sanitizers (at -O0, where each offset takes seconds) the aligned one, the
  // one element past a line start and the last element of a line: the held-back partial
  // lines at both ends, where an out-of-bounds write would be; every offset elsewhere.
  const std::vector<int> offsets =
      kSanitized ? std::vector<int>{0, 1, 7, 15} : std::vector<int>{0, 1, 2, 3, 5, 7, 8, 13, 15};
  for (int s : offsets) {
    const auto shift = static_cast<std::size_t>(s);
    if (shift >= 64 / sizeof(T)) continue;  // (a line holds 8 doubles)
    CAPTURE(shift);
    CHECK(writer_errors<T, 9>(n, shift, kb::Streaming::automatic, {kbd::kBlock}) == 0);
  }
  // the same output with streaming off gives the same bytes
  CHECK(writer_errors<T, 9>(n, 1, kb::Streaming::off, {kbd::kBlock}) == 0);
}

TEST_CASE_TEMPLATE("BlockWriter, streamed outputs: quaternions, vectors, long blocks, odd writes",
                   T, EIGROT_SCALARS) {
  const std::size_t bytes = kbd::BlockWriter<T>::kStreamBytes;
  const index_t n4 = index_t(bytes / (4 * sizeof(T))) + 5;
  const index_t n3 = index_t(bytes / (3 * sizeof(T))) + 2;
  CHECK(writer_errors<T, 4>(n4, 0, kb::Streaming::automatic, {kbd::kBlock}) == 0);
  CHECK(writer_errors<T, 3>(n3, 2, kb::Streaming::automatic, {kbd::kBlock}) == 0);
  // the rotation-vector kernels' blocks of kRotvecBlock
  constexpr std::size_t kR = static_cast<std::size_t>(kbd::kRotvecBlock);
  CHECK(writer_errors<T, 3, kR>(n3, 1, kb::Streaming::automatic, {kbd::kRotvecBlock}) == 0);
  // writes of any length, each continuing where the previous one ended
  CHECK(writer_errors<T, 9>(index_t(bytes / (9 * sizeof(T))) + 3, 1, kb::Streaming::automatic,
                            {kbd::kBlock, 1, 7, kbd::kBlock, 3}) == 0);
}

TEST_CASE_TEMPLATE("BlockWriter, streamed derivative blocks: 18, 27 and 36 scalars", T,
                   EIGROT_SCALARS) {
  // The derivative kernels' 18, 27 and 36 scalars per element (store_aos's
  // 2x2 transposes, and for double K = 27 the AVX 4x4 ones) through the
  // streaming writer: every offset in a line; writes of every length (odd
  // ones, one element), gaps and in place.
  const std::size_t bytes = kbd::BlockWriter<T>::kStreamBytes;
  const std::vector<index_t> mixed = {kbd::kBlock, 5, 4, 7, kbd::kBlock, 1, 3, 6, -3,
                                      kbd::kBlock, 15, 2, -1};
  const std::vector<int> offsets =
      kSanitized ? std::vector<int>{0, 1, 2, 6} : std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7};
  for (int s : offsets) {
    const auto shift = static_cast<std::size_t>(s) % (64 / sizeof(T));
    CAPTURE(shift);
    const index_t n27 = index_t(bytes / (27 * sizeof(T))) + 13;
    CHECK(writer_errors<T, 27>(n27, shift, kb::Streaming::automatic, {kbd::kBlock}) == 0);
    CHECK(writer_errors<T, 27>(n27, shift, kb::Streaming::automatic, mixed) == 0);
    CHECK(writer_errors<T, 27>(n27, shift, kb::Streaming::automatic, {kbd::kBlock}, true) == 0);
    const index_t n36 = index_t(bytes / (36 * sizeof(T))) + 7;
    CHECK(writer_errors<T, 36>(n36, shift, kb::Streaming::automatic, mixed) == 0);
    const index_t n18 = index_t(bytes / (18 * sizeof(T))) + 9;
    CHECK(writer_errors<T, 18>(n18, shift, kb::Streaming::automatic, mixed, true) == 0);
  }
}

TEST_CASE_TEMPLATE("BlockWriter, streamed outputs: gaps are left untouched", T, EIGROT_SCALARS) {
  // Writes that do not continue the previous one (a gap of 5, then of 40
  // elements): the held-back bytes are written out first, the elements in
  // the gaps keep their values.
  const index_t n = index_t(kbd::BlockWriter<T>::kStreamBytes / (4 * sizeof(T))) + 9;
  CHECK(writer_errors<T, 4>(n, 1, kb::Streaming::automatic, {kbd::kBlock, -5, kbd::kBlock, -40}) ==
        0);
}

TEST_CASE_TEMPLATE("BlockWriter in place: each block read before it is written, as kernels do", T,
                   EIGROT_SCALARS) {
  // out = in, every element doubled: the bytes a block holds back belong to
  // elements already read, so no input is overwritten before it is loaded
  // (a writer that wrote ahead would double some elements twice).
  const index_t n = index_t(kbd::BlockWriter<T>::kStreamBytes / (9 * sizeof(T))) + 11;
  for (std::size_t shift : {std::size_t(0), std::size_t(3)}) {
    CAPTURE(shift);
    CHECK(writer_errors<T, 9>(n, shift, kb::Streaming::automatic, {kbd::kBlock}, true) == 0);
    CHECK(writer_errors<T, 4>(n, shift, kb::Streaming::automatic, {kbd::kBlock}, true) == 0);
  }
  CHECK(writer_errors<T, 9>(100, 1, kb::Streaming::automatic, {kbd::kBlock}, true) == 0);
}
