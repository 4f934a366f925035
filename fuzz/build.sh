#!/usr/bin/env bash
# Builds the libFuzzer targets fuzz_model and fuzz_set into build-fuzz/ (or $ROTBEAM_FUZZ_BUILD_DIR)
# with clang: a separate CMake configuration with ROTBEAM_FUZZ=ON (tests and benchmarks off).
# Needs the packages of scripts/setup.sh (clang's libFuzzer runtime: libclang-rt-14-dev).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${ROTBEAM_FUZZ_BUILD_DIR:-$here/build-fuzz}
cc=${ROTBEAM_FUZZ_CC:-$(command -v clang-14 || command -v clang || true)}
if [ -z "$cc" ]; then
  echo "fuzz/build.sh: clang not found (scripts/setup.sh installs it)" >&2
  exit 1
fi
cmake -S "$here" -B "$build" -DCMAKE_C_COMPILER="$cc" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DROTBEAM_FUZZ=ON -DROTBEAM_BUILD_TESTS=OFF -DROTBEAM_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" --target fuzz_model fuzz_set -j"$(nproc)"
echo "$build/fuzz/fuzz_model"
echo "$build/fuzz/fuzz_set"
