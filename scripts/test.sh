#!/usr/bin/env bash
# Sets everything up (Debian packages when missing, then a -Werror build) and runs the whole
# test suite through ctest. This is the README's second quick-start command and what CI runs.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$here/scripts/setup.sh"
build=${ROTBEAM_BUILD_DIR:-$here/build}
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1}
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" </dev/null
