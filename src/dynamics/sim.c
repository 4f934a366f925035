/* rb_sim: options, set-up and the output loop of a time-domain simulation. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/error.h"
#include "fe/roundoff.h"
#include "model/scales.h"
#include "dynamics/dynamics.h"
#include "dynamics/integrator.h"

struct rb_sim {
    rb_params p;
    rb_sim_options o;
    double *table; /* owned copy of the torque table (times then values) */
    rb_fe *fe;
    rb_dyn *d;
    rb_sim_stats stats;
};

void rb_control_options_default(rb_control_options *c, double beam_length)
{
    if (!c) return;
    memset(c, 0, sizeof *c);
    c->ppf_enabled = 0;
    c->ppf_gain = RB_DEFAULT_PPF_GAIN;
    c->ppf_damping = RB_DEFAULT_PPF_DAMPING;
    c->ppf_frequency = RB_DEFAULT_PPF_FREQUENCY;
    c->ppf_patch_length = RB_DEFAULT_PATCH_FRACTION * beam_length;
    c->mef_enabled = 0;
    c->sample_time = 0.0;
    c->delay = 0.0;
}

void rb_sim_options_default(rb_sim_options *o)
{
    if (!o) return;
    memset(o, 0, sizeof *o);
    rb_control_options_default(&o->control, 1.10);
    o->model = RB_MODEL_FULL;
    o->profile = RB_MOTION_CONSTANT;
    o->speed = RB_DEFAULT_SPEED;
    o->spinup_time = RB_DEFAULT_SPINUP_TIME;
    o->torque = 0.0;
    o->tip_deflection = 0.0;
    o->rtol = RB_DEFAULT_RTOL;
    o->atol = RB_DEFAULT_ATOL;
    o->duration = RB_DEFAULT_DURATION;
    o->step = RB_DEFAULT_STEP;
    o->max_steps = RB_DEFAULT_MAX_STEPS;
    o->method = RB_METHOD_RADAU;
}

