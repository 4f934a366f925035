/*
 * rb_analysis_options: the analyses take the operating point and the controllers, not a run.
 *  1. The delay rule (RB_DELAY_ROUND_TOL): a digital loop whose delay is within 1e-6 sample
 *     periods of a whole number of periods has exactly the eigenvalues of that whole number;
 *     farther off (1e-3 periods) it does not (the rule is not wider than stated).
 *  2. The simulation applies the same rule: a run with delay T - 1e-10 s (T = 0.01 s) gives
 *     every row bit for bit as the run with delay T, and delay 1e-10 s as delay 0; with the old
 *     duration-based tolerance (1e-12 output.duration = 5e-13 s here) they were separate events.
 *  3. The hub of the operating point: rb_sim_options_analysis maps motion.profile = torque to a
 *     free hub (a rigid-body eigenvalue, finite effective inertia below I_h + I_b) and constant
 *     or spin-up to a prescribed one (NaN); a spin-up's operating point is its final speed.
 *  4. Run settings do not enter: a stability analysis from options that differ in every run
 *     setting (duration, step, tolerances, pluck, method) equals the one from the defaults.
 *  5. rb_stability_largest_g3 reports "unstable already at g3 = 0" as a finding (RB_OK, NaN).
 *  6. rb_analysis_options_check names the key of a bad value.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rotbeam.h"

/* A digital PPF loop at rest (as test_locus.c's delay locus): 4 elements, light stiffness damping. */
static void digital_ppf(rb_params *p, rb_analysis_options *a, double delay)
{
    rb_params_default(p);
    p->elements = 4;
    p->damping_stiffness = 1e-4;
    rb_analysis_options_default(a);
    a->model = RB_MODEL_SIMPLIFIED;
    a->speed = 0.0;
    a->control.ppf_enabled = 1;
    a->control.ppf_gain = 0.8;
    a->control.ppf_damping = 0.3;
    a->control.sample_time = 0.01;
    a->control.delay = delay;
}

/* the eigenvalues (re, im pairs) of the loop; returns their count */
static int eigenvalues(const rb_params *p, const rb_analysis_options *a, double *out, int cap)
{
    rb_stability *s = NULL;
    rb_error err = {0};
    rb_status st = rb_stability_create(p, a, &s, &err);
    if (st != RB_OK) print_message("%s\n", err.message);
    assert_int_equal(st, RB_OK);
    const int n = rb_stability_count(s);
    assert_true(n > 0 && n <= cap);
    for (int k = 0; k < n; k++) {
        rb_eigenvalue e;
        assert_int_equal(rb_stability_get(s, k, &e), RB_OK);
        out[2 * k] = e.re;
        out[2 * k + 1] = e.im;
    }
    rb_stability_destroy(s);
    return n;
}

static void test_delay_rule(void **state)
{
    (void)state;
    rb_params p;
    rb_analysis_options a;
    double e1[400], e2[400];
    const double T = 0.01;
    digital_ppf(&p, &a, T);
    const int n1 = eigenvalues(&p, &a, e1, 200);
    digital_ppf(&p, &a, T * (1 - 1e-8)); /* within RB_DELAY_ROUND_TOL: one whole period */
    assert_int_equal(eigenvalues(&p, &a, e2, 200), n1);
    assert_memory_equal(e1, e2, sizeof(double) * 2 * (size_t)n1);
    digital_ppf(&p, &a, T * (1 + 1e-8));
    assert_int_equal(eigenvalues(&p, &a, e2, 200), n1);
    assert_memory_equal(e1, e2, sizeof(double) * 2 * (size_t)n1);
    digital_ppf(&p, &a, T * (1 - 1e-3)); /* outside it: m = 0, delta = 0.999 T */
    const int n3 = eigenvalues(&p, &a, e2, 200);
    double diff = n3 != n1 ? INFINITY : 0.0;
    for (int k = 0; n3 == n1 && k < 2 * n1; k++) diff = fmax(diff, fabs(e1[k] - e2[k]));
    print_message("delay T (1 - 1e-3) vs T: largest eigenvalue change %.3g 1/s\n", diff);
    assert_true(diff > 1e-9);
}

typedef struct rows {
    long n;
    double v[200][4];
} rows;

static int keep(void *user, const rb_sample *s)
{
    rows *r = user;
    if (r->n < 200) {
        r->v[r->n][0] = s->t;
        r->v[r->n][1] = s->tip_deflection;
        r->v[r->n][2] = s->ppf_moment;
        r->v[r->n][3] = s->filter_state;
    }
    r->n++;
    return 0;
}

static void run(double delay, rows *r)
{
    rb_params p;
    rb_analysis_options a;
    digital_ppf(&p, &a, 0.0);
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = a.model;
    o.speed = 0.0;
    o.control = a.control;
    o.control.delay = delay;
    o.tip_deflection = 0.01;
    o.duration = 0.5;
    o.step = 0.01;
    rb_sim *s = NULL;
    rb_error err = {0};
    memset(r, 0, sizeof *r);
    assert_int_equal(rb_sim_create(&p, &o, &s, &err), RB_OK);
    rb_status st = rb_sim_run(s, keep, r, NULL, NULL, &err);
    if (st != RB_OK) print_message("%s\n", err.message);
    assert_int_equal(st, RB_OK);
    rb_sim_destroy(s);
    assert_int_equal(r->n, 51);
}

