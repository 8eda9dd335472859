// Tests of eigrot/derivatives.hpp: Euler / opk / quaternion Jacobians against
// central differences of the eigrot functions, Euler rates, quaternion rates
// and integration (1e6 steps). The SO(3) Jacobians: test_so3.cpp; the batch
// kernels: batch/test_derivatives.cpp, batch/test_so3.cpp.
#include "eigrot/derivatives.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "helpers.hpp"

using namespace eigrot_test;
using eigrot::EulerSequence;
using eigrot::Frame;

namespace {

const char* const kSeqs[] = {"xyz", "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy",
                             "yzy", "zxz", "zyz", "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX",
                             "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ"};

}  // namespace

// ---------------------------------------------------------------------------
// Euler angles

TEST_CASE("euler_jacobian equals central differences of euler_to_matrix, all 24 forms") {
  const auto vals = uniform_values<double>(7, 60, -3.0, 3.0);
  for (const char* name : kSeqs) {
    const EulerSequence seq = *eigrot::parse_sequence(name);
    for (bool passive : {false, true}) {
      for (std::size_t n = 0; n + 2 < vals.size(); n += 3) {
        const Vec3<double> a(vals[n], vals[n + 1], n == 0 ? (seq.proper() ? 0.0 : M_PI / 2) : vals[n + 2]);
        const auto j = eigrot::euler_jacobian(a, seq, passive);
        for (int k = 0; k < 3; ++k) {
          Vec3<double> e = Vec3<double>::Zero();
          e[k] = 1e-5;
          const Mat3<double> num = (eigrot::euler_to_matrix(Vec3<double>(a + e), seq, passive) -
                                    eigrot::euler_to_matrix(Vec3<double>(a - e), seq, passive)) /
                                   2e-5;
          INFO(name, " passive ", passive, " k ", k);
          CHECK((j[static_cast<std::size_t>(k)] - num).cwiseAbs().maxCoeff() < 1e-9);
        }
      }
    }
  }
}

TEST_CASE("opk_jacobian reproduces Wolf's partial derivatives") {
  const Vec3<double> opk(0.3, -0.7, 1.9);
  const auto j = eigrot::opk_jacobian(opk);
  const Mat3<double> m = eigrot::opk_to_matrix(opk);
  const double so = std::sin(opk[0]), co = std::cos(opk[0]), sp = std::sin(opk[1]),
               cp = std::cos(opk[1]), sk = std::sin(opk[2]), ck = std::cos(opk[2]);
  Mat3<double> dphi;
  dphi << -sp * ck, so * cp * ck, -co * cp * ck, sp * sk, -so * cp * sk, co * cp * sk, cp, so * sp,
      -co * sp;
  CHECK((j[1] - dphi).cwiseAbs().maxCoeff() < 1e-15);
  for (int i = 0; i < 3; ++i) {
    CHECK(j[0](i, 0) == 0.0);
    CHECK(std::abs(j[0](i, 1) + m(i, 2)) < 1e-15);
    CHECK(std::abs(j[0](i, 2) - m(i, 1)) < 1e-15);
    CHECK(std::abs(j[2](0, i) - m(1, i)) < 1e-15);
    CHECK(std::abs(j[2](1, i) + m(0, i)) < 1e-15);
    CHECK(j[2](2, i) == 0.0);
  }
}

TEST_CASE_TEMPLATE("euler_rates inverts euler_rate_matrix, NaN at exact lock", T, EIGROT_SCALARS) {
  const T tol = std::is_same_v<T, float> ? T(1e-4) : T(1e-12);
  for (const char* name : kSeqs) {
    const EulerSequence seq = *eigrot::parse_sequence(name);
    for (Frame fr : {Frame::body, Frame::space}) {
      const Vec3<T> a(T(0.4), seq.proper() ? T(1.1) : T(0.5), T(-0.9)), rates(T(0.3), T(-1), T(2));
      const Mat3<T> e = eigrot::euler_rate_matrix(a, seq, fr);
      const T det = e.determinant();
      CHECK(std::abs(std::abs(det) - (seq.proper() ? std::sin(a[1]) : std::cos(a[1]))) <= tol);
      const Vec3<T> back = eigrot::euler_rates(a, Vec3<T>(e * rates), seq, fr);
      CHECK((back - rates).cwiseAbs().maxCoeff() <= tol);
      // exactly at lock (to working precision): outer rates NaN, middle finite
      const Vec3<T> lock(T(0.4), seq.proper() ? T(0) : T(M_PI / 2), T(-0.9));
      T d = -1;
      const Vec3<T> r = eigrot::euler_rates(lock, Vec3<T>(T(1), T(2), T(3)), seq, fr, &d);
      CHECK(std::isnan(r[0]));
      CHECK(std::isfinite(r[1]));
      CHECK(std::isnan(r[2]));
      CHECK(d <= T(1e-6));
    }
  }
}

