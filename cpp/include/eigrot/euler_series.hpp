// eigrot/euler_series.hpp - time series of Euler angles made continuous.
//
// Every rotation has (away from gimbal lock) exactly two Euler triples in the
// canonical ranges' neighbourhood, and each angle may move by 2 pi:
//   Tait-Bryan:  (a, b, c) ~ (a + pi, pi - b, c + pi)
//   proper:      (a, b, c) ~ (a + pi,    - b, c + pi)
// (both are the same matrix: R_i(a + pi) R_j(pi - b) R_k(c + pi) =
// R_i(a) R_j(b) R_k(c) for Tait-Bryan i, j, k, and likewise with -b for proper
// sequences, since conjugating R_j by a half turn about i or k reverses it).
// unwrap_euler_next picks, for the next sample, the equivalent triple (either
// branch, each angle shifted by a multiple of 2 pi) nearest to the previous
// output, as numpy.unwrap does for one angle.
#pragma once

// Marks the single-rotation API (tests/cpp/CMakeLists.txt: no header of
// eigrot/detail/ may pull it in).
#define EIGROT_SINGLE_LAYER 1

#include <cmath>

#include "types.hpp"

namespace eigrot {

namespace detail {
/// x + 2 pi k with k making it nearest to `ref` (ties: the smaller k).
template <class T>
inline T nearest_turn(T x, T ref) noexcept {
  const T two_pi = T(2) * pi_v<T>;
  return x + two_pi * std::round((ref - x) / two_pi);
}
}  // namespace detail

/// The triple equivalent to `cur` (same rotation; `proper`: proper Euler
/// sequence) that is nearest to `prev` in the sum of squared angle changes:
/// of the two branches, each angle moved by whole turns to be nearest to
/// prev. Ties keep the branch of `cur`. NaN in gives NaN out.
template <class T>
inline Vec3<T> unwrap_euler_next(const Vec3<T>& prev, const Vec3<T>& cur, bool proper) noexcept {
  const T pi = pi_v<T>;
  const Vec3<T> alt(cur[0] + pi, proper ? -cur[1] : pi - cur[1], cur[2] + pi);
  Vec3<T> c0, c1;
  for (int k = 0; k < 3; ++k) {
    c0[k] = detail::nearest_turn(cur[k], prev[k]);
    c1[k] = detail::nearest_turn(alt[k], prev[k]);
  }
  return (c1 - prev).squaredNorm() < (c0 - prev).squaredNorm() ? c1 : c0;
}

/// Unwrap a series of n triples in place (stride `step` scalars between
/// consecutive triples): the first stays, each next one becomes
/// unwrap_euler_next(previous output, it). A NaN sample stays NaN and the
/// series continues from the last finite output.
template <class T>
inline void unwrap_euler(T* a, index_t n, index_t step, bool proper) noexcept {
  if (n <= 0) return;
  Vec3<T> prev = load_vec(a);
  bool have = prev.allFinite();
  for (index_t i = 1; i < n; ++i) {
    T* p = a + i * step;
    const Vec3<T> cur = load_vec(p);
    if (!cur.allFinite()) continue;
    if (!have) {
      prev = cur;
      have = true;
      continue;
    }
    prev = unwrap_euler_next(prev, cur, proper);
    store_vec(prev, p);
  }
}

}  // namespace eigrot
