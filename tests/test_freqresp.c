/*
 * Frequency response (rb_freqresp, band LU + Schur complement) against independent references:
 *  - a dense evaluation C (j w I - A)^-1 B + D of the state-space plant of rb_plant_create,
 *    written here with LAPACKE_zgesv (simplified and full models, at speed, with damping);
 *  - the exact response of a two-element model at rest assembled here from the textbook Hermite
 *    element matrices (mass, stiffness, hub coupling C_v), including the DC limit: the free hub's
 *    torque -> hub angle path is a double integrator (inf, phase -180), the beam outputs finite;
 *    the root torque from the beam's angular momentum, S0 R - M0 = I_b alpha'' + C_v v'';
 *  - the PPF closed loop from the open-loop dense plant and the filter equation written here;
 *  - the MEF closed loop against a dense solve of the closed-loop pencil (rb_linear);
 *  - bad input: empty, negative, NaN and non-increasing frequency lists, unknown names, a
 *    closed loop without controllers.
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

#include "control/linear.h"
#include "rotbeam.h"
#include "analysis_of.h"

#define NU 2
#define NY 4

/* G[k][o][i] from rb_freqresp_eval as complex numbers */
static double complex *eval_fr(const rb_params *p, const rb_sim_options *o, rb_loop loop, int n, const double *w)
{
    rb_freqresp *f = NULL;
    rb_error err = {0};
    rb_status st = rb_freqresp_create(p, ANALYSIS(o), loop, &f, &err);
    if (st != RB_OK) fail_msg("rb_freqresp_create: %s", err.message);
    double *re = malloc(sizeof(double) * n * NY * NU), *im = malloc(sizeof(double) * n * NY * NU);
    st = rb_freqresp_eval(f, n, w, re, im, NULL, NULL, NULL, &err);
    if (st != RB_OK) fail_msg("rb_freqresp_eval: %s", err.message);
    double complex *G = malloc(sizeof *G * n * NY * NU);
    for (int k = 0; k < n * NY * NU; k++) G[k] = re[k] + I * im[k];
    free(re);
    free(im);
    rb_freqresp_destroy(f);
    return G;
}

/* dense C (j w I - A)^-1 B + D of the plant (outputs 0..2) and the hub angle state (output 3) */
static void dense_plant(const rb_plant *pl, double w, double complex *G)
{
    int nx, nu, ny;
    rb_plant_size(pl, &nx, &nu, &ny);
    const double *A = rb_plant_matrix(pl, 'A'), *B = rb_plant_matrix(pl, 'B');
    const double *C = rb_plant_matrix(pl, 'C'), *D = rb_plant_matrix(pl, 'D');
    int ia = -1;
    for (int i = 0; i < nx; i++)
        if (strcmp(rb_plant_state_name(pl, i), "alpha") == 0) ia = i;
    assert_true(ia >= 0);
    double complex *Z = malloc(sizeof *Z * nx * nx), *X = malloc(sizeof *X * nx * nu);
    lapack_int *piv = malloc(sizeof *piv * nx);
    for (int i = 0; i < nx; i++) {
        for (int j = 0; j < nx; j++) Z[i * nx + j] = (i == j ? I * w : 0.0) - A[i * nx + j];
        for (int j = 0; j < nu; j++) X[i * nu + j] = B[i * nu + j];
    }
    assert_int_equal(LAPACKE_zgesv(LAPACK_ROW_MAJOR, nx, nu, Z, nx, piv, X, nu), 0);
    for (int o = 0; o < NY; o++)
        for (int i = 0; i < NU; i++) {
            double complex s = 0.0;
            if (o < 3) {
                s = D[o * nu + i];
                for (int j = 0; j < nx; j++) s += C[o * nx + j] * X[j * nu + i];
            } else {
                s = X[ia * nu + i];
            }
            G[o * NU + i] = s;
        }
    free(Z);
    free(X);
    free(piv);
}

/* |a - b| <= tol * scale, with scale the largest magnitude of the path over the frequencies */
static double path_error(const double complex *G, const double complex *R, int n, int o, int i)
{
    double scale = 0.0, e = 0.0;
    for (int k = 0; k < n; k++) {
        const int at = (k * NY + o) * NU + i;
        if (cabs(R[at]) > scale) scale = cabs(R[at]);
        if (cabs(G[at] - R[at]) > e) e = cabs(G[at] - R[at]);
    }
    return scale > 0 ? e / scale : e;
}

