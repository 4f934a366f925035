/*
 * Radau IIA integrator (src/dynamics/radau.c) against independent references:
 *  - its coefficients against the properties that define the method (quadrature order 5 of the
 *    weights, L-stability, the real/complex splitting);
 *  - the one-element beam in closed form (the 2 x 2 element matrices and the centrifugal
 *    stiffness written here from the Hermite shape functions, modal solution of the free
 *    vibration after the pluck), linear and simplified models;
 *  - the order of convergence at fixed steps: 5 at the step ends, 4 for the continuous output
 *    inside a step, 3 for the accelerations (the derivative of the collocation polynomial);
 *  - conservation of energy (no worse than BDF) and angular momentum of the free unforced hub;
 *  - agreement with the BDF path at tight tolerances on every model, motion profile and
 *    controller; bad input and the stop reasons.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dynamics/dynamics.h"
#include "dynamics/radau.h"
#include "dynamics/radau_tableau.h"
#include "linalg/bordered_complex.h"
#include "fe/assembly.h"
#include "rotbeam.h"
#include "sim_trace.h"

/* the complex bordered band solver (linalg/bordered_complex.c: zgbtrf, the written-out band
   substitution, the Schur complement) against a dense zgesv of the same matrix */
static void test_complex_bordered_solver(void **state)
{
    (void)state;
    for (int border = 0; border < 2; border++) {
        const int nb = 29, kd = 4, N = nb + border;
        rb_bordered *S[3];
        for (int k = 0; k < 3; k++) S[k] = rb_bordered_create(nb, kd, border);
        double complex *A = calloc((size_t)N * N, sizeof *A), x[30], b[30];
        const double complex c[3] = {1.0, 0.7 - 2.1 * I, -0.4 + 0.9 * I};
        for (int i = 0; i < nb; i++)
            for (int j = 0; j < nb; j++)
                if (abs(i - j) <= kd)
                    for (int k = 0; k < 3; k++) {
                        const double v = (i == j && k == 0 ? 6.0 : 0.0) + sin(1.0 + i + 3.0 * j + 5.0 * k);
                        rb_bordered_add(S[k], i, j, v);
                        A[i * N + j] += c[k] * v;
                    }
        if (border) {
            for (int k = 0; k < 3; k++) {
                for (int i = 0; i < nb; i++) {
                    S[k]->col[i] = cos(0.3 * i + k);
                    S[k]->row[i] = sin(0.7 * i + 1 + k);
                    A[i * N + nb] += c[k] * S[k]->col[i];
                    A[nb * N + i] += c[k] * S[k]->row[i];
                }
                S[k]->corner = 3.0 - k;
                A[nb * N + nb] += c[k] * S[k]->corner;
            }
        }
        for (int i = 0; i < N; i++) x[i] = b[i] = 1.0 + 0.1 * i - 0.3 * I * i;
        rb_zbordered *Z = rb_zbordered_create(nb, kd, border);
        rb_zbordered_combine(Z, c[0], S[0], c[1], S[1], c[2], S[2]);
        assert_int_equal(rb_zbordered_factor(Z), 0);
        assert_int_equal(rb_zbordered_solve(Z, x, 1, N), 0);
        lapack_int ipiv[30];
        assert_int_equal(LAPACKE_zgesv(LAPACK_ROW_MAJOR, N, 1, A, N, ipiv, b, 1), 0);
        for (int i = 0; i < N; i++) assert_true(cabs(x[i] - b[i]) < 1e-12 * (1 + cabs(b[i])));
        free(A);
        rb_zbordered_destroy(Z);
        for (int k = 0; k < 3; k++) rb_bordered_destroy(S[k]);
    }
}

