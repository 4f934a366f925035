#!/usr/bin/env bash
# Sets everything up (Debian packages when missing, then a -Werror build) and runs the whole
# test suite through ctest. This is the README's second quick-start command and what CI runs.
#
# Two passes:
#   1. the normal -Werror Release build in build/ (ROTBEAM_BUILD_DIR) and its ctest suite,
#      which includes tests/valgrind_cli.sh (memcheck runs of the CLI);
#   2. a Debug -Werror build with AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/
#      (ROTBEAM_ASAN_BUILD_DIR; default: the first build directory with "-asan" appended) and
#      the same ctest suite there, leaks checked by LeakSanitizer with tests/lsan.supp
#      (third-party libraries only). ROTBEAM_SKIP_ASAN=1 skips this pass.
# Exits non-zero when either pass fails (after both have run) and says which one failed; the
# last line is ctest's own summary line ("N% tests passed, M tests failed out of K") of the
# failed pass, or of the last pass run when both passed.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$here/scripts/setup.sh"
build=${ROTBEAM_BUILD_DIR:-$here/build}
asan_build=${ROTBEAM_ASAN_BUILD_DIR:-$build-asan}
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1}
jobs=$(nproc)
logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT
# summary LOG: ctest's summary line in LOG (empty when ctest did not get that far).
summary() { grep -E '^[0-9]+% tests passed, [0-9]+ tests? failed out of [0-9]+' "$1" | tail -n 1 || true; }

normal=0
: >"$logs/normal"
ctest --test-dir "$build" --output-on-failure -j"$jobs" </dev/null | tee "$logs/normal" || normal=$?

asan=0
: >"$logs/asan"
if [ "${ROTBEAM_SKIP_ASAN:-0}" != 1 ]; then
  echo
  echo "rotbeam test: second pass, AddressSanitizer + UndefinedBehaviorSanitizer build in $asan_build"
  san="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
  {
    cmake -S "$here" -B "$asan_build" -DCMAKE_BUILD_TYPE=Debug -DROTBEAM_WERROR=ON \
          -DROTBEAM_BUILD_BENCH=OFF -DCMAKE_C_FLAGS="$san" \
          -DCMAKE_EXE_LINKER_FLAGS="$san" -DCMAKE_SHARED_LINKER_FLAGS="$san" >/dev/null &&
    cmake --build "$asan_build" -j"$jobs"
  } || asan=$?
  if [ "$asan" -eq 0 ]; then
    export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
    export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    export LSAN_OPTIONS=suppressions=$here/tests/lsan.supp:print_suppressions=0
    # cli_install compiles a program against the installed librotbeam.a with plain `cc`, which
    # cannot link the instrumented archive; it is covered by the first pass.
    # valgrind_cli is not registered in a sanitizer build (tests/CMakeLists.txt).
    ctest --test-dir "$asan_build" --output-on-failure -j"$jobs" -E '^cli_install$' </dev/null |
      tee "$logs/asan" || asan=$?
  fi
fi

echo
status=0
last=$(summary "$logs/normal")
echo "rotbeam test: first pass (normal -Werror build, $build): ${last:-no ctest summary}"
if [ "$normal" -ne 0 ]; then
  echo "rotbeam test: FAILED: first pass (normal -Werror build), status $normal"
  status=1
fi
if [ "${ROTBEAM_SKIP_ASAN:-0}" = 1 ]; then
  echo "rotbeam test: second pass (ASan + UBSan) skipped: ROTBEAM_SKIP_ASAN=1"
else
  s2=$(summary "$logs/asan")
  echo "rotbeam test: second pass (ASan + UBSan build, $asan_build): ${s2:-no ctest summary (build failed?)}"
  if [ "$asan" -ne 0 ]; then
    echo "rotbeam test: FAILED: second pass (ASan + UBSan build), status $asan"
    status=1
  fi
  # last line: the failed pass's ctest summary (the first's when both failed), else the second's
  if [ "$normal" -eq 0 ]; then last=$s2; fi
fi
if [ -n "$last" ]; then echo "$last"; fi
exit "$status"
