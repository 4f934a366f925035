#!/usr/bin/env bash
# `rotbeam sweep` under MPI: a grid and a --sample study (several blocks per rank, failing cases,
# frequencies, stability and simulation metrics) give byte for byte the CSV of the serial run on
# 2 ranks (default threads and --threads 1) and on 3 ranks (--oversubscribe); the memory of a rank
# does not grow with the number of cases; a bad command line exits 2 with its message printed
# once; an output file that cannot be created exits 1 without a hang; --help prints once.
# A build without MPI refuses to run under a launcher (checked with the launcher's variables).
# Usage: bash tests/cli_sweep_mpi.sh <path-to-rotbeam> <tests/data dir>
# Environment: ROTBEAM_MPIEXEC, the mpiexec of the build (empty: the build has no MPI).
# Prints one line per failure and a closing "N passed, M failed"; exits 1 on any failure, 77
# (a skip) when there is no MPI to run.
set -u

# shellcheck source-path=SCRIPTDIR source=lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
harness_start none "$@"
run_timeout=120 # s, each run (run: of the tool; run_cmd: of the tool under env or mpirun)
mpiexec=${ROTBEAM_MPIEXEC:-}

# once NAME TEXT: TEXT is on exactly one line of the last stderr
once() {
    local n
    n=$(grep -cF -- "$2" "$tmp/stderr")
    if [ "$n" -eq 1 ]; then pass; else fail "$1: '$2' printed $n times" "stderr: $err"; fi
}

# ---- a build without MPI refuses to run under a launcher ---------------------------------------

if "$bin" sweep --help | grep -q "This build has no MPI support"; then
    run_cmd env OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=0 "$bin" sweep --vary motion.speed=1 --metrics omega1
    expect_rc "no-MPI build under a launcher, rank 0" 1
    once "no-MPI build under a launcher, rank 0" "this build of rotbeam has no MPI support"
    run_cmd env PMIX_RANK=1 "$bin" sweep --vary motion.speed=1 --metrics omega1
    expect_rc "no-MPI build under a launcher, rank 1" 1
    if [ -z "$err" ]; then pass; else fail "no-MPI build, rank 1 is not silent" "stderr: $err"; fi
    if [ "$failed" -ne 0 ]; then finish; fi
    echo "cli_sweep_mpi.sh: this build of rotbeam has no MPI support ($passed checks of its refusal passed); skipped"
    exit 77
fi
if [ -z "$mpiexec" ]; then
    echo "cli_sweep_mpi.sh: ROTBEAM_MPIEXEC is empty (the build found no mpiexec); skipped"
    exit 77
fi
if [ ! -x "$mpiexec" ]; then
    echo "cli_sweep_mpi.sh: ROTBEAM_MPIEXEC='$mpiexec' is not an executable; skipped"
    exit 77
fi

# OpenMPI refuses to run as root without these (ctest sets them; so does this for hand runs).
export OMPI_ALLOW_RUN_AS_ROOT=${OMPI_ALLOW_RUN_AS_ROOT:-1}
export OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}
export OPENBLAS_NUM_THREADS=1
# OpenMPI's own allocations are not freed at exit: no leak check for the ranks in a sanitizer
# build (the serial runs keep it). Later ASAN_OPTIONS entries win.
mpi_asan="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
# "${mpi[@]}" -np NP ARGS...: ARGS on NP ranks
mpi=(env ASAN_OPTIONS="$mpi_asan" "$mpiexec")

# ---- byte-identical CSV: a grid and a --sample study ----------------------------------------------
# Grid: 3 x 10 x 8 = 240 cases (one length fails: 80 error rows); sample: 200 cases, some with a
# negative ppf.damping (error rows). With blocks of 32 (one thread) or 64 (two threads) cases,
# several blocks per rank.

BASE=(--set model.type=simplified --set mesh.elements=4 --set ppf.enabled=true --set mef.enabled=true
      --set mef.g1=15 --set mef.g2=15 --set beam.damping_mass=1 --set initial.tip_deflection=0.01
      --set output.duration=0.3)
METRICS=(--metrics omega1,omega2,verdict,least_damping,tip_max,tip_max_late,peak_torque,settling_time,tip_max_window
         --window 0.1:0.25 --settle-fraction 0.5)
GRID=("${BASE[@]}" --vary beam.length=1,-1,1.2 --vary motion.speed=0:0.5:4.5 --vary mef.g3=0:2:14 "${METRICS[@]}")
SAMPLE=("${BASE[@]}" --sample 200 --seed 3 --vary 'beam.length=uniform(0.9,1.1)'
        --vary 'motion.speed=uniform(0,4.5)' --vary 'mef.g3=uniform(0,8)'
        --vary 'ppf.damping=normal(0.03,0.02)' "${METRICS[@]}")

