/* Set-up of a time-domain model: DOF layout, band ordering, model variant, controllers. */
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "dynamics/dynamics.h"

void rb_dyn_destroy(rb_dyn *d)
{
    if (!d) return;
    free(d->band_of);
    if (d->Kg != d->fe->Kv2) rb_band_destroy(d->Kg);
    rb_band_destroy(d->D);
    free(d);
}

rb_dyn_work *rb_dyn_work_create(const rb_dyn *d)
{
    rb_dyn_work *ws = calloc(1, sizeof *ws);
    if (!ws) return NULL;
    const size_t nw = (size_t)(d->fe->nv > d->fe->nu ? d->fe->nv : d->fe->nu) + 1;
    ws->t1 = malloc(nw * sizeof(double));
    ws->t2 = malloc(nw * sizeof(double));
    ws->t3 = malloc(nw * sizeof(double));
    ws->t4 = malloc(nw * sizeof(double));
    if (!ws->t1 || !ws->t2 || !ws->t3 || !ws->t4) {
        rb_dyn_work_destroy(ws);
        return NULL;
    }
    return ws;
}

void rb_dyn_work_destroy(rb_dyn_work *ws)
{
    if (!ws) return;
    free(ws->t1);
    free(ws->t2);
    free(ws->t3);
    free(ws->t4);
    free(ws);
}

rb_status rb_dyn_create(const rb_fe *fe, const rb_sim_options *o, rb_dyn **out, rb_error *err)
{
    *out = NULL;
    const rb_control_options *c = &o->control;
    if (c->mef_enabled && o->profile == RB_MOTION_TORQUE)
        return rb_error_set(err, RB_ERR_UNSUPPORTED,
                            "MEF drives the hub itself: motion.profile must be constant or spinup (the "
                            "reference motion), not torque");
    rb_dyn *d = calloc(1, sizeof *d);
    if (!d) return rb_error_set(err, RB_ERR_NOMEM, "out of memory");
    d->fe = fe;
    d->o = *o;
    d->ppf = c->ppf_enabled != 0;
    d->mef = c->mef_enabled != 0;
    d->sampled = c->sample_time > 0.0 && (d->ppf || d->mef);
    d->has_u = o->model == RB_MODEL_FULL;
    d->has_hub = o->profile == RB_MOTION_TORQUE || d->mef;
    d->has_eta = d->ppf && !d->sampled;
    d->nu = d->has_u ? fe->nu : 0;
    d->nv = fe->nv;
    d->ou = 0;
    d->ov = d->nu;
    d->oe = d->nu + d->nv;
    d->nb = d->nu + d->nv + d->has_eta;
    d->oa = d->nb;
    d->N = d->nb + d->has_hub;
    const int per = d->has_u ? 3 : 2;
    d->kd = d->has_eta ? 2 * per : 2 * per - 1;
    d->band_of = malloc((size_t)d->nb * sizeof *d->band_of);
    d->Kg = o->model == RB_MODEL_LINEAR ? rb_band_create(fe->nv, fe->Kv2->kd) : fe->Kv2;
    d->D = rb_band_create(fe->nv, fe->Mv->kd);
    if (!d->band_of || !d->Kg || !d->D) {
        rb_dyn_destroy(d);
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory (time-domain model, %d DOFs)", fe->nv + fe->nu);
    }
    rb_band_combine(d->D, 1.0, fe->Kv1, -1.0, d->Kg); /* K_v1 - Kg (K_v1 = Mv without rotary inertia) */

    int patch = 0;
    if (d->ppf) {
        patch = rb_fe_node_at(fe, c->ppf_patch_length);
        if (patch < 1) {
            rb_dyn_destroy(d);
            return rb_error_set(err, RB_ERR_INVALID,
                                "ppf.patch_length = %g m is not a node of the mesh (build it with "
                                "rb_params.mesh_node = the patch length)",
                                c->ppf_patch_length);
        }
        d->itp = d->ov + 2 * (patch - 1) + 1;
        double comp = 0.0;
        rb_status st = rb_dyn_ppf_compliance(fe, 2 * (patch - 1) + 1, &comp, err);
        if (st != RB_OK) {
            rb_dyn_destroy(d);
            return st;
        }
        d->G = c->ppf_gain / comp;
    }
    /* node-interleaved band order: node k holds [u_k,] v_k, theta_k; eta follows the patch node */
    int next = 0;
    for (int k = 1; k <= fe->n; k++) {
        if (d->has_u) d->band_of[d->ou + k - 1] = next++;
        d->band_of[d->ov + 2 * (k - 1)] = next++;
        d->band_of[d->ov + 2 * (k - 1) + 1] = next++;
        if (d->has_eta && k == patch) d->band_of[d->oe] = next++;
    }
    /* the root element's matrices, for the reactions */
    memcpy(d->m0, fe->root_mv, sizeof d->m0);
    memcpy(d->m10, fe->root_kv1, sizeof d->m10);
    memcpy(d->k0, fe->root_kv, sizeof d->k0);
    if (o->model != RB_MODEL_LINEAR) memcpy(d->kg0, fe->root_kv2, sizeof d->kg0);
    memcpy(d->cv0, fe->root_cv, sizeof d->cv0);
    *out = d;
    return RB_OK;
}