static void compare_with_dense(rb_dyn_model model, double speed, int elements, double damp_a, double damp_b)
{
    rb_params p;
    rb_params_default(&p);
    p.elements = elements;
    p.hub.radius = 0.05;
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = model;
    o.speed = speed;
    p.damping_mass = damp_a;
    p.damping_stiffness = damp_b;
    const double w[] = {0.37, 2.1, 4.3, 4.5, 17.0, 61.0, 250.0, 1900.0};
    const int n = (int)(sizeof w / sizeof w[0]);
    double complex *G = eval_fr(&p, &o, RB_LOOP_OPEN, n, w);
    rb_plant *pl = NULL;
    rb_error err = {0};
    assert_int_equal(rb_plant_create(&p, ANALYSIS(&o), &pl, &err), RB_OK);
    double complex *R = malloc(sizeof *R * n * NY * NU);
    for (int k = 0; k < n; k++) dense_plant(pl, w[k], R + k * NY * NU);
    for (int oo = 0; oo < NY; oo++)
        for (int i = 0; i < NU; i++) {
            const double e = path_error(G, R, n, oo, i);
            print_message("model %d speed %g: %s <- %s relative error %.2e\n", (int)model, speed,
                          rb_freqresp_output_name(oo), rb_freqresp_input_name(i), e);
            assert_true(e < 1e-7);
        }
    rb_plant_destroy(pl);
    free(G);
    free(R);
}

static void test_dense_simplified(void **s)
{
    (void)s;
    compare_with_dense(RB_MODEL_SIMPLIFIED, 0.3, 10, 0.01, 1e-4);
    compare_with_dense(RB_MODEL_SIMPLIFIED, 2.0, 7, 0.0, 0.0);
}

static void test_dense_full(void **s)
{
    (void)s;
    compare_with_dense(RB_MODEL_FULL, 1.0, 8, 0.02, 2e-4);
    compare_with_dense(RB_MODEL_LINEAR, 0.5, 6, 0.0, 1e-4);
}

/* ---- the two-element model at rest, assembled here ------------------------------------------ */

/* DOFs 0..3 = v1, theta1, v2, theta2 (root clamped), 4 = alpha */
static void two_element(const rb_params *p, double complex Mx[25], double complex Kx[25], double Cv[4], double *Ib,
                        double *Ih)
{
    const double rhoA = p->beam.density * p->beam.area, EI = p->beam.youngs_modulus * p->beam.second_moment;
    const double L = p->beam.length, l = L / 2, R = p->hub.radius;
    const double m[16] = {156, 22 * l, 54, -13 * l, 22 * l, 4 * l * l, 13 * l, -3 * l * l,
                          54, 13 * l, 156, -22 * l, -13 * l, -3 * l * l, -22 * l, 4 * l * l};
    const double k[16] = {12, 6 * l, -12, 6 * l, 6 * l, 4 * l * l, -6 * l, 2 * l * l,
                          -12, -6 * l, 12, -6 * l, 6 * l, 2 * l * l, -6 * l, 4 * l * l};
    memset(Mx, 0, sizeof(double complex) * 25);
    memset(Kx, 0, sizeof(double complex) * 25);
    memset(Cv, 0, sizeof(double) * 4);
    for (int e = 0; e < 2; e++) {
        const int dof[4] = {2 * e - 2, 2 * e - 1, 2 * e, 2 * e + 1};
        const double x0 = R + e * l;
        /* int_0^l (x0 + x) N_a dx for the Hermite functions N1..N4 */
        const double c[4] = {x0 * l / 2 + 3 * l * l / 20, x0 * l * l / 12 + l * l * l / 30, x0 * l / 2 + 7 * l * l / 20,
                             -x0 * l * l / 12 - l * l * l / 20};
        for (int a = 0; a < 4; a++) {
            if (dof[a] < 0) continue;
            Cv[dof[a]] += rhoA * c[a];
            for (int b = 0; b < 4; b++) {
                if (dof[b] < 0) continue;
                Mx[dof[a] * 5 + dof[b]] += rhoA * l / 420 * m[a * 4 + b];
                Kx[dof[a] * 5 + dof[b]] += EI / (l * l * l) * k[a * 4 + b];
            }
        }
    }
    *Ib = rhoA * (pow(R + L, 3) - pow(R, 3)) / 3;
    *Ih = p->hub.inertia;
    for (int a = 0; a < 4; a++) Mx[a * 5 + 4] = Mx[4 * 5 + a] = Cv[a];
    Mx[24] = *Ih + *Ib;
}

