// Tests of eigrot/euler_series.hpp: unwrap_euler_next returns a triple of the
// same rotation (the product of elementary matrices, helpers.hpp) nearest to
// the previous one; unwrap_euler restores a strided series whose samples were
// replaced by the other branch and shifted by whole turns, and passes NaN
// samples through. Float and double.
#include "eigrot/euler_series.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "helpers.hpp"

using namespace eigrot_test;
using eigrot::index_t;

TEST_CASE_TEMPLATE("unwrap_euler_next: the same rotation, nearest to the previous triple", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(25);
  const int tb[3] = {2, 1, 0}, pr[3] = {2, 0, 2};  // zyx and zxz
  for (bool proper : {false, true}) {
    const int* ax = proper ? pr : tb;
    T worst_rot = 0;
    int farther = 0;
    for (int n = 0; n < 200; ++n) {
      const Vec3<T> prev(uniform<T>(rng, -T(3), T(3)), uniform<T>(rng, T(0.2), T(1.3)),
                         uniform<T>(rng, -T(3), T(3)));
      const Vec3<T> cur(uniform<T>(rng, -T(9), T(9)), uniform<T>(rng, -T(3), T(3)),
                        uniform<T>(rng, -T(9), T(9)));
      const Vec3<T> got = eigrot::unwrap_euler_next(prev, cur, proper);
      worst_rot = std::max(worst_rot, max_abs_diff(ref_euler_matrix<T>(got, ax, true, false),
                                                   ref_euler_matrix<T>(cur, ax, true, false)));
      // no worse than cur itself moved by whole turns towards prev
      Vec3<T> c0;
      for (int k = 0; k < 3; ++k)
        c0[k] = cur[k] + T(2) * pi<T>() * std::round((prev[k] - cur[k]) / (T(2) * pi<T>()));
      farther += (got - prev).squaredNorm() > (c0 - prev).squaredNorm() * (T(1) + tol<T>());
    }
    CAPTURE(proper);
    CHECK(worst_rot <= T(64) * tol<T>());
    CHECK(farther == 0);
  }
}

TEST_CASE_TEMPLATE("unwrap_euler restores a scrambled strided series; NaN passes through", T,
                   EIGROT_SCALARS) {
  Rng rng = make_rng(26);
  for (bool proper : {false, true}) {
    const index_t n = 200, step = 4;  // a fourth scalar between triples, left alone
    std::vector<T> truth(3 * n), a(static_cast<std::size_t>(step * n), T(-5));
    for (index_t i = 0; i < n; ++i) {
      const T s = T(i) / T(40);
      const T x = T(0.5) + T(2) * s, y = T(0.3) * std::sin(s) + (proper ? T(1.2) : T(0)),
              z = T(-1) - T(3) * s;
      const std::size_t u = static_cast<std::size_t>(3 * i);
      truth[u] = x, truth[u + 1] = y, truth[u + 2] = z;
      T p = x, q = y, r = z;
      if (i > 0 && uniform(rng, T(0), T(1)) < T(0.5))  // the other branch
        p += pi<T>(), q = proper ? -q : pi<T>() - q, r += pi<T>();
      const T turns = i > 0 ? std::round(uniform(rng, T(-2), T(2))) : T(0);
      T* o = a.data() + step * i;
      o[0] = p + T(2) * pi<T>() * turns, o[1] = q, o[2] = r - T(2) * pi<T>() * turns;
    }
    const index_t bad = 77;
    a[static_cast<std::size_t>(step * bad + 1)] = eigrot::nan_v<T>;
    eigrot::unwrap_euler(a.data(), n, step, proper);
    T worst = 0;
    int wrong = 0;
    for (index_t i = 0; i < n; ++i) {
      const T* o = a.data() + step * i;
      wrong += o[3] != T(-5);  // the scalar between the triples
      if (i == bad) {
        wrong += !std::isnan(o[1]);
        continue;
      }
      for (int k = 0; k < 3; ++k)
        worst = std::max(worst, std::abs(o[k] - truth[static_cast<std::size_t>(3 * i + k)]));
    }
    CAPTURE(proper);
    CHECK(wrong == 0);
    CHECK(worst <= T(1e3) * tol<T>());
  }
}
