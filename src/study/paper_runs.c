/*
 * Step 4 of the paper's study (rb_paper): the run of one case from the static tip pluck, its tip
 * deflection kept at the output times t = r step, the stop classified (diverged: the loop is
 * unstable; stopped: it is not), and the metrics over the window (largest |tip|, the mean and the
 * oscillation about the drift, rb_oscillation_about_drift). rb_paper_run does every step.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/error.h"
#include "rotbeam.h"
#include "study/paper_internal.h"

typedef struct run_ctx {
    paper_slot *slot;
    double step, limit, t_over;
    int over_limit;
    rb_progress_fn progress;
    void *user;
} run_ctx;

static int on_sample(void *user, const rb_sample *s)
{
    run_ctx *x = user;
    paper_slot *sl = x->slot;
    long k = lround(s->t / x->step);
    if (k >= 0 && k < sl->cap) {
        sl->tip[k] = s->tip_deflection;
        if (k + 1 > sl->c.rows)
            sl->c.rows = k + 1;
    }
    if (!isfinite(s->tip_deflection) || fabs(s->tip_deflection) > x->limit) {
        x->over_limit = 1;
        x->t_over = s->t;
        return 1;
    }
    return 0;
}

static int on_progress(void *user, double fraction)
{
    const run_ctx *x = user;
    return x->progress ? x->progress(x->user, fraction) : 0;
}

static double seconds_since(const struct timespec *t0)
{
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    return (double)(now.tv_sec - t0->tv_sec) + 1e-9 * (double)(now.tv_nsec - t0->tv_nsec);
}

/* The metrics of a complete run over window_start .. duration. */
static rb_status window_metrics(const rb_paper *s, paper_slot *sl)
{
    rb_paper_case *c = &sl->c;
    double step = s->o.step, t0 = s->o.window_start - 1e-9 * step, m = 0;
    double *t = malloc((size_t)(c->rows > 0 ? c->rows : 1) * sizeof *t);
    rb_status st;
    if (!t)
        return RB_ERR_NOMEM;
    for (long k = 0; k < c->rows; k++) {
        t[k] = (double)k * step;
        if (t[k] >= t0 && isfinite(sl->tip[k]))
            m = fmax(m, fabs(sl->tip[k]));
    }
    c->max_tip = m;
    st = rb_oscillation_about_drift(t, sl->tip, c->rows, t0, INFINITY, &c->tip_mean, &c->tip_amplitude, NULL);
    free(t);
    return st;
}

/* Runs the case's simulation into its slot; the status of rb_sim_run. */
static rb_status integrate(const rb_paper *s, paper_slot *sl, run_ctx *x, rb_error *err)
{
    rb_sim *sim = NULL;
    struct timespec t0;
    rb_status st;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    st = rb_sim_create(&s->p, &sl->c.options, &sim, err);
    if (st == RB_OK) {
        st = rb_sim_run(sim, on_sample, x, on_progress, x, err);
        rb_sim_get_stats(sim, &sl->c.stats);
    }
    rb_sim_destroy(sim);
    sl->c.wall = seconds_since(&t0);
    return st;
}

static rb_status prepare_slot(const rb_paper *s, paper_slot *sl)
{
    long cap = (long)floor(s->o.duration / s->o.step + 1e-9) + 2;
    free(sl->tip);
    if (!(sl->tip = malloc((size_t)cap * sizeof *sl->tip)))
        return RB_ERR_NOMEM;
    sl->cap = cap;
    for (long r = 0; r < cap; r++)
        sl->tip[r] = NAN;
    sl->c.rows = 0;
    sl->c.diverged = sl->c.stopped = sl->c.cancelled = sl->c.over_limit = 0;
    sl->c.t_stop = sl->c.max_tip = sl->c.tip_mean = sl->c.tip_amplitude = NAN;
    sl->c.message[0] = '\0';
    return RB_OK;
}

