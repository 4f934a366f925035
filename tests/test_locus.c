/*
 * Root loci (rb_locus_create) against what the tool computes independently:
 *  - the stability boundary in mef.g3 for the paper's case 2 (simplified, 0.3 rad/s, PPF + MEF,
 *    g1 = 90, g2 = 30) against rb_stability_largest_g3 (bisection on the verdict, 1e-6) and the
 *    effective-inertia bound I_h/I_b ~ 24.7 of NOTES.md;
 *    the hub eigenvalue passes through infinity there (no continuous crossing);
 *  - each tracked point against rb_stability_create at that value (the branch is one of its
 *    eigenvalues);
 *  - two branches passing close in frequency (the PPF filter mode swept through the first beam
 *    mode): tracked by eigenvector, each stays with its own frequency, where sorting swaps them;
 *  - PPF at rest diverges at g = 1 exactly (K0 - G S^T S singular): the crossing and its real
 *    eigenvalue;
 *  - a digital loop's crossing of |z| = 1 against rb_stability on both sides;
 *  - a parameter that does not change the loop is refused; too few or non-increasing values.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rotbeam.h"

static void case2(rb_params *p, rb_analysis_options *o)
{
    rb_params_default(p);
    rb_analysis_options_default(o);
    o->model = RB_MODEL_SIMPLIFIED;
    o->speed = 0.3;
    o->control.ppf_enabled = 1;
    o->control.mef_enabled = 1;
    o->control.mef_g1 = 90;
    o->control.mef_g2 = 30;
}

static rb_status set_g3(void *user, double value, rb_params *p, rb_analysis_options *o, rb_error *err)
{
    (void)user;
    (void)err;
    case2(p, o);
    o->control.mef_g3 = value;
    return RB_OK;
}

static rb_status set_nothing(void *user, double value, rb_params *p, rb_analysis_options *o, rb_error *err)
{
    (void)user;
    (void)err;
    (void)value;
    case2(p, o);
    /* value not used: the loop is the same at every value */
    return RB_OK;
}

static void test_g3_boundary(void **s)
{
    (void)s;
    const double v[] = {0, 5, 10, 15, 20, 25, 30};
    rb_locus *l = NULL;
    rb_error err = {0};
    assert_int_equal(rb_locus_create(set_g3, NULL, v, 7, 4, &l, &err), RB_OK);
    assert_int_equal(rb_locus_crossing_count(l), 1);
    double x;
    int above;
    rb_locus_crossing(l, 0, &x, &above);
    rb_params p;
    rb_analysis_options o;
    case2(&p, &o);
    double g3 = 0;
    assert_int_equal(rb_stability_largest_g3(&p, &o, 30.0, &g3, &err), RB_OK);
    print_message("locus crossing g3 = %.7f, rb_stability_largest_g3 = %.7f\n", x, g3);
    assert_true(above);
    assert_true(fabs(x - g3) <= 2e-6 * g3);
    assert_true(x > 24.0 && x < 25.0); /* I_h / I_b = 3.84 / 0.1554 = 24.7 */
    /* the hub mode's eigenvalue passes through infinity there (the effective inertia vanishes),
       not through the imaginary axis: no continuous crossing */
    int branch;
    double cre, cim;
    rb_locus_crossing_mode(l, 0, &branch, &cre, &cim);
    print_message("g3 bound: rightmost eigenvalue just past it %.4g%+.4gi, branch %d\n", cre, cim, branch);
    assert_int_equal(branch, -1);
    assert_true(cre > 100.0);
    /* each branch point is an eigenvalue of rb_stability at that value */
    for (int j = 0; j < 7; j++) {
        rb_analysis_options oj = o;
        oj.control.mef_g3 = v[j];
        rb_stability *st = NULL;
        if (rb_stability_create(&p, &oj, &st, &err) != RB_OK) continue; /* singular: not tracked */
        for (int b = 0; b < 4; b++) {
            double re, im;
            rb_locus_get(l, j, b, NULL, &re, &im, NULL);
            if (isnan(re)) continue;
            int found = 0;
            for (int k = 0; k < rb_stability_count(st); k++) {
                rb_eigenvalue e;
                rb_stability_get(st, k, &e);
                found |= e.re == re && e.im == im;
            }
            assert_true(found);
        }
        rb_stability_destroy(st);
    }
    rb_locus_destroy(l);
}

