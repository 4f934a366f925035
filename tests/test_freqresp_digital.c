/*
 * Frequency response of the digital closed loop (rb_freqresp, control.sample_time > 0) against
 * references written here:
 *  - the sampled-data loop re-derived from the dense continuous plant of rb_plant_create
 *    (A, B, C, D): the one-period map by a Taylor-series matrix exponential (scaling and
 *    squaring; the library uses a Pade approximant) of the augmented [A B; 0 0], the zero-order
 *    hold of the inputs split at the actuation delay D = m T + delta, the PPF filter's own
 *    discretisation, the MEF law of Eq. 51 on the plant's outputs just before t_k, and the delay
 *    as the factor z^-m in the equations (the library keeps a queue of delay states), solved
 *    densely at z = e^{j w T}. Tolerance 1e-7 (simplified), 1e-6 (full model): the reference's
 *    own squaring error for the stiff axial modes is of that size (it falls as fewer squarings
 *    are used: 4e-6 / 1.9e-6 / 1.5e-7 with the scaling threshold 1/4, 1/100, 2);
 *  - two elements at rest, the plant assembled here from the textbook Hermite matrices (nothing
 *    of the library's model), through the same reference loop;
 *  - the ideal (continuous) closed loop as T -> 0: the difference falls like T;
 *  - the definition of the response: r_k held from t_k to t_{k+1}, outputs at t_k^-;
 *  - bad input: a frequency above Nyquist, frequency 0 on the free hub's pole at z = 1.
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

/* G[k][o][i] from rb_freqresp_eval */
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

/* C = A B (n x n row-major) */
static void matmul(int n, const double *A, const double *B, double *C)
{
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double s = 0;
            for (int k = 0; k < n; k++) s += A[i * n + k] * B[k * n + j];
            C[i * n + j] = s;
        }
}

/* E = exp(A) by a Taylor series of degree 30 after scaling to ||A||_inf <= 3 (truncation < 1e-16; fewer squarings: each multiplies the error of the stiff axial modes), then squaring */
static void expm_taylor(int n, const double *A, double *E)
{
    double nrm = 0;
    for (int i = 0; i < n; i++) {
        double r = 0;
        for (int j = 0; j < n; j++) r += fabs(A[i * n + j]);
        if (r > nrm) nrm = r;
    }
    int sq = 0;
    while (nrm > 3.0) {
        nrm /= 2;
        sq++;
    }
    double *M = malloc(sizeof *M * n * n), *T = malloc(sizeof *T * n * n), *U = malloc(sizeof *U * n * n);
    for (int i = 0; i < n * n; i++) M[i] = ldexp(A[i], -sq);
    for (int i = 0; i < n * n; i++) E[i] = T[i] = (i % (n + 1) == 0) ? 1.0 : 0.0;
    for (int k = 1; k <= 30; k++) {
        matmul(n, T, M, U);
        for (int i = 0; i < n * n; i++) {
            T[i] = U[i] / k;
            E[i] += T[i];
        }
    }
    for (int r = 0; r < sq; r++) {
        matmul(n, E, E, U);
        memcpy(E, U, sizeof *E * n * n);
    }
    free(M);
    free(T);
    free(U);
}

/* P = e^{A tau} (nx x nx) and Q = Int_0^tau e^{A s} ds B (nx x nb) from exp([A B; 0 0] tau) */
static void zoh(int nx, int nb, const double *A, const double *B, double tau, double *P, double *Q)
{
    const int na = nx + nb;
    double *G = calloc((size_t)na * na, sizeof *G), *E = malloc(sizeof *E * na * na);
    for (int i = 0; i < nx; i++) {
        for (int j = 0; j < nx; j++) G[i * na + j] = A[i * nx + j] * tau;
        for (int j = 0; j < nb; j++) G[i * na + nx + j] = B[i * nb + j] * tau;
    }
    expm_taylor(na, G, E);
    for (int i = 0; i < nx; i++) {
        for (int j = 0; j < nx; j++) P[i * nx + j] = E[i * na + j];
        for (int j = 0; j < nb; j++) Q[i * nb + j] = E[i * na + nx + j];
    }
    free(G);
    free(E);
}

