"""Active vs passive: R_z(t) turns the vector
M_z(t) = R_z(t)^T turns the axes."""
import eigrot
import matplotlib.pyplot as plt
import numpy as np

t = np.deg2rad(35.0)
v = np.array([1.0, 0.35, 0.0])
R = eigrot.elementary_matrix("z", t)                 # active
M = eigrot.elementary_matrix("z", t, passive=True)   # passive = R^T

fig, (a1, a2) = plt.subplots(1, 2, figsize=(7.2, 3.4))
for ax in (a1, a2):
    ax.set_aspect("equal")
    ax.set_xlim(-0.8, 1.3)
    ax.set_ylim(-0.4, 1.3)
    ax.axis("off")
    for e, name in ((np.array([1.0, 0, 0]), "x"), (np.array([0, 1.0, 0]), "y")):
        ax.annotate("", e[:2], (0, 0), arrowprops=dict(arrowstyle="->", color="0.6"))
        ax.text(*(1.07 * e[:2]), name, color="0.45")

w = R @ v
a1.annotate("", v[:2], (0, 0), arrowprops=dict(arrowstyle="-|>", color="C0", lw=2))
a1.annotate("", w[:2], (0, 0), arrowprops=dict(arrowstyle="-|>", color="C3", lw=2))
a1.text(*(v[:2] + [0.03, -0.08]), "v", color="C0")
a1.text(*(w[:2] + [0.03, 0.02]), r"$R_z(t)\,v$", color="C3")
a1.set_title("active (default): the vector turns by +t\n"
             r"elementary_matrix('z', t) @ v", fontsize=9)

# Passive: the same vector, new axes x', y' (the columns of M^T = R).
a2.annotate("", v[:2], (0, 0), arrowprops=dict(arrowstyle="-|>", color="C0", lw=2))
a2.text(*(v[:2] + [0.03, -0.08]), "v", color="C0")
for k, name in ((0, "x'"), (1, "y'")):
    e = R[:, k]
    a2.annotate("", e[:2], (0, 0), arrowprops=dict(arrowstyle="-|>", color="C2", lw=2))
    a2.text(*(1.08 * e[:2]), name, color="C2")
c = M @ v
a2.set_title("passive (passive=True): the axes turn by +t\n"
             f"M_z(t) @ v = [{c[0]:.2f}, {c[1]:.2f}, {c[2]:.0f}]: v in x', y'", fontsize=9)
