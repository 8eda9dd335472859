// Helpers of the Euler tests (test_euler.cpp, batch/test_euler.cpp,
// detail/test_euler_extract.cpp): the 24 forms, canonical ranges, matrices
// at and near gimbal lock (from the definitions in helpers.hpp).
#pragma once

#include <cctype>
#include <cmath>
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

#include "eigrot/euler.hpp"
#include "helpers.hpp"

namespace eigrot_test {
using eigrot::EulerSequence;

/// All 24 forms: the 12 sequences, extrinsic (lower case) then intrinsic.
struct Form {
  std::string name;
  EulerSequence seq;
  int ax[3];
};
inline std::vector<Form> all_forms() {
  std::vector<Form> v;
  for (bool upper : {false, true})
    for (const char* s : euler_sequences) {
      Form f;
      f.name = s;
      for (std::size_t n = 0; n < 3; ++n) {
        f.ax[n] = s[n] - 'x';
        if (upper) f.name[n] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[n])));
      }
      f.seq = EulerSequence{f.ax[0], f.ax[1], f.ax[2], upper};
      v.push_back(f);
    }
  return v;
}

inline EulerSequence seq_of(const char* s) { return *eigrot::parse_sequence(s); }

inline bool proper(const Form& f) { return f.ax[0] == f.ax[2]; }

/// Random angles in the canonical ranges, the middle one at least `margin`
/// away from its singular values.
template <class T>
Vec3<T> canonical_angles(Rng& rng, bool is_proper, T margin) {
  const T a = uniform<T>(rng, -pi<T>() + margin, pi<T>());
  const T c = uniform<T>(rng, -pi<T>() + margin, pi<T>());
  const T b = is_proper ? uniform<T>(rng, margin, pi<T>() - margin)
                        : uniform<T>(rng, -pi<T>() / 2 + margin, pi<T>() / 2 - margin);
  return Vec3<T>(a, b, c);
}

/// First and third in (-pi, pi], middle in [-pi/2, pi/2] or [0, pi]; no -0.
template <class T>
bool in_canonical_ranges(const Vec3<T>& a, bool is_proper) {
  for (int n = 0; n < 3; ++n)
    if (a[n] == T(0) && std::signbit(a[n])) return false;
  const bool outer = a[0] > -pi<T>() && a[0] <= pi<T>() && a[2] > -pi<T>() && a[2] <= pi<T>();
  const bool middle = is_proper ? a[1] >= T(0) && a[1] <= pi<T>()
                                : a[1] >= -pi<T>() / 2 && a[1] <= pi<T>() / 2;
  return outer && middle;
}

/// |a - b| on the circle (2 pi periodic).
template <class T>
T angle_dist(T a, T b) {
  return std::abs(std::remainder(a - b, T(2) * pi<T>()));
}

/// The singular configurations of the middle angle, as (cos, sin) of the
/// middle angle at distance d from the singular value: Tait-Bryan +-pi/2,
/// proper 0 and pi. In long double (d = 0 gives exact 0 and +-1).
struct Middle {
  long double c, s, angle;
};
inline std::vector<Middle> near_lock(bool is_proper, long double d) {
  const long double sd = std::sin(d), cd = std::cos(d);
  const long double hp = 1.5707963267948966192313216916397514L;
  if (is_proper) return {{cd, sd, d}, {-cd, sd, 2 * hp - d}};
  return {{sd, cd, hp - d}, {sd, -cd, -(hp - d)}};
}


template <class T>
Mat3<T> locked(T t1, T t3, const Form& f) {
  const long double l1 = static_cast<long double>(t1), l3 = static_cast<long double>(t3);
  const long double c[3] = {std::cos(l1), proper(f) ? 1.0L : 0.0L, std::cos(l3)};
  const long double s[3] = {std::sin(l1), proper(f) ? 0.0L : 1.0L, std::sin(l3)};
  return ref_euler_matrix_cs<T>(f.ax, f.seq.intrinsic, false, c, s);
}

}  // namespace eigrot_test