for study in GRID SAMPLE; do
    declare -n args=$study
    run sweep "${args[@]}" --threads 1 -o "$tmp/$study.serial1.csv"
    expect_rc "$study serial --threads 1" 0
    rows=$(tail -n +2 "$tmp/$study.serial1.csv" | wc -l | tr -d ' ')
    errors=$(awk -F, 'NR > 1 && $NF != ""' "$tmp/$study.serial1.csv" | wc -l | tr -d ' ')
    if [ "$rows" -ge 200 ] && [ "$errors" -ge 1 ] && [ "$errors" -lt "$rows" ]; then pass; else
        fail "$study: $rows rows, $errors error rows (expected >= 200 rows, some errors)"; fi
    run sweep "${args[@]}" -o "$tmp/$study.serial.csv"
    expect_rc "$study serial, default threads" 0
    if cmp -s "$tmp/$study.serial1.csv" "$tmp/$study.serial.csv"; then pass; else
        fail "$study: serial --threads 1 and default threads differ"; fi
    run_cmd "${mpi[@]}" -np 2 "$bin" sweep "${args[@]}" -o "$tmp/$study.np2.csv"
    expect_rc "$study -np 2" 0
    once "$study -np 2 summary" "2 MPI ranks x "
    if cmp "$tmp/$study.serial1.csv" "$tmp/$study.np2.csv" >"$tmp/cmp" 2>&1; then pass; else
        fail "$study: -np 2 differs from the serial CSV" "$(cat "$tmp/cmp")"; fi
    run_cmd "${mpi[@]}" -np 2 "$bin" sweep "${args[@]}" --threads 1 -o "$tmp/$study.np2t1.csv"
    expect_rc "$study -np 2 --threads 1" 0
    once "$study -np 2 --threads 1 summary" "2 MPI ranks x 1 thread,"
    if cmp "$tmp/$study.serial1.csv" "$tmp/$study.np2t1.csv" >"$tmp/cmp" 2>&1; then pass; else
        fail "$study: -np 2 --threads 1 differs from the serial CSV" "$(cat "$tmp/cmp")"; fi
    run_cmd "${mpi[@]}" -np 3 --oversubscribe "$bin" sweep "${args[@]}" --threads 1 -o "$tmp/$study.np3.csv"
    expect_rc "$study -np 3" 0
    if cmp "$tmp/$study.serial1.csv" "$tmp/$study.np3.csv" >"$tmp/cmp" 2>&1; then pass; else
        fail "$study: -np 3 differs from the serial CSV" "$(cat "$tmp/cmp")"; fi
    unset -n args
done
# the help's MPI example (4 ranks on fewer cores: --oversubscribe), against the serial run
EXAMPLE=(--set model.type=simplified --set mesh.elements=10 --set initial.tip_deflection=0.01
         --set beam.damping_mass=1 --vary motion.speed=0:0.5:4.5 --metrics tip_max,settling_time)
run sweep "${EXAMPLE[@]}" -o "$tmp/example.serial.csv"
run_cmd "${mpi[@]}" -np 4 --oversubscribe "$bin" sweep "${EXAMPLE[@]}" -o "$tmp/example.np4.csv"
expect_rc "help example -np 4" 0
if cmp -s "$tmp/example.serial.csv" "$tmp/example.np4.csv" && ! grep -q ',inf,' "$tmp/example.np4.csv"; then
    pass; else fail "help example: -np 4 differs from the serial run, or a case did not settle"; fi
# stdout instead of -o
run_cmd "${mpi[@]}" -np 2 "$bin" sweep "${GRID[@]}"
expect_rc "-np 2 to stdout" 0
if cmp -s "$tmp/stdout" "$tmp/GRID.serial1.csv"; then pass; else fail "-np 2 to stdout differs from the serial CSV"; fi

# ---- threads per rank, the progress bar ------------------------------------------------------------
# Unbound ranks share the node's cores: on 2 ranks at most (cores / 2) threads each by default.
cores=$(nproc --all 2>/dev/null || getconf _NPROCESSORS_ONLN)
share=$((cores / 2 > 0 ? cores / 2 : 1))
run_cmd env -u OMP_NUM_THREADS "${mpi[@]}" -np 2 --bind-to none "$bin" sweep --vary motion.speed=1,2 --metrics omega1
expect_rc "-np 2 --bind-to none" 0
once "-np 2 --bind-to none: threads shared out" "2 MPI ranks x $share thread"
# mpirun passes rank 0's stderr on to the terminal it runs from: rank 0 draws the bar there
if command -v script >/dev/null 2>&1; then
    run_tty "env ASAN_OPTIONS=$mpi_asan $mpiexec -np 2 $bin sweep --set model.type=simplified \
        --set mesh.elements=30 --vary motion.speed=0:0.01:3.99 --metrics verdict -o $tmp/tty.csv"
    expect_rc "-np 2 progress bar run" 0
    if grep -aq 'sweep \[#*\.*\] *[0-9]*%  [0-9]*/400 cases  [0-9.e+]*/s  .* elapsed  .* left' "$tmp/typescript"; then
        pass; else fail "-np 2: no progress bar with cases, rate and time left on the terminal" \
        "$(tr '\r' '\n' <"$tmp/typescript" | head -n 5)"; fi
    n=$(tr '\r' '\n' <"$tmp/typescript" | grep -c '^sweep \[.*/400 cases')
    if [ "$n" -ge 1 ]; then pass; else fail "-np 2: the bar was not drawn"; fi
