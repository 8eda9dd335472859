"""A short, printed tour of eigrot's conversions.

Run:  python examples/quickstart.py
"""

import numpy as np

import eigrot

np.set_printoptions(precision=6, suppress=True)


def show(title, value):
    print(f"{title}\n{value}\n")


# A rotation of 120 degrees about the axis (1, 1, 1): it cycles x -> y -> z.
axis, angle = np.array([1.0, 1.0, 1.0]), np.deg2rad(120.0)
M = eigrot.axis_angle_to_matrix(axis, angle)
show("axis-angle (1,1,1), 120 deg -> matrix (M @ v rotates v):", M)
show("M @ [1, 0, 0] (x goes to y):", M @ [1.0, 0.0, 0.0])

q = eigrot.matrix_to_quat(M)
show("matrix -> quaternion [w, x, y, z] (canonical, w >= 0):", q)
show("same rotation with quat_rotate(q, v) = q v q*:", eigrot.quat_rotate(q, [1.0, 0.0, 0.0]))
show("quaternion -> scipy/Eigen layout [x, y, z, w]:", eigrot.wxyz_to_xyzw(q))

back_axis, back_angle = eigrot.matrix_to_axis_angle(M)
show("matrix -> axis-angle:", f"axis {back_axis}, angle {np.rad2deg(back_angle):.6f} deg")
show("matrix -> rotation vector (angle * axis):", eigrot.matrix_to_rotvec(M))

# Composition: the Hamilton product p q rotates by q first, then p.
p = eigrot.axis_angle_to_quat([0, 0, 1], np.pi / 2)
pq = eigrot.quat_multiply(p, q)
ok = np.allclose(eigrot.quat_to_matrix(pq), eigrot.quat_to_matrix(p) @ M)
show("R(p q) == R(p) @ R(q):", ok)

# 180 degrees, the case trace-based formulas get wrong:
R180 = eigrot.elementary_matrix("y", np.pi)
show("180 deg about y -> quaternion:", eigrot.matrix_to_quat(R180))

# Active vs passive elementary matrices:
show("active R_x(30 deg):", eigrot.elementary_matrix("x", 30, degrees=True))
show("passive M_x(30 deg) = R_x^T:", eigrot.elementary_matrix("x", 30, degrees=True, passive=True))

# Batches: one call, one pass in C++; float32 stays float32.
rng = np.random.default_rng(0)
qs = eigrot.quat_normalize(rng.normal(size=(100_000, 4)).astype(np.float32))
Ms = eigrot.quat_to_matrix(qs)
show("100000 float32 quaternions -> matrices:", f"{Ms.shape} {Ms.dtype}, all rotations: "
     f"{bool(eigrot.is_rotation_matrix(Ms).all())}")

# A matrix that is not a rotation gets a clear error:
try:
    eigrot.matrix_to_quat(np.diag([1.0, 1.0, -1.0]))
except ValueError as e:
    show("a reflection is refused:", e)
