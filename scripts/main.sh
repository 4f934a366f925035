#!/usr/bin/env bash
# Sets everything up and runs the main job: the Campbell diagram of the paper's hub-beam system
# (Table 1), written to out/ (CSV and PNG). This is the README's first quick-start command.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$here/scripts/setup.sh"
build=${ROTBEAM_BUILD_DIR:-$here/build}
out=${1:-$here/out}
mkdir -p "$out"
"$build/rotbeam" modes --speeds 0:0.1:6 --count 5 -o "$out/campbell.csv" --plot "$out/campbell.png"
"$build/rotbeam" modes --hub free --speeds 0:0.1:6 --count 5 -o "$out/campbell_free.csv" --plot "$out/campbell_free.png"
echo "wrote $out/campbell.csv $out/campbell.png $out/campbell_free.csv $out/campbell_free.png"
"$build/rotbeam" modes
