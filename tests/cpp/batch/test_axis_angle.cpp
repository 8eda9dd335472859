// Tests of eigrot/batch/axis_angle.hpp: the axis-angle and rotation-vector
// batch kernels equal the single-rotation functions element by element (bit
// for bit, whatever mix of the half-angle polynomial and the sqrt + sincos
// paths a block holds); broadcasting, in-place use, zero axes and
// quaternions reported. Float and double.
#include "eigrot/batch/axis_angle.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include "batch/batch_helpers.hpp"
#include "helpers.hpp"

using namespace eigrot_test;
using namespace eigrot_test::batch_test;
using eigrot::BatchStatus;
using eigrot::index_t;
namespace kb = eigrot::batch;
#include "eigrot/axis_angle.hpp"

// ---------------------------------------------------------------------------
// Axis-angle and rotation vectors

TEST_CASE_TEMPLATE("axis_angle_to_matrix / _quat: broadcast axis or angle, zero axis", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(127);
  std::vector<T> axis = random_vecs<T>(rng, N, T(3));
  std::vector<T> angle = random_angles<T>(rng, N);
  // zero axis with angle 0 is the identity; with a non-zero angle an error
  for (index_t z : {index_t(6), index_t(8), index_t(20)})
    for (int k = 0; k < 3; ++k) at(axis, 3 * z + k) = T(0);
  at(angle, 6) = T(0);
  std::vector<T> m = buffer<T>(N, 9), q = buffer<T>(N, 4);
  const BatchStatus sm = kb::axis_angle_to_matrix(axis.data(), 3, angle.data(), 1, m.data(), N);
  const BatchStatus sq = kb::axis_angle_to_quat(axis.data(), 3, angle.data(), 1, q.data(), N);
  for (const BatchStatus& st : {sm, sq}) {
    CHECK(st.count == 2);
    CHECK(st.first == 8);
  }
  CHECK(eigrot::load_mat(m.data() + 9 * 6) == Mat3<T>::Identity());
  CHECK(max_abs_diff(eigrot::load_quat(q.data() + 4 * 6), Quat<T>::Identity()) == T(0));
  CHECK(all_nan(m.data() + 9 * 8, 9));
  CHECK(all_nan(m.data() + 9 * 20, 9));
  CHECK(all_nan(q.data() + 4 * 8, 4));
  CHECK(all_nan(q.data() + 4 * 20, 4));
  for (index_t i = 0; i < N; ++i) {
    if (i == 6 || i == 8 || i == 20) continue;
    const Vec3<T> u = eigrot::load_vec(axis.data() + 3 * i);
    T wm[9], wq[4];
    eigrot::store_mat(eigrot::axis_angle_to_matrix(u, at(angle, i)), wm);
    eigrot::store_quat(eigrot::axis_angle_to_quat(u, at(angle, i)), wq);
    CHECK(equal(m.data() + 9 * i, wm, 9));
    CHECK(equal(q.data() + 4 * i, wq, 4));
  }
  // one axis, many angles; many axes, one angle
  std::vector<T> m1 = buffer<T>(N, 9), q2 = buffer<T>(N, 4);
  CHECK_FALSE(kb::axis_angle_to_matrix(axis.data(), 0, angle.data(), 1, m1.data(), N));
  const T one_angle = T(0.75);
  CHECK(kb::axis_angle_to_quat(axis.data(), 3, &one_angle, 0, q2.data(), N).count == 3);
  const Vec3<T> u0 = eigrot::load_vec(axis.data());
  for (index_t i = 0; i < N; ++i) {
    T wm[9];
    eigrot::store_mat(eigrot::axis_angle_to_matrix(u0, at(angle, i)), wm);
    CHECK(equal(m1.data() + 9 * i, wm, 9));
    if (i == 6 || i == 8 || i == 20) {
      CHECK(all_nan(q2.data() + 4 * i, 4));
      continue;
    }
    T wq[4];
    eigrot::store_quat(eigrot::axis_angle_to_quat(eigrot::load_vec(axis.data() + 3 * i), one_angle),
                       wq);
    CHECK(equal(q2.data() + 4 * i, wq, 4));
  }
}