rb_status rb_sim_options_check(const rb_sim_options *o, rb_error *err)
{
    if (!o) return rb_error_set(err, RB_ERR_INVALID, "rb_sim_options_check: NULL argument");
    if (o->model != RB_MODEL_FULL && o->model != RB_MODEL_SIMPLIFIED && o->model != RB_MODEL_LINEAR)
        return rb_error_set(err, RB_ERR_INVALID, "model.type: accepted full, simplified, linear");
    if (o->profile != RB_MOTION_CONSTANT && o->profile != RB_MOTION_SPINUP && o->profile != RB_MOTION_TORQUE)
        return rb_error_set(err, RB_ERR_INVALID, "motion.profile: accepted constant, spinup, torque");
    if (!isfinite(o->speed)) return rb_error_set(err, RB_ERR_RANGE, "motion.speed = %g: accepted finite (rad/s)", o->speed);
    if (!(o->spinup_time > 0) || !isfinite(o->spinup_time))
        return rb_error_set(err, RB_ERR_RANGE, "motion.spinup_time = %g: accepted > 0 (s)", o->spinup_time);
    if (!isfinite(o->torque)) return rb_error_set(err, RB_ERR_RANGE, "motion.torque = %g: accepted finite (N m)", o->torque);
    if (!isfinite(o->tip_deflection))
        return rb_error_set(err, RB_ERR_RANGE, "initial.tip_deflection = %g: accepted finite (m)", o->tip_deflection);
    if (o->method != RB_METHOD_RADAU && o->method != RB_METHOD_BDF)
        return rb_error_set(err, RB_ERR_INVALID, "solver.method: accepted radau, bdf");
    if (!(o->rtol > 0 && o->rtol < 1))
        return rb_error_set(err, RB_ERR_RANGE, "solver.rtol = %g: accepted 0 < rtol < 1", o->rtol);
    if (o->method == RB_METHOD_RADAU && o->rtol < RB_RADAU_RTOL_MIN)
        return rb_error_set(err, RB_ERR_RANGE,
                            "solver.rtol = %g: accepted >= %g with solver.method = radau (below, Newton's "
                            "tolerance on the stages, 0.1 rtol^(2/3), reaches round-off)",
                            o->rtol, RB_RADAU_RTOL_MIN);
    if (!(o->atol > 0) || !isfinite(o->atol))
        return rb_error_set(err, RB_ERR_RANGE, "solver.atol = %g: accepted > 0", o->atol);
    if (!(o->duration > 0) || !isfinite(o->duration))
        return rb_error_set(err, RB_ERR_RANGE, "output.duration = %g: accepted > 0 (s)", o->duration);
    if (!(o->step > 0) || !(o->step <= o->duration))
        return rb_error_set(err, RB_ERR_RANGE, "output.step = %g: accepted 0 < step <= duration (s)", o->step);
    if (o->duration / o->step > 1e8)
        return rb_error_set(err, RB_ERR_RANGE, "output.step = %g: more than 1e8 output rows", o->step);
    const rb_control_options *c = &o->control;
    if (!(c->ppf_gain >= 0) || !isfinite(c->ppf_gain))
        return rb_error_set(err, RB_ERR_RANGE, "ppf.gain = %g: accepted finite >= 0", c->ppf_gain);
    if (!(c->ppf_damping >= 0) || !isfinite(c->ppf_damping))
        return rb_error_set(err, RB_ERR_RANGE, "ppf.damping = %g: accepted finite >= 0", c->ppf_damping);
    if (!(c->ppf_frequency > 0) || !isfinite(c->ppf_frequency))
        return rb_error_set(err, RB_ERR_RANGE, "ppf.frequency = %g: accepted > 0 (rad/s)", c->ppf_frequency);
    if (!isfinite(c->mef_g1) || !isfinite(c->mef_g2) || !isfinite(c->mef_g3))
        return rb_error_set(err, RB_ERR_RANGE, "mef gains must be finite");
    if (!(c->sample_time >= 0) || !isfinite(c->sample_time))
        return rb_error_set(err, RB_ERR_RANGE, "control.sample_time = %g: accepted >= 0 (s)", c->sample_time);
    if (!(c->delay >= 0) || !isfinite(c->delay))
        return rb_error_set(err, RB_ERR_RANGE, "control.delay = %g: accepted >= 0 (s)", c->delay);
    if (c->delay > 0 && c->sample_time == 0)
        return rb_error_set(err, RB_ERR_INVALID, "control.delay needs a digital controller (control.sample_time > 0)");
    if (o->torque_t) {
        if (o->torque_n < 2 || !o->torque_v)
            return rb_error_set(err, RB_ERR_INVALID, "torque table: at least 2 rows needed");
        for (int i = 0; i < o->torque_n; i++) {
            if (!isfinite(o->torque_t[i]) || !isfinite(o->torque_v[i]))
                return rb_error_set(err, RB_ERR_RANGE, "torque table row %d: non-finite value", i + 1);
            if (i && !(o->torque_t[i] > o->torque_t[i - 1]))
                return rb_error_set(err, RB_ERR_INVALID, "torque table row %d: times must be strictly increasing", i + 1);
        }
    }
    return RB_OK;
}

void rb_sim_destroy(rb_sim *s)
{
    if (!s) return;
    rb_dyn_destroy(s->d);
    rb_fe_destroy(s->fe);
    free(s->table);
    free(s);
}

