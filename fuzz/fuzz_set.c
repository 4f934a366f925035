/*
 * fuzz_set — libFuzzer target for the command-line value paths:
 *   - every line of the input as one `--set` assignment, rb_model_set(m, line, &err), into one
 *     model (as repeated --set options are), then the whole input as a single assignment
 *     (line ends and all: the message must still be one line), then params and sim options;
 *   - every line and the whole input through the CLI's args_parse_double and
 *     args_parse_speeds (cli/args.c), with their contracts checked.
 * Relative torque_file paths are read from the current directory; inputs naming /dev, /proc or
 * /sys are skipped (see fuzz_common.h).
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "fuzz_common.h"
#include "rotbeam.h"

/* Per-line speed lists get a smaller limit than the CLI's so that a many-line input of big
 * ranges stays fast; the whole input is parsed with the CLI's own ARGS_MAX_SPEEDS. */
#define LINE_MAX_SPEEDS 2000

static void check_double(const char *text)
{
    double v = 12345.0;
    int r = args_parse_double(text, &v);
    if (r == 0) {
        if (!isfinite(v))
            fuzz_fail("args_parse_double", "accepted a non-finite value");
        if (!text[0] || text[0] == ' ' || text[0] == '\t' || text[0] == '\n')
            fuzz_fail("args_parse_double", "accepted empty or blank-led text");
    } else if (r != -1) {
        fuzz_fail("args_parse_double", "returned neither 0 nor -1");
    } else if (v != 12345.0) {
        fuzz_fail("args_parse_double", "changed *out on failure");
    }
}

static void check_speeds(const char *text, int max_count)
{
    static double sentinel;
    double *v = &sentinel; /* must become NULL or a list */
    int n = -7;
    char err[256];
    memset(err, 'x', sizeof err);
    int r = args_parse_speeds(text, max_count, &v, &n, err, sizeof err);
    if (r == 0) {
        if (!v || n < 1 || n > max_count)
            fuzz_fail("args_parse_speeds", "success without a list of 1..max_count speeds");
        for (int i = 0; i < n; i++) {
            if (!isfinite(v[i]) || v[i] < 0 || signbit(v[i]))
                fuzz_fail("args_parse_speeds", "a speed that is not finite and >= +0");
        }
        free(v);
    } else if (r != -1) {
        fuzz_fail("args_parse_speeds", "returned neither 0 nor -1");
    } else {
        if (v != NULL || n != 0)
            fuzz_fail("args_parse_speeds", "failure without *out = NULL and *count = 0");
        const char *nul = memchr(err, '\0', sizeof err);
        if (!nul || nul == err)
            fuzz_fail("args_parse_speeds", "failure without a NUL-terminated, non-empty reason");
    }
}

static void set_one(rb_model *m, const char *assignment)
{
    rb_error err;
    memset(&err, 0x55, sizeof err);
    rb_status s = rb_model_set(m, assignment, &err);
    fuzz_check_error("rb_model_set", s, &err);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (fuzz_names_device(data, size))
        return -1;
    char *text = fuzz_strndup(data, size); /* an embedded NUL ends the text, as in argv */
    size_t len = strlen(text);
    char *lines = fuzz_strndup((const uint8_t *)text, len);

    rb_model *m = NULL;
    rb_error err = {RB_OK, ""};
    rb_status s = rb_model_create(&m, &err);
    fuzz_check_error("rb_model_create", s, &err);

    for (char *line = lines, *next; line; line = next) {
        char *nl = strchr(line, '\n');
        next = nl ? nl + 1 : NULL;
        if (nl)
            *nl = '\0';
        if (m)
            set_one(m, line);
        check_double(line);
        check_speeds(line, LINE_MAX_SPEEDS);
    }
    if (m) {
        if (strchr(text, '\n'))
            set_one(m, text);
        rb_params p;
        rb_sim_options o;
        (void)fuzz_resolve(m, &p, &o);
        rb_model_destroy(m);
    }
    check_double(text);
    check_speeds(text, ARGS_MAX_SPEEDS);
    free(lines);
    free(text);
    return 0;
}
