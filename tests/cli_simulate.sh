#!/usr/bin/env bash
# Tests of `rotbeam simulate`: command-line errors, the CSV (columns, rows, streaming to stdout),
# model errors, atomic output files, a run stopped by the integrator (exit 4 and FILE.partial),
# plots. No expected numbers from the tool's own output: only the row count, the columns, and
# physically necessary facts (a prescribed constant speed is the hub speed; the Kane beam lags
# behind while spinning up). Numerical accuracy is tested against references elsewhere.
# Usage: bash tests/cli_simulate.sh <path-to-rotbeam> <tests/data dir>
# Prints one line per failure and a closing "N passed, M failed"; exits 1 on any failure.
set -u

# shellcheck source-path=SCRIPTDIR source=lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
harness_start required "$@"
run_timeout=120 # s, each run of the tool
HEADER=t_s,tip_deflection_m,tip_axial_m,hub_angle_rad,hub_speed_rad_s,hub_acceleration_rad_s2,hub_torque_n_m,root_shear_n
HEADER=$HEADER,root_moment_n_m,energy_j,angular_momentum_kg_m2_s,ppf_moment_n_m,filter_state_rad,mef_torque_n_m
HEADER=$HEADER,root_torque_n_m
# A short, cheap run: 0, 0.1, ..., 0.5 s on 4 elements (6 rows).
SHORT=(--set output.duration=0.5 --set output.step=0.1 --set mesh.elements=4)

# ---- helpers (and tests/lib.sh) ---------------------------------------------------------------

header_of() { head -n 1 "$1" 2>/dev/null; }
# no_file NAME PATH: neither PATH, nor PATH.partial, nor a temporary PATH.tmp.* exists.
no_file() {
    expect_absent "$1" "$2"
    expect_absent "$1" "$2.partial"
    no_temp "$1" "$2"
}

# have_key SECTION.KEY: `rotbeam keys` lists it.
run keys
keys_out=$out
have_key() { grep -q "^$1 " <<<"$keys_out"; }

# ---- help and dispatch ------------------------------------------------------------------------
run help
if grep -q "simulate" <<<"$out"; then pass; else fail "help: no simulate in the command list"; fi
run simulate --help
expect_rc "simulate --help" 0
for t in "--plot" "--set" "--quiet" ".partial" "output.duration" "motion.profile" "4" \
    "ppf_moment" "filter_state" "mef_torque" "unstable"; do
    if grep -qF -- "$t" <<<"$out"; then pass; else fail "simulate --help: no '$t'"; fi
done
run help simulate
expect_rc "help simulate" 0
for k in model.type motion.profile motion.speed output.duration output.step solver.rtol; do
    if have_key "$k"; then pass; else fail "rotbeam keys: no $k"; fi
done

# ---- usage errors: exit 2 ---------------------------------------------------------------------
usage_error "unknown option" "--bogus" simulate --bogus
usage_error "two model files" "b.ini" simulate a.ini b.ini
usage_error "-o without value" "-o" simulate -o
usage_error "--set without =" "--set" simulate --set output.duration
usage_error "--set without section" "'duration=2'" simulate --set duration=2
usage_error "--plot .gif" "--plot" simulate --plot "$tmp/x.gif"
no_file "--plot .gif" "$tmp/x.gif"
usage_error "-o and --plot the same file" "same file" simulate -o "$tmp/x.png" --plot "$tmp/x.png"

# ---- the CSV on stdout --------------------------------------------------------------------------
run simulate "${SHORT[@]}" --quiet
expect_rc "short run" 0
expect_eq "short run: header" "$(header_of "$tmp/stdout")" "$HEADER"
expect_eq "short run: rows (0.5 s / 0.1 s + 1)" "$(rows_in "$tmp/stdout")" 6
expect_eq "short run: --quiet stderr" "$err" ""
expect_awk "short run: not 15 numeric fields per row" "$tmp/stdout" \
    'NR > 1 { if (NF != 15) bad = 1; for (i = 1; i <= NF; i++) if ($i !~ /^-?[0-9.]+(e[-+]?[0-9]+)?$/) bad = 1 }'
