"""Speed: eigrot vs scipy and numpy per operation, from benchmarks/results/latest.json."""
import json
import os

import matplotlib.pyplot as plt
import numpy as np

here = os.path.dirname(os.path.abspath(__file__)) if "__file__" in globals() else "figures"
path = os.path.join(here, "..", "..", "benchmarks", "results", "latest.json")
with open(path) as f:
    data = json.load(f)

fig, axes = plt.subplots(1, 2, figsize=(8.4, 4.2), sharey=True)
for ax, n in zip(axes, (1, 1_000_000)):
    recs = [r for r in data["records"] if r["N"] == n and r["dtype"] == "float64"
            and r.get("scipy") and r.get("eigrot")]
    recs.sort(key=lambda r: r["op"])
    ops = [r["op"] for r in recs]
    y = np.arange(len(ops))
    vs_scipy = [r["scipy"]["min"] / r["eigrot"]["min"] for r in recs]
    vs_numpy = [r["numpy"]["min"] / r["eigrot"]["min"] if r.get("numpy") else np.nan
                for r in recs]
    ax.barh(y - 0.2, vs_scipy, 0.4, label="scipy time / eigrot time", color="C0")
    ax.barh(y + 0.2, vs_numpy, 0.4, label="numpy time / eigrot time", color="C1")
    ax.axvline(1, color="k", lw=0.8)
    ax.set_xscale("log")
    ax.set_yticks(y, ops, fontsize=7)
    ax.set_title(f"N = {n:g}, float64 (higher is faster)", fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
m = data["machine"]
fig.suptitle(f"{m.get('Model name', m.get('platform', ''))}, {data.get('date', '')}", fontsize=8)