/* PPF at rest, weak coupling, the filter frequency swept through the first clamped mode */
static rb_status set_wf(void *user, double value, rb_params *p, rb_analysis_options *o, rb_error *err)
{
    (void)user;
    (void)err;
    rb_params_default(p);
    p->elements = 10;
    rb_analysis_options_default(o);
    o->model = RB_MODEL_SIMPLIFIED;
    o->speed = 0.0;
    o->control.ppf_enabled = 1;
    o->control.ppf_gain = 0.002;
    o->control.ppf_damping = 0.01;
    o->control.ppf_frequency = value;
    return RB_OK;
}

/* Two branches pass close in frequency: the filter mode (at w_f) and the first beam mode
   (4.30 rad/s). Sorted by frequency they swap where w_f passes 4.30; tracked by eigenvector
   the filter branch stays at w_f sqrt(1 - xi^2) and the beam branch at 4.30. */
static void test_crossing_branches(void **s)
{
    (void)s;
    double v[14];
    for (int j = 0; j < 14; j++) v[j] = 3.0 + 0.2 * j;
    rb_locus *l = NULL;
    rb_error err = {0};
    assert_int_equal(rb_locus_create(set_wf, NULL, v, 14, 3, &l, &err), RB_OK);
    int swapped_by_sorting = 0;
    double worst_f = 0, worst_b = 0, min_mac = 1;
    for (int j = 0; j < 14; j++) {
        double im0, im1;
        rb_locus_get(l, j, 0, NULL, NULL, &im0, NULL);
        rb_locus_get(l, j, 1, NULL, NULL, &im1, NULL);
        if (im0 > im1) swapped_by_sorting = 1;
        if (j > 0) min_mac = fmin(min_mac, fmin(rb_locus_mac(l, j, 0), rb_locus_mac(l, j, 1)));
        if (fabs(v[j] - 4.30) < 0.25) continue; /* inside the veering the modes mix */
        worst_f = fmax(worst_f, fabs(im0 - v[j] * sqrt(1 - 1e-4)) / v[j]);
        worst_b = fmax(worst_b, fabs(im1 - 4.30) / 4.30);
    }
    print_message("filter branch vs w_f: %.2e, beam branch vs 4.30 rad/s: %.2e (relative), smallest MAC %.3f\n",
                  worst_f, worst_b, min_mac);
    assert_true(swapped_by_sorting); /* the branch order by frequency changes along the locus */
    assert_true(worst_f < 0.02 && worst_b < 0.02);
    assert_true(isnan(rb_locus_mac(l, 0, 0)));
    rb_locus_destroy(l);
}

static rb_status set_gain(void *user, double value, rb_params *p, rb_analysis_options *o, rb_error *err)
{
    set_wf(user, 4.3, p, o, err);
    o->control.ppf_gain = value;
    o->control.ppf_damping = 0.3;
    return RB_OK;
}

/* PPF at rest diverges at g = 1 exactly: K0 - G S^T S turns singular (Goh & Caughey), a real
   eigenvalue crosses 0 */
static void test_ppf_divergence(void **s)
{
    (void)s;
    const double v[] = {0.5, 0.7, 0.9, 1.1, 1.3};
    rb_locus *l = NULL;
    rb_error err = {0};
    assert_int_equal(rb_locus_create(set_gain, NULL, v, 5, 3, &l, &err), RB_OK);
    assert_int_equal(rb_locus_crossing_count(l), 1);
    double x, im;
    int above, branch;
    rb_locus_crossing(l, 0, &x, &above);
    rb_locus_crossing_mode(l, 0, &branch, NULL, &im);
    print_message("PPF divergence at g = %.9f (exact 1), branch %d, Im %.3g\n", x, branch, im);
    assert_true(above);
    assert_true(fabs(x - 1.0) < 2e-6);
    assert_true(branch >= 0);
    assert_true(fabs(im) < 1e-6);
    assert_int_equal(rb_locus_crossing_mode(l, 1, &branch, NULL, &im), RB_ERR_RANGE);
    rb_locus_destroy(l);
}

