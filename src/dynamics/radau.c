/*
 * Time integration with the 3-stage Radau IIA method (order 5, L-stable, stiffly accurate),
 * written from the method's definition after the algorithm of Hairer & Wanner, "Solving ODEs II",
 * Sec. IV.8 (RADAU5), for the implicit system F(t, y, y') = 0 with y = [q; w]:
 *     F_q = q' - w,     F_w = R(t, q, w, w')    (equations.c).
 *
 * Stage system: with increments Z_i = Y_i - y_n and stage derivatives Y'_i = (1/h) sum_j W_ij Z_j
 * (W = A^-1), solve F(t_n + c_i h, y_n + Z_i, Y'_i) = 0, i = 1..3. Simplified Newton with the
 * partials J0 = dF/dy = [0 -I; A B], M0 = dF/dy' = [I 0; 0 M] frozen at (t_n, y_n, y'_n):
 *     (I (x) J0 + (1/h) W (x) M0) dZ = -G.
 * With W = T Lambda T^-1 (radau_tableau.c) and dZ = (T (x) I) dV this splits into one real system
 * (J0 + gamma/h M0) and one complex system (J0 + sigma/h M0). Each has the form of IDA's Newton
 * matrix [c I, -I; A, B + c M], reduced to the N x N bordered band system
 *     (A + c B + c^2 M) x_q = b_w + (B + c M) b_q,   x_w = c x_q - b_q,
 * factored by a real and a complex band LU (linalg/band_lu.c, as dgbtrf/zgbtrf) with a Schur
 * complement for the hub border (linalg/bordered*.c). The configuration-dependent hub inertia
 * stays inside M: the implicit form is integrated directly (M0 nonsingular), no explicit M^-1.
 * Reduced Newton: F_q = q' - w is linear and its collocation conditions hold exactly when
 * Zq = h (A (x) I)(w_n 1 + Zw) (sync_q), so G_q = 0 at every iterate, b_q = 0 in the transformed
 * systems: S_c x_q = b_w, x_w = c x_q, dZw = (T (x) I) x_w, dZq = h (A (x) I) dZw.
 *
 * Error estimate (embedded order 3, filtered through the real factor):
 *     err = (J0 + gamma/h M0)^-1 M0 (y'_n + (1/h) sum_j e_j Z_j),
 * on the first step and after a rejection refined once with the residual at y_n + err.
 * Step control: h_new = h / max(1/8, min(5, err^(1/4) / fac)) with the Newton-dependent safety
 * factor fac, and the predictive (Gustafsson) controller after accepted steps. The Jacobian is
 * kept while Newton converges fast, h and the factorizations while the proposed step ratio stays
 * in [HOLD_LO, HOLD_HI], both across restarts (rb_radau_reinit).
 * The error test covers the coordinates q and the velocities through a low-pass filter:
 * e_w -> c^2 (A + c B + c^2 M)^-1 M e_w with the fixed shift c = OMEGA_CUT / T_beam,
 * T_beam = sqrt(rho A L^4 / EI) (velocities scaled with atol / T_beam): a mode of frequency
 * omega keeps the weight c^2 / (c^2 + omega^2), so the low modes' velocities count as in RADAU5
 * while the finite-element modes far above c, which point loads (the pluck, the piezo moment
 * at l_p) give large velocities but negligible displacements, do not control the step (tested
 * unfiltered they forced Radau to resolve 1e5 rad/s: 50-2000x the steps).
 * Newton's test covers q with a prescribed hub, all of y with a free hub, and there 100x tighter
 * (newton_norm, NEWTON_FREE_HUB: round-off on fine meshes, angular momentum drift).
 * Continuous output: the collocation polynomial through (t_n, y_n), (t_n + c_i h, y_n + Z_i).
 * Tolerances follow RADAU5's convention (the order-3 estimate is held to 0.1 rtol^(2/3)).
 */
#include "dynamics/radau.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "dynamics/radau_tableau.h"
#include "linalg/bordered_complex.h"

enum { NIT_MAX = 7 };
#define THETA_REUSE 0.001 /* keep the Jacobian when Newton contracts faster than this */
/* Free hub: the Newton tolerance is this much tighter. The stage equations hold the balance of
   angular momentum only to the Newton error, which accumulates as momentum drift: measured on the
   free unforced hub (tests/test_radau.c, rtol 1e-4 ... 1e-8), 1 gives 1.1 ... 66x BDF's drift,
   0.01 gives 0.5x ... 0.03x, for 20-30 % more Newton iterations there. */