rb_status rb_sim_create(const rb_params *p, const rb_sim_options *o, rb_sim **out, rb_error *err)
{
    if (!out || !p || !o) return rb_error_set(err, RB_ERR_INVALID, "rb_sim_create: NULL argument");
    *out = NULL;
    rb_status st = rb_params_check(p, err);
    if (st == RB_OK) st = rb_sim_options_check(o, err);
    if (st == RB_OK) st = rb_scales_check_damping(p, err);
    if (st != RB_OK) return st;
    rb_sim *s = calloc(1, sizeof *s);
    if (!s) return rb_error_set(err, RB_ERR_NOMEM, "out of memory");
    s->p = *p;
    s->o = *o;
    if (o->torque_t) {
        s->table = malloc(2 * (size_t)o->torque_n * sizeof *s->table);
        if (!s->table) {
            rb_sim_destroy(s);
            return rb_error_set(err, RB_ERR_NOMEM, "out of memory (torque table)");
        }
        memcpy(s->table, o->torque_t, (size_t)o->torque_n * sizeof *s->table);
        memcpy(s->table + o->torque_n, o->torque_v, (size_t)o->torque_n * sizeof *s->table);
        s->o.torque_t = s->table;
        s->o.torque_v = s->table + o->torque_n;
    }
    st = o->control.ppf_enabled ? rb_fe_patch_params(p, o->control.ppf_patch_length, &s->p, err) : RB_OK;
    if (st == RB_OK) st = rb_fe_create(&s->p, &s->fe, err);
    if (st == RB_OK) st = rb_fe_roundoff_check(&s->p, s->fe, fmax(RB_ROUNDOFF_TOL, s->o.rtol), "the time simulation",
                                                  "solver.rtol, the accuracy asked for", err);
    if (st == RB_OK) st = rb_dyn_create(s->fe, &s->o, &s->d, err);
    if (st != RB_OK) {
        rb_sim_destroy(s);
        return st;
    }
    *out = s;
    return RB_OK;
}

/* One output row: each product of the hub load, the energy and the momentum once
   (output_quantities.c); the load is the hub torque of a prescribed motion. */
static void make_sample(const rb_dyn *d, const rb_dyn_held *u, double t, const double *q, const double *w,
                        const double *a, rb_sample *out, rb_dyn_work *ws)
{
    memset(out, 0, sizeof *out);
    rb_hub_state h;
    rb_dyn_hub(d, t, q, w, a, &h);
    double load = 0.0;
    rb_dyn_output_quantities(d, &h, q, w, a, &load, &out->energy, &out->angular_momentum, ws);
    out->t = t;
    out->tip_deflection = q[d->ov + d->nv - 2];
    out->tip_axial = d->has_u ? q[d->ou + d->nu - 1] : 0.0;
    out->hub_angle = h.angle;
    out->hub_speed = h.speed;
    out->hub_acceleration = h.accel;
    out->hub_torque = d->has_hub ? rb_dyn_hub_torque(d, t, q, w, a, u) : load;
    rb_dyn_root_forces(d, t, q, w, a, u, &out->root_shear, &out->root_moment);
    out->root_torque = rb_dyn_root_torque(d, load, h.accel);
    out->ppf_moment = rb_dyn_piezo_moment(d, q, u);
    out->filter_state = d->has_eta ? q[d->oe] : 0.0; /* digital filter: set by the run loop */
    out->mef_torque = d->mef ? out->hub_torque : 0.0;
}

/* consistent accelerations M(q) a = -R(t, q, w, 0) after a jump of the held inputs */
static rb_status consistent_accel(const rb_dyn *d, const rb_dyn_held *u, double t, const double *q,
                                  const double *w, double *a, double *r, double *rb, rb_bordered *M,
                                  rb_dyn_work *ws, rb_error *err)
{
    const int N = d->N;
    for (int i = 0; i < N; i++) a[i] = 0.0;
    rb_dyn_residual(d, t, q, w, a, u, r, NULL, ws);
    rb_dyn_partials(d, t, q, w, a, 0.0, 0.0, 1.0, M, ws);
    for (int i = 0; i < N; i++) r[i] = -r[i];
    rb_dyn_to_band(d, r, rb);
    if (rb_bordered_factor(M) != 0 || rb_bordered_solve(M, rb) != 0)
        return rb_error_set(err, RB_ERR_LAPACK, "mass matrix singular at t = %g s", t);
    rb_dyn_from_band(d, rb, a);
    return RB_OK;
}