static rb_status set_delay(void *user, double value, rb_params *p, rb_analysis_options *o, rb_error *err)
{
    set_wf(user, 4.3, p, o, err);
    p->elements = 4;
    p->damping_stiffness = 1e-4; /* else the digital PPF destabilises the undamped high modes */
    o->control.ppf_gain = 0.8;
    o->control.ppf_damping = 0.3;
    o->control.sample_time = 0.01;
    o->control.delay = value;
    return RB_OK;
}

/* a digital PPF loop destabilised by its delay: the crossing of |z| = 1, against rb_stability on
   both sides of the located value */
static void test_digital_crossing(void **s)
{
    (void)s;
    double v[21];
    for (int j = 0; j < 21; j++) v[j] = 0.04 * j;
    rb_locus *l = NULL;
    rb_error err = {0};
    const double T = 0.01;
    assert_int_equal(rb_locus_create(set_delay, NULL, v, 21, 3, &l, &err), RB_OK);
    assert_true(rb_locus_crossing_count(l) >= 1);
    double x, im;
    int above, branch;
    rb_locus_crossing(l, 0, &x, &above);
    rb_locus_crossing_mode(l, 0, &branch, NULL, &im);
    rb_params p;
    rb_analysis_options o;
    double re_side[2], im_side[2];
    for (int side = 0; side < 2; side++) {
        set_delay(NULL, x * (1 + (side ? 2e-6 : -2e-6)), &p, &o, &err);
        rb_stability *st = NULL;
        assert_int_equal(rb_stability_create(&p, &o, &st, &err), RB_OK);
        re_side[side] = -INFINITY;
        for (int k = 0; k < rb_stability_count(st); k++) {
            rb_eigenvalue e;
            rb_stability_get(st, k, &e);
            if (e.re > re_side[side]) {
                re_side[side] = e.re;
                im_side[side] = e.im;
            }
        }
        rb_stability_destroy(st);
    }
    print_message("digital PPF: delay boundary %.9g s, branch %d, |z| = 1 at angle %.6g rad; rb_stability "
                  "|z| %.9f / %.9f on the two sides, angle %.6g\n",
                  x, branch, im * T, exp(re_side[0] * T), exp(re_side[1] * T), im_side[1] * T);
    assert_true(branch >= 0);
    /* the verdict's tolerance: Re <= 1e-7 |lambda| + 1e-9 w_ref counts as not unstable, so the
       located value is where Re passes that (2.7e-6 here), both sides on the circle to 1e-5 */
    assert_true(re_side[1] > re_side[0] && re_side[1] > 0);
    assert_true(re_side[0] <= RB_STABILITY_AXIS_TOL * hypot(re_side[0], im_side[0]) + 1e-8);
    assert_true(fabs(exp(re_side[0] * T) - 1) < 1e-5 && fabs(exp(re_side[1] * T) - 1) < 1e-5);
    assert_true(fabs(im - im_side[1]) <= 1e-4 * fabs(im_side[1]));
    rb_locus_destroy(l);
}

static void test_bad_input(void **s)
{
    (void)s;
    const double v[] = {0, 1, 2}, flat[] = {1, 1};
    rb_locus *l = NULL;
    rb_error err = {0};
    assert_int_equal(rb_locus_create(set_nothing, NULL, v, 3, 3, &l, &err), RB_ERR_INVALID);
    assert_non_null(strstr(err.message, "does not change the closed loop"));
    assert_null(l);
    assert_int_equal(rb_locus_create(set_g3, NULL, v, 1, 3, &l, &err), RB_ERR_RANGE);
    assert_int_equal(rb_locus_create(set_g3, NULL, flat, 2, 3, &l, &err), RB_ERR_RANGE);
    assert_int_equal(rb_locus_create(set_g3, NULL, v, 3, 0, &l, &err), RB_ERR_RANGE);
    assert_int_equal(rb_locus_create(NULL, NULL, v, 3, 3, &l, &err), RB_ERR_INVALID);
    rb_locus_destroy(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_g3_boundary), cmocka_unit_test(test_crossing_branches),
                                       cmocka_unit_test(test_ppf_divergence), cmocka_unit_test(test_digital_crossing),
                                       cmocka_unit_test(test_bad_input)};
    return cmocka_run_group_tests_name("locus", tests, NULL, NULL);
}
