"""Accuracy: eigrot vs scipy and Eigen per operation, from benchmarks/results/accuracy.json.

Each row is one operation: its largest error over all input regimes (random, near
identity, near a half turn, non-unit, at / near gimbal lock) against the mpmath
reference, in units of the dtype's machine epsilon; float64 and float32 side by side.
"""
import json
import os

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import LogLocator, NullFormatter

here = os.path.dirname(os.path.abspath(__file__)) if "__file__" in globals() else "figures"
path = os.path.join(here, "..", "..", "benchmarks", "results", "accuracy.json")
with open(path) as f:
    data = json.load(f)

LIBS = (("eigrot", "C2", "o"), ("scipy", "C0", "s"), ("Eigen", "C1", "^"))
dtypes = [d for d in ("float64", "float32") if any(r["dtype"] == d for r in data["rows"])]
ops = sorted({r["op"] for r in data["rows"]})
fig, axes = plt.subplots(1, len(dtypes), figsize=(8.4, 0.16 * len(ops) + 1.6), sharey=True,
                         squeeze=False)
for ax, dt in zip(axes[0], dtypes):
    eps = float(np.finfo(dt).eps)
    y = np.arange(len(ops))
    for k, (lib, color, marker) in enumerate(LIBS):
        worst = [max((r[lib] for r in data["rows"] if r["op"] == op and r["dtype"] == dt),
                     default=np.nan) / eps for op in ops]
        ax.scatter(worst, y + (k - 1) * 0.22, s=14, color=color, marker=marker, label=lib,
                   zorder=3)
    ax.axvline(1, color="k", lw=0.8)
    ax.set_xscale("log")
    lo, hi = ax.get_xlim()
    ax.set_xlim(min(lo, 0.1), max(hi, 10))
    ax.xaxis.set_major_locator(LogLocator(base=10, numticks=7))
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_yticks(y, ops, fontsize=7)
    ax.grid(axis="x", which="major", lw=0.3)
    ax.set_xlabel(f"worst regime's error / eps of {dt} (lower is better)", fontsize=8)
    ax.set_title(f"{dt}, max error against mpmath", fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
axes[0][0].invert_yaxis()  # once: the axes share y (alphabetical from the top)
meta = data["meta"]
m = meta.get("machine", {})
where = m.get("Model name", m.get("platform", "machine not recorded"))
fig.suptitle(f"{meta.get('n_per_case', '?')} samples per case; {where}"
             f"{', ' + meta['date'] if meta.get('date') else ''}", fontsize=8)
