#!/bin/bash
# kernels_callgrind.sh NAMES: instructions per element of the kernels of
# benchmarks/kernels.cpp (callgrind; independent of the host's load), the
# AVX2 copy (EIGROT_GENERIC=1: the portable path), float64 and float32, one
# call each on N = 4096 elements. NAMES as for kernels.cpp (e.g. ej,oj,qj,sj). Needs g++, valgrind and Eigen (found as in kernels_ab.sh).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
eigen=/usr/include/eigen3
if [ ! -d "$eigen/Eigen" ]; then eigen="$(python -m cmeel cmake 2>/dev/null)/include/eigen3"; fi
flags=(-std=c++17 -O3 -DNDEBUG -fno-math-errno -fno-trapping-math -isystem "$eigen" -g)
if [ -n "${EIGROT_GENERIC:-}" ]; then flags+=(-DEIGROT_GENERIC); fi
n=4096
g++ "${flags[@]}" -I"$root/cpp/include" "$here/kernels.cpp" -o "$work/k"
IFS=, read -r -a names <<< "${1:?usage: kernels_callgrind.sh NAMES}"
for name in "${names[@]}"; do
  for t in double float; do
    EIGROT_KERNELS_ONCE=1 valgrind --tool=callgrind --callgrind-out-file="$work/cg" \
      --toggle-collect="*k_${name}<${t}>*" "$work/k" "$name" 1 > /dev/null 2>&1
    ir=$(callgrind_annotate "$work/cg" 2>/dev/null | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1}')
    printf '%-5s %-6s n=%-8s %8.1f instructions per element\n' "$name" "$t" "$n" "$(python3 -c "print($ir / $n)")"
  done
done
