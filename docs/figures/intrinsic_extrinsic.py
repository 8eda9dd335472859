"""Intrinsic 'XYZ' vs extrinsic 'xyz': the same three angles, two different rotations."""
import eigrot
import matplotlib.pyplot as plt
import numpy as np

angles = np.deg2rad([60.0, 40.0, 30.0])
fig = plt.figure(figsize=(8.4, 4.6))
for row, seq in enumerate(("XYZ", "xyz")):
    for k in range(4):
        partial = np.where(np.arange(3) < k, angles, 0.0)
        R = eigrot.euler_to_matrix(partial, seq)
        ax = fig.add_subplot(2, 4, 4 * row + k + 1, projection="3d")
        for i, col in enumerate(("C3", "C2", "C0")):
            ax.quiver(0, 0, 0, *R[:, i], color=col, lw=2, arrow_length_ratio=0.15)
            ax.text(*(1.15 * R[:, i]), "xyz"[i], color=col)
        for i in range(3):
            e = np.eye(3)[i] * 0.9
            ax.plot(*np.stack([0 * e, e]).T, color="0.8", lw=0.8)
        ax.set_xlim(-1, 1)
        ax.set_ylim(-1, 1)
        ax.set_zlim(-1, 1)
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_zticks([])
        ax.view_init(elev=22, azim=35)
        step = "start" if k == 0 else f"after {seq[k - 1]} {np.rad2deg(angles[k - 1]):.0f} deg"
        kind = "intrinsic (moving axes)" if row == 0 else "extrinsic (fixed axes)"
        ax.set_title(f"'{seq}' {kind}\n{step}" if k == 0 else step, fontsize=8)
