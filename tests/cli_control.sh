#!/usr/bin/env bash
# Tests of `rotbeam stability` and `rotbeam linearize`, and of the stability warning of
# `rotbeam simulate`: command-line errors (exit 2), model errors (exit 1, nothing written), the
# verdicts and exit status 3, the CSV of the eigenvalues, the state-space files and their sizes.
# No expected numbers from the tool's own output: only physically known facts
#  - the paper's case-2 gains (g1 = 90, g2 = 30) at 0.3 rad/s are unstable with g3 = 30 and
#    stable with g3 = 10; the ideal MEF loop loses its effective hub inertia at g3 ~ I_h/I_b,
#    about 24.7 for Table 1, so the largest stable g3 lies between 20 and 25;
#  - PPF is unstable at rest for a gain g > 1 (K0 - G S^T S indefinite) and not for g < 1;
#  - an undamped conservative system has its eigenvalues on the imaginary axis (marginal), a
#    free hub without angle feedback a rigid-body mode at 0;
#  - the state is x = [q; dq/dt]: A = [0 I; * *], B = [0; *], and the tip deflection and the
#    sensor angle (positions) have no feed-through; nx = 2 (2 elements + 1) for the simplified
#    model (v and theta at each free node, and the hub angle).
# Usage: bash tests/cli_control.sh <path-to-rotbeam> <tests/data dir>
# Prints one line per failure and a closing "N passed, M failed"; exits 1 on any failure.
set -u

# shellcheck source-path=SCRIPTDIR source=lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
harness_start required "$@"
run_timeout=300 # s, each run of the tool
EV_HEADER=index,re_per_s,im_per_s,frequency_rad_s,frequency_hz,damping_ratio,rigid
# The Table 1 system, simplified model, at 0.3 rad/s with the paper's case-2 gains but g3.
CASE2=(--set model.type=simplified --set motion.speed=0.3 --set ppf.enabled=true
    --set mef.enabled=true --set mef.g1=90 --set mef.g2=30)

# ---- helpers (and tests/lib.sh) ---------------------------------------------------------------

# The verdict: the last line of stdout.
verdict() { tail -n 1 "$tmp/stdout"; }
# expect_verdict NAME WORD...: the last line is "verdict: W" for one of the WORDs.
expect_verdict() {
    local name=$1 v w
    shift
    v=$(verdict)
    for w in "$@"; do
        if [ "$v" = "verdict: $w" ]; then
            pass
            return
        fi
    done
    fail "$name: last line '$v', expected verdict: $*"
}
rows_of() { grep -c . "$1" 2>/dev/null; }                                  # lines of a file
cols_of() { awk -F, '{ if (NR == 1) n = NF; else if (NF != n) n = -1 } END { print n }' "$1" 2>/dev/null; }
NUMERIC='{ for (i = 1; i <= NF; i++) if ($i !~ /^-?[0-9.]+(e[-+]?[0-9]+)?$/) bad = 1 }'

# ---- help and dispatch ------------------------------------------------------------------------
run help
for c in stability linearize; do
    if grep -q "^  $c " <<<"$out"; then pass; else fail "help: no $c in the command list"; fi
done
if grep -qF "3 the linearised closed loop is unstable" <<<"$out"; then pass; else fail "help: exit status 3 not explained"; fi
run stability --help
expect_rc "stability --help" 0
expect_out "stability --help" "--set" "--all" "-o" "verdict: unstable" "3 unstable" "damping_ratio" "rigid" \
    "sampled-data"
run help stability
expect_rc "help stability" 0
run linearize --help
expect_rc "linearize --help" 0
expect_out "linearize --help" "-o, --output DIR" "--set" "A.csv" "D.csv" "plant.txt"
run help linearize
expect_rc "help linearize" 0

