#!/usr/bin/env bash
# Outputs of the rotbeam tool (issue 13, items 11-14): "-" and character devices and FIFOs
# written through, symbolic links followed, an output that is an input or another output
# refused by device and inode, every output checked before the work, plots checked and
# committed together with the CSV (a full disk), SIGINT/SIGTERM keep FILE.partial (exit 130),
# a stale FILE.partial removed by a later complete run.
#     bash tests/cli_outputs.sh <rotbeam binary> <tests/data dir>
set -u
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
harness_start required "$@"

SHORT=(--set output.duration=0.2 -q)

# ---- 11: what PATH names ----------------------------------------------------------------------
if [ -c /dev/null ] && [ -w /dev/null ]; then
    run simulate "${SHORT[@]}" -o /dev/null
    expect_rc "-o /dev/null" 0
    if [ -c /dev/null ]; then pass; else fail "-o /dev/null replaced /dev/null"; fi
fi
run simulate "${SHORT[@]}" -o -
expect_rc "-o -" 0
expect_eq "-o -: CSV header on stdout" "$(head -n 1 "$tmp/stdout" | cut -d, -f1-2)" "t_s,tip_deflection_m"

mkfifo "$tmp/fifo"
timeout 60 cat "$tmp/fifo" >"$tmp/from_fifo" &
reader=$!
run simulate "${SHORT[@]}" -o "$tmp/fifo"
wait "$reader"
expect_rc "-o FIFO" 0
if [ -p "$tmp/fifo" ]; then pass; else fail "-o FIFO: the FIFO was replaced"; fi
expect_eq "-o FIFO: rows through the FIFO" "$(rows_in "$tmp/from_fifo")" 21

echo "old" >"$tmp/target.csv"
ln -s target.csv "$tmp/link.csv"
run simulate "${SHORT[@]}" -o "$tmp/link.csv"
expect_rc "-o symlink" 0
if [ -L "$tmp/link.csv" ]; then pass; else fail "-o symlink: the link was replaced by a file"; fi
expect_eq "-o symlink: the target holds the CSV" "$(rows_in "$tmp/target.csv")" 21
no_temp "-o symlink" "$tmp/target.csv"
ln -s not_yet.csv "$tmp/dangling.csv"
run simulate "${SHORT[@]}" -o "$tmp/dangling.csv"
expect_rc "-o dangling symlink" 0
expect_eq "-o dangling symlink: its target made" "$(rows_in "$tmp/not_yet.csv")" 21

# an output that is an input, or another output: refused by device and inode (exit 2)
printf '[beam]\nlength = 1\n' >"$tmp/m.ini"
cp "$tmp/m.ini" "$tmp/m.orig"
usage_error "simulate m.ini -o m.ini" "is the model file" simulate "$tmp/m.ini" -o "$tmp/m.ini"
expect_eq "simulate m.ini -o m.ini: model intact" "$(cat "$tmp/m.ini")" "$(cat "$tmp/m.orig")"
ln -s m.ini "$tmp/m_link.ini"
usage_error "-o LINK-TO-MODEL" "is the model file" simulate "$tmp/m.ini" -o "$tmp/m_link.ini"
usage_error "tune m.ini -o ./m.ini" "is the model file" tune "$tmp/m.ini" --gains ppf.gain --speeds 1 -o "$tmp/./m.ini"
usage_error "-o ./p.svg --plot p.svg" "same file" simulate -o "$tmp/./p.svg" --plot "$tmp/p.svg"
expect_absent "-o ./p.svg --plot p.svg: nothing written" "$tmp/p.svg"
mkdir -p "$tmp/sub"
ln -s ../y.png "$tmp/sub/y.png"
usage_error "modes -o y.png --plot sub/y.png (link)" "same file" modes -o "$tmp/y.png" --plot "$tmp/sub/y.png"
usage_error "stability m.ini -o m.ini" "is the model file" stability "$tmp/m.ini" -o "$tmp/m.ini"
printf 't,torque\n0,0\n1,1\n' >"$tmp/tq.csv"
usage_error "-o TORQUE-TABLE" "is the torque table" simulate --set motion.profile=torque \
    --set "motion.torque_file = $tmp/tq.csv" -o "$tmp/./tq.csv"
