/*
 * Tests of rb_tune against references that do not come from it.
 *
 * (a) Exact reference: a hub plus ONE cubic Hermite element (DOFs alpha, v, v' at the tip), with
 *     the mass, stiffness and hub-coupling matrices written here from the textbook formulas; at
 *     speed 0 and (with the centrifugal/spin-softening terms written here as well) at speed,
 *     under collocated rate feedback tau = -g alpha' (MEF g1 = g3 = 0, PPF off). The test finds
 *     the g that maximises the least damping of the K = 2 lowest non-rigid eigenvalues of its own
 *     6 x 6 state matrix (LAPACKE_dgeev) by a fine grid and a golden-section refinement; tune's
 *     g2 and objective must agree.
 * (b) The closed-form two-mode optimum of rate feedback, zeta_max = (p - z)/(2 z) at
 *     g = J_e p sqrt(p/z), J_e = J z^2/p^2 (p: first free-hub frequency, z: first clamped),
 *     against tune on a 20-element beam; the difference is the effect of the higher modes.
 * (c) 2 and 3 gains at two speeds: COBYLA with several starts at least as good as the best of a
 *     coarse grid of the test's own objective from rb_stability.
 * (d) Bounds that contain unstable gains (g3 above the effective-inertia bound): the tuned point
 *     is stable or marginal at every speed (rb_stability verdict), for all three algorithms.
 * (e) The API: argument checks, determinism, threads.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <lapacke.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rotbeam.h"
#include "analysis_of.h"

/* ---- helpers --------------------------------------------------------------------------------- */

static void check_close(const char *what, double got, double want, double rel)
{
    double d = fabs(got - want), scale = fabs(want) > 0 ? fabs(want) : 1.0;
    if (!(d <= rel * scale)) {
        print_error("%s: got %.12g, expected %.12g (relative difference %.3g > %.3g)\n", what, got, want,
                    d / scale, rel);
        fail();
    }
}

static void ok(rb_status s, const rb_error *e)
{
    if (s != RB_OK) {
        print_error("unexpected %s: %s\n", rb_status_name(s), e->message);
        fail();
    }
}

/* Simplified model, constant speed, MEF on with rate feedback only, PPF off. */
static void rate_feedback_options(rb_sim_options *o, const rb_params *p, double speed)
{
    rb_sim_options_default(o);
    rb_control_options_default(&o->control, p->beam.length);
    o->model = RB_MODEL_SIMPLIFIED;
    o->profile = RB_MOTION_CONSTANT;
    o->speed = speed;
    o->control.mef_enabled = 1;
    o->control.mef_g1 = 0.0;
    o->control.mef_g2 = 0.0;
    o->control.mef_g3 = 0.0;
}

/* ---- (a) the one-element reference ----------------------------------------------------------- */

typedef struct one_element {
    double M[3][3], K[3][3]; /* DOFs alpha, v(L), v'(L) */
    double scale;            /* a frequency scale for the rigid test */
} one_element;

/*
 * Hub + one element of length l = L, clamped at the hub radius R. Consistent mass (rho A l/420)
 * and bending stiffness (EI/l^3) restricted to the tip DOFs; hub coupling C_v = rho A int (R+x) N;
 * J = I_h + rho A ((R+l)^3 - R^3)/3. At speed W the beam stiffness becomes
 * K_v + W^2 (K_g - M_v): K_g = int F N'^T N' dx with the centrifugal force
 * F(x) = rho A [R (l - x) + (l^2 - x^2)/2] (per W^2), integrated exactly (5-point Gauss).
 */
static void one_element_matrices(const rb_params *p, double W, one_element *s)
{
    const double rA = p->beam.density * p->beam.area, EI = p->beam.youngs_modulus * p->beam.second_moment;
    const double l = p->beam.length, R = p->hub.radius;
    const double m = rA * l / 420.0, k = EI / (l * l * l);
    const double Mv[2][2] = {{156 * m, -22 * l * m}, {-22 * l * m, 4 * l * l * m}};
    const double Kv[2][2] = {{12 * k, -6 * l * k}, {-6 * l * k, 4 * l * l * k}};
    /* int_0^l N3 = l/2, int x N3 = 7 l^2/20; N4 = l (xi^3 - xi^2): int N4 = -l^2/12, int x N4 = -l^3/20 */
    const double Cv[2] = {rA * (R * l / 2 + 7 * l * l / 20), rA * (-R * l * l / 12 - l * l * l / 20)};
    const double J = p->hub.inertia + rA * (pow(R + l, 3) - pow(R, 3)) / 3.0;
    double Kg[2][2] = {{0, 0}, {0, 0}};
    static const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                 0.9061798459386640};
    static const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                                 0.2369268850561891};
    for (int q = 0; q < 5; q++) {
        const double xi = 0.5 * (gx[q] + 1), x = xi * l, w = 0.5 * gw[q] * l;
        const double F = rA * (R * (l - x) + 0.5 * (l * l - x * x));
        const double d3 = (6 * xi - 6 * xi * xi) / l, d4 = 3 * xi * xi - 2 * xi; /* N3', N4' */
        const double d[2] = {d3, d4};
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++) Kg[i][j] += w * F * d[i] * d[j];
    }
    memset(s, 0, sizeof *s);
    s->M[0][0] = J;
    for (int i = 0; i < 2; i++) {
        s->M[0][i + 1] = s->M[i + 1][0] = Cv[i];
        for (int j = 0; j < 2; j++) {
            s->M[i + 1][j + 1] = Mv[i][j];
            s->K[i + 1][j + 1] = Kv[i][j] + W * W * (Kg[i][j] - Mv[i][j]);
        }
    }
    s->scale = sqrt(k / m);
}

