// eigrot/euler.hpp - Euler angles in all 12 sequences and omega-phi-kappa.
//
// Conventions (design.md, "Euler sequences"; the same as scipy's Rotation):
//  * a sequence is three axes from x, y, z with no two neighbours equal:
//    Tait-Bryan xyz xzy yxz yzx zxy zyx, proper Euler xyx xzx yxy yzy zxz zyz;
//  * intrinsic (upper case, about the moving axes): M = R_a1(t1) R_a2(t2) R_a3(t3);
//    extrinsic (lower case, about the fixed axes):  M = R_a3(t3) R_a2(t2) R_a1(t1);
//    with the active elementary rotations R_x(t) = [[1,0,0],[0,c,-s],[0,s,c]] etc.;
//  * passive = true gives the transpose, the product of the passive elementary
//    matrices M_a(t) = R_a(t)^T (intrinsic: M_a3(t3) M_a2(t2) M_a1(t1));
//  * omega-phi-kappa: M = M_z(kappa) M_y(phi) M_x(omega) (Wolf, Elements of
//    Photogrammetry), which is the passive intrinsic "XYZ" sequence;
//  * canonical outputs: first and third angle in (-pi, pi], the middle one in
//    [-pi/2, pi/2] (Tait-Bryan) or [0, pi] (proper Euler).
//
// One closed form per family. An extrinsic sequence is the intrinsic one with
// axes and angles reversed. Relabelling the axes by the permutation
// p = (a1, a2, a3) (Tait-Bryan) or p = (a1, a2, other) (proper Euler) maps
// the sequence onto XYZ or XYX: with P the permutation matrix (P e_r = e_p[r])
// and s = det P = +1 for cyclic p, -1 otherwise, an orthogonal change of basis
// gives P R_u(t) P^T = R_{Pu}(s t), hence
//   R_a1(t1) R_a2(t2) R_a3(t3) = P R_x(s t1) R_y(s t2) R_z(s t3) P^T   (or R_x, R_y, R_x)
// i.e. M(p[r], p[c]) = A(r, c) with A the XYZ (XYX) matrix of the angles s t.
// (Ken Shoemake, "Euler angle conversion", Graphics Gems IV, 1994, uses the
// same relabelling.) So conversions cost one sincos per angle and an index
// permutation; no 3x3 products.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string_view>
#include <type_traits>
#include <utility>

#include "batch.hpp"
#include "detail/atan2.hpp"
#include "detail/sincos.hpp"
#include "matrix.hpp"
#include "quaternion.hpp"
#include "types.hpp"

namespace eigrot {

// --------------------------------------------------------------------------
// Sequences

/// An Euler axis sequence: the axes (0 = x, 1 = y, 2 = z) of the first,
/// second and third rotation as written, and whether the rotations are
/// intrinsic (about the moving axes, upper-case string) or extrinsic (about
/// the fixed axes, lower-case string). Invariant: i != j and j != k.
struct EulerSequence {
  int i = 0;
  int j = 1;
  int k = 2;
  bool intrinsic = true;

