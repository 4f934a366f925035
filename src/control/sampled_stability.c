/*
 * Sampled-data stability of the digital controller (control.sample_time = T > 0), exactly as
 * rb_sim_run implements it (src/dynamics/sim.c):
 *   - at t_k = k T it measures the state and the accelerations just before any update at t_k;
 *   - the PPF filter is its zero-order-hold discretisation (rb_ppf_discretise):
 *         xf_{k+1} = Phi_f xf_k + Gam_f theta_k,      moment command m_k = G xf_k[0];
 *   - the MEF command is the law of Eq. 51 at the measured state: tau_k = tau(q_k, w_k, a_k^-);
 *   - u_k = (tau_k, m_k) is applied at t_k + D, D = control.delay = mT + delta (0 <= delta < T),
 *     and held until the next update.
 * About the steady spin the plant is linear, M a + B w + A q + E u = 0 (the open-loop residual's
 * partials with the held inputs; E exact because R is linear in them), so with x = [q; w],
 *     x' = F x + G u,   F = [0 I; -M^-1 A  -M^-1 B],   G = [0; -M^-1 E],
 * and over one period (u_{k-m-1} on [t_k, t_k + delta), u_{k-m} on [t_k + delta, t_{k+1})):
 *     x_{k+1} = Phi x_k + Gam1 u_{k-m-1} + Gam0 u_{k-m},
 *     Phi = e^{F T},  Gam0 = Int_0^{T-delta} e^{F s} ds G,  Gam1 = e^{F (T-delta)} Int_0^delta e^{F s} ds G,
 * from exponentials of the augmented matrix [F G; 0 0] (src/linalg/expm.c). The accelerations
 * just before t_k are a_k^- = -M^-1 (A q_k + B w_k + E u_{k-m-1}), and the MEF law is linear
 * about the steady spin: tau = L_q q + L_w w + L_a a + L_m m_held (central differences of
 * rb_dyn_mef_law, exact up to round-off because the law is at most quadratic in each variable).
 * The closed loop is the linear map of z_k = [x_k; xf_k; u_{k-1}; ...; u_{k-m-1}]; its
 * eigenvalues z decide: |z| < 1 stable. stability.c reports them as lambda = ln(z) / T.
 */
#include "control/sampled.h"

#include <cblas.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "control/linear.h"
#include "core/error.h"
#include "linalg/expm.h"



/* top-left n x n block P = e^{F tau} and top-right n x nu block Q of exp([F G; 0 0] tau) */
int rb_sampled_propagate(int n, int nu, const double *F, const double *G, double tau, double *P, double *Q,
                         double *aug, double *ex)
{
    const int na = n + nu;
    memset(aug, 0, (size_t)na * na * sizeof *aug);
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) aug[(size_t)i * na + j] = F[(size_t)i * n + j] * tau;
        for (int j = 0; j < nu; j++) aug[(size_t)i * na + n + j] = G[(size_t)i * nu + j] * tau;
    }
    const int info = rb_expm(na, aug, ex);
    if (info != 0) return info;
    for (int i = 0; i < n; i++) {
        memcpy(P + (size_t)i * n, ex + (size_t)i * na, (size_t)n * sizeof *P);
        memcpy(Q + (size_t)i * nu, ex + (size_t)i * na + n, (size_t)nu * sizeof *Q);
    }
    return 0;
}

rb_dyn_held rb_sampled_unit_input(const sampled_loop *s, int k)
{
    rb_dyn_held u = {0.0, 0.0};
    if (k == s->it) u.tau = 1.0;
    else if (k == s->im) u.moment = 1.0;
    return u;
}

/* the residual's change per unit held input, E (N x nu; R is linear in the held inputs), then
   the ne exogenous columns Ee, and the first-order plant F, Gm (n x nw) from M^-1 [A B E] */
