// Tests of eigrot/batch/euler.hpp: the Euler and omega-phi-kappa batch
// kernels equal the single-rotation functions bit for bit (blocks of every
// length, short batches, any finite matrix with check = false); statuses:
// non-rotations and zero quaternions reported, gimbal lock counted, NaN in
// any entry gives NaN. Float and double.
#include "eigrot/batch/euler.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "eigrot/euler.hpp"
#include "batch_helpers.hpp"
#include "euler_helpers.hpp"
#include "helpers.hpp"

using namespace eigrot_test;
using eigrot::BatchStatus;
using eigrot::EulerSequence;
using eigrot::index_t;
namespace kb = eigrot::batch;
namespace {
template <class T>
std::vector<T> rotations(Rng& rng, index_t n) {
  std::vector<T> v(static_cast<std::size_t>(9 * n));
  for (index_t i = 0; i < n; ++i)
    eigrot::store_mat(eigrot::quat_to_matrix(random_quat<T>(rng)), v.data() + 9 * i);
  return v;
}
template <class T>
bool all_finite(const T* p, int k) {
  for (int i = 0; i < k; ++i)
    if (!std::isfinite(p[i])) return false;
  return true;
}
}  // namespace

TEST_CASE_TEMPLATE("batch::euler_to_matrix / euler_to_quat / opk equal the single functions", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(157);
  constexpr index_t num = 23;
  std::vector<T> ang(static_cast<std::size_t>(3 * num));
  for (auto& x : ang) x = uniform<T>(rng, -T(4), T(4));
  for (const Form& f : all_forms()) {
    for (bool passive : {false, true}) {
      std::vector<T> m(static_cast<std::size_t>(9 * num), T(-7));
      std::vector<T> q(static_cast<std::size_t>(4 * num), T(-7));
      kb::euler_to_matrix(ang.data(), m.data(), num, f.seq, passive);
      kb::euler_to_quat(ang.data(), q.data(), num, f.seq, passive);
      for (index_t i = 0; i < num; ++i) {
        const Vec3<T> a = eigrot::load_vec(ang.data() + 3 * i);
        CHECK(eigrot::load_mat(m.data() + 9 * i) == eigrot::euler_to_matrix(a, f.seq, passive));
        CHECK(eigrot::load_quat(q.data() + 4 * i).coeffs() ==
              eigrot::euler_to_quat(a, f.seq, passive).coeffs());
      }
    }
  }
  std::vector<T> m(static_cast<std::size_t>(9 * num)), q(static_cast<std::size_t>(4 * num));
  kb::opk_to_matrix(ang.data(), m.data(), num);
  kb::opk_to_quat(ang.data(), q.data(), num);
  for (index_t i = 0; i < num; ++i) {
    const Vec3<T> a = eigrot::load_vec(ang.data() + 3 * i);
    CHECK(eigrot::load_mat(m.data() + 9 * i) == eigrot::opk_to_matrix(a));
    CHECK(eigrot::load_quat(q.data() + 4 * i).coeffs() == eigrot::opk_to_quat(a).coeffs());
  }
  // n = 0 writes nothing
  std::vector<T> untouched(9, T(-7));
  kb::euler_to_matrix(ang.data(), untouched.data(), 0, seq_of("xyz"), false);
  CHECK(untouched == std::vector<T>(9, T(-7)));
}