TEST_CASE_TEMPLATE("matrix_to_axis_angle, quat_to_axis_angle: values and status", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(131);
  std::vector<T> m = random_matrices<T>(rng, N);
  std::vector<T> q = random_quats<T>(rng, N, true);
  eigrot::store_mat(Mat3<T>::Identity().eval(), m.data() + 9 * 1);
  for (int k = 0; k < 9; ++k) at(m, 9 * 12 + k) *= T(-1);  // reflection
  for (int k = 0; k < 4; ++k) at(q, 4 * 13 + k) = T(0);
  std::vector<T> ax = buffer<T>(N, 3), an = buffer<T>(N, 1);
  const BatchStatus sm = kb::matrix_to_axis_angle(m.data(), ax.data(), an.data(), N);
  CHECK(sm.count == 1);
  CHECK(sm.first == 12);
  CHECK(all_nan(ax.data() + 3 * 12, 3));
  CHECK(std::isnan(at(an, 12)));
  CHECK(at(an, 1) == T(0));
  CHECK(eigrot::load_vec(ax.data() + 3) == Vec3<T>::UnitX());
  for (index_t i = 0; i < N; ++i) {
    if (i == 12) continue;
    Vec3<T> u;
    T t;
    eigrot::matrix_to_axis_angle(eigrot::load_mat(m.data() + 9 * i), u, t);
    CHECK(eigrot::load_vec(ax.data() + 3 * i) == u);
    CHECK(at(an, i) == t);
  }
  CHECK(kb::matrix_to_axis_angle(m.data(), ax.data(), an.data(), N, false).count == 0);
  CHECK_FALSE(std::isnan(at(an, 12)));

  const BatchStatus sq = kb::quat_to_axis_angle(q.data(), ax.data(), an.data(), N);
  CHECK(sq.count == 1);
  CHECK(sq.first == 13);
  CHECK(all_nan(ax.data() + 3 * 13, 3));
  CHECK(std::isnan(at(an, 13)));
  for (index_t i = 0; i < N; ++i) {
    if (i == 13) continue;
    Vec3<T> u;
    T t;
    eigrot::quat_to_axis_angle(eigrot::load_quat(q.data() + 4 * i), u, t);
    CHECK(eigrot::load_vec(ax.data() + 3 * i) == u);
    CHECK(at(an, i) == t);
  }
}

TEST_CASE_TEMPLATE("rotation-vector batches: values, zero vector, in place, status", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(137);
  std::vector<T> r = random_vecs<T>(rng, N, T(2.5));
  for (int k = 0; k < 3; ++k) at(r, 3 * 0 + k) = T(0);
  std::vector<T> m = buffer<T>(N, 9), q = buffer<T>(N, 4);
  kb::rotvec_to_matrix(r.data(), m.data(), N);
  kb::rotvec_to_quat(r.data(), q.data(), N);
  CHECK(eigrot::load_mat(m.data()) == Mat3<T>::Identity());
  for (index_t i = 0; i < N; ++i) {
    const Vec3<T> v = eigrot::load_vec(r.data() + 3 * i);
    T wm[9], wq[4];
    eigrot::store_mat(eigrot::rotvec_to_matrix(v), wm);
    eigrot::store_quat(eigrot::rotvec_to_quat(v), wq);
    CHECK(equal(m.data() + 9 * i, wm, 9));
    CHECK(equal(q.data() + 4 * i, wq, 4));
  }
  std::vector<T> r1 = buffer<T>(N, 3), r2 = buffer<T>(N, 3);
  CHECK_FALSE(kb::matrix_to_rotvec(m.data(), r1.data(), N));
  CHECK_FALSE(kb::quat_to_rotvec(q.data(), r2.data(), N));
  for (int k = 0; k < 3; ++k) {
    CHECK(at(r1, k) == T(0));
    CHECK(at(r2, k) == T(0));
  }
  for (index_t i = 0; i < 3 * N; ++i) {
    CHECK(std::abs(at(r1, i) - at(r, i)) <= tol<T>(64));
    CHECK(std::abs(at(r2, i) - at(r, i)) <= tol<T>(64));
  }
  // a zero quaternion and a scaled matrix are reported
  for (int k = 0; k < 4; ++k) at(q, 4 * 9 + k) = T(0);
  const BatchStatus st = kb::quat_to_rotvec(q.data(), r2.data(), N);
  CHECK(st.count == 1);
  CHECK(st.first == 9);
  CHECK(all_nan(r2.data() + 3 * 9, 3));
  for (int k = 0; k < 9; ++k) at(m, 9 * 10 + k) *= T(2);
  const BatchStatus sm = kb::matrix_to_rotvec(m.data(), r1.data(), N);
  CHECK(sm.count == 1);
  CHECK(sm.first == 10);
  CHECK(all_nan(r1.data() + 3 * 10, 3));
}

