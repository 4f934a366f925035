#!/usr/bin/env bash
# Valgrind memcheck runs of representative `rotbeam` commands: modal sweeps (clamped and free
# hub, full model), simulations (Kane spin-up; PPF + MEF, ideal and digital), the stability
# analysis and a Campbell plot through PLplot's cairo driver. Each run must be clean: no invalid
# reads or writes, no uses of uninitialised values, no definite or indirect leaks (leaks inside
# PLplot's font and driver libraries are suppressed by cli/valgrind-plplot.supp).
# Usage: bash tests/valgrind_cli.sh <path-to-rotbeam> <tests/data dir>
# Prints one line per failure and a closing "N passed, M failed"; exits 1 on any failure.
# Without valgrind installed it prints a note and "0 passed, 0 failed" and exits 0.
set -u

# shellcheck source-path=SCRIPTDIR source=lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
harness_start required "$@"
root=$(cd "$data/../.." && pwd)
examples=$root/examples
supp=$root/cli/valgrind-plplot.supp
if ! command -v valgrind >/dev/null 2>&1; then
    echo "valgrind_cli.sh: valgrind is not installed; skipped (scripts/setup.sh installs it)"
    finish # "0 passed, 0 failed", exit 0
fi

# One BLAS thread (as in scripts/test.sh): valgrind serialises threads anyway.
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1}
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}

n=0

# vg NAME EXPECTED_RC ARGS...: runs the tool under memcheck (at most 600 s); passes when the
# tool exits with EXPECTED_RC and memcheck reports no error. The log is shown on failure.
vg() {
    local name=$1 want=$2 rc log
    shift 2
    n=$((n + 1))
    log=$tmp/vg$n.log
    timeout 600 valgrind --quiet --tool=memcheck --leak-check=full \
        --show-leak-kinds=definite,indirect --errors-for-leak-kinds=definite,indirect \
        --error-exitcode=99 --track-origins=yes --num-callers=30 \
        --suppressions="$supp" --log-file="$log" \
        "$bin" "$@" </dev/null >"$tmp/stdout" 2>"$tmp/stderr"
    rc=$?
    if [ "$rc" -eq 99 ]; then
        fail "$name: memcheck errors (rotbeam $*)"
        sed 's/^/      /' "$log"
    elif [ "$rc" -ne "$want" ]; then
        fail "$name: exit status $rc, expected $want (rotbeam $*)"
        sed 's/^/      /' "$tmp/stderr" "$log" | tail -n 40
    else
        pass
    fi
}

vg "modes, free hub, speed sweep" 0 modes --speeds 0:0.5:4.5 --hub free -o "$tmp/modes_free.csv"
vg "modes, full model" 0 modes --model full --count 4 --set mesh.elements=6 -o "$tmp/modes_full.csv"
vg "simulate, Kane spin-up" 0 simulate "$examples/kane_spinup.ini" --set mesh.elements=6 \
    --set output.duration=2 -o "$tmp/kane.csv"
vg "simulate, PPF + MEF" 0 simulate "$examples/paper_case2_4.5.ini" --set output.duration=1 \
    --set mesh.elements=6 -o "$tmp/case2.csv"
vg "simulate, PPF + MEF, digital" 0 simulate "$examples/paper_case2_4.5.ini" --set output.duration=1 \
    --set mesh.elements=6 --set control.sample_time=0.01 -o "$tmp/case2_digital.csv"
vg "stability, PPF + MEF" 0 stability "$examples/paper_case2_4.5.ini"
vg "modes, Campbell plot" 0 modes --speeds 0:1:4 --count 3 --set mesh.elements=6 \
    --plot "$tmp/campbell.png" -o "$tmp/campbell.csv"

finish
