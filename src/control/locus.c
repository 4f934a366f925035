/*
 * Root loci: the closed-loop eigenvalues (rb_stability_create: the ideal loop's lambda, or
 * ln(z)/T of a digital loop, so that a crossing of the unit circle is a crossing of Re = 0 here
 * too) of the K lowest-frequency non-rigid modes as one key varies, and the values at which the
 * loop changes between not unstable and unstable, located by bisection on the key.
 *
 * Tracking by eigenvector continuity: at each value the right eigenvectors of the closed loop
 * (dgeev of x' = F x for the ideal loop, of the one-period map Z for a digital one) are matched
 * to rb_stability's eigenvalues (nearest eigenvalue, or nearest z = e^{lambda T}); branch b at
 * point j + 1 is the candidate (among the 2K + 2 lowest) whose displacement part phi (the q
 * entries) has the largest MAC |phi_b^H phi|^2 / (|phi_b|^2 |phi|^2) with branch b's at point j
 * (greedy, best pair first; ties by the distance to the eigenvalue's linear prediction). Where
 * the vectors are not comparable (the DOF count changes with the key, or none could be
 * computed) the step falls back to eigenvalue continuity (nearest to the prediction).
 * A singular closed-loop mass matrix (RB_ERR_SINGULAR: MEF's g3 exactly on the bound) counts as
 * unstable in the bisection. At each change of the verdict the crossing branch is the one whose
 * real part changes sign between the two points (else the one nearest to the rightmost
 * eigenvalue at the unstable end of the bisection), and the crossing eigenvalue's imaginary
 * part is that rightmost eigenvalue's (ln(z)/T for a digital loop: the angle of z over T).
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "control/linear.h"
#include "control/sampled.h"
#include "core/error.h"
#include "rotbeam.h"

#define MAXK 64
#define MAXC (2 * MAXK + 2)

struct rb_locus {
    int n, modes, ncross;
    double *values;    /* n */
    double *re, *im;   /* n x modes, NaN where a point has fewer modes */
    rb_verdict *verdict; /* n */
    double *mac;       /* n x modes: MAC with the branch at the point before (NaN: by eigenvalue) */
    double *cross;     /* ncross values */
    int *cross_dir;    /* +1: unstable above the value, -1: unstable below */
    int *cross_branch; /* the crossing branch, -1: none of the tracked ones */
    double *cross_re, *cross_im; /* the rightmost eigenvalue just past the boundary [1/s] */
};

void rb_locus_destroy(rb_locus *l)
{
    if (!l) return;
    free(l->values);
    free(l->re);
    free(l->im);
    free(l->verdict);
    free(l->mac);
    free(l->cross);
    free(l->cross_dir);
    free(l->cross_branch);
    free(l->cross_re);
    free(l->cross_im);
    free(l);
}

int rb_locus_point_count(const rb_locus *l) { return l ? l->n : 0; }
int rb_locus_mode_count(const rb_locus *l) { return l ? l->modes : 0; }
int rb_locus_crossing_count(const rb_locus *l) { return l ? l->ncross : 0; }

rb_status rb_locus_get(const rb_locus *l, int point, int mode, double *value, double *re, double *im,
                       rb_verdict *verdict)
{
    if (!l) return RB_ERR_INVALID;
    if (point < 0 || point >= l->n || mode < 0 || mode >= l->modes) return RB_ERR_RANGE;
    if (value) *value = l->values[point];
    if (re) *re = l->re[(size_t)point * l->modes + mode];
    if (im) *im = l->im[(size_t)point * l->modes + mode];
    if (verdict) *verdict = l->verdict[point];
    return RB_OK;
}

rb_status rb_locus_crossing(const rb_locus *l, int i, double *value, int *unstable_above)
{
    if (!l) return RB_ERR_INVALID;
    if (i < 0 || i >= l->ncross) return RB_ERR_RANGE;
    if (value) *value = l->cross[i];
    if (unstable_above) *unstable_above = l->cross_dir[i] > 0;
    return RB_OK;
}

rb_status rb_locus_crossing_mode(const rb_locus *l, int i, int *branch, double *re, double *im)
{
    if (!l) return RB_ERR_INVALID;
    if (i < 0 || i >= l->ncross) return RB_ERR_RANGE;
    if (branch) *branch = l->cross_branch[i];
    if (re) *re = l->cross_re[i];
    if (im) *im = l->cross_im[i];
    return RB_OK;
}

