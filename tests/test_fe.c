/*
 * Finite elements against independent references:
 *  - shape functions against their defining nodal conditions;
 *  - element matrices against direct numerical integration (composite Simpson, with shape
 *    functions rebuilt here from the Hermite conditions, not taken from the library);
 *  - assembled global matrices against exact integrals of polynomials the elements represent
 *    exactly (x^2, x^3 transverse; x axial), and I_b against rhoA[(R+L)^3 - R^3]/3.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>

#include "fe/assembly.h"
#include "fe/element.h"
#include "fe/shape.h"

static void expect_close(double got, double want, double rtol)
{
    const double tol = rtol * fmax(fabs(want), 1e-300);
    if (!(fabs(got - want) <= tol)) fail_msg("got %.15g, want %.15g (rtol %g)", got, want, rtol);
}

/* Hermite cubics rebuilt from their conditions: H(0), H'(0), H(l), H'(l) = unit vectors. */
static void ref_hermite(double s, double l, double n[4], double d[4])
{
    const double t = s / l;
    n[0] = (1 - t) * (1 - t) * (1 + 2 * t);
    n[1] = l * t * (1 - t) * (1 - t);
    n[2] = t * t * (3 - 2 * t);
    n[3] = l * t * t * (t - 1);
    d[0] = (-2 * (1 - t) * (1 + 2 * t) + 2 * (1 - t) * (1 - t)) / l;
    d[1] = (1 - t) * (1 - t) - 2 * t * (1 - t);
    d[2] = (2 * t * (3 - 2 * t) - 2 * t * t) / l;
    d[3] = 2 * t * (t - 1) + t * t;
}

#define SIMPSON_PANELS 2000
/* integral over [0,l] of f(s) for an element quantity selected by which/a/b */
typedef double (*integrand)(double s, void *ctx);
static double simpson(integrand f, void *ctx, double l)
{
    const int m = SIMPSON_PANELS;
    const double h = l / m;
    double sum = f(0, ctx) + f(l, ctx);
    for (int i = 1; i < m; i++) sum += (i % 2 ? 4.0 : 2.0) * f(i * h, ctx);
    return sum * h / 3.0;
}

typedef struct elem_ctx {
    double rhoA, R, L, x0, l;
    int a, b, kind;
} elem_ctx;

enum { K_MASS, K_GEOM, K_CUV, K_CV, K_IB, K_KU2 };

static double elem_integrand(double s, void *vctx)
{
    const elem_ctx *c = vctx;
    double n[4], d[4];
    ref_hermite(s, c->l, n, d);
    const double nu[2] = {1 - s / c->l, s / c->l};
    const double x = c->x0 + s;
    switch (c->kind) {
    case K_MASS: return c->rhoA * n[c->a] * n[c->b];
    case K_GEOM: return c->rhoA * (c->R * (c->L - x) + 0.5 * (c->L * c->L - x * x)) * d[c->a] * d[c->b];
    case K_CUV: return c->rhoA * nu[c->a] * n[c->b];
    case K_CV: return c->rhoA * (c->R + x) * n[c->a];
    case K_IB: return c->rhoA * (c->R + x) * (c->R + x);
    case K_KU2: return c->rhoA * (c->R + x) * nu[c->a];
    }
    return 0;
}

static void test_shape_functions(void **state)
{
    (void)state;
    const double l = 0.37;
    double n[4], d1[4], d2[4];
    /* nodal conditions */
    rb_shape_hermite(0.0, l, n, d1, d2);
    expect_close(n[0], 1, 1e-15);
    assert_true(fabs(n[1]) + fabs(n[2]) + fabs(n[3]) < 1e-15);
    expect_close(d1[1], 1, 1e-15);
    assert_true(fabs(d1[0]) + fabs(d1[2]) + fabs(d1[3]) < 1e-14);
    rb_shape_hermite(l, l, n, d1, d2);
    expect_close(n[2], 1, 1e-15);
    assert_true(fabs(n[0]) + fabs(n[1]) + fabs(n[3]) < 1e-15);
    expect_close(d1[3], 1, 1e-14);
    assert_true(fabs(d1[0]) + fabs(d1[1]) + fabs(d1[2]) < 1e-13);
    /* against the independent construction, and derivatives by central differences */
    for (int i = 0; i <= 10; i++) {
        const double s = l * i / 10.0, h = 1e-6;
        double r[4], rd[4], np[4], nm[4], dp[4], dm[4];
        ref_hermite(s, l, r, rd);
        rb_shape_hermite(s, l, n, d1, d2);
        rb_shape_hermite(s + h, l, np, dp, NULL);
        rb_shape_hermite(s - h, l, nm, dm, NULL);
        for (int a = 0; a < 4; a++) {
            assert_true(fabs(n[a] - r[a]) < 1e-14);
            assert_true(fabs(d1[a] - rd[a]) < 1e-13);
            assert_true(fabs(d2[a] - (dp[a] - dm[a]) / (2 * h)) < 1e-6);
        }
        double u[2], du[2];
        rb_shape_axial(s, l, u, du);
        expect_close(u[0] + u[1], 1.0, 1e-15);
        expect_close(du[1], 1.0 / l, 1e-15);
    }
}