static rb_status plant_with_inputs(sampled_loop *s, const double *Ee, rb_error *err)
{
    const int N = s->N, nu = s->nu, nw = s->nu + s->ne;
    const rb_dyn *d = s->d;
    double *E = malloc((size_t)N * nw * sizeof *E), *r0 = malloc((size_t)N * sizeof *r0);
    double *r1 = malloc((size_t)N * sizeof *r1), *a = calloc((size_t)N, sizeof *a);
    rb_dyn_work *ws = rb_dyn_work_create(d);
    rb_status st = RB_OK;
    if (!E || !r0 || !r1 || !a || !ws) {
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (sampled-data analysis, %d states)", s->nz);
        goto done;
    }
    rb_dyn_residual(d, 0.0, s->l->q0, s->l->w0, a, NULL, r0, NULL, ws);
    for (int k = 0; k < nu; k++) {
        const rb_dyn_held unit = rb_sampled_unit_input(s, k);
        rb_dyn_residual(d, 0.0, s->l->q0, s->l->w0, a, &unit, r1, NULL, ws);
        for (int i = 0; i < N; i++) E[(size_t)i * nw + k] = r1[i] - r0[i];
    }
    for (int i = 0; i < N; i++)
        for (int k = 0; k < s->ne; k++) E[(size_t)i * nw + nu + k] = Ee[(size_t)i * s->ne + k];
    const int info = rb_linear_state_space(s->l, E, nw, s->F, s->Gm);
    if (info == RB_LINEAR_NOMEM)
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (sampled-data analysis, mass matrix of order %d)", N);
    else if (info != 0)
        st = rb_error_set(err, RB_ERR_LAPACK, "sampled-data analysis: the plant's mass matrix is singular");
done:
    free(E);
    free(r0);
    free(r1);
    free(a);
    rb_dyn_work_destroy(ws);
    return st;
}

/* Phi = e^{F T}, Gam0, Gam1 of one period (u_{k-m-1} on [t_k, t_k + delta), u_{k-m} after),
   all nw = nu + ne input columns (the exogenous ones are split off by exogenous_split) */
static rb_status one_period(sampled_loop *s, rb_error *err)
{
    const int n = s->n, nu = s->nu + s->ne;
    double *P2 = malloc((size_t)n * n * sizeof *P2), *Q2 = malloc((size_t)n * nu * sizeof *Q2);
    double *aug = malloc((size_t)(n + nu) * (n + nu) * sizeof *aug);
    double *ex = malloc((size_t)(n + nu) * (n + nu) * sizeof *ex);
    int einfo = RB_EXPM_NOMEM;
    if (P2 && Q2 && aug && ex) {
        if (s->delta == 0.0) {
            einfo = rb_sampled_propagate(n, nu, s->F, s->Gm, s->T, s->Phi, s->Gam0, aug, ex);
        } else { /* Phi = e^{F (T - delta)} for now */
            einfo = rb_sampled_propagate(n, nu, s->F, s->Gm, s->T - s->delta, s->Phi, s->Gam0, aug, ex);
            if (einfo == 0) einfo = rb_sampled_propagate(n, nu, s->F, s->Gm, s->delta, P2, Q2, aug, ex);
            if (einfo == 0) {
                cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, n, nu, n, 1.0, s->Phi, n, Q2, nu, 0.0,
                            s->Gam1, nu);
                cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.0, s->Phi, n, P2, n, 0.0, aug, n);
                memcpy(s->Phi, aug, (size_t)n * n * sizeof *s->Phi);
            }
        }
    }
    free(P2);
    free(Q2);
    free(aug);
    free(ex);
    if (einfo == RB_EXPM_NOMEM)
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory (sampled-data analysis, matrix exponential)");
    if (einfo != 0) return rb_error_set(err, RB_ERR_LAPACK, "sampled-data analysis: matrix exponential failed");
    return RB_OK;
}

/* the exogenous columns nu .. nw-1 of Gm, Gam0 + Gam1 (the whole period) into Gx, Game; the
   controller's columns compacted to n x nu */
static void exogenous_split(sampled_loop *s)
{
    const int n = s->n, nu = s->nu, ne = s->ne, nw = nu + ne;
    for (int i = 0; i < n; i++) {
        for (int k = 0; k < ne; k++) {
            const size_t at = (size_t)i * nw + nu + k;
            s->Gx[(size_t)i * ne + k] = s->Gm[at];
            s->Game[(size_t)i * ne + k] = s->Gam0[at] + s->Gam1[at];
        }
        memmove(s->Gm + (size_t)i * nu, s->Gm + (size_t)i * nw, (size_t)nu * sizeof *s->Gm);
        memmove(s->Gam0 + (size_t)i * nu, s->Gam0 + (size_t)i * nw, (size_t)nu * sizeof *s->Gam0);
        memmove(s->Gam1 + (size_t)i * nu, s->Gam1 + (size_t)i * nw, (size_t)nu * sizeof *s->Gam1);
    }
}

/* the controller's torque command (rb_digital_command) from a measurement (q, w, a) with u held */
static double torque_command(const rb_dyn *d, const double *q, const double *w, const double *a, const rb_dyn_held *u)
{
    const double xf[2] = {0.0, 0.0};
    return rb_digital_command(d, xf, 0.0, q, w, a, u).tau;
}

