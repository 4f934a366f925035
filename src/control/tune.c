/*
 * Gain tuning (rb_tune): maximise the worst damping of the closed loop (ideal, or sampled-data for
 * a digital controller: rb_stability_create) over a list of hub speeds, subject to stability at every speed, with NLopt's derivative-free optimisers.
 *
 *   f(g) = min over speeds s of min over the non-rigid eigenvalues below the cut-off of the K
 *          lowest open-loop modes (rb_stability_mode_cutoff, fixed per speed at prepare) of
 *          -Re/|lambda| (objective "damping") or of -Re (objective "decay"); a count of the K
 *          lowest closed-loop eigenvalues instead jumped where two real roots merge into a pair;
 *   h(g) = max over speeds and non-rigid eigenvalues of (Re - 1e-9 w_ref)/|lambda| - 1e-7 <= 0,
 *          the verdict tolerance of stability.c (RB_STABILITY_AXIS_TOL, _ABS_TOL).
 *
 * The gains are optimised in scaled coordinates u in [0, 1]^n, g = lo + u (hi - lo). COBYLA gets
 * h as an inequality constraint; BOBYQA and Sbplx get f - penalty for h > 0, below every
 * feasible value. Each start keeps the best feasible point it evaluated. No state outside the
 * handle and the per-call work: a prepared handle can serve several threads.
 */
#include <math.h>
#include <nlopt.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "control/linear.h"
#include "core/error.h"

#define TUNE_G3_MARGIN 0.99   /* default g3 upper bound: this times the ideal-loop bound */
#define TUNE_PPF_UPPER 0.99   /* default ppf.gain upper bound (Goh & Caughey: g < 1) */
#define TUNE_HUB_FACTOR 4.0   /* default g1, g2 upper bounds: 4 J w1^2, 4 J w1 */
#define TUNE_INITIAL_STEP 0.1 /* NLopt initial step on the [0, 1] scale */

struct rb_tune {
    rb_params p;
    rb_analysis_options o;
    int ngains;
    rb_tune_gain gain[RB_TUNE_MAX_GAINS];
    double lo_set[RB_TUNE_MAX_GAINS], hi_set[RB_TUNE_MAX_GAINS]; /* NaN: default */
    double lo[RB_TUNE_MAX_GAINS], hi[RB_TUNE_MAX_GAINS];         /* resolved */
    double *speeds;
    int nspeeds;
    rb_tune_objective objective;
    int modes;
    rb_tune_algorithm algorithm;
    int starts;
    unsigned long long seed;
    double xtol_rel;
    int max_evals;
    int prepared;
    double *start_u; /* starts x ngains, scaled coordinates */
    double *cutoff;  /* per speed: the frequency below which eigenvalues are judged (stability.c) */
};

/* ---- names ---------------------------------------------------------------------------------- */

static const char *const gain_names[RB_TUNE_MAX_GAINS] = {"mef.g1", "mef.g2", "mef.g3", "ppf.gain"};

const char *rb_tune_gain_name(rb_tune_gain g)
{
    return (int)g >= 0 && (int)g < RB_TUNE_MAX_GAINS ? gain_names[g] : NULL;
}

int rb_tune_gain_from_name(const char *name)
{
    for (int k = 0; name && k < RB_TUNE_MAX_GAINS; k++)
        if (strcmp(name, gain_names[k]) == 0) return k;
    return -1;
}

const char *rb_tune_objective_name(rb_tune_objective o)
{
    switch (o) {
    case RB_TUNE_DAMPING: return "damping";
    case RB_TUNE_DECAY: return "decay";
    }
    return NULL;
}

const char *rb_tune_algorithm_name(rb_tune_algorithm a)
{
    switch (a) {
    case RB_TUNE_COBYLA: return "cobyla";
    case RB_TUNE_BOBYQA: return "bobyqa";
    case RB_TUNE_SBPLX: return "sbplx";
    }
    return NULL;
}

static nlopt_algorithm nlopt_of(rb_tune_algorithm a)
{
    return a == RB_TUNE_BOBYQA ? NLOPT_LN_BOBYQA : a == RB_TUNE_SBPLX ? NLOPT_LN_SBPLX : NLOPT_LN_COBYLA;
}

/* ---- the handle ----------------------------------------------------------------------------- */

