"""eigrot.io: the pose file formats, their conventions, round trips and bad input.

The sample files in tests/data/io/ were written by hand from each format's
documentation; tests/data/io/README.md works out their two cameras by hand (the
HAND table below), independently of eigrot's code.
"""

from __future__ import annotations

import math
import os
import pathlib
import subprocess
import sys

import eigrot
import numpy as np
import pytest

io = pytest.importorskip("eigrot.io")

DATA = pathlib.Path(__file__).resolve().parent / "data" / "io"

SAMPLES = {
    "pix4d": "pix4d_calibrated_external_camera_parameters.txt",
    "pix4d-csv": "pix4d_geolocation.csv",
    "metashape": "metashape_reference.csv",
    "colmap": "colmap_images.txt",
    "opensfm": "opensfm_reconstruction.json",
}

# The two cameras of the samples, from tests/data/io/README.md (worked by hand)
HAND_NAMES = ["DJI_0001.JPG", "DJI_0002.JPG"]
HAND_C = np.array([[500000.0, 6000000.0, 120.0], [500010.0, 6000000.0, 120.0]])
HAND_R = np.array([np.diag([1.0, -1.0, -1.0]),                       # opk (0, 0, 0): nadir
                   [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]])  # opk (0, 0, 90)


def random_poses(n=7, seed=3, crs="EPSG:32634"):
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(n, 4))
    R = eigrot.quat_to_matrix(q / np.linalg.norm(q, axis=1, keepdims=True))
    C = np.array([500000.0, 6000000.0, 100.0]) + rng.uniform(-300, 300, size=(n, 3))
    return io.Poses([f"IMG_{i:04d}.JPG" for i in range(n)], C, R, crs)


def assert_same_poses(a, b, *, atol_pos=1e-6, atol_rot=1e-9):
    assert a.names == b.names
    np.testing.assert_allclose(a.positions, b.positions, atol=atol_pos, rtol=0)
    np.testing.assert_allclose(a.rotations, b.rotations, atol=atol_rot, rtol=0)


# --- each format: detected, and read to the hand-checked cameras ---------------------------
@pytest.mark.parametrize("fmt", list(SAMPLES))
def test_sample_detected_and_read_to_hand_values(fmt):
    path = DATA / SAMPLES[fmt]
    assert io.detect_format(str(path)) == fmt
    p = io.read(path)
    assert p.names == HAND_NAMES
    np.testing.assert_allclose(p.positions, HAND_C, atol=1e-7, rtol=0)
    np.testing.assert_allclose(p.rotations, HAND_R, atol=1e-12, rtol=0)


def test_hand_record_optical_axis_and_image_top():
    # camera 2 (kappa 90): optical axis (camera +z, OpenCV) straight down, image top (-y) west
    R = io.read(DATA / SAMPLES["pix4d"]).rotations[1]
    np.testing.assert_allclose(R.T @ [0, 0, 1], [0, 0, -1], atol=1e-12)
    np.testing.assert_allclose(R.T @ [0, -1, 0], [-1, 0, 0], atol=1e-12)


def test_omega_90_looks_north():
    # C_EB = R_x(90): the PATB z (backwards) is south, so the camera looks north, horizontally
    p = io.Poses.from_opk(["a"], [[0, 0, 0]], [[90.0, 0, 0]], degrees=True)
    np.testing.assert_allclose(p.rotations[0].T @ [0, 0, 1], [0, 1, 0], atol=1e-12)


def test_metashape_crs_and_estimated_columns(tmp_path):
    assert io.read(DATA / SAMPLES["metashape"]).crs == "EPSG:32634"
    f = tmp_path / "est.csv"
    f.write_text("#Label,X,Y,Z,Omega,Phi,Kappa,X_est,Y_est,Z_est,Omega_est,Phi_est,Kappa_est\n"
                 "a.jpg,1,2,3,0,0,0,10,20,30,0,0,90\n")
    p = io.read(f, "metashape")
    np.testing.assert_allclose(p.positions, [[10, 20, 30]])
    np.testing.assert_allclose(p.opk(degrees=True), [[0, 0, 90]], atol=1e-12)


