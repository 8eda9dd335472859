// eigrot/batch/rodrigues.hpp - batch kernels of eigrot/rodrigues.hpp (MRP
// and Gibbs vectors), with the conventions of eigrot/batch/algebra.hpp:
// blocked fast paths plus the single-rotation functions for the rest (bit
// for bit those of eigrot/rodrigues.hpp),
// zero quaternions and (with `check`) matrices that are no rotation reported
// in the BatchStatus with NaN outputs.
#pragma once

// Marks the batch layer (tests/cpp/CMakeLists.txt: no single-rotation header
// may pull it in).
#define EIGROT_BATCH_LAYER 1

#include <algorithm>
#include <cstddef>

#include "block.hpp"
#include "elements.hpp"
#include "quaternion.hpp"  // batch::matrix_to_quat
#include "../rodrigues.hpp"
#include "../types.hpp"

namespace eigrot::batch {

namespace detail {
/// The blocked loop of the MRP / Gibbs kernels: blocks of kBlock elements
/// are loaded into structure-of-arrays locals (KI components in), `lane`
/// computes the fast path for every element of the block (branch-free, so
/// the loop vectorises; KO components out, and a flag where the fast path
/// does not apply), the block is stored, and the flagged elements are then
/// redone one by one with `elem(in, out) -> bad` (the careful path; `bad`
/// counts the element in the status), from the loaded copy (out may be in).
/// The fast path is the first branch of the single-rotation function, so
/// every element equals the single-rotation result bit for bit.
template <std::size_t KI, std::size_t KO, class T, class Lane, class Elem>
inline BatchStatus rodrigues_blocked(const T* in, T* out, index_t n, const T (&pad)[KI],
                                     Lane&& lane, Elem&& elem) noexcept {
  BatchStatus st;
  constexpr index_t B = kBlock;
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    constexpr std::size_t Bs = static_cast<std::size_t>(B);
    T a[KI][Bs], o[KO][Bs], slow[Bs];
    prefetch_ahead<static_cast<index_t>(KI)>(in + static_cast<index_t>(KI) * i0);
    for (index_t j = 0; j < cnt; ++j)
      for (std::size_t k = 0; k < KI; ++k) a[k][j] = in[static_cast<index_t>(KI) * (i0 + j) + static_cast<index_t>(k)];
    for (index_t j = cnt; j < B; ++j)
      for (std::size_t k = 0; k < KI; ++k) a[k][j] = pad[k];
    for (index_t j = 0; j < B; ++j) slow[j] = lane(a, o, j);
    store_aos(out + static_cast<index_t>(KO) * i0, cnt, o);
    if (eigrot::detail::any_flag(slow)) {
      for (index_t j = 0; j < cnt; ++j)
        if (slow[j] != T(0)) {
          T e[KI];
          for (std::size_t k = 0; k < KI; ++k) e[k] = a[k][j];
          if (elem(e, out + static_cast<index_t>(KO) * (i0 + j))) st.flag(i0 + j);
        }
    }
  }
  return st;
}

/// The careful path for one quaternion element: zero is bad (NaN out),
/// else rescaled and passed to f(quaternion) -> Vec3.
template <class T, class F>
inline bool quat_elem_to_vec3(const T* e, T* o, F&& f) noexcept {
  const Quat<T> a = load_quat_scaled(e);
  if (quat_squared_norm(a) == T(0)) {
    store_nan(o, 3);
    return true;
  }
  store_vec(f(a), o);
  return false;
}

template <class T>
inline constexpr T kPadQuat[4] = {T(1), T(0), T(0), T(0)};
template <class T>
inline constexpr T kPadVec[3] = {T(0), T(0), T(0)};

/// The nine matrix entries of a quaternion lane, as quat_to_matrix.
template <class T>
inline void matrix_lane(T w, T x, T y, T z, T (&o)[9][kBlock], index_t j) noexcept {
  T e[9];
  eigrot::detail::quat_to_matrix_entries(w, x, y, z, e);
  for (int k = 0; k < 9; ++k) o[k][j] = e[k];
}
}  // namespace detail

template <class T>
BatchStatus quat_to_mrp(const T* q, T* out, index_t n) noexcept {
  return detail::rodrigues_blocked<4, 3>(
      q, out, n, detail::kPadQuat<T>,
      [](const auto& a, auto& o, index_t j) {
        return eigrot::detail::quat_to_mrp_fast(a[0][j], a[1][j], a[2][j], a[3][j], o[0][j],
                                                o[1][j], o[2][j]);
      },
      [](const T* e, T* o) {
        return detail::quat_elem_to_vec3(e, o, [](const Quat<T>& a) {
          return eigrot::quat_to_mrp(a);
        });
      });
}

