#!/usr/bin/env bash
# compare_cli.sh — does a refactoring change what the CLI does? Runs a fixed set of command lines
# (the list below: every command, its options, its errors) with two rotbeam binaries and
# compares, per command line: stdout, stderr, the exit status and every file it wrote (names and
# bytes, PNG and SVG included: PLplot output is deterministic). Wall-clock times ("s wall",
# "ms integrating", "in X s") and thread counts in the summary lines are masked; nothing else is.
#
# Usage: bash tests/compare_cli.sh OLD_ROTBEAM NEW_ROTBEAM [REPO_DIR] [-k]
#   REPO_DIR: the checkout whose tests/data and examples the command lines read (default: the
#   one of this script). -k keeps the work directory (printed) for inspection.
# Build the old binary from the commit before the change, e.g.
#   git archive BASE | tar -x -C /tmp/base && cmake -S /tmp/base -B /tmp/base/build \
#       -DCMAKE_BUILD_TYPE=Release >/dev/null && cmake --build /tmp/base/build -j2 --target rotbeam
# and compare the branch against its own base (before merging changes that alter behaviour on
# purpose). Prints one line per difference and "N command lines, M differ"; exits 1 when any
# differs. The command lines are cheap (4..10 elements, short runs) except one `paper`.
set -u
old=${1:?usage: compare_cli.sh OLD NEW [REPO_DIR] [-k]}
new=${2:?usage: compare_cli.sh OLD NEW [REPO_DIR] [-k]}
repo=${3:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}
keep=${4:-}
old=$(readlink -f "$old")
new=$(readlink -f "$new")
repo=$(readlink -f "$repo")
work=$(mktemp -d "${TMPDIR:-/tmp}/compare_cli.XXXXXX")
[ "$keep" = -k ] || trap 'rm -rf "$work"' EXIT
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=2
D=$repo/tests/data
E=$repo/examples