#define NEWTON_FREE_HUB 0.01
#define SAFE 0.9
#define FAC_GROW 8.0   /* h grows by at most this factor per step */
#define FAC_SHRINK 5.0 /* and shrinks by at most this one */
/* h and the factorizations are kept while the proposed ratio h_new/h stays in [HOLD_LO, HOLD_HI]
   (RADAU5: [1, 1.2]; measured on Kane, plucked, PPF, MEF, torque and digital runs, this range
   needs 3-10x fewer factorizations for the same accuracy at about the same number of steps) */
#define HOLD_LO 0.8
#define HOLD_HI 1.5
/* cut-off of the velocity filter in the error test, in units of 1 / T_beam: the second
   clamped-free bending frequency of the uniform non-rotating beam, (beta_2 L)^2 = 4.6941^2 */
#define OMEGA_CUT 22.03
/* below this rtol the absolute tolerance of the order-3 estimate stays at its value here */
#define ATOL_SCALE_RTOL 1e-6

struct rb_radau {
    const rb_dyn *d;
    rb_dyn_held held; /* the digital controller's inputs (rb_radau_reinit) */
    rb_dyn_work *ws;
    rb_radau_tableau tb;
    int N, n2;
    double rtol, *atol; /* transformed tolerances, per component */
    double fnewt;
    double t, h, hmax;
    double told, hold; /* last accepted step, for the dense output and the predictor */
    double *y, *yp, *yold, *Z, *Zc, *G, *dZ, *ynew, *v1, *v2, *v3, *scal, *yout, *ypout;
    double *bq, *bw, *bt; /* band-order work */
    double complex *zw;
    rb_bordered *A, *B, *M, *S;
    rb_bordered *F;  /* A + c B + c^2 M at the filter's shift c, factored (error test) */
    double cfilt;    /* c; 0 when F could not be factored (then q only) */
    double cut;      /* OMEGA_CUT / T_beam */
    rb_zbordered *Sz;
    double hfact; /* h of the current factorization (0: none) */
    int jac_fresh, first, last_rejected, have_prev, have_jump;
    double *jump; /* accelerations after a restart minus the collocation polynomial's (N) */
    double theta, faccon, hacc, erracc, hnew_newton;
    long steps, rejected, newton, newton_fails, fevals, jevals, lus, mark, max_steps;
    double fixed; /* > 0: fixed steps of this size, no error control (order tests) */
    rb_stop_reason reason;
    char detail[RB_STOP_DETAIL_SIZE];
    int nonfinite;
    double nonfinite_t;
};

/* ---- residual and linear algebra ------------------------------------------------------- */

static int residual(rb_radau *r, double t, const double *y, const double *yp, double *out)
{
    const int N = r->N;
    r->fevals++;
    for (int i = 0; i < 2 * N; i++)
        if (!isfinite(y[i]) || !isfinite(yp[i])) {
            if (!r->nonfinite) r->nonfinite_t = t;
            r->nonfinite = 1;
            return -1;
        }
    for (int i = 0; i < N; i++) out[i] = yp[i] - y[N + i];
    rb_dyn_residual(r->d, t, y, y + N, yp + N, &r->held, out + N, NULL, r->ws);
    return 0;
}

static void jacobian(rb_radau *r)
{
    const int N = r->N;
    rb_dyn_partials(r->d, r->t, r->y, r->y + N, r->yp + N, 1.0, 0.0, 0.0, r->A, r->ws);
    rb_dyn_partials(r->d, r->t, r->y, r->y + N, r->yp + N, 0.0, 1.0, 0.0, r->B, r->ws);
    rb_dyn_partials(r->d, r->t, r->y, r->y + N, r->yp + N, 0.0, 0.0, 1.0, r->M, r->ws);
    r->jevals++;
    rb_bordered_combine(r->F, r->cut, r->A, r->B, r->M);
    r->cfilt = rb_bordered_factor(r->F) == 0 ? r->cut : 0.0;
    r->jac_fresh = 1;
    r->hfact = 0.0;
}

static int factor(rb_radau *r)
{
    const double h = r->h;
    rb_bordered_combine(r->S, r->tb.gamma / h, r->A, r->B, r->M);
    rb_zbordered_combine(r->Sz, 1.0, r->A, r->tb.sigma / h, r->B, (r->tb.sigma / h) * (r->tb.sigma / h), r->M);
    r->lus++;
    if (rb_bordered_factor(r->S) != 0 || rb_zbordered_factor(r->Sz) != 0) return -1;
    r->hfact = h;
    return 0;
}

