#!/usr/bin/env bash
# The C++ unit tests (tests/cpp, ctest) under AddressSanitizer and
# UndefinedBehaviorSanitizer: with clang++ in Debug (Eigen's assertions on) and
# -Werror when it is installed, which makes this build CI's clang configuration too
# (.ci/cpp-tests.sh runs g++ in Release), so CI compiles the C++ tests twice, not three
# times; else with c++ (GCC). The layering checks (compile-only) are left to the g++
# build. Part 3 of .ci/sanitize.sh, which calls it; .ci/run runs it on its own, in the
# background, beside the Python steps.
#
# Usage: PYTHON=/path/to/venv/bin/python .ci/sanitize-cpp.sh [build-dir]
# $PYTHON provides cmeel-eigen (Eigen's prefix); cmake and ninja are taken from next to
# it, else from PATH. BUILD_NICE: a niceness for the compilation, not for the tests.
set -euo pipefail
cd "$(dirname "$0")/.."
PY="${PYTHON:-python3}"
BUILD="${1:-build/asan-cpp}"
# shellcheck source=.ci/san-flags.sh
. .ci/san-flags.sh  # SAN, shared with the other sanitizer script
t0=$(date +%s)
if [ ! -f tests/cpp/CMakeLists.txt ]; then
  echo "sanitize-cpp.sh: tests/cpp/CMakeLists.txt not found; nothing to test"
  exit 0
fi
bindir="$(dirname "$("$PY" -c 'import sys; print(sys.executable)')")"
CMAKE=cmake; NINJA=ninja
[ -x "$bindir/cmake" ] && CMAKE="$bindir/cmake"
[ -x "$bindir/ninja" ] && NINJA="$bindir/ninja"
CTEST="$(dirname "$(command -v "$CMAKE")")/ctest"
[ -x "$CTEST" ] || CTEST=ctest
CPP_CXX="${CXX:-c++}"; CPP_BT=Sanitize
if command -v clang++ >/dev/null 2>&1; then CPP_CXX=clang++; CPP_BT=Debug; fi
PREFIX="$("$PY" -m cmeel cmake)"
# -O0 -g1 as the extension's sanitizer build (.ci/sanitize.sh says why)
"$CMAKE" -S . -B "$BUILD" -G Ninja -DCMAKE_MAKE_PROGRAM="$(command -v "$NINJA")" \
  -DEIGROT_BUILD_TESTS=ON -DEIGROT_BUILD_PYTHON=OFF -DCMAKE_BUILD_TYPE="$CPP_BT" \
  -DCMAKE_CXX_COMPILER="$CPP_CXX" -DEIGROT_WERROR=ON -DEIGROT_TEST_LAYERING=OFF \
  -DCMAKE_CXX_FLAGS="$SAN -O0 -g1" -DCMAKE_EXE_LINKER_FLAGS="$SAN" \
  -DCMAKE_PREFIX_PATH="$PREFIX" -DPython_EXECUTABLE="$PY"
nice -n "${BUILD_NICE:-0}" "$CMAKE" --build "$BUILD" -j "$(nproc)"
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
(cd "$BUILD" && "$CTEST" --output-on-failure -j "$(nproc)" --timeout 300)
echo "sanitize-cpp.sh: C++ tests ($CPP_CXX, $CPP_BT, -Werror) clean under ASan/UBSan in $(($(date +%s) - t0)) s"
