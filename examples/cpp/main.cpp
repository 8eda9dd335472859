// eigrot_example - a few conversions with eigrot's C++ API.
//
// Prints one result per line as `name: v1 v2 ...` with 17 significant digits
// (matrices row by row), so that a script can parse the output and compare it
// with the Python package (tests/test_cpp_consumer.py does).
#include <eigrot/eigrot.hpp>

#include <cstdio>
#include <vector>

namespace {
void print(const char* name, const double* v, int n) {
  std::printf("%s:", name);
  for (int i = 0; i < n; ++i) std::printf(" %.17g", v[i]);
  std::printf("\n");
}
void print(const char* name, const Eigen::Matrix3d& m) {
  double a[9];
  eigrot::store_mat(m, a);  // row-major, as numpy
  print(name, a, 9);
}
void print(const char* name, const Eigen::Quaterniond& q) {
  double a[4];
  eigrot::store_quat(q, a);  // [w, x, y, z]; Eigen's q.coeffs() would be [x, y, z, w]
  print(name, a, 4);
}
void print(const char* name, const Eigen::Vector3d& v) { print(name, v.data(), 3); }
}  // namespace

int main() {
  std::printf("version: %s\n", EIGROT_VERSION_STRING);

  // A quaternion, scalar first: Eigen's constructor takes (w, x, y, z).
  const Eigen::Quaterniond q(0.5, 0.5, -0.5, 0.5);
  print("quat_to_matrix", eigrot::quat_to_matrix(q));
  const Eigen::Vector3d v(1.0, 2.0, 3.0);
  print("quat_rotate", eigrot::quat_rotate(q, v));

  // Axis-angle: 120 degrees about (1, 1, 1), and back from the matrix.
  const Eigen::Vector3d axis(1.0, 1.0, 1.0);
  const double angle = 2.0943951023931957;
  const Eigen::Matrix3d m = eigrot::axis_angle_to_matrix(axis, angle);
  print("axis_angle_to_matrix", m);
  print("axis_angle_to_quat", eigrot::axis_angle_to_quat(axis, angle));
  print("matrix_to_quat", eigrot::matrix_to_quat(m));
  Eigen::Vector3d axis_out;
  double angle_out;
  eigrot::matrix_to_axis_angle(m, axis_out, angle_out);
  print("matrix_to_axis_angle.axis", axis_out);
  print("matrix_to_axis_angle.angle", &angle_out, 1);

  // Rotation vectors.
  const Eigen::Vector3d r(0.1, -0.2, 0.3);
  print("rotvec_to_matrix", eigrot::rotvec_to_matrix(r));
  print("rotvec_to_quat", eigrot::rotvec_to_quat(r));
  print("matrix_to_rotvec", eigrot::matrix_to_rotvec(eigrot::rotvec_to_matrix(r)));

  // Elementary rotations, active and passive (the transpose).
  print("elementary_matrix.x", eigrot::elementary_matrix(eigrot::Axis::x, 0.25));
  print("elementary_matrix.x.passive", eigrot::elementary_matrix(eigrot::Axis::x, 0.25, true));

  // Euler angles: a sequence is parsed once from scipy's string (upper case
  // intrinsic, lower case extrinsic); parse_sequence returns std::nullopt for
  // an invalid one.
  const eigrot::EulerSequence zyx = *eigrot::parse_sequence("ZYX");
  const eigrot::EulerSequence xzx = *eigrot::parse_sequence("xzx");
  const Eigen::Vector3d ypr(0.3, -0.4, 1.9);  // yaw, pitch, roll
  const Eigen::Matrix3d me = eigrot::euler_to_matrix(ypr, zyx);
  print("euler_to_matrix.ZYX", me);
  print("euler_to_matrix.ZYX.passive", eigrot::euler_to_matrix(ypr, zyx, true));
  print("euler_to_quat.ZYX", eigrot::euler_to_quat(ypr, zyx));
  print("matrix_to_euler.xzx", eigrot::matrix_to_euler(me, xzx));
  print("quat_to_euler.xzx", eigrot::quat_to_euler(eigrot::euler_to_quat(ypr, zyx), xzx));

  // Omega-phi-kappa (Wolf's object-to-image matrix M_z(kappa) M_y(phi) M_x(omega)).
  const Eigen::Vector3d opk(2.5, 0.2, -1.2);  // omega beyond 90 degrees
  const Eigen::Matrix3d mo = eigrot::opk_to_matrix(opk);
  print("opk_to_matrix", mo);
  print("opk_to_quat", eigrot::opk_to_quat(opk));
  print("matrix_to_opk", eigrot::matrix_to_opk(mo));
  print("quat_to_opk", eigrot::quat_to_opk(eigrot::opk_to_quat(opk)));
  // At phi = 90 degrees only omega + kappa is determined: kappa comes back 0
  // and the gimbal-lock flag is set.
  bool lock = false;
  const Eigen::Vector3d locked =
      eigrot::matrix_to_opk(eigrot::opk_to_matrix(Eigen::Vector3d(0.4, 1.5707963267948966, 0.3)),
                            &lock);
  print("matrix_to_opk.phi90", locked);
  std::printf("matrix_to_opk.phi90.gimbal_lock: %d\n", lock ? 1 : 0);

  // A batch kernel over contiguous [w, x, y, z] arrays: one quaternion
  // (step 0, broadcast) times three.
  const double p[4] = {0.5, 0.5, 0.5, 0.5};
  const std::vector<double> qs = {1, 0, 0, 0, 0, 1, 0, 0, 0.6, 0, 0.8, 0};
  std::vector<double> out(qs.size());
  eigrot::batch::quat_multiply(p, 0, qs.data(), 4, out.data(), 3);
  print("batch.quat_multiply", out.data(), static_cast<int>(out.size()));

  // Batch kernels report bad input instead of throwing: a zero quaternion.
  const double zero_and_unit[8] = {0, 0, 0, 0, 1, 0, 0, 0};
  double mats[18];
  const eigrot::BatchStatus st = eigrot::batch::quat_to_matrix(zero_and_unit, mats, 2);
  std::printf("batch.quat_to_matrix.status: %td %td\n", st.count, st.first);
  return 0;
}