double rb_locus_mac(const rb_locus *l, int point, int mode)
{
    if (!l || point < 0 || point >= l->n || mode < 0 || mode >= l->modes) return NAN;
    return l->mac[(size_t)point * l->modes + mode];
}

/* one value of the key: verdict, up to m lowest non-rigid eigenvalues (im >= 0), their q-part
   eigenvectors (nq each; nq = 0: none) */
typedef struct point {
    rb_verdict v;
    int cnt, nq;
    double complex ev[MAXC];
    double complex *vec; /* cnt x nq */
} point;

/* right eigenvectors of the real n x n matrix A (destroyed): w (n) and V (n x n, complex) */
static int eigvectors(int n, double *A, double complex *w, double complex *V)
{
    double *wr = malloc((size_t)n * sizeof *wr), *wi = malloc((size_t)n * sizeof *wi);
    double *vr = malloc((size_t)n * n * sizeof *vr);
    int info = -1;
    if (wr && wi && vr) info = (int)LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'V', n, A, n, wr, wi, NULL, 1, vr, n);
    for (int j = 0; info == 0 && j < n; j++) {
        w[j] = wr[j] + I * wi[j];
        for (int i = 0; i < n; i++) {
            const double a = vr[(size_t)i * n + j];
            if (wi[j] > 0) V[(size_t)i * n + j] = a + I * vr[(size_t)i * n + j + 1];
            else if (wi[j] < 0) V[(size_t)i * n + j] = vr[(size_t)i * n + j - 1] - I * a;
            else V[(size_t)i * n + j] = a;
        }
    }
    free(wr);
    free(wi);
    free(vr);
    return info;
}

/* the matrix whose eigenvectors the loop's are (F, or Z for a digital loop), n x n malloc'ed */
static double *loop_matrix(const rb_params *p, const rb_sim_options *o, int *n, int *nq, double *T)
{
    const int sampled = o->control.sample_time > 0 && (o->control.ppf_enabled || o->control.mef_enabled);
    rb_linear *l = NULL;
    double *A = NULL;
    *T = sampled ? o->control.sample_time : 0.0;
    if (rb_linear_create_ex(p, o, sampled, &l, NULL) != RB_OK) return NULL;
    *nq = l->N;
    if (!sampled) {
        *n = 2 * l->N;
        A = malloc((size_t)*n * *n * sizeof *A);
        if (A && rb_linear_state_space(l, NULL, 0, A, NULL) != 0) {
            free(A);
            A = NULL;
        }
    } else {
        sampled_loop s;
        if (rb_sampled_loop_build(&s, l, RB_EVENT_TOL * o->duration, NULL, 0, NULL) == RB_OK) {
            *n = s.nz;
            A = calloc((size_t)s.nz * s.nz, sizeof *A);
            if (A && rb_sampled_closed_loop_map(&s, A, NULL) != RB_OK) {
                free(A);
                A = NULL;
            }
        }
        rb_sampled_loop_release(&s);
    }
    rb_linear_destroy(l);
    return A;
}

/* pt->vec: for each eigenvalue the q part of the eigenvector whose eigenvalue is nearest
   (nq = 0 when they cannot be computed: the tracking then goes by eigenvalue) */
static void point_vectors(const rb_params *p, const rb_sim_options *o, point *pt)
{
    int n = 0, nq = 0;
    double T;
    double *A = pt->cnt > 0 ? loop_matrix(p, o, &n, &nq, &T) : NULL;
    double complex *w = A ? malloc((size_t)n * sizeof *w) : NULL, *V = A ? malloc((size_t)n * n * sizeof *V) : NULL;
    pt->nq = 0;
    if (w && V && eigvectors(n, A, w, V) == 0 && (pt->vec = malloc((size_t)pt->cnt * nq * sizeof *pt->vec))) {
        pt->nq = nq;
        for (int c = 0; c < pt->cnt; c++) {
            const double complex target = T > 0 ? cexp(pt->ev[c] * T) : pt->ev[c];
            int best = 0;
            for (int j = 1; j < n; j++)
                if (cabs(w[j] - target) < cabs(w[best] - target)) best = j;
            for (int i = 0; i < nq; i++) pt->vec[(size_t)c * nq + i] = V[(size_t)i * n + best];
        }
    }
    free(A);
    free(w);
    free(V);
}

