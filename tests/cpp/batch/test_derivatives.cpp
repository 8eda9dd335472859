// Tests of eigrot/batch/derivatives.hpp: the Euler / quaternion Jacobian,
// quaternion integration and Euler-rate kernels equal the single functions of
// eigrot/derivatives.hpp bit for bit (zero quaternions counted and NaN,
// omega broadcast with step 0). Float and double.
#include "eigrot/batch/derivatives.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <type_traits>
#include <vector>

#include "eigrot/derivatives.hpp"
#include "helpers.hpp"

using namespace eigrot_test;
using eigrot::EulerSequence;
using eigrot::Frame;
using eigrot::index_t;

TEST_CASE_TEMPLATE("batch kernels equal the single-rotation functions bit for bit", T,
                   EIGROT_SCALARS) {
  const index_t n = 37;
  const auto a = uniform_values<T>(11, 3 * n, -3.0, 3.0);
  const auto q = uniform_values<T>(12, 4 * n, -1.0, 1.0);
  std::vector<T> out(36 * n), out2(16 * n);
  const EulerSequence seq = *eigrot::parse_sequence("ZYX");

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

TEST_CASE_TEMPLATE("euler_jacobian: short batches (element by element) equal long ones bit for bit",
                   T, EIGROT_SCALARS) {
  const index_t num = 2 * eigrot::batch::detail::kBlock + 3;
  const auto vals = uniform_values<T>(23, 3 * num, -3.0, 3.0);
  const char* names[] = {"z", "X", "xy", "ZX", "xyz", "ZYX", "zxz", "YXY"};
  const index_t short_n = eigrot::batch::detail::kBlock / 2 - 1;
  for (const char* name : names) {
    const eigrot::EulerAxes ax = *eigrot::parse_axes(name);
    const auto k = static_cast<std::size_t>(ax.count);
    for (bool passive : {false, true}) {
      INFO(name, " passive ", passive);
      std::vector<T> lng(9 * k * static_cast<std::size_t>(num), T(-7));
      eigrot::batch::euler_jacobian(vals.data(), lng.data(), num, ax, passive);
      for (index_t n = 1; n <= short_n; ++n) {
        CAPTURE(n);
        const auto m = 9 * k * static_cast<std::size_t>(n);
        std::vector<T> sht(m + 1, T(-7));
        eigrot::batch::euler_jacobian(vals.data(), sht.data(), n, ax, passive);
        CHECK(std::memcmp(sht.data(), lng.data(), m * sizeof(T)) == 0);
        CHECK(sht[m] == T(-7));  // nothing written beyond the n elements
      }
    }
  }
}
