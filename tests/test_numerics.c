/*
 * Numerical limits and edge cases (issue 13): every mode up to the number of DOFs, against
 * invariants computed here independently of the solver:
 *  - the trace identity sum_k lambda_k = trace(M^-1 K) (dense LAPACK solve written here);
 *  - the eigen-residual ||K phi - lambda M phi|| relative to ||K phi||, and M-orthonormality;
 *  - the lowest modes agree with those of a smaller request (subspace iteration).
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fe/assembly.h"
#include "modal/modal_internal.h"
#include "rotbeam.h"
#include "analysis_of.h"

/* trace(M^-1 K_W) for the clamped in-plane simplified problem at speed W */
static double dense_trace(const rb_params *p, double W)
{
    rb_fe *fe = NULL;
    assert_int_equal(rb_fe_create(p, &fe, NULL), RB_OK);
    const int n = fe->nv;
    double *K = malloc((size_t)n * n * sizeof *K), *M = malloc((size_t)n * n * sizeof *M);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            K[i * n + j] = rb_band_get(fe->Kv, i, j) + W * W * (rb_band_get(fe->Kv2, i, j) - rb_band_get(fe->Mv, i, j));
            M[i * n + j] = rb_band_get(fe->Mv, i, j);
        }
    assert_int_equal(LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', n, n, M, n, K, n), 0); /* K <- M^-1 K */
    double tr = 0.0;
    for (int i = 0; i < n; i++) tr += K[i * n + i];
    free(K);
    free(M);
    rb_fe_destroy(fe);
    return tr;
}

static void solve_modes(const rb_params *p, rb_hub_bc hub, int count, double W, double *omega, double *shapes)
{
    rb_modal_options o;
    rb_modal_options_default(&o);
    o.hub = hub;
    o.count = count;
    rb_modal *m = NULL;
    rb_error err;
    if (rb_modal_create(p, &o, &m, &err) != RB_OK) fail_msg("create (%d modes): %s", count, err.message);
    if (rb_modal_solve(m, W, omega, NULL, shapes, &err) != RB_OK) fail_msg("solve (%d modes): %s", count, err.message);
    rb_modal_destroy(m);
}

/* issue 13.1: 14 modes at 20 elements failed in dsygv; now every mode up to the DOFs */
static void test_every_mode_up_to_dofs(void **state)
{
    (void)state;
    const int meshes[3] = {10, 20, 40};
    for (int im = 0; im < 3; im++) {
        rb_params p;
        rb_params_default(&p);
        p.elements = meshes[im];
        const int n = 2 * p.elements;
        const double W = 4.5;
        double *om = malloc((size_t)n * sizeof *om), *sh = malloc((size_t)n * n * sizeof *sh);
        double low[5];
        solve_modes(&p, RB_HUB_CLAMPED, n, W, om, sh);
        solve_modes(&p, RB_HUB_CLAMPED, 5, W, low, NULL);
        double sum = 0.0;
        for (int k = 0; k < n; k++) {
            if (k > 0 && !(om[k] > om[k - 1])) fail_msg("%d el: omega not ascending at %d", p.elements, k + 1);
            sum += om[k] * om[k];
        }
        const double tr = dense_trace(&p, W);
        if (!(fabs(sum - tr) <= 1e-9 * tr)) fail_msg("%d el: sum lambda %.15g, trace %.15g", p.elements, sum, tr);
        for (int k = 0; k < 5; k++)
            if (!(fabs(om[k] - low[k]) <= 1e-9 * low[k]))
                fail_msg("%d el: mode %d all-modes %.15g, subspace %.15g", p.elements, k + 1, om[k], low[k]);
        /* residual and M-orthonormality of every pair */
        rb_fe *fe = NULL;
        assert_int_equal(rb_fe_create(&p, &fe, NULL), RB_OK);
        rb_band *Kw = rb_band_create(n, fe->Kv->kd);
        rb_modal_speed_stiffness(fe, RB_PLANE_INPLANE, W, Kw);
        double *kx = malloc((size_t)n * sizeof *kx), *mx = malloc((size_t)n * sizeof *mx);
        for (int k = 0; k < n; k++) {
            const double *x = sh + (size_t)k * n;
            rb_band_matvec(Kw, x, kx);
            rb_band_matvec(fe->Mv, x, mx);
            double r = 0.0, s = 0.0;
            for (int i = 0; i < n; i++) {
                r += pow(kx[i] - om[k] * om[k] * mx[i], 2);
                s += kx[i] * kx[i];
            }
            if (!(sqrt(r) <= 1e-8 * sqrt(s))) fail_msg("%d el: residual of mode %d: %g", p.elements, k + 1, sqrt(r / s));
            for (int j = 0; j <= k; j += (k > 3 ? k / 3 : 1)) {
                const double d = rb_band_dot(fe->Mv, sh + (size_t)j * n, x);
                if (!(fabs(d - (j == k)) <= 1e-8)) fail_msg("%d el: phi_%d^T M phi_%d = %g", p.elements, j + 1, k + 1, d);
            }
        }
        free(kx);
        free(mx);
        rb_band_destroy(Kw);
        rb_fe_destroy(fe);
        free(om);
        free(sh);
    }
}