  /// Proper Euler sequence (first axis repeated: "xyx", "ZXZ", ...); middle
  /// angle in [0, pi], singular at 0 and pi. Otherwise Tait-Bryan (all
  /// three axes different), middle angle in [-pi/2, pi/2], singular at +-pi/2.
  constexpr bool proper() const noexcept { return i == k; }
};

/// The sequence of omega-phi-kappa: intrinsic XYZ (used with passive = true).
inline constexpr EulerSequence opk_sequence{0, 1, 2, true};

/// Parse scipy's sequence string: three letters from "xyz" (extrinsic) or
/// from "XYZ" (intrinsic), no mixed case, no two neighbours equal.
/// Returns std::nullopt for anything else ("xxz", "xyzw", "XyZ", "").
constexpr std::optional<EulerSequence> parse_sequence(std::string_view s) noexcept {
  if (s.size() != 3) return std::nullopt;
  int ax[3] = {-1, -1, -1};
  int upper = 0;
  for (std::size_t n = 0; n < 3; ++n) {
    const char c = s[n];
    if (c >= 'x' && c <= 'z') {
      ax[n] = c - 'x';
    } else if (c >= 'X' && c <= 'Z') {
      ax[n] = c - 'X';
      ++upper;
    } else {
      return std::nullopt;
    }
  }
  if (upper != 0 && upper != 3) return std::nullopt;
  if (ax[0] == ax[1] || ax[1] == ax[2]) return std::nullopt;
  return EulerSequence{ax[0], ax[1], ax[2], upper == 3};
}

/// Band around gimbal lock, in radians of the middle angle, inside which
/// matrix_to_euler reports a rotation (Python: GIMBAL_ATOL, the same value).
///
/// Near the singularity the outer angles are ill-conditioned: their
/// sensitivity to the matrix entries grows like 1 / d, d the distance of the
/// middle angle from its singular value. At d = 1e-6 rad an entry error of
/// 1e-16 (float64 rounding) moves the outer angles by ~1e-10 rad, and an entry
/// error of 1e-6 (six significant digits, e.g. a matrix read from text)
/// cannot tell the rotation from a locked one at all. So inside 1e-6 rad the
/// individual outer angles are not trustworthy for typical data, even though
/// the returned triple still reproduces the matrix to rounding.
template <class T>
inline constexpr T gimbal_atol = T(1e-6);

namespace detail {

/// The relabelling of the file comment: p maps the canonical axes of XYZ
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
/// angle(u) - angle(v), in (-pi, pi], as one atan2 of the rotated vector
/// (no sum of two atan2 results, so no wrap-around and no rounding of 2 pi).
template <class T>
inline T angle_diff(Dir<T> u, Dir<T> v) noexcept {
  return std::atan2(v.x * u.y - v.y * u.x, v.x * u.x + v.y * u.y);
}
/// angle(u) + angle(v), in (-pi, pi].
template <class T>
inline T angle_sum(Dir<T> u, Dir<T> v) noexcept {
  return std::atan2(u.x * v.y + u.y * v.x, u.x * v.x - u.y * v.y);
}

/// Canonical outer angle: (-pi, pi], and +0 rather than -0.
template <class T>
inline T canonical_outer(T t) noexcept {
  t += T(0);
  return t <= -pi_v<T> ? pi_v<T> : t;
}

/// Euler angles of M and the distance of the middle angle from its singular
/// value (radians; NaN for NaN input): the reference form of the extraction,
/// element by element with std::hypot and std::atan2. extract_euler (below)
/// runs the same formulas branch-free and vectorisable, and falls back to
/// this one for the matrices it does not cover (NaN, inf, huge or tiny entries).
///
/// Method (for the relabelled A = R_x(a) R_y(b) R_z(c) or R_x(a) R_y(b) R_x(c)):
///  * middle angle by atan2 of its sine and cosine, both taken from entries
///    (b = atan2(A02, |cos b|) or atan2(|sin b|, A00)): accurate everywhere,
///    nothing to clamp, never NaN;
///  * the "direct" outer angle (the sequence's third, which is set to 0 at
///    lock) from the two entries proportional to (cos, sin) of it: they have
///    the factor cos b (sin b for proper), so near lock their relative error,
///    and the error of this angle, grows like 1 / d;
///  * the other outer angle from the sum (or difference) of the outer angles,
///    which the 2x2 block of A determines with the factor 1 +- sin b
///    (1 +- cos b), >= 1 for the sign chosen, minus the direct angle. Its
///    error then cancels the direct angle's in the sum, and the triple
///    reproduces M to rounding at any distance from the singularity. Unlike
///    scipy, which zeroes the third angle for all |d| < 1e-7 and then
///    reproduces M only to ~d, nothing is given up inside a tolerance band.
///  * Only when the two entries of the direct angle are at rounding level
///    (norm <= 4 eps: the split between the outer angles is undetermined to
///    working precision, e.g. exactly at lock) is the sequence's third angle
///    set to 0 and the determined sum or difference carried by the first.
///    4 eps covers the rounding noise of those entries in matrices built at
///    exact lock (measured up to 2.7 eps for quat_to_matrix of a locked
///    quaternion), so locked input gives a 0 third angle deterministically;
///    zeroing costs at most 2 * 4 eps (~1.8e-15 in float64) in those two
///    entries of the reproduced matrix.
/// This is the matrix counterpart of the half-angle quaternion method of
/// E. Bernardes and S. Viollet, "Quaternion to Euler angles conversion: a
/// direct, general and computationally efficient method", PLOS ONE 17(11),
/// e0276302, 2022 (sum and difference of the outer angles from the well
/// conditioned pairs of components).
template <class T>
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
  const T tiny = T(4) * std::numeric_limits<T>::epsilon();
  T x1, x2, x3;  // angles of A (the relabelled, intrinsic form)
  if (!r.proper) {
    // A = R_x(x1) R_y(x2) R_z(x3):
    const T sb = A(0, 2);                                   // sin x2
    const Dir<T> v{A(0, 0), -A(0, 1)};                      // cos x2 (cos x3, sin x3)
    const Dir<T> p{A(2, 2), -A(1, 2)};                      // cos x2 (cos x1, sin x1)
    const Dir<T> u{A(1, 1) - A(2, 0), A(1, 0) + A(2, 1)};  // (1 + sin x2) dir(x1 + x3)
    const Dir<T> w{A(1, 1) + A(2, 0), A(1, 0) - A(2, 1)};  // (1 - sin x2) dir(x3 - x1)
    const Dir<T> d = zero_first ? p : v;
    const T h = std::hypot(d.x, d.y);  // |cos x2|
    x2 = std::atan2(sb, h);
    distance = std::atan2(h, std::abs(sb));  // pi/2 - |x2|, without cancellation
    const bool up = sb >= T(0);              // near +pi/2 the sum, near -pi/2 the difference
    if (!zero_first) {
      if (h <= tiny) {
        x3 = T(0);
        x1 = up ? angle_of(u) : -angle_of(w);
      } else {
        x3 = angle_of(v);
        x1 = up ? angle_diff(u, v) : angle_diff(v, w);
      }
    } else {
      if (h <= tiny) {
        x1 = T(0);
        x3 = up ? angle_of(u) : angle_of(w);
      } else {
        x1 = angle_of(p);
        x3 = up ? angle_diff(u, p) : angle_sum(p, w);
      }
    }
  } else {
    // A = R_x(x1) R_y(x2) R_x(x3), x2 taken with the sign s of the
    // relabelling so that the sequence's middle angle s x2 is in [0, pi]
    // ((x1 + pi, -x2, x3 + pi) is the same rotation).
    const T sg = T(r.s);
    const T cb = A(0, 0);                                   // cos x2
    const Dir<T> v{sg * A(0, 2), sg * A(0, 1)};             // |sin x2| (cos x3, sin x3)
    const Dir<T> p{-(sg * A(2, 0)), sg * A(1, 0)};          // |sin x2| (cos x1, sin x1)
    const Dir<T> u{A(1, 1) + A(2, 2), A(2, 1) - A(1, 2)};  // (1 + cos x2) dir(x1 + x3)
    const Dir<T> w{A(1, 1) - A(2, 2), A(2, 1) + A(1, 2)};  // (1 - cos x2) dir(x1 - x3)
    const Dir<T> d = zero_first ? p : v;
    const T h = std::hypot(d.x, d.y);  // |sin x2|
    x2 = std::atan2(sg * h, cb);
    distance = std::atan2(h, std::abs(cb));  // min(|x2|, pi - |x2|)
    const bool up = cb >= T(0);              // near 0 the sum, near pi the difference
    if (!zero_first) {
      if (h <= tiny) {
        x3 = T(0);
        x1 = up ? angle_of(u) : angle_of(w);
      } else {
        x3 = angle_of(v);
        x1 = up ? angle_diff(u, v) : angle_sum(w, v);
      }
    } else {
      if (h <= tiny) {
        x1 = T(0);
        x3 = up ? angle_of(u) : -angle_of(w);
      } else {
        x1 = angle_of(p);
        x3 = up ? angle_diff(u, p) : angle_diff(p, w);
      }
    }
  }
  const T s = T(r.s);
  Vec3<T> out(canonical_outer(s * x1), s * x2 + T(0), canonical_outer(s * x3));
  if (f.reversed) std::swap(out[0], out[2]);
  return out;
}

/// The per-call constants of the extraction for a sequence and form: the
/// relabelled intrinsic matrix A of the file comment read from a row-major M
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

/// Entries up to this size (2^500 double, 2^60 float) cannot overflow the
/// products of extract_euler (at most 2^1003, 2^123), and a squared norm h^2
/// of at least euler_h2_low (2^-968, 2^-100) has lost nothing to underflow;
/// other matrices go to extract_euler_fallback.
template <class T>
inline constexpr T euler_entry_max = std::is_same_v<T, float> ? T(0x1p60f) : T(0x1p500);
template <class T>
inline constexpr T euler_h2_low = std::is_same_v<T, float> ? T(0x1p-100f) : T(0x1p-968);

/// The arguments of the three atan2 evaluations of the extraction, from the
/// relabelled entries a00 ... a22 of A: (my, mx) of the middle angle (its
/// distance from the singular value comes with it, see atan2_pair), (dy, dx)
/// of the "direct" outer angle, (oy, ox) of the other one. The formulas of
/// extract_euler_scalar, with selects for its branches: the pair (0, 1)
/// (angle 0) for the direct angle and the entries of the sum or difference
/// for the other where the direct pair is at rounding level, and
/// h = sqrt(dx^2 + dy^2) for hypot. Returns 1 for matrices this does not
/// cover (an entry NaN or inf, or the sum of the entries' magnitudes above
/// euler_entry_max; h^2 below euler_h2_low but not 0, where underflow costs
/// accuracy), which go to extract_euler_fallback instead, else 0.
/// Branch-free: a loop over it vectorises.
template <bool Proper, bool ZeroFirst, class T>
inline T euler_args(T a00, T a01, T a02, T a10, T a11, T a12, T a20, T a21, T a22, T sg, T& my,
                    T& mx, T& dy, T& dx, T& oy, T& ox) noexcept {
  const T tiny = T(4) * std::numeric_limits<T>::epsilon();
  T px, py, ux, uy, wx, wy, e_up;
  if constexpr (!Proper) {
    // A = R_x(x1) R_y(x2) R_z(x3); p = cos x2 (cos, sin) of the direct angle
    // (x3 = atan2(-A01, A00), or x1 = atan2(-A12, A22) when ZeroFirst)
    px = ZeroFirst ? a22 : a00;
    py = ZeroFirst ? -a12 : -a01;
    ux = a11 - a20, uy = a10 + a21;  // (1 + sin x2) dir(x1 + x3)
    wx = a11 + a20, wy = a10 - a21;  // (1 - sin x2) dir(x3 - x1)
    e_up = a02 + T(0);               // sign bit set iff sin x2 < 0 (-0 counts as up)
  } else {
    // A = R_x(x1) R_y(x2) R_x(x3), x2 with the sign sg (see extract_euler_scalar)
    px = ZeroFirst ? -(sg * a20) : sg * a02;
    py = ZeroFirst ? sg * a10 : sg * a01;
    ux = a11 + a22, uy = a21 - a12;  // (1 + cos x2) dir(x1 + x3)
    wx = a11 - a22, wy = a21 + a12;  // (1 - cos x2) dir(x1 - x3)
    e_up = a00 + T(0);               // sign bit set iff cos x2 < 0
  }
  const T h2 = px * px + py * py;
  const T h = std::sqrt(h2);  // |cos x2| (Tait-Bryan), |sin x2| (proper)
  if constexpr (!Proper) {
    my = a02, mx = h;  // x2 = atan2(sin x2, |cos x2|); distance atan2(|cos|, |sin|)
  } else {
    my = sg * h, mx = a00;  // x2 = atan2(sg |sin x2|, cos x2); distance atan2(|sin|, |cos|)
  }
  // The other angle, unlocked: the sum or difference, whichever has the
  // factor >= 1 (up or not), minus the direct angle, as one atan2.
  T uyn, uxn, dyn, dxn;  // up: from u; down: from w
  if constexpr (!Proper && !ZeroFirst) {
    uyn = px * uy - py * ux, uxn = px * ux + py * uy;  // angle_diff(u, p)
    dyn = wx * py - wy * px, dxn = wx * px + wy * py;  // angle_diff(p, w)
  } else if constexpr (!Proper) {
    uyn = px * uy - py * ux, uxn = px * ux + py * uy;  // angle_diff(u, p)
    dyn = px * wy + py * wx, dxn = px * wx - py * wy;  // angle_sum(p, w)
  } else if constexpr (!ZeroFirst) {
    uyn = px * uy - py * ux, uxn = px * ux + py * uy;  // angle_diff(u, p)
    dyn = wx * py + wy * px, dxn = wx * px - wy * py;  // angle_sum(w, p)
  } else {
    uyn = px * uy - py * ux, uxn = px * ux + py * uy;  // angle_diff(u, p)
    dyn = wx * py - wy * px, dxn = wx * px + wy * py;  // angle_diff(p, w)
  }
  // Locked (h <= tiny): the direct angle is 0 and the other the sum or
  // difference alone (up: angle(u); down: +-angle(w)).
  const bool neg_w = (!Proper && !ZeroFirst) || (Proper && ZeroFirst);
  const T lyd = neg_w ? -wy : wy;
  const T e_lock = tiny - h;  // sign bit set iff h > tiny (unlocked); NaN: slow anyway
  dy = select_neg(e_lock, py, T(0));
  dx = select_neg(e_lock, px, T(1));
  oy = select_neg(e_lock, select_neg(e_up, dyn, uyn), select_neg(e_up, lyd, uy));
  ox = select_neg(e_lock, select_neg(e_up, dxn, uxn), select_neg(e_up, wx, ux));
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
template <class T>
EIGROT_COLD Vec3<T> extract_euler_fallback(const Mat3<T>& m, const EulerSequence& seq,
                                           bool passive, T& distance) noexcept {
  if (!m.hasNaN()) {
    const T big = m.cwiseAbs().maxCoeff();
    if (big > euler_entry_max<T> && big <= std::numeric_limits<T>::max()) {
      Mat3<T> a = m;
      const int e = std::ilogb(big);
      for (Eigen::Index k = 0; k < 9; ++k) a(k) = std::scalbn(a(k), -e);
      return extract_euler_scalar(a, seq, passive, distance);
    }
  }
  return extract_euler_scalar(m, seq, passive, distance);
}

template <bool Proper, bool ZeroFirst, class T>
inline Vec3<T> extract_euler_one(const Mat3<T>& m_in, const EulerSequence& seq, bool passive,
                                 const EulerPlan& pl, T& distance) noexcept {
  T a[9];
  for (int k = 0; k < 9; ++k) a[k] = m_in(pl.idx[k] / 3, pl.idx[k] % 3);
  T my, mx, dy, dx, oy, ox;
  if (euler_args<Proper, ZeroFirst>(a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8],
                                    T(pl.s), my, mx, dy, dx, oy, ox) != T(0))
    return extract_euler_fallback(m_in, seq, passive, distance);
  T mid;
  atan2_pair<!Proper>(my, mx, mid, distance);
  const T direct = eigrot::detail::atan2(dy, dx), other = eigrot::detail::atan2(oy, ox);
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
template <class T>
inline Vec3<T> extract_euler(const Mat3<T>& m, const EulerSequence& seq, bool passive,
                             T& distance) noexcept {
  const EulerPlan pl = euler_plan(seq, passive);
  if (!pl.proper) {
    return pl.zero_first ? extract_euler_one<false, true>(m, seq, passive, pl, distance)
                         : extract_euler_one<false, false>(m, seq, passive, pl, distance);
  }
  return pl.zero_first ? extract_euler_one<true, true>(m, seq, passive, pl, distance)
                       : extract_euler_one<true, false>(m, seq, passive, pl, distance);
}

}  // namespace detail

// --------------------------------------------------------------------------
// Euler angles <-> matrix and quaternion

namespace detail {
/// euler_to_matrix from c[k] = cos(angles[k]), s[k] = sin(angles[k]) (k = 0,
/// 1, 2, in the order the angles are given): the closed form shared by the
/// single-rotation function and the batch kernel.
template <class T>
inline Mat3<T> euler_to_matrix_cs(const T* c, const T* s, const EulerSequence& seq,
                                  bool passive) noexcept {
  const AngleForm af = angle_form(seq);
  const Relabel& r = af.r;
  const T sg = T(r.s);  // sin(s t) = s sin(t) exactly
  const T c1 = c[af.k1], s1 = sg * s[af.k1];
  const T c2 = c[1], s2 = sg * s[1];
  const T c3 = c[af.k3], s3 = sg * s[af.k3];
  const Mat3<T> a = r.proper ? xyx_matrix(c1, s1, c2, s2, c3, s3) : xyz_matrix(c1, s1, c2, s2, c3, s3);
  Mat3<T> m;
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) {
      if (passive)
        m(r.p[col], r.p[row]) = a(row, col);
      else
        m(r.p[row], r.p[col]) = a(row, col);
    }
  return m;
}
}  // namespace detail

