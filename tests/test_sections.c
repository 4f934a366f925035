/*
 * Spanwise property tables and the tip body (issue 11) against independent references:
 *  - the exact frequency equation of a non-rotating uniform cantilever carrying a tip mass with
 *    rotary inertia (the 2x2 characteristic determinant of the clamped-free beam, solved here
 *    with a root finder), for several mass and inertia ratios;
 *  - published values: the tip-mass cantilever (mass ratio 1) of Math. Probl. Eng. 2017,
 *    article 1568019 (Table 1, last column, from the classical frequency equation), and the
 *    double-tapered cantilever of Mabie & Rogers, J. Acoust. Soc. Am. 51 (1972) 1771-1774,
 *    as tabulated in code_aster's validation case SDLL09 (h0/h1 = 4, b0/b1 = 4 and 5);
 *  - rotating beams with a tip mass, tapered, with rotary inertia, flapwise and in-plane: a
 *    shooting solution of the beam equation written here ((EI w'')'' - ((F - J s) w')' =
 *    m (w^2 + c W^2) w with the tip conditions of the tip body, RK4 on a fine grid);
 *  - a table that describes a uniform beam gives the uniform results to round-off;
 *  - omega_in^2 = omega_flap^2 - W^2 for a non-uniform table with ei_flapwise = ei_inplane,
 *    no rotary inertia, and a point tip mass;
 *  - convergence from above with mesh refinement, with stations inside elements;
 *  - I_b against its closed form; bad tables with file, line and column.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fe/assembly.h"
#include "rotbeam.h"

static void expect_rel(double got, double want, double rtol, const char *what)
{
    if (!(fabs(got - want) <= rtol * fabs(want)))
        fail_msg("%s: got %.12g, want %.12g (rel. error %.3g > %g)", what, got, want, fabs(got - want) / fabs(want),
                 rtol);
}

static void solve(const rb_params *p, rb_hub_bc hub, rb_plane plane, rb_dyn_model model, int count,
                  double speed, double *omega)
{
    rb_modal_options o = {hub, plane, model, count};
    rb_modal *m = NULL;
    rb_error err;
    if (rb_modal_create(p, &o, &m, &err) != RB_OK) fail_msg("create: %s", err.message);
    if (rb_modal_solve(m, speed, omega, NULL, NULL, &err) != RB_OK) fail_msg("solve: %s", err.message);
    rb_modal_destroy(m);
}

/* A uniform beam with rho A = EI = EA-scale 1, L = 1, R = 0, no hub inertia. */
static rb_params unit_beam(int n)
{
    rb_params p;
    rb_params_default(&p);
    p.beam.density = 1.0;
    p.beam.area = 1.0;
    p.beam.youngs_modulus = 1.0;
    p.beam.second_moment = 1.0;
    p.beam.length = 1.0;
    p.hub.radius = 0.0;
    p.hub.inertia = 0.0;
    p.elements = n;
    return p;
}

/* ---- exact non-rotating cantilever with a tip body ------------------------------------------ */

/*
 * w = A (cosh bx - cos bx) + B (sinh bx - sin bx) meets w(0) = w'(0) = 0. Tip conditions
 * (EI = rho A = L = 1, omega = b^2, mass ratio mu, inertia ratio j):
 *   w''(1) - j b^4 w'(1) = 0,   w'''(1) + mu b^4 w(1) = 0.
 * The determinant, divided by cosh(b)^2 to keep it bounded.
 */
static double tip_det(double b, double mu, double j)
{
    const double ch = cosh(b), sh = sinh(b), c = cos(b), s = sin(b), b4 = b * b * b * b;
    const double w[2] = {ch - c, sh - s}, w1[2] = {b * (sh + s), b * (ch - c)};
    const double w2[2] = {b * b * (ch + c), b * b * (sh + s)}, w3[2] = {b * b * b * (sh - s), b * b * b * (ch + c)};
    const double r1[2] = {w2[0] - j * b4 * w1[0], w2[1] - j * b4 * w1[1]};
    const double r2[2] = {w3[0] + mu * b4 * w[0], w3[1] + mu * b4 * w[1]};
    return (r1[0] * r2[1] - r1[1] * r2[0]) / (ch * ch);
}

/* The first n roots b of f (sign changes on a fine scan, then bisection). */
typedef double (*scalar_fn)(double b, const void *ctx);
static void roots(scalar_fn f, const void *ctx, double lo, double step, int n, double *out)
{
    int found = 0;
    double a = lo, fa = f(a, ctx);
    while (found < n) {
        double b = a + step, fb = f(b, ctx);
        if (fa == 0.0 || (fa < 0) != (fb < 0)) {
            double x0 = a, x1 = b, f0 = fa;
            for (int it = 0; it < 200 && x1 - x0 > 1e-15 * x1; it++) {
                const double xm = 0.5 * (x0 + x1), fm = f(xm, ctx);
                if ((fm < 0) == (f0 < 0)) x0 = xm, f0 = fm;
                else x1 = xm;
            }
            out[found++] = 0.5 * (x0 + x1);
        }
        a = b;
        fa = fb;
        if (a > lo + 2e4 * step) fail_msg("root scan ran away");
    }
}

