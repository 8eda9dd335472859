"""The C++ consumer project examples/cpp, built against the installed package.

It is configured with ``-Deigrot_DIR=$(python -m eigrot --cmakedir)``, exactly as
docs/cpp.md tells a C++ user, so it uses the headers and the CMake config that
the wheel installed (and finds Eigen by itself). Its printed numbers must equal
what the Python API computes. Skipped, with the reason, where no C++ compiler,
cmake or build tool is found.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import eigrot
import numpy as np
import pytest
from cmake_tools import build_example, parse_example_output, require_toolchain, run


@pytest.fixture(scope="module")
def example_output(tmp_path_factory) -> dict[str, list[str]]:
    cmake, cxx, gen = require_toolchain()
    cmakedir = subprocess.run(
        [sys.executable, "-m", "eigrot", "--cmakedir"], text=True, capture_output=True, check=True
    ).stdout.strip()
    if not Path(cmakedir, "eigrotConfig.cmake").is_file():
        pytest.skip(
            f"eigrot is installed without its CMake config ({cmakedir}); "
            "an editable install? Install it with `pip install .`"
        )
    build = tmp_path_factory.mktemp("example-from-wheel")
    exe = build_example(
        build, cmake, cxx, gen, f"-Deigrot_DIR={cmakedir}", f"-DPython_EXECUTABLE={sys.executable}"
    )
    return parse_example_output(run([str(exe)]).stdout)


def _values(out: dict[str, list[str]], name: str) -> np.ndarray:
    assert name in out, f"examples/cpp did not print {name!r}; it printed {sorted(out)}"
    return np.array([float(v) for v in out[name]])


def _close(got, want):
    np.testing.assert_allclose(got, np.ravel(want), rtol=1e-14, atol=4e-16)


def test_paths_point_into_the_installed_package():
    inc = Path(eigrot.get_include())
    cmakedir = Path(eigrot.get_cmake_dir())
    assert (inc / "eigrot" / "eigrot.hpp").is_file()
    assert (cmakedir / "eigrotConfig.cmake").is_file()
    assert (cmakedir / "eigrotConfigVersion.cmake").is_file()
    # next to the compiled module (the package directory; in an editable
    # install the files CMake installs live there, not beside __init__.py)
    assert inc.parent == Path(eigrot._core.__file__).resolve().parent
    cli = run([sys.executable, "-m", "eigrot", "--includes"]).stdout.strip()
    assert Path(cli) == inc
    cli = run([sys.executable, "-m", "eigrot", "--cmakedir"]).stdout.strip()
    assert Path(cli) == cmakedir


def test_main_module_version_and_usage():
    version = run([sys.executable, "-m", "eigrot", "--version"]).stdout.strip()
    assert version == eigrot._core.__version__
    proc = run([sys.executable, "-m", "eigrot"], check=False)
    assert proc.returncode != 0
    assert "--cmakedir" in proc.stdout


def test_example_version(example_output):
    assert example_output["version"] == [eigrot._core.__version__]


def test_example_quaternion(example_output):
    q = np.array([0.5, 0.5, -0.5, 0.5])
    _close(_values(example_output, "quat_to_matrix"), eigrot.quat_to_matrix(q))
    _close(_values(example_output, "quat_rotate"), eigrot.quat_rotate(q, [1.0, 2.0, 3.0]))


def test_example_axis_angle(example_output):
    axis, angle = np.array([1.0, 1.0, 1.0]), 2.0943951023931957
    m = eigrot.axis_angle_to_matrix(axis, angle)
    _close(_values(example_output, "axis_angle_to_matrix"), m)
    _close(_values(example_output, "axis_angle_to_quat"), eigrot.axis_angle_to_quat(axis, angle))
    _close(_values(example_output, "matrix_to_quat"), eigrot.matrix_to_quat(m))
    ax, an = eigrot.matrix_to_axis_angle(m)
    _close(_values(example_output, "matrix_to_axis_angle.axis"), ax)
    _close(_values(example_output, "matrix_to_axis_angle.angle"), an)


def test_example_rotvec(example_output):
    r = np.array([0.1, -0.2, 0.3])
    _close(_values(example_output, "rotvec_to_matrix"), eigrot.rotvec_to_matrix(r))
    _close(_values(example_output, "rotvec_to_quat"), eigrot.rotvec_to_quat(r))
    _close(
        _values(example_output, "matrix_to_rotvec"),
        eigrot.matrix_to_rotvec(eigrot.rotvec_to_matrix(r)),
    )


def test_example_elementary(example_output):
    em = eigrot.elementary_matrix
    _close(_values(example_output, "elementary_matrix.x"), em("x", 0.25))
    _close(_values(example_output, "elementary_matrix.x.passive"), em("x", 0.25, passive=True))


def test_example_batch(example_output):
    p = np.array([0.5, 0.5, 0.5, 0.5])
    qs = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0.6, 0, 0.8, 0]], dtype=float)
    _close(_values(example_output, "batch.quat_multiply"), eigrot.quat_multiply(p, qs))
    # one zero quaternion at index 0: the kernel reports it, the Python API raises
    assert example_output["batch.quat_to_matrix.status"] == ["1", "0"]
    with pytest.raises(ValueError, match="first at index"):
        eigrot.quat_to_matrix(np.array([[0.0, 0, 0, 0], [1, 0, 0, 0]]))


def test_example_euler(example_output):
    ypr = np.array([0.3, -0.4, 1.9])
    m = eigrot.euler_to_matrix(ypr, "ZYX")
    _close(_values(example_output, "euler_to_matrix.ZYX"), m)
    _close(
        _values(example_output, "euler_to_matrix.ZYX.passive"),
        eigrot.euler_to_matrix(ypr, "ZYX", passive=True),
    )
    q = eigrot.euler_to_quat(ypr, "ZYX")
    _close(_values(example_output, "euler_to_quat.ZYX"), q)
    _close(_values(example_output, "matrix_to_euler.xzx"), eigrot.matrix_to_euler(m, "xzx"))
    _close(_values(example_output, "quat_to_euler.xzx"), eigrot.quat_to_euler(q, "xzx"))


def test_example_opk(example_output):
    opk = np.array([2.5, 0.2, -1.2])
    m = eigrot.opk_to_matrix(opk)
    _close(_values(example_output, "opk_to_matrix"), m)
    q = eigrot.opk_to_quat(opk)
    _close(_values(example_output, "opk_to_quat"), q)
    _close(_values(example_output, "matrix_to_opk"), eigrot.matrix_to_opk(m))
    _close(_values(example_output, "quat_to_opk"), eigrot.quat_to_opk(q))
    # omega beyond 90 degrees comes back in its quadrant
    np.testing.assert_allclose(_values(example_output, "matrix_to_opk"), opk, rtol=0, atol=1e-13)


def test_example_opk_gimbal_lock(example_output):
    m = eigrot.opk_to_matrix([0.4, np.pi / 2, 0.3])
    with pytest.warns(eigrot.GimbalLockWarning, match="1 of 1 rotation"):
        want = eigrot.matrix_to_opk(m)
    got = _values(example_output, "matrix_to_opk.phi90")
    _close(got, want)
    assert got[2] == 0.0  # kappa
    assert example_output["matrix_to_opk.phi90.gimbal_lock"] == ["1"]
    assert bool(eigrot.is_gimbal_lock(m, "XYZ", passive=True))
