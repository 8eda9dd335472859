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

/// out[i] = so3_jacobian(r[i], which) (right, left or their inverses).
/// Blocked: |r| of a block in one vectorised loop, the block sincos of
/// eigrot/sincos.hpp for t/2 and t, both branches of so3_jacobian_w (series
/// below t = 1, closed form with r / t above) computed and selected per
/// element (one division 1 / t for the quotients by t, as there), the nine
/// entries of so3_compose, stored by a BlockWriter; in
/// double for float, as the single-rotation function. Vectors whose |r|^2 is
/// outside [sq_low, sq_high] (or not finite) are redone by the single-rotation
/// function. Per element exactly eigrot::so3_jacobian.
template <class T>
void so3_jacobian(const T* r, T* out, index_t n, So3Jacobian which) noexcept {
  using W = eigrot::detail::so3_work_t<T>;
  constexpr index_t B = detail::kBlock;
  const bool inverse = which == So3Jacobian::right_inverse || which == So3Jacobian::left_inverse;
  const W sign = (which == So3Jacobian::right || which == So3Jacobian::left_inverse) ? W(-1) : W(1);
  detail::BlockWriter<T> wr(out, 9 * n);
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    const T* in = r + 3 * i0;
    detail::prefetch_ahead<3>(in);
    W x[B], y[B], z[B];
    for (index_t j = 0; j < cnt; ++j) x[j] = W(in[3 * j]), y[j] = W(in[3 * j + 1]), z[j] = W(in[3 * j + 2]);
    for (index_t j = cnt; j < B; ++j) x[j] = y[j] = z[j] = W(0);
    W t[B], it[B], h[B], slow[B];
    for (index_t j = 0; j < B; ++j) {
      const W n2 = eigrot::detail::squared_norm3(x[j], y[j], z[j]);
      slow[j] = ((n2 >= eigrot::detail::safe_norm_lo<W>) & (n2 <= eigrot::detail::safe_norm_hi<W>))
                    ? W(0)
                    : W(1);
      t[j] = std::sqrt(n2);
      it[j] = W(1) / t[j];  // (inf at t = 0, where the series branch is taken)
      h[j] = W(0.5) * t[j];
    }
    W sh[B], ch[B], st[B], ct[B];
    eigrot::detail::sincos(h, sh, ch);
    if (!inverse) eigrot::detail::sincos(t, st, ct);
    T o[9][B];
    for (index_t j = 0; j < B; ++j) {
      const W tj = t[j], t2 = tj * tj;
      const bool small = tj < W(1);
      W a, b;
      if (inverse) {
        a = small ? sign * W(0.5) : sign * h[j];
        b = small ? eigrot::detail::so3_c_series(t2) : W(1) - h[j] * ch[j] / sh[j];
      } else {
        const W shh = h[j] > W(0) ? sh[j] / h[j] : W(1);
        a = small ? sign * (W(0.5) * (shh * shh)) : sign * (W(2) * sh[j] * sh[j] * it[j]);
        b = small ? eigrot::detail::so3_b_series(t2) : W(1) - st[j] * it[j];
      }
      const W u = it[j];
      const Vec3<W> w = small ? Vec3<W>(x[j], y[j], z[j]) : Vec3<W>(x[j] * u, y[j] * u, z[j] * u);
      const Mat3<W> m = eigrot::detail::so3_compose(w, a, b);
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

}  // namespace eigrot::batch
