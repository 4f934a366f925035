#!/usr/bin/env bash
# Tests of `rotbeam sweep`: grid order, omega1 against `rotbeam modes`, independence of the
# thread count, failing cases, an unknown --vary key, the verdict of the paper's 0.3 rad/s gains.
# Usage: bash tests/cli_sweep.sh <path-to-rotbeam> <tests/data dir>
# Prints one line per failure and a closing "N passed, M failed"; exits 1 on any failure.
set -u

bin=${1:?usage: cli_sweep.sh <rotbeam binary> <tests/data dir>}
data=${2:-}
if [ ! -x "$bin" ] || { [ -n "$data" ] && [ ! -d "$data" ]; }; then
    echo "cli_sweep.sh: '$bin' is not an executable or '$data' is not a directory"
    echo "0 passed, 1 failed"
    exit 1
fi

tmp=$(mktemp -d "${TMPDIR:-/tmp}/rotbeam-cli-sweep.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

passed=0
failed=0

# run ARGS...: runs the tool (stdin from /dev/null, at most 120 s); sets rc, out, err.
run() {
    timeout 120 "$bin" "$@" </dev/null >"$tmp/stdout" 2>"$tmp/stderr"
    rc=$?
    out=$(cat "$tmp/stdout")
    err=$(cat "$tmp/stderr")
}

pass() { passed=$((passed + 1)); }
fail() {
    failed=$((failed + 1))
    echo "FAIL: $1"
    if [ -n "${2:-}" ]; then echo "      $2"; fi
}
expect_rc() {
    if [ "$rc" -eq "$2" ]; then pass; else fail "$1: exit status $rc, expected $2" "stderr: $err"; fi
}
expect_eq() {
    if [ "$2" = "$3" ]; then pass; else fail "$1: got '$2', expected '$3'"; fi
}
expect_err() {
    local name=$1 t
    shift
    for t in "$@"; do
        if grep -qF -- "$t" "$tmp/stderr"; then pass; else fail "$name: stderr lacks '$t'" "stderr: $err"; fi
    done
}
# close A B: A and B agree to 1e-12 relative (as numbers).
close() {
    awk -v a="$1" -v b="$2" 'BEGIN { d = a - b; if (d < 0) d = -d; m = (a < 0 ? -a : a);
        exit !(a != "" && b != "" && d <= 1e-12 * m) }'
}

# ---- a 2x3 grid: 6 rows in grid order, omega1 as `modes` prints it --------------------------

GRID=(--set model.type=simplified --vary beam.length=1,1.1 --vary motion.speed=0.3,1,4.5)
run sweep "${GRID[@]}" --metrics omega1 -o "$tmp/grid.csv"
expect_rc "2x3 grid" 0
expect_eq "2x3 grid header" "$(head -n 1 "$tmp/grid.csv")" "case,beam.length,motion.speed,omega1,error"
expect_eq "2x3 grid rows" "$(tail -n +2 "$tmp/grid.csv" | wc -l | tr -d ' ')" 6
expect_eq "2x3 grid order" "$(tail -n +2 "$tmp/grid.csv" | cut -d, -f1-3 | tr '\n' ' ')" \
    "1,1,0.3 2,1,1 3,1,4.5 4,1.1,0.3 5,1.1,1 6,1.1,4.5 "
expect_eq "2x3 grid no errors" "$(tail -n +2 "$tmp/grid.csv" | cut -d, -f5 | tr -d '\n')" ""
while IFS=, read -r n length speed omega1 error; do
    [ "$n" = case ] && continue
    run modes --set model.type=simplified --set "beam.length=$length" --speeds "$speed" --count 1
    ref=$(printf '%s\n' "$out" | sed -n 2p | cut -d, -f3)
    if [ "$rc" -eq 0 ] && close "$omega1" "$ref"; then pass; else
        fail "case $n: omega1 $omega1, modes says '$ref'" "stderr: $err"
    fi
done <"$tmp/grid.csv"

# ---- the thread count does not change the CSV ------------------------------------------------