static void test_textbook_closed_forms(void **state)
{
    (void)state;
    /* m_v and k_v against the printed textbook tables with l = 1 (rhoA/420 and EI factors) */
    double m[16], k[16];
    rb_elem_mass_transverse(420.0, 1.0, m);
    const double mt[16] = {156, 22, 54, -13, 22, 4, 13, -3, 54, 13, 156, -22, -13, -3, -22, 4};
    rb_elem_stiffness_transverse(1.0, 1.0, k);
    const double kt[16] = {12, 6, -12, 6, 6, 4, -6, 2, -12, -6, 12, -6, 6, 2, -6, 4};
    for (int i = 0; i < 16; i++) {
        expect_close(m[i], mt[i], 1e-15);
        expect_close(k[i], kt[i], 1e-15);
    }
    /* element matrices against direct integration at a general position and length */
    elem_ctx c = {.rhoA = 2.7, .R = 0.3, .L = 1.7, .x0 = 0.6, .l = 0.25};
    rb_elem_mass_transverse(c.rhoA, c.l, m);
    double g[16], cuv[8], cv[4], ku2[2], mu[4], ku[4];
    rb_elem_geometric_stiffness(c.rhoA, c.R, c.L, c.x0, c.l, g);
    rb_elem_coriolis_coupling(c.rhoA, c.l, cuv);
    rb_elem_hub_coupling(c.rhoA, c.R, c.x0, c.l, cv);
    rb_elem_centrifugal_load(c.rhoA, c.R, c.x0, c.l, ku2);
    for (c.a = 0; c.a < 4; c.a++) {
        for (c.b = 0; c.b < 4; c.b++) {
            c.kind = K_MASS;
            expect_close(m[4 * c.a + c.b], simpson(elem_integrand, &c, c.l), 1e-11);
            c.kind = K_GEOM;
            expect_close(g[4 * c.a + c.b], simpson(elem_integrand, &c, c.l), 1e-11);
            expect_close(g[4 * c.a + c.b], g[4 * c.b + c.a], 1e-14);
        }
        c.kind = K_CV;
        expect_close(cv[c.a], simpson(elem_integrand, &c, c.l), 1e-11);
    }
    for (c.a = 0; c.a < 2; c.a++) {
        for (c.b = 0; c.b < 4; c.b++) {
            c.kind = K_CUV;
            expect_close(cuv[4 * c.a + c.b], simpson(elem_integrand, &c, c.l), 1e-11);
        }
        c.kind = K_KU2;
        expect_close(ku2[c.a], simpson(elem_integrand, &c, c.l), 1e-11);
    }
    c.kind = K_IB;
    expect_close(rb_elem_hub_inertia(c.rhoA, c.R, c.x0, c.l), simpson(elem_integrand, &c, c.l), 1e-12);
    rb_elem_mass_axial(6.0, 1.0, mu);
    rb_elem_stiffness_axial(1.0, 1.0, ku);
    expect_close(mu[0], 2, 1e-15);
    expect_close(mu[1], 1, 1e-15);
    expect_close(ku[1], -1, 1e-15);
    expect_close(ku[3], 1, 1e-15);
}

/* nodal interpolants of polynomials on the clamped mesh */
static void interp_transverse(const rb_fe *fe, int power, double *v)
{
    for (int k = 1; k <= fe->n; k++) {
        const double x = fe->x[k];
        v[2 * (k - 1)] = pow(x, power);
        v[2 * (k - 1) + 1] = power * pow(x, power - 1);
    }
}