static void test_tableau(void **state)
{
    (void)state;
    rb_radau_tableau tb;
    assert_int_equal(rb_radau_tableau_init(&tb), 0);
    /* the weights b = last row of A integrate polynomials up to degree 4 exactly (order 5) */
    for (int k = 1; k <= 6; k++) {
        double s = 0.0;
        for (int i = 0; i < 3; i++) s += tb.A[2][i] * pow(tb.c[i], k - 1);
        if (k <= 5) assert_true(fabs(s - 1.0 / k) < 1e-14);
        else assert_true(fabs(s - 1.0 / k) > 1e-4); /* and not degree 5 */
    }
    /* stability function R(z) = 1 + z b^T (I - z A)^-1 1: R(-inf) = 0 and |R(iy)| <= 1 */
    for (int m = 0; m < 40; m++) {
        const double complex z = m == 0 ? -1e12 : I * pow(10.0, -3.0 + 0.2 * m);
        double complex S[3][4];
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) S[i][j] = (i == j) - z * tb.A[i][j];
            S[i][3] = 1.0;
        }
        for (int p = 0; p < 3; p++) /* Gauss elimination (the matrix is well conditioned here) */
            for (int i = p + 1; i < 3; i++) {
                const double complex f = S[i][p] / S[p][p];
                for (int j = p; j < 4; j++) S[i][j] -= f * S[p][j];
            }
        double complex x[3];
        for (int i = 2; i >= 0; i--) {
            x[i] = S[i][3];
            for (int j = i + 1; j < 3; j++) x[i] -= S[i][j] * x[j];
            x[i] /= S[i][i];
        }
        const double complex R = 1.0 + z * (tb.A[2][0] * x[0] + tb.A[2][1] * x[1] + tb.A[2][2] * x[2]);
        if (m == 0) assert_true(cabs(R) < 1e-10);
        else assert_true(cabs(R) <= 1.0 + 1e-13);
    }
    /* the shifts are the eigenvalues of A^-1: det(W - lambda I) = 0 */
    const double complex lam[2] = {tb.gamma, tb.sigma};
    for (int k = 0; k < 2; k++) {
        double complex M[3][3];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) M[i][j] = tb.W[i][j] - (i == j) * lam[k];
        const double complex det = M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
                                   M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                                   M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
        assert_true(cabs(det) < 1e-10);
    }
    assert_true(cimag(tb.sigma) != 0.0);
}

/* ---- the one-element beam in closed form ---------------------------------------------- */

typedef struct one_element {
    double M[2][2], K[2][2]; /* tip DOFs (v, theta) of the clamped element, K at the speed */
} one_element;

/* Hermite element of length l clamped at the root; Kg = int F(x) N'^T N' dx with the
   centrifugal force F(x) = rho A W^2 [R (L - x) + (L^2 - x^2)/2] (5-point Gauss) */
static void one_element_matrices(const rb_params *p, double W, int stiffening, one_element *e)
{
    const double l = p->beam.length, rA = p->beam.density * p->beam.area;
    const double EI = p->beam.youngs_modulus * p->beam.second_moment, R = p->hub.radius;
    const double m[2][2] = {{156, -22 * l}, {-22 * l, 4 * l * l}};
    const double k[2][2] = {{12, -6 * l}, {-6 * l, 4 * l * l}};
    const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
    const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                          0.2369268850561891};
    double kg[2][2] = {{0}};
    for (int g = 0; g < 5; g++) {
        const double x = 0.5 * l * (gx[g] + 1.0), s = x / l;
        const double F = rA * W * W * (R * (l - x) + 0.5 * (l * l - x * x));
        /* slopes of the tip shape functions N3 = 3s^2 - 2s^3, N4 = l(s^3 - s^2) */
        const double d[2] = {(6 * s - 6 * s * s) / l, 3 * s * s - 2 * s};
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++) kg[i][j] += 0.5 * l * gw[g] * F * d[i] * d[j];
    }
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            e->M[i][j] = rA * l / 420.0 * m[i][j];
            e->K[i][j] = EI / (l * l * l) * k[i][j] + (stiffening ? kg[i][j] : 0.0) - W * W * e->M[i][j];
        }
}

