// eigrot/batch/matrix.hpp - batch kernels of eigrot/matrix.hpp: elementary
// matrices, the rotation test, orthonormalisation (conventions:
// eigrot/batch.hpp). Element by element.
#pragma once

#include "../matrix.hpp"
#include "../types.hpp"

// Marks the batch layer (tests/cpp/CMakeLists.txt: no single-rotation header
// may pull it in).
#define EIGROT_BATCH_LAYER 1

namespace eigrot::batch {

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
