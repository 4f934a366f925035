/*
 * Thread safety: several simulations and modal sweeps run concurrently in threads give results
 * bit-identical to the same runs done one after the other (no shared mutable state).
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "rotbeam.h"
#include "analysis_of.h"

enum { NJOBS = 6, MAXROWS = 512 };

typedef struct job {
    int kind; /* 0 simulation, 1 Campbell sweep, 2 stability */
    int variant;
    int n;
    double out[MAXROWS];
    rb_status st;
} job;

static int record(void *user, const rb_sample *s)
{
    job *j = user;
    if (j->n < MAXROWS) j->out[j->n++] = s->tip_deflection + 1e3 * s->hub_speed + s->root_moment;
    return 0;
}

static void *work(void *arg)
{
    job *j = arg;
    rb_params p;
    rb_params_default(&p);
    p.elements = 6 + j->variant;
    j->n = 0;
    if (j->kind == 0) {
        rb_sim_options o;
        rb_sim_options_default(&o);
        o.model = j->variant % 2 ? RB_MODEL_FULL : RB_MODEL_SIMPLIFIED;
        o.profile = j->variant % 3 == 0 ? RB_MOTION_TORQUE : RB_MOTION_CONSTANT;
        o.speed = 1.0 + j->variant;
        o.torque = 0.5;
        o.tip_deflection = 0.005;
        o.duration = 1.0;
        o.step = 0.01;
        o.control.ppf_enabled = j->variant % 2;
        o.control.ppf_gain = 0.5;
        rb_sim *s = NULL;
        j->st = rb_sim_create(&p, &o, &s, NULL);
        if (j->st == RB_OK) j->st = rb_sim_run(s, record, j, NULL, NULL, NULL);
        rb_sim_destroy(s);
    } else if (j->kind == 1) {
        rb_modal_options o;
        rb_modal_options_default(&o);
        o.hub = j->variant % 2 ? RB_HUB_FREE : RB_HUB_CLAMPED;
        o.model = j->variant % 3 == 2 ? RB_MODEL_FULL : RB_MODEL_SIMPLIFIED;
        double speeds[40];
        for (int i = 0; i < 40; i++) speeds[i] = 0.1 * i;
        rb_campbell *c = NULL;
        j->st = rb_campbell_create(&p, &o, speeds, 40, NULL, NULL, &c, NULL);
        for (int i = 0; j->st == RB_OK && i < 40; i++)
            for (int k = 0; k < o.count; k++) {
                rb_mode_point pt;
                rb_campbell_get(c, i, k, &pt);
                if (j->n < MAXROWS) j->out[j->n++] = pt.omega + pt.branch;
            }
        rb_campbell_destroy(c);
    } else {
        rb_sim_options o;
        rb_sim_options_default(&o);
        o.model = RB_MODEL_SIMPLIFIED;
        o.speed = 0.5 * j->variant;
        o.control.ppf_enabled = 1;
        o.control.mef_enabled = 1;
        o.control.mef_g1 = 10;
        o.control.mef_g2 = 5;
        o.control.mef_g3 = 2.0 * j->variant;
        rb_stability *s = NULL;
        j->st = rb_stability_create(&p, ANALYSIS(&o), &s, NULL);
        for (int i = 0; j->st == RB_OK && i < rb_stability_count(s) && j->n < MAXROWS; i++) {
            rb_eigenvalue ev;
            rb_stability_get(s, i, &ev);
            j->out[j->n++] = ev.re + ev.im;
        }
        rb_stability_destroy(s);
    }
    return NULL;
}

static void test_concurrent_equals_sequential(void **state)
{
    (void)state;
    static job seq[3 * NJOBS], par[3 * NJOBS];
    for (int i = 0; i < 3 * NJOBS; i++) {
        seq[i].kind = par[i].kind = i % 3;
        seq[i].variant = par[i].variant = i / 3;
    }
    for (int i = 0; i < 3 * NJOBS; i++) work(&seq[i]);
    pthread_t th[3 * NJOBS];
    for (int i = 0; i < 3 * NJOBS; i++) assert_int_equal(pthread_create(&th[i], NULL, work, &par[i]), 0);
    for (int i = 0; i < 3 * NJOBS; i++) pthread_join(th[i], NULL);
    for (int i = 0; i < 3 * NJOBS; i++) {
        assert_int_equal(seq[i].st, RB_OK);
        assert_int_equal(par[i].st, RB_OK);
        assert_int_equal(seq[i].n, par[i].n);
        assert_true(seq[i].n > 0);
        assert_memory_equal(seq[i].out, par[i].out, (size_t)seq[i].n * sizeof(double));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_concurrent_equals_sequential)};
    return cmocka_run_group_tests_name("threads", tests, NULL, NULL);
}