/* the free hub: all 2n flexible modes at 20 elements (dsygv failed from 14 on) */
static void test_free_hub_every_mode(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    const int n = 2 * p.elements;
    double *om = malloc((size_t)n * sizeof *om), low[3];
    solve_modes(&p, RB_HUB_FREE, n, 3.0, om, NULL);
    solve_modes(&p, RB_HUB_FREE, 3, 3.0, low, NULL);
    for (int k = 1; k < n; k++)
        if (!(om[k] >= om[k - 1])) fail_msg("free hub: not ascending at %d", k + 1);
    for (int k = 0; k < 3; k++)
        if (!(fabs(om[k] - low[k]) <= 1e-9 * low[k])) fail_msg("free hub mode %d: %.15g vs %.15g", k + 1, om[k], low[k]);
    /* one more than the DOFs is refused up front */
    rb_modal_options o;
    rb_modal_options_default(&o);
    o.count = n + 1;
    rb_modal *m = NULL;
    rb_error err;
    assert_int_equal(rb_modal_create(&p, &o, &m, &err), RB_ERR_RANGE);
    assert_null(m);
    assert_non_null(strstr(err.message, "only 40"));
    free(om);
}

/* issue 13.10: with control.delay = k T the delay line's z = 0 eigenvalues are left out: the
   analysis reports as many eigenvalues as without delay (the delay adds no physical mode), and
   none decays faster than ln(1e-3)/T (z ~ 2.5e-11 was listed as -2.4e4 1/s) */
static void test_delay_eigenvalues_left_out(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 8;
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.control.ppf_enabled = 1;
    o.control.mef_enabled = 1;
    o.control.sample_time = 1e-3;
    const double delays[5] = {0.0, 1e-3, 2e-3, 3.5e-3, 0.4e-3};
    int n0 = -1;
    for (int i = 0; i < 5; i++) {
        o.control.delay = delays[i];
        rb_stability *s = NULL;
        rb_error err;
        if (rb_stability_create(&p, ANALYSIS(&o), &s, &err) != RB_OK) fail_msg("delay %g: %s", delays[i], err.message);
        const int n = rb_stability_count(s);
        if (i == 0) n0 = n;
        if (n != n0) fail_msg("delay %g: %d eigenvalues, %d without delay", delays[i], n, n0);
        for (int k = 0; k < n; k++) {
            rb_eigenvalue e;
            assert_int_equal(rb_stability_get(s, k, &e), RB_OK);
            if (!(e.re > log(1e-3) / o.control.sample_time))
                fail_msg("delay %g: eigenvalue %d has Re %g 1/s (a delay-line zero)", delays[i], k + 1, e.re);
        }
        rb_stability_destroy(s);
    }
}

