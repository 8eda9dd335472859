// kernels.cpp - times eigrot's batch kernels alone, without Python, the way
// the extension runs them: through a function with GCC/clang's
// target("avx2") + flatten attributes (cpp/bindings/simd.hpp), or, built with
// -DEIGROT_GENERIC, the portable path. For each kernel: N = 4096 (in cache) and
// N = 1e6 into an existing output, float64 and float32, nanoseconds per
// element, the minimum of 7 repeats. kernels_ab.sh compiles it against two
// versions of the headers and runs them alternately: changes of a few per
// cent, lost in the noise of whole benchmark runs, show there.
//
//   kernels [NAMES] [SIZES]   NAMES: comma-separated (rq,mq,...; all if empty)
//                             SIZES: 1 = in cache, 2 = N = 1e6, 3 = both
//   EIGROT_OUT_OFFSET=16      put the output 16 bytes past a 64-byte boundary
//                             (numpy's large arrays start at 16 mod 64)
//   EIGROT_STREAMING=off      plain stores for large outputs (batch::streaming())
//   SIZES = 4                 each kernel once at N = 1e5, no timing: for
//                             instruction counts under valgrind --tool=callgrind
//                             (kernels_callgrind.sh; repeatable on a loaded machine)
#include <eigrot/eigrot.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

using eigrot::BatchStatus;
using eigrot::EulerSequence;
using eigrot::index_t;
namespace batch = eigrot::batch;

#if defined(EIGROT_GENERIC)
#define KERNEL __attribute__((flatten, noinline))
#else
#define KERNEL __attribute__((target("avx2"), flatten, noinline))
#endif

namespace {
// so3_jacobian's `which` as the bindings pass it: a run-time value (a
// constant let the compiler drop the branches the bindings' copy keeps).
eigrot::So3Jacobian g_so3_which = std::getenv("EIGROT_SO3_INVERSE")
                                      ? eigrot::So3Jacobian::right_inverse
                                      : eigrot::So3Jacobian::right;
constexpr EulerSequence kZYX{2, 1, 0, true};

template <class T> KERNEL void k_rq(const T* r, T* o, index_t n) { batch::rotvec_to_quat(r, o, n); }
template <class T> KERNEL void k_rm(const T* r, T* o, index_t n) { batch::rotvec_to_matrix(r, o, n); }
template <class T> KERNEL void k_aq(const T* a, const T* t, T* o, index_t n) { batch::axis_angle_to_quat(a, 3, t, 1, o, n); }
template <class T> KERNEL void k_am(const T* a, const T* t, T* o, index_t n) { batch::axis_angle_to_matrix(a, 3, t, 1, o, n); }
template <class T> KERNEL void k_pq(const T* a, const T* b, T* o, index_t n) { batch::quat_multiply(a, 4, b, 4, o, n); }
template <class T> KERNEL void k_eq(const T* a, T* o, index_t n) { batch::euler_to_quat(a, o, n, kZYX, false); }
template <class T> KERNEL void k_em(const T* a, T* o, index_t n) { batch::euler_to_matrix(a, o, n, kZYX, false); }
template <class T> KERNEL void k_mq(const T* m, T* o, index_t n) { batch::matrix_to_quat(m, o, n, true); }
template <class T> KERNEL void k_mr(const T* m, T* o, index_t n) { batch::matrix_to_rotvec(m, o, n, true); }
template <class T> KERNEL void k_me(const T* m, T* o, index_t n, bool check) {
  BatchStatus g;
  batch::matrix_to_euler(m, o, n, kZYX, false, check, T(1e-6), g);
}
template <class T> KERNEL void k_menc(const T* m, T* o, index_t n) {
  BatchStatus g;
  batch::matrix_to_euler(m, o, n, kZYX, false, false, T(1e-6), g);
}
template <class T> KERNEL void k_qe(const T* q, T* o, index_t n) {
  BatchStatus g;
  batch::quat_to_euler(q, o, n, kZYX, false, T(1e-6), g);
}
template <class T> KERNEL void k_qm(const T* q, T* o, index_t n) { batch::quat_to_matrix(q, o, n); }
template <class T> KERNEL void k_qi(const T* q, T* o, index_t n) { batch::quat_inverse(q, o, n); }
template <class T> KERNEL void k_qv(const T* q, T* o, index_t n) { batch::quat_to_rotvec(q, o, n); }
template <class T> KERNEL void k_qr(const T* q, const T* v, T* o, index_t n) { batch::quat_rotate(q, 4, v, 3, o, n); }
// the derivative kernels of issue #16 (27, 27, 36 and 9 outputs per element)
template <class T> KERNEL void k_ej(const T* a, T* o, index_t n) { batch::euler_jacobian(a, o, n, kZYX, false); }
template <class T> KERNEL void k_oj(const T* a, T* o, index_t n) { batch::opk_jacobian(a, o, n); }
template <class T> KERNEL void k_qj(const T* q, T* o, index_t n) { batch::quat_to_matrix_jacobian(q, o, n); }
template <class T> KERNEL void k_sj(const T* r, T* o, index_t n) { batch::so3_jacobian(r, o, n, g_so3_which); }

bool g_once = false;  // SIZES = 4: run each kernel once (callgrind counts)

template <class F>
double best_ns(F f, index_t n) {
  if (g_once) {
    f();
    return 0;
  }
  const int iters = static_cast<int>(3e6 / static_cast<double>(n)) + 1;
  double b = 1e30;
  f();
  for (int r = 0; r < 7; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < iters; ++i) f();
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    b = std::min(b, dt / iters / static_cast<double>(n) * 1e9);
  }
  return b;
}

