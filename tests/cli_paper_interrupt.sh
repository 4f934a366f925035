#!/usr/bin/env bash
# `rotbeam paper` stopped by SIGINT/SIGTERM during its simulations (issue 13, item 14): exit
# 130, one line on stderr saying what was kept where, every file of what was computed kept as
# NAME.partial (NAME.partial.png for a figure), no complete-named file created or replaced, no
# temporary file left; the rows of the runs that finished agree with a complete run of the same
# study (the reference), the runs that did not are marked cancelled or not run (never diverged
# or stopped), and their rows so far are the reference's; a later complete run removes the
# stale .partial files of the study's names and nothing else.
# Usage: bash tests/cli_paper_interrupt.sh <path-to-rotbeam> [<tests/data dir>]
# Prints one line per failure and a closing "N passed, M failed"; exits 1 on any failure.
set -u

# shellcheck source-path=SCRIPTDIR source=lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
harness_start optional "$@"
run_timeout=300

# A small study whose 6 runs take a while each (BDF), one after the other on one thread.
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
STUDY=(paper --set mesh.elements=4 --set solver.method=bdf --speeds "1,4.5")
SPEEDS="1 4.5"
NAMES="frequencies.csv summary.csv speed_1.csv speed_4.5.csv tip_speed_1.png tip_speed_4.5.png README.txt"
MARKER="also simulated:" # the last line printed (and flushed) before the simulations start

# partial_of NAME: the name an interrupted study keeps NAME under.
partial_of() { case $1 in *.png) echo "${1%.png}.partial.png" ;; *) echo "$1.partial" ;; esac; }
# col FILE NAME: the 1-based index of column NAME in the header of CSV FILE (empty if none).
col() { head -n 1 "$1" 2>/dev/null | tr ',' '\n' | grep -nx -- "$2" | cut -d: -f1; }
# check_against NAME PROGRAM FILE REF: the awk -F, PROGRAM reads REF, then FILE (REF's lines
# in ref[]), and sets bad=1 on a wrong row of FILE; a missing file fails too.
check_against() {
    local why
    if [ -f "$3" ] && why=$(awk -F, "NR == FNR { ref[FNR] = \$0; nref = FNR; next } $2"' END { exit bad }' "$4" "$3"); then
        pass
    else
        fail "$1" "$(head -n 3 <<<"${why:-$3 missing}")"
    fi
}
# inodes DIR: "NAME INODE" of every complete-named file of the study in DIR.
inodes() { for n in $NAMES; do [ -e "$1/$n" ] && echo "$n $(stat -c %i "$1/$n")"; done; }

# The simulations' wall time (a guess until a complete run measured it): an interrupt after 40 %
# of it finds the slow runs (case 1, first) of the first speed done and the others under way
# or not started.
t_sims=0.6