TEST_CASE_TEMPLATE("batch::matrix_to_euler: non-rotations with check, gimbal count, NaN", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(163);
  constexpr index_t num = 16;
  for (const Form& f : all_forms()) {
    CAPTURE(f.name);
    std::vector<T> m = rotations<T>(rng, num);
    // non-rotations at 2 (reflection), 5 (scaled), 6 (garbage)
    Mat3<T> refl = Mat3<T>::Identity();
    refl(2, 2) = T(-1);
    eigrot::store_mat(refl, m.data() + 9 * 2);
    eigrot::store_mat(Mat3<T>(T(2) * Mat3<T>::Identity()), m.data() + 9 * 5);
    eigrot::store_mat(Mat3<T>(Mat3<T>::Constant(T(0.5))), m.data() + 9 * 6);
    // gimbal lock at 3 and 11
    eigrot::store_mat(locked(T(0.3), T(-1.1), f), m.data() + 9 * 3);
    eigrot::store_mat(locked(T(-2.0), T(0.4), f), m.data() + 9 * 11);
    // NaN at 8 (one entry) and 9 (all)
    std::fill(m.begin() + 9 * 9, m.begin() + 9 * 10, eigrot::nan_v<T>);
    m[9 * 8 + 4] = eigrot::nan_v<T>;

    std::vector<T> out(static_cast<std::size_t>(3 * num), T(-7));
    BatchStatus gimbal;
    const BatchStatus st = kb::matrix_to_euler(m.data(), out.data(), num, f.seq, false, true,
                                               eigrot::gimbal_atol<T>, gimbal);
    CHECK(st.count == 3);
    CHECK(st.first == 2);
    CHECK(gimbal.count == 2);
    CHECK(gimbal.first == 3);
    for (index_t i : {2, 5, 6, 8, 9}) {
      CAPTURE(i);
      CHECK(batch_test::all_nan(out.data() + 3 * i, 3));
    }
    for (index_t i : {0, 1, 3, 4, 7, 10, 11, 12, 13, 14, 15}) {
      CAPTURE(i);
      CHECK(eigrot::load_vec(out.data() + 3 * i) ==
            eigrot::matrix_to_euler(eigrot::load_mat(m.data() + 9 * i), f.seq));
    }
    CHECK(out[3 * 3 + 2] == T(0));  // locked: third angle 0
    // check = false lets the non-rotations through (finite, meaningless)
    BatchStatus g2;
    const BatchStatus st2 = kb::matrix_to_euler(m.data(), out.data(), num, f.seq, false, false,
                                                eigrot::gimbal_atol<T>, g2);
    CHECK(st2.count == 0);
    CHECK(st2.first == -1);
    for (index_t i : {2, 5, 6}) CHECK(all_finite(out.data() + 3 * i, 3));
    for (index_t i : {8, 9}) CHECK(batch_test::all_nan(out.data() + 3 * i, 3));
    // is_gimbal_lock over the batch
    bool mask[num];
    kb::is_gimbal_lock(m.data(), mask, num, f.seq, false, eigrot::gimbal_atol<T>);
    CHECK(mask[3]);
    CHECK(mask[11]);
    CHECK_FALSE(mask[0]);
    CHECK_FALSE(mask[9]);  // NaN is not locked
  }
}

TEST_CASE_TEMPLATE("batch::matrix_to_euler: NaN in any entry gives three NaN, not counted", T,
                   EIGROT_SCALARS) {
  const Mat3<T> r = eigrot::euler_to_matrix(Vec3<T>(T(0.3), T(0.2), T(0.1)), seq_of("xyz"));
  for (const Form& f : all_forms()) {
    std::vector<T> m(81);
    for (int e = 0; e < 9; ++e) {
      eigrot::store_mat(r, m.data() + 9 * e);
      m[static_cast<std::size_t>(9 * e + e)] = eigrot::nan_v<T>;
    }
    std::vector<T> out(27, T(-7));
    for (bool check : {true, false}) {
      BatchStatus gimbal;
      const BatchStatus st = kb::matrix_to_euler(m.data(), out.data(), 9, f.seq, true, check,
                                                 eigrot::gimbal_atol<T>, gimbal);
      CHECK(st.count == 0);
      CHECK(gimbal.count == 0);
      CHECK(batch_test::all_nan(out.data(), 27));
    }
    BatchStatus gimbal;
    std::fill(out.begin(), out.end(), T(-7));
    CHECK(kb::matrix_to_opk(m.data(), out.data(), 9, true, eigrot::gimbal_atol<T>, gimbal)
              .count == 0);
    CHECK(batch_test::all_nan(out.data(), 27));
  }
}

