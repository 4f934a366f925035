/*
 * Initial state ([initial] tip_deflection): the beam starts from the static shape of the
 * cantilever at the initial hub speed W0 under a tip force, scaled to the requested tip
 * deflection, at rest relative to the hub:
 *   (Kv + W0^2 (Kg - Mv)) v0 = P e_tip,   v0 scaled so that v0(L) = tip_deflection,
 *   full model: the steady stretch (Ku - W0^2 Mu) u0 = W0^2 Ku2^T,
 *   w0 = 0 except the hub speed (free hub: W0 = motion.speed).
 * The accelerations follow from M(q0) a0 = -R(0, q0, w0, 0), so IDA starts consistent.
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "dynamics/dynamics.h"

static rb_status spd_solve(const rb_band *A, double *x, const char *what, double W, rb_error *err)
{
    rb_band *C = rb_band_clone(A);
    if (!C) return rb_error_set(err, RB_ERR_NOMEM, "out of memory");
    lapack_int info = LAPACKE_dpbsv(LAPACK_COL_MAJOR, 'U', C->n, C->kd, 1, C->ab, C->kd + 1, x, C->n);
    rb_band_destroy(C);
    if (info != 0)
        return rb_error_set(err, RB_ERR_RANGE,
                            "%s: the stiffness at the initial speed %g rad/s is not positive definite "
                            "(the model is unstable there)",
                            what, W);
    return RB_OK;
}

rb_status rb_dyn_initial_state(const rb_dyn *d, double *q, double *w, double *a, rb_error *err)
{
    const rb_fe *fe = d->fe;
    const int N = d->N, nv = d->nv, nu = d->nu;
    memset(q, 0, (size_t)N * sizeof *q);
    memset(w, 0, (size_t)N * sizeof *w);
    memset(a, 0, (size_t)N * sizeof *a);
    rb_hub_state h;
    if (d->has_hub) {
        h.speed = d->o.speed;
        w[d->oa] = d->o.speed;
    } else {
        rb_motion_prescribed(&d->o, 0.0, &h);
    }
    const double W = h.speed;
    rb_status st = RB_OK;
    if (d->o.tip_deflection != 0.0) {
        rb_band *K = rb_band_create(nv, fe->Kv->kd);
        if (!K) return rb_error_set(err, RB_ERR_NOMEM, "out of memory");
        rb_band_combine(K, 1.0, fe->Kv, -W * W, d->D);
        double *v = q + d->ov;
        v[nv - 2] = 1.0; /* unit tip force */
        st = spd_solve(K, v, "initial tip deflection", W, err);
        rb_band_destroy(K);
        if (st != RB_OK) return st;
        const double s = d->o.tip_deflection / v[nv - 2];
        for (int i = 0; i < nv; i++) v[i] *= s;
    }
    if (d->has_u && W != 0.0) {
        rb_band *K = rb_band_create(nu, fe->Ku->kd);
        if (!K) return rb_error_set(err, RB_ERR_NOMEM, "out of memory");
        rb_band_combine(K, 1.0, fe->Ku, -W * W, fe->Mu);
        double *u = q + d->ou;
        for (int i = 0; i < nu; i++) u[i] = W * W * fe->Ku2[i];
        st = spd_solve(K, u, "steady axial stretch", W, err);
        rb_band_destroy(K);
        if (st != RB_OK) return st;
    }
    /* consistent accelerations: M(q0) a0 = -R(0, q0, w0, 0) */
    rb_bordered *M = rb_bordered_create(d->nb, d->kd, d->has_hub);
    double *r = malloc((size_t)N * sizeof *r), *rb = malloc((size_t)N * sizeof *rb);
    rb_dyn_work *ws = rb_dyn_work_create(d);
    if (!M || !r || !rb || !ws) {
        rb_bordered_destroy(M);
        free(r);
        free(rb);
        rb_dyn_work_destroy(ws);
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory");
    }
    rb_dyn_residual(d, 0.0, q, w, a, NULL, r, NULL, ws); /* nothing held yet */
    rb_dyn_partials(d, 0.0, q, w, a, 0.0, 0.0, 1.0, M, ws);
    for (int i = 0; i < N; i++) r[i] = -r[i];
    rb_dyn_to_band(d, r, rb);
    if (rb_bordered_factor(M) != 0 || rb_bordered_solve(M, rb) != 0)
        st = rb_error_set(err, RB_ERR_LAPACK, "mass matrix singular at the initial state");
    else
        rb_dyn_from_band(d, rb, a);
    rb_bordered_destroy(M);
    free(r);
    free(rb);
    rb_dyn_work_destroy(ws);
    return st;
}
