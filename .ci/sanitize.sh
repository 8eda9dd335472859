#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer run, separate from the normal
# (optimised) build:
#   1. the extension built with -fsanitize=address,undefined into build/asan,
#      installed into its own venv (build/asan-venv, or $ASAN_VENV);
#   2. the robustness battery (tests/robust: every public function through every
#      kind of bad, odd and edge-case input, 8 threads, AVX2 vs portable; leak tests
#      excluded: ASan's allocator makes RSS meaningless; the AVX2-vs-portable
#      comparisons too: their arrays of up to tens of MiB per function took most of the
#      run at -O0 under ASan, and the bit-identity they check is tested in the optimised
#      suite), the behaviour and batching
#      tests (shapes, dtypes, layouts, out=, aliasing), and a short
#      hypothesis-driven fuzz run of the bindings,
#      with libasan preloaded into the uninstrumented interpreter;
#   3. the C++ unit tests (ctest) under the same flags (.ci/sanitize-cpp.sh): with
#      clang++ in Debug and -Werror when installed (CI's clang configuration);
#      SANITIZE_CPP=0 leaves them out.
# Python leaks by design at exit, so detect_leaks=0; any UB report is fatal.
# Bounded: a few minutes on 2 cores. FUZZ_SECONDS (default 30) sets step 2's fuzzing.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"
export PIP_DISABLE_PIP_VERSION_CHECK=1
BASE_PY="${PYTHON:-python3}"
VENV="${ASAN_VENV:-$ROOT/build/asan-venv}"
# shellcheck source=.ci/san-flags.sh
. .ci/san-flags.sh  # SAN, shared with the other sanitizer script
# Build type "Sanitize" adds no flags of its own, so -O0 -g1 below is what the
# compiler sees (RelWithDebInfo would append -O2). -O0 compiles the Eigen-heavy
# bindings about 2.5x faster than -O1 and hides nothing from the sanitizers. -g1
# (line tables only; clang's -gline-tables-only) is all the sanitizers' reports use
# for file:line in their stack traces, and compiles 18% faster than -g (bind_camera:
# 36 vs 44 s) with a third less object code to link.
# The compiler: clang++ when installed (as the C++ tests' run below), else c++ (GCC).
# clang++ compiles these units 1.75x faster than g++ at -O0 -g1 under the sanitizers
# (bind_camera: 19 vs 34 s of CPU); the extension then needs clang's shared ASan
# runtime (-shared-libasan), preloaded into the uninstrumented interpreter as GCC's
# libasan is.
if [ -z "${CXX:-}" ]; then
  if command -v clang++ >/dev/null 2>&1; then CXX=clang++; else CXX=c++; fi
fi
if "$CXX" --version 2>/dev/null | grep -qi clang; then
  SAN_LINK="$SAN -shared-libasan"
  LIBASAN="$("$CXX" -print-file-name="libclang_rt.asan-$(uname -m).so")"
else
  SAN_LINK="$SAN"
  LIBASAN="$("$CXX" -print-file-name=libasan.so)"
fi
t0=$(date +%s)

# --- 1. build --------------------------------------------------------------
if [ ! -x "$VENV/bin/python" ]; then
  "$BASE_PY" -m venv "$VENV"
fi
PY="$VENV/bin/python"
"$PY" -m pip install -q numpy scipy pytest pytest-xdist hypothesis mpmath pybind11 scikit-build-core cmeel-eigen \
  ninja cmake
"$PY" -m pip install -q --no-build-isolation -Cbuild-dir=build/asan \
  -Ccmake.build-type=Sanitize \
  -Ccmake.define.CMAKE_CXX_COMPILER="$CXX" \
  -Ccmake.define.CMAKE_CXX_FLAGS="$SAN -O0 -g1" \
  -Ccmake.define.CMAKE_MODULE_LINKER_FLAGS="$SAN_LINK" \
  -Ccmake.define.CMAKE_SHARED_LINKER_FLAGS="$SAN_LINK" \
  .
t1=$(date +%s)
echo "sanitize.sh: built the ASan/UBSan extension with $CXX in $((t1 - t0)) s"

if [ ! -e "$LIBASAN" ]; then
  echo "sanitize.sh: the ASan runtime was not found (looked for $LIBASAN)" >&2
  exit 1
fi
# libstdc++ must be loaded before ASan initialises, else its __cxa_throw
# interceptor has no real function to call and the first C++ exception (every
# ValueError the bindings raise) aborts the interpreter.
LIBSTDCXX="$("$CXX" -print-file-name=libstdc++.so)"
PRELOAD="$LIBASAN $LIBSTDCXX"
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export PYTHONMALLOC=malloc  # let ASan see the Python objects' memory too
# threads tests: -O0 under ASan is slow (8 calls per thread instead of 40, of 400 elements
# instead of 2000: the threads test of quat_mean and align_vectors took 70-80 s each)
export EIGROT_TEST_HANG_SECONDS=900 EIGROT_TEST_THREAD_CALLS=8 EIGROT_TEST_THREAD_BATCH=400
# hypothesis: 10 examples per test instead of 40-60 (tests/conftest.py; the same tests,
# the optimised suite runs the full number)
export EIGROT_HYPOTHESIS_PROFILE=sanitize

# The extension really is instrumented (else the run below proves nothing).
SO="$(cd /tmp && LD_PRELOAD="$PRELOAD" "$PY" -c 'import eigrot._core as c; print(c.__file__)')"
NSYM="$(nm -D "$SO" | grep -c __asan_report || true)"
if [ "${NSYM:-0}" -eq 0 ]; then
  echo "sanitize.sh: $SO is not instrumented" >&2
  exit 1
fi

# --- 2. Python suite and fuzzing under the sanitizers ------------------------
# Run from a directory that does not shadow the installed package; on every core
# (pytest-xdist: its workers inherit LD_PRELOAD).
cd "$ROOT/build"
LD_PRELOAD="$PRELOAD" "$PY" -m pytest "$ROOT/tests/robust" "$ROOT/tests/test_behaviour.py" \
  "$ROOT/tests/test_batching.py" -q -p no:cacheprovider \
  --rootdir="$ROOT" -c "$ROOT/pyproject.toml" \
  -o addopts="" -rfE -n auto --ignore="$ROOT/tests/robust/test_robust_leaks.py" \
  --ignore="$ROOT/tests/robust/test_robust_simd.py" -x
t2=$(date +%s)
echo "sanitize.sh: Python suite clean under ASan/UBSan in $((t2 - t1)) s"
LD_PRELOAD="$PRELOAD" "$PY" "$ROOT/tests/robust/fuzz_bindings.py" --hypothesis "${FUZZ_SECONDS:-30}"
t3=$(date +%s)
echo "sanitize.sh: fuzzing clean under ASan/UBSan in $((t3 - t2)) s"
cd "$ROOT"

# --- 3. C++ unit tests -----------------------------------------------------
# .ci/sanitize-cpp.sh (clang++ in Debug under the same flags); SANITIZE_CPP=0 skips it
# (.ci/run runs it on its own, in the background, beside the steps above).
if [ "${SANITIZE_CPP:-1}" != 0 ]; then
  PYTHON="$PY" bash "$ROOT/.ci/sanitize-cpp.sh"
fi
echo "sanitize.sh: all clean, $(($(date +%s) - t0)) s in total"