TEST_CASE_TEMPLATE("batch::quat_to_euler / quat_to_opk: zero quaternion reported, NaN, gimbal",
                   T, EIGROT_SCALARS) {
  Rng rng = make_rng(167);
  constexpr index_t num = 10;
  std::vector<T> q(static_cast<std::size_t>(4 * num));
  for (index_t i = 0; i < num; ++i) eigrot::store_quat(random_quat<T>(rng), q.data() + 4 * i);
  std::fill(q.begin() + 4 * 4, q.begin() + 4 * 5, T(0));  // zero at 4
  std::fill(q.begin() + 4 * 7, q.begin() + 4 * 8, T(0));  // and 7
  q[4 * 6 + 2] = eigrot::nan_v<T>;                          // NaN at 6
  // a locked one at 2 (q of XYZ (0.4, pi/2, 0.3), passive = OPK phi = 90 degrees)
  const int xyz[3] = {0, 1, 2};
  eigrot::store_quat(ref_euler_quat(Vec3<T>(T(0.4), pi<T>() / 2, T(0.3)), xyz, true, true),
                     q.data() + 4 * 2);
  // a tiny but non-zero one at 9: not a zero quaternion
  eigrot::store_quat(Quat<T>(T(1e-30), T(0), T(0), T(0)), q.data() + 4 * 9);
  std::vector<T> out(static_cast<std::size_t>(3 * num), T(-7)), out2 = out;
  BatchStatus gimbal, gimbal2;
  const BatchStatus st = kb::quat_to_opk(q.data(), out.data(), num, eigrot::gimbal_atol<T>, gimbal);
  const BatchStatus st2 = kb::quat_to_euler(q.data(), out2.data(), num, seq_of("XYZ"), true,
                                            eigrot::gimbal_atol<T>, gimbal2);
  CHECK(st.count == 2);
  CHECK(st.first == 4);
  CHECK(gimbal.count == 1);
  CHECK(gimbal.first == 2);
  CHECK(st2.count == 2);
  CHECK(gimbal2.count == 1);
  for (index_t i = 0; i < num; ++i) {
    CAPTURE(i);
    if (i == 9) continue;  // (1e-30, 0, 0, 0): checked below
    if (i == 4 || i == 7 || i == 6) {
      CHECK(batch_test::all_nan(out.data() + 3 * i, 3));
      CHECK(batch_test::all_nan(out2.data() + 3 * i, 3));
      continue;
    }
    const Quat<T> qi = eigrot::load_quat(q.data() + 4 * i);
    const Vec3<T> a = eigrot::load_vec(out.data() + 3 * i);
    CHECK(a == eigrot::load_vec(out2.data() + 3 * i));
    CHECK(rotation_diff(eigrot::opk_to_quat(a), qi.normalized()) <= by_type<T>(1e-14, 2e-6));
  }
  CHECK(out[3 * 2 + 2] == T(0));  // kappa = 0 at phi = 90 degrees
  CHECK(max_abs_diff(eigrot::load_vec(out.data() + 3 * 9), Vec3<T>::Zero().eval()) == T(0));
}

