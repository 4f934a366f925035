/*
 * Closed-loop stability about the steady spin. With x = [q; w], the linearised equations
 * M a + B w + A q = 0 (controllers included) give x' = J x, J = [0 I; -M^{-1}A -M^{-1}B].
 * The eigenvalues of J are computed as lambda = sigma + 1/mu from the eigenvalues mu of
 * (J - sigma I)^{-1} (LAPACK dgetrf/dgetri, dgeev), with a real shift sigma below the lowest
 * frequency: the low modes, whose small damping decides the verdict, then carry errors relative
 * to themselves instead of to the highest finite-element frequency.
 * Verdict: unstable if some Re(lambda) > tol |lambda|, marginal if none but some
 * |Re(lambda)| <= tol |lambda| (undamped modes, the rigid hub rotation), stable otherwise;
 * tol = 1e-7.
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "control/linear.h"
#include "control/sampled.h"
#include "dynamics/analysis_options.h"
#include "core/error.h"
#include "fe/assembly.h"


struct rb_stability {
    int n;
    rb_eigenvalue *ev;
    rb_verdict verdict;
    int least;
    double inertia;
    double sample_time; /* > 0: the eigenvalues are ln(z) / T of the sampled-data loop */
};

const char *rb_verdict_name(rb_verdict v)
{
    switch (v) {
    case RB_STABLE: return "stable";
    case RB_MARGINAL: return "marginal";
    case RB_UNSTABLE: return "unstable";
    }
    return "unknown";
}

void rb_stability_destroy(rb_stability *s)
{
    if (!s) return;
    free(s->ev);
    free(s);
}
int rb_stability_count(const rb_stability *s) { return s ? s->n : 0; }
rb_verdict rb_stability_verdict(const rb_stability *s) { return s ? s->verdict : RB_UNSTABLE; }
int rb_stability_least_damped(const rb_stability *s) { return s ? s->least : -1; }

int rb_stability_least_damped_lowest(const rb_stability *s, int k)
{
    if (!s || k < 1) return -1;
    int least = -1, seen = 0;
    for (int i = 0; i < s->n && seen < k; i++) { /* sorted by frequency */
        if (s->ev[i].rigid) continue;
        seen++;
        if (least < 0 || s->ev[i].damping_ratio < s->ev[least].damping_ratio) least = i;
    }
    return least;
}
double rb_stability_effective_inertia(const rb_stability *s) { return s ? s->inertia : NAN; }
double rb_stability_sample_time(const rb_stability *s) { return s ? s->sample_time : NAN; }

rb_status rb_stability_get(const rb_stability *s, int i, rb_eigenvalue *out)
{
    if (!s || !out) return RB_ERR_INVALID;
    if (i < 0 || i >= s->n) return RB_ERR_RANGE;
    *out = s->ev[i];
    return RB_OK;
}

static int by_frequency(const void *a, const void *b)
{
    const rb_eigenvalue *x = a, *y = b;
    if (x->frequency < y->frequency) return -1;
    if (x->frequency > y->frequency) return 1;
    return (x->re > y->re) - (x->re < y->re);
}

/* sorts by frequency, sets the verdict and the least damped non-rigid eigenvalue */
static void classify(rb_stability *s, double wref)
{
    qsort(s->ev, (size_t)s->n, sizeof *s->ev, by_frequency);
    s->verdict = RB_STABLE;
    s->least = -1;
    for (int k = 0; k < s->n; k++) {
        const rb_eigenvalue *e = &s->ev[k];
        const double tol = RB_STABILITY_AXIS_TOL * e->frequency + RB_STABILITY_ABS_TOL * wref;
        if (e->re > tol) s->verdict = RB_UNSTABLE;
        else if (e->re >= -tol && s->verdict == RB_STABLE) s->verdict = RB_MARGINAL;
        if (!e->rigid && (s->least < 0 || e->damping_ratio < s->ev[s->least].damping_ratio)) s->least = k;
    }
}

static rb_status stability_sampled(const rb_params *p, const rb_sim_options *o, rb_stability **out, rb_error *err);

