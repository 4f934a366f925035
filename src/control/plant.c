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

/* A, B: the hub torque on the hub equation, the piezo moment on theta(l_p): R = ... - u, E = -e */
static rb_status plant_state_space(const rb_linear *l, int itp, rb_plant *pl, rb_error *err)
{
    const int N = l->N;
    double *E = calloc((size_t)N * 2, sizeof *E); /* the inputs' place in the residual */
    if (!E) return rb_error_set(err, RB_ERR_NOMEM, "out of memory (plant, %d states)", pl->nx);
    E[(size_t)l->d->oa * 2 + 0] = -1.0;
    E[(size_t)itp * 2 + 1] = -1.0;
    const int info = rb_linear_state_space(l, E, 2, pl->A, pl->B);
    free(E);
    if (info == RB_LINEAR_NOMEM)
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory (plant mass matrix of order %d)", N);
    if (info != 0) return rb_error_set(err, RB_ERR_LAPACK, "plant mass matrix singular");
    return RB_OK;
}

/* output 3, the root torque, affine in (q, w, a) about the steady state: the coefficients of q
   and w into C's row, those of a into ca */
static void root_torque_row(const rb_linear *l, double *q, double *w, double *a, double *C, double *ca)
{
    const rb_dyn *d = l->d;
    const int N = l->N;
    memcpy(q, l->q0, (size_t)N * sizeof *q);
    memcpy(w, l->w0, (size_t)N * sizeof *w);
    double S0, M0;
    rb_dyn_root_forces(d, 0.0, q, w, a, NULL, &S0, &M0);
    const double base = S0 * l->fe->R - M0;
    for (int kind = 0; kind < 3; kind++)
        for (int j = 0; j < N; j++) {
            double *z = kind == 0 ? q : kind == 1 ? w : a;
            const double keep = z[j];
            z[j] = keep + 1.0;
            rb_dyn_root_forces(d, 0.0, q, w, a, NULL, &S0, &M0);
            z[j] = keep;
            const double c = S0 * l->fe->R - M0 - base;
            if (kind < 2) C[kind * N + j] += c;
            else ca[j] = c;
        }
}

/* C, D: v(L), theta(l_p) and the root torque with a = w' = (rows N.. of) A x + B u substituted */
static rb_status plant_outputs(const rb_linear *l, int itp, rb_plant *pl, rb_error *err)
{
    const rb_dyn *d = l->d;
    const int N = l->N, nx = pl->nx;
    double *ca = calloc((size_t)N, sizeof *ca), *q = calloc((size_t)N, sizeof *q);
    double *w = calloc((size_t)N, sizeof *w), *a = calloc((size_t)N, sizeof *a);
    rb_status st = RB_OK;
    if (!ca || !q || !w || !a) {
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (plant, %d states)", nx);
        goto done;
    }
    pl->C[0 * nx + d->ov + d->nv - 2] = 1.0;
    pl->C[1 * nx + itp] = 1.0;
    root_torque_row(l, q, w, a, pl->C + 2 * nx, ca);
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
done:
    free(ca);
    free(q);
    free(w);
    free(a);
    return st;
}

/* an empty plant of nx states, 2 inputs, 3 outputs (NULL: out of memory) */
static rb_plant *plant_alloc(int nx)
{
    rb_plant *pl = calloc(1, sizeof *pl);
    if (!pl) return NULL;
    pl->nx = nx;
    pl->nu = 2;
    pl->ny = 3;
    pl->A = calloc((size_t)nx * nx, sizeof *pl->A);
    pl->B = calloc((size_t)nx * 2, sizeof *pl->B);
    pl->C = calloc((size_t)3 * nx, sizeof *pl->C);
    pl->D = calloc((size_t)3 * 2, sizeof *pl->D);
    pl->names = calloc((size_t)nx, sizeof *pl->names);
    if (!pl->A || !pl->B || !pl->C || !pl->D || !pl->names) {
        rb_plant_destroy(pl);
        return NULL;
    }
    return pl;
}

rb_status rb_plant_create(const rb_params *p, const rb_analysis_options *ao, rb_plant **out, rb_error *err)
{
    if (!out || !p || !ao) return rb_error_set(err, RB_ERR_INVALID, "rb_plant_create: NULL argument");
    *out = NULL;
    rb_sim_options po;
    rb_status st = rb_analysis_sim_options(ao, &po, err);
    if (st != RB_OK) return st;
    const rb_sim_options *o = &po;
    po.profile = RB_MOTION_TORQUE; /* the hub is free; its torque is an input */
    po.control.ppf_enabled = 0;
    po.control.mef_enabled = 0;
    const double lp = o->control.ppf_patch_length;
    rb_params pp;
    st = rb_fe_patch_params(p, lp, &pp, err);
    if (st != RB_OK) return st;
    rb_linear *l = NULL;
    st = rb_linear_create(&pp, &po, &l, err);
    if (st != RB_OK) return st;
    const int patch = rb_fe_node_at(l->fe, lp), itp = l->d->ov + 2 * (patch - 1) + 1;
    rb_plant *pl = plant_alloc(2 * l->N);
    if (!pl) st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (plant, %d states)", 2 * l->N);
    if (st == RB_OK) st = plant_state_space(l, itp, pl, err);
    if (st == RB_OK) st = plant_outputs(l, itp, pl, err);
    if (st == RB_OK) name_states(l->d, pl->names);
    rb_linear_destroy(l);
    if (st != RB_OK) {
        rb_plant_destroy(pl);
        return st;
    }
    *out = pl;
    return RB_OK;
}
