#!/bin/bash
# kernels_callgrind.sh REV [NAMES]: instructions executed by each kernel of
# benchmarks/kernels.cpp (run once at N = 1e5, SIZES = 4) with the headers of
# git revision REV (A) and of the working tree (B), counted by valgrind's
# callgrind (inclusive Ir of each k_* function; repeatable to a few
# instructions on a loaded machine, unlike timings), per element, and B/A.
# Instruction counts ignore memory stalls and the cost of each instruction
# (a division counts as one): read them with kernels_ab.sh's timings.
# EIGROT_GENERIC=1 counts the portable path instead of AVX2.
set -euo pipefail
# shellcheck source=kernels_build.sh
. "$(dirname "$0")/kernels_build.sh"
kernels_build "${1:-}" "kernels_callgrind.sh REV [NAMES]"
for v in A B; do
  valgrind --tool=callgrind --callgrind-out-file="$work/cg$v" "$work/k$v" "${2:-}" 4 >/dev/null 2>&1
  callgrind_annotate --inclusive=yes --threshold=100 "$work/cg$v" > "$work/an$v"
done
python - "$work" <<'PY'
import re
import sys
w = sys.argv[1]
def load(v):
    d = {}
    for line in open(f"{w}/an{v}"):
        if "[clone" in line:  # GCC's .cold parts: counted in the function's inclusive cost
            continue
        m = re.match(r"\s*([\d,]+)\s.*\bk_(\w+)<(float|double)>", line)
        if m:
            k = f"{m.group(2):5s} {'f64' if m.group(3) == 'double' else 'f32'}"
            d.setdefault(k, int(m.group(1).replace(",", "")) / 1e5)
    return d
a, b = load("A"), load("B")
for k in sorted(a, key=lambda k: (k[6:], k)):
    if k in b:
        print(f"{k}  A {a[k]:8.1f}  B {b[k]:8.1f} Ir/elt  B/A {b[k] / a[k]:5.3f}")
PY
