"""Derive the constants of cpp/include/eigrot/detail/half_angle.hpp and check them.

For n2 = theta^2 and x = n2 / 4 the header computes, without sqrt or a
division,
  c = cos(theta / 2)          = sum_k (-x)^k / (2k)!                for x <  x0/2,
                              = d * sum_m H_m d^m, d = x0 - x        for x >= x0/2,
  f = sin(theta / 2) / theta  = 1/2 sum_k (-x)^k / (2k + 1)!            for x <  x0/2,
                              = sum_m G_m d^m                         for x >= x0/2,
with x0 = (pi/2)^2 (cos(sqrt(x0 - d)) vanishes at d = 0; H_m and G_m are the
Taylor coefficients at d = 0 of cos(sqrt(x0 - d)) / d and of
sin(sqrt(x0 - d)) / (2 sqrt(x0 - d)), all positive). This script
prints the constants (double; the float version, of lower degree, takes the
first double coefficients rounded to float, which the script checks) and
evaluates the header's arithmetic (same operations, same order, in the same
precision; numpy does not fuse them) against mpmath on random and special n2.
Development tool, not run by CI (it needs `pip install mpmath`);
tests/cpp/test_half_angle.cpp checks the header itself against long double.
"""

import mpmath as mp
import numpy as np

mp.mp.dps = 50
X0 = (mp.pi / 2) ** 2
MAX_N2 = 16.0  # theta <= 4
# degrees of the c and f polynomials: double, float
DEGREES = {np.float64: (9, 9), np.float32: (5, 5)}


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


def constants(dt):
    """x0 in two parts, the split and the four coefficient lists, rounded to dt."""
    deg_c, deg_f = DEGREES[dt]
    hi = dt(float(X0))
    lo = dt(float(X0 - mp.mpf(float(hi))))
    return {
        "kX0Hi": hi, "kX0Lo": lo, "kSplit": hi / dt(2),  # x >= split: hi - x is exact
        "kC": [dt(float(1 / mp.factorial(2 * k))) for k in range(deg_c + 1)],
        "kH": [dt(float(h_coefficient(m))) for m in range(deg_c + 1)],
        "kF": [dt(float(mp.mpf(1) / 2 / mp.factorial(2 * k + 1))) for k in range(deg_f + 1)],
        "kG": [dt(float(g_coefficient(m))) for m in range(deg_f + 1)],
    }


def kernel(n2, dt):
    """The header's arithmetic in dt (same operations, same order)."""
    k = constants(dt)
    C, H, F, G = k["kC"], k["kH"], k["kF"], k["kG"]
    x = dt(0.25) * n2
    lo = x < k["kSplit"]
    d = (k["kX0Hi"] - x) + k["kX0Lo"]
    z = np.where(lo, -x, d).astype(dt)
    t = np.where(lo, C[-1], H[-1]).astype(dt)
    for i in range(len(C) - 2, -1, -1):
        t = (t * z + np.where(lo, C[i], H[i])).astype(dt)
    c = np.where(lo, t, d * t).astype(dt)
    f = np.where(lo, F[-1], G[-1]).astype(dt)
    for i in range(len(F) - 2, -1, -1):
        f = (f * z + np.where(lo, F[i], G[i])).astype(dt)
    return c, f


def report(dt):
    name = np.dtype(dt).name
    k = constants(dt)
    print(f"// {name}")
    for key, v in k.items():
        if isinstance(v, list):
            values = ", ".join(repr(float(a)) for a in v)
            print(f"{key}[{len(v)}] = {{{values}}};")
        else:
            print(f"{key} = {float(v)!r};")
    # truncation: the first omitted terms at the ends of their ranges
    deg_c, deg_f = DEGREES[dt]
    dmax = max(X0 / 2, MAX_N2 / 4 - X0)  # |d| in the d form
    omitted = {
        "c (x form)": (X0 / 2) ** (deg_c + 1) / mp.factorial(2 * deg_c + 2),
        "c / d (d form)": h_coefficient(deg_c + 1) * dmax ** (deg_c + 1),
        "f (x form)": (X0 / 2) ** (deg_f + 1) / 2 / mp.factorial(2 * deg_f + 3),
        "f (d form)": g_coefficient(deg_f + 1) * dmax ** (deg_f + 1),
    }
    print("first omitted terms:", ", ".join(f"{k} {mp.nstr(v, 3)}" for k, v in omitted.items()))
    rng = np.random.default_rng(1)
    split = 4 * float(k["kSplit"])
    n2 = np.concatenate([
        rng.uniform(0, MAX_N2, 20000), rng.uniform(9.8, 9.9, 20000),
        rng.uniform(MAX_N2 - 1, MAX_N2, 5000), rng.uniform(split - 0.1, split + 0.1, 5000),
        10 ** rng.uniform(-20, 0, 5000), [np.pi ** 2, 0.0, split, MAX_N2]]).astype(dt)
    c, f = kernel(n2, dt)
    ec = ef = 0.0
    for a, cc, ff in zip(n2, c, f):
        th = mp.sqrt(mp.mpf(float(a)))
        tc = mp.cos(th / 2)
        tf = mp.sin(th / 2) / th if th != 0 else mp.mpf(0.5)
        ec = max(ec, float(abs(mp.mpf(float(cc)) - tc) / abs(tc)))
        ef = max(ef, float(abs(mp.mpf(float(ff)) - tf) / abs(tf)))
    eps = float(np.finfo(dt).eps)
    print(f"max relative error: c {ec / eps:.3f} eps, f {ef / eps:.3f} eps (eps = {eps:.3g})")


def float_from_double():
    """Whether the float constants equal the double ones rounded to float.

    The header derives them that way (Constants<float>); this checks that no
    double rounding makes them differ from the exact values rounded to float.
    """
    d, f = constants(np.float64), constants(np.float32)
    same = all(np.float32(d[k][i]) == f[k][i] for k in ("kC", "kH", "kF", "kG")
               for i in range(len(f[k])))
    hi = np.float32(d["kX0Hi"])
    lo = np.float32((d["kX0Hi"] - np.float64(hi)) + d["kX0Lo"])
    return same and hi == f["kX0Hi"] and lo == f["kX0Lo"]


def main():
    report(np.float64)
    report(np.float32)
    print("float constants = the double ones rounded to float:", float_from_double())


if __name__ == "__main__":
    main()