static void test_global_exact_integrals(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.beam.length = 1.3;
    p.hub.radius = 0.45;
    p.elements = 7;
    rb_fe *fe = NULL;
    assert_int_equal(rb_fe_create(&p, &fe, NULL), RB_OK);
    const double L = fe->L, R = fe->R, rA = fe->rhoA, EI = fe->EI, EA = fe->EA;
    double *f = calloc((size_t)fe->nv, sizeof *f), *g = calloc((size_t)fe->nv, sizeof *g);
    double *u = calloc((size_t)fe->nu, sizeof *u), *tmp = calloc((size_t)fe->nu, sizeof *tmp);
    interp_transverse(fe, 2, f);
    interp_transverse(fe, 3, g);
    for (int k = 1; k <= fe->n; k++) u[k - 1] = fe->x[k];
    /* int rhoA x^2 x^3 */
    expect_close(rb_band_dot(fe->Mv, f, g), rA * pow(L, 6) / 6, 1e-12);
    /* int EI (x^2)'' (x^3)'' = int EI 2 * 6x */
    expect_close(rb_band_dot(fe->Kv, f, g), 6 * EI * L * L, 1e-12);
    /* int rhoA [R(L-x) + (L^2-x^2)/2] (2x)(3x^2) dx = 6 rhoA (R L^5/20 + L^6/24) */
    const double kv2 = rA * 6 * (R * (L * pow(L, 4) / 4 - pow(L, 5) / 5) + 0.5 * (L * L * pow(L, 4) / 4 - pow(L, 6) / 6));
    expect_close(rb_band_dot(fe->Kv2, f, g), kv2, 1e-12);
    /* C_v: int rhoA (R + x) x^2 */
    double cv = 0;
    for (int i = 0; i < fe->nv; i++) cv += fe->Cv[i] * f[i];
    expect_close(cv, rA * (R * pow(L, 3) / 3 + pow(L, 4) / 4), 1e-12);
    /* I_b = rhoA [(R+L)^3 - R^3]/3 */
    expect_close(fe->Ib, rA * (pow(R + L, 3) - pow(R, 3)) / 3, 1e-13);
    /* axial: int rhoA x x, int EA 1 1, K_u2 . x = int rhoA (R+x) x */
    expect_close(rb_band_dot(fe->Mu, u, u), rA * pow(L, 3) / 3, 1e-12);
    expect_close(rb_band_dot(fe->Ku, u, u), EA * L, 1e-12);
    double ku2 = 0;
    for (int i = 0; i < fe->nu; i++) ku2 += fe->Ku2[i] * u[i];
    expect_close(ku2, rA * (R * L * L / 2 + pow(L, 3) / 3), 1e-12);
    /* C_uv: u^T C_uv v = int rhoA x * x^2 ; and C_vu = C_uv^T */
    rb_fe_cuv_apply(fe, f, tmp);
    double s = 0;
    for (int i = 0; i < fe->nu; i++) s += u[i] * tmp[i];
    expect_close(s, rA * pow(L, 4) / 4, 1e-12);
    rb_fe_cvu_apply(fe, u, g);
    double s2 = 0;
    for (int i = 0; i < fe->nv; i++) s2 += f[i] * g[i];
    expect_close(s2, s, 1e-13);
    free(f);
    free(g);
    free(u);
    free(tmp);
    rb_fe_destroy(fe);
}

static void test_band_storage(void **state)
{
    (void)state;
    rb_band *b = rb_band_create(5, 2);
    assert_non_null(b);
    rb_band_add(b, 0, 2, 3.0);
    rb_band_add(b, 3, 1, -2.0);
    rb_band_add(b, 4, 4, 1.5);
    expect_close(rb_band_get(b, 2, 0), 3.0, 0);
    expect_close(rb_band_get(b, 1, 3), -2.0, 0);
    assert_true(rb_band_get(b, 0, 4) == 0.0);
    const double x[5] = {1, 2, 3, 4, 5};
    double y[5];
    rb_band_matvec(b, x, y);
    expect_close(y[0], 9.0, 1e-15);  /* 3*x2 */
    expect_close(y[1], -8.0, 1e-15); /* -2*x3 */
    expect_close(y[2], 3.0, 1e-15);  /* 3*x0 */
    expect_close(y[4], 7.5, 1e-15);
    rb_band_destroy(b);
    rb_band_destroy(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shape_functions),
        cmocka_unit_test(test_textbook_closed_forms),
        cmocka_unit_test(test_global_exact_integrals),
        cmocka_unit_test(test_band_storage),
    };
    return cmocka_run_group_tests_name("fe", tests, NULL, NULL);
}
