"""A camera over the ground: PATB axes (x right, y up, z back), OpenCV axes
(x right, y down, z forward), and where omega, phi and kappa act."""
import eigrot
import matplotlib.pyplot as plt
import numpy as np

opk = np.deg2rad([8.0, -12.0, 25.0])
# Wolf's object-to-image matrix M; its transpose has the PATB camera axes
# (in world coordinates: east, north, up) as columns.
C_EB = eigrot.opk_to_matrix(opk).T
C = np.array([0.0, 0.0, 3.0])
cv = C_EB @ np.diag([1.0, -1.0, -1.0])  # OpenCV: y and z flipped

fig = plt.figure(figsize=(8.0, 4.2))
for n, (axes, title, names) in enumerate((
        (C_EB, "PATB / photogrammetric (x right, y up, z back)", ("x", "y", "z")),
        (cv, "OpenCV / COLMAP / OpenSfM (x right, y down, z forward)", ("x", "y", "z")))):
    ax = fig.add_subplot(1, 2, n + 1, projection="3d")
    g = np.linspace(-2, 2, 5)
    for s in g:
        ax.plot([s, s], [-2, 2], [0, 0], color="0.85", lw=0.6)
        ax.plot([-2, 2], [s, s], [0, 0], color="0.85", lw=0.6)
    ax.text(2.2, 0, 0, "E", color="0.4")
    ax.text(0, 2.2, 0, "N", color="0.4")
    # the image footprint: rays through the corners of the image plane
    look = -C_EB[:, 2]
    for sx, sy in ((1, 1), (1, -1), (-1, -1), (-1, 1)):
        d = look + 0.45 * sx * C_EB[:, 0] + 0.3 * sy * C_EB[:, 1]
        p = C + d * (C[2] / -d[2])
        ax.plot(*np.stack([C, p]).T, color="0.6", lw=0.7)
    for i, col in enumerate(("C3", "C2", "C0")):
        ax.quiver(*C, *axes[:, i], color=col, lw=2, arrow_length_ratio=0.15)
        ax.text(*(C + 1.2 * axes[:, i]), names[i], color=col)
    if n == 0:
        ax.text(*(C + 1.5 * C_EB[:, 0]), r"$\omega$: about x", color="C3", fontsize=8)
        ax.text(*(C + 1.5 * C_EB[:, 1]), r"$\varphi$: about y", color="C2", fontsize=8)
        ax.text(*(C + 1.6 * C_EB[:, 2]), r"$\kappa$: about z", color="C0", fontsize=8)
    ax.set_xlim(-2, 2)
    ax.set_ylim(-2, 2)
    ax.set_zlim(0, 4)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_zticks([])
    ax.view_init(elev=18, azim=-60)
    ax.set_title(title, fontsize=8)