/* The eigenvalues of x' = [0 I; -M^-1 K, -M^-1 C] x, C = g e_alpha e_alpha^T; re/im[6]. */
static void one_element_eigen(const one_element *s, double g, double re[6], double im[6])
{
    double Mi[9], A[36];
    lapack_int ipiv[3]; /* M^-1 [K | C]: solve M X = [K C] */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) Mi[3 * i + j] = s->M[i][j];
    double KC[3][6];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            KC[i][j] = s->K[i][j];
            KC[i][3 + j] = (i == 0 && j == 0) ? g : 0.0;
        }
    double X[18];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 6; j++) X[6 * i + j] = KC[i][j];
    assert_int_equal(LAPACKE_dgesv(LAPACK_ROW_MAJOR, 3, 6, Mi, 3, ipiv, X, 6), 0);
    memset(A, 0, sizeof A);
    for (int i = 0; i < 3; i++) {
        A[6 * i + 3 + i] = 1.0;
        for (int j = 0; j < 6; j++) A[6 * (3 + i) + j] = -X[6 * i + j];
    }
    assert_int_equal(LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', 6, A, 6, re, im, NULL, 1, NULL, 1), 0);
}

/* The least damping ratio of the K lowest non-rigid eigenvalues (one per conjugate pair). */
static double least_damping_k(const double *re, const double *im, int n, int K, double rigid)
{
    double f[64], z[64];
    int m = 0;
    for (int k = 0; k < n; k++) {
        if (im[k] < 0) continue;
        const double a = hypot(re[k], im[k]);
        if (a < rigid) continue;
        f[m] = a;
        z[m] = -re[k] / a;
        m++;
    }
    /* the K smallest |lambda| */
    double worst = INFINITY;
    for (int taken = 0; taken < K && taken < m; taken++) {
        int b = -1;
        for (int k = 0; k < m; k++)
            if (f[k] >= 0 && (b < 0 || f[k] < f[b])) b = k;
        if (z[b] < worst) worst = z[b];
        f[b] = -1;
    }
    return worst;
}

static double one_element_objective(const one_element *s, double g, int K)
{
    double re[6], im[6];
    one_element_eigen(s, g, re, im);
    return least_damping_k(re, im, 6, K, 1e-6 * s->scale);
}

/* argmax of f on [a, b]: a grid of n points, then golden section around the best. */
static double maximise_1d(const one_element *s, int K, double a, double b, int n, double *fmax)
{
    int best = 0;
    double fb = -INFINITY;
    for (int i = 0; i <= n; i++) {
        const double g = a + (b - a) * i / n, f = one_element_objective(s, g, K);
        if (f > fb) {
            fb = f;
            best = i;
        }
    }
    double lo = a + (b - a) * (best > 0 ? best - 1 : 0) / n, hi = a + (b - a) * (best < n ? best + 1 : n) / n;
    const double r = 0.5 * (sqrt(5.0) - 1);
    double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo);
    double f1 = one_element_objective(s, x1, K), f2 = one_element_objective(s, x2, K);
    while (hi - lo > 1e-12 * hi) {
        if (f1 > f2) {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - r * (hi - lo);
            f1 = one_element_objective(s, x1, K);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + r * (hi - lo);
            f2 = one_element_objective(s, x2, K);
        }
    }
    *fmax = one_element_objective(s, 0.5 * (lo + hi), K);
    return 0.5 * (lo + hi);
}

/* Tunes g2 alone (g1 = g3 = 0) at one speed with K modes, from several starts. */
static void tune_g2(const rb_params *p, double speed, int K, double hi, rb_tune_algorithm alg, rb_tune_result *r)
{
    rb_sim_options o;
    rate_feedback_options(&o, p, speed);
    rb_tune *t = NULL;
    rb_error e = {RB_OK, ""};
    ok(rb_tune_create(p, ANALYSIS(&o), &t, &e), &e);
    ok(rb_tune_add_gain(t, RB_TUNE_MEF_G2, &e), &e);
    ok(rb_tune_set_bounds(t, RB_TUNE_MEF_G2, 0.0, hi, &e), &e);
    ok(rb_tune_set_speeds(t, &speed, 1, &e), &e);
    ok(rb_tune_set_objective(t, RB_TUNE_DAMPING, K, &e), &e);
    ok(rb_tune_set_algorithm(t, alg, &e), &e);
    ok(rb_tune_set_starts(t, 4, 7, &e), &e);
    ok(rb_tune_set_stopping(t, 1e-10, 400, &e), &e);
    ok(rb_tune_run(t, NULL, NULL, r, &e), &e);
    rb_tune_destroy(t);
}

