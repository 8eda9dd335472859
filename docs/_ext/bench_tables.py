"""``.. benchmark-table:: speed`` / ``accuracy``: the measured tables, read at build time.

The tables of docs/performance.rst come from the same JSON files as its charts
(benchmarks/results/latest.json from ``benchmarks/bench.py``, accuracy.json from
``benchmarks/accuracy.py``), with the machine, versions and date they record, so
that the page shows what was measured and where, and a new run changes both.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from docutils import nodes
from docutils.statemachine import StringList
from sphinx.application import Sphinx
from sphinx.util.docutils import SphinxDirective

RESULTS = Path(__file__).resolve().parents[2] / "benchmarks" / "results"
FILES = {"speed": "latest.json", "accuracy": "accuracy.json"}


def machine_line(machine: dict[str, Any], date: str | None, extra: str = "") -> str:
    """One sentence: CPU, cores, eigrot's SIMD path, OS, versions and date of a run."""
    if not machine:
        return "The file does not record the machine it was measured on."
    cpu = machine.get("Model name") or "an unnamed CPU"
    cores = machine.get("cores") or machine.get("CPU(s)")
    parts = [f"Measured on {cpu}" + (f" ({cores} cores)" if cores else ""),
             f"eigrot {machine.get('eigrot', '?')} ({machine.get('eigrot_simd', '?')} kernels)",
             f"numpy {machine.get('numpy', '?')}, scipy {machine.get('scipy', '?')}, "
             f"Python {machine.get('python', '?')}",
             machine.get("platform", "")]
    text = "; ".join(p for p in parts if p)
    return text + (f", {date}" if date else "") + "." + (f" {extra}" if extra else "")


def _row(cells: list[str]) -> list[str]:
    return ["   * - " + cells[0]] + [f"     - {c}" for c in cells[1:]]


def _num(x: float | None, fmt: str = ".3g") -> str:
    return "" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, fmt)


def speed_lines(data: dict[str, Any]) -> list[str]:
    recs = [r for r in data["records"] if r.get("eigrot")]
    sizes = sorted({r["N"] for r in recs})
    head = ["operation", "dtype"]
    for n in sizes:
        unit = "us / call" if n == 1 else "ns / rotation"
        size = f"1e{round(math.log10(n))}" if n > 1 and 10 ** round(math.log10(n)) == n else n
        head += [f"N = {size}: eigrot ({unit})", "scipy / eigrot", "numpy / eigrot"]
    by: dict[tuple[str, str], dict[int, dict[str, Any]]] = {}
    for r in recs:
        by.setdefault((r["op"], r["dtype"]), {})[r["N"]] = r
    lines = [machine_line(data.get("machine", {}), data.get("date"),
                          "Times are the best of the repeats (``min``); ratios above 1 mean "
                          "eigrot is faster."), "",
             ".. list-table::", "   :header-rows: 1", ""]
    lines += _row(head)
    for (op, dt), per_n in sorted(by.items(), key=lambda kv: (kv[0][1] != "float64", kv[0])):
        cells = [f"``{op}``", dt]
        for n in sizes:
            r = per_n.get(n)
            if r is None:
                cells += ["", "", ""]
                continue
            t = r["eigrot"]["min"]
            cells.append(_num(t))
            for lib in ("scipy", "numpy"):
                cells.append(_num(r[lib]["min"] / t, ".1f") if r.get(lib) else "")
        lines += _row(cells)
    return lines


def accuracy_lines(data: dict[str, Any]) -> list[str]:
    meta = data["meta"]
    rows = data["rows"]
    dtypes = [d for d in ("float64", "float32") if any(r["dtype"] == d for r in rows)]
    libs = ("eigrot", "scipy", "Eigen")
    head = ["operation"] + [f"{dt}: {lib}" for dt in dtypes for lib in libs]
    eps = {"float64": 2.0 ** -52, "float32": 2.0 ** -23}
    lines = [machine_line(meta.get("machine", {}), meta.get("date"),
                          f"The largest error of each operation over its input regimes, "
                          f"in units of the dtype's eps, against mpmath at "
                          f"{meta.get('mpmath_dps', '?')} digits, {meta.get('n_per_case', '?')} "
                          "samples per case; the rows of every regime are in "
                          "``benchmarks/results/accuracy.md``."), "",
             ".. list-table::", "   :header-rows: 1", ""]
    lines += _row(head)
    for op in sorted({r["op"] for r in rows}):
        cells = [f"``{op}``"]
        for dt in dtypes:
            sel = [r for r in rows if r["op"] == op and r["dtype"] == dt]
            for lib in libs:
                cells.append(_num(max(r[lib] for r in sel) / eps[dt], ".2g") if sel else "")
        lines += _row(cells)
    return lines


class BenchmarkTable(SphinxDirective):
    required_arguments = 1

    def run(self) -> list[nodes.Node]:
        kind = self.arguments[0]
        if kind not in FILES:
            raise self.error(f"benchmark-table: expected one of {sorted(FILES)}, got {kind!r}")
        path = RESULTS / FILES[kind]
        self.env.note_dependency(str(path))
        data = json.loads(path.read_text())
        lines = speed_lines(data) if kind == "speed" else accuracy_lines(data)
        node = nodes.container()
        self.state.nested_parse(StringList(lines, source=str(path)), self.content_offset, node)
        return list(node.children)


def setup(app: Sphinx) -> dict[str, Any]:
    app.add_directive("benchmark-table", BenchmarkTable)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
