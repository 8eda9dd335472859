"""eigrot.photogrammetry: yaw-pitch-roll, DJI gimbal angles, grid convergence,
omega-phi-kappa and camera matrices.

Against the independent reference reference_photogrammetry.py (explicit
products C_En C_nb C_bB of elementary matrices from the frame definitions),
the Pix4D community's worked example, the closed-form Transverse Mercator
convergence, and hypothesis round trips compared as rotations. Tolerances:
1e-13 for float64 matrices and angles away from gimbal lock (a few roundings
of 3x3 products and atan2), 5e-6 degrees for the published 5-decimal values.
"""

from __future__ import annotations

import math
import subprocess
import sys
import warnings

import eigrot
import numpy as np
import pytest
import reference_photogrammetry as ref
from eigrot import photogrammetry as pg
from hypothesis import given, settings
from hypothesis import strategies as st

TOL = 1e-13
D = math.pi / 180

needs_pyproj = pytest.mark.skipif(
    __import__("importlib").util.find_spec("pyproj") is None, reason="pyproj not installed")


def random_ypr(rng, n, margin=0.05):
    return np.column_stack([
        rng.uniform(-math.pi, math.pi, n),
        rng.uniform(-math.pi / 2 + margin, math.pi / 2 - margin, n),
        rng.uniform(-math.pi, math.pi, n),
    ])


def random_rotations(rng, n):
    q = rng.normal(size=(n, 4))
    return eigrot.quat_to_matrix(q)


# ---------------------------------------------------------------------------
# The chain against the reference


def test_ypr_to_opk_is_the_chain():
    rng = np.random.default_rng(1)
    ypr = random_ypr(rng, 500)
    gamma = rng.uniform(-0.1, 0.1, 500)
    opk = pg.ypr_to_opk(ypr, convergence=gamma, gimbal="ignore")
    for a, g, o in zip(ypr, gamma, opk):
        np.testing.assert_allclose(ref.opk_matrix(o), ref.c_eb(a, g), atol=TOL)
        if abs(o[1]) < math.pi / 2 - 0.01:  # the angles themselves, away from phi = +-90
            np.testing.assert_allclose(o, ref.ypr_to_opk(a, g), atol=1e-12)
    # Wolf's object-to-image matrix is C_EB^T
    np.testing.assert_allclose(eigrot.opk_to_matrix(opk[0]), ref.c_eb(ypr[0], gamma[0]).T,
                               atol=TOL)


def test_ypr_to_opk_other_mounts():
    rng = np.random.default_rng(2)
    ypr = random_ypr(rng, 200)
    cams = random_rotations(rng, 200)
    gamma = rng.uniform(-0.1, 0.1, 200)
    opk = pg.ypr_to_opk(ypr, convergence=gamma, camera_to_body=cams, gimbal="ignore")
    for a, g, c, o in zip(ypr, gamma, cams, opk):
        np.testing.assert_allclose(ref.opk_matrix(o), ref.c_eb(a, g, c), atol=TOL)
    # one mount broadcast to all photos; the nadir mount S is the default
    one = pg.ypr_to_opk(ypr, convergence=gamma, camera_to_body=cams[0], gimbal="ignore")
    for a, g, o in zip(ypr, gamma, one):
        np.testing.assert_allclose(ref.opk_matrix(o), ref.c_eb(a, g, cams[0]), atol=TOL)
    np.testing.assert_allclose(
        pg.ypr_to_opk(ypr, convergence=gamma, camera_to_body=ref.S, gimbal="ignore"),
        pg.ypr_to_opk(ypr, convergence=gamma, gimbal="ignore"), atol=TOL)
    # a forward camera (PATB z back = -nose, y up = -down): yaw 0 looks north, horizon level
    fwd = np.array([[0.0, 0, -1], [1, 0, 0], [0, -1, 0]])
    C = eigrot.opk_to_matrix(pg.ypr_to_opk([0.0, 0, 0], camera_to_body=fwd)).T
    np.testing.assert_allclose(C @ [0, 0, -1.0], [0, 1, 0], atol=1e-15)   # view: north
    np.testing.assert_allclose(C @ [0, 1.0, 0], [0, 0, 1], atol=1e-15)    # image top: up


