#!/usr/bin/env bash
# .mat output of linearize, modes and simulate (libmatio, MAT version 5): Octave reads every file
# and finds the numbers of the CSV files of the same runs (to 4 eps: Octave's text reading is not
# always correctly rounded); text columns are cell arrays; linearize's A, B, C, D have their
# sizes and the names; a simulation stopped early keeps NAME.partial.mat with the rows so far.
# Skipped with a message when octave-cli is absent (CI installs it).
# Usage: bash tests/cli_mat.sh <path-to-rotbeam> [<tests/data dir>]
set -u

# shellcheck source-path=SCRIPTDIR source=lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
harness_start optional "$@"
run_timeout=300
SIMPLE=(--set model.type=simplified --set mesh.elements=3)

run linearize "${SIMPLE[@]}" -o "$tmp/plant"
expect_rc "linearize dir" 0
run linearize "${SIMPLE[@]}" -o "$tmp/plant.mat"
expect_rc "linearize mat" 0
no_temp "linearize mat" "$tmp/plant.mat"
run modes --speeds 0,1,2 --count 3 -o "$tmp/modes.csv"
expect_rc "modes csv" 0
run modes --speeds 0,1,2 --count 3 -o "$tmp/modes.mat"
expect_rc "modes mat" 0
SIM=(--set model.type=simplified --set mesh.elements=4 --set output.duration=0.5 --set ppf.enabled=true -q)
run simulate "${SIM[@]}" -o "$tmp/run.csv"
expect_rc "simulate csv" 0
run simulate "${SIM[@]}" -o "$tmp/run.mat"
expect_rc "simulate mat" 0
no_temp "simulate mat" "$tmp/run.mat"
run simulate "${SIM[@]}" --set solver.max_steps=3 --set output.step=0.1 -o "$tmp/stop.csv"
expect_rc "simulate stopped, csv" 4
run simulate "${SIM[@]}" --set solver.max_steps=3 --set output.step=0.1 -o "$tmp/stop.mat"
expect_rc "simulate stopped, mat" 4
expect_err "simulate stopped, mat: where" "stop.partial.mat"
expect_absent "simulate stopped: no stop.mat" "$tmp/stop.mat"

if ! command -v octave-cli >/dev/null 2>&1; then
    echo "SKIP: octave-cli not found: the .mat files are not read back (scripts/setup.sh installs octave)"
    finish
fi
cat >"$tmp/check.m" <<OCT
function ok = same(a, b)
  ok = isequal(size(a), size(b)) && all(a(:) == b(:) | abs(a(:) - b(:)) <= 4 * eps * abs(b(:)));
end
function ok = table_ok(matfile, csvfile)
  d = load(matfile); fid = fopen(csvfile); names = strsplit(fgetl(fid), ','); fclose(fid);
  num = dlmread(csvfile, ',', 1, 0); ok = isequal(sort(fieldnames(d)), sort(names(:)));
  for k = 1:numel(names)
    v = d.(names{k});
    if iscell(v), ok = ok && numel(v) == rows(num); else, ok = ok && same(v, num(:, k)); end
  end
end
p = load('$tmp/plant.mat');
ok = same(p.A, csvread('$tmp/plant/A.csv')) && same(p.B, csvread('$tmp/plant/B.csv')) ...
  && same(p.C, csvread('$tmp/plant/C.csv')) && same(p.D, csvread('$tmp/plant/D.csv')) ...
  && isequal(p.input_names, {'hub_torque'; 'piezo_moment'}) && iscell(p.state_names) ...
  && numel(p.state_names) == rows(p.A) && strcmp(p.state_names{end}, 'dalpha/dt') && numel(p.output_names) == 3;
printf('%d\n', ok);
printf('%d\n', table_ok('$tmp/modes.mat', '$tmp/modes.csv'));
m = load('$tmp/modes.mat'); printf('%d\n', iscell(m.field) && strcmp(m.field{1}, 'transverse'));
s = load('$tmp/run.mat'); printf('%d %d\n', table_ok('$tmp/run.mat', '$tmp/run.csv'), numel(fieldnames(s)));
printf('%d\n', table_ok('$tmp/stop.partial.mat', '$tmp/stop.csv.partial'));
OCT
run_cmd octave-cli -q --no-gui "$tmp/check.m"
expect_eq "octave: linearize plant.mat = the CSV matrices, names" "$(sed -n 1p "$tmp/stdout")" 1
expect_eq "octave: modes.mat = modes.csv" "$(sed -n 2p "$tmp/stdout")" 1
expect_eq "octave: modes field is a cell array" "$(sed -n 3p "$tmp/stdout")" 1
expect_eq "octave: run.mat = run.csv, 15 variables" "$(sed -n 4p "$tmp/stdout")" "1 15"
expect_eq "octave: stop.partial.mat = stop.csv.partial" "$(sed -n 5p "$tmp/stdout")" 1
finish
