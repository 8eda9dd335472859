// Tests of eigrot/so3.hpp, eigrot/derivatives.hpp and their batch kernels
// (eigrot/batch/so3.hpp, eigrot/batch/derivatives.hpp): SO(3) Jacobians
// against their series summed in long double, Euler / opk / quaternion
// Jacobians against central differences of the eigrot functions, Euler rates,
// quaternion rates and integration (1e6 steps), batch == single bit for bit.
#include "eigrot/batch/derivatives.hpp"
#include "eigrot/batch/so3.hpp"
#include "eigrot/derivatives.hpp"
#include "eigrot/so3.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "helpers.hpp"

using namespace eigrot_test;
using eigrot::EulerSequence;
using eigrot::Frame;
using eigrot::index_t;

namespace {

using LMat = Eigen::Matrix<long double, 3, 3>;

/// J_r = sum_k (-[r]_x)^k / (k+1)!, J_l with +[r]_x, in long double.
LMat series_jacobian(const Vec3<double>& r, bool right) {
  LMat k;
  const long double x = r[0], y = r[1], z = r[2];
  k << 0, -z, y, z, 0, -x, -y, x, 0;
  if (right) k = -k;
  LMat term = LMat::Identity(), sum = LMat::Identity();
  for (int n = 1; n < 200; ++n) {
    term = (term * k) / static_cast<long double>(n + 1);
    sum += term;
    if (term.cwiseAbs().maxCoeff() < 1e-30L) break;
  }
  return sum;
}

Vec3<double> direction(unsigned seed) {
  const auto v = uniform_values<double>(seed, 3, -1.0, 1.0);
  return Vec3<double>(v[0], v[1], v[2]).normalized();
}

const char* const kSeqs[] = {"xyz", "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy",
                             "yzy", "zxz", "zyz", "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX",
                             "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ"};

}  // namespace

// ---------------------------------------------------------------------------
// so(3)

TEST_CASE_TEMPLATE("so3_hat and so3_vee", T, EIGROT_SCALARS) {
  const Vec3<T> v(T(1), T(-2), T(3)), w(T(0.5), T(4), T(-1));
  const Mat3<T> s = eigrot::so3_hat(v);
  CHECK((s * w - v.cross(w)).cwiseAbs().maxCoeff() == T(0));
  CHECK(eigrot::so3_vee(s) == v);
  Mat3<T> a = s;
  a(0, 0) = std::numeric_limits<T>::quiet_NaN();
  CHECK(eigrot::so3_vee(a).hasNaN());
}

TEST_CASE("SO(3) Jacobians match their series to 1e-14 of the terms from |r| = 1e-12 to 12") {
  double worst = 0;
  unsigned seed = 1;
  for (double t = 1e-12; t < 12.6; t *= 1.5) {
    const Vec3<double> r = t * direction(seed++);
    const LMat jr = series_jacobian(r, true), jl = series_jacobian(r, false);
    const Mat3<double> got[4] = {eigrot::so3_right_jacobian(r), eigrot::so3_left_jacobian(r),
                                 eigrot::so3_right_jacobian_inverse(r),
                                 eigrot::so3_left_jacobian_inverse(r)};
    const bool near_2pi = std::abs(t - 2 * M_PI) < 0.3 || std::abs(t - 4 * M_PI) < 0.3;
    const LMat want[4] = {jr, jl, near_2pi ? jr : LMat(jr.inverse()),
                          near_2pi ? jl : LMat(jl.inverse())};
    for (int k = 0; k < 4; ++k) {
      if (k >= 2 && near_2pi) continue;
      const LMat dev = want[k] - LMat::Identity();
      const long double scale = std::max(dev.cwiseAbs().maxCoeff(), 1e-300L);
      const long double err = (got[k].cast<long double>() - want[k]).cwiseAbs().maxCoeff();
      // the entries near 1 carry their own rounding (1.1e-16)
      worst = std::max(worst, double((err - 1.2e-16L * want[k].cwiseAbs().maxCoeff()) / scale));
    }
  }
  CHECK(worst <= 1e-14);
}