fi

# ---- memory does not grow with the number of cases ------------------------------------------------
# Peak resident memory of each rank (GNU time around the tool, inside mpirun, one file per rank)
# for 2 000 and 200 000 cheap cases (a 6.6 MB CSV): the same within 10 % (rows are streamed out
# block by block; holding them all would add about 40 %).
# Not in a sanitizer build: ASan's allocator keeps freed memory (quarantine, caches), its RSS
# grows with the number of allocations whatever the program holds.
if [ -x /usr/bin/time ] && ! ldd "$bin" 2>/dev/null | grep -q 'libasan'; then
    CHEAP=(--set model.type=simplified --set mesh.elements=2 --metrics omega1 --threads 1)
    rss() { # NCASES/100: the largest peak RSS [KB] over the ranks
        rm -f "$tmp"/rss.*
        "${mpi[@]}" -np 2 sh -c 'exec /usr/bin/time -f %M -o "$0.${OMPI_COMM_WORLD_RANK:-${PMIX_RANK:-0}}" "$@"' \
            "$tmp/rss" "$bin" sweep "${CHEAP[@]}" --vary beam.length=1:1:100 --vary motion.speed=1:1:"$1" \
            -o "$tmp/cheap.csv" </dev/null >/dev/null 2>&1
        cat "$tmp"/rss.* 2>/dev/null | awk '$1 + 0 > m { m = $1 + 0 } END { print m + 0 }'
    }
    small=$(rss 20)
    large=$(rss 2000)
    if [ "$(tail -n +2 "$tmp/cheap.csv" | wc -l | tr -d ' ')" = 200000 ] &&
        awk -v s="$small" -v l="$large" 'BEGIN { exit !(s > 0 && l <= 1.1 * s) }'; then pass; else
        fail "memory: peak RSS $small KB for 2000 cases, $large KB for 200000"; fi
fi

# ---- mistakes under mpirun ------------------------------------------------------------------------

run_cmd "${mpi[@]}" -np 2 "$bin" sweep --vary motion.speed=1 --metrics omega0
expect_rc "-np 2 bad metric" 2
once "-np 2 bad metric" "unknown metric 'omega0'"
run_cmd "${mpi[@]}" -np 2 "$bin" sweep --vary motion.speed=1 --metrics omega1 --threads 0
expect_rc "-np 2 --threads 0" 2
once "-np 2 --threads 0" "--threads"
run_cmd "${mpi[@]}" -np 2 "$bin" sweep --vary mef.gX=1,2 --metrics omega1
expect_rc "-np 2 unknown --vary key" 1
once "-np 2 unknown --vary key" "mef.gX"
run_cmd "${mpi[@]}" -np 2 "$bin" sweep "$tmp/missing.ini" --vary motion.speed=1 --metrics omega1
expect_rc "-np 2 missing model file" 1
once "-np 2 missing model file" "missing.ini"
run_cmd "${mpi[@]}" -np 2 "$bin" sweep "${GRID[@]}" -o "$tmp/no/such/dir/x.csv"
expect_rc "-np 2 output not creatable" 1
once "-np 2 output not creatable" "no/such/dir/x.csv"
if [ ! -e "$tmp/no" ]; then pass; else fail "-np 2 output not creatable: something was created"; fi
run_cmd "${mpi[@]}" -np 2 "$bin" sweep --help
expect_rc "-np 2 --help" 0
n=$(grep -c "^Usage: rotbeam sweep" "$tmp/stdout")
if [ "$n" -eq 1 ]; then pass; else fail "-np 2 --help: printed $n times"; fi
# the output file appears complete, written by rank 0 only: no temporary files left
run_cmd "${mpi[@]}" -np 2 "$bin" sweep "${GRID[@]}" --threads 1 -o "$tmp/final.csv"
expect_rc "-np 2 -o final.csv" 0
if [ "$(find "$tmp" -name 'final.csv*' | wc -l | tr -d ' ')" = 1 ] && cmp -s "$tmp/final.csv" "$tmp/GRID.serial1.csv"; then
    pass; else fail "-np 2: final.csv missing, different, or a temporary file left: $(ls "$tmp")"; fi

finish
