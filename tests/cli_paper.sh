#!/usr/bin/env bash
# Tests of `rotbeam paper`: the command line, the files it writes, and the physical facts the
# study must reproduce (the paper's 4.30 rad/s first frequency; the effective-inertia bound
# g3 < I_h/I_b ~ 24.7 of NOTES.md, which the paper's g3 = 30 and 25 exceed; PPF alone is never
# unstable). No number is taken from the tool's own output beyond those facts.
# Usage: bash tests/cli_paper.sh <path-to-rotbeam> <tests/data dir>
# Prints one line per failure and a closing "N passed, M failed"; exits 1 on any failure.
set -u

# shellcheck source-path=SCRIPTDIR source=lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
harness_start optional "$@"
run_timeout=300 # s, each run of the tool
SPEEDS="0.3 1 3 4.5"
FIGURES="fig3_speed_0.3.png fig4_speed_1.png fig5_speed_3.png fig6_speed_4.5.png"

# ---- helpers (and tests/lib.sh) ---------------------------------------------------------------

# col FILE NAME: the 1-based index of column NAME in the header of CSV FILE (empty if none).
col() { head -n 1 "$1" | tr ',' '\n' | grep -nx -- "$2" | cut -d: -f1; }

# summary_field SPEED CASE COLUMN: that cell of summary.csv (empty when there is no such row).
summary_field() {
    local c s k
    c=$(col "$dir/summary.csv" "$3")
    s=$(col "$dir/summary.csv" speed_rad_s)
    k=$(col "$dir/summary.csv" case)
    [ -n "$c" ] && [ -n "$s" ] && [ -n "$k" ] || return 0
    awk -F, -v c="$c" -v s="$s" -v k="$k" -v speed="$1" -v kase="$2" \
        'NR > 1 && $s + 0 == speed + 0 && $k == kase { print $c; exit }' "$dir/summary.csv"
}

# ---- command line -----------------------------------------------------------------------------
run paper --help
expect_rc "paper --help" 0
expect_in "paper --help" "$out" "Usage: rotbeam paper"
run help
expect_in "help lists paper" "$out" "paper"
usage_error "unknown option" "--bogus" paper --bogus
usage_error "-o without a value" "-o" paper -o
usage_error "two model files" "only one model file" paper a.ini b.ini
usage_error "bad --speeds" "--speeds" paper --speeds 1,x
usage_error "bad --set" "--set" paper --set nodot
run paper "$tmp/missing.ini" -o "$tmp/never" --quiet
expect_rc "a missing model file" 1
expect_in "a missing model file: stderr" "$err" "$tmp/missing.ini"
if [ -e "$tmp/never" ]; then fail "a failed run left its output directory"; else pass; fi
usage_error "empty -o" "-o" paper -o ""

# A directory that cannot be made: exit 1, a message naming it.
printf 'x' >"$tmp/afile"
run paper -o "$tmp/afile/sub" --quiet
expect_rc "-o under a file" 1
expect_in "-o under a file: stderr" "$err" "$tmp/afile"

# ---- the study ----------------------------------------------------------------------------------
dir="$tmp/out/paper" # made by the tool, parents included
run paper -o "$dir"
expect_rc "paper" 0

for f in $FIGURES; do
    if [ -s "$dir/$f" ] && [ "$(magic_of "$dir/$f")" = "$PNG_MAGIC" ]; then pass; else
        fail "$f: missing or not a PNG"
    fi
done
for s in $SPEEDS; do
    if [ -s "$dir/speed_$s.csv" ]; then pass; else fail "speed_$s.csv missing"; fi
done
for f in frequencies.csv summary.csv; do
    if [ -s "$dir/$f" ]; then pass; else fail "$f missing"; fi
