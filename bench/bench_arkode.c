/*
 * SUNDIALS ARKODE (ARKStep, fully implicit DIRK/ESDIRK of order 4 and 5) against rotbeam's own
 * Radau IIA and IDA/BDF on bench_sim's work-precision case (issue 10: "if an existing, packaged
 * method does as well, you may use it instead: the choice is decided by the work-precision
 * measurement"). Kane, Ryan & Banerjee spin-up to 6 rad/s in 15 s, 20 s, full model, n = 16 and
 * 64; error = max |tip deflection error| over 0..20 s every 0.1 s against a tight Radau run
 * (rtol 1e-11, atol 1e-14), which the tightest ARKODE run confirms independently.
 *
 * The physics is rotbeam's own: rb_dyn_residual and rb_dyn_partials (src/dynamics), so the three
 * integrators solve identical equations. ARKODE integrates the first-order form y = (q, w),
 *     q' = w,   w' = -M^-1 R(t, q, w, 0)
 * (the mass matrix M is constant for the prescribed hub motion: one band LU at set-up, one band
 * substitution per right-hand side). Its Newton matrix I - gamma J, J = [0 I; -M^-1 A  -M^-1 B]
 * (A = dR/dq, B = dR/dw), is solved by a custom SUNDIALS linear solver with the reduction rotbeam
 * uses for its own integrators:
 *     (M + gamma B + gamma^2 A) x_w = M b_w - gamma A b_q,    x_q = b_q + gamma x_w,
 * one node-interleaved band LU of order N (kd = 5) per linear-solver setup; ARKODE's own
 * Jacobian/setup policy is kept (a symbolic SUNMatrix, see below). The packaged alternative,
 * ARKODE's mass-matrix support with SUNLinSol_Band on the 2N system (half bandwidth 2 kd + 1),
 * is one of the settings searched ("linear solver").
 *
 * Sections: 2. one-option-at-a-time search over ARKODE's settings at n = 16 (tables, solution
 * scaling, linearity, error weights, Newton settings, setup and Jacobian frequency, adaptivity,
 * predictor, interpolation, deduced rhs, linear solver), each scored by its time at the
 * accuracies Radau reaches; 3. the work-precision tables of ARKODE's defaults and the best
 * settings found, Radau and BDF at n = 16 and 64, the time ratio at equal accuracy (log-log
 * interpolation), the comparison at the library's default tolerances, and the agreement of the
 * most accurate ARKODE run with the Radau reference (the physics is the same).
 * Usage: bench_arkode [--quick]        (--quick: decade tolerances, one run per point, no search)
 *        bench_arkode --one RTOL [DIM VALUE]...   one ARKODE run at n = 16 with settings changed
 *                                     from the defaults (DIM, VALUE: see cfg_with); ARK_HISTORY=1
 *                                     prints the tip error every second
 */
#include <arkode/arkode_arkstep.h>
#include <cblas.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_linearsolver.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>
#include <time.h>

#include "dynamics/dynamics.h"
#include "fe/assembly.h"
#include "kane_case.h"
#include "rotbeam.h"

#define NOUT 201 /* output rows: 0, 0.1, ..., 20 s */
#define MAXPTS 24
/* ARKODE runs beyond a step budget are stopped (Radau: 1500 steps at rtol 1e-11, n = 16); the search uses a
   smaller one */
static long step_budget = 30000;

/* the process's CPU time: the runs are single-threaded (1 BLAS thread), and on the shared machine
   wall times of the same run varied 3x with the load; CPU time is what the ratios use */
static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

typedef struct series {
    int n;
    double tip[NOUT + 8];
} series;

static double max_diff(const series *a, const series *b)
{
    const int n = a->n < b->n ? a->n : b->n;
    if (n < NOUT) return INFINITY; /* a run that stopped early has no accuracy */
    double m = 0;
    for (int i = 0; i < n; i++) m = fmax(m, fabs(a->tip[i] - b->tip[i]));
    return m;
}

/* one measured run of any integrator */
typedef struct point {
    double tol, wall, err; /* wall: CPU time of the run [s] (see cpu_now) */
    double real;           /* its wall-clock time [s] */
    long steps, rhs, setups, newton, fails;
} point;

/* ---- rotbeam's integrators through the public API ------------------------------------------- */
static int record(void *user, const rb_sample *s)
{
    series *sr = user;
    if (sr->n < NOUT + 8) sr->tip[sr->n++] = s->tip_deflection;
    return 0;
}

static int rotbeam_run(int n, rb_solver_method m, double rtol, double atol, series *sr, point *pt)
{
    const rb_params p = kane(n);
    const rb_sim_options o = kane_options(m, rtol, atol);
    rb_sim *s = NULL;
    rb_error err;
    if (rb_sim_create(&p, &o, &s, &err) != RB_OK) {
        printf("    (rotbeam run refused: %s)\n", err.message);
        return 1;
    }
    sr->n = 0;
    const double t0 = now(), c0 = cpu_now();
    const rb_status rs = rb_sim_run(s, record, sr, NULL, NULL, &err);
    pt->wall = cpu_now() - c0;
    pt->real = now() - t0;
    rb_sim_stats st;
    rb_sim_get_stats(s, &st);
    rb_sim_destroy(s);
    pt->tol = rtol;
    pt->steps = st.steps;
    pt->rhs = st.residual_evals;
    pt->setups = st.factorizations;
    pt->newton = st.newton_iters;
    pt->fails = st.error_test_fails + st.newton_fails;
    if (rs != RB_OK) printf("    (rotbeam run failed: %s)\n", err.message);
    return rs != RB_OK;
}

/* ---- the problem for ARKODE: rotbeam's residual in first-order form ------------------------- */
typedef struct problem {
    rb_params p;
    rb_sim_options o;
    rb_fe *fe;
    rb_dyn *d;
    int N;
    double *q0, *w0, *a0, *zero, *r, *rb;
    rb_bordered *M, *Mlu; /* mass matrix (band order) and its LU */
    rb_bordered *Ja, *Jb; /* dR/dq, dR/dw (band order), for the 2N band formulation */
    double *qs, *wv;      /* q, w scratch of the 2N band formulation */
    rb_dyn_work *ws;      /* the residual's workspace */
    int qonly;            /* error weights on q only (ewt_fn) */
    double rtol, atol;
} problem;

