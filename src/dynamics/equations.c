/*
 * Residual of the equations of motion (NOTES.md errata applied), with b = alpha', g = alpha'':
 *
 *   R_u = Mu u'' - 2b C_uv v' + (Ku - b^2 Mu) u - g C_uv v - b^2 Ku2^T                   (Eq. 44)
 *   R_v = Mv v'' + 2b C_vu u' + (Kv + b^2 (Kg - Mv)) v + g (C_vu u + Cv^T)               (Eq. 45)
 *   R_a = (I_h + m_a) g + m_a' b - u''^T C_uv v + v''^T C_vu u + Cv v'' - tau            (Eq. 46)
 *   m_a  = I_b + u^T Mu u + 2 Ku2 u + v^T (Mv - Kg) v                                    (Eq. 42)
 *   m_a' = 2 u'^T Mu u + 2 Ku2 u' + 2 v'^T (Mv - Kg) v                                   (Eq. 43)
 *
 * Kg = K_v2 (full and simplified) or 0 (linear model). The simplified model has no u
 * (Eqs. 47-48). R_a is the time derivative of the angular momentum minus the torque.
 * Additions (control.c): Rayleigh damping (a M + b K) q' in R_u and R_v; the piezo moment
 * -M_a in the row of theta(l_p); the filter row R_eta = eta'' + 2 xi w eta' + w^2 (eta - theta(l_p));
 * tau from the profile, the ideal MEF law or the digital controller's held value.
 */
#include <string.h>

#include "dynamics/dynamics.h"

/* y1 = A1 x1, y2 = A2 x2, y3 = A3 x3 for symmetric bands of one order and width in one pass
   over the columns, each product summed in the order of rb_band_matvec (the same bits); the
   y must not overlap the x */
static void band_matvec3(const rb_band *A1, const double *x1, double *y1, const rb_band *A2, const double *x2,
                         double *y2, const rb_band *A3, const double *x3, double *y3)
{
    const int n = A1->n, kd = A1->kd;
    if (A2->n != n || A3->n != n || A2->kd != kd || A3->kd != kd) {
        rb_band_matvec(A1, x1, y1);
        rb_band_matvec(A2, x2, y2);
        rb_band_matvec(A3, x3, y3);
        return;
    }
    for (int j = 0; j < n; j++) {
        const size_t off = (size_t)j * (size_t)(kd + 1) + (size_t)kd - (size_t)j;
        const double *c1 = A1->ab + off, *c2 = A2->ab + off, *c3 = A3->ab + off;
        const int i0 = j - kd > 0 ? j - kd : 0;
        const double z1 = x1[j], z2 = x2[j], z3 = x3[j];
        double s1 = c1[j] * z1, s2 = c2[j] * z2, s3 = c3[j] * z3;
        for (int i = i0; i < j; i++) {
            y1[i] += c1[i] * z1;
            s1 += c1[i] * x1[i];
            y2[i] += c2[i] * z2;
            s2 += c2[i] * x2[i];
            y3[i] += c3[i] * z3;
            s3 += c3[i] * x3[i];
        }
        y1[j] = s1;
        y2[j] = s2;
        y3[j] = s3;
    }
}

