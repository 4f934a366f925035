/*
 * sim_trace.h — test support: record every output row of a simulation (a growing array of
 * rb_sample) and run one, failing the test with the library's message. Include after <cmocka.h>.
 */
#ifndef ROTBEAM_TESTS_SIM_TRACE_H
#define ROTBEAM_TESTS_SIM_TRACE_H

#include <stdlib.h>

#include "rotbeam.h"

typedef struct trace {
    int n, cap;
    rb_sample *s;
} trace;

/* rb_sample_fn: appends the row to the trace given as user */
static inline int record(void *user, const rb_sample *s)
{
    trace *tr = user;
    if (tr->n == tr->cap) {
        tr->cap = tr->cap ? 2 * tr->cap : 1024;
        tr->s = realloc(tr->s, (size_t)tr->cap * sizeof *tr->s);
        assert_non_null(tr->s);
    }
    tr->s[tr->n++] = *s;
    return 0;
}

/* creates, runs and destroys a simulation, recording into tr; returns the status */
static inline rb_status run(const rb_params *p, const rb_sim_options *o, trace *tr, rb_error *err)
{
    rb_sim *s = NULL;
    rb_status st = rb_sim_create(p, o, &s, err);
    if (st != RB_OK) return st;
    st = rb_sim_run(s, record, tr, NULL, NULL, err);
    rb_sim_destroy(s);
    return st;
}

/* the same, failing the test when the run fails */
static inline void run_ok(const rb_params *p, const rb_sim_options *o, trace *tr)
{
    rb_error err;
    if (run(p, o, tr, &err) != RB_OK) fail_msg("simulation failed: %s", err.message);
}

#endif