def test_ypr_to_opk_refuses_a_mount_that_is_no_rotation():
    bad = np.diag([1.0, 1.0, -1.0])  # a reflection
    with pytest.raises(ValueError, match=r"^ypr_to_opk: argument 'camera_to_body' is not a "
                                         r"rotation matrix"):
        pg.ypr_to_opk(np.zeros((3, 3)), camera_to_body=bad)
    with pytest.raises(ValueError, match=r"^opk_to_ypr: argument 'camera_to_body'"):
        pg.opk_to_ypr(np.zeros(3), camera_to_body=2 * np.eye(3))
    with pytest.raises(ValueError,
                       match=r"^ypr_to_opk: argument 'camera_to_body'.*\(\.\.\., 3, 3\)"):
        pg.ypr_to_opk(np.zeros(3), camera_to_body=np.eye(2))


def test_sanity_facts():
    o = pg.ypr_to_opk([90.0, 0, 0], degrees=True)  # nose east
    np.testing.assert_allclose(o, [0, 0, -90], atol=1e-13)
    o = pg.ypr_to_opk([0.0, 90, 0], degrees=True)  # nose up
    np.testing.assert_allclose(o, [90, 0, 0], atol=1e-13)
    o = pg.ypr_to_opk([0.0, 0, 20], degrees=True)  # right wing down
    np.testing.assert_allclose(o, [0, 20, 0], atol=1e-13)
    # convergence 0: the local ENU frame, level flight north looks straight down, top north
    C = eigrot.opk_to_matrix(pg.ypr_to_opk([0.0, 0, 0])).T
    np.testing.assert_allclose(C, np.eye(3), atol=0)
    np.testing.assert_allclose(C @ [0, 0, -1.0], [0, 0, -1], atol=0)
    # nadir: kappa = gamma - yaw
    np.testing.assert_allclose(pg.ypr_to_opk([10.0, 0, 0], convergence=-2.0, degrees=True),
                               [0, 0, -12], atol=1e-13)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(yaw=st.floats(-math.pi, math.pi), pitch=st.floats(-1.55, 1.55),
       roll=st.floats(-math.pi, math.pi), gamma=st.floats(-0.2, 0.2))
def test_round_trip_ypr_opk_ypr_as_rotations(yaw, pitch, roll, gamma):
    ypr = np.array([yaw, pitch, roll])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", eigrot.GimbalLockWarning)  # phi = +-90 is fine here
        opk = pg.ypr_to_opk(ypr, convergence=gamma)
    back = pg.opk_to_ypr(opk, convergence=gamma)
    np.testing.assert_allclose(ref.c_nb(back), ref.c_nb(ypr), atol=1e-13)
    assert -math.pi < back[0] <= math.pi and -math.pi < back[2] <= math.pi
    np.testing.assert_allclose(back[1], pitch, atol=1e-12)  # pitch away from +-90 is unique


