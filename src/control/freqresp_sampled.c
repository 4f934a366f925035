/*
 * Frequency response of the digital closed loop (control.sample_time = T > 0, PPF and/or MEF),
 * from the one-period map of the sampled-data stability analysis (sampled_stability.c: the
 * same zero-order hold, PPF discretisation, MEF measurement and delay queue as rb_sim_run).
 *
 * What is reported (docs/control-design.md, "Digital loop"): the exogenous inputs r = (hub
 * torque, piezo moment), added to what the controllers apply, are sampled sequences r_k held
 * from t_k to t_{k+1} (no actuation delay: they do not pass through the controller); the
 * outputs are sampled at t_k just before any update there (y_k = y(t_k^-), as the controller
 * measures). With z_k = [x_k; xf_k; u_{k-1} .. u_{k-m-1}; r_{k-1}] the loop is
 *     z_{k+1} = Zr z_k + Bz r_k,     y_k = Cz z_k,
 * and the response is G(z) = Cz (z I - Zr)^-1 Bz at z = e^{j w T}, 0 <= w <= pi / T. The outputs
 * at t_k^- depend on the inputs held before t_k (root torque: through the accelerations and the
 * piezo moment's root end), hence the states u_{k-m-1} and r_{k-1}. As in the ideal loop, the
 * MEF measures the root torque, so it sees the exogenous moment's root end (and its effect on
 * the accelerations).
 * Zr is reduced to Hessenberg form once (dgehrd); per frequency one complex band LU with one
 * subdiagonal (zgbtrf, O(nz^2)) and a condition estimate: a z on a pole of the loop to working
 * precision (rcond < nz eps) is reported as such, not as a number.
 */
#include "control/freqresp_sampled.h"

#include <cblas.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "control/sampled.h"
#include "core/error.h"

#define NE 2 /* exogenous inputs */
#define NY 4 /* outputs */

struct rb_sampled_fr {
    double T;
    int nz;       /* order of Zr */
    double *H;    /* nz x nz upper Hessenberg Q^T Zr Q, row-major */
    double *Bq;   /* nz x NE: Q^T Bz */
    double *Cq;   /* NY x nz: Cz Q */
};

struct rb_sampled_fr_work {
    double complex *ab; /* band storage, kl = 1, ku = nz - 1 */
    double complex *x;  /* nz x NE, column-major */
    lapack_int *ipiv;
};

void rb_sampled_fr_destroy(rb_sampled_fr *s)
{
    if (!s) return;
    free(s->H);
    free(s->Bq);
    free(s->Cq);
    free(s);
}

double rb_sampled_fr_nyquist(const rb_sampled_fr *s) { return s ? M_PI / s->T : NAN; }
int rb_sampled_fr_order(const rb_sampled_fr *s) { return s ? s->nz : 0; }

/* root torque S0 R - M0 per unit q, w, a (cq, cw, ca: N each) and per unit held input k of the
   controller (dh: nu), by unit perturbations about the steady state (exact: affine there) */
static void root_torque_rows(const sampled_loop *s, double *q, double *w, double *a, double *cq, double *cw,
                             double *ca, double *dh)
{
    const rb_dyn *d = s->d;
    const int N = s->N;
    const double R = s->l->fe->R;
    memcpy(q, s->l->q0, (size_t)N * sizeof *q);
    memcpy(w, s->l->w0, (size_t)N * sizeof *w);
    memset(a, 0, (size_t)N * sizeof *a);
    double S0, M0;
    rb_dyn_root_forces(d, 0.0, q, w, a, NULL, &S0, &M0);
    const double base = S0 * R - M0;
    for (int kind = 0; kind < 3; kind++) {
        double *z = kind == 0 ? q : kind == 1 ? w : a, *c = kind == 0 ? cq : kind == 1 ? cw : ca;
        for (int j = 0; j < N; j++) {
            const double keep = z[j];
            z[j] = keep + 1.0;
            rb_dyn_root_forces(d, 0.0, q, w, a, NULL, &S0, &M0);
            z[j] = keep;
            c[j] = S0 * R - M0 - base;
        }
    }
    for (int k = 0; k < s->nu; k++) {
        const rb_dyn_held unit = rb_sampled_unit_input(s, k);
        rb_dyn_root_forces(d, 0.0, q, w, a, &unit, &S0, &M0);
        dh[k] = S0 * R - M0 - base;
    }
}