/* issue 13.4: the damping of the K lowest modes, not of an undamped high FE mode; it must agree
   with the measure rb_tune_evaluate computes (its own loop over the eigenvalues) */
static void test_least_damped_of_lowest(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 10;
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_SIMPLIFIED;
    o.speed = 3.0;
    o.control.ppf_enabled = 1;
    o.control.mef_enabled = 1;
    o.control.mef_g2 = 2.0;
    rb_stability *s = NULL;
    assert_int_equal(rb_stability_create(&p, ANALYSIS(&o), &s, NULL), RB_OK);
    const int all = rb_stability_least_damped(s);
    rb_eigenvalue ea, el;
    assert_int_equal(rb_stability_get(s, all, &ea), RB_OK);
    if (!(fabs(ea.damping_ratio) < 1e-6)) fail_msg("expected an undamped high mode, zeta %g", ea.damping_ratio);
    for (int K = 1; K <= 4; K++) {
        double cut = 0.0; /* the K lowest modes: below the open loop's cut-off (stability.c) */
        assert_int_equal(rb_stability_mode_cutoff(&p, ANALYSIS(&o), K, &cut, NULL), RB_OK);
        const int lo = rb_stability_least_damped_below(s, cut);
        assert_true(lo >= 0);
        assert_int_equal(rb_stability_get(s, lo, &el), RB_OK);
        rb_tune *t = NULL;
        assert_int_equal(rb_tune_create(&p, ANALYSIS(&o), &t, NULL), RB_OK);
        assert_int_equal(rb_tune_add_gain(t, RB_TUNE_MEF_G2, NULL), RB_OK);
        const double sp = o.speed, g = o.control.mef_g2;
        assert_int_equal(rb_tune_set_speeds(t, &sp, 1, NULL), RB_OK);
        assert_int_equal(rb_tune_set_objective(t, RB_TUNE_DAMPING, K, NULL), RB_OK);
        assert_int_equal(rb_tune_prepare(t, NULL), RB_OK);
        rb_tune_eval ev;
        rb_tune_speed_eval se;
        assert_int_equal(rb_tune_evaluate(t, &g, &ev, &se, NULL), RB_OK);
        if (!(fabs(se.damping - el.damping_ratio) <= 1e-12))
            fail_msg("K = %d: stability %.15g, tune %.15g", K, el.damping_ratio, se.damping);
        if (K <= 3 && !(el.damping_ratio > 1e-3)) fail_msg("K = %d: lowest modes undamped? %g", K, el.damping_ratio);
        if (!(el.damping_ratio > 1e3 * fabs(ea.damping_ratio))) fail_msg("K = %d: %g", K, el.damping_ratio);
        rb_tune_destroy(t);
    }
    assert_int_equal(rb_stability_least_damped_lowest(s, 0), -1);
    assert_int_equal(rb_stability_least_damped_lowest(NULL, 3), -1);
    rb_stability_destroy(s);
}