static void problem_destroy(problem *pb)
{
    if (!pb) return;
    rb_bordered_destroy(pb->M);
    rb_bordered_destroy(pb->Mlu);
    rb_bordered_destroy(pb->Ja);
    rb_bordered_destroy(pb->Jb);
    free(pb->qs);
    free(pb->wv);
    free(pb->q0);
    free(pb->w0);
    free(pb->a0);
    free(pb->zero);
    free(pb->r);
    free(pb->rb);
    rb_dyn_work_destroy(pb->ws);
    rb_dyn_destroy(pb->d);
    rb_fe_destroy(pb->fe);
    free(pb);
}

static problem *problem_create(int n)
{
    problem *pb = calloc(1, sizeof *pb);
    rb_error err;
    if (!pb) return NULL;
    pb->p = kane(n);
    pb->o = kane_options(RB_METHOD_RADAU, 1e-6, 1e-9);
    if (rb_fe_create(&pb->p, &pb->fe, &err) != RB_OK || rb_dyn_create(pb->fe, &pb->o, &pb->d, &err) != RB_OK) {
        printf("bench_arkode: %s\n", err.message);
        problem_destroy(pb);
        return NULL;
    }
    const rb_dyn *d = pb->d;
    const int N = pb->N = d->N;
    if (d->has_hub) { /* a free hub has a configuration-dependent M: not this formulation */
        problem_destroy(pb);
        return NULL;
    }
    pb->q0 = calloc((size_t)N, sizeof(double));
    pb->w0 = calloc((size_t)N, sizeof(double));
    pb->a0 = calloc((size_t)N, sizeof(double));
    pb->zero = calloc((size_t)N, sizeof(double));
    pb->r = calloc((size_t)N, sizeof(double));
    pb->rb = calloc((size_t)N, sizeof(double));
    pb->M = rb_bordered_create(d->nb, d->kd, 0);
    pb->Mlu = rb_bordered_create(d->nb, d->kd, 0);
    pb->Ja = rb_bordered_create(d->nb, d->kd, 0);
    pb->Jb = rb_bordered_create(d->nb, d->kd, 0);
    pb->qs = calloc((size_t)N, sizeof(double));
    pb->wv = calloc((size_t)N, sizeof(double));
    pb->ws = rb_dyn_work_create(d);
    if (!pb->q0 || !pb->w0 || !pb->a0 || !pb->zero || !pb->r || !pb->rb || !pb->M || !pb->Mlu || !pb->Ja ||
        !pb->Jb || !pb->qs || !pb->wv || !pb->ws ||
        rb_dyn_initial_state(d, pb->q0, pb->w0, pb->a0, &err) != RB_OK) {
        problem_destroy(pb);
        return NULL;
    }
    rb_dyn_partials(d, 0.0, pb->q0, pb->w0, pb->zero, 0.0, 0.0, 1.0, pb->M, pb->ws);
    rb_dyn_partials(d, 0.0, pb->q0, pb->w0, pb->zero, 0.0, 0.0, 1.0, pb->Mlu, pb->ws);
    if (rb_bordered_factor(pb->Mlu) != 0) {
        problem_destroy(pb);
        return NULL;
    }
    return pb;
}

/* y' = f(t, y): q' = w, w' = -M^-1 R(t, q, w, 0) */
static int rhs(sunrealtype t, N_Vector y, N_Vector yd, void *user)
{
    problem *pb = user;
    const int N = pb->N;
    const double *Y = N_VGetArrayPointer(y);
    double *D = N_VGetArrayPointer(yd);
    rb_dyn_residual(pb->d, t, Y, Y + N, pb->zero, NULL, pb->r, NULL, pb->ws);
    rb_dyn_to_band(pb->d, pb->r, pb->rb);
    rb_bordered_solve(pb->Mlu, pb->rb);
    rb_dyn_from_band(pb->d, pb->rb, D + N);
    for (int i = 0; i < N; i++) {
        D[i] = Y[N + i];
        D[N + i] = -D[N + i];
        if (!isfinite(D[N + i])) return 1; /* recoverable: ARKODE retries with a smaller step */
    }
    return 0;
}

/* ---- the custom linear solver: the reduced band system of rotbeam's integrators ------------- */
/*
 * ARKODE's matrix-based path keeps its own Jacobian policy (a saved J reused for up to msbj steps,
 * a new I - gamma J at each linear-solver setup, solution scaling by the gamma ratio): it calls
 * the Jacobian function, SUNMatCopy, SUNMatScaleAddI and SUNLinSolSetup on a SUNMatrix. The
 * SUNMatrix here is symbolic: it records A = cI I + cJ J(t, y), J the Jacobian at (t, y); the
 * linear solver's setup turns I - gamma J into the reduced band matrix and factors it. (A
 * MATRIX_EMBEDDED solver is not an option: ARKODE 5.4 never calls its setup.)
 */
typedef struct sym_mat {
    double t, cI, cJ;
    double *y; /* 2N: the state J was evaluated at */
    int n2;
} sym_mat;

static SUNMatrix sym_new(SUNContext ctx, int n2);

static SUNMatrix_ID sym_id(SUNMatrix A)
{
    (void)A;
    return SUNMATRIX_CUSTOM;
}

static void sym_destroy(SUNMatrix A)
{
    if (!A) return;
    sym_mat *m = A->content;
    if (m) free(m->y);
    free(m);
    A->content = NULL;
    SUNMatFreeEmpty(A);
}

static SUNMatrix sym_clone(SUNMatrix A)
{
    return sym_new(A->sunctx, ((sym_mat *)A->content)->n2);
}

static int sym_zero(SUNMatrix A)
{
    sym_mat *m = A->content;
    m->cI = m->cJ = 0.0;
    return 0;
}

static int sym_copy(SUNMatrix A, SUNMatrix B)
{
    const sym_mat *a = A->content;
    sym_mat *b = B->content;
    b->t = a->t;
    b->cI = a->cI;
    b->cJ = a->cJ;
    memcpy(b->y, a->y, (size_t)a->n2 * sizeof *b->y);
    return 0;
}

static int sym_scaleaddi(sunrealtype c, SUNMatrix A) /* A = c A + I */
{
    sym_mat *m = A->content;
    m->cJ *= c;
    m->cI = c * m->cI + 1.0;
    return 0;
}