BIG=(--set model.type=simplified --set initial.tip_deflection=0.01 --set output.duration=1
     --vary mesh.elements=4,6 --vary motion.speed=0:0.5:2 --vary beam.length=1,-1
     --metrics omega1,omega2,verdict,least_damping,tip_max,tip_max_late,peak_torque)
run sweep "${BIG[@]}" --threads 1 -o "$tmp/t1.csv"
expect_rc "--threads 1" 0
run sweep "${BIG[@]}" --threads 2 -o "$tmp/t2.csv"
expect_rc "--threads 2" 0
if cmp -s "$tmp/t1.csv" "$tmp/t2.csv"; then pass; else fail "--threads 1 and 2 differ"; fi
expect_eq "threads rows" "$(tail -n +2 "$tmp/t1.csv" | wc -l | tr -d ' ')" 20
run sweep "${BIG[@]}" --threads 2
expect_rc "stdout" 0
if [ "$out" = "$(cat "$tmp/t1.csv")" ]; then pass; else fail "stdout differs from -o"; fi

# ---- a failing case is a row, not the end of the study -----------------------------------------

run sweep --vary beam.length=1,-1 --metrics omega1
expect_rc "failing case" 0
row=$(printf '%s\n' "$out" | sed -n 3p)
case $row in
2,-1,,*beam.length*) pass ;;
*) fail "failing case row: '$row'" ;;
esac
row=$(printf '%s\n' "$out" | sed -n 2p)
case $row in
1,1,[0-9]*,) pass ;;
*) fail "good case row: '$row'" ;;
esac

# ---- mistakes ------------------------------------------------------------------------------

run sweep --vary mef.gX=1,2 --metrics omega1
expect_rc "unknown --vary key" 1
expect_err "unknown --vary key" "mef.gX"
expect_eq "unknown --vary key: no rows" "$out" ""
run sweep --vary nosection.key=1 --metrics omega1
expect_rc "unknown --vary section" 1
expect_err "unknown --vary section" "nosection"
run sweep --vary motion.speed=1,x --metrics omega1
expect_rc "bad --vary number" 2
run sweep --vary motion.speed --metrics omega1
expect_rc "--vary without list" 2
run sweep --vary motion.speed=1 --metrics omega0
expect_rc "bad metric" 2
run sweep --vary motion.speed=1 --metrics omega21
expect_rc "omega21" 2
run sweep --vary motion.speed=1
expect_rc "no --metrics" 2
run sweep --metrics omega1
expect_rc "no --vary" 2
run sweep --vary motion.speed=1 --metrics omega1 --threads 0
expect_rc "--threads 0" 2
run sweep --vary motion.speed=1 --vary motion.speed=2 --metrics omega1
expect_rc "a key varied twice" 2
run sweep --vary motion.speed=1 --metrics omega1 --bogus
expect_rc "unknown option" 2
run sweep "$tmp/missing.ini" --vary motion.speed=1 --metrics omega1
expect_rc "missing model file" 1
run sweep --vary motion.speed=1 --metrics omega1 -o "$tmp/no/such/dir/x.csv"
expect_rc "bad output path" 1
run sweep --help
expect_rc "--help" 0

# ---- words and a model file ----------------------------------------------------------------

run sweep "$data/table1.ini" --vary model.type=simplified,full --vary ppf.enabled=true,false --metrics verdict
expect_rc "words" 0
expect_eq "words column" "$(printf '%s\n' "$out" | tail -n +2 | cut -d, -f2,3 | tr '\n' ' ')" \
    "simplified,true simplified,false full,true full,false "

# ---- the paper's 0.3 rad/s gains: g3 = 10 is not unstable, g3 = 30 is -------------------------

run sweep --set model.type=simplified --set motion.speed=0.3 --set ppf.enabled=true \
    --set mef.enabled=true --set mef.g1=90 --set mef.g2=30 --vary mef.g3=10,30 --metrics verdict
expect_rc "paper verdict" 0
v1=$(printf '%s\n' "$out" | sed -n 2p | cut -d, -f3)
v2=$(printf '%s\n' "$out" | sed -n 3p | cut -d, -f3)
case $v1 in stable | marginal) pass ;; *) fail "g3 = 10: verdict '$v1'" ;; esac
expect_eq "g3 = 30 verdict" "$v2" unstable

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
