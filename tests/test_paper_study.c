/*
 * The paper's study as library steps (rb_paper_*, src/study/) and the oscillation measure
 * rb_oscillation_about_drift, against analytic signals and independent calls:
 *  - offset + linear drift has no oscillation (0 to round-off), and adding one to any signal
 *    leaves the oscillation unchanged;
 *  - offset + decaying sine: the amplitude equals half the peak-to-peak of the signal minus its
 *    least-squares line, the line solved here from the raw normal equations by Cramer's rule
 *    (the library fits about the mean time);
 *  - offset + drift + A cos(w (t - t_mid)), whole periods about the window's middle: the cosine is
 *    even about the middle, so its least-squares slope is 0 and the amplitude is A exactly;
 *    samples outside the window or NaN are ignored;
 *  - the study's steps: case 2 of the paper at 0.3 rad/s (g3 = 30) is unstable, the largest
 *    stable g3 equals rb_stability_largest_g3 called directly and lies below the effective
 *    inertia bound (I_h + I_b)/(C_v M^-1 C_v^T) - 1 ~ 24.7 of the reading notes; case 2b is
 *    added with 0.99 of it; the verdicts equal rb_stability's on options built here; a run of
 *    the unstable case 2 diverges early, case 1 starts at the 10 mm pluck.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>

#include "rotbeam.h"
#include "analysis_of.h"

#define N 4001

static double t_[N], v_[N];

/* Half the peak-to-peak of v - (a + b t) over [t0, t1], a and b from the normal equations. */
static double reference_amplitude(const double *t, const double *v, int n, double t0, double t1)
{
    double s1 = 0, st = 0, stt = 0, sv = 0, stv = 0, lo = INFINITY, hi = -INFINITY, det, a, b;
    for (int i = 0; i < n; i++) {
        if (!(t[i] >= t0 && t[i] <= t1) || isnan(v[i]))
            continue;
        s1 += 1;
        st += t[i];
        stt += t[i] * t[i];
        sv += v[i];
        stv += t[i] * v[i];
    }
    det = s1 * stt - st * st;
    a = (sv * stt - st * stv) / det;
    b = (s1 * stv - st * sv) / det;
    for (int i = 0; i < n; i++) {
        if (!(t[i] >= t0 && t[i] <= t1) || isnan(v[i]))
            continue;
        lo = fmin(lo, v[i] - a - b * t[i]);
        hi = fmax(hi, v[i] - a - b * t[i]);
    }
    return 0.5 * (hi - lo);
}

static void fill(double c, double drift, double amp, double sigma, double w)
{
    for (int i = 0; i < N; i++) {
        t_[i] = 30.0 + 10.0 * i / (N - 1);
        v_[i] = c + drift * t_[i] + amp * exp(-sigma * (t_[i] - 30.0)) * sin(w * t_[i]);
    }
}

static void test_drift_only(void **state)
{
    double mean, amp;
    (void)state;
    fill(-0.32, 0.004, 0.0, 0.0, 1.0);
    assert_int_equal(rb_oscillation_about_drift(t_, v_, N, 30, 40, &mean, &amp, NULL), RB_OK);
    assert_true(amp < 1e-14);
    assert_true(fabs(mean - (-0.32 + 0.004 * 35.0)) < 1e-14); /* the mean of a line over the window */
}

static void test_decaying_sine(void **state)
{
    double mean, amp, ref, amp_bare;
    (void)state;
    fill(-0.3, 0.0045, 0.05, 0.2, 7.3);
    assert_int_equal(rb_oscillation_about_drift(t_, v_, N, 30, 40, &mean, &amp, NULL), RB_OK);
    ref = reference_amplitude(t_, v_, N, 30, 40);
    assert_true(fabs(amp - ref) <= 1e-10 * ref);
    assert_true(amp > 0.02 && amp < 0.06); /* the sine decays from 0.05 to 0.05 e^-2 */
    /* The offset and the drift do not change it. */
    fill(0.0, 0.0, 0.05, 0.2, 7.3);
    assert_int_equal(rb_oscillation_about_drift(t_, v_, N, 30, 40, NULL, &amp_bare, NULL), RB_OK);
    assert_true(fabs(amp - amp_bare) <= 1e-9 * amp_bare);
}