/* the reference loop, built once for a model */
typedef struct ref_loop {
    int nx, ia, iad, ppf, mef;
    long m;
    double T;
    const double *C, *D;
    double *Phi, *Gam0, *Gam1, *Game; /* x_{k+1} = Phi x + Gam1 u_{k-m-1} + Gam0 u_{k-m} + Game r_k */
    double Phif[4], Gamf[2], Gain;
    double *Kx, Kv[4]; /* tau_k = Kx x_k + Kv . (held before t_k), row 0 of u; row 1: Gain xf_0 */
} ref_loop;

/* the loop of the continuous plant x' = A x + B u, y = C x + D u (nx states, 2 inputs, 3 outputs:
   tip, sensor, root torque), hub angle and rate the states ia, iad */
static void ref_build(ref_loop *r, int nx, const double *A, const double *B, const double *C, const double *D, int ia,
                      int iad, const rb_params *p, const rb_sim_options *o, double Gain)
{
    r->nx = nx;
    r->C = C;
    r->D = D;
    r->ia = ia;
    r->iad = iad;
    assert_true(r->ia >= 0 && r->iad >= 0);
    const double T = o->control.sample_time;
    r->T = T;
    r->m = (long)floor(o->control.delay / T + 1e-9);
    double delta = o->control.delay - r->m * T;
    if (delta < 1e-9 * T) delta = 0;
    r->ppf = o->control.ppf_enabled;
    r->mef = o->control.mef_enabled;
    r->Gain = Gain;
    const size_t n2 = (size_t)nx * nx;
    double *P1 = malloc(sizeof *P1 * n2), *P2 = malloc(sizeof *P2 * n2), *Q1 = malloc(sizeof *Q1 * nx * 2);
    double *Q2 = malloc(sizeof *Q2 * nx * 2);
    r->Phi = malloc(sizeof *r->Phi * n2);
    r->Gam0 = malloc(sizeof(double) * nx * 2);
    r->Gam1 = malloc(sizeof(double) * nx * 2);
    r->Game = malloc(sizeof(double) * nx * 2);
    zoh(nx, 2, A, B, T - delta, P1, Q1);
    zoh(nx, 2, A, B, delta, P2, Q2);
    matmul(nx, P1, P2, r->Phi);
    for (int i = 0; i < nx; i++)
        for (int j = 0; j < 2; j++) {
            double s = 0;
            for (int k = 0; k < nx; k++) s += P1[i * nx + k] * Q2[k * 2 + j];
            r->Gam1[i * 2 + j] = s;
            r->Gam0[i * 2 + j] = Q1[i * 2 + j];
            r->Game[i * 2 + j] = s + Q1[i * 2 + j];
        }
    /* PPF filter eta'' + 2 xi wf eta' + wf^2 eta = wf^2 theta, zero-order hold of theta */
    const double wf = o->control.ppf_frequency, xi = o->control.ppf_damping;
    const double Af[4] = {0, 1, -wf * wf, -2 * xi * wf}, Bf[2] = {0, wf * wf};
    zoh(2, 1, Af, Bf, T, r->Phif, r->Gamf);
    /* MEF, Eq. 51 about the steady spin: tau = -g1 alpha - g2 alpha' - g3 (root torque - I_b alpha''),
       at t_k^-: root torque = C_2 x + D_2 v, alpha'' = A_iad x + B_iad v, v the inputs held before t_k */
    const double g1 = o->control.mef_g1, g2 = o->control.mef_g2, g3 = o->control.mef_g3;
    const double rhoA = p->beam.density * p->beam.area, L = p->beam.length, R = p->hub.radius;
    const double Ib = rhoA * (pow(R + L, 3) - pow(R, 3)) / 3;
    r->Kx = calloc((size_t)nx, sizeof *r->Kx);
    memset(r->Kv, 0, sizeof r->Kv);
    if (r->mef) {
        for (int j = 0; j < nx; j++) r->Kx[j] = -g3 * (r->C[2 * nx + j] - Ib * A[r->iad * nx + j]);
        r->Kx[r->ia] -= g1;
        r->Kx[r->iad] -= g2;
        for (int j = 0; j < 2; j++) r->Kv[j] = -g3 * (r->D[2 * 2 + j] - Ib * B[r->iad * 2 + j]);
    }
    free(P1);
    free(P2);
    free(Q1);
    free(Q2);
}