/* the closed loop at one value (vectors: also the eigenvectors) */
static rb_status point_at(rb_locus_setup_fn setup, void *user, double value, int m, int vectors, point *pt,
                          rb_error *err)
{
    rb_params p;
    rb_sim_options o;
    pt->cnt = pt->nq = 0;
    pt->vec = NULL;
    rb_status st = setup(user, value, &p, &o, err);
    if (st != RB_OK) return st;
    rb_stability *s = NULL;
    st = rb_stability_create(&p, &o, &s, err);
    if (st == RB_ERR_SINGULAR) {
        pt->v = RB_UNSTABLE;
        return RB_OK;
    }
    if (st != RB_OK) return st;
    pt->v = rb_stability_verdict(s);
    for (int k = 0; k < rb_stability_count(s) && pt->cnt < m; k++) {
        rb_eigenvalue e;
        rb_stability_get(s, k, &e);
        if (!e.rigid) pt->ev[pt->cnt++] = e.re + I * e.im;
    }
    rb_stability_destroy(s);
    if (vectors) point_vectors(&p, &o, pt);
    return RB_OK;
}

static double mac(const double complex *a, const double complex *b, int n)
{
    double complex ab = 0;
    double aa = 0, bb = 0;
    for (int i = 0; i < n; i++) {
        ab += conj(a[i]) * b[i];
        aa += creal(a[i] * conj(a[i]));
        bb += creal(b[i] * conj(b[i]));
    }
    return aa > 0 && bb > 0 ? creal(ab * conj(ab)) / (aa * bb) : 0.0;
}

/* greedy assignment of the candidates of pt to the K branches: by the largest MAC with the
   branch vectors bv (K x nq; NULL: by eigenvalue), ties and fallback by the distance to pred */
static void assign(const double complex *pred, int K, const point *pt, const double complex *bv, int *pick,
                   double *macs)
{
    int used[MAXC] = {0}, done[MAXK] = {0};
    for (int b = 0; b < K; b++) {
        pick[b] = -1;
        macs[b] = NAN;
    }
    for (int round = 0; round < K && round < pt->cnt; round++) {
        double best = -INFINITY, bestd = INFINITY;
        int bb = -1, bc = -1;
        for (int b = 0; b < K; b++)
            for (int k = 0; k < pt->cnt && !done[b]; k++) {
                if (used[k] || isnan(creal(pred[b]))) continue;
                const double d = cabs(pt->ev[k] - pred[b]);
                const double score = bv ? mac(bv + (size_t)b * pt->nq, pt->vec + (size_t)k * pt->nq, pt->nq) : -d;
                if (score > best + 1e-12 || (fabs(score - best) <= 1e-12 && d < bestd)) {
                    best = score;
                    bestd = d;
                    bb = b;
                    bc = k;
                }
            }
        if (bb < 0) break;
        pick[bb] = bc;
        if (bv) macs[bb] = best;
        used[bc] = done[bb] = 1;
    }
}

/* bisection on the verdict between values a (verdict va) and b; *x the last value on the
   not-unstable side, *xu the first on the unstable side */
static rb_status bisect(rb_locus_setup_fn setup, void *user, double a, rb_verdict va, double b, double *x,
                        double *xu, rb_error *err)
{
    const int ua = va == RB_UNSTABLE;
    while (fabs(b - a) > 1e-7 * fmax(fabs(a), fabs(b))) {
        const double mid = 0.5 * (a + b);
        point pt;
        rb_status st = point_at(setup, user, mid, 0, 0, &pt, err);
        if (st != RB_OK) return st;
        if ((pt.v == RB_UNSTABLE) == ua) a = mid;
        else b = mid;
    }
    *x = ua ? b : a;
    *xu = ua ? a : b;
    return RB_OK;
}

/* the prediction of branch b at point j from the points before */
static double complex predict(const rb_locus *l, int j, int b, const point *pt)
{
    const int K = l->modes;
    const size_t at = (size_t)j * K + b;
    if (j == 0) return b < pt->cnt ? pt->ev[b] : NAN;
    const double complex p1 = l->re[at - K] + I * l->im[at - K];
    if (j == 1) return p1;
    const double complex p0 = l->re[at - 2 * K] + I * l->im[at - 2 * K];
    const double t = (l->values[j] - l->values[j - 1]) / (l->values[j - 1] - l->values[j - 2]);
    return isnan(creal(p0)) ? p1 : p1 + t * (p1 - p0);
}