typedef struct tip_ctx {
    double mu, j;
} tip_ctx;
static double tip_det_fn(double b, const void *ctx)
{
    const tip_ctx *c = ctx;
    return tip_det(b, c->mu, c->j);
}

static void test_tip_mass_exact_nonrotating(void **state)
{
    (void)state;
    const tip_ctx cases[] = {{1.0, 0.0}, {0.5, 0.05}, {2.0, 0.2}, {10.0, 1.0}, {0.1, 0.001}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        double b[4];
        roots(tip_det_fn, &cases[c], 0.05, 0.01, 4, b);
        rb_params p = unit_beam(80);
        p.tip.mass = cases[c].mu;
        p.tip.inertia = cases[c].j;
        for (int plane = 0; plane < 2; plane++) {
            double w[4];
            solve(&p, RB_HUB_CLAMPED, (rb_plane)plane, RB_MODEL_SIMPLIFIED, 4, 0.0, w);
            for (int k = 0; k < 4; k++) {
                char what[96];
                snprintf(what, sizeof what, "mu %g j %g plane %d mode %d", cases[c].mu, cases[c].j, plane, k + 1);
                expect_rel(w[k], b[k] * b[k], 3e-7, what);
                if (w[k] < b[k] * b[k] * (1 - 1e-9))
                    fail_msg("%s: %.15g below the exact value %.15g", what, w[k], b[k] * b[k]);
            }
        }
    }
    /* the published values for mass ratio 1, no rotary inertia (omega-bar = (beta L)^2) */
    const double published[4] = {1.557298, 16.25009, 50.89584, 105.1983};
    rb_params p = unit_beam(80);
    p.tip.mass = 1.0;
    double w[4];
    solve(&p, RB_HUB_CLAMPED, RB_PLANE_INPLANE, RB_MODEL_SIMPLIFIED, 4, 0.0, w);
    for (int k = 0; k < 4; k++) expect_rel(w[k], published[k], 1e-6, "Math. Probl. Eng. 2017 Table 1");
}

/* ---- shooting reference for rotating, tapered beams with a tip body ------------------------ */

/* A linearly varying beam on [0, 1]: m, EI, J at the root and the tip. */
typedef struct shoot_ctx {
    double m0, m1, ei0, ei1, j0, j1; /* mass per length, bending stiffness, rotary inertia */
    double R, W, mtip, Jtip;
    int inplane;                     /* 1: spin softening of the mass; 0: flapwise (of the J) */
    double omega;
    double taper; /* > 0: instead, the double taper b/b1 = taper + (1-taper)x, h/h1 = 4 - 3x */
} shoot_ctx;

static double lin(double a, double b, double x) { return a + (b - a) * x; }

static double mass_at(const shoot_ctx *c, double x)
{
    return c->taper > 0 ? lin(c->taper, 1.0, x) * lin(4.0, 1.0, x) : lin(c->m0, c->m1, x);
}
static double ei_at(const shoot_ctx *c, double x)
{
    return c->taper > 0 ? lin(c->taper, 1.0, x) * pow(lin(4.0, 1.0, x), 3) : lin(c->ei0, c->ei1, x);
}

/* F(x)/W^2 = int_x^1 m(s)(R+s) ds + mtip (R+1), m linear: exact by Simpson (cubic). */
static double force(const shoot_ctx *c, double x)
{
    const double xm = 0.5 * (x + 1.0);
    const double f = mass_at(c, x) * (c->R + x) + 4.0 * mass_at(c, xm) * (c->R + xm) +
                     mass_at(c, 1.0) * (c->R + 1.0);
    return c->W * c->W * ((1.0 - x) / 6.0 * f + c->mtip * (c->R + 1.0));
}

/* y = [w, w', M = EI w'', V = M' - Fe w'] with Fe = F - J (omega^2 + (flap) W^2). */
static void rhs(const shoot_ctx *c, double x, const double y[4], double d[4])
{
    const double w2 = c->omega * c->omega, W2 = c->W * c->W;
    const double J = lin(c->j0, c->j1, x), Fe = force(c, x) - J * (w2 + (c->inplane ? 0.0 : W2));
    d[0] = y[1];
    d[1] = y[2] / ei_at(c, x);
    d[2] = y[3] + Fe * y[1];
    d[3] = mass_at(c, x) * (w2 + (c->inplane ? W2 : 0.0)) * y[0];
}

static void shoot(const shoot_ctx *c, double y[4])
{
    const int steps = 4000;
    const double h = 1.0 / steps;
    for (int i = 0; i < steps; i++) {
        const double x = i * h;
        double k1[4], k2[4], k3[4], k4[4], t[4];
        rhs(c, x, y, k1);
        for (int a = 0; a < 4; a++) t[a] = y[a] + 0.5 * h * k1[a];
        rhs(c, x + 0.5 * h, t, k2);
        for (int a = 0; a < 4; a++) t[a] = y[a] + 0.5 * h * k2[a];
        rhs(c, x + 0.5 * h, t, k3);
        for (int a = 0; a < 4; a++) t[a] = y[a] + h * k3[a];
        rhs(c, x + h, t, k4);
        for (int a = 0; a < 4; a++) y[a] += h / 6.0 * (k1[a] + 2 * k2[a] + 2 * k3[a] + k4[a]);
    }
}

