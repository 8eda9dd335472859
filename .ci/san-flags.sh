# Sourced by .ci/sanitize.sh (the ASan/UBSan Python extension) and
# .ci/sanitize-cpp.sh (the C++ tests under the same sanitizers): the one
# definition of their compiler flags. Any UB report is fatal (no recovery).
# shellcheck shell=bash disable=SC2034
SAN="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
