# The harness shared by the shell tests of rotbeam (tests/cli_*.sh, valgrind_cli.sh,
# fuzz_smoke.sh). Sourced, never run; each script sources it relative to its own location:
#     . "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
#     harness_start required "$@"   # or optional / none: see below
#     run_timeout=300               # optional: the time limit of one run [s], default 120
#     ...checks...
#     finish
# Every check adds 1 to passed or failed (pass / fail); a failure prints "FAIL: NAME" and maybe
# one more indented line. finish prints the closing "N passed, M failed" and exits 0 when
# nothing failed, 1 otherwise. The scripts set their own shell options (set -u).

passed=0
failed=0
run_timeout=120

# harness_start DATA ARGS...: ARGS are the script's: <rotbeam binary> [<tests/data dir>]. Sets
# bin and data, makes the temporary directory tmp (removed at exit). DATA: "required" (the data
# directory must be given and exist), "optional" (when given it must exist) or "none" (not
# looked at). A bad binary or directory is a failure: "0 passed, 1 failed" and exit 1.
harness_start() {
    local need=$1 name
    shift
    name=$(basename "$0")
    if [ -z "${1:-}" ]; then
        echo "$name: usage: $name <rotbeam binary> <tests/data dir>" >&2
        exit 1
    fi
    bin=$1
    data=${2:-}
    case $need in
    required) if [ ! -x "$bin" ] || [ ! -d "$data" ]; then harness_bad_args "$name"; fi ;;
    optional) if [ ! -x "$bin" ] || { [ -n "$data" ] && [ ! -d "$data" ]; }; then harness_bad_args "$name"; fi ;;
    none) if [ ! -x "$bin" ]; then
        echo "$name: '$bin' is not an executable"
        echo "0 passed, 1 failed"
        exit 1
    fi ;;
    *) echo "lib.sh: harness_start: unknown DATA '$need'" >&2; exit 1 ;;
    esac
    tmp=$(mktemp -d "${TMPDIR:-/tmp}/rotbeam-$(basename "$name" .sh | tr _ -).XXXXXX")
    trap 'rm -rf "$tmp"' EXIT
}
harness_bad_args() {
    echo "$1: '$bin' is not an executable or '$data' is not a directory"
    echo "0 passed, 1 failed"
    exit 1
}

# finish: the closing line; exits 0 when no check failed, else 1.
finish() {
    echo "$passed passed, $failed failed"
    [ "$failed" -eq 0 ]
    exit $?
}

pass() { passed=$((passed + 1)); }
# fail MESSAGE [DETAIL]
fail() {
    failed=$((failed + 1))
    echo "FAIL: $1"
    if [ -n "${2:-}" ]; then echo "      $2"; fi
}

# run_cmd COMMAND...: runs COMMAND (stdin from /dev/null, at most run_timeout s); sets rc, and
# out and err (stdout and stderr, also kept in $tmp/stdout and $tmp/stderr).
run_cmd() {
    timeout "$run_timeout" "$@" </dev/null >"$tmp/stdout" 2>"$tmp/stderr"
    rc=$?
    out=$(cat "$tmp/stdout")
    err=$(cat "$tmp/stderr")
}
# run ARGS...: runs the tool with ARGS, as run_cmd.
run() { run_cmd "$bin" "$@"; }
# run_tty COMMAND-LINE: runs the shell command line on a terminal of its own (script(1); stdin
# from /dev/null, at most run_timeout s); sets rc, and err to the last lines the terminal showed
# (all of them are in $tmp/typescript).
run_tty() {
    timeout "$run_timeout" script -qec "$1" "$tmp/typescript" </dev/null >/dev/null 2>&1
    rc=$?
    err=$(tr '\r' '\n' <"$tmp/typescript" 2>/dev/null | tail -n 5)
}

# expect_rc NAME CODE: the last run exited with CODE.
expect_rc() {
    if [ "$rc" -eq "$2" ]; then pass; else fail "$1: exit status $rc, expected $2" "stderr: $err"; fi
}
# expect_eq NAME GOT WANTED
expect_eq() {
    if [ "$2" = "$3" ]; then pass; else fail "$1: got '$2', expected '$3'"; fi
}
# expect_in NAME TEXT FIXED-STRING: TEXT contains FIXED-STRING.
expect_in() {
    if grep -qF -- "$3" <<<"$2"; then pass; else fail "$1: lacks '$3'" "$(head -c 600 <<<"$2")"; fi
}
# expect_err NAME TEXT...: the last run's stderr contains every TEXT (fixed strings), one check each.
expect_err() {
    local name=$1 t
    shift
    for t in "$@"; do
        if grep -qF -- "$t" "$tmp/stderr"; then pass; else fail "$name: stderr lacks '$t'" "stderr: $err"; fi
    done
}
# expect_out NAME TEXT...: the last run's stdout contains every TEXT (fixed strings), one check each.
expect_out() {
    local name=$1 t
    shift
    for t in "$@"; do
        if grep -qF -- "$t" "$tmp/stdout"; then pass; else fail "$name: stdout lacks '$t'" "$(tail -n 5 "$tmp/stdout")"; fi
    done
}
# usage_error NAME TEXT ARGS...: runs the tool with ARGS: exit status 2, TEXT on stderr, nothing
# on stdout (three checks).
usage_error() {
    local name=$1 text=$2
    shift 2
    run "$@"
    expect_rc "$name" 2
    expect_err "$name" "$text"
    expect_eq "$name: stdout" "$out" ""
}
# expect_awk NAME FILE PROGRAM: PROGRAM (awk -F,) sets bad=1 on a bad row of FILE; a missing
# FILE fails too.
expect_awk() {
    if awk -F, "$3"' END { exit bad }' "$2" 2>/dev/null; then pass; else
        fail "$1" "$(head -n 4 "$2" 2>&1 | cut -c 1-200)"
    fi
}

# expect_absent NAME PATH: PATH does not exist.
expect_absent() {
    if [ ! -e "$2" ]; then pass; else fail "$1: '$2' exists"; fi
}
# no_temp NAME PATH: no temporary PATH.tmp.* (of an atomic write) is left.
no_temp() {
    if compgen -G "$2.tmp.*" >/dev/null; then fail "$1: temporary file left: $(compgen -G "$2.tmp.*")"; else pass; fi
}

rows_in() { tail -n +2 "$1" 2>/dev/null | grep -c .; }                   # data rows of a CSV file
magic_of() { head -c 4 "$1" 2>/dev/null | od -An -tx1 | tr -d ' \n'; } # first 4 bytes, hex
# shellcheck disable=SC2034 # for the scripts
PNG_MAGIC=89504e47 # magic_of a PNG file
