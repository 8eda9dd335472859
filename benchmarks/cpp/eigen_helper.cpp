// eigen_helper.cpp - Eigen's own Geometry conversions over raw arrays, for
// benchmarks/accuracy.py (loaded with ctypes). Arrays use eigrot's layout:
// quaternions [w, x, y, z], matrices row-major, axis-angle as [x, y, z, angle];
// the conversions are the ones an Eigen user writes (Quaternion(Matrix3),
// AngleAxis, q * v, eulerAngles, products of AngleAxis for Euler angles).
//
//   int eigen_op(const char* op, int is_float, long n, const void* a,
//                const void* b, void* out, int i, int j, int k)
// returns 0, or -1 for an unknown op. (i, j, k): Eigen's Euler axes.
#include <Eigen/Geometry>

#include <cmath>
#include <cstring>

namespace {

template <class T>
using Mat3 = Eigen::Matrix<T, 3, 3>;
template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T>
using Quat = Eigen::Quaternion<T>;

template <class T>
Quat<T> lq(const T* p) {
  return Quat<T>(p[0], p[1], p[2], p[3]);
}
template <class T>
void sq(const Quat<T>& q, T* p) {
  p[0] = q.w(), p[1] = q.x(), p[2] = q.y(), p[3] = q.z();
}
template <class T>
Mat3<T> lm(const T* p) {
  Mat3<T> m;
  m << p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8];
  return m;
}
template <class T>
void sm(const Mat3<T>& m, T* p) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p[3 * r + c] = m(r, c);
}
template <class T>
Vec3<T> lv(const T* p) {
  return Vec3<T>(p[0], p[1], p[2]);
}
template <class T>
void sv(const Vec3<T>& v, T* p) {
  p[0] = v[0], p[1] = v[1], p[2] = v[2];
}
template <class T>
void saa(const Eigen::AngleAxis<T>& aa, T* p) {
  sv<T>(aa.axis(), p);
  p[3] = aa.angle();
}
/// AngleAxis of a rotation vector (angle |r|, axis r / |r|; x axis at 0).
template <class T>
Eigen::AngleAxis<T> aa_of_rotvec(const Vec3<T>& r) {
  const T n = r.norm();
  if (n == T(0)) return Eigen::AngleAxis<T>(T(0), Vec3<T>::UnitX());
  return Eigen::AngleAxis<T>(n, r / n);
}

template <class T>
int run(const char* op, long n, const T* a, const T* b, T* o, int i, int j, int k) {
  const auto is = [op](const char* s) { return std::strcmp(op, s) == 0; };
  using AA = Eigen::AngleAxis<T>;
  if (is("quat_to_matrix")) {
    for (long e = 0; e < n; ++e) sm<T>(lq(a + 4 * e).toRotationMatrix(), o + 9 * e);
  } else if (is("matrix_to_quat")) {
    for (long e = 0; e < n; ++e) sq<T>(Quat<T>(lm(a + 9 * e)), o + 4 * e);
  } else if (is("axis_angle_to_matrix")) {  // a: axis, b: angle
    for (long e = 0; e < n; ++e) sm<T>(AA(b[e], lv(a + 3 * e)).toRotationMatrix(), o + 9 * e);
  } else if (is("axis_angle_to_quat")) {
    for (long e = 0; e < n; ++e) sq<T>(Quat<T>(AA(b[e], lv(a + 3 * e))), o + 4 * e);
  } else if (is("matrix_to_axis_angle")) {
    for (long e = 0; e < n; ++e) saa<T>(AA(lm(a + 9 * e)), o + 4 * e);
  } else if (is("quat_to_axis_angle")) {
    for (long e = 0; e < n; ++e) saa<T>(AA(lq(a + 4 * e)), o + 4 * e);
  } else if (is("rotvec_to_matrix")) {
    for (long e = 0; e < n; ++e) sm<T>(aa_of_rotvec(lv(a + 3 * e)).toRotationMatrix(), o + 9 * e);
  } else if (is("rotvec_to_quat")) {
    for (long e = 0; e < n; ++e) sq<T>(Quat<T>(aa_of_rotvec(lv(a + 3 * e))), o + 4 * e);
  } else if (is("matrix_to_rotvec")) {
    for (long e = 0; e < n; ++e) {
      const AA aa(lm(a + 9 * e));
      sv<T>(aa.angle() * aa.axis(), o + 3 * e);
    }
  } else if (is("quat_to_rotvec")) {
    for (long e = 0; e < n; ++e) {
      const AA aa(lq(a + 4 * e));
      sv<T>(aa.angle() * aa.axis(), o + 3 * e);
    }
  } else if (is("quat_multiply")) {
    for (long e = 0; e < n; ++e) sq<T>(lq(a + 4 * e) * lq(b + 4 * e), o + 4 * e);
  } else if (is("quat_rotate")) {
    for (long e = 0; e < n; ++e) sv<T>(lq(a + 4 * e) * lv(b + 3 * e), o + 3 * e);
  } else if (is("euler_to_matrix")) {  // intrinsic (i, j, k)
    for (long e = 0; e < n; ++e) {
      const T* t = a + 3 * e;
      const Quat<T> q = AA(t[0], Vec3<T>::Unit(i)) * AA(t[1], Vec3<T>::Unit(j)) * AA(t[2], Vec3<T>::Unit(k));
      sm<T>(q.toRotationMatrix(), o + 9 * e);
    }
  } else if (is("euler_to_quat")) {
    for (long e = 0; e < n; ++e) {
      const T* t = a + 3 * e;
      sq<T>(AA(t[0], Vec3<T>::Unit(i)) * AA(t[1], Vec3<T>::Unit(j)) * AA(t[2], Vec3<T>::Unit(k)), o + 4 * e);
    }
  } else if (is("quat_to_euler")) {
    for (long e = 0; e < n; ++e) sv<T>(lq(a + 4 * e).toRotationMatrix().eulerAngles(i, j, k), o + 3 * e);
  } else if (is("matrix_to_euler")) {
    for (long e = 0; e < n; ++e) sv<T>(lm(a + 9 * e).eulerAngles(i, j, k), o + 3 * e);
  } else {
    return -1;
  }
  return 0;
}

}  // namespace

extern "C" int eigen_op(const char* op, int is_float, long n, const void* a, const void* b, void* out,
                        int i, int j, int k) {
  if (is_float)
    return run<float>(op, n, static_cast<const float*>(a), static_cast<const float*>(b), static_cast<float*>(out),
                      i, j, k);
  return run<double>(op, n, static_cast<const double*>(a), static_cast<const double*>(b),
                     static_cast<double*>(out), i, j, k);
}