def test_opk_to_ypr_reference_and_gimbal_policy():
    rng = np.random.default_rng(3)
    opk = random_ypr(rng, 200)[:, [2, 1, 0]]
    gamma = rng.uniform(-0.1, 0.1, 200)
    cams = random_rotations(rng, 200)
    ypr = pg.opk_to_ypr(opk, convergence=gamma, camera_to_body=cams, gimbal="ignore")
    for o, g, c, y in zip(opk, gamma, cams, ypr):
        np.testing.assert_allclose(ref.c_nb(y), ref.c_en(g).T @ ref.opk_matrix(o) @ c.T,
                                   atol=TOL)
    # nose straight down: pitch -90, the ZYX gimbal lock
    locked = pg.ypr_to_opk([0.3, -math.pi / 2, 0.0])
    with pytest.warns(eigrot.GimbalLockWarning, match=r"opk_to_ypr: 1 of 1 .*yaw-pitch-roll"):
        y = pg.opk_to_ypr(locked)
    np.testing.assert_allclose(ref.c_nb(y), ref.c_nb([0.3, -math.pi / 2, 0]), atol=1e-15)
    assert y[2] == 0  # the undetermined split: roll 0
    with pytest.raises(eigrot.GimbalLockError):
        pg.opk_to_ypr(locked, gimbal="raise")
    with pytest.raises(eigrot.GimbalLockError, match="ypr_to_opk"):
        pg.ypr_to_opk([0.0, 0.0, math.pi / 2], gimbal="raise")  # phi = 90
    with pytest.raises(ValueError, match=r"^opk_to_ypr: argument 'gimbal'"):
        pg.opk_to_ypr(locked, gimbal="loud")


def test_nan_in_nan_out():
    o = pg.ypr_to_opk([[np.nan, 0, 0], [0.1, 0.2, 0.3]], convergence=[0.0, np.nan])
    assert np.isnan(o).all()
    y = pg.opk_to_ypr([[0.1, np.nan, 0], [0.1, 0.2, 0.3], [0.1, 0.2, 0.3]],
                      convergence=[0.0, np.nan, 0.0])
    assert np.isnan(y[:2]).all() and not np.isnan(y[2]).any()
    assert np.isnan(pg.dji_gimbal_to_ypr(np.nan, -90.0, 0.0, degrees=True)).all()


def test_dtypes_and_shapes():
    ypr = np.zeros((4, 1, 3), np.float32)
    o = pg.ypr_to_opk(ypr, convergence=np.zeros(5, np.float32))
    assert o.shape == (4, 5, 3) and o.dtype == np.float32
    assert pg.ypr_to_opk(ypr, convergence=0.01).dtype == np.float32  # python float: weak
    assert pg.ypr_to_opk(ypr, convergence=np.zeros(1)).dtype == np.float64
    assert pg.dji_gimbal_to_ypr(np.zeros(3, np.float32), -90, 0).dtype == np.float32
    out = np.empty((4, 5, 3), np.float32)
    assert pg.ypr_to_opk(ypr, convergence=np.zeros(5, np.float32), out=out) is out
    with pytest.raises(ValueError, match=r"^ypr_to_opk: argument 'ypr'.*\(\.\.\., 3\)"):
        pg.ypr_to_opk(np.zeros(4))
    with pytest.raises(ValueError, match=r"^ypr_to_opk: .*broadcast"):
        pg.ypr_to_opk(np.zeros((3, 3)), convergence=np.zeros(2))
    with pytest.raises(TypeError, match=r"^ypr_to_opk: argument 'degrees'"):
        pg.ypr_to_opk(np.zeros(3), degrees="yes")


# ---------------------------------------------------------------------------
# DJI gimbal angles


def test_dji_is_a_rotation_not_pitch_plus_90():
    rng = np.random.default_rng(4)
    a = random_ypr(rng, 300, margin=0.0)
    y = pg.dji_gimbal_to_ypr(a[:, 0], a[:, 1], a[:, 2], gimbal="ignore")
    for d, v in zip(a, y):
        np.testing.assert_allclose(ref.c_nb(v), ref.dji_c_nb(*d), atol=TOL)
    # roll 0: the same as pitch + 90
    np.testing.assert_allclose(pg.dji_gimbal_to_ypr(125.6, -89.9, 0.0, degrees=True),
                               [125.6, 0.1, 0.0], atol=1e-12)


