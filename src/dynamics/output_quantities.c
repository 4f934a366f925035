/*
 * The quantities of an output row that need the beam's matrices: the hub load (the hub row of
 * the residual without the applied torque: the torque a prescribed motion needs), the
 * Hamiltonian and the angular momentum (equations.c, rb_dyn_residual and rb_dyn_energy, for
 * the formulas). Computed together, each matrix product they share once: 9 band and coupling
 * products instead of the 18 of the residual and the energy apart, one hub state instead of
 * three. Every sum is formed in the same order as there, so the results are the same numbers
 * (tests/test_output_quantities.c compares them bit for bit).
 */
#include "dynamics/dynamics.h"

void rb_dyn_output_quantities(const rb_dyn *d, const rb_hub_state *h, const double *q, const double *w,
                              const double *a, double *hub_load, double *energy, double *momentum,
                              rb_dyn_work *ws)
{
    const rb_fe *fe = d->fe;
    const int nu = d->nu, nv = d->nv;
    const double b = h->speed, g = h->accel;
    const double *v = q + d->ov, *vd = w + d->ov, *va = a + d->ov;
    double *t1 = ws->t1, *t2 = ws->t2;

    rb_band_matvec(d->D, v, t1); /* (Mv - Kg) v */
    double m_a = fe->Ib + rb_vec_dot(v, t1, nv);
    double mdot = 2.0 * rb_vec_dot(vd, t1, nv);
    double load = rb_vec_dot(fe->Cv, va, nv);
    rb_band_matvec(fe->Mv, vd, t1);
    double T2 = 0.5 * rb_vec_dot(vd, t1, nv);
    double link = rb_vec_dot(fe->Cv, vd, nv); /* angular momentum of the relative motion */
    rb_band_matvec(fe->Kv, v, t1);
    double V = 0.5 * rb_vec_dot(v, t1, nv);
    if (d->has_u) {
        const double *u = q + d->ou, *ud = w + d->ou, *ua = a + d->ou;
        rb_band_matvec(fe->Mu, u, t2);
        m_a += rb_vec_dot(u, t2, nu) + 2.0 * rb_vec_dot(fe->Ku2, u, nu);
        mdot += 2.0 * rb_vec_dot(ud, t2, nu) + 2.0 * rb_vec_dot(fe->Ku2, ud, nu);
        rb_band_matvec(fe->Mu, ud, t1);
        T2 += 0.5 * rb_vec_dot(ud, t1, nu);
        rb_band_matvec(fe->Ku, u, t1);
        V += 0.5 * rb_vec_dot(u, t1, nu);
        rb_fe_cuv_apply(fe, v, t1); /* C_uv v */
        load -= rb_vec_dot(ua, t1, nu);
        link -= rb_vec_dot(ud, t1, nu);
        rb_fe_cvu_apply(fe, u, t2); /* C_vu u */
        load += rb_vec_dot(va, t2, nv);
        rb_fe_cuv_apply(fe, vd, t2); /* + v'^T C_vu u written as u^T C_uv v' */
        link += rb_vec_dot(u, t2, nu);
    }
    load += (fe->Ih + m_a) * g + mdot * b;
    if (hub_load) *hub_load = load;
    if (momentum) *momentum = (fe->Ih + m_a) * b + link;
    if (energy) *energy = T2 + 0.5 * (fe->Ih + m_a) * b * b + b * link + V;
}