/* L_q, L_w, L_a of the MEF command by central differences, L_m by the unit held moment */
static double mef_linear_law(const rb_dyn *d, int N, double *q, double *w, double *a, double *L[3], int with_moment)
{
    for (int j = 0; j < N; j++) {
        double *v[3] = {q, w, a};
        for (int g = 0; g < 3; g++) {
            const double x0 = v[g][j], h = 1e-6 * (1.0 + fabs(x0));
            v[g][j] = x0 + h;
            const double fp = torque_command(d, q, w, a, NULL);
            v[g][j] = x0 - h;
            const double fm = torque_command(d, q, w, a, NULL);
            v[g][j] = x0;
            L[g][j] = (fp - fm) / (2.0 * h);
        }
    }
    double Lm = 0.0;
    if (with_moment) {
        const rb_dyn_held unit = {0.0, 1.0};
        const double f0 = torque_command(d, q, w, a, NULL);
        Lm = torque_command(d, q, w, a, &unit) - f0;
    }
    return Lm;
}

/* the MEF command tau_k = Kx x_k + Kh u_{k-m-1}, with a^- = F[N.., :] x + Gm[N.., :] u_{k-m-1} */
static rb_status mef_gains(sampled_loop *s, rb_error *err)
{
    const int N = s->N, n = s->n, nu = s->nu, it = s->it;
    double *q = malloc((size_t)N * sizeof *q), *w = malloc((size_t)N * sizeof *w);
    double *a = calloc((size_t)N, sizeof *a), *Lb = malloc((size_t)3 * N * sizeof *Lb);
    if (!q || !w || !a || !Lb) {
        free(q);
        free(w);
        free(a);
        free(Lb);
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory (sampled-data analysis, %d states)", s->nz);
    }
    memcpy(q, s->l->q0, (size_t)N * sizeof *q);
    memcpy(w, s->l->w0, (size_t)N * sizeof *w);
    double *L[3] = {Lb, Lb + N, Lb + 2 * N};
    const double Lm = mef_linear_law(s->d, N, q, w, a, L, s->im >= 0);
    memcpy(s->La, L[2], (size_t)N * sizeof *s->La);
    for (int j = 0; j < n; j++) {
        double v = j < N ? L[0][j] : L[1][j - N];
        for (int i = 0; i < N; i++) v += L[2][i] * s->F[(size_t)(N + i) * n + j];
        s->Kx[(size_t)it * n + j] = v;
    }
    for (int k = 0; k < nu; k++) {
        double v = k == s->im ? Lm : 0.0;
        for (int i = 0; i < N; i++) v += L[2][i] * s->Gm[(size_t)(N + i) * nu + k];
        s->Kh[(size_t)it * nu + k] = v;
    }
    free(q);
    free(w);
    free(a);
    free(Lb);
    return RB_OK;
}

/* the rows U (nu x nz) of u_k over z = [x; xf; u_{k-1} .. u_{k-m-1}] */
static void command_rows(const sampled_loop *s, double *U)
{
    const int n = s->n, nu = s->nu, nz = s->nz, of = n, hlast = n + s->nf + (int)s->m * nu;
    for (int k = 0; k < nu; k++) {
        for (int j = 0; j < n; j++) U[(size_t)k * nz + j] = s->Kx[(size_t)k * n + j];
        for (int j = 0; j < nu; j++) U[(size_t)k * nz + hlast + j] += s->Kh[(size_t)k * nu + j];
    }
    if (s->im >= 0) U[(size_t)s->im * nz + of] = s->d->G; /* the moment command G xf_k[0] */
}