def test_pix4d_csv_latitude_first():
    p = io.read(DATA / "pix4d_geolocation_latlon.csv")
    assert p.crs == "EPSG:4326"
    np.testing.assert_allclose(p.positions, [[18.5465, 54.531775, 120.0]])
    np.testing.assert_allclose(p.opk(degrees=True), [[-0.06101, -0.07923, -127.59868]], atol=1e-10)


def test_colmap_points2d_and_ids_kept(tmp_path):
    p = io.read(DATA / SAMPLES["colmap"])
    assert p.extras["colmap_points2d"] == ["2362.39 248.498 58396 1784.7 268.254 -1", ""]
    io.write(p, tmp_path / "images.txt", "colmap")
    lines = (tmp_path / "images.txt").read_text().splitlines()
    rec = [ln for ln in lines if not ln.startswith("#")]
    assert len(rec) == 4  # two lines per image, the empty POINTS2D line included
    assert rec[0].split()[0] == "1" and rec[0].split()[-1] == "DJI_0001.JPG"
    assert rec[1] == "2362.39 248.498 58396 1784.7 268.254 -1"
    assert rec[3] == ""
    assert io.read(tmp_path / "images.txt").extras["colmap_points2d"] == \
        p.extras["colmap_points2d"]


def test_opensfm_shot_fields_and_cameras_kept(tmp_path):
    p = io.read(DATA / SAMPLES["opensfm"])
    io.write(p, tmp_path / "r.json", "opensfm")
    import json

    shot = json.loads((tmp_path / "r.json").read_text())[0]["shots"]["DJI_0002.JPG"]
    assert shot["camera"] == "v2 dji fc6310 4864 3648 brown 0.6666"
    assert shot["capture_time"] == 1600000002.0
    np.testing.assert_allclose(shot["translation"], [-6000000.0, -500010.0, 120.0], atol=1e-6)
    np.testing.assert_allclose(shot["rotation"], np.pi / math.sqrt(2) * np.array([1, 1, 0]),
                               atol=1e-12)


# --- round trips ---------------------------------------------------------------------------
@pytest.mark.parametrize("fmt", list(SAMPLES))
def test_round_trip_each_format(tmp_path, fmt):
    p = random_poses()
    io.write(p, tmp_path / "out", fmt)
    q = io.read(tmp_path / "out", fmt)
    assert_same_poses(p, q)
    if fmt == "metashape":
        assert q.crs == "EPSG:32634"


@pytest.mark.parametrize("src", list(SAMPLES))
@pytest.mark.parametrize("dst", list(SAMPLES))
def test_every_reader_feeds_every_writer(tmp_path, src, dst):
    p = io.read(DATA / SAMPLES[src])
    io.write(p, tmp_path / "a", dst)
    q = io.read(tmp_path / "a", dst)
    io.write(q, tmp_path / "b", src)
    r = io.read(tmp_path / "b", src)
    for x in (q, r):
        assert x.names == HAND_NAMES
        np.testing.assert_allclose(x.positions, HAND_C, atol=1e-7, rtol=0)
        np.testing.assert_allclose(x.rotations, HAND_R, atol=1e-12, rtol=0)


@pytest.mark.parametrize("fmt", list(SAMPLES))
def test_names_with_blanks_and_unicode(tmp_path, fmt):
    p = random_poses(n=3)
    p.names[:] = ["flight 1/DJI 0001.JPG", "Überflug_é.JPG", "x"]
    io.write(p, tmp_path / "o", fmt)
    assert io.read(tmp_path / "o", fmt).names == p.names


def test_empty_poses_round_trip(tmp_path):
    p = io.Poses([], [], [])
    for fmt in io.WRITE_FORMATS:
        io.write(p, tmp_path / fmt, fmt)
        assert len(io.read(tmp_path / fmt, fmt)) == 0