# interrupt SIG DIR DELAY [MARK ARGS...]: runs the study (ARGS: another) into DIR and sends SIG
# DELAY s after MARK appeared on stdout (default: the simulations started); sets rc, out, err.
interrupt() {
    local sig=$1 dir=$2 delay=$3 mark=${4:-$MARKER} pid k
    local args=("${STUDY[@]}")
    [ $# -gt 4 ] && args=("${@:5}")
    : >"$tmp/stdout"
    # timeout(1) starts the tool with SIGINT at its default (a background job of a script
    # would ignore it) and passes the signal on.
    timeout --preserve-status -s KILL "$run_timeout" "$bin" "${args[@]}" -o "$dir" \
        </dev/null >"$tmp/stdout" 2>"$tmp/stderr" &
    pid=$!
    for ((k = 0; k < 6000; k++)); do
        grep -qF -- "$mark" "$tmp/stdout" && break
        kill -0 "$pid" 2>/dev/null || break
        sleep 0.01
    done
    sleep "$delay"
    kill -s "$sig" "$pid" 2>/dev/null
    wait "$pid"
    rc=$?
    out=$(cat "$tmp/stdout")
    err=$(cat "$tmp/stderr")
}

# count_runs DIR: "FINISHED UNFINISHED" runs of DIR/summary.csv.partial (0 0 when missing).
count_runs() {
    local c
    c=$(col "$1/summary.csv.partial" run)
    if [ -z "$c" ]; then echo "0 0"; return; fi
    awk -F, -v c="$c" 'NR > 1 { if ($c == "complete" || $c == "diverged" || $c == "stopped") f++; else u++ }
        END { print f + 0, u + 0 }' "$1/summary.csv.partial"
}

# interrupt_mid SIG DIR: interrupts the study until some runs finished and some did not (the
# delay adapted to the machine's speed, at most 5 tries); sets rc, out, err, and before (the
# inodes of DIR's complete-named files before the last try) and $tmp/summary.before.
interrupt_mid() {
    local sig=$1 dir=$2 delay attempt f u n
    delay=$(awk -v t="$t_sims" 'BEGIN { printf "%.3f", 0.4 * t }')
    for attempt in 1 2 3 4 5; do
        before=$(inodes "$dir")
        rm -f "$tmp/summary.before"
        [ -e "$dir/summary.csv" ] && cp -p "$dir/summary.csv" "$tmp/summary.before"
        interrupt "$sig" "$dir" "$delay"
        read -r f u <<<"$(count_runs "$dir")"
        if [ "$rc" -eq 130 ] && [ "$f" -gt 0 ] && [ "$u" -gt 0 ]; then return; fi
        if [ "$rc" -ne 130 ] && [ "$rc" -ne 0 ]; then return; fi # a failure: the checks say so
        [ "$attempt" -eq 5 ] && return
        if [ "$rc" -eq 0 ] || [ "$u" -eq 0 ]; then # too late
            delay=$(awk -v d="$delay" 'BEGIN { printf "%.3f", d / 2 }')
        else # too early (or nothing kept: the checks say so after the last try)
            delay=$(awk -v d="$delay" 'BEGIN { printf "%.3f", 1.6 * d + 0.05 }')
        fi
        for n in $NAMES; do rm -f "$dir/$(partial_of "$n")"; done
        if [ "$rc" -eq 0 ] && [ -z "$before" ]; then # as it was: without a study
            for n in $NAMES; do rm -f "$dir/$n"; done
        fi
    done
}

# check_speed NAME DIR S: DIR/speed_S.csv.partial holds, cell by cell, the reference's values
# or nothing; every value of a finished run (a column with all its cells), and the first rows
# of a cancelled one.
check_speed() {
    local name=$1 part="$2/speed_$3.csv.partial" want="$ref/speed_$3.csv"
    expect_eq "$name: speed_$3.csv.partial header" "$(head -n 1 "$part" 2>/dev/null)" "$(head -n 1 "$want")"
    local k j
    # A finished run's column is whole: as many values as the reference's.
    # shellcheck disable=SC2013 # the case names, one word each
    for k in $(awk -F, -v sp="$3" -v c="$(col "$2/summary.csv.partial" run)" 'NR > 1 && $1 + 0 == sp + 0 &&
            ($c == "complete" || $c == "diverged" || $c == "stopped") { print $3 }' "$2/summary.csv.partial"); do
        j=$(col "$want" "tip_case${k}_mm")
        expect_eq "$name: speed_$3.csv.partial, case $k finished: its values" \
            "$(tail -n +2 "$part" | cut -d, -f"$j" | grep -c .)" "$(tail -n +2 "$want" | cut -d, -f"$j" | grep -c .)"
    done
    # shellcheck disable=SC2016 # an awk program
    check_against "$name: speed_$3.csv.partial against the complete study" '
        FNR == 1 { next }
        { n = split(ref[FNR], r, ","); if (NF > n) { print "row " FNR ": too many cells"; bad = 1 }
          for (k = 1; k <= NF; k++) {
              if ($k == "") { gap[k] = 1; continue }
              if (k > 1 && gap[k]) { print "col " k ": a value after a gap"; bad = 1 }
              if ($k != r[k]) { print "row " FNR " col " k ": " $k " != " r[k]; bad = 1 }
          } }
        END { if (FNR > nref) bad = 1 }' "$part" "$want"
}

# check_partial NAME DIR SIG [FILES]: the files an interrupt during the simulations kept in DIR
# (or copied from there to FILES), against the complete study in $ref.
check_partial() {
    local name=$1 dir sig=$3 c s m i f u n
    dir=${4:-$2}
    expect_rc "$name" 130
    expect_err "$name" "rotbeam: paper interrupted (SIG$sig) during the simulations: " \
        "partial results in $2: frequencies.csv.partial, summary.csv.partial"
    expect_eq "$name: one line on stderr" "$(grep -c . "$tmp/stderr")" 1
    read -r f u <<<"$(count_runs "$dir")"
    if [ "$f" -gt 0 ] && [ "$u" -gt 0 ]; then pass; else
        fail "$name: $f runs finished and $u not: wanted some of each"
    fi
    if cmp -s "$dir/frequencies.csv.partial" "$ref/frequencies.csv"; then pass; else
        fail "$name: frequencies.csv.partial is not the complete study's frequencies.csv"
    fi
    # Every case, in the study's order; a finished run's row is the reference's; an unfinished
    # one has the reference's analysis (the columns up to the hub inertia), is marked cancelled
    # (where: stopped_at_s) or not run, and has no window numbers.
    expect_eq "$name: summary header" "$(head -n 1 "$dir/summary.csv.partial" 2>/dev/null)" \
        "$(head -n 1 "$ref/summary.csv")"
    expect_eq "$name: summary cases" "$(cut -d, -f1,3 "$dir/summary.csv.partial" 2>/dev/null)" \
        "$(cut -d, -f1,3 "$ref/summary.csv")"
    c=$(col "$ref/summary.csv" run)
    s=$(col "$ref/summary.csv" stopped_at_s)
    m=$(col "$ref/summary.csv" max_abs_tip_30_40s_mm)
    i=$(col "$ref/summary.csv" effective_hub_inertia_kg_m2)
    check_against "$name: summary rows against the complete study" "
        FNR == 1 { next }
        \$$c == \"complete\" || \$$c == \"diverged\" || \$$c == \"stopped\" {
            if (\$0 != ref[FNR]) { print \"row \" FNR \" differs\"; bad = 1 }
            next
        }
        { split(ref[FNR], r, \",\")
          for (k = 1; k <= $i; k++) if (\$k != r[k]) { print \"row \" FNR \" col \" k; bad = 1 }
          if (\$$c == \"cancelled\") { if (\$$s == \"\" || \$$s + 0 >= 40) bad = 1 }
          else if (\$$c != \"not run\" || \$$s != \"\") { print \"row \" FNR \": run \" \$$c; bad = 1 }
          if (\$$m != \"\") bad = 1 }" "$dir/summary.csv.partial" "$ref/summary.csv"
    for sp in $SPEEDS; do check_speed "$name" "$dir" "$sp"; done
    expect_eq "$name: partial figure of 1 rad/s" "$(magic_of "$dir/tip_speed_1.partial.png")" "$PNG_MAGIC"
    expect_absent "$name: no README.txt.partial (the findings need every run)" "$dir/README.txt.partial"
}
# no_temps NAME DIR: no temporary file of an atomic write is left in DIR.
no_temps() {
    if compgen -G "$2/*.tmp.*" >/dev/null; then fail "$1: temporary files left: $(compgen -G "$2/*.tmp.*")"; else pass; fi
}

# ---- SIGINT into a directory without a study: nothing complete-named appears -----------------
dir="$tmp/study"
mkdir -p "$dir"
for n in notes.txt.partial speed_9.csv.partial other.csv; do echo "not the study's" >"$dir/$n"; done
interrupt_mid INT "$dir"
expect_eq "SIGINT: no complete-named file" "$(inodes "$dir")" ""
no_temps "SIGINT" "$dir"
int_rc=$rc
mkdir -p "$tmp/int"
cp -p "$tmp/stderr" "$tmp/int/stderr"
cp -p "$dir"/*.partial* "$tmp/int/" 2>/dev/null

# ---- a complete run then removes the stale .partial files of the study's names only ----------
# It is the reference of the checks below.
run "${STUDY[@]}" -o "$dir"
expect_rc "complete run after an interrupted one" 0
ref="$tmp/ref"
mkdir -p "$ref"
for n in $NAMES; do cp -p "$dir/$n" "$ref/" 2>/dev/null; done
t_sims=$(sed -n 's/.* simulations \([0-9.]*\) s on .*/\1/p' "$tmp/stderr")
[ -n "$t_sims" ] || t_sims=1
for n in $NAMES; do
    expect_absent "complete run: stale $(partial_of "$n") removed" "$dir/$(partial_of "$n")"
done
for n in notes.txt.partial speed_9.csv.partial other.csv; do
    expect_eq "complete run: $n left alone" "$(cat "$dir/$n" 2>/dev/null)" "not the study's"
done

# The interrupted run's files against the complete study.
rc=$int_rc
cp -p "$tmp/int/stderr" "$tmp/stderr"
check_partial "SIGINT during the simulations" "$dir" INT "$tmp/int"

# ---- SIGTERM over a complete study: its files stay as they were --------------------------------
interrupt_mid TERM "$dir"
check_partial "SIGTERM over a complete study" "$dir" TERM
no_temps "SIGTERM" "$dir"
expect_eq "SIGTERM: the complete study's files not replaced" "$(inodes "$dir")" "$before"
if cmp -s "$dir/summary.csv" "$tmp/summary.before"; then pass; else fail "SIGTERM: summary.csv changed"; fi

# ---- SIGINT during the tuning: the frequencies are kept, the tuning stops -------------------
# 40 elements: the tuning of one speed takes several of its starts' time; the frequency table
# (on max(40, mesh.elements) elements) is the reference's at rest and at 1 rad/s.
fdir="$tmp/early"
mkdir -p "$fdir"
for n in summary.csv.partial tip_speed_1.partial.png speed_1.csv.partial speed_9.csv.partial; do
    echo "an earlier interrupted study's" >"$fdir/$n"
done
interrupt INT "$fdir" 0.05 "difference is in mode" paper --set mesh.elements=40 --speeds 1
expect_rc "SIGINT during the tuning" 130
expect_err "SIGINT during the tuning" \
    "rotbeam: paper interrupted (SIGINT) during the stability analysis and tuning: the natural frequencies kept in $fdir/frequencies.csv.partial"
expect_eq "SIGINT during the tuning: one line on stderr" "$(grep -c . "$tmp/stderr")" 1
# The earlier study's partial files of this study's names would not go with the new
# frequencies: removed; another name (speed 9) is left alone.
expect_eq "SIGINT during the tuning: the files" "$(cd "$fdir" 2>/dev/null && echo *)" \
    "frequencies.csv.partial speed_9.csv.partial"
expect_eq "SIGINT during the tuning: the frequencies" \
    "$(awk -F, '$2 + 0 <= 1' "$fdir/frequencies.csv.partial" 2>/dev/null | cut -d, -f1-5)" \
    "$(awk -F, '$2 + 0 <= 1' "$ref/frequencies.csv" | cut -d, -f1-5)"


finish
