// eigrot/detail/euler_extract.hpp - Euler angles of a matrix, by the
// relabelling of eigrot/detail/euler_relabel.hpp: the reference form
// (extract_euler_scalar: std::hypot, std::atan2, branches) and the
// branch-free form that the single-rotation functions and the batch kernels
// share (euler_args, the atan2 of eigrot/detail/atan2.hpp, direct_rotated
// and other_args for the other outer angle, euler_finish),
// with its fall-back for non-finite, huge or tiny entries. The method and
// its treatment of gimbal lock: extract_euler_scalar's comment.
#pragma once

#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include "../types.hpp"
#include "atan2.hpp"
#include "block_util.hpp"
#include "euler_relabel.hpp"

namespace eigrot::detail {
/// A 2-vector r (cos t, sin t) with r >= 0, written (x, y).
template <class T>
struct Dir {
  T x, y;
};
/// t.
template <class T>
inline T angle_of(Dir<T> u) noexcept {
  return std::atan2(u.y, u.x);
}

/// t rounded to the data's precision P (a no-op for P = T): the angle the
/// caller will return, whose sine and cosine the other outer angle is then
/// computed with (extract_euler_scalar's comment).
template <class P, class T>
inline T round_to(T t) noexcept {
  if constexpr (std::is_same_v<P, T>) {
    return t;
  } else {
    return static_cast<T>(static_cast<P>(t));
  }
}

/// (c, s) proportional to (cos, sin) of the direct angle as returned (rounded
/// to P), from its pair (dx, dy) = h (cos t, sin t) and its arctangent
/// a = atan2_accurate_res(dy, dx, res), res = t - a: the pair turned by
/// -delta, delta = t - round_to<P>(a), to first order (delta is below 1e-16,
/// or half an ulp of float: its square does not show). Four operations where
/// a sincos of the returned angle cost ~70.
template <class P, class T>
inline void direct_rotated(T a, T res, T dx, T dy, T& c, T& s) noexcept {
  const T delta = (a - round_to<P>(a)) + res;  // exact angle minus the returned one
  c = dx + dy * delta;
  s = dy - dx * delta;
}

/// The arguments (oy, ox) of the other outer angle's atan2, from the direct
/// angle's sine and cosine (s, c) and the relabelled entries: the second
/// column of A R_z(-x3) (Tait-Bryan) or A R_x(-x3) (proper), which is
/// (0, cos x1, sin x1) of R_x(x1) R_y(x2), or the second row of
/// R_x(-x1) A (ZeroFirst: the direct angle is x1), (0, cos x3, -+sin x3)
/// of R_y(x2) R_z(x3) / R_y(x2) R_x(x3). A unit vector to rounding at any
/// distance from the singularity.
template <bool Proper, bool ZeroFirst, class T>
inline void other_args(T s, T c, T a10, T a11, T a12, T a20, T a21, T a22, T& oy,
                       T& ox) noexcept {
  if constexpr (!Proper && !ZeroFirst) {
    oy = s * a20 + c * a21, ox = s * a10 + c * a11;  // (cos x1, sin x1)
  } else if constexpr (!Proper) {
    oy = c * a10 + s * a20, ox = c * a11 + s * a21;  // (cos x3, sin x3)
  } else if constexpr (!ZeroFirst) {
    oy = c * a21 - s * a22, ox = c * a11 - s * a12;  // (cos x1, sin x1)
  } else {
    oy = -(c * a12 + s * a22), ox = c * a11 + s * a21;  // (cos x3, sin x3)
  }
}

/// The reference form's other outer angle (extract_euler_scalar): other_args
/// with std::sin and std::cos of the direct angle as returned, then
/// std::atan2. A(row, col): the relabelled entries.
template <bool Proper, bool ZeroFirst, class P, class T, class F>
inline T other_angle_scalar(T direct, const F& A) noexcept {
  const T t = round_to<P>(direct);
  T oy, ox;
  other_args<Proper, ZeroFirst>(std::sin(t), std::cos(t), A(1, 0), A(1, 1), A(1, 2), A(2, 0),
                                A(2, 1), A(2, 2), oy, ox);
  return std::atan2(oy, ox);
}

/// Canonical outer angle: (-pi, pi], and +0 rather than -0.
template <class T>
inline T canonical_outer(T t) noexcept {
  t += T(0);
  return t <= -pi_v<T> ? pi_v<T> : t;
}

/// Euler angles of M and the distance of the middle angle from its singular
/// value (radians; NaN for NaN input): the reference form of the extraction,
/// element by element with std::hypot, std::atan2, std::sin and std::cos.
/// extract_euler (below) runs the same formulas branch-free and vectorisable,
/// and falls back to this one for the matrices it does not cover (NaN, inf,
/// huge or tiny entries).
///
/// Method (for the relabelled A = R_x(a) R_y(b) R_z(c) or R_x(a) R_y(b) R_x(c)):
///  * middle angle by atan2 of its sine and cosine, both taken from entries
///    (b = atan2(A02, |cos b|) or atan2(|sin b|, A00)): accurate everywhere,
///    nothing to clamp, never NaN;
///  * the "direct" outer angle (the sequence's third, which is set to 0 at
///    lock) from the two entries proportional to (cos, sin) of it: they have
///    the factor cos b (sin b for proper), so near lock their relative error,
///    and the error of this angle, grows like 1 / d;
///  * the other outer angle from the direct one's sine and cosine, as the
///    angle of the column (or row) of A with the direct rotation undone that
///    is (cos, sin) of it (other_args): a unit vector at any distance from the
///    singularity, so well conditioned, and computed for the direct angle as
///    returned (rounded to double, or to float for float data: round_to),
///    whose (cos, sin) is the direct pair turned by the angle's rounding error
///    (direct_rotated, from atan2_accurate_res; the reference form here takes
///    std::sin and std::cos of it). So the direct angle's rounding is made up
///    for: at lock, where M depends on the sum (or difference) of the outer
///    angles alone, the pair reproduces it with one rounding (the other
///    angle's) instead of two; away from lock the other angle becomes the best
///    one for the direct one returned (Eigen's eulerAngles computes its third
///    angle the same way from its first). The direct angle's arctangent is
///    atan2_accurate_res, the other's atan2 (atan2_accurate there moved the
///    table's rows within noise, some up, some down, for ~6 % more time). The
///    triple reproduces M to rounding at any distance from the singularity.
///    Unlike scipy, which zeroes the third angle for all |d| < 1e-7 and then
///    reproduces M only to ~d, nothing is given up inside a tolerance band.
///    (Until 2026-12-18 the other angle was the sum or difference from the 2x2
///    block minus the direct angle, two roundings: matrix_to_euler 1.1-1.4x
///    Eigen's max error, benchmarks/README.)
///  * Only when the two entries of the direct angle are at rounding level
///    (norm <= 4 eps: the split between the outer angles is undetermined to
///    working precision, e.g. exactly at lock) is the sequence's third angle
///    set to 0 and the determined sum or difference carried by the first.
///    4 eps covers the rounding noise of those entries in matrices built at
///    exact lock (measured up to 2.7 eps for quat_to_matrix of a locked
///    quaternion), so locked input gives a 0 third angle deterministically.
///    The middle angle's factor (|cos x2| Tait-Bryan, |sin x2| proper) is then
///    taken as max(d_x, 0), the projection of the direct pair d = h (cos t,
///    sin t) on the direction (1, 0) of the zeroed angle, instead of its
///    length h: the four entries that carry the factor (the direct pair and
///    the other angle's pair) are then off by h |sin t| (h for cos t < 0),
///    where the length h made them off by 2 h |sin(t / 2)|, up to 2 h: at
///    most 4 eps (~8.9e-16 in float64) instead of 8 eps.
/// The other angle's step is that of Eigen's MatrixBase::eulerAngles (its
/// third angle from the first one's sine and cosine), here with the lock
/// band, the middle angle from two entries and the angle rounded to the
/// data's precision first.
///
/// P: the precision of the data, whose rounding level defines "locked"
/// (T itself, or float for float input computed in double: detail::work_t).
template <class T, class P = T>
inline Vec3<T> extract_euler_scalar(const Mat3<T>& m_in, const EulerSequence& seq, bool passive,
                             T& distance) noexcept {
  // The formulas below read 7 of the 9 entries; a NaN in the other two must
  // still give NaN out (and a NaN distance, which no band contains).
  if (m_in.hasNaN()) {
    distance = nan_v<T>;
    return Vec3<T>::Constant(nan_v<T>);
  }
  const Mat3<T> m = passive ? Mat3<T>(m_in.transpose()) : m_in;
  const IntrinsicForm f = intrinsic_form(seq);
  const Relabel r = relabel(f.a[0], f.a[1], f.a[2]);
  const auto A = [&](int row, int col) { return m(r.p[row], r.p[col]); };
  // Extrinsic: the sequence's third angle is the intrinsic form's first.
  const bool zero_first = f.reversed;
  const T tiny = T(4) * T(std::numeric_limits<P>::epsilon());
  T x1, x2, x3;  // angles of A (the relabelled, intrinsic form)
  if (!r.proper) {
    // A = R_x(x1) R_y(x2) R_z(x3):
    const T sb = A(0, 2);                                   // sin x2
    const Dir<T> v{A(0, 0), -A(0, 1)};                      // cos x2 (cos x3, sin x3)
    const Dir<T> p{A(2, 2), -A(1, 2)};                      // cos x2 (cos x1, sin x1)
    const Dir<T> d = zero_first ? p : v;
    const T h = std::hypot(d.x, d.y);  // |cos x2|
    const T hx = h <= tiny ? (d.x > T(0) ? d.x : T(0)) : h;  // locked: see above
    x2 = std::atan2(sb, hx);
    distance = std::atan2(hx, std::abs(sb));  // pi/2 - |x2|, without cancellation
    if (!zero_first) {
      x3 = h <= tiny ? T(0) : angle_of(v);
      x1 = other_angle_scalar<false, false, P>(x3, A);
    } else {
      x1 = h <= tiny ? T(0) : angle_of(p);
      x3 = other_angle_scalar<false, true, P>(x1, A);
    }
  } else {
    // A = R_x(x1) R_y(x2) R_x(x3), x2 taken with the sign s of the
    // relabelling so that the sequence's middle angle s x2 is in [0, pi]
    // ((x1 + pi, -x2, x3 + pi) is the same rotation).
    const T sg = T(r.s);
    const T cb = A(0, 0);                                   // cos x2
    const Dir<T> v{sg * A(0, 2), sg * A(0, 1)};             // |sin x2| (cos x3, sin x3)
    const Dir<T> p{-(sg * A(2, 0)), sg * A(1, 0)};          // |sin x2| (cos x1, sin x1)
    const Dir<T> d = zero_first ? p : v;
    const T h = std::hypot(d.x, d.y);  // |sin x2|
    const T hx = h <= tiny ? (d.x > T(0) ? d.x : T(0)) : h;  // locked: see above
    x2 = std::atan2(sg * hx, cb);
    distance = std::atan2(hx, std::abs(cb));  // min(|x2|, pi - |x2|)
    if (!zero_first) {
      x3 = h <= tiny ? T(0) : angle_of(v);
      x1 = other_angle_scalar<true, false, P>(x3, A);
    } else {
      x1 = h <= tiny ? T(0) : angle_of(p);
      x3 = other_angle_scalar<true, true, P>(x1, A);
    }
  }
  const T s = T(r.s);
  Vec3<T> out(canonical_outer(s * x1), s * x2 + T(0), canonical_outer(s * x3));
  if (f.reversed) std::swap(out[0], out[2]);
  return out;
}

/// Entries up to this size (2^500 double, 2^60 float) cannot overflow the
/// products of extract_euler (at most 2^1003, 2^123), and a squared norm h^2
/// of at least euler_h2_low (2^-968, 2^-100) has lost nothing to underflow;
/// other matrices go to extract_euler_fallback.
template <class T>
inline constexpr T euler_entry_max = std::is_same_v<T, float> ? T(0x1p60f) : T(0x1p500);
template <class T>
inline constexpr T euler_h2_low = std::is_same_v<T, float> ? T(0x1p-100f) : T(0x1p-968);

/// The arguments of the first two atan2 evaluations of the extraction, from
/// the relabelled entries a00 ... a22 of A: (my, mx) of the middle angle (its
/// distance from the singular value comes with it, see atan2_pair) and
/// (dy, dx) of the "direct" outer angle; the other one follows from the
/// direct one (other_args, then a third atan2). The formulas of
/// extract_euler_scalar, with selects for its branches: the pair (0, 1)
/// (angle 0) for the direct angle where the direct pair is at rounding
/// level, and h = sqrt(dx^2 + dy^2) for hypot. Returns 1 for matrices this
/// does not cover (an entry NaN or inf, or the sum of the entries'
/// magnitudes above euler_entry_max; h^2 below euler_h2_low but not 0, where
/// underflow costs accuracy), which go to extract_euler_fallback instead,
/// else 0. Branch-free: a loop over it vectorises. P: as
/// extract_euler_scalar.
template <bool Proper, bool ZeroFirst, class T, class P = T>
inline T euler_args(T a00, T a01, T a02, T a10, T a11, T a12, T a20, T a21, T a22, T sg, T& my,
                    T& mx, T& dy, T& dx) noexcept {
  const T tiny = T(4) * T(std::numeric_limits<P>::epsilon());
  T px, py;
  if constexpr (!Proper) {
    // A = R_x(x1) R_y(x2) R_z(x3); p = cos x2 (cos, sin) of the direct angle
    // (x3 = atan2(-A01, A00), or x1 = atan2(-A12, A22) when ZeroFirst)
    px = ZeroFirst ? a22 : a00;
    py = ZeroFirst ? -a12 : -a01;
  } else {
    // A = R_x(x1) R_y(x2) R_x(x3), x2 with the sign sg (see extract_euler_scalar)
    px = ZeroFirst ? -(sg * a20) : sg * a02;
    py = ZeroFirst ? sg * a10 : sg * a01;
  }
  const T h2 = px * px + py * py;
  const T h = std::sqrt(h2);  // |cos x2| (Tait-Bryan), |sin x2| (proper)
  const T e_lock = tiny - h;  // sign bit set iff h > tiny (unlocked); NaN: slow anyway
  // locked: the factor max(px, +0) instead of h (extract_euler_scalar's comment)
  const T hx = select_neg(e_lock, h, px > T(0) ? px : T(0));
  if constexpr (!Proper) {
    my = a02, mx = hx;  // x2 = atan2(sin x2, |cos x2|); distance atan2(|cos|, |sin|)
  } else {
    my = sg * hx, mx = a00;  // x2 = atan2(sg |sin x2|, cos x2); distance atan2(|sin|, |cos|)
  }
  // Locked (h <= tiny): the direct angle is 0.
  dy = select_neg(e_lock, py, T(0));
  dx = select_neg(e_lock, px, T(1));
  // (NaN and inf entries, and a sum that overflows, compare false.)
  const T sum_abs = ((std::abs(a00) + std::abs(a01)) + (std::abs(a02) + std::abs(a10))) +
                    ((std::abs(a11) + std::abs(a12)) + (std::abs(a20) + std::abs(a21))) +
                    std::abs(a22);
  const bool finite = sum_abs <= euler_entry_max<T>;
  const bool underflow = (h2 < euler_h2_low<T>) & ((px != T(0)) | (py != T(0)));
  return (!finite | underflow) ? T(1) : T(0);
}

/// The angles in the sequence's order and canonical ranges from the three
/// atan2 results (s = det P of the relabelling): the other angle first, the
/// direct one third (extract_euler_scalar's final step, with its swap for
/// extrinsic sequences folded in).
template <class T>
inline void euler_finish(T s, T other, T mid, T direct, T& o0, T& o1, T& o2) noexcept {
  o0 = canonical_outer(s * other);
  o1 = s * mid + T(0);
  o2 = canonical_outer(s * direct);
}

/// The elements euler_args does not cover: extract_euler_scalar, on M
/// rescaled by a power of two (exact; the angles of a rotation's multiple
/// are its own) when its entries are finite but some exceeds euler_entry_max,
/// where the products of the formulas would overflow (NaN out otherwise).
template <class T, class P = T>
EIGROT_COLD Vec3<T> extract_euler_fallback(const Mat3<T>& m, const EulerSequence& seq,
                                           bool passive, T& distance) noexcept {
  if (!m.hasNaN()) {
    const T big = m.cwiseAbs().maxCoeff();
    if (big > euler_entry_max<T> && big <= std::numeric_limits<T>::max()) {
      Mat3<T> a = m;
      const int e = std::ilogb(big);
      for (Eigen::Index k = 0; k < 9; ++k) a(k) = std::scalbn(a(k), -e);
      return extract_euler_scalar<T, P>(a, seq, passive, distance);
    }
  }
  return extract_euler_scalar<T, P>(m, seq, passive, distance);
}

template <bool Proper, bool ZeroFirst, class T, class P = T>
inline Vec3<T> extract_euler_one(const Mat3<T>& m_in, const EulerSequence& seq, bool passive,
                                 const EulerPlan& pl, T& distance) noexcept {
  T a[9];
  for (int k = 0; k < 9; ++k) a[k] = m_in(pl.idx[k] / 3, pl.idx[k] % 3);
  T my, mx, dy, dx;
  if (euler_args<Proper, ZeroFirst, T, P>(a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8],
                                          T(pl.s), my, mx, dy, dx) != T(0))
    return extract_euler_fallback<T, P>(m_in, seq, passive, distance);
  T mid;
  atan2_pair<!Proper>(my, mx, mid, distance);
  T res, cd, sd, oy, ox;
  const T direct = eigrot::detail::atan2_accurate_res(dy, dx, res);
  direct_rotated<P>(direct, res, dx, dy, cd, sd);
  other_args<Proper, ZeroFirst>(sd, cd, a[3], a[4], a[5], a[6], a[7], a[8], oy, ox);
  const T other = eigrot::detail::atan2(oy, ox);
  Vec3<T> out;
  euler_finish(T(pl.s), other, mid, direct, out[0], out[1], out[2]);
  return out;
}