/* (J0 + c M0) x = b for real c = gamma/h; b and x in q order (2N), may alias */
static void solve_real(rb_radau *r, const double *b, double *x)
{
    const rb_dyn *d = r->d;
    const int N = r->N;
    const double c = r->tb.gamma / r->h;
    rb_dyn_to_band(d, b, r->bq);
    rb_dyn_to_band(d, b + N, r->bw);
    rb_bordered_matvec(r->B, r->bq, r->bt);
    for (int i = 0; i < N; i++) r->bw[i] += r->bt[i];
    rb_bordered_matvec(r->M, r->bq, r->bt);
    for (int i = 0; i < N; i++) r->bw[i] += c * r->bt[i];
    rb_bordered_solve(r->S, r->bw);
    for (int i = 0; i < N; i++) r->bt[i] = c * r->bw[i] - r->bq[i];
    rb_dyn_from_band(d, r->bw, x);
    rb_dyn_from_band(d, r->bt, x + N);
}

/* scaled RMS norm of the first n entries */
static double wrms_n(const rb_radau *r, const double *x, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; i++) {
        const double v = x[i] / r->scal[i];
        s += v * v;
    }
    return sqrt(s / n);
}

static double wrms(const rb_radau *r, const double *x) { return wrms_n(r, x, r->n2); }

/* the norm of the error test: q, and the velocities filtered by c^2 (A + c B + c^2 M)^-1 M
   (the velocity part of c (J0 + c M0)^-1 M0 applied to [0; e_w], RADAU5's filter at the fixed
   shift c): weight c^2 / (c^2 + omega^2) on a mode of frequency omega. e is not modified. */
static double error_norm(rb_radau *r, const double *e)
{
    const rb_dyn *d = r->d;
    const int N = r->N;
    double s = 0.0;
    for (int i = 0; i < N; i++) s += (e[i] / r->scal[i]) * (e[i] / r->scal[i]);
    if (r->cfilt == 0.0) return sqrt(s / N);
    rb_dyn_to_band(d, e + N, r->bq);
    rb_bordered_matvec(r->M, r->bq, r->bw);
    rb_bordered_solve(r->F, r->bw);
    rb_dyn_from_band(d, r->bw, r->bt);
    const double c2 = r->cfilt * r->cfilt;
    for (int i = 0; i < N; i++) {
        const double v = c2 * r->bt[i] / r->scal[N + i];
        s += v * v;
    }
    return sqrt(s / (2 * N));
}

/* ---- dense output ----------------------------------------------------------------------- */

/* Lagrange basis on the nodes (0, c1, c2, c3) for node c_j (vanishing at 0): value and slope */
static void basis(const double c[3], double s, double l[3], double dl[3])
{
    for (int j = 0; j < 3; j++) {
        double den = c[j], p = s, dp = 1.0;
        for (int k = 0; k < 3; k++) {
            if (k == j) continue;
            den *= c[j] - c[k];
            dp = dp * (s - c[k]) + p;
            p *= s - c[k];
        }
        l[j] = p / den;
        dl[j] = dp / den;
    }
}

/* y, y' at time t from the last accepted step's collocation polynomial (yp may be NULL) */
static void dense(const rb_radau *r, double t, double *y, double *yp)
{
    double l[3], dl[3];
    const double s = (t - r->told) / r->hold;
    basis(r->tb.c, s, l, dl);
    const int n2 = r->n2;
    const double *Z = r->Zc;
    for (int k = 0; k < 3; k++) dl[k] /= r->hold;
    for (int i = 0; i < n2; i++) {
        y[i] = r->yold[i] + l[0] * Z[i] + l[1] * Z[n2 + i] + l[2] * Z[2 * n2 + i];
        if (yp) yp[i] = dl[0] * Z[i] + dl[1] * Z[n2 + i] + dl[2] * Z[2 * n2 + i];
    }
}

/* ---- one step ----------------------------------------------------------------------------- */

/* Zq_i = h sum_j a_ij (w_n + Zw_j): the collocation conditions of q' = w hold exactly, so their
   residual F_q vanishes at every iterate (it is linear, and simplified Newton keeps it zero) */
static void sync_q(rb_radau *r)
{
    const int N = r->N, n2 = r->n2;
    const double h = r->h, *wn = r->y + N;
    double *Z = r->Z;
    for (int i = 0; i < 3; i++) {
        const double *A = r->tb.A[i];
        const double s = h * (A[0] + A[1] + A[2]);
        double *zq = Z + (size_t)i * n2;
        for (int k = 0; k < N; k++)
            zq[k] = s * wn[k] + h * (A[0] * Z[N + k] + A[1] * Z[n2 + N + k] + A[2] * Z[2 * (size_t)n2 + N + k]);
    }
}