rb_status rb_tune_create(const rb_params *p, const rb_analysis_options *o, rb_tune **out, rb_error *err)
{
    if (!out) return rb_error_set(err, RB_ERR_INVALID, "tune: no place for the handle");
    *out = NULL;
    if (!p || !o) return rb_error_set(err, RB_ERR_INVALID, "tune: parameters and options are needed");
    rb_tune *t = calloc(1, sizeof *t);
    if (!t) return rb_error_set(err, RB_ERR_NOMEM, "out of memory (tune)");
    t->p = *p;
    t->o = *o;
    t->objective = RB_TUNE_DAMPING;
    t->modes = RB_TUNE_DEFAULT_MODES;
    t->algorithm = RB_TUNE_COBYLA;
    t->starts = RB_TUNE_DEFAULT_STARTS;
    t->seed = RB_TUNE_DEFAULT_SEED;
    t->xtol_rel = RB_TUNE_DEFAULT_XTOL_REL;
    t->max_evals = RB_TUNE_DEFAULT_MAX_EVALS;
    *out = t;
    return RB_OK;
}

void rb_tune_destroy(rb_tune *t)
{
    if (!t) return;
    free(t->speeds);
    free(t->start_u);
    free(t->cutoff);
    free(t);
}

static int gain_index(const rb_tune *t, rb_tune_gain g)
{
    for (int k = 0; k < t->ngains; k++)
        if (t->gain[k] == g) return k;
    return -1;
}

rb_status rb_tune_add_gain(rb_tune *t, rb_tune_gain g, rb_error *err)
{
    if (!t) return rb_error_set(err, RB_ERR_INVALID, "rb_tune_add_gain: NULL argument");
    if (!rb_tune_gain_name(g)) return rb_error_set(err, RB_ERR_INVALID, "tune: unknown gain %d", (int)g);
    if (gain_index(t, g) >= 0)
        return rb_error_set(err, RB_ERR_INVALID, "tune: gain %s given twice", rb_tune_gain_name(g));
    t->gain[t->ngains] = g;
    t->lo_set[t->ngains] = t->hi_set[t->ngains] = NAN;
    t->ngains++;
    t->prepared = 0;
    return RB_OK;
}

rb_status rb_tune_set_bounds(rb_tune *t, rb_tune_gain g, double lower, double upper, rb_error *err)
{
    if (!t) return rb_error_set(err, RB_ERR_INVALID, "rb_tune_set_bounds: NULL argument");
    const int k = gain_index(t, g);
    if (k < 0)
        return rb_error_set(err, RB_ERR_INVALID, "tune: bounds for %s, which is not among the tuned gains",
                            rb_tune_gain_name(g) ? rb_tune_gain_name(g) : "an unknown gain");
    if (isinf(lower) || isinf(upper) || (!isnan(lower) && !isnan(upper) && !(lower < upper)))
        return rb_error_set(err, RB_ERR_RANGE, "tune: bounds of %s: %g .. %g: accepted finite lower < upper",
                            rb_tune_gain_name(g), lower, upper);
    if (g == RB_TUNE_PPF_GAIN && lower < 0)
        return rb_error_set(err, RB_ERR_RANGE, "tune: lower bound of ppf.gain %g: accepted >= 0", lower);
    t->lo_set[k] = lower;
    t->hi_set[k] = upper;
    t->prepared = 0;
    return RB_OK;
}

rb_status rb_tune_set_speeds(rb_tune *t, const double *speeds, int n, rb_error *err)
{
    if (!t || !speeds) return rb_error_set(err, RB_ERR_INVALID, "rb_tune_set_speeds: NULL argument");
    if (n < 1 || n > 100000 || !speeds) return rb_error_set(err, RB_ERR_RANGE, "tune: %d speeds: accepted 1 .. 100000", n);
    for (int k = 0; k < n; k++)
        if (!isfinite(speeds[k]))
            return rb_error_set(err, RB_ERR_RANGE, "tune: speed %d is not finite", k + 1);
    double *s = malloc((size_t)n * sizeof *s);
    if (!s) return rb_error_set(err, RB_ERR_NOMEM, "out of memory (tune, %d speeds)", n);
    memcpy(s, speeds, (size_t)n * sizeof *s);
    free(t->speeds);
    t->speeds = s;
    t->nspeeds = n;
    t->prepared = 0;
    return RB_OK;
}

rb_status rb_tune_set_objective(rb_tune *t, rb_tune_objective obj, int modes, rb_error *err)
{
    if (!t) return rb_error_set(err, RB_ERR_INVALID, "rb_tune_set_objective: NULL handle");
    if (!rb_tune_objective_name(obj)) return rb_error_set(err, RB_ERR_INVALID, "tune: unknown objective %d", (int)obj);
    if (modes < 1 || modes > 1000) return rb_error_set(err, RB_ERR_RANGE, "tune: modes = %d: accepted 1 .. 1000", modes);
    t->objective = obj;
    t->modes = modes;
    t->prepared = 0;
    return RB_OK;
}

