/*
 * The study of Section 4.2 of Yang, Jiang & Chen (2004) as named steps (rb_paper_*): natural
 * frequencies at rest and at each hub speed; per speed, case 1 (PPF only, prescribed speed)
 * against case 2 (PPF + MEF with the speed's gains, hub free about the constant reference) with
 * the closed-loop stability of each; where case 2 is unstable, case 2b with g3 = margin x the
 * largest stable g3; and a case with the MEF gains rb_tune finds at that speed. Each case is
 * then simulated from a static tip pluck and its tip deflection kept at the output times.
 *
 * Only the public API is used (rb_campbell, rb_stability, rb_tune, rb_sim): the study is what a
 * library user would write. The per-speed and per-case steps touch only their own slots, so a
 * caller may run them in parallel threads (the CLI does, with OpenMP).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/error.h"
#include "rotbeam.h"
#include "study/paper_internal.h"

static const char *const kind_names[RB_PAPER_KINDS] = {"1", "2", "2b", "tuned"};

const char *rb_paper_kind_name(rb_paper_kind k)
{
    return k >= 0 && k < RB_PAPER_KINDS ? kind_names[k] : NULL;
}

void rb_paper_options_default(rb_paper_options *o, double beam_length)
{
    static const rb_paper_speed paper[] = {
        {0.3, 90.0, 30.0, 30.0, 3}, {1.0, 80.0, 25.0, 30.0, 4}, {3.0, 70.0, 25.0, 25.0, 5}, {4.5, 15.0, 15.0, 10.0, 6}};
    rb_sim_options so;
    if (!o)
        return;
    memset(o, 0, sizeof *o);
    rb_sim_options_default(&so);
    o->nspeeds = (int)(sizeof paper / sizeof paper[0]);
    memcpy(o->speeds, paper, sizeof paper);
    o->model = RB_MODEL_SIMPLIFIED;
    rb_control_options_default(&o->control, beam_length);
    o->control.ppf_enabled = 1;
    o->tip_deflection = 0.01;
    o->duration = 40.0;
    o->step = 0.01;
    o->rtol = 1e-6;
    o->atol = 1e-8;
    o->method = so.method;
    o->max_steps = so.max_steps;
    o->window_start = 30.0;
    o->g3_margin = 0.99;
    o->tune = 1;
    o->tune_modes = RB_TUNE_DEFAULT_MODES;
    o->tune_starts = 4;
    o->tune_max_evals = 300;
    o->tune_seed = 1ull;
    o->freq_elements = 40;
    o->freq_modes = 5;
}

static rb_status check_options(const rb_paper_options *o, rb_error *err)
{
    if (o->nspeeds < 1 || o->nspeeds > RB_PAPER_MAX_SPEEDS)
        return rb_error_set(err, RB_ERR_RANGE, "paper study: %d speeds (accepted 1 to %d)", o->nspeeds,
                            RB_PAPER_MAX_SPEEDS);
    for (int is = 0; is < o->nspeeds; is++) {
        const rb_paper_speed *sp = &o->speeds[is];
        if (!(sp->speed >= 0 && isfinite(sp->speed)) || !isfinite(sp->g1) || !isfinite(sp->g2) ||
            !(sp->g3 >= 0 && isfinite(sp->g3)))
            return rb_error_set(err, RB_ERR_RANGE,
                                "paper study: speed %d: %g rad/s, gains (%g, %g, %g): accepted a speed >= 0, "
                                "finite gains, g3 >= 0",
                                is + 1, sp->speed, sp->g1, sp->g2, sp->g3);
    }
    if (!(o->window_start >= 0 && o->window_start < o->duration))
        return rb_error_set(err, RB_ERR_RANGE, "paper study: window start %g s: accepted 0 <= start < %g s",
                            o->window_start, o->duration);
    if (!(o->g3_margin > 0 && o->g3_margin <= 1))
        return rb_error_set(err, RB_ERR_RANGE, "paper study: g3 margin %g: accepted 0 < margin <= 1", o->g3_margin);
    if (o->freq_modes < 1 || o->freq_modes > RB_PAPER_MAX_MODES || o->freq_elements < 1)
        return rb_error_set(err, RB_ERR_RANGE,
                            "paper study: %d modes on %d elements: accepted 1 to %d modes, >= 1 element",
                            o->freq_modes, o->freq_elements, RB_PAPER_MAX_MODES);
    if (o->tune && (o->tune_modes < 1 || o->tune_starts < 1 || o->tune_max_evals < 1))
        return rb_error_set(err, RB_ERR_RANGE, "paper study: tuning with %d modes, %d starts, %d evaluations",
                            o->tune_modes, o->tune_starts, o->tune_max_evals);
    return RB_OK;
}

/* The simulation options of case k at speed is, with MEF gain g3 (MEF cases). */
void rb_paper_case_options(const rb_paper *s, int is, rb_paper_kind k, double g3, rb_sim_options *so)
{
    const rb_paper_options *o = &s->o;
    rb_sim_options_default(so);
    so->model = o->model;
    so->profile = RB_MOTION_CONSTANT;
    so->speed = o->speeds[is].speed;
    so->tip_deflection = o->tip_deflection;
    so->duration = o->duration;
    so->step = o->step;
    so->rtol = o->rtol;
    so->atol = o->atol;
    so->method = o->method;
    so->max_steps = o->max_steps;
    so->control = o->control;
    so->control.ppf_enabled = 1;
    so->control.mef_enabled = 0;
    if (k != RB_PAPER_CASE_1) {
        so->control.mef_enabled = 1; /* the hub becomes free, about the constant reference */
        so->control.mef_g1 = o->speeds[is].g1;
        so->control.mef_g2 = o->speeds[is].g2;
        so->control.mef_g3 = g3;
    }
}

