/*
 * Sampled-data (digital controller) stability against independent references:
 *  - the matrix exponential (src/linalg/expm.c) against closed forms: a harmonic oscillator
 *    over many periods (norm ~ 300), a Jordan block, a diagonalisable non-normal matrix;
 *  - a hub on a one-element beam with a digital PD law tau_k = -g1 alpha_k - g2 alpha'_k, zero-
 *    order hold and delays D = mT + delta: the one-period map built here from the textbook
 *    element matrices and the closed-form modal zero-order holds has rotbeam's eigenvalues;
 *  - T -> 0: the low eigenvalues of the digital loop tend to those of the ideal loop, at first
 *    order in T;
 *  - the time-domain simulation of a digital loop (IDA with the controller's events, an
 *    implementation independent of the analysis) grows or decays per sample by the factor |z| of
 *    the dominant eigenvalue.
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

#include "linalg/expm.h"
#include "rotbeam.h"
#include "analysis_of.h"

static double max_abs_diff(const double *a, const double *b, int n)
{
    double m = 0;
    for (int i = 0; i < n; i++) m = fmax(m, fabs(a[i] - b[i]));
    return m;
}

static void test_expm_closed_forms(void **state)
{
    (void)state;
    /* harmonic oscillator [0 1; -w^2 0] t: [cos, sin/w; -w sin, cos] */
    const double w = 30.0, t = 10.0;
    double A[4] = {0, t, -w * w * t, 0}, E[4];
    assert_int_equal(rb_expm(2, A, E), 0);
    const double ref[4] = {cos(w * t), sin(w * t) / w, -w * sin(w * t), cos(w * t)};
    const double e1 = max_abs_diff(E, ref, 4);
    if (e1 > 1e-11 * w) fail_msg("oscillator: error %g", e1);
    /* Jordan block [a 1; 0 a]: e^a [1 1; 0 1] */
    double J[4] = {-0.7, 1, 0, -0.7}, EJ[4];
    assert_int_equal(rb_expm(2, J, EJ), 0);
    const double refJ[4] = {exp(-0.7), exp(-0.7), 0, exp(-0.7)};
    if (max_abs_diff(EJ, refJ, 4) > 1e-15) fail_msg("Jordan block: error %g", max_abs_diff(EJ, refJ, 4));
    /* A = V diag(d) V^-1 with V = [1 2 0; 0 1 3; 0 0 1] (upper triangular, non-normal) */
    const double d[3] = {-20.0, 0.5, 3.0};
    const double V[9] = {1, 2, 0, 0, 1, 3, 0, 0, 1}, Vi[9] = {1, -2, 6, 0, 1, -3, 0, 0, 1};
    double Ad[9], Ed[9], Rd[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double sa = 0, se = 0;
            for (int k = 0; k < 3; k++) {
                sa += V[3 * i + k] * d[k] * Vi[3 * k + j];
                se += V[3 * i + k] * exp(d[k]) * Vi[3 * k + j];
            }
            Ad[3 * i + j] = sa;
            Rd[3 * i + j] = se;
        }
    assert_int_equal(rb_expm(3, Ad, Ed), 0);
    for (int k = 0; k < 9; k++)
        if (fabs(Ed[k] - Rd[k]) > 1e-13 * fmax(1.0, fabs(Rd[k]))) fail_msg("diagonalisable: entry %d %g vs %g", k, Ed[k], Rd[k]);
}

static rb_sim_options digital_pd(double g1, double g2, double T, double delay)
{
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_SIMPLIFIED;
    o.profile = RB_MOTION_CONSTANT;
    o.speed = 1.0;
    o.control.mef_enabled = 1;
    o.control.mef_g1 = g1;
    o.control.mef_g2 = g2;
    o.control.mef_g3 = 0.0;
    o.control.sample_time = T;
    o.control.delay = delay;
    return o;
}

/* eigenvalues z = exp(lambda T) of a stability result */
static int discrete_eigenvalues(const rb_stability *s, double T, double complex *z)
{
    int n = 0;
    for (int k = 0; k < rb_stability_count(s); k++) {
        rb_eigenvalue e;
        assert_int_equal(rb_stability_get(s, k, &e), RB_OK);
        z[n++] = cexp((e.re + I * e.im) * T);
    }
    return n;
}

