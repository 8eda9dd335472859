// Tests of eigrot/batch/elements.hpp, what the batch kernels do per element:
// rescaling of badly scaled quaternions and axes (exact powers of two, any
// finite non-zero input usable), the loop over non-zero quaternions (NaN out
// and counted for zeros, step 0 broadcast), the vectorisable canonical sign
// and squared norm, and the block test for rotation matrices (never accepts
// what acceptable_rotation refuses; load_checked_block decides exactly as it
// does). Float and double.
#include "eigrot/batch/elements.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "eigrot/matrix.hpp"
#include "eigrot/quaternion.hpp"
#include "helpers.hpp"

using namespace eigrot_test;
using eigrot::BatchStatus;
using eigrot::index_t;
namespace kbd = eigrot::batch::detail;

namespace {
constexpr std::size_t kBlockLen = static_cast<std::size_t>(kbd::kBlock);

/// Largest |component|.
template <class V>
typename V::Scalar max_abs(const V& v) {
  return v.cwiseAbs().maxCoeff();
}
}  // namespace

// ---------------------------------------------------------------------------
// Rescaling

TEST_CASE_TEMPLATE("load_quat_scaled: exact powers of two; any finite non-zero q usable", T,
                   EIGROT_SCALARS) {
  using L = std::numeric_limits<T>;
  Rng rng = make_rng(901);
  // exponents from the subnormals to near overflow
  const int lo = L::min_exponent - L::digits + 2, hi = L::max_exponent - 2;
  for (int p = lo; p <= hi; p += 7) {
    const Quat<T> u = random_quat<T>(rng);
    T a[4];
    eigrot::store_quat(u, a);
    for (auto& x : a) x = std::ldexp(x, p);
    int e = 12345;
    const Quat<T> q = kbd::load_quat_scaled(a, e);
    CAPTURE(p);
    // q = a 2^-e exactly (scaling by a power of two is exact, also back)
    const T b[4] = {q.w(), q.x(), q.y(), q.z()};
    for (int k = 0; k < 4; ++k) CHECK(std::ldexp(b[k], e) == a[k]);
    const T n2 = eigrot::quat_squared_norm(q);
    if (e != 0) {
      // rescaled: largest component in [1, 2)
      CHECK(max_abs(q.coeffs()) >= T(1));
      CHECK(max_abs(q.coeffs()) < T(2));
    }
    // usable: |q|^2 neither underflows nor overflows, and the direction is kept
    CHECK(n2 > T(0));
    CHECK(std::isfinite(n2));
    // (a itself, whose subnormal components may have lost bits of u, times 2^-p:
    // exact)
    Quat<T> ref;
    ref.coeffs() << std::ldexp(a[1], -p), std::ldexp(a[2], -p), std::ldexp(a[3], -p),
        std::ldexp(a[0], -p);
    CHECK(rotation_diff(eigrot::quat_normalize(q), eigrot::quat_normalize(ref)) <= tol<T>(4));
  }
  // a well-scaled quaternion is left alone
  const T a[4] = {T(0.5), T(-0.5), T(0.5), T(0.5)};
  int e = 7;
  const Quat<T> q = kbd::load_quat_scaled(a, e);
  CHECK(e == 0);
  CHECK((q.w() == a[0] && q.x() == a[1] && q.y() == a[2] && q.z() == a[3]));
  // zero, inf and NaN are not rescaled
  for (T bad : {T(0), L::infinity(), L::quiet_NaN()}) {
    const T z[4] = {bad, T(0), T(0), T(0)};
    kbd::load_quat_scaled(z, e);
    CHECK(e == 0);
  }
}

TEST_CASE_TEMPLATE("load_axis_scaled keeps the direction of tiny and huge axes", T,
                   EIGROT_SCALARS) {
  using L = std::numeric_limits<T>;
  Rng rng = make_rng(902);
  for (int p : {L::min_exponent - L::digits + 3, L::min_exponent - 1, -40, 0, 40,
                L::max_exponent - 3}) {
    const Vec3<T> u = random_unit<T>(rng);
    T a[3];
    for (int k = 0; k < 3; ++k) a[k] = std::ldexp(u[k], p);
    const Vec3<T> v = kbd::load_axis_scaled(a);
    CAPTURE(p);
    const T n2 = v.squaredNorm();
    CHECK(n2 > T(0));
    CHECK(std::isfinite(n2));
    // parallel to a (ratios of components equal: the scale is one power of two;
    // taken at a's largest component, the others may have underflowed to 0)
    int big = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(a[k]) > std::abs(a[big])) big = k;
    // (as an exponent: the factor itself may exceed the range of T)
    const int e = std::ilogb(v[big]) - std::ilogb(a[big]);
    for (int k = 0; k < 3; ++k) CHECK(v[k] == std::ldexp(a[k], e));
  }
  const T zero[3] = {T(0), T(0), T(0)};
  CHECK(kbd::load_axis_scaled(zero).squaredNorm() == T(0));  // only a zero axis is zero
}

