// helpers.hpp - shared pieces of the C++ tests: tolerances, a seeded random
// generator, comparisons that treat q and -q as one rotation, and a small
// independent reference written from the definitions in design.md (never
// from the kernels): Hamilton products from the table ij = k, jk = i, ki = j,
// rotation as the literal product q (0, v) q^-1, elementary matrices as
// printed in design.md, axis-angle as M_u^T R_x(theta) M_u, Euler angles as
// products of elementary matrices (and of elementary quaternions).
#pragma once

#include <doctest/doctest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <random>
#include <type_traits>
#include <vector>

#include "eigrot/types.hpp"

namespace eigrot_test {

using eigrot::Mat3;
using eigrot::Quat;
using eigrot::Vec3;

/// Both scalar types every test runs in.
#define EIGROT_SCALARS float, double

/// A tolerance given for double and for float.
template <class T>
T by_type(double for_double, double for_float) {
  return T(std::is_same_v<T, double> ? for_double : for_float);
}

/// n values uniform in [lo, hi) (drawn in double, rounded to T), seeded.
template <class T>
std::vector<T> uniform_values(unsigned seed, std::size_t n, double lo, double hi) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> d(lo, hi);
  std::vector<T> v(n);
  for (auto& x : v) x = static_cast<T>(d(rng));
  return v;
}

/// |got - want| in units of the last place of want (rounded to T): the
/// spacing of T at want's binade (the smallest subnormal below T's min).
/// NaN wanted: 0 if got is NaN too, else infinity.
template <class T>
long double ulp_error(T got, long double want) {
  if (std::isnan(want))
    return std::isnan(got) ? 0.0L : std::numeric_limits<long double>::infinity();
  const long double a = std::fabs(want);
  long double u = std::numeric_limits<T>::denorm_min();
  if (a >= static_cast<long double>(std::numeric_limits<T>::min())) {
    int e;
    std::frexp(a, &e);
    u = std::ldexp(1.0L, e - std::numeric_limits<T>::digits);
  }
  return std::fabs(static_cast<long double>(got) - want) / u;
}

/// Whether this build is instrumented by AddressSanitizer (.ci/sanitize.sh builds the
/// C++ tests with clang++ in Debug at -O0 under ASan and UBSan). GCC defines
/// __SANITIZE_ADDRESS__, clang answers __has_feature(address_sanitizer).
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

/// The sample count of an accuracy sweep of n samples: n in the optimised builds, a
/// tenth of it under the sanitizers. The sweeps of millions of samples measure ulp
/// errors, which the optimised g++ run measures over the full counts; under ASan at -O0
/// they took 85 of the C++ tests' 171 s (CPU), and a memory or UB error shows on the
/// first sample that reaches the code, not among millions of the same path.
/// (A multiple of 64 under the sanitizers, so that sweeps measured in whole blocks keep
/// every sample.)
constexpr std::size_t sweep(std::size_t n) { return kSanitized ? n / 640 * 64 : n; }

/// long double must be wider than double for it to be a reference of double.
constexpr bool wide_long_double = std::numeric_limits<long double>::digits >= 64;

