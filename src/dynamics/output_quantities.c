/*
 * The quantities of an output row that need the beam's matrices: the hub load (the hub row of
 * the residual without the applied torque: the torque a prescribed motion needs), the
 * Hamiltonian and the angular momentum (equations.c, rb_dyn_residual and rb_dyn_energy, for
 * the formulas). They need only scalars of the matrices, quadratic and bilinear forms, so each
 * band is read once for all of its forms (rb_band_forms3: v^T D v, v'^T D v, v'^T Mv v',
 * v^T Kv v and the same of Mu, Ku on u) and the coupling C_uv once for its four forms
 * (rb_fe_cuv_forms), instead of six band products and three coupling products per row. The sums
 * are in another order than in rb_dyn_residual and rb_dyn_energy: the results agree to
 * round-off (tests/test_output_quantities.c: within 1e-13 of the terms' magnitude).
 */
#include "dynamics/dynamics.h"

/* x^T A x, y^T A x, y^T B y, x^T C x: in one pass when the bands have one shape. */
static void forms(const rb_band *A, const rb_band *B, const rb_band *C, const double *x, const double *y, double f[4])
{
    if (rb_band_forms3(A, B, C, x, y, f) == 0)
        return;
    f[0] = rb_band_dot(A, x, x);
    f[1] = rb_band_dot(A, y, x);
    f[2] = rb_band_dot(B, y, y);
    f[3] = rb_band_dot(C, x, x);
}

void rb_dyn_output_quantities(const rb_dyn *d, const rb_hub_state *h, const double *q, const double *w,
                              const double *a, double *hub_load, double *energy, double *momentum,
                              rb_dyn_work *ws)
{
    const rb_fe *fe = d->fe;
    const int nu = d->nu, nv = d->nv;
    const double b = h->speed, g = h->accel;
    const double *v = q + d->ov, *vd = w + d->ov, *va = a + d->ov;
    (void)ws;

    double f[4];
    forms(d->D, fe->Mv, fe->Kv, v, vd, f);
    double m_a = fe->Ib + f[0], mdot = 2.0 * f[1], T2 = 0.5 * f[2], V = 0.5 * f[3];
    double load = rb_vec_dot(fe->Cv, va, nv);
    double link = rb_vec_dot(fe->Cv, vd, nv); /* angular momentum of the relative motion */
    if (d->has_u) {
        const double *u = q + d->ou, *ud = w + d->ou, *ua = a + d->ou;
        forms(fe->Mu, fe->Mu, fe->Ku, u, ud, f);
        m_a += f[0] + 2.0 * rb_vec_dot(fe->Ku2, u, nu);
        mdot += 2.0 * f[1] + 2.0 * rb_vec_dot(fe->Ku2, ud, nu);
        T2 += 0.5 * f[2];
        V += 0.5 * f[3];
        /* ua^T C_uv v, u'^T C_uv v, va^T C_vu u = u^T C_uv va, v'^T C_vu u = u^T C_uv v' */
        const double *p[4] = {ua, ud, u, u}, *r[4] = {v, v, va, vd};
        double c[4];
        rb_fe_cuv_forms(fe, p, r, 4, c);
        load += c[2] - c[0];
        link += c[3] - c[1];
    }
    load += (fe->Ih + m_a) * g + mdot * b;
    if (hub_load) *hub_load = load;
    if (momentum) *momentum = (fe->Ih + m_a) * b + link;
    if (energy) *energy = T2 + 0.5 * (fe->Ih + m_a) * b * b + b * link + V;
}
