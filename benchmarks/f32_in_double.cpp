// Experiment (issue #14, float32 to ~1 ulp): float32 quat_to_matrix computed in double
// (load float, compute in double, round once) vs the float and double kernels. Build like
// kernels.cpp: g++ -std=c++17 -O3 -DNDEBUG -fno-math-errno -fno-trapping-math -I cpp/include
// -isystem EIGEN benchmarks/f32_in_double.cpp. Measured on the loaded host (one run):
// N=4096 f64 9.30 f32 5.77 f32-in-double 11.00 ns; N=1e6 23.20 / 13.08 / 14.96 ns;
// max error 1.9e-7 (f32) -> 2.98e-8 (f32-in-double, 0.5 ulp). Not in the library.
// k_qm32b (twelfth session): the block converted to double arrays first, the double
// entries computed in a loop of their own, the results rounded in a third: the same
// results bit for bit as k_qm32d, and no faster. A first run beside a CI job gave 16.5 vs
// 18.6 ns at N=1e6; six later runs, host at load ~1, spread over each other: N=4096
// 13.1-15.8 vs 11.4-14.5 ns, N=1e6 17.3-21.1 vs 14.6-23.4 (f64 25.4-31.3, f32 8.6-14.7).
#include <eigrot/eigrot.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>
using eigrot::index_t;
namespace batch = eigrot::batch;
namespace bd = eigrot::batch::detail;
#define KERNEL __attribute__((target("avx2"), flatten, noinline))
template <class T> KERNEL void k_qm(const T* q, T* o, index_t n) { batch::quat_to_matrix(q, o, n); }
constexpr index_t B = bd::kBlock;
/// The blocked float kernel's frame (load a block of quaternions, write its 9 x B
/// entries); body(qw, qx, qy, qz, o) computes the entries: the variants differ only there.
template <class F>
inline void quat_blocks(const float* q, float* out, index_t n, F&& body) {
  bd::BlockWriter<float> wr(out, 9 * n);
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    float qw[B], qx[B], qy[B], qz[B], o[9][B];
    bd::load_quat_block(q + 4 * i0, cnt, qw, qx, qy, qz);
    body(qw, qx, qy, qz, o);
    wr.write(i0, cnt, o);
  }
}
// Widened element by element.
KERNEL void k_qm32d(const float* q, float* out, index_t n) {
  quat_blocks(q, out, n, [](const float* qw, const float* qx, const float* qy, const float* qz,
                            float (&o)[9][B]) {
    for (index_t j = 0; j < B; ++j) {
      double e[9];
      eigrot::detail::quat_to_matrix_entries<double>(qw[j], qx[j], qy[j], qz[j], e);
      for (int k = 0; k < 9; ++k) o[k][j] = static_cast<float>(e[k]);
    }
  });
}
// Widened block by block: converted, computed and rounded in three loops.
KERNEL void k_qm32b(const float* q, float* out, index_t n) {
  quat_blocks(q, out, n, [](const float* qw, const float* qx, const float* qy, const float* qz,
                            float (&o)[9][B]) {
    double dw[B], dx[B], dy[B], dz[B];
    for (index_t j = 0; j < B; ++j) dw[j] = qw[j], dx[j] = qx[j], dy[j] = qy[j], dz[j] = qz[j];
    double de[9][B];
    for (index_t j = 0; j < B; ++j) {
      double e[9];
      eigrot::detail::quat_to_matrix_entries<double>(dw[j], dx[j], dy[j], dz[j], e);
      for (int k = 0; k < 9; ++k) de[k][j] = e[k];
    }
    for (int k = 0; k < 9; ++k)
      for (index_t j = 0; j < B; ++j) o[k][j] = static_cast<float>(de[k][j]);
  });
}
KERNEL void k_qm64b(const double* q, double* o, index_t n) { bd::quat_to_matrix_blocked(q, o, n); }
template <class F> double best(F f, index_t n) {
  const int it = int(3e6 / double(n)) + 1; double b = 1e30; f();
  for (int r = 0; r < 7; ++r) { auto t0 = std::chrono::steady_clock::now(); for (int i = 0; i < it; ++i) f();
    b = std::min(b, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / it / double(n) * 1e9); }
  return b;
}
int main() {
  for (index_t n : {index_t(4096), index_t(1000000)}) {
    std::mt19937_64 g(1); std::normal_distribution<double> d;
    std::vector<double> qd(4 * n), od(9 * n); std::vector<float> qf(4 * n), of(9 * n), of2(9 * n);
    for (index_t i = 0; i < n; ++i) { double w = d(g), x = d(g), y = d(g), z = d(g), s = std::sqrt(w*w+x*x+y*y+z*z);
      qf[4*i] = float(w/s), qf[4*i+1] = float(x/s), qf[4*i+2] = float(y/s), qf[4*i+3] = float(z/s);
      for (int k = 0; k < 4; ++k) qd[4*i+k] = qf[4*i+k]; }
    const double t64 = best([&] { k_qm(qd.data(), od.data(), n); }, n);
    const double t32 = best([&] { k_qm(qf.data(), of.data(), n); }, n);
    const double t32d = best([&] { k_qm32d(qf.data(), of2.data(), n); }, n);
    std::vector<float> of3(9 * n);
    const double t32b = best([&] { k_qm32b(qf.data(), of3.data(), n); }, n);
    const double t64b = best([&] { k_qm64b(qd.data(), od.data(), n); }, n);
    bool same = true;
    for (index_t i = 0; i < 9 * n; ++i) same &= of3[i] == of2[i];
    double e32 = 0, e32d = 0;
    for (index_t i = 0; i < n; ++i) {
      long double w = qf[4*i], x = qf[4*i+1], y = qf[4*i+2], z = qf[4*i+3], nn = w*w+x*x+y*y+z*z;
      long double r[9] = {(w*w+x*x-y*y-z*z)/nn, 2*(x*y-w*z)/nn, 2*(x*z+w*y)/nn, 2*(x*y+w*z)/nn, (w*w-x*x+y*y-z*z)/nn,
                          2*(y*z-w*x)/nn, 2*(x*z-w*y)/nn, 2*(y*z+w*x)/nn, (w*w-x*x-y*y+z*z)/nn};
      for (int k = 0; k < 9; ++k) { e32 = std::max(e32, double(std::fabs(of[9*i+k] - r[k]))); e32d = std::max(e32d, double(std::fabs(of2[9*i+k] - r[k]))); }
    }
    std::printf("qm n=%-8ld f64 %6.2f  f32 %6.2f  f32-in-double %6.2f ns/elt; max err f32 %.2e, f32-in-double %.2e\n",
                long(n), t64, t32, t32d, e32, e32d);
    std::printf("  block-converted f32-in-double %6.2f ns (same results as per element: %s); f64 blocked %6.2f\n", t32b, same ? "yes" : "NO", t64b);
  }
}
