// Tests of eigrot/detail/block_util.hpp: any_flag (an OR of the flags' bit
// patterns) is true exactly when some flag is 1, at every position of blocks
// of several lengths; EIGROT_COLD is defined. Float and double.
#include "eigrot/detail/block_util.hpp"

#include <doctest/doctest.h>

#include <cstddef>

#include "helpers.hpp"

#ifndef EIGROT_COLD
#error "eigrot/detail/block_util.hpp defines EIGROT_COLD"
#endif

namespace {
template <class T, std::size_t N>
void check_any_flag() {
  T f[N];
  for (auto& x : f) x = T(0);
  CHECK_FALSE(eigrot::detail::any_flag(f));
  int wrong = 0;
  for (std::size_t i = 0; i < N; ++i) {  // one flag set, at each position
    f[i] = T(1);
    wrong += !eigrot::detail::any_flag(f);
    f[i] = T(0);
    wrong += eigrot::detail::any_flag(f);
  }
  for (auto& x : f) x = T(1);
  CHECK(eigrot::detail::any_flag(f));
  CAPTURE(N);
  CHECK(wrong == 0);
}
}  // namespace

TEST_CASE_TEMPLATE("any_flag: true iff some flag is 1, at every position", T, EIGROT_SCALARS) {
  check_any_flag<T, 1>();
  check_any_flag<T, 3>();
  check_any_flag<T, 16>();  // kBlock
  check_any_flag<T, 17>();  // a vectorised body and a tail
  check_any_flag<T, 32>();  // kRotvecBlock
}
