// eigrot/detail/block_util.hpp - small helpers of the blocked (vectorised) code:
// any_flag, and EIGROT_COLD for the out-of-line rare paths (fix-ups, fall-backs).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

/// Marks a function as rarely called and never inlined: the fix-up and
/// fall-back paths of the blocked code, so that the common path stays a
/// compare and a branch.
#if defined(__GNUC__)
#define EIGROT_COLD __attribute__((cold, noinline))
#else
#define EIGROT_COLD
#endif

namespace eigrot::detail {

/// Whether any of the flags (0 or 1, float or double; never -0) is set: an
/// OR of their bit patterns, which vectorises (a floating-point sum would
/// not: its order is fixed, so GCC adds the flags one by one).
template <class T, std::size_t N>
inline bool any_flag(const T (&flags)[N]) noexcept {
  using U = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
  static_assert(sizeof(U) == sizeof(T), "float and double only");
  U acc = 0;
  for (std::size_t j = 0; j < N; ++j) {
    U u;
    std::memcpy(&u, &flags[j], sizeof(T));
    acc |= u;
  }
  return acc != 0;
}

}  // namespace eigrot::detail
