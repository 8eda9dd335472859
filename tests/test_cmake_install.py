"""The C++ library without Python: ``cmake -S . -B build && cmake --install build
--prefix PREFIX``, then a C++ project using ``find_package(eigrot 0.1 CONFIG)``.

Checks what is installed, that the version file accepts 0.1 and rejects other
minor versions, and each way the installed config finds Eigen: through
CMAKE_PREFIX_PATH / Eigen3_DIR, through ``python -m cmeel cmake``, and, when it
cannot, a clear message saying how to point at it. Eigen comes from cmeel-eigen
here (skipped if it is not installed); skipped without cmake or a C++ compiler.
"""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path

import pytest
from cmake_tools import (
    REPO,
    build_example,
    cmeel_prefix,
    parse_example_output,
    require_toolchain,
    run,
)

# Search only where we say: no system directories, no package registry, so a
# system Eigen (if any) cannot hide what is being tested.
ISOLATED = [
    "-DCMAKE_FIND_USE_CMAKE_SYSTEM_PATH=OFF",
    "-DCMAKE_FIND_USE_SYSTEM_ENVIRONMENT_PATH=OFF",
    "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF",
    "-DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF",
]


@pytest.fixture(scope="module")
def tools():
    cmake, cxx, gen = require_toolchain()
    eigen = cmeel_prefix()
    if eigen is None:
        pytest.skip("cmeel-eigen is not installed in this Python (pip install cmeel-eigen)")
    return cmake, cxx, gen, eigen


@pytest.fixture(scope="module")
def prefix(tools, tmp_path_factory) -> Path:
    """eigrot configured with Eigen from CMAKE_PREFIX_PATH, installed into PREFIX."""
    cmake, cxx, gen, eigen = tools
    tmp = tmp_path_factory.mktemp("install")
    build, prefix = tmp / "build", tmp / "prefix"
    run(
        [
            cmake,
            "-S",
            str(REPO),
            "-B",
            str(build),
            *gen,
            f"-DCMAKE_CXX_COMPILER={cxx}",
            f"-DCMAKE_PREFIX_PATH={eigen}",
        ]
    )
    run([cmake, "--build", str(build)])
    run([cmake, "--install", str(build), "--prefix", str(prefix)])
    return prefix


def test_installed_files(prefix):
    src = REPO / "cpp" / "include" / "eigrot"
    # every header of the tree (eigrot/*.hpp, batch/, detail/), as relative paths
    headers = sorted(p.relative_to(src).as_posix() for p in src.rglob("*.hpp"))
    assert "batch/euler.hpp" in headers and "detail/sincos.hpp" in headers
    inc = prefix / "include" / "eigrot"
    assert sorted(p.relative_to(inc).as_posix() for p in inc.rglob("*.hpp")) == headers
    for h in headers:
        assert (inc / h).read_bytes() == (REPO / "cpp" / "include" / "eigrot" / h).read_bytes()
    cmakedir = prefix / "share" / "cmake" / "eigrot"
    for f in ("eigrotConfig.cmake", "eigrotConfigVersion.cmake", "eigrotTargets.cmake"):
        assert (cmakedir / f).is_file()
    targets = (cmakedir / "eigrotTargets.cmake").read_text()
    assert 'INTERFACE_INCLUDE_DIRECTORIES "${_IMPORT_PREFIX}/include"' in targets
    assert 'INTERFACE_COMPILE_FEATURES "cxx_std_17"' in targets
    assert "Eigen3::Eigen" in targets
    # no Python extension in a plain C++ install
    assert not list(prefix.rglob("_core*"))


def test_consumer_via_prefix_path(tools, prefix, tmp_path):
    """The documented way: CMAKE_PREFIX_PATH holds eigrot's and Eigen's prefixes."""
    cmake, cxx, gen, eigen = tools
    exe = build_example(
        tmp_path / "b",
        cmake,
        cxx,
        gen,
        f"-DCMAKE_PREFIX_PATH={prefix};{eigen}",
        "-DEIGROT_PYTHON_EXECUTABLE=/nonexistent/python",
        *ISOLATED,
    )
    out = parse_example_output(run([str(exe)]).stdout)
    assert out["quat_to_matrix"] == ["0", "-1", "0", "0", "0", "-1", "1", "0", "0"]
    assert out["batch.quat_to_matrix.status"] == ["1", "0"]


