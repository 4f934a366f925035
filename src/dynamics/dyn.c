/* Set-up of a time-domain model: DOF layout, band ordering, model variant (full/simplified/linear). */
#include <stdlib.h>

#include "core/error.h"
#include "dynamics/dynamics.h"

void rb_dyn_destroy(rb_dyn *d)
{
    if (!d) return;
    free(d->band_of);
    if (d->Kg != d->fe->Kv2) rb_band_destroy(d->Kg);
    rb_band_destroy(d->D);
    free(d->w1);
    free(d->w2);
    free(d->w3);
    free(d->w4);
    free(d);
}

rb_status rb_dyn_create(const rb_fe *fe, const rb_sim_options *o, rb_dyn **out, rb_error *err)
{
    *out = NULL;
    rb_dyn *d = calloc(1, sizeof *d);
    if (!d) return rb_error_set(err, RB_ERR_NOMEM, "out of memory");
    d->fe = fe;
    d->o = *o;
    d->has_u = o->model == RB_MODEL_FULL;
    d->has_hub = o->profile == RB_MOTION_TORQUE;
    d->nu = d->has_u ? fe->nu : 0;
    d->nv = fe->nv;
    d->ou = 0;
    d->ov = d->nu;
    d->oa = d->nu + d->nv;
    d->nb = d->nu + d->nv;
    d->N = d->nb + d->has_hub;
    d->kd = d->has_u ? 5 : 3;
    d->band_of = malloc((size_t)d->nb * sizeof *d->band_of);
    const int nw = (fe->nv > fe->nu ? fe->nv : fe->nu) + 1;
    d->w1 = malloc((size_t)nw * sizeof(double));
    d->w2 = malloc((size_t)nw * sizeof(double));
    d->w3 = malloc((size_t)nw * sizeof(double));
    d->w4 = malloc((size_t)nw * sizeof(double));
    d->Kg = o->model == RB_MODEL_LINEAR ? rb_band_create(fe->nv, fe->Kv2->kd) : fe->Kv2;
    d->D = rb_band_create(fe->nv, fe->Mv->kd);
    if (!d->band_of || !d->w1 || !d->w2 || !d->w3 || !d->w4 || !d->Kg || !d->D) {
        rb_dyn_destroy(d);
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory (time-domain model, %d DOFs)", fe->nv + fe->nu);
    }
    rb_band_combine(d->D, 1.0, fe->Mv, -1.0, d->Kg);
    /* node-interleaved band order: node k (0-based) holds [u_k,] v_k, theta_k */
    const int per = d->has_u ? 3 : 2;
    for (int k = 0; k < fe->n; k++) {
        if (d->has_u) d->band_of[d->ou + k] = per * k;
        d->band_of[d->ov + 2 * k] = per * k + per - 2;
        d->band_of[d->ov + 2 * k + 1] = per * k + per - 1;
    }
    *out = d;
    return RB_OK;
}