// ---------------------------------------------------------------------------
// The loop over non-zero quaternions

TEST_CASE_TEMPLATE("for_each_nonzero_quat: zeros give NaN and are counted, step 0 broadcasts", T,
                   EIGROT_SCALARS) {
  constexpr int K = 3;
  const index_t n = 9;
  std::vector<T> q(4 * 9);
  Rng rng = make_rng(903);
  for (index_t i = 0; i < n; ++i)
    eigrot::store_quat(random_quat<T>(rng), q.data() + 4 * i);
  for (index_t zero : {index_t(2), index_t(5), index_t(6)})
    for (int k = 0; k < 4; ++k) q[std::size_t(4 * zero + k)] = T(0);
  const T tiny = T(4) * std::numeric_limits<T>::min();  // not zero; its square underflows
  q[4 * 7] = tiny;
  q[4 * 7 + 1] = q[4 * 7 + 2] = q[4 * 7 + 3] = T(0);

  std::vector<T> out(std::size_t(K * n) + 1, T(5));
  std::vector<index_t> seen;
  const BatchStatus st =
      kbd::for_each_nonzero_quat<K>(q.data(), index_t(4), n, out.data(), [&](index_t i, const Quat<T>& a, int) {
        seen.push_back(i);
        CHECK(eigrot::quat_squared_norm(a) > T(0));
        T* o = out.data() + K * i;
        o[0] = o[1] = o[2] = T(1);
      });
  CHECK(st.count == 3);
  CHECK(st.first == 2);
  CHECK(seen == std::vector<index_t>{0, 1, 3, 4, 7, 8});
  for (index_t i = 0; i < n; ++i) {
    const bool zero = i == 2 || i == 5 || i == 6;
    for (int k = 0; k < K; ++k) {
      const T o = out[std::size_t(K * i + k)];
      CHECK((zero ? std::isnan(o) : o == T(1)));
    }
  }
  CHECK(out[std::size_t(K * n)] == T(5));  // nothing past the outputs

  // step 0: one quaternion for every element
  seen.clear();
  int e_seen = 99;
  BatchStatus b = kbd::for_each_nonzero_quat<K>(q.data() + 4 * 7, 0, 4, out.data(),
                                                [&](index_t i, const Quat<T>& a, int e) {
                                                  seen.push_back(i);
                                                  e_seen = e;
                                                  CHECK(a.w() == std::ldexp(tiny, -e));
                                                });
  CHECK(b.count == 0);
  CHECK(seen == std::vector<index_t>{0, 1, 2, 3});
  CHECK(e_seen == std::ilogb(tiny));  // the tiny one rescaled
  b = kbd::for_each_nonzero_quat<K>(q.data() + 4 * 2, 0, 4, out.data(),
                                    [&](index_t, const Quat<T>&, int) { CHECK(false); });
  CHECK(b.count == 4);
  CHECK(b.first == 0);
  for (index_t i = 0; i < 4 * K; ++i) CHECK(std::isnan(out[std::size_t(i)]));
}

// ---------------------------------------------------------------------------
// Blocks of quaternions

TEST_CASE_TEMPLATE("eigen_squared_norm is Eigen's squaredNorm bit for bit", T, EIGROT_SCALARS) {
  Rng rng = make_rng(904);
  int differ = 0;
  for (int i = 0; i < 2000; ++i) {
    Quat<T> q = random_quat<T>(rng);
    q.coeffs() *= uniform<T>(rng, T(0.1), T(10));
    differ += !same_bits(kbd::eigen_squared_norm(q.w(), q.x(), q.y(), q.z()),
                         q.coeffs().squaredNorm());
  }
  CHECK(differ == 0);
  // and it is |q|^2: (x^2 + z^2) + (y^2 + w^2) for exact small integers
  CHECK(kbd::eigen_squared_norm(T(1), T(2), T(3), T(4)) == T(30));
}