static SUNMatrix sym_new(SUNContext ctx, int n2)
{
    SUNMatrix A = SUNMatNewEmpty(ctx);
    sym_mat *m = calloc(1, sizeof *m);
    double *y = calloc((size_t)n2, sizeof *y);
    if (!A || !m || !y) {
        free(m);
        free(y);
        if (A) SUNMatFreeEmpty(A);
        return NULL;
    }
    m->y = y;
    m->n2 = n2;
    A->content = m;
    A->ops->getid = sym_id;
    A->ops->clone = sym_clone;
    A->ops->destroy = sym_destroy;
    A->ops->zero = sym_zero;
    A->ops->copy = sym_copy;
    A->ops->scaleaddi = sym_scaleaddi;
    return A;
}

/* the Jacobian "evaluation": J at (t, y) */
static int sym_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user, N_Vector t1, N_Vector t2,
                   N_Vector t3)
{
    (void)fy;
    (void)user;
    (void)t1;
    (void)t2;
    (void)t3;
    sym_mat *m = J->content;
    m->t = t;
    m->cI = 0.0;
    m->cJ = 1.0;
    memcpy(m->y, N_VGetArrayPointer(y), (size_t)m->n2 * sizeof *m->y);
    return 0;
}

typedef struct reduced_ls {
    problem *pb;
    rb_bordered *S, *A;   /* M + gamma B + gamma^2 A (factored) and A = dR/dq, band order */
    double gamma;         /* the gamma S was formed with */
    double *x1, *x2, *x3; /* band-order work vectors */
} reduced_ls;

static SUNLinearSolver_Type reduced_type(SUNLinearSolver S)
{
    (void)S;
    return SUNLINEARSOLVER_DIRECT;
}

static SUNLinearSolver_ID reduced_id(SUNLinearSolver S)
{
    (void)S;
    return SUNLINEARSOLVER_CUSTOM;
}

/* A = I - gamma J(t, y): S = M + gamma B + gamma^2 A at (t, y), factored */
static int reduced_setup(SUNLinearSolver S, SUNMatrix Am)
{
    reduced_ls *c = S->content;
    const problem *pb = c->pb;
    const sym_mat *m = Am->content;
    if (fabs(m->cI - 1.0) > 1e-14) return SUNLS_ILL_INPUT; /* only I - gamma J is supported */
    const double g = -m->cJ;
    rb_dyn_partials(pb->d, m->t, m->y, m->y + pb->N, pb->zero, g * g, g, 1.0, c->S, pb->ws);
    rb_dyn_partials(pb->d, m->t, m->y, m->y + pb->N, pb->zero, 1.0, 0.0, 0.0, c->A, pb->ws);
    c->gamma = g;
    return rb_bordered_factor(c->S) ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

static int reduced_solve(SUNLinearSolver S, SUNMatrix unused, N_Vector x, N_Vector b, sunrealtype tol)
{
    (void)unused;
    (void)tol;
    reduced_ls *c = S->content;
    const problem *pb = c->pb;
    const int N = pb->N;
    const double *B = N_VGetArrayPointer(b), g = c->gamma;
    double *X = N_VGetArrayPointer(x);
    rb_dyn_to_band(pb->d, B + N, c->x1);
    rb_bordered_matvec(pb->M, c->x1, c->x2); /* M b_w */
    rb_dyn_to_band(pb->d, B, c->x1);
    rb_bordered_matvec(c->A, c->x1, c->x3); /* A b_q */
    for (int i = 0; i < N; i++) c->x2[i] -= g * c->x3[i];
    if (rb_bordered_solve(c->S, c->x2)) return SUNLS_PACKAGE_FAIL_REC;
    rb_dyn_from_band(pb->d, c->x2, X + N);
    for (int i = 0; i < N; i++) X[i] = B[i] + g * X[N + i];
    return SUNLS_SUCCESS;
}

static int reduced_free(SUNLinearSolver S)
{
    if (!S) return 0;
    reduced_ls *c = S->content;
    if (c) {
        rb_bordered_destroy(c->S);
        rb_bordered_destroy(c->A);
        free(c->x1);
        free(c->x2);
        free(c->x3);
        free(c);
    }
    S->content = NULL;
    SUNLinSolFreeEmpty(S);
    return 0;
}

static SUNLinearSolver reduced_create(problem *pb, SUNContext ctx)
{
    SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
    reduced_ls *c = calloc(1, sizeof *c);
    if (!S || !c) {
        free(c);
        if (S) SUNLinSolFreeEmpty(S);
        return NULL;
    }
    S->content = c;
    S->ops->gettype = reduced_type;
    S->ops->getid = reduced_id;
    S->ops->setup = reduced_setup;
    S->ops->solve = reduced_solve;
    S->ops->free = reduced_free;
    c->pb = pb;
    c->S = rb_bordered_create(pb->d->nb, pb->d->kd, 0);
    c->A = rb_bordered_create(pb->d->nb, pb->d->kd, 0);
    c->x1 = malloc((size_t)pb->N * sizeof(double));
    c->x2 = malloc((size_t)pb->N * sizeof(double));
    c->x3 = malloc((size_t)pb->N * sizeof(double));
    if (!c->S || !c->A || !c->x1 || !c->x2 || !c->x3) {
        reduced_free(S);
        return NULL;
    }
    return S;
}

/* ---- the packaged alternative: ARKODE's mass-matrix support with SUNDIALS' band solver ------ */
/*
 * M_y y' = g(t, y) with M_y = diag(I, M), g = (w, -R(t, q, w, 0)): the Jacobian [0 I; -A -B] and
 * M_y are banded when y is stored node-interleaved, y[2k] = q_k, y[2k+1] = w_k (k in rotbeam's
 * band order), half bandwidth 2 kd + 1; ARKODE forms M_y - gamma J and factors it with
 * SUNLinSol_Band (order 2N), and M_y once with a second SUNLinSol_Band.
 */
static void band2n_split(problem *pb, const double *Y)
{
    double *xb = pb->rb; /* band-order scratch */
    for (int k = 0; k < pb->N; k++) xb[k] = Y[2 * k];
    rb_dyn_from_band(pb->d, xb, pb->qs);
    for (int k = 0; k < pb->N; k++) xb[k] = Y[2 * k + 1];
    rb_dyn_from_band(pb->d, xb, pb->wv);
}

static int band2n_rhs(sunrealtype t, N_Vector y, N_Vector yd, void *user)
{
    problem *pb = user;
    const int N = pb->N;
    const double *Y = N_VGetArrayPointer(y);
    double *D = N_VGetArrayPointer(yd);
    band2n_split(pb, Y);
    rb_dyn_residual(pb->d, t, pb->qs, pb->wv, pb->zero, NULL, pb->r, NULL, pb->ws);
    rb_dyn_to_band(pb->d, pb->r, pb->rb);
    for (int k = 0; k < N; k++) {
        D[2 * k] = Y[2 * k + 1];
        D[2 * k + 1] = -pb->rb[k];
        if (!isfinite(D[2 * k + 1])) return 1;
    }
    return 0;
}

/* entry (i, j) of a band-order bordered matrix without border, |i - j| <= kd */
static double band_at(const rb_bordered *m, int i, int j)
{
    return m->ab[(size_t)(2 * m->kd + i - j) + (size_t)j * (size_t)m->ldab];
}

/* J(2i, 2i+1) = 1, J(2i+1, 2j) = -A(i,j), J(2i+1, 2j+1) = -B(i,j) */
static int band2n_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user, N_Vector t1, N_Vector t2,
                      N_Vector t3)
{
    (void)fy;
    (void)t1;
    (void)t2;
    (void)t3;
    problem *pb = user;
    const int N = pb->N, kd = pb->d->kd;
    band2n_split(pb, N_VGetArrayPointer(y));
    rb_dyn_partials(pb->d, t, pb->qs, pb->wv, pb->zero, 1.0, 0.0, 0.0, pb->Ja, pb->ws);
    rb_dyn_partials(pb->d, t, pb->qs, pb->wv, pb->zero, 0.0, 1.0, 0.0, pb->Jb, pb->ws);
    SUNMatZero(J);
    for (int i = 0; i < N; i++) {
        SM_ELEMENT_B(J, 2 * i, 2 * i + 1) = 1.0;
        const int j0 = i - kd > 0 ? i - kd : 0, j1 = i + kd < N - 1 ? i + kd : N - 1;
        for (int j = j0; j <= j1; j++) {
            SM_ELEMENT_B(J, 2 * i + 1, 2 * j) = -band_at(pb->Ja, i, j);
            SM_ELEMENT_B(J, 2 * i + 1, 2 * j + 1) = -band_at(pb->Jb, i, j);
        }
    }
    return 0;
}