/*
 * The exact sampled-data reference for a hub + one-element beam at rest (simplified model):
 * DOFs (alpha, v, theta) at the tip, mass [J c^T; c M_e], stiffness diag(0, K_e) from the
 * textbook cubic-Hermite element (root clamped to the hub), written here independently:
 *   M_e = rho A l/420 [156 -22 l; -22 l 4 l^2],  K_e = EI/l^3 [12 -6 l; -6 l 4 l^2],
 *   c = rho A [R l/2 + 7 l^2/20, -R l^2/12 - l^3/20],  J = I_h + rho A ((R + l)^3 - R^3)/3.
 * In the modes of (K, M) (LAPACK dsygv) every coordinate has a closed-form zero-order-hold
 * discretisation: the rigid mode [1 s; 0 1], [s^2/2; s] b, an oscillator w
 * [cos ws, sin ws/w; -w sin ws, cos ws], [(1 - cos ws)/w^2; sin ws/w] b, with b = phi_hub. The
 * PD law tau_k = -g1 alpha_k - g2 alpha'_k, the delay D = mT + delta as in sim.c.
 */
static void zoh_mode(double w2, double s, double P[4], double G[2])
{
    if (w2 <= 0) {
        P[0] = 1, P[1] = s, P[2] = 0, P[3] = 1;
        G[0] = s * s / 2, G[1] = s;
        return;
    }
    const double w = sqrt(w2);
    P[0] = cos(w * s), P[1] = sin(w * s) / w, P[2] = -w * sin(w * s), P[3] = cos(w * s);
    G[0] = (1 - cos(w * s)) / w2, G[1] = sin(w * s) / w;
}

static int one_element_reference(const rb_params *p, double g1, double g2, double T, double D, double complex *ev)
{
    const double l = p->beam.length, R = p->hub.radius, rhoA = p->beam.density * p->beam.area;
    const double EI = p->beam.youngs_modulus * p->beam.second_moment;
    double M[9] = {p->hub.inertia + rhoA * (pow(R + l, 3) - pow(R, 3)) / 3, rhoA * (R * l / 2 + 7 * l * l / 20),
                   rhoA * (-R * l * l / 12 - l * l * l / 20), 0, rhoA * l / 420 * 156, rhoA * l / 420 * (-22 * l),
                   0, 0, rhoA * l / 420 * 4 * l * l};
    M[3] = M[1], M[6] = M[2], M[7] = M[5];
    const double k3 = EI / pow(l, 3);
    double K[9] = {0, 0, 0, 0, 12 * k3, -6 * l * k3, 0, -6 * l * k3, 4 * l * l * k3};
    double w2[3];
    assert_int_equal(LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'V', 'U', 3, K, 3, M, 3, w2), 0); /* K <- modes (columns) */
    w2[0] = 0.0; /* the rigid mode (round-off) */
    const int m = (int)floor(D / T + 1e-9);
    double delta = D - m * T;
    if (delta < 1e-9 * T) delta = 0;
    const int nx = 6, n = nx + m + 1, hlast = nx + m;
    double *Z = calloc((size_t)n * n, sizeof *Z), *wr = malloc(n * sizeof *wr), *wi = malloc(n * sizeof *wi);
    assert_true(Z && wr && wi);
    /* u_k = Kx x: alpha = sum_j phi_0j eta_j, alpha' = sum_j phi_0j eta'_j */
    double Kx[6];
    for (int j = 0; j < 3; j++) {
        Kx[2 * j] = -g1 * K[j];
        Kx[2 * j + 1] = -g2 * K[j];
    }
    for (int j = 0; j < 3; j++) {
        double P[4], Pr[4], G0[2], Gd[2], G1[2];
        zoh_mode(w2[j], T, P, G0);          /* P = Phi(T) */
        zoh_mode(w2[j], delta, Pr, Gd);     /* Gd = Gam(delta) */
        zoh_mode(w2[j], T - delta, Pr, G0); /* Pr = Phi(T - delta), G0 = Gam(T - delta) */
        G1[0] = Pr[0] * Gd[0] + Pr[1] * Gd[1];
        G1[1] = Pr[2] * Gd[0] + Pr[3] * Gd[1];
        const double b = K[j]; /* the hub torque's modal force phi_0j */
        for (int i = 0; i < 2; i++) {
            const int r = 2 * j + i;
            Z[r * n + 2 * j] = P[2 * i];
            Z[r * n + 2 * j + 1] = P[2 * i + 1];
            Z[r * n + hlast] += G1[i] * b;
            if (m == 0)
                for (int c = 0; c < nx; c++) Z[r * n + c] += G0[i] * b * Kx[c];
            else
                Z[r * n + nx + m - 1] += G0[i] * b;
        }
    }
    for (int c = 0; c < nx; c++) Z[nx * n + c] = Kx[c];
    for (int k = 1; k <= m; k++) Z[(nx + k) * n + nx + k - 1] = 1.0;
    assert_int_equal(LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', n, Z, n, wr, wi, NULL, 1, NULL, 1), 0);
    for (int k = 0; k < n; k++) ev[k] = wr[k] + I * wi[k];
    free(Z);
    free(wr);
    free(wi);
    return n;
}