# ---- stability: usage errors (exit 2) -----------------------------------------------------------
usage_error "stability: unknown option" "--bogus" stability --bogus
usage_error "stability: two model files" "b.ini" stability a.ini b.ini
usage_error "stability: -o without value" "-o" stability -o
usage_error "stability: --set without =" "--set" stability --set motion.speed
usage_error "stability: --set without section" "'speed=1'" stability --set speed=1
# -o -: the CSV on stdout instead of the table (issue 13, item 19; tests/cli_outputs.sh)

# ---- stability: failures (exit 1, the key named, no CSV) -----------------------------------------
run stability --set mef.g4=1 -o "$tmp/bad.csv"
expect_rc "stability: unknown key mef.g4" 1
expect_err "stability: unknown key mef.g4" "rotbeam: " "mef.g4"
expect_eq "stability: unknown key: stdout" "$out" ""
if [ ! -e "$tmp/bad.csv" ]; then pass; else fail "stability: unknown key: bad.csv written"; fi
no_temp "stability: unknown key" "$tmp/bad.csv"
run stability --set beam.length=-1
expect_rc "stability: beam.length=-1" 1
expect_err "stability: beam.length=-1" "beam.length"
run stability "$tmp/nonexistent.ini"
expect_rc "stability: missing model file" 1
expect_err "stability: missing model file" "nonexistent.ini"
run stability -o "$tmp/no such dir/ev.csv"
expect_rc "stability: -o into a missing directory" 1
expect_err "stability: -o into a missing directory" "no such dir/ev.csv"
expect_eq "stability: -o into a missing directory: stdout" "$out" ""

# ---- stability: the paper's case 2 at 0.3 rad/s -------------------------------------------------
run stability "${CASE2[@]}" --set mef.g3=30 -o "$tmp/case2.csv"
expect_rc "case 2, g3 = 30: unstable" 3
expect_verdict "case 2, g3 = 30" unstable
expect_out "case 2, g3 = 30" "least damped: " "effective hub inertia of the ideal MEF loop: "
g3=$(sed -n 's/^largest stable g3[^:]*: \([-0-9.e+]*\).*/\1/p' "$tmp/stdout")
if [ -n "$g3" ] && awk -v g="$g3" 'BEGIN { exit !(g > 20 && g < 25) }'; then pass; else
    fail "case 2, g3 = 30: largest stable g3 '$g3' not between 20 and 25" "$(grep -i g3 "$tmp/stdout")"
fi
# The loop beyond the inertia bound: the effective hub inertia is negative.
inertia=$(sed -n 's/^effective hub inertia of the ideal MEF loop: \([-0-9.e+]*\) kg m^2$/\1/p' "$tmp/stdout")
if [ -n "$inertia" ] && awk -v j="$inertia" 'BEGIN { exit !(j < 0) }'; then pass; else
    fail "case 2, g3 = 30: effective hub inertia '$inertia' not negative"
fi
# The CSV: every eigenvalue, one per conjugate pair (im >= 0), by increasing frequency, and at
# least one in the right half plane.
expect_eq "case 2, g3 = 30: CSV header" "$(head -n 1 "$tmp/case2.csv" 2>/dev/null)" "$EV_HEADER"
no_temp "case 2, g3 = 30: CSV" "$tmp/case2.csv"
expect_awk "case 2, g3 = 30: CSV rows not 7 numeric fields" "$tmp/case2.csv" \
    'NR > 1 { if (NF != 7) bad = 1 } NR > 1 '"$NUMERIC"
expect_awk "case 2, g3 = 30: CSV index not 1, 2, ..." "$tmp/case2.csv" 'NR > 1 && $1 != NR - 1 { bad = 1 }'
expect_awk "case 2, g3 = 30: CSV im < 0" "$tmp/case2.csv" 'NR > 1 && $3 < 0 { bad = 1 }'
expect_awk "case 2, g3 = 30: CSV not sorted by frequency" "$tmp/case2.csv" \
    'NR > 2 && $4 < prev { bad = 1 } NR > 1 { prev = $4 }'
