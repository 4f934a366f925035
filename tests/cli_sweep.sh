#!/usr/bin/env bash
# Tests of `rotbeam sweep`: grid order, omega1 against `rotbeam modes`, independence of the
# thread count, failing cases, an unknown --vary key, --sample (Latin hypercube, Monte Carlo), the
# verdict of the paper's 0.3 rad/s gains; verdict and least damping against `rotbeam stability`,
# the simulation metrics (tip_max, peak_torque, settling_time, tip_max_window) against values
# computed here from `rotbeam simulate` runs of the same cases; settling times of a decay known
# in closed form; the progress bar and the summary line. (MPI: tests/cli_sweep_mpi.sh.)
# Usage: bash tests/cli_sweep.sh <path-to-rotbeam> <tests/data dir>
# Prints one line per failure and a closing "N passed, M failed"; exits 1 on any failure.
set -u

# shellcheck source-path=SCRIPTDIR source=lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
harness_start optional "$@"
run_timeout=120 # s, each run of the tool

# close A B: A and B agree to 1e-12 relative (as numbers).
close() {
    awk -v a="$1" -v b="$2" 'BEGIN { d = a - b; if (d < 0) d = -d; m = (a < 0 ? -a : a);
        exit !(a != "" && b != "" && d <= 1e-12 * m) }'
}

# ---- a 2x3 grid: 6 rows in grid order, omega1 as `modes` prints it --------------------------

GRID=(--set model.type=simplified --vary beam.length=1,1.1 --vary motion.speed=0.3,1,4.5)
run sweep "${GRID[@]}" --metrics omega1 -o "$tmp/grid.csv"
expect_rc "2x3 grid" 0
expect_eq "2x3 grid header" "$(head -n 1 "$tmp/grid.csv")" "case,beam.length,motion.speed,omega1_rad_s,error"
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
expect_eq "--sample header" "$(head -n 1 "$tmp/s42a.csv")" "case,beam.length,motion.speed,omega1_rad_s,error"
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


# ---- the rows equal individual runs of the same cases -----------------------------------------
# Four cases that differ in speed and MEF gain g3 (PPF + MEF, some beam damping, 8 elements, 2 s).
# verdict and least damping against `rotbeam stability` (its printed precision, zeta %.4g);
# tip_max, peak_torque, settling_time and tip_max_window against values computed here with awk
# from `rotbeam simulate -o` of the same --set list. One BLAS thread, as inside the sweep.

export OPENBLAS_NUM_THREADS=1
BASE=(--set model.type=simplified --set mesh.elements=8 --set ppf.enabled=true --set mef.enabled=true
      --set mef.g1=15 --set mef.g2=15 --set beam.damping_mass=0.5 --set beam.damping_stiffness=1e-4
      --set initial.tip_deflection=0.01 --set output.duration=2 --set output.step=0.01)
run sweep "${BASE[@]}" --vary motion.speed=0.5,2 --vary mef.g3=0,8 --settle-fraction 0.5 \
    --window 0.5:1.5 --metrics verdict,least_damping,tip_max,peak_torque,settling_time,tip_max_window \
    -o "$tmp/same.csv"
expect_rc "same cases: sweep" 0
expect_eq "same cases: header" "$(head -n 1 "$tmp/same.csv")" \
    "case,motion.speed,mef.g3,verdict,least_damping,tip_max_m,peak_torque_n_m,settling_time_s,tip_max_window_m,error"