expect_eq "-o TORQUE-TABLE: table intact" "$(rows_in "$tmp/tq.csv")" 2
# ... and when the model file names the table (relative to the model file's directory)
mkdir -p "$tmp/runs"
cp "$tmp/tq.csv" "$tmp/runs/tau.csv"
printf '[motion]\nprofile = torque\ntorque_file = tau.csv\n' >"$tmp/runs/t.ini"
usage_error "simulate runs/t.ini -o runs/tau.csv" "is the torque table" simulate "$tmp/runs/t.ini" "${SHORT[@]}" \
    -o "$tmp/runs/../runs/tau.csv"
expect_eq "simulate runs/t.ini -o runs/tau.csv: table intact" "$(cat "$tmp/runs/tau.csv")" "$(cat "$tmp/tq.csv")"
usage_error "sweep runs/t.ini -o runs/tau.csv" "is the torque table" sweep "$tmp/runs/t.ini" \
    --vary ppf.gain=1:1:2 --metrics omega1 -q -o "$tmp/runs/tau.csv"
expect_eq "sweep runs/t.ini -o runs/tau.csv: table intact" "$(cat "$tmp/runs/tau.csv")" "$(cat "$tmp/tq.csv")"
cp "$data/sections_uniform.csv" "$tmp/runs/props.csv"
printf '[beam]\nproperties = props.csv\n' >"$tmp/runs/p.ini"
usage_error "stability runs/p.ini -o runs/props.csv" "is the property table" stability "$tmp/runs/p.ini" \
    -o "$tmp/runs/props.csv"
expect_eq "stability runs/p.ini -o runs/props.csv: table intact" "$(cat "$tmp/runs/props.csv")" \
    "$(cat "$data/sections_uniform.csv")"
# modes, freqresp and locus check their outputs against the model file and its tables too
usage_error "modes runs/p.ini --shapes runs/props.csv" "is the property table" modes "$tmp/runs/p.ini" \
    --shapes "$tmp/runs/props.csv"
expect_eq "modes --shapes runs/props.csv: table intact" "$(cat "$tmp/runs/props.csv")" \
    "$(cat "$data/sections_uniform.csv")"
usage_error "freqresp runs/p.ini -o runs/props.csv" "is the property table" freqresp "$tmp/runs/p.ini" \
    --from hub_torque --to tip_deflection --freqs 1,2 -o "$tmp/runs/./props.csv"
expect_eq "freqresp -o runs/props.csv: table intact" "$(cat "$tmp/runs/props.csv")" \
    "$(cat "$data/sections_uniform.csv")"
usage_error "freqresp m.ini -o m.ini" "is the model file" freqresp "$tmp/m.ini" --from hub_torque \
    --to tip_deflection --freqs 1,2 -o "$tmp/m.ini"
usage_error "locus m.ini -o m.ini" "is the model file" locus "$tmp/m.ini" --vary motion.speed=0.5,1 -o "$tmp/m.ini"
expect_eq "freqresp/locus -o m.ini: model intact" "$(cat "$tmp/m.ini")" "$(cat "$tmp/m.orig")"
mkdir -p "$tmp/red"
cp "$tmp/m.ini" "$tmp/red/A.csv"
usage_error "reduce red/A.csv -o red" "is the model file" reduce "$tmp/red/A.csv" --modes 2 -o "$tmp/red"
expect_eq "reduce -o DIR holding the model: model intact" "$(cat "$tmp/red/A.csv")" "$(cat "$tmp/m.orig")"
# locus and modes --damping load one model per value: the tables of that model are inputs all the same
usage_error "locus runs/p.ini -o runs/props.csv" "is the property table" locus "$tmp/runs/p.ini" \
    --vary motion.speed=0.5,1 -o "$tmp/runs/props.csv"
expect_eq "locus -o runs/props.csv: table intact" "$(cat "$tmp/runs/props.csv")" "$(cat "$data/sections_uniform.csv")"
usage_error "locus runs/p.ini --plot runs/props.csv" "is the property table" locus "$tmp/runs/p.ini" \
    --vary motion.speed=0.5,1 --plot "$tmp/runs/props.csv.png" -o "$tmp/runs/./props.csv"
