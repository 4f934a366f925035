/*
 * Steps 2 and 3 of the paper's study (rb_paper): the closed-loop stability of each case
 * (verdict, least damping ratio of all non-rigid modes and of the K lowest, effective hub
 * inertia), the largest stable g3 and case 2b where case 2 is unstable, and the MEF gains of
 * rb_tune at each speed with the paper's gains evaluated the same way.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/error.h"
#include "rotbeam.h"
#include "study/paper_internal.h"

/* The operating point and controllers of a case (what its analyses take). */
static rb_analysis_options point_of(const rb_paper_case *c)
{
    rb_analysis_options a;
    rb_sim_options_analysis(&c->options, &a);
    return a;
}

/* The least damped of the `modes` lowest modes: the non-rigid eigenvalues below the cut-off of
   the open loop's `modes` lowest (rb_stability_mode_cutoff; the measure of rb_tune). */
static rb_status lowest_damping(const rb_paper *s, const rb_stability *st, int modes, rb_paper_case *c,
                                rb_error *err)
{
    double cutoff = 0.0;
    c->zeta_lowest = c->zeta_lowest_frequency = NAN;
    const rb_analysis_options a = point_of(c);
    rb_status r = rb_stability_mode_cutoff(&s->p, &a, modes, &cutoff, err);
    const int k = r == RB_OK ? rb_stability_least_damped_below(st, cutoff) : -1;
    rb_eigenvalue ev;
    if (k >= 0 && (r = rb_stability_get(st, k, &ev)) == RB_OK) {
        c->zeta_lowest = ev.damping_ratio;
        c->zeta_lowest_frequency = ev.frequency;
    }
    return r;
}

/* Verdict, least damping ratios and effective inertia of case c. */
static rb_status analyse(const rb_paper *s, rb_paper_case *c, rb_error *err)
{
    rb_stability *st = NULL;
    const rb_analysis_options a = point_of(c);
    rb_status r = rb_stability_create(&s->p, &a, &st, err);
    int k;
    if (r != RB_OK)
        return r;
    c->verdict = rb_stability_verdict(st);
    c->zeta = c->zeta_frequency = NAN;
    if ((k = rb_stability_least_damped(st)) >= 0) {
        rb_eigenvalue ev;
        if ((r = rb_stability_get(st, k, &ev)) == RB_OK) {
            c->zeta = ev.damping_ratio;
            c->zeta_frequency = ev.frequency;
        }
    }
    if (r == RB_OK)
        r = lowest_damping(s, st, s->o.tune_modes, c, err);
    c->inertia = rb_stability_effective_inertia(st);
    rb_stability_destroy(st);
    if (r != RB_OK)
        rb_error_set(err, r, "%s", rb_status_text(r));
    return r;
}

/* Case 2b at speed is: the largest stable g3 (bisection below the speed's g3). */
static rb_status add_case_2b(rb_paper *s, int is, rb_error *err)
{
    rb_paper_speed_result *r = &s->sr[is];
    rb_paper_case *c2 = &s->slot[is][RB_PAPER_CASE_2].c, *cb = &s->slot[is][RB_PAPER_CASE_2B].c;
    const rb_analysis_options a = point_of(c2);
    rb_status st = rb_stability_largest_g3(&s->p, &a, s->o.speeds[is].g3, &r->g3_largest, err);
    if (st != RB_OK)
        return st; /* a real failure */
    if (r->g3_largest > 0) {
        rb_paper_case_options(s, is, RB_PAPER_CASE_2B, s->o.g3_margin * r->g3_largest, &cb->options);
        cb->used = 1;
        return analyse(s, cb, err);
    }
    if (isnan(r->g3_largest)) /* unstable already at g3 = 0: no case 2b */
        r->g3_unstable_at_zero = 1;
    return RB_OK; /* no g3 > 0 found: no case 2b */
}

rb_status rb_paper_analyse_speed(rb_paper *s, int is, rb_error *err)
{
    rb_status st;
    if (!s)
        return rb_error_set(err, RB_ERR_INVALID, "rb_paper_analyse_speed: the study is NULL");
    if (is < 0 || is >= s->o.nspeeds)
        return rb_error_set(err, RB_ERR_RANGE, "rb_paper_analyse_speed: speed %d of %d", is, s->o.nspeeds);
    s->sr[is].g3_largest = NAN;
    s->sr[is].g3_unstable_at_zero = 0;
    if ((st = analyse(s, &s->slot[is][RB_PAPER_CASE_1].c, err)) != RB_OK ||
        (st = analyse(s, &s->slot[is][RB_PAPER_CASE_2].c, err)) != RB_OK)
        return st;
    if (s->slot[is][RB_PAPER_CASE_2].c.verdict == RB_UNSTABLE && (st = add_case_2b(s, is, err)) != RB_OK)
        return st;
    s->analysed[is] = 1;
    rb_error_clear(err);
    return RB_OK;
}