@pytest.mark.parametrize("roll", [180.0, -180.0])
def test_dji_nadir_with_roll_180_looks_down(roll):
    """ODM#1967: nadir frames written as pitch -90, roll +-180 came out facing up."""
    y = pg.dji_gimbal_to_ypr(30.0, -90.0, roll, degrees=True)
    np.testing.assert_allclose(y, [-150.0, 0, 0], atol=1e-12)  # yaw + 180, level
    view = (ref.c_nb(np.deg2rad(y)) @ ref.S) @ [0, 0, -1.0]  # camera -z in NED
    np.testing.assert_allclose(view, [0, 0, 1], atol=1e-12)  # down
    naive = np.deg2rad([30.0, -90.0 + 90.0, roll])  # "pitch + 90"
    assert ((ref.c_nb(naive) @ ref.S) @ [0, 0, -1.0])[2] < -0.99  # would look up


def test_dji_horizontal_frame_is_the_chains_gimbal_lock():
    with pytest.warns(eigrot.GimbalLockWarning, match="dji_gimbal_to_ypr"):
        y = pg.dji_gimbal_to_ypr(20.0, 0.0, 0.0, degrees=True)
    np.testing.assert_allclose(y, [20.0, 90.0, 0.0], atol=1e-12)
    # ... and its omega-phi-kappa is still right: a camera looking north-north-east
    o = pg.ypr_to_opk(y, degrees=True)
    view = eigrot.opk_to_matrix(o, degrees=True).T @ [0, 0, -1.0]
    np.testing.assert_allclose(view, [math.sin(20 * D), math.cos(20 * D), 0], atol=1e-12)


# ---------------------------------------------------------------------------
# The Pix4D community's worked example

PIX4D_LAT = 54 + 31 / 60 + 54.39 / 3600
PIX4D_LON = 18 + 32 / 60 + 47.40 / 3600
PIX4D_OPK = [-0.06101, -0.07923, -127.59868]  # degrees, as published (5 decimals)


@needs_pyproj
def test_pix4d_worked_example():
    """"Kappa, omega, phi angles - working example" (Pix4D community): DJI GimbalRoll
    0.00, GimbalYaw 125.60, GimbalPitch -89.90 at 54 31' 54.39" N, 18 32' 47.40" E,
    UTM 34N (EPSG:32634) -> omega -0.06101, phi -0.07923, kappa -127.59868 deg."""
    ypr = pg.dji_gimbal_to_ypr(125.60, -89.90, 0.00, degrees=True)
    opk = pg.ypr_to_opk(ypr, lon=PIX4D_LON, lat=PIX4D_LAT, crs="EPSG:32634", degrees=True)
    np.testing.assert_allclose(opk, PIX4D_OPK, rtol=0, atol=5e-6)
    # the same through the explicit convergence and the reference chain
    g = pg.grid_convergence(PIX4D_LON, PIX4D_LAT, 32634, degrees=True)
    assert -2.0 < g < -1.99  # west of the central meridian 21 E, north: negative
    want = ref.ypr_to_opk(ref.ypr_of(ref.dji_c_nb(125.6 * D, -89.9 * D, 0.0)), float(g) * D)
    np.testing.assert_allclose(opk, np.rad2deg(want), atol=1e-10)
    # without the convergence kappa is off by ~2 deg (what ignoring it costs)
    assert abs(pg.ypr_to_opk(ypr, degrees=True)[2] - PIX4D_OPK[2]) > 1.9


# ---------------------------------------------------------------------------
# Grid convergence


@needs_pyproj
@pytest.mark.parametrize("epsg,lon0,lats", [
    (32634, 21.0, [0.5, 30.0, 54.5, 70.0]),      # UTM 34N
    (32734, 21.0, [-0.5, -30.0, -54.5, -70.0]),  # UTM 34S
    (32633, 15.0, [10.0, 45.0, 80.0]),           # UTM 33N
])
def test_grid_convergence_transverse_mercator(epsg, lon0, lats):
    for lat in lats:
        for dl in (-2.5, -1.0, -0.01, 0.0, 0.3, 2.0):
            lon = lon0 + dl
            g = pg.grid_convergence(math.radians(lon), math.radians(lat), epsg)
            series = ref.tm_convergence(math.radians(lon), math.radians(lat), math.radians(lon0))
            assert abs(g - series) <= 2e-9, (lat, dl, g, series)
            # the closed form gamma ~ (lon - lon0) sin(lat), to its third-order error
            simple = math.radians(dl) * math.sin(math.radians(lat))
            assert abs(g - simple) <= abs(math.radians(dl)) ** 3 / 2 + 1e-12
            # sign (design.md: negative west of the central meridian in the north)
            if dl != 0:
                assert np.sign(g) == np.sign(dl) * np.sign(lat)