expect_awk "case 2, g3 = 30: CSV rigid not 0/1" "$tmp/case2.csv" 'NR > 1 && $7 != 0 && $7 != 1 { bad = 1 }'
expect_awk "case 2, g3 = 30: CSV has no eigenvalue with re > 0" "$tmp/case2.csv" \
    'NR > 1 && $2 > 0 { right = 1 } END { if (!right) bad = 1 }'
expect_awk "case 2, g3 = 30: CSV frequency_hz != frequency_rad_s / (2 pi)" "$tmp/case2.csv" \
    'NR > 1 { d = $5 * 6.283185307179586 - $4; if (d * d > 1e-18 * ($4 * $4 + 1e-300)) bad = 1 }'
# The table lists fewer rows by default than with --all, and --all every CSV row.
rows_default=$(grep -cE '^ +[0-9]+ ' "$tmp/stdout")
run stability "${CASE2[@]}" --set mef.g3=30 --all
expect_rc "case 2, g3 = 30, --all" 3
rows_all=$(grep -cE '^ +[0-9]+ ' "$tmp/stdout")
expect_eq "case 2, --all: rows = CSV rows" "$rows_all" "$(($(rows_of "$tmp/case2.csv") - 1))"
if [ "$rows_default" -lt "$rows_all" ]; then pass; else
    fail "case 2: the default table ($rows_default rows) is not shorter than --all ($rows_all)"
fi

run stability "${CASE2[@]}" --set mef.g3=10
expect_rc "case 2, g3 = 10: not unstable" 0
expect_verdict "case 2, g3 = 10" stable marginal
if grep -q "^largest stable g3" "$tmp/stdout"; then fail "case 2, g3 = 10: a largest g3 for a stable loop"; else pass; fi
inertia=$(sed -n 's/^effective hub inertia of the ideal MEF loop: \([-0-9.e+]*\) kg m^2$/\1/p' "$tmp/stdout")
if [ -n "$inertia" ] && awk -v j="$inertia" 'BEGIN { exit !(j > 0) }'; then pass; else
    fail "case 2, g3 = 10: effective hub inertia '$inertia' not positive"
fi

# The same with a digital controller: the sampled-data loop, said so. At 1 kHz the g3 term
# spills over into the undamped high modes (confirmed by simulation: tests/test_sampled.c);
run stability "${CASE2[@]}" --set mef.g3=10 --set control.sample_time=0.001
expect_rc "case 2, g3 = 10, sampled" 3
expect_out "case 2, g3 = 10, sampled" "sampled-data analysis"
expect_verdict "case 2, g3 = 10, sampled" unstable
# a little structural damping (b = 1e-5 s) is enough to absorb that spill-over
run stability "${CASE2[@]}" --set mef.g3=10 --set control.sample_time=0.001 --set beam.damping_stiffness=1e-5
expect_rc "case 2, g3 = 10, sampled, damped" 0
expect_verdict "case 2, g3 = 10, sampled, damped" stable
run stability "${CASE2[@]}" --set mef.g3=10
if grep -q "sampled-data" "$tmp/stdout"; then fail "ideal controller: a note about a digital one"; else pass; fi

# ---- stability: PPF at rest ---------------------------------------------------------------------
PPF0=(--set model.type=simplified --set motion.speed=0 --set ppf.enabled=true)
run stability "${PPF0[@]}" --set ppf.gain=1.01
expect_rc "PPF g = 1.01 at rest: unstable" 3
expect_verdict "PPF g = 1.01 at rest" unstable
expect_out "PPF g = 1.01 at rest: hub prescribed" "(hub prescribed)"
# Without MEF there is no g3 to search.
if grep -q "^largest stable g3" "$tmp/stdout"; then fail "PPF only: a largest g3 line"; else pass; fi
run stability "${PPF0[@]}" --set ppf.gain=0.5
expect_rc "PPF g = 0.5 at rest: not unstable" 0
expect_verdict "PPF g = 0.5 at rest" stable marginal

