// Tests of eigrot/batch/euler_series.hpp: unwrap_euler restores series of
// Euler angles scrambled by the other representative of each rotation and by
// whole turns (Tait-Bryan and proper). Float and double.
#include "eigrot/batch/euler_series.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "helpers.hpp"

using namespace eigrot_test;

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
