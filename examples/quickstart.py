"""A short, printed tour of eigrot's conversions.

Run:  python examples/quickstart.py
"""

import eigrot
import numpy as np

np.set_printoptions(precision=6, suppress=True)


def show(title: str, value: object) -> None:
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

# Photogrammetry: omega-phi-kappa, M = M_z(kappa) M_y(phi) M_x(omega) (passive),
# Wolf's object-to-image matrix.
opk = np.deg2rad([2.0, -5.0, 95.0])
M_opk = eigrot.opk_to_matrix(opk)
show("omega-phi-kappa (2, -5, 95) deg -> matrix:", M_opk)
q_opk = eigrot.matrix_to_quat(M_opk)
ax_opk, an_opk = eigrot.quat_to_axis_angle(q_opk)
show("-> quaternion -> axis-angle:", f"{q_opk} -> axis {ax_opk}, {np.rad2deg(an_opk):.6f} deg")
show("and back to omega-phi-kappa (deg):",
     eigrot.matrix_to_opk(eigrot.axis_angle_to_matrix(ax_opk, an_opk), degrees=True))
show("the same matrix as intrinsic XYZ Euler angles, passive:",
     np.allclose(eigrot.euler_to_matrix(opk, "XYZ", passive=True), M_opk))

# Gimbal lock: at phi = 90 deg only omega + kappa is determined.
import warnings  # noqa: E402

M_lock = eigrot.opk_to_matrix(np.deg2rad([10.0, 90.0, 30.0]))
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    back = eigrot.matrix_to_opk(M_lock, degrees=True)
show("phi = 90 deg: omega-phi-kappa (10, 90, 30) comes back as", back)
show("... with a warning:", f"{caught[0].category.__name__}: {str(caught[0].message)[:70]}...")
show("... and still reproduces the matrix:",
     np.abs(eigrot.opk_to_matrix(back, degrees=True) - M_lock).max() < 1e-15)
show("is_gimbal_lock for OPK (= 'XYZ', passive=True):",
     eigrot.is_gimbal_lock(M_lock, "XYZ", passive=True))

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