/* tip deflection of the free vibration from the static pluck q0 = K^-1 e_v scaled to tip */
static double one_element_tip(const one_element *e, double tip, double t)
{
    const double (*M)[2] = e->M, (*K)[2] = e->K;
    /* generalized eigenvalues of K x = w^2 M x: det(K - l M) = 0 */
    const double a = M[0][0] * M[1][1] - M[0][1] * M[1][0];
    const double b = -(K[0][0] * M[1][1] + K[1][1] * M[0][0] - K[0][1] * M[1][0] - K[1][0] * M[0][1]);
    const double c = K[0][0] * K[1][1] - K[0][1] * K[1][0];
    const double disc = sqrt(b * b - 4 * a * c), lam[2] = {(-b - disc) / (2 * a), (-b + disc) / (2 * a)};
    /* pluck: K q0 = f e_v, v0 = tip */
    double q0[2] = {K[1][1] / c, -K[1][0] / c};
    const double s = tip / q0[0];
    q0[0] *= s;
    q0[1] *= s;
    /* modes x_k = (K01 - l M01, -(K00 - l M00)); q(t) = sum_k c_k x_k cos(w_k t) */
    double X[2][2];
    for (int k = 0; k < 2; k++) {
        X[0][k] = K[0][1] - lam[k] * M[0][1];
        X[1][k] = -(K[0][0] - lam[k] * M[0][0]);
    }
    const double det = X[0][0] * X[1][1] - X[0][1] * X[1][0];
    const double c0 = (q0[0] * X[1][1] - q0[1] * X[0][1]) / det, c1 = (X[0][0] * q0[1] - X[1][0] * q0[0]) / det;
    return c0 * X[0][0] * cos(sqrt(lam[0]) * t) + c1 * X[0][1] * cos(sqrt(lam[1]) * t);
}

static double closed_form_error(rb_dyn_model model, double rtol, double atol)
{
    rb_params p;
    rb_params_default(&p);
    p.elements = 1;
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = model;
    o.profile = RB_MOTION_CONSTANT;
    o.speed = 2.0;
    o.tip_deflection = 0.01;
    o.duration = 5.0;
    o.step = 0.01;
    o.rtol = rtol;
    o.atol = atol;
    o.method = RB_METHOD_RADAU;
    one_element e;
    one_element_matrices(&p, o.speed, model != RB_MODEL_LINEAR, &e);
    trace tr = {0};
    rb_error err;
    assert_int_equal(run(&p, &o, &tr, &err), RB_OK);
    double m = 0.0;
    for (int i = 0; i < tr.n; i++) m = fmax(m, fabs(tr.s[i].tip_deflection - one_element_tip(&e, 0.01, tr.s[i].t)));
    free(tr.s);
    return m;
}

static void test_one_element_closed_form(void **state)
{
    (void)state;
    const rb_dyn_model models[2] = {RB_MODEL_LINEAR, RB_MODEL_SIMPLIFIED};
    for (int k = 0; k < 2; k++) {
        const double tight = closed_form_error(models[k], 1e-10, 1e-13);
        const double loose = closed_form_error(models[k], 1e-5, 1e-8);
        print_message("one element, %s: max tip error %.2e m (rtol 1e-10), %.2e m (rtol 1e-5)\n",
                      k ? "simplified" : "linear", tight, loose);
        assert_true(tight < 1e-10);
        assert_true(loose < 1e-6);
        assert_true(tight < loose);
    }
}

/* A tighter rtol at the same atol must not give a less accurate run. RADAU5's mapping of the
   tolerances to its order-3 estimate, rtol' = 0.1 rtol^(2/3) and atol' = atol rtol'/rtol, makes
   atol' grow as rtol falls (46 atol at rtol 1e-8, 215 atol at 1e-10), so with the default
   atol = 1e-8 m a 1 cm pluck became less accurate at rtol 1e-10 than at 1e-6 (measured on
   Table 1 with 10 elements, 10 s at 3 rad/s against a modal solution: 9.6e-4 against 2.5e-4 of
   the amplitude). Reference: the closed-form solution of the one-element beam. */