/* M_y(2i, 2i) = 1, M_y(2i+1, 2j+1) = M(i, j) */
static int band2n_mass(sunrealtype t, SUNMatrix My, void *user, N_Vector t1, N_Vector t2, N_Vector t3)
{
    (void)t;
    (void)t1;
    (void)t2;
    (void)t3;
    const problem *pb = user;
    const int N = pb->N, kd = pb->d->kd;
    SUNMatZero(My);
    for (int i = 0; i < N; i++) {
        SM_ELEMENT_B(My, 2 * i, 2 * i) = 1.0;
        const int j0 = i - kd > 0 ? i - kd : 0, j1 = i + kd < N - 1 ? i + kd : N - 1;
        for (int j = j0; j <= j1; j++) SM_ELEMENT_B(My, 2 * i + 1, 2 * j + 1) = band_at(pb->M, i, j);
    }
    return 0;
}

/* error weights on q only (as rotbeam's own error test with a prescribed hub): w weighted 0 */
static int ewt_q_only(N_Vector y, N_Vector ewt, void *user)
{
    const problem *pb = user;
    const double *Y = N_VGetArrayPointer(y);
    double *E = N_VGetArrayPointer(ewt);
    const int n2 = 2 * pb->N;
    for (int i = 0; i < n2; i++) {
        const int is_q = pb->qonly == 2 ? (i % 2 == 0) : (i < pb->N); /* 2: interleaved layout */
        E[i] = is_q ? 1.0 / (pb->rtol * fabs(Y[i]) + pb->atol) : 0.0;
    }
    return 0;
}

/* ---- one ARKODE run ------------------------------------------------------------------------- */
typedef struct ark_cfg {
    int table;      /* ARKODE_DIRKTableID */
    int adapt;      /* ARKStepSetAdaptivityMethod imethod (0 PID, the default; 1 PI; 2 I; 3, 4 Gustafsson) */
    int pred;       /* ARKStepSetPredictorMethod (0 trivial, the default; 1 max order; 2 variable; 3 cutoff) */
    int msbp;       /* ARKStepSetLSetupFrequency (20 default) */
    int maxcor;     /* ARKStepSetMaxNonlinIters (3 default) */
    double nlscoef; /* ARKStepSetNonlinConvCoef (0.1 default) */
    int linear;     /* ARKStepSetLinear(timedepend = 1): one Newton iteration per stage */
    int qonly;      /* error weights on q only */
    int interp;     /* ARK_INTERP_HERMITE (default) or ARK_INTERP_LAGRANGE */
    int deduce;     /* ARKStepSetDeduceImplicitRhs */
    int band2n;     /* the mass-matrix formulation with SUNLinSol_Band (order 2N) */
    int msbj;       /* ARKStepSetJacEvalFrequency (51 default) */
    int noscale;    /* ARKStepSetLinearSolutionScaling off (on by default for matrix-based solvers) */
} ark_cfg;

static const ark_cfg ARK_DEFAULT = {ARKODE_ARK548L2SA_DIRK_8_4_5, 0, 0, 20, 3, 0.1, 0, 0, ARK_INTERP_HERMITE, 0, 0, 51, 0};
/* what the full run's search found on 2026-12-16 (bench/README.md); --quick uses it without searching */
static const ark_cfg ARK_TUNED = {ARKODE_ESDIRK547L2SA_7_4_5, 3, 0, 1, 4, 0.01, 0, 1, ARK_INTERP_HERMITE, 1, 0, 1, 0};

static const struct {
    int id;
    const char *name;
} TABLES[] = {
    {ARKODE_ARK437L2SA_DIRK_7_3_4, "ARK437L2SA_DIRK_7_3_4"},   {ARKODE_ARK548L2SA_DIRK_8_4_5, "ARK548L2SA_DIRK_8_4_5"},
    {ARKODE_ARK548L2SAb_DIRK_8_4_5, "ARK548L2SAb_DIRK_8_4_5"}, {ARKODE_ESDIRK437L2SA_7_3_4, "ESDIRK437L2SA_7_3_4"},
    {ARKODE_ESDIRK547L2SA_7_4_5, "ESDIRK547L2SA_7_4_5"},       {ARKODE_ESDIRK547L2SA2_7_4_5, "ESDIRK547L2SA2_7_4_5"},
    {ARKODE_ARK436L2SA_DIRK_6_3_4, "ARK436L2SA_DIRK_6_3_4"},   {ARKODE_SDIRK_5_3_4, "SDIRK_5_3_4"},
};
#define NTABLES ((int)(sizeof TABLES / sizeof TABLES[0]))