expect_eq "same cases: rows" "$(tail -n +2 "$tmp/same.csv" | wc -l | tr -d ' ')" 4
# simulation metrics of a simulate CSV: tip_max peak_torque settling_time(F, |tip0|) window max
sim_metrics() { # FILE F REF A B
    awk -F, -v F="$2" -v ref="$3" -v A="$4" -v B="$5" '
        NR == 1 { next }
        { t = $1 + 0; v = $2 < 0 ? -$2 : $2 + 0; q = $7 < 0 ? -$7 : $7 + 0
          if (v > tip) tip = v; if (q > tq) tq = q
          if (t >= A - 1e-12 && t <= B + 1e-12 && v > w) w = v
          if (above) { settle = t; above = 0 }
          if (v > F * ref) above = 1
          if (NR == 2 && !above) settle = t }
        END { printf "%.17g %.17g %s %.17g\n", tip, tq, above ? "inf" : sprintf("%.17g", settle), w }' "$1"
}
verdicts=""
while IFS=, read -r n speed g3 verdict zeta tipmax torque settle win error; do
    [ "$n" = case ] && continue
    verdicts="$verdicts$verdict "
    expect_eq "case $n: no error" "$error" ""
    run stability "${BASE[@]}" --set "motion.speed=$speed" --set "mef.g3=$g3"
    ref_v=$(printf '%s\n' "$out" | sed -n 's/^verdict: //p')
    ref_z=$(printf '%s\n' "$out" | sed -n 's/^least damped: .*zeta = \([^,]*\),.*/\1/p')
    expect_eq "case $n: verdict against stability" "$verdict" "$ref_v"
    expect_eq "case $n: least damping against stability" "$(awk -v z="$zeta" 'BEGIN { printf "%.4g", z }')" "$ref_z"
    run simulate "${BASE[@]}" --set "motion.speed=$speed" --set "mef.g3=$g3" -o "$tmp/run$n.csv"
    expect_rc "case $n: simulate" 0
    read -r r_tip r_torque r_settle r_win <<<"$(sim_metrics "$tmp/run$n.csv" 0.5 0.01 0.5 1.5)"
    if close "$tipmax" "$r_tip"; then pass; else fail "case $n: tip_max $tipmax, simulate gives $r_tip"; fi
    if close "$torque" "$r_torque"; then pass; else fail "case $n: peak_torque $torque, simulate gives $r_torque"; fi
    if close "$win" "$r_win"; then pass; else fail "case $n: tip_max_window $win, simulate gives $r_win"; fi
    if [ "$settle" = inf ] && [ "$r_settle" = inf ] || close "$settle" "$r_settle"; then pass; else
        fail "case $n: settling_time $settle, simulate gives $r_settle"; fi
    # the window is a part of the run, and the run starts at the pluck
    if awk -v w="$win" -v m="$tipmax" 'BEGIN { exit !(w > 0 && w < m && m >= 0.01) }'; then pass; else
        fail "case $n: tip_max_window $win not inside (0, tip_max $tipmax)"; fi
done <"$tmp/same.csv"
# the cases differ (the run starts at the pluck, so tip_max is 0.01 in all of them)
for f in 5 7 8 9; do
    if [ "$(tail -n +2 "$tmp/same.csv" | cut -d, -f$f | sort -u | wc -l | tr -d ' ')" = 4 ]; then pass; else
        fail "same cases: column $f is not different in the four cases" "$(cat "$tmp/same.csv")"; fi
done

# ---- settling time of a known decay ------------------------------------------------------------
# Mass-proportional damping C = a M damps every mode of the beam at rest by exp(-a t / 2): the tip
# of a static pluck oscillates under the envelope 0.01 exp(-a t / 2) (the pluck is nearly all
# first mode). With a = 2 the envelope crosses F * 0.01 at ln(1/F); the last excursion above the
# threshold ends within half a first-mode period (2 pi / 5.2 s / 2 = 0.6 s) before that.
# A "first time below" (t of the first zero crossing, about 0.3 s) fails this.
DECAY=(--set model.type=simplified --set mesh.elements=8 --set motion.speed=0 --set beam.damping_mass=2
       --set initial.tip_deflection=0.01 --set output.duration=6)
for F in 0.05 0.2; do
    run sweep "${DECAY[@]}" --vary mesh.elements=8 --metrics settling_time,tip_max --settle-fraction "$F"
    expect_rc "decay F = $F" 0
    ts=$(printf '%s\n' "$out" | sed -n 2p | cut -d, -f3)
    if awk -v t="$ts" -v F="$F" 'BEGIN { e = log(1 / F); exit !(t + 0 > e - 0.65 && t + 0 <= e + 0.02) }'; then
        pass; else fail "decay F = $F: settling_time $ts, expected in (ln(1/F) - 0.65, ln(1/F)]"; fi
done
# the default fraction is 0.05
run sweep "${DECAY[@]}" --vary mesh.elements=8 --metrics settling_time
d1=$(printf '%s\n' "$out" | sed -n 2p | cut -d, -f3)
run sweep "${DECAY[@]}" --vary mesh.elements=8 --metrics settling_time --settle-fraction 0.05
expect_eq "default --settle-fraction" "$d1" "$(printf '%s\n' "$out" | sed -n 2p | cut -d, -f3)"
# not settled by the end: inf
run sweep "${DECAY[@]}" --set output.duration=1 --vary mesh.elements=8 --metrics settling_time
expect_eq "not settled: inf" "$(printf '%s\n' "$out" | sed -n 2p)" "1,8,inf,"
# no pluck: the threshold is F times the peak of the run (a spin-up excites the beam, which then
# decays); against the same rule applied here to the simulate output
SPIN=(--set model.type=simplified --set mesh.elements=8 --set motion.profile=spinup --set motion.speed=3
      --set motion.spinup_time=1 --set beam.damping_mass=2 --set output.duration=6)