/* The next time after t + eps where the inputs have a kink or a jump that the integrator must
   step to: the end of the spin-up (the reference of MEF too), the torque-table breakpoints. */
static double next_breakpoint(const rb_sim_options *o, double t, double eps)
{
    double tb = INFINITY;
    if (o->profile == RB_MOTION_SPINUP && o->spinup_time > t + eps) tb = o->spinup_time;
    if (o->profile == RB_MOTION_TORQUE && o->torque_t)
        for (int i = 0; i < o->torque_n; i++)
            if (o->torque_t[i] > t + eps) {
                tb = fmin(tb, o->torque_t[i]);
                break;
            }
    return tb;
}

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e3 * (double)ts.tv_sec + 1e-6 * (double)ts.tv_nsec;
}

const char *rb_stop_reason_name(rb_stop_reason r)
{
    switch (r) {
    case RB_STOP_NONE: return "none";
    case RB_STOP_DONE: return "done";
    case RB_STOP_STEP_LIMIT: return "step limit";
    case RB_STOP_STEP_COLLAPSE: return "step-size collapse";
    case RB_STOP_CANCELLED: return "cancelled";
    case RB_STOP_UNSTABLE: return "unstable";
    case RB_STOP_FAILED: return "failed";
    }
    return "unknown";
}

/* what one run works with */
typedef struct run_work {
    double *q0, *w0, *a0, *r, *rb;
    rb_bordered *M;
    rb_dyn_work *ws;
    rb_digital dc; /* the digital controller (off without one): the held inputs are dc.held */
    rb_integrator *it;
} run_work;

/* the caller's callbacks */
typedef struct run_io {
    rb_sample_fn sample;
    void *user;
    rb_progress_fn progress;
    void *puser;
} run_io;

static void run_end(run_work *rw)
{
    rb_integrator_destroy(rw->it);
    rb_bordered_destroy(rw->M);
    rb_dyn_work_destroy(rw->ws);
    rb_digital_release(&rw->dc);
    free(rw->q0);
    free(rw->w0);
    free(rw->a0);
    free(rw->r);
    free(rw->rb);
}

/* the work space, the initial state, the integrator and the controller of a run of s */
static rb_status run_begin(const rb_sim *s, double eps, run_work *rw, rb_error *err)
{
    const rb_dyn *d = s->d;
    const size_t N = (size_t)d->N;
    memset(rw, 0, sizeof *rw);
    rw->q0 = malloc(N * sizeof *rw->q0);
    rw->w0 = malloc(N * sizeof *rw->w0);
    rw->a0 = malloc(N * sizeof *rw->a0);
    rw->r = malloc(N * sizeof *rw->r);
    rw->rb = malloc(N * sizeof *rw->rb);
    rw->M = rb_bordered_create(d->nb, d->kd, d->has_hub);
    rw->ws = rb_dyn_work_create(d);
    const rb_status dst = rb_digital_init(&rw->dc, d, eps, NULL);
    if (!rw->q0 || !rw->w0 || !rw->a0 || !rw->r || !rw->rb || !rw->M || !rw->ws || dst != RB_OK)
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory");
    rb_status st = rb_dyn_initial_state(d, rw->q0, rw->w0, rw->a0, err);
    if (st == RB_OK) st = rb_integrator_create(d, rw->q0, rw->w0, rw->a0, &rw->it, err);
    return st;
}

