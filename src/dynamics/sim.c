/* rb_sim: options, set-up and the output loop of a time-domain simulation. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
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

void rb_sim_options_default(rb_sim_options *o)
{
    memset(o, 0, sizeof *o);
    o->model = RB_MODEL_FULL;
    o->profile = RB_MOTION_CONSTANT;
    o->speed = 1.0;
    o->spinup_time = 15.0;
    o->torque = 0.0;
    o->tip_deflection = 0.0;
    o->rtol = 1e-6;
    o->atol = 1e-9;
    o->duration = 10.0;
    o->step = 0.01;
    o->max_steps = 500000;
}

rb_status rb_sim_options_check(const rb_sim_options *o, rb_error *err)
{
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
    if (!(o->rtol > 0 && o->rtol < 1))
        return rb_error_set(err, RB_ERR_RANGE, "solver.rtol = %g: accepted 0 < rtol < 1", o->rtol);
    if (!(o->atol > 0) || !isfinite(o->atol))
        return rb_error_set(err, RB_ERR_RANGE, "solver.atol = %g: accepted > 0", o->atol);
    if (!(o->duration > 0) || !isfinite(o->duration))
        return rb_error_set(err, RB_ERR_RANGE, "output.duration = %g: accepted > 0 (s)", o->duration);
    if (!(o->step > 0) || !(o->step <= o->duration))
        return rb_error_set(err, RB_ERR_RANGE, "output.step = %g: accepted 0 < step <= duration (s)", o->step);
    if (o->duration / o->step > 1e8)
        return rb_error_set(err, RB_ERR_RANGE, "output.step = %g: more than 1e8 output rows", o->step);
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
    *out = NULL;
    rb_status st = rb_params_check(p, err);
    if (st == RB_OK) st = rb_sim_options_check(o, err);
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
    st = rb_fe_create(p, &s->fe, err);
    if (st == RB_OK) st = rb_dyn_create(s->fe, &s->o, &s->d, err);
    if (st != RB_OK) {
        rb_sim_destroy(s);
        return st;
    }
    *out = s;
    return RB_OK;
}

static void make_sample(const rb_dyn *d, double t, const double *q, const double *w, const double *a,
                        double *r, rb_sample *out)
{
    memset(out, 0, sizeof *out);
    rb_hub_state h;
    rb_dyn_hub(d, t, q, w, a, &h);
    double load = 0.0;
    rb_dyn_residual(d, t, q, w, a, r, &load);
    out->t = t;
    out->tip_deflection = q[d->ov + d->nv - 2];
    out->tip_axial = d->has_u ? q[d->ou + d->nu - 1] : 0.0;
    out->hub_angle = h.angle;
    out->hub_speed = h.speed;
    out->hub_acceleration = h.accel;
    out->hub_torque = d->has_hub ? rb_motion_torque(&d->o, t) : load;
    rb_dyn_root_forces(d, t, q, w, a, &out->root_shear, &out->root_moment);
    rb_dyn_energy(d, t, q, w, &out->energy, &out->angular_momentum);
}

rb_status rb_sim_run(rb_sim *s, rb_sample_fn sample, void *user, rb_progress_fn progress, void *puser,
                     rb_error *err)
{
    const rb_dyn *d = s->d;
    const int N = d->N;
    memset(&s->stats, 0, sizeof s->stats);
    double *q0 = malloc((size_t)N * sizeof *q0), *w0 = malloc((size_t)N * sizeof *w0);
    double *a0 = malloc((size_t)N * sizeof *a0), *r = malloc((size_t)N * sizeof *r);
    rb_integrator *it = NULL;
    rb_status st = RB_OK;
    if (!q0 || !w0 || !a0 || !r) {
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory");
        goto done;
    }
    st = rb_dyn_initial_state(d, q0, w0, a0, err);
    if (st == RB_OK) st = rb_integrator_create(d, q0, w0, a0, &it, err);
    if (st != RB_OK) goto done;
    rb_sample row;
    make_sample(d, 0.0, q0, w0, a0, r, &row);
    if (sample && sample(user, &row)) {
        st = rb_error_set(err, RB_ERR_CANCELLED, "stopped by the caller at t = 0 s");
        goto done;
    }
    const double T = s->o.duration, h = s->o.step;
    for (long k = 1;; k++) {
        double tout = k * h;
        if (tout > T || T - tout < 1e-9 * h) tout = T;
        double t, *q, *w, *a;
        st = rb_integrator_advance(it, tout, &t, &q, &w, &a, err);
        if (st != RB_OK) break;
        make_sample(d, t, q, w, a, r, &row);
        if (sample && sample(user, &row)) {
            st = rb_error_set(err, RB_ERR_CANCELLED, "stopped by the caller at t = %.9g s", t);
            break;
        }
        if (progress && progress(puser, t / T)) {
            st = rb_error_set(err, RB_ERR_CANCELLED, "cancelled at t = %.9g s", t);
            break;
        }
        if (tout >= T) break;
    }
done:
    if (it) rb_integrator_stats(it, &s->stats);
    rb_integrator_destroy(it);
    free(q0);
    free(w0);
    free(a0);
    free(r);
    return st;
}

void rb_sim_get_stats(const rb_sim *s, rb_sim_stats *st) { *st = s->stats; }