TEST_CASE_TEMPLATE("batch::matrix_to_euler, check = false: any finite matrix, tiny to huge, gives "
                   "finite angles, batch = single bit for bit",
                   T, EIGROT_SCALARS) {
  using L = std::numeric_limits<T>;
  Rng rng = make_rng(191);
  const std::vector<T> scales =
      std::is_same_v<T, double>
          ? std::vector<T>{T(1), T(1e-3), T(1e3), T(1e-170), T(1e170), T(1e-300), T(1e300),
                           T(1e-310), L::max() / T(4)}
          : std::vector<T>{T(1), T(1e-3), T(1e3), T(1e-20), T(1e20), T(1e-40), L::max() / T(4)};
  constexpr index_t num = 40;
  for (const Form& f : all_forms()) {
    CAPTURE(f.name);
    for (T scale : scales) {
      CAPTURE(scale);
      std::vector<T> m(9 * num);
      for (auto& x : m) x = scale * uniform<T>(rng, -T(1), T(1));
      // a rotation with one huge or tiny entry, and a scaled rotation
      eigrot::store_mat(eigrot::quat_to_matrix(random_quat<T>(rng)), m.data() + 9 * 3);
      m[9 * 3 + 4] = scale;
      eigrot::store_mat(Mat3<T>(scale * eigrot::quat_to_matrix(random_quat<T>(rng))),
                        m.data() + 9 * 7);
      for (bool passive : {false, true})
        for (index_t n : {num, index_t(5)}) {  // whole blocks, and a short batch
          std::vector<T> out(3 * num);
          BatchStatus gimbal;
          const BatchStatus st = kb::matrix_to_euler(m.data(), out.data(), n, f.seq, passive,
                                                     false, eigrot::gimbal_atol<T>, gimbal);
          CHECK(st.count == 0);
          bool mask[num];
          kb::is_gimbal_lock(m.data(), mask, n, f.seq, passive, eigrot::gimbal_atol<T>);
          index_t n_lock = 0;
          for (index_t i = 0; i < n; ++i) {
            CAPTURE(i);
            const Mat3<T> mi = eigrot::load_mat(m.data() + 9 * i);
            bool lock = false;
            const Vec3<T> one = eigrot::matrix_to_euler(mi, f.seq, passive, &lock);
            CHECK(all_finite(out.data() + 3 * i, 3));
            CHECK(std::memcmp(one.data(), out.data() + 3 * i, 3 * sizeof(T)) == 0);
            CHECK(mask[i] == lock);
            n_lock += lock ? 1 : 0;
          }
          CHECK(gimbal.count == n_lock);
        }
    }
  }
}

TEST_CASE_TEMPLATE("batch::matrix_to_euler: blocks of every length, odd ones too, give the "
                   "angles of one-element calls (the block load's relabelling and its tail)",
                   T, EIGROT_SCALARS) {
  Rng rng = make_rng(211);
  constexpr index_t num = 2 * eigrot::batch::detail::kBlock;
  const std::vector<T> m = rotations<T>(rng, num);
  for (const Form& f : all_forms()) {
    CAPTURE(f.name);
    std::vector<T> one(3 * num);
    for (index_t i = 0; i < num; ++i) {
      BatchStatus g;
      kb::matrix_to_euler(m.data() + 9 * i, one.data() + 3 * i, 1, f.seq, false, true,
                          eigrot::gimbal_atol<T>, g);
    }
    for (index_t n = eigrot::batch::detail::kBlock / 2; n <= num; ++n) {
      CAPTURE(n);
      std::vector<T> out(static_cast<std::size_t>(3 * n), T(-7));
      BatchStatus g;
      kb::matrix_to_euler(m.data(), out.data(), n, f.seq, false, true, eigrot::gimbal_atol<T>, g);
      CHECK(std::memcmp(out.data(), one.data(), out.size() * sizeof(T)) == 0);
    }
  }
}