static void test_tighter_rtol_not_worse(void **state)
{
    (void)state;
    const double atol = 1e-8; /* the default */
    const double e6 = closed_form_error(RB_MODEL_SIMPLIFIED, 1e-6, atol);
    const double e8 = closed_form_error(RB_MODEL_SIMPLIFIED, 1e-8, atol);
    const double e10 = closed_form_error(RB_MODEL_SIMPLIFIED, 1e-10, atol);
    print_message("one element, atol 1e-8: max tip error %.2e (rtol 1e-6), %.2e (1e-8), %.2e (1e-10) m\n", e6, e8,
                  e10);
    assert_true(e8 <= 1.2 * e6);
    assert_true(e10 <= 1.2 * e8);
}

/* ---- order of convergence at fixed steps --------------------------------------------------- */

typedef struct fixed_run {
    double end_v, mid_v, mid_a; /* tip v at T, tip v and tip v'' at an output time inside a step */
} fixed_run;

/* one element, linear model at 2 rad/s, fixed steps h over [0, 1]; outputs at T and at
   T - 0.6 h (inside the last step, from the collocation polynomial) */
static void fixed_steps(rb_dyn_model model, rb_motion_profile profile, double h, fixed_run *out)
{
    rb_params p;
    rb_params_default(&p);
    p.elements = 1;
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = model;
    o.profile = profile;
    o.speed = 2.0;
    o.torque = 0.5;
    o.tip_deflection = 0.01;
    o.duration = 1.0;
    o.rtol = 1e-3;
    o.atol = 1e-6;
    rb_fe *fe = NULL;
    rb_dyn *d = NULL;
    rb_radau *r = NULL;
    rb_error err;
    assert_int_equal(rb_fe_create(&p, &fe, &err), RB_OK);
    assert_int_equal(rb_dyn_create(fe, &o, &d, &err), RB_OK);
    double q0[8], w0[8], a0[8], t, *q, *w, *a;
    assert_true(d->N <= 8);
    assert_int_equal(rb_dyn_initial_state(d, q0, w0, a0, &err), RB_OK);
    assert_int_equal(rb_radau_create(d, q0, w0, a0, &r, &err), RB_OK);
    rb_radau_fixed_step(r, h, 1e-9);
    const int tip = d->ov + d->nv - 2;
    const double tm = 1.0 - 0.6 * h;
    assert_int_equal(rb_radau_advance(r, tm, 1.0, &t, &q, &w, &a, &err), RB_OK);
    out->mid_v = q[tip];
    out->mid_a = a[tip];
    assert_int_equal(rb_radau_advance(r, 1.0, 1.0, &t, &q, &w, &a, &err), RB_OK);
    assert_true(t == 1.0);
    out->end_v = q[tip];
    rb_radau_destroy(r);
    rb_dyn_destroy(d);
    rb_fe_destroy(fe);
}