/* |lambda - sigma| of entry k */
static double shifted_mag(const double *re, const double *im, int k, double sigma) { return hypot(re[k] - sigma, im[k]); }

static int by_magnitude(const void *a, const void *b)
{
    const double *x = a, *y = b, mx = hypot(x[0], x[1]), my = hypot(y[0], y[1]);
    return (mx > my) - (mx < my);
}

/*
 * The shifted inverse gives lambda - sigma = 1/mu with an absolute error in mu of ~ eps max|mu|,
 * i.e. a relative error in lambda of ~ eps |lambda - sigma| / d (d = the smallest |lambda - sigma|):
 * exact for the low modes, but eigenvalues beyond ~ d / eps are not resolved at all. Stiff Rayleigh
 * damping (beam.damping_stiffness) puts roots near -b omega^2 (1e15 1/s for b = 1e5 s at 20
 * elements), whose sign came out wrong ("unstable"). When the spread exceeds 1e6, the eigenvalues
 * of F itself are computed too (error relative to ||F||: exact at the top) and each end of the
 * spectrum is taken from the solve that resolves it, split at sqrt(d lambda_max); the count is kept.
 */
static rb_status resolve_fast(const double *F, int n2, double sigma, double *re, double *im, rb_error *err)
{
    double dmin = INFINITY, dmax = 0.0;
    for (int k = 0; k < n2; k++) {
        const double m = shifted_mag(re, im, k, sigma);
        dmin = fmin(dmin, m);
        dmax = fmax(dmax, m);
    }
    if (!(dmax > 1e6 * dmin)) return RB_OK;
    double *A = malloc((size_t)n2 * n2 * sizeof *A), *pr = malloc((size_t)4 * n2 * sizeof *pr);
    if (!A || !pr) {
        free(A);
        free(pr);
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory (stability, %d states)", n2);
    }
    double *dr = pr + 2 * n2, *di = pr + 3 * n2;
    memcpy(A, F, (size_t)n2 * n2 * sizeof *A);
    rb_status st = RB_OK;
    if (LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', n2, A, n2, dr, di, NULL, 1, NULL, 1) != 0) {
        st = rb_error_set(err, RB_ERR_LAPACK, "closed-loop eigenvalue computation failed (direct)");
    } else {
        double lmax = 0.0;
        for (int k = 0; k < n2; k++) lmax = fmax(lmax, hypot(dr[k], di[k]));
        const double split = sqrt(dmin * lmax);
        int j = 0; /* the low end from the shifted inverse, the rest from the direct solve */
        for (int k = 0; k < n2; k++)
            if (hypot(re[k], im[k]) <= split) pr[2 * j] = re[k], pr[2 * j + 1] = im[k], j++;
        double *top = A; /* the direct eigenvalues, by magnitude */
        for (int k = 0; k < n2; k++) top[2 * k] = dr[k], top[2 * k + 1] = di[k];
        qsort(top, (size_t)n2, 2 * sizeof *top, by_magnitude);
        for (int k = j; k < n2; k++) pr[2 * k] = top[2 * k], pr[2 * k + 1] = top[2 * k + 1];
        for (int k = 0; k < n2; k++) re[k] = pr[2 * k], im[k] = pr[2 * k + 1];
    }
    free(A);
    free(pr);
    return st;
}