/* the closed-loop map Z (nz x nz, zeroed) of z_k */
rb_status rb_sampled_closed_loop_map(const sampled_loop *s, double *Z, rb_error *err)
{
    const int n = s->n, nu = s->nu, nz = s->nz, nf = s->nf;
    const int ox = 0, of = n, oh = n + nf; /* history block j (1..m+1) at oh + (j-1) nu */
    const int hlast = oh + (int)s->m * nu; /* u_{k-m-1} */
    const long m = s->m;
#define ZA(i, j) Z[(size_t)(i) * nz + (j)]
    double *U = calloc((size_t)nu * nz, sizeof *U);
    if (!U) return rb_error_set(err, RB_ERR_NOMEM, "out of memory (sampled-data analysis)");
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) ZA(ox + i, ox + j) = s->Phi[(size_t)i * n + j];
        for (int k = 0; k < nu; k++) ZA(ox + i, hlast + k) += s->Gam1[(size_t)i * nu + k];
    }
    command_rows(s, U);
    /* x_{k+1} += Gam0 u_{k-m}: u_k itself when m = 0, else the history entry u_{k-m} */
    for (int i = 0; i < n; i++)
        for (int k = 0; k < nu; k++) {
            const double g = s->Gam0[(size_t)i * nu + k];
            if (g == 0.0) continue;
            if (m == 0)
                for (int j = 0; j < nz; j++) ZA(ox + i, j) += g * U[(size_t)k * nz + j];
            else
                ZA(ox + i, oh + (int)(m - 1) * nu + k) += g;
        }
    if (nf) /* filter: xf_{k+1} = Phi_f xf_k + Gam_f theta_k */
        for (int i = 0; i < 2; i++) {
            for (int j = 0; j < 2; j++) ZA(of + i, of + j) = s->Phif[2 * i + j];
            ZA(of + i, ox + s->d->itp) += s->Gamf[i];
        }
    for (int k = 0; k < nu; k++) /* new u_k */
        for (int j = 0; j < nz; j++) ZA(oh + k, j) = U[(size_t)k * nz + j];
    for (long b = 1; b <= m; b++) /* shift */
        for (int k = 0; k < nu; k++) ZA(oh + (int)b * nu + k, oh + (int)(b - 1) * nu + k) = 1.0;
#undef ZA
    free(U);
    return RB_OK;
}

/* the period, delay split and PPF filter of the digital controller of d (digital.c) */
static rb_status controller_of(sampled_loop *s, const rb_dyn *d, double eps, rb_error *err)
{
    rb_digital dc;
    const rb_status st = rb_digital_init(&dc, d, eps, err);
    s->T = dc.T;
    s->m = dc.m; /* checked by the caller */
    s->delta = dc.delta;
    memcpy(s->Phif, dc.Phi, sizeof s->Phif);
    memcpy(s->Gamf, dc.Gam, sizeof s->Gamf);
    rb_digital_release(&dc);
    return st;
}

/* sizes, the controller and the work arrays of the loop of l */
static rb_status loop_init(sampled_loop *s, const rb_linear *l, double eps, int ne, rb_error *err)
{
    memset(s, 0, sizeof *s);
    s->ne = ne;
    s->l = l;
    s->d = l->d;
    rb_status st = controller_of(s, l->d, eps, err);
    if (st != RB_OK) return st;
    const rb_dyn *d = l->d;
    s->N = l->N;
    s->n = 2 * s->N;
    s->it = d->mef ? 0 : -1;
    s->im = d->ppf ? (d->mef ? 1 : 0) : -1;
    s->nu = (s->it >= 0) + (s->im >= 0);
    s->nf = d->ppf ? 2 : 0;
    s->nz = (int)(s->n + s->nf + (long)s->nu * (s->m + 1));
    const size_t n = (size_t)s->n, nu = (size_t)s->nu, nw = nu + (size_t)ne;
    s->F = malloc(n * n * sizeof *s->F);
    s->Gm = malloc(n * nw * sizeof *s->Gm);
    s->Phi = malloc(n * n * sizeof *s->Phi);
    s->Gam0 = malloc(n * nw * sizeof *s->Gam0);
    s->Gam1 = calloc(n * nw, sizeof *s->Gam1);
    if (ne) {
        s->Gx = malloc(n * (size_t)ne * sizeof *s->Gx);
        s->Game = malloc(n * (size_t)ne * sizeof *s->Game);
        if (!s->Gx || !s->Game)
            return rb_error_set(err, RB_ERR_NOMEM, "out of memory (sampled-data analysis, %d states)", s->nz);
    }
    s->Kx = calloc(nu * n, sizeof *s->Kx);
    s->Kh = calloc(nu * nu, sizeof *s->Kh);
    s->La = calloc((size_t)s->N, sizeof *s->La);
    if (!s->F || !s->Gm || !s->Phi || !s->Gam0 || !s->Gam1 || !s->Kx || !s->Kh || !s->La)
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory (sampled-data analysis, %d states)", s->nz);
    return RB_OK;
}

void rb_sampled_loop_release(sampled_loop *s)
{
    free(s->La);
    free(s->Gx);
    free(s->Game);
    free(s->F);
    free(s->Gm);
    free(s->Phi);
    free(s->Gam0);
    free(s->Gam1);
    free(s->Kx);
    free(s->Kh);
}

rb_status rb_sampled_loop_build(sampled_loop *s, const rb_linear *l, double eps, const double *Ee, int ne,
                                rb_error *err)
{
    rb_status st = loop_init(s, l, eps, Ee ? ne : 0, err);
    if (st == RB_OK) st = plant_with_inputs(s, Ee, err);
    if (st == RB_OK) st = one_period(s, err);
    if (st == RB_OK && s->ne) exogenous_split(s);
    if (st == RB_OK && s->it >= 0) st = mef_gains(s, err);
    return st;
}