# --- reprojection --------------------------------------------------------------------------
def _azimuth_moved(tr, C, d):
    """Grid azimuth (radians) in the target CRS of the horizontal direction d at C, by points."""
    a = np.array(tr.transform(*C))
    b = np.array(tr.transform(*(C + 10.0 * np.array([d[0], d[1], 0.0]))))
    return math.atan2(b[0] - a[0], b[1] - a[1])


def test_reproject_turns_directions_as_pyproj_moves_points():
    pyproj = pytest.importorskip("pyproj")
    p = random_poses(n=5)
    q = io.reproject(p, "EPSG:32633")  # the neighbouring UTM zone: ~4.9 deg of convergence
    tr = pyproj.Transformer.from_crs("EPSG:32634", "EPSG:32633", always_xy=True)
    turned = []
    for i in range(len(p)):
        np.testing.assert_allclose(q.positions[i], tr.transform(*p.positions[i]), atol=1e-6)
        for axis in np.eye(3):  # each camera axis as a world direction, source vs target
            d_src = p.rotations[i].T @ axis
            d_dst = q.rotations[i].T @ axis
            # the vertical is the same in both; the horizontal part turns as pyproj moves
            # points (map scale factors stretch the horizontal, not directions: not compared)
            assert abs(d_dst[2] - d_src[2]) < 1e-9
            az = math.atan2(d_dst[0], d_dst[1])
            diff = (az - _azimuth_moved(tr, p.positions[i], d_src) + math.pi) % (2 * math.pi)
            assert abs(diff - math.pi) < 1e-6
            turned.append(math.atan2(d_src[0], d_src[1]) - az)
    assert abs(math.degrees(np.median(np.unwrap(turned)))) > 4.0  # it did turn


def test_reproject_from_geographic_is_local_enu():
    pyproj = pytest.importorskip("pyproj")
    # a nadir camera with its image top to true north (opk 0 in lon/lat = local ENU): in UTM
    # the image top's grid azimuth is -gamma and kappa = gamma, gamma the meridian
    # convergence (pyproj's sign: negative west of the central meridian, north; the closed
    # form (lon - lon0) sin(lat) to 1 %)
    lon, lat = 18.5465, 54.531775
    p = io.Poses.from_opk(["a"], [[lon, lat, 100.0]], [[0.0, 0.0, 0.0]], degrees=True,
                          crs="EPSG:4326")
    q = io.reproject(p, "EPSG:32634")
    gamma = pyproj.Proj("EPSG:32634").get_factors(lon, lat).meridian_convergence
    assert abs(gamma - (lon - 21.0) * math.sin(math.radians(lat))) < 0.01 * abs(gamma)
    top = q.rotations[0].T @ [0, -1, 0]  # the image top (OpenCV -y) in grid coordinates
    assert abs(math.degrees(math.atan2(top[0], top[1])) - (-gamma)) < 1e-6
    np.testing.assert_allclose(q.opk(degrees=True)[0], [0, 0, gamma], atol=1e-6)


def test_reproject_needs_a_crs_and_a_known_one():
    pytest.importorskip("pyproj")
    with pytest.raises(ValueError, match="no CRS"):
        io.reproject(random_poses(crs=None), "EPSG:32633")
    with pytest.raises(ValueError, match="unknown CRS 'EPSG:999999'"):
        io.reproject(random_poses(), "EPSG:999999")