/* lambda = sigma + 1/mu from the eigenvalues mu of (F - sigma I)^-1, the fast end resolved, into s. */
static rb_status store_eigenvalues(rb_stability *s, const double *F, int n2, double sigma, double *wr, double *wi,
                                   double wref, rb_error *err)
{
    for (int k = 0; k < n2; k++) {
        const double m2 = wr[k] * wr[k] + wi[k] * wi[k];
        wr[k] = sigma + wr[k] / m2;
        wi[k] = -wi[k] / m2;
    }
    rb_status st = resolve_fast(F, n2, sigma, wr, wi, err);
    if (st != RB_OK) return st;
    for (int k = 0; k < n2; k++) {
        const double re = wr[k], im = wi[k];
        /* a pair split off the real axis by round-off (a cluster of overdamped roots): two real
           roots, both kept; otherwise one entry per conjugate pair */
        if (im < -1e-12 * wref) continue;
        rb_eigenvalue *e = &s->ev[s->n];
        e->re = re;
        e->im = fabs(im) < 1e-12 * wref ? 0.0 : im;
        e->frequency = hypot(re, im);
        e->rigid = e->frequency < 1e-6 * wref;
        e->damping_ratio = e->frequency > 0 ? -re / e->frequency : 0.0;
        s->n++;
    }
    classify(s, wref);
    return RB_OK;
}