static void test_simulation_same_rule(void **state)
{
    (void)state;
    static rows a, b;
    run(0.01, &a);
    run(0.01 - 1e-10, &b);
    assert_memory_equal(a.v, b.v, sizeof a.v);
    run(0.0, &a);
    run(1e-10, &b);
    assert_memory_equal(a.v, b.v, sizeof a.v);
    run(0.005, &b); /* a real half-period delay changes the response */
    double d = 0;
    for (int k = 0; k < 51; k++) d = fmax(d, fabs(a.v[k][1] - b.v[k][1]));
    print_message("delay 0.005 s vs 0: largest tip difference %.3g m\n", d);
    assert_true(d > 1e-9);
}

static void test_hub_of_operating_point(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 6;
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_SIMPLIFIED;
    o.profile = RB_MOTION_SPINUP;
    o.speed = 2.5;
    rb_analysis_options a;
    rb_sim_options_analysis(&o, &a);
    assert_int_equal(a.hub, RB_HUB_CLAMPED);
    assert_true(a.speed == 2.5 && a.model == RB_MODEL_SIMPLIFIED);
    rb_stability *s = NULL;
    assert_int_equal(rb_stability_create(&p, &a, &s, NULL), RB_OK);
    assert_true(isnan(rb_stability_effective_inertia(s)));
    rb_stability_destroy(s);
    o.profile = RB_MOTION_TORQUE;
    rb_sim_options_analysis(&o, &a);
    assert_int_equal(a.hub, RB_HUB_FREE);
    assert_int_equal(rb_stability_create(&p, &a, &s, NULL), RB_OK);
    const double J = rb_stability_effective_inertia(s), Jrigid = p.hub.inertia + rb_params_beam_inertia(&p);
    print_message("free hub: effective inertia %.6g, I_h + I_b = %.6g kg m^2\n", J, Jrigid);
    assert_true(J > 0 && J < Jrigid);
    int rigid = 0;
    for (int k = 0; k < rb_stability_count(s); k++) {
        rb_eigenvalue e;
        rb_stability_get(s, k, &e);
        rigid += e.rigid;
    }
    assert_true(rigid >= 1);
    rb_stability_destroy(s);
}

static void test_run_settings_do_not_enter(void **state)
{
    (void)state;
    rb_params p;
    rb_analysis_options a;
    double e1[400], e2[400];
    digital_ppf(&p, &a, 0.004);
    a.control.mef_enabled = 1;
    a.control.mef_g1 = 5;
    a.control.mef_g2 = 2;
    a.speed = 1.0;
    const int n1 = eigenvalues(&p, &a, e1, 200);
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = a.model;
    o.speed = a.speed;
    o.control = a.control;
    o.duration = 1234.5;
    o.step = 0.5;
    o.rtol = 1e-3;
    o.atol = 1e-3;
    o.tip_deflection = 0.05;
    o.max_steps = 7;
    o.method = RB_METHOD_BDF;
    o.spinup_time = 3;
    o.profile = RB_MOTION_SPINUP;
    rb_analysis_options b;
    rb_sim_options_analysis(&o, &b);
    assert_int_equal(eigenvalues(&p, &b, e2, 200), n1);
    assert_memory_equal(e1, e2, sizeof(double) * 2 * (size_t)n1);
}

static void test_largest_g3_finding(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 6;
    rb_analysis_options a;
    rb_analysis_options_default(&a);
    a.model = RB_MODEL_SIMPLIFIED;
    a.speed = 1.0;
    a.control.mef_enabled = 1;
    a.control.mef_g1 = 10;
    a.control.mef_g2 = -5; /* negative rate feedback: the rigid hub mode is unstable */
    rb_stability *s = NULL;
    assert_int_equal(rb_stability_create(&p, &a, &s, NULL), RB_OK);
    assert_int_equal(rb_stability_verdict(s), RB_UNSTABLE);
    rb_stability_destroy(s);
    double g3 = 0;
    rb_error err = {0};
    assert_int_equal(rb_stability_largest_g3(&p, &a, 10.0, &g3, &err), RB_OK);
    assert_true(isnan(g3));
    /* a bad upper end is an error, not the finding */
    assert_int_equal(rb_stability_largest_g3(&p, &a, -1.0, &g3, &err), RB_ERR_RANGE);
}

static void test_check_names_keys(void **state)
{
    (void)state;
    rb_analysis_options a;
    rb_error err = {0};
    rb_analysis_options_default(&a);
    assert_int_equal(rb_analysis_options_check(&a, &err), RB_OK);
    a.speed = NAN;
    assert_int_equal(rb_analysis_options_check(&a, &err), RB_ERR_RANGE);
    assert_non_null(strstr(err.message, "motion.speed"));
    rb_analysis_options_default(&a);
    a.hub = (rb_hub_bc)7;
    assert_int_equal(rb_analysis_options_check(&a, &err), RB_ERR_INVALID);
    rb_analysis_options_default(&a);
    a.control.delay = 0.1;
    assert_int_equal(rb_analysis_options_check(&a, &err), RB_ERR_INVALID);
    assert_non_null(strstr(err.message, "control.delay"));
    rb_analysis_options_default(&a);
    a.model = (rb_dyn_model)9;
    assert_int_equal(rb_analysis_options_check(&a, &err), RB_ERR_INVALID);
    assert_non_null(strstr(err.message, "model.type"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_delay_rule),
        cmocka_unit_test(test_simulation_same_rule),
        cmocka_unit_test(test_hub_of_operating_point),
        cmocka_unit_test(test_run_settings_do_not_enter),
        cmocka_unit_test(test_largest_g3_finding),
        cmocka_unit_test(test_check_names_keys),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