static void slot_init(rb_paper *s, int is, rb_paper_kind k)
{
    rb_paper_case *c = &s->slot[is][k].c;
    memset(c, 0, sizeof *c);
    c->kind = k;
    c->speed = s->o.speeds[is].speed;
    c->status = RB_OK;
    c->zeta = c->zeta_frequency = c->zeta_lowest = c->zeta_lowest_frequency = c->inertia = NAN;
    c->t_stop = c->max_tip = c->tip_mean = c->tip_amplitude = NAN;
    rb_paper_case_options(s, is, k, s->o.speeds[is].g3, &c->options);
    c->used = k == RB_PAPER_CASE_1 || k == RB_PAPER_CASE_2;
}

rb_status rb_paper_create(const rb_params *p, const rb_paper_options *o, rb_paper **out, rb_error *err)
{
    rb_paper *s;
    rb_status st;
    if (!out)
        return rb_error_set(err, RB_ERR_INVALID, "rb_paper_create: out is NULL");
    *out = NULL;
    if (!p || !o)
        return rb_error_set(err, RB_ERR_INVALID, "rb_paper_create: params or options are NULL");
    if ((st = check_options(o, err)) != RB_OK)
        return st;
    if (!(s = calloc(1, sizeof *s)))
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory");
    s->p = *p;
    s->o = *o;
    for (int is = 0; is < o->nspeeds; is++) {
        rb_paper_speed_result *r = &s->sr[is];
        r->g3_largest = NAN;
        for (int k = 0; k < 3; k++)
            r->tuned[k] = r->tune_upper[k] = NAN;
        for (int k = 0; k < RB_PAPER_KINDS; k++)
            slot_init(s, is, (rb_paper_kind)k);
    }
    /* The options of the runs as rb_sim_create will see them (case 2: MEF on, the hub free). */
    if ((st = rb_sim_options_check(&s->slot[0][RB_PAPER_CASE_2].c.options, err)) != RB_OK) {
        free(s);
        return st;
    }
    *out = s;
    rb_error_clear(err);
    return RB_OK;
}

void rb_paper_destroy(rb_paper *s)
{
    if (!s)
        return;
    for (int is = 0; is < RB_PAPER_MAX_SPEEDS; is++)
        for (int k = 0; k < RB_PAPER_KINDS; k++)
            free(s->slot[is][k].tip);
    free(s);
}

rb_status rb_paper_set_cancel(rb_paper *s, rb_progress_fn check, void *user)
{
    if (!s)
        return RB_ERR_INVALID;
    s->cancel = check;
    s->cancel_user = user;
    return RB_OK;
}