TEST_CASE_TEMPLATE("SO(3) Jacobians: identities and the first-order property", T, EIGROT_SCALARS) {
  const T tol = std::is_same_v<T, float> ? T(2e-6) : T(2e-14);
  for (unsigned seed = 0; seed < 20; ++seed) {
    const Vec3<T> r = (0.3 * double(seed) * direction(seed + 100)).template cast<T>();
    const Mat3<T> jr = eigrot::so3_right_jacobian(r), jl = eigrot::so3_left_jacobian(r);
    CHECK((jl - eigrot::so3_right_jacobian(Vec3<T>(-r))).cwiseAbs().maxCoeff() <= tol);
    CHECK((jl - jr.transpose()).cwiseAbs().maxCoeff() <= tol);
    if (std::abs(r.norm() - T(2 * M_PI)) > T(0.3)) {
      CHECK((jr * eigrot::so3_right_jacobian_inverse(r) - Mat3<T>::Identity()).cwiseAbs().maxCoeff()
            <= 10 * tol);
      CHECK((jl * eigrot::so3_left_jacobian_inverse(r) - Mat3<T>::Identity()).cwiseAbs().maxCoeff()
            <= 10 * tol);
    }
  }
  if constexpr (std::is_same_v<T, double>) {
    const Vec3<double> r(0.4, -1.7, 2.2), d(1e-5, -3e-5, 2e-5);
    const Mat3<double> lhs = eigrot::rotvec_to_matrix(Vec3<double>(r + d));
    const Mat3<double> right = eigrot::rotvec_to_matrix(r) *
                               eigrot::rotvec_to_matrix(Vec3<double>(eigrot::so3_right_jacobian(r) * d));
    const Mat3<double> left = eigrot::rotvec_to_matrix(Vec3<double>(eigrot::so3_left_jacobian(r) * d)) *
                              eigrot::rotvec_to_matrix(r);
    CHECK((lhs - right).cwiseAbs().maxCoeff() < 1e-9);  // O(|d|^2) ~ 1e-9
    CHECK((lhs - left).cwiseAbs().maxCoeff() < 1e-9);
  }
  // at 0: the identity; at 2 pi: finite, huge inverse
  CHECK(eigrot::so3_right_jacobian_inverse(Vec3<T>(Vec3<T>::Zero())) == Mat3<T>::Identity());
  const Mat3<T> big = eigrot::so3_right_jacobian_inverse(Vec3<T>(T(2 * M_PI), T(0), T(0)));
  CHECK(big.allFinite());
  CHECK(big.cwiseAbs().maxCoeff() > T(1e6));
}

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
  const int n = 1000000;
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

// ---------------------------------------------------------------------------
// Batch kernels

