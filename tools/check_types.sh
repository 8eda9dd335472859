#!/usr/bin/env bash
# Type checks (issue 20), three steps, all must pass:
#   1. mypy --strict on the package (python/eigrot, with its stub _core.pyi) and examples/;
#   2. mypy.stubtest: the stub of the extension against the built eigrot._core;
#   3. tools/check_core_signatures.py: the stub's parameters against pybind11's.
# Run from anywhere with the venv active and eigrot built (`pip install mypy` first);
# CI: .ci/run (fresh venv, `pip install ".[test]"`, non-editable).
#
# New functions in _core: regenerate, then refine by hand (stubtest fails until you do):
#   pip install pybind11-stubgen && pybind11-stubgen eigrot._core -o /tmp/stubs
#   copy the new defs from /tmp/stubs/eigrot/_core.pyi into the topic's block of _core.pyi;
#   replace typing.Any by ArrayLike (inputs) / _Floats, _Bools, tuples (outputs), flags by
#   bool, out by `_Floats | None = None`; a one-rotation scalar result is `| np.floating[Any]`.
set -euo pipefail
cd "$(dirname "$0")/.."

# 1. mypy --strict on the whole package and the examples: the files of [tool.mypy] in
#    pyproject.toml (python/ and examples/). mypy_path = python there, so the stub in the
#    source tree (python/eigrot/_core.pyi) is the one the package is checked against,
#    editable install or not, and eigrot need not be installed for this step. Libraries
#    without types (dask's unannotated functions, tqdm, scipy, ...) are configured there,
#    not ignored in the code.
python -m mypy --strict python examples  # the files of [tool.mypy]

# 2. stubtest: every name _core exports is in the stub and vice versa, constants' types.
python -m mypy.stubtest --mypy-config-file pyproject.toml \
  --allowlist tools/stubtest_allowlist.txt eigrot._core

# 3. What stubtest cannot see for pybind11 functions (no __text_signature__,
#    pybind/pybind11#945): parameter names, order and defaults, from pybind11's docstrings.
python tools/check_core_signatures.py