# --- bad input: one error naming file:line and what was expected --------------------------
BAD = [
    ("pix4d", "imageName X Y Z Omega Phi Kappa\na.jpg 1 2 3 4 5\n", r":2: expected 7 columns"),
    ("pix4d", "imageName X Y Z Omega Phi Kappa\na.jpg 1 2 x 4 5 6\n",
     r":2: expected a number for Z, got 'x'"),
    ("pix4d", "a.jpg 1 2 3 4 5 6\n", r":1: expected the header 'imageName X Y Z Omega Phi"),
    ("pix4d", "", "empty file"),
    ("pix4d", "imageName X Y Z Omega Phi Kappa\na 1 2 3 4 5 6\na 1 2 3 4 5 6\n",
     r":3: image 'a' appears twice \(also on line 2\)"),
    ("pix4d-csv", "a.jpg,1,2,3,4,5,6\n", r":1: expected a first comment line naming"),
    ("pix4d-csv", "#imagename,X,Y,Z,yaw,pitch,roll\na.jpg,1,2,3,4,5,6\n",
     r":1: yaw-pitch-roll geolocation files are not read"),
    ("pix4d-csv", "#imagename,X,Y,Z,omega,phi,kappa\na.jpg,1,2,3,4,5\n",
     r":2: expected 7 or 9 comma-separated columns"),
    ("metashape", "#Label,X,Y,Z,Yaw,Pitch,Roll\na.jpg,1,2,3,4,5,6\n",
     r":1: Metashape yaw-pitch-roll is refused"),
    ("metashape", "a.jpg,1,2,3,4,5,6\n", r":1: expected a '#Label,X,Y,Z,Omega,Phi,Kappa' header"),
    ("metashape", "#Label,X,Y,Z,Omega,Phi,Kappa\na.jpg,1,2,3,4,5\n", r":2: expected 7 columns"),
    ("metashape", "#Label,X,Y,Z,Omega,Phi\n", r":1: expected a column Kappa"),
    ("colmap", "1 1 0 0 0 1 2 3 1\n\n", r":1: expected IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID"),
    ("colmap", "1 1 0 0 0 1 2 3 1 a.jpg\n1 2\n", r":2: expected the POINTS2D line"),
    ("colmap", "1 0 0 0 0 1 2 3 1 a.jpg\n\n", r":1: expected a rotation quaternion"),
    ("colmap", "x 1 0 0 0 1 2 3 1 a.jpg\n\n", r":1: expected integer IMAGE_ID"),
    ("opensfm", "[{\"shots\": {\"a\": {\"rotation\": [0, 0]}}}]", r"shot 'a': expected"),
    ("opensfm", "[{\"shots\": ", r":1: not valid JSON"),
    ("opensfm", "{\"points\": {}}", r"expected a list of reconstructions"),
    ("opensfm", "[{\"shots\": {}, \"reference_lla\": {\"latitude\": 1, \"longitude\": 2, "
     "\"altitude\": 3}}, {\"shots\": {}, \"reference_lla\": {\"latitude\": 5, "
     "\"longitude\": 2, \"altitude\": 3}}]", r"reconstruction 1 has another reference_lla"),
]


@pytest.mark.parametrize(("fmt", "text", "match"), BAD)
def test_bad_input_names_file_line_and_expectation(tmp_path, fmt, text, match):
    f = tmp_path / "bad"
    f.write_text(text)
    with pytest.raises(io.FormatError, match=match) as e:
        io.read(f, fmt)
    assert str(e.value).startswith(str(f))
    assert "\n" not in str(e.value)


def test_unreadable_and_binary_files(tmp_path):
    with pytest.raises(io.FormatError, match="cannot read"):
        io.read(tmp_path / "nope.txt", "pix4d")
    (tmp_path / "bin").write_bytes(b"\xff\xfe\x00\x81garbage")
    with pytest.raises(io.FormatError, match="not a text file"):
        io.read(tmp_path / "bin", "pix4d")


def test_undetectable_and_unknown_formats(tmp_path):
    f = tmp_path / "x.txt"
    f.write_text("hello\n")
    with pytest.raises(io.FormatError, match="cannot tell the format.*give --from"):
        io.read(f)
    with pytest.raises(ValueError, match="unknown format 'bundler'"):
        io.read(f, "bundler")
    with pytest.raises(ValueError, match="unknown format 'bundler'"):
        io.write(random_poses(), tmp_path / "y", "bundler")