// ---------------------------------------------------------------------------
// The blocked atan2 of quat_to_axis_angle / quat_to_rotvec

TEST_CASE_TEMPLATE("batch quat_to_axis_angle / quat_to_rotvec (blocked atan2): the single "
                   "functions bit for bit, angle within 2 ulp of 2 atan2l(|v|, |s|)",
                   T, EIGROT_SCALARS) {
  using L = std::numeric_limits<T>;
  Rng rng = make_rng(211);
  std::vector<T> q;
  auto push = [&q](T w, T x, T y, T z) { q.insert(q.end(), {w, x, y, z}); };
  for (int n = 0; n < 3000; ++n) {
    const Quat<T> r = random_quat<T>(rng);
    const T scales[4] = {T(1), T(-3), T(1e-30), T(1e30)};
    const T scale = scales[n % 4];
    push(scale * r.w(), scale * r.x(), scale * r.y(), scale * r.z());
  }
  for (T t : {T(0), T(1e-30), T(1e-8), T(1e-3), T(0.5), T(1), T(2), T(3), pi<T>() - T(1e-4),
              pi<T>()}) {  // angles t about a random axis, also as -q
    const Vec3<T> u = random_unit<T>(rng);
    const T c = std::cos(t / 2), s = std::sin(t / 2);
    push(c, s * u[0], s * u[1], s * u[2]);
    push(-c, -s * u[0], -s * u[1], -s * u[2]);
  }
  push(T(0), T(0), T(-1), T(2));                 // s = 0: canonical sign from y
  push(-T(0), T(0), T(0), T(-3));                // s = -0: from z
  push(T(-2), T(0), T(0), T(0));                 // v = 0, s < 0: identity
  push(T(1), T(1e-30), T(-1e-30), T(0));         // |v|^2 tiny: rescaled norm
  push(T(0), T(0), T(0), T(0));                  // zero: reported
  push(L::quiet_NaN(), T(0), T(0), T(0));        // NaN scalar part
  push(T(1), L::quiet_NaN(), T(0), T(0));        // NaN vector part
  push(L::denorm_min(), T(0), L::denorm_min(), T(0));
  push(L::max() / T(2), L::max() / T(2), T(0), T(0));
  using eigrot::index_t;
  const index_t n = static_cast<index_t>(q.size() / 4);
  std::vector<T> ax(static_cast<std::size_t>(3 * n)), an(static_cast<std::size_t>(n)),
      rv(static_cast<std::size_t>(3 * n));
  const eigrot::BatchStatus st =
      eigrot::batch::quat_to_axis_angle(q.data(), ax.data(), an.data(), n);
  const eigrot::BatchStatus st2 = eigrot::batch::quat_to_rotvec(q.data(), rv.data(), n);
  CHECK(st.count == 1);
  CHECK(st2.count == 1);
  CHECK(st.first == n - 5);
  CHECK(st2.first == n - 5);
  auto same = [](const T* a, const T* b, int k) {
    for (int i = 0; i < k; ++i)
      if (std::memcmp(a + i, b + i, sizeof(T)) != 0 && !(std::isnan(a[i]) && std::isnan(b[i])))
        return false;
    return true;
  };
  long double worst = 0;
  for (index_t i = 0; i < n; ++i) {
    CAPTURE(i);
    if (i == n - 5) {
      CHECK(std::isnan(an[static_cast<std::size_t>(i)]));
      continue;
    }
    const Quat<T> qi = eigrot::batch::detail::load_quat_scaled(q.data() + 4 * i);
    Vec3<T> u;
    T t;
    eigrot::quat_to_axis_angle(qi, u, t);
    const Vec3<T> r = eigrot::quat_to_rotvec(qi);
    CHECK(same(u.data(), ax.data() + 3 * i, 3));
    CHECK(same(&t, an.data() + i, 1));
    CHECK(same(r.data(), rv.data() + 3 * i, 3));
    if (std::isnan(t)) continue;
    // 2 atan2(|v|, |s|) in long double from the rescaled quaternion
    const long double vx = qi.x(), vy = qi.y(), vz = qi.z(), vw = qi.w();
    const long double want = 2 * std::atan2(std::sqrt(vx * vx + vy * vy + vz * vz), std::fabs(vw));
    if (want > 0) {
      int e;
      std::frexp(want, &e);
      worst = std::max(worst, std::fabs(t - want) / std::ldexp(1.0L, e - L::digits));
    }
  }
  // (the rounding of |v| in T comes on top of the atan2's: up to ~1 ulp more)
  MESSAGE("quat_to_axis_angle: worst angle error " << double(worst) << " ulp");
  CHECK(worst < (std::is_same_v<T, double> ? 3.0L : 2.0L));
}