/// Euler angles of M and the distance of the middle angle from its singular
/// value (radians; NaN for NaN input, NaN distance too), by the method of
/// extract_euler_scalar, branch-free: the arguments of the three atan2 by
/// euler_args, then the atan2 of eigrot/detail/atan2.hpp (within 2 ulp; the middle
/// angle and its distance share one reduction), then euler_finish. The batch
/// kernels run the same steps on blocks (the loops vectorise), so their
/// results are these bit for bit. Matrices euler_args does not cover
/// (non-finite, huge or tiny entries) go to extract_euler_fallback.
/// P: as extract_euler_scalar.
template <class T, class P = T>
inline Vec3<T> extract_euler(const Mat3<T>& m, const EulerSequence& seq, bool passive,
                             T& distance) noexcept {
  const EulerPlan pl = euler_plan(seq, passive);
  if (!pl.proper) {
    return pl.zero_first ? extract_euler_one<false, true, T, P>(m, seq, passive, pl, distance)
                         : extract_euler_one<false, false, T, P>(m, seq, passive, pl, distance);
  }
  return pl.zero_first ? extract_euler_one<true, true, T, P>(m, seq, passive, pl, distance)
                       : extract_euler_one<true, false, T, P>(m, seq, passive, pl, distance);
}

}  // namespace eigrot::detail
