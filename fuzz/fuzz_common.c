/* Shared helpers of the fuzz targets (see fuzz_common.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"

void fuzz_fail(const char *what, const char *detail)
{
    fprintf(stderr, "fuzz invariant violated: %s: %s\n", what, detail ? detail : "");
    abort();
}

void fuzz_check_error(const char *what, rb_status s, const rb_error *err)
{
    if (s == RB_OK) {
        if (err->status != RB_OK)
            fuzz_fail(what, "returned RB_OK but err->status is not RB_OK");
        return;
    }
    if (s > 0 || rb_status_name(s) == NULL || strcmp(rb_status_name(s), "RB_UNKNOWN_STATUS") == 0)
        fuzz_fail(what, "unknown status code");
    if (err->status != s)
        fuzz_fail(what, "err->status differs from the returned status");
    const char *nul = memchr(err->message, '\0', sizeof err->message);
    if (!nul)
        fuzz_fail(what, "message not NUL-terminated within RB_ERROR_MESSAGE_SIZE");
    if (nul == err->message)
        fuzz_fail(what, "empty message on failure");
    for (const char *c = err->message; c < nul; c++) {
        if ((unsigned char)*c < 0x20 || *c == 0x7f)
            fuzz_fail(what, "message is not a single line (control character)");
    }
}

char *fuzz_strndup(const uint8_t *data, size_t size)
{
    char *s = malloc(size + 1);
    if (!s)
        fuzz_fail("fuzz_strndup", "out of memory");
    if (size)
        memcpy(s, data, size);
    s[size] = '\0';
    return s;
}

int fuzz_names_device(const uint8_t *data, size_t size)
{
    static const char *const bad[] = {"/dev", "/proc", "/sys"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        size_t n = strlen(bad[k]);
        for (size_t i = 0; i + n <= size; i++) {
            if (memcmp(data + i, bad[k], n) == 0)
                return 1;
        }
    }
    return 0;
}

int fuzz_resolve(const rb_model *m, rb_params *p, rb_sim_options *o)
{
    int ok = 0;
    rb_error err = {RB_OK, ""};
    rb_status s = rb_model_params(m, p, &err);
    fuzz_check_error("rb_model_params", s, &err);
    if (s == RB_OK) {
        rb_error e2 = {RB_OK, ""};
        if (rb_params_check(p, &e2) != RB_OK)
            fuzz_fail("rb_model_params", "result fails rb_params_check");
        /* Not checked: a finite time scale. Accepted extremes such as beam.length = 1e108
         * overflow rb_params_time_scale to inf (a range question, reported, not a crash). */
        ok |= 1;
    }
    memset(&err, 0, sizeof err);
    s = rb_model_sim_options(m, o, &err);
    fuzz_check_error("rb_model_sim_options", s, &err);
    if (s == RB_OK) {
        rb_error e2 = {RB_OK, ""};
        if (rb_sim_options_check(o, &e2) != RB_OK)
            fuzz_fail("rb_model_sim_options", "result fails rb_sim_options_check");
        if ((o->torque_t == NULL) != (o->torque_n == 0) || (o->torque_t && o->torque_n < 2))
            fuzz_fail("rb_model_sim_options", "inconsistent torque table");
        for (int i = 1; i < o->torque_n; i++) {
            if (!(o->torque_t[i] > o->torque_t[i - 1]) || !isfinite(o->torque_v[i]))
                fuzz_fail("rb_model_sim_options", "torque table not increasing or not finite");
        }
        ok |= 2;
    }
    return ok;
}