static void ref_free(ref_loop *r)
{
    free(r->Phi);
    free(r->Gam0);
    free(r->Gam1);
    free(r->Game);
    free(r->Kx);
}

/*
 * At z: unknowns X (nx), Xf (2), U (2) for each input r = e_i:
 *   z X = Phi X + (Gam0 z^-m + Gam1 z^-m-1) U + Game r
 *   z Xf = Phif Xf + Gamf theta(X)                        (PPF; else Xf = 0)
 *   U_0 = Kx X + Kv (z^-m-1 U + z^-1 r)                    (MEF; else U_0 = 0)
 *   U_1 = Gain Xf_0                                        (PPF; else U_1 = 0)
 *   y = C X + D (z^-m-1 U + z^-1 r), hub angle = X_alpha
 */
static void ref_eval(const ref_loop *r, double w, double complex *G)
{
    const int nx = r->nx, n = nx + 4;
    const double complex z = cexp(I * w * r->T), zm = cexp(-I * w * r->T * r->m), zm1 = zm / z, z1 = 1.0 / z;
    double complex *M = calloc((size_t)n * n, sizeof *M), *X = calloc((size_t)n * 2, sizeof *X);
    lapack_int *piv = malloc(sizeof *piv * n);
    const int of = nx, ou = nx + 2;
#define MA(i, j) M[(size_t)(i) * n + (j)]
    for (int i = 0; i < nx; i++) {
        MA(i, i) = z;
        for (int j = 0; j < nx; j++) MA(i, j) -= r->Phi[i * nx + j];
        for (int k = 0; k < 2; k++) {
            MA(i, ou + k) = -(r->Gam0[i * 2 + k] * zm + r->Gam1[i * 2 + k] * zm1);
            X[i * 2 + k] = r->Game[i * 2 + k];
        }
    }
    for (int i = 0; i < 2; i++) {
        MA(of + i, of + i) = 1.0;
        if (!r->ppf) continue;
        MA(of + i, of + i) = z;
        for (int j = 0; j < 2; j++) MA(of + i, of + j) -= r->Phif[2 * i + j];
        for (int j = 0; j < nx; j++) MA(of + i, j) -= r->Gamf[i] * r->C[1 * nx + j];
    }
    MA(ou, ou) = MA(ou + 1, ou + 1) = 1.0;
    if (r->mef) {
        for (int j = 0; j < nx; j++) MA(ou, j) = -r->Kx[j];
        for (int k = 0; k < 2; k++) {
            MA(ou, ou + k) -= r->Kv[k] * zm1;
            X[ou * 2 + k] = r->Kv[k] * z1;
        }
    }
    if (r->ppf) MA(ou + 1, of) = -r->Gain;
#undef MA
    assert_int_equal(LAPACKE_zgesv(LAPACK_ROW_MAJOR, n, 2, M, n, piv, X, 2), 0);
    for (int i = 0; i < 2; i++) {
        for (int o = 0; o < 3; o++) {
            double complex y = r->D[o * 2 + i] * z1;
            for (int j = 0; j < nx; j++) y += r->C[o * nx + j] * X[j * 2 + i];
            for (int k = 0; k < 2; k++) y += r->D[o * 2 + k] * zm1 * X[(ou + k) * 2 + i];
            G[o * NU + i] = y;
        }
        G[3 * NU + i] = X[r->ia * 2 + i];
    }
    free(M);
    free(X);
    free(piv);
}

/* the largest over the paths of max_k |G - R| / max_k |R| */
static double max_path_error(const double complex *G, const double complex *R, int n)
{
    double worst = 0;
    for (int j = 0; j < NY * NU; j++) {
        double scale = 0, e = 0;
        for (int k = 0; k < n; k++) {
            scale = fmax(scale, cabs(R[k * NY * NU + j]));
            e = fmax(e, cabs(G[k * NY * NU + j] - R[k * NY * NU + j]));
        }
        worst = fmax(worst, scale > 0 ? e / scale : e);
    }
    return worst;
}

static double ppf_gain(const rb_params *p, const rb_sim_options *o)
{
    rb_linear *l = NULL;
    rb_error err = {0};
    rb_sim_options io = *o;
    io.control.sample_time = 0;
    io.control.delay = 0;
    assert_int_equal(rb_linear_create(p, &io, &l, &err), RB_OK); /* G = g / (S K0^-1 S^T) */
    const double G = l->d->G;
    rb_linear_destroy(l);
    return G;
}

