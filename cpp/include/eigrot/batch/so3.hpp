// eigrot/batch/so3.hpp - batch kernels of eigrot/so3.hpp (conventions of the
// batch layer: n elements back to back in C order, vectors 3 scalars,
// matrices 9 (row-major); an input step of 0 broadcasts; outputs dense;
// each element loaded before its output is stored; never throw or allocate).
//
// hat and vee are plain loops over the single-rotation functions; the
// Jacobians are blocked (see so3_jacobian). Batch == single bit for bit; the
// bindings run them from an AVX2 copy where the CPU has it.
#pragma once

// Marks the batch layer (tests/cpp/CMakeLists.txt: no single-rotation header
// may pull it in).
#define EIGROT_BATCH_LAYER 1

#include <algorithm>
#include <cmath>

#include "block.hpp"
#include "elements.hpp"
#include "../detail/sincos.hpp"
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

namespace so3_detail {
/// so3_jacobian with `inverse` (which is one of the inverses) a constant, so
/// that the vectorised loop holds one branch's arithmetic (with it a
/// run-time value the loop computed both: 11.4 against 8.8 ns per element
/// in cache).
template <bool inverse, class T>
void so3_jacobian_k(const T* r, T* out, index_t n, So3Jacobian which) noexcept {
  using W = eigrot::detail::work_t<T>;
  constexpr index_t B = detail::kBlock;
  const W sign = (which == So3Jacobian::right || which == So3Jacobian::left_inverse) ? W(-1) : W(1);
  // plain stores: streaming ones measured slower here (N = 1e6 into an
  // existing output: 31 against 37 ns per element), the arithmetic being
  // the larger part (block.hpp's BlockWriter)
  detail::BlockWriter<T> wr(out, 9 * n, Streaming::off);
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    const T* in = r + 3 * i0;
    detail::prefetch_ahead<3>(in);
    W x[B], y[B], z[B];
    for (index_t j = 0; j < cnt; ++j) x[j] = W(in[3 * j]), y[j] = W(in[3 * j + 1]), z[j] = W(in[3 * j + 2]);
    for (index_t j = cnt; j < B; ++j) x[j] = y[j] = z[j] = W(0);
    W t[B], t2[B], h[B], slow[B];
    for (index_t j = 0; j < B; ++j) {
      const W n2 = eigrot::detail::squared_norm3(x[j], y[j], z[j]);
      t[j] = std::sqrt(n2);
      t2[j] = t[j] * t[j];
      slow[j] = ((n2 >= eigrot::detail::safe_norm_lo<W>) &
                 (t2[j] <= eigrot::detail::so3_direct_max<W>))
                    ? W(0)
                    : W(1);
      h[j] = W(0.5) * t[j];
    }
    W sh[B], ch[B];
    eigrot::detail::sincos(h, sh, ch);
    T o[9][B];
    for (index_t j = 0; j < B; ++j) {
      const W tj = t[j], t2j = t2[j];
      const bool small = tj < W(1);
      W a, b;
      if constexpr (inverse) {
        a = sign * W(0.5);
        b = small ? eigrot::detail::so3_c_series(t2j) : (W(1) - h[j] * ch[j] / sh[j]) / t2j;
      } else {
        const W shh = h[j] > W(0) ? sh[j] / h[j] : W(1);
        a = sign * (W(0.5) * (shh * shh));
        b = small ? eigrot::detail::so3_b_series(t2j) : (tj - W(2) * sh[j] * ch[j]) / (tj * t2j);
      }
      const Mat3<W> m = eigrot::detail::so3_compose(Vec3<W>(x[j], y[j], z[j]), a, b);
      for (int k = 0; k < 9; ++k) o[k][j] = T(m(k / 3, k % 3));
    }
    if (eigrot::detail::any_flag(slow)) {
      for (index_t j = 0; j < cnt; ++j)
        if (slow[j] != W(0)) {
          const Mat3<T> m = eigrot::so3_jacobian(load_vec(in + 3 * j), which);
          for (int k = 0; k < 9; ++k) o[k][j] = m(k / 3, k % 3);
        }
    }
    wr.write(i0, cnt, o);
  }
}
}  // namespace so3_detail

/// out[i] = so3_jacobian(r[i], which) (right, left or their inverses).
/// Blocked: |r| of a block in one vectorised loop, the block sincos of
/// eigrot/sincos.hpp for t/2, both branches of so3_jacobian_w's w = r form
/// (series below t = 1, closed form above) computed and selected per element,
/// the nine entries of so3_compose, stored by a BlockWriter with plain stores;
/// in double for float, as the single-rotation function. Vectors whose |r|^2
/// is below sq_low or whose t^2 is above so3_direct_max (or not finite) are
/// redone by the single-rotation function. Per element exactly
/// eigrot::so3_jacobian.
template <class T>
void so3_jacobian(const T* r, T* out, index_t n, So3Jacobian which) noexcept {
  if (which == So3Jacobian::right_inverse || which == So3Jacobian::left_inverse)
    so3_detail::so3_jacobian_k<true>(r, out, n, which);
  else
    so3_detail::so3_jacobian_k<false>(r, out, n, which);
}

}  // namespace eigrot::batch
