"""Every docstring example of the public API runs and prints what it says."""

import doctest
import importlib

import pytest

MODULES = ["eigrot._quaternion", "eigrot._axis_angle", "eigrot._matrix", "eigrot._euler"]


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name):
    mod = importlib.import_module(name)
    result = doctest.testmod(mod, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0, f"{name} has no examples"
    assert result.failed == 0
