"""Every docstring example of the public API runs and prints what it says."""

import doctest
import importlib

import pytest

MODULES = ["eigrot._quaternion", "eigrot._axis_angle", "eigrot._matrix", "eigrot._euler",
           "eigrot._algebra", "eigrot._rodrigues"]  # algebra (issue 15, algebra1)
MODULES += ["eigrot._derivatives"]  # derivatives (issue #16)


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name):
    mod = importlib.import_module(name)
    result = doctest.testmod(mod, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0, f"{name} has no examples"
    assert result.failed == 0


def test_readme_examples():
    """The README's Python examples run and print what the README says."""
    import pathlib
    import re

    text = (pathlib.Path(__file__).resolve().parents[1] / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "README has no Python examples"
    parser = doctest.DocTestParser()
    test = parser.get_doctest("\n".join(blocks), {}, "README.md", "README.md", 0)
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    runner.run(test)
    assert runner.summarize(verbose=False).failed == 0
    assert len(test.examples) >= 3
