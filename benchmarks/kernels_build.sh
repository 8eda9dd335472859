# kernels_build.sh (sourced by kernels_ab.sh and kernels_callgrind.sh):
# kernels_build REV USAGE builds benchmarks/kernels.cpp twice into a temporary
# directory $work (removed at exit): $work/kA with the headers of git revision
# REV, $work/kB with those of the working tree. EIGROT_GENERIC=1 builds the
# portable path instead of AVX2. Needs g++ and Eigen (the system's or the
# cmeel-eigen package's, found as in the README).
kernels_build() {
  local rev="${1:?usage: $2}"
  here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
  root=$(cd "$here/.." && pwd)
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
  local eigen=/usr/include/eigen3
  if [ ! -d "$eigen/Eigen" ]; then eigen="$(python -m cmeel cmake 2>/dev/null)/include/eigen3"; fi
  mkdir -p "$work/A"
  (cd "$root" && git archive "$rev" cpp/include) | tar -x -C "$work/A"
  local flags=(-std=c++17 -O3 -DNDEBUG -fno-math-errno -fno-trapping-math -isystem "$eigen")
  if [ -n "${EIGROT_GENERIC:-}" ]; then flags+=(-DEIGROT_GENERIC); fi
  g++ "${flags[@]}" -I"$work/A/cpp/include" "$here/kernels.cpp" -o "$work/kA" &
  g++ "${flags[@]}" -I"$root/cpp/include" "$here/kernels.cpp" -o "$work/kB"
  wait
}
