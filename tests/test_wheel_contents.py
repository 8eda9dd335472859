"""What the wheel contains: the extension and its type stub, the Python package
with py.typed, the C++ headers and the CMake package config with its version file.

The wheel is taken from the environment variable ``EIGROT_WHEEL`` (path of an
already built wheel) if set; else, when eigrot is installed from a wheel (``pip
install .``, as CI does), from the installed distribution: pip unpacked exactly the
files its RECORD lists, so they are packed back into a wheel-shaped zip instead of
compiling the extension a second time (several minutes on 2 cores); else (an editable
install) it is built once per session with ``pip wheel --no-build-isolation`` (the
build requirements must be installed).
"""

from __future__ import annotations

import json
import os
import re
import sys
import zipfile
from pathlib import Path

import pytest
from cmake_tools import REPO, build_example, parse_example_output, require_toolchain, run

_SRC = REPO / "cpp" / "include" / "eigrot"
# every header of the tree (eigrot/*.hpp, batch/, detail/), as relative paths
HEADERS = sorted(p.relative_to(_SRC).as_posix() for p in _SRC.rglob("*.hpp"))


def _version_hpp() -> str:
    text = (REPO / "cpp" / "include" / "eigrot" / "version.hpp").read_text()
    return re.search(r'EIGROT_VERSION_STRING "([^"]+)"', text).group(1)


def _installed_wheel(out: Path) -> Path | None:
    """The wheel pip installed, packed back from the files its RECORD lists, or None
    if eigrot is not installed from a wheel of this source tree (editable, or absent)."""
    from importlib import metadata

    try:
        dist = metadata.distribution("eigrot")
    except metadata.PackageNotFoundError:
        return None
    direct = dist.read_text("direct_url.json")
    if direct is None or json.loads(direct).get("dir_info", {}).get("editable", False):
        return None
    files = [f for f in (dist.files or []) if not f.name.endswith(".pyc")]
    if not any(f.name.startswith("_core.") and f.name.endswith((".so", ".pyd")) for f in files):
        return None
    # pip's own additions to the dist-info are not part of the wheel
    added = {"INSTALLER", "REQUESTED", "direct_url.json", "RECORD"}
    path = out / f"eigrot-{dist.version}-py3-none-installed.whl"
    with zipfile.ZipFile(path, "w") as z:
        for f in files:
            if f.parts[0].endswith(".dist-info") and f.name in added:
                continue
            if f.parts[0] == ".." or f.parts[0].startswith("..") or f.parts[0] == "bin":
                continue  # console scripts pip generated outside site-packages
            z.write(f.locate(), f.as_posix())
    return path


@pytest.fixture(scope="session")
def wheel(tmp_path_factory) -> Path:
    given = os.environ.get("EIGROT_WHEEL")
    if given:
        return Path(given)
    installed = _installed_wheel(tmp_path_factory.mktemp("installed-wheel"))
    if installed is not None:
        return installed
    for mod in ("scikit_build_core", "pybind11", "cmeel"):
        try:
            __import__(mod)
        except ImportError:
            pytest.skip(
                f"cannot build a wheel without build isolation: {mod} is not installed "
                "(pip install scikit-build-core pybind11 cmeel-eigen), or set EIGROT_WHEEL"
            )
    out = tmp_path_factory.mktemp("wheel")
    run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-build-isolation",
            "--no-deps",
            "-q",
            "-w",
            str(out),
            f"-Cbuild-dir={out / 'build'}",
            str(REPO),
        ],
        timeout=900,
    )
    wheels = sorted(out.glob("eigrot-*.whl"))
    assert len(wheels) == 1, f"expected one wheel in {out}, found {wheels}"
    return wheels[0]


@pytest.fixture(scope="session")
def names(wheel) -> set[str]:
    with zipfile.ZipFile(wheel) as z:
        return set(z.namelist())


def test_extension(names):
    ext = [n for n in names if re.fullmatch(r"eigrot/_core\..*(\.so|\.pyd)", n)]
    assert len(ext) == 1, f"extension eigrot/_core not found (or twice): {ext}"


def test_python_package(names):
    for f in ("__init__.py", "__main__.py", "_paths.py", "py.typed"):
        assert f"eigrot/{f}" in names


