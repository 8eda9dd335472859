"""The documentation site cannot rot: its examples run, its reference is complete.

* Every ``>>>`` example on the site's pages (docs/*.rst) runs and prints what
  the page says (the docstrings' examples are run by tests/test_docs.py).
* Every public name (``eigrot.__all__`` and the ``__all__`` of each public
  subpackage) is listed in the API reference, docs/api.rst.

The site itself is built with ``sphinx-build -W`` (warnings are errors) and its
images are checked in a browser by tools/check_docs_html.py, both in .ci/run.
"""

from __future__ import annotations

import doctest
import importlib
import pathlib
import re

import eigrot
import pytest

DOCS = pathlib.Path(__file__).resolve().parents[1] / "docs"
PAGES = sorted(p for p in DOCS.glob("*.rst"))
#: public subpackages whose names the reference must list, module-qualified
SUBPACKAGES = ["eigrot.photogrammetry", "eigrot.io"]


def test_site_has_the_pages_the_issue_asks_for():
    names = {p.stem for p in PAGES}
    assert {"getting_started", "conventions", "photogrammetry", "scipy", "derivatives",
            "cpp", "performance", "api", "changelog", "dask"} <= names
    assert (DOCS / "conf.py").is_file()


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_page_examples_run(page):
    text = page.read_text()
    parser = doctest.DocTestParser()
    test = parser.get_doctest(text, {}, page.name, str(page), 0)
    if not test.examples:
        pytest.skip(f"{page.name} has no examples")
    runner = doctest.DocTestRunner(
        optionflags=doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS)
    runner.run(test)
    assert runner.summarize(verbose=False).failed == 0


def _reference_names() -> set[str]:
    text = (DOCS / "api.rst").read_text()
    names, module = set(), "eigrot"
    for line in text.splitlines():
        m = re.match(r"\.\. (?:current)?module:: (\S+)", line.strip())
        if m:
            module = m.group(1)
            continue
        m = re.match(r"^   ([A-Za-z_][\w.]*)$", line) or re.match(r"^\.\. data:: (\w+)$", line)
        if m and not line.strip().startswith(":"):
            names.add(f"{module}.{m.group(1)}")
    return names


def test_api_reference_lists_every_public_name():
    listed = _reference_names()
    want = {f"eigrot.{n}" for n in eigrot.__all__ if not n.startswith("__")}
    for sub in SUBPACKAGES:
        try:
            mod = importlib.import_module(sub)
        except ImportError:  # pragma: no cover - a subpackage not in this build
            continue
        want |= {f"{sub}.{n}" for n in mod.__all__}
    missing = sorted(want - listed)
    assert not missing, f"not in docs/api.rst: {missing}"
    stale = sorted(n for n in listed - want if not n.startswith(tuple(SUBPACKAGES)))
    assert not stale, f"docs/api.rst lists names that are not public: {stale}"


def test_figures_are_drawn_from_eigrot():
    """No image is checked in: every figure is a script the plot directive runs."""
    figures = sorted((DOCS / "figures").glob("*.py"))
    assert len(figures) >= 5
    for f in figures:
        assert "eigrot" in f.read_text() or "json" in f.read_text(), f.name
    images = [p for p in DOCS.rglob("*") if p.suffix.lower() in (".png", ".jpg", ".svg")
              and "_build" not in p.parts]
    assert not images, images
    used = "\n".join(p.read_text() for p in PAGES)
    for f in figures:
        assert f".. plot:: figures/{f.name}" in used, f"{f.name} is on no page"


def test_ci_builds_the_site_with_the_docs_extra_packages():
    """.ci/run builds the site from the [test] environment, so [test] must hold
    every package of [docs]; and the README gives the docs command."""
    import tomllib

    root = DOCS.parent
    extras = tomllib.loads((root / "pyproject.toml").read_text())["project"][
        "optional-dependencies"]
    name = re.compile(r"^[A-Za-z0-9_.\-\[\]]+?(?=[<>=!~ ]|$)")
    test = {name.match(r).group(0).lower() for r in extras["test"]}
    docs = {name.match(r).group(0).lower() for r in extras["docs"]}
    assert docs <= test, f"[docs] packages missing from [test]: {sorted(docs - test)}"
    cmd = 'pip install ".[docs]" && sphinx-build -W -b html docs docs/_build/html'
    assert cmd in (root / "README.md").read_text()
    assert "sphinx-build -W" in (root / ".ci" / "run").read_text()


def test_performance_page_tables_come_from_the_json_with_their_machine():
    """The speed and accuracy tables (docs/_ext/bench_tables.py) and charts are drawn
    from the benchmarks' JSON files at build time and say the machine they came from."""
    import json
    import sys

    sys.path.insert(0, str(DOCS / "_ext"))
    import bench_tables

    page = (DOCS / "performance.rst").read_text()
    for kind, chart in (("speed", "speed_chart.py"), ("accuracy", "accuracy_chart.py")):
        assert f".. benchmark-table:: {kind}" in page and f"figures/{chart}" in page
        path = bench_tables.RESULTS / bench_tables.FILES[kind]
        assert path.name in (DOCS / "figures" / chart).read_text()
        data = json.loads(path.read_text())
        if kind == "speed":
            machine, ops = data["machine"], {r["op"] for r in data["records"]}
            lines = bench_tables.speed_lines(data)
        else:
            machine, ops = data["meta"]["machine"], {r["op"] for r in data["rows"]}
            lines = bench_tables.accuracy_lines(data)
        assert machine.get("Model name"), f"{path.name} records no CPU"
        assert lines[0].startswith("Measured on " + machine["Model name"])
        missing = [op for op in ops if not any(f"``{op}``" in line for line in lines)]
        assert not missing, f"{kind} table lacks {missing}"
