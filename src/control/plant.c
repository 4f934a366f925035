/*
 * The open-loop plant as a state-space model for external design tools: hub free, no
 * controllers, linearised about the steady spin. With x = [q; w]:
 *   x' = [0 I; -M^{-1}A -M^{-1}B] x + [0; M^{-1}E] u,   E = [e_alpha, e_theta(l_p)],
 *   y = (v(L), theta(l_p), S0 R - M0),
 * where the root torque S0 R - M0 = R r_v0 + r_theta0 of the reactions is affine in (q, w, a)
 * and in the piezo moment (+1 on r_theta0), and a = M^{-1}(E u - A q - B w) is substituted.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "control/linear.h"
#include "control/plant_internal.h"
#include "core/error.h"

static const char *const input_names[2] = {"hub_torque", "piezo_moment"};
static const char *const output_names[3] = {"tip_deflection", "piezo_sensor", "root_torque"};

const char *rb_plant_input_name(int i) { return i >= 0 && i < 2 ? input_names[i] : NULL; }
const char *rb_plant_output_name(int i) { return i >= 0 && i < 3 ? output_names[i] : NULL; }

void rb_plant_destroy(rb_plant *pl)
{
    if (!pl) return;
    free(pl->A);
    free(pl->B);
    free(pl->C);
    free(pl->D);
    free(pl->names);
    free(pl);
}

void rb_plant_size(const rb_plant *pl, int *nx, int *nu, int *ny)
{
    if (!pl) {
        if (nx) *nx = 0;
        if (nu) *nu = 0;
        if (ny) *ny = 0;
        return;
    }
    if (nx) *nx = pl->nx;
    if (nu) *nu = pl->nu;
    if (ny) *ny = pl->ny;
}

const double *rb_plant_matrix(const rb_plant *pl, char which)
{
    if (!pl) return NULL;
    switch (which) {
    case 'A': return pl->A;
    case 'B': return pl->B;
    case 'C': return pl->C;
    case 'D': return pl->D;
    }
    return NULL;
}

const char *rb_plant_state_name(const rb_plant *pl, int i) { return pl && i >= 0 && i < pl->nx ? pl->names[i] : NULL; }

static void name_states(const rb_dyn *d, char (*names)[24])
{
    const int N = d->N;
    for (int i = 0; i < N; i++) {
        char s[24];
        if (d->has_u && i < d->ov) snprintf(s, 24, "u_%d", i - d->ou + 1);
        else if (i < d->ov + d->nv) {
            const int k = (i - d->ov) / 2 + 1;
            snprintf(s, 24, (i - d->ov) % 2 ? "theta_%d" : "v_%d", k);
        } else if (d->has_hub && i == d->oa) snprintf(s, 24, "alpha");
        else snprintf(s, 24, "eta");
        memcpy(names[i], s, sizeof s);
        snprintf(names[N + i], 24, "d%.18s/dt", s);
    }
}

rb_status rb_plant_create(const rb_params *p, const rb_sim_options *o, rb_plant **out, rb_error *err)
{
    if (!out || !p || !o) return rb_error_set(err, RB_ERR_INVALID, "rb_plant_create: NULL argument");
    *out = NULL;
    rb_sim_options po = *o;
    po.profile = RB_MOTION_TORQUE; /* the hub is free; its torque is an input */
    po.control.ppf_enabled = 0;
    po.control.mef_enabled = 0;
    const double lp = o->control.ppf_patch_length;
    rb_params pp;
    rb_status st = rb_fe_patch_params(p, lp, &pp, err);
    if (st != RB_OK) return st;
    rb_linear *l = NULL;
    st = rb_linear_create(&pp, &po, &l, err);
    if (st != RB_OK) return st;
    const rb_dyn *d = l->d;
    const int N = l->N, nx = 2 * N;
    const int patch = rb_fe_node_at(l->fe, lp), itp = d->ov + 2 * (patch - 1) + 1;
    rb_plant *pl = calloc(1, sizeof *pl);
    double *E = calloc((size_t)N * 2, sizeof *E); /* the inputs' place in the residual */
    double *cq = calloc((size_t)3 * N, sizeof *cq), *q = calloc((size_t)N, sizeof *q);
    double *w = calloc((size_t)N, sizeof *w), *a = calloc((size_t)N, sizeof *a);
    if (!pl || !E || !cq || !q || !w || !a) {
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (plant, %d states)", nx);
        goto done;
    }
    pl->nx = nx;
    pl->nu = 2;
    pl->ny = 3;
    pl->A = calloc((size_t)nx * nx, sizeof *pl->A);
    pl->B = calloc((size_t)nx * 2, sizeof *pl->B);
    pl->C = calloc((size_t)3 * nx, sizeof *pl->C);
    pl->D = calloc((size_t)3 * 2, sizeof *pl->D);
    pl->names = calloc((size_t)nx, sizeof *pl->names);
    if (!pl->A || !pl->B || !pl->C || !pl->D || !pl->names) {
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (plant, %d states)", nx);
        goto done;
    }
    /* hub torque on the hub equation, piezo moment on theta(l_p): R = ... - u, so E = -e */
    E[(size_t)d->oa * 2 + 0] = -1.0;
    E[(size_t)itp * 2 + 1] = -1.0;
    const int info = rb_linear_state_space(l, E, 2, pl->A, pl->B);
    if (info == RB_LINEAR_NOMEM) {
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (plant mass matrix of order %d)", N);
        goto done;
    }
    if (info != 0) {
        st = rb_error_set(err, RB_ERR_LAPACK, "plant mass matrix singular");
        goto done;
    }
    /* outputs 1 and 2 */
    pl->C[0 * nx + d->ov + d->nv - 2] = 1.0;
    pl->C[1 * nx + itp] = 1.0;
    /* output 3: root torque, affine in (q, w, a) about the steady state */
    memcpy(q, l->q0, (size_t)N * sizeof *q);
    memcpy(w, l->w0, (size_t)N * sizeof *w);
    double S0, M0;
    rb_dyn_root_forces(d, 0.0, q, w, a, NULL, &S0, &M0);
    const double base = S0 * l->fe->R - M0;
    double *ca = cq; /* coefficients of a */
    for (int kind = 0; kind < 3; kind++)
        for (int j = 0; j < N; j++) {
            double *z = kind == 0 ? q : kind == 1 ? w : a;
            const double keep = z[j];
            z[j] = keep + 1.0;
            rb_dyn_root_forces(d, 0.0, q, w, a, NULL, &S0, &M0);
            z[j] = keep;
            const double c = S0 * l->fe->R - M0 - base;
            if (kind < 2) pl->C[2 * nx + kind * N + j] += c;
            else ca[j] = c;
        }
    /* substitute a = w' = (rows N.. of) A x + B u */
    for (int j = 0; j < nx; j++) {
        double s = 0.0;
        for (int i = 0; i < N; i++) s += ca[i] * pl->A[(size_t)(N + i) * nx + j];
        pl->C[2 * nx + j] += s;
    }
    for (int k = 0; k < 2; k++) {
        double s = 0.0;
        for (int i = 0; i < N; i++) s += ca[i] * pl->B[(size_t)(N + i) * 2 + k];
        pl->D[2 * 2 + k] = s;
    }
    pl->D[2 * 2 + 1] += 1.0; /* the piezo moment's root end enters r_theta0 directly */
    name_states(d, pl->names);
done:
    free(E);
    free(cq);
    free(q);
    free(w);
    free(a);
    rb_linear_destroy(l);
    if (st != RB_OK) {
        rb_plant_destroy(pl);
        return st;
    }
    *out = pl;
    return RB_OK;
}
