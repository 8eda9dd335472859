#!/bin/bash
# Build benchmarks/cpp (Release; Eigen from the system or cmeel-eigen) and run
# the eigrot vs Eigen comparison; the table goes to stdout and to
# benchmarks/results/eigen_compare.{md,json}. Arguments go to eigen_compare.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build="$root/build/bench-cpp"
prefix=$(python -m cmeel cmake 2>/dev/null || true)
cmake -S "$root/benchmarks/cpp" -B "$build" -DCMAKE_BUILD_TYPE=Release ${prefix:+-DCMAKE_PREFIX_PATH="$prefix"} > /dev/null
cmake --build "$build" -j 2 > /dev/null
"$build/eigen_compare" --out "$root/benchmarks/results" "$@"
if [ -z "${EIGROT_BENCH_FAST_ONLY:-}" ]; then "$build/eigen_compare_plain" --out "$root/benchmarks/results" "$@"; fi
