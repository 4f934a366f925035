/* Dense linearisation about the steady spin, from the analytic partials of src/dynamics. */
#include "control/linear.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "fe/roundoff.h"
#include "model/scales.h"

void rb_linear_destroy(rb_linear *l)
{
    if (!l) return;
    rb_dyn_destroy(l->d);
    rb_fe_destroy(l->fe);
    free(l->q0);
    free(l->w0);
    free(l->a0);
    free(l->A);
    free(l->B);
    free(l->M);
    free(l);
}

/* dense[qi][qj] of a bordered matrix assembled in band order */
static void to_dense(const rb_dyn *d, const rb_bordered *S, double *out, double *e, double *eb, double *y,
                     double *yb)
{
    const int N = d->N;
    for (int j = 0; j < N; j++) {
        memset(e, 0, (size_t)N * sizeof *e);
        e[j] = 1.0;
        rb_dyn_to_band(d, e, eb);
        rb_bordered_matvec(S, eb, yb);
        rb_dyn_from_band(d, yb, y);
        for (int i = 0; i < N; i++) out[(size_t)i * N + j] = y[i];
    }
}

rb_status rb_linear_create(const rb_params *p, const rb_sim_options *o, rb_linear **out, rb_error *err)
{
    return rb_linear_create_ex(p, o, 0, out, err);
}

rb_status rb_linear_create_ex(const rb_params *p, const rb_sim_options *o, int sampled, rb_linear **out,
                              rb_error *err)
{
    *out = NULL;
    rb_linear *l = calloc(1, sizeof *l);
    if (!l) return rb_error_set(err, RB_ERR_NOMEM, "out of memory");
    l->p = *p;
    l->o = *o;
    l->o.profile = o->profile == RB_MOTION_TORQUE ? RB_MOTION_TORQUE : RB_MOTION_CONSTANT;
    l->o.torque_t = NULL;
    l->o.torque = 0.0;
    l->o.tip_deflection = 0.0;
    if (!sampled) {
        l->o.control.sample_time = 0.0;
        l->o.control.delay = 0.0;
    }
    rb_status st = rb_sim_options_check(&l->o, err);
    if (st == RB_OK) st = rb_params_check(p, err);
    if (st == RB_OK) st = rb_scales_check_damping(p, err);
    if (st == RB_OK && o->control.ppf_enabled) st = rb_fe_patch_params(p, o->control.ppf_patch_length, &l->p, err);
    if (st == RB_OK) st = rb_fe_create(&l->p, &l->fe, err);
    if (st == RB_OK) st = rb_fe_roundoff_check(&l->p, l->fe, RB_ROUNDOFF_TOL_ASSEMBLED, "the linearised closed loop",
                                                  "the limit for analyses with the assembled matrices", err);
    if (st == RB_OK) st = rb_dyn_create(l->fe, &l->o, &l->d, err);
    if (st != RB_OK) {
        rb_linear_destroy(l);
        return st;
    }
    const int N = l->d->N;
    l->N = N;
    l->q0 = malloc((size_t)N * sizeof(double));
    l->w0 = malloc((size_t)N * sizeof(double));
    l->a0 = malloc((size_t)N * sizeof(double));
    l->A = malloc((size_t)N * N * sizeof(double));
    l->B = malloc((size_t)N * N * sizeof(double));
    l->M = malloc((size_t)N * N * sizeof(double));
    double *e = malloc((size_t)N * sizeof *e), *eb = malloc((size_t)N * sizeof *eb);
    double *y = malloc((size_t)N * sizeof *y), *yb = malloc((size_t)N * sizeof *yb);
    rb_bordered *S = rb_bordered_create(l->d->nb, l->d->kd, l->d->has_hub);
    rb_dyn_work *ws = rb_dyn_work_create(l->d);
    if (!l->q0 || !l->w0 || !l->a0 || !l->A || !l->B || !l->M || !e || !eb || !y || !yb || !S || !ws) {
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (linearisation, %d DOFs)", N);
        goto done;
    }
    st = rb_dyn_initial_state(l->d, l->q0, l->w0, l->a0, err);
    if (st != RB_OK) goto done;
    memset(l->a0, 0, (size_t)N * sizeof *l->a0); /* the steady state has no accelerations */
    const double *q = l->q0, *w = l->w0, *a = l->a0;
    rb_dyn_partials(l->d, 0.0, q, w, a, 1.0, 0.0, 0.0, S, ws);
    to_dense(l->d, S, l->A, e, eb, y, yb);
    rb_dyn_partials(l->d, 0.0, q, w, a, 0.0, 1.0, 0.0, S, ws);
    to_dense(l->d, S, l->B, e, eb, y, yb);
    rb_dyn_partials(l->d, 0.0, q, w, a, 0.0, 0.0, 1.0, S, ws);
    to_dense(l->d, S, l->M, e, eb, y, yb);
    l->hub_schur = NAN;
    if (l->d->has_hub) {
        if (rb_bordered_factor(S) == 0) l->hub_schur = S->schur;
        else l->hub_schur = 0.0;
    }
done:
    free(e);
    free(eb);
    free(y);
    free(yb);
    rb_bordered_destroy(S);
    rb_dyn_work_destroy(ws);
    if (st != RB_OK) {
        rb_linear_destroy(l);
        return st;
    }
    *out = l;
    return RB_OK;
}

int rb_linear_solve_mass(const rb_linear *l, double *Y, int k)
{
    const int N = l->N;
    double *M = malloc((size_t)N * N * sizeof *M);
    lapack_int *ipiv = malloc((size_t)N * sizeof *ipiv);
    int info = RB_LINEAR_NOMEM;
    if (M && ipiv) {
        memcpy(M, l->M, (size_t)N * N * sizeof *M);
        info = (int)LAPACKE_dgesv(LAPACK_ROW_MAJOR, N, k, M, N, ipiv, Y, k);
        if (info == LAPACK_WORK_MEMORY_ERROR || info == LAPACK_TRANSPOSE_MEMORY_ERROR) info = RB_LINEAR_NOMEM;
    }
    free(M);
    free(ipiv);
    return info;
}

int rb_linear_state_space(const rb_linear *l, const double *E, int ne, double *F, double *G)
{
    const int N = l->N, n = 2 * N, W = n + ne;
    double *Y = malloc((size_t)N * W * sizeof *Y); /* [A B E], then M^-1 [A B E] */
    if (!Y) return RB_LINEAR_NOMEM;
    for (int i = 0; i < N; i++) {
        memcpy(Y + (size_t)i * W, l->A + (size_t)i * N, (size_t)N * sizeof *Y);
        memcpy(Y + (size_t)i * W + N, l->B + (size_t)i * N, (size_t)N * sizeof *Y);
        if (ne) memcpy(Y + (size_t)i * W + n, E + (size_t)i * ne, (size_t)ne * sizeof *Y);
    }
    const int info = rb_linear_solve_mass(l, Y, W);
    if (info == 0) {
        memset(F, 0, (size_t)n * n * sizeof *F);
        if (ne) memset(G, 0, (size_t)n * ne * sizeof *G);
        for (int i = 0; i < N; i++) {
            F[(size_t)i * n + N + i] = 1.0;
            for (int j = 0; j < n; j++) F[(size_t)(N + i) * n + j] = -Y[(size_t)i * W + j];
            for (int k = 0; k < ne; k++) G[(size_t)(N + i) * ne + k] = -Y[(size_t)i * W + n + k];
        }
    }
    free(Y);
    return info;
}