// ---------------------------------------------------------------------------
// Quaternions

TEST_CASE("quaternion Jacobians equal central differences") {
  const Quat<double> q(0.8, -0.3, 0.5, 1.1);  // not unit
  const Vec3<double> v(0.3, -2.0, 1.5);
  const auto j = eigrot::quat_to_matrix_jacobian(q);
  eigrot::Mat34<double> dq;
  Mat3<double> dv;
  eigrot::quat_rotate_jacobian(q, v, dq, dv);
  for (int k = 0; k < 4; ++k) {
    Eigen::Vector4d e = Eigen::Vector4d::Zero();
    e[k] = 1e-6;
    Quat<double> qp = q, qm = q;
    qp.coeffs() += Eigen::Vector4d(e[1], e[2], e[3], e[0]);
    qm.coeffs() -= Eigen::Vector4d(e[1], e[2], e[3], e[0]);
    const Mat3<double> num = (eigrot::quat_to_matrix(qp) - eigrot::quat_to_matrix(qm)) / 2e-6;
    CHECK((j[static_cast<std::size_t>(k)] - num).cwiseAbs().maxCoeff() < 1e-8);
    const Vec3<double> numv = (eigrot::quat_rotate(qp, v) - eigrot::quat_rotate(qm, v)) / 2e-6;
    CHECK((dq.col(k) - numv).cwiseAbs().maxCoeff() < 1e-8);
  }
  CHECK((dv - eigrot::quat_to_matrix(q)).cwiseAbs().maxCoeff() < 1e-15);
  eigrot::Mat4<double> dp4, dq4;
  const Quat<double> p(0.1, 0.7, -0.2, 0.4);
  eigrot::quat_multiply_jacobian(p, q, dp4, dq4);
  const Eigen::Vector4d pq(p.w(), p.x(), p.y(), p.z()), qq(q.w(), q.x(), q.y(), q.z());
  const Quat<double> prod = p * q;
  const Eigen::Vector4d want(prod.w(), prod.x(), prod.y(), prod.z());
  CHECK((dq4 * qq - want).cwiseAbs().maxCoeff() < 1e-15);
  CHECK((dp4 * pq - want).cwiseAbs().maxCoeff() < 1e-15);
}

TEST_CASE_TEMPLATE("quat_rate and angular_velocity are inverse in both frames", T, EIGROT_SCALARS) {
  const T tol = std::is_same_v<T, float> ? T(1e-6) : T(1e-14);
  const Quat<T> q = Quat<T>(T(0.8), T(-0.3), T(0.5), T(1.1)).normalized();
  const Vec3<T> w(T(0.4), T(-2), T(1));
  for (Frame fr : {Frame::body, Frame::space}) {
    const Quat<T> qd = eigrot::quat_rate(q, w, fr);
    CHECK((eigrot::angular_velocity(q, qd, fr) - w).cwiseAbs().maxCoeff() <= tol);
  }
  // space omega = R(q) body omega
  const Vec3<T> ws = eigrot::angular_velocity(q, eigrot::quat_rate(q, w, Frame::body), Frame::space);
  CHECK((ws - eigrot::quat_rotate(q, w)).cwiseAbs().maxCoeff() <= tol);
}

TEST_CASE("quat_integrate: 1e6 steps keep |q| = 1 to rounding and match the closed form") {
  const Quat<double> q0 = Quat<double>(0.9, 0.1, -0.3, 0.2).normalized();
  const Vec3<double> w(0.3, -1.1, 0.7);
  const double dt = 1e-4;
  // a tenth of the steps under the sanitizers (sweep): the drift of |q| is measured over
  // the full 1e6 in the optimised run
  const int n = static_cast<int>(sweep(1000000));
  for (Frame fr : {Frame::body, Frame::space}) {
    Quat<double> q = q0;
    double worst = 0;
    for (int i = 0; i < n; ++i) {
      q = eigrot::quat_integrate(q, w, dt, fr);
      worst = std::max(worst, std::abs(q.norm() - 1.0));
    }
    CHECK(worst <= 4e-16);
    const Quat<double> e = eigrot::rotvec_to_quat(Vec3<double>(w * (n * dt)));
    const Quat<double> want = fr == Frame::body ? Quat<double>(q0 * e) : Quat<double>(e * q0);
    const double d = std::min((q.coeffs() - want.coeffs()).cwiseAbs().maxCoeff(),
                              (q.coeffs() + want.coeffs()).cwiseAbs().maxCoeff());
    CHECK(d < 1e-10);
  }
}