@needs_pyproj
def test_grid_convergence_arrays_dtypes_nan():
    lon = np.array([[18.0], [20.0], [np.nan]], np.float32)
    lat = np.array([50.0, 55.0], np.float32)
    g = pg.grid_convergence(lon, lat, "EPSG:32634", degrees=True)
    assert g.shape == (3, 2) and g.dtype == np.float32
    assert np.isnan(g[2]).all() and np.isfinite(g[:2]).all()
    g64 = pg.grid_convergence(lon.astype(float), lat, "EPSG:32634", degrees=True)
    assert g64.dtype == np.float64
    np.testing.assert_allclose(g[:2], g64[:2], rtol=1e-6)
    # radians by default
    np.testing.assert_allclose(pg.grid_convergence(np.deg2rad(18.0), np.deg2rad(50.0), 32634),
                               np.deg2rad(g64[0, 0]), rtol=1e-12)
    # WKT, PROJ strings, pyproj.CRS and a compound CRS all work
    import pyproj

    c = pyproj.CRS.from_epsg(32634)
    for crs in (c, c.to_wkt(), "+proj=utm +zone=34 +datum=WGS84", "EPSG:32634+5773"):
        assert pg.grid_convergence(18.0, 50.0, crs, degrees=True) == pytest.approx(g64[0, 0])
    assert pg.grid_convergence(np.zeros(0), 1.0, 32634).shape == (0,)


@needs_pyproj
@pytest.mark.parametrize("lat", [90.5, -91.0, np.inf, -np.inf])
def test_grid_convergence_bad_latitude(lat):
    with pytest.raises(ValueError, match=r"^grid_convergence: argument 'lat' must be a latitude"
                                         r" in \[-90, 90\]"):
        pg.grid_convergence([18.0, 19.0], [50.0, lat], 32634, degrees=True)
    with pytest.raises(ValueError, match=r"^ypr_to_opk: argument 'lat'"):
        pg.ypr_to_opk(np.zeros(3), lon=18.0, lat=lat, crs=32634, degrees=True)
    with pytest.raises(ValueError, match=r"argument 'lat'.*pi/2"):
        pg.grid_convergence(0.3, 2.0, 32634)  # radians: 2 rad is 114 degrees


@needs_pyproj
@pytest.mark.parametrize("crs,what", [
    ("EPSG:4326", "geographic"),      # WGS 84 lon/lat: not projected
    (4979, "geographic"),
    ("EPSG:99999", "EPSG:99999"),     # unknown code
    ("not a crs", "not a crs"),
    (None, "None"),
])
def test_grid_convergence_bad_crs(crs, what):
    with pytest.raises(ValueError) as e:
        pg.grid_convergence(18.0, 50.0, crs, degrees=True)
    msg = str(e.value)
    assert msg.startswith("grid_convergence: argument 'crs'") and "projected" in msg, msg
    assert what in msg, msg


@needs_pyproj
def test_grid_convergence_bad_longitude_and_types():
    with pytest.raises(ValueError, match=r"^grid_convergence: argument 'lon' must be finite"):
        pg.grid_convergence(np.inf, 50.0, 32634, degrees=True)
    with pytest.raises(TypeError, match=r"^grid_convergence: argument 'lon'"):
        pg.grid_convergence("18", 50.0, 32634)
    with pytest.raises(ValueError, match=r"^grid_convergence: arguments 'lon' and 'lat' do not "
                                         r"broadcast"):
        pg.grid_convergence(np.zeros(2), np.zeros(3), 32634)