# --- atomic output -------------------------------------------------------------------------
def test_no_overwrite_without_force(tmp_path):
    out = tmp_path / "images.txt"
    out.write_text("precious\n")
    with pytest.raises(FileExistsError, match="exists"):
        io.write(random_poses(), out, "colmap")
    assert out.read_text() == "precious\n"
    io.write(random_poses(), out, "colmap", force=True)
    assert len(io.read(out)) == 7
    assert sorted(os.listdir(tmp_path)) == ["images.txt"]  # no temporary file left


def test_failed_write_leaves_nothing(tmp_path):
    p = random_poses()
    p.names[3] = "bad,name.jpg"  # a comma cannot be written to a CSV, found mid-file
    out = tmp_path / "ref.csv"
    with pytest.raises(ValueError, match="holds a comma"):
        io.write(p, out, "metashape")
    assert os.listdir(tmp_path) == []
    out.write_text("old\n")
    with pytest.raises(ValueError, match="holds a comma"):
        io.write(p, out, "metashape", force=True)
    assert out.read_text() == "old\n"
    assert os.listdir(tmp_path) == ["ref.csv"]


def test_geographic_positions_refused_by_metric_formats(tmp_path):
    p = io.Poses.from_opk(["a"], [[18.5, 54.5, 100.0]], [[0.0, 0.0, 0.0]], crs="EPSG:4326")
    for fmt in ("pix4d", "colmap", "opensfm"):
        with pytest.raises(ValueError, match="needs metric positions"):
            io.write(p, tmp_path / fmt, fmt)
    assert os.listdir(tmp_path) == []


# --- the in-memory form --------------------------------------------------------------------
def test_poses_checks_shapes_and_unique_names():
    with pytest.raises(ValueError, match=r"positions must have shape \(2, 3\)"):
        io.Poses(["a", "b"], np.zeros((3, 3)), np.zeros((2, 3, 3)))
    with pytest.raises(ValueError, match="'a' appears twice"):
        io.Poses(["a", "a"], np.zeros((2, 3)), np.zeros((2, 3, 3)))


def test_translation_and_centre_are_inverse():
    p = random_poses()
    q = io.Poses.from_world_to_camera(p.names, p.rotations, p.translations())
    np.testing.assert_allclose(q.positions, p.positions, atol=1e-8)
    # x_cam = R X + t vanishes at the centre
    np.testing.assert_allclose(np.einsum("nij,nj->ni", p.rotations, p.positions)
                               + p.translations(), 0, atol=1e-8)


def test_select_keeps_per_record_extras():
    p = io.read(DATA / SAMPLES["colmap"])
    s = p.select([1])
    assert s.names == ["DJI_0002.JPG"]
    assert s.extras["colmap_image_id"] == [2]