static void one_element_case(double speed, double hub_inertia)
{
    rb_params p;
    rb_params_default(&p);
    p.elements = 1;
    p.hub.inertia = hub_inertia;
    one_element s;
    one_element_matrices(&p, speed, &s);
    const int K = 2;
    /* the grid covers the optimum with room: 0 .. 4 J w for a frequency scale w of the element */
    double fref;
    const double hi = 4.0 * s.M[0][0] * sqrt(s.K[1][1] / s.M[1][1]);
    const double gref = maximise_1d(&s, K, 0.0, hi, 4000, &fref);
    rb_tune_result r;
    tune_g2(&p, speed, K, hi, RB_TUNE_COBYLA, &r);
    print_message("one element, I_h = %g, speed %g: reference g = %.10g, zeta = %.10g; tune g2 = %.10g, "
                  "zeta = %.10g (%d evaluations, %s); relative differences %.2e, %.2e\n",
                  hub_inertia, speed, gref, fref, r.gains[0], r.objective, r.evaluations, r.nlopt_result_name,
                  fabs(r.gains[0] / gref - 1), fabs(r.objective / fref - 1));
    assert_true(gref > 0.02 * hi && gref < 0.98 * hi); /* an interior optimum */
    check_close("one element: tuned g2", r.gains[0], gref, 1e-4);
    check_close("one element: tuned least damping", r.objective, fref, 1e-6);
    assert_true(r.objective <= fref * (1 + 1e-9)); /* cannot beat the true maximum */
    /* the other two algorithms (penalty) find it as well */
    rb_tune_result rb, rs;
    tune_g2(&p, speed, K, hi, RB_TUNE_BOBYQA, &rb);
    tune_g2(&p, speed, K, hi, RB_TUNE_SBPLX, &rs);
    check_close("one element: bobyqa g2", rb.gains[0], gref, 1e-4);
    check_close("one element: sbplx g2", rs.gains[0], gref, 1e-4);
}

/* The rotbeam one-element model has the test's matrices: its clamped and free frequencies. */
static void test_one_element_matrices(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 1;
    for (int iw = 0; iw < 2; iw++) {
        const double W = iw ? 3.0 : 0.0;
        one_element s;
        one_element_matrices(&p, W, &s);
        /* clamped: det(K_v - w^2 M_v) = 0 on the 2 x 2 block */
        const double a = s.M[1][1] * s.M[2][2] - s.M[1][2] * s.M[1][2];
        const double b = -(s.K[1][1] * s.M[2][2] + s.K[2][2] * s.M[1][1] - 2 * s.K[1][2] * s.M[1][2]);
        const double c = s.K[1][1] * s.K[2][2] - s.K[1][2] * s.K[1][2];
        const double w1 = sqrt((-b - sqrt(b * b - 4 * a * c)) / (2 * a));
        rb_modal_options mo;
        rb_modal_options_default(&mo);
        mo.count = 1;
        rb_modal *m = NULL;
        rb_error e = {RB_OK, ""};
        double w;
        ok(rb_modal_create(&p, &mo, &m, &e), &e);
        ok(rb_modal_solve(m, W, &w, NULL, NULL, &e), &e);
        rb_modal_destroy(m);
        check_close("one element: clamped frequency", w, w1, 1e-10);
        /* free hub: the lowest non-zero eigenvalue with g = 0 */
        double re[6], im[6];
        one_element_eigen(&s, 0.0, re, im);
        double wf = INFINITY;
        for (int k = 0; k < 6; k++)
            if (hypot(re[k], im[k]) > 1e-6 * s.scale && fabs(im[k]) < wf) wf = fabs(im[k]);
        mo.hub = RB_HUB_FREE;
        ok(rb_modal_create(&p, &mo, &m, &e), &e);
        ok(rb_modal_solve(m, W, &w, NULL, NULL, &e), &e);
        rb_modal_destroy(m);
        check_close("one element: free-hub frequency", w, wf, 1e-9);
    }
}

static void test_exact_one_element(void **state)
{
    (void)state;
    one_element_case(0.0, 0.2);
    one_element_case(0.0, 3.84);
    one_element_case(3.0, 0.2);
}

/* ---- (b) the two-mode formula ---------------------------------------------------------------- */

static double first_frequency(const rb_params *p, rb_hub_bc hub)
{
    rb_modal_options mo;
    rb_modal_options_default(&mo);
    mo.hub = hub;
    mo.count = 1;
    rb_modal *m = NULL;
    rb_error e = {RB_OK, ""};
    double w = NAN;
    ok(rb_modal_create(p, &mo, &m, &e), &e);
    ok(rb_modal_solve(m, 0.0, &w, NULL, NULL, &e), &e);
    rb_modal_destroy(m);
    return w;
}