/// a and b have the same bits (so +0 and -0 differ, and NaN equals only itself).
template <class T>
bool same_bits(T a, T b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

template <class T>
constexpr T eps() {
  return std::numeric_limits<T>::epsilon();
}
/// A tolerance of k units of rounding of T (k = 16 by default).
template <class T>
constexpr T tol(int k = 16) {
  return T(k) * eps<T>();
}
template <class T>
constexpr T pi() {
  return eigrot::pi_v<T>;
}

/// Seeded generator: every run sees the same numbers.
using Rng = std::mt19937_64;
inline Rng make_rng(unsigned seed = 20240501u) { return Rng(seed); }

template <class T>
T uniform(Rng& rng, T lo, T hi) {
  return std::uniform_real_distribution<T>(lo, hi)(rng);
}
/// Unit 3-vector, uniform on the sphere.
template <class T>
Vec3<T> random_unit(Rng& rng) {
  std::normal_distribution<T> n;
  for (;;) {
    const Vec3<T> v(n(rng), n(rng), n(rng));
    const T len = v.norm();
    if (len > T(1e-3)) return v / len;
  }
}
/// Unit quaternion, uniform on S^3 (either sign).
template <class T>
Quat<T> random_quat(Rng& rng) {
  std::normal_distribution<T> n;
  for (;;) {
    Quat<T> q(n(rng), n(rng), n(rng), n(rng));
    const T len = q.coeffs().norm();
    if (len > T(1e-3)) {
      q.coeffs() /= len;
      return q;
    }
  }
}

template <class T>
T max_abs_diff(const Mat3<T>& a, const Mat3<T>& b) {
  return (a - b).cwiseAbs().maxCoeff();
}
template <class T>
T max_abs_diff(const Vec3<T>& a, const Vec3<T>& b) {
  return (a - b).cwiseAbs().maxCoeff();
}
/// Component-wise difference of two quaternions (same sign: parameters).
template <class T>
T max_abs_diff(const Quat<T>& a, const Quat<T>& b) {
  return (a.coeffs() - b.coeffs()).cwiseAbs().maxCoeff();
}
/// Distance between the rotations of two unit quaternions (q and -q equal).
template <class T>
T rotation_diff(const Quat<T>& a, const Quat<T>& b) {
  return std::min((a.coeffs() - b.coeffs()).cwiseAbs().maxCoeff(),
                  (a.coeffs() + b.coeffs()).cwiseAbs().maxCoeff());
}

/// True when q is in eigrot's canonical form: s > 0, or s == 0 and the first
/// non-zero of x, y, z positive (and no component is -0).
template <class T>
bool is_canonical(const Quat<T>& q) {
  const T c[4] = {q.w(), q.x(), q.y(), q.z()};
  for (T v : c)
    if (v == T(0) && std::signbit(v)) return false;
  for (T v : c) {
    if (v > T(0)) return true;
    if (v < T(0)) return false;
  }
  return false;  // the zero quaternion has no canonical rotation
}

/// Orthonormal within a tolerance and det = +1.
template <class T>
bool is_rotation(const Mat3<T>& m, T atol) {
  return (m * m.transpose() - Mat3<T>::Identity()).cwiseAbs().maxCoeff() <= atol &&
         std::abs(m.determinant() - T(1)) <= atol;
}

// ---------------------------------------------------------------------------
// Independent reference (scalar-first std::array, not Eigen's layout).

template <class T>
using Q4 = std::array<T, 4>;  // [s, i, j, k]

template <class T>
Q4<T> q4(const Quat<T>& q) {
  return {q.w(), q.x(), q.y(), q.z()};
}
template <class T>
Quat<T> from_q4(const Q4<T>& a) {
  return Quat<T>(a[0], a[1], a[2], a[3]);
}

/// Hamilton product from the multiplication table of the units
/// (1, i, j, k) with i^2 = j^2 = k^2 = -1, ij = k, jk = i, ki = j,
/// ji = -k, kj = -i, ik = -j: sum over all 16 unit products.
template <class T>
Q4<T> ref_hamilton(const Q4<T>& p, const Q4<T>& q) {
  // table[a][b] = (sign, unit) of e_a e_b, units 0 = 1, 1 = i, 2 = j, 3 = k.
  static const int sign[4][4] = {{1, 1, 1, 1}, {1, -1, 1, -1}, {1, -1, -1, 1}, {1, 1, -1, -1}};
  static const int unit[4][4] = {{0, 1, 2, 3}, {1, 0, 3, 2}, {2, 3, 0, 1}, {3, 2, 1, 0}};
  Q4<T> r{T(0), T(0), T(0), T(0)};
  for (std::size_t a = 0; a < 4; ++a)
    for (std::size_t b = 0; b < 4; ++b)
      r[static_cast<std::size_t>(unit[a][b])] += T(sign[a][b]) * p[a] * q[b];
  return r;
}
template <class T>
Q4<T> ref_conj(const Q4<T>& q) {
  return {q[0], -q[1], -q[2], -q[3]};
}
/// q (0, v) q^-1 with q^-1 = q* / |q|^2, by literal Hamilton products.
template <class T>
Vec3<T> ref_rotate(const Q4<T>& q, const Vec3<T>& v) {
  const T n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  const Q4<T> r = ref_hamilton(ref_hamilton(q, Q4<T>{T(0), v[0], v[1], v[2]}), ref_conj(q));
  return Vec3<T>(r[1], r[2], r[3]) / n2;
}
/// The matrix whose columns are the rotated unit vectors.
template <class T>
Mat3<T> ref_quat_matrix(const Q4<T>& q) {
  Mat3<T> m;
  for (int c = 0; c < 3; ++c) m.col(c) = ref_rotate(q, Vec3<T>(Vec3<T>::Unit(c)));
  return m;
}

/// Active elementary rotations, written out as in design.md.
template <class T>
Mat3<T> ref_Rx(T t) {
  const T c = std::cos(t), s = std::sin(t);
  Mat3<T> m;
  m << T(1), T(0), T(0), T(0), c, -s, T(0), s, c;
  return m;
}
template <class T>
Mat3<T> ref_Ry(T t) {
  const T c = std::cos(t), s = std::sin(t);
  Mat3<T> m;
  m << c, T(0), s, T(0), T(1), T(0), -s, T(0), c;
  return m;
}
template <class T>
Mat3<T> ref_Rz(T t) {
  const T c = std::cos(t), s = std::sin(t);
  Mat3<T> m;
  m << c, -s, T(0), s, c, T(0), T(0), T(0), T(1);
  return m;
}

/// Rotation by t about the unit axis u: change to a right-handed frame whose
/// first axis is u (rows of F: u, a, b), rotate about that x, change back:
/// F^T R_x(t) F.
template <class T>
Mat3<T> ref_axis_angle_matrix(const Vec3<T>& axis, T t) {
  const Vec3<T> u = axis.normalized();
  // any vector not parallel to u
  const Vec3<T> e = std::abs(u[0]) < T(0.6) ? Vec3<T>::UnitX() : Vec3<T>::UnitY();
  const Vec3<T> a = u.cross(e).normalized();
  const Vec3<T> b = u.cross(a);
  Mat3<T> f;
  f.row(0) = u.transpose();
  f.row(1) = a.transpose();
  f.row(2) = b.transpose();
  return f.transpose() * ref_Rx(t) * f;
}

/// Exact half turn about the unit axis u: 2 u u^T - I, symmetric by
/// construction (so its antisymmetric part, which carries cos(theta/2), is 0).
template <class T>
Mat3<T> ref_half_turn(const Vec3<T>& axis) {
  const Vec3<T> u = axis.normalized();
  Mat3<T> m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = T(2) * u[i] * u[j] - (i == j ? T(1) : T(0));
  return m;
}

/// Rotation by t about the unit axis u by Rodrigues' formula
/// cos(t) I + sin(t) [u]_x + 2 sin^2(t/2) u u^T, evaluated in long double and rounded
/// once to T: every entry, the tiny off-diagonal ones at t ~ 1e-12 included,
/// is correct to T's rounding (F^T R_x F in T is not, there).
template <class T>
Mat3<T> ref_rodrigues(const Vec3<T>& axis, T t) {
  using L = long double;
  const L ux = L(axis[0]), uy = L(axis[1]), uz = L(axis[2]);
  const L n = std::sqrt(ux * ux + uy * uy + uz * uz);
  const L u[3] = {ux / n, uy / n, uz / n};
  const L s = std::sin(L(t)), h = std::sin(L(t) / 2), k = 2 * h * h;
  const L K[3][3] = {{0, -u[2], u[1]}, {u[2], 0, -u[0]}, {-u[1], u[0], 0}};
  Mat3<T> m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      m(i, j) = T((i == j ? std::cos(L(t)) : L(0)) + s * K[i][j] + k * u[i] * u[j]);
  return m;
}

// ---------------------------------------------------------------------------
// Euler angles from the definitions (design.md, "Euler sequences"), in long
// double and rounded once to T, so that the reference is correct to T's
// rounding and a difference measures the kernel alone.

using LMat3 = Eigen::Matrix<long double, 3, 3>;

/// Active elementary rotation about axis a (0 = x, 1 = y, 2 = z) from its
/// cosine c and sine s, written out as in design.md.
inline LMat3 ref_elementary_cs(int a, long double c, long double s) {
  LMat3 m;
  switch (a) {
    case 0: m << 1, 0, 0, 0, c, -s, 0, s, c; break;
    case 1: m << c, 0, s, 0, 1, 0, -s, 0, c; break;
    default: m << c, -s, 0, s, c, 0, 0, 0, 1; break;
  }
  return m;
}

/// The three letters of each of the 12 sequences (lower case).
inline constexpr const char* euler_sequences[12] = {"xyz", "xzy", "yxz", "yzx", "zxy", "zyx",
                                                    "xyx", "xzx", "yxy", "yzy", "zxz", "zyz"};

/// Euler matrix from the cosines and sines of the three angles, as the
/// literal product of elementary matrices: intrinsic R_a1 R_a2 R_a3, extrinsic
/// R_a3 R_a2 R_a1; passive: the product of the passive elementary matrices
/// M_a = R_a^T in the reverse order (intrinsic M_a3 M_a2 M_a1). Axes in ax[].
template <class T>
Mat3<T> ref_euler_matrix_cs(const int ax[3], bool intrinsic, bool passive,
                            const long double c[3], const long double s[3]) {
  LMat3 e[3];
  for (int n = 0; n < 3; ++n) {
    e[n] = ref_elementary_cs(ax[n], c[n], s[n]);
    if (passive) e[n].transposeInPlace();
  }
  // active intrinsic and passive extrinsic multiply in the written order
  const bool written_order = intrinsic != passive;
  const LMat3 m = written_order ? LMat3(e[0] * e[1] * e[2]) : LMat3(e[2] * e[1] * e[0]);
  return m.cast<T>();
}

/// Euler matrix of the angles a (radians) for the sequence ax / intrinsic.
template <class T>
Mat3<T> ref_euler_matrix(const Vec3<T>& a, const int ax[3], bool intrinsic, bool passive) {
  long double c[3], s[3];
  for (int n = 0; n < 3; ++n) {
    c[n] = std::cos(static_cast<long double>(a[n]));
    s[n] = std::sin(static_cast<long double>(a[n]));
  }
  return ref_euler_matrix_cs<T>(ax, intrinsic, passive, c, s);
}

/// Omega-phi-kappa: M_z(kappa) M_y(phi) M_x(omega), passive elementary matrices.
template <class T>
Mat3<T> ref_opk_matrix(const Vec3<T>& opk) {
  const auto M = [](int a, T t) {
    const long double l = static_cast<long double>(t);
    return LMat3(ref_elementary_cs(a, std::cos(l), std::sin(l)).transpose());
  };
  return LMat3(M(2, opk[2]) * M(1, opk[1]) * M(0, opk[0])).cast<T>();
}

/// Euler quaternion as the literal Hamilton product of the elementary
/// quaternions q_a(t) = (cos t/2, sin t/2 e_a), in the order of the matrices
/// (intrinsic q_a1 q_a2 q_a3, extrinsic q_a3 q_a2 q_a1), conjugated when
/// passive. Either sign.
template <class T>
Quat<T> ref_euler_quat(const Vec3<T>& a, const int ax[3], bool intrinsic, bool passive) {
  using L = long double;
  Q4<L> e[3];
  for (std::size_t n = 0; n < 3; ++n) {
    const L h = static_cast<L>(a[static_cast<Eigen::Index>(n)]) / 2;
    e[n] = Q4<L>{std::cos(h), L(0), L(0), L(0)};
    e[n][static_cast<std::size_t>(ax[n]) + 1] = std::sin(h);
  }
  Q4<L> q = intrinsic ? ref_hamilton(ref_hamilton(e[0], e[1]), e[2])
                      : ref_hamilton(ref_hamilton(e[2], e[1]), e[0]);
  if (passive) q = ref_conj(q);
  return Quat<T>(T(q[0]), T(q[1]), T(q[2]), T(q[3]));
}

}  // namespace eigrot_test