static const char *table_name(int id)
{
    for (int i = 0; i < NTABLES; i++)
        if (TABLES[i].id == id) return TABLES[i].name;
    return "?";
}

static void cfg_describe(const ark_cfg *c, char *buf, size_t len)
{
    snprintf(buf, len, "%s adapt %d pred %d lsetup/%d jac/%d maxcor %d nlscoef %g%s%s%s%s%s%s", table_name(c->table),
             c->adapt, c->pred, c->msbp, c->msbj, c->maxcor, c->nlscoef, c->noscale ? " unscaled" : "", c->linear ? " linear" : "", c->qonly ? " q-weights" : "",
             c->interp == ARK_INTERP_LAGRANGE ? " lagrange" : "", c->deduce ? " deduce" : "",
             c->band2n ? " SUNLinSol_Band(2N)+mass" : " reduced-band-LS");
}

static void quiet_errors(int code, const char *module, const char *function, char *msg, void *user)
{
    (void)code;
    (void)module;
    (void)function;
    snprintf(user, 256, "%s", msg);
}

typedef struct ark_objects {
    SUNContext ctx;
    N_Vector y;
    void *mem;
    SUNLinearSolver LS, MLS;
    SUNMatrix J, My;
} ark_objects;

static void ark_free(ark_objects *a)
{
    ARKStepFree(&a->mem);
    if (a->LS) SUNLinSolFree(a->LS);
    if (a->MLS) SUNLinSolFree(a->MLS);
    if (a->J) SUNMatDestroy(a->J);
    if (a->My) SUNMatDestroy(a->My);
    if (a->y) N_VDestroy(a->y);
    if (a->ctx) SUNContext_Free(&a->ctx);
}

/* ARKODE objects for cfg from the initial state; 0 on success */
static int ark_setup(problem *pb, const ark_cfg *c, double rtol, double atol, ark_objects *a, char *msg)
{
    const int N = pb->N, kd = pb->d->kd;
    memset(a, 0, sizeof *a);
    if (SUNContext_Create(NULL, &a->ctx)) return 1;
    a->y = N_VNew_Serial(2 * N, a->ctx);
    if (!a->y) return 1;
    double *Y = N_VGetArrayPointer(a->y);
    if (c->band2n) {
        rb_dyn_to_band(pb->d, pb->q0, pb->rb);
        for (int k = 0; k < N; k++) Y[2 * k] = pb->rb[k];
        rb_dyn_to_band(pb->d, pb->w0, pb->rb);
        for (int k = 0; k < N; k++) Y[2 * k + 1] = pb->rb[k];
    } else {
        memcpy(Y, pb->q0, (size_t)N * sizeof *Y);
        memcpy(Y + N, pb->w0, (size_t)N * sizeof *Y);
    }
    a->mem = ARKStepCreate(NULL, c->band2n ? band2n_rhs : rhs, 0.0, a->y, a->ctx);
    if (!a->mem) return 1;
    int f = ARKStepSetErrHandlerFn(a->mem, quiet_errors, msg);
    f |= ARKStepSetUserData(a->mem, pb);
    f |= ARKStepSetTableNum(a->mem, c->table, ARKODE_ERK_NONE);
    pb->rtol = rtol;
    pb->atol = atol;
    pb->qonly = c->qonly ? (c->band2n ? 2 : 1) : 0;
    f |= c->qonly ? ARKStepWFtolerances(a->mem, ewt_q_only) : ARKStepSStolerances(a->mem, rtol, atol);
    if (c->band2n) {
        const int bw = 2 * kd + 1;
        a->J = SUNBandMatrix(2 * N, bw, bw, a->ctx);
        a->My = SUNBandMatrix(2 * N, bw, bw, a->ctx);
        a->LS = a->J ? SUNLinSol_Band(a->y, a->J, a->ctx) : NULL;
        a->MLS = a->My ? SUNLinSol_Band(a->y, a->My, a->ctx) : NULL;
        if (!a->LS || !a->MLS) return 1;
        f |= ARKStepSetLinearSolver(a->mem, a->LS, a->J);
        f |= ARKStepSetJacFn(a->mem, band2n_jac);
        f |= ARKStepSetMassLinearSolver(a->mem, a->MLS, a->My, SUNFALSE);
        f |= ARKStepSetMassFn(a->mem, band2n_mass);
    } else {
        a->J = sym_new(a->ctx, 2 * N);
        a->LS = reduced_create(pb, a->ctx);
        if (!a->J || !a->LS) return 1;
        f |= ARKStepSetLinearSolver(a->mem, a->LS, a->J);
        f |= ARKStepSetJacFn(a->mem, sym_jac);
    }
    f |= ARKStepSetMaxNumSteps(a->mem, 200000);
    f |= ARKStepSetStopTime(a->mem, pb->o.spinup_time); /* the kink of the spin-up profile */
    f |= ARKStepSetAdaptivityMethod(a->mem, c->adapt, 1, 0, NULL);
    f |= ARKStepSetPredictorMethod(a->mem, c->pred);
    f |= ARKStepSetLSetupFrequency(a->mem, c->msbp);
    f |= ARKStepSetMaxNonlinIters(a->mem, c->maxcor);
    f |= ARKStepSetNonlinConvCoef(a->mem, c->nlscoef);
    if (c->linear) f |= ARKStepSetLinear(a->mem, 1);
    f |= ARKStepSetInterpolantType(a->mem, c->interp);
    if (c->deduce) f |= ARKStepSetDeduceImplicitRhs(a->mem, SUNTRUE);
    f |= ARKStepSetJacEvalFrequency(a->mem, c->msbj);
    if (c->noscale) f |= ARKStepSetLinearSolutionScaling(a->mem, SUNFALSE);
    return f != 0;
}