TEST_CASE_TEMPLATE("batch kernels equal the single-rotation functions bit for bit", T,
                   EIGROT_SCALARS) {
  const index_t n = 37;
  const auto a = uniform_values<T>(11, 3 * n, -3.0, 3.0);
  const auto q = uniform_values<T>(12, 4 * n, -1.0, 1.0);
  std::vector<T> out(36 * n), out2(16 * n);
  const EulerSequence seq = *eigrot::parse_sequence("ZYX");

  eigrot::batch::so3_jacobian(a.data(), out.data(), n, eigrot::So3Jacobian::left_inverse);
  for (index_t i = 0; i < n; ++i) {
    const Mat3<T> m = eigrot::so3_left_jacobian_inverse(eigrot::load_vec(a.data() + 3 * i));
    CHECK(std::memcmp(m.data(), eigrot::load_mat(out.data() + 9 * i).data(), 9 * sizeof(T)) == 0);
  }
  eigrot::batch::euler_jacobian(a.data(), out.data(), n, seq, true);
  for (index_t i = 0; i < n; ++i) {
    const auto j = eigrot::euler_jacobian(eigrot::load_vec(a.data() + 3 * i), seq, true);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 3; ++k)
          CHECK(out[static_cast<std::size_t>(27 * i + 9 * r + 3 * c + k)] ==
                j[static_cast<std::size_t>(k)](r, c));
  }
  std::vector<T> qz = q;
  for (int k = 0; k < 4; ++k) qz[static_cast<std::size_t>(4 * 5 + k)] = T(0);  // element 5 zero
  for (int k = 0; k < 4; ++k) qz[static_cast<std::size_t>(4 * 9 + k)] = T(0);
  const eigrot::BatchStatus st = eigrot::batch::quat_to_matrix_jacobian(qz.data(), out.data(), n);
  CHECK(st.count == 2);
  CHECK(st.first == 5);
  CHECK(std::isnan(out[36 * 5]));
  const auto j0 = eigrot::quat_to_matrix_jacobian(eigrot::load_quat(qz.data()));
  CHECK(out[1] == j0[1](0, 0));
  // broadcasting one omega (step 0) over the batch
  const T w[3] = {T(0.1), T(-0.2), T(0.3)};
  std::vector<T> dts(static_cast<std::size_t>(n), T(0.5));
  const eigrot::BatchStatus s2 =
      eigrot::batch::quat_integrate(q.data(), 4, w, 0, dts.data(), 1, out.data(), n, Frame::space);
  CHECK(!s2);
  for (index_t i = 0; i < n; ++i) {
    const Quat<T> want = eigrot::quat_integrate(eigrot::load_quat(q.data() + 4 * i),
                                                eigrot::load_vec(w), T(0.5), Frame::space);
    CHECK(out[static_cast<std::size_t>(4 * i)] == want.w());
    CHECK(out[static_cast<std::size_t>(4 * i + 3)] == want.z());
  }
  eigrot::BatchStatus g;
  eigrot::batch::euler_rates(a.data(), 3, w, 0, out.data(), n, seq, Frame::body, T(1e-6), g);
  CHECK(!g);
  const Vec3<T> r0 = eigrot::euler_rates(eigrot::load_vec(a.data()), eigrot::load_vec(w), seq);
  CHECK(out[0] == r0[0]);
  CHECK(out[2] == r0[2]);
}

TEST_CASE_TEMPLATE("euler_jacobian of 1 and 2 axes: central differences, batch == single", T,
                   EIGROT_SCALARS) {
  const index_t n = 37;
  const auto vals = uniform_values<T>(17, 2 * n, -3.0, 3.0);
  const char* names[] = {"x", "Y", "z", "xy", "YZ", "zx", "XZ", "yx", "ZY"};
  for (const char* name : names) {
    const eigrot::EulerAxes ax = *eigrot::parse_axes(name);
    const int k = ax.count;
    for (bool passive : {false, true}) {
      std::vector<T> out(static_cast<std::size_t>(9 * k * n), T(-7));
      eigrot::batch::euler_jacobian(vals.data(), out.data(), n, ax, passive);
      for (index_t i = 0; i < n; ++i) {
        const T* a = vals.data() + k * i;
        INFO(name, " passive ", passive, " i ", i);
        // the single function, and central differences of euler_to_matrix (in double)
        auto jac = [&](int p, int r, int c) -> T {
          if (k == 1) return eigrot::euler_jacobian(Eigen::Matrix<T, 1, 1>(a[0]), ax, passive)
              [static_cast<std::size_t>(p)](r, c);
          return eigrot::euler_jacobian(Eigen::Matrix<T, 2, 1>(a[0], a[1]), ax, passive)
              [static_cast<std::size_t>(p)](r, c);
        };
        auto mat = [&](double d0, double d1) -> Mat3<double> {
          if (k == 1)
            return eigrot::euler_to_matrix(Eigen::Matrix<double, 1, 1>(double(a[0]) + d0), ax,
                                           passive);
          return eigrot::euler_to_matrix(
              Eigen::Matrix<double, 2, 1>(double(a[0]) + d0, double(a[1]) + d1), ax, passive);
        };
        for (int p = 0; p < k; ++p) {
          const double h = 1e-5;
          const Mat3<double> num =
              (mat(p == 0 ? h : 0, p == 1 ? h : 0) - mat(p == 0 ? -h : 0, p == 1 ? -h : 0)) /
              (2 * h);
          for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) {
              const T got = out[static_cast<std::size_t>(9 * k * i + 3 * k * r + k * c + p)];
              CHECK(got == jac(p, r, c));
              CHECK(std::abs(double(got) - num(r, c)) < (std::is_same<T, float>::value ? 2e-6 : 1e-9));
            }
        }
      }
    }
  }
}
