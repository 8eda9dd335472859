#!/usr/bin/env bash
# .ci/cpp-tests.sh - build and run eigrot's C++ unit tests (tests/cpp) with
# g++ and, when installed, clang++, warnings as errors (-Wall -Wextra -pedantic
# -Wconversion -Wsign-conversion -Wshadow -Werror). By default g++ in Release
# (GCC's flow-based warnings need the optimiser) and clang++ in Debug (Eigen's
# own assertions on): both compilers and both build types in two builds.
# Eigen's prefix comes from `$PYTHON -m cmeel cmake` (cmeel-eigen); a system
# Eigen is used if that fails. doctest comes from the system (doctest-dev).
#
# Usage: PYTHON=/path/to/venv/bin/python .ci/cpp-tests.sh [build-root]
# Environment: PYTHON (default python3), CMAKE (default: cmake on PATH, else the
# one next to $PYTHON), RELEASE_FLAGS (default "-O1 -DNDEBUG"), BUILD_NICE (a niceness
# for the compilation, not for the tests: .ci/run compiles in the background at 19 while
# its Python steps run), CONFIGS (default
# "g++:Release clang++:Debug"; all four:
# "g++:Debug g++:Release clang++:Debug clang++:Release"). g++ must exist; a
# missing clang++ is reported and skipped. Exits non-zero on the first failure.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PYTHON="${PYTHON:-python3}"
build_root="${1:-$here/build/cpp-tests}"
configs="${CONFIGS:-g++:Release clang++:Debug}"

pybin="$(dirname "$("$PYTHON" -c 'import sys; print(sys.executable)')")"
if [[ -z "${CMAKE:-}" ]]; then
  if command -v cmake >/dev/null 2>&1; then CMAKE=cmake
  elif [[ -x "$pybin/cmake" ]]; then CMAKE="$pybin/cmake"
  else echo "cpp-tests: cmake not found (pip install cmake, or set CMAKE)" >&2; exit 1
  fi
fi
CTEST="$(dirname "$(command -v "$CMAKE")")/ctest"
[[ -x "$CTEST" ]] || CTEST=ctest

eigen_args=()
if prefix="$("$PYTHON" -m cmeel cmake 2>/dev/null)" && [[ -d "$prefix" ]]; then
  eigen_args=(-DCMAKE_PREFIX_PATH="$prefix")
  echo "cpp-tests: Eigen from cmeel-eigen at $prefix"
else
  echo "cpp-tests: '$PYTHON -m cmeel cmake' failed; relying on a system Eigen" >&2
fi
generator=()
if command -v ninja >/dev/null 2>&1 || [[ -x "$pybin/ninja" ]]; then
  generator=(-G Ninja)
  [[ -x "$pybin/ninja" ]] && generator+=(-DCMAKE_MAKE_PROGRAM="$pybin/ninja")
fi

ran=0
for config in $configs; do
  cxx="${config%%:*}"
  bt="${config#*:}"
  if ! command -v "$cxx" >/dev/null 2>&1; then
    if [[ "$cxx" == g++ ]]; then echo "cpp-tests: g++ not found" >&2; exit 1; fi
    echo "cpp-tests: $cxx not found, skipped" >&2
    continue
  fi
  dir="$build_root/$cxx-$bt"
  t_cfg=$(date +%s)
  echo "=== cpp-tests: $cxx ($("$cxx" --version | head -n1)), $bt, in $dir"
  # Release at -O1 (RELEASE_FLAGS), not CMake's -O3: the optimiser is on, so GCC's
  # flow-based warnings (-Wmaybe-uninitialized) are too and the tests run optimised
  # code, and the unity units compile in 28% less CPU than at -O2 (46 vs 64 s for
  # tests/cpp's unity_3; -O2 took 27% less than -O3). The vectorised -O3 code of the
  # kernels is what the Python extension is built with, and the Python suite runs it
  # (batch == single and AVX2 == portable bit for bit included).
  "$CMAKE" -S "$here" -B "$dir" "${generator[@]}" "${eigen_args[@]}" \
    -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE="$bt" \
    -DCMAKE_CXX_FLAGS_RELEASE="${RELEASE_FLAGS:--O1 -DNDEBUG}" \
    -DEIGROT_BUILD_TESTS=ON -DEIGROT_WERROR=ON -DEIGROT_BUILD_PYTHON=OFF
  nice -n "${BUILD_NICE:-0}" "$CMAKE" --build "$dir" --parallel
  "$CTEST" --test-dir "$dir" --output-on-failure --no-tests=error -j "$(nproc)"
  echo "cpp-tests: $cxx $bt built and passed in $(($(date +%s) - t_cfg)) s"
  ran=$((ran + 1))
done
if [[ $ran -eq 0 ]]; then echo "cpp-tests: nothing ran" >&2; exit 1; fi
echo "cpp-tests: $ran configuration(s) passed"
