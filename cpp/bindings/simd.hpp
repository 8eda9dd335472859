// simd.hpp - run a batch kernel from a copy of itself compiled for AVX2 when
// the CPU has it, and from the portable (SSE2) build otherwise.
//
// The headers' kernels are plain C++ loops written for the compiler to
// vectorise (see eigrot/batch.hpp). The default build targets baseline
// x86-64, whose SSE2 registers hold two doubles; AVX2 registers hold four.
// `call` runs the kernel either as it is or through `call_avx2`, a function
// with GCC/clang's target("avx2") and flatten attributes: every call inside
// it is inlined (where possible) and so compiled again, for AVX2, in that
// one function. Nothing else of the module is compiled for AVX2, and no
// out-of-line function is emitted for it, so no AVX2 instruction can leak
// into the portable path (the classic ODR trap of compiling the same inline
// function with two sets of flags does not arise).
//
// Same results bit for bit: "avx2" here does not include FMA, so the
// compiler cannot contract a*b+c, and without -ffast-math it cannot
// reassociate; wider registers only run the same IEEE operations on more
// lanes at once. tests/test_simd.py checks every function on both paths.
//
// The level is chosen at import: AVX2 when __builtin_cpu_supports("avx2")
// (which also checks that the OS saves the YMM registers), unless the
// environment variable EIGROT_SIMD=generic asks for the portable path.
// eigrot._core._simd() / _set_simd() read and set it (for tests and the
// benchmark). Other compilers and architectures always use the portable path.
#pragma once

#include <atomic>

namespace eigrot_py::simd {

enum Level : int { generic = 0, avx2 = 1 };

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && \
    !defined(EIGROT_NO_DISPATCH)
#define EIGROT_DISPATCH_AVX2 1
#endif

/// The level in use (set at import by module.cpp, changed by _set_simd).
inline std::atomic<int> level{generic};

/// The best level this CPU (and OS) supports.
inline Level best() noexcept {
#ifdef EIGROT_DISPATCH_AVX2
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) return avx2;
#endif
  return generic;
}

#ifdef EIGROT_DISPATCH_AVX2
template <class F, class... A>
__attribute__((target("avx2"), flatten)) inline decltype(auto) call_avx2(F& f, A&... a) {
  return f(a...);
}
#endif

/// f(a...), from the AVX2 copy when that is the level in use.
template <class F, class... A>
inline decltype(auto) call(F& f, A&... a) {
#ifdef EIGROT_DISPATCH_AVX2
  if (level.load(std::memory_order_relaxed) == avx2) return call_avx2(f, a...);
#endif
  return f(a...);
}

/// A kernel that dispatches inside itself: `call` runs it as it is. For bindings whose
/// lambdas differ only in how they gather their arguments (a Batch<2> without an
/// optional input and a Batch<3> with it): each forwards the same argument types to one
/// function object through `call`, so that there is one flattened AVX2 copy of the
/// kernel, not one per lambda.
template <class F>
struct Direct {
  F f;
};
template <class F>
Direct(F) -> Direct<F>;

template <class F, class... A>
inline decltype(auto) call(Direct<F>& d, A&... a) {
  return d.f(a...);
}

}  // namespace eigrot_py::simd