static void starting_values(rb_radau *r)
{
    const int n2 = r->n2;
    if (!r->have_prev) { /* first step or restart: the tangent Z_i = c_i h y'_n (Zq from sync_q) */
        const int N = r->N;
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < N; k++) r->Z[(size_t)i * n2 + N + k] = r->tb.c[i] * r->h * r->yp[N + k];
        sync_q(r);
        return;
    }
    for (int i = 0; i < 3; i++) {
        dense(r, r->t + r->tb.c[i] * r->h, r->Z + (size_t)i * n2, NULL);
        for (int k = 0; k < n2; k++) r->Z[(size_t)i * n2 + k] -= r->y[k];
    }
    if (r->have_jump) /* after a restart: the jump of the accelerations, along the tangent */
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < r->N; k++) r->Z[(size_t)i * n2 + r->N + k] += r->tb.c[i] * r->h * r->jump[k];
    sync_q(r);
}

/* G_i = R(t + c_i h, q_n + Zq_i, w_n + Zw_i, (1/h) sum_j W_ij Zw_j) (N entries each) */
static int stage_residuals(rb_radau *r)
{
    const int N = r->N, n2 = r->n2;
    const double *Z = r->Z;
    for (int i = 0; i < 3; i++) {
        const double *W = r->tb.W[i];
        for (int k = 0; k < n2; k++) r->v1[k] = r->y[k] + Z[(size_t)i * n2 + k];
        const double w0 = W[0] / r->h, w1 = W[1] / r->h, w2 = W[2] / r->h; /* no division per entry */
        for (int k = 0; k < N; k++) r->v2[k] = w0 * Z[N + k] + w1 * Z[n2 + N + k] + w2 * Z[2 * (size_t)n2 + N + k];
        double *g = r->G + (size_t)i * N;
        r->fevals++;
        rb_dyn_residual(r->d, r->t + r->tb.c[i] * r->h, r->v1, r->v1 + N, r->v2, &r->held, g, NULL, r->ws);
        for (int k = 0; k < N; k++)
            if (!isfinite(g[k])) {
                if (!r->nonfinite) r->nonfinite_t = r->t;
                r->nonfinite = 1;
                return -1;
            }
    }
    return 0;
}

/* dZ = -(T (x) I) blockdiag(real, complex)^-1 (T^-1 (x) I) G with the q part of G zero: each
   transformed system reduces to S_c x_q = b_w, x_w = c x_q (the reduction in the header); the
   w increments come back through T, the q increments from the collocation relation (sync_q) */
static void newton_increment(rb_radau *r)
{
    const rb_dyn *d = r->d;
    const int N = r->N, n2 = r->n2;
    double(*Ti)[3] = r->tb.Ti, (*T)[3] = r->tb.T;
    const double *G = r->G, h = r->h;
    double *V[3] = {r->v1, r->v2, r->v3};
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < N; i++) V[k][i] = -(Ti[k][0] * G[i] + Ti[k][1] * G[N + i] + Ti[k][2] * G[2 * N + i]);
    const double c = r->tb.gamma / h;
    rb_dyn_to_band(d, V[0], r->bq);
    rb_bordered_solve(r->S, r->bq);
    for (int i = 0; i < N; i++) r->bq[i] *= c;
    rb_dyn_from_band(d, r->bq, V[0]);
    const double complex cz = r->tb.sigma / h;
    rb_dyn_to_band(d, V[1], r->bq);
    rb_dyn_to_band(d, V[2], r->bw);
    for (int i = 0; i < N; i++) r->zw[i] = r->bq[i] + I * r->bw[i];
    rb_zbordered_solve(r->Sz, r->zw, 1, N);
    for (int i = 0; i < N; i++) {
        const double complex x = cz * r->zw[i];
        r->bq[i] = creal(x);
        r->bw[i] = cimag(x);
    }
    rb_dyn_from_band(d, r->bq, V[1]);
    rb_dyn_from_band(d, r->bw, V[2]);
    double *dZ = r->dZ;
    for (int k = 0; k < 3; k++)
        for (int i = 0; i < N; i++)
            dZ[(size_t)k * n2 + N + i] = T[k][0] * V[0][i] + T[k][1] * V[1][i] + T[k][2] * V[2][i];
    for (int k = 0; k < 3; k++) {
        const double *A = r->tb.A[k];
        for (int i = 0; i < N; i++)
            dZ[(size_t)k * n2 + i] =
                h * (A[0] * dZ[N + i] + A[1] * dZ[n2 + N + i] + A[2] * dZ[2 * (size_t)n2 + N + i]);
    }
}

