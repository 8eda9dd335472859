// eigrot/batch/so3.hpp - batch kernels of eigrot/so3.hpp (conventions of the
// batch layer: n elements back to back in C order, vectors 3 scalars,
// matrices 9 (row-major); an input step of 0 broadcasts; outputs dense;
// each element loaded before its output is stored; never throw or allocate).
//
// Plain loops over the single-rotation functions, so batch == single bit for
// bit; the bindings run them from an AVX2 copy where the CPU has it.
#pragma once

#include "../so3.hpp"
#include "../types.hpp"

namespace eigrot::batch {

/// out[i] = so3_hat(v[i]).
template <class T>
void so3_hat(const T* v, T* out, index_t n) noexcept {
  for (index_t i = 0; i < n; ++i) store_mat(eigrot::so3_hat(load_vec(v + 3 * i)), out + 9 * i);
}

/// out[i] = so3_vee(S[i]).
template <class T>
void so3_vee(const T* s, T* out, index_t n) noexcept {
  for (index_t i = 0; i < n; ++i) store_vec(eigrot::so3_vee(load_mat(s + 9 * i)), out + 3 * i);
}

/// out[i] = so3_jacobian(r[i], which) (right, left or their inverses).
template <class T>
void so3_jacobian(const T* r, T* out, index_t n, So3Jacobian which) noexcept {
  for (index_t i = 0; i < n; ++i)
    store_mat(eigrot::so3_jacobian(load_vec(r + 3 * i), which), out + 9 * i);
}

}  // namespace eigrot::batch