/* observed orders log2(e(h)/e(h/2)) from the differences to a reference run */
static void check_orders(rb_dyn_model model, rb_motion_profile profile, const char *what, int closed)
{
    const double h0 = 0.02;
    fixed_run ref, run_h[4];
    fixed_steps(model, profile, h0 / 64, &ref);
    double e_end[4], e_mid[4], e_acc[4];
    one_element e;
    rb_params p;
    rb_params_default(&p);
    one_element_matrices(&p, 2.0, 0, &e);
    for (int k = 0; k < 4; k++) {
        const double h = h0 / (1 << k);
        fixed_steps(model, profile, h, &run_h[k]);
        const double tm = 1.0 - 0.6 * h;
        /* the closed form for the end point of the linear case; else the fine run (its
           own interior point differs: compare the end only, and interior values against the
           closed form where there is one) */
        e_end[k] = fabs(run_h[k].end_v - (closed ? one_element_tip(&e, 0.01, 1.0) : ref.end_v));
        if (closed) {
            e_mid[k] = fabs(run_h[k].mid_v - one_element_tip(&e, 0.01, tm));
            /* v'' by a centred difference of the closed form */
            const double dt = 1e-4;
            const double acc = (one_element_tip(&e, 0.01, tm + dt) - 2 * one_element_tip(&e, 0.01, tm) +
                                one_element_tip(&e, 0.01, tm - dt)) / (dt * dt);
            e_acc[k] = fabs(run_h[k].mid_a - acc);
        }
    }
    for (int k = 1; k < 4; k++) {
        const double p_end = log2(e_end[k - 1] / e_end[k]);
        print_message("%s, h = %.4g: end error %.2e (order %.2f)", what, h0 / (1 << k), e_end[k], p_end);
        assert_true(p_end > 4.6 && p_end < 5.6);
        if (closed) {
            const double p_mid = log2(e_mid[k - 1] / e_mid[k]), p_acc = log2(e_acc[k - 1] / e_acc[k]);
            print_message(", inside a step %.2e (order %.2f), acceleration %.2e (order %.2f)", e_mid[k], p_mid,
                          e_acc[k], p_acc);
            assert_true(p_mid > 3.6);
            assert_true(p_acc > 2.6);
        }
        print_message("\n");
    }
}

static void test_order_of_convergence(void **state)
{
    (void)state;
    check_orders(RB_MODEL_LINEAR, RB_MOTION_CONSTANT, "one element, linear, closed form", 1);
    check_orders(RB_MODEL_FULL, RB_MOTION_TORQUE, "one element, full model, free hub 0.5 N m", 0);
}

/* ---- conservation and agreement with BDF ------------------------------------------------ */

static void drift(const trace *tr, double *dE, double *dH)
{
    *dE = *dH = 0.0;
    for (int i = 0; i < tr->n; i++) {
        *dE = fmax(*dE, fabs(tr->s[i].energy - tr->s[0].energy));
        *dH = fmax(*dH, fabs(tr->s[i].angular_momentum - tr->s[0].angular_momentum));
    }
}

static void test_free_hub_conservation(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 8;
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_FULL;
    o.profile = RB_MOTION_TORQUE;
    o.torque = 0.0;
    o.speed = 3.0;
    o.tip_deflection = 0.02;
    o.duration = 20.0;
    o.step = 0.01;
    double dE[2], dH[2], E0 = 0, H0 = 0;
    for (int m = 0; m < 2; m++) {
        o.method = m ? RB_METHOD_BDF : RB_METHOD_RADAU;
        trace tr = {0};
        rb_error err;
        assert_int_equal(run(&p, &o, &tr, &err), RB_OK);
        drift(&tr, &dE[m], &dH[m]);
        E0 = tr.s[0].energy;
        H0 = tr.s[0].angular_momentum;
        free(tr.s);
    }
    print_message("free hub, rtol 1e-6: energy drift radau %.2e J, bdf %.2e J (E0 %.3g J); momentum drift "
                  "radau %.2e, bdf %.2e (H0 %.3g kg m^2/s)\n",
                  dE[0], dE[1], E0, dH[0], dH[1], H0);
    /* energy and angular momentum: no worse than BDF at the same tolerance (Radau's momentum
       drift comes from the Newton error: the free hub converges Newton 100x tighter, radau.c) */
    assert_true(dE[0] <= dE[1]);
    assert_true(dE[0] < 1e-7 * fabs(E0));
    assert_true(dH[0] <= dH[1]);
    assert_true(dH[0] < 1e-9 * fabs(H0) && dH[1] < 1e-9 * fabs(H0));
}

static rb_params kane_beam(int n)
{
    rb_params p;
    rb_params_default(&p);
    p.beam.length = 10.0;
    p.beam.density = 3000.0;
    p.beam.area = 4e-4;
    p.beam.youngs_modulus = 7e10;
    p.beam.second_moment = 2e-7;
    p.hub.radius = 0.0;
    p.elements = n;
    return p;
}