TEST_CASE_TEMPLATE("canonical_block: the first non-zero component positive, no -0, else unchanged",
                   T, EIGROT_SCALARS) {
  Rng rng = make_rng(905);
  const T nan = eigrot::nan_v<T>;
  // random quaternions and every sign pattern with zeros, -0 and NaN
  std::vector<Quat<T>> qs;
  for (int i = 0; i < 40; ++i) qs.push_back(random_quat<T>(rng));
  const T vals[] = {T(0), -T(0), T(0.5), T(-0.5), nan};
  for (T a : vals)
    for (T b : vals)
      for (T c : vals)
        for (T d : {T(0), -T(0), T(1), T(-1)}) qs.emplace_back(a, b, c, d);
  while (qs.size() % kBlockLen != 0) qs.push_back(random_quat<T>(rng));
  for (std::size_t b0 = 0; b0 < qs.size(); b0 += kBlockLen) {
    T w[kBlockLen], x[kBlockLen], y[kBlockLen], z[kBlockLen];
    for (std::size_t j = 0; j < kBlockLen; ++j) {
      const Quat<T>& q = qs[b0 + j];
      w[j] = q.w(), x[j] = q.x(), y[j] = q.y(), z[j] = q.z();
    }
    kbd::canonical_block(w, x, y, z);
    for (std::size_t j = 0; j < kBlockLen; ++j) {
      const Quat<T>& q = qs[b0 + j];
      const T in[4] = {q.w(), q.x(), q.y(), q.z()};
      const T got[4] = {w[j], x[j], y[j], z[j]};
      // the definition: flip iff the first non-zero (NaN counts as non-zero) is negative
      bool flip = false;
      for (int k = 0; k < 4; ++k)
        if (!(in[k] == T(0))) {
          flip = in[k] < T(0);
          break;
        }
      bool ok = true;
      for (int k = 0; k < 4; ++k) {
        if (std::isnan(in[k])) {
          ok &= bool(std::isnan(got[k]));
          continue;
        }
        const T want = (flip ? -in[k] : in[k]) + T(0);  // + 0: -0 becomes +0
        ok &= same_bits(got[k], want);
        ok &= !(got[k] == T(0) && std::signbit(got[k]));
      }
      CAPTURE(b0 + j);
      CHECK(ok);
      // the single-rotation function agrees (NaN payloads aside)
      const Quat<T> c = eigrot::quat_canonical(q);
      const T single[4] = {c.w(), c.x(), c.y(), c.z()};
      for (int k = 0; k < 4; ++k)
        CHECK((same_bits(single[k], got[k]) || (std::isnan(single[k]) && std::isnan(got[k]))));
    }
  }
}

// ---------------------------------------------------------------------------
// Blocks of matrices

TEST_CASE_TEMPLATE("fast_accept_block never accepts what acceptable_rotation refuses", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(906);
  const T tolerance = eigrot::matrix_check_tolerance<T>;
  std::vector<Mat3<T>> ms;
  std::vector<int> kind;  // 0 rotation, 1 clearly not one, 2 near the tolerance
  for (int i = 0; i < 64; ++i) {
    const Mat3<T> r = eigrot::quat_to_matrix(random_quat<T>(rng));
    ms.push_back(r), kind.push_back(0);
    ms.push_back(-r), kind.push_back(1);                            // det -1
    ms.push_back(T(1.01) * r), kind.push_back(1);                   // scaled
    Mat3<T> sw = r;
    sw.row(0).swap(sw.row(1));
    ms.push_back(sw), kind.push_back(1);  // a reflection with orthonormal rows
    Mat3<T> noisy = r;
    for (int k = 0; k < 9; ++k)
      noisy(k / 3, k % 3) += uniform<T>(rng, -T(2), T(2)) * tolerance;
    ms.push_back(noisy), kind.push_back(2);
    Mat3<T> slight = r;
    slight(i % 3, (i / 3) % 3) += T(8) * eps<T>();  // rounding level
    ms.push_back(slight), kind.push_back(0);
  }
  Mat3<T> bad = Mat3<T>::Identity();
  bad(1, 2) = eigrot::nan_v<T>;
  ms.push_back(bad), kind.push_back(2);
  bad(1, 2) = std::numeric_limits<T>::infinity();
  ms.push_back(bad), kind.push_back(2);
  ms.push_back(Mat3<T>::Zero()), kind.push_back(1);
  while (ms.size() % kBlockLen != 0) ms.push_back(Mat3<T>::Identity()), kind.push_back(0);

  int unsound = 0, rotations_refused = 0, clear_accepted = 0;
  for (std::size_t b0 = 0; b0 < ms.size(); b0 += kBlockLen) {
    T a[9][kBlockLen];
    for (std::size_t j = 0; j < kBlockLen; ++j)
      for (int k = 0; k < 9; ++k) a[k][j] = ms[b0 + j](k / 3, k % 3);
    bool accept[kBlockLen];
    T slow[kBlockLen];
    kbd::fast_accept_block(a, accept, slow);
    for (std::size_t j = 0; j < kBlockLen; ++j) {
      const Mat3<T>& m = ms[b0 + j];
      // slow: exactly needs_nearest_rotation of the matrix, from the same Gram entries
      const T e[9] = {m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2)};
      unsound += (slow[j] != T(0)) != eigrot::detail::needs_nearest_rotation(e);
      unsound += accept[j] && !(eigrot::rotation_deviation(m) <= tolerance);
      rotations_refused += kind[b0 + j] == 0 && !accept[j];
      clear_accepted += kind[b0 + j] == 1 && accept[j];
    }
  }
  CHECK(unsound == 0);          // sufficient: accepted => a rotation within the tolerance
  CHECK(rotations_refused == 0);  // and rotations up to rounding pass the fast test
  CHECK(clear_accepted == 0);
}

