// Tests of eigrot/rodrigues.hpp: modified Rodrigues parameters and Gibbs
// vectors against their definitions (|p| <= 1, the shadow -p / |p|^2 the same
// rotation, g = v / s, round trips as rotations) and at half turns (an
// infinite Gibbs vector). Float and double.
#include "eigrot/rodrigues.hpp"

#include <doctest/doctest.h>

#include <limits>

#include "eigrot/quaternion.hpp"
#include "helpers.hpp"

using namespace eigrot_test;

TEST_CASE_TEMPLATE("MRP and Gibbs: definitions and half turns", T, EIGROT_SCALARS) {
  Rng rng = make_rng(19);
  for (int k = 0; k < 200; ++k) {
    const Quat<T> q = random_quat<T>(rng);
    const Vec3<T> p = eigrot::quat_to_mrp(q);
    CHECK(p.norm() <= T(1) + tol<T>(4));
    CHECK(rotation_diff(eigrot::mrp_to_quat(p), q) <= tol<T>(16));
    // shadow: -p / |p|^2 is the same rotation
    const Vec3<T> s = -p / p.squaredNorm();
    CHECK(rotation_diff(eigrot::mrp_to_quat(s), q) <= tol<T>(16));
    const Vec3<T> g = eigrot::quat_to_gibbs(q);
    CHECK(max_abs_diff(Vec3<T>(g * q.w()), Vec3<T>(q.vec())) <= tol<T>(4) * g.norm() + tol<T>(4));
    CHECK(rotation_diff(eigrot::gibbs_to_quat(g), q) <= tol<T>(16));
    CHECK(max_abs_diff(eigrot::gibbs_to_matrix(g), eigrot::quat_to_matrix(q)) <= tol<T>(16));
  }
  const T inf = std::numeric_limits<T>::infinity();
  const Vec3<T> gh = eigrot::quat_to_gibbs(Quat<T>(T(0), T(0), T(-1), T(0)));
  CHECK(gh[0] == T(0));
  CHECK(gh[1] == inf);
  CHECK(gh[2] == T(0));
  const Quat<T> back = eigrot::gibbs_to_quat(gh);
  CHECK(back.y() == T(1));
  const Vec3<T> ph = eigrot::quat_to_mrp(Quat<T>(T(0), T(0), T(0), T(1)));
  CHECK(ph[2] == T(1));
}