// ---------------------------------------------------------------------------
// Blocks holding both paths of eigrot/detail/half_angle.hpp

TEST_CASE_TEMPLATE("rotation-vector batches equal the single functions for any mix of paths", T,
                   EIGROT_SCALARS) {
  // blocks of 32: all within |r| <= 4; one or two beyond (one by one); most
  // beyond (the vectorised sqrt + sincos path); then NaN, inf, huge, tiny,
  // zero and a short tail
  Rng rng = make_rng(73);
  const index_t n = 32 * 4 + 11;
  std::vector<T> r(static_cast<std::size_t>(3 * n));
  for (index_t i = 0; i < n; ++i) {
    T t = uniform<T>(rng, T(0), T(3.9));
    if (i / 32 == 1 && (i % 32 == 5 || i % 32 == 30)) t = T(7.5);
    if (i / 32 == 2 && i % 32 != 0) t = uniform<T>(rng, T(4.1), T(40));
    const Vec3<T> v = t * random_unit<T>(rng);
    for (int k = 0; k < 3; ++k) r[static_cast<std::size_t>(3 * i + k)] = v[k];
  }
  const T odd[] = {std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity(),
                   std::numeric_limits<T>::max() / T(4), std::numeric_limits<T>::denorm_min(),
                   T(0), T(4), std::nextafter(T(4), T(5)), T(-1e-20)};
  for (std::size_t k = 0; k < sizeof odd / sizeof odd[0]; ++k)
    r[static_cast<std::size_t>(3 * (96 + 3 * k))] = odd[k];
  std::vector<T> q(static_cast<std::size_t>(4 * n)), m(static_cast<std::size_t>(9 * n));
  eigrot::batch::rotvec_to_quat(r.data(), q.data(), n);
  eigrot::batch::rotvec_to_matrix(r.data(), m.data(), n);
  for (index_t i = 0; i < n; ++i) {
    CAPTURE(i);
    const Vec3<T> v = eigrot::load_vec(r.data() + 3 * i);
    T wq[4], wm[9];
    eigrot::store_quat(eigrot::rotvec_to_quat(v), wq);
    eigrot::store_mat(eigrot::rotvec_to_matrix(v), wm);
    for (int k = 0; k < 4; ++k) CHECK(same_bits(q[static_cast<std::size_t>(4 * i + k)], wq[k]));
    for (int k = 0; k < 9; ++k) CHECK(same_bits(m[static_cast<std::size_t>(9 * i + k)], wm[k]));
  }
}