static void compare_with_reference(const char *what, const rb_params *p, const rb_sim_options *o, const double *w,
                                   int n, double tol)
{
    double complex *G = eval_fr(p, o, RB_LOOP_CLOSED, n, w);
    rb_sim_options po = *o;
    po.control.ppf_enabled = po.control.mef_enabled = 0;
    po.control.sample_time = 0;
    rb_plant *pl = NULL;
    rb_error err = {0};
    assert_int_equal(rb_plant_create(p, ANALYSIS(&po), &pl, &err), RB_OK);
    int nx, nu, ny, ia = -1, iad = -1;
    rb_plant_size(pl, &nx, &nu, &ny);
    for (int i = 0; i < nx; i++) {
        if (strcmp(rb_plant_state_name(pl, i), "alpha") == 0) ia = i;
        if (strcmp(rb_plant_state_name(pl, i), "dalpha/dt") == 0) iad = i;
    }
    ref_loop r;
    ref_build(&r, nx, rb_plant_matrix(pl, 'A'), rb_plant_matrix(pl, 'B'), rb_plant_matrix(pl, 'C'),
              rb_plant_matrix(pl, 'D'), ia, iad, p, o, o->control.ppf_enabled ? ppf_gain(p, o) : 0.0);
    double complex *R = malloc(sizeof *R * n * NY * NU);
    for (int k = 0; k < n; k++) ref_eval(&r, w[k], R + k * NY * NU);
    const double e = max_path_error(G, R, n);
    print_message("%s: digital loop vs dense reference, max relative error %.2e (8 paths, %d frequencies)\n", what,
                  e, n);
    assert_true(e < tol);
    ref_free(&r);
    rb_plant_destroy(pl);
    free(G);
    free(R);
}

static void test_ppf_delay(void **s)
{
    (void)s;
    rb_params p;
    rb_params_default(&p);
    p.elements = 6;
    p.damping_mass = 0.01;
    p.damping_stiffness = 1e-4;
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_SIMPLIFIED;
    o.speed = 0.4;
    o.control.ppf_enabled = 1;
    o.control.ppf_gain = 0.6;
    o.control.ppf_patch_length = 0.11;
    o.control.sample_time = 0.05;
    o.control.delay = 0.07; /* m = 1, delta = 0.02 */
    const double w[] = {0.3, 1.1, 4.2, 4.4, 9.0, 30.0, M_PI / 0.05};
    compare_with_reference("PPF, T = 0.05 s, delay 0.07 s", &p, &o, w, 7, 1e-7);
    o.control.delay = 0.0;
    compare_with_reference("PPF, T = 0.05 s, no delay", &p, &o, w, 7, 1e-7);
}

static void test_mef_ppf(void **s)
{
    (void)s;
    rb_params p;
    rb_params_default(&p);
    p.elements = 5;
    p.hub.radius = 0.05;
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
    o.control.sample_time = 0.02;
    o.control.delay = 0.04; /* exactly 2 periods */
    const double w[] = {0.0, 0.7, 4.2, 15.0, 60.0, M_PI / 0.02};
    compare_with_reference("MEF + PPF, full model, T = 0.02 s, delay 2T", &p, &o, w, 6, 1e-6);
    o.control.ppf_enabled = 0;
    o.control.sample_time = 0.01;
    o.control.delay = 0.004; /* m = 0, delta = 0.4 T */
    compare_with_reference("MEF alone, T = 0.01 s, delay 0.4 T", &p, &o, w, 5, 1e-6);
}

/*
 * Two elements at rest (simplified model = the textbook): q = (v1, theta1, v2, theta2, alpha),
 * M q'' + K q = (0, m, 0, 0, tau) with the Hermite element matrices and the hub coupling C_v
 * assembled here; root torque = I_b alpha'' + C_v v'' (the beam's angular momentum); PPF gain
 * G = g / (K0^-1)_{theta1 theta1} with K0 the clamped 4 x 4 stiffness.
 */