/// Rotation matrix of Euler angles [t1, t2, t3] (radians) in sequence `seq`.
///
/// Intrinsic: R_a1(t1) R_a2(t2) R_a3(t3); extrinsic: R_a3(t3) R_a2(t2) R_a1(t1);
/// passive: the transpose. Equals scipy's Rotation.from_euler(seq, angles).as_matrix().
/// One sincos per angle (eigrot/detail/sincos.hpp, the one the batch kernels use),
/// then the closed-form product (see file comment).
template <class T>
inline Mat3<T> euler_to_matrix(const Vec3<T>& angles, const EulerSequence& seq,
                               bool passive = false) noexcept {
  T c[3], s[3];
  for (int k = 0; k < 3; ++k) detail::sincos(angles[k], s[k], c[k]);
  return detail::euler_to_matrix_cs(c, s, seq, passive);
}

/// Euler angles [t1, t2, t3] of a rotation matrix in sequence `seq`, in the
/// canonical ranges: t1, t3 in (-pi, pi]; t2 in [-pi/2, pi/2] (Tait-Bryan)
/// or [0, pi] (proper Euler). `passive`: M is the passive (transposed) form.
///
/// Gimbal lock (t2 at +-pi/2, or 0 / pi): the angles still reproduce M to
/// rounding; where the split between t1 and t3 is undetermined to working
/// precision, t3 = 0 and t1 carries the sum or difference (method:
/// detail::extract_euler). If `gimbal_lock` is given it is set to whether t2
/// is within `atol` radians of its singular value.
/// Precondition: M is a rotation (off by rounding at most); for other
/// matrices the result is finite but meaningless (NaN in, NaN out).
template <class T>
inline Vec3<T> matrix_to_euler(const Mat3<T>& M, const EulerSequence& seq, bool passive = false,
                               bool* gimbal_lock = nullptr,
                               typename Mat3<T>::Scalar atol = gimbal_atol<T>) noexcept {
  T d;
  const Vec3<T> a = detail::extract_euler(M, seq, passive, d);
  if (gimbal_lock) *gimbal_lock = d <= atol;
  return a;
}