/* Newton's test: with a prescribed hub the components of the error test (q), as the beam
   velocities' increments stall at the round-off of the residual on fine meshes (K grows like
   n^3: with velocities Kane at n = 512 took 159 Newton failures, at n = 1024 60x the steps);
   with a free hub all of y, which the angular momentum needs (NEWTON_FREE_HUB) */
static double newton_norm(const rb_radau *r, const double *x)
{
    return r->d->has_hub ? wrms(r, x) : wrms_n(r, x, r->N);
}

/* simplified Newton on the stage system; 0 converged (iterations in *nit), -1 failed */
static int newton(rb_radau *r, int *nit)
{
    const int n2 = r->n2;
    double dynold = 0.0, thqold = 1.0;
    r->faccon = pow(fmax(r->faccon, DBL_EPSILON), 0.8);
    r->theta = fabs(THETA_REUSE);
    r->hnew_newton = 0.5;
    for (int k = 0; k < NIT_MAX; k++) {
        r->newton++;
        if (stage_residuals(r)) return -1;
        newton_increment(r);
        const double n0 = newton_norm(r, r->dZ), n1 = newton_norm(r, r->dZ + n2),
                     n3 = newton_norm(r, r->dZ + 2 * (size_t)n2);
        const double dyno = sqrt((n0 * n0 + n1 * n1 + n3 * n3) / 3.0);
        if (!isfinite(dyno)) return -1;
        if (k >= 1) {
            const double thq = dyno / dynold;
            r->theta = k == 1 ? thq : sqrt(thq * thqold);
            thqold = thq;
            if (r->theta >= 0.99) return -1;
            r->faccon = r->theta / (1.0 - r->theta);
            const double dyth = r->faccon * dyno * pow(r->theta, NIT_MAX - 1 - k) / r->fnewt;
            if (dyth >= 1.0) {
                const double qnewt = fmax(1e-4, fmin(20.0, dyth));
                r->hnew_newton = 0.8 * pow(qnewt, -1.0 / (4.0 + NIT_MAX - 1 - k));
                return -1;
            }
        }
        dynold = fmax(dyno, DBL_EPSILON);
        for (size_t i = 0; i < 3 * (size_t)n2; i++) r->Z[i] += r->dZ[i];
        if (r->faccon * dyno <= r->fnewt) {
            *nit = k + 1;
            return 0;
        }
    }
    return -1;
}

/* the filtered error estimate (scaled norm); refine: once more with the residual at y + err */
static double error_estimate(rb_radau *r, int refine)
{
    const rb_dyn *d = r->d;
    const int N = r->N, n2 = r->n2;
    const double *e = r->tb.e;
    double *v = r->v1, *rhs = r->v2, *err = r->v3;
    const double e0 = e[0] / r->h, e1 = e[1] / r->h, e2 = e[2] / r->h;
    for (int i = 0; i < n2; i++) v[i] = r->yp[i] + e0 * r->Z[i] + e1 * r->Z[n2 + i] + e2 * r->Z[2 * (size_t)n2 + i];
    /* rhs = M0 v = [v_q; M v_w] */
    memcpy(rhs, v, (size_t)N * sizeof *rhs);
    rb_dyn_to_band(d, v + N, r->bq);
    rb_bordered_matvec(r->M, r->bq, r->bw);
    rb_dyn_from_band(d, r->bw, rhs + N);
    solve_real(r, rhs, err);
    for (int i = 0; i < n2; i++) r->scal[i] = r->atol[i] + r->rtol * fmax(fabs(r->y[i]), fabs(r->ynew[i]));
    double en = error_norm(r, err);
    if (en >= 1.0 && refine) {
        for (int i = 0; i < n2; i++) err[i] += r->y[i];
        if (residual(r, r->t, err, r->yp, r->G)) return INFINITY;
        for (int i = 0; i < n2; i++) rhs[i] -= r->G[i];
        solve_real(r, rhs, err);
        en = error_norm(r, err);
    }
    return fmax(en, 1e-10);
}

/* Newton failed: smaller step, fresh Jacobian */
static void after_newton_failure(rb_radau *r)
{
    r->newton_fails++;
    r->h *= r->hnew_newton;
    r->faccon = 1.0;
    r->last_rejected = 1;
    if (!r->jac_fresh) jacobian(r);
    r->hfact = 0.0;
}