/* the row at t to the caller (progress too, except at t = 0); a cancel sets *reason */
static rb_status output_row(const rb_sim *s, run_work *rw, const run_io *io, double t, const double *q,
                            const double *w, const double *a, rb_stop_reason *reason, rb_error *err)
{
    const rb_dyn *d = s->d;
    rb_sample row;
    make_sample(d, &rw->dc.held, t, q, w, a, &row, rw->ws);
    if (d->sampled && d->ppf) row.filter_state = rw->dc.xf[0]; /* 0 at t = 0 */
    if (io->sample && io->sample(io->user, &row)) {
        *reason = RB_STOP_CANCELLED;
        return rb_error_set(err, RB_ERR_CANCELLED, "stopped by the caller at t = %.9g s", t);
    }
    if (t > 0.0 && io->progress && io->progress(io->puser, t / s->o.duration)) {
        *reason = RB_STOP_CANCELLED;
        return rb_error_set(err, RB_ERR_CANCELLED, "cancelled at t = %.9g s", t);
    }
    return RB_OK;
}

/*
 * The output loop. Ideal controllers live inside the residual and the integrator interpolates
 * the output times. A digital controller (control.sample_time = Ts > 0, digital.c) samples the
 * state at k Ts (before any actuation due at the same instant), advances its filter and applies
 * the command at k Ts + delay, held until the next update; the integrator stops exactly at each
 * such event and restarts with consistent accelerations.
 */
rb_status rb_sim_run(rb_sim *s, rb_sample_fn sample, void *user, rb_progress_fn progress, void *puser,
                     rb_error *err)
{
    if (!s) return rb_error_set(err, RB_ERR_INVALID, "rb_sim_run: NULL argument");
    const rb_dyn *d = s->d;
    memset(&s->stats, 0, sizeof s->stats);
    const double wall0 = now_ms();
    rb_stop_reason reason = RB_STOP_NONE;
    const double T = s->o.duration, h = s->o.step, eps = RB_EVENT_TOL * T;
    const run_io io = {sample, user, progress, puser};
    run_work rw;
    rb_status st = run_begin(s, eps, &rw, err);
    if (st == RB_OK) st = output_row(s, &rw, &io, 0.0, rw.q0, rw.w0, rw.a0, &reason, err);
    double t = 0.0, *q = rw.q0, *w = rw.w0, *a = rw.a0;
    long kout = 1;
    while (st == RB_OK && reason == RB_STOP_NONE) {
        double tout = kout * h;
        if (tout > T || T - tout < 1e-9 * h) tout = T;
        const double tn = rb_digital_next_event(&rw.dc), te = fmin(tout, tn);
        const double tstop = fmin(tn, next_breakpoint(&s->o, t, eps));
        if (te > t + eps) st = rb_integrator_advance(rw.it, te, tstop, &t, &q, &w, &a, err);
        if (st == RB_OK && rb_digital_update(&rw.dc, d, t, te, q, w, a)) {
            st = consistent_accel(d, &rw.dc.held, t, q, w, a, rw.r, rw.rb, rw.M, rw.ws, err);
            if (st == RB_OK) st = rb_integrator_reinit(rw.it, t, a, &rw.dc.held, err);
        }
        if (st != RB_OK || tout > te + eps) continue;
        st = output_row(s, &rw, &io, t, q, w, a, &reason, err);
        if (st == RB_OK && tout >= T) reason = RB_STOP_DONE;
        if (st == RB_OK && reason == RB_STOP_NONE) {
            rb_integrator_mark(rw.it);
            kout++;
        }
    }
    if (rw.it) rb_integrator_stats(rw.it, &s->stats);
    if (reason != RB_STOP_NONE) s->stats.stop_reason = reason;
    else if (st != RB_OK && s->stats.stop_reason == RB_STOP_NONE) s->stats.stop_reason = RB_STOP_FAILED;
    s->stats.wall_ms = now_ms() - wall0;
    run_end(&rw);
    return st;
}

void rb_sim_get_stats(const rb_sim *s, rb_sim_stats *st)
{
    if (!st) return;
    if (!s) {
        memset(st, 0, sizeof *st);
        return;
    }
    *st = s->stats;
}
