#!/bin/bash
# kernels_ab.sh REV [NAMES] [SIZES]: the kernels of benchmarks/kernels.cpp
# with the headers of git revision REV (A) and of the working tree (B), each
# run three times (EIGROT_AB_ROUNDS to change), alternately; the minimum of
# each, and B/A. NAMES and SIZES as for kernels.cpp; EIGROT_GENERIC=1 times
# the portable path instead of AVX2; EIGROT_OUT_OFFSET as for kernels.cpp.
# Needs g++ and Eigen (the system's or the cmeel-eigen package's, found as in
# the README).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
eigen=/usr/include/eigen3
if [ ! -d "$eigen/Eigen" ]; then eigen="$(python -m cmeel cmake 2>/dev/null)/include/eigen3"; fi
mkdir -p "$work/A"
(cd "$root" && git archive "${1:?usage: kernels_ab.sh REV [NAMES] [SIZES]}" cpp/include) | tar -x -C "$work/A"
flags=(-std=c++17 -O3 -DNDEBUG -fno-math-errno -fno-trapping-math -isystem "$eigen")
if [ -n "${EIGROT_GENERIC:-}" ]; then flags+=(-DEIGROT_GENERIC); fi
g++ "${flags[@]}" -I"$work/A/cpp/include" "$here/kernels.cpp" -o "$work/kA" &
g++ "${flags[@]}" -I"$root/cpp/include" "$here/kernels.cpp" -o "$work/kB"
wait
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