void rb_dyn_residual(const rb_dyn *d, double t, const double *q, const double *w, const double *a,
                     const rb_dyn_held *u, double *r, double *hub_load, rb_dyn_work *ws)
{
    const rb_fe *fe = d->fe;
    const int nu = d->nu, nv = d->nv;
    rb_hub_state h;
    rb_dyn_hub(d, t, q, w, a, &h);
    const double b = h.speed, g = h.accel;
    const double *v = q + d->ov, *vd = w + d->ov, *va = a + d->ov;
    double *rv = r + d->ov;
    double *t1 = ws->t1, *t2 = ws->t2, *Dv = ws->t3;

    const double ra = d->fe->damping_mass, rk = d->fe->damping_stiffness;
    /* transverse: Mv v'', Kv v and (Mv - Kg) v */
    band_matvec3(fe->Mv, va, rv, fe->Kv, v, t1, d->D, v, Dv);
    for (int i = 0; i < nv; i++) rv[i] += t1[i] + g * fe->Cv[i];
    if (ra != 0.0 || rk != 0.0) {
        rb_band_matvec(fe->Mv, vd, t1);
        rb_band_matvec(fe->Kv, vd, t2);
        for (int i = 0; i < nv; i++) rv[i] += ra * t1[i] + rk * t2[i];
    }
    if (d->ppf) rv[d->itp - d->ov] -= rb_dyn_piezo_moment(d, q, u);
    if (d->has_eta) {
        const double wf = d->o.control.ppf_frequency, xf = d->o.control.ppf_damping;
        r[d->oe] = a[d->oe] + 2.0 * xf * wf * w[d->oe] + wf * wf * (q[d->oe] - q[d->itp]);
    }
    for (int i = 0; i < nv; i++) rv[i] -= b * b * Dv[i];
    double m_a = fe->Ib + rb_vec_dot(v, Dv, nv);
    double mdot = 2.0 * rb_vec_dot(vd, Dv, nv);
    double load = rb_vec_dot(fe->Cv, va, nv);

    if (d->has_u) {
        const double *u = q + d->ou, *ud = w + d->ou, *ua = a + d->ou;
        double *ru = r + d->ou;
        /* axial */
        band_matvec3(fe->Mu, ua, ru, fe->Ku, u, t1, fe->Mu, u, t2);
        for (int i = 0; i < nu; i++) ru[i] += t1[i] - b * b * t2[i] - b * b * fe->Ku2[i];
        m_a += rb_vec_dot(u, t2, nu) + 2.0 * rb_vec_dot(fe->Ku2, u, nu);
        if (ra != 0.0 || rk != 0.0) {
            double *t3 = ws->t3, *t4 = ws->t4;
            rb_band_matvec(fe->Mu, ud, t3);
            rb_band_matvec(fe->Ku, ud, t4);
            for (int i = 0; i < nu; i++) ru[i] += ra * t3[i] + rk * t4[i];
        }
        mdot += 2.0 * rb_vec_dot(ud, t2, nu) + 2.0 * rb_vec_dot(fe->Ku2, ud, nu);
        rb_fe_cuv_apply(fe, vd, t1); /* C_uv v' */
        for (int i = 0; i < nu; i++) ru[i] -= 2.0 * b * t1[i];
        rb_fe_cuv_apply(fe, v, t1); /* C_uv v */
        for (int i = 0; i < nu; i++) ru[i] -= g * t1[i];
        load -= rb_vec_dot(ua, t1, nu);
        /* coupling into the transverse rows */
        rb_fe_cvu_apply(fe, ud, t2); /* C_vu u' */
        for (int i = 0; i < nv; i++) rv[i] += 2.0 * b * t2[i];
        rb_fe_cvu_apply(fe, u, t2); /* C_vu u */
        for (int i = 0; i < nv; i++) rv[i] += g * t2[i];
        load += rb_vec_dot(va, t2, nv);
    }
    load += (fe->Ih + m_a) * g + mdot * b;
    if (d->has_hub) r[d->oa] = load - rb_dyn_hub_torque(d, t, q, w, a, u);
    if (hub_load) *hub_load = load;
}

void rb_dyn_energy(const rb_dyn *d, double t, const double *q, const double *w, double *energy,
                   double *momentum, rb_dyn_work *ws)
{
    const rb_fe *fe = d->fe;
    const int nu = d->nu, nv = d->nv;
    rb_hub_state h;
    rb_dyn_hub(d, t, q, w, NULL, &h);
    const double b = h.speed;
    const double *v = q + d->ov, *vd = w + d->ov;
    double *t1 = ws->t1;
    rb_band_matvec(d->D, v, t1);
    double m_a = fe->Ib + rb_vec_dot(v, t1, nv);
    rb_band_matvec(fe->Mv, vd, t1);
    double T2 = 0.5 * rb_vec_dot(vd, t1, nv);
    double link = rb_vec_dot(fe->Cv, vd, nv); /* angular momentum of the relative motion */
    rb_band_matvec(fe->Kv, v, t1);
    double V = 0.5 * rb_vec_dot(v, t1, nv);
    if (d->has_u) {
        const double *u = q + d->ou, *ud = w + d->ou;
        rb_band_matvec(fe->Mu, u, t1);
        m_a += rb_vec_dot(u, t1, nu) + 2.0 * rb_vec_dot(fe->Ku2, u, nu);
        rb_band_matvec(fe->Mu, ud, t1);
        T2 += 0.5 * rb_vec_dot(ud, t1, nu);
        rb_band_matvec(fe->Ku, u, t1);
        V += 0.5 * rb_vec_dot(u, t1, nu);
        rb_fe_cuv_apply(fe, v, t1);
        link -= rb_vec_dot(ud, t1, nu);
        /* + v'^T C_vu u written as u^T C_uv v' */
        double *t2 = ws->t2;
        rb_fe_cuv_apply(fe, vd, t2);
        link += rb_vec_dot(u, t2, nu);
    }
    const double H = (fe->Ih + m_a) * b + link;
    if (momentum) *momentum = H;
    if (energy) *energy = T2 + 0.5 * (fe->Ih + m_a) * b * b + b * link + V;
}