static void accept(rb_radau *r, double err, int nit, int lands, double tstop)
{
    const int n2 = r->n2;
    const double *W3 = r->tb.W[2], w30 = W3[0] / r->h, w31 = W3[1] / r->h, w32 = W3[2] / r->h;
    r->steps++;
    r->told = r->t;
    r->hold = r->h;
    memcpy(r->yold, r->y, (size_t)n2 * sizeof *r->y);
    memcpy(r->Zc, r->Z, 3 * (size_t)n2 * sizeof *r->Z);
    r->have_prev = 1;
    r->have_jump = 0;
    for (int i = 0; i < n2; i++) {
        r->y[i] = r->ynew[i];
        r->yp[i] = w30 * r->Z[i] + w31 * r->Z[n2 + i] + w32 * r->Z[2 * (size_t)n2 + i];
    }
    r->t = lands ? tstop : r->t + r->h;
    /* step size: classical, then the predictive controller */
    const double fac = fmin(SAFE, SAFE * (2 * NIT_MAX + 1) / (nit + 2 * NIT_MAX));
    double quot = fmax(1.0 / FAC_GROW, fmin(FAC_SHRINK, pow(err, 0.25) / fac));
    if (!r->first) {
        double fg = r->hacc / r->h * pow(err * err / r->erracc, 0.25) / SAFE;
        fg = fmax(1.0 / FAC_GROW, fmin(FAC_SHRINK, fg));
        quot = fmax(quot, fg);
    }
    r->hacc = r->h;
    r->erracc = fmax(1e-2, err);
    double hnew = fmin(r->hmax, r->h / quot);
    if (r->last_rejected) hnew = fmin(hnew, r->h);
    r->first = 0;
    r->last_rejected = 0;
    r->jac_fresh = 0;
    const double ratio = hnew / r->h;
    if (r->theta <= THETA_REUSE && ratio >= HOLD_LO && ratio <= HOLD_HI && !lands) return; /* keep h and LU */
    r->h = hnew; /* refactored when the next step's h differs from the factorization's */
    if (r->theta > THETA_REUSE) jacobian(r);
}

/* One accepted step, never past tstop; 0, or -1 (reason in msg) */
static int step(rb_radau *r, double tstop, char *msg, size_t msz)
{
    const int n2 = r->n2;
    for (;;) {
        const double hmin = 16.0 * DBL_EPSILON * fmax(1.0, fabs(r->t));
        if (!(r->h >= hmin)) {
            snprintf(msg, msz, "step size %.3g s below round-off (%ld Newton failures, %ld rejected steps)", r->h,
                     r->newton_fails, r->rejected);
            return -1;
        }
        int lands = 0;
        if (r->fixed > 0.0) r->h = r->fixed;
        if (r->t + r->h >= tstop - hmin) {
            r->h = tstop - r->t;
            lands = 1;
        }
        if (!(fabs(r->h - r->hfact) <= 1e-12 * r->h) && factor(r)) { /* (landing: h = tstop - t) */
            r->h *= 0.5;
            r->hfact = 0.0;
            continue;
        }
        starting_values(r);
        for (int i = 0; i < n2; i++) r->scal[i] = r->atol[i] + r->rtol * fabs(r->y[i]);
        int nit = 0;
        r->nonfinite = 0;
        if (newton(r, &nit)) {
            if (r->fixed > 0.0) {
                snprintf(msg, msz, "Newton did not converge at the fixed step %.3g s", r->h);
                return -1;
            }
            after_newton_failure(r);
            continue;
        }
        for (int i = 0; i < n2; i++) r->ynew[i] = r->y[i] + r->Z[2 * (size_t)n2 + i];
        const double err = r->fixed > 0.0 ? 0.5 : error_estimate(r, r->first || r->last_rejected);
        if (err < 1.0) {
            accept(r, err, nit, lands, tstop);
            return 0;
        }
        r->rejected++;
        const double fac = fmin(SAFE, SAFE * (2 * NIT_MAX + 1) / (nit + 2 * NIT_MAX));
        const double quot = fmax(1.0 / FAC_GROW, fmin(FAC_SHRINK, pow(err, 0.25) / fac));
        r->h = r->first ? 0.1 * r->h : r->h / quot;
        r->last_rejected = 1;
        if (!r->jac_fresh) jacobian(r);
        r->hfact = 0.0;
    }
}