static void test_sine_and_window(void **state)
{
    double amp, amp2, mean;
    (void)state;
    for (int i = 0; i < N; i++) /* 10 periods over 30..40 s; peaks at 35 and 34.5 s on the grid */
        v_[i] = 1.5 - 0.01 * t_[i] + 2.0 * cos(2 * M_PI * (t_[i] - 35.0));
    assert_int_equal(rb_oscillation_about_drift(t_, v_, N, 30, 40, NULL, &amp, NULL), RB_OK);
    assert_true(fabs(amp - 2.0) < 1e-12);
    /* Samples outside the window, and NaN, do not count. */
    v_[0] = NAN;
    v_[N - 1] = 1e6;
    assert_int_equal(rb_oscillation_about_drift(t_, v_, N, 30, 39.999, NULL, &amp2, NULL), RB_OK);
    assert_true(fabs(amp2 - reference_amplitude(t_, v_, N, 30, 39.999)) < 1e-10);
    /* Fewer than two samples inside: NaN. */
    assert_int_equal(rb_oscillation_about_drift(t_, v_, N, 50, 60, &mean, &amp, NULL), RB_OK);
    assert_true(isnan(mean) && isnan(amp));
    assert_int_equal(rb_oscillation_about_drift(t_, v_, N, NAN, 60, &mean, &amp, NULL), RB_ERR_RANGE);
}

static void study_setup(rb_params *p, rb_paper_options *o)
{
    rb_params_default(p);
    p->elements = 10;
    rb_paper_options_default(o, p->beam.length);
    o->nspeeds = 1; /* 0.3 rad/s, the paper's (90, 30, 30) */
    o->tune = 0;
    o->duration = 0.5;
    o->window_start = 0.25;
}

static void test_study_steps(void **state)
{
    rb_params p;
    rb_paper_options o;
    rb_paper *s = NULL;
    rb_paper_case c1, c2, cb;
    rb_paper_speed_result r;
    rb_sim_options so;
    rb_stability *st = NULL;
    double g3 = NAN;
    long rows = 0;
    const double *tip;
    (void)state;

    study_setup(&p, &o);
    assert_int_equal(rb_paper_create(&p, &o, &s, NULL), RB_OK);
    assert_int_equal(rb_paper_analyse_speed(s, 0, NULL), RB_OK);
    assert_int_equal(rb_paper_get_case(s, 0, RB_PAPER_CASE_2, &c2), RB_OK);
    assert_int_equal(rb_paper_get_speed(s, 0, &r), RB_OK);
    assert_int_equal(c2.verdict, RB_UNSTABLE);
    assert_true(c2.inertia < 0); /* g3 = 30 is beyond the bound */
    /* Options built here: the same verdict and the same largest g3 as rb_stability's own. */
    rb_sim_options_default(&so);
    so.model = RB_MODEL_SIMPLIFIED;
    so.speed = 0.3;
    rb_control_options_default(&so.control, p.beam.length);
    so.control.ppf_enabled = so.control.mef_enabled = 1;
    so.control.mef_g1 = 90;
    so.control.mef_g2 = 30;
    so.control.mef_g3 = 30;
    assert_int_equal(rb_stability_create(&p, ANALYSIS(&so), &st, NULL), RB_OK);
    assert_int_equal(rb_stability_verdict(st), c2.verdict);
    rb_stability_destroy(st);
    assert_int_equal(rb_stability_largest_g3(&p, ANALYSIS(&so), 30, &g3, NULL), RB_OK);
    assert_true(r.g3_largest == g3 && g3 > 24.0 && g3 < 24.8);
    assert_int_equal(rb_paper_get_case(s, 0, RB_PAPER_CASE_2B, &cb), RB_OK);
    assert_true(cb.used && fabs(cb.options.control.mef_g3 - 0.99 * g3) < 1e-12 * g3);
    assert_true(cb.verdict != RB_UNSTABLE);
    /* The runs: case 2 diverges early, case 1 starts from the pluck and completes. */
    assert_int_equal(rb_paper_simulate_case(s, 0, RB_PAPER_CASE_2, NULL, NULL, NULL), RB_OK);
    assert_int_equal(rb_paper_get_case(s, 0, RB_PAPER_CASE_2, &c2), RB_OK);
    assert_true(c2.diverged && !c2.stopped && c2.t_stop < 0.5 && isnan(c2.max_tip));
    assert_int_equal(rb_paper_simulate_case(s, 0, RB_PAPER_CASE_1, NULL, NULL, NULL), RB_OK);
    assert_int_equal(rb_paper_get_case(s, 0, RB_PAPER_CASE_1, &c1), RB_OK);
    tip = rb_paper_tip(s, 0, RB_PAPER_CASE_1, &rows);
    assert_non_null(tip);
    assert_int_equal(rows, 51);
    assert_true(fabs(tip[0] - 0.01) < 1e-12);
    assert_true(!c1.diverged && !c1.stopped && c1.max_tip > 0 && c1.tip_amplitude <= c1.max_tip);
    rb_paper_destroy(s);
}