/// Distance (radians) of the middle Euler angle of M from its singular value
/// (pi/2 - |t2| for Tait-Bryan, min(t2, pi - t2) for proper Euler sequences).
template <class T>
inline T gimbal_distance(const Mat3<T>& M, const EulerSequence& seq,
                         bool passive = false) noexcept {
  T d;
  detail::extract_euler(M, seq, passive, d);
  return d;
}

/// True when the middle Euler angle of M is within atol of its singular value.
template <class T>
inline bool is_gimbal_lock(const Mat3<T>& M, const EulerSequence& seq, bool passive = false,
                           typename Mat3<T>::Scalar atol = gimbal_atol<T>) noexcept {
  return gimbal_distance(M, seq, passive) <= atol;
}

namespace detail {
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

/// euler_to_quat from c[k] = cos(angles[k] / 2), s[k] = sin(angles[k] / 2)
/// (half angles, in the order given; angles[k] / 2 computed as 0.5 * angles[k]).
template <class T>
inline Quat<T> euler_to_quat_cs(const T* c, const T* s, const EulerSequence& seq,
                                bool passive) noexcept {
  const AngleForm af = angle_form(seq);
  const Relabel& r = af.r;
  const T sg = T(r.s);
  const T c1 = c[af.k1], s1 = sg * s[af.k1];
  const T c2 = c[1], s2 = sg * s[1];
  const T c3 = c[af.k3], s3 = sg * s[af.k3];
  T w, v[3];
  euler_quat_parts(r.proper, c1, s1, c2, s2, c3, s3, w, v);
  T q[3];
  const T sv = passive ? -sg : sg;  // passive: conjugate
  for (int n = 0; n < 3; ++n) q[r.p[n]] = sv * v[n];
  return quat_canonical(Quat<T>(w, q[0], q[1], q[2]));
}
}  // namespace detail