/* stores point j's assignment; bv (K x nq) takes the branches' vectors; returns 1 when the
   point differs from point 0 */
static int store(rb_locus *l, int j, const point *pt, const int *pick, const double *macs, double complex *bv,
                 int *bv_ok)
{
    const int K = l->modes;
    int differs = j > 0 && l->verdict[j] != l->verdict[0];
    for (int b = 0; b < K; b++) {
        const size_t at = (size_t)j * K + b;
        const double complex e = pick[b] >= 0 ? pt->ev[pick[b]] : NAN;
        l->re[at] = creal(e);
        l->im[at] = cimag(e);
        l->mac[at] = macs[b];
        if (j > 0 && (l->re[at] != l->re[b] || l->im[at] != l->im[b]) && !(isnan(l->re[at]) && isnan(l->re[b])))
            differs = 1;
        if (pt->nq && pick[b] >= 0)
            memcpy(bv + (size_t)b * pt->nq, pt->vec + (size_t)pick[b] * pt->nq, (size_t)pt->nq * sizeof *bv);
        else
            bv_ok[b] = 0;
    }
    return differs;
}

static rb_status track(rb_locus *l, rb_locus_setup_fn setup, void *user, rb_error *err)
{
    const int K = l->modes, m = 2 * K + 2;
    double complex pred[MAXK], *bv = NULL;
    int pick[MAXK], bv_ok[MAXK], nq = 0, differs = 0;
    double macs[MAXK];
    for (int j = 0; j < l->n; j++) {
        point pt;
        rb_status st = point_at(setup, user, l->values[j], m, 1, &pt, err);
        if (st != RB_OK) {
            free(bv);
            return st;
        }
        l->verdict[j] = pt.v;
        int by_vectors = j > 0 && bv && pt.nq == nq && pt.nq > 0;
        for (int b = 0; b < K; b++) {
            pred[b] = predict(l, j, b, &pt);
            by_vectors = by_vectors && bv_ok[b];
        }
        assign(pred, K, &pt, by_vectors ? bv : NULL, pick, macs);
        if (pt.nq != nq || !bv) { /* (re)start the vectors */
            free(bv);
            nq = pt.nq;
            bv = nq ? malloc((size_t)K * nq * sizeof *bv) : NULL;
        }
        for (int b = 0; b < K; b++) bv_ok[b] = bv != NULL;
        differs |= store(l, j, &pt, pick, macs, bv, bv_ok);
        free(pt.vec);
    }
    free(bv);
    if (!differs)
        return rb_error_set(err, RB_ERR_INVALID,
                            "the varied key does not change the closed loop: the eigenvalues are the same at every value");
    return RB_OK;
}

/* the rightmost eigenvalue at value x (rigid ones included: a divergence passes through 0) */
static rb_status rightmost(rb_locus_setup_fn setup, void *user, double x, double complex *right, rb_error *err)
{
    rb_params p;
    rb_sim_options o;
    rb_status st = setup(user, x, &p, &o, err);
    rb_stability *s = NULL;
    if (st == RB_OK) st = rb_stability_create(&p, &o, &s, err);
    if (st == RB_ERR_SINGULAR) return RB_OK; /* on the effective-inertia bound: NaN */
    if (st != RB_OK) return st;
    for (int k = 0; k < rb_stability_count(s); k++) {
        rb_eigenvalue e;
        rb_stability_get(s, k, &e);
        if (isnan(creal(*right)) || e.re > creal(*right)) *right = e.re + I * e.im;
    }
    rb_stability_destroy(s);
    return RB_OK;
}

