// Tests of eigrot/detail/euler_extract.hpp: the branch-free extraction
// (euler_args + the atan2 of detail/atan2.hpp) against the element-wise form
// it replaces (hypot and std::atan2), on random rotations, at gimbal lock and
// 1e-4 rad from it, for the 24 forms, active and passive. Float and double.
#include "eigrot/detail/euler_extract.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "eigrot/quaternion.hpp"
#include "euler_helpers.hpp"
#include "helpers.hpp"

using namespace eigrot_test;
TEST_CASE_TEMPLATE("extract_euler agrees with extract_euler_scalar (hypot, std::atan2)", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(181);
  const T e = eps<T>();
  for (const Form& f : all_forms()) {
    CAPTURE(f.name);
    for (bool passive : {false, true}) {
      CAPTURE(passive);
      std::vector<Mat3<T>> ms;
      for (int n = 0; n < 200; ++n) ms.push_back(eigrot::quat_to_matrix(random_quat<T>(rng)));
      for (int n = 0; n < 20; ++n) {  // exactly locked, and 1e-4 rad from it
        const T t1 = uniform<T>(rng, -T(3), T(3)), t3 = uniform<T>(rng, -T(3), T(3));
        ms.push_back(locked(t1, t3, f));
        const Middle mid = near_lock(proper(f), 1e-4L)[static_cast<std::size_t>(n % 2)];
        const long double l1 = static_cast<long double>(t1), l3 = static_cast<long double>(t3);
        const long double c[3] = {std::cos(l1), mid.c, std::cos(l3)};
        const long double s[3] = {std::sin(l1), mid.s, std::sin(l3)};
        ms.push_back(ref_euler_matrix_cs<T>(f.ax, f.seq.intrinsic, false, c, s));
      }
      T worst_mid = 0, worst_dist = 0, worst_outer = 0;
      for (const Mat3<T>& m0 : ms) {
        const Mat3<T> m = passive ? Mat3<T>(m0.transpose()) : m0;
        T d, d_ref;
        const Vec3<T> a = eigrot::detail::extract_euler(m, f.seq, passive, d);
        const Vec3<T> r = eigrot::detail::extract_euler_scalar(m, f.seq, passive, d_ref);
        worst_mid = std::max(worst_mid, std::abs(a[1] - r[1]));
        worst_dist = std::max(worst_dist, std::abs(d - d_ref));
        // outer angles: ill-conditioned like 1 / d near lock (both set the third to 0 at it)
        const T scale = std::max(d_ref, T(1e-4));
        const T outer = std::max(angle_dist(a[0], r[0]), angle_dist(a[2], r[2]));
        worst_outer = std::max(worst_outer, outer * scale);
        CHECK(in_canonical_ranges(a, proper(f)));
        if (d_ref == T(0)) CHECK(a[2] == T(0));
      }
      CHECK(worst_mid <= T(8) * e);
      CHECK(worst_dist <= T(8) * e);
      CHECK(worst_outer <= T(16) * e);
    }
  }
}
