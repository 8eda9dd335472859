// Tests of eigrot/davenport.hpp, eigrot/euler_series.hpp and their batch
// kernels: Davenport angles against the product of axis rotations (Rodrigues,
// helpers.hpp), round trips, the Euler special case, gimbal lock; unwrap of
// scrambled series. Float and double.
#include "eigrot/davenport.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "eigrot/batch/davenport.hpp"
#include "eigrot/batch/euler_series.hpp"
#include "eigrot/euler_series.hpp"
#include "helpers.hpp"

using namespace eigrot_test;

namespace {
template <class T>
Mat3<T> random_axes(Rng& rng) {
  const Vec3<T> n1 = random_unit<T>(rng);
  const Vec3<T> n2 = n1.cross(random_unit<T>(rng)).normalized();
  const Vec3<T> n3 = n2.cross(random_unit<T>(rng)).normalized();
  Mat3<T> a;
  a.row(0) = n1.transpose() * uniform(rng, T(0.5), T(2));
  a.row(1) = n2.transpose() * uniform(rng, T(0.5), T(2));
  a.row(2) = n3.transpose() * uniform(rng, T(0.5), T(2));
  return a;
}
template <class T>
Mat3<T> ref_davenport(const Mat3<T>& axes, const Vec3<T>& t, bool intrinsic) {
  Mat3<T> R[3];
  for (int k = 0; k < 3; ++k) R[k] = ref_rodrigues(Vec3<T>(axes.row(k).transpose()), t[k]);
  return intrinsic ? Mat3<T>(R[0] * R[1] * R[2]) : Mat3<T>(R[2] * R[1] * R[0]);
}
}  // namespace

TEST_CASE_TEMPLATE("Davenport angles: matrix, quaternion and back", T, EIGROT_SCALARS) {
  Rng rng = make_rng(21);
  for (int rep = 0; rep < 200; ++rep) {
    const Mat3<T> axes = random_axes<T>(rng);
    REQUIRE(eigrot::davenport_axes_valid(axes));
    const bool intrinsic = rep % 2 == 1;
    const Vec3<T> t(uniform(rng, T(-3), T(3)), uniform(rng, T(-3), T(3)),
                    uniform(rng, T(-3), T(3)));
    const Mat3<T> M = eigrot::davenport_to_matrix(axes, t, intrinsic);
    CHECK(max_abs_diff(M, ref_davenport(axes, t, intrinsic)) <= tol<T>());
    const Quat<T> q = eigrot::davenport_to_quat(axes, t, intrinsic);
    CHECK(is_canonical(q));
    CHECK(max_abs_diff(ref_quat_matrix(q4(q)), M) <= tol<T>());
    bool g = false;
    const Vec3<T> back = eigrot::matrix_to_davenport(M, axes, intrinsic, &g);
    CHECK(max_abs_diff(eigrot::davenport_to_matrix(axes, back, intrinsic), M) <= T(4) * tol<T>());
    const Vec3<T> backq = eigrot::quat_to_davenport(q, axes, intrinsic);
    CHECK(max_abs_diff(eigrot::davenport_to_matrix(axes, backq, intrinsic), M) <= T(4) * tol<T>());
  }
}

TEST_CASE_TEMPLATE("Davenport with coordinate axes equals Euler angles; gimbal lock", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(22);
  Mat3<T> axes = Mat3<T>::Identity();  // x, y, z
  const eigrot::EulerSequence xyz{0, 1, 2, false};
  for (int rep = 0; rep < 50; ++rep) {
    const Vec3<T> t(uniform(rng, T(-3), T(3)), uniform(rng, T(-1.5), T(1.5)),
                    uniform(rng, T(-3), T(3)));
    const Mat3<T> M = eigrot::euler_to_matrix(t, xyz);
    CHECK(max_abs_diff(eigrot::davenport_to_matrix(axes, t, false), M) <= tol<T>());
    CHECK(max_abs_diff(eigrot::matrix_to_davenport(M, axes, false),
                       eigrot::matrix_to_euler(M, xyz)) <= T(64) * tol<T>());
  }
  // at gimbal lock the angles reproduce the matrix, the third is 0, the flag is set
  const Mat3<T> M = eigrot::euler_to_matrix(Vec3<T>(T(0.3), pi<T>() / 2, T(0.2)), xyz);
  bool g = false;
  const Vec3<T> a = eigrot::matrix_to_davenport(M, axes, false, &g);
  CHECK(g);
  CHECK(a[2] == T(0));
  CHECK(max_abs_diff(eigrot::davenport_to_matrix(axes, a, false), M) <= T(4) * tol<T>());
  // invalid axes
  Mat3<T> bad = axes;
  bad.row(1) = Vec3<T>(1, 1, 0).transpose();
  CHECK_FALSE(eigrot::davenport_axes_valid(bad));
  bad.row(1) = Vec3<T>(0, 0, 0).transpose();
  CHECK_FALSE(eigrot::davenport_axes_valid(bad));
}