/* Tip conditions M - Jtip omega^2 w' = 0 and V + mtip (omega^2 + c W^2) w = 0 for the two root
 * solutions (M, V)(0) = (1, 0), (0, 1): their determinant, normalised. */
static double shoot_det(double omega, const void *vctx)
{
    shoot_ctx c = *(const shoot_ctx *)vctx;
    c.omega = omega;
    double ya[4] = {0, 0, 1, 0}, yb[4] = {0, 0, 0, 1};
    shoot(&c, ya);
    shoot(&c, yb);
    const double w2 = omega * omega, s = w2 + (c.inplane ? c.W * c.W : 0.0);
    const double a1 = ya[2] - c.Jtip * w2 * ya[1], b1 = yb[2] - c.Jtip * w2 * yb[1];
    const double a2 = ya[3] + c.mtip * s * ya[0], b2 = yb[3] + c.mtip * s * yb[0];
    const double na = hypot(hypot(ya[0], ya[1]), hypot(ya[2], ya[3]));
    const double nb = hypot(hypot(yb[0], yb[1]), hypot(yb[2], yb[3]));
    return (a1 * b2 - a2 * b1) / (na * nb);
}

/* A table of n stations of the linear beam of c (EI: ei0..ei1 in-plane; flapwise the same). */
static rb_params table_beam(const shoot_ctx *c, int stations, int elements)
{
    rb_params p = unit_beam(elements);
    rb_section_table *t = &p.sections;
    t->n = stations;
    for (int i = 0; i < stations; i++) {
        const double x = (double)i / (stations - 1);
        t->station[i] = x;
        t->mass[i] = lin(c->m0, c->m1, x);
        t->ei_inplane[i] = t->ei_flapwise[i] = lin(c->ei0, c->ei1, x);
        t->ea[i] = 1e6;
        t->rotary_inertia[i] = lin(c->j0, c->j1, x);
    }
    p.hub.radius = c->R;
    p.tip.mass = c->mtip;
    p.tip.inertia = c->Jtip;
    return p;
}

static void check_against_shooting(const shoot_ctx *c, int stations, int elements, double rtol)
{
    double ref[3];
    roots(shoot_det, c, 0.3, 0.05, 3, ref);
    rb_params p = table_beam(c, stations, elements);
    double w[3];
    solve(&p, RB_HUB_CLAMPED, c->inplane ? RB_PLANE_INPLANE : RB_PLANE_FLAPWISE, RB_MODEL_SIMPLIFIED, 3, c->W, w);
    for (int k = 0; k < 3; k++) {
        char what[160];
        snprintf(what, sizeof what, "%s W %g mtip %g Jtip %g J %g..%g mode %d", c->inplane ? "in-plane" : "flapwise",
                 c->W, c->mtip, c->Jtip, c->j0, c->j1, k + 1);
        expect_rel(w[k], ref[k], rtol, what);
        if (w[k] < ref[k] * (1 - 1e-9)) fail_msg("%s: below the reference (%.12g < %.12g)", what, w[k], ref[k]);
    }
}

static void test_rotating_tip_mass_shooting(void **state)
{
    (void)state;
    /* uniform, a tip mass, lambda = 6 (R = 0): flapwise and in-plane */
    shoot_ctx u = {1, 1, 1, 1, 0, 0, 0.0, 6.0, 0.5, 0.0, 0, 0, 0};
    check_against_shooting(&u, 2, 60, 5e-7);
    u.inplane = 1;
    check_against_shooting(&u, 2, 60, 5e-7);
    /* tapered mass and stiffness, hub radius, tip mass and inertia (in-plane: no spin term of J) */
    shoot_ctx t = {1.5, 0.6, 2.0, 0.5, 0, 0, 0.2, 4.0, 0.3, 0.01, 1, 0, 0};
    check_against_shooting(&t, 2, 60, 5e-7);
    /* with rotary inertia of the sections, both planes (flapwise: the thin-section softening) */
    t.j0 = 0.004, t.j1 = 0.001, t.Jtip = 0.0;
    check_against_shooting(&t, 2, 60, 5e-7);
    t.inplane = 0;
    check_against_shooting(&t, 2, 60, 5e-7);
    /* stations inside elements (7 stations, 10 elements, no node at most stations) */
    t.j0 = t.j1 = 0.0;
    check_against_shooting(&t, 7, 40, 1e-6);
}

/* ---- published tapered cantilever ----------------------------------------------------------- */

/* Mabie & Rogers (1972), via code_aster SDLL09: h and b linear from h0 = 4 h1, b0 = beta b1 at the
 * clamp to h1, b1 at the tip; f = lambda h1 / (2 pi L^2) sqrt(E / (12 rho)). A = b h and
 * I = b h^3 / 12 are quadratic and quartic in x: a table interpolates them linearly, with an
 * error of order (station spacing)^2 (~4e-4 in lambda at 254 intervals, mostly near the thin
 * tip). Two tables (127 and 254 intervals) and Richardson's extrapolation remove it. */
