// eigrot/statistics.hpp - rotation statistics: the chordal L2 mean of
// quaternions (Markley's eigenvector method), the optimal alignment of two
// sets of vectors (Wahba's problem, scipy's `Rotation.align_vectors`) and
// uniform random rotations (Shoemake).
//
// Both reductions are split into an accumulate step and a finish step. The
// accumulate step only adds up sums (in double, for float input too), so the
// sums of two disjoint sets are the sums of their union: partial sums from
// chunks or threads combine by addition (QuatMeanSums::add, AlignSums::add,
// or adding the packed arrays element by element), and the finish step
// turns the total into the result. The packed layouts (kQuatMeanSums,
// kAlignSums entries) are what the batch kernels and the Python helpers
// exchange.
#pragma once

// Marks the single-rotation API (tests/cpp/CMakeLists.txt: no header of
// eigrot/detail/ may pull it in).
#define EIGROT_SINGLE_LAYER 1

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "quaternion.hpp"
#include "types.hpp"

namespace eigrot {

namespace detail {
/// v * 2^-e with e chosen so that |v|^2 is a normal, finite number when v is
/// finite and non-zero (1e-300 and 1e300 included): the exponent of its
/// largest |component|, or 0 when |v|^2 is already safe (and for 0, inf, NaN).
/// Scaling by a power of two is exact and keeps the direction.
template <class V>
inline void rescale_for_norm(V& v) noexcept {
  using T = typename V::Scalar;
  const T n2 = v.squaredNorm();
  constexpr T lo = std::is_same_v<T, float> ? T(0x1p-60f) : T(0x1p-500);
  constexpr T hi = std::is_same_v<T, float> ? T(0x1p60f) : T(0x1p500);
  if (n2 >= lo && n2 <= hi) return;
  const T m = v.cwiseAbs().maxCoeff();
  if (!(m > T(0)) || !(m <= std::numeric_limits<T>::max())) return;
  const int e = std::ilogb(m);
  for (Eigen::Index k = 0; k < v.size(); ++k) v[k] = std::scalbn(v[k], -e);
}
}  // namespace detail

// ---------------------------------------------------------------------------
// Mean of rotations

/// Number of packed sums of the quaternion mean (QuatMeanSums::data):
/// [0..9] the upper triangle of K = sum_i w_i q_i q_i^T / |q_i|^2, row by
/// row over (w, x, y, z): Kww Kwx Kwy Kwz Kxx Kxy Kxz Kyy Kyz Kzz;
/// [10] the number of negative weights (a caller's error to report).
/// The trace of K (entries 0, 4, 7, 9) is the sum of the weights.
inline constexpr int kQuatMeanSums = 11;

/// The additive sums of Markley's quaternion mean.
struct QuatMeanSums {
  double s[kQuatMeanSums] = {};