static void test_one_element_exact(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 1;
    p.hub.inertia = 0.3; /* a light hub: strong coupling of the hub loop and the beam */
    const double T = 0.02, g1 = 4, g2 = 1.5;
    const double delays[5] = {0.0, 0.008, 0.02, 0.033, 0.06}; /* (m, delta) = (0,0) (0,.008) (1,0) (1,.013) (3,0) */
    for (int c = 0; c < 5; c++) {
        rb_sim_options o = digital_pd(g1, g2, T, delays[c]);
        o.speed = 0.0;
        rb_stability *s = NULL;
        rb_error err;
        if (rb_stability_create(&p, ANALYSIS(&o), &s, &err) != RB_OK) fail_msg("%s", err.message);
        assert_true(rb_stability_sample_time(s) == T);
        double complex z[64], ref[64];
        const int nz = discrete_eigenvalues(s, T, z);
        const int nr = one_element_reference(&p, g1, g2, T, delays[c], ref);
        int checked = 0;
        for (int k = 0; k < nr; k++) {
            if (cimag(ref[k]) < 0 || cabs(ref[k]) < 1e-9) continue; /* one per pair; z = 0 has no log */
            double best = INFINITY;
            for (int j = 0; j < nz; j++) best = fmin(best, cabs(z[j] - ref[k]));
            print_message("delay %g: z = %.9f%+.9fi, nearest at %.3g\n", delays[c], creal(ref[k]), cimag(ref[k]), best);
            if (best > 1e-9) fail_msg("delay %g: reference z = %.9f%+.9fi not found (nearest at %g)", delays[c],
                                      creal(ref[k]), cimag(ref[k]), best);
            checked++;
        }
        assert_true(checked >= 3);
        rb_stability_destroy(s);
    }
    /* the verdict follows |z|: a rate gain four times the rigid-body limit 2 J/T is unstable
       digitally and not ideally */
    const double J = p.hub.inertia + p.beam.density * p.beam.area *
                                         (pow(p.hub.radius + p.beam.length, 3) - pow(p.hub.radius, 3)) / 3;
    rb_sim_options o = digital_pd(0.0, 8.0 * J / T, T, 0.0);
    o.speed = 0.0;
    rb_stability *s = NULL;
    rb_error err;
    if (rb_stability_create(&p, ANALYSIS(&o), &s, &err) != RB_OK) fail_msg("%s", err.message);
    assert_int_equal(rb_stability_verdict(s), RB_UNSTABLE);
    rb_stability_destroy(s);
    o.control.sample_time = 0.0;
    if (rb_stability_create(&p, ANALYSIS(&o), &s, &err) != RB_OK) fail_msg("%s", err.message);
    assert_int_not_equal(rb_stability_verdict(s), RB_UNSTABLE);
    rb_stability_destroy(s);
}

/* the n lowest non-rigid eigenvalues */
static int lowest(const rb_stability *s, int n, double complex *out)
{
    int k = 0;
    for (int i = 0; i < rb_stability_count(s) && k < n; i++) {
        rb_eigenvalue e;
        rb_stability_get(s, i, &e);
        if (!e.rigid) out[k++] = e.re + I * e.im;
    }
    return k;
}

