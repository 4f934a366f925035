/* rb_analysis_options: the operating point and the controllers of the linear analyses. */
#include "dynamics/analysis_options.h"

#include <math.h>
#include <string.h>

#include "core/error.h"

void rb_analysis_options_default(rb_analysis_options *a)
{
    if (!a) return;
    rb_sim_options o;
    rb_sim_options_default(&o);
    memset(a, 0, sizeof *a);
    rb_sim_options_analysis(&o, a);
}

void rb_sim_options_analysis(const rb_sim_options *o, rb_analysis_options *a)
{
    if (!o || !a) return;
    memset(a, 0, sizeof *a);
    a->model = o->model;
    a->speed = o->speed;
    a->hub = o->profile == RB_MOTION_TORQUE ? RB_HUB_FREE : RB_HUB_CLAMPED;
    a->control = o->control;
}

rb_status rb_analysis_sim_options(const rb_analysis_options *a, rb_sim_options *o, rb_error *err)
{
    if (!a) return rb_error_set(err, RB_ERR_INVALID, "analysis options: NULL argument");
    rb_analysis_options ideal = *a; /* a delay of an ideal controller is not used: not refused here */
    if (!(ideal.control.sample_time > 0) && ideal.control.delay > 0) ideal.control.delay = 0.0;
    rb_status st = rb_analysis_options_check(&ideal, err);
    if (st != RB_OK) return st;
    rb_sim_options_default(o);
    o->model = a->model;
    o->speed = a->speed;
    o->profile = a->hub == RB_HUB_FREE ? RB_MOTION_TORQUE : RB_MOTION_CONSTANT;
    o->control = a->control;
    return RB_OK;
}

rb_status rb_control_options_check(const rb_control_options *c, rb_error *err)
{
    if (!c) return rb_error_set(err, RB_ERR_INVALID, "rb_control_options_check: NULL argument");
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
    return RB_OK;
}

rb_status rb_analysis_options_check(const rb_analysis_options *a, rb_error *err)
{
    if (!a) return rb_error_set(err, RB_ERR_INVALID, "rb_analysis_options_check: NULL argument");
    if (a->model != RB_MODEL_FULL && a->model != RB_MODEL_SIMPLIFIED && a->model != RB_MODEL_LINEAR)
        return rb_error_set(err, RB_ERR_INVALID, "model.type: accepted full, simplified, linear");
    if (a->hub != RB_HUB_CLAMPED && a->hub != RB_HUB_FREE)
        return rb_error_set(err, RB_ERR_INVALID, "hub: accepted RB_HUB_CLAMPED, RB_HUB_FREE");
    if (!isfinite(a->speed)) return rb_error_set(err, RB_ERR_RANGE, "motion.speed = %g: accepted finite (rad/s)", a->speed);
    return rb_control_options_check(&a->control, err);
}
