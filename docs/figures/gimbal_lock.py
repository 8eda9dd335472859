"""Gimbal lock: the outer angles' sensitivity explodes near the singular middle
angle
eigrot's angles still reproduce the matrix, scipy's drift."""
import eigrot
import matplotlib.pyplot as plt
import numpy as np
from scipy.spatial.transform import Rotation

rng = np.random.default_rng(3)
d = np.logspace(-12, -1, 23)            # distance of the middle angle from 90 deg
n = 200
sens, err_e, err_s = [], [], []
for di in d:
    a = np.column_stack([rng.uniform(-3, 3, n), np.full(n, np.pi / 2 - di),
                         rng.uniform(-3, 3, n)])
    M = eigrot.euler_to_matrix(a, "xyz")
    # sensitivity: change of the first angle per unit change of the matrix
    eps = 1e-7 * max(di, 1e-6)
    Mp = eigrot.euler_to_matrix(a + [0, 0, 0], "xyz") + eps * rng.normal(size=M.shape)
    Mp = eigrot.orthonormalize(Mp)
    a0 = eigrot.matrix_to_euler(M, "xyz", gimbal="ignore")
    a1 = eigrot.matrix_to_euler(Mp, "xyz", gimbal="ignore")
    da = np.abs(np.angle(np.exp(1j * (a1[:, 0] - a0[:, 0]))))
    dm = np.linalg.norm(Mp - M, axis=(1, 2))
    sens.append(np.median(da / dm))
    back = eigrot.euler_to_matrix(a0, "xyz")
    err_e.append(np.abs(back - M).max())
    with np.errstate(all="ignore"):
        import warnings
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            s = Rotation.from_matrix(M).as_euler("xyz")
    err_s.append(np.abs(Rotation.from_euler("xyz", s).as_matrix() - M).max())

fig, (a1, a2) = plt.subplots(1, 2, figsize=(8.0, 3.3))
a1.loglog(d, sens, "o-", ms=3, label="first angle per unit change of M")
a1.loglog(d, 1 / d, "--", color="0.6", label="1 / d")
a1.axvspan(1e-12, eigrot.GIMBAL_ATOL, color="C1", alpha=0.15, label="gimbal='warn' band")
a1.set_xlabel("distance d of the middle angle from lock (rad)")
a1.set_ylabel("sensitivity")
a1.legend(fontsize=7)
a1.set_title("'xyz', middle angle 90 deg - d", fontsize=9)
a2.loglog(d, err_s, "s-", ms=3, color="C3", label="scipy")
a2.loglog(d, np.maximum(err_e, 1e-17), "o-", ms=3, color="C0", label="eigrot")
a2.set_xlabel("distance d from lock (rad)")
a2.set_ylabel("max |R(angles) - M|")
a2.set_title("do the angles reproduce the matrix?", fontsize=9)
a2.legend(fontsize=7)
