#!/usr/bin/env bash
# Tests of `rotbeam sweep`: grid order, omega1 against `rotbeam modes`, independence of the
# thread count, failing cases, an unknown --vary key, --sample (Latin hypercube, Monte Carlo), the
# verdict of the paper's 0.3 rad/s gains.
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

# ---- --sample: Latin hypercube and Monte Carlo draws -------------------------------------------

# column N of the data rows of a CSV file
col() { tail -n +2 "$1" | cut -d, -f"$2"; }

SAMPLE=(--set model.type=simplified --vary 'beam.length=uniform(1,2)' --vary 'motion.speed=normal(1,0.2)'
        --metrics omega1)
run sweep --sample 20 --seed 42 "${SAMPLE[@]}" -o "$tmp/s42a.csv"
expect_rc "--sample seed 42" 0
expect_eq "--sample header" "$(head -n 1 "$tmp/s42a.csv")" "case,beam.length,motion.speed,omega1,error"
expect_eq "--sample rows" "$(tail -n +2 "$tmp/s42a.csv" | wc -l | tr -d ' ')" 20
expect_eq "--sample no errors" "$(col "$tmp/s42a.csv" 5 | tr -d '\n')" ""
run sweep --sample 20 --seed 42 "${SAMPLE[@]}" -o "$tmp/s42b.csv"
if cmp -s "$tmp/s42a.csv" "$tmp/s42b.csv"; then pass; else fail "--sample: same seed, different CSV"; fi
run sweep --sample 20 --seed 43 "${SAMPLE[@]}" -o "$tmp/s43.csv"
expect_rc "--sample seed 43" 0
if [ "$(col "$tmp/s42a.csv" 2-3)" != "$(col "$tmp/s43.csv" 2-3)" ]; then pass; else
    fail "--sample: seeds 42 and 43 give the same values"; fi
run sweep --sample 20 "${SAMPLE[@]}" -o "$tmp/s1.csv"
run sweep --sample 20 --seed 1 "${SAMPLE[@]}" -o "$tmp/s1b.csv"
if cmp -s "$tmp/s1.csv" "$tmp/s1b.csv"; then pass; else fail "--sample: the default seed is not 1"; fi
run sweep --sample 50 --seed 9 --design mc "${SAMPLE[@]}" --threads 1 -o "$tmp/st1.csv"
expect_rc "--sample --threads 1" 0
run sweep --sample 50 --seed 9 --design mc "${SAMPLE[@]}" --threads 2 -o "$tmp/st2.csv"
if cmp -s "$tmp/st1.csv" "$tmp/st2.csv"; then pass; else fail "--sample: --threads 1 and 2 differ"; fi
run sweep --sample 50 --seed 9 "${SAMPLE[@]}" --threads 1 -o "$tmp/sl1.csv"
run sweep --sample 50 --seed 9 "${SAMPLE[@]}" --threads 2 -o "$tmp/sl2.csv"
if cmp -s "$tmp/sl1.csv" "$tmp/sl2.csv"; then pass; else fail "--sample lhs: --threads 1 and 2 differ"; fi

# lhs: exactly one of 10 values in each [1 + k/10, 1 + (k+1)/10)
run sweep --sample 10 --seed 5 --design lhs --vary 'beam.length=uniform(1,2)' --metrics omega1 \
    -o "$tmp/lhs.csv"
expect_rc "lhs 10" 0
strata=$(col "$tmp/lhs.csv" 2 | awk '{ for (k = 0; k < 10; k++)
        if ($1 + 0 >= 1 + k / 10 && $1 + 0 < 1 + (k + 1) / 10) n[k]++ }
    END { for (k = 0; k < 10; k++) printf "%d", n[k] + 0 }')
expect_eq "lhs one value per stratum" "$strata" 1111111111
# the strata are permuted: the values are not in increasing order (for this seed)
if [ "$(col "$tmp/lhs.csv" 2)" != "$(col "$tmp/lhs.csv" 2 | sort -g)" ]; then pass; else
    fail "lhs: the strata are not permuted"; fi