/* Cz (NY x nz2): the picks and the root torque at t_k^- (a^- = F_a x + Gm_a u_{k-m-1} + Gx_a r_{k-1}) */
static rb_status output_map(const sampled_loop *s, int itp, double *Cz, int nz2, rb_error *err)
{
    const int N = s->N, n = s->n, nu = s->nu, hlast = n + s->nf + (int)s->m * nu, orr = nz2 - NE;
    double *buf = malloc((size_t)6 * N * sizeof *buf), dh[2] = {0, 0};
    if (!buf) return rb_error_set(err, RB_ERR_NOMEM, "out of memory (digital frequency response)");
    double *q = buf, *w = buf + N, *a = buf + 2 * N, *cq = buf + 3 * N, *cw = buf + 4 * N, *ca = buf + 5 * N;
    root_torque_rows(s, q, w, a, cq, cw, ca, dh);
    Cz[0 * nz2 + s->d->ov + s->d->nv - 2] = 1.0;
    Cz[1 * nz2 + itp] = 1.0;
    Cz[3 * nz2 + s->d->oa] = 1.0;
    double *row = Cz + 2 * nz2;
    for (int j = 0; j < N; j++) {
        row[j] = cq[j];
        row[N + j] = cw[j];
    }
    for (int i = 0; i < N; i++) {
        if (ca[i] == 0.0) continue;
        for (int j = 0; j < n; j++) row[j] += ca[i] * s->F[(size_t)(N + i) * n + j];
        for (int k = 0; k < nu; k++) row[hlast + k] += ca[i] * s->Gm[(size_t)(N + i) * nu + k];
        for (int e = 0; e < NE; e++) row[orr + e] += ca[i] * s->Gx[(size_t)(N + i) * NE + e];
    }
    for (int k = 0; k < nu; k++) row[hlast + k] += dh[k];
    row[orr + 1] += 1.0; /* the root end of the exogenous piezo moment, taken by the clamp */
    free(buf);
    return RB_OK;
}

/* Zr (nz2 x nz2) and Bz (nz2 x NE) from the controller's map Z (nz x nz) */
static void exogenous_loop(const sampled_loop *s, const double *Z, double *Zr, double *Bz)
{
    const int nz = s->nz, nz2 = nz + NE, N = s->N, n = s->n, nu = s->nu, oh = n + s->nf;
    for (int i = 0; i < nz; i++) memcpy(Zr + (size_t)i * nz2, Z + (size_t)i * nz, (size_t)nz * sizeof *Zr);
    for (int i = 0; i < n; i++)
        for (int e = 0; e < NE; e++) Bz[(size_t)i * NE + e] = s->Game[(size_t)i * NE + e];
    for (int e = 0; e < NE; e++) Bz[(size_t)(nz + e) * NE + e] = 1.0; /* r_{k-1} of the next step */
    if (s->it < 0) return;
    /* the MEF's measured accelerations a_k^- contain Gx_a r_{k-1}, its root torque the root end
       of r_{k-1}'s moment: u_k += Kr r_{k-1} */
    double Kr[NE] = {0, 0};
    for (int i = 0; i < N; i++)
        for (int e = 0; e < NE; e++) Kr[e] += s->La[i] * s->Gx[(size_t)(N + i) * NE + e];
    Kr[1] -= s->d->o.control.mef_g3; /* tau = ... - g3 (S0 R - M0 ...): the moment's root end */
    for (int e = 0; e < NE; e++) {
        Zr[(size_t)(oh + s->it) * nz2 + nz + e] += Kr[e];
        if (s->m == 0) /* x_{k+1} += Gam0 u_k: u_k itself, as in the controller's map */
            for (int i = 0; i < n; i++) Zr[(size_t)i * nz2 + nz + e] += s->Gam0[(size_t)i * nu + s->it] * Kr[e];
    }
}