/* rb_progress_fn: cancels once the run is past the fraction *user. */
static int cancel_after(void *user, double fraction) { return fraction > *(const double *)user; }

/* A run cancelled by its progress callback is marked cancelled (not diverged, not stopped), says
 * where, and keeps its rows: the same values as the complete run of the same case in a second
 * study, up to there. */
static void test_cancelled_run(void **state)
{
    rb_params p;
    rb_paper_options o;
    rb_paper *s = NULL, *ref = NULL;
    rb_paper_case c, cr;
    rb_error err = {RB_OK, ""};
    double at = 0.4;
    long rows = 0, rows_ref = 0;
    const double *tip, *tip_ref;
    (void)state;

    study_setup(&p, &o);
    assert_int_equal(rb_paper_create(&p, &o, &s, NULL), RB_OK);
    assert_int_equal(rb_paper_create(&p, &o, &ref, NULL), RB_OK);
    assert_int_equal(rb_paper_analyse_speed(s, 0, NULL), RB_OK);
    assert_int_equal(rb_paper_analyse_speed(ref, 0, NULL), RB_OK);
    assert_int_equal(rb_paper_simulate_case(s, 0, RB_PAPER_CASE_1, cancel_after, &at, &err), RB_ERR_CANCELLED);
    assert_int_equal(err.status, RB_ERR_CANCELLED);
    assert_int_equal(rb_paper_get_case(s, 0, RB_PAPER_CASE_1, &c), RB_OK);
    assert_true(c.simulated && c.cancelled && !c.diverged && !c.stopped && !c.over_limit);
    assert_int_equal(c.status, RB_ERR_CANCELLED);
    assert_true(isnan(c.max_tip) && isnan(c.tip_amplitude));
    tip = rb_paper_tip(s, 0, RB_PAPER_CASE_1, &rows);
    assert_non_null(tip);
    assert_true(rows >= 2 && rows < 51); /* 0.5 s, output every 0.01 s: 51 when complete */
    assert_true(fabs(c.t_stop - (double)(rows - 1) * o.step) < 1e-12);
    assert_true(c.t_stop >= at * o.duration - 2 * o.step - 1e-12 && c.t_stop < o.duration);
    /* The reference: the same case, run to the end (cancelled = 0 again on a complete run). */
    assert_int_equal(rb_paper_simulate_case(ref, 0, RB_PAPER_CASE_1, NULL, NULL, NULL), RB_OK);
    assert_int_equal(rb_paper_get_case(ref, 0, RB_PAPER_CASE_1, &cr), RB_OK);
    assert_true(!cr.cancelled && isnan(cr.t_stop));
    tip_ref = rb_paper_tip(ref, 0, RB_PAPER_CASE_1, &rows_ref);
    assert_int_equal(rows_ref, 51);
    for (long r = 0; r < rows; r++)
        assert_true(fabs(tip[r] - tip_ref[r]) <= 1e-12 * fabs(tip_ref[r]) + 1e-15);
    /* Running the cancelled case again completes it. */
    assert_int_equal(rb_paper_simulate_case(s, 0, RB_PAPER_CASE_1, NULL, NULL, NULL), RB_OK);
    assert_int_equal(rb_paper_get_case(s, 0, RB_PAPER_CASE_1, &c), RB_OK);
    assert_true(!c.cancelled && isnan(c.t_stop) && c.rows == 51);
    rb_paper_destroy(s);
    rb_paper_destroy(ref);
}