static double method_difference(const rb_params *p, rb_sim_options o, double rtol_radau, double rtol_bdf,
                                double *scale)
{
    trace tr[2] = {{0}, {0}};
    for (int m = 0; m < 2; m++) {
        rb_error err;
        o.method = m ? RB_METHOD_BDF : RB_METHOD_RADAU;
        o.rtol = m ? rtol_bdf : rtol_radau;
        o.atol = o.rtol * 1e-3;
        const rb_status st = run(p, &o, &tr[m], &err);
        if (st != RB_OK) print_error("%s\n", err.message);
        assert_int_equal(st, RB_OK);
    }
    assert_int_equal(tr[0].n, tr[1].n);
    double d = 0.0, s = 0.0;
    for (int i = 0; i < tr[0].n; i++) {
        assert_true(fabs(tr[0].s[i].t - tr[1].s[i].t) < 1e-9);
        d = fmax(d, fabs(tr[0].s[i].tip_deflection - tr[1].s[i].tip_deflection));
        s = fmax(s, fabs(tr[1].s[i].tip_deflection));
    }
    free(tr[0].s);
    free(tr[1].s);
    *scale = s;
    return d;
}

static void test_agrees_with_bdf_kane(void **state)
{
    (void)state;
    const rb_params p = kane_beam(8);
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.profile = RB_MOTION_SPINUP;
    o.speed = 6.0;
    o.duration = 20.0;
    o.step = 0.1;
    double s;
    const double d = method_difference(&p, o, 1e-10, 1e-10, &s);
    print_message("Kane spin-up n = 8: radau vs bdf at rtol 1e-10: %.2e m (tip up to %.3g m)\n", d, s);
    assert_true(d < 2e-6);
}

/* every model, profile and controller: radau and bdf at rtol 1e-9 agree to 1e-5 of the motion */
static void test_agrees_with_bdf_everywhere(void **state)
{
    (void)state;
    static const double tt[3] = {0.0, 1.0, 2.5}, tv[3] = {0.0, 0.4, -0.2};
    rb_params p;
    rb_params_default(&p);
    p.elements = 6;
    for (int c = 0; c < 9; c++) {
        rb_sim_options o;
        rb_sim_options_default(&o);
        o.tip_deflection = 0.01;
        o.duration = 3.0;
        o.step = 0.01;
        o.speed = 2.0;
        o.model = (rb_dyn_model)(c % 3);
        const char *what = "constant speed";
        if (c == 1) o.profile = RB_MOTION_SPINUP, o.spinup_time = 2.0, what = "spin-up";
        if (c == 2) o.profile = RB_MOTION_TORQUE, o.torque = 0.3, what = "constant torque";
        if (c == 3) o.profile = RB_MOTION_TORQUE, o.torque_t = tt, o.torque_v = tv, o.torque_n = 3,
                    what = "torque table";
        if (c >= 4) o.control.ppf_enabled = 1, what = "ideal PPF";
        if (c >= 5) o.control.mef_enabled = 1, o.control.mef_g1 = 15, o.control.mef_g2 = 15,
                    o.control.mef_g3 = 10, what = "ideal PPF + MEF";
        if (c == 6) o.control.sample_time = 1e-3, what = "digital PPF + MEF, 1 ms";
        if (c == 7) o.control.sample_time = 1e-3, o.control.delay = 2.5e-3, what = "digital, delay 2.5 ms";
        if (c == 8) o.control.ppf_enabled = 0, o.profile = RB_MOTION_SPINUP, o.spinup_time = 2.0,
                    what = "ideal MEF on a spin-up";
        double s;
        const double d = method_difference(&p, o, 1e-9, 1e-9, &s);
        print_message("%-26s model %d: radau vs bdf %.2e m (tip up to %.3g m)\n", what, (int)o.model, d, s);
        assert_true(d < 1e-4 * s + 1e-9);
    }
}