TEST_CASE_TEMPLATE("batch Davenport kernels equal the single functions bit for bit", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(23);
  const int n = 20;
  std::vector<T> axes(9 * n), ang(3 * n), M(9 * n), q(4 * n), back(3 * n), backq(3 * n);
  for (int i = 0; i < n; ++i) {
    eigrot::store_mat(random_axes<T>(rng), &axes[9 * std::size_t(i)]);
    for (int k = 0; k < 3; ++k) ang[3 * std::size_t(i) + std::size_t(k)] = uniform(rng, T(-3), T(3));
  }
  CHECK_FALSE(eigrot::batch::davenport_axes_check(axes.data(), 9, n));
  eigrot::batch::davenport_to_matrix(axes.data(), 9, ang.data(), 3, M.data(), n, true);
  eigrot::batch::davenport_to_quat(axes.data(), 9, ang.data(), 3, q.data(), n, true);
  eigrot::BatchStatus g1, g2;
  CHECK_FALSE(eigrot::batch::matrix_to_davenport(M.data(), 9, axes.data(), 9, back.data(), n, true,
                                                 true, eigrot::gimbal_atol<T>, g1));
  CHECK_FALSE(eigrot::batch::quat_to_davenport(q.data(), 4, axes.data(), 9, backq.data(), n, true,
                                               eigrot::gimbal_atol<T>, g2));
  for (int i = 0; i < n; ++i) {
    const std::size_t u = std::size_t(i);
    const Mat3<T> ax = eigrot::load_mat(&axes[9 * u]);
    const Vec3<T> t = eigrot::load_vec(&ang[3 * u]);
    CHECK(eigrot::load_mat(&M[9 * u]) == eigrot::davenport_to_matrix(ax, t, true));
    const Vec3<T> b = eigrot::matrix_to_davenport(eigrot::load_mat(&M[9 * u]), ax, true);
    CHECK(eigrot::load_vec(&back[3 * u]) == b);
  }
  std::vector<T> zero(4, T(0)), out(3);
  eigrot::BatchStatus g3;
  CHECK(eigrot::batch::quat_to_davenport(zero.data(), 4, axes.data(), 9, out.data(), 1, false,
                                         eigrot::gimbal_atol<T>, g3).count == 1);
}

TEST_CASE_TEMPLATE("unwrap_euler restores scrambled series", T, EIGROT_SCALARS) {
  Rng rng = make_rng(24);
  for (bool proper : {false, true}) {
    const int n = 300;
    std::vector<T> truth(3 * n), scr(3 * n);
    for (int i = 0; i < n; ++i) {
      const T s = T(i) / T(50);
      const T a = T(0.5) + T(3) * s, b = T(0.4) * std::sin(s) + (proper ? T(1.3) : T(0)),
              c = T(-1) - T(4) * s;
      const std::size_t u = 3 * std::size_t(i);
      truth[u] = a, truth[u + 1] = b, truth[u + 2] = c;
      const bool flip = i > 0 && uniform(rng, T(0), T(1)) < T(0.5);
      T x = a, y = b, z = c;
      if (flip) x += pi<T>(), y = proper ? -y : pi<T>() - y, z += pi<T>();
      const T turns = i > 0 ? std::round(uniform(rng, T(-3), T(3))) : T(0);
      scr[u] = x + T(2) * pi<T>() * turns, scr[u + 1] = y, scr[u + 2] = z - T(2) * pi<T>() * turns;
    }
    std::vector<T> out(3 * n);
    eigrot::batch::unwrap_euler(scr.data(), 3 * n, out.data(), 1, n, proper);
    T worst = 0;
    for (std::size_t k = 0; k < out.size(); ++k) worst = std::max(worst, std::abs(out[k] - truth[k]));
    CHECK(worst <= T(1e3) * tol<T>());
  }
}