static void test_two_element_exact(void **s)
{
    (void)s;
    rb_params p;
    rb_params_default(&p);
    p.elements = 2;
    p.hub.radius = 0.07;
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_SIMPLIFIED;
    o.speed = 0.0;
    o.control.ppf_patch_length = p.beam.length / 2;
    const double w[] = {0.0, 0.5, 3.0, 9.0, 40.0, 300.0};
    const int n = 6;
    double complex *G = eval_fr(&p, &o, RB_LOOP_OPEN, n, w);
    double complex Mx[25], Kx[25];
    double Cv[4], Ib, Ih;
    two_element(&p, Mx, Kx, Cv, &Ib, &Ih);
    for (int k = 1; k < n; k++) {
        double complex Z[25], X[10] = {0};
        for (int i = 0; i < 25; i++) Z[i] = Kx[i] - w[k] * w[k] * Mx[i];
        X[4 * 2 + 0] = 1.0; /* hub torque: hub row */
        X[1 * 2 + 1] = 1.0; /* piezo moment at the patch end x = L/2: theta1 */
        lapack_int piv[5];
        assert_int_equal(LAPACKE_zgesv(LAPACK_ROW_MAJOR, 5, 2, Z, 5, piv, X, 2), 0);
        for (int i = 0; i < 2; i++) {
            double complex ref[4];
            double complex cvv = 0;
            for (int a = 0; a < 4; a++) cvv += Cv[a] * X[a * 2 + i];
            ref[0] = X[2 * 2 + i];
            ref[1] = X[1 * 2 + i];
            ref[2] = -w[k] * w[k] * (Ib * X[4 * 2 + i] + cvv);
            ref[3] = X[4 * 2 + i];
            for (int oo = 0; oo < 4; oo++) {
                const double complex g = G[(k * NY + oo) * NU + i];
                const double e = cabs(g - ref[oo]) / cabs(ref[oo]);
                if (e > 1e-9)
                    fail_msg("w = %g %s <- %s: %g%+gi, exact %g%+gi (rel. error %.2e)", w[k],
                             rb_freqresp_output_name(oo), rb_freqresp_input_name(i), creal(g), cimag(g),
                             creal(ref[oo]), cimag(ref[oo]), e);
            }
        }
    }
    /* DC: torque -> steady hub acceleration gamma = tau / (I_h + I_b), beam K V = -C_v^T gamma;
       piezo -> K V = e_theta1 M, no hub acceleration, alpha = -C_v V / (I_h + I_b) */
    double complex Kb[16], V[8] = {0};
    for (int a = 0; a < 4; a++)
        for (int b = 0; b < 4; b++) Kb[a * 4 + b] = Kx[a * 5 + b];
    const double gamma = 1.0 / (Ih + Ib);
    for (int a = 0; a < 4; a++) V[a * 2 + 0] = -Cv[a] * gamma;
    V[1 * 2 + 1] = 1.0;
    lapack_int piv[4];
    assert_int_equal(LAPACKE_zgesv(LAPACK_ROW_MAJOR, 4, 2, Kb, 4, piv, V, 2), 0);
    double complex cvv = 0;
    for (int a = 0; a < 4; a++) cvv += Cv[a] * V[a * 2 + 1];
    const double complex dc[4][2] = {{V[2 * 2 + 0], V[2 * 2 + 1]},
                                     {V[1 * 2 + 0], V[1 * 2 + 1]},
                                     {Ib * gamma, 0.0},
                                     {INFINITY, -cvv / (Ih + Ib)}};
    for (int oo = 0; oo < 4; oo++)
        for (int i = 0; i < 2; i++) {
            const double complex g = G[oo * NU + i], r = dc[oo][i];
            print_message("DC %s <- %s: %.12g (exact %.12g)\n", rb_freqresp_output_name(oo),
                          rb_freqresp_input_name(i), creal(g), creal(r));
            if (oo == 2 && i == 1) {
                assert_true(cabs(g) < 1e-12 * Ib * gamma);
            } else if (isinf(creal(r))) {
                assert_true(isinf(creal(g)));
            } else {
                assert_true(cabs(g - r) <= 1e-9 * cabs(r));
            }
        }
    free(G);
    /* magnitude and phase of the double integrator at DC: inf and -180 degrees */
    rb_freqresp *f = NULL;
    rb_error err = {0};
    assert_int_equal(rb_freqresp_create(&p, ANALYSIS(&o), RB_LOOP_OPEN, &f, &err), RB_OK);
    double mag[3 * NY * NU], ph[3 * NY * NU];
    const double w3[3] = {0.0, 1e-3, 1e-2};
    int und = -1;
    assert_int_equal(rb_freqresp_eval(f, 3, w3, NULL, NULL, mag, ph, &und, &err), RB_OK);
    assert_int_equal(und, 0);
    const int hub = 3 * NU + 0;
    assert_true(isinf(mag[hub]) && mag[hub] > 0);
    assert_float_equal(ph[hub], -180.0, 0.0);
    assert_float_equal(ph[NY * NU + hub], -180.0, 1e-3); /* 1/(j w)^2 times a positive gain */
    assert_float_equal(mag[NY * NU + hub] / mag[2 * NY * NU + hub], 100.0, 1e-3);
    rb_freqresp_destroy(f);
}

