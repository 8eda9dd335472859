"""The `eigrot` command end to end: exit codes, one-line messages, files written or not.

A few runs go through a real subprocess (the console script when installed, else
``python -m eigrot.io``: the same ``main``); the many bad-input cases call ``main``
in-process, which is the same code without the interpreter start-up.
The photos are tiny JPEG / TIFF files written here with Pillow (tests/io_photos.py).
"""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

pytest.importorskip("PIL")
pytest.importorskip("pyproj")
pytest.importorskip("defusedxml")

import io_photos  # noqa: E402
from eigrot import io  # noqa: E402
from eigrot.io._cli import main  # noqa: E402

DATA = pathlib.Path(__file__).resolve().parent / "data" / "io"
PIX4D = DATA / "pix4d_calibrated_external_camera_parameters.txt"

# Pix4D community, "Kappa, omega, phi angles - working example" (issue #18): DJI gimbal
# roll 0.00, yaw 125.60, pitch -89.90 at 54 deg 31' 54.39" N, 18 deg 32' 47.40" E gives,
# in UTM zone 34N, omega -0.06101, phi -0.07923, kappa -127.59868 degrees.
PIX4D_EXAMPLE = {"lat_dms": (54, 31, 54.39), "lon_dms": (18, 32, 47.40), "alt": 120.0,
                 "gimbal": (125.60, -89.90, 0.00), "flight": (124.1, 2.3, -0.8)}
PIX4D_OPK = [-0.06101, -0.07923, -127.59868]


def _command() -> list[str]:
    script = pathlib.Path(sys.executable).with_name("eigrot")
    if script.exists():
        return [str(script)]
    return [sys.executable, "-m", "eigrot.io"]


def run(*args, cwd=None):
    return subprocess.run([*_command(), *map(str, args)], capture_output=True, text=True,
                          timeout=120, cwd=cwd)


def needs_photogrammetry():
    return pytest.importorskip("eigrot.photogrammetry")


@pytest.fixture
def flight(tmp_path):
    """A folder with the Pix4D worked example and two more photos (one TIFF)."""
    d = tmp_path / "DCIM"
    d.mkdir()
    io_photos.make_photo(d / "DJI_0420.JPG", **PIX4D_EXAMPLE)
    io_photos.make_photo(d / "DJI_0421.JPG", lat=54.5320, lon=18.5470, alt=121.0,
                         gimbal=(-54.4, -89.9, 0.0))
    io_photos.make_photo(d / "DJI_0422.tif", lat=54.5322, lon=18.5475, alt=119.5,
                         gimbal=(125.6, -60.0, 0.0), fmt="TIFF")
    (d / "notes.txt").write_text("not a photo, not listed\n")
    return d


# --- subprocess: the real command ----------------------------------------------------------
def test_help_has_examples_and_both_commands():
    r = run("--help")
    assert r.returncode == 0, r.stderr
    assert "examples:" in r.stdout
    assert "eigrot photos DCIM/100MEDIA -o poses.txt --to pix4d --crs EPSG:32634" in r.stdout
    assert "eigrot convert" in r.stdout


