// eigrot/batch/euler_series.hpp - batch kernel of eigrot/euler_series.hpp:
// `groups` series of m triples each, stored back to back, unwrapped into out.
#pragma once

// Marks the batch layer (tests/cpp/CMakeLists.txt: no single-rotation header
// may pull it in).
#define EIGROT_BATCH_LAYER 1

#include "../euler_series.hpp"
#include "../types.hpp"

namespace eigrot::batch {

template <class T>
inline void unwrap_euler(const T* in, index_t in_step, T* out, index_t groups, index_t m,
                         bool proper) noexcept {
  for (index_t g = 0; g < groups; ++g) {
    T* o = out + 3 * m * g;
    const T* p = in + g * in_step;
    for (index_t k = 0; k < 3 * m; ++k) o[k] = p[k];  // load before store: in may be out
    eigrot::unwrap_euler(o, m, 3, proper);
  }
}

}  // namespace eigrot::batch