done
if compgen -G "$dir/*.tmp.*" >/dev/null; then fail "temporary files left: $(compgen -G "$dir/*.tmp.*")"; else pass; fi

# Frequencies: the paper's first clamped frequency at rest is 4.30 rad/s.
fc=$(col "$dir/frequencies.csv" frequency_rad_s)
w1=$(awk -F, -v c="${fc:-0}" 'NR > 1 && $1 == "clamped" && $2 + 0 == 0 && $3 == 1 { print $c; exit }' \
    "$dir/frequencies.csv")
if [ -n "$w1" ] && awk -v w="$w1" 'BEGIN { exit !(w >= 4.29 && w <= 4.31) }'; then pass; else
    fail "first clamped frequency at rest is '$w1' rad/s, expected 4.29..4.31 (paper: 4.30)"
fi
# 5 modes, clamped and free hub, at rest and the four speeds.
expect_eq "frequencies.csv rows" "$(tail -n +2 "$dir/frequencies.csv" | grep -c .)" 50
expect_eq "frequencies.csv hubs" "$(tail -n +2 "$dir/frequencies.csv" | cut -d, -f1 | sort -u | xargs)" \
    "clamped free"

# Summary: the paper's g3 = 30 (0.3, 1 rad/s) and 25 (3 rad/s) exceed the bound ~24.7, so
# case 2 is unstable there, and a case 2b exists; g3 = 10 (4.5 rad/s) is below it.
expect_eq "0.3 rad/s case 2 verdict" "$(summary_field 0.3 2 verdict)" unstable
# pandas/MATLAB: the numeric column holds an empty cell (NaN), the word is in its own column.
expect_eq "0.3 rad/s case 2 diverged: empty max_abs_tip cell" "$(summary_field 0.3 2 max_abs_tip_30_40s_mm)" ""
expect_eq "0.3 rad/s case 2 diverged: run column" "$(summary_field 0.3 2 run)" diverged
expect_eq "4.5 rad/s case 1: run column" "$(summary_field 4.5 1 run)" complete
if tail -n +2 "$dir/summary.csv" | cut -d, -f"$(col "$dir/summary.csv" max_abs_tip_30_40s_mm)" |
    grep -q '[a-df-zA-DF-Z]'; then
    fail "summary.csv: a word in the numeric column max_abs_tip_30_40s_mm"
else pass; fi
for s in 0.3 1 3; do
    g3=$(summary_field "$s" 2b mef_g3)
    if [ -n "$g3" ] && awk -v g="$g3" 'BEGIN { exit !(g > 20 && g < 24.8) }'; then pass; else
        fail "$s rad/s: case 2b with g3 below the bound ~24.7 expected, got '$g3'"
    fi
    v=$(summary_field "$s" 2b verdict)
    if [ "$v" = stable ] || [ "$v" = marginal ]; then pass; else fail "$s rad/s case 2b verdict '$v'"; fi
done
expect_eq "4.5 rad/s: no case 2b (g3 = 10 is below the bound)" "$(summary_field 4.5 2b verdict)" ""
expect_eq "4.5 rad/s case 2 is not unstable" \
    "$(v=$(summary_field 4.5 2 verdict); [ "$v" = unstable ] && echo unstable || echo ok)" ok
for s in $SPEEDS; do
    v=$(summary_field "$s" 1 verdict)
    if [ "$v" = stable ] || [ "$v" = marginal ]; then pass; else
        fail "$s rad/s case 1 (PPF, gain 1 < bound): verdict '$v', expected stable or marginal"
    fi
    m=$(summary_field "$s" 1 max_abs_tip_30_40s_mm)
    # PPF alone cannot grow the 10 mm pluck (a stable/marginal loop, no input).
    if [ -n "$m" ] && awk -v m="$m" 'BEGIN { exit !(m >= 0 && m <= 10) }'; then pass; else
        fail "$s rad/s case 1: largest |tip| over 30-40 s '$m' mm, expected within the 10 mm pluck"
    fi
done

# The oscillation about the drift (#13.5): at 0.3 rad/s case 2b's largest |tip| (~0.3 mm) is a
# slow offset, the oscillation about it is a small part; PPF alone (case 1) oscillates.
osc=$(summary_field 0.3 2b tip_oscillation_30_40s_mm)
mx=$(summary_field 0.3 2b max_abs_tip_30_40s_mm)
if [ -n "$osc" ] && [ -n "$mx" ] && awk -v o="$osc" -v m="$mx" 'BEGIN { exit !(o >= 0 && o < 0.1 * m) }'; then pass
else fail "0.3 rad/s case 2b: oscillation '$osc' mm not well below max |tip| '$mx' mm"; fi
osc=$(summary_field 0.3 1 tip_oscillation_30_40s_mm)
mx=$(summary_field 0.3 1 max_abs_tip_30_40s_mm)
if [ -n "$osc" ] && awk -v o="$osc" -v m="$mx" 'BEGIN { exit !(o > 0.5 * m && o <= 1.5 * m) }'; then pass
else fail "0.3 rad/s case 1: oscillation '$osc' mm, max |tip| '$mx' mm"; fi
expect_eq "0.3 rad/s case 2 diverged: empty oscillation cell" "$(summary_field 0.3 2 tip_oscillation_30_40s_mm)" ""

# The speed files: the columns named in the help; t from 0 to 40 s every 0.01 s for case 1; the
# tip starts at the 10 mm pluck; the diverged run's cells end before 40 s.
for s in $SPEEDS; do
    h=$(head -n 1 "$dir/speed_$s.csv")
    case $s in
    4.5) expect_eq "speed_$s.csv header" "$h" "t_s,tip_case1_mm,tip_case2_mm,tip_casetuned_mm" ;;
    *) expect_eq "speed_$s.csv header" "$h" "t_s,tip_case1_mm,tip_case2_mm,tip_case2b_mm,tip_casetuned_mm" ;;
    esac
    expect_eq "speed_$s.csv rows" "$(tail -n +2 "$dir/speed_$s.csv" | grep -c .)" 4001
    expect_eq "speed_$s.csv first row" "$(sed -n 2p "$dir/speed_$s.csv" | cut -d, -f1-3)" "0,10,10"
    expect_eq "speed_$s.csv last t" "$(tail -n 1 "$dir/speed_$s.csv" | cut -d, -f1)" 40
done
last2=$(tail -n 1 "$dir/speed_0.3.csv" | cut -d, -f3)
expect_eq "speed_0.3.csv: diverged case 2 has an empty cell at 40 s" "$last2" ""

# The tuned case (rotbeam tune of g1, g2, g3 at each speed): one comparison line per speed on
# stdout and in README.txt; a 'tuned' row per speed in summary.csv that is stable or marginal,
# with g3 below the effective-inertia bound ~24.7 of NOTES.md. At 4.5 rad/s the paper's gains
# lie inside the default bounds and are the first start, so the tuned least damping of the 3
# lowest modes cannot be below theirs (same column, same definition).
expect_in "stdout: comparison block" "$out" "Paper's MEF gains against tuned ones"
expect_in "README.txt: comparison block" "$(cat "$dir/README.txt")" "Paper's MEF gains against tuned ones"
for s in $SPEEDS; do
    line=$(grep -E "^  $s +rad/s: paper \(" <<<"$out")
    if [ -n "$line" ] && grep -q "| tuned (" <<<"$line"; then pass; else
        fail "$s rad/s: no comparison line 'paper (...) | tuned (...)' on stdout" "$line"
    fi
    v=$(summary_field "$s" tuned verdict)
    if [ "$v" = stable ] || [ "$v" = marginal ]; then pass; else fail "$s rad/s tuned verdict '$v'"; fi
    g3=$(summary_field "$s" tuned mef_g3)
    if [ -n "$g3" ] && awk -v g="$g3" 'BEGIN { exit !(g >= 0 && g < 24.75) }'; then pass; else
        fail "$s rad/s: tuned g3 '$g3' not within 0 .. the bound ~24.7"
    fi
    m=$(summary_field "$s" tuned max_abs_tip_30_40s_mm)
    if [ -n "$m" ] && awk -v m="$m" 'BEGIN { exit !(m >= 0 && m <= 10) }'; then pass; else
        fail "$s rad/s tuned: largest |tip| over 30-40 s '$m' mm, expected within the 10 mm pluck"
    fi
done
zt=$(summary_field 4.5 tuned damping_ratio_lowest_modes)
zp=$(summary_field 4.5 2 damping_ratio_lowest_modes)
if [ -n "$zt" ] && [ -n "$zp" ] && awk -v a="$zt" -v b="$zp" 'BEGIN { exit !(a >= b && b > 0) }'; then pass; else
    fail "4.5 rad/s: tuned least damping '$zt' below the paper's gains' '$zp'"
fi

# stdout says it plainly.
expect_in "stdout: unstable" "$out" "UNSTABLE"
expect_in "stdout: diverged" "$out" "diverged at t ="
expect_in "stdout: figures" "$out" "$dir/fig3_speed_0.3.png"

# The output does not depend on the number of threads (nor on the schedule).
run2="$tmp/one"
OMP_NUM_THREADS=1 timeout "$run_timeout" "$bin" paper -o "$run2" --quiet </dev/null >"$tmp/stdout1" 2>"$tmp/stderr1"
rc=$?
err=$(cat "$tmp/stderr1")
expect_rc "paper on one thread" 0
expect_eq "--quiet: stderr" "$err" ""
for f in summary.csv frequencies.csv speed_0.3.csv speed_1.csv speed_3.csv speed_4.5.csv; do
    if cmp -s "$dir/$f" "$run2/$f"; then pass; else fail "$f differs between 1 thread and the default"; fi
done
if diff <(sed "s|$dir|D|g" "$tmp/stdout") <(sed "s|$run2|D|g" "$tmp/stdout1") >/dev/null; then pass; else
    fail "stdout differs between 1 thread and the default"
fi

# `paper` on a model (#13.20): the default model with the paper's 4.5 rad/s gains and its
# 10-element mesh is the paper's system, so case 1 and case 2 must give the same tip histories
# as the paper's own run; the figure is tip_speed_4.5.png and summary.csv has no figure number.
mdir="$tmp/model"
run paper --set mesh.elements=10 --set mef.g1=15 --set mef.g2=15 --set mef.g3=10 --speeds 4.5 -o "$mdir" --quiet
expect_rc "paper on a model" 0
if [ -s "$mdir/tip_speed_4.5.png" ] && [ "$(magic_of "$mdir/tip_speed_4.5.png")" = "$PNG_MAGIC" ]; then pass; else
    fail "paper on a model: tip_speed_4.5.png missing or not a PNG"
fi
if cmp -s <(cut -d, -f1-3 "$dir/speed_4.5.csv") <(cut -d, -f1-3 "$mdir/speed_4.5.csv"); then pass; else
    fail "paper on the default model: the 4.5 rad/s tip histories differ from the paper's run"
fi
dir=$mdir
expect_eq "model summary: figure cell" "$(summary_field 4.5 2 figure)" ""
expect_eq "model summary: case 2 g3 from the model" "$(summary_field 4.5 2 mef_g3)" 10
expect_eq "model summary: rows" "$(tail -n +2 "$mdir/summary.csv" | grep -c .)" 3
expect_in "model stdout: model's gains" "$out" "model's MEF gains (15, 15, 10)"

# The most speeds --speeds takes (8): 19 files (2 per speed), all written; the 4.5 rad/s
# histories are those of the one-speed study above (a speed's cases do not depend on the others).
edir="$tmp/eight"
run paper --set mesh.elements=10 --set mef.g1=15 --set mef.g2=15 --set mef.g3=10 --speeds 4.5,1,2,3,5,6,7,8 \
    -o "$edir" --quiet
expect_rc "paper with 8 speeds" 0
expect_eq "8 speeds: speed files" "$(compgen -G "$edir/speed_*.csv" | wc -l)" 8
expect_eq "8 speeds: figures" "$(compgen -G "$edir/tip_speed_*.png" | wc -l)" 8
if cmp -s "$mdir/speed_4.5.csv" "$edir/speed_4.5.csv"; then pass; else
    fail "8 speeds: the 4.5 rad/s tip histories differ from the one-speed study's"
fi

# Every output name is checked before the study (item 13.13): a speed's CSV name taken by a
# directory fails at once, before the frequency table, and nothing is written.
pdir="$tmp/probe"
mkdir -p "$pdir/speed_1.csv"
run paper --set mesh.elements=6 --speeds 1 -o "$pdir"
expect_rc "paper: speed_1.csv is a directory" 1
expect_err "paper: speed_1.csv is a directory" "$pdir/speed_1.csv" "is a directory"
expect_eq "paper: speed_1.csv is a directory: nothing printed" "$out" ""
expect_eq "paper: speed_1.csv is a directory: nothing written" "$(ls -A "$pdir")" "speed_1.csv"

finish