def test_python_m_eigrot_still_prints_paths_and_version():
    r = subprocess.run([sys.executable, "-m", "eigrot", "--includes", "--cmakedir", "--version"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    version, includes, cmakedir = r.stdout.splitlines()
    import eigrot

    assert version == eigrot.__version__
    assert os.path.isfile(os.path.join(includes, "eigrot", "eigrot.hpp"))
    assert os.path.isdir(cmakedir)


def test_convert_end_to_end(tmp_path):
    out = tmp_path / "images.txt"
    r = run("convert", PIX4D, "-o", out, "--to", "colmap", "--crs", "EPSG:32634")
    assert r.returncode == 0, r.stderr
    assert r.stderr.strip() == f"wrote 2 poses to {out} (colmap)"
    rec = [ln.split() for ln in out.read_text().splitlines() if ln and not ln.startswith("#")]
    # the hand-worked COLMAP records (tests/data/io/README.md): QW QX QY QZ TX TY TZ
    np.testing.assert_allclose([float(x) for x in rec[0][1:8]],
                               [0, 1, 0, 0, -500000, 6000000, 120], atol=1e-9)
    np.testing.assert_allclose([float(x) for x in rec[1][1:8]],
                               [0, 2 ** -0.5, 2 ** -0.5, 0, -6000000, -500010, 120], atol=1e-9)


def test_convert_malformed_line_is_one_line_error_and_no_output(tmp_path):
    bad = tmp_path / "poses.txt"
    bad.write_text("imageName X Y Z Omega Phi Kappa\na.jpg 1 2 3 0 0 0\nb.jpg 1 2 3 0 zero 0\n")
    out = tmp_path / "out.csv"
    r = run("convert", bad, "-o", out, "--to", "metashape")
    assert r.returncode == 1
    assert r.stderr == f"eigrot: error: {bad}:3: expected a number for Phi, got 'zero'\n"
    assert not out.exists()
    assert sorted(os.listdir(tmp_path)) == ["poses.txt"]


def test_photos_end_to_end_pix4d_worked_example(tmp_path, flight):
    needs_photogrammetry()
    out = tmp_path / "poses.txt"
    r = run("photos", flight, "-o", out, "--to", "pix4d", "--crs", "EPSG:32634")
    assert r.returncode == 0, r.stderr
    assert "\r" not in r.stderr  # no progress bar when stderr is not a terminal
    assert r.stderr.strip() == f"wrote 3 poses to {out} (pix4d)"
    lines = out.read_text().splitlines()
    assert lines[0] == "imageName X Y Z Omega Phi Kappa"
    row = dict((ln.split()[0], ln.split()[1:]) for ln in lines[1:])
    assert sorted(row) == ["DJI_0420.JPG", "DJI_0421.JPG", "DJI_0422.tif"]
    vals = [float(x) for x in row["DJI_0420.JPG"]]
    np.testing.assert_allclose(vals[3:], PIX4D_OPK, atol=1e-5)
    import pyproj

    e, n = pyproj.Transformer.from_crs("EPSG:4326", "EPSG:32634", always_xy=True).transform(
        18 + 32 / 60 + 47.40 / 3600, 54 + 31 / 60 + 54.39 / 3600)
    np.testing.assert_allclose(vals[:3], [e, n, 120.0], atol=0.01)


def test_photos_missing_tags_listed_and_skipped_only_when_asked(tmp_path, flight):
    needs_photogrammetry()
    io_photos.make_photo(flight / "DJI_0500.JPG", lat=54.53, lon=18.55, alt=100.0)  # no XMP
    io_photos.make_photo(flight / "DJI_0501.JPG", gimbal=(0, -90, 0))  # no GPS
    out = tmp_path / "images.txt"
    r = run("photos", flight, "-o", out, "--to", "colmap", "--crs", "EPSG:32634")
    assert r.returncode == 1
    assert r.stderr.count("\n") == 1 and r.stderr.startswith("eigrot: error: 2 photo(s) lack")
    assert "DJI_0500.JPG: no XMP drone-dji:GimbalYaw/Pitch/RollDegree" in r.stderr
    assert "DJI_0501.JPG: no EXIF GPSLatitude/GPSLongitude" in r.stderr
    assert not out.exists()
    r = run("photos", flight, "-o", out, "--to", "colmap", "--crs", "EPSG:32634",
            "--skip-missing", "--quiet")
    assert r.returncode == 0, r.stderr
    assert r.stderr.splitlines() == [
        f"eigrot: skipped {flight / 'DJI_0500.JPG'}: no XMP drone-dji:GimbalYaw/Pitch/RollDegree",
        f"eigrot: skipped {flight / 'DJI_0501.JPG'}: no EXIF GPSLatitude/GPSLongitude"]
    assert [p for p in io.read(out).names] == ["DJI_0420.JPG", "DJI_0421.JPG", "DJI_0422.tif"]


# --- in-process: the same main, for the many error cases ----------------------------------
def cli(capsys, *args):
    rc = main([str(a) for a in args])
    cap = capsys.readouterr()
    return rc, cap.out, cap.err


def test_existing_output_needs_force(tmp_path, capsys):
    out = tmp_path / "o.json"
    out.write_text("keep me")
    rc, _, err = cli(capsys, "convert", PIX4D, "-o", out, "--to", "opensfm")
    assert rc == 1 and err == f"eigrot: error: {out}: exists (use --force to overwrite)\n"
    assert out.read_text() == "keep me"
    rc, _, err = cli(capsys, "convert", PIX4D, "-o", out, "--to", "opensfm", "--force", "-q")
    assert rc == 0 and err == ""
    assert io.read(out).names == ["DJI_0001.JPG", "DJI_0002.JPG"]


@pytest.mark.parametrize("crs", ["EPSG:999999", "not a crs"])
def test_unknown_crs(tmp_path, capsys, crs):
    rc, _, err = cli(capsys, "convert", PIX4D, "-o", tmp_path / "x", "--to", "colmap",
                     "--crs", crs)
    assert rc == 1 and err.startswith(f"eigrot: error: unknown CRS {crs!r}")
    assert err.count("\n") == 1
    assert not (tmp_path / "x").exists()


def test_unknown_format_is_a_usage_error(tmp_path, capsys):
    with pytest.raises(SystemExit) as e:
        main(["convert", str(PIX4D), "-o", str(tmp_path / "x"), "--to", "bundler"])
    assert e.value.code == 2
    assert "invalid choice: 'bundler'" in capsys.readouterr().err


def test_undetectable_input_asks_for_from(tmp_path, capsys):
    f = tmp_path / "poses.dat"
    f.write_text("something else\n")
    rc, _, err = cli(capsys, "convert", f, "-o", tmp_path / "x", "--to", "colmap")
    assert rc == 1 and "cannot tell the format from the content; give --from" in err


def test_missing_input_file(tmp_path, capsys):
    rc, _, err = cli(capsys, "convert", tmp_path / "nope.txt", "-o", tmp_path / "x", "--to",
                     "colmap", "--from", "pix4d")
    assert rc == 1 and err.startswith(f"eigrot: error: {tmp_path / 'nope.txt'}: cannot read")


def test_convert_reprojects_when_the_input_names_its_crs(tmp_path, capsys):
    out = tmp_path / "o.txt"
    rc, _, err = cli(capsys, "convert", DATA / "metashape_reference.csv", "-o", out, "--to",
                     "pix4d", "--crs", "EPSG:32633", "-q")
    assert rc == 0, err
    p = io.read(out)
    import pyproj

    tr = pyproj.Transformer.from_crs("EPSG:32634", "EPSG:32633", always_xy=True)
    np.testing.assert_allclose(p.positions[0], tr.transform(500000.0, 6000000.0, 120.0),
                               atol=1e-5)
    # a nadir camera stays nadir; its kappa turns by the convergence difference (~5 deg)
    opk = p.opk(degrees=True)
    np.testing.assert_allclose(opk[:, :2], 0, atol=1e-9)
    assert 4 < abs(opk[0, 2]) < 6


def test_photos_bad_inputs(tmp_path, capsys, flight):
    needs_photogrammetry()
    (flight / "DJI_0999.JPG").write_bytes(b"\xff\xd8 this is not a JPEG")
    out = tmp_path / "o.txt"
    rc, _, err = cli(capsys, "photos", flight, "-o", out, "--to", "pix4d", "--crs", "EPSG:32634")
    assert rc == 1 and err.startswith(f"eigrot: error: {flight / 'DJI_0999.JPG'}: cannot read")
    (flight / "DJI_0999.JPG").unlink()
    rc, _, err = cli(capsys, "photos", flight, "-o", out, "--to", "pix4d", "--crs", "EPSG:4326")
    assert rc == 1 and "expected a projected CRS" in err and "geographic" in err
    # a topocentric frame (OpenSfM's, no pyproj CRS): the same error, not a crash
    from eigrot.io._reproject import topocentric_crs

    topo = topocentric_crs(54.5, 18.5, 100.0)
    rc, _, err = cli(capsys, "photos", flight, "-o", out, "--to", "pix4d", "--crs", topo)
    assert rc == 1 and "expected a projected CRS" in err and "topocentric" in err
    rc, _, err = cli(capsys, "photos", tmp_path / "none", "-o", out, "--to", "pix4d", "--crs",
                     "EPSG:32634")
    assert rc == 1 and "no such file or folder" in err
    empty = tmp_path / "empty"
    empty.mkdir()
    rc, _, err = cli(capsys, "photos", empty, "-o", out, "--to", "pix4d", "--crs", "EPSG:32634")
    assert rc == 1 and "no JPEG or TIFF photos found" in err
    assert not out.exists()


def test_photos_xmp_with_entities_refused(tmp_path, capsys):
    needs_photogrammetry()
    d = tmp_path / "p"
    d.mkdir()
    from PIL import Image

    bomb = (b'<?xml version="1.0"?><!DOCTYPE x [<!ENTITY a "aaaaaaaaaa">'
            b'<!ENTITY b "&a;&a;&a;&a;">]><x:xmpmeta xmlns:x="adobe:ns:meta/">&b;</x:xmpmeta>')
    Image.new("RGB", (4, 4)).save(d / "a.jpg", xmp=bomb)
    rc, _, err = cli(capsys, "photos", d, "-o", tmp_path / "o", "--to", "pix4d", "--crs",
                     "EPSG:32634")
    assert rc == 1 and "unreadable XMP packet" in err


def test_console_script_declared():
    text = (pathlib.Path(__file__).resolve().parents[1] / "pyproject.toml").read_text()
    assert 'eigrot = "eigrot.io._cli:main"' in text


class _Terminal:
    """A stand-in stderr that says it is a terminal and keeps what was written."""

    def __init__(self):
        import io as _stdio

        self.buf = _stdio.StringIO()

    def isatty(self):
        return True

    def write(self, s):
        return self.buf.write(s)

    def flush(self):
        pass


def test_progress_bar_on_a_terminal_only(tmp_path, monkeypatch, flight):
    needs_photogrammetry()
    pytest.importorskip("tqdm")
    term = _Terminal()
    monkeypatch.setattr(sys, "stderr", term)
    assert main(["photos", str(flight), "-o", str(tmp_path / "a"), "--to", "pix4d",
                 "--crs", "EPSG:32634"]) == 0
    assert "reading photos" in term.buf.getvalue() and "3/3" in term.buf.getvalue()
    term2 = _Terminal()
    monkeypatch.setattr(sys, "stderr", term2)
    assert main(["photos", str(flight), "-o", str(tmp_path / "b"), "--to", "pix4d",
                 "--crs", "EPSG:32634", "--quiet"]) == 0
    assert term2.buf.getvalue() == ""


def test_read_photos_in_worker_processes_same_as_in_one(flight):
    pytest.importorskip("defusedxml")
    paths = sorted(str(p) for p in flight.iterdir() if p.suffix != ".txt")
    one = io.read_photos(paths, workers=1)
    two = io.read_photos(paths, workers=2)
    assert one.names == two.names == ["DJI_0420.JPG", "DJI_0421.JPG", "DJI_0422.tif"]
    np.testing.assert_array_equal(one.lonlat_alt, two.lonlat_alt)
    np.testing.assert_array_equal(one.gimbal, two.gimbal)
    # the worked example's position from its degrees, minutes, seconds
    np.testing.assert_allclose(one.lonlat_alt[0], [18 + 32 / 60 + 47.40 / 3600,
                                                   54 + 31 / 60 + 54.39 / 3600, 120.0],
                               atol=1e-9)
    np.testing.assert_allclose(one.gimbal[0], [125.6, -89.9, 0.0])
    np.testing.assert_allclose(one.flight[0], [124.1, 2.3, -0.8])
    (flight / "DJI_0423.JPG").write_bytes(b"garbage")
    with pytest.raises(io.FormatError, match="DJI_0423.JPG: cannot read as a photo"):
        io.read_photos([*paths, str(flight / "DJI_0423.JPG")], workers=2)


def test_gimbal_lock_warning_is_one_line(tmp_path, capsys):
    # phi = 90 deg: omega-phi-kappa lock; the written angles warn, in one line
    f = tmp_path / "p.txt"
    f.write_text("imageName X Y Z Omega Phi Kappa\na.jpg 1 2 3 10 90 20\n")
    rc, _, err = cli(capsys, "convert", f, "-o", tmp_path / "o.txt", "--to", "pix4d")
    assert rc == 0
    first = err.splitlines()[0]
    assert first.startswith("eigrot: warning: ") and "gimbal" in first.lower()
    assert err.splitlines()[1].startswith("wrote 1 poses")


def test_convert_of_photos_points_to_the_photos_command(tmp_path, capsys, flight):
    rc, _, err = cli(capsys, "convert", flight, "-o", tmp_path / "o", "--to", "colmap")
    assert rc == 1 and "photos, not a pose file: use 'eigrot photos" in err


def test_input_crs_contradicting_the_file(tmp_path, capsys):
    rc, _, err = cli(capsys, "convert", DATA / "metashape_reference.csv", "-o", tmp_path / "o",
                     "--to", "colmap", "--input-crs", "EPSG:32633")
    assert rc == 1 and "the file says its CRS is EPSG:32634, --input-crs says EPSG:32633" in err


def test_photo_with_garbled_or_empty_gps(tmp_path):
    from fractions import Fraction

    p = tmp_path / "a.jpg"
    io_photos.make_photo(p, lat_dms=(Fraction(95), Fraction(0), Fraction(0)),
                         lon_dms=(1, 2, 3), alt=10.0, gimbal=(0, -90, 0))
    with pytest.raises(io.FormatError, match=r"a.jpg: EXIF GPS position: expected latitude"):
        io.read_photos([str(p)])


@pytest.mark.parametrize("fmt", io.WRITE_FORMATS)
def test_photos_to_every_format_carry_the_worked_example(tmp_path, capsys, flight, fmt):
    needs_photogrammetry()
    out = tmp_path / "out"
    rc, _, err = cli(capsys, "photos", flight, "-o", out, "--to", fmt, "--crs", "EPSG:32634",
                     "-q")
    assert rc == 0, err
    p = io.read(out, fmt)
    i = p.names.index("DJI_0420.JPG")
    np.testing.assert_allclose(p.opk(degrees=True)[i], PIX4D_OPK, atol=1e-5)


def test_help_examples_all_parse():
    from eigrot.io._cli import EXAMPLES, _parser

    cmds = [ln.strip().split()[1:] for ln in EXAMPLES.splitlines()
            if ln.strip().startswith("eigrot ")]
    assert len(cmds) >= 4
    for c in cmds:
        args = _parser().parse_args(c)
        assert args.command in ("convert", "photos")


def test_photos_pixels_never_decoded(monkeypatch, flight):
    from PIL import ImageFile

    def no_decoding(self, *a, **k):
        raise AssertionError("pixels decoded")

    monkeypatch.setattr(ImageFile.ImageFile, "load", no_decoding)
    paths = sorted(str(p) for p in flight.iterdir() if p.suffix != ".txt")
    meta = io.read_photos(paths, workers=1)  # in this process, where load is patched
    assert meta.names == ["DJI_0420.JPG", "DJI_0421.JPG", "DJI_0422.tif"] and not meta.missing


def test_altitude_from_dji_xmp_when_exif_has_none(tmp_path):
    a, b = tmp_path / "a.jpg", tmp_path / "b.jpg"
    io_photos.make_photo(a, lat=54.5, lon=18.5, gimbal=(0, -90, 0), absolute_altitude=151.25)
    io_photos.make_photo(b, lat=54.5, lon=18.5, gimbal=(0, -90, 0))
    meta = io.read_photos([str(a), str(b)])
    np.testing.assert_allclose(meta.lonlat_alt, [[18.5, 54.5, 151.25]], atol=1e-3)
    assert meta.missing == [(str(b), "no EXIF GPSAltitude (nor XMP drone-dji:AbsoluteAltitude)")]


def test_dji_angles_as_xmp_elements(tmp_path):
    # some writers put the drone-dji values in child elements instead of attributes
    from PIL import Image

    packet = (b'<x:xmpmeta xmlns:x="adobe:ns:meta/"><rdf:RDF '
              b'xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#"><rdf:Description '
              b'xmlns:drone-dji="http://www.dji.com/drone-dji/1.0/">'
              b'<drone-dji:GimbalYawDegree>-12.5</drone-dji:GimbalYawDegree>'
              b'<drone-dji:GimbalPitchDegree>-45.0</drone-dji:GimbalPitchDegree>'
              b'<drone-dji:GimbalRollDegree>+0.30</drone-dji:GimbalRollDegree>'
              b'</rdf:Description></rdf:RDF></x:xmpmeta>')
    exif = Image.Exif()
    exif[0x8825] = {1: "S", 2: (33.0, 30.0, 0.0), 3: "W", 4: (70.0, 15.0, 0.0), 5: b"\x00",
                    6: 512.5}
    Image.new("RGB", (4, 4)).save(tmp_path / "a.jpg", exif=exif, xmp=packet)
    meta = io.read_photos([str(tmp_path / "a.jpg")])
    np.testing.assert_allclose(meta.gimbal, [[-12.5, -45.0, 0.3]])
    np.testing.assert_allclose(meta.lonlat_alt, [[-70.25, -33.5, 512.5]])  # S and W negative


def test_chain_of_conversions_equals_the_direct_route(tmp_path, capsys, flight):
    # photos -> Metashape (UTM 34) -> OpenSfM -> COLMAP -> Pix4D reprojected to UTM 33
    # must equal photos -> Pix4D in UTM 33 directly: the reprojection (pyproj's Jacobian)
    # and the photos' route (grid_convergence, ypr_to_opk) are independent computations
    needs_photogrammetry()
    d = tmp_path
    steps = [
        ["photos", flight, "-o", d / "ref.csv", "--to", "metashape", "--crs", "EPSG:32634"],
        ["convert", d / "ref.csv", "-o", d / "recon.json", "--to", "opensfm"],
        ["convert", d / "recon.json", "-o", d / "images.txt", "--to", "colmap"],
        ["convert", d / "images.txt", "-o", d / "back.txt", "--to", "pix4d", "--crs",
         "EPSG:32633", "--input-crs", "EPSG:32634"],
        ["photos", flight, "-o", d / "direct.txt", "--to", "pix4d", "--crs", "EPSG:32633"],
    ]
    for s in steps:
        rc, _, err = cli(capsys, *s, "-q")
        assert rc == 0, err
    a, b = io.read(d / "back.txt"), io.read(d / "direct.txt")
    assert a.names == b.names
    np.testing.assert_allclose(a.positions, b.positions, atol=1e-6, rtol=0)
    np.testing.assert_allclose(a.opk(degrees=True), b.opk(degrees=True), atol=1e-6, rtol=0)
