/*
 * Round-off on fine meshes (issue 13 item 2). References computed here, independently of the
 * library's solvers:
 *  - the exact clamped-free Euler-Bernoulli frequencies: roots of 1 + cos b cosh b = 0, and with a
 *    tip mass ratio mu = m_tip / (rho A L): 1 + cos b cosh b + mu b (cos b sinh b - sin b cosh b) = 0
 *    (bisection here);
 *  - the round-off error of the assembled matrices measured with a dense LAPACK solve of the
 *    inverted problem M phi = mu K phi (Cholesky of the assembled K) written here.
 * Checked: (1) rb_fe_roundoff's estimate is not below the measured error of the dense assembled
 * solve and not more than 30x above it (the beam alone and with a tip mass); (2) the modes of the
 * simplified model (refined by Rayleigh-Ritz with element-wise curvature forms) are right to 1e-10
 * relative up to 3000 elements, where the assembled matrices alone give ~1e-4 (the defect);
 * (3) meshes whose estimate exceeds RB_ROUNDOFF_TOL are refused with RB_ERR_RANGE naming
 * mesh.elements and the limit, in modes (simplified, free hub, full), simulate and stability.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe/assembly.h"
#include "fe/roundoff.h"
#include "rotbeam.h"
#include "analysis_of.h"

/* k-th root (k = 1, 2, ...) of the clamped-free frequency equation with tip mass ratio mu */
static double cantilever_root(int k, double mu)
{
    double lo = (k - 1) * M_PI + 1e-9, hi = k * M_PI - 1e-9;
    if (k == 1) lo = 0.5;
#define CF(b) (1.0 + cos(b) * cosh(b) + mu * (b) * (cos(b) * sinh(b) - sin(b) * cosh(b)))
    /* one sign change per interval ((k-1) pi, k pi) for k >= 1 (mu >= 0) */
    double flo = CF(lo);
    for (int it = 0; it < 200; it++) {
        const double mid = 0.5 * (lo + hi), fm = CF(mid);
        if ((fm < 0) == (flo < 0)) lo = mid, flo = fm;
        else hi = mid;
    }
#undef CF
    return 0.5 * (lo + hi);
}

static double exact_omega(const rb_params *p, int k)
{
    const double rhoA = p->beam.density * p->beam.area, EI = p->beam.youngs_modulus * p->beam.second_moment;
    const double L = p->beam.length, b = cantilever_root(k, p->tip.mass / (rhoA * L));
    return b * b / (L * L) * sqrt(EI / rhoA);
}

/* lowest omega of the assembled (Kv, Mv) by a dense solve of M phi = mu K phi */
static double dense_assembled_omega1(const rb_params *p)
{
    rb_fe *fe = NULL;
    assert_int_equal(rb_fe_create(p, &fe, NULL), RB_OK);
    const int n = fe->nv;
    double *K = malloc((size_t)n * n * sizeof *K), *M = malloc((size_t)n * n * sizeof *M);
    double *w = malloc((size_t)n * sizeof *w);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            K[(size_t)i * n + j] = rb_band_get(fe->Kv, i, j);
            M[(size_t)i * n + j] = rb_band_get(fe->Mv, i, j);
        }
    assert_int_equal(LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'N', 'U', n, M, n, K, n, w), 0);
    const double om = sqrt(1.0 / w[n - 1]);
    free(K);
    free(M);
    free(w);
    rb_fe_destroy(fe);
    return om;
}

static double estimate(const rb_params *p)
{
    rb_fe *fe = NULL;
    assert_int_equal(rb_fe_create(p, &fe, NULL), RB_OK);
    double r = -1.0;
    assert_int_equal(rb_fe_roundoff(p, fe, &r, NULL), RB_OK);
    rb_fe_destroy(fe);
    return r;
}

/* (1) the estimate against the measured round-off of an assembled dense solve */
static void test_estimate_against_measured(void **state)
{
    (void)state;
    const int meshes[4] = {100, 150, 250, 400};
    const double mu[2] = {0.0, 1.0};
    for (int c = 0; c < 2; c++)
        for (int i = 0; i < 4; i++) {
            rb_params p;
            rb_params_default(&p);
            p.hub.radius = 0.0;
            p.tip.mass = mu[c] * p.beam.density * p.beam.area * p.beam.length;
            p.elements = meshes[i];
            const double ref = exact_omega(&p, 1);
            /* discretisation error (h^4, from above) is below 1e-10 at >= 100 elements */
            const double measured = fabs(dense_assembled_omega1(&p) / ref - 1.0), r = estimate(&p);
            print_message("tip ratio %g, %4d elements: measured %.2e, estimate %.2e\n", mu[c], meshes[i], measured, r);
            if (!(measured <= r + 1e-10)) fail_msg("%d el: estimate %.3g below the measured %.3g", meshes[i], r, measured);
            if (meshes[i] >= 250 && !(r <= 30.0 * measured))
                fail_msg("%d el: estimate %.3g more than 30x the measured %.3g", meshes[i], r, measured);
        }
}

