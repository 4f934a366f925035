#!/usr/bin/env bash
# Fuzz smoke test: builds the libFuzzer targets (fuzz/build.sh) and runs each for a bounded time
# from a copy of its seed corpus; fails on any crash, hang, leak, out-of-memory or sanitizer
# report. Skips (exit 0) when clang or its libFuzzer runtime (libclang-rt-14-dev) is missing.
# Usage: tests/fuzz_smoke.sh [seconds per target, default 30]
# Environment: ROTBEAM_FUZZ_BUILD_DIR (default build-fuzz/), ROTBEAM_FUZZ_SECONDS.
set -uo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source-path=SCRIPTDIR source=lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh" # pass, fail, finish (not harness_start: no rotbeam binary here)
seconds=${1:-${ROTBEAM_FUZZ_SECONDS:-30}}
build=${ROTBEAM_FUZZ_BUILD_DIR:-$here/build-fuzz}

cc=$(command -v clang-14 || command -v clang || true)
if [ -z "$cc" ]; then
  echo "fuzz_smoke: SKIP (clang not installed; scripts/setup.sh installs it)"
  exit 0
fi
# The libFuzzer runtime: does a trivial fuzzer link?
probe=$(mktemp -d "${TMPDIR:-/tmp}/rotbeam-fuzz-probe.XXXXXX")
printf '#include <stddef.h>\n#include <stdint.h>\nint LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { (void)d; (void)n; return 0; }\n' \
  >"$probe/p.c"
if ! "$cc" -fsanitize=fuzzer,address,undefined "$probe/p.c" -o "$probe/p" 2>/dev/null; then
  rm -rf "$probe"
  echo "fuzz_smoke: SKIP (clang's libFuzzer runtime is missing: apt-get install libclang-rt-14-dev)"
  exit 0
fi
rm -rf "$probe"

if ! ROTBEAM_FUZZ_BUILD_DIR="$build" ROTBEAM_FUZZ_CC="$cc" bash "$here/fuzz/build.sh" >/dev/null; then
  fail "fuzz_smoke: the fuzzers do not build (fuzz/build.sh)"
  finish # "0 passed, 1 failed", exit 1
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/rotbeam-fuzz-smoke.XXXXXX")
trap 'rm -rf "$work"' EXIT
for target in model set; do
  bin=$build/fuzz/fuzz_$target
  mkdir -p "$work/$target/corpus" "$work/$target/artifacts"
  cp "$here/fuzz/corpus/$target/"* "$work/$target/corpus/"
  log=$work/$target/log
  # stdin from /dev/null, cwd in the work dir: relative torque_file paths of fuzz_set stay there
  (cd "$work/$target" && "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -dict="$here/fuzz/rotbeam.dict" -artifact_prefix="$work/$target/artifacts/" \
      -print_final_stats=1 corpus </dev/null >"$log" 2>&1)
  rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  artifacts=$(ls "$work/$target/artifacts" | wc -l)
  if [ "$rc" -eq 0 ] && [ "$artifacts" -eq 0 ] &&
     ! grep -qE 'ERROR: (AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|libFuzzer)|runtime error:|SUMMARY: ' "$log"; then
    echo "fuzz_$target: PASS ${execs:-?} executions (${rate:-?} exec/s) in ${seconds} s, cov: ${cov:-?} ft: ${ft:-?}"
    pass
  else
    fail "fuzz_$target: exit $rc after ${execs:-?} executions, cov: ${cov:-?} ft: ${ft:-?}"
    grep -E 'ERROR:|runtime error:|SUMMARY:|fuzz invariant|Test unit written' "$log" | head -20 | sed 's/^/  /'
    for a in "$work/$target/artifacts/"*; do
      [ -e "$a" ] || continue
      mkdir -p "$build/artifacts"
      cp "$a" "$build/artifacts/fuzz_${target}-$(basename "$a")"
      echo "  reproducer kept: $build/artifacts/fuzz_${target}-$(basename "$a")  (run: $bin FILE)"
    done
  fi
done
finish
