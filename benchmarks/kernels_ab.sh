#!/bin/bash
# kernels_ab.sh REV [NAMES] [SIZES]: the kernels of benchmarks/kernels.cpp
# with the headers of git revision REV (A) and of the working tree (B), each
# run three times (EIGROT_AB_ROUNDS to change), alternately; the minimum of
# each, and B/A. NAMES and SIZES as for kernels.cpp; EIGROT_GENERIC=1 times
# the portable path instead of AVX2; EIGROT_OUT_OFFSET as for kernels.cpp.
# Needs g++ and Eigen (the system's or the cmeel-eigen package's, found as in
# the README).
set -euo pipefail
# shellcheck source=kernels_build.sh
. "$(dirname "$0")/kernels_build.sh"
kernels_build "${1:-}" "kernels_ab.sh REV [NAMES] [SIZES]"
rounds=${EIGROT_AB_ROUNDS:-3}
for i in $(seq 1 "$rounds"); do
  "$work/kA" "${2:-}" "${3:-3}" > "$work/a$i"
  "$work/kB" "${2:-}" "${3:-3}" > "$work/b$i"
done
python - "$work" "$rounds" <<'PY'
import sys
w = sys.argv[1]
def load(p):
    d = {}
    for i in range(1, int(sys.argv[2]) + 1):
        for line in open(f"{w}/{p}{i}"):
            f = line.split()
            k = " ".join(f[:3])
            d[k] = min(d.get(k, 1e30), float(f[3]))
    return d
a, b = load("a"), load("b")
for k in a:
    print(f"{k:26s} A {a[k]:7.2f}  B {b[k]:7.2f}  B/A {b[k] / a[k]:5.2f}")
PY