/* The tuning problem of speed is: g1, g2, g3 of case 2's options at that speed alone. */
static rb_status tune_setup(const rb_paper *s, int is, rb_tune **t, rb_error *err)
{
    static const rb_tune_gain gains[3] = {RB_TUNE_MEF_G1, RB_TUNE_MEF_G2, RB_TUNE_MEF_G3};
    const rb_paper_options *o = &s->o;
    const rb_analysis_options a = point_of(&s->slot[is][RB_PAPER_CASE_2].c);
    rb_status st = rb_tune_create(&s->p, &a, t, err);
    for (int k = 0; k < 3 && st == RB_OK; k++)
        st = rb_tune_add_gain(*t, gains[k], err);
    if (st == RB_OK)
        st = rb_tune_set_speeds(*t, &o->speeds[is].speed, 1, err);
    if (st == RB_OK)
        st = rb_tune_set_objective(*t, RB_TUNE_DAMPING, o->tune_modes, err);
    if (st == RB_OK)
        st = rb_tune_set_starts(*t, o->tune_starts, o->tune_seed, err);
    if (st == RB_OK)
        st = rb_tune_set_stopping(*t, RB_TUNE_DEFAULT_XTOL_REL, o->tune_max_evals, err);
    if (st == RB_OK)
        st = rb_tune_prepare(*t, err);
    return st;
}

/* rb_tune at speed is; the paper's gains evaluated the same way. */
static rb_status tune(rb_paper *s, int is, rb_error *err)
{
    rb_paper_speed_result *r = &s->sr[is];
    const rb_paper_speed *sp = &s->o.speeds[is];
    const double own[3] = {sp->g1, sp->g2, sp->g3};
    rb_tune *t = NULL;
    rb_tune_result best;
    rb_tune_eval ev;
    rb_status st = tune_setup(s, is, &t, err);

    for (int k = 0; k < 3 && st == RB_OK; k++)
        rb_tune_get_gain(t, k, NULL, NULL, &r->tune_upper[k]);
    if (st == RB_OK)
        st = rb_tune_run(t, s->cancel, s->cancel_user, &best, err); /* cancel: after a start */
    r->tune_found = st == RB_OK;
    if (st == RB_ERR_NOCONV) /* no stable gains within the bounds: a finding */
        st = RB_OK;
    for (int k = 0; k < 3 && r->tune_found; k++)
        r->tuned[k] = best.gains[k];
    if (st == RB_OK && r->tune_found)
        st = rb_tune_evaluate(t, best.gains, &ev, &r->tuned_eval, err);
    if (st == RB_OK)
        st = rb_tune_evaluate(t, own, &ev, &r->paper_eval, err);
    rb_tune_destroy(t);
    return st;
}

rb_status rb_paper_tune_speed(rb_paper *s, int is, rb_error *err)
{
    rb_paper_case *ct;
    rb_status st;
    if (!s)
        return rb_error_set(err, RB_ERR_INVALID, "rb_paper_tune_speed: the study is NULL");
    if (is < 0 || is >= s->o.nspeeds)
        return rb_error_set(err, RB_ERR_RANGE, "rb_paper_tune_speed: speed %d of %d", is, s->o.nspeeds);
    ct = &s->slot[is][RB_PAPER_CASE_TUNED].c;
    ct->used = 0;
    if (!s->o.tune)
        return RB_OK;
    if ((st = tune(s, is, err)) == RB_OK && s->sr[is].tune_found) {
        rb_paper_case_options(s, is, RB_PAPER_CASE_TUNED, s->sr[is].tuned[2], &ct->options);
        ct->options.control.mef_g1 = s->sr[is].tuned[0];
        ct->options.control.mef_g2 = s->sr[is].tuned[1];
        ct->used = 1;
        st = analyse(s, ct, err);
    }
    if (st != RB_OK) {
        char why[RB_ERROR_MESSAGE_SIZE];
        snprintf(why, sizeof why, "%s", err && err->message[0] ? err->message : rb_status_text(st));
        return rb_error_set(err, st, "speed %g rad/s, tuning the MEF gains: %.400s", s->o.speeds[is].speed, why);
    }
    s->tuned[is] = 1;
    return RB_OK;
}