  /// Add the rotation q (any non-zero quaternion: it counts as q / |q|, so
  /// that only the weight decides its influence, as in scipy) with weight w.
  /// Returns false (and adds nothing) for a zero quaternion. NaN in q or w
  /// makes the sums NaN; a negative w is counted in s[10] and added anyway.
  template <class T>
  bool add(const Quat<T>& q, T w = T(1)) noexcept {
    Eigen::Matrix<T, 4, 1> v(q.w(), q.x(), q.y(), q.z());
    detail::rescale_for_norm(v);
    const double a = double(v[0]), b = double(v[1]), c = double(v[2]), d = double(v[3]);
    const double n2 = a * a + b * b + c * c + d * d;
    if (n2 == 0.0) return false;
    const double f = double(w) / n2;
    s[0] += f * a * a, s[1] += f * a * b, s[2] += f * a * c, s[3] += f * a * d;
    s[4] += f * b * b, s[5] += f * b * c, s[6] += f * b * d;
    s[7] += f * c * c, s[8] += f * c * d;
    s[9] += f * d * d;
    s[10] += w < T(0) ? 1.0 : 0.0;
    return true;
  }
  /// Add the sums of another (disjoint) set.
  void add(const QuatMeanSums& o) noexcept {
    for (int k = 0; k < kQuatMeanSums; ++k) s[k] += o.s[k];
  }
  /// The total weight (trace of K).
  double weight() const noexcept { return s[0] + s[4] + s[7] + s[9]; }
};

/// Whether packed mean sums p (see kQuatMeanSums) have a mean: no negative
/// weight and a non-zero total weight (all-zero weights leave the mean
/// undefined). NaN sums pass (their mean is NaN). The one test of the
/// callers' fast paths; the errors themselves are the callers' to raise.
inline bool quat_mean_sums_ok(const double* p) noexcept {
  return !(p[10] > 0.0) && (p[0] + p[4] + p[7] + p[9]) != 0.0;
}

/// Markley's mean from packed sums p[0..9] (see kQuatMeanSums): the unit
/// eigenvector of the largest eigenvalue of K, canonical sign.
///
/// It minimises sum_i w_i |R(q_i) - R(q)|_F^2, the chordal L2 mean of the
/// rotations (F. L. Markley, Y. Cheng, J. L. Crassidis, Y. Oshman,
/// "Averaging quaternions", J. Guidance, Control, and Dynamics 30(4), 2007;
/// R. Hartley et al., "Rotation averaging", IJCV 103, 2013), and does not
/// depend on the signs of the q_i (q q^T = (-q)(-q)^T). When the largest
/// eigenvalue is repeated (e.g. two rotations half a turn apart with equal
/// weights) the mean is not unique and one of the minimisers is returned.
/// NaN when K is not finite or its trace (the total weight) is not > 0.
template <class T>
inline Quat<T> quat_mean_from_sums(const double* p) noexcept {
  Eigen::Matrix4d K;
  K << p[0], p[1], p[2], p[3],  //
      p[1], p[4], p[5], p[6],   //
      p[2], p[5], p[7], p[8],   //
      p[3], p[6], p[8], p[9];
  const double tr = p[0] + p[4] + p[7] + p[9];
  if (!K.allFinite() || !(tr > 0.0)) return Quat<T>(nan_v<T>, nan_v<T>, nan_v<T>, nan_v<T>);
  // Scale to trace 1 (the eigenvectors do not change; Eigen's solver
  // prefers well-scaled input, and huge or tiny weights then work alike).
  K /= tr;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(K);
  const Eigen::Vector4d v = es.eigenvectors().col(3);  // eigenvalues ascend
  const double n = v.norm();
  return quat_canonical(
      Quat<T>(T(v[0] / n), T(v[1] / n), T(v[2] / n), T(v[3] / n)));
}
template <class T>
inline Quat<T> quat_mean_from_sums(const QuatMeanSums& s) noexcept {
  return quat_mean_from_sums<T>(s.s);
}

/// Weighted chordal L2 mean of n rotations (w == nullptr: equal weights).
/// NaN when a quaternion is zero, a weight negative, or all weights zero.
template <class T>
inline Quat<T> quat_mean(const Quat<T>* q, const T* w, index_t n) noexcept {
  QuatMeanSums s;
  for (index_t i = 0; i < n; ++i)
    if (!s.add(q[i], w ? w[i] : T(1))) return Quat<T>(nan_v<T>, nan_v<T>, nan_v<T>, nan_v<T>);
  if (s.s[10] > 0.0) return Quat<T>(nan_v<T>, nan_v<T>, nan_v<T>, nan_v<T>);
  return quat_mean_from_sums<T>(s);
}

// ---------------------------------------------------------------------------
// Alignment of vector sets (Wahba's problem)

/// Number of packed sums of align_vectors (AlignSums::s):
///   [0..8]   B = sum w_i a_i b_i^T over the pairs with finite weight, row-major
///   [9]      sum w_i (|a_i|^2 + |b_i|^2) over the same pairs
///   [10]     sum of the finite weights
///   [11]     number of pairs N
///   [12]     number of infinite weights
///   [13]     number of negative weights (a caller's error to report)
///   [14..16] sum of a_i over the pairs with infinite weight
///   [17..19] sum of b_i over the pairs with infinite weight
///   [20..22] sum of a_i over all pairs
///   [23..25] sum of b_i over all pairs
/// All of them add up over disjoint sets. With exactly one infinite weight,
/// [14..19] are that pair; with N = 1, [20..25] are the only pair.
inline constexpr int kAlignSums = 26;

/// The additive sums of align_vectors.
struct AlignSums {
  double s[kAlignSums] = {};