rb_status rb_tune_set_algorithm(rb_tune *t, rb_tune_algorithm a, rb_error *err)
{
    if (!t) return rb_error_set(err, RB_ERR_INVALID, "rb_tune_set_algorithm: NULL argument");
    if (!rb_tune_algorithm_name(a)) return rb_error_set(err, RB_ERR_INVALID, "tune: unknown algorithm %d", (int)a);
    t->algorithm = a;
    t->prepared = 0;
    return RB_OK;
}

rb_status rb_tune_set_starts(rb_tune *t, int starts, unsigned long long seed, rb_error *err)
{
    if (!t) return rb_error_set(err, RB_ERR_INVALID, "rb_tune_set_starts: NULL handle");
    if (starts < 1 || starts > 10000) return rb_error_set(err, RB_ERR_RANGE, "tune: %d starts: accepted 1 .. 10000", starts);
    t->starts = starts;
    t->seed = seed;
    t->prepared = 0;
    return RB_OK;
}

rb_status rb_tune_set_stopping(rb_tune *t, double xtol_rel, int max_evals, rb_error *err)
{
    if (!t) return rb_error_set(err, RB_ERR_INVALID, "rb_tune_set_stopping: NULL handle");
    if (!(xtol_rel > 0 && xtol_rel < 1))
        return rb_error_set(err, RB_ERR_RANGE, "tune: xtol_rel = %g: accepted > 0 and < 1", xtol_rel);
    if (max_evals < 1) return rb_error_set(err, RB_ERR_RANGE, "tune: max_evals = %d: accepted >= 1", max_evals);
    t->xtol_rel = xtol_rel;
    t->max_evals = max_evals;
    t->prepared = 0;
    return RB_OK;
}

int rb_tune_gain_count(const rb_tune *t) { return t ? t->ngains : 0; }
int rb_tune_speed_count(const rb_tune *t) { return t ? t->nspeeds : 0; }
int rb_tune_start_count(const rb_tune *t) { return t ? t->starts : 0; }

rb_status rb_tune_get_gain(const rb_tune *t, int i, rb_tune_gain *g, double *lower, double *upper)
{
    if (!t) return RB_ERR_INVALID;
    if (i < 0 || i >= t->ngains) return RB_ERR_RANGE;
    if (g) *g = t->gain[i];
    if (lower) *lower = t->prepared ? t->lo[i] : t->lo_set[i];
    if (upper) *upper = t->prepared ? t->hi[i] : t->hi_set[i];
    return RB_OK;
}

/* ---- options for given gains ------------------------------------------------------------------ */

static int tunes_mef(const rb_tune *t)
{
    for (int k = 0; k < t->ngains; k++)
        if (t->gain[k] != RB_TUNE_PPF_GAIN) return 1;
    return 0;
}

static void apply_gains(const rb_tune *t, const double *g, rb_analysis_options *o)
{
    *o = t->o;
    if (tunes_mef(t)) o->control.mef_enabled = 1;
    for (int k = 0; k < t->ngains; k++) {
        switch (t->gain[k]) {
        case RB_TUNE_MEF_G1: o->control.mef_g1 = g[k]; break;
        case RB_TUNE_MEF_G2: o->control.mef_g2 = g[k]; break;
        case RB_TUNE_MEF_G3: o->control.mef_g3 = g[k]; break;
        case RB_TUNE_PPF_GAIN:
            o->control.ppf_enabled = 1;
            o->control.ppf_gain = g[k];
            break;
        }
    }
}

/* The options' own value of gain g. */
static double own_gain(const rb_analysis_options *o, rb_tune_gain g)
{
    switch (g) {
    case RB_TUNE_MEF_G1: return o->control.mef_g1;
    case RB_TUNE_MEF_G2: return o->control.mef_g2;
    case RB_TUNE_MEF_G3: return o->control.mef_g3;
    case RB_TUNE_PPF_GAIN: return o->control.ppf_gain;
    }
    return 0.0;
}

/* ---- default bounds --------------------------------------------------------------------------- */

/* The effective hub inertia (Schur complement of the closed-loop mass matrix) with MEF on and g3. */
static rb_status hub_schur(const rb_tune *t, double speed, double g3, double *out, rb_error *err)
{
    rb_analysis_options o = t->o;
    o.speed = speed;
    o.control.mef_enabled = 1;
    o.control.mef_g3 = g3;
    rb_sim_options so;
    rb_linear *l = NULL;
    rb_status st = rb_analysis_sim_options(&o, &so, err);
    if (st == RB_OK) st = rb_linear_create(&t->p, &so, &l, err);
    if (st != RB_OK) return st;
    *out = l->hub_schur;
    rb_linear_destroy(l);
    return RB_OK;
}

