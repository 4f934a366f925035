/*
 * Modal reduced model (rb_plant_reduce) against the full plant, both evaluated here with a dense
 * C (j w I - A)^-1 B + D (LAPACKE_zgesv written in the test): the error over a fixed band
 * (0.2 .. 200 rad/s, relative to each path's largest magnitude) falls as the number of modes K
 * grows (K = 2, 4, 8) for every path with the static correction, and for every path but the root
 * torque's response to the piezo moment without it; the state count is 2 (K + 1) (the free hub's
 * rigid-body mode kept).
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rotbeam.h"
#include "analysis_of.h"

#define NW 60

static void dense_fr(const rb_plant *pl, double w, double complex *G)
{
    int nx, nu, ny;
    rb_plant_size(pl, &nx, &nu, &ny);
    const double *A = rb_plant_matrix(pl, 'A'), *B = rb_plant_matrix(pl, 'B');
    const double *C = rb_plant_matrix(pl, 'C'), *D = rb_plant_matrix(pl, 'D');
    double complex *Z = malloc(sizeof *Z * nx * nx), *X = malloc(sizeof *X * nx * nu);
    lapack_int *piv = malloc(sizeof *piv * nx);
    for (int i = 0; i < nx; i++) {
        for (int j = 0; j < nx; j++) Z[i * nx + j] = (i == j ? I * w : 0.0) - A[i * nx + j];
        for (int j = 0; j < nu; j++) X[i * nu + j] = B[i * nu + j];
    }
    assert_int_equal(LAPACKE_zgesv(LAPACK_ROW_MAJOR, nx, nu, Z, nx, piv, X, nu), 0);
    for (int o = 0; o < ny; o++)
        for (int i = 0; i < nu; i++) {
            double complex s = D[o * nu + i];
            for (int j = 0; j < nx; j++) s += C[o * nx + j] * X[j * nu + i];
            G[o * nu + i] = s;
        }
    free(Z);
    free(X);
    free(piv);
}

/* per path (output o, input i at 2 o + i) max_w |G_r - G| / max_w |G| on NW log-spaced frequencies
   in [w0, w1]; returns the largest over the paths, the largest without root_torque <- piezo_moment
   in *but_root */
static double reduction_error(const rb_plant *full, const rb_plant *red, double w0, double w1, double *but_root)
{
    double complex Gf[NW][6], Gr[NW][6];
    for (int k = 0; k < NW; k++) {
        const double w = w0 * pow(w1 / w0, (double)k / (NW - 1));
        dense_fr(full, w, Gf[k]);
        dense_fr(red, w, Gr[k]);
    }
    double worst = 0.0;
    *but_root = 0.0;
    for (int j = 0; j < 6; j++) {
        double scale = 0.0, e = 0.0;
        for (int k = 0; k < NW; k++) {
            if (cabs(Gf[k][j]) > scale) scale = cabs(Gf[k][j]);
            if (cabs(Gr[k][j] - Gf[k][j]) > e) e = cabs(Gr[k][j] - Gf[k][j]);
        }
        if (e / scale > worst) worst = e / scale;
        if (j != 5 && e / scale > *but_root) *but_root = e / scale;
    }
    return worst;
}

static void convergence(rb_dyn_model model, double speed)
{
    rb_params p;
    rb_params_default(&p);
    p.elements = 16;
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = model;
    o.speed = speed;
    p.damping_stiffness = 1e-4;
    rb_error err = {0};
    rb_plant *full = NULL;
    assert_int_equal(rb_plant_create(&p, ANALYSIS(&o), &full, &err), RB_OK);
    const int K[3] = {2, 4, 8};
    double e[2][3], eb[2][3];
    for (int sc = 0; sc < 2; sc++)
        for (int k = 0; k < 3; k++) {
            rb_plant *red = NULL;
            if (rb_plant_reduce(&p, ANALYSIS(&o), K[k], sc, &red, &err) != RB_OK) fail_msg("%s", err.message);
            int nx;
            rb_plant_size(red, &nx, NULL, NULL);
            assert_int_equal(nx, 2 * (K[k] + 1));
            e[sc][k] = reduction_error(full, red, 0.2, 200.0, &eb[sc][k]);
            print_message("model %d speed %g K = %d%s: error %.3e (%.3e without root_torque <- piezo_moment)\n",
                          (int)model, speed, K[k], sc ? " (static correction)" : "", e[sc][k], eb[sc][k]);
            rb_plant_destroy(red);
        }
    /* every path converges with the static correction; without it, the root reaction to the
       piezo moment (a concentrated moment next to the root, felt through the accelerations of
       all modes) does not converge monotonically: it is left out there */
    assert_true(e[1][1] < e[1][0] && e[1][2] < e[1][1] && e[1][2] < 5e-3);
    assert_true(eb[0][1] < eb[0][0] && eb[0][2] < eb[0][1]);
    for (int k = 0; k < 3; k++) assert_true(eb[1][k] <= eb[0][k] * 1.5);
    rb_plant_destroy(full);
}

static void test_convergence_simplified(void **s)
{
    (void)s;
    convergence(RB_MODEL_SIMPLIFIED, 1.0);
}

static void test_convergence_full(void **s)
{
    (void)s;
    convergence(RB_MODEL_FULL, 2.0);
}

static void test_bad_modes(void **s)
{
    (void)s;
    rb_params p;
    rb_params_default(&p);
    p.elements = 3;
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_SIMPLIFIED;
    rb_plant *red = NULL;
    rb_error err = {0};
    assert_int_equal(rb_plant_reduce(&p, ANALYSIS(&o), 0, 0, &red, &err), RB_ERR_RANGE);
    assert_int_equal(rb_plant_reduce(&p, ANALYSIS(&o), 7, 0, &red, &err), RB_ERR_RANGE); /* 7 DOFs: 6 flexible */
    assert_null(red);
    assert_int_equal(rb_plant_reduce(&p, ANALYSIS(&o), 6, 0, &red, &err), RB_OK);
    rb_plant_destroy(red);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_convergence_simplified),
                                       cmocka_unit_test(test_convergence_full), cmocka_unit_test(test_bad_modes)};
    return cmocka_run_group_tests_name("reduce", tests, NULL, NULL);
}