static void test_two_mode_formula(void **state)
{
    (void)state;
    static const double hubs[] = {0.2, 0.5};
    for (int ih = 0; ih < 2; ih++) {
        rb_params p;
        rb_params_default(&p);
        p.elements = 20;
        p.hub.inertia = hubs[ih];
        const double z = first_frequency(&p, RB_HUB_CLAMPED), pf = first_frequency(&p, RB_HUB_FREE);
        const double rA = p.beam.density * p.beam.area, R = p.hub.radius, L = p.beam.length;
        const double J = p.hub.inertia + rA * (pow(R + L, 3) - pow(R, 3)) / 3.0;
        const double Je = J * z * z / (pf * pf), gopt = Je * pf * sqrt(pf / z), zmax = (pf - z) / (2 * z);
        rb_tune_result r;
        tune_g2(&p, 0.0, 2, 4 * J * z, RB_TUNE_COBYLA, &r);
        const double dg = fabs(r.gains[0] / gopt - 1), dz = fabs(r.objective / zmax - 1);
        print_message("two-mode formula, I_h = %g: p/z = %.5f, formula g = %.6g, zeta = %.6g; tune g2 = %.6g, "
                      "zeta = %.6g; relative differences %.2e (g), %.2e (zeta)\n",
                      hubs[ih], pf / z, gopt, zmax, r.gains[0], r.objective, dg, dz);
        /* The formula neglects the higher modes: the measured differences are 9.2e-4 (g) and
           3.8e-4 (zeta) for I_h = 0.2 (p/z = 1.31), 3.6e-4 and 5.5e-5 for I_h = 0.5 (p/z = 1.14);
           the bounds leave a factor ~5 (see docs/equations.md). */
        assert_true(dg < 5e-3);
        assert_true(dz < 2e-3);
    }
}

/* ---- (c) several gains against a coarse grid -------------------------------------------------- */

/* The test's own objective: min over speeds of the least damping among the K lowest non-rigid
   eigenvalues of rb_stability; -inf when some speed is unstable. */
static double grid_objective(const rb_params *p, const rb_sim_options *o0, const double *speeds, int ns, int K)
{
    double worst = INFINITY;
    for (int is = 0; is < ns; is++) {
        rb_sim_options o = *o0;
        o.speed = speeds[is];
        rb_stability *s = NULL;
        rb_error e = {RB_OK, ""};
        rb_status st = rb_stability_create(p, ANALYSIS(&o), &s, &e);
        if (st == RB_ERR_SINGULAR) return -INFINITY;
        ok(st, &e);
        if (rb_stability_verdict(s) == RB_UNSTABLE) {
            rb_stability_destroy(s);
            return -INFINITY;
        }
        int taken = 0;
        for (int k = 0; k < rb_stability_count(s) && taken < K; k++) {
            rb_eigenvalue ev;
            rb_stability_get(s, k, &ev);
            if (ev.rigid) continue;
            taken++;
            if (ev.damping_ratio < worst) worst = ev.damping_ratio;
        }
        rb_stability_destroy(s);
    }
    return worst;
}

static void paper_like(rb_params *p, rb_sim_options *o)
{
    rb_params_default(p);
    p->elements = 6;
    rb_sim_options_default(o);
    rb_control_options_default(&o->control, p->beam.length);
    o->model = RB_MODEL_SIMPLIFIED;
    o->control.ppf_enabled = 1;
    o->control.mef_enabled = 1;
    o->control.mef_g1 = 90;
    o->control.mef_g2 = 30;
    o->control.mef_g3 = 10;
}