static void two_element_plant(const rb_params *p, double g, double *A, double *B, double *C, double *D, double *G)
{
    const double rhoA = p->beam.density * p->beam.area, EI = p->beam.youngs_modulus * p->beam.second_moment;
    const double L = p->beam.length, l = L / 2, R = p->hub.radius;
    const double me[16] = {156, 22 * l, 54, -13 * l, 22 * l, 4 * l * l, 13 * l, -3 * l * l,
                           54, 13 * l, 156, -22 * l, -13 * l, -3 * l * l, -22 * l, 4 * l * l};
    const double ke[16] = {12, 6 * l, -12, 6 * l, 6 * l, 4 * l * l, -6 * l, 2 * l * l,
                           -12, -6 * l, 12, -6 * l, 6 * l, 2 * l * l, -6 * l, 4 * l * l};
    double M[25] = {0}, K[25] = {0}, Cv[4] = {0};
    for (int e = 0; e < 2; e++) {
        const int dof[4] = {2 * e - 2, 2 * e - 1, 2 * e, 2 * e + 1};
        const double x0 = R + e * l;
        const double c[4] = {x0 * l / 2 + 3 * l * l / 20, x0 * l * l / 12 + l * l * l / 30, x0 * l / 2 + 7 * l * l / 20,
                             -x0 * l * l / 12 - l * l * l / 20};
        for (int a = 0; a < 4; a++) {
            if (dof[a] < 0) continue;
            Cv[dof[a]] += rhoA * c[a];
            for (int b = 0; b < 4; b++)
                if (dof[b] >= 0) {
                    M[dof[a] * 5 + dof[b]] += rhoA * l / 420 * me[a * 4 + b];
                    K[dof[a] * 5 + dof[b]] += EI / (l * l * l) * ke[a * 4 + b];
                }
        }
    }
    const double Ib = rhoA * (pow(R + L, 3) - pow(R, 3)) / 3;
    for (int a = 0; a < 4; a++) M[a * 5 + 4] = M[4 * 5 + a] = Cv[a];
    M[24] = p->hub.inertia + Ib;
    /* X = M^-1 [K E], E = (e_theta1, e_alpha) for (tau, m) */
    double X[25 + 10];
    for (int i = 0; i < 5; i++) {
        for (int j = 0; j < 5; j++) X[i * 7 + j] = K[i * 5 + j];
        X[i * 7 + 5] = i == 4 ? 1.0 : 0.0;
        X[i * 7 + 6] = i == 1 ? 1.0 : 0.0;
    }
    lapack_int piv[5];
    double Mf[25];
    memcpy(Mf, M, sizeof Mf);
    assert_int_equal(LAPACKE_dgesv(LAPACK_ROW_MAJOR, 5, 7, Mf, 5, piv, X, 7), 0);
    memset(A, 0, sizeof(double) * 100);
    memset(B, 0, sizeof(double) * 20);
    memset(C, 0, sizeof(double) * 30);
    memset(D, 0, sizeof(double) * 6);
    for (int i = 0; i < 5; i++) {
        A[i * 10 + 5 + i] = 1.0;
        for (int j = 0; j < 5; j++) A[(5 + i) * 10 + j] = -X[i * 7 + j];
        for (int k = 0; k < 2; k++) B[(5 + i) * 2 + k] = X[i * 7 + 5 + k];
    }
    C[0 * 10 + 2] = 1.0;
    C[1 * 10 + 1] = 1.0;
    const double h[5] = {Cv[0], Cv[1], Cv[2], Cv[3], Ib}; /* root torque = h . q'' */
    for (int i = 0; i < 5; i++) {
        for (int j = 0; j < 10; j++) C[2 * 10 + j] += h[i] * A[(5 + i) * 10 + j];
        for (int k = 0; k < 2; k++) D[2 * 2 + k] += h[i] * B[(5 + i) * 2 + k];
    }
    double K0[16], e1[4] = {0, 1, 0, 0};
    for (int a = 0; a < 4; a++)
        for (int b = 0; b < 4; b++) K0[a * 4 + b] = K[a * 5 + b];
    assert_int_equal(LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', 4, 1, K0, 4, e1, 1), 0);
    *G = g / e1[1];
}

static void test_two_element(void **s)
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
    o.control.ppf_enabled = 1;
    o.control.ppf_gain = 0.7;
    o.control.ppf_patch_length = p.beam.length / 2;
    o.control.mef_enabled = 1;
    o.control.mef_g1 = 30;
    o.control.mef_g2 = 10;
    o.control.mef_g3 = 3;
    o.control.sample_time = 0.03;
    o.control.delay = 0.045; /* m = 1, delta = T / 2 */
    double A[100], B[20], C[30], D[6], G;
    two_element_plant(&p, o.control.ppf_gain, A, B, C, D, &G);
    ref_loop r;
    ref_build(&r, 10, A, B, C, D, 4, 9, &p, &o, G);
    const double w[] = {0.0, 0.8, 3.0, 9.0, 40.0, M_PI / 0.03};
    const int n = 6;
    double complex *Gd = eval_fr(&p, &o, RB_LOOP_CLOSED, n, w), *R = malloc(sizeof *R * n * NY * NU);
    for (int k = 0; k < n; k++) ref_eval(&r, w[k], R + k * NY * NU);
    const double e = max_path_error(Gd, R, n);
    print_message("two elements at rest, MEF + PPF, T = 0.03 s, delay 1.5 T: vs the textbook loop %.2e\n", e);
    assert_true(e < 1e-9);
    ref_free(&r);
    free(Gd);
    free(R);
}