static void test_small_sample_time_tends_to_ideal(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 6;
    rb_sim_options o = digital_pd(90, 30, 0.0, 0.0);
    o.control.mef_g3 = 5.0;
    o.control.ppf_enabled = 1;
    o.control.ppf_patch_length = 0.11;
    rb_stability *s = NULL;
    rb_error err;
    if (rb_stability_create(&p, ANALYSIS(&o), &s, &err) != RB_OK) fail_msg("%s", err.message);
    double complex ideal[4], dig[4];
    assert_int_equal(lowest(s, 4, ideal), 4);
    rb_stability_destroy(s);
    double e[3];
    const double Ts[3] = {4e-4, 2e-4, 1e-4};
    for (int i = 0; i < 3; i++) {
        o.control.sample_time = Ts[i];
        if (rb_stability_create(&p, ANALYSIS(&o), &s, &err) != RB_OK) fail_msg("%s", err.message);
        assert_int_equal(lowest(s, 4, dig), 4);
        e[i] = 0;
        for (int k = 0; k < 4; k++) e[i] = fmax(e[i], cabs(dig[k] - ideal[k]) / cabs(ideal[k]));
        rb_stability_destroy(s);
    }
    /* first order: halving T halves the difference */
    for (int i = 1; i < 3; i++)
        if (!(fabs(e[i - 1] / e[i] - 2.0) < 0.2)) fail_msg("digital - ideal: %g %g %g (not first order)", e[0], e[1], e[2]);
    if (!(e[2] < 0.02)) fail_msg("digital - ideal at T = 1e-4: %g", e[2]);
}

typedef struct trace {
    int tip; /* 1: record the tip deflection, 0: the hub speed error */
    double W;
    int n;
    double y[8192];
} trace;

static int record_y(void *user, const rb_sample *s)
{
    trace *tr = user;
    if (tr->n < 8192) tr->y[tr->n++] = tr->tip ? s->tip_deflection : s->hub_speed - tr->W;
    return 0;
}

/* the largest |z| of a stability result (the rigid mode excluded) */
static double spectral_radius(const rb_stability *s, double T)
{
    double r = 0;
    for (int k = 0; k < rb_stability_count(s); k++) {
        rb_eigenvalue e;
        rb_stability_get(s, k, &e);
        if (!e.rigid) r = fmax(r, exp(e.re * T));
    }
    return r;
}

static double rms(const double *y, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++) s += y[i] * y[i];
    return sqrt(s / n);
}

/* Growth (or decay) per sample of a simulated digital loop, from the RMS of the output over two
   windows of W samples (rows at the sample instants), against the largest |z| of the analysis:
   the logarithms must agree to tol (relative). */
static void check_growth(rb_params *p, rb_sim_options *o, int tip, int ka, int kb, int W, double tol)
{
    rb_stability *s = NULL;
    rb_error err;
    if (rb_stability_create(p, ANALYSIS(o), &s, &err) != RB_OK) fail_msg("%s", err.message);
    const double T = o->control.sample_time, rho = spectral_radius(s, T);
    rb_stability_destroy(s);
    trace *tr = calloc(1, sizeof *tr);
    assert_non_null(tr);
    tr->tip = tip;
    tr->W = o->speed;
    o->step = T;
    o->duration = (kb + 1) * T;
    rb_sim *sim = NULL;
    if (rb_sim_create(p, o, &sim, &err) != RB_OK) fail_msg("%s", err.message);
    if (rb_sim_run(sim, record_y, tr, NULL, NULL, &err) != RB_OK) fail_msg("%s", err.message);
    rb_sim_destroy(sim);
    assert_true(tr->n > kb);
    const double a = rms(tr->y + ka, W), b = rms(tr->y + kb - W + 1, W);
    const double measured = pow(b / a, 1.0 / (kb - W + 1 - ka));
    print_message("per-sample factor: simulated %.6f, largest |z| %.6f\n", measured, rho);
    if (!(fabs(log(measured) - log(rho)) <= tol * fabs(log(rho))))
        fail_msg("per-sample factor: simulated %.6f, largest |z| %.6f", measured, rho);
    free(tr);
}