/// Unit quaternion (canonical sign) of Euler angles in sequence `seq`.
///
/// The Hamilton product of the elementary quaternions
/// q_a(t) = (cos t/2, sin t/2 e_a) in the order of the matrices (intrinsic
/// q_a1 q_a2 q_a3, extrinsic q_a3 q_a2 q_a1), conjugated when passive; in
/// closed form through the relabelling of the file comment, under which a
/// quaternion (w, v) of A becomes (w, s P v).
template <class T>
inline Quat<T> euler_to_quat(const Vec3<T>& angles, const EulerSequence& seq,
                             bool passive = false) noexcept {
  T c[3], s[3];
  for (int k = 0; k < 3; ++k) detail::sincos(T(0.5) * angles[k], s[k], c[k]);
  return detail::euler_to_quat_cs(c, s, seq, passive);
}

/// Euler angles of a quaternion (any q != 0; non-unit q are the rotation of
/// q / |q|), as matrix_to_euler(quat_to_matrix(q), ...).
/// Precondition: q != 0.
template <class T>
inline Vec3<T> quat_to_euler(const Quat<T>& q, const EulerSequence& seq, bool passive = false,
                             bool* gimbal_lock = nullptr,
                             typename Mat3<T>::Scalar atol = gimbal_atol<T>) noexcept {
  return matrix_to_euler(quat_to_matrix(q), seq, passive, gimbal_lock, atol);
}

// --------------------------------------------------------------------------
// Omega-phi-kappa

/// Object-to-image matrix of [omega, phi, kappa]:
/// M = M_z(kappa) M_y(phi) M_x(omega) with passive elementary matrices, i.e.
///   [ cp ck   co sk + so sp ck   so sk - co sp ck ]
///   [-cp sk   co ck - so sp sk   so ck + co sp sk ]
///   [ sp     -so cp              co cp            ]
/// (Wolf, Elements of Photogrammetry: m31 = sin phi, m32 = -sin omega cos phi,
/// m33 = cos omega cos phi, m11 = cos phi cos kappa, m21 = -cos phi sin kappa).
/// Equal to euler_to_matrix(opk, "XYZ", passive = true).
template <class T>
inline Mat3<T> opk_to_matrix(const Vec3<T>& opk) noexcept {
  return euler_to_matrix(opk, opk_sequence, true);
}

/// [omega, phi, kappa] of an object-to-image matrix: atan2 for all three,
/// phi = atan2(m31, hypot(m11, m21)) in [-pi/2, pi/2], kappa = atan2(-m21, m11)
/// and omega in (-pi, pi] (so no quadrant is lost); omega is taken as
/// (omega + kappa) - kappa, which equals atan2(-m32, m33) away from phi = +-90
/// degrees and stays accurate near it (see detail::extract_euler). At
/// phi = +-90 degrees to working precision, kappa = 0.
template <class T>
inline Vec3<T> matrix_to_opk(const Mat3<T>& M, bool* gimbal_lock = nullptr,
                             typename Mat3<T>::Scalar atol = gimbal_atol<T>) noexcept {
  return matrix_to_euler(M, opk_sequence, true, gimbal_lock, atol);
}

/// Quaternion of [omega, phi, kappa] (of the matrix opk_to_matrix(opk)).
template <class T>
inline Quat<T> opk_to_quat(const Vec3<T>& opk) noexcept {
  return euler_to_quat(opk, opk_sequence, true);
}

/// [omega, phi, kappa] of a quaternion (of its matrix). Precondition: q != 0.
template <class T>
inline Vec3<T> quat_to_opk(const Quat<T>& q, bool* gimbal_lock = nullptr,
                           typename Mat3<T>::Scalar atol = gimbal_atol<T>) noexcept {
  return quat_to_euler(q, opk_sequence, true, gimbal_lock, atol);
}

}  // namespace eigrot