/* T -> 0 without delay: the digital loop approaches the ideal one, the difference like T */
static void test_continuous_limit(void **s)
{
    (void)s;
    rb_params p;
    rb_params_default(&p);
    p.elements = 6;
    p.damping_mass = 0.02;
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_SIMPLIFIED;
    o.speed = 0.5;
    o.control.ppf_enabled = 1;
    o.control.ppf_gain = 0.5;
    o.control.mef_enabled = 1;
    o.control.mef_g1 = 20;
    o.control.mef_g2 = 8;
    o.control.mef_g3 = 2;
    const double w[] = {0.5, 2.0, 4.3, 10.0, 25.0};
    const int n = 5;
    double complex *Gc = eval_fr(&p, &o, RB_LOOP_CLOSED, n, w);
    double prev = 0;
    for (int k = 0; k < 4; k++) {
        o.control.sample_time = 4e-3 / (1 << k);
        double complex *Gd = eval_fr(&p, &o, RB_LOOP_CLOSED, n, w);
        const double e = max_path_error(Gd, Gc, n);
        print_message("T = %.2e s: digital vs ideal loop, max relative difference %.3e%s", o.control.sample_time, e,
                      k ? "" : "\n");
        if (k) print_message(" (ratio %.3f)\n", prev / e);
        if (k) assert_true(prev / e > 1.8 && prev / e < 2.2);
        prev = e;
        free(Gd);
    }
    /* the zero-order hold delays by T / 2 on average: a relative phase error ~ w T / 2 */
    assert_true(prev < w[n - 1] * o.control.sample_time);
    free(Gc);
}

static void test_bad_input(void **s)
{
    (void)s;
    rb_params p;
    rb_params_default(&p);
    p.elements = 4;
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_SIMPLIFIED;
    o.control.ppf_enabled = 1;
    o.control.sample_time = 0.01;
    rb_freqresp *f = NULL;
    rb_error err = {0};
    assert_int_equal(rb_freqresp_create(&p, ANALYSIS(&o), RB_LOOP_CLOSED, &f, &err), RB_OK);
    double mag[2 * NY * NU];
    const double above[2] = {1.0, 400.0}, zero[1] = {0.0}, nyq[1] = {M_PI / 0.01};
    assert_int_equal(rb_freqresp_eval(f, 2, above, NULL, NULL, mag, NULL, NULL, &err), RB_ERR_RANGE);
    assert_non_null(strstr(err.message, "Nyquist"));
    assert_non_null(strstr(err.message, "frequency 2"));
    assert_int_equal(rb_freqresp_eval(f, 1, nyq, NULL, NULL, mag, NULL, NULL, &err), RB_OK);
    /* PPF alone leaves the hub free: z = 1 is a pole */
    assert_int_equal(rb_freqresp_eval(f, 1, zero, NULL, NULL, mag, NULL, NULL, &err), RB_ERR_UNSUPPORTED);
    assert_non_null(strstr(err.message, "z = 1"));
    rb_freqresp_destroy(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ppf_delay),
        cmocka_unit_test(test_mef_ppf),
        cmocka_unit_test(test_two_element),
        cmocka_unit_test(test_continuous_limit),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests_name("freqresp_digital", tests, NULL, NULL);
}