static rb_status solve_modes(const rb_params *p, rb_hub_bc hub, rb_dyn_model model, int count, double *om,
                             rb_error *err)
{
    rb_modal_options o;
    rb_modal_options_default(&o);
    o.hub = hub;
    o.model = model;
    o.plane = RB_PLANE_FLAPWISE;
    o.count = count;
    rb_modal *m = NULL;
    rb_status st = rb_modal_create(p, &o, &m, err);
    if (st == RB_OK) st = rb_modal_solve(m, 0.0, om, NULL, NULL, err);
    rb_modal_destroy(m);
    return st;
}

/* (2) fine meshes are right after the refinement; before it, 1600 elements gave 1.9e-4, 5000 1.8e-2 */
static void test_fine_meshes_right(void **state)
{
    (void)state;
    const int meshes[5] = {200, 800, 1600, 2400, 3000};
    for (int c = 0; c < 2; c++)
        for (int i = 0; i < 5; i++) {
            rb_params p;
            rb_params_default(&p);
            p.hub.radius = 0.0;
            p.tip.mass = c * 0.5 * p.beam.density * p.beam.area * p.beam.length;
            p.elements = meshes[i];
            double om[5];
            rb_error err;
            if (solve_modes(&p, RB_HUB_CLAMPED, RB_MODEL_SIMPLIFIED, 5, om, &err) != RB_OK)
                fail_msg("%d elements: %s", meshes[i], err.message);
            for (int k = 0; k < 5; k++) {
                /* discretisation error of mode 5 at 200 elements: ~1.7e-4 (200/20)^-4 = 1.7e-8 */
                const double e = fabs(om[k] / exact_omega(&p, k + 1) - 1.0);
                const double disc = 1.7e-4 * pow(20.0 / meshes[i], 4) * pow((k + 1) / 5.0, 4) * 2.0;
                if (k == 0) print_message("tip %d, %4d elements: omega_1 error %.2e\n", c, meshes[i], e);
                if (!(e <= 1e-10 + disc))
                    fail_msg("tip %d, %d elements, mode %d: error %.3g", c, meshes[i], k + 1, e);
            }
        }
}

static void expect_refused(rb_status st, const rb_error *err, int elements)
{
    char want[64];
    snprintf(want, sizeof want, "mesh.elements = %d", elements);
    if (st != RB_ERR_RANGE || !strstr(err->message, want) || !strstr(err->message, "round-off") ||
        !strstr(err->message, "<= about"))
        fail_msg("%d elements: status %d, message '%s'", elements, (int)st, err->message);
}

/* (3) refusals: modes beyond the refined limit, and the solvers that keep the assembled K */
static void test_refused(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    rb_error err;
    double om[3];
    p.elements = 20000;
    expect_refused(solve_modes(&p, RB_HUB_CLAMPED, RB_MODEL_SIMPLIFIED, 3, om, &err), &err, 20000);
    p.elements = 600;
    assert_true(estimate(&p) > RB_ROUNDOFF_TOL_ASSEMBLED);
    expect_refused(solve_modes(&p, RB_HUB_CLAMPED, RB_MODEL_FULL, 3, om, &err), &err, 600);
    rb_modal_options o;
    rb_modal_options_default(&o);
    o.hub = RB_HUB_FREE;
    rb_modal *m = NULL;
    expect_refused(rb_modal_create(&p, &o, &m, &err), &err, 600);
    assert_null(m);
    rb_sim_options so;
    rb_sim_options_default(&so);
    rb_sim *s = NULL;
    expect_refused(rb_sim_create(&p, &so, &s, &err), &err, 600);
    assert_null(s);
    /* a simulation accepts the round-off of the accuracy it is asked for (solver.rtol) */
    so.rtol = 1e-3;
    assert_int_equal(rb_sim_create(&p, &so, &s, &err), RB_OK);
    rb_sim_destroy(s);
    s = NULL;
    so.rtol = RB_DEFAULT_RTOL;
    rb_stability *sb = NULL;
    expect_refused(rb_stability_create(&p, ANALYSIS(&so), &sb, &err), &err, 600);
    assert_null(sb);
    /* the limit depends on the beam: a stiffer, shorter beam has other matrices but the same
       n^4 growth; what is accepted is where the estimate is below the tolerance */
    p.elements = 100;
    assert_true(estimate(&p) <= RB_ROUNDOFF_TOL);
    /* between the two tolerances: the assembled analyses accept it, a tight simulation does not */
    p.elements = 300;
    const double r300 = estimate(&p);
    assert_true(r300 > RB_ROUNDOFF_TOL && r300 <= RB_ROUNDOFF_TOL_ASSEMBLED);
    assert_int_equal(rb_stability_create(&p, ANALYSIS(&so), &sb, &err), RB_OK);
    rb_stability_destroy(sb);
    so.rtol = 1e-9;
    expect_refused(rb_sim_create(&p, &so, &s, &err), &err, 300);
    p.elements = 100;
    assert_int_equal(solve_modes(&p, RB_HUB_CLAMPED, RB_MODEL_FULL, 2, om, &err), RB_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_estimate_against_measured),
        cmocka_unit_test(test_fine_meshes_right),
        cmocka_unit_test(test_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