TEST_CASE_TEMPLATE("batch::matrix_to_euler: a short batch (element by element) and the same "
                   "matrices in a whole block give the same angles and statuses",
                   T, EIGROT_SCALARS) {
  Rng rng = make_rng(197);
  constexpr index_t num = 16;
  for (const Form& f : all_forms()) {
    CAPTURE(f.name);
    std::vector<T> m = rotations<T>(rng, num);
    Mat3<T> refl = Mat3<T>::Identity();
    refl(1, 1) = T(-1);
    eigrot::store_mat(refl, m.data() + 9 * 1);                                // rejected
    eigrot::store_mat(Mat3<T>(Mat3<T>::Constant(T(0.5))), m.data() + 9 * 3);  // rejected
    eigrot::store_mat(locked(T(0.7), T(-0.2), f), m.data() + 9 * 4);          // locked
    m[9 * 5 + 7] = eigrot::nan_v<T>;                                           // NaN
    for (bool check : {true, false}) {
      CAPTURE(check);
      std::vector<T> short_out(3 * 6, T(-7)), long_out(3 * num, T(-7));
      BatchStatus g_short, g_long;
      const BatchStatus s_short = kb::matrix_to_euler(m.data(), short_out.data(), 6, f.seq, false,
                                                      check, eigrot::gimbal_atol<T>, g_short);
      const BatchStatus s_long = kb::matrix_to_euler(m.data(), long_out.data(), num, f.seq, false,
                                                     check, eigrot::gimbal_atol<T>, g_long);
      CHECK(s_short.count == (check ? 2 : 0));
      CHECK(s_long.count == s_short.count);
      CHECK(s_short.first == (check ? 1 : -1));
      CHECK(s_long.first == s_short.first);
      if (check) {  // (unchecked, the reflection can be locked too)
        CHECK(g_short.count == 1);
        CHECK(g_short.first == 4);
      }
      CHECK(g_long.first == g_short.first);
      CHECK(short_out[3 * 4 + 2] == T(0));  // locked: third angle 0
      for (index_t i = 0; i < 6; ++i) {
        CAPTURE(i);
        const bool nan_expected = i == 5 || (check && (i == 1 || i == 3));
        CHECK(batch_test::all_nan(short_out.data() + 3 * i, 3) == nan_expected);
        if (!nan_expected)
          CHECK(std::memcmp(short_out.data() + 3 * i, long_out.data() + 3 * i, 3 * sizeof(T)) ==
                0);
      }
    }
  }
}

TEST_CASE_TEMPLATE("batch::euler_to_matrix / euler_to_quat of 1 and 2 axes equal the single "
                   "functions", T, EIGROT_SCALARS) {
  Rng rng = make_rng(167);
  constexpr index_t num = 37;  // more than one block, and a partial one
  std::vector<T> ang(static_cast<std::size_t>(2 * num));
  for (auto& x : ang) x = uniform<T>(rng, -T(4), T(4));
  const char* names[] = {"x", "Z", "xy", "YZ", "zx", "XZ"};
  for (const char* name : names) {
    CAPTURE(name);
    const eigrot::EulerAxes ax = *eigrot::parse_axes(name);
    for (bool passive : {false, true}) {
      std::vector<T> m(static_cast<std::size_t>(9 * num), T(-7));
      std::vector<T> q(static_cast<std::size_t>(4 * num), T(-7));
      kb::euler_to_matrix(ang.data(), m.data(), num, ax, passive);
      kb::euler_to_quat(ang.data(), q.data(), num, ax, passive);
      for (index_t i = 0; i < num; ++i) {
        const T* a = ang.data() + ax.count * i;
        Mat3<T> ms;
        Quat<T> qs;
        if (ax.count == 1) {
          ms = eigrot::euler_to_matrix(Eigen::Matrix<T, 1, 1>(a[0]), ax, passive);
          qs = eigrot::euler_to_quat(Eigen::Matrix<T, 1, 1>(a[0]), ax, passive);
        } else {
          ms = eigrot::euler_to_matrix(Eigen::Matrix<T, 2, 1>(a[0], a[1]), ax, passive);
          qs = eigrot::euler_to_quat(Eigen::Matrix<T, 2, 1>(a[0], a[1]), ax, passive);
        }
        CHECK(std::memcmp(eigrot::load_mat(m.data() + 9 * i).data(), ms.data(),
                          9 * sizeof(T)) == 0);
        CHECK(eigrot::load_quat(q.data() + 4 * i).coeffs() == qs.coeffs());
      }
      // and the three-axis kernel of the completed sequence with zeros appended
      std::vector<T> a3(static_cast<std::size_t>(3 * num), T(0)),
          m3(static_cast<std::size_t>(9 * num));
      for (index_t i = 0; i < num; ++i)
        for (int k = 0; k < ax.count; ++k)
          a3[static_cast<std::size_t>(3 * i + k)] = ang[static_cast<std::size_t>(ax.count * i + k)];
      kb::euler_to_matrix(a3.data(), m3.data(), num, ax.seq, passive);
      CHECK(m3 == m);
    }
  }
}