usage_error "modes runs/p.ini --damping -o runs/props.csv" "is the property table" modes "$tmp/runs/p.ini" \
    --damping --speeds 0,1 --count 2 -o "$tmp/runs/props.csv"
expect_eq "modes --damping -o runs/props.csv: table intact" "$(cat "$tmp/runs/props.csv")" \
    "$(cat "$data/sections_uniform.csv")"
usage_error "modes --damping -o x.csv --plot ./x.csv" "same file" modes --damping --speeds 0,1 --count 2 \
    -o "$tmp/x2.svg" --plot "$tmp/./x2.svg"

# stability -o -: the CSV on stdout
run stability -o -
expect_rc "stability -o -" 0
expect_eq "stability -o -: CSV header" "$(head -n 1 "$tmp/stdout")" "index,re_per_s,im_per_s,frequency_rad_s,frequency_hz,damping_ratio,rigid"

# ---- 13: every output path checked before the work -------------------------------------------
mkdir "$tmp/adir"
start=$(date +%s)
run simulate --set output.duration=30 --set mesh.elements=40 -q -o "$tmp/adir"
expect_rc "simulate -o DIR" 1
expect_err "simulate -o DIR" "is a directory"
if [ $(($(date +%s) - start)) -lt 5 ]; then pass; else fail "simulate -o DIR: failed only after the run"; fi
run simulate "${SHORT[@]}" -o "$tmp/x.csv" --plot "$tmp/adir"/
expect_rc "--plot DIR/" 2
run simulate "${SHORT[@]}" -o "$tmp/ok.csv" --plot "$tmp/no_such_dir/p.png"
expect_rc "--plot in a missing directory" 1
expect_absent "--plot in a missing directory: no CSV" "$tmp/ok.csv"
run modes -o "$tmp/adir" --plot "$tmp/m.png"
expect_rc "modes -o DIR" 1
expect_absent "modes -o DIR: no plot" "$tmp/m.png"
# freqresp, locus, reduce and modes --damping: each command line below loads its model, then its
# work fails (a DC limit refused, a value out of range, too many modes): the output's mistake must
# be the one reported, i.e. found before the work (no timing involved)
run freqresp --set model.type=full --set motion.speed=1 --freqs 0,1 -o "$tmp/adir"
expect_rc "freqresp -o DIR (before the work)" 1
expect_err "freqresp -o DIR (before the work)" "is a directory"
run freqresp --set model.type=full --set motion.speed=1 --freqs 0,1 --plot "$tmp/no_such_dir/f.png"
expect_rc "freqresp --plot in a missing directory (before the work)" 1
expect_err "freqresp --plot in a missing directory (before the work)" "no_such_dir/f.png': No such file or directory"
run locus --vary ppf.patch_length=0.5,2 -o "$tmp/adir"
expect_rc "locus -o DIR (before the work)" 1
expect_err "locus -o DIR (before the work)" "is a directory"
run locus --vary ppf.patch_length=0.5,2 --plot "$tmp/no_such_dir/l.png"
expect_rc "locus --plot in a missing directory (before the work)" 1
expect_err "locus --plot in a missing directory (before the work)" "no_such_dir/l.png': No such file or directory"
echo "a file" >"$tmp/afile"
run reduce --modes 50 --set mesh.elements=4 -o "$tmp/afile/red"
expect_rc "reduce -o FILE/DIR (before the work)" 1
expect_err "reduce -o FILE/DIR (before the work)" "cannot create directory '$tmp/afile': Not a directory"
run reduce --modes 50 --set mesh.elements=4 -o "$tmp/no_such_dir/r.mat"
expect_rc "reduce -o missing/x.mat (before the work)" 1
expect_err "reduce -o missing/x.mat (before the work)" "No such file or directory"
run reduce --modes 50 --set mesh.elements=4 -o "$tmp/rnew/sub"
expect_rc "reduce, the work fails" 1
expect_absent "reduce, the work fails: the directories it made are removed" "$tmp/rnew"
run modes --damping --speeds 0,1 --count 64 --set mesh.elements=2 -o "$tmp/adir"
expect_rc "modes --damping -o DIR (before the work)" 1
expect_err "modes --damping -o DIR (before the work)" "is a directory"