TEST_CASE_TEMPLATE("axis-angle batches equal the single functions for any mix of paths", T,
                   EIGROT_SCALARS) {
  // blocks of 16: angles within |t| <= 4; one or two beyond (one by one); most
  // beyond (a block sincos); half turns; NaN, inf, 0 and 4 angles; a tail
  Rng rng = make_rng(79);
  const index_t n = 16 * 5 + 5;
  std::vector<T> ax(static_cast<std::size_t>(3 * n)), t(static_cast<std::size_t>(n));
  for (index_t i = 0; i < n; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    t[iu] = uniform<T>(rng, T(-3.9), T(3.9));
    if (i / 16 == 1 && (i % 16 == 3 || i % 16 == 12)) t[iu] = T(-6.5);
    if (i / 16 == 2 && i % 16 != 0) t[iu] = uniform<T>(rng, T(4.1), T(30));
    if (i / 16 == 3) t[iu] = (i % 2 ? T(1) : T(-1)) * pi<T>();
    const Vec3<T> u = uniform<T>(rng, T(0.2), T(5)) * random_unit<T>(rng);
    for (int k = 0; k < 3; ++k) ax[static_cast<std::size_t>(3 * i + k)] = u[k];
  }
  t[64] = std::numeric_limits<T>::quiet_NaN();
  t[65] = std::numeric_limits<T>::infinity();
  t[66] = T(0);
  t[67] = T(4);
  t[68] = std::nextafter(T(4), T(5));
  std::vector<T> q(static_cast<std::size_t>(4 * n)), m(static_cast<std::size_t>(9 * n));
  REQUIRE_FALSE(eigrot::batch::axis_angle_to_quat(ax.data(), 3, t.data(), 1, q.data(), n));
  REQUIRE_FALSE(eigrot::batch::axis_angle_to_matrix(ax.data(), 3, t.data(), 1, m.data(), n));
  for (index_t i = 0; i < n; ++i) {
    CAPTURE(i);
    const Vec3<T> u = eigrot::load_vec(ax.data() + 3 * i);
    const T ti = t[static_cast<std::size_t>(i)];
    T wq[4], wm[9];
    eigrot::store_quat(eigrot::axis_angle_to_quat(u, ti), wq);
    eigrot::store_mat(eigrot::axis_angle_to_matrix(u, ti), wm);
    for (int k = 0; k < 4; ++k) CHECK(same_bits(q[static_cast<std::size_t>(4 * i + k)], wq[k]));
    for (int k = 0; k < 9; ++k) CHECK(same_bits(m[static_cast<std::size_t>(9 * i + k)], wm[k]));
  }
}

// ---------------------------------------------------------------------------
// Non-finite input (issue #14): an infinite component gives NaN, as NaN does,
// in the single functions and in the batch kernels (which fall back to them).

TEST_CASE_TEMPLATE("quat_to_axis_angle / quat_to_rotvec: infinite components give NaN", T,
                   EIGROT_SCALARS) {
  const T inf = std::numeric_limits<T>::infinity();
  const Quat<T> cases[] = {Quat<T>(inf, 0, 0, 0), Quat<T>(-inf, 0, 0, 0),
                           Quat<T>(1, inf, 0, 0), Quat<T>(0, 0, -inf, 0),
                           Quat<T>(inf, inf, 0, 1)};
  std::vector<T> flat;
  for (const Quat<T>& q : cases) {
    Vec3<T> axis;
    T angle;
    eigrot::quat_to_axis_angle(q, axis, angle);
    CHECK(std::isnan(angle));
    CHECK(std::isnan(axis[0]));
    CHECK(std::isnan(eigrot::quat_to_rotvec(q)[0]));
    flat.insert(flat.end(), {q.w(), q.x(), q.y(), q.z()});
  }
  const auto n = static_cast<eigrot::index_t>(std::size(cases));
  std::vector<T> ax(3 * std::size(cases)), an(std::size(cases)), rv(3 * std::size(cases));
  eigrot::batch::quat_to_axis_angle(flat.data(), ax.data(), an.data(), n);
  eigrot::batch::quat_to_rotvec(flat.data(), rv.data(), n);
  for (std::size_t i = 0; i < std::size(cases); ++i) {
    CHECK(std::isnan(an[i]));
    CHECK(std::isnan(ax[3 * i]));
    CHECK(std::isnan(rv[3 * i]));
  }
}