# ---- stability: no control ----------------------------------------------------------------------
# Undamped, conservative: every eigenvalue on the imaginary axis.
run stability --set model.type=simplified --set mesh.elements=6
expect_rc "no control" 0
expect_verdict "no control" marginal
expect_out "no control" "(hub prescribed)"
# A free hub without angle feedback (MEF with zero gains): the rigid hub mode.
run stability --set model.type=simplified --set mesh.elements=6 --set mef.enabled=true \
    -o "$tmp/rigid.csv"
expect_rc "free hub" 0
expect_verdict "free hub" marginal
expect_out "free hub" "rigid hub"
expect_awk "free hub: no rigid row in the CSV" "$tmp/rigid.csv" 'NR > 1 && $7 == 1 { r = 1 } END { if (!r) bad = 1 }'

# ---- linearize ----------------------------------------------------------------------------------
usage_error "linearize: no -o" "-o DIR" linearize --set model.type=simplified
usage_error "linearize: -o without value" "-o" linearize -o
usage_error "linearize: unknown option" "--bogus" linearize --bogus -o "$tmp/x"
usage_error "linearize: --set without =" "--set" linearize --set mesh.elements -o "$tmp/x"
usage_error "linearize: two model files" "b.ini" linearize a.ini b.ini -o "$tmp/x"
if [ ! -e "$tmp/x" ]; then pass; else fail "linearize usage errors: '$tmp/x' made"; fi

for elements in 20 7; do
    dir="$tmp/plant $elements/sub" # a blank and a missing parent on purpose
    nx=$((2 * (2 * elements + 1)))
    run linearize --set model.type=simplified --set motion.speed=0.3 --set mesh.elements=$elements \
        -o "$dir"
    name="linearize, $elements elements"
    expect_rc "$name" 0
    expect_eq "$name: stdout" "$out" ""
    for f in A.csv B.csv C.csv D.csv plant.txt; do
        if [ -s "$dir/$f" ]; then pass; else fail "$name: no $f"; fi
        no_temp "$name" "$dir/$f"
    done
    expect_eq "$name: A rows" "$(rows_of "$dir/A.csv")" $nx
    expect_eq "$name: A columns" "$(cols_of "$dir/A.csv")" $nx
    expect_eq "$name: B rows" "$(rows_of "$dir/B.csv")" $nx
    expect_eq "$name: B columns" "$(cols_of "$dir/B.csv")" 2
    expect_eq "$name: C rows" "$(rows_of "$dir/C.csv")" 3
    expect_eq "$name: C columns" "$(cols_of "$dir/C.csv")" $nx
    expect_eq "$name: D rows" "$(rows_of "$dir/D.csv")" 3
    expect_eq "$name: D columns" "$(cols_of "$dir/D.csv")" 2
    for m in A B C D; do
        expect_awk "$name: $m.csv not numeric" "$dir/$m.csv" "$NUMERIC"
    done
    # x = [q; dq/dt]: the upper half of A is [0 I], of B zero; positions have no feed-through.
    expect_awk "$name: A is not [0 I; * *]" "$dir/A.csv" \
        'NR <= '$((nx / 2))' { for (j = 1; j <= NF; j++) if ($j != (j == NR + '$((nx / 2))' ? 1 : 0)) bad = 1 }'
    expect_awk "$name: B is not [0; *]" "$dir/B.csv" 'NR <= '$((nx / 2))' && ($1 != 0 || $2 != 0) { bad = 1 }'
    expect_awk "$name: D rows 1-2 not 0" "$dir/D.csv" 'NR <= 2 && ($1 != 0 || $2 != 0) { bad = 1 }'
    # plant.txt names every state, the inputs and outputs, and says how to load the files.
    for t in "v_1" "theta_$elements" "alpha" "dalpha/dt" "hub_torque" "piezo_moment" \
        "tip_deflection" "piezo_sensor" "root_torque" "N m" "0.3 rad/s" "simplified" \
        "$elements elements" "csvread('A.csv')" "dlmread" "numpy.loadtxt" "delimiter=','" \
        "control.ss(A, B, C, D)"; do
        if grep -qF -- "$t" "$dir/plant.txt"; then pass; else fail "$name: plant.txt lacks '$t'"; fi
    done
    expect_eq "$name: plant.txt state lines" \
        "$(grep -cE '^ +[0-9]+  [a-z]' "$dir/plant.txt")" $((nx + 5))
