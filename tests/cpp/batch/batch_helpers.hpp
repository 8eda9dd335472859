// Helpers of the batch-kernel tests (tests/cpp/batch/): buffers of random
// quaternions, vectors, rotation matrices and angles; element comparisons.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "eigrot/quaternion.hpp"
#include "eigrot/types.hpp"
#include "helpers.hpp"

namespace eigrot_test::batch_test {
using eigrot::index_t;
inline constexpr index_t N = 37;

template <class T>
std::vector<T> buffer(index_t n, int k, T fill = T(-7)) {
  return std::vector<T>(static_cast<std::size_t>(n * k), fill);
}
template <class T>
std::vector<T> random_quats(Rng& rng, index_t n, bool scale = false) {
  std::vector<T> v = buffer<T>(n, 4);
  for (index_t i = 0; i < n; ++i) {
    Quat<T> q = random_quat<T>(rng);
    if (scale) q.coeffs() *= uniform<T>(rng, T(0.5), T(2));
    eigrot::store_quat(q, v.data() + 4 * i);
  }
  return v;
}
template <class T>
std::vector<T> random_vecs(Rng& rng, index_t n, T scale = T(1)) {
  std::vector<T> v = buffer<T>(n, 3);
  for (index_t i = 0; i < n; ++i)
    eigrot::store_vec<T>(scale * random_unit<T>(rng), v.data() + 3 * i);
  return v;
}
template <class T>
std::vector<T> random_matrices(Rng& rng, index_t n) {
  std::vector<T> v = buffer<T>(n, 9);
  for (index_t i = 0; i < n; ++i)
    eigrot::store_mat(eigrot::quat_to_matrix(random_quat<T>(rng)), v.data() + 9 * i);
  return v;
}
template <class T>
std::vector<T> random_angles(Rng& rng, index_t n) {
  std::vector<T> v = buffer<T>(n, 1);
  for (auto& a : v) a = uniform<T>(rng, -T(4), T(4));
  return v;
}
template <class T>
bool all_nan(const T* p, int k) {
  for (int i = 0; i < k; ++i)
    if (!std::isnan(p[i])) return false;
  return true;
}
template <class T>
bool equal(const T* a, const T* b, int k) {
  for (int i = 0; i < k; ++i)
    if (!(a[i] == b[i])) return false;
  return true;
}
template <class T>
T& at(std::vector<T>& v, index_t i) {
  return v[static_cast<std::size_t>(i)];
}
template <class T>
const T& at(const std::vector<T>& v, index_t i) {
  return v[static_cast<std::size_t>(i)];
}
}  // namespace eigrot_test::batch_test