/* ---- closed loops ----------------------------------------------------------------------------- */

static void test_closed_ppf(void **s)
{
    (void)s;
    rb_params p;
    rb_params_default(&p);
    p.elements = 8;
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_SIMPLIFIED;
    o.speed = 0.4;
    o.control.ppf_enabled = 1;
    o.control.ppf_gain = 0.6;
    o.control.ppf_patch_length = 0.11;
    const double w[] = {0.8, 3.9, 4.3, 4.7, 12.0, 80.0};
    const int n = 6;
    double complex *G = eval_fr(&p, &o, RB_LOOP_CLOSED, n, w);
    rb_plant *pl = NULL;
    rb_error err = {0};
    assert_int_equal(rb_plant_create(&p, ANALYSIS(&o), &pl, &err), RB_OK);
    rb_linear *l = NULL;
    assert_int_equal(rb_linear_create(&p, &o, &l, &err), RB_OK); /* for the gain G = g / (S K0^-1 S^T) */
    const double Gain = l->d->G, wf = o.control.ppf_frequency, xf = o.control.ppf_damping;
    rb_linear_destroy(l);
    double maxe = 0;
    for (int k = 0; k < n; k++) {
        double complex P[NY * NU], ref[NY * NU];
        dense_plant(pl, w[k], P);
        const double complex sk = I * w[k];
        const double complex kf = Gain * wf * wf / (sk * sk + 2 * xf * wf * sk + wf * wf);
        /* m = kf theta + d, theta = P_1 . (tau, m): theta = (P_10 tau + P_11 d) / (1 - P_11 kf) */
        for (int i = 0; i < NU; i++) {
            const double complex theta = P[1 * NU + i] / (1.0 - P[1 * NU + 1] * kf);
            for (int oo = 0; oo < NY; oo++) ref[oo * NU + i] = P[oo * NU + i] + P[oo * NU + 1] * kf * theta;
        }
        for (int j = 0; j < NY * NU; j++) {
            const double e = cabs(G[k * NY * NU + j] - ref[j]) / cabs(ref[j]);
            if (e > maxe) maxe = e;
        }
    }
    print_message("PPF closed loop against plant + filter: max relative error %.2e\n", maxe);
    assert_true(maxe < 1e-7);
    rb_plant_destroy(pl);
    free(G);
}

static void test_closed_mef(void **s)
{
    (void)s;
    rb_params p;
    rb_params_default(&p);
    p.elements = 9;
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_FULL;
    o.speed = 1.0;
    o.control.mef_enabled = 1;
    o.control.mef_g1 = 40;
    o.control.mef_g2 = 12;
    o.control.mef_g3 = 5;
    o.control.ppf_enabled = 1;
    o.control.ppf_gain = 0.5;
    const double w[] = {0.0, 0.9, 4.2, 15.0, 150.0};
    const int n = 5;
    double complex *G = eval_fr(&p, &o, RB_LOOP_CLOSED, n, w);
    rb_linear *l = NULL;
    rb_error err = {0};
    assert_int_equal(rb_linear_create(&p, &o, &l, &err), RB_OK);
    const int N = l->N, tip = l->d->ov + l->d->nv - 2, oa = l->d->oa;
    const int itp = l->d->itp;
    double complex *R = calloc((size_t)n * NY * NU, sizeof *R);
    for (int k = 0; k < n; k++) {
        double complex *Z = malloc(sizeof *Z * N * N), *X = calloc((size_t)2 * N, sizeof *X);
        lapack_int *piv = malloc(sizeof *piv * N);
        for (int i = 0; i < N * N; i++) Z[i] = l->A[i] + I * w[k] * l->B[i] - w[k] * w[k] * l->M[i];
        X[oa * 2 + 0] = 1.0;
        X[itp * 2 + 1] = 1.0;
        X[oa * 2 + 1] = -o.control.mef_g3; /* the MEF sees the moment's root end in the root torque */
        assert_int_equal(LAPACKE_zgesv(LAPACK_ROW_MAJOR, N, 2, Z, N, piv, X, 2), 0);
        const int pick[3] = {tip, itp, oa}, outs[3] = {0, 1, 3};
        for (int c = 0; c < 3; c++)
            for (int i = 0; i < 2; i++) R[(k * NY + outs[c]) * NU + i] = X[pick[c] * 2 + i];
        free(Z);
        free(X);
        free(piv);
    }
    double maxe = 0;
    const int outs[3] = {0, 1, 3};
    for (int c = 0; c < 3; c++)
        for (int i = 0; i < 2; i++) {
            const double e = path_error(G, R, n, outs[c], i);
            if (e > maxe) maxe = e;
        }
    free(R);
    print_message("MEF + PPF closed loop against the dense pencil: max relative error %.2e\n", maxe);
    assert_true(maxe < 1e-7);
    rb_linear_destroy(l);
    free(G);
}

