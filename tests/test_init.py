"""The package's face: ``eigrot.__all__``, the lazy subpackages, the zero-cost decorator.

* ``eigrot.__all__`` is a literal list (type checkers read it for
  ``from eigrot import *``; a computed one gives them nothing) and holds exactly
  the submodules' public names plus the few that ``__init__`` imports itself.
* ``import eigrot`` imports neither eigrot.io nor eigrot.photogrammetry (nor
  pyproj, Pillow, dask); the attribute imports them on first use.
* ``@core_signature`` returns the function itself (no wrapper: a call on one
  rotation costs what it cost without it).
"""

from __future__ import annotations

import ast
import importlib
import pathlib
import subprocess
import sys

import eigrot
import pytest
from eigrot import _lazy

INIT = pathlib.Path(eigrot.__file__).with_name("__init__.py")
#: the private modules whose __all__ eigrot re-exports (star imports in __init__)
SUBMODULES = ["_quaternion", "_axis_angle", "_matrix", "_euler", "_algebra", "_rodrigues",
              "_derivatives", "_statistics", "_davenport", "_euler_series"]
#: names __init__ imports or defines itself
OWN = {"__version__", "GimbalLockError", "GimbalLockWarning", "get_cmake_dir", "get_include",
       "Rotation", "Slerp", "RigidTransform"}


def _literal_all() -> list[str]:
    tree = ast.parse(INIT.read_text())
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(
                isinstance(t, ast.Name) and t.id == "__all__" for t in node.targets):
            # ast.literal_eval refuses anything computed (sorted(...), +, *unpacking)
            value = ast.literal_eval(node.value)
            assert isinstance(value, list), "__all__ must be a list literal"
            return value
    raise AssertionError("eigrot/__init__.py assigns no __all__")


def test_all_is_a_literal_list_of_the_submodules_names():
    literal = _literal_all()
    assert literal == eigrot.__all__
    assert len(literal) == len(set(literal)), "duplicates in eigrot.__all__"
    want = set(OWN)
    for name in SUBMODULES:
        want |= set(importlib.import_module(f"eigrot.{name}").__all__)
    assert set(literal) == want, (f"missing: {sorted(want - set(literal))}, "
                                  f"extra: {sorted(set(literal) - want)}")


def test_every_public_name_resolves():
    for name in eigrot.__all__:
        assert getattr(eigrot, name) is not None, name
    # the star import brings exactly __all__ (the names a type checker sees too)
    ns: dict[str, object] = {}
    exec("from eigrot import *", ns)
    assert set(ns) - {"__builtins__"} == set(eigrot.__all__)


def _run(code: str) -> None:
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


def test_import_eigrot_does_not_import_the_subpackages_or_their_dependencies():
    _run("import sys, eigrot\n"
         "heavy = [m for m in ('eigrot.io', 'eigrot.photogrammetry', 'pyproj', 'PIL', 'dask',"
         " 'tqdm', 'defusedxml') if m in sys.modules]\n"
         "assert not heavy, heavy\n")


def test_import_eigrot_loads_no_part_of_numpy_that_numpy_does_not():
    # The import-time budget (issue #17: at most 20 ms after numpy): no numpy module
    # beyond those `import numpy` loads (numpy.typing alone: ~5 ms); the subpackages'
    # third-party dependencies are the test above.
    _run("import sys, numpy\n"
         "before = set(sys.modules)\n"
         "import eigrot\n"
         "extra = sorted(m for m in set(sys.modules) - before if m.split('.')[0] == 'numpy')\n"
         "assert not extra, extra\n")


def test_eigrot_io_is_lazy_like_photogrammetry():
    _run("import sys, eigrot\n"
         "assert 'eigrot.io' not in sys.modules\n"
         "p = eigrot.io.Poses.from_opk(['a.jpg'], [[1.0, 2.0, 3.0]], [[0.0, 0.0, 90.0]],"
         " degrees=True)\n"
         "assert 'eigrot.io' in sys.modules and p.names == ['a.jpg']\n"
         "import eigrot.io as io\n"
         "assert eigrot.io is io and 'pyproj' not in sys.modules and 'PIL' not in sys.modules\n"
         "assert eigrot.photogrammetry is sys.modules['eigrot.photogrammetry']\n")


def test_unknown_attribute_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'nonexistent'"):
        eigrot.nonexistent  # noqa: B018


def test_core_signature_returns_the_function_itself():
    def f(q):  # a stand-in, not registered under a public name
        return q

    deco = _lazy.core_signature("(4)->(4)")
    try:
        assert deco(f) is f
        assert f.__eigrot_signature__.ins == ((4,),)
        assert not hasattr(f, "__wrapped__")
    finally:
        _lazy._REGISTRY.pop("f", None)
    # the public functions are the plain functions of their modules, no wrappers
    from eigrot import _quaternion

    assert eigrot.quat_multiply is _quaternion.quat_multiply
    assert eigrot.quat_multiply.__code__.co_name == "quat_multiply"
    assert _lazy.signatures()["quat_multiply"].text == "(4),(4)->(4)"