static rb_status case_error(const rb_paper *s, int is, rb_paper_kind k, rb_status st, rb_error *err)
{
    const rb_paper_case *c = &s->slot[is][k].c;
    return rb_error_set(err, st, "speed %g rad/s, case %s: %.400s", s->o.speeds[is].speed, rb_paper_kind_name(k),
                        c->message[0] ? c->message : rb_status_text(st));
}

rb_status rb_paper_simulate_case(rb_paper *s, int is, rb_paper_kind k, rb_progress_fn progress, void *user,
                                 rb_error *err)
{
    paper_slot *sl;
    rb_error e = {RB_OK, ""};
    run_ctx x;
    if (!s)
        return rb_error_set(err, RB_ERR_INVALID, "rb_paper_simulate_case: the study is NULL");
    if (is < 0 || is >= s->o.nspeeds || k < 0 || k >= RB_PAPER_KINDS)
        return rb_error_set(err, RB_ERR_RANGE, "rb_paper_simulate_case: speed %d, case %d", is, (int)k);
    sl = &s->slot[is][k];
    if (!sl->c.used)
        return RB_OK;
    if (prepare_slot(s, sl) != RB_OK)
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory");
    x = (run_ctx){sl, s->o.step, s->p.beam.length, NAN, 0, progress, user};
    sl->c.simulated = 1;
    sl->c.status = integrate(s, sl, &x, &e);
    snprintf(sl->c.message, sizeof sl->c.message, "%s", e.message);
    sl->c.over_limit = x.over_limit && sl->c.status == RB_ERR_CANCELLED;
    if (sl->c.status == RB_OK)
        return window_metrics(s, sl) == RB_OK ? RB_OK : rb_error_set(err, RB_ERR_NOMEM, "out of memory");
    if (sl->c.over_limit)
        sl->c.t_stop = x.t_over;
    else if (sl->c.status == RB_ERR_SOLVER || sl->c.status == RB_ERR_NONFINITE)
        sl->c.t_stop = sl->c.stats.t_reached;
    else {
        if (sl->c.status == RB_ERR_CANCELLED) { /* by the caller: the rows so far are kept */
            sl->c.cancelled = 1;
            sl->c.t_stop = sl->c.rows > 0 ? (double)(sl->c.rows - 1) * s->o.step : 0.0;
        }
        return case_error(s, is, k, sl->c.status, err); /* a real error, or cancelled */
    }
    sl->c.diverged = sl->c.verdict == RB_UNSTABLE;
    sl->c.stopped = !sl->c.diverged;
    rb_error_clear(err);
    return RB_OK;
}

typedef struct total_ctx {
    rb_progress_fn progress;
    void *user;
    int done, n;
} total_ctx;

static int on_total(void *user, double fraction)
{
    const total_ctx *x = user;
    return x->progress ? x->progress(x->user, (x->done + fraction) / x->n) : 0;
}

rb_status rb_paper_run(rb_paper *s, rb_progress_fn progress, void *user, rb_error *err)
{
    total_ctx x = {progress, user, 0, 0};
    rb_status st;
    if (!s)
        return rb_error_set(err, RB_ERR_INVALID, "rb_paper_run: the study is NULL");
    if ((st = rb_paper_frequencies(s, err)) != RB_OK)
        return st;
    for (int is = 0; is < s->o.nspeeds; is++)
        if ((st = rb_paper_analyse_speed(s, is, err)) != RB_OK || (st = rb_paper_tune_speed(s, is, err)) != RB_OK)
            return st;
    for (int is = 0; is < s->o.nspeeds; is++)
        for (int k = 0; k < RB_PAPER_KINDS; k++)
            x.n += s->slot[is][k].c.used;
    for (int is = 0; is < s->o.nspeeds; is++) {
        for (int k = 0; k < RB_PAPER_KINDS; k++) {
            if (!s->slot[is][k].c.used)
                continue;
            if ((st = rb_paper_simulate_case(s, is, (rb_paper_kind)k, on_total, &x, err)) != RB_OK)
                return st;
            x.done++;
        }
    }
    return RB_OK;
}