done
# The full model: square A, nx x 2 B, 3 x nx C.
run linearize --set model.type=full --set mesh.elements=5 -o "$tmp/full"
expect_rc "linearize, full model" 0
nx=$(rows_of "$tmp/full/A.csv")
expect_eq "linearize, full model: A square" "$(cols_of "$tmp/full/A.csv")" "$nx"
expect_eq "linearize, full model: B rows" "$(rows_of "$tmp/full/B.csv")" "$nx"
expect_eq "linearize, full model: C columns" "$(cols_of "$tmp/full/C.csv")" "$nx"
if grep -qF "u_1" "$tmp/full/plant.txt"; then pass; else fail "linearize, full model: no axial state u_1"; fi

# Failures: exit 1, the key named, no directory and no file.
run linearize --set mef.g4=1 -o "$tmp/bad plant/sub"
expect_rc "linearize: unknown key mef.g4" 1
expect_err "linearize: unknown key mef.g4" "rotbeam: " "mef.g4"
if [ ! -e "$tmp/bad plant" ]; then pass; else fail "linearize: unknown key: '$tmp/bad plant' made"; fi
mkdir -p "$tmp/existing"
run linearize --set ppf.patch_length=5 -o "$tmp/existing"
expect_rc "linearize: ppf.patch_length beyond the beam" 1
expect_err "linearize: ppf.patch_length beyond the beam" "ppf.patch_length"
expect_eq "linearize: failure: the directory stays empty" "$(ls -A "$tmp/existing")" ""
touch "$tmp/a file"
run linearize -o "$tmp/a file"
expect_rc "linearize: -o names a file" 1
expect_err "linearize: -o names a file" "a file"
# A file that cannot be written (C.csv is a directory): the others of this run are removed.
mkdir -p "$tmp/blocked/C.csv"
run linearize --set model.type=simplified --set mesh.elements=4 -o "$tmp/blocked"
expect_rc "linearize: C.csv cannot be written" 1
expect_err "linearize: C.csv cannot be written" "C.csv"
expect_eq "linearize: C.csv cannot be written: what is left" "$(ls -A "$tmp/blocked")" "C.csv"

# ---- simulate: the stability warning ------------------------------------------------------------
SIM=("${CASE2[@]}" --set output.duration=0.5 --set output.step=0.1 --set initial.tip_deflection=0.001)
run simulate "${SIM[@]}" --set mef.g3=30 -o "$tmp/sim.csv" -q
if [ "$rc" -eq 0 ] || [ "$rc" -eq 4 ]; then pass; else fail "simulate, g3 = 30: exit status $rc, expected 0 or 4" "stderr: $err"; fi
expect_err "simulate, g3 = 30" "rotbeam simulate: warning: " "unstable" "running anyway"
if [ "$rc" -eq 0 ]; then
    if [ -s "$tmp/sim.csv" ]; then pass; else fail "simulate, g3 = 30: no CSV"; fi
else
    if [ -s "$tmp/sim.csv.partial" ]; then pass; else fail "simulate, g3 = 30: exit 4 without a .partial"; fi
fi
expect_eq "simulate, g3 = 30: one warning line" "$(grep -c "warning" "$tmp/stderr")" 1
run simulate "${SIM[@]}" --set mef.g3=10 -o "$tmp/sim10.csv" -q
expect_rc "simulate, g3 = 10" 0
if grep -q "warning" "$tmp/stderr"; then fail "simulate, g3 = 10: a warning for a stable loop" "stderr: $err"; else pass; fi

# Nothing temporary left anywhere.
if compgen -G "$tmp/*.tmp.*" >/dev/null || compgen -G "$tmp/*/*.tmp.*" >/dev/null ||
    compgen -G "$tmp/*/*/*.tmp.*" >/dev/null; then
    fail "temporary files left"
else
    pass
fi

finish