/* H = Q^T Zr Q (Zr overwritten), Bq = Q^T Bz, Cq = Cz Q */
static rb_status hessenberg(rb_sampled_fr *f, double *Zr, const double *Bz, const double *Cz, rb_error *err)
{
    const int nz = f->nz;
    double *tau = malloc((size_t)(nz > 1 ? nz - 1 : 1) * sizeof *tau);
    f->H = malloc((size_t)nz * nz * sizeof *f->H);
    f->Bq = malloc((size_t)nz * NE * sizeof *f->Bq);
    f->Cq = malloc((size_t)NY * nz * sizeof *f->Cq);
    rb_status st = RB_OK;
    if (!tau || !f->H || !f->Bq || !f->Cq) {
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (digital frequency response, order %d)", nz);
    } else if (LAPACKE_dgehrd(LAPACK_ROW_MAJOR, nz, 1, nz, Zr, nz, tau) != 0) {
        st = rb_error_set(err, RB_ERR_LAPACK, "digital frequency response: Hessenberg reduction failed");
    } else {
        for (int i = 0; i < nz; i++)
            for (int j = 0; j < nz; j++) f->H[(size_t)i * nz + j] = j + 1 >= i ? Zr[(size_t)i * nz + j] : 0.0;
        if (LAPACKE_dorghr(LAPACK_ROW_MAJOR, nz, 1, nz, Zr, nz, tau) != 0) {
            st = rb_error_set(err, RB_ERR_LAPACK, "digital frequency response: Hessenberg reduction failed");
        } else {
            cblas_dgemm(CblasRowMajor, CblasTrans, CblasNoTrans, nz, NE, nz, 1.0, Zr, nz, Bz, NE, 0.0, f->Bq, NE);
            cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, NY, nz, nz, 1.0, Cz, nz, Zr, nz, 0.0, f->Cq, nz);
        }
    }
    free(tau);
    return st;
}

/* the loop's matrices from the sampled-data pieces s */
static rb_status assemble(rb_sampled_fr *f, const sampled_loop *s, int itp, rb_error *err)
{
    const int nz = s->nz, nz2 = nz + NE;
    f->nz = nz2;
    double *Z = calloc((size_t)nz * nz, sizeof *Z), *Zr = calloc((size_t)nz2 * nz2, sizeof *Zr);
    double *Bz = calloc((size_t)nz2 * NE, sizeof *Bz), *Cz = calloc((size_t)NY * nz2, sizeof *Cz);
    rb_status st = RB_OK;
    if (!Z || !Zr || !Bz || !Cz)
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (digital frequency response, order %d)", nz2);
    if (st == RB_OK) st = rb_sampled_closed_loop_map(s, Z, err);
    if (st == RB_OK) st = output_map(s, itp, Cz, nz2, err);
    if (st == RB_OK) {
        exogenous_loop(s, Z, Zr, Bz);
        st = hessenberg(f, Zr, Bz, Cz, err);
    }
    free(Z);
    free(Zr);
    free(Bz);
    free(Cz);
    return st;
}

/* the options of the loop: hub free (MEF drives it, or the zero torque input), digital controller kept */
static rb_status sampled_options(const rb_params *p, const rb_sim_options *o, rb_params *pp, rb_sim_options *lo,
                                 rb_error *err)
{
    *pp = *p;
    pp->mesh_node = o->control.ppf_patch_length;
    *lo = *o;
    lo->profile = o->control.mef_enabled && o->profile != RB_MOTION_TORQUE ? RB_MOTION_CONSTANT : RB_MOTION_TORQUE;
    lo->torque_t = NULL;
    lo->torque_v = NULL;
    lo->torque_n = 0;
    lo->torque = 0.0;
    lo->tip_deflection = 0.0;
    long m;
    double delta;
    rb_digital_delay_split(o->control.sample_time, o->control.delay, RB_EVENT_TOL * o->duration, &m, &delta);
    if (m + 1 > RB_SAMPLED_MAX_DELAY)
        return rb_error_set(err, RB_ERR_RANGE,
                            "control.delay = %g s is %ld sample periods: the digital frequency response accepts at "
                            "most %d",
                            o->control.delay, m, RB_SAMPLED_MAX_DELAY - 1);
    return RB_OK;
}

