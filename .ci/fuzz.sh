#!/usr/bin/env bash
# Fuzz the bindings for a bounded time: atheris when it is installed (coverage
# guided on the Python side), else hypothesis generating the same byte inputs.
# Usage: bash .ci/fuzz.sh [seconds]   (default 60; FUZZ_SECONDS works too)
# PYTHON selects the interpreter (default: the venv's python, else python3).
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_BUDGET="${1:-${FUZZ_SECONDS:-60}}"
PY="${PYTHON:-$(command -v python || command -v python3)}"
HARNESS=tests/robust/fuzz_bindings.py
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

if "$PY" -c "import atheris" 2>/dev/null; then
  echo "fuzz.sh: atheris, ${SECONDS_BUDGET}s"
  mkdir -p "$WORK/corpus"
  # -timeout: a single call taking > 10 s counts as a hang; crashes go to $WORK.
  "$PY" "$HARNESS" -max_total_time="$SECONDS_BUDGET" -timeout=10 -rss_limit_mb=4096 \
    -artifact_prefix="$WORK/" -print_final_stats=1 "$WORK/corpus" 2>&1 | tail -n 25
  rc=${PIPESTATUS[0]}
  if ls "$WORK"/crash-* "$WORK"/timeout-* "$WORK"/oom-* >/dev/null 2>&1; then
    mkdir -p build/fuzz-artifacts && cp "$WORK"/crash-* "$WORK"/timeout-* "$WORK"/oom-* \
      build/fuzz-artifacts/ 2>/dev/null || true
    echo "fuzz.sh: FINDINGS saved in build/fuzz-artifacts/" >&2
    exit 1
  fi
  exit "$rc"
else
  echo "fuzz.sh: atheris not installed; hypothesis-driven fuzzing, ${SECONDS_BUDGET}s"
  exec timeout $((SECONDS_BUDGET + 120)) "$PY" "$HARNESS" --hypothesis "$SECONDS_BUDGET"
fi