# One command line per line: the words after `rotbeam`, as bash would read them ($D: tests/data,
# $E: examples). Relative output names land in the case's own directory.
read -r -d '' CASES <<'EOF'
--help
help
help simulate
help modes
help nosuch
version
--version
keys
keys --help
keys extra
nosuch
simulate --help
simulate --bogus
simulate a.ini b.ini
simulate -o
simulate --set output.duration
simulate --set duration=2
simulate --plot x.gif
simulate -o x.png --plot x.png
simulate --set output.duration=0.5 --set output.step=0.1 --set mesh.elements=4
simulate --set output.duration=0.5 --set output.step=0.1 --set mesh.elements=4 -q
simulate --set output.duration=0.5 --set output.step=0.1 --set mesh.elements=4 -o out.csv
simulate --set output.duration=0.5 --set output.step=0.1 --set mesh.elements=4 -o out.csv --plot out.png
simulate --set output.duration=0.5 --set output.step=0.1 --set mesh.elements=4 -o out.csv --plot out.svg
simulate --set output.duration=0.5 --set output.step=0.1 --set mesh.elements=4 -o -
simulate --set output.duration=0.5 --set output.step=0.1 --set mesh.elements=4 --set model.type=simplified
simulate --set output.duration=0.5 --set output.step=0.1 --set mesh.elements=4 --set model.type=linear
simulate --set output.duration=1 --set output.step=0.1 --set mesh.elements=4 --set motion.profile=spinup --set motion.spinup_time=0.5 --set motion.speed=2
simulate --set output.duration=1 --set output.step=0.1 --set mesh.elements=4 --set motion.profile=torque --set motion.torque=3
simulate $D/torque_ramp.ini --set output.duration=1 --set output.step=0.1 --set mesh.elements=4
simulate $D/kane.ini --set output.duration=0.5 --set output.step=0.05 --set mesh.elements=6
simulate $E/kane.ini --set output.duration=0.5 --set output.step=0.05 --set mesh.elements=6
simulate $E/kane_spinup.ini --set output.duration=0.5 --set output.step=0.05 --set mesh.elements=6
simulate $E/table1.ini --set output.duration=0.3 --set output.step=0.1 --set mesh.elements=4
simulate --set output.duration=1 --set output.step=0.1 --set mesh.elements=6 --set initial.tip_deflection=0.01
simulate --set output.duration=1 --set output.step=0.1 --set mesh.elements=6 --set initial.tip_deflection=0.01 --set model.type=simplified --set ppf.enabled=true
simulate --set output.duration=1 --set output.step=0.1 --set mesh.elements=6 --set initial.tip_deflection=0.01 --set model.type=simplified --set ppf.enabled=true --set ppf.patch_length=0.2
simulate --set output.duration=1 --set output.step=0.1 --set mesh.elements=6 --set initial.tip_deflection=0.01 --set model.type=simplified --set ppf.enabled=true --set mef.enabled=true --set mef.g1=15 --set mef.g2=15 --set mef.g3=10
simulate --set output.duration=1 --set output.step=0.1 --set mesh.elements=6 --set initial.tip_deflection=0.01 --set model.type=simplified --set ppf.enabled=true --set mef.enabled=true --set mef.g1=90 --set mef.g2=30 --set mef.g3=30
simulate --set output.duration=1 --set output.step=0.1 --set mesh.elements=6 --set initial.tip_deflection=0.01 --set model.type=simplified --set ppf.enabled=true --set mef.enabled=true --set mef.g1=90 --set mef.g2=30 --set mef.g3=30 -o div.csv --plot div.png
simulate --set output.duration=1 --set output.step=0.1 --set mesh.elements=6 --set initial.tip_deflection=0.01 --set model.type=simplified --set ppf.enabled=true --set control.sample_time=0.01
simulate --set output.duration=1 --set output.step=0.1 --set mesh.elements=6 --set initial.tip_deflection=0.01 --set model.type=simplified --set ppf.enabled=true --set mef.enabled=true --set mef.g1=15 --set mef.g2=15 --set mef.g3=10 --set control.sample_time=0.01 --set control.delay=0.015
simulate --set output.duration=1 --set output.step=0.1 --set mesh.elements=6 --set initial.tip_deflection=0.01 --set beam.damping_mass=1 --set beam.damping_stiffness=0.001
simulate --set output.duration=1 --set output.step=0.1 --set mesh.elements=6 --set initial.tip_deflection=0.01 --set solver.max_steps=3 -o stop.csv
simulate --set output.duration=1 --set output.step=0.1 --set mesh.elements=6 --set solver.rtol=1e-3 --set solver.atol=1e-5
simulate --set output.duration=1 --set output.step=0.7 --set mesh.elements=4
simulate --set output.duration=0.1 --set output.step=0.2
simulate --set control.delay=0.01
simulate --set ppf.patch_length=2
simulate --set ppf.patch_length=1.1
simulate --set mesh.elements=0
simulate --set beam.length=-1
simulate --set beam.width=0.002 --set beam.area=1e-4
simulate --set model.type=nosuch
simulate --set ppf.enabled=maybe
simulate --set solver.rtol=2
simulate $D/bad_boolean.ini
simulate $D/bad_choice.ini
simulate $D/bad_conflict.ini
simulate $D/bad_duplicate.ini
simulate $D/bad_header.ini
simulate $D/bad_integer.ini
simulate $D/bad_long_line.ini
simulate $D/bad_no_section.ini
simulate $D/bad_number.ini
simulate $D/bad_range.ini
simulate $D/bad_syntax.ini
simulate $D/bad_torque_decreasing.ini
simulate $D/bad_torque_missing.ini
simulate $D/bad_unknown_key.ini
simulate $D/bad_unknown_section.ini
simulate nosuch.ini
simulate --set motion.profile=torque --set motion.torque_file=$D/torque_short.csv --set output.duration=0.2 --set mesh.elements=4
simulate --set motion.profile=torque --set motion.torque_file=$D/torque_text.csv --set output.duration=0.2 --set mesh.elements=4
simulate --set motion.profile=torque --set motion.torque_file=$D/torque_decreasing.csv
simulate --set output.duration=0.2 --set mesh.elements=4 -o nodir/out.csv
modes --help
modes
modes --speeds 0:0.5:2
modes --speeds 0,1:1:3 --count 3
modes --count 0
modes --count 1001
modes --speeds -1
modes --speeds 1:0:2
modes --speeds abc
modes --hub free
modes --hub free --model full --count 3 --set mesh.elements=6
modes --model full --set mesh.elements=6
modes --plane flapwise
modes --plane flapwise --hub free --speeds 0,5
modes --hub nosuch
modes --plane nosuch
modes --model nosuch
modes $D/kane.ini --count 3
modes $D/table1.ini --speeds 0,1,2 -o modes.csv
modes --speeds 0:1:10 --plot campbell.png -o campbell.csv
modes --speeds 0:1:10 --plot campbell.svg
modes --speeds 0:1:4 --hub free --plot free.png
modes --set mesh.elements=4 --set beam.length=2 --count 2
modes --set beam.length=0
modes -o nodir/m.csv
modes --plot m.jpg
stability --help
stability
stability --all
stability --set model.type=simplified --set mesh.elements=6
stability --set model.type=simplified --set mesh.elements=6 --set ppf.enabled=true
stability --set model.type=simplified --set mesh.elements=6 --set ppf.enabled=true --set mef.enabled=true --set mef.g1=90 --set mef.g2=30 --set mef.g3=30 --set motion.speed=0.3
stability --set model.type=simplified --set mesh.elements=6 --set ppf.enabled=true --set mef.enabled=true --set mef.g1=15 --set mef.g2=15 --set mef.g3=10 --set motion.speed=4.5
stability --set model.type=simplified --set mesh.elements=6 --set ppf.enabled=true --set mef.enabled=true --set mef.g1=15 --set mef.g2=15 --set mef.g3=10 --set motion.speed=4.5 -o eig.csv --all
stability --set model.type=simplified --set mesh.elements=6 --set ppf.enabled=true --set control.sample_time=0.01
stability --set model.type=simplified --set mesh.elements=6 --set ppf.enabled=true --set mef.enabled=true --set mef.g1=15 --set mef.g2=15 --set mef.g3=10 --set control.sample_time=0.01 --set control.delay=0.015
stability --set model.type=simplified --set mesh.elements=6 --set ppf.enabled=true --set mef.enabled=true --set mef.g1=15 --set mef.g2=15 --set mef.g3=10 --set control.sample_time=0.01 --set control.delay=0.015 --set output.duration=0.5 --set output.step=0.5
stability --set model.type=simplified --set mesh.elements=6 --set mef.enabled=true --set mef.g3=24.7
stability --set model.type=simplified --set mesh.elements=6 --set beam.damping_mass=0.5 --set ppf.enabled=true
stability --set model.type=full --set mesh.elements=4 --set ppf.enabled=true --set mef.enabled=true --set mef.g1=15 --set mef.g2=15 --set mef.g3=10
stability --set model.type=linear --set mesh.elements=6 --set motion.profile=spinup --set motion.speed=3
stability $E/paper_case2_4.5.ini
stability $E/paper_case2_4.5.ini --set mesh.elements=6 -o e.csv
stability --bogus
stability -o nodir/e.csv --set mesh.elements=4
stability a.ini b.ini
linearize --help
linearize
linearize -o plant --set model.type=simplified --set mesh.elements=4
linearize -o plant --set model.type=full --set mesh.elements=4 --set motion.speed=2
linearize -o plant --set model.type=simplified --set mesh.elements=4 --set ppf.patch_length=0.33
linearize -o plant --set model.type=linear --set mesh.elements=3
linearize -o plant $D/kane.ini --set mesh.elements=4
linearize -o plant --set ppf.patch_length=5
linearize -o plant --bogus
linearize -o
sweep --help
sweep
sweep --vary motion.speed=0:0.5:2 --metrics omega1,omega2,omega3
sweep --vary motion.speed=0:0.5:2 --metrics omega1 -o sw.csv
sweep --vary beam.length=1,-1 --metrics omega1
sweep --vary mef.gX=1,2 --metrics omega1
sweep --vary nosection.key=1 --metrics omega1
sweep --vary motion.speed=0,1 --metrics nosuch
sweep --vary motion.speed=0,1
sweep --metrics omega1
sweep --vary model.type=simplified,full --vary mesh.elements=4,6 --metrics omega1
sweep --set model.type=simplified --set mesh.elements=6 --set motion.speed=0.3 --set ppf.enabled=true --set mef.enabled=true --set mef.g1=90 --set mef.g2=30 --vary mef.g3=0:10:30 --metrics verdict,least_damping
sweep --set model.type=simplified --set mesh.elements=4 --set initial.tip_deflection=0.01 --set output.duration=1 --vary motion.speed=0,1 --metrics tip_max,tip_max_late,peak_torque,settling_time
sweep --set model.type=simplified --set mesh.elements=4 --set initial.tip_deflection=0.01 --set output.duration=1 --set beam.damping_mass=1 --vary motion.speed=0,1 --metrics settling_time --settle-fraction 0.2
sweep --set model.type=simplified --set mesh.elements=4 --set initial.tip_deflection=0.01 --set output.duration=2 --vary motion.speed=1,3 --metrics tip_max_window --window 0.5:1.5
sweep --set mesh.elements=4 --vary motion.speed=1 --metrics tip_max_window
sweep --set mesh.elements=4 --vary motion.speed=1 --metrics tip_max_window --window 2:1
sweep --set mesh.elements=4 --set output.duration=1 --vary motion.speed=1 --metrics tip_max_window --window 0:5
sweep --set mesh.elements=4 --vary motion.speed=1 --metrics omega1 --settle-fraction 1.5
sweep --sample 20 --vary 'beam.length=uniform(0.9,1.1)' --metrics omega1
sweep --sample 20 --seed 7 --vary 'beam.length=uniform(0.9,1.1)' --vary 'motion.speed=normal(1,0.1)' --metrics omega1,omega2
sweep --sample 20 --seed 7 --design mc --vary 'beam.length=uniform(0.9,1.1)' --vary 'motion.speed=normal(1,0.1)' --metrics omega1
sweep --sample 50 --seed 18446744073709551615 --vary 'hub.inertia=normal(3.84,0.5)' --metrics omega1
sweep --sample 5 --vary 'mesh.elements=uniform(4,8)' --metrics omega1
sweep --sample 5 --vary 'beam.length=uniform(1.1,0.9)' --metrics omega1
sweep --sample 5 --vary 'beam.length=normal(1,0)' --metrics omega1
sweep --sample 5 --vary 'beam.length=normal(1,-1)' --metrics omega1
sweep --sample 5 --vary 'beam.length=gamma(1,2)' --metrics omega1
sweep --sample 5 --vary 'beam.length=uniform(1' --metrics omega1
sweep --sample 0 --vary 'beam.length=uniform(1,2)' --metrics omega1
sweep --sample 5 --design nosuch --vary 'beam.length=uniform(1,2)' --metrics omega1
sweep --sample 5 --seed -1 --vary 'beam.length=uniform(1,2)' --metrics omega1
sweep --sample 5 --vary beam.length=1,2 --metrics omega1
sweep --vary 'beam.length=uniform(1,2)' --metrics omega1
sweep --threads 1 --vary motion.speed=0:1:3 --metrics omega1
sweep --threads 0 --vary motion.speed=0:1:3 --metrics omega1
sweep --vary motion.speed=0,1 --vary motion.speed=2 --metrics omega1
sweep --vary motion.speed=0,1 --metrics omega1 -o nodir/s.csv
sweep $D/kane.ini --vary mesh.elements=4,5 --metrics omega1,omega2
tune --help
tune
tune --gains mef.g3 --speeds 1
tune --speeds 1 --set mesh.elements=4
tune --gains mef.gX --speeds 1 --set mesh.elements=4
tune --gains mef.g3,mef.g3 --speeds 1 --set mesh.elements=4
tune --gains ppf.gain --speeds 0.3,1 --set model.type=simplified --set mesh.elements=4 --starts 2 --max-evals 30
tune --gains mef.g1,mef.g2,mef.g3 --speeds 0.3,4.5 --set model.type=simplified --set mesh.elements=4 --set ppf.enabled=true --starts 2 --max-evals 40
tune --gains mef.g1,mef.g2,mef.g3 --speeds 0.3 --set model.type=simplified --set mesh.elements=4 --set ppf.enabled=true --starts 2 --max-evals 40 --algorithm bobyqa
tune --gains mef.g1,mef.g2 --speeds 1 --set model.type=simplified --set mesh.elements=4 --starts 2 --max-evals 40 --algorithm sbplx --objective decay --modes 2
tune --gains mef.g3 --speeds 1 --set model.type=simplified --set mesh.elements=4 --starts 2 --max-evals 30 --bounds mef.g3=0:10 -o tuned.ini
tune --gains mef.g3 --speeds 1 --set model.type=simplified --set mesh.elements=4 --starts 1 --max-evals 30 --bounds mef.g3=5:1
tune --gains mef.g3 --speeds 1 --set mesh.elements=4 --algorithm nosuch
tune --gains mef.g3 --speeds 1 --set mesh.elements=4 --objective nosuch
tune --gains mef.g3 --speeds 1 --set mesh.elements=4 --starts 0
tune --gains mef.g3 --speeds 1 --set mesh.elements=4 --xtol 2
tune --gains mef.g3 --speeds 1 --set model.type=simplified --set mesh.elements=4 --starts 1 --max-evals 20 --set control.sample_time=0.01 --set ppf.enabled=true
tune $E/paper_case2_4.5.ini --gains mef.g3 --speeds 4.5 --set mesh.elements=4 --starts 1 --max-evals 20 --seed 3
freqresp --help
freqresp
freqresp --freqs 0.5:50:20 --log --set mesh.elements=4
freqresp --freqs 0,1,2 --set mesh.elements=4 --to tip_deflection,hub_angle --from hub_torque
freqresp --freqs 1:10:5 --set mesh.elements=4 -o fr.csv --plot fr.png
freqresp --freqs 1:10:5 --set mesh.elements=4 -o fr.csv --plot fr.svg
freqresp --freqs 1:10:5 --set mesh.elements=4 --set ppf.enabled=true --loop closed --from piezo_moment --to piezo_sensor
freqresp --freqs 1:10:5 --set mesh.elements=4 --set ppf.enabled=true --set control.sample_time=0.01 --loop closed -o dfr.csv
freqresp --freqs 0,1 --set model.type=full --set motion.speed=1 --set mesh.elements=4
freqresp --freqs 2,1 --set mesh.elements=4
freqresp --freqs 1:2:1
freqresp --freqs 0:2:5 --log
freqresp --freqs 1,2 --from nosuch
freqresp --freqs 1,2 --to tip_deflection,tip_deflection
freqresp --freqs 1,2 --loop half
freqresp --freqs 1,2 -o same.png --plot same.png
freqresp --freqs 1,2 --set mesh.elements=4 -o nodir/f.csv
freqresp --freqs 1,2 --set mesh.elements=4 --plot f.gif
locus --help
locus
locus --vary mef.g3 --set mesh.elements=4
locus --vary mef.g3=3,1 --set mesh.elements=4
locus --vary mef.g3=0:10:30 --set model.type=simplified --set mesh.elements=4 --set ppf.enabled=true --set mef.enabled=true --set mef.g1=90 --set mef.g2=30 --set motion.speed=0.3
locus --vary mef.g3=0:10:30 --set model.type=simplified --set mesh.elements=4 --set ppf.enabled=true --set mef.enabled=true --set mef.g1=90 --set mef.g2=30 --set motion.speed=0.3 -o lo.csv --plot lo.png
locus --vary mef.g3=0:10:30 --set model.type=simplified --set mesh.elements=4 --set ppf.enabled=true --set mef.enabled=true --set mef.g1=90 --set mef.g2=30 --set motion.speed=0.3 -o -
locus --vary motion.speed=0.5,1,2 --set mesh.elements=4 --modes 2
locus --vary ppf.patch_length=0.5,2 --set mesh.elements=4
locus --vary motion.speed=0.5,1 --set mesh.elements=4 -o nodir/l.csv
locus --vary motion.speed=0.5,1 --set mesh.elements=4 --modes 0
reduce --help
reduce
reduce --modes 2 --set mesh.elements=4
reduce --modes 2 --set mesh.elements=4 -o red
reduce --modes 2 --set mesh.elements=4 --static --band 1:100 -o red
reduce --modes 3 --set mesh.elements=4 --set model.type=full --set motion.speed=1 -o red
reduce --modes 50 --set mesh.elements=4 -o red
reduce --modes 2 --set mesh.elements=4 --band 5:1 -o red
reduce --modes 2 --set mesh.elements=4 -o -
reduce --modes 2 --set mesh.elements=4 -o nodir/red
linearize -o plant/sub --set mesh.elements=3
linearize -o nodir
modes --damping --speeds 0,1,2 --count 2 --set mesh.elements=4
modes --damping --speeds 0,1,2 --count 2 --set mesh.elements=4 -o damp.csv --plot damp.png
modes --damping --speeds 0,1,2 --count 2 --set mesh.elements=4 --set ppf.enabled=true -o -
modes --damping --speeds 1,0 --set mesh.elements=4
modes --damping --speeds 0,1 --count 64 --set mesh.elements=2
modes --speeds 0:1:3 --count 2 --set mesh.elements=6 --shapes shapes.csv --plot-shapes shapes.png
modes --speeds 0:2:10 --count 3 --set mesh.elements=6 --harmonics 1,2 --crossings x.csv --plot c.png
plot --help
plot
plot $D/torque_ramp.csv --y torque -o t.png
plot $D/torque_ramp.csv $D/torque_short.csv --y torque -o t.svg --title Torques
plot $D/torque_ramp.csv --y nosuch -o t.png
plot $D/torque_ramp.csv --y torque
plot $D/torque_text.csv --y torque -o t.png
paper --help
paper --bogus
paper extra.ini extra2.ini
paper -o paperout --quiet
EOF