template <class T>
void run(index_t n, const char* only) {
  const auto N = static_cast<std::size_t>(n);
  std::mt19937_64 g(1);
  std::normal_distribution<double> d;
  std::uniform_real_distribution<double> u(-3, 3);
  std::vector<T> r(3 * N), q(4 * N), m(9 * N), ax(3 * N), t(N), e(3 * N), obuf(36 * N + 64);
  for (auto& x : r) x = T(d(g));
  for (auto& x : ax) x = T(d(g));
  for (auto& x : t) x = T(u(g));
  for (auto& x : e) x = T(u(g));
  for (std::size_t i = 0; i < N; ++i) {
    const double w = d(g), x = d(g), y = d(g), z = d(g), s = std::sqrt(w * w + x * x + y * y + z * z);
    q[4 * i] = T(w / s), q[4 * i + 1] = T(x / s), q[4 * i + 2] = T(y / s), q[4 * i + 3] = T(z / s);
  }
  batch::quat_to_matrix(q.data(), m.data(), n);  // (not k_qm: its callgrind count is of the timed calls alone)
  T* o = obuf.data();
  if (const char* off = std::getenv("EIGROT_OUT_OFFSET")) {
    const auto want = static_cast<std::uintptr_t>(std::atoi(off)) % 64;
    while (reinterpret_cast<std::uintptr_t>(o) % 64 != want) ++o;
  }
  const char* tn = sizeof(T) == 8 ? "f64" : "f32";
  auto rep = [&](const char* name, auto f) {
    if (only && !std::strstr(only, name)) return;
    std::printf("%-5s n=%-8ld %s %7.2f\n", name, static_cast<long>(n), tn, best_ns(f, n));
  };
  rep("rq", [&] { k_rq(r.data(), o, n); });
  rep("rm", [&] { k_rm(r.data(), o, n); });
  rep("aq", [&] { k_aq(ax.data(), t.data(), o, n); });
  rep("am", [&] { k_am(ax.data(), t.data(), o, n); });
  rep("pq", [&] { k_pq(q.data(), q.data(), o, n); });
  rep("eq", [&] { k_eq(e.data(), o, n); });
  rep("em", [&] { k_em(e.data(), o, n); });
  rep("mq", [&] { k_mq(m.data(), o, n); });
  rep("mr", [&] { k_mr(m.data(), o, n); });
  rep("me", [&] { k_me(m.data(), o, n, true); });
  rep("menc", [&] { k_menc(m.data(), o, n); });
  rep("qe", [&] { k_qe(q.data(), o, n); });
  rep("qm", [&] { k_qm(q.data(), o, n); });
  rep("qi", [&] { k_qi(q.data(), o, n); });
  rep("qv", [&] { k_qv(q.data(), o, n); });
  rep("qr", [&] { k_qr(q.data(), r.data(), o, n); });
  rep("ej", [&] { k_ej(e.data(), o, n); });
  rep("oj", [&] { k_oj(e.data(), o, n); });
  rep("qj", [&] { k_qj(q.data(), o, n); });
  rep("sj", [&] { k_sj(r.data(), o, n); });
}
}  // namespace

int main(int argc, char** argv) {
  const char* only = argc > 1 && argv[1][0] ? argv[1] : nullptr;
  const int which = argc > 2 ? std::atoi(argv[2]) : 3;
  if (const char* st = std::getenv("EIGROT_STREAMING"); st && std::strcmp(st, "off") == 0)
    batch::streaming() = batch::Streaming::off;
  if (which == 4) {
    g_once = true;
    run<double>(100000, only);
    run<float>(100000, only);
    return 0;
  }
  for (const index_t n : {index_t(4096), index_t(1000000)}) {
    if (!(which & (n == 4096 ? 1 : 2))) continue;
    run<double>(n, only);
    run<float>(n, only);
  }
}