def _find_project(tmp_path: Path, request: str) -> Path:
    src = tmp_path / "src"
    src.mkdir(exist_ok=True)
    (src / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.18...3.31)\n"
        "project(find_eigrot LANGUAGES NONE)\n"  # find_package alone: no compiler checks
        f"find_package(eigrot {request} CONFIG REQUIRED)\n"
        'message(STATUS "eigrot_VERSION=${eigrot_VERSION}")\n'
        'message(STATUS "Eigen3_DIR=${Eigen3_DIR}")\n'
        "get_target_property(_inc eigrot::eigrot INTERFACE_INCLUDE_DIRECTORIES)\n"
        'message(STATUS "eigrot_include=${_inc}")\n'
    )
    return src


def _configure(tools, tmp_path, request, *args, env=None, isolated=ISOLATED):
    cmake, cxx, gen, _ = tools
    src = _find_project(tmp_path, request)
    build = tmp_path / f"build-{len(list(tmp_path.glob('build-*')))}"
    return run(
        [
            cmake,
            "-S",
            str(src),
            "-B",
            str(build),
            *gen,
            f"-DCMAKE_CXX_COMPILER={cxx}",
            *isolated,
            *args,
        ],
        env=env,
        check=False,
    )


# COMPATIBILITY SameMinorVersion (0.x): 0.1.y satisfies 0.1 and 0.1.0, not 0.2 or
# 1.0; a range must stay inside 0.1 (CMake's rule for this compatibility mode).
@pytest.mark.parametrize(
    "request_, ok",
    [
        ("0.1", True),
        ("0.1.0", True),
        ("0.1...<0.2", True),
        ("0.1...<1", False),
        ("0.2", False),
        ("1.0", False),
        ("0.1.1", False),
    ],
)
def test_version_file(tools, prefix, tmp_path, request_, ok):
    eigen = tools[3]
    proc = _configure(tools, tmp_path, request_, f"-DCMAKE_PREFIX_PATH={prefix};{eigen}")
    assert (proc.returncode == 0) == ok, proc.stdout + proc.stderr
    if ok:
        assert "eigrot_VERSION=0.1.0" in proc.stdout
    else:
        assert "not compatible with the version requested" in " ".join(proc.stderr.split())


def test_eigen_from_eigen3_dir(tools, prefix, tmp_path):
    eigen = tools[3]
    eigen_dir = Path(eigen) / "share" / "eigen3" / "cmake"
    proc = _configure(
        tools,
        tmp_path,
        "0.1",
        f"-Deigrot_DIR={prefix}/share/cmake/eigrot",
        f"-DEigen3_DIR={eigen_dir}",
        "-DEIGROT_PYTHON_EXECUTABLE=/nonexistent",
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert f"Eigen3_DIR={eigen_dir}" in proc.stdout
    assert f"eigrot_include={prefix}/include" in proc.stdout


def test_eigen_from_python_m_cmeel(tools, prefix, tmp_path):
    """No Eigen on any search path: the config asks `python -m cmeel cmake`."""
    eigen = tools[3]
    proc = _configure(
        tools,
        tmp_path,
        "0.1",
        f"-Deigrot_DIR={prefix}/share/cmake/eigrot",
        f"-DPython_EXECUTABLE={sys.executable}",
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert re.search(rf"Eigen3_DIR={re.escape(eigen)}/share/eigen3/cmake", proc.stdout)


def test_eigen_from_python3_on_path(tools, prefix, tmp_path):
    """Nothing set at all: the first python3 on PATH is asked."""
    eigen = tools[3]
    env = dict(
        os.environ,
        PATH=os.pathsep.join([str(Path(sys.executable).parent), os.environ.get("PATH", "")]),
    )
    if not (Path(sys.executable).parent / "python3").exists():
        pytest.skip("this Python has no python3 next to it")
    # find_program must search PATH here, so only the system prefixes and registries are off
    proc = _configure(
        tools,
        tmp_path,
        "0.1",
        f"-Deigrot_DIR={prefix}/share/cmake/eigrot",
        env=env,
        isolated=[a for a in ISOLATED if "ENVIRONMENT" not in a],
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert re.search(rf"Eigen3_DIR={re.escape(eigen)}/share/eigen3/cmake", proc.stdout)


def test_no_eigen_gives_a_clear_message(tools, prefix, tmp_path):
    proc = _configure(
        tools,
        tmp_path,
        "0.1",
        f"-Deigrot_DIR={prefix}/share/cmake/eigrot",
        "-DEIGROT_PYTHON_EXECUTABLE=/nonexistent/python",
    )
    assert proc.returncode != 0
    msg = " ".join(proc.stderr.split())
    assert "eigrot needs Eigen 3.4 or newer" in msg
    assert "-DEigen3_DIR=" in msg
    assert "CMAKE_PREFIX_PATH" in msg
    assert "python -m cmeel cmake" in msg