expect_awk "short run: times are not 0, 0.1, ..., 0.5" "$tmp/stdout" \
    'NR > 1 { d = $1 - (NR - 2) * 0.1; if (d * d > 1e-20) bad = 1 }'
# No controller: the control columns are 0, and no stability warning.
expect_awk "short run: ppf_moment, filter_state, mef_torque not 0 without control" "$tmp/stdout" \
    'NR > 1 && ($12 != 0 || $13 != 0 || $14 != 0) { bad = 1 }'
run simulate "${SHORT[@]}"
if grep -q "warning" "$tmp/stderr"; then fail "no control: a warning on stderr" "stderr: $err"; else pass; fi
# PPF on a plucked beam: the filter is driven by the sensor, so its output leaves 0; MEF is off.
run simulate "${SHORT[@]}" --set ppf.enabled=true --set initial.tip_deflection=0.01 \
    --set motion.speed=0 -q
expect_rc "PPF run" 0
expect_awk "PPF run: filter_state stays 0" "$tmp/stdout" 'NR > 2 && $13 != 0 { moved = 1 } END { if (!moved) bad = 1 }'
expect_awk "PPF run: mef_torque not 0 without MEF" "$tmp/stdout" 'NR > 1 && $14 != 0 { bad = 1 }'
run simulate "${SHORT[@]}" --set output.duration=0.55
expect_rc "duration not a multiple of the step" 0
expect_eq "duration not a multiple of the step: rows (0 .. 0.5, then 0.55)" "$(rows_in "$tmp/stdout")" 7
expect_eq "duration not a multiple of the step: last t" "$(tail -n 1 "$tmp/stdout" | cut -d, -f1)" 0.55
# The summary goes to stderr, never into the CSV.
expect_err "summary" "rotbeam simulate: " "simulated" "steps" "Jacobian"
if grep -q "rotbeam" "$tmp/stdout"; then fail "summary in the CSV"; else pass; fi
run simulate -o - "${SHORT[@]}" -q
expect_rc "-o -" 0
expect_eq "-o -: CSV on stdout" "$(header_of "$tmp/stdout")" "$HEADER"

# A prescribed constant speed is the hub speed of every row; tip_axial is 0 without the axial
# field.
for type in simplified linear; do
    run simulate "${SHORT[@]}" --set model.type=$type --set motion.profile=constant \
        --set motion.speed=2.5 -q
    expect_rc "model.type=$type" 0
    expect_awk "model.type=$type: hub_speed != 2.5" "$tmp/stdout" 'NR > 1 && $5 != 2.5 { bad = 1 }'
    expect_awk "model.type=$type: tip_axial != 0" "$tmp/stdout" 'NR > 1 && $3 != 0 { bad = 1 }'
done
run simulate "${SHORT[@]}" --set model.type=full --set motion.speed=2.5 -q
expect_rc "model.type=full" 0
expect_awk "model.type=full: hub_speed != 2.5" "$tmp/stdout" 'NR > 1 && $5 != 2.5 { bad = 1 }'
# at a constant prescribed speed the hub does not accelerate: the torque it needs is the torque
# on the beam (root_torque = hub_torque - I_h alpha''; its accuracy: tests/test_root_reactions.c)
expect_awk "model.type=full, constant speed: root_torque_n_m != hub_torque_n_m" "$tmp/stdout" \
    'NR > 1 && $15 != $7 { bad = 1 }'