static void taper_lambdas(double beta, int stations, int at, int elements, double *lam)
{
    const double L = 1.0, E = 2e11, rho = 7800.0, h1 = 0.01, b1 = 0.02, alpha = 4.0;
    rb_params p = unit_beam(elements);
    rb_section_table *t = &p.sections;
    t->n = stations;
    for (int i = 0; i < t->n; i++) {
        const double x = L * i / (t->n - 1), s = x / L;
        const double h = h1 * (alpha + (1.0 - alpha) * s), b = b1 * (beta + (1.0 - beta) * s);
        t->station[i] = x;
        t->mass[i] = rho * b * h;
        t->ei_inplane[i] = t->ei_flapwise[i] = E * b * h * h * h / 12.0;
        t->ea[i] = E * b * h;
        t->rotary_inertia[i] = 0.0;
    }
    p.mesh_at_stations = at;
    double w[5];
    solve(&p, RB_HUB_CLAMPED, RB_PLANE_FLAPWISE, RB_MODEL_SIMPLIFIED, 5, 0.0, w);
    const double scale = h1 / (L * L) * sqrt(E / (12.0 * rho));
    for (int k = 0; k < 5; k++) lam[k] = w[k] / scale;
}

static void test_double_taper_mabie_rogers(void **state)
{
    (void)state;
    const double lam[2][5] = {{23.289, 73.9, 165.23, 299.7, 478.1}, {24.308, 75.56, 167.21, 301.9, 480.4}};
    const double betas[2] = {4.0, 5.0};
    for (int c = 0; c < 2; c++) {
        /* the same beam (exact A(x), I(x)) by the shooting method of this file */
        shoot_ctx sc = {0};
        sc.taper = betas[c];
        double ref[5];
        roots(shoot_det, &sc, 1.0, 0.25, 5, ref);
        double l1[5], l2[5], l3[5];
        taper_lambdas(betas[c], 128, 1, 254, l1);
        taper_lambdas(betas[c], 255, 1, 254, l2);
        taper_lambdas(betas[c], 255, 0, 100, l3); /* 2-3 stations inside every element */
        for (int k = 0; k < 5; k++) {
            char what[64];
            snprintf(what, sizeof what, "b0/b1 = %g, lambda_%d", betas[c], k + 1);
            /* the interpolation error falls like the spacing squared ... */
            const double ratio = (l1[k] - ref[k]) / (l2[k] - ref[k]);
            if (!(ratio > 3.5 && ratio < 4.5)) fail_msg("%s: error ratio %.3f for half the spacing, want ~4", what, ratio);
            /* ... the extrapolated value is the exact one ... */
            expect_rel((4.0 * l2[k] - l1[k]) / 3.0, ref[k], 2e-7, what);
            /* ... which is the published one within 4e-4: the published values lie 1e-4 .. 3.4e-4
               below it for every mode of both beams (23.2923 for 23.289; 165.286 for 165.23) */
            expect_rel(ref[k], lam[c][k], 4e-4, what);
            /* the mesh does not matter for the same table: exact integrals over the pieces */
            expect_rel(l3[k], l2[k], 1e-6, what);
        }
    }
}

/* ---- a table of a uniform beam is the uniform beam ------------------------------------------ */

static void test_uniform_table_is_uniform(void **state)
{
    (void)state;
    rb_params u;
    rb_params_default(&u);
    u.elements = 24;
    u.tip.mass = 0.05;
    u.tip.inertia = 2e-4;
    rb_params t = u;
    const double st[6] = {0.0, 0.1, 0.37, 0.5, 0.9, u.beam.length};
    t.sections.n = 6;
    for (int i = 0; i < 6; i++) {
        t.sections.station[i] = st[i];
        t.sections.mass[i] = u.beam.density * u.beam.area;
        t.sections.ei_inplane[i] = t.sections.ei_flapwise[i] = u.beam.youngs_modulus * u.beam.second_moment;
        t.sections.ea[i] = u.beam.youngs_modulus * u.beam.area;
        t.sections.rotary_inertia[i] = 0.0;
    }
    expect_rel(rb_params_beam_inertia(&t), rb_params_beam_inertia(&u), 1e-13, "I_b");
    expect_rel(rb_params_time_scale(&t), rb_params_time_scale(&u), 1e-13, "time scale");
    const struct {
        rb_hub_bc hub;
        rb_plane plane;
        rb_dyn_model model;
    } cases[] = {{RB_HUB_CLAMPED, RB_PLANE_INPLANE, RB_MODEL_SIMPLIFIED},
                 {RB_HUB_CLAMPED, RB_PLANE_FLAPWISE, RB_MODEL_SIMPLIFIED},
                 {RB_HUB_FREE, RB_PLANE_INPLANE, RB_MODEL_SIMPLIFIED},
                 {RB_HUB_CLAMPED, RB_PLANE_INPLANE, RB_MODEL_FULL},
                 {RB_HUB_FREE, RB_PLANE_INPLANE, RB_MODEL_FULL}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        for (int at = 0; at < 2; at++) {
            t.mesh_at_stations = at;
            double wu[6], wt[6];
            solve(&u, cases[c].hub, cases[c].plane, cases[c].model, 6, 8.0, wu);
            solve(&t, cases[c].hub, cases[c].plane, cases[c].model, 6, 8.0, wt);
            for (int k = 0; k < 6; k++) {
                /* at_stations moves the nodes: the same beam on another mesh, equal to the
                   discretisation error only; without it, the same mesh: round-off */
                char what[64];
                snprintf(what, sizeof what, "case %zu at_stations %d mode %d", c, at, k + 1);
                expect_rel(wt[k], wu[k], at ? 1e-4 : 1e-10, what);
            }
        }
    }
}