/* Sorted magnitudes helper for the Rayleigh test. */
static int cmp_dbl(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/*
 * issue 13 (Rayleigh damping): C = a M + b K decouples in the undamped modes, each an oscillator
 * s^2 + (a + b w^2) s + w^2 = 0 (zeta = (a/w + b w)/2). The FE frequencies w_k are computed here
 * by a dense LAPACK solve of the assembled (Kv, Mv); the closed-loop eigenvalues of rb_stability
 * (simplified model, prescribed hub at rest) must be these roots. With b = 1e5 s every mode is
 * overdamped: the fast roots ~ -b w^2 reach 1e15 1/s and came out with the wrong sign ("unstable").
 */
static void test_rayleigh_damping_roots(void **state)
{
    (void)state;
    const double cases[3][2] = {{0.05, 1e-4}, {0.0, 1e-6}, {0.0, 1e5}};
    for (int c = 0; c < 3; c++) {
        rb_params p;
        rb_params_default(&p);
        p.elements = 8;
        p.damping_mass = cases[c][0];
        p.damping_stiffness = cases[c][1];
        rb_fe *fe = NULL;
        assert_int_equal(rb_fe_create(&p, &fe, NULL), RB_OK);
        const int n = fe->nv;
        double *K = malloc((size_t)n * n * sizeof *K), *M = malloc((size_t)n * n * sizeof *M);
        double *w2 = malloc((size_t)n * sizeof *w2), *ref = malloc((size_t)2 * n * sizeof *ref);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                K[(size_t)i * n + j] = rb_band_get(fe->Kv, i, j);
                M[(size_t)i * n + j] = rb_band_get(fe->Mv, i, j);
            }
        assert_int_equal(LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'N', 'U', n, K, n, M, n, w2), 0);
        rb_fe_destroy(fe);
        int nref = 0, nreal = 0;
        double zeta_ref[3];
        for (int k = 0; k < n; k++) { /* the roots' magnitudes (a pair once, real roots each) */
            const double w = sqrt(w2[k]), d = p.damping_mass + p.damping_stiffness * w2[k], disc = d * d - 4 * w2[k];
            if (k < 3) zeta_ref[k] = 0.5 * (p.damping_mass / w + p.damping_stiffness * w);
            if (disc < 0) {
                ref[nref++] = w;
            } else { /* -(d -+ sqrt(disc))/2, the slow one without cancellation: 2 w^2 / (d + sqrt) */
                ref[nref++] = 2.0 * w2[k] / (d + sqrt(disc));
                ref[nref++] = 0.5 * (d + sqrt(disc));
                nreal += 2;
            }
        }
        qsort(ref, (size_t)nref, sizeof *ref, cmp_dbl);
        rb_sim_options o;
        rb_sim_options_default(&o);
        o.model = RB_MODEL_SIMPLIFIED;
        o.speed = 0.0;
        rb_stability *s = NULL;
        rb_error err;
        if (rb_stability_create(&p, ANALYSIS(&o), &s, &err) != RB_OK) fail_msg("b = %g: %s", p.damping_stiffness, err.message);
        if (rb_stability_count(s) != nref) fail_msg("b = %g: %d eigenvalues, expected %d", p.damping_stiffness,
                                                   rb_stability_count(s), nref);
        int got_real = 0;
        for (int k = 0; k < nref; k++) {
            rb_eigenvalue e;
            rb_stability_get(s, k, &e);
            got_real += e.im == 0.0;
            if (!(e.re < 0)) fail_msg("b = %g: eigenvalue %d has Re = %g >= 0", p.damping_stiffness, k + 1, e.re);
            if (!(fabs(e.frequency - ref[k]) <= 1e-6 * ref[k]))
                fail_msg("b = %g: |lambda_%d| = %.10g, the oscillator's %.10g", p.damping_stiffness, k + 1, e.frequency,
                         ref[k]);
            if (c < 2 && k < 3 && !(fabs(e.damping_ratio - zeta_ref[k]) <= 1e-8 * zeta_ref[k] + 1e-14))
                fail_msg("b = %g: zeta_%d = %.12g, (a/w + b w)/2 = %.12g", p.damping_stiffness, k + 1, e.damping_ratio,
                         zeta_ref[k]);
        }
        assert_int_equal(got_real, nreal);
        assert_int_equal(rb_stability_verdict(s), RB_STABLE);
        print_message("a = %g, b = %g: %d eigenvalues (%d real) = the oscillators' roots; stable\n", p.damping_mass,
                      p.damping_stiffness, nref, nreal);
        rb_stability_destroy(s);
        free(K);
        free(M);
        free(w2);
        free(ref);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_mode_up_to_dofs),
        cmocka_unit_test(test_free_hub_every_mode),
        cmocka_unit_test(test_delay_eigenvalues_left_out),
        cmocka_unit_test(test_least_damped_of_lowest),
        cmocka_unit_test(test_rayleigh_damping_roots),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
