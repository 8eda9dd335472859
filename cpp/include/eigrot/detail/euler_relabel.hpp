// eigrot/detail/euler_relabel.hpp - the relabelling that maps every Euler
// sequence onto XYZ (Tait-Bryan) or XYX (proper Euler), and the closed forms
// of those two: their matrix entries and their quaternion. Shared by the
// single-rotation functions (eigrot/euler.hpp, whose file comment derives
// the relabelling: M(p[r], p[c]) = A(r, c), A the XYZ or XYX matrix of the
// angles s t, s = det P) and the batch kernels (eigrot/batch/euler.hpp).
#pragma once

#include "../types.hpp"

namespace eigrot::detail {
/// The relabelling of eigrot/euler.hpp's file comment: p maps the canonical axes of XYZ
/// (Tait-Bryan) or XYX (proper) onto the sequence's, s = det P.
struct Relabel {
  int p[3];
  int s;
  bool proper;
};

/// Relabelling of the intrinsic sequence R_a1 R_a2 R_a3.
constexpr Relabel relabel(int a1, int a2, int a3) noexcept {
  const bool proper = a1 == a3;
  const int o = proper ? 3 - a1 - a2 : a3;
  // (a1, a2, o) is a permutation of (0, 1, 2); it is even (cyclic) iff a2 follows a1.
  const int s = a2 == (a1 + 1) % 3 ? 1 : -1;
  return Relabel{{a1, a2, o}, s, proper};
}

/// The intrinsic axes (a1, a2, a3) and angle order of a sequence: an extrinsic
/// sequence is the intrinsic one with axes and angles reversed.
struct IntrinsicForm {
  int a[3];
  bool reversed;
};
constexpr IntrinsicForm intrinsic_form(const EulerSequence& q) noexcept {
  if (q.intrinsic) return IntrinsicForm{{q.i, q.j, q.k}, false};
  return IntrinsicForm{{q.k, q.j, q.i}, true};
}

/// What the conversions from angles need to know of a sequence: the
/// relabelling r (whose sign r.s multiplies the sines) and where the angles
/// of the relabelled XYZ / XYX form come from: its first and third angle are
/// the given angles k1 and k3 (its middle one is always the given middle one).
struct AngleForm {
  Relabel r;
  int k1, k3;
};
constexpr AngleForm angle_form(const EulerSequence& seq) noexcept {
  const IntrinsicForm f = intrinsic_form(seq);
  return AngleForm{relabel(f.a[0], f.a[1], f.a[2]), f.reversed ? 2 : 0, f.reversed ? 0 : 2};
}

/// The per-call constants of the extraction for a sequence and form: the
/// relabelled intrinsic matrix A of eigrot/euler.hpp's file comment read from a row-major M
/// (passive: from M^T) as A(r, c) = m[idx[3 r + c]]; s = det P; the family;
/// and whether the sequence's third angle is the intrinsic form's first.
struct EulerPlan {
  int idx[9];
  int s;
  bool proper;
  bool zero_first;
};
constexpr EulerPlan euler_plan(const EulerSequence& seq, bool passive) noexcept {
  const IntrinsicForm f = intrinsic_form(seq);
  const Relabel r = relabel(f.a[0], f.a[1], f.a[2]);
  EulerPlan pl{{0, 0, 0, 0, 0, 0, 0, 0, 0}, r.s, r.proper, f.reversed};
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col)
      pl.idx[3 * row + col] = passive ? 3 * r.p[col] + r.p[row] : 3 * r.p[row] + r.p[col];
  return pl;
}

/// R_x(a) R_y(b) R_z(c) from c1 = cos a, s1 = sin a, ... (expanded product).
/// The entries are written row-major to e[0..8] (shared with the batch kernel).
template <class T>
inline void xyz_entries(T c1, T s1, T c2, T s2, T c3, T s3, T (&e)[9]) noexcept {
  e[0] = c2 * c3, e[1] = -(c2 * s3), e[2] = s2;
  e[3] = c1 * s3 + s1 * s2 * c3, e[4] = c1 * c3 - s1 * s2 * s3, e[5] = -(s1 * c2);
  e[6] = s1 * s3 - c1 * s2 * c3, e[7] = s1 * c3 + c1 * s2 * s3, e[8] = c1 * c2;
}
template <class T>
inline Mat3<T> xyz_matrix(T c1, T s1, T c2, T s2, T c3, T s3) noexcept {
  T e[9];
  xyz_entries(c1, s1, c2, s2, c3, s3, e);
  Mat3<T> m;
  m << e[0], e[1], e[2], e[3], e[4], e[5], e[6], e[7], e[8];
  return m;
}

/// R_x(a) R_y(b) R_x(c) from c1 = cos a, s1 = sin a, ... (expanded product).
/// The entries are written row-major to e[0..8] (shared with the batch kernel).
template <class T>
inline void xyx_entries(T c1, T s1, T c2, T s2, T c3, T s3, T (&e)[9]) noexcept {
  e[0] = c2, e[1] = s2 * s3, e[2] = s2 * c3;
  e[3] = s1 * s2, e[4] = c1 * c3 - s1 * c2 * s3, e[5] = -(c1 * s3) - s1 * c2 * c3;
  e[6] = -(c1 * s2), e[7] = s1 * c3 + c1 * c2 * s3, e[8] = c1 * c2 * c3 - s1 * s3;
}
template <class T>
inline Mat3<T> xyx_matrix(T c1, T s1, T c2, T s2, T c3, T s3) noexcept {
  T e[9];
  xyx_entries(c1, s1, c2, s2, c3, s3, e);
  Mat3<T> m;
  m << e[0], e[1], e[2], e[3], e[4], e[5], e[6], e[7], e[8];
  return m;
}

/// The quaternion (w, v) of the relabelled XYZ or XYX sequence from the cos
/// and sin of its half angles (shared with the batch kernel).
template <class T>
inline void euler_quat_parts(bool proper, T c1, T s1, T c2, T s2, T c3, T s3, T& w,
                             T (&v)[3]) noexcept {
  if (!proper) {  // q_x(s t1) q_y(s t2) q_z(s t3)
    w = c1 * c2 * c3 - s1 * s2 * s3;
    v[0] = s1 * c2 * c3 + c1 * s2 * s3;
    v[1] = c1 * s2 * c3 - s1 * c2 * s3;
    v[2] = c1 * c2 * s3 + s1 * s2 * c3;
  } else {  // q_x(s t1) q_y(s t2) q_x(s t3)
    w = c1 * c2 * c3 - s1 * c2 * s3;
    v[0] = c1 * c2 * s3 + s1 * c2 * c3;
    v[1] = c1 * s2 * c3 + s1 * s2 * s3;
    v[2] = s1 * s2 * c3 - c1 * s2 * s3;
  }
}

}  // namespace eigrot::detail