template <class T>
void mrp_to_quat(const T* p, T* out, index_t n) noexcept {
  detail::rodrigues_blocked<3, 4>(
      p, out, n, detail::kPadVec<T>,
      [](const auto& a, auto& o, index_t j) {
        return eigrot::detail::mrp_to_quat_fast(a[0][j], a[1][j], a[2][j], o[0][j], o[1][j],
                                                o[2][j], o[3][j]);
      },
      [](const T* e, T* o) {
        store_quat(eigrot::mrp_to_quat(load_vec(e)), o);
        return false;
      });
}

template <class T>
void mrp_to_matrix(const T* p, T* out, index_t n) noexcept {
  detail::rodrigues_blocked<3, 9>(
      p, out, n, detail::kPadVec<T>,
      [](const auto& a, auto& o, index_t j) {
        T w, x, y, z;
        const T slow = eigrot::detail::mrp_to_quat_fast(a[0][j], a[1][j], a[2][j], w, x, y, z);
        detail::matrix_lane(w, x, y, z, o, j);
        return slow;
      },
      [](const T* e, T* o) {
        store_mat(eigrot::mrp_to_matrix(load_vec(e)), o);
        return false;
      });
}

template <class T>
BatchStatus quat_to_gibbs(const T* q, T* out, index_t n) noexcept {
  return detail::rodrigues_blocked<4, 3>(
      q, out, n, detail::kPadQuat<T>,
      [](const auto& a, auto& o, index_t j) {
        return eigrot::detail::quat_to_gibbs_fast(a[0][j], a[1][j], a[2][j], a[3][j], o[0][j],
                                                  o[1][j], o[2][j]);
      },
      [](const T* e, T* o) {
        return detail::quat_elem_to_vec3(e, o, [](const Quat<T>& a) {
          return eigrot::quat_to_gibbs(a);
        });
      });
}

template <class T>
void gibbs_to_quat(const T* g, T* out, index_t n) noexcept {
  detail::rodrigues_blocked<3, 4>(
      g, out, n, detail::kPadVec<T>,
      [](const auto& a, auto& o, index_t j) {
        return eigrot::detail::gibbs_to_quat_fast(a[0][j], a[1][j], a[2][j], o[0][j], o[1][j],
                                                  o[2][j], o[3][j]);
      },
      [](const T* e, T* o) {
        store_quat(eigrot::gibbs_to_quat(load_vec(e)), o);
        return false;
      });
}

template <class T>
void gibbs_to_matrix(const T* g, T* out, index_t n) noexcept {
  detail::rodrigues_blocked<3, 9>(
      g, out, n, detail::kPadVec<T>,
      [](const auto& a, auto& o, index_t j) {
        T w, x, y, z;
        const T slow = eigrot::detail::gibbs_to_quat_fast(a[0][j], a[1][j], a[2][j], w, x, y, z);
        detail::matrix_lane(w, x, y, z, o, j);
        return slow;
      },
      [](const T* e, T* o) {
        store_mat(eigrot::gibbs_to_matrix(load_vec(e)), o);
        return false;
      });
}

namespace detail {
/// Through the batch matrix_to_quat (its rotation check and Shepperd), a
/// block at a time, then f(quaternion) -> Vec3 per element; NaN stays NaN.
template <class T, class F>
inline BatchStatus matrix_to_vec3_via_quat(const T* m, T* out, index_t n, bool check,
                                           F&& f) noexcept {
  BatchStatus st;
  constexpr index_t B = kBlock;
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T qb[4 * B];
    st.merge(eigrot::batch::matrix_to_quat(m + 9 * i0, qb, cnt, check), i0);
    for (index_t j = 0; j < cnt; ++j) store_vec(f(load_quat(qb + 4 * j)), out + 3 * (i0 + j));
  }
  return st;
}
}  // namespace detail

template <class T>
BatchStatus matrix_to_mrp(const T* m, T* out, index_t n, bool check = true) noexcept {
  // the quaternion is unit and canonical already: p = v / (1 + w)
  return detail::matrix_to_vec3_via_quat(m, out, n, check, [](const Quat<T>& q) {
    return eigrot::quat_to_mrp(q);
  });
}

template <class T>
BatchStatus matrix_to_gibbs(const T* m, T* out, index_t n, bool check = true) noexcept {
  return detail::matrix_to_vec3_via_quat(m, out, n, check, [](const Quat<T>& q) {
    return eigrot::quat_to_gibbs(q);
  });
}

}  // namespace eigrot::batch
