#!/usr/bin/env bash
# Tests of `rotbeam locus` and `rotbeam modes --damping`: command-line errors (exit 2), a key that does not change the loop and
# an unknown key (exit 1, nothing written), and the stability boundary of the paper's case 2 in
# mef.g3: between 24 and 25 (the effective hub inertia I_h + I_b - (1 + g3) C_v M^-1 C_v^T
# vanishes near I_h/I_b = 24.7, NOTES.md); the library value is checked against
# rb_stability_largest_g3 in tests/test_locus.c.
# Usage: bash tests/cli_locus.sh <path-to-rotbeam> [<tests/data dir>]
set -u

# shellcheck source-path=SCRIPTDIR source=lib.sh
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
harness_start optional "$@"
run_timeout=300
CASE2=(--set model.type=simplified --set mesh.elements=10 --set motion.speed=0.3 --set ppf.enabled=true
    --set mef.enabled=true --set mef.g1=90 --set mef.g2=30)

usage_error "no vary" "the key to vary is missing" locus "${CASE2[@]}"
usage_error "bad vary" "expected SECTION.KEY=LIST" locus "${CASE2[@]}" --vary g3=1,2
usage_error "one value" "a locus needs at least 2 values" locus "${CASE2[@]}" --vary mef.g3=1
usage_error "not increasing" "the values must increase strictly" locus "${CASE2[@]}" --vary mef.g3=3,1
usage_error "decreasing range (sweep's syntax, then the locus's order)" "the values must increase strictly" \
    locus "${CASE2[@]}" --vary mef.g3=30:-5:0
usage_error "sweep's range message" "'1:2' is not a range start:step:stop" locus "${CASE2[@]}" --vary mef.g3=1:2
usage_error "sweep's empty item" "an empty item" locus "${CASE2[@]}" --vary mef.g3=1,,2
usage_error "bad modes" "invalid value '0' for --modes" locus "${CASE2[@]}" --vary mef.g3=1,2 --modes 0
run locus "${CASE2[@]}" --vary output.duration=1,2,3 -o "$tmp/l.csv" --plot "$tmp/l.png"
expect_rc "key not in the loop" 1
expect_err "key not in the loop" "does not change the closed loop"
expect_absent "key not in the loop: no csv" "$tmp/l.csv"
expect_absent "key not in the loop: no plot" "$tmp/l.png"
run locus "${CASE2[@]}" --vary mef.bogus=1,2 -o "$tmp/l.csv"
expect_rc "unknown key" 1
expect_err "unknown key" "mef.bogus"
expect_absent "unknown key: no csv" "$tmp/l.csv"

run locus "${CASE2[@]}" --vary mef.g3=0:5:30 --modes 3 -o "$tmp/l.csv" --plot "$tmp/l.png"
expect_rc "g3 locus" 0
expect_eq "rows" "$(rows_in "$tmp/l.csv")" $((7 * 3))
expect_eq "header" "$(head -n 1 "$tmp/l.csv")" "value,branch,re_per_s,im_per_s,frequency_rad_s,damping_ratio,unstable,mac"
expect_awk "mac: nan at the first value, in [0, 1] after" "$tmp/l.csv" \
    'NR > 1 && $1 == 0 && $8 != "nan" { bad = 1 } NR > 1 && $1 > 0 && $8 != "nan" && ($8 < 0 || $8 > 1) { bad = 1 }'
expect_out "crossing printed with its branch" "crosses"
b=$(awk '/stability boundary at/ { print $5 }' "$tmp/stdout")
if awk -v b="$b" 'BEGIN { exit !(b > 24 && b < 25) }'; then pass; else fail "boundary $b not in (24, 25)" "$out"; fi
expect_out "unstable above" "(unstable above;"
expect_eq "plot is a PNG" "$(magic_of "$tmp/l.png")" "$PNG_MAGIC"
expect_awk "stable rows below the boundary" "$tmp/l.csv" 'NR > 1 && $1 < 24 && $7 != 0 { bad = 1 } NR > 1 && $1 > 25 && $7 != 1 { bad = 1 }'

# ---- modes --damping: each branch point is an eigenvalue that `rotbeam stability` reports ------
usage_error "damping: speeds not increasing" "--damping needs strictly increasing speeds" modes --damping \
    "${CASE2[@]}" --speeds 1,0.5
usage_error "damping: with --hub" "not with --hub, --plane or --model" modes --damping --hub free --speeds 0,1
run modes --damping "${CASE2[@]}" --set mef.g3=10 --speeds 0,1.5,3 --count 3 -o "$tmp/d.csv" --plot "$tmp/d.png"
expect_rc "damping" 0
expect_eq "damping: header" "$(head -n 1 "$tmp/d.csv")" "speed_rad_s,branch,frequency_rad_s,damping_ratio,re_per_s"
expect_eq "damping: rows" "$(rows_in "$tmp/d.csv")" 9
expect_eq "damping: plot is a PNG" "$(magic_of "$tmp/d.png")" "$PNG_MAGIC"
run stability "${CASE2[@]}" --set mef.g3=10 --set motion.speed=3 --all -o "$tmp/eig.csv"
awk -F, 'NR > 1 && $1 == 3 { print $5 }' "$tmp/d.csv" >"$tmp/re3"
expect_eq "damping: 3 branches at 3 rad/s" "$(grep -c . "$tmp/re3")" 3
while read -r re; do
    if awk -F, -v re="$re" 'NR > 1 && $2 == re { found = 1 } END { exit !found }' "$tmp/eig.csv"; then pass; else
        fail "damping: Re = $re at 3 rad/s is no eigenvalue of 'rotbeam stability'"
    fi
done <"$tmp/re3"
finish