/* integrates 0..20 s with output every 0.1 s; 0 on success (pt and sr filled) */
static int ark_run(problem *pb, const ark_cfg *c, double rtol, double atol, series *sr, point *pt)
{
    ark_objects a;
    char msg[256] = "set-up failed";
    const double t0 = now(), c0 = cpu_now();
    int fail = ark_setup(pb, c, rtol, atol, &a, msg);
    const int tip = c->band2n ? 2 * pb->d->band_of[pb->d->ov + pb->d->nv - 2] : pb->d->ov + pb->d->nv - 2;
    sr->n = 0;
    if (!fail) sr->tip[sr->n++] = N_VGetArrayPointer(a.y)[tip];
    for (int k = 1; k < NOUT && !fail; k++) {
        const double tout = k / 10.0;
        sunrealtype t = 0.0;
        do {
            fail = ARKStepEvolve(a.mem, tout, a.y, &t, ARK_NORMAL) < 0;
        } while (!fail && t < tout - 1e-12);
        long nst = 0;
        ARKStepGetNumSteps(a.mem, &nst);
        if (!fail && nst > step_budget) {
            snprintf(msg, sizeof msg, "more than %ld steps: stopped", step_budget);
            fail = 1;
        }
        if (!fail) sr->tip[sr->n++] = N_VGetArrayPointer(a.y)[tip];
    }
    pt->wall = cpu_now() - c0;
    pt->real = now() - t0;
    long nfe = 0, nfi = 0, nni = 0, ncf = 0, netf = 0;
    pt->tol = rtol;
    ARKStepGetNumSteps(a.mem, &pt->steps);
    ARKStepGetNumRhsEvals(a.mem, &nfe, &nfi);
    ARKStepGetNumLinSolvSetups(a.mem, &pt->setups);
    ARKStepGetNonlinSolvStats(a.mem, &nni, &ncf);
    ARKStepGetNumErrTestFails(a.mem, &netf);
    pt->rhs = nfe + nfi;
    pt->newton = nni;
    pt->fails = ncf + netf;
    if (fail) printf("    (ARKODE run at rtol %.1e failed at t = %.4g s: %s)\n", rtol, sr->n / 10.0, msg);
    ark_free(&a);
    return fail;
}

/* ---- work-precision curves ------------------------------------------------------------------ */
typedef struct curve {
    char name[160];
    point pt[MAXPTS];
    int n;
} curve;

static int by_err(const void *a, const void *b)
{
    const double x = ((const point *)a)->err, y = ((const point *)b)->err;
    return (x > y) - (x < y);
}

/*
 * Cost (what = 0: wall time, 1: steps) to reach the error e, interpolated in log-log between the
 * two runs of the curve bracketing e, on its lower envelope (a run never costs more than a more
 * accurate one of the same curve); NAN outside the curve's range of errors.
 */
static double cost_at(const curve *c, double e, int what)
{
    point p[MAXPTS];
    double env[MAXPTS];
    int n = 0;
    for (int i = 0; i < c->n; i++)
        if (isfinite(c->pt[i].err) && c->pt[i].err > 0) p[n++] = c->pt[i];
    if (n == 0) return NAN;
    qsort(p, (size_t)n, sizeof *p, by_err);
    for (int i = 0; i < n; i++) {
        const double v = what ? (double)p[i].steps : p[i].wall;
        env[i] = i ? fmin(v, env[i - 1]) : v;
    }
    if (e < p[0].err || e > p[n - 1].err) return NAN;
    for (int i = 0; i + 1 < n; i++) {
        if (e > p[i + 1].err) continue;
        const double l0 = log(p[i].err), l1 = log(p[i + 1].err);
        if (l1 - l0 < 1e-12) return fmin(env[i], env[i + 1]);
        const double s = (log(e) - l0) / (l1 - l0);
        return exp(log(env[i]) + s * (log(env[i + 1]) - log(env[i])));
    }
    return env[n - 1];
}

static void print_point(const char *name, const point *p)
{
    printf("  %-8s %8.1e %9.4f %9.4f %8ld %9ld %8ld %8ld %6ld %11.2e\n", name, p->tol, p->wall, p->real, p->steps, p->rhs,
           p->setups, p->newton, p->fails, p->err);
}

static void print_header(void)
{
    printf("  %-8s %8s %9s %9s %8s %9s %8s %8s %6s %11s\n", "method", "rtol", "cpu_s", "wall_s", "steps", "rhs",
           "lsetups", "newton", "fails", "tip_err_m");
}

static double grid_tol(int i, int quick)
{
    return pow(10.0, -3.0 - (quick ? 1.0 : 0.5) * i);
}
static int grid_n(int quick)
{
    return quick ? 8 : 15; /* rtol 1e-3 .. 1e-10 */
}

/* rotbeam's method m on the grid (BDF: decades 1e-4 ..), each point the fastest of reps */
static void measure_rotbeam(int n, rb_solver_method m, int quick, int reps, const series *ref, curve *c, int print)
{
    series sr;
    c->n = 0;
    const int np = m == RB_METHOD_BDF ? (quick ? 4 : 5) : grid_n(quick);
    for (int i = 0; i < np; i++) {
        const double tol = m == RB_METHOD_BDF ? pow(10.0, -4 - i) : grid_tol(i, quick);
        point *p = &c->pt[c->n], best = {0};
        best.wall = INFINITY;
        int fail = 0;
        for (int r = 0; r < reps && !fail; r++) {
            fail = rotbeam_run(n, m, tol, tol * 1e-3, &sr, p);
            if (!fail && p->wall < best.wall) best = *p;
        }
        if (fail) continue;
        *p = best;
        p->err = max_diff(&sr, ref);
        if (print) print_point(c->name, p);
        c->n++;
    }
}

/* ARKODE's cfg on the grid, each point the fastest of reps (runs over 0.3 s CPU once); tighter
   tolerances are left out after two failures in a row following a success, or after a run over
   2 s CPU (> 30x Radau's) */
static void measure_ark(problem *pb, const ark_cfg *cfg, int quick, int reps, const series *ref, curve *c, int print)
{
    series sr;
    int failures = 0;
    c->n = 0;
    for (int i = 0; i < grid_n(quick); i++) {
        const double tol = grid_tol(i, quick);
        point *p = &c->pt[c->n], best = {0};
        best.wall = INFINITY;
        int fail = 0;
        for (int r = 0; r < reps && !fail && (r == 0 || best.wall < 0.3); r++) {
            fail = ark_run(pb, cfg, tol, tol * 1e-3, &sr, p);
            if (!fail && p->wall < best.wall) best = *p;
        }
        failures = fail ? failures + 1 : 0;
        if (failures >= 2 && c->n > 0) {
            if (print) printf("    (%s: tighter tolerances left out after two failures)\n", c->name);
            break;
        }
        if (fail) continue;
        *p = best;
        p->err = max_diff(&sr, ref);
        if (print) print_point(c->name, p);
        c->n++;
        if (p->wall > 2.0) {
            if (print) printf("    (%s: tighter tolerances left out: this run took %.1f s CPU)\n", c->name, p->wall);
            break;
        }
    }
}