# The Kane beam spun up to 6 rad/s lags behind the rotation: the tip deflection becomes negative
# (and the prescribed speed rises from 0 without passing 6).
if [ -f "$data/kane.ini" ]; then
    run simulate "$data/kane.ini" --set motion.profile=spinup --set motion.speed=6 \
        --set motion.spinup_time=15 --set output.duration=5 --set output.step=0.1 \
        --set mesh.elements=6 -q
    expect_rc "kane spin-up" 0
    expect_eq "kane spin-up: rows" "$(rows_in "$tmp/stdout")" 51
    expect_awk "kane spin-up: the tip deflection never becomes negative" "$tmp/stdout" \
        'NR > 1 && $2 < 0 { neg = 1 } END { if (!neg) bad = 1 }'
    expect_awk "kane spin-up: hub speed not rising from 0 to at most 6" "$tmp/stdout" \
        'NR == 2 && $5 != 0 { bad = 1 } NR > 2 && ($5 < prev || $5 > 6) { bad = 1 } NR > 1 { prev = $5 }'
else
    fail "kane.ini missing in '$data'"
fi

# ---- -o FILE ------------------------------------------------------------------------------------
csv="$tmp/out dir/sim.csv" # a blank in the path on purpose
mkdir -p "$tmp/out dir"
run simulate "${SHORT[@]}" -o "$csv"
expect_rc "-o" 0
expect_eq "-o: stdout" "$out" ""
expect_eq "-o: header" "$(header_of "$csv")" "$HEADER"
expect_eq "-o: rows" "$(rows_in "$csv")" 6
no_temp "-o" "$csv"
if [ ! -e "$csv.partial" ]; then pass; else fail "-o: '$csv.partial' after a complete run"; fi

# ---- failures: exit 1, the key named, nothing written, an existing file left alone -------------
run simulate "${SHORT[@]}" --set solver.rtoll=1e-6 -o "$tmp/bad.csv"
expect_rc "unknown key solver.rtoll" 1
expect_err "unknown key solver.rtoll" "rotbeam: " "solver.rtoll"
no_file "unknown key solver.rtoll" "$tmp/bad.csv"
expect_eq "unknown key solver.rtoll: stdout" "$out" ""
run simulate "${SHORT[@]}" --set output.step=-1 -o "$tmp/bad.csv"
expect_rc "output.step=-1" 1
expect_err "output.step=-1" "output.step"
no_file "output.step=-1" "$tmp/bad.csv"
run simulate "$tmp/nonexistent.ini" -o "$tmp/bad.csv"
expect_rc "missing model file" 1
expect_err "missing model file" "nonexistent.ini"
no_file "missing model file" "$tmp/bad.csv"
echo "old contents" >"$tmp/keep.csv"
run simulate "${SHORT[@]}" --set beam.length=-1 -o "$tmp/keep.csv"
expect_rc "failed run over an existing file" 1
expect_eq "failed run over an existing file: contents" "$(cat "$tmp/keep.csv")" "old contents"
no_temp "failed run over an existing file" "$tmp/keep.csv"
run simulate "${SHORT[@]}" -o "$tmp/no such dir/x.csv"
expect_rc "-o into a missing directory" 1
expect_err "-o into a missing directory" "no such dir/x.csv"

