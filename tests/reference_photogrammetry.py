"""Independent reference for eigrot.photogrammetry, from the frame definitions.

Plain numpy, one rotation at a time, never calling eigrot (design.md, "Wave 2:
Photogrammetry and cameras"): body b (x forward, y right, z down), navigation
n (north, east, down), camera B (PATB: x right, y image top, z backwards),
world E (east, north, up / easting, northing, up)::

    C_nb = R_z(yaw) R_y(pitch) R_x(roll)
    C_bB = S (nadir camera),  C_En = R_z(gamma) S,  S = [[0,1,0],[1,0,0],[0,0,-1]]
    C_EB = C_En C_nb C_bB = R_x(omega) R_y(phi) R_z(kappa)

The angles are read back from the matrices with the textbook formulas (valid
away from gimbal lock), and the Transverse Mercator convergence is Krueger's
series as printed in Snyder, *Map Projections - A Working Manual* (USGS 1395,
1987), eq. 8-11 ff., for comparison with pyproj.
"""

from __future__ import annotations

import math

import numpy as np

S = np.array([[0.0, 1, 0], [1, 0, 0], [0, 0, -1]])
F_OPENCV = np.diag([1.0, -1.0, -1.0])  # PATB <-> OpenCV camera axes


def Rx(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def Ry(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, 0, s], [0, 1.0, 0], [-s, 0, c]])


def Rz(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def c_nb(ypr):
    """Body to NED: R_z(yaw) R_y(pitch) R_x(roll)."""
    y, p, r = ypr
    return Rz(y) @ Ry(p) @ Rx(r)


def c_en(gamma):
    """NED to grid east-north-up: R_z(gamma) S."""
    return Rz(gamma) @ S


def c_eb(ypr, gamma=0.0, c_bb=S):
    """Camera (PATB) to world: C_En C_nb C_bB."""
    return c_en(gamma) @ c_nb(ypr) @ np.asarray(c_bb, float)


def opk_matrix(opk):
    """Pix4D's C_EB of omega-phi-kappa: R_x(omega) R_y(phi) R_z(kappa)."""
    o, p, k = opk
    return Rx(o) @ Ry(p) @ Rz(k)


def opk_of(M):
    """omega, phi, kappa of C_EB = R_x R_y R_z (away from phi = +-90 deg)."""
    phi = math.asin(max(-1.0, min(1.0, M[0, 2])))
    omega = math.atan2(-M[1, 2], M[2, 2])
    kappa = math.atan2(-M[0, 1], M[0, 0])
    return np.array([omega, phi, kappa])


def ypr_of(M):
    """yaw, pitch, roll of C_nb = R_z R_y R_x (away from pitch = +-90 deg)."""
    pitch = -math.asin(max(-1.0, min(1.0, M[2, 0])))
    yaw = math.atan2(M[1, 0], M[0, 0])
    roll = math.atan2(M[2, 1], M[2, 2])
    return np.array([yaw, pitch, roll])


def ypr_to_opk(ypr, gamma=0.0, c_bb=S):
    return opk_of(c_eb(ypr, gamma, c_bb))


def opk_to_ypr(opk, gamma=0.0, c_bb=S):
    """C_nb = C_En^T C_EB C_bB^T."""
    return ypr_of(c_en(gamma).T @ opk_matrix(opk) @ np.asarray(c_bb, float).T)


def dji_c_nb(yaw, pitch, roll):
    """The looking-down body of a DJI gimbal attitude: C_nb(dji) R_y(90 deg)."""
    return c_nb((yaw, pitch, roll)) @ Ry(math.pi / 2)


def world_to_camera(opk, convention="opencv"):
    """x_cam = R (X - C): PATB R = C_EB^T; OpenCV R = F C_EB^T."""
    R = opk_matrix(opk).T
    return F_OPENCV @ R if convention == "opencv" else R


# WGS 84
A_WGS84 = 6378137.0
F_WGS84 = 1 / 298.257223563


def tm_convergence(lon, lat, lon0, f=F_WGS84):
    """Transverse Mercator grid convergence (radians) from Krueger's series
    (Snyder 1987, p. 62 ff.): gamma = dl sin(lat) [1 + dl^2 cos^2 (1 + 3 eta^2
    + 2 eta^4) / 3 + dl^4 cos^4 (2 - tan^2) / 15], eta^2 = e'^2 cos^2(lat).
    Its first term is the closed form gamma ~ (lon - lon0) sin(lat). All
    arguments in radians."""
    e2 = f * (2 - f)
    ep2 = e2 / (1 - e2)
    dl = lon - lon0
    c, s = math.cos(lat), math.sin(lat)
    eta2 = ep2 * c * c
    t2 = math.tan(lat) ** 2
    return dl * s * (1 + dl**2 * c**2 * (1 + 3 * eta2 + 2 * eta2**2) / 3
                     + dl**4 * c**4 * (2 - t2) / 15)