  /// Add the pair (a_i, b_i) with weight w (finite >= 0, or +inf: this pair
  /// is aligned exactly and the others as well as possible).
  template <class T>
  void add(const Vec3<T>& a, const Vec3<T>& b, T w = T(1)) noexcept {
    const bool inf = w == std::numeric_limits<T>::infinity();
    const double wf = inf ? 0.0 : double(w);
    const double a0 = double(a[0]), a1 = double(a[1]), a2 = double(a[2]);
    const double b0 = double(b[0]), b1 = double(b[1]), b2 = double(b[2]);
    const double wa0 = wf * a0, wa1 = wf * a1, wa2 = wf * a2;
    s[0] += wa0 * b0, s[1] += wa0 * b1, s[2] += wa0 * b2;
    s[3] += wa1 * b0, s[4] += wa1 * b1, s[5] += wa1 * b2;
    s[6] += wa2 * b0, s[7] += wa2 * b1, s[8] += wa2 * b2;
    s[9] += wf * ((a0 * a0 + a1 * a1 + a2 * a2) + (b0 * b0 + b1 * b1 + b2 * b2));
    s[10] += wf;
    s[11] += 1.0;
    s[12] += inf ? 1.0 : 0.0;
    s[13] += w < T(0) ? 1.0 : 0.0;
    if (inf) s[14] += a0, s[15] += a1, s[16] += a2, s[17] += b0, s[18] += b1, s[19] += b2;
    s[20] += a0, s[21] += a1, s[22] += a2, s[23] += b0, s[24] += b1, s[25] += b2;
  }
  void add(const AlignSums& o) noexcept {
    for (int k = 0; k < kAlignSums; ++k) s[k] += o.s[k];
  }
};

/// What align_vectors_from_sums found (the batch kernels and Python report it).
enum class AlignStatus : int {
  ok = 0,
  negative_weight,   ///< some weight < 0
  several_infinite,  ///< more than one infinite weight
  zero_primary,      ///< the infinitely weighted (or only) pair has a zero vector
};

/// The caller's error that packed align_vectors sums p (see kAlignSums)
/// report, if any: negative weights, more than one infinite weight, a zero
/// vector in the primary pair (the one of infinite weight, or the only
/// pair; reported even where other sums are not finite, which
/// align_vectors_from_sums would give NaN for). Non-finite sums are no error
/// otherwise. The one test of the callers' fast paths (eigrot.align_vectors
/// raises these errors before the finish).
inline AlignStatus align_sums_status(const double* p) noexcept {
  if (p[13] > 0.0) return AlignStatus::negative_weight;
  if (p[12] > 1.0) return AlignStatus::several_infinite;
  if (p[12] == 1.0 || p[11] == 1.0) {
    const int o = p[12] == 1.0 ? 14 : 20;
    if ((p[o] == 0.0 && p[o + 1] == 0.0 && p[o + 2] == 0.0) ||
        (p[o + 3] == 0.0 && p[o + 4] == 0.0 && p[o + 5] == 0.0))
      return AlignStatus::zero_primary;
  }
  return AlignStatus::ok;
}

/// The result of align_vectors: quat_rotate(q, b_i) best matches a_i.
template <class T>
struct AlignResult {
  Quat<T> q;
  /// sqrt(sum_i w_i |a_i - R b_i|^2) (pairs of infinite weight excluded),
  /// from the sums: sqrt(max(0, sum w (|a|^2 + |b|^2) - 2 tr(R^T B))). It
  /// cancels: for vectors that align exactly it is ~sqrt(rounding) rather
  /// than 0; align_vectors_rssd computes it from the vectors instead.
  T rssd;
  /// scipy's sensitivity matrix (NaN for N = 1 or an infinite weight, where
  /// it has no meaning).
  Mat3<T> sensitivity;
  AlignStatus status;
};

namespace detail {
/// Shortest rotation taking the direction of b to that of a (unit a, b):
/// angle atan2(|b x a|, a . b) about b x a. For exactly anti-parallel
/// vectors (b x a == 0, a . b < 0) the axis is e_i x a with i the index of
/// the smallest |a_i|: a deterministic perpendicular, the same as scipy's.
inline Eigen::Quaterniond shortest_arc(const Eigen::Vector3d& a, const Eigen::Vector3d& b) noexcept {
  const Eigen::Vector3d c = b.cross(a);
  const double cn = c.norm();
  const double d = a.dot(b);
  if (cn == 0.0) {
    if (d >= 0.0) return Eigen::Quaterniond(1.0, 0.0, 0.0, 0.0);
    int i = 0;
    a.cwiseAbs().minCoeff(&i);
    const Eigen::Vector3d r = Eigen::Vector3d::Unit(i).cross(a).normalized();
    return Eigen::Quaterniond(0.0, r[0], r[1], r[2]);
  }
  const double th = std::atan2(cn, d);
  const double s = std::sin(th / 2) / cn;
  return Eigen::Quaterniond(std::cos(th / 2), s * c[0], s * c[1], s * c[2]);
}

template <class T>
inline Quat<T> quat_of(const Eigen::Quaterniond& q) noexcept {
  const Eigen::Quaterniond n = q.normalized();
  return quat_canonical(Quat<T>(T(n.w()), T(n.x()), T(n.y()), T(n.z())));
}
}  // namespace detail

/// align_vectors from packed sums (see kAlignSums), scipy's algorithm:
///
/// * Without an infinite weight and with N > 1: Kabsch / Markley's SVD
///   solution of Wahba's problem, min_R sum_i w_i |a_i - R b_i|^2: with
///   B = U S V^T, R = U diag(1, 1, d) V^T, d = sign(det(U V^T)); the
///   sensitivity matrix mean(w) / zeta (kappa I + B B^T) with
///   zeta = (s1 + s2)(s2 + s3)(s3 + s1), kappa = s1 s2 + s2 s3 + s3 s1
///   (s3 negated when d < 0; F. L. Markley, "Attitude determination using
///   vector observations: a fast optimal matrix algorithm", J. Astronautical
///   Sciences 41(2), 1993).
/// * N = 1: the shortest rotation taking b to a (detail::shortest_arc).
/// * One infinite weight: the shortest rotation aligning that pair, then the
///   rotation about a_pri (unit) by phi = atan2(p . v, tr(C) - p^T C p),
///   v = (C21 - C12, C02 - C20, C10 - C01), C = B R_pri^T, that best aligns
///   the others (the "align-constrain" solution; scipy's `_align_vectors_fixed`
///   written in terms of B, so that it needs only the sums).
/// The lengths of the vectors act as weights (scipy's loss); a zero vector
/// of a finite-weight pair contributes nothing. Non-finite sums give NaN.
template <class T>
inline AlignResult<T> align_vectors_from_sums(const double* p) noexcept {
  AlignResult<T> r;
  r.q = Quat<T>(nan_v<T>, nan_v<T>, nan_v<T>, nan_v<T>);
  r.rssd = nan_v<T>;
  r.sensitivity.setConstant(nan_v<T>);
  r.status = align_sums_status(p);
  // (a zero primary vector is reported below, after the test of finite sums)
  if (r.status == AlignStatus::negative_weight || r.status == AlignStatus::several_infinite)
    return r;
  r.status = AlignStatus::ok;
  Eigen::Matrix3d B;
  B << p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8];
  bool finite = B.allFinite() && std::isfinite(p[9]) && std::isfinite(p[10]);
  for (int k = 14; k < kAlignSums; ++k) finite = finite && std::isfinite(p[k]);
  if (!finite) return r;
  const double ssq = p[9];
  const double n = p[11];
  Eigen::Matrix3d R;
  if (p[12] == 1.0 || n == 1.0) {
    const int o = p[12] == 1.0 ? 14 : 20;
    Eigen::Vector3d ap(p[o], p[o + 1], p[o + 2]), bp(p[o + 3], p[o + 4], p[o + 5]);
    detail::rescale_for_norm(ap);
    detail::rescale_for_norm(bp);
    if (ap.squaredNorm() == 0.0 || bp.squaredNorm() == 0.0) {
      r.status = AlignStatus::zero_primary;
      return r;
    }
    ap.normalize();
    bp.normalize();
    Eigen::Quaterniond q = detail::shortest_arc(ap, bp);
    if (n > 1.0) {
      const Eigen::Matrix3d C = B * q.toRotationMatrix().transpose();
      const Eigen::Vector3d v(C(2, 1) - C(1, 2), C(0, 2) - C(2, 0), C(1, 0) - C(0, 1));
      const double phi = std::atan2(ap.dot(v), C.trace() - ap.dot(C * ap));
      const Eigen::Quaterniond qs(Eigen::AngleAxisd(phi, ap));
      q = qs * q;
    }
    q.normalize();
    R = q.toRotationMatrix();
    r.q = detail::quat_of<T>(q);
  } else {
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(B, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d U = svd.matrixU();
    const Eigen::Matrix3d V = svd.matrixV();
    Eigen::Vector3d s = svd.singularValues();
    if ((U * V.transpose()).determinant() < 0.0) {
      U.col(2) = -U.col(2);
      s[2] = -s[2];
    }
    R = U * V.transpose();
    r.q = detail::quat_of<T>(matrix_to_quat(Eigen::Matrix3d(R)));  // in double, then rounded
    const double zeta = (s[0] + s[1]) * (s[1] + s[2]) * (s[2] + s[0]);
    const double kappa = s[0] * s[1] + s[1] * s[2] + s[2] * s[0];
    const Eigen::Matrix3d S =
        (p[10] / n) / zeta * (kappa * Eigen::Matrix3d::Identity() + B * B.transpose());
    r.sensitivity = S.cast<T>();
  }
  r.rssd = T(std::sqrt(std::max(0.0, ssq - 2.0 * (R.transpose() * B).trace())));
  return r;
}
template <class T>
inline AlignResult<T> align_vectors_from_sums(const AlignSums& s) noexcept {
  return align_vectors_from_sums<T>(s.s);
}

/// sqrt(sum_i w_i |a_i - R(q) b_i|^2) over the pairs of finite weight, from
/// the vectors (accurate also when the pairs align exactly; w == nullptr:
/// all weights 1).
template <class T>
inline T align_vectors_rssd(const Vec3<T>* a, const Vec3<T>* b, const T* w, index_t n,
                            const Quat<T>& q) noexcept {
  const Eigen::Matrix3d R = quat_to_matrix(q).template cast<double>();
  double sum = 0.0;
  for (index_t i = 0; i < n; ++i) {
    const double wi = w ? double(w[i]) : 1.0;
    if (wi == std::numeric_limits<double>::infinity()) continue;
    sum += wi * (a[i].template cast<double>() - R * b[i].template cast<double>()).squaredNorm();
  }
  return T(std::sqrt(sum));
}

/// Rotation that best aligns the vectors b_i to a_i (quat_rotate(q, b_i)
/// ~ a_i), weights w (nullptr: all 1), with rssd from the vectors.
/// See align_vectors_from_sums for the method and the special cases.
template <class T>
inline AlignResult<T> align_vectors(const Vec3<T>* a, const Vec3<T>* b, const T* w,
                                    index_t n) noexcept {
  AlignSums s;
  for (index_t i = 0; i < n; ++i) s.add(a[i], b[i], w ? w[i] : T(1));
  AlignResult<T> r = align_vectors_from_sums<T>(s);
  if (r.status == AlignStatus::ok && !std::isnan(r.rssd))
    r.rssd = align_vectors_rssd(a, b, w, n, r.q);
  return r;
}

// ---------------------------------------------------------------------------
// Random rotations

/// Uniformly distributed rotation from three independent uniform numbers in
/// [0, 1) (K. Shoemake, "Uniform random rotations", Graphics Gems III, 1992):
/// with r1 = sqrt(1 - u1), r2 = sqrt(u1), t1 = 2 pi u2, t2 = 2 pi u3,
/// q = [r1 sin t1, r1 cos t1, r2 sin t2, r2 cos t2] is uniform on the unit
/// 3-sphere, so its rotation is uniform (Haar) on SO(3). Canonical sign.
template <class T>
inline Quat<T> quat_from_uniforms(T u1, T u2, T u3) noexcept {
  const T r1 = std::sqrt(T(1) - u1), r2 = std::sqrt(u1);
  const T t1 = T(2) * pi_v<T> * u2, t2 = T(2) * pi_v<T> * u3;
  return quat_canonical(
      Quat<T>(r1 * std::sin(t1), r1 * std::cos(t1), r2 * std::sin(t2), r2 * std::cos(t2)));
}

}  // namespace eigrot