/*
 * The delay line (u_{k-1} .. u_{k-m-1}, nd = nu (m + 1) states) only passes values on: in exact
 * arithmetic it adds eigenvalues z = 0 in Jordan chains of at most nd + 1 steps (with the state
 * that feeds it), which round-off splits into a ring of radius ~ (nz eps ||Z||)^(1/(nd+1)).
 * At most nd of the smallest computed eigenvalues inside that radius are set to exactly 0 and
 * left out of the report. They all have |z| < 1, so the verdict and the least damped mode do
 * not depend on this rule; a physical mode that decays so fast within one period would be
 * left out with them. Relative to ||Z||, unlike a fixed |z| threshold.
 */
static void drop_delay_zeros(int nz, double *wr, double *wi, int nd, double radius)
{
    for (int d = 0; d < nd; d++) {
        int best = -1;
        double bmag = radius;
        for (int k = 0; k < nz; k++) {
            const double mag = hypot(wr[k], wi[k]);
            if (mag > 0.0 && mag <= bmag) {
                best = k;
                bmag = mag;
            }
        }
        if (best < 0) return;
        wr[best] = wi[best] = 0.0;
    }
}

/* the eigenvalues of Z (destroyed), malloc'ed into *zre, *zim; nd: the states of the delay line */
static rb_status map_eigenvalues(int nz, int nd, double *Z, int *count, double **zre, double **zim,
                                 rb_error *err)
{
    const double znorm = LAPACKE_dlange(LAPACK_ROW_MAJOR, 'F', nz, nz, Z, nz);
    double *wr = malloc((size_t)nz * sizeof *wr), *wi = malloc((size_t)nz * sizeof *wi);
    rb_status st = RB_OK;
    if (!wr || !wi)
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (sampled-data analysis, %d states)", nz);
    else if (LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', nz, Z, nz, wr, wi, NULL, 1, NULL, 1) != 0)
        st = rb_error_set(err, RB_ERR_LAPACK, "sampled-data closed-loop eigenvalue computation failed");
    if (st != RB_OK) {
        free(wr);
        free(wi);
        return st;
    }
    drop_delay_zeros(nz, wr, wi, nd, pow(nz * DBL_EPSILON * znorm, 1.0 / (double)(nd + 1)));
    *count = nz;
    *zre = wr;
    *zim = wi;
    return RB_OK;
}

rb_status rb_sampled_eigenvalues(const rb_params *p, const rb_sim_options *o, int *count, double **zre,
                                 double **zim, rb_error *err)
{
    *count = 0;
    *zre = *zim = NULL;
    if (!(o->control.sample_time > 0))
        return rb_error_set(err, RB_ERR_INVALID, "sampled-data analysis needs control.sample_time > 0");
    /* an actuation within the simulation's event tolerance (RB_EVENT_TOL output.duration) of a
       sampling instant counts as at that instant */
    const double eps = RB_EVENT_TOL * o->duration;
    long m;
    double delta;
    rb_digital_delay_split(o->control.sample_time, o->control.delay, eps, &m, &delta);
    if (m + 1 > RB_SAMPLED_MAX_DELAY)
        return rb_error_set(err, RB_ERR_RANGE,
                            "control.delay = %g s is %ld sample periods: the sampled-data analysis accepts at most %d",
                            o->control.delay, m, RB_SAMPLED_MAX_DELAY - 1);
    rb_linear *l = NULL;
    rb_status st = rb_linear_create_ex(p, o, 1, &l, err);
    if (st != RB_OK) return st;
    if (!l->d->sampled) {
        rb_linear_destroy(l);
        return rb_error_set(err, RB_ERR_INVALID, "sampled-data analysis: no digital controller (PPF or MEF) is on");
    }
    sampled_loop s;
    double *Z = NULL;
    st = rb_sampled_loop_build(&s, l, eps, NULL, 0, err);
    if (st == RB_OK && !(Z = calloc((size_t)s.nz * s.nz, sizeof *Z)))
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (sampled-data analysis, %d states)", s.nz);
    if (st == RB_OK) st = rb_sampled_closed_loop_map(&s, Z, err);
    if (st == RB_OK) st = map_eigenvalues(s.nz, s.nu * (int)(s.m + 1), Z, count, zre, zim, err);
    free(Z);
    rb_sampled_loop_release(&s);
    rb_linear_destroy(l);
    return st;
}