/* ---- bad input ------------------------------------------------------------------------------- */

static void test_bad_input(void **s)
{
    (void)s;
    rb_params p;
    rb_params_default(&p);
    p.elements = 4;
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_SIMPLIFIED;
    rb_freqresp *f = NULL;
    rb_error err = {0};
    assert_int_equal(rb_freqresp_create(&p, ANALYSIS(&o), RB_LOOP_CLOSED, &f, &err), RB_ERR_INVALID);
    assert_null(f);
    assert_non_null(strstr(err.message, "no controller"));
    assert_int_equal(rb_freqresp_create(NULL, ANALYSIS(&o), RB_LOOP_OPEN, &f, &err), RB_ERR_INVALID);
    assert_int_equal(rb_freqresp_create(&p, ANALYSIS(&o), RB_LOOP_OPEN, &f, &err), RB_OK);
    double mag[3 * NY * NU];
    const double neg[2] = {-1.0, 2.0}, flat[3] = {1.0, 2.0, 2.0}, down[2] = {3.0, 1.0}, bad[2] = {1.0, NAN};
    assert_int_equal(rb_freqresp_eval(f, 0, neg, NULL, NULL, mag, NULL, NULL, &err), RB_ERR_INVALID);
    assert_int_equal(rb_freqresp_eval(f, 2, neg, NULL, NULL, mag, NULL, NULL, &err), RB_ERR_RANGE);
    assert_non_null(strstr(err.message, "frequency 1"));
    assert_int_equal(rb_freqresp_eval(f, 3, flat, NULL, NULL, mag, NULL, NULL, &err), RB_ERR_RANGE);
    assert_non_null(strstr(err.message, "frequency 3"));
    assert_int_equal(rb_freqresp_eval(f, 2, down, NULL, NULL, mag, NULL, NULL, &err), RB_ERR_RANGE);
    assert_int_equal(rb_freqresp_eval(f, 2, bad, NULL, NULL, mag, NULL, NULL, &err), RB_ERR_RANGE);
    assert_int_equal(rb_freqresp_input_index("hub_torque"), 0);
    assert_int_equal(rb_freqresp_output_index("hub_angle"), 3);
    assert_int_equal(rb_freqresp_input_index("tip_deflection"), -1);
    assert_int_equal(rb_freqresp_output_index("bogus"), -1);
    assert_int_equal(rb_freqresp_output_index(NULL), -1);
    assert_null(rb_freqresp_output_name(4));
    rb_freqresp_destroy(f);
    rb_freqresp_destroy(NULL);
    /* the full model at speed: no DC limit, refused with the reason */
    o.model = RB_MODEL_FULL;
    o.speed = 1.0;
    assert_int_equal(rb_freqresp_create(&p, ANALYSIS(&o), RB_LOOP_OPEN, &f, &err), RB_OK);
    const double zero[1] = {0.0};
    assert_int_equal(rb_freqresp_eval(f, 1, zero, NULL, NULL, mag, NULL, NULL, &err), RB_ERR_UNSUPPORTED);
    rb_freqresp_destroy(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dense_simplified), cmocka_unit_test(test_dense_full),
        cmocka_unit_test(test_two_element_exact), cmocka_unit_test(test_closed_ppf),
        cmocka_unit_test(test_closed_mef),       cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests_name("freqresp", tests, NULL, NULL);
}