/* geometric mean of cost(c)/cost(radau) over the radau points c reaches; *reached = their number */
static double score(const curve *c, const curve *radau, int *reached)
{
    double s = 0;
    *reached = 0;
    for (int i = 0; i < radau->n; i++) {
        const double w = cost_at(c, radau->pt[i].err, 0);
        if (!isfinite(w)) continue;
        s += log(w / radau->pt[i].wall);
        (*reached)++;
    }
    return *reached ? exp(s / *reached) : INFINITY;
}

/* ---- 2. one option at a time ---------------------------------------------------------------- */
/* the order of the search: the options that change the accuracy most first */
enum { D_TABLE, D_SCALE, D_LINEAR, D_QONLY, D_NEWTON, D_MSBP, D_MSBJ, D_ADAPT, D_PRED, D_INTERP, D_DEDUCE, D_BAND2N, ND };
static const int DIM_VALUES[ND] = {NTABLES, 2, 2, 2, 6, 4, 3, 5, 4, 2, 2, 2};
static const char *DIM_NAMES[ND] = {"table",     "solution scaling", "linear",     "error weights",
                                    "Newton",    "lsetup frequency", "Jacobian frequency", "adaptivity",
                                    "predictor", "interpolant",      "deduce rhs", "linear solver"};

static ark_cfg cfg_with(ark_cfg c, int dim, int v)
{
    static const int msbp[4] = {1, 5, 20, 50};
    static const int maxcor[6] = {3, 5, 3, 4, 5, 7};
    static const double nlscoef[6] = {0.1, 0.1, 0.3, 0.01, 1e-3, 1e-4};
    switch (dim) {
    case D_TABLE: c.table = TABLES[v].id; break;
    case D_LINEAR: c.linear = v; break;
    case D_QONLY: c.qonly = v; break;
    case D_ADAPT: c.adapt = v; break;
    case D_PRED: c.pred = v; break;
    case D_MSBP: c.msbp = msbp[v]; break;
    case D_NEWTON:
        c.maxcor = maxcor[v];
        c.nlscoef = nlscoef[v];
        break;
    case D_INTERP: c.interp = v ? ARK_INTERP_LAGRANGE : ARK_INTERP_HERMITE; break;
    case D_DEDUCE: c.deduce = v; break;
    case D_BAND2N: c.band2n = v; break;
    case D_MSBJ: c.msbj = v == 0 ? 51 : v == 1 ? 1 : 10; break;
    case D_SCALE: c.noscale = v; break;
    }
    return c;
}

/* greedy: each option in turn, the others at the best so far; returns the best configuration */
static ark_cfg search(problem *pb, const curve *radau, const series *ref, int quick)
{
    ark_cfg best = ARK_DEFAULT;
    curve c;
    char desc[200];
    int best_reached = 0;
    (void)quick;
    const long budget = step_budget;
    step_budget = 6000; /* 4x Radau's steps at rtol 1e-11 */
    measure_ark(pb, &best, 1, 1, ref, &c, 0);
    double best_score = score(&c, radau, &best_reached);
    printf("\n2. ARKODE settings, one at a time from the default (n = %d, rtol 1e-3 .. 1e-10 by decades, one run\n"
           "   per point, runs stopped beyond 6000 steps; score = geometric mean over Radau's points of ARKODE's\n"
           "   time at Radau's accuracy / Radau's time; 'reached' = Radau points within ARKODE's range of\n"
           "   accuracy, of %d; a setting is kept when it reaches more points, or as many at a lower score)\n",
           pb->p.elements, radau->n);
    cfg_describe(&best, desc, sizeof desc);
    printf("  start: %-90s score %6.2f reached %d\n", desc, best_score, best_reached);
    for (int dim = 0; dim < ND; dim++) {
        ark_cfg keep = best;
        for (int v = 0; v < DIM_VALUES[dim]; v++) {
            const ark_cfg t = cfg_with(keep, dim, v);
            if (!memcmp(&t, &keep, sizeof t)) continue;
            int reached;
            measure_ark(pb, &t, 1, 1, ref, &c, 0);
            const double s = score(&c, radau, &reached);
            cfg_describe(&t, desc, sizeof desc);
            printf("  %-16s %-90s score %6.2f reached %d\n", DIM_NAMES[dim], desc, s, reached);
            fflush(stdout);
            if (reached > best_reached || (reached == best_reached && s < best_score)) {
                best = t;
                best_score = s;
                best_reached = reached;
            }
        }
    }
    cfg_describe(&best, desc, sizeof desc);
    printf("  best: %s (score %.2f, reached %d)\n", desc, best_score, best_reached);
    step_budget = budget;
    return best;
}

/* ---- 3. the work-precision tables ----------------------------------------------------------- */
static void equal_accuracy(const curve *radau, const curve *const *others, int no)
{
    printf("  at equal accuracy (each Radau point; the others log-log interpolated on their runs):\n");
    printf("  %11s %9s %7s", "radau_err", "radau_cpu", "steps");
    for (int k = 0; k < no; k++) printf(" | %-9.9s %8s %7s", others[k]->name, "x_radau", "steps");
    printf("\n");
    for (int i = 0; i < radau->n; i++) {
        const point *r = &radau->pt[i];
        printf("  %11.2e %9.4f %7ld", r->err, r->wall, r->steps);
        for (int k = 0; k < no; k++) {
            const double w = cost_at(others[k], r->err, 0), st = cost_at(others[k], r->err, 1);
            if (isfinite(w)) printf(" | %9.4f %7.2fx %7.0f", w, w / r->wall, st);
            else printf(" | %9s %8s %7s", "-", "-", "-");
        }
        printf("\n");
    }
}