/* ---- step 1: frequencies ------------------------------------------------------------------ */

static rb_status campbell_into(const rb_paper *s, int elements, rb_hub_bc hub, const double *speeds,
                               double w[][RB_PAPER_MAX_MODES], rb_error *err)
{
    rb_params p = s->p;
    rb_modal_options o;
    rb_campbell *c = NULL;
    int ns = s->o.nspeeds + 1, nm = s->o.freq_modes;
    rb_status st;

    p.elements = elements;
    rb_modal_options_default(&o);
    o.hub = hub;
    o.plane = RB_PLANE_INPLANE;
    o.model = RB_MODEL_SIMPLIFIED;
    o.count = nm;
    if ((st = rb_campbell_create(&p, &o, speeds, ns, NULL, NULL, &c, err)) != RB_OK)
        return st;
    for (int is = 0; is < ns && st == RB_OK; is++) {
        for (int m = 0; m < nm && st == RB_OK; m++) {
            rb_mode_point mp;
            if ((st = rb_campbell_get(c, is, m, &mp)) == RB_OK)
                w[is][mp.mode >= 1 && mp.mode <= nm ? mp.mode - 1 : m] = mp.omega;
        }
    }
    rb_campbell_destroy(c);
    return st;
}

rb_status rb_paper_frequencies(rb_paper *s, rb_error *err)
{
    double speeds[RB_PAPER_MAX_SPEEDS + 1];
    rb_status st = RB_OK;
    if (!s)
        return rb_error_set(err, RB_ERR_INVALID, "rb_paper_frequencies: the study is NULL");
    speeds[0] = 0.0;
    for (int is = 0; is < s->o.nspeeds; is++)
        speeds[is + 1] = s->o.speeds[is].speed;
    for (int h = 0; h < 2 && st == RB_OK; h++) {
        st = campbell_into(s, s->o.freq_elements, (rb_hub_bc)h, speeds, s->w[h], err);
        if (st == RB_OK)
            st = campbell_into(s, s->p.elements, (rb_hub_bc)h, speeds, s->w_sim[h], err);
    }
    s->have_freq = st == RB_OK;
    return st;
}

rb_status rb_paper_get_frequency(const rb_paper *s, rb_hub_bc hub, int ifs, int mode, int sim_mesh,
                                 double *omega)
{
    if (omega)
        *omega = NAN;
    if (!s || !omega)
        return RB_ERR_INVALID;
    if ((hub != RB_HUB_CLAMPED && hub != RB_HUB_FREE) || ifs < 0 || ifs > s->o.nspeeds || mode < 0 ||
        mode >= s->o.freq_modes)
        return RB_ERR_RANGE;
    if (!s->have_freq)
        return RB_ERR_INVALID;
    *omega = sim_mesh ? s->w_sim[hub][ifs][mode] : s->w[hub][ifs][mode];
    return RB_OK;
}

rb_status rb_paper_get_case(const rb_paper *s, int is, rb_paper_kind k, rb_paper_case *out)
{
    if (!s || !out)
        return RB_ERR_INVALID;
    if (is < 0 || is >= s->o.nspeeds || k < 0 || k >= RB_PAPER_KINDS)
        return RB_ERR_RANGE;
    *out = s->slot[is][k].c;
    return RB_OK;
}

const double *rb_paper_tip(const rb_paper *s, int is, rb_paper_kind k, long *rows)
{
    if (rows)
        *rows = 0;
    if (!s || is < 0 || is >= s->o.nspeeds || k < 0 || k >= RB_PAPER_KINDS || !s->slot[is][k].tip)
        return NULL;
    if (rows)
        *rows = s->slot[is][k].c.rows;
    return s->slot[is][k].tip;
}

rb_status rb_paper_get_speed(const rb_paper *s, int is, rb_paper_speed_result *out)
{
    if (!s || !out)
        return RB_ERR_INVALID;
    if (is < 0 || is >= s->o.nspeeds)
        return RB_ERR_RANGE;
    *out = s->sr[is];
    return RB_OK;
}