// --------------------------------------------------------------------------
// Batch kernels (conventions of batch.hpp: n elements back to back in C
// order, angles as 3 scalars, matrices 9 (row-major), quaternions 4
// [w, x, y, z]; outputs dense; in-place safe; never throw or allocate).
// Conversions to angles also count, in `gimbal`, the elements whose middle
// angle is within `atol` of its singular value (NaN elements are not counted).
// Both directions are blocked (batch.hpp's file comment): angles to matrices
// and quaternions around one vectorised sincos per block, matrices and
// quaternions to angles around the block atan2 of eigrot/detail/atan2.hpp
// (euler_detail::extract_block), with the rotation test of the matrices done
// a block at a time too, on the relabelled entries (detail::load_checked_block).

namespace eigrot::batch {

namespace euler_detail {
/// Blocked Euler conversions (see batch.hpp's file comment): load a block of
/// kBlock elements' angles (times `scale`: 1, or 0.5 for the half angles of
/// a quaternion) as three arrays, one vectorised sincos over the block's
/// 3 kBlock angles, then f(cnt, c, s) with c[k * kBlock + j] = cos of angle
/// k of element j (s: sin), which computes and stores the block. The block's
/// angles are all loaded before f stores anything (in-place safety).
template <class T, class F>
inline void for_each_sincos_block(const T* angles, index_t n, T scale, F&& f) noexcept {
  constexpr index_t B = detail::kBlock;
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T a[3 * B], s[3 * B], c[3 * B];
    const T* in = angles + 3 * i0;
    detail::prefetch_ahead<3>(in);
    for (index_t j = 0; j < cnt; ++j)
      for (index_t k = 0; k < 3; ++k) a[k * B + j] = scale * in[3 * j + k];
    if (cnt < B) {  // the last block: pad it
      for (index_t j = cnt; j < B; ++j)
        for (index_t k = 0; k < 3; ++k) a[k * B + j] = T(0);
    }
    eigrot::detail::sincos(a, s, c);
    f(i0, cnt, c, s);
  }
}
}  // namespace euler_detail

/// Per element exactly eigrot::euler_to_matrix (the same closed form and
/// sincos), a block at a time: the entries of the relabelled matrix A in one
/// vectorised loop, then stored through the relabelling's index table.
template <class T>
void euler_to_matrix(const T* angles, T* out, index_t n, EulerSequence seq,
                     bool passive) noexcept {
  constexpr index_t B = detail::kBlock;
  const eigrot::detail::AngleForm f = eigrot::detail::angle_form(seq);
  const T sg = T(f.r.s);
  // A(row, col) is M(p[row], p[col]) (passive: M(p[col], p[row])).
  int dst[9];
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col)
      dst[3 * row + col] = passive ? 3 * f.r.p[col] + f.r.p[row] : 3 * f.r.p[row] + f.r.p[col];
  detail::BlockWriter<T> wr(out, 9 * n);
  euler_detail::for_each_sincos_block(angles, n, T(1), [&](index_t i0, index_t cnt, const T* c,
                                                           const T* s) {
    const T *c1 = c + f.k1 * B, *s1 = s + f.k1 * B, *c2 = c + B, *s2 = s + B;
    const T *c3 = c + f.k3 * B, *s3 = s + f.k3 * B;
    T a[9][B];
    if (f.r.proper) {
      for (index_t j = 0; j < B; ++j) {
        T e[9];
        eigrot::detail::xyx_entries(c1[j], sg * s1[j], c2[j], sg * s2[j], c3[j], sg * s3[j], e);
        for (int k = 0; k < 9; ++k) a[k][j] = e[k];
      }
    } else {
      for (index_t j = 0; j < B; ++j) {
        T e[9];
        eigrot::detail::xyz_entries(c1[j], sg * s1[j], c2[j], sg * s2[j], c3[j], sg * s3[j], e);
        for (int k = 0; k < 9; ++k) a[k][j] = e[k];
      }
    }
    const T* src[9];
    for (int k = 0; k < 9; ++k) src[dst[k]] = a[k];
    wr.template write<9>(i0, cnt, [&](T* o) {
      for (index_t j = 0; j < cnt; ++j)
        for (int k = 0; k < 9; ++k) o[9 * j + k] = src[k][j];
    });
  });
}

/// Per element exactly eigrot::euler_to_quat, a block at a time.
template <class T>
void euler_to_quat(const T* angles, T* out, index_t n, EulerSequence seq, bool passive) noexcept {
  constexpr index_t B = detail::kBlock;
  const eigrot::detail::AngleForm f = eigrot::detail::angle_form(seq);
  const T sg = T(f.r.s);
  const T sv = passive ? -sg : sg;  // passive: the conjugate
  detail::BlockWriter<T> wr(out, 4 * n);
  euler_detail::for_each_sincos_block(angles, n, T(0.5), [&](index_t i0, index_t cnt, const T* c,
                                                             const T* s) {
    const T *c1 = c + f.k1 * B, *s1 = s + f.k1 * B, *c2 = c + B, *s2 = s + B;
    const T *c3 = c + f.k3 * B, *s3 = s + f.k3 * B;
    T o[4][B], v[3][B];
    const bool proper = f.r.proper;
    for (index_t j = 0; j < B; ++j) {
      T w, u[3];
      eigrot::detail::euler_quat_parts(proper, c1[j], sg * s1[j], c2[j], sg * s2[j], c3[j],
                                       sg * s3[j], w, u);
      o[0][j] = w;
      for (int k = 0; k < 3; ++k) v[k][j] = sv * u[k];
    }
    for (int k = 0; k < 3; ++k)
      for (index_t j = 0; j < B; ++j) o[1 + f.r.p[k]][j] = v[k][j];
    detail::canonical_block(o[0], o[1], o[2], o[3]);
    wr.write(i0, cnt, o);
  });
}