# mc: values in [1, 2), not stratified
run sweep --sample 200 --seed 5 --design mc --vary 'beam.length=uniform(1,2)' --metrics omega1 \
    -o "$tmp/mc.csv"
expect_rc "mc 200" 0
expect_eq "mc rows" "$(col "$tmp/mc.csv" 2 | awk '$1 + 0 >= 1 && $1 + 0 < 2' | wc -l | tr -d ' ')" 200

# normal: sample mean and standard deviation near mu and sigma (lhs and mc)
for design in lhs mc; do
    run sweep --sample 2000 --seed 11 --design "$design" --set model.type=simplified \
        --vary 'motion.speed=normal(1,0.5)' --metrics omega1 -o "$tmp/normal.csv"
    expect_rc "normal $design" 0
    stats=$(col "$tmp/normal.csv" 2 | awk '{ s += $1; q += $1 * $1; n++ }
        END { m = s / n; sd = sqrt((q - n * m * m) / (n - 1)); printf "%d %.6f %.6f", n, m, sd }')
    read -r n mean sd <<<"$stats"
    if [ "$n" = 2000 ] && awk -v m="$mean" -v s="$sd" \
        'BEGIN { d = m - 1; if (d < 0) d = -d; r = s / 0.5 - 1; if (r < 0) r = -r;
                 exit !(d < 0.05 && r < 0.1) }'; then pass; else
        fail "normal $design: n $n, mean $mean, sd $sd (expected about 1 and 0.5)"; fi
done

# mistakes
for bad in 'beam.length=uniform(2,1)' 'beam.length=uniform(1,1)' 'beam.length=normal(1,0)' \
    'beam.length=normal(1,-0.1)' 'beam.length=gamma(1,2)' 'beam.length=uniform(1)' \
    'beam.length=uniform(1,2,3)' 'beam.length=uniform(1,inf)' 'beam.length=normal(x,1)' \
    'beam.length=uniform(1,2' 'beam.length=1,2' 'mesh.elements=normal(6,1)' \
    'model.type=uniform(0,1)'; do
    run sweep --sample 5 --vary "$bad" --metrics omega1
    expect_rc "--sample --vary $bad" 2
    expect_err "--sample --vary $bad" "--vary" "$bad"
    expect_eq "--sample --vary $bad: no rows" "$out" ""
done
run sweep --vary 'beam.length=uniform(1,2)' --metrics omega1
expect_rc "distribution without --sample" 2
expect_err "distribution without --sample" "--sample"
for bad in 0 10000001 -3 1.5 x; do
    run sweep --sample "$bad" --vary 'beam.length=uniform(1,2)' --metrics omega1
    expect_rc "--sample $bad" 2
    expect_err "--sample $bad" "--sample"
done
run sweep --sample 3 --seed -1 --vary 'beam.length=uniform(1,2)' --metrics omega1
expect_rc "--seed -1" 2
expect_err "--seed -1" "--seed"
run sweep --sample 3 --seed 18446744073709551616 --vary 'beam.length=uniform(1,2)' --metrics omega1
expect_rc "--seed 2^64" 2
run sweep --sample 3 --seed 18446744073709551615 --vary 'beam.length=uniform(1,2)' --metrics omega1
expect_rc "--seed 2^64-1" 0
run sweep --sample 3 --design grid --vary 'beam.length=uniform(1,2)' --metrics omega1
expect_rc "--design grid" 2
expect_err "--design grid" "--design"
run sweep --seed 3 --vary beam.length=1 --metrics omega1
expect_rc "--seed without --sample" 2
run sweep --design mc --vary beam.length=1 --metrics omega1
expect_rc "--design without --sample" 2
run sweep --sample 3 --vary 'nosection.key=uniform(1,2)' --metrics omega1
expect_rc "--sample unknown key" 1
expect_err "--sample unknown key" "nosection"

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