run sweep "${SPIN[@]}" --vary mesh.elements=8 --metrics settling_time,tip_max --settle-fraction 0.1
expect_rc "spin-up settling" 0
ts=$(printf '%s\n' "$out" | sed -n 2p | cut -d, -f3)
peak=$(printf '%s\n' "$out" | sed -n 2p | cut -d, -f4)
run simulate "${SPIN[@]}" -o "$tmp/spin.csv"
read -r r_tip _ r_settle _ <<<"$(sim_metrics "$tmp/spin.csv" 0.1 "$peak" 0 1)"
if close "$peak" "$r_tip" && close "$ts" "$r_settle" && awk -v t="$ts" 'BEGIN { exit !(t > 1 && t < 6) }'; then
    pass; else fail "spin-up settling_time $ts (peak $peak), simulate gives $r_settle (peak $r_tip)"; fi

# ---- mistakes of the new metrics ---------------------------------------------------------------
run sweep --vary motion.speed=1 --metrics tip_max_window
expect_rc "tip_max_window without --window" 2
expect_err "tip_max_window without --window" "--window"
for bad in 1 2:1 1:1 -1:2 a:2 1:2:3 1:inf ""; do
    run sweep --vary motion.speed=1 --metrics tip_max_window --window "$bad"
    expect_rc "--window '$bad'" 2
    expect_err "--window '$bad'" "--window" "0 <= A < B"
done
run sweep --vary motion.speed=1 --metrics tip_max --window 0:1
expect_rc "--window without tip_max_window" 2
expect_err "--window without tip_max_window" "tip_max_window"
for bad in 0 1 -0.1 1.5 x nan; do
    run sweep --vary motion.speed=1 --metrics settling_time --settle-fraction "$bad"
    expect_rc "--settle-fraction $bad" 2
    expect_err "--settle-fraction $bad" "--settle-fraction" "0 < F < 1"
done
run sweep --vary motion.speed=1 --metrics tip_max --settle-fraction 0.1
expect_rc "--settle-fraction without settling_time" 2
expect_err "--settle-fraction without settling_time" "settling_time"
# B beyond output.duration of a case: that case's row gives the error, the other is computed
run sweep --set model.type=simplified --set mesh.elements=4 --set initial.tip_deflection=0.01 \
    --vary output.duration=2,0.5 --metrics tip_max_window,tip_max --window 0.2:1
expect_rc "window beyond a case's duration" 0
case $(printf '%s\n' "$out" | sed -n 2p) in 1,2,0.*,0.01,) pass ;; *) fail "window case 1: '$(printf '%s\n' "$out" | sed -n 2p)'" ;; esac
case $(printf '%s\n' "$out" | sed -n 3p) in 2,0.5,,,*--window*output.duration*) pass ;;
*) fail "window case 2: '$(printf '%s\n' "$out" | sed -n 3p)'" ;; esac
# a window between two output samples
run sweep --set model.type=simplified --set mesh.elements=4 --set initial.tip_deflection=0.01 \
    --set output.duration=1 --vary output.step=0.1 --metrics tip_max_window --window 0.31:0.39
case $(printf '%s\n' "$out" | sed -n 2p) in 1,0.1,,*"no output sample"*) pass ;;
*) fail "window without a sample: '$(printf '%s\n' "$out" | sed -n 2p)'" ;; esac
# the help's examples of the new metrics run
run sweep --set initial.tip_deflection=0.01 --vary motion.speed=1,3 --set mesh.elements=6 \
    --metrics tip_max_window --window 2:5 --set output.duration=5
expect_rc "help example: tip_max_window" 0
expect_eq "help example: no errors" "$(printf '%s\n' "$out" | tail -n +2 | cut -d, -f4 | tr -d '\n')" ""

# ---- the summary line; the progress bar on a terminal ---------------------------------------------
run sweep --vary beam.length=1,-1 --metrics omega1 --threads 2
expect_err "summary line" "rotbeam sweep: 2 cases (1 failed) in " "1 MPI rank x 2 threads" "cases/s"
if command -v script >/dev/null 2>&1; then
    # script(1) gives the tool a terminal; 400 stability cases at 30 elements take over 0.5 s
    run_tty "$bin sweep --set model.type=simplified --set mesh.elements=30 \
        --vary motion.speed=0:0.01:3.99 --metrics verdict --threads 1 -o $tmp/tty.csv"
    expect_rc "progress bar run" 0
    if grep -aq 'sweep \[#*\.*\] *[0-9]*%  [0-9]*/400 cases  [0-9.e+]*/s  .* elapsed  .* left' "$tmp/typescript"; then
        pass; else fail "no progress bar with cases, rate and time left on a terminal" \
        "$(tr '\r' '\n' <"$tmp/typescript" | head -n 5)"; fi
fi

finish
