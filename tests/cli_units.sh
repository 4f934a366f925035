#!/usr/bin/env bash
# The units-in-column-names convention (docs/columns.md, issue 13.22) over the header of every
# CSV the tool writes: each column name ends in one of the unit suffixes declared below, or is
# in the declared list of dimensionless/text columns, or (sweep) is a model key SECTION.KEY
# that `rotbeam keys` lists (such a column holds that key's value, in the key's unit). The .mat
# files take their variable names from the same headers (table_csv_to_mat) and the Python
# SimulationResult columns are asserted equal to simulate's CSV header (python/tests), so the
# convention covers them too. Also: `rotbeam plot` still takes the names of earlier versions.
set -u
. "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
harness_start required "$@"
run_timeout=300

# Unit suffixes: the unit's symbols after '_', a trailing time unit dividing (rad_s = rad/s,
# rad_s2 = rad/s^2, kg_m2_s = kg m^2/s), per_X = 1/X.
SUFFIXES="_s _m _mm _rad _rad_s _rad_s2 _hz _rpm _n _n_m _j _kg_m2 _kg_m2_s _deg _db _per_s _per_m
_rad_per_m _n_m_per_rad _n_m_s_per_rad"
# Dimensionless numbers, counters, flags and text (the unit is none):
DIMENSIONLESS="case error index mode branch point rigid unstable ambiguous mac n field hub figure
control verdict run note input output lambda omega_bar axial_fraction span_fraction deflection
scale damping_ratio least_damping lowest_damping least_damping_ratio damping_ratio_lowest_modes
ppf_gain ppf_damping mef_g3 magnitude value"
# magnitude (freqresp): output per unit input, a different unit on each row (the input and
# output columns name it); value (locus): the varied key's value, in that key's unit.

run keys
keys_out=$out

# unit_ok NAME: the rule above.
unit_ok() {
    local c=$1 s
    for s in $DIMENSIONLESS; do [ "$c" = "$s" ] && return 0; done
    case $c in *.*) grep -q "^$c " <<<"$keys_out" && return 0; return 1 ;; esac
    for s in $SUFFIXES; do
        case $c in ?*"$s") return 0 ;; esac
    done
    return 1
}

# check_header WHAT FILE: every column of FILE's header follows the rule.
check_header() {
    local what=$1 file=$2 h c bad=""
    h=$(head -n 1 "$file" 2>/dev/null | tr -d '\r')
    if [ -z "$h" ]; then fail "$what: no header in '$file'"; return; fi
    IFS=, read -r -a cols <<<"$h"
    for c in "${cols[@]}"; do unit_ok "$c" || bad="$bad $c"; done
    if [ -z "$bad" ]; then pass; else fail "$what: columns without a unit suffix or declaration:$bad" "header: $h"; fi
}

# The checker itself: it must refuse the names of earlier versions.
for c in t tip_deflection hub_speed re im omega1 tip_max settling_time mef_g1 motion.bogus; do
    if unit_ok "$c"; then fail "checker accepts '$c'"; else pass; fi
done
for c in t_s hub_speed_rad_s re_per_s omega1_rad_s motion.speed x_m slope_per_m; do
    if unit_ok "$c"; then pass; else fail "checker refuses '$c'"; fi
done

SMALL=(--set mesh.elements=4 --set model.type=simplified)

run simulate "${SMALL[@]}" --set output.duration=0.05 --set initial.tip_deflection=0.01 -o "$tmp/sim.csv" -q
expect_rc "simulate" 0
check_header "simulate" "$tmp/sim.csv"
# every column of simulate is documented in its help under that name
run simulate --help
for c in $(head -n 1 "$tmp/sim.csv" | tr ',' ' '); do
    if grep -q "^  $c " <<<"$out"; then pass; else fail "simulate --help does not list column '$c'"; fi
done

run modes "${SMALL[@]}" --speeds 0,1 --count 2 -o "$tmp/modes.csv" --crossings "$tmp/cross.csv" \
    --shapes "$tmp/shapes.csv"
expect_rc "modes" 0
check_header "modes" "$tmp/modes.csv"
check_header "modes --crossings" "$tmp/cross.csv"
check_header "modes --shapes" "$tmp/shapes.csv"
for u in hz rpm; do
    run modes "${SMALL[@]}" --speeds 0,1 --count 2 --units "$u" -o "$tmp/modes_$u.csv" --crossings "$tmp/cross_$u.csv"
    expect_rc "modes --units $u" 0
    check_header "modes --units $u" "$tmp/modes_$u.csv"
    check_header "modes --units $u --crossings" "$tmp/cross_$u.csv"
done
run modes "${SMALL[@]}" --speeds 0,1 --count 2 --damping --set ppf.enabled=true -o "$tmp/damping.csv"
expect_rc "modes --damping" 0
check_header "modes --damping" "$tmp/damping.csv"

run stability "${SMALL[@]}" --set ppf.enabled=true -o "$tmp/eig.csv"
check_header "stability" "$tmp/eig.csv"

run locus "${SMALL[@]}" --set ppf.enabled=true --vary ppf.gain=0.1,0.5 -o "$tmp/locus.csv"
expect_rc "locus" 0
check_header "locus" "$tmp/locus.csv"

run freqresp "${SMALL[@]}" --freqs 1,2 -o "$tmp/fr.csv"
expect_rc "freqresp" 0
check_header "freqresp" "$tmp/fr.csv"

run sweep "${SMALL[@]}" --set output.duration=0.2 --set initial.tip_deflection=0.01 --vary motion.speed=0,1 \
    --metrics omega1,omega2,verdict,least_damping,lowest_damping,tip_max,tip_max_late,tip_max_window,peak_torque,settling_time \
    --window 0:0.1 -o "$tmp/sweep.csv" -q
expect_rc "sweep" 0
check_header "sweep" "$tmp/sweep.csv"
# --metrics takes the column names too: the same table
run sweep "${SMALL[@]}" --set output.duration=0.2 --set initial.tip_deflection=0.01 --vary motion.speed=0,1 \
    --metrics omega1_rad_s,omega2_rad_s,verdict,least_damping,lowest_damping,tip_max_m,tip_max_late_m,tip_max_window_m,peak_torque_n_m,settling_time_s \
    --window 0:0.1 -o "$tmp/sweep2.csv" -q
expect_rc "sweep, metrics by column name" 0
if cmp -s "$tmp/sweep.csv" "$tmp/sweep2.csv"; then pass; else fail "sweep: --metrics by column name gives another table"; fi

run paper "${SMALL[@]}" --speeds 4.5 -o "$tmp/paper" -q
expect_rc "paper" 0
for f in frequencies.csv summary.csv speed_4.5.csv; do check_header "paper $f" "$tmp/paper/$f"; done

# rotbeam plot: the names of earlier versions still find the renamed columns, in new files...
run plot "$tmp/sim.csv" --x t --y tip_deflection,hub_speed -o "$tmp/old_names.png"
expect_rc "plot: old names on a new file" 0
run plot "$tmp/sim.csv" --x t_s --y tip_deflection_m -o "$tmp/new_names.png"
expect_rc "plot: new names" 0
# ... and the new names find the old columns of a file written before the rename
printf 't,tip_deflection,hub_speed\n0,0.01,1\n0.1,0.005,1\n' >"$tmp/old.csv"
run plot "$tmp/old.csv" --x t_s --y tip_deflection_m -o "$tmp/old_file.png"
expect_rc "plot: new names on an old file" 0
run plot "$tmp/old.csv" --y tip_axial_m -o "$tmp/missing.png"
expect_rc "plot: a column that is in neither spelling" 1

finish
