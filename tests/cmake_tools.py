"""Helpers for the tests that build C++ with CMake (not a test module).

They find cmake, a C++ compiler and a build tool, and run CMake with output
captured, so that the tests can skip cleanly (with the reason) where no C++
toolchain is installed, and show CMake's output when a step fails.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
EXAMPLE = REPO / "examples" / "cpp"


def _next_to_python(name: str) -> str | None:
    """A tool installed by pip into the environment of this interpreter."""
    for d in {Path(sys.executable).parent, Path(sys.prefix) / "bin"}:
        p = d / name
        if p.is_file() and os.access(p, os.X_OK):
            return str(p)
    return None


def find_cmake() -> str | None:
    """cmake of this Python's environment (pip install cmake) first, else the one on PATH."""
    return _next_to_python("cmake") or shutil.which("cmake")


def find_cxx() -> str | None:
    cxx = os.environ.get("CXX")
    if cxx and shutil.which(cxx):
        return shutil.which(cxx)
    for name in ("c++", "g++", "clang++"):
        if shutil.which(name):
            return shutil.which(name)
    return None


def generator_args() -> list[str]:
    ninja = _next_to_python("ninja") or shutil.which("ninja")
    if ninja:
        return ["-G", "Ninja", f"-DCMAKE_MAKE_PROGRAM={ninja}"]
    if shutil.which("make"):
        return ["-G", "Unix Makefiles"]
    return []


def require_toolchain() -> tuple[str, str, list[str]]:
    """(cmake, c++ compiler, generator arguments), or skip the test saying what is missing."""
    cmake = find_cmake()
    if cmake is None:
        pytest.skip("cmake not found (on PATH or next to this Python); pip install cmake")
    cxx = find_cxx()
    if cxx is None:
        pytest.skip("no C++ compiler found ($CXX, c++, g++, clang++)")
    gen = generator_args()
    if not gen:
        pytest.skip("no build tool found (ninja or make)")
    return cmake, cxx, gen


def run(
    cmd: list[str],
    *,
    cwd: Path | None = None,
    env: dict[str, str] | None = None,
    check: bool = True,
    timeout: float = 600,
) -> subprocess.CompletedProcess[str]:
    """Run a command; on failure (with check) fail the test showing its output."""
    proc = subprocess.run(cmd, cwd=cwd, env=env, text=True, capture_output=True, timeout=timeout)
    if check and proc.returncode != 0:
        pytest.fail(
            f"command failed with exit code {proc.returncode}:\n  {' '.join(map(str, cmd))}\n"
            f"--- stdout ---\n{proc.stdout}\n--- stderr ---\n{proc.stderr}",
            pytrace=False,
        )
    return proc


def cmeel_prefix(python: str = sys.executable) -> str | None:
    """Eigen's CMake prefix from cmeel-eigen (``python -m cmeel cmake``), if installed."""
    proc = subprocess.run([python, "-m", "cmeel", "cmake"], text=True, capture_output=True)
    prefix = proc.stdout.strip()
    if proc.returncode == 0 and prefix and Path(prefix, "share", "eigen3", "cmake").is_dir():
        return prefix
    return None


def build_example(
    build_dir: Path,
    cmake: str,
    cxx: str,
    gen: list[str],
    *extra: str,
    env: dict[str, str] | None = None,
    source: Path = EXAMPLE,
) -> Path:
    """Configure and build examples/cpp (or `source`); return the executable."""
    run(
        [
            cmake,
            "-S",
            str(source),
            "-B",
            str(build_dir),
            *gen,
            f"-DCMAKE_CXX_COMPILER={cxx}",
            "-DCMAKE_BUILD_TYPE=Release",
            *extra,
        ],
        env=env,
    )
    run([cmake, "--build", str(build_dir)], env=env)
    exe = build_dir / "eigrot_example"
    assert exe.is_file(), f"the build did not produce {exe}"
    return exe


def parse_example_output(text: str) -> dict[str, list[str]]:
    """``name: v1 v2 ...`` lines to {name: [v1, v2, ...]}."""
    out: dict[str, list[str]] = {}
    for line in text.splitlines():
        if not line.strip():
            continue
        name, _, values = line.partition(":")
        out[name.strip()] = values.split()
    return out
