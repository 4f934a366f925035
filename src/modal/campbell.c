/*
 * Campbell diagrams: natural frequencies over a list of hub speeds, with branches tracked
 * from one speed to the next by the modal assurance criterion (MAC). A few modes more than
 * asked for are computed so that a branch entering from above is recognised.
 *
 * Matching: all (previous, current) pairs sorted by MAC, assigned greedily. A match is
 * ambiguous when its MAC is below RB_MAC_CLEAR or when another previous mode matches the
 * same current mode with a MAC above RB_MAC_RIVAL (typical inside a veering zone when the
 * speed step is coarse).
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "modal/modal_internal.h"

#define RB_MAC_CLEAR 0.8
#define RB_MAC_RIVAL 0.3
#define RB_TRACK_EXTRA 3

void rb_campbell_destroy(rb_campbell *c)
{
    if (!c) return;
    free(c->pt);
    free(c->x);
    free(c->shapes);
    free(c->scale);
    free(c);
}

int rb_campbell_speed_count(const rb_campbell *c) { return c ? c->nspeeds : 0; }
int rb_campbell_mode_count(const rb_campbell *c) { return c ? c->count : 0; }

rb_status rb_campbell_get(const rb_campbell *c, int ispeed, int imode, rb_mode_point *out)
{
    if (!c || !out) return RB_ERR_INVALID;
    if (ispeed < 0 || ispeed >= c->nspeeds || imode < 0 || imode >= c->count)
        return RB_ERR_RANGE;
    *out = c->pt[(size_t)ispeed * c->count + imode];
    return RB_OK;
}

typedef struct pair {
    double mac;
    int prev, cur;
} pair;

static int by_mac_desc(const void *a, const void *b)
{
    const double x = ((const pair *)a)->mac, y = ((const pair *)b)->mac;
    if (x > y) return -1;
    if (x < y) return 1;
    const int pa = ((const pair *)a)->prev, pb = ((const pair *)b)->prev;
    return (pa > pb) - (pa < pb);
}

/* Assigns branch numbers of the current modes from the previous ones. */
static void track(const rb_modal *m, int nt, int size, const double complex *prev, const int *prev_branch,
                  const double complex *cur, int *branch, double *mac, int *ambiguous, int *next_branch,
                  pair *pairs, double *macs, double complex *wcur, double *norms, int *used_prev)
{
    /* MAC_ij = |a_i^H W b_j|^2 / (a_i^H W a_i)(b_j^H W b_j), with W b_j formed once */
    for (int j = 0; j < nt; j++) {
        rb_modal_metric_apply(m, cur + (size_t)j * size, wcur + (size_t)j * size);
        norms[nt + j] = creal(rb_modal_dot(m, cur + (size_t)j * size, wcur + (size_t)j * size));
    }
    for (int i = 0; i < nt; i++) { /* W a_i, reusing the first slot of the previous shapes' norms */
        rb_modal_metric_apply(m, prev + (size_t)i * size, wcur + (size_t)nt * size);
        norms[i] = creal(rb_modal_dot(m, prev + (size_t)i * size, wcur + (size_t)nt * size));
    }
    int np = 0;
    for (int i = 0; i < nt; i++)
        for (int j = 0; j < nt; j++) {
            const double complex d = rb_modal_dot(m, prev + (size_t)i * size, wcur + (size_t)j * size);
            const double den = norms[i] * norms[nt + j];
            const double v = den > 0.0 ? creal(d * conj(d)) / den : 0.0;
            macs[i * nt + j] = v;
            pairs[np++] = (pair){v, i, j};
        }
    qsort(pairs, (size_t)np, sizeof *pairs, by_mac_desc);
    for (int i = 0; i < nt; i++) used_prev[i] = 0;
    for (int j = 0; j < nt; j++) branch[j] = 0;
    for (int k = 0; k < np; k++) {
        const pair *q = &pairs[k];
        if (used_prev[q->prev] || branch[q->cur]) continue;
        used_prev[q->prev] = 1;
        branch[q->cur] = prev_branch[q->prev];
        mac[q->cur] = q->mac;
        int amb = q->mac < RB_MAC_CLEAR;
        for (int i = 0; i < nt; i++)
            if (i != q->prev && macs[i * nt + q->cur] > RB_MAC_RIVAL) amb = 1;
        ambiguous[q->cur] = amb;
    }
    for (int j = 0; j < nt; j++)
        if (!branch[j]) { /* new branch (entered from above the window) */
            branch[j] = (*next_branch)++;
            mac[j] = 0.0;
            ambiguous[j] = 1;
        }
}

/* the arrays of a sweep over nt tracked modes of shape size `size` (two speeds: sh, br by parity) */
typedef struct sweep_ws {
    double complex *sh[2];
    int *br[2];
    double *omega, *axial, *mac, *macs, *norms;
    int *amb, *used_prev;
    pair *pairs;
    double complex *wcur;
} sweep_ws;

static void sweep_free(sweep_ws *w)
{
    free(w->sh[0]);
    free(w->sh[1]);
    free(w->br[0]);
    free(w->br[1]);
    free(w->omega);
    free(w->axial);
    free(w->mac);
    free(w->macs);
    free(w->amb);
    free(w->pairs);
    free(w->wcur);
    free(w->norms);
    free(w->used_prev);
}