def test_grid_convergence_without_pyproj(monkeypatch):
    from eigrot.photogrammetry import _geo

    monkeypatch.setitem(sys.modules, "pyproj", None)  # import pyproj -> ImportError
    _geo._proj_cached.cache_clear()
    with pytest.raises(ImportError, match=r'pip install "eigrot\[geo\]"'):
        pg.grid_convergence(18.0, 50.0, 32634, degrees=True)
    with pytest.raises(ImportError, match=r'pip install "eigrot\[geo\]"'):
        pg.ypr_to_opk(np.zeros(3), lon=18.0, lat=50.0, crs=32634, degrees=True)
    _geo._proj_cached.cache_clear()


@needs_pyproj
def test_lon_lat_crs_convenience():
    rng = np.random.default_rng(5)
    ypr = random_ypr(rng, 50)
    lon = rng.uniform(18.0, 24.0, 50)
    lat = rng.uniform(40.0, 60.0, 50)
    g = pg.grid_convergence(lon, lat, 32634, degrees=True)
    a = pg.ypr_to_opk(np.rad2deg(ypr), lon=lon, lat=lat, crs=32634, degrees=True,
                      gimbal="ignore")
    b = pg.ypr_to_opk(np.rad2deg(ypr), convergence=g, degrees=True, gimbal="ignore")
    np.testing.assert_allclose(a, b, atol=1e-12)
    back = pg.opk_to_ypr(a, lon=lon, lat=lat, crs=32634, degrees=True, gimbal="ignore")
    np.testing.assert_allclose(eigrot.euler_to_matrix(back, "ZYX", degrees=True),
                               eigrot.euler_to_matrix(ypr, "ZYX"), atol=1e-12)
    with pytest.raises(ValueError, match=r"^ypr_to_opk: arguments 'lon', 'lat' and 'crs' go "
                                         r"together.*'crs'"):
        pg.ypr_to_opk(np.zeros(3), lon=18.0, lat=50.0)
    with pytest.raises(ValueError, match=r"^opk_to_ypr: give either 'convergence' or"):
        pg.opk_to_ypr(np.zeros(3), convergence=0.1, lon=18.0, lat=50.0, crs=32634)


# ---------------------------------------------------------------------------
# Cameras


def test_opk_to_camera_matrix_conventions():
    rng = np.random.default_rng(6)
    opk = random_ypr(rng, 200)[:, [2, 1, 0]]
    patb = pg.opk_to_camera_matrix(opk, convention="patb")
    cv = pg.opk_to_camera_matrix(opk)
    np.testing.assert_array_equal(patb, eigrot.opk_to_matrix(opk))
    np.testing.assert_array_equal(cv, ref.F_OPENCV @ patb)
    for o, r in zip(opk, cv):
        np.testing.assert_allclose(r, ref.world_to_camera(o), atol=TOL)
    np.testing.assert_allclose(pg.camera_matrix_to_opk(cv), opk, atol=1e-12)
    np.testing.assert_allclose(pg.camera_matrix_to_opk(patb, convention="patb"), opk, atol=1e-12)
    with pytest.raises(ValueError, match=r"^opk_to_camera_matrix: argument 'convention' must be "
                                         r"'opencv' or 'patb', got 'colmap'"):
        pg.opk_to_camera_matrix(opk, convention="colmap")
    with pytest.raises(ValueError, match=r"^camera_matrix_to_opk: argument 'convention'"):
        pg.camera_matrix_to_opk(cv, convention=None)