static void test_simulation_grows_as_predicted(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 4;
    /* stiffness-proportional damping makes the high beam modes die fast */
    const double R = p.hub.radius, L = p.beam.length, rhoA = p.beam.density * p.beam.area;
    const double J = p.hub.inertia + rhoA * (pow(R + L, 3) - pow(R, 3)) / 3.0;
    const double T = 0.05;
    /* unstable digital rate loop (stable ideally): |z| ~ 1.39 per sample */
    rb_sim_options o = digital_pd(0.0, 2.3 * J / T, T, 0.0);
    p.damping_stiffness = 1e-3;
    o.tip_deflection = 0.005;
    o.rtol = 1e-9;
    o.atol = 1e-12;
    check_growth(&p, &o, 0, 10, 38, 8, 0.01);
    /* a stable PD loop with a delay of 1.4 samples: the first beam mode decays slowest */
    o = digital_pd(40.0, 15.0, T, 1.4 * T);
    p.damping_stiffness = 1e-3;
    o.tip_deflection = 0.005;
    o.rtol = 1e-9;
    o.atol = 1e-12;
    check_growth(&p, &o, 0, 120, 480, 128, 0.02);
    /* digital PPF alone (hub prescribed at rest), sampled at 50 Hz with half a period of delay */
    rb_sim_options q;
    rb_sim_options_default(&q);
    q.model = RB_MODEL_SIMPLIFIED;
    q.profile = RB_MOTION_CONSTANT;
    q.speed = 0.0;
    q.control.ppf_enabled = 1;
    q.control.ppf_gain = 0.8;
    q.control.ppf_damping = 0.3;
    q.control.ppf_patch_length = 0.275;
    q.control.sample_time = 0.02;
    q.control.delay = 0.01;
    p.damping_stiffness = 1e-2;
    q.tip_deflection = 0.005;
    q.rtol = 1e-9;
    q.atol = 1e-12;
    check_growth(&p, &q, 1, 100, 600, 128, 0.05); /* two modes of similar decay mix */
    /* PPF + MEF with g3 (the law reads the root reactions, which carry the held piezo moment) and a
       delay of exactly one period: actuation and sampling coincide, the measurement comes first */
    o = digital_pd(15.0, 15.0, 0.02, 0.02);
    o.control.mef_g3 = 20.0;
    o.control.ppf_enabled = 1;
    o.control.ppf_gain = 0.8;
    o.control.ppf_patch_length = 0.275;
    p.damping_stiffness = 3e-3; /* one unstable mode (10.4 rad/s, Re 0.32 1/s), the rest decay */
    o.tip_deflection = 1e-4;            /* small: it grows 200-fold */
    o.rtol = 1e-9;
    o.atol = 1e-14;
    check_growth(&p, &o, 1, 300, 850, 128, 0.01); /* measuring before the actuation: 0.2 %; after: 3.3 % */
}

/* An open loop (PPF with zero gain) keeps every plant eigenvalue on the unit circle, also for fine
   meshes whose highest frequency is ~1e6 rad/s (the exponential is balanced before scaling and
   squaring; without that, |z| - 1 reached 1e-4 at 200 elements; meshes beyond ~136 elements are now
   refused for their round-off, fe/roundoff.h). */
static void test_open_loop_on_unit_circle(void **state)
{
    (void)state;
    const int meshes[2] = {60, 130}; /* 130: below the round-off limit of fe/roundoff.h (~136) */
    for (int c = 0; c < 2; c++) {
        rb_params p;
        rb_params_default(&p);
        p.elements = meshes[c];
        rb_sim_options o;
        rb_sim_options_default(&o);
        o.model = RB_MODEL_SIMPLIFIED;
        o.profile = RB_MOTION_CONSTANT;
        o.control.ppf_enabled = 1;
        o.control.ppf_gain = 0.0;
        o.control.ppf_patch_length = 0.11;
        o.control.sample_time = 0.01;
        rb_stability *s = NULL;
        rb_error err;
        if (rb_stability_create(&p, ANALYSIS(&o), &s, &err) != RB_OK) fail_msg("%s", err.message);
        double worst = 0;
        int plant = 0;
        for (int k = 0; k < rb_stability_count(s); k++) {
            rb_eigenvalue e;
            rb_stability_get(s, k, &e);
            if (e.damping_ratio > 0.01) continue; /* the PPF filter's own damped pair */
            worst = fmax(worst, fabs(exp(e.re * 0.01) - 1.0));
            plant++;
        }
        print_message("%d elements: %d plant eigenvalues, max ||z| - 1| = %.3g\n", meshes[c], plant, worst);
        if (!(plant >= 2 * meshes[c] - 2 && worst < 1e-9)) fail_msg("%d elements: %d plant eigenvalues, ||z| - 1| = %g", meshes[c], plant, worst);
        assert_int_not_equal(rb_stability_verdict(s), RB_UNSTABLE);
        rb_stability_destroy(s);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_expm_closed_forms),
        cmocka_unit_test(test_one_element_exact),
        cmocka_unit_test(test_small_sample_time_tends_to_ideal),
        cmocka_unit_test(test_simulation_grows_as_predicted),
        cmocka_unit_test(test_open_loop_on_unit_circle),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