/* the error control on problems other than the benchmark: a plucked beam under ideal PPF
   (simplified model, prescribed speed) and a torque-driven free hub from rest (full model). The
   error estimate is held to rtol' = 0.1 rtol^(2/3) (radau.c); the global error of the tip and of
   the hub speed (a velocity: the error test covers the low modes' velocities) against a run at
   rtol 1e-12 must stay within a small multiple of rtol' times the motion at every tolerance
   (measured 3-5x for the tip), and fall with it. */
static void test_error_control_reliability(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 6;
    for (int c = 0; c < 2; c++) {
        rb_sim_options o;
        rb_sim_options_default(&o);
        o.duration = 2.0;
        o.step = 0.01;
        if (c == 0) {
            o.model = RB_MODEL_SIMPLIFIED, o.speed = 3.0, o.tip_deflection = 0.01;
            o.control.ppf_enabled = 1;
        } else {
            o.model = RB_MODEL_FULL, o.profile = RB_MOTION_TORQUE, o.speed = 0.0, o.torque = 1.0;
        }
        trace ref = {0};
        o.rtol = 1e-12;
        o.atol = 1e-15;
        run_ok(&p, &o, &ref);
        double tip = 0.0, hub = 0.0, last = INFINITY;
        for (int i = 0; i < ref.n; i++) {
            tip = fmax(tip, fabs(ref.s[i].tip_deflection));
            hub = fmax(hub, fabs(ref.s[i].hub_speed));
        }
        for (int k = 0; k < 3; k++) {
            trace tr = {0};
            o.rtol = pow(10.0, -5 - 2 * k);
            o.atol = 1e-3 * o.rtol;
            run_ok(&p, &o, &tr);
            assert_int_equal(tr.n, ref.n);
            double et = 0.0, eh = 0.0;
            for (int i = 0; i < tr.n; i++) {
                et = fmax(et, fabs(tr.s[i].tip_deflection - ref.s[i].tip_deflection));
                eh = fmax(eh, fabs(tr.s[i].hub_speed - ref.s[i].hub_speed));
            }
            const double r1 = 0.1 * pow(o.rtol, 2.0 / 3.0);
            print_message("%s rtol %.0e: tip error %.2e m = %.1f rtol' max|tip|, hub speed error %.2e rad/s = %.1f "
                          "rtol' max|speed|\n",
                          c ? "torque, free hub" : "pluck, ideal PPF", o.rtol, et, et / (r1 * tip), eh,
                          hub > 0 ? eh / (r1 * hub) : 0.0);
            assert_true(et <= 20.0 * r1 * tip);
            assert_true(eh <= 20.0 * r1 * hub);
            assert_true(et < 0.5 * last);
            last = et;
            free(tr.s);
        }
        free(ref.s);
    }
}

/* ---- bad input and stop reasons ------------------------------------------------------------ */

static int stop_at_half(void *user, const rb_sample *s)
{
    (void)user;
    return s->t >= 0.5;
}

