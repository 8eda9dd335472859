"""A short scipy.spatial.transform script, run with scipy's classes and with eigrot's.

The script (``attitude_pipeline`` below) is ordinary scipy code: it builds a
camera's attitude from Euler angles, composes it with a mounting rotation,
rotates vectors, interpolates a trajectory with ``Slerp``, averages noisy
measurements, fits a rotation to vector pairs and chains rigid transforms.
It is run twice, once with ``from scipy.spatial.transform import ...`` and
once with ``from eigrot import ...`` (the only change), and prints the same
numbers and the time each took.

Run: ``python examples/scipy_dropin.py``
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

# scipy's or eigrot's classes: the same duck-typed API (scipy ships no types).
Classes = tuple[type[Any], type[Any], type[Any]]


def attitude_pipeline(Rotation: type[Any], Slerp: type[Any],  # noqa: N803 - the classes
                      RigidTransform: type[Any]) -> dict[str, Any]:
    """Plain scipy-style code; the three classes are the only thing passed in."""
    rng = np.random.default_rng(0)
    out: dict[str, Any] = {}

    # attitude from yaw, pitch, roll; a camera mount; body vectors to the world
    ypr = np.column_stack([np.linspace(0, 90, 1000), np.full(1000, 5.0), np.full(1000, -2.0)])
    body = Rotation.from_euler("ZYX", ypr, degrees=True)
    mount = Rotation.from_rotvec([0, np.pi / 2, 0])
    cam = body * mount
    out["camera axis, last"] = cam[-1].apply([0, 0, 1])
    out["euler xyz of first (deg)"] = cam[0].as_euler("xyz", degrees=True)
    out["matrix trace mean"] = np.trace(cam.as_matrix(), axis1=1, axis2=2).mean()
    out["angles (deg), sum"] = np.degrees(cam.magnitude()).sum()

    # a trajectory through key attitudes, interpolated
    keys = Rotation.from_euler("z", [[0], [30], [120], [170]], degrees=True)
    slerp = Slerp([0.0, 1.0, 2.5, 4.0], keys)
    out["slerp at t = 1.75 (deg)"] = slerp([1.75]).as_euler("zyx", degrees=True)[0]

    # noisy measurements of one rotation, averaged; a fit to vector pairs
    truth = Rotation.from_quat([0.1, 0.2, 0.3, 0.9])
    noisy = Rotation.from_rotvec(0.01 * rng.normal(size=(500, 3))) * truth
    out["mean error (rad)"] = (noisy.mean() * truth.inv()).magnitude()
    b = rng.normal(size=(50, 3))
    a = truth.apply(b) + 1e-3 * rng.normal(size=(50, 3))
    est, rssd = Rotation.align_vectors(a, b)
    out["align_vectors rssd"] = rssd
    out["align_vectors quat"] = est.as_quat(canonical=True)

    # rigid transforms: world <- body <- camera, applied to points
    T_wb = RigidTransform.from_components([10.0, 0.0, 2.0], body[500])
    T_bc = RigidTransform.from_components([0.2, 0.0, -0.1], mount)
    pts = rng.normal(size=(5, 3))
    T_wc = T_wb * T_bc
    out["points in world, first"] = T_wc.apply(pts)[0]
    out["round trip error"] = np.abs(T_wc.inv().apply(T_wc.apply(pts)) - pts).max()
    out["exp coords of T_wb"] = T_wb.as_exp_coords()

    # the hot loop of many real programs: one rotation at a time
    r = Rotation.identity()
    step = Rotation.from_rotvec([0.0, 0.0, 1e-3])
    v = np.array([1.0, 0.0, 0.0])
    for _ in range(2000):
        r = step * r
        v = r.apply(v)
    out["after 2000 small steps"] = v
    return out


def run(label: str, classes: Classes, repeats: int = 3) -> tuple[dict[str, Any], float]:
    attitude_pipeline(*classes)  # warm-up
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = attitude_pipeline(*classes)
        best = min(best, time.perf_counter() - t0)
    print(f"--- {label}: {best * 1e3:.1f} ms (best of {repeats})")
    with np.printoptions(precision=10, suppress=True):
        for k, val in res.items():
            print(f"  {k:26s} {np.asarray(val)}")
    return res, best


def main() -> None:
    import eigrot

    results = {}
    try:
        from scipy.spatial.transform import RigidTransform, Rotation, Slerp

        results["scipy"] = run("scipy.spatial.transform", (Rotation, Slerp, RigidTransform))
    except ImportError:
        print("(scipy is not installed: only the eigrot run)")
    results["eigrot"] = run("eigrot", (eigrot.Rotation, eigrot.Slerp, eigrot.RigidTransform))
    if "scipy" in results:
        (rs, ts), (re, te) = results["scipy"], results["eigrot"]
        worst = max(float(np.max(np.abs(np.asarray(re[k]) - np.asarray(rs[k])))) for k in rs)
        print(f"\nlargest difference between the two runs: {worst:.1e}")
        print(f"eigrot took {te * 1e3:.1f} ms, scipy {ts * 1e3:.1f} ms: {ts / te:.1f}x faster")


if __name__ == "__main__":
    main()