n=0
ndiff=0
mask() { sed -E "s#$1#DIR#g" | sed -E 's/[0-9.e+-]+ s wall/X s wall/g; s/[0-9.e+-]+ cases\/s/X cases\/s/g;
    s/[0-9]+ threads?/N threads/g; s/in [0-9.e+-]+ s\b/in X s/g; s/[0-9.e+-]+ ms integrating/X ms integrating/g'; }
run_one() { # BINARY DIR WORDS...
    local bin=$1 dir=$2
    shift 2
    mkdir -p "$dir/bin" "$dir/cwd"
    ln -sf "$bin" "$dir/bin/rotbeam"
    (cd "$dir/cwd" && PATH="$dir/bin:$PATH" timeout 300 rotbeam "$@" >"$dir/stdout" 2>"$dir/stderr" </dev/null
        echo $? >"$dir/rc")
    mask "$dir" <"$dir/stderr" >"$dir/stderr.masked"
    mask "$dir" <"$dir/stdout" >"$dir/stdout.masked"
}
while IFS= read -r line; do
    [ -z "$line" ] && continue
    n=$((n + 1))
    words=()
    eval "words=($line)" || { echo "BAD LINE: $line"; exit 2; }
    run_one "$old" "$work/$n/old" "${words[@]}"
    run_one "$new" "$work/$n/new" "${words[@]}"
    what=""
    for f in stdout.masked stderr.masked rc; do
        cmp -s "$work/$n/old/$f" "$work/$n/new/$f" || what="$what $f"
    done
    diff -r -q "$work/$n/old/cwd" "$work/$n/new/cwd" >/dev/null 2>&1 || what="$what files"
    if [ -n "$what" ]; then
        ndiff=$((ndiff + 1))
        echo "DIFF #$n [$what ]: rotbeam $line"
    fi
done <<<"$CASES"
echo "$n command lines, $ndiff differ${keep:+ (kept in $work)}"
[ "$ndiff" -eq 0 ]