def test_projection_of_a_point_below_a_nadir_camera():
    """A point straight below a camera at height 100 m is in front of it (OpenCV z > 0),
    behind the PATB z axis (z < 0), and at the image centre in both."""
    opk = pg.ypr_to_opk([0.7, 0.0, 0.0])
    C = np.array([500.0, 200.0, 100.0])
    X = np.array([500.0, 200.0, 0.0])
    for conv, sign in (("opencv", 1), ("patb", -1)):
        R = pg.opk_to_camera_matrix(opk, convention=conv)
        t = pg.camera_translation(R, C)
        x = R @ X + t
        np.testing.assert_allclose(x, [0, 0, sign * 100.0], atol=1e-12)
        np.testing.assert_allclose(pg.camera_center(R, t), C, atol=1e-12)


def test_camera_matrix_to_opk_refuses_no_rotation():
    R = np.stack([np.eye(3), np.diag([1.0, 1, -1])])
    with pytest.raises(ValueError) as e:
        pg.camera_matrix_to_opk(R)
    msg = str(e.value)
    assert msg.startswith("camera_matrix_to_opk: argument 'R' is not a rotation matrix"), msg
    assert "1 of 2, first at index (1,)" in msg and "check=False" in msg, msg
    assert np.isfinite(pg.camera_matrix_to_opk(R, check=False)).all()
    with pytest.raises(ValueError, match=r"^camera_center: argument 'R' is not a rotation"):
        pg.camera_center(R, np.zeros(3))
    with pytest.raises(ValueError, match=r"^camera_translation: argument 'R' is not a rotation"):
        pg.camera_translation(2 * np.eye(3), np.zeros(3))
    np.testing.assert_array_equal(pg.camera_translation(2 * np.eye(3), np.ones(3), check=False),
                                  [-2.0, -2, -2])


def test_poses_and_flips():
    rng = np.random.default_rng(7)
    R = random_rotations(rng, 100)
    C = rng.uniform(-1e3, 1e3, (100, 3))
    t = pg.camera_translation(R, C)
    np.testing.assert_allclose(t, -np.einsum("nij,nj->ni", R, C), atol=1e-12)
    np.testing.assert_allclose(pg.camera_center(R, t), C, atol=1e-9)
    np.testing.assert_allclose(pg.camera_center(R, t[0]),
                               -np.einsum("nji,j->ni", R, t[0]), atol=1e-12)  # broadcast
    F = ref.F_OPENCV
    np.testing.assert_array_equal(pg.flip_camera_axes(R), F @ R)
    np.testing.assert_array_equal(pg.flip_camera_axes(pg.flip_camera_axes(R)), R)
    np.testing.assert_array_equal(pg.flip_camera_axes(R, camera_to_world=True), R @ F)
    # the flip of a pose keeps the centre: (F R, F t) has the same C
    np.testing.assert_allclose(pg.camera_center(pg.flip_camera_axes(R), t @ F), C, atol=1e-9)
    with pytest.raises(TypeError, match=r"^flip_camera_axes: argument 'camera_to_world'"):
        pg.flip_camera_axes(R, camera_to_world=None)


# ---------------------------------------------------------------------------
# Packaging: lazy import, doctests


def test_import_eigrot_does_not_import_photogrammetry_or_pyproj():
    code = ("import sys, eigrot; assert 'eigrot.photogrammetry' not in sys.modules; "
            "assert 'pyproj' not in sys.modules; import eigrot.photogrammetry as p; "
            "assert 'pyproj' not in sys.modules; assert eigrot.photogrammetry is p; "
            "print(p.ypr_to_opk([0.0, 0, 0]).tolist())")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert r.stdout.strip() == "[0.0, 0.0, 0.0]"


@pytest.mark.parametrize("name", ["eigrot.photogrammetry", "eigrot.photogrammetry._chain",
                                  "eigrot.photogrammetry._camera", "eigrot.photogrammetry._geo"])
def test_doctests(name):
    import doctest
    import importlib

    if name.endswith(("photogrammetry", "_geo")):
        pytest.importorskip("pyproj")
    mod = importlib.import_module(name)
    result = doctest.testmod(mod, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0 and result.failed == 0