/* the crossing between points j - 1 and j, xu its unstable end: the branch and the eigenvalue */
static rb_status crossing_mode(rb_locus *l, rb_locus_setup_fn setup, void *user, int j, double xu, int c,
                               rb_error *err)
{
    const int K = l->modes;
    double complex right = NAN;
    rb_status st = rightmost(setup, user, xu, &right, err);
    if (st != RB_OK) return st;
    int branch = -1, changes = 0;
    for (int b = 0; b < K; b++) {
        const double r0 = l->re[(size_t)(j - 1) * K + b], r1 = l->re[(size_t)j * K + b];
        if ((r0 > 0) != (r1 > 0) && !isnan(r0) && !isnan(r1)) {
            branch = b;
            changes++;
        }
    }
    if (changes != 1) {
        branch = -1;
        double best = INFINITY;
        const int side = l->verdict[j] == RB_UNSTABLE ? j : j - 1;
        for (int b = 0; b < K && !isnan(creal(right)); b++) {
            const double d = cabs(l->re[(size_t)side * K + b] + I * l->im[(size_t)side * K + b] - right);
            if (d < best) {
                best = d;
                branch = b;
            }
        }
    }
    /* a continuous crossing has Re ~ 0 just past the boundary; else the eigenvalue came from
       infinity (a singular closed-loop mass matrix at the boundary, the ideal MEF's g3 bound) */
    double scale = 0;
    for (int b = 0; b < K; b++)
        for (int q = j - 1; q <= j; q++) {
            const double mag = hypot(l->re[(size_t)q * K + b], l->im[(size_t)q * K + b]);
            if (mag > scale) scale = mag;
        }
    if (!(fabs(creal(right)) <= 1e-4 * scale)) branch = -1;
    l->cross_branch[c] = branch;
    l->cross_re[c] = creal(right);
    l->cross_im[c] = cimag(right);
    return RB_OK;
}

rb_status rb_locus_compute(rb_locus_setup_fn setup, void *user, const double *values, int n, int modes,
                           rb_locus **out, rb_error *err)
{
    if (out) *out = NULL;
    if (!setup || !values || !out) return rb_error_set(err, RB_ERR_INVALID, "rb_locus_compute: NULL argument");
    if (n < 2) return rb_error_set(err, RB_ERR_RANGE, "a locus needs at least 2 values, %d given", n);
    if (modes < 1 || modes > MAXK) return rb_error_set(err, RB_ERR_RANGE, "modes = %d: accepted 1 .. 64", modes);
    for (int j = 0; j < n; j++)
        if (!isfinite(values[j]) || (j > 0 && !(values[j] > values[j - 1])))
            return rb_error_set(err, RB_ERR_RANGE, "value %d (%g): the values must be finite and increase strictly",
                                j + 1, values[j]);
    rb_locus *l = calloc(1, sizeof *l);
    if (!l) return rb_error_set(err, RB_ERR_NOMEM, "out of memory");
    l->n = n;
    l->modes = modes;
    l->values = malloc((size_t)n * sizeof *l->values);
    l->re = malloc((size_t)n * modes * sizeof *l->re);
    l->im = malloc((size_t)n * modes * sizeof *l->im);
    l->verdict = malloc((size_t)n * sizeof *l->verdict);
    l->mac = malloc((size_t)n * modes * sizeof *l->mac);
    l->cross = malloc((size_t)n * sizeof *l->cross);
    l->cross_dir = malloc((size_t)n * sizeof *l->cross_dir);
    l->cross_branch = malloc((size_t)n * sizeof *l->cross_branch);
    l->cross_re = malloc((size_t)n * sizeof *l->cross_re);
    l->cross_im = malloc((size_t)n * sizeof *l->cross_im);
    rb_status st = RB_OK;
    if (!l->values || !l->re || !l->im || !l->verdict || !l->mac || !l->cross || !l->cross_dir || !l->cross_branch ||
        !l->cross_re || !l->cross_im)
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (locus of %d points)", n);
    if (st == RB_OK) {
        memcpy(l->values, values, (size_t)n * sizeof *values);
        st = track(l, setup, user, err);
    }
    for (int j = 1; j < n && st == RB_OK; j++) {
        const int u0 = l->verdict[j - 1] == RB_UNSTABLE, u1 = l->verdict[j] == RB_UNSTABLE;
        if (u0 == u1) continue;
        double x, xu;
        st = bisect(setup, user, values[j - 1], l->verdict[j - 1], values[j], &x, &xu, err);
        if (st == RB_OK) st = crossing_mode(l, setup, user, j, xu, l->ncross, err);
        if (st == RB_OK) {
            l->cross[l->ncross] = x;
            l->cross_dir[l->ncross++] = u1 ? 1 : -1;
        }
    }
    if (st != RB_OK) {
        rb_locus_destroy(l);
        return st;
    }
    *out = l;
    return RB_OK;
}
