/*
 * Analytic partial derivatives of the residual R(t, q, w, a) of equations.c, assembled as
 *   S = ca dR/dq + cb dR/dw + cm dR/da
 * into a bordered band matrix (beam DOFs node-interleaved in the band, the hub angle as border).
 * With b = alpha', g = alpha'', D = Mv - Kg:
 *
 *   dR/dq:  uu Ku - b^2 Mu      uv -g C_uv      vu g C_vu      vv Kv + b^2 (Kg - Mv)
 *           hub row: u 2g (Mu u + Ku2) + 2b Mu u' + C_uv v''   v 2g D v + 2b D v' - C_vu u''
 *   dR/dw:  uv -2b C_uv   vu 2b C_vu
 *           hub col: u -2 C_uv v' - 2b (Mu u + Ku2)   v 2 C_vu u' - 2b D v
 *           hub row: u 2b (Mu u + Ku2)   v 2b D v     corner m_a'
 *   dR/da:  uu Mu   vv Mv   hub col = hub row: u -C_uv v   v C_vu u + Cv   corner I_h + m_a
 * (the hub angle itself does not appear: its column of dR/dq is zero).
 */
#include <string.h>

#include "dynamics/dynamics.h"


/* S(beam block, q offset off) += c1*A + c2*B for symmetric bands A, B of the same shape */
static void add_sym(const rb_dyn *d, rb_bordered *S, int off, double c1, const rb_band *A, double c2,
                    const rb_band *B)
{
    const int n = A->n, kd = A->kd;
    for (int j = 0; j < n; j++) {
        const int i0 = j - kd > 0 ? j - kd : 0;
        for (int i = i0; i <= j; i++) {
            const size_t k = (size_t)(kd + i - j) + (size_t)j * (kd + 1);
            const double v = c1 * A->ab[k] + (B ? c2 * B->ab[k] : 0.0);
            if (v == 0.0) continue;
            const int bi = d->band_of[off + i], bj = d->band_of[off + j];
            rb_bordered_add(S, bi, bj, v);
            if (i != j) rb_bordered_add(S, bj, bi, v);
        }
    }
}

void rb_dyn_to_band(const rb_dyn *d, const double *x, double *xb)
{
    for (int i = 0; i < d->nb; i++) xb[d->band_of[i]] = x[i];
    if (d->has_hub) xb[d->nb] = x[d->oa];
}

void rb_dyn_from_band(const rb_dyn *d, const double *xb, double *x)
{
    for (int i = 0; i < d->nb; i++) x[i] = xb[d->band_of[i]];
    if (d->has_hub) x[d->oa] = xb[d->nb];
}

/* the band block: ca dR/dq + cb dR/dw + cm dR/da of the transverse, filter and axial rows,
   without the u-v coupling */
static void beam_blocks(const rb_dyn *d, double b, double ca, double cb, double cm, rb_bordered *S)
{
    const rb_fe *fe = d->fe;
    /* transverse block: ca (Kv + b^2 (Kg - Mv)) + cm Mv = ca Kv - ca b^2 D + cm Mv */
    add_sym(d, S, d->ov, ca, fe->Kv, -ca * b * b, d->D);
    add_sym(d, S, d->ov, cm, fe->Mv, 0.0, NULL);
    const double ra = fe->damping_mass, rk = fe->damping_stiffness;
    if (ra != 0.0 || rk != 0.0) add_sym(d, S, d->ov, cb * ra, fe->Mv, cb * rk, fe->Kv);
    if (d->has_eta) { /* M_a = G eta on theta(l_p); the filter row */
        const double wf = d->o.control.ppf_frequency, xf = d->o.control.ppf_damping;
        const int bt = d->band_of[d->itp], be = d->band_of[d->oe];
        rb_bordered_add(S, bt, be, -ca * d->G);
        rb_bordered_add(S, be, be, ca * wf * wf + cb * 2.0 * xf * wf + cm);
        rb_bordered_add(S, be, bt, -ca * wf * wf);
    }
    if (!d->has_u) return;
    add_sym(d, S, d->ou, ca, fe->Ku, cm - ca * b * b, fe->Mu);
    if (ra != 0.0 || rk != 0.0) add_sym(d, S, d->ou, cb * ra, fe->Mu, cb * rk, fe->Ku);
}

/* the u-v coupling of the band block: uv (-g ca - 2b cb) C_uv, vu (g ca + 2b cb) C_vu */
static void coupling_blocks(const rb_dyn *d, double b, double g, double ca, double cb, rb_bordered *S)
{
    const rb_fe *fe = d->fe;
    const double cuv = -g * ca - 2.0 * b * cb, cvu = g * ca + 2.0 * b * cb;
    for (int e = 0; e < fe->n; e++) {
        int dv[4], du[2];
        rb_fe_element_dofs(e, dv, du);
        for (int x = 0; x < 2; x++)
            for (int y = 0; y < 4; y++) {
                if (du[x] < 0 || dv[y] < 0) continue;
                const double c = rb_fe_cuv(fe, e)[4 * x + y];
                const int bu = d->band_of[d->ou + du[x]], bv = d->band_of[d->ov + dv[y]];
                rb_bordered_add(S, bu, bv, cuv * c);
                rb_bordered_add(S, bv, bu, cvu * c);
            }
    }
}

