#!/bin/bash
# count.sh ROW... : instructions per rotation of eigrot and Eigen (callgrind,
# independent of the machine's load), for rows of eigen_compare, e.g.
#   bash benchmarks/cpp/count.sh quat_to_matrix:single:float64 matrix_to_quat:single:float64
# Needs build/bench-cpp (benchmarks/cpp/run.sh builds it) and valgrind.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin="$root/build/bench-cpp/eigen_compare"
k=${EIGROT_COUNT_ITERS:-10}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '%-40s %10s %10s %8s\n' row eigrot Eigen ratio
for row in "$@"; do
  op=${row%%:*}
  rest=${row#*:}
  declare -A ir=()
  for impl in eigrot eigen; do
    valgrind --tool=callgrind --callgrind-out-file="$work/cg" --toggle-collect='*run_loop*' \
      "$bin" --only "$op:$impl:$rest" --iters "$k" > /dev/null 2>&1
    ir[$impl]=$(callgrind_annotate "$work/cg" 2>/dev/null | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1}')
  done
  python3 - "$row" "${ir[eigrot]}" "${ir[eigen]}" "$k" <<'PY'
import sys
row, a, b, k = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
n = 4096 * k
print(f"{row:40s} {a / n:10.1f} {b / n:10.1f} {a / b:8.2f}")
PY
done