/* The smallest over the speeds of the ideal-loop bound (I_h + I_b)/(C_v M^-1 C_v^T) - 1. */
static rb_status g3_bound(const rb_tune *t, double *bound, rb_error *err)
{
    *bound = INFINITY;
    for (int k = 0; k < t->nspeeds; k++) {
        double s0, s1;
        rb_status st = hub_schur(t, t->speeds[k], 0.0, &s0, err);
        if (st == RB_OK) st = hub_schur(t, t->speeds[k], 1.0, &s1, err);
        if (st != RB_OK) return st;
        const double c = s0 - s1; /* S(g3) = J - (1 + g3) c */
        if (!(c > 0) || !(s0 > 0))
            return rb_error_set(err, RB_ERR_RANGE,
                                "tune: no default upper bound for mef.g3 (the effective hub inertia at g3 = 0 is "
                                "%g kg m^2); give one with the bounds",
                                s0);
        if (s0 / c < *bound) *bound = s0 / c;
    }
    return RB_OK;
}

/* J = I_h + I_b and the largest first clamped in-plane frequency over the speeds. */
static rb_status hub_scales(const rb_tune *t, double *J, double *w1, rb_error *err)
{
    const rb_params *p = &t->p;
    *J = p->hub.inertia + rb_params_beam_inertia(p);
    rb_modal_options mo;
    rb_modal_options_default(&mo);
    mo.count = 1;
    rb_modal *m = NULL;
    rb_status st = rb_modal_create(p, &mo, &m, err);
    *w1 = 0.0;
    for (int k = 0; st == RB_OK && k < t->nspeeds; k++) {
        double w;
        st = rb_modal_solve(m, t->speeds[k], &w, NULL, NULL, err);
        if (st == RB_OK && w > *w1) *w1 = w;
    }
    rb_modal_destroy(m);
    return st;
}

/* ---- start points ------------------------------------------------------------------------------- */