# ---- the integrator stops: exit 4, the rows so far kept in FILE.partial ------------------------
if have_key solver.max_steps; then
    STOP=("${SHORT[@]}" --set solver.max_steps=3)
    part="$tmp/stop.csv"
    echo "old contents" >"$part"
    run simulate "${STOP[@]}" -o "$part" --quiet
    expect_rc "solver.max_steps=3" 4
    expect_eq "solver.max_steps=3: partial header" "$(header_of "$part.partial")" "$HEADER"
    if [ "$(rows_in "$part.partial")" -ge 1 ]; then pass; else fail "solver.max_steps=3: no row in $part.partial"; fi
    expect_eq "solver.max_steps=3: existing file left alone" "$(cat "$part")" "old contents"
    no_temp "solver.max_steps=3" "$part"
    expect_err "solver.max_steps=3" "rotbeam: simulation stopped at t = " "partial results in $part.partial"
    expect_eq "solver.max_steps=3: one line on stderr with --quiet" "$(grep -c . "$tmp/stderr")" 1
    expect_eq "solver.max_steps=3: stdout" "$out" ""

    rm -f "$part" "$part.partial"
    run simulate "${STOP[@]}" -o "$part"
    expect_rc "solver.max_steps=3, new file" 4
    if [ ! -e "$part" ]; then pass; else fail "solver.max_steps=3: '$part' exists"; fi
    if [ -s "$part.partial" ]; then pass; else fail "solver.max_steps=3: no '$part.partial'"; fi
    expect_err "solver.max_steps=3 with summary" "rotbeam simulate: " "steps"

    run simulate "${STOP[@]}" -q
    expect_rc "solver.max_steps=3 on stdout" 4
    expect_eq "solver.max_steps=3 on stdout: header" "$(header_of "$tmp/stdout")" "$HEADER"
    if [ "$(rows_in "$tmp/stdout")" -ge 1 ]; then pass; else fail "solver.max_steps=3 on stdout: no row"; fi
    expect_err "solver.max_steps=3 on stdout" "rotbeam: simulation stopped at t = "

    # The plot of a stopped run is kept as NAME.partial.png.
    run simulate "${STOP[@]}" -o "$tmp/sp.csv" --plot "$tmp/sp.png" -q
    expect_rc "solver.max_steps=3 with --plot" 4
    if [ ! -e "$tmp/sp.png" ]; then pass; else fail "solver.max_steps=3 with --plot: sp.png exists"; fi
    expect_eq "solver.max_steps=3 with --plot: PNG magic" "$(magic_of "$tmp/sp.partial.png")" "$PNG_MAGIC"
    no_temp "solver.max_steps=3 with --plot" "$tmp/sp.png"
    no_temp "solver.max_steps=3 with --plot" "$tmp/sp.partial.png"
else
    echo "NOTE: no key solver.max_steps in 'rotbeam keys': the stopped-run checks are skipped"
fi

# ---- plots (PLplot must never prompt: stdin is /dev/null and every run has a time limit) --------
run simulate "${SHORT[@]}" --plot "$tmp/s.png" -o "$tmp/s.csv" -q
expect_rc "--plot png" 0
expect_eq "--plot png: PNG magic" "$(magic_of "$tmp/s.png")" "$PNG_MAGIC"
expect_eq "--plot png: stderr (no PLplot chatter)" "$err" ""
expect_eq "--plot png: CSV rows" "$(rows_in "$tmp/s.csv")" 6
no_temp "--plot png" "$tmp/s.png"
no_temp "--plot png: the CSV" "$tmp/s.csv"
run simulate "${SHORT[@]}" --plot "$tmp/s.svg" -q
expect_rc "--plot svg" 0
if grep -q "<svg" "$tmp/s.svg" 2>/dev/null; then pass; else fail "--plot svg: no <svg> element"; fi
expect_eq "--plot svg: CSV on stdout" "$(header_of "$tmp/stdout")" "$HEADER"
run simulate "${SHORT[@]}" --plot "$tmp/no such dir/s.png" -o "$tmp/with-plot.csv"
expect_rc "--plot into a missing directory" 1
expect_err "--plot into a missing directory" "no such dir/s.png"
no_file "--plot into a missing directory: the CSV" "$tmp/with-plot.csv"
# Without drivers PLplot would prompt for a device: the tool must fail cleanly, before the run.
mkdir -p "$tmp/no-drivers"
PLPLOT_DRV_DIR="$tmp/no-drivers" run simulate "${SHORT[@]}" --plot "$tmp/nodrv.png" -o "$tmp/nodrv.csv"
expect_rc "--plot without PLplot drivers" 1
expect_err "--plot without PLplot drivers" "rotbeam: "
no_file "--plot without PLplot drivers" "$tmp/nodrv.png"
no_file "--plot without PLplot drivers: the CSV" "$tmp/nodrv.csv"

# Nothing temporary left anywhere.
if compgen -G "$tmp/*.tmp.*" >/dev/null || compgen -G "$tmp/out dir/*.tmp.*" >/dev/null; then
    fail "temporary files left: $(compgen -G "$tmp/*.tmp.*")"
else
    pass
fi

finish