/* ---- omega_in^2 = omega_flap^2 - W^2 ------------------------------------------------------- */

static void test_inplane_flap_relation(void **state)
{
    (void)state;
    shoot_ctx c = {2.0, 0.4, 3.0, 0.2, 0, 0, 0.3, 0, 0.7, 0.0, 0, 0, 0};
    rb_params p = table_beam(&c, 9, 30);
    for (int s = 0; s < 3; s++) {
        const double W = 2.0 + 3.0 * s;
        double wi[6], wf[6];
        solve(&p, RB_HUB_CLAMPED, RB_PLANE_INPLANE, RB_MODEL_SIMPLIFIED, 6, W, wi);
        solve(&p, RB_HUB_CLAMPED, RB_PLANE_FLAPWISE, RB_MODEL_SIMPLIFIED, 6, W, wf);
        for (int k = 0; k < 6; k++) expect_rel(wi[k] * wi[k], wf[k] * wf[k] - W * W, 1e-10, "in-plane vs flap");
    }
}

/* ---- convergence from above ----------------------------------------------------------------- */

static void test_convergence_from_above(void **state)
{
    (void)state;
    shoot_ctx c = {1.5, 0.6, 2.0, 0.5, 0.003, 0.001, 0.2, 5.0, 0.3, 0.01, 1, 0, 0};
    double prev[4] = {INFINITY, INFINITY, INFINITY, INFINITY}, e_prev[4] = {0};
    double ref[4];
    roots(shoot_det, &c, 0.3, 0.05, 4, ref);
    for (int n = 4; n <= 64; n *= 2) {
        rb_params p = table_beam(&c, 5, n);
        p.sections.station[1] = 0.21; /* a station inside an element at every n */
        p.sections.mass[1] = lin(c.m0, c.m1, 0.21);
        p.sections.ei_inplane[1] = p.sections.ei_flapwise[1] = lin(c.ei0, c.ei1, 0.21);
        p.sections.rotary_inertia[1] = lin(c.j0, c.j1, 0.21);
        double w[4];
        solve(&p, RB_HUB_CLAMPED, RB_PLANE_INPLANE, RB_MODEL_SIMPLIFIED, 4, c.W, w);
        for (int k = 0; k < 4; k++) {
            if (!(w[k] >= ref[k] * (1 - 1e-12) && w[k] <= prev[k] * (1 + 1e-14)))
                fail_msg("n %d mode %d: %.12g not between %.12g and %.12g", n, k + 1, w[k], ref[k], prev[k]);
            const double e = w[k] - ref[k];
            if (n >= 16 && k < 2 && e_prev[k] > 1e-9 * ref[k]) {
                const double rate = log2(e_prev[k] / e);
                if (!(rate > 3.5 && rate < 4.5)) fail_msg("n %d mode %d: rate %.3f, want ~4 (h^4)", n, k + 1, rate);
            }
            prev[k] = w[k];
            e_prev[k] = e;
        }
    }
}

/* ---- I_b ------------------------------------------------------------------------------------ */

static void test_beam_inertia(void **state)
{
    (void)state;
    shoot_ctx c = {1.5, 0.6, 2.0, 0.5, 0.003, 0.001, 0.2, 0, 0.3, 0.01, 1, 0, 0};
    rb_params p = table_beam(&c, 3, 10);
    /* int_0^1 (1.5 - 0.9 x)(0.2 + x)^2 dx + int J + m (R+L)^2 + J_tip, in closed form */
    const double a = 1.5, b = -0.9, R = 0.2;
    const double ib = a * (R * R + R + 1.0 / 3.0) + b * (R * R / 2.0 + 2.0 * R / 3.0 + 0.25) + 0.002 +
                      0.3 * (R + 1) * (R + 1) + 0.01;
    expect_rel(rb_params_beam_inertia(&p), ib, 1e-14, "I_b");
    rb_fe *fe = NULL;
    rb_error err;
    assert_int_equal(rb_fe_create(&p, &fe, &err), RB_OK);
    expect_rel(fe->Ib, ib, 1e-13, "assembled I_b");
    /* the rigid rotation (R + x, slope 1) lies in the Hermite space: C_v q = I_b - J terms */
    double cq = 0.0;
    for (int k = 1; k <= fe->n; k++) cq += fe->Cv[2 * (k - 1)] * (R + fe->x[k]) + fe->Cv[2 * (k - 1) + 1];
    cq += fe->root_cv[0] * R + fe->root_cv[1]; /* the root node moves with the hub too */
    expect_rel(cq, ib, 1e-13, "C_v of the rigid rotation");
    rb_fe_destroy(fe);
}

/* ---- element integrals against brute-force quadrature ----------------------------------------- */

/* Independent evaluation of the integrals of Eqs. 24-35 with a piecewise linear table: the
 * properties interpolated here, F(x)/W^2 = int_x^L m(s)(R+s) ds + m_tip (R+L) by a fine
 * composite rule, and every element integral by 3-point Gauss on 400 subintervals (exact to
 * round-off only where no station falls inside a subinterval: the stations are placed on the
 * subinterval grid). Compared with the assembled matrices entry by entry. */