def test_type_stub_of_the_extension(wheel, names):
    """The extension's stub ships next to it (py.typed: type checkers read it)."""
    assert "eigrot/_core.pyi" in names
    with zipfile.ZipFile(wheel) as z:
        shipped = z.read("eigrot/_core.pyi")
    assert shipped == (REPO / "python" / "eigrot" / "_core.pyi").read_bytes()


def test_headers_are_the_sources(wheel, names):
    assert "eigrot.hpp" in HEADERS and "batch.hpp" in HEADERS and "detail/sincos.hpp" in HEADERS
    prefix = "eigrot/include/eigrot/"
    got = sorted(n[len(prefix) :] for n in names if n.startswith(prefix) and not n.endswith("/"))
    assert got == HEADERS
    with zipfile.ZipFile(wheel) as z:
        for h in HEADERS:
            src = (REPO / "cpp" / "include" / "eigrot" / h).read_bytes()
            assert z.read(f"eigrot/include/eigrot/{h}") == src, f"{h} differs from the source"


def test_cmake_config_and_version(wheel, names):
    d = "eigrot/share/cmake/eigrot/"
    for f in ("eigrotConfig.cmake", "eigrotConfigVersion.cmake", "eigrotTargets.cmake"):
        assert d + f in names
    with zipfile.ZipFile(wheel) as z:
        version_file = z.read(d + "eigrotConfigVersion.cmake").decode()
        config = z.read(d + "eigrotConfig.cmake").decode()
        targets = "".join(z.read(n).decode() for n in names if n.startswith(d + "eigrotTargets"))
    assert f'set(PACKAGE_VERSION "{_version_hpp()}")' in version_file
    # relocatable: no path of the build machine, only paths relative to the file
    for text in (config, targets):
        assert str(REPO) not in text
        assert "/tmp/" not in text
    assert '"${_IMPORT_PREFIX}/eigrot/include"' in targets
    assert "find_dependency(Eigen3" in config


def test_versions_agree(wheel, names):
    version = _version_hpp()
    assert wheel.name.startswith(f"eigrot-{version}-")
    # CMake takes the version from version.hpp (the one place it is set), and the
    # package config in the wheel carries it
    assert "cpp/include/eigrot/version.hpp" in (REPO / "CMakeLists.txt").read_text()
    with zipfile.ZipFile(wheel) as z:
        cfg = z.read("eigrot/share/cmake/eigrot/eigrotConfigVersion.cmake").decode()
    cmake_version = re.search(r'set\(PACKAGE_VERSION "([^"]+)"\)', cfg).group(1)
    assert cmake_version == version
    assert f"eigrot-{version}.dist-info/METADATA" in names


def test_nothing_outside_the_package(names):
    top = {n.split("/", 1)[0] for n in names}
    assert top <= {"eigrot", f"eigrot-{_version_hpp()}.dist-info"}, top


def test_unpacked_wheel_is_relocatable(wheel, tmp_path):
    """The CMake config works from wherever the wheel is unpacked."""
    cmake, cxx, gen = require_toolchain()
    unpacked = tmp_path / "somewhere" / "else"
    with zipfile.ZipFile(wheel) as z:
        z.extractall(unpacked)
    cmakedir = unpacked / "eigrot" / "share" / "cmake" / "eigrot"
    exe = build_example(
        tmp_path / "build",
        cmake,
        cxx,
        gen,
        f"-Deigrot_DIR={cmakedir}",
        f"-DPython_EXECUTABLE={sys.executable}",
    )
    out = parse_example_output(run([str(exe)]).stdout)
    assert out["version"] == [_version_hpp()]
    cache = (tmp_path / "build" / "CMakeCache.txt").read_text()
    assert re.search(rf"^eigrot_DIR:\w+={re.escape(str(cmakedir))}$", cache, re.M)
    # the compiler saw the unpacked headers (build.ninja or a Makefile's flags.make)
    flags = "".join(
        p.read_text()
        for p in (tmp_path / "build").rglob("*")
        if p.name in ("build.ninja", "flags.make")
    )
    assert str(unpacked / "eigrot" / "include") in flags