static uint64_t splitmix64(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static double uniform01(uint64_t *s) { return (double)(splitmix64(s) >> 11) * 0x1.0p-53; }

/* Start 0: the options' gains, clipped; starts 1..n-1: a Latin hypercube (one point per stratum
 * of each coordinate, strata shuffled independently per coordinate). */
static rb_status draw_starts(rb_tune *t, rb_error *err)
{
    const int n = t->ngains, m = t->starts - 1;
    double *u = malloc((size_t)t->starts * (size_t)n * sizeof *u);
    int *perm = m > 0 ? malloc((size_t)m * sizeof *perm) : NULL;
    if (!u || (m > 0 && !perm)) {
        free(u);
        free(perm);
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory (tune, %d starts)", t->starts);
    }
    for (int k = 0; k < n; k++) {
        const double g = own_gain(&t->o, t->gain[k]);
        double x = (g - t->lo[k]) / (t->hi[k] - t->lo[k]);
        u[k] = isfinite(x) ? fmin(1.0, fmax(0.0, x)) : 0.0;
    }
    uint64_t s = (uint64_t)t->seed;
    for (int k = 0; k < n && m > 0; k++) {
        for (int j = 0; j < m; j++) perm[j] = j;
        for (int j = m - 1; j > 0; j--) {
            const int r = (int)(splitmix64(&s) % (uint64_t)(j + 1));
            const int tmp = perm[j];
            perm[j] = perm[r];
            perm[r] = tmp;
        }
        for (int j = 0; j < m; j++) u[(size_t)(j + 1) * n + k] = (perm[j] + uniform01(&s)) / m;
    }
    free(perm);
    free(t->start_u);
    t->start_u = u;
    return RB_OK;
}

/* The cut-off of the K lowest open-loop modes at every speed (rb_stability_mode_cutoff): fixed
   for the whole run, so the judged set cannot switch where two real roots merge. */
static rb_status judged_cutoffs(rb_tune *t, rb_error *err)
{
    free(t->cutoff);
    t->cutoff = malloc((size_t)t->nspeeds * sizeof *t->cutoff);
    if (!t->cutoff) return rb_error_set(err, RB_ERR_NOMEM, "out of memory");
    rb_analysis_options o;
    apply_gains(t, t->lo, &o); /* the controllers that are on; the gains do not enter */
    for (int k = 0; k < t->nspeeds; k++) {
        o.speed = t->speeds[k];
        rb_status st = rb_stability_mode_cutoff(&t->p, &o, t->modes, &t->cutoff[k], err);
        if (st != RB_OK) return st;
    }
    return RB_OK;
}

rb_status rb_tune_prepare(rb_tune *t, rb_error *err)
{
    if (!t) return rb_error_set(err, RB_ERR_INVALID, "rb_tune_prepare: NULL argument");
    if (t->ngains < 1) return rb_error_set(err, RB_ERR_INVALID, "tune: no gain to tune");
    if (t->nspeeds < 1) return rb_error_set(err, RB_ERR_INVALID, "tune: no speed given");
    rb_status st = rb_params_check(&t->p, err);
    if (st != RB_OK) return st;
    double J = NAN, w1 = NAN, g3max = NAN;
    int need_hub = 0, need_g3 = 0;
    for (int k = 0; k < t->ngains; k++) {
        if (!isnan(t->hi_set[k])) continue;
        if (t->gain[k] == RB_TUNE_MEF_G1 || t->gain[k] == RB_TUNE_MEF_G2) need_hub = 1;
        if (t->gain[k] == RB_TUNE_MEF_G3) need_g3 = 1;
    }
    if (need_hub && (st = hub_scales(t, &J, &w1, err)) != RB_OK) return st;
    if (need_g3 && (st = g3_bound(t, &g3max, err)) != RB_OK) return st;
    for (int k = 0; k < t->ngains; k++) {
        double lo = isnan(t->lo_set[k]) ? 0.0 : t->lo_set[k], hi = t->hi_set[k];
        if (isnan(hi)) {
            switch (t->gain[k]) {
            case RB_TUNE_MEF_G1: hi = TUNE_HUB_FACTOR * J * w1 * w1; break;
            case RB_TUNE_MEF_G2: hi = TUNE_HUB_FACTOR * J * w1; break;
            case RB_TUNE_MEF_G3: hi = TUNE_G3_MARGIN * g3max; break;
            case RB_TUNE_PPF_GAIN: hi = TUNE_PPF_UPPER; break;
            }
        }
        if (!(lo < hi) || !isfinite(hi))
            return rb_error_set(err, RB_ERR_RANGE, "tune: bounds of %s: %g .. %g (with the defaults): accepted lower < upper",
                                rb_tune_gain_name(t->gain[k]), lo, hi);
        t->lo[k] = lo;
        t->hi[k] = hi;
    }
    if ((st = judged_cutoffs(t, err)) != RB_OK) return st;
    t->prepared = 1; /* draw_starts reads the resolved bounds */
    if ((st = draw_starts(t, err)) != RB_OK) t->prepared = 0;
    return st;
}

rb_status rb_tune_start_point(const rb_tune *t, int i, double *gains)
{
    if (!t || !gains) return RB_ERR_INVALID;
    if (!t->prepared || i < 0 || i >= t->starts) return RB_ERR_RANGE;
    for (int k = 0; k < t->ngains; k++)
        gains[k] = t->lo[k] + t->start_u[(size_t)i * t->ngains + k] * (t->hi[k] - t->lo[k]);
    return RB_OK;
}

/* ---- evaluation ------------------------------------------------------------------------------------ */

/* One speed. A singular closed-loop mass matrix (RB_ERR_SINGULAR) is an unstable point, not an error;
   any other failure is an error. */
static rb_status eval_speed(const rb_tune *t, const rb_analysis_options *og, double speed, double cutoff,
                            rb_tune_speed_eval *se, rb_error *err)
{
    rb_analysis_options o = *og;
    o.speed = speed;
    memset(se, 0, sizeof *se);
    se->speed = speed;
    rb_stability *s = NULL;
    rb_error e2 = {RB_OK, ""};
    rb_status st = rb_stability_create(&t->p, &o, &s, &e2);
    if (st == RB_ERR_SINGULAR) {
        se->damping = se->decay = -INFINITY;
        se->frequency = NAN;
        se->max_ratio = INFINITY;
        se->verdict = RB_UNSTABLE;
        return RB_OK;
    }
    if (st != RB_OK) {
        if (err) *err = e2;
        return st;
    }
    const double wref = 1.0 / rb_params_time_scale(&t->p);
    const int n = rb_stability_count(s);
    se->damping = se->decay = INFINITY;
    se->frequency = NAN;
    se->max_ratio = -INFINITY;
    for (int k = 0; k < n; k++) {
        rb_eigenvalue ev;
        rb_stability_get(s, k, &ev);
        if (ev.rigid) continue;
        const double ratio = (ev.re - RB_STABILITY_ABS_TOL * wref) / ev.frequency;
        if (ratio > se->max_ratio) se->max_ratio = ratio;
        if (ev.frequency < cutoff) { /* the K lowest modes: below the open loop's cut-off */
            se->modes++;
            if (ev.damping_ratio < se->damping) {
                se->damping = ev.damping_ratio;
                se->frequency = ev.frequency;
            }
            if (-ev.re < se->decay) se->decay = -ev.re;
        }
    }
    se->verdict = rb_stability_verdict(s);
    rb_stability_destroy(s);
    if (se->modes == 0) {
        se->damping = se->decay = NAN;
        se->max_ratio = -INFINITY;
    }
    return RB_OK;
}

static rb_status evaluate(const rb_tune *t, const double *gains, rb_tune_eval *ev, rb_tune_speed_eval *per,
                          rb_error *err)
{
    rb_analysis_options o;
    apply_gains(t, gains, &o);
    ev->objective = INFINITY;
    ev->constraint = -INFINITY;
    ev->verdict = RB_STABLE;
    for (int k = 0; k < t->nspeeds; k++) {
        rb_tune_speed_eval se;
        rb_status st = eval_speed(t, &o, t->speeds[k], t->cutoff[k], &se, err);
        if (st != RB_OK) return st;
        const double f = t->objective == RB_TUNE_DECAY ? se.decay : se.damping;
        if (isnan(f) || isnan(ev->objective)) ev->objective = NAN;
        else if (f < ev->objective) ev->objective = f;
        if (se.max_ratio - RB_STABILITY_AXIS_TOL > ev->constraint) ev->constraint = se.max_ratio - RB_STABILITY_AXIS_TOL;
        if (se.verdict > ev->verdict) ev->verdict = se.verdict;
        if (per) per[k] = se;
    }
    return RB_OK;
}

rb_status rb_tune_evaluate(const rb_tune *t, const double *gains, rb_tune_eval *ev, rb_tune_speed_eval *per_speed,
                           rb_error *err)
{
    if (!t || !gains || !ev) return rb_error_set(err, RB_ERR_INVALID, "rb_tune_evaluate: NULL argument");
    if (!t->prepared) return rb_error_set(err, RB_ERR_INVALID, "tune: evaluate before rb_tune_prepare");
    for (int k = 0; k < t->ngains; k++)
        if (!isfinite(gains[k]))
            return rb_error_set(err, RB_ERR_RANGE, "tune: %s = %g is not finite", rb_tune_gain_name(t->gain[k]), gains[k]);
    return evaluate(t, gains, ev, per_speed, err);
}

/* ---- one start ------------------------------------------------------------------------------------- */

typedef struct run_ctx {
    const rb_tune *t;
    double g[RB_TUNE_MAX_GAINS];
    /* the last evaluation, shared by the objective and the constraint at the same point */
    double last_u[RB_TUNE_MAX_GAINS];
    int have_last;
    rb_tune_eval last;
    /* the best feasible point */
    int feasible;
    double best_f, best_g[RB_TUNE_MAX_GAINS];
    int evals;
    rb_status status;
    rb_error err;
} run_ctx;

/* Evaluates at u (scaled) unless it is the last point; 0, or -1 after a real failure. */
static int eval_at(run_ctx *c, const double *u)
{
    const rb_tune *t = c->t;
    if (c->have_last && memcmp(u, c->last_u, (size_t)t->ngains * sizeof *u) == 0) return 0;
    for (int k = 0; k < t->ngains; k++) {
        const double uk = fmin(1.0, fmax(0.0, u[k]));
        c->g[k] = t->lo[k] + uk * (t->hi[k] - t->lo[k]);
    }
    rb_status st = evaluate(t, c->g, &c->last, NULL, &c->err);
    if (st != RB_OK) {
        c->status = st;
        return -1;
    }
    memcpy(c->last_u, u, (size_t)t->ngains * sizeof *u);
    c->have_last = 1;
    c->evals++;
    if (!isfinite(c->last.objective)) { /* singular mass or no mode: an infeasible point */
        c->last.objective = -1.0;
        if (!(c->last.constraint > 0)) c->last.constraint = 1.0;
    }
    if (!isfinite(c->last.constraint)) c->last.constraint = c->last.constraint > 0 ? 1.0 : -1.0;
    if (c->last.constraint <= 0 && (!c->feasible || c->last.objective > c->best_f)) {
        c->feasible = 1;
        c->best_f = c->last.objective;
        memcpy(c->best_g, c->g, (size_t)t->ngains * sizeof *c->g);
    }
    return 0;
}

static double objective_fn(unsigned n, const double *u, double *grad, void *data)
{
    run_ctx *c = data;
    (void)n;
    (void)grad; /* derivative-free algorithms only */
    if (eval_at(c, u) != 0) return -HUGE_VAL;
    if (c->t->algorithm == RB_TUNE_COBYLA || c->last.constraint <= 0) return c->last.objective;
    /* penalty: below every feasible value (which is >= about -1e-7, or -1e-7 |lambda| for decay) */
    return fmin(c->last.objective, 0.0) - 1.0 - 100.0 * fmin(c->last.constraint, 1.0);
}

static double constraint_fn(unsigned n, const double *u, double *grad, void *data)
{
    run_ctx *c = data;
    (void)n;
    (void)grad;
    if (eval_at(c, u) != 0) return HUGE_VAL;
    return c->last.constraint;
}

/* nlopt_optimize does not stop on HUGE_VAL after a real failure: force the stop from here. */
typedef struct guard {
    run_ctx *c;
    nlopt_opt opt;
} guard;

static double objective_guard(unsigned n, const double *u, double *grad, void *data)
{
    guard *g = data;
    const double f = objective_fn(n, u, grad, g->c);
    if (g->c->status != RB_OK) nlopt_force_stop(g->opt);
    return f;
}

static double constraint_guard(unsigned n, const double *u, double *grad, void *data)
{
    guard *g = data;
    const double h = constraint_fn(n, u, grad, g->c);
    if (g->c->status != RB_OK) nlopt_force_stop(g->opt);
    return h;
}

rb_status rb_tune_run_start(const rb_tune *t, int i, rb_tune_result *r, rb_error *err)
{
    if (!t || !r) return rb_error_set(err, RB_ERR_INVALID, "rb_tune_run_start: NULL argument");
    if (!t->prepared) return rb_error_set(err, RB_ERR_INVALID, "tune: run before rb_tune_prepare");
    if (i < 0 || i >= t->starts)
        return rb_error_set(err, RB_ERR_RANGE, "tune: start %d: accepted 0 .. %d", i, t->starts - 1);
    const unsigned n = (unsigned)t->ngains;
    run_ctx *c = calloc(1, sizeof *c);
    if (!c) return rb_error_set(err, RB_ERR_NOMEM, "out of memory (tune start)");
    c->t = t;
    c->status = RB_OK;
    double u[RB_TUNE_MAX_GAINS], lb[RB_TUNE_MAX_GAINS], ub[RB_TUNE_MAX_GAINS], fval = 0;
    for (unsigned k = 0; k < n; k++) {
        u[k] = t->start_u[(size_t)i * n + k];
        lb[k] = 0.0;
        ub[k] = 1.0;
    }
    nlopt_opt opt = nlopt_create(nlopt_of(t->algorithm), n);
    if (!opt) {
        free(c);
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory (NLopt %s)", rb_tune_algorithm_name(t->algorithm));
    }
    guard gd = {c, opt};
    nlopt_result res = NLOPT_SUCCESS;
    if (nlopt_set_lower_bounds(opt, lb) < 0 || nlopt_set_upper_bounds(opt, ub) < 0 ||
        nlopt_set_max_objective(opt, objective_guard, &gd) < 0 || nlopt_set_xtol_rel(opt, t->xtol_rel) < 0 ||
        nlopt_set_xtol_abs1(opt, t->xtol_rel) < 0 || nlopt_set_maxeval(opt, t->max_evals) < 0 ||
        nlopt_set_initial_step1(opt, TUNE_INITIAL_STEP) < 0 ||
        (t->algorithm == RB_TUNE_COBYLA && nlopt_add_inequality_constraint(opt, constraint_guard, &gd, 0.0) < 0))
        res = NLOPT_OUT_OF_MEMORY;
    else
        res = nlopt_optimize(opt, u, &fval);
    nlopt_destroy(opt);

    rb_status st = RB_OK;
    if (c->status != RB_OK) {
        st = c->status;
        if (err) *err = c->err;
    } else if (res == NLOPT_OUT_OF_MEMORY) {
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (NLopt %s)", rb_tune_algorithm_name(t->algorithm));
    } else if (res == NLOPT_INVALID_ARGS) {
        st = rb_error_set(err, RB_ERR_INVALID, "NLopt %s: invalid arguments", rb_tune_algorithm_name(t->algorithm));
    }
    if (st == RB_OK) {
        memset(r, 0, sizeof *r);
        r->start = i;
        r->evaluations = c->evals;
        r->nlopt_result = (int)res;
        r->nlopt_result_name = nlopt_result_to_string(res);
        r->feasible = c->feasible;
        r->verdict = c->feasible ? RB_MARGINAL : RB_UNSTABLE; /* refined by rb_tune_pick */
        r->objective = c->feasible ? c->best_f : NAN;
        for (unsigned k = 0; k < n; k++) r->gains[k] = c->feasible ? c->best_g[k] : NAN;
    }
    free(c);
    return st;
}

/* ---- the best of the starts ------------------------------------------------------------------------- */

rb_status rb_tune_pick(const rb_tune *t, const rb_tune_result *starts, int n, rb_tune_result *best, rb_error *err)
{
    if (!t || !best || (!starts && n > 0)) return rb_error_set(err, RB_ERR_INVALID, "rb_tune_pick: NULL argument");
    if (!t->prepared) return rb_error_set(err, RB_ERR_INVALID, "tune: pick before rb_tune_prepare");
    long total = 0;
    for (int k = 0; k < n; k++) total += starts[k].evaluations;
    unsigned char *tried = calloc((size_t)(n > 0 ? n : 1), 1);
    if (!tried) return rb_error_set(err, RB_ERR_NOMEM, "out of memory (tune)");
    rb_status st = RB_ERR_NOCONV;
    for (;;) {
        int b = -1;
        for (int k = 0; k < n; k++)
            if (!tried[k] && starts[k].feasible && (b < 0 || starts[k].objective > starts[b].objective)) b = k;
        if (b < 0) break;
        tried[b] = 1;
        rb_tune_eval ev;
        rb_status s2 = evaluate(t, starts[b].gains, &ev, NULL, err);
        if (s2 != RB_OK) {
            st = s2;
            break;
        }
        if (ev.verdict != RB_UNSTABLE) { /* the verdict re-check */
            *best = starts[b];
            best->objective = ev.objective;
            best->verdict = ev.verdict;
            best->evaluations = (int)(total > 2147483647L ? 2147483647L : total);
            st = RB_OK;
            break;
        }
    }
    free(tried);
    if (st == RB_ERR_NOCONV)
        rb_error_set(err, RB_ERR_NOCONV,
                     "tune: none of the %d starts found gains within the bounds for which the closed loop is "
                     "not unstable at every speed",
                     n);
    return st;
}

rb_status rb_tune_run(rb_tune *t, rb_progress_fn progress, void *user, rb_tune_result *best, rb_error *err)
{
    if (!t || !best) return rb_error_set(err, RB_ERR_INVALID, "rb_tune_run: NULL argument");
    rb_status st = t->prepared ? RB_OK : rb_tune_prepare(t, err);
    if (st != RB_OK) return st;
    rb_tune_result *r = calloc((size_t)t->starts, sizeof *r);
    if (!r) return rb_error_set(err, RB_ERR_NOMEM, "out of memory (tune, %d starts)", t->starts);
    for (int k = 0; k < t->starts && st == RB_OK; k++) {
        st = rb_tune_run_start(t, k, &r[k], err);
        if (st == RB_OK && progress && progress(user, (double)(k + 1) / t->starts) != 0)
            st = rb_error_set(err, RB_ERR_CANCELLED, "tune: cancelled after start %d of %d", k + 1, t->starts);
    }
    if (st == RB_OK) st = rb_tune_pick(t, r, t->starts, best, err);
    free(r);
    return st;
}

/* ---- edges of the objective ---------------------------------------------------------------- */

/* Smallest relative separation of two judged eigenvalues of s (a pair from its own conjugate:
   2 Im/|lambda|; two real roots: |difference| / the larger); +inf when none are close. */
static double judged_separation(const rb_stability *s, double cutoff)
{
    double sep = INFINITY;
    const int n = rb_stability_count(s);
    for (int i = 0; i < n; i++) {
        rb_eigenvalue a;
        rb_stability_get(s, i, &a);
        if (a.rigid || !(a.frequency < cutoff)) continue;
        if (a.im != 0.0) {
            sep = fmin(sep, 2.0 * a.im / a.frequency);
            continue;
        }
        for (int j = i + 1; j < n; j++) {
            rb_eigenvalue b;
            rb_stability_get(s, j, &b);
            if (b.rigid || b.im != 0.0 || !(b.frequency < cutoff)) continue;
            sep = fmin(sep, fabs(a.re - b.re) / fmax(a.frequency, b.frequency));
        }
    }
    return sep;
}

rb_status rb_tune_edge(const rb_tune *t, const double *gains, double *separation, double *speed, rb_error *err)
{
    if (!t || !gains || !separation) return rb_error_set(err, RB_ERR_INVALID, "rb_tune_edge: NULL argument");
    if (!t->prepared) return rb_error_set(err, RB_ERR_INVALID, "tune: edge before rb_tune_prepare");
    rb_analysis_options o;
    apply_gains(t, gains, &o);
    *separation = INFINITY;
    if (speed) *speed = NAN;
    for (int k = 0; k < t->nspeeds; k++) {
        o.speed = t->speeds[k];
        rb_stability *s = NULL;
        rb_status st = rb_stability_create(&t->p, &o, &s, err);
        if (st != RB_OK) return st;
        const double sep = judged_separation(s, t->cutoff[k]);
        rb_stability_destroy(s);
        if (sep < *separation) {
            *separation = sep;
            if (speed) *speed = t->speeds[k];
        }
    }
    return RB_OK;
}
