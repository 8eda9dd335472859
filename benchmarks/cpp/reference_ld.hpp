// reference_ld.hpp - long double reference conversions for eigen_compare.cpp,
// written from the definitions (not from eigrot's or Eigen's code): 64-bit
// mantissa on x86, 2^-64 ~ 5e-20, three orders below the double errors measured.
#pragma once

#include <cmath>

namespace ref {

using LD = long double;

struct Q {  // w, x, y, z
  LD w, x, y, z;
};
struct V {
  LD v[3];
};
struct M {
  LD m[3][3];
};

inline Q normalize(Q q) {
  const LD n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}

/// Canonical sign: w > 0, else the first non-zero of x, y, z positive.
inline Q canonical(Q q) {
  const bool flip = q.w < 0 || (q.w == 0 && (q.x < 0 || (q.x == 0 && (q.y < 0 || (q.y == 0 && q.z < 0)))));
  if (flip) return {-q.w, -q.x, -q.y, -q.z};
  return q;
}

/// Hamilton product p q.
inline Q mul(const Q& p, const Q& q) {
  return {p.w * q.w - p.x * q.x - p.y * q.y - p.z * q.z, p.w * q.x + p.x * q.w + p.y * q.z - p.z * q.y,
          p.w * q.y - p.x * q.z + p.y * q.w + p.z * q.x, p.w * q.z + p.x * q.y - p.y * q.x + p.z * q.w};
}

/// The rotation of q / |q| applied to v, as the literal product q v q*.
inline V rotate(Q q, const V& v) {
  q = normalize(q);
  const Q r = mul(mul(q, Q{0, v.v[0], v.v[1], v.v[2]}), Q{q.w, -q.x, -q.y, -q.z});
  return {{r.x, r.y, r.z}};
}

/// Matrix of q / |q| (columns = images of the basis vectors).
inline M matrix(const Q& q) {
  M r;
  for (int c = 0; c < 3; ++c) {
    V e{{0, 0, 0}};
    e.v[c] = 1;
    const V col = rotate(q, e);
    for (int k = 0; k < 3; ++k) r.m[k][c] = col.v[k];
  }
  return r;
}

inline M matmul(const M& a, const M& b) {
  M r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      LD s = 0;
      for (int k = 0; k < 3; ++k) s += a.m[i][k] * b.m[k][j];
      r.m[i][j] = s;
    }
  return r;
}

/// Active elementary rotation about axis a (0 = x) by t.
inline M elementary(int a, LD t) {
  M r{};
  const LD c = std::cos(t), s = std::sin(t);
  const int b = (a + 1) % 3, d = (a + 2) % 3;
  r.m[a][a] = 1;
  r.m[b][b] = c, r.m[b][d] = -s;
  r.m[d][b] = s, r.m[d][d] = c;
  return r;
}

/// Intrinsic Euler sequence (i, j, k): R_i(a0) R_j(a1) R_k(a2).
inline M euler(int i, int j, int k, LD a0, LD a1, LD a2) {
  return matmul(matmul(elementary(i, a0), elementary(j, a1)), elementary(k, a2));
}

/// Nearest rotation (polar factor) of a matrix that is a rotation up to
/// rounding: Newton's iteration X <- (X + X^-T) / 2, quadratic convergence
/// (three steps from a deviation of 1e-7 reach long double rounding).
inline M nearest_rotation(M x) {
  for (int it = 0; it < 4; ++it) {
    const auto& a = x.m;
    M cof;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
        cof.m[i][j] = a[i1][j1] * a[i2][j2] - a[i1][j2] * a[i2][j1];
      }
    const LD det = a[0][0] * cof.m[0][0] + a[0][1] * cof.m[0][1] + a[0][2] * cof.m[0][2];
    M n;  // X^-T = cof(X) / det(X)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) n.m[i][j] = (a[i][j] + cof.m[i][j] / det) / 2;
    x = n;
  }
  return x;
}

/// Unit quaternion (canonical) of a rotation matrix: the largest of the four
/// radicands, in long double (exact rotations only: use nearest_rotation first).
inline Q quat_of(const M& r) {
  const auto& m = r.m;
  const LD t[4] = {1 + m[0][0] + m[1][1] + m[2][2], 1 + m[0][0] - m[1][1] - m[2][2],
                   1 - m[0][0] + m[1][1] - m[2][2], 1 - m[0][0] - m[1][1] + m[2][2]};
  int k = 0;
  for (int i = 1; i < 4; ++i)
    if (t[i] > t[k]) k = i;
  const LD s = std::sqrt(t[k]) * 2;  // 4 |component|
  Q q;
  if (k == 0)
    q = {s / 4, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s};
  else if (k == 1)
    q = {(m[2][1] - m[1][2]) / s, s / 4, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s};
  else if (k == 2)
    q = {(m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, s / 4, (m[1][2] + m[2][1]) / s};
  else
    q = {(m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, s / 4};
  return canonical(normalize(q));
}

/// Axis and angle in [0, pi] of a quaternion (any norm).
inline void axis_angle_of(const Q& q0, V& axis, LD& angle) {
  const Q q = canonical(q0);
  const LD nv = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
  angle = 2 * std::atan2(nv, q.w);
  if (nv == 0) {
    axis = {{1, 0, 0}};
  } else {
    axis = {{q.x / nv, q.y / nv, q.z / nv}};
  }
}

/// Quaternion of a rotation by `angle` about `axis` (normalised here).
inline Q quat_of_axis_angle(const V& u, LD angle) {
  const LD n = std::sqrt(u.v[0] * u.v[0] + u.v[1] * u.v[1] + u.v[2] * u.v[2]);
  const LD s = std::sin(angle / 2) / n;
  return {std::cos(angle / 2), s * u.v[0], s * u.v[1], s * u.v[2]};
}

}  // namespace ref