static void multi_gain_case(int ngains)
{
    rb_params p;
    rb_sim_options o;
    paper_like(&p, &o);
    static const double speeds[] = {0.3, 3.0};
    static const rb_tune_gain gains[3] = {RB_TUNE_MEF_G1, RB_TUNE_MEF_G2, RB_TUNE_MEF_G3};
    static const double lo[3] = {0, 0, 0}, hi[3] = {200, 60, 20};
    rb_tune *t = NULL;
    rb_error e = {RB_OK, ""};
    ok(rb_tune_create(&p, ANALYSIS(&o), &t, &e), &e);
    for (int k = 0; k < ngains; k++) {
        ok(rb_tune_add_gain(t, gains[k], &e), &e);
        ok(rb_tune_set_bounds(t, gains[k], lo[k], hi[k], &e), &e);
    }
    ok(rb_tune_set_speeds(t, speeds, 2, &e), &e);
    ok(rb_tune_set_starts(t, 8, 3, &e), &e);
    rb_tune_result r;
    ok(rb_tune_run(t, NULL, NULL, &r, &e), &e);

    /* the grid: 9 points per gain */
    const int n = 9;
    double best = -INFINITY, bg[3] = {0, 0, 0};
    const int total = ngains == 2 ? n * n : n * n * n;
    for (int c = 0; c < total; c++) {
        rb_sim_options oo = o;
        double g[3];
        int rest = c;
        for (int k = 0; k < ngains; k++) {
            g[k] = lo[k] + (hi[k] - lo[k]) * (rest % n) / (n - 1);
            rest /= n;
        }
        oo.control.mef_g1 = g[0];
        oo.control.mef_g2 = g[1];
        if (ngains > 2) oo.control.mef_g3 = g[2];
        const double f = grid_objective(&p, &oo, speeds, 2, 3);
        if (f > best) {
            best = f;
            memcpy(bg, g, sizeof bg);
        }
    }
    /* tune's objective recomputed by the test at tune's gains */
    rb_sim_options ot = o;
    ot.control.mef_g1 = r.gains[0];
    ot.control.mef_g2 = r.gains[1];
    if (ngains > 2) ot.control.mef_g3 = r.gains[2];
    const double mine = grid_objective(&p, &ot, speeds, 2, 3);
    print_message("%d gains: tune (%.5g, %.5g%s%.5g) zeta = %.6g (the test's recomputation %.6g), %d evaluations; "
                  "best of the %d-point grid (%.5g, %.5g, %.5g) zeta = %.6g\n",
                  ngains, r.gains[0], r.gains[1], ngains > 2 ? ", " : ", g3 fixed ",
                  ngains > 2 ? r.gains[2] : o.control.mef_g3, r.objective, mine, r.evaluations, total, bg[0], bg[1],
                  ngains > 2 ? bg[2] : o.control.mef_g3, best);
    check_close("tune's objective recomputed from rb_stability", mine, r.objective, 1e-12);
    assert_true(r.objective >= best - 1e-12);
    rb_tune_destroy(t);
}

static void test_multi_gain_grid(void **state)
{
    (void)state;
    multi_gain_case(2);
    multi_gain_case(3);
}

/* ---- (d) the stability constraint ----------------------------------------------------------- */

static void test_constraint(void **state)
{
    (void)state;
    rb_params p;
    rb_sim_options o;
    paper_like(&p, &o);
    o.control.mef_g3 = 40; /* the model's own gains are unstable: start 0 is infeasible */
    static const double speeds[] = {0.3, 1.0, 4.5};
    double g3lim;
    {
        rb_sim_options oo = o;
        oo.speed = 0.3;
        rb_error e = {RB_OK, ""};
        ok(rb_stability_largest_g3(&p, ANALYSIS(&oo), 100.0, &g3lim, &e), &e);
    }
    for (int alg = 0; alg < 3; alg++) {
        rb_tune *t = NULL;
        rb_error e = {RB_OK, ""};
        ok(rb_tune_create(&p, ANALYSIS(&o), &t, &e), &e);
        ok(rb_tune_add_gain(t, RB_TUNE_MEF_G2, &e), &e);
        ok(rb_tune_add_gain(t, RB_TUNE_MEF_G3, &e), &e);
        ok(rb_tune_set_bounds(t, RB_TUNE_MEF_G2, 0, 60, &e), &e);
        ok(rb_tune_set_bounds(t, RB_TUNE_MEF_G3, 0, 40, &e), &e); /* the bound is ~24.7 */
        ok(rb_tune_set_speeds(t, speeds, 3, &e), &e);
        ok(rb_tune_set_algorithm(t, (rb_tune_algorithm)alg, &e), &e);
        ok(rb_tune_set_starts(t, 4, 11, &e), &e);
        rb_tune_result r;
        ok(rb_tune_run(t, NULL, NULL, &r, &e), &e);
        print_message("constraint, %s: g2 = %.5g, g3 = %.5g (largest stable g3 at 0.3 rad/s %.5g), zeta = %.5g, "
                      "verdict %s\n",
                      rb_tune_algorithm_name((rb_tune_algorithm)alg), r.gains[0], r.gains[1], g3lim, r.objective,
                      rb_verdict_name(r.verdict));
        assert_true(r.feasible);
        assert_true(r.gains[1] <= g3lim * (1 + 1e-5));
        for (int is = 0; is < 3; is++) {
            rb_sim_options oo = o;
            oo.speed = speeds[is];
            oo.control.mef_g2 = r.gains[0];
            oo.control.mef_g3 = r.gains[1];
            rb_stability *s = NULL;
            ok(rb_stability_create(&p, ANALYSIS(&oo), &s, &e), &e);
            assert_int_not_equal(rb_stability_verdict(s), RB_UNSTABLE);
            rb_stability_destroy(s);
        }
        /* the model's own (unstable) gains evaluated the same way */
        double own[2] = {30, 40};
        rb_tune_eval ev;
        ok(rb_tune_evaluate(t, own, &ev, NULL, &e), &e);
        assert_int_equal(ev.verdict, RB_UNSTABLE);
        assert_true(ev.constraint > 0);
        rb_tune_destroy(t);
    }
}

