"""Derive the constants of cpp/include/eigrot/half_angle.hpp and check them.

For n2 = theta^2 and x = n2 / 4 the header computes, without sqrt or a
division,
  c = cos(theta / 2)          = sum_k (-x)^k / (2k)!                for x <  x0/2,
                              = d * sum_m H_m d^m, d = x0 - x        for x >= x0/2,
  f = sin(theta / 2) / theta  = 1/2 sum_k (-x)^k / (2k + 1)!            for x <  x0/2,
                              = sum_m G_m d^m                         for x >= x0/2,
with x0 = (pi/2)^2 (cos(sqrt(x0 - d)) vanishes at d = 0; H_m and G_m are the
Taylor coefficients at d = 0 of cos(sqrt(x0 - d)) / d and of
sin(sqrt(x0 - d)) / (2 sqrt(x0 - d)), all positive). This script
prints the constants as C++ and evaluates the header's arithmetic (same
operations, same order; numpy does not fuse them) against mpmath on random and
special n2. Development tool, not run by CI (it needs `pip install mpmath`);
tests/cpp/test_half_angle.cpp checks the header itself against long double.
"""

import mpmath as mp
import numpy as np

mp.mp.dps = 50
X0 = (mp.pi / 2) ** 2
X0_HI = float(X0)
X0_LO = float(X0 - mp.mpf(X0_HI))
SPLIT = X0_HI / 2  # x >= SPLIT: x0_hi - x is exact (Sterbenz)
MAX_N2 = 16.0  # theta <= 4
DEG_C, DEG_F = 9, 9


def h_coefficient(m):
    """Coefficient of d^(m+1) in cos(sqrt(x0 - d)) = sum_k (-1)^k (x0 - d)^k / (2k)!."""
    return mp.fsum((-1) ** (k + m + 1) * mp.binomial(k, m + 1) * X0 ** (k - m - 1)
                   / mp.factorial(2 * k) for k in range(m + 1, 150))


def g_coefficient(m):
    """Coefficient of d^m in sin(sqrt(x0 - d)) / (2 sqrt(x0 - d)).

    That is 1/2 sum_k (-1)^k (x0 - d)^k / (2k+1)!.
    """
    return mp.fsum((-1) ** (k + m) * mp.binomial(k, m) * X0 ** (k - m)
                   / mp.factorial(2 * k + 1) for k in range(m, 150)) / 2


C = [float(1 / mp.factorial(2 * k)) for k in range(DEG_C + 1)]
H = [float(h_coefficient(m)) for m in range(DEG_C + 1)]
F = [float(mp.mpf(1) / 2 / mp.factorial(2 * k + 1)) for k in range(DEG_F + 1)]
G = [float(g_coefficient(m)) for m in range(DEG_F + 1)]


def kernel(n2):
    x = 0.25 * n2
    lo = x < SPLIT
    d = (X0_HI - x) + X0_LO
    z = np.where(lo, -x, d)
    t = np.where(lo, C[DEG_C], H[DEG_C])
    for k in range(DEG_C - 1, -1, -1):
        t = t * z + np.where(lo, C[k], H[k])
    c = np.where(lo, t, d * t)
    f = np.where(lo, F[DEG_F], G[DEG_F])
    for k in range(DEG_F - 1, -1, -1):
        f = f * z + np.where(lo, F[k], G[k])
    return c, f


def main():
    print(f"inline constexpr double kX0Hi = {X0_HI!r};")
    print(f"inline constexpr double kX0Lo = {X0_LO!r};")
    for name, v in (("kC", C), ("kH", H), ("kF", F), ("kG", G)):
        values = ", ".join(repr(a) for a in v)
        print(f"inline constexpr double {name}[{len(v)}] = {{{values}}};")
    # truncation: the first omitted terms at the ends of their ranges
    dmax = max(X0 / 2, MAX_N2 / 4 - X0)  # |d| in the d form
    omitted = {
        "c (x form)": (X0 / 2) ** (DEG_C + 1) / mp.factorial(2 * DEG_C + 2),
        "c / d (d form)": h_coefficient(DEG_C + 1) * dmax ** (DEG_C + 1),
        "f (x form)": (X0 / 2) ** (DEG_F + 1) / 2 / mp.factorial(2 * DEG_F + 3),
        "f (d form)": g_coefficient(DEG_F + 1) * dmax ** (DEG_F + 1),
    }
    print("first omitted terms:", ", ".join(f"{k} {mp.nstr(v, 3)}" for k, v in omitted.items()))
    rng = np.random.default_rng(1)
    n2 = np.concatenate([
        rng.uniform(0, MAX_N2, 20000), rng.uniform(9.8, 9.9, 20000),
        rng.uniform(MAX_N2 - 1, MAX_N2, 5000), rng.uniform(4 * SPLIT - 0.1, 4 * SPLIT + 0.1, 5000),
        10 ** rng.uniform(-20, 0, 5000),
        [np.pi ** 2, 0.0, 4 * SPLIT, np.nextafter(4 * SPLIT, 0), MAX_N2]])
    c, f = kernel(n2)
    ec = ef = 0.0
    for a, cc, ff in zip(n2, c, f):
        th = mp.sqrt(mp.mpf(float(a)))
        tc = mp.cos(th / 2)
        tf = mp.sin(th / 2) / th if th != 0 else mp.mpf(0.5)
        ec = max(ec, float(abs(cc - tc) / abs(tc)))
        ef = max(ef, float(abs(ff - tf) / abs(tf)))
    print(f"max relative error: c {ec / 2**-52:.3f} eps, f {ef / 2**-52:.3f} eps (eps = 2^-52)")


if __name__ == "__main__":
    main()
