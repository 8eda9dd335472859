#!/usr/bin/env bash
# Type checks (issue 20): mypy --strict on the package and the examples, then the stub of
# the extension (python/eigrot/_core.pyi) against the built module. Run from anywhere
# with the venv active and eigrot built (`pip install mypy` first); CI: .ci/run.
#
# New functions in _core: regenerate, then refine by hand (stubtest fails until you do):
#   pip install pybind11-stubgen && pybind11-stubgen eigrot._core -o /tmp/stubs
#   copy the new defs from /tmp/stubs/eigrot/_core.pyi into the topic's block of _core.pyi;
#   replace typing.Any by ArrayLike (inputs) / _Floats, _Bools, tuples (outputs), flags by
#   bool, out by `_Floats | None = None`; a one-rotation scalar result is `| np.floating[Any]`.
set -euo pipefail
cd "$(dirname "$0")/.."

# 1. mypy --strict ([tool.mypy] in pyproject.toml: mypy_path = python, so the stub in the
#    source tree is the one checked, editable install or not). For now on the stub alone:
#    the package as a whole (wave 2's modules, the lazy paths) still has
#    some 400 strict-mode findings (issue 20 is open for them); EIGROT_MYPY_ALL=1 checks all.
if [ "${EIGROT_MYPY_ALL:-0}" = 1 ]; then
  python -m mypy --strict python examples
else
  python -m mypy --strict python/eigrot/_core.pyi
fi

# 2. stubtest: every name _core exports is in the stub and vice versa, constants' types.
python -m mypy.stubtest --mypy-config-file pyproject.toml \
  --allowlist tools/stubtest_allowlist.txt eigrot._core

# 3. What stubtest cannot see for pybind11 functions (no __text_signature__,
#    pybind/pybind11#945): parameter names, order and defaults, from pybind11's docstrings.
python tools/check_core_signatures.py