namespace euler_detail {
/// extract_euler for a block of cnt <= kBlock matrices: A[k][j] is entry k of
/// the relabelled matrix A of element j (the plan's index table applied, as
/// detail::load_checked_block does with it; the rest of the block padded)
/// and m the row-major matrices themselves. One vectorised pass of
/// euler_args, the block atan2 (middle angle and distance as pairs, then the
/// direct and the other outer angles), one pass of euler_finish; then
/// extract_euler_fallback for the elements euler_args flagged, unless use[j]
/// is false (their outputs are not used). Angles go to ang[k][j], the
/// distance to dist[j]; without Angles only the distance is computed. The
/// same steps as eigrot::detail::extract_euler, so the same results bit for
/// bit.
template <bool Proper, bool ZeroFirst, bool Angles, class T>
inline void extract_block(const eigrot::detail::EulerPlan& pl, const EulerSequence& seq,
                          bool passive, const T (&A)[9][detail::kBlock], const T* m,
                          index_t cnt, const bool* use, T (&ang)[3][detail::kBlock],
                          T (&dist)[detail::kBlock]) noexcept {
  constexpr index_t B = detail::kBlock;
  const T sg = T(pl.s);
  T my[B], mx[B], dy[B], dx[B], oy[B], ox[B], slow[B];
  for (index_t j = 0; j < B; ++j)
    slow[j] = eigrot::detail::euler_args<Proper, ZeroFirst>(
        A[0][j], A[1][j], A[2][j], A[3][j], A[4][j], A[5][j], A[6][j], A[7][j], A[8][j], sg,
        my[j], mx[j], dy[j], dx[j], oy[j], ox[j]);
  T mid[B];
  eigrot::detail::atan2_pair<!Proper>(my, mx, mid, dist);
  if constexpr (Angles) {
    T direct[B], other[B];
    eigrot::detail::atan2(dy, dx, direct);
    eigrot::detail::atan2(oy, ox, other);
    for (index_t j = 0; j < B; ++j)
      eigrot::detail::euler_finish(sg, other[j], mid[j], direct[j], ang[0][j], ang[1][j],
                                   ang[2][j]);
  }
  if (eigrot::detail::any_flag(slow)) {
    for (index_t j = 0; j < cnt; ++j)
      if (slow[j] != T(0) && use[j]) {
        const Vec3<T> v =
            eigrot::detail::extract_euler_fallback(load_mat(m + 9 * j), seq, passive, dist[j]);
        for (int k = 0; k < 3; ++k) ang[k][j] = v[k];
      }
  }
}

template <bool Angles, class T>
inline void extract_block(const eigrot::detail::EulerPlan& pl, const EulerSequence& seq,
                          bool passive, const T (&A)[9][detail::kBlock], const T* m,
                          index_t cnt, const bool* use, T (&ang)[3][detail::kBlock],
                          T (&dist)[detail::kBlock]) noexcept {
  if (cnt < detail::kBlock / 2) {
    // A short batch (or tail): the single-rotation function (the same results)
    // costs less than a whole padded block.
    for (index_t j = 0; j < cnt; ++j)
      if (use[j]) {
        const Vec3<T> v = eigrot::detail::extract_euler(load_mat(m + 9 * j), seq, passive, dist[j]);
        for (int k = 0; k < 3; ++k) ang[k][j] = v[k];
      }
    return;
  }
  if (!pl.proper) {
    if (pl.zero_first)
      extract_block<false, true, Angles>(pl, seq, passive, A, m, cnt, use, ang, dist);
    else
      extract_block<false, false, Angles>(pl, seq, passive, A, m, cnt, use, ang, dist);
  } else {
    if (pl.zero_first)
      extract_block<true, true, Angles>(pl, seq, passive, A, m, cnt, use, ang, dist);
    else
      extract_block<true, false, Angles>(pl, seq, passive, A, m, cnt, use, ang, dist);
  }
}

/// What extract_block needs of a block of cnt <= kBlock row-major matrices
/// at m: the relabelled entries (the plan's index table pl.idx) by
/// detail::load_checked_block and accept[j] = !check ||
/// acceptable_rotation(M_j); for a short block, which extract_block does
/// element by element, only accept, element by element too.
template <class T>
inline void load_block(const T* m, index_t cnt, bool check, const eigrot::detail::EulerPlan& pl,
                       T (&a)[9][detail::kBlock], bool (&accept)[detail::kBlock]) noexcept {
  if (cnt < detail::kBlock / 2) {
    for (index_t j = 0; j < cnt; ++j) accept[j] = !check || acceptable_rotation(load_mat(m + 9 * j));
    return;
  }
  detail::load_checked_block(m, cnt, check, a, accept, [&pl](int k) { return pl.idx[k]; });
}

/// Store a block's angles: elements with use[j] false get NaN and are
/// counted in st, the others are stored and, within atol of gimbal lock,
/// counted in gimbal.
template <class T>
inline void store_block(const T (&ang)[3][detail::kBlock], const T (&dist)[detail::kBlock],
                        const bool* use, index_t i0, index_t cnt, T atol, T* out,
                        BatchStatus& st, BatchStatus& gimbal) noexcept {
  bool all_used = true, any_lock = false;
  for (index_t j = 0; j < cnt; ++j) {
    all_used &= use[j];
    any_lock |= dist[j] <= atol;
  }
  if (all_used && !any_lock) {  // the common case, without a branch per element
    detail::store_aos(out + 3 * i0, cnt, ang);
    return;
  }
  for (index_t j = 0; j < cnt; ++j) {
    const index_t i = i0 + j;
    if (!use[j]) {
      st.flag(i);
      detail::store_nan(out + 3 * i, 3);
      continue;
    }
    for (int k = 0; k < 3; ++k) out[3 * i + k] = ang[k][j];
    if (dist[j] <= atol) gimbal.flag(i);
  }
}
}  // namespace euler_detail