# --- packaging -----------------------------------------------------------------------------
def test_import_eigrot_does_not_import_io_nor_its_dependencies():
    code = ("import sys, eigrot; bad = [m for m in ('eigrot.io', 'PIL', 'pyproj', 'defusedxml',"
            " 'tqdm') if m in sys.modules]; print(bad)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "[]"


def test_text_formats_need_numpy_only():
    code = ("import sys; sys.modules['PIL'] = sys.modules['pyproj'] = None\n"
            "from eigrot import io\n"
            f"p = io.read({str(DATA / SAMPLES['colmap'])!r}); print(len(p))\n"
            "try:\n    io.read_photos(['x.jpg'])\nexcept ImportError as e:\n    print(e)\n"
            "p.crs = 'EPSG:32634'\n"
            "try:\n    io.reproject(p, 'EPSG:32633')\nexcept ImportError as e:\n    print(e)\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0] == "2"
    assert 'pip install "eigrot[photo]"' in lines[1] and "'PIL'" in lines[1]
    assert 'pip install "eigrot[photo]"' in lines[2] and "'pyproj'" in lines[2]


@pytest.mark.parametrize("name", ["eigrot.io", "eigrot.io._poses", "eigrot.io._reproject"])
def test_doctests(name):
    import doctest
    import importlib

    result = doctest.testmod(importlib.import_module(name),
                             optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0 and result.failed == 0


def test_readme_photogrammetry_commands_are_the_cli_examples():
    import re

    import eigrot.io._cli as cli

    text = (pathlib.Path(__file__).resolve().parents[1] / "README.md").read_text()
    start = text.index("### From the command line: photos to pose files")
    section = text[start:text.index("<!-- end io -->")]
    cmds = re.findall(r"^eigrot .*$", section, flags=re.M)
    assert len(cmds) == 2 and cmds[0].startswith("eigrot photos ")
    assert cmds[0] in cli.EXAMPLES  # the documented command is the --help example
    for c in cmds:  # and both parse
        cli._parser().parse_args(c.split()[1:])


def test_opensfm_topocentric_frame_to_utm(tmp_path):
    pyproj = pytest.importorskip("pyproj")
    p = io.read(DATA / "opensfm_reference_lla.json")
    assert p.crs == "+proj=topocentric +lat_0=54.531775 +lon_0=18.5465 +h_0=100.0 +ellps=WGS84"
    q = io.reproject(p, "EPSG:32634")
    lon, lat = 18.5465, 54.531775
    e, n = pyproj.Transformer.from_crs("EPSG:4326", "EPSG:32634", always_xy=True).transform(
        lon, lat)
    np.testing.assert_allclose(q.positions[0], [e, n, 100.0], atol=1e-4)
    gamma = pyproj.Proj("EPSG:32634").get_factors(lon, lat).meridian_convergence
    np.testing.assert_allclose(q.opk(degrees=True)[0], [0, 0, gamma], atol=1e-6)
    d = q.positions[1] - q.positions[0]
    k = pyproj.Proj("EPSG:32634").get_factors(lon, lat).meridional_scale
    # 100 m at 100 m height is 100 R / (R + h) on the ellipsoid, then times the scale factor
    assert abs(np.hypot(d[0], d[1]) - 100 * k * 6.37e6 / (6.37e6 + 100)) < 2e-4
    assert abs(math.degrees(math.atan2(d[0], d[1])) - (90 - gamma)) < 1e-3
    assert abs(d[2] - 100.0 ** 2 / (2 * 6.37e6)) < 1e-5  # the tangent plane rises above
    # and back: UTM -> the same topocentric frame gives the file's cameras again
    back = io.reproject(q, p.crs)
    assert_same_poses(back, p, atol_pos=1e-6, atol_rot=1e-9)
    io.write(back, tmp_path / "r.json", "opensfm")
    assert io.read(tmp_path / "r.json").crs == p.crs


def test_written_file_has_the_usual_mode(tmp_path):
    out = tmp_path / "a.txt"
    mask = os.umask(0o022)
    try:
        io.write(random_poses(), out, "pix4d")
    finally:
        os.umask(mask)
    assert out.stat().st_mode & 0o777 == 0o644  # not mkstemp's 0600
    out.chmod(0o640)
    io.write(random_poses(), out, "pix4d", force=True)
    assert out.stat().st_mode & 0o777 == 0o640  # an overwritten file keeps its mode


@pytest.mark.parametrize("fmt", list(SAMPLES))
def test_special_rotations_survive_every_format(tmp_path, fmt):
    # identity, half turns (quaternion w = 0, rotation vector of length pi) and the
    # omega-phi-kappa gimbal lock (phi = +-90 deg): the rotation comes back, to rounding
    opk = np.array([[0, 0, 0], [180, 0, 0], [0, 0, 180], [0, 180, 0], [30, 90, 40],
                    [-20, -90, 10], [0, 89.9999999, 0]], dtype=float)
    R = eigrot.euler_to_matrix(np.radians(opk), "XYZ", passive=True)
    p = io.Poses([f"{i}.jpg" for i in range(len(R))], np.zeros((len(R), 3)),
                 R[:, [0, 1, 2]] * np.array([1, -1, -1])[:, None], "EPSG:32634")
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", eigrot.GimbalLockWarning)
        io.write(p, tmp_path / "o", fmt)
    q = io.read(tmp_path / "o", fmt)
    np.testing.assert_allclose(q.rotations, p.rotations, atol=1e-12, rtol=0)