TEST_CASE_TEMPLATE("batch::euler_to_quat / euler_to_matrix (1 to 3 axes) / quat_to_euler: short batches (element by "
                   "element) equal long ones bit for bit, statuses included", T, EIGROT_SCALARS) {
  Rng rng = make_rng(263);
  constexpr index_t num = 23;
  const index_t short_n = eigrot::batch::detail::kBlock / 2 - 1;
  std::vector<T> ang(static_cast<std::size_t>(3 * num));
  for (auto& x : ang) x = uniform<T>(rng, -T(4), T(4));
  ang[3 * 2 + 1] = eigrot::nan_v<T>;
  std::vector<T> q(static_cast<std::size_t>(4 * num));
  for (index_t i = 0; i < num; ++i) eigrot::store_quat(random_quat<T>(rng), q.data() + 4 * i);
  std::fill(q.begin() + 4 * 1, q.begin() + 4 * 2, T(0));  // zero at 1
  for (std::size_t k = 0; k < 4; ++k) q[4 * 2 + k] *= std::numeric_limits<T>::max() / T(2);  // rescaled
  q[4 * 3 + 2] = eigrot::nan_v<T>;                                                   // NaN at 3
  const int xyz[3] = {0, 1, 2};
  eigrot::store_quat(ref_euler_quat(Vec3<T>(T(0.4), pi<T>() / 2, T(0.3)), xyz, true, true),
                     q.data() + 4 * 5);  // XYZ passive (OPK) at phi = 90 degrees: locked
  for (const char* name : {"x", "ZY", "xyz", "XYZ", "ZXZ", "YXZ"}) {
    CAPTURE(name);
    const eigrot::EulerAxes ax = *eigrot::parse_axes(name);
    const auto k = static_cast<std::size_t>(ax.count);
    for (bool passive : {false, true}) {
      for (index_t n = 1; n <= short_n; ++n) {
        const auto un = static_cast<std::size_t>(n);
        std::vector<T> s(4 * un, T(-7)), l(4 * static_cast<std::size_t>(num), T(-7));
        std::vector<T> a(k * static_cast<std::size_t>(num));
        for (std::size_t i = 0; i < a.size(); ++i) a[i] = ang[i];
        kb::euler_to_quat(a.data(), s.data(), n, ax, passive);
        kb::euler_to_quat(a.data(), l.data(), num, ax, passive);
        CHECK(std::memcmp(s.data(), l.data(), 4 * un * sizeof(T)) == 0);
        std::vector<T> ms(9 * un, T(-7)), ml(9 * static_cast<std::size_t>(num), T(-7));
        kb::euler_to_matrix(a.data(), ms.data(), n, ax, passive);
        kb::euler_to_matrix(a.data(), ml.data(), num, ax, passive);
        CHECK(std::memcmp(ms.data(), ml.data(), 9 * un * sizeof(T)) == 0);
        if (ax.count != 3) continue;
        std::vector<T> es(3 * un, T(-7)), el(3 * static_cast<std::size_t>(num), T(-7));
        BatchStatus gs, gl;
        const BatchStatus ss = kb::quat_to_euler(q.data(), es.data(), n, ax.seq, passive,
                                                 eigrot::gimbal_atol<T>, gs);
        const BatchStatus sl = kb::quat_to_euler(q.data(), el.data(), num, ax.seq, passive,
                                                 eigrot::gimbal_atol<T>, gl);
        CHECK(std::memcmp(es.data(), el.data(), 3 * un * sizeof(T)) == 0);
        CHECK(ss.count == (n > 1 ? 1 : 0));
        CHECK(ss.first == (n > 1 ? 1 : -1));
        CHECK(sl.first == 1);
        if (std::string(name) == "XYZ" && passive) CHECK(gl.first == 5);  // the locked one
        if (gl.first >= 0 && gl.first < n) {
          CHECK(gs.first == gl.first);
        } else {
          CHECK(gs.count == 0);
        }
      }
    }
  }
}