static int sweep_alloc(sweep_ws *w, int nt, int size)
{
    for (int k = 0; k < 2; k++) {
        w->sh[k] = malloc((size_t)nt * size * sizeof(double complex));
        w->br[k] = malloc((size_t)nt * sizeof(int));
    }
    w->omega = malloc((size_t)nt * sizeof *w->omega);
    w->axial = malloc((size_t)nt * sizeof *w->axial);
    w->mac = malloc((size_t)nt * sizeof *w->mac);
    w->macs = malloc((size_t)nt * nt * sizeof *w->macs);
    w->amb = malloc((size_t)nt * sizeof *w->amb);
    w->pairs = malloc((size_t)nt * nt * sizeof *w->pairs);
    w->wcur = malloc((size_t)(nt + 1) * size * sizeof *w->wcur);
    w->norms = malloc((size_t)2 * nt * sizeof *w->norms);
    w->used_prev = malloc((size_t)nt * sizeof *w->used_prev); /* work array of track() */
    return w->sh[0] && w->sh[1] && w->br[0] && w->br[1] && w->omega && w->axial && w->mac && w->macs && w->amb &&
                   w->pairs && w->wcur && w->norms && w->used_prev
               ? 0
               : -1;
}

/* the points of speed index is (modes 1..count) from the tracked modes of parity cur */
static void store_points(rb_campbell *c, int is, double speed, const sweep_ws *w, int cur)
{
    for (int j = 0; j < c->count; j++) {
        rb_mode_point *q = &c->pt[(size_t)is * c->count + j];
        q->speed = speed;
        q->mode = j + 1;
        q->omega = w->omega[j];
        q->branch = w->br[cur][j];
        q->mac = w->mac[j];
        q->ambiguous = w->amb[j];
        q->axial_fraction = w->axial[j];
        q->field = w->axial[j] > 0.5 ? RB_FIELD_AXIAL : RB_FIELD_TRANSVERSE;
    }
}

/* the modes at every speed, tracked from one speed to the next, into c */
static rb_status sweep(rb_campbell *c, rb_modal *m, const double *speeds, int nt, sweep_ws *w,
                       rb_progress_fn progress, void *user, rb_error *err)
{
    const int size = rb_modal_shape_size(m), nspeeds = c->nspeeds;
    int next_branch = nt + 1;
    for (int is = 0; is < nspeeds; is++) {
        const int cur = is & 1, prv = !cur;
        rb_status st = rb_modal_solve_complex(m, speeds[is], nt, w->omega, w->axial, w->sh[cur], err);
        if (st != RB_OK) return st;
        if (is == 0) {
            for (int j = 0; j < nt; j++) {
                w->br[cur][j] = j + 1;
                w->mac[j] = 1.0;
                w->amb[j] = 0;
            }
        } else {
            track(m, nt, size, w->sh[prv], w->br[prv], w->sh[cur], w->br[cur], w->mac, w->amb, &next_branch,
                  w->pairs, w->macs, w->wcur, w->norms, w->used_prev);
        }
        store_points(c, is, speeds[is], w, cur);
        if (c->shapes) rb_campbell_store_shapes(c, m, is, w->sh[cur]);
        if (progress && progress(user, (double)(is + 1) / nspeeds))
            return rb_error_set(err, RB_ERR_CANCELLED, "Campbell sweep cancelled at speed %d of %d", is + 1, nspeeds);
    }
    return RB_OK;
}

static rb_status compute(const rb_params *p, const rb_modal_options *o, const double *speeds,
                         int nspeeds, rb_progress_fn progress, void *user, int keep_shapes,
                         rb_campbell **out, rb_error *err)
{
    if (!out) return rb_error_set(err, RB_ERR_INVALID, "rb_campbell_create: out is NULL");
    *out = NULL;
    if (!p || !o || !speeds)
        return rb_error_set(err, RB_ERR_INVALID, "rb_campbell_create: NULL parameters, options or speeds");
    if (nspeeds < 1) return rb_error_set(err, RB_ERR_RANGE, "no speeds given");
    for (int i = 0; i < nspeeds; i++)
        if (!isfinite(speeds[i]) || speeds[i] < 0)
            return rb_error_set(err, RB_ERR_RANGE, "hub speed %g rad/s: accepted finite >= 0", speeds[i]);
    rb_modal *m = NULL;
    rb_status st = rb_modal_create(p, o, &m, err);
    if (st != RB_OK) return st;
    const int count = o->count;
    int nt = count + RB_TRACK_EXTRA;
    if (nt > rb_modal_max_modes(m)) nt = rb_modal_max_modes(m);
    rb_campbell *c = calloc(1, sizeof *c);
    sweep_ws w = {0};
    if (c) c->pt = malloc((size_t)nspeeds * count * sizeof *c->pt);
    if (!c || !c->pt || sweep_alloc(&w, nt, rb_modal_shape_size(m)))
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (Campbell diagram, %d speeds)", nspeeds);
    if (st == RB_OK) {
        c->nspeeds = nspeeds;
        c->count = count;
        c->p = *p;
        c->o = *o;
        if (keep_shapes) st = rb_campbell_alloc_shapes(c, m, err);
    }
    if (st == RB_OK) st = sweep(c, m, speeds, nt, &w, progress, user, err);
    sweep_free(&w);
    rb_modal_destroy(m);
    if (st != RB_OK) {
        rb_campbell_destroy(c);
        return st;
    }
    *out = c;
    return RB_OK;
}

rb_status rb_campbell_create(const rb_params *p, const rb_modal_options *o, const double *speeds,
                              int nspeeds, rb_progress_fn progress, void *user, rb_campbell **out,
                              rb_error *err)
{
    return compute(p, o, speeds, nspeeds, progress, user, 0, out, err);
}

rb_status rb_campbell_create_shapes(const rb_params *p, const rb_modal_options *o,
                                     const double *speeds, int nspeeds, rb_progress_fn progress,
                                     void *user, rb_campbell **out, rb_error *err)
{
    return compute(p, o, speeds, nspeeds, progress, user, 1, out, err);
}