/// `check`: count (and set to NaN) matrices that are clearly no rotation
/// (eigrot::acceptable_rotation, by detail::load_checked_block); returned.
/// Gimbal-lock elements: `gimbal`. Blocked (euler_detail::extract_block).
template <class T>
BatchStatus matrix_to_euler(const T* m, T* out, index_t n, EulerSequence seq, bool passive,
                            bool check, T atol, BatchStatus& gimbal) noexcept {
  BatchStatus st;
  constexpr index_t B = detail::kBlock;
  const eigrot::detail::EulerPlan pl = eigrot::detail::euler_plan(seq, passive);
  bool accept[B];
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T a[9][B];
    euler_detail::load_block(m + 9 * i0, cnt, check, pl, a, accept);
    T ang[3][B], dist[B];
    euler_detail::extract_block<true>(pl, seq, passive, a, m + 9 * i0, cnt, accept, ang, dist);
    euler_detail::store_block(ang, dist, accept, i0, cnt, atol, out, st, gimbal);
  }
  return st;
}

/// Zero quaternions get NaN and are counted in the returned status. Each
/// block's matrices are computed in one vectorised pass of
/// quat_to_matrix_entries (the arithmetic of eigrot::quat_to_matrix); the
/// quaternions that need rescaling (|q|^2 outside [sq_low, sq_high]: 1e300,
/// 1e-300, zero, inf, NaN) are redone from load_quat_scaled. Then
/// euler_detail::extract_block, on the entries relabelled by the plan.
template <class T>
BatchStatus quat_to_euler(const T* q, T* out, index_t n, EulerSequence seq, bool passive, T atol,
                          BatchStatus& gimbal) noexcept {
  BatchStatus st;
  constexpr index_t B = detail::kBlock;
  const eigrot::detail::EulerPlan pl = eigrot::detail::euler_plan(seq, passive);
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T qw[B], qx[B], qy[B], qz[B];
    detail::load_quat_block(q + 4 * i0, cnt, qw, qx, qy, qz);
    T e[9][B], slow[B];
    for (index_t j = 0; j < B; ++j) {
      T ej[9];
      const T n2 = eigrot::detail::quat_to_matrix_entries(qw[j], qx[j], qy[j], qz[j], ej);
      slow[j] = ((n2 >= detail::sq_low<T>) & (n2 <= detail::sq_high<T>)) ? T(0) : T(1);
      for (int k = 0; k < 9; ++k) e[k][j] = ej[k];
    }
    bool nonzero[B];
    for (index_t j = 0; j < B; ++j) nonzero[j] = true;
    if (eigrot::detail::any_flag(slow)) {
      for (index_t j = 0; j < cnt; ++j) {
        if (slow[j] == T(0)) continue;
        // 1e300 and 1e-300 quaternions are rescaled (the rotation is unchanged)
        const Quat<T> a = detail::load_quat_scaled(q + 4 * (i0 + j));
        nonzero[j] = quat_squared_norm(a) != T(0);
        const Mat3<T> mj = nonzero[j] ? eigrot::quat_to_matrix(a) : Mat3<T>::Identity().eval();
        for (int k = 0; k < 9; ++k) e[k][j] = mj(k / 3, k % 3);
      }
    }
    T mats[9 * B];  // row-major, for extract_block's element-by-element paths
    for (index_t j = 0; j < cnt; ++j)
      for (int k = 0; k < 9; ++k) mats[9 * j + k] = e[k][j];
    T a[9][B];
    for (int k = 0; k < 9; ++k)
      for (index_t j = 0; j < B; ++j) a[k][j] = e[pl.idx[k]][j];
    T ang[3][B], dist[B];
    euler_detail::extract_block<true>(pl, seq, passive, a, mats, cnt, nonzero, ang, dist);
    euler_detail::store_block(ang, dist, nonzero, i0, cnt, atol, out, st, gimbal);
  }
  return st;
}

/// Blocked like matrix_to_euler, the distance only.
template <class T>
void is_gimbal_lock(const T* m, bool* out, index_t n, EulerSequence seq, bool passive,
                    T atol) noexcept {
  constexpr index_t B = detail::kBlock;
  const eigrot::detail::EulerPlan pl = eigrot::detail::euler_plan(seq, passive);
  bool use[B];
  for (index_t i0 = 0; i0 < n; i0 += B) {
    const index_t cnt = std::min(B, n - i0);
    T a[9][B];
    euler_detail::load_block(m + 9 * i0, cnt, false, pl, a, use);  // (use: all true)
    T ang[3][B], dist[B];
    euler_detail::extract_block<false>(pl, seq, passive, a, m + 9 * i0, cnt, use, ang, dist);
    for (index_t j = 0; j < cnt; ++j) out[i0 + j] = dist[j] <= atol;
  }
}

template <class T>
void opk_to_matrix(const T* opk, T* out, index_t n) noexcept {
  euler_to_matrix(opk, out, n, opk_sequence, true);
}

template <class T>
void opk_to_quat(const T* opk, T* out, index_t n) noexcept {
  euler_to_quat(opk, out, n, opk_sequence, true);
}

template <class T>
BatchStatus matrix_to_opk(const T* m, T* out, index_t n, bool check, T atol,
                          BatchStatus& gimbal) noexcept {
  return matrix_to_euler(m, out, n, opk_sequence, true, check, atol, gimbal);
}

template <class T>
BatchStatus quat_to_opk(const T* q, T* out, index_t n, T atol, BatchStatus& gimbal) noexcept {
  return quat_to_euler(q, out, n, opk_sequence, true, atol, gimbal);
}

}  // namespace eigrot::batch