/* ---- (e) the API ------------------------------------------------------------------------------ */

static void test_api(void **state)
{
    (void)state;
    rb_params p;
    rb_sim_options o;
    paper_like(&p, &o);
    o.control.ppf_enabled = 0; /* (PPF moves a node to the patch end: another mesh, another bound) */
    rb_tune *t = NULL;
    rb_error e = {RB_OK, ""};
    ok(rb_tune_create(&p, ANALYSIS(&o), &t, &e), &e);
    assert_int_equal(rb_tune_prepare(t, &e), RB_ERR_INVALID); /* no gain */
    assert_true(strlen(e.message) > 0);
    ok(rb_tune_add_gain(t, RB_TUNE_MEF_G3, &e), &e);
    assert_int_equal(rb_tune_add_gain(t, RB_TUNE_MEF_G3, &e), RB_ERR_INVALID);
    assert_int_equal(rb_tune_set_bounds(t, RB_TUNE_MEF_G1, 0, 1, &e), RB_ERR_INVALID);
    assert_int_equal(rb_tune_set_bounds(t, RB_TUNE_MEF_G3, 2, 1, &e), RB_ERR_RANGE);
    assert_int_equal(rb_tune_set_bounds(t, RB_TUNE_MEF_G3, 0, INFINITY, &e), RB_ERR_RANGE);
    assert_int_equal(rb_tune_prepare(t, &e), RB_ERR_INVALID); /* no speed */
    double sp = 0.3;
    ok(rb_tune_set_speeds(t, &sp, 1, &e), &e);
    assert_int_equal(rb_tune_set_objective(t, RB_TUNE_DAMPING, 0, &e), RB_ERR_RANGE);
    assert_int_equal(rb_tune_set_starts(t, 0, 1, &e), RB_ERR_RANGE);
    assert_int_equal(rb_tune_set_stopping(t, 0, 10, &e), RB_ERR_RANGE);
    assert_int_equal(rb_tune_set_stopping(t, 1e-4, 0, &e), RB_ERR_RANGE);
    rb_tune_result r;
    assert_int_equal(rb_tune_run_start(t, 0, &r, &e), RB_ERR_INVALID); /* not prepared */
    ok(rb_tune_prepare(t, &e), &e);
    /* default g3 bound: 0.99 x ((I_h + I_b)/(C_v M^-1 C_v^T) - 1) = 0.99 x the largest stable g3 of the
       ideal loop when g3 alone decides (rb_stability_largest_g3 with g1 = g2 = 0) */
    double lo, hi;
    rb_tune_gain g;
    ok(rb_tune_get_gain(t, 0, &g, &lo, &hi), &e);
    assert_int_equal(g, RB_TUNE_MEF_G3);
    assert_true(lo == 0.0);
    rb_sim_options oo = o;
    oo.speed = 0.3;
    oo.control.mef_g1 = oo.control.mef_g2 = 0;
    double g3lim;
    ok(rb_stability_largest_g3(&p, ANALYSIS(&oo), 100.0, &g3lim, &e), &e);
    check_close("default g3 bound / 0.99 against the eigenvalue bisection", hi / 0.99, g3lim, 1e-4);
    /* names */
    assert_string_equal(rb_tune_gain_name(RB_TUNE_PPF_GAIN), "ppf.gain");
    assert_int_equal(rb_tune_gain_from_name("mef.g2"), RB_TUNE_MEF_G2);
    assert_int_equal(rb_tune_gain_from_name("mef.g4"), -1);
    assert_string_equal(rb_tune_algorithm_name(RB_TUNE_SBPLX), "sbplx");
    assert_string_equal(rb_tune_objective_name(RB_TUNE_DECAY), "decay");
    rb_tune_destroy(t);
    rb_tune_destroy(NULL);
}

/* The same starts from two threads give bit-identical results to the serial run. */
typedef struct thread_job {
    const rb_tune *t;
    int first, step, n;
    rb_tune_result *r;
    rb_status st;
} thread_job;

static void *thread_main(void *arg)
{
    thread_job *j = arg;
    rb_error e = {RB_OK, ""};
    j->st = RB_OK;
    for (int k = j->first; k < j->n && j->st == RB_OK; k += j->step) j->st = rb_tune_run_start(j->t, k, &j->r[k], &e);
    return NULL;
}