/* rb_progress_fn: counts its calls (user: an int) and cancels at the first. */
static int cancel_first(void *user, double fraction)
{
    (void)fraction;
    ++*(int *)user;
    return 1;
}

/* The cancel check of rb_paper_set_cancel stops a speed's tuning after the first of its starts;
 * without it the same speed is tuned as in a study that never had one. */
static void test_cancelled_tuning(void **state)
{
    rb_params p;
    rb_paper_options o;
    rb_paper *s = NULL, *ref = NULL;
    rb_paper_speed_result r, rr;
    rb_paper_case ct;
    rb_error err = {RB_OK, ""};
    int calls = 0;
    (void)state;

    study_setup(&p, &o);
    o.tune = 1;
    o.tune_starts = 3;
    o.tune_max_evals = 40;
    assert_int_equal(rb_paper_create(&p, &o, &s, NULL), RB_OK);
    assert_int_equal(rb_paper_create(&p, &o, &ref, NULL), RB_OK);
    assert_int_equal(rb_paper_analyse_speed(s, 0, NULL), RB_OK);
    assert_int_equal(rb_paper_analyse_speed(ref, 0, NULL), RB_OK);
    assert_int_equal(rb_paper_set_cancel(s, cancel_first, &calls), RB_OK);
    assert_int_equal(rb_paper_tune_speed(s, 0, &err), RB_ERR_CANCELLED);
    assert_int_equal(err.status, RB_ERR_CANCELLED);
    assert_int_equal(calls, 1); /* after the first start, not after all three */
    assert_int_equal(rb_paper_get_case(s, 0, RB_PAPER_CASE_TUNED, &ct), RB_OK);
    assert_false(ct.used);
    assert_int_equal(rb_paper_set_cancel(s, NULL, NULL), RB_OK);
    assert_int_equal(rb_paper_tune_speed(s, 0, NULL), RB_OK);
    assert_int_equal(rb_paper_tune_speed(ref, 0, NULL), RB_OK);
    assert_int_equal(rb_paper_get_speed(s, 0, &r), RB_OK);
    assert_int_equal(rb_paper_get_speed(ref, 0, &rr), RB_OK);
    assert_int_equal(r.tune_found, rr.tune_found);
    for (int k = 0; k < 3 && rr.tune_found; k++)
        assert_true(r.tuned[k] == rr.tuned[k]);
    assert_int_equal(calls, 1);
    rb_paper_destroy(s);
    rb_paper_destroy(ref);
}

static void test_bad_options(void **state)
{
    rb_params p;
    rb_paper_options o;
    rb_paper *s = NULL;
    rb_error err;
    (void)state;
    study_setup(&p, &o);
    o.nspeeds = RB_PAPER_MAX_SPEEDS + 1;
    assert_int_equal(rb_paper_create(&p, &o, &s, &err), RB_ERR_RANGE);
    assert_null(s);
    study_setup(&p, &o);
    o.speeds[0].speed = -1;
    assert_int_equal(rb_paper_create(&p, &o, &s, &err), RB_ERR_RANGE);
    study_setup(&p, &o);
    o.window_start = o.duration;
    assert_int_equal(rb_paper_create(&p, &o, &s, &err), RB_ERR_RANGE);
    study_setup(&p, &o);
    assert_int_equal(rb_paper_create(&p, &o, &s, &err), RB_OK);
    assert_int_equal(rb_paper_analyse_speed(s, 1, &err), RB_ERR_RANGE);
    assert_int_equal(rb_paper_simulate_case(s, 0, RB_PAPER_KINDS, NULL, NULL, &err), RB_ERR_RANGE);
    rb_paper_destroy(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_drift_only),     cmocka_unit_test(test_decaying_sine),
        cmocka_unit_test(test_sine_and_window), cmocka_unit_test(test_study_steps),
        cmocka_unit_test(test_cancelled_run),  cmocka_unit_test(test_cancelled_tuning),
        cmocka_unit_test(test_bad_options),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