/* the transverse entries of the hub row and column; m_a and m_a' of the transverse field (and
   C_vu u'' of the hub row when there is u) */
static void border_transverse(const rb_dyn *d, double b, double g, const double *q, const double *w,
                              const double *a, double ca, double cb, double cm, rb_bordered *S, double *m_a,
                              double *mdot, rb_dyn_work *ws)
{
    const rb_fe *fe = d->fe;
    const int nv = d->nv;
    const double *v = q + d->ov, *vd = w + d->ov;
    double *Dv = ws->t1, *Dvd = ws->t2, *t3 = ws->t3, *t4 = ws->t4;
    rb_band_matvec(d->D, v, Dv);
    rb_band_matvec(d->D, vd, Dvd);
    *m_a = fe->Ib + rb_vec_dot(v, Dv, nv);
    *mdot = 2.0 * rb_vec_dot(vd, Dv, nv);
    /* C_vu u' and C_vu u (zero without the axial field) */
    if (d->has_u) {
        rb_fe_cvu_apply(fe, w + d->ou, t3);
        rb_fe_cvu_apply(fe, q + d->ou, t4);
    } else {
        memset(t3, 0, (size_t)nv * sizeof *t3);
        memset(t4, 0, (size_t)nv * sizeof *t4);
    }
    for (int i = 0; i < nv; i++) {
        const int bi = d->band_of[d->ov + i];
        const double mcol = t4[i] + fe->Cv[i];
        S->col[bi] += cb * (2.0 * t3[i] - 2.0 * b * Dv[i]) + cm * mcol;
        S->row[bi] += ca * (2.0 * g * Dv[i] + 2.0 * b * Dvd[i]) + cb * 2.0 * b * Dv[i] + cm * mcol;
    }
    if (!d->has_u) return;
    /* - C_vu u'' in the transverse part of the hub row */
    rb_fe_cvu_apply(fe, a + d->ou, t3);
    for (int i = 0; i < nv; i++) S->row[d->band_of[d->ov + i]] -= ca * t3[i];
}

/* the axial entries of the hub row and column; adds the axial parts of m_a and m_a' */
static void border_axial(const rb_dyn *d, double b, double g, const double *q, const double *w, const double *a,
                         double ca, double cb, double cm, rb_bordered *S, double *m_a, double *mdot,
                         rb_dyn_work *ws)
{
    const rb_fe *fe = d->fe;
    const int nu = d->nu;
    const double *u = q + d->ou, *ud = w + d->ou, *v = q + d->ov, *vd = w + d->ov, *va = a + d->ov;
    double *Mu_u = ws->t1, *Mu_ud = ws->t2;
    rb_band_matvec(fe->Mu, u, Mu_u);
    rb_band_matvec(fe->Mu, ud, Mu_ud);
    *m_a += rb_vec_dot(u, Mu_u, nu) + 2.0 * rb_vec_dot(fe->Ku2, u, nu);
    *mdot += 2.0 * rb_vec_dot(ud, Mu_u, nu) + 2.0 * rb_vec_dot(fe->Ku2, ud, nu);
    double *Cv_v = ws->t3, *Cv_vd = ws->t4;
    rb_fe_cuv_apply(fe, v, Cv_v);
    rb_fe_cuv_apply(fe, vd, Cv_vd);
    for (int i = 0; i < nu; i++) {
        const int bi = d->band_of[d->ou + i];
        const double p = Mu_u[i] + fe->Ku2[i];
        S->col[bi] += cb * (-2.0 * Cv_vd[i] - 2.0 * b * p) - cm * Cv_v[i];
        S->row[bi] += ca * (2.0 * g * p + 2.0 * b * Mu_ud[i]) + cb * 2.0 * b * p - cm * Cv_v[i];
    }
    rb_fe_cuv_apply(fe, va, Cv_v); /* C_uv v'' */
    for (int i = 0; i < nu; i++) S->row[d->band_of[d->ou + i]] += ca * Cv_v[i];
}

void rb_dyn_partials(const rb_dyn *d, double t, const double *q, const double *w, const double *a,
                     double ca, double cb, double cm, rb_bordered *S, rb_dyn_work *ws)
{
    rb_hub_state h;
    rb_dyn_hub(d, t, q, w, a, &h);
    const double b = h.speed, g = h.accel;
    rb_bordered_zero(S);
    beam_blocks(d, b, ca, cb, cm, S);
    if (d->has_u) coupling_blocks(d, b, g, ca, cb, S);
    if (!d->has_hub) return;
    double m_a = 0.0, mdot = 0.0;
    border_transverse(d, b, g, q, w, a, ca, cb, cm, S, &m_a, &mdot, ws);
    if (d->has_u) border_axial(d, b, g, q, w, a, ca, cb, cm, S, &m_a, &mdot, ws);
    S->corner += cb * mdot + cm * (d->fe->Ih + m_a);
    rb_dyn_mef_partials(d, t, q, w, a, ca, cb, cm, S);
}