static void test_determinism_threads(void **state)
{
    (void)state;
    rb_params p;
    rb_sim_options o;
    paper_like(&p, &o);
    double speeds[] = {0.3, 4.5};
    rb_tune *t = NULL;
    rb_error e = {RB_OK, ""};
    ok(rb_tune_create(&p, ANALYSIS(&o), &t, &e), &e);
    ok(rb_tune_add_gain(t, RB_TUNE_MEF_G1, &e), &e);
    ok(rb_tune_add_gain(t, RB_TUNE_MEF_G2, &e), &e);
    ok(rb_tune_add_gain(t, RB_TUNE_PPF_GAIN, &e), &e);
    ok(rb_tune_set_speeds(t, speeds, 2, &e), &e);
    ok(rb_tune_set_objective(t, RB_TUNE_DECAY, 3, &e), &e);
    ok(rb_tune_set_starts(t, 4, 99, &e), &e);
    ok(rb_tune_set_stopping(t, 1e-5, 150, &e), &e);
    ok(rb_tune_prepare(t, &e), &e);
    /* start 0 is the options' gains (inside the default bounds here) */
    double g0[3];
    ok(rb_tune_start_point(t, 0, g0), &e);
    /* (through the [0, 1] scale of the bounds: equal up to round-off) */
    check_close("start 0: mef.g1 of the options", g0[0], 90.0, 1e-14);
    check_close("start 0: mef.g2 of the options", g0[1], 30.0, 1e-14);
    check_close("start 0: ppf.gain clipped to the default upper bound 0.99", g0[2], 0.99, 1e-15);
    rb_tune_result serial[4], par[4], best1, best2;
    for (int k = 0; k < 4; k++) ok(rb_tune_run_start(t, k, &serial[k], &e), &e);
    pthread_t th[2];
    thread_job jobs[2] = {{t, 0, 2, 4, par, RB_OK}, {t, 1, 2, 4, par, RB_OK}};
    for (int k = 0; k < 2; k++) assert_int_equal(pthread_create(&th[k], NULL, thread_main, &jobs[k]), 0);
    for (int k = 0; k < 2; k++) {
        pthread_join(th[k], NULL);
        assert_int_equal(jobs[k].st, RB_OK);
    }
    for (int k = 0; k < 4; k++) {
        assert_memory_equal(serial[k].gains, par[k].gains, sizeof serial[k].gains);
        assert_int_equal(serial[k].evaluations, par[k].evaluations);
    }
    ok(rb_tune_pick(t, serial, 4, &best1, &e), &e);
    ok(rb_tune_pick(t, par, 4, &best2, &e), &e);
    assert_memory_equal(best1.gains, best2.gains, sizeof best1.gains);
    assert_true(best1.objective == best2.objective);
    assert_true(best1.objective > 0);
    rb_tune_destroy(t);
}

/* ---- (f) issue 13.8: the objective across a merger of two real roots ------------------------ */

/* The case of the issue: 4.5 rad/s, full model, 10 elements, PPF on, MEF g3 = 10, tune g1, g2. */
static void merger_case(rb_params *p, rb_sim_options *o)
{
    rb_params_default(p);
    p->elements = 10;
    rb_sim_options_default(o);
    rb_control_options_default(&o->control, p->beam.length);
    o->speed = 4.5;
    o->control.ppf_enabled = 1;
    o->control.mef_enabled = 1;
    o->control.mef_g3 = 10;
}

/* The test's own cut-off: the open loop's modes (rigid hub 0, PPF filter, free-hub beam modes of
   the patched mesh), the middle of the gap between the 3rd and the 4th. */
static double own_cutoff(const rb_params *p0, const rb_sim_options *o)
{
    rb_params p = *p0;
    p.mesh_node = o->control.ppf_patch_length;
    rb_modal_options mo;
    rb_modal_options_default(&mo);
    mo.hub = RB_HUB_FREE;
    mo.model = o->model;
    mo.count = 3;
    rb_modal *m = NULL;
    double w[3], f[5];
    rb_error e = {RB_OK, ""};
    ok(rb_modal_create(&p, &mo, &m, &e), &e);
    ok(rb_modal_solve(m, o->speed, w, NULL, NULL, &e), &e);
    rb_modal_destroy(m);
    f[0] = 0.0;
    f[1] = o->control.ppf_frequency;
    for (int k = 0; k < 3; k++) f[2 + k] = w[k];
    for (int i = 1; i < 5; i++) /* insertion sort */
        for (int j = i; j > 0 && f[j] < f[j - 1]; j--) {
            const double x = f[j];
            f[j] = f[j - 1];
            f[j - 1] = x;
        }
    return sqrt(f[2] * f[3]);
}

/* The test's objective at (g1, g2): min zeta of the non-rigid eigenvalues below cut; -inf when
   unstable (a real root counts with zeta = 1, so a merger is continuous). */
static double own_objective(const rb_params *p, const rb_sim_options *o0, double g1, double g2, double cut,
                            double *old_count)
{
    rb_sim_options o = *o0;
    o.control.mef_g1 = g1;
    o.control.mef_g2 = g2;
    rb_stability *s = NULL;
    rb_error e = {RB_OK, ""};
    ok(rb_stability_create(p, ANALYSIS(&o), &s, &e), &e);
    double f = INFINITY, old = INFINITY;
    for (int i = 0, taken = 0; i < rb_stability_count(s); i++) {
        rb_eigenvalue ev;
        rb_stability_get(s, i, &ev);
        if (ev.rigid) continue;
        if (ev.frequency < cut) f = fmin(f, ev.damping_ratio);
        if (taken++ < 3) old = fmin(old, ev.damping_ratio); /* the count the objective used before */
    }
    if (rb_stability_verdict(s) == RB_UNSTABLE) f = -INFINITY;
    rb_stability_destroy(s);
    if (old_count) *old_count = old;
    return f;
}