TEST_CASE_TEMPLATE("load_checked_block: entries relabelled, identity padding, exact decision", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(907);
  const T tolerance = eigrot::matrix_check_tolerance<T>;
  std::vector<T> m(9 * kBlockLen);
  for (std::size_t j = 0; j < kBlockLen; ++j) {
    Mat3<T> r = eigrot::quat_to_matrix(random_quat<T>(rng));
    if (j % 4 == 1) r = -r;                                        // refused
    if (j % 4 == 2) r(0, 1) += T(0.5) * tolerance;                 // inside: accepted
    if (j % 4 == 3) r(2, 0) += T(j % 8 == 3 ? 3 : 1) * tolerance;  // near or beyond
    if (j == 5) r(1, 1) = eigrot::nan_v<T>;                        // NaN: accepted (NaN out)
    eigrot::store_mat(r, m.data() + 9 * j);
  }
  const auto transpose = [](int k) { return 3 * (k % 3) + k / 3; };
  for (index_t cnt : {index_t(0), index_t(1), index_t(7), kbd::kBlock}) {
    for (bool check : {false, true}) {
      T a[9][kBlockLen], b[9][kBlockLen], slow[kBlockLen], slow_t[kBlockLen];
      bool acc[kBlockLen], acc_t[kBlockLen];
      kbd::load_checked_block(m.data(), cnt, check, a, acc, slow);
      kbd::load_checked_block(m.data(), cnt, check, b, acc_t, slow_t, transpose);
      int wrong = 0;
      for (index_t j = 0; j < kbd::kBlock; ++j) {
        const std::size_t u = std::size_t(j);
        for (int k = 0; k < 9; ++k) {
          const T want = j < cnt ? m[u * 9 + std::size_t(k)] : T(k % 4 == 0 ? 1 : 0);
          const T want_t = j < cnt ? m[u * 9 + std::size_t(transpose(k))] : T(k % 4 == 0 ? 1 : 0);
          wrong += !same_bits(a[k][u], want) + !same_bits(b[k][u], want_t);
        }
        if (j < cnt) {
          const bool exact =
              !check || eigrot::acceptable_rotation(eigrot::load_mat(m.data() + 9 * j));
          wrong += (acc[u] != exact) + (acc_t[u] != exact);  // the transpose tests the same
        }
        // slow: needs_nearest_rotation of the matrix as loaded (relabelled),
        // with and without the check; padding (the identity) never
        T e[9], e_t[9];
        for (int k = 0; k < 9; ++k) e[k] = a[k][u], e_t[k] = b[k][u];
        wrong += (slow[u] != T(0)) != eigrot::detail::needs_nearest_rotation(e);
        wrong += (slow_t[u] != T(0)) != eigrot::detail::needs_nearest_rotation(e_t);
        if (j >= cnt) wrong += slow[u] != T(0);
      }
      CAPTURE(cnt);
      CAPTURE(check);
      CHECK(wrong == 0);
    }
  }
}