rb_status rb_sampled_fr_create(const rb_params *p, const rb_sim_options *o, rb_sampled_fr **out, rb_error *err)
{
    *out = NULL;
    rb_params pp;
    rb_sim_options lo;
    rb_status st = sampled_options(p, o, &pp, &lo, err);
    if (st != RB_OK) return st;
    rb_linear *l = NULL;
    st = rb_linear_create_ex(&pp, &lo, 1, &l, err);
    if (st != RB_OK) return st;
    rb_sampled_fr *f = calloc(1, sizeof *f);
    double *Ee = calloc((size_t)l->N * NE, sizeof *Ee);
    const int patch = rb_fe_node_at(l->fe, o->control.ppf_patch_length);
    const int itp = l->d->ov + 2 * (patch - 1) + 1;
    sampled_loop s;
    memset(&s, 0, sizeof s);
    if (!f || !Ee) {
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (digital frequency response)");
    } else if (!l->d->sampled || !l->d->has_hub || patch < 1) {
        st = rb_error_set(err, RB_ERR_INVALID, "digital frequency response: no digital controller, free hub or patch node");
    } else {
        f->T = o->control.sample_time;
        Ee[(size_t)l->d->oa * NE + 0] = -1.0; /* the inputs enter the residual with -1 (equations.c) */
        Ee[(size_t)itp * NE + 1] = -1.0;
        st = rb_sampled_loop_build(&s, l, RB_EVENT_TOL * o->duration, Ee, NE, err);
        if (st == RB_OK) st = assemble(f, &s, itp, err);
    }
    rb_sampled_loop_release(&s);
    free(Ee);
    rb_linear_destroy(l);
    if (st != RB_OK) {
        rb_sampled_fr_destroy(f);
        return st;
    }
    *out = f;
    return RB_OK;
}

void rb_sampled_fr_work_destroy(rb_sampled_fr_work *w)
{
    if (!w) return;
    free(w->ab);
    free(w->x);
    free(w->ipiv);
    free(w);
}

rb_sampled_fr_work *rb_sampled_fr_work_create(const rb_sampled_fr *s)
{
    rb_sampled_fr_work *w = calloc(1, sizeof *w);
    if (!w) return NULL;
    const size_t nz = (size_t)s->nz;
    w->ab = malloc((nz + 2) * nz * sizeof *w->ab);
    w->x = malloc(nz * NE * sizeof *w->x);
    w->ipiv = malloc(nz * sizeof *w->ipiv);
    if (!w->ab || !w->x || !w->ipiv) {
        rb_sampled_fr_work_destroy(w);
        return NULL;
    }
    return w;
}

int rb_sampled_fr_point(const rb_sampled_fr *s, rb_sampled_fr_work *w, double omega, double complex *Y)
{
    const int n = s->nz, kl = 1, ku = n - 1, ldab = 2 * kl + ku + 1;
    const double complex z = cexp(I * omega * s->T);
    double anorm = 0.0;
    memset(w->ab, 0, (size_t)ldab * n * sizeof *w->ab);
    for (int j = 0; j < n; j++) { /* column j of z I - H, rows 0 .. j + 1 */
        double colsum = 0.0;
        const int last = j + 1 < n ? j + 1 : n - 1;
        for (int i = 0; i <= last; i++) {
            const double complex v = (i == j ? z : 0.0) - s->H[(size_t)i * n + j];
            w->ab[(size_t)j * ldab + kl + ku + i - j] = v;
            colsum += cabs(v);
        }
        if (colsum > anorm) anorm = colsum;
    }
    if (LAPACKE_zgbtrf(LAPACK_COL_MAJOR, n, n, kl, ku, w->ab, ldab, w->ipiv) != 0) return 1;
    double rcond = 0.0;
    if (LAPACKE_zgbcon(LAPACK_COL_MAJOR, '1', n, kl, ku, w->ab, ldab, w->ipiv, anorm, &rcond) != 0 ||
        !(rcond >= n * DBL_EPSILON))
        return 1;
    for (int i = 0; i < n; i++)
        for (int e = 0; e < NE; e++) w->x[(size_t)e * n + i] = s->Bq[(size_t)i * NE + e];
    if (LAPACKE_zgbtrs(LAPACK_COL_MAJOR, 'N', n, kl, ku, NE, w->ab, ldab, w->ipiv, w->x, n) != 0) return 1;
    for (int o = 0; o < NY; o++)
        for (int e = 0; e < NE; e++) {
            double complex y = 0.0;
            for (int j = 0; j < n; j++) y += s->Cq[(size_t)o * n + j] * w->x[(size_t)e * n + j];
            Y[o * NE + e] = y;
        }
    return 0;
}