/* ---- interface ----------------------------------------------------------------------------- */

void rb_radau_destroy(rb_radau *r)
{
    if (!r) return;
    double *v[] = {r->atol, r->y,  r->yp,  r->yold, r->Z,    r->Zc,    r->G,  r->dZ, r->ynew,
                   r->v1,   r->v2, r->v3,  r->scal, r->yout, r->ypout, r->bq, r->bw, r->bt, r->jump};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) free(v[i]);
    free(r->zw);
    rb_bordered_destroy(r->A);
    rb_bordered_destroy(r->B);
    rb_bordered_destroy(r->M);
    rb_bordered_destroy(r->S);
    rb_bordered_destroy(r->F);
    rb_zbordered_destroy(r->Sz);
    rb_dyn_work_destroy(r->ws);
    free(r);
}

static int allocate(rb_radau *r)
{
    const rb_dyn *d = r->d;
    const size_t n2 = (size_t)r->n2, N = (size_t)r->N;
    double **one[] = {&r->atol, &r->y, &r->yp, &r->yold, &r->ynew, &r->v1, &r->v2, &r->v3, &r->scal, &r->yout,
                      &r->ypout};
    for (size_t i = 0; i < sizeof one / sizeof one[0]; i++)
        if (!(*one[i] = malloc(n2 * sizeof(double)))) return -1;
    double **three[] = {&r->Z, &r->Zc, &r->G, &r->dZ};
    for (size_t i = 0; i < sizeof three / sizeof three[0]; i++)
        if (!(*three[i] = calloc(3 * n2, sizeof(double)))) return -1;
    double **band[] = {&r->bq, &r->bw, &r->bt, &r->jump};
    for (size_t i = 0; i < sizeof band / sizeof band[0]; i++)
        if (!(*band[i] = malloc(N * sizeof(double)))) return -1;
    r->zw = malloc(N * sizeof *r->zw);
    r->A = rb_bordered_create(d->nb, d->kd, d->has_hub);
    r->B = rb_bordered_create(d->nb, d->kd, d->has_hub);
    r->M = rb_bordered_create(d->nb, d->kd, d->has_hub);
    r->S = rb_bordered_create(d->nb, d->kd, d->has_hub);
    r->Sz = rb_zbordered_create(d->nb, d->kd, d->has_hub);
    r->F = rb_bordered_create(d->nb, d->kd, d->has_hub);
    r->ws = rb_dyn_work_create(d);
    return r->ws && r->zw && r->A && r->B && r->M && r->S && r->Sz && r->F ? 0 : -1;
}

rb_status rb_radau_create(const rb_dyn *d, const double *q0, const double *w0, const double *a0, rb_radau **out,
                          rb_error *err)
{
    *out = NULL;
    rb_radau *r = calloc(1, sizeof *r);
    if (!r) return rb_error_set(err, RB_ERR_NOMEM, "out of memory");
    r->d = d;
    r->N = d->N;
    r->n2 = 2 * d->N;
    if (rb_radau_tableau_init(&r->tb)) {
        rb_radau_destroy(r);
        return rb_error_set(err, RB_ERR_LAPACK, "Radau IIA coefficients: LAPACK failed");
    }
    if (allocate(r)) {
        rb_radau_destroy(r);
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory (Radau integrator, %d DOFs)", d->N);
    }
    const int N = d->N;
    memcpy(r->y, q0, (size_t)N * sizeof *r->y);
    memcpy(r->y + N, w0, (size_t)N * sizeof *r->y);
    memcpy(r->yp, w0, (size_t)N * sizeof *r->y);
    memcpy(r->yp + N, a0, (size_t)N * sizeof *r->y);
    const rb_sim_options *o = &d->o;
    /* RADAU5's convention: the order-3 estimate is held to 0.1 rtol^(2/3), atol in proportion,
       but never looser than at rtol = ATOL_SCALE_RTOL (10 atol): in proportion alone, atol'
       grows as rtol falls (215 atol at rtol 1e-10), and a tighter rtol at the same atol gave a
       less accurate run. Velocities: atol divided by the beam's time scale sqrt(rho A L^4 / EI). */
    r->rtol = 0.1 * pow(o->rtol, 2.0 / 3.0);
    const double aq = o->rtol < ATOL_SCALE_RTOL ? 0.1 * pow(ATOL_SCALE_RTOL, -1.0 / 3.0) * o->atol
                                                : r->rtol * o->atol / o->rtol;
    const rb_fe *fe = d->fe;
    const double Tb = sqrt(fe->rhoA * pow(fe->L, 4) / fe->EI);
    for (int i = 0; i < 2 * N; i++) r->atol[i] = i < N ? aq : aq / Tb;
    r->cut = OMEGA_CUT / Tb;
    r->fnewt = fmax(10.0 * DBL_EPSILON / r->rtol, fmin(0.03, sqrt(r->rtol)));
    if (d->has_hub) r->fnewt = fmax(10.0 * DBL_EPSILON / r->rtol, NEWTON_FREE_HUB * r->fnewt);
    r->h = 1e-6 * fmin(1.0, o->duration);
    r->hmax = o->duration;
    r->first = 1;
    r->faccon = 1.0;
    r->max_steps = o->max_steps > 0 ? o->max_steps : RB_DEFAULT_MAX_STEPS;
    jacobian(r);
    *out = r;
    return RB_OK;
}

