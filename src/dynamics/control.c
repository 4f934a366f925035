/*
 * The two control laws of the paper inside the equations of motion.
 *
 * PPF (Eqs. 49-50), one collocated piezo pair on 0 <= x <= l_p: the sensor reads
 * S v = theta(l_p) - theta(0) = theta(l_p); the actuator applies +M_a at l_p and -M_a at the
 * root, M_a = G eta, with the filter eta'' + 2 xi_f w_f eta' + w_f^2 eta = w_f^2 S v.
 * G = g / (S K0^-1 S^T) with K0 the clamped stiffness at rest, so g < 1 keeps K0 - G S^T S
 * positive definite (Goh & Caughey).
 *
 * MEF (Eq. 51): tau = -g1 (alpha - alpha_ref) - g2 (alpha' - alpha_ref') - g3 [(S0 R - M0) - I_b alpha''],
 * with S0, M0 the root reactions (root_forces.c). In the ideal controller tau depends on the
 * accelerations (an algebraic loop), so it is part of the implicit residual and of its
 * Jacobian; the digital controller holds a sampled value instead.
 */
#include <lapacke.h>
#include <stdlib.h>

#include "core/error.h"
#include "dynamics/dynamics.h"

double rb_dyn_piezo_moment(const rb_dyn *d, const double *q, const rb_dyn_held *u)
{
    if (!d->ppf) return 0.0;
    if (d->has_eta) return d->G * q[d->oe];
    return u ? u->moment : 0.0;
}

double rb_dyn_mef_law(const rb_dyn *d, double t, const double *q, const double *w, const double *a,
                      const rb_dyn_held *u)
{
    const rb_control_options *c = &d->o.control;
    rb_hub_state ref, h;
    rb_motion_prescribed(&d->o, t, &ref);
    rb_dyn_hub(d, t, q, w, a, &h);
    double S0, M0;
    rb_dyn_root_forces(d, t, q, w, a, u, &S0, &M0);
    return -c->mef_g1 * (h.angle - ref.angle) - c->mef_g2 * (h.speed - ref.speed) -
           c->mef_g3 * ((S0 * d->fe->R - M0) - d->fe->Ib * h.accel);
}

double rb_dyn_hub_torque(const rb_dyn *d, double t, const double *q, const double *w, const double *a,
                         const rb_dyn_held *u)
{
    if (!d->mef) return rb_motion_torque(&d->o, t);
    if (d->sampled) return u ? u->tau : 0.0;
    return rb_dyn_mef_law(d, t, q, w, a, u);
}

void rb_dyn_mef_partials(const rb_dyn *d, double t, const double *q, const double *w, const double *a,
                         double ca, double cb, double cm, rb_bordered *S)
{
    if (!d->mef || d->sampled) return;
    const rb_control_options *c = &d->o.control;
    const rb_fe *fe = d->fe;
    rb_hub_state h;
    rb_dyn_hub(d, t, q, w, a, &h);
    const double b = h.speed, g = h.accel, g3 = c->mef_g3;
    const double ra = fe->damping_mass, rk = fe->damping_stiffness;
    const double wgt[2] = {fe->R, 1.0}; /* S0 R - M0 = R r_v0 + r_theta0 */
    const double *v = q + d->ov;
    double dbeta = 0.0, dgamma = -fe->Ib;
    for (int i = 0; i < 2; i++) {
        dgamma += wgt[i] * d->cv0[i];
        for (int j = 2; j < 4; j++) /* spin softening: k_v1, without the rotary inertia of m_v */
            dbeta += wgt[i] * 2.0 * b * (d->kg0[4 * i + j] - d->m10[4 * i + j]) * v[j - 2];
    }
    for (int j = 2; j < 4; j++) {
        double dq = 0.0, dw = 0.0, da = 0.0;
        for (int i = 0; i < 2; i++) {
            const double m = d->m0[4 * i + j], k = d->k0[4 * i + j], kg = d->kg0[4 * i + j];
            dq += wgt[i] * (k + b * b * (kg - d->m10[4 * i + j]));
            dw += wgt[i] * (ra * m + rk * k);
            da += wgt[i] * m;
        }
        S->row[d->band_of[d->ov + j - 2]] += g3 * (ca * dq + cb * dw + cm * da);
    }
    if (d->has_u) {
        const double *cuv = rb_fe_cuv(fe, 0);
        const double u1 = q[d->ou], ud1 = w[d->ou];
        double cu = 0.0;
        for (int i = 0; i < 2; i++) cu += wgt[i] * cuv[4 * 1 + i];
        S->row[d->band_of[d->ou]] += g3 * (ca * cu * g + cb * cu * 2.0 * b);
        dbeta += cu * 2.0 * ud1;
        dgamma += cu * u1;
    }
    if (d->has_eta) S->row[d->band_of[d->oe]] += g3 * ca * d->G;
    S->corner += ca * c->mef_g1 + cb * (c->mef_g2 + g3 * dbeta) + cm * g3 * dgamma;
}

rb_status rb_dyn_ppf_compliance(const rb_fe *fe, int itheta, double *c, rb_error *err)
{
    rb_band *K = rb_band_clone(fe->Kv);
    double *x = calloc((size_t)fe->nv, sizeof *x);
    if (!K || !x) {
        rb_band_destroy(K);
        free(x);
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory");
    }
    x[itheta] = 1.0;
    lapack_int info = LAPACKE_dpbsv(LAPACK_COL_MAJOR, 'U', K->n, K->kd, 1, K->ab, K->kd + 1, x, K->n);
    *c = x[itheta];
    rb_band_destroy(K);
    free(x);
    if (info != 0 || !(*c > 0.0)) return rb_error_set(err, RB_ERR_LAPACK, "clamped stiffness not positive definite");
    return RB_OK;
}