# ---- 12: full disk: a truncated plot is an error and nothing is committed ---------------------
if [ -w /dev/full ]; then
    run simulate "${SHORT[@]}" -o /dev/full
    expect_rc "-o /dev/full" 1
    expect_err "-o /dev/full" "No space left on device"
fi
mkdir "$tmp/small"
if mount -t tmpfs -o size=24k tmpfs "$tmp/small" 2>/dev/null; then
    run modes -o "$tmp/small/c.csv" --plot "$tmp/small/c.png"
    expect_rc "modes on a full disk" 1
    expect_absent "modes on a full disk: no PNG" "$tmp/small/c.png"
    expect_absent "modes on a full disk: no CSV" "$tmp/small/c.csv"
    if compgen -G "$tmp/small/*.tmp.*" >/dev/null; then fail "full disk: temporary files left"; else pass; fi
    run simulate "${SHORT[@]}" -o "$tmp/small/s.csv" --plot "$tmp/small/s.svg"
    expect_rc "simulate on a full disk" 1
    expect_absent "simulate on a full disk: no SVG" "$tmp/small/s.svg"
    expect_absent "simulate on a full disk: no CSV" "$tmp/small/s.csv"
    umount "$tmp/small"
else
    echo "note: cannot mount a tmpfs (not root?): full-disk plot checks skipped"
fi

# ---- 14: SIGINT / SIGTERM keep what was computed ---------------------------------------------
LONG=(--set output.duration=5000 --set output.step=0.1 --set mesh.elements=40 --set initial.tip_deflection=0.01
      --set motion.speed=3)
echo "stale" >"$tmp/run.csv.partial"
for sig in INT TERM; do
    rm -f "$tmp/run.csv" "$tmp/run.csv.partial" "$tmp/run.partial.png"
    timeout --preserve-status -s "$sig" 3 "$bin" simulate "${LONG[@]}" -o "$tmp/run.csv" \
        --plot "$tmp/run.png" </dev/null >"$tmp/stdout" 2>"$tmp/stderr"
    rc=$?
    err=$(cat "$tmp/stderr")
    expect_rc "simulate, SIG$sig" 130
    expect_err "simulate, SIG$sig" "rotbeam: simulation interrupted (SIG$sig) at t = " \
        "partial results in $tmp/run.csv.partial"
    expect_eq "simulate, SIG$sig: one line" "$(grep -c interrupted "$tmp/stderr")" 1
    if [ "$(rows_in "$tmp/run.csv.partial")" -ge 1 ]; then pass; else fail "SIG$sig: no rows kept"; fi
    expect_eq "SIG$sig: partial plot" "$(magic_of "$tmp/run.partial.png")" "89504e47"
    expect_absent "SIG$sig: no run.csv" "$tmp/run.csv"
    no_temp "SIG$sig" "$tmp/run.csv"
done
run simulate "${SHORT[@]}" -o "$tmp/run.csv" --plot "$tmp/run.png"
expect_rc "complete run after an interrupted one" 0
expect_absent "complete run: the stale .partial is removed" "$tmp/run.csv.partial"
expect_absent "complete run: the stale partial plot is removed" "$tmp/run.partial.png"

timeout --preserve-status -s INT 3 "$bin" sweep --vary motion.speed=1:1:60 --metrics tip_max \
    --set output.duration=5 --set initial.tip_deflection=0.01 --threads 1 -o "$tmp/sw.csv" \
    </dev/null >"$tmp/stdout" 2>"$tmp/stderr"
rc=$?
err=$(cat "$tmp/stderr")
expect_rc "sweep, SIGINT" 130
expect_err "sweep, SIGINT" "rotbeam: sweep interrupted (SIGINT) after" "partial results in $tmp/sw.csv.partial"
expect_absent "sweep, SIGINT: no sw.csv" "$tmp/sw.csv"
expect_eq "sweep, SIGINT: header kept" "$(head -n 1 "$tmp/sw.csv.partial" | cut -d, -f1)" "case"

finish