rb_status rb_stability_create(const rb_params *p, const rb_analysis_options *a, rb_stability **out, rb_error *err)
{
    if (!out || !p || !a) return rb_error_set(err, RB_ERR_INVALID, "rb_stability_create: NULL argument");
    *out = NULL;
    rb_sim_options so;
    rb_status st = rb_analysis_sim_options(a, &so, err);
    if (st != RB_OK) return st;
    const rb_sim_options *o = &so;
    if (o->control.sample_time > 0 && (o->control.ppf_enabled || o->control.mef_enabled))
        return stability_sampled(p, o, out, err);
    rb_linear *l = NULL;
    st = rb_linear_create(p, o, &l, err);
    if (st != RB_OK) return st;
    const int N = l->N, n2 = 2 * N;
    rb_stability *s = calloc(1, sizeof *s);
    double *F = malloc((size_t)n2 * n2 * sizeof *F); /* x' = F x, x = [q; w] */
    double *J = malloc((size_t)n2 * n2 * sizeof *J);
    double *wr = malloc((size_t)n2 * sizeof *wr), *wi = malloc((size_t)n2 * sizeof *wi);
    lapack_int *ipiv = malloc((size_t)n2 * sizeof *ipiv);
    if (!s || !F || !J || !wr || !wi || !ipiv) {
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (stability, %d states)", n2);
        goto done;
    }
    const int info = rb_linear_state_space(l, NULL, 0, F, NULL);
    if (info == RB_LINEAR_NOMEM) {
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (stability, closed-loop mass matrix of order %d)", N);
        goto done;
    }
    if (info != 0) {
        st = rb_error_set(err, RB_ERR_SINGULAR, "the closed-loop mass matrix is singular (a controller gain sits "
                                              "exactly on the effective-inertia bound)");
        goto done;
    }
    const double wref = 1.0 / rb_params_time_scale(p);
    double sigma = -0.3183 * wref;
    for (int attempt = 0; attempt < 4; attempt++, sigma *= 1.7) {
        memcpy(J, F, (size_t)n2 * n2 * sizeof *J);
        for (int i = 0; i < n2; i++) J[(size_t)i * n2 + i] -= sigma;
        if (LAPACKE_dgetrf(LAPACK_ROW_MAJOR, n2, n2, J, n2, ipiv) != 0) continue;
        if (LAPACKE_dgetri(LAPACK_ROW_MAJOR, n2, J, n2, ipiv) != 0) continue;
        if (LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', n2, J, n2, wr, wi, NULL, 1, NULL, 1) != 0) continue;
        st = RB_OK;
        goto have;
    }
    st = rb_error_set(err, RB_ERR_LAPACK, "closed-loop eigenvalue computation failed");
    goto done;
have:
    s->ev = malloc((size_t)n2 * sizeof *s->ev);
    if (!s->ev) {
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory");
        goto done;
    }
    if ((st = store_eigenvalues(s, F, n2, sigma, wr, wi, wref, err)) != RB_OK) goto done;
    s->inertia = l->hub_schur;
done:
    free(F);
    free(J);
    free(wr);
    free(wi);
    free(ipiv);
    rb_linear_destroy(l);
    if (st != RB_OK) {
        rb_stability_destroy(s);
        return st;
    }
    *out = s;
    return RB_OK;
}

/*
 * The digital loop: eigenvalues z of its one-period map (sampled_stability.c), reported as the
 * equivalent continuous eigenvalues lambda = ln(z) / T (principal branch: frequencies folded into
 * [0, pi/T]; |z| < 1 <=> Re lambda < 0), so that the verdict and damping ratios read as for the
 * ideal loop. Eigenvalues z = 0 (|z| < 1e-14: states of the delay line that only pass values on)
 * are left out. The effective hub inertia is that of the ideal loop (it bounds g3 there).
 */
static rb_status stability_sampled(const rb_params *p, const rb_sim_options *o, rb_stability **out, rb_error *err)
{
    const double T = o->control.sample_time, wref = 1.0 / rb_params_time_scale(p);
    rb_linear *l = NULL;
    rb_status st = rb_linear_create(p, o, &l, err);
    if (st != RB_OK) return st;
    const double inertia = l->hub_schur;
    rb_linear_destroy(l);
    int nz = 0;
    double *zr = NULL, *zi = NULL;
    st = rb_sampled_eigenvalues(p, o, &nz, &zr, &zi, err);
    if (st != RB_OK) return st;
    rb_stability *s = calloc(1, sizeof *s);
    if (s) s->ev = malloc((size_t)nz * sizeof *s->ev);
    if (!s || !s->ev) {
        free(zr);
        free(zi);
        rb_stability_destroy(s);
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory");
    }
    for (int k = 0; k < nz; k++) {
        if (zi[k] < 0) continue; /* one per conjugate pair */
        const double mag = hypot(zr[k], zi[k]);
        if (mag < 1e-14) continue; /* a pure delay state (z = 0, lambda = -inf): nothing to report */
        rb_eigenvalue *e = &s->ev[s->n];
        e->re = log(mag) / T;
        e->im = zi[k] == 0.0 && zr[k] > 0 ? 0.0 : atan2(zi[k], zr[k]) / T;
        if (fabs(e->im) < 1e-12 * wref) e->im = 0.0;
        e->frequency = hypot(e->re, e->im);
        e->rigid = e->frequency < 1e-6 * wref;
        e->damping_ratio = e->frequency > 0 ? -e->re / e->frequency : 0.0;
        s->n++;
    }
    free(zr);
    free(zi);
    classify(s, wref);
    s->inertia = inertia;
    s->sample_time = T;
    *out = s;
    return RB_OK;
}

static rb_status verdict_at(const rb_params *p, const rb_analysis_options *o, double g3, rb_verdict *v,
                            rb_error *err)
{
    rb_analysis_options oo = *o;
    oo.control.mef_g3 = g3;
    rb_stability *s = NULL;
    rb_status st = rb_stability_create(p, &oo, &s, err);
    if (st == RB_OK) *v = rb_stability_verdict(s);
    else if (st == RB_ERR_SINGULAR) { /* singular closed-loop mass: exactly on the bound, count as unstable */
        *v = RB_UNSTABLE;
        st = RB_OK;
    }
    rb_stability_destroy(s);
    return st;
}

rb_status rb_stability_largest_g3(const rb_params *p, const rb_analysis_options *o, double g3_max, double *g3,
                                  rb_error *err)
{
    if (!p || !o || !g3) return rb_error_set(err, RB_ERR_INVALID, "rb_stability_largest_g3: NULL argument");
    if (!o->control.mef_enabled) return rb_error_set(err, RB_ERR_INVALID, "largest g3: MEF is not enabled");
    if (!(g3_max >= 0) || !isfinite(g3_max)) return rb_error_set(err, RB_ERR_RANGE, "largest g3: bad upper end %g", g3_max);
    rb_verdict v;
    rb_status st = verdict_at(p, o, g3_max, &v, err);
    if (st != RB_OK) return st;
    if (v != RB_UNSTABLE) {
        *g3 = g3_max;
        return RB_OK;
    }
    st = verdict_at(p, o, 0.0, &v, err);
    if (st != RB_OK) return st;
    if (v == RB_UNSTABLE) { /* a finding, not an error: no g3 in [0, g3_max] is stable */
        *g3 = NAN;
        return RB_OK;
    }
    double lo = 0.0, hi = g3_max;
    while (hi - lo > 1e-6 * hi) {
        const double mid = 0.5 * (lo + hi);
        st = verdict_at(p, o, mid, &v, err);
        if (st != RB_OK) return st;
        if (v == RB_UNSTABLE) hi = mid;
        else lo = mid;
    }
    *g3 = lo;
    return RB_OK;
}

/*
 * The modes judged by "the K lowest": every closed-loop eigenvalue below a cut-off frequency that
 * is fixed by the open loop (no gains), not a count of closed-loop eigenvalues. A count switches
 * where two real roots merge into a complex pair (two entries become one and the next mode enters
 * the set: the objective of rb_tune jumped there) and where overdamped modes put slow real roots
 * at the bottom of the list. Below a fixed cut-off a merger is continuous: a real root has
 * zeta = -Re/|lambda| = 1, as the pair has just after merging.
 *
 * Open-loop modes, ascending: the rigid hub (when MEF frees it; frequency 0), the PPF filter
 * (omega_f), and the undamped modes of the beam (free hub with MEF, else clamped; the model of
 * o at the speed of o). With f_K, f_{K+1} the K-th and (K+1)-th: cut-off sqrt(f_K f_{K+1}) (the
 * geometric middle of the gap), f_{K+1} / 2 when f_K = 0.
 */
static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

rb_status rb_stability_mode_cutoff(const rb_params *p, const rb_analysis_options *o, int k, double *cutoff,
                                   rb_error *err)
{
    if (!p || !o || !cutoff) return rb_error_set(err, RB_ERR_INVALID, "rb_stability_mode_cutoff: NULL argument");
    if (k < 1) return rb_error_set(err, RB_ERR_RANGE, "judged modes K = %d: accepted >= 1", k);
    rb_status st = rb_analysis_options_check(o, err);
    if (st != RB_OK) return st;
    const int mef = o->control.mef_enabled, ppf = o->control.ppf_enabled;
    double f[RB_STABILITY_CUTOFF_MAX + 3];
    int nf = 0;
    if (k > RB_STABILITY_CUTOFF_MAX) k = RB_STABILITY_CUTOFF_MAX;
    if (mef) f[nf++] = 0.0;
    if (ppf) f[nf++] = o->control.ppf_frequency;
    rb_params pp = *p;
    st = ppf ? rb_fe_patch_params(p, o->control.ppf_patch_length, &pp, err) : RB_OK;
    rb_modal_options mo;
    rb_modal_options_default(&mo);
    mo.hub = mef ? RB_HUB_FREE : RB_HUB_CLAMPED;
    mo.model = o->model;
    mo.count = k + 1 < 2 * pp.elements ? k + 1 : 2 * pp.elements; /* at most the transverse DOFs */
    rb_modal *m = NULL;
    if (st == RB_OK) st = rb_modal_create(&pp, &mo, &m, err);
    if (st == RB_OK) st = rb_modal_solve(m, fabs(o->speed), f + nf, NULL, NULL, err);
    if (st == RB_OK) nf += mo.count;
    rb_modal_destroy(m);
    if (st != RB_OK) return st;
    qsort(f, (size_t)nf, sizeof *f, cmp_double);
    if (nf <= k) *cutoff = INFINITY;
    else *cutoff = f[k - 1] > 0.0 ? sqrt(f[k - 1] * f[k]) : 0.5 * f[k];
    return RB_OK;
}

int rb_stability_least_damped_below(const rb_stability *s, double cutoff)
{
    if (!s || !(cutoff > 0)) return -1;
    int least = -1;
    for (int i = 0; i < s->n && s->ev[i].frequency < cutoff; i++) { /* sorted by frequency */
        if (s->ev[i].rigid) continue;
        if (least < 0 || s->ev[i].damping_ratio < s->ev[least].damping_ratio) least = i;
    }
    return least;
}