TEST_CASE("float axis-angle, rotation-vector and matrix conversions: computed in double, "
          "rounded once, batch == single across widened chunks") {
  // issue #14: float data computed in double (eigrot::detail::work_t). The
  // forward conversions are then exactly the double results of the same data
  // rounded; the matrix extractions are within ~0.6 ulp of the double
  // extraction of the same data (float matrices count as rotations to float
  // precision, where the double extraction first takes the nearest
  // rotation). n = 150 spans three of the batch kernels' widened chunks.
  constexpr index_t n = 150;
  Rng rng = make_rng(1414);
  std::vector<double> ad = random_vecs<double>(rng, n, 2.0), td = random_angles<double>(rng, n);
  std::vector<float> axis(ad.begin(), ad.end()), angle(td.begin(), td.end());
  // rotations rounded to float (as float32 data is): within ~1 ulp of a rotation
  // (a float-arithmetic quat_to_matrix is off by up to ~3, and its polar factor's
  // quaternion, the double extraction, by up to ~2 ulp from its Shepperd one)
  const std::vector<double> md = random_matrices<double>(rng, n);
  std::vector<float> rv = buffer<float>(n, 3), mats(md.begin(), md.end());
  for (index_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      at(rv, 3 * i + k) = at(axis, 3 * i + k) * at(angle, i) / float(2);
  std::vector<float> m = buffer<float>(n, 9), q = buffer<float>(n, 4), r = buffer<float>(n, 9);
  std::vector<float> mq = buffer<float>(n, 4), mr = buffer<float>(n, 3);
  std::vector<float> ax = buffer<float>(n, 3), an = buffer<float>(n, 1);
  kb::axis_angle_to_matrix(axis.data(), 3, angle.data(), 1, m.data(), n);
  kb::axis_angle_to_quat(axis.data(), 3, angle.data(), 1, q.data(), n);
  kb::rotvec_to_matrix(rv.data(), r.data(), n);
  CHECK(kb::matrix_to_quat(mats.data(), mq.data(), n).count == 0);
  CHECK(kb::matrix_to_rotvec(mats.data(), mr.data(), n).count == 0);
  CHECK(kb::matrix_to_axis_angle(mats.data(), ax.data(), an.data(), n).count == 0);
  double worst = 0;
  for (index_t i = 0; i < n; ++i) {
    const Vec3<float> u = eigrot::load_vec(axis.data() + 3 * i), v = eigrot::load_vec(rv.data() + 3 * i);
    const float t = at(angle, i);
    const Mat3<float> M = eigrot::load_mat(mats.data() + 9 * i);
    // batch == single
    float e[9];
    eigrot::store_mat(eigrot::axis_angle_to_matrix(u, t), e);
    CHECK(equal(m.data() + 9 * i, e, 9));
    eigrot::store_quat(eigrot::axis_angle_to_quat(u, t), e);
    CHECK(equal(q.data() + 4 * i, e, 4));
    eigrot::store_mat(eigrot::rotvec_to_matrix(v), e);
    CHECK(equal(r.data() + 9 * i, e, 9));
    eigrot::store_quat(eigrot::matrix_to_quat(M), e);
    CHECK(equal(mq.data() + 4 * i, e, 4));
    eigrot::store_vec(eigrot::matrix_to_rotvec(M), e);
    CHECK(equal(mr.data() + 3 * i, e, 3));
    Vec3<float> axis1;
    float angle1;
    eigrot::matrix_to_axis_angle(M, axis1, angle1);
    eigrot::store_vec(axis1, e);
    CHECK(equal(ax.data() + 3 * i, e, 3));
    CHECK(at(an, i) == angle1);
    // the forward conversions: the double results rounded
    const Vec3<double> ud = u.cast<double>(), vd = v.cast<double>();
    CHECK(eigrot::axis_angle_to_matrix(u, t) ==
          eigrot::axis_angle_to_matrix(ud, double(t)).cast<float>());
    CHECK(eigrot::axis_angle_to_quat(u, t).coeffs() ==
          eigrot::axis_angle_to_quat(ud, double(t)).coeffs().cast<float>());
    CHECK(eigrot::rotvec_to_matrix(v) == eigrot::rotvec_to_matrix(vd).cast<float>());
    // the extractions: within ~0.6 ulp of the double extraction
    const Mat3<double> Md = M.cast<double>();
    const Quat<double> qd = eigrot::matrix_to_quat(Md);
    worst = std::max(worst, (eigrot::load_quat(mq.data() + 4 * i).coeffs().cast<double>() -
                             qd.coeffs()).cwiseAbs().maxCoeff());
    const Vec3<double> rd = eigrot::matrix_to_rotvec(Md);
    worst = std::max(worst, (eigrot::load_vec(mr.data() + 3 * i).cast<double>() - rd).norm() /
                                std::max(rd.norm(), 1e-30));
  }
  CHECK(worst < 7.5e-8);  // (float arithmetic: up to 2.4e-7)
}