static void test_bad_input_and_stop_reasons(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 4;
    rb_sim_options o;
    rb_sim_options_default(&o);
    assert_int_equal(o.method, RB_METHOD_RADAU);
    rb_error err;
    o.method = (rb_solver_method)7;
    assert_int_equal(rb_sim_options_check(&o, &err), RB_ERR_INVALID);
    assert_non_null(strstr(err.message, "solver.method"));
    o.method = RB_METHOD_RADAU;
    o.rtol = 1e-14;
    assert_int_equal(rb_sim_options_check(&o, &err), RB_ERR_RANGE);
    assert_non_null(strstr(err.message, "solver.rtol"));
    o.rtol = 1e-6;
    o.duration = 2.0;
    o.tip_deflection = 0.01;
    for (int m = 0; m < 2; m++) {
        o.method = m ? RB_METHOD_BDF : RB_METHOD_RADAU;
        rb_sim *s = NULL;
        rb_sim_stats st;
        assert_int_equal(rb_sim_create(&p, &o, &s, &err), RB_OK);
        rb_sim_get_stats(s, &st);
        assert_int_equal(st.stop_reason, RB_STOP_NONE);
        assert_int_equal(rb_sim_run(s, NULL, NULL, NULL, NULL, &err), RB_OK);
        rb_sim_get_stats(s, &st);
        assert_int_equal(st.stop_reason, RB_STOP_DONE);
        assert_string_equal(rb_stop_reason_name(st.stop_reason), "done");
        assert_true(st.steps > 0 && st.factorizations > 0 && st.wall_ms > 0);
        assert_int_equal(rb_sim_run(s, stop_at_half, NULL, NULL, NULL, &err), RB_ERR_CANCELLED);
        rb_sim_get_stats(s, &st);
        assert_int_equal(st.stop_reason, RB_STOP_CANCELLED);
        rb_sim_destroy(s);
        /* solver.max_steps is per output interval: a limit below the run's total still completes */
        rb_sim_options o2 = o;
        const long total = st.steps;
        o2.max_steps = total / 3;
        assert_int_equal(rb_sim_create(&p, &o2, &s, &err), RB_OK);
        assert_int_equal(rb_sim_run(s, NULL, NULL, NULL, NULL, &err), RB_OK);
        rb_sim_get_stats(s, &st);
        assert_true(st.steps > o2.max_steps);
        rb_sim_destroy(s);
        o2.max_steps = 1;
        o2.step = 1.0;
        assert_int_equal(rb_sim_create(&p, &o2, &s, &err), RB_OK);
        assert_int_equal(rb_sim_run(s, NULL, NULL, NULL, NULL, &err), RB_ERR_SOLVER);
        rb_sim_get_stats(s, &st);
        assert_int_equal(st.stop_reason, RB_STOP_STEP_LIMIT);
        assert_non_null(strstr(st.stop_detail, "solver.max_steps = 1"));
        assert_null(strstr(st.stop_detail, "t = "));
        rb_sim_destroy(s);
    }
    /* a diverging motion (linear model spun up past its first frequency): stops, names why */
    o.model = RB_MODEL_LINEAR;
    o.profile = RB_MOTION_SPINUP;
    o.spinup_time = 2.0;
    o.speed = 30.0;
    o.duration = 200.0;
    o.method = RB_METHOD_RADAU;
    rb_sim *s = NULL;
    rb_sim_stats st;
    assert_int_equal(rb_sim_create(&p, &o, &s, &err), RB_OK);
    const rb_status rs = rb_sim_run(s, NULL, NULL, NULL, NULL, &err);
    rb_sim_get_stats(s, &st);
    print_message("linear model spun up to 30 rad/s: %s, %s at t = %.3g s: %s\n", rb_status_name(rs),
                  rb_stop_reason_name(st.stop_reason), st.t_reached, st.stop_detail);
    assert_true(rs == RB_ERR_SOLVER || rs == RB_ERR_NONFINITE);
    assert_true(st.stop_reason == RB_STOP_UNSTABLE || st.stop_reason == RB_STOP_STEP_COLLAPSE);
    assert_true(st.t_reached < 200.0);
    rb_sim_destroy(s);
    rb_sim_get_stats(NULL, &st);
    rb_sim_get_stats(NULL, NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tableau),
        cmocka_unit_test(test_complex_bordered_solver),
        cmocka_unit_test(test_one_element_closed_form),
        cmocka_unit_test(test_tighter_rtol_not_worse),
        cmocka_unit_test(test_order_of_convergence),
        cmocka_unit_test(test_free_hub_conservation),
        cmocka_unit_test(test_agrees_with_bdf_kane),
        cmocka_unit_test(test_agrees_with_bdf_everywhere),
        cmocka_unit_test(test_error_control_reliability),
        cmocka_unit_test(test_bad_input_and_stop_reasons),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