static void lerp_props(const rb_section_table *t, double x, double v[5])
{
    int k = 0;
    while (k < t->n - 2 && x > t->station[k + 1]) k++;
    const double a = (x - t->station[k]) / (t->station[k + 1] - t->station[k]);
    const double *col[5] = {t->mass, t->ei_inplane, t->ei_flapwise, t->ea, t->rotary_inertia};
    for (int c = 0; c < 5; c++) v[c] = (1 - a) * col[c][k] + a * col[c][k + 1];
}

static double brute_force_F(const rb_params *p, double x)
{
    const int ns = 2000;
    const double L = p->beam.length, R = p->hub.radius, h = (L - x) / ns;
    const double g[2] = {0.5 - 0.5 / sqrt(3.0), 0.5 + 0.5 / sqrt(3.0)};
    double F = p->tip.mass * (R + L);
    for (int i = 0; i < ns; i++)
        for (int k = 0; k < 2; k++) { /* 2-point Gauss: exact for the quadratic m(s)(R+s) ... */
            double v[5];
            const double s = x + h * (i + g[k]);
            lerp_props(&p->sections, s, v);
            F += 0.5 * h * v[0] * (R + s); /* ... wherever no station is inside a subinterval */
        }
    return F;
}

static void test_element_integrals_brute_force(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.hub.radius = 0.37;
    p.elements = 3;
    rb_section_table *t = &p.sections;
    const double frac[7] = {0.0, 0.1, 0.25, 0.4, 0.55, 0.85, 1.0}; /* inside the elements */
    t->n = 7;
    for (int i = 0; i < 7; i++) {
        const double x = frac[i];
        t->station[i] = x * p.beam.length;
        t->mass[i] = 0.3 * (1.0 + 0.5 * sin(5.0 * x));
        t->ei_inplane[i] = 0.6 * (1.0 + 0.7 * cos(4.0 * x));
        t->ei_flapwise[i] = 9.0 * (1.2 - x * x);
        t->ea[i] = 7e6 * (1.0 + 0.3 * x);
        t->rotary_inertia[i] = 1e-3 * (1.0 + x * (1 - x) * 3.0);
    }
    rb_fe *fe = NULL;
    rb_error err;
    if (rb_fe_create(&p, &fe, &err) != RB_OK) fail_msg("%s", err.message);
    const int nsub = 400; /* per element; 20 subintervals per 0.05 L: every station on the grid */
    const double gx[3] = {-sqrt(0.6), 0.0, sqrt(0.6)}, gw[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    double ib = 0.0;
    for (int e = 0; e < fe->n; e++) {
        const double x0 = fe->x[e], l = fe->x[e + 1] - x0, R = p.hub.radius;
        double mv[16] = {0}, kv[16] = {0}, kf[16] = {0}, kg[16] = {0}, mu[4] = {0}, ku[4] = {0};
        double cuv[8] = {0}, fu[2] = {0}, cv[4] = {0};
        for (int i = 0; i < nsub; i++)
            for (int g = 0; g < 3; g++) {
                const double h = l / nsub, s = h * (i + 0.5 + 0.5 * gx[g]), w = 0.5 * h * gw[g], x = x0 + s;
                const double xi = s / l, F = brute_force_F(&p, x);
                double v[5];
                lerp_props(t, x, v);
                /* Hermite functions written out here (Eq. 19 with the erratum) */
                const double n[4] = {1 - 3 * xi * xi + 2 * xi * xi * xi, l * (xi - 2 * xi * xi + xi * xi * xi),
                                     3 * xi * xi - 2 * xi * xi * xi, l * (xi * xi * xi - xi * xi)};
                const double d1[4] = {(-6 * xi + 6 * xi * xi) / l, 1 - 4 * xi + 3 * xi * xi, (6 * xi - 6 * xi * xi) / l,
                                      -2 * xi + 3 * xi * xi};
                const double d2[4] = {(-6 + 12 * xi) / (l * l), (-4 + 6 * xi) / l, (6 - 12 * xi) / (l * l),
                                      (-2 + 6 * xi) / l};
                const double nu[2] = {1 - xi, xi};
                for (int a = 0; a < 4; a++) {
                    for (int b = 0; b < 4; b++) {
                        mv[4 * a + b] += w * (v[0] * n[a] * n[b] + v[4] * d1[a] * d1[b]);
                        kv[4 * a + b] += w * v[1] * d2[a] * d2[b];
                        kf[4 * a + b] += w * v[2] * d2[a] * d2[b];
                        kg[4 * a + b] += w * F * d1[a] * d1[b];
                    }
                    cv[a] += w * (v[0] * (R + x) * n[a] + v[4] * d1[a]);
                    for (int c = 0; c < 2; c++) cuv[4 * c + a] += w * v[0] * nu[c] * n[a];
                }
                for (int a = 0; a < 2; a++) {
                    fu[a] += w * v[0] * (R + x) * nu[a];
                    for (int b = 0; b < 2; b++) {
                        mu[2 * a + b] += w * v[0] * nu[a] * nu[b];
                        ku[2 * a + b] += w * v[3] * (a == b ? 1.0 : -1.0) / (l * l);
                    }
                }
                ib += w * (v[0] * (R + x) * (R + x) + v[4]);
            }
        /* the same element's matrices from the assembly: element e's own contribution is the
           global entry minus its neighbours'; compare element 0 (root, stored) and the sums
           of the whole beam below instead */
        if (e == 0) {
            for (int i = 0; i < 16; i++) {
                const double scale = fabs(mv[0]) + fabs(mv[15]) + 1e-300;
                if (fabs(fe->root_mv[i] - mv[i]) > 1e-12 * scale) fail_msg("root m_v[%d] %.15g vs %.15g", i, fe->root_mv[i], mv[i]);
                const double sk = fabs(kv[0]) + fabs(kv[15]);
                if (fabs(fe->root_kv[i] - kv[i]) > 1e-12 * sk) fail_msg("root k_v[%d] %.15g vs %.15g", i, fe->root_kv[i], kv[i]);
                const double sg = fabs(kg[0]) + fabs(kg[15]);
                if (fabs(fe->root_kv2[i] - kg[i]) > 1e-10 * sg) fail_msg("root k_v2[%d] %.15g vs %.15g", i, fe->root_kv2[i], kg[i]);
            }
            for (int i = 0; i < 4; i++)
                if (fabs(fe->root_cv[i] - cv[i]) > 1e-12 * (fabs(cv[0]) + fabs(cv[2])))
                    fail_msg("root c_v[%d] %.15g vs %.15g", i, fe->root_cv[i], cv[i]);
        }
        for (int i = 0; i < 8; i++)
            if (fabs(rb_fe_cuv(fe, e)[i] - cuv[i]) > 1e-12 * (fabs(cuv[0]) + fabs(cuv[6])))
                fail_msg("element %d c_uv[%d] %.15g vs %.15g", e, i, rb_fe_cuv(fe, e)[i], cuv[i]);
        /* the last element's far-end entries are its own alone (no element beyond it) */
        if (e == fe->n - 1) {
            const int vt = fe->nv - 2, tt = fe->nv - 1, ut = fe->nu - 1;
            expect_rel(rb_band_get(fe->Mv, vt, vt), mv[10], 1e-12, "tip m_v(v,v)");
            expect_rel(rb_band_get(fe->Mv, tt, tt), mv[15], 1e-12, "tip m_v(th,th)");
            expect_rel(rb_band_get(fe->Mv, vt, tt), mv[11], 1e-12, "tip m_v(v,th)");
            expect_rel(rb_band_get(fe->Kv, tt, tt), kv[15], 1e-12, "tip k_v(th,th)");
            expect_rel(rb_band_get(fe->Kvf, vt, tt), kf[11], 1e-12, "tip k_flap(v,th)");
            expect_rel(rb_band_get(fe->Kv2, vt, vt), kg[10], 1e-10, "tip k_v2(v,v)");
            expect_rel(rb_band_get(fe->Mu, ut, ut), mu[3], 1e-12, "tip m_u");
            expect_rel(rb_band_get(fe->Ku, ut, ut), ku[3], 1e-12, "tip k_u");
            expect_rel(fe->Ku2[ut], fu[1], 1e-12, "tip k_u2");
            expect_rel(fe->Cv[tt], cv[3], 1e-12, "tip c_v(th)");
        }
    }
    expect_rel(fe->Ib, ib, 1e-12, "I_b");
    rb_fe_destroy(fe);
}

/* ---- bad tables ----------------------------------------------------------------------------- */

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

static void expect_table_error(const char *csv, const char *ini_extra, const char *want)
{
    char dir[] = "/tmp/test_sections_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char table[96], ini[96];
    snprintf(table, sizeof table, "%s/blade.csv", dir);
    snprintf(ini, sizeof ini, "%s/m.ini", dir);
    write_file(table, csv);
    char text[512];
    snprintf(text, sizeof text, "[beam]\nproperties = blade.csv\n%s", ini_extra);
    write_file(ini, text);
    rb_model *m = NULL;
    rb_error err;
    assert_int_equal(rb_model_create(&m, &err), RB_OK);
    rb_status s = rb_model_read_ini(m, ini, &err);
    rb_params p;
    if (s == RB_OK) s = rb_model_params(m, &p, &err);
    if (s == RB_OK) fail_msg("accepted: %s", csv);
    if (!strstr(err.message, want)) fail_msg("message '%s' lacks '%s'", err.message, want);
    rb_model_destroy(m);
    unlink(table);
    unlink(ini);
    rmdir(dir);
}

static void test_bad_tables(void **state)
{
    (void)state;
    const char *h = "station,mass_per_length,ei_inplane,ei_flapwise,ea\n";
    char csv[512];
    snprintf(csv, sizeof csv, "%s0,1,1,1,1\n0.5,1,1,1,1\n0.5,1,1,1,1\n1.1,1,1,1,1\n", h);
    expect_table_error(csv, "", "blade.csv:4: column 1 (station): stations must be strictly increasing (0.5 after 0.5)");
    snprintf(csv, sizeof csv, "%s0.1,1,1,1,1\n1.1,1,1,1,1\n", h);
    expect_table_error(csv, "", "blade.csv:2: column 1 (station) = 0.1: the first station must be 0");
    snprintf(csv, sizeof csv, "%s0,1,1,1,1\n1.0,1,1,1,1\n", h);
    expect_table_error(csv, "length = 1.1\n", "blade.csv:3: the last station 1 m must be beam.length = 1.1");
    /* the values as written, not with binary noise (0.8 printed as 0.80000000000000004) */
    snprintf(csv, sizeof csv, "%s0,1,1,1,1\n0.8,1,1,1,1\n", h);
    expect_table_error(csv, "length = 1.3\n", "blade.csv:3: the last station 0.8 m must be beam.length = 1.3 m");
    snprintf(csv, sizeof csv, "%s0,1,1,1,1\n1.1,1,-2,1,1\n", h);
    expect_table_error(csv, "", "blade.csv:3: column 3 (ei_inplane) = -2: accepted > 0");
    snprintf(csv, sizeof csv, "%s0,1,1,1,0\n1.1,1,1,1,1\n", h);
    expect_table_error(csv, "", "blade.csv:2: column 5 (ea) = 0: accepted > 0");
    snprintf(csv, sizeof csv, "%s0,1,1,1,1\n1.1,1,1,,1\n", h);
    expect_table_error(csv, "", "blade.csv:3: column 4 (ei_flapwise): missing value");
    snprintf(csv, sizeof csv, "%s0,1,1,1,1\n1.1,1,1,1\n", h);
    expect_table_error(csv, "", "blade.csv:3: expected 5 columns as in the header (line 1), got 4");
    snprintf(csv, sizeof csv, "%s0,1,1,1,1\n1.1,abc,1,1,1\n", h);
    expect_table_error(csv, "", "blade.csv:3: column 2 (mass_per_length) 'abc': not a number");
    snprintf(csv, sizeof csv, "%s0,1,1,1,1\n", h);
    expect_table_error(csv, "", "blade.csv:2: at least 2 rows needed, got 1");
    expect_table_error("0,1,1,1,1\n1.1,1,1,1,1\n", "", "blade.csv:1: expected a header line");
    expect_table_error("station,mass,ei_inplane,ei_flapwise,ea\n0,1,1,1,1\n1.1,1,1,1,1\n", "",
                       "blade.csv:1: column 2 'mass': unknown column");
    expect_table_error("station,mass_per_length,ei_inplane,ea\n0,1,1,1\n1.1,1,1,1\n", "",
                       "blade.csv:1: the header has no column 'ei_flapwise'");
    snprintf(csv, sizeof csv, "station,mass_per_length,ei_inplane,ei_flapwise,ea,rotary_inertia\n0,1,1,1,1,-1\n1.1,1,1,1,1,0\n");
    expect_table_error(csv, "", "blade.csv:2: column 6 (rotary_inertia) = -1: accepted >= 0");
    /* a table with the uniform keys */
    snprintf(csv, sizeof csv, "%s0,1,1,1,1\n1.1,1,1,1,1\n", h);
    expect_table_error(csv, "density = 7800\n", "conflicts with beam.properties");
    expect_table_error(csv, "[tip]\nmass = -1\n", "tip.mass = -1: out of range, accepted: >= 0 (kg)");
    snprintf(csv, sizeof csv, "%s0,1,1,1,1\n0.5,1,1,1,1\n0.7,1,1,1,1\n1.1,1,1,1,1\n", h);
    expect_table_error(csv, "[mesh]\nat_stations = true\nelements = 2\n",
                       "mesh.at_stations needs mesh.elements >= 3");
}

/* a good table: read, resolved, L from the last station; relative path from the model file */
static void test_good_table(void **state)
{
    (void)state;
    rb_model *m = NULL;
    rb_error err;
    assert_int_equal(rb_model_create(&m, &err), RB_OK);
    assert_int_equal(rb_model_set(m, "beam.properties=" ROTBEAM_TEST_DATA "/sections_uniform.csv", &err), RB_OK);
    assert_int_equal(rb_model_set(m, "tip.mass=0.1", &err), RB_OK);
    rb_params p;
    assert_int_equal(rb_model_params(m, &p, &err), RB_OK);
    assert_int_equal(p.sections.n, 12);
    assert_true(p.beam.length == 1.1);
    assert_true(p.tip.mass == 0.1);
    assert_true(p.sections.station[4] == 0.33);
    assert_int_equal(rb_model_set(m, "beam.density=1", &err), RB_ERR_INVALID);
    assert_non_null(strstr(err.message, "conflicts with beam.properties"));
    assert_int_equal(rb_model_set(m, "beam.properties=", &err), RB_OK); /* no table again */
    assert_int_equal(rb_model_set(m, "beam.density=2700", &err), RB_OK);
    assert_int_equal(rb_model_params(m, &p, &err), RB_OK);
    assert_int_equal(p.sections.n, 0);
    rb_model_destroy(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tip_mass_exact_nonrotating),
        cmocka_unit_test(test_rotating_tip_mass_shooting),
        cmocka_unit_test(test_double_taper_mabie_rogers),
        cmocka_unit_test(test_uniform_table_is_uniform),
        cmocka_unit_test(test_inplane_flap_relation),
        cmocka_unit_test(test_convergence_from_above),
        cmocka_unit_test(test_beam_inertia),
        cmocka_unit_test(test_element_integrals_brute_force),
        cmocka_unit_test(test_bad_tables),
        cmocka_unit_test(test_good_table),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