static rb_status stopped(rb_radau *r, rb_stop_reason why, rb_error *err)
{
    r->reason = why;
    return rb_error_set(err, why == RB_STOP_UNSTABLE ? RB_ERR_NONFINITE : RB_ERR_SOLVER,
                        "integration stopped at t = %.9g s: %s", r->t, r->detail);
}

rb_status rb_radau_advance(rb_radau *r, double tout, double tstop, double *t, double **q, double **w, double **a,
                           rb_error *err)
{
    const int N = r->N;
    rb_status st = RB_OK;
    if (!(tstop >= tout)) tstop = tout;
    while (r->t < tout && st == RB_OK) {
        if (r->steps - r->mark >= r->max_steps) {
            snprintf(r->detail, sizeof r->detail, "the step limit solver.max_steps = %ld was reached", r->max_steps);
            st = stopped(r, RB_STOP_STEP_LIMIT, err);
        } else if (step(r, tstop, r->detail, sizeof r->detail)) {
            if (r->nonfinite)
                snprintf(r->detail, sizeof r->detail, "non-finite value in the state at t = %.9g s: the motion diverged",
                         r->nonfinite_t);
            st = stopped(r, r->nonfinite ? RB_STOP_UNSTABLE : RB_STOP_STEP_COLLAPSE, err);
        }
    }
    if (st != RB_OK || r->t == tout) {
        *t = r->t;
        *q = r->y;
        *w = r->y + N;
        *a = r->yp + N;
        return st;
    }
    dense(r, tout, r->yout, r->ypout);
    *t = tout;
    *q = r->yout;
    *w = r->yout + N;
    *a = r->ypout + N;
    return RB_OK;
}

rb_status rb_radau_reinit(rb_radau *r, double t, const double *a, const rb_dyn_held *u, rb_error *err)
{
    const int N = r->N;
    if (t != r->t) return rb_error_set(err, RB_ERR_INVALID, "Radau restart at t = %.9g s off the state (%.9g s)", t, r->t);
    r->held = u ? *u : (rb_dyn_held){0.0, 0.0};
    if (a != r->yp + N) memcpy(r->yp + N, a, (size_t)N * sizeof *a);
    memcpy(r->yp, r->y + N, (size_t)N * sizeof *r->yp);
    if (r->have_prev) { /* the next starting values: the last polynomial plus the jump of y' */
        dense(r, r->t, r->v1, r->v2);
        for (int k = 0; k < N; k++) r->jump[k] = r->yp[N + k] - r->v2[N + k];
        r->have_jump = 1;
    }
    r->first = 1;
    /* the Jacobian, the factorizations and Newton's contraction estimate faccon are kept: a
       restart changes the held inputs and the accelerations, which the partials do not depend
       on or only weakly (a slow Newton refreshes them as anywhere else) */
    return RB_OK;
}

void rb_radau_mark(rb_radau *r) { r->mark = r->steps; }

void rb_radau_fixed_step(rb_radau *r, double h, double newton_tol)
{
    r->fixed = h;
    r->h = h;
    r->hfact = 0.0;
    r->fnewt = newton_tol;
}

void rb_radau_stats(const rb_radau *r, rb_sim_stats *st)
{
    st->steps = r->steps;
    st->residual_evals = r->fevals;
    st->jacobian_evals = r->jevals;
    st->newton_iters = r->newton;
    st->newton_fails = r->newton_fails;
    st->error_test_fails = r->rejected;
    st->factorizations = r->lus;
    st->t_reached = r->t;
    st->stop_reason = r->reason;
    snprintf(st->stop_detail, sizeof st->stop_detail, "%s", r->reason ? r->detail : "");
}
