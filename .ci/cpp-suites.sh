#!/usr/bin/env bash
# .ci/run's background job: the Debian packages of .ci/apt-packages.txt (their exit
# status written to build/apt.rc, which .ci/run waits for before the docs check), then
# both C++ test suites, compiled at niceness 19 (BUILD_NICE) so that they take the CPU
# the Python steps leave idle: g++ in Release (.ci/cpp-tests.sh) and clang++ in Debug
# under ASan/UBSan (.ci/sanitize-cpp.sh), with cmake, ninja and cmeel-eigen from a small
# venv of their own (build/cpp-venv: the run's .venv is being built meanwhile).
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p build
rc=0
if [ -f .ci/apt-packages.txt ] && [ -n "$(grep -v '^#' .ci/apt-packages.txt | tr -d '[:space:]')" ]; then
  t_apt=$(date +%s)
  { apt-get update -qq &&
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $(grep -v '^#' .ci/apt-packages.txt) >/dev/null; } || rc=$?
  echo "apt: installed .ci/apt-packages.txt in $(($(date +%s) - t_apt)) s (exit status $rc)"
fi
echo "$rc" > build/apt.rc.tmp && mv build/apt.rc.tmp build/apt.rc
[ "$rc" -eq 0 ] || exit "$rc"
t_cpp=$(date +%s)
rm -rf build/cpp-venv
python3 -m venv build/cpp-venv
build/cpp-venv/bin/pip install -q --no-cache-dir cmake ninja cmeel-eigen
BUILD_NICE=19 CONFIGS="g++:Release" PYTHON="$PWD/build/cpp-venv/bin/python" bash .ci/cpp-tests.sh
BUILD_NICE=19 PYTHON="$PWD/build/cpp-venv/bin/python" bash .ci/sanitize-cpp.sh
echo "run: the C++ test suites took $(($(date +%s) - t_cpp)) s (in the background)"