/* the tight reference and, independently, the tightest ARKODE run against it */
static int reference(int n, problem *pb, series *ref)
{
    point p;
    if (rotbeam_run(n, RB_METHOD_RADAU, 1e-11, 1e-14, ref, &p)) return 1;
    printf("\nn = %d (%d DOFs): reference Radau rtol 1e-11, atol 1e-14: %.3f s, %ld steps\n", n, pb->N, p.wall, p.steps);
    return 0;
}

static void at_default_tolerances(int n, const series *ref, const curve *const *arks, int na)
{
    series sr;
    point p;
    if (rotbeam_run(n, RB_METHOD_RADAU, RB_DEFAULT_RTOL, RB_DEFAULT_ATOL, &sr, &p)) return;
    p.err = max_diff(&sr, ref);
    printf("  the library's default tolerances (rtol %g, atol %g): Radau %.4f s CPU, %ld steps, error %.2e m;\n", RB_DEFAULT_RTOL,
           RB_DEFAULT_ATOL, p.wall, p.steps, p.err);
    for (int k = 0; k < na; k++) {
        const double w = cost_at(arks[k], p.err, 0);
        if (isfinite(w))
            printf("    %-9s at that accuracy %.4f s CPU = %.2fx Radau's time (%s)\n", arks[k]->name, w, w / p.wall,
                   w < p.wall ? "ARKODE FASTER" : "Radau faster");
        else printf("    %-9s: that accuracy is outside its runs\n", arks[k]->name);
    }
}

/* 1. the physics is the same: ARKODE's most accurate run against the Radau reference */
static void agreement(const curve *ark, const series *ref)
{
    int k = -1;
    double peak = 0;
    for (int i = 0; i < ark->n; i++)
        if (k < 0 || ark->pt[i].err < ark->pt[k].err) k = i;
    for (int i = 0; i < ref->n; i++) peak = fmax(peak, fabs(ref->tip[i]));
    if (k >= 0)
        printf("  agreement: the most accurate ARKODE run (%s, rtol %.0e, %ld steps) is within %.2e m of the Radau\n"
               "  reference over 0..20 s (peak tip deflection %.3f m)\n",
               ark->name, ark->pt[k].tol, ark->pt[k].steps, ark->pt[k].err, peak);
}

static void case_n(int n, int quick, int reps, int do_search)
{
    problem *pb = problem_create(n);
    series ref;
    if (!pb || reference(n, pb, &ref)) {
        printf("n = %d: set-up failed\n", n);
        problem_destroy(pb);
        return;
    }
    static curve radau, bdf, ark0, ark1;
    snprintf(radau.name, sizeof radau.name, "radau");
    snprintf(bdf.name, sizeof bdf.name, "bdf");
    snprintf(ark0.name, sizeof ark0.name, "ark_dflt");
    snprintf(ark1.name, sizeof ark1.name, "ark_best");
    measure_rotbeam(n, RB_METHOD_RADAU, quick, reps, &ref, &radau, 0);
    static ark_cfg best;
    if (do_search) best = search(pb, &radau, &ref, quick);
    else if (n == 16 && quick) best = ARK_TUNED; /* quick: no search */
    char desc[200];
    printf("\n3. n = %d, work-precision, each point the fastest of %d runs; error = max |tip error| over 0..20 s\n", n,
           reps);
    cfg_describe(&ARK_DEFAULT, desc, sizeof desc);
    printf("   ark_dflt: %s (ARKODE's defaults)\n", desc);
    cfg_describe(&best, desc, sizeof desc);
    printf("   ark_best: %s%s\n", desc, do_search || !quick ? "" : " (the full run's search result, not searched here)");
    print_header();
    measure_rotbeam(n, RB_METHOD_RADAU, quick, reps, &ref, &radau, 1);
    measure_rotbeam(n, RB_METHOD_BDF, quick, reps, &ref, &bdf, 1);
    measure_ark(pb, &ARK_DEFAULT, quick, reps, &ref, &ark0, 1);
    const int same = !memcmp(&best, &ARK_DEFAULT, sizeof best);
    if (!same) measure_ark(pb, &best, quick, reps, &ref, &ark1, 1);
    const curve *others[3] = {&ark0, same ? &bdf : &ark1, &bdf};
    agreement(same ? &ark0 : &ark1, &ref);
    equal_accuracy(&radau, others, same ? 2 : 3);
    at_default_tolerances(n, &ref, others, same ? 1 : 2);
    problem_destroy(pb);
}

/* --one RTOL: ARKODE's defaults at n = 16, one run, its statistics (for checking the set-up) */
static int one_run(int argc, char **argv)
{
    problem *pb = problem_create(16);
    series sr, ref;
    point p;
    if (!pb || argc < 1) return 1;
    const double rtol = atof(argv[0]);
    ark_cfg c = ARK_DEFAULT;
    for (int k = 1; k + 1 < argc; k += 2) c = cfg_with(c, atoi(argv[k]), atoi(argv[k + 1]));
    rotbeam_run(16, RB_METHOD_RADAU, 1e-11, 1e-14, &ref, &p);
    const int fail = ark_run(pb, &c, rtol, rtol * 1e-3, &sr, &p);
    p.err = max_diff(&sr, &ref);
    char desc[200];
    cfg_describe(&c, desc, sizeof desc);
    printf("%s\n", desc);
    print_header();
    print_point("ark", &p);
    if (getenv("ARK_HISTORY"))
        for (int i = 0; i < sr.n; i += 10) printf("    t %5.1f tip %12.6e diff %10.2e\n", i / 10.0, ref.tip[i], sr.tip[i] - ref.tip[i]);
    problem_destroy(pb);
    return fail;
}

int main(int argc, char **argv)
{
    int quick = 0;
    for (int i = 1; i < argc; i++)
        if (!strcmp(argv[i], "--quick")) quick = 1;
        else if (!strcmp(argv[i], "--one") && i + 1 < argc) return one_run(argc - i - 1, argv + i + 1);
    openblas_set_num_threads(1);
    printf("rotbeam %s: SUNDIALS ARKODE (ARKStep, DIRK/ESDIRK) vs Radau IIA and BDF. Kane et al. spin-up to\n"
           "6 rad/s in 15 s, 20 s, full model; rotbeam's residual and Jacobian in all three%s\n",
           rb_version(), quick ? "\n(--quick: decade tolerances, one run per point, no settings search)" : "");
    case_n(16, quick, quick ? 1 : 3, !quick);
    case_n(64, quick, quick ? 1 : 3, 0);
    return 0;
}