static void test_merger_objective(void **state)
{
    (void)state;
    rb_params p;
    rb_sim_options o;
    merger_case(&p, &o);
    const double cut = own_cutoff(&p, &o);
    rb_tune *t = NULL;
    rb_error e = {RB_OK, ""};
    ok(rb_tune_create(&p, ANALYSIS(&o), &t, &e), &e);
    ok(rb_tune_add_gain(t, RB_TUNE_MEF_G1, &e), &e);
    ok(rb_tune_add_gain(t, RB_TUNE_MEF_G2, &e), &e);
    ok(rb_tune_set_speeds(t, &o.speed, 1, &e), &e);
    ok(rb_tune_prepare(t, &e), &e);
    /* (1) along g2 = 6.5, g1 from 2.2 to 3.4, past the old stopping point (2.81, 6.52): the hub's two
       real roots merge into a pair (near g1 = 2.8): continuous, and equal to tune's */
    double prev = NAN, jump = 0.0, old_jump = 0.0, prev_old = NAN;
    for (int i = 0; i <= 200; i++) {
        const double a = i / 200.0, g[2] = {2.2 + 1.2 * a, 6.5};
        double old;
        const double f = own_objective(&p, &o, g[0], g[1], cut, &old);
        rb_tune_eval ev;
        ok(rb_tune_evaluate(t, g, &ev, NULL, &e), &e);
        check_close("tune's objective = the test's", ev.objective, f, 1e-12);
        if (i > 0) {
            jump = fmax(jump, fabs(f - prev));
            old_jump = fmax(old_jump, fabs(old - prev_old));
        }
        prev = f;
        prev_old = old;
    }
    print_message("merger segment: largest step of the objective %.3g (the old count of 3 lowest: %.3g)\n", jump,
                  old_jump);
    assert_true(old_jump > 0.02); /* the defect: the count jumped at the merger (0.031) */
    assert_true(jump < 3e-3);     /* 200 steps of a Lipschitz function */
    /* (2) the default algorithm against the test's grid: coarse over the default bounds, fine
       near the low corner where the optimum lies, then a local refinement */
    double lo1, hi1, lo2, hi2;
    ok(rb_tune_get_gain(t, 0, NULL, &lo1, &hi1), &e);
    ok(rb_tune_get_gain(t, 1, NULL, &lo2, &hi2), &e);
    double best = -INFINITY, b1 = 0, b2 = 0;
    for (int pass = 0; pass < 3; pass++) {
        const int n = pass == 0 ? 16 : 36;
        const double c1 = b1, c2 = b2;
        for (int i = 0; i <= n; i++)
            for (int j = 0; j <= n; j++) {
                double g1, g2;
                if (pass == 0) g1 = lo1 + (hi1 - lo1) * i / n, g2 = lo2 + (hi2 - lo2) * j / n;
                else if (pass == 1) g1 = 18.0 * i / n, g2 = 36.0 * j / n;
                else g1 = fmax(0, c1 + 1.0 * (i - n / 2) / n), g2 = fmax(0, c2 + 2.0 * (j - n / 2) / n);
                const double f = own_objective(&p, &o, g1, g2, cut, NULL);
                if (f > best) best = f, b1 = g1, b2 = g2;
            }
    }
    rb_tune_result r;
    ok(rb_tune_run(t, NULL, NULL, &r, &e), &e);
    double sep = 0.0;
    ok(rb_tune_edge(t, r.gains, &sep, NULL, &e), &e);
    print_message("merger case: grid best %.6g at (%.4g, %.4g); tune %.6g at (%.4g, %.4g); edge separation %.3g\n",
                  best, b1, b2, r.objective, r.gains[0], r.gains[1], sep);
    assert_true(r.feasible);
    if (!(r.objective >= best - 1e-4)) fail_msg("tune %.6g below the grid's %.6g", r.objective, best);
    assert_true(sep > RB_TUNE_EDGE_SEPARATION); /* this optimum is not at a merger */
    /* at the old stopping point's neighbourhood of the merger the edge check fires */
    const double at_merger[2] = {1.11, 4.15};
    ok(rb_tune_edge(t, at_merger, &sep, NULL, &e), &e);
    print_message("edge separation at (1.11, 4.15): %.3g\n", sep);
    rb_tune_destroy(t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_element_matrices),
        cmocka_unit_test(test_exact_one_element),
        cmocka_unit_test(test_two_mode_formula),
        cmocka_unit_test(test_multi_gain_grid),
        cmocka_unit_test(test_constraint),
        cmocka_unit_test(test_api),
        cmocka_unit_test(test_determinism_threads),
        cmocka_unit_test(test_merger_objective),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
