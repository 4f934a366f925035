/*
 * Time integration with SUNDIALS IDA (variable-order BDF, error-controlled) on the residual
 * form F(t, y, y') = 0 with y = [q; w]:
 *     F_q = q' - w,     F_w = R(t, q, w, w').
 * Newton matrix J = dF/dy + cj dF/dy' = [cj I, -I; A, B + cj M] (A, B, M the partials of R).
 * Eliminating the position block leaves the N x N bordered band system
 *     (A + cj B + cj^2 M) x_q = b_w + (B + cj M) b_q,     x_w = cj x_q - b_q,
 * so the custom linear solver below only factors a band LU with a Schur complement for the
 * hub border (linalg/bordered.c). The Jacobian is analytic (jacobian.c); no dense N x N
 * matrix exists anywhere on the time-stepping path. IDA owns the decision when to refresh
 * the Jacobian (modified Newton); our SUNMatrix is a thin handle on the two bordered matrices.
 */
#include <ida/ida.h>
#include <float.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include "core/error.h"
#include "dynamics/integrator.h"
#include "dynamics/radau.h"

struct rb_integrator {
    const rb_dyn *d;
    rb_dyn_held held; /* the digital controller's inputs (rb_integrator_reinit) */
    rb_dyn_work *ws;
    rb_radau *rad;     /* solver.method = radau: everything below is unused */
    long mark;         /* steps at the start of the output interval */
    rb_stop_reason reason;
    char detail[RB_STOP_DETAIL_SIZE];
    rb_sim_stats base; /* counts before the last restart */
    long max_steps;    /* for the whole run */
    int restarts;
    int N;
    rb_bordered *S, *T;
    double cj;
    double *bq, *bw, *tmp; /* band-order work vectors */
    int nonfinite;
    double nonfinite_t;
    char msg[256];
    SUNContext ctx;
    void *ida;
    N_Vector y, yp;
    SUNMatrix A;
    SUNLinearSolver LS;
};

/* ---- residual and Jacobian callbacks ---------------------------------------------------- */

static int residual(sunrealtype t, N_Vector y, N_Vector yp, N_Vector rr, void *user)
{
    rb_integrator *it = user;
    const int N = it->N;
    const double *Y = N_VGetArrayPointer(y), *YP = N_VGetArrayPointer(yp);
    double *R = N_VGetArrayPointer(rr);
    for (int i = 0; i < 2 * N; i++)
        if (!isfinite(Y[i]) || !isfinite(YP[i])) {
            if (!it->nonfinite) it->nonfinite_t = t;
            it->nonfinite = 1;
            return -1;
        }
    for (int i = 0; i < N; i++) R[i] = YP[i] - Y[N + i];
    rb_dyn_residual(it->d, t, Y, Y + N, YP + N, &it->held, R + N, NULL, it->ws);
    return 0;
}

static int jacobian(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, N_Vector rr, SUNMatrix J,
                    void *user, N_Vector t1, N_Vector t2, N_Vector t3)
{
    (void)rr;
    (void)J;
    (void)t1;
    (void)t2;
    (void)t3;
    rb_integrator *it = user;
    const int N = it->N;
    const double *Y = N_VGetArrayPointer(y), *YP = N_VGetArrayPointer(yp);
    rb_dyn_partials(it->d, t, Y, Y + N, YP + N, 1.0, cj, cj * cj, it->S, it->ws);
    rb_dyn_partials(it->d, t, Y, Y + N, YP + N, 0.0, 1.0, cj, it->T, it->ws);
    it->cj = cj;
    return 0;
}

/* ---- a SUNMatrix that only stands for the bordered matrices ---------------------------- */

static SUNMatrix_ID mat_id(SUNMatrix A)
{
    (void)A;
    return SUNMATRIX_CUSTOM;
}
static void mat_destroy(SUNMatrix A)
{
    if (!A) return;
    free(A->ops);
    free(A);
}
static int mat_zero(SUNMatrix A)
{
    (void)A;
    return 0; /* the Jacobian routine assembles from scratch */
}
static SUNMatrix mat_new(SUNContext ctx, void *content);
static SUNMatrix mat_clone(SUNMatrix A) { return mat_new(A->sunctx, A->content); }
static SUNMatrix mat_new(SUNContext ctx, void *content)
{
    SUNMatrix A = calloc(1, sizeof *A);
    if (!A) return NULL;
    A->ops = calloc(1, sizeof *A->ops);
    if (!A->ops) {
        free(A);
        return NULL;
    }
    A->ops->getid = mat_id;
    A->ops->clone = mat_clone;
    A->ops->destroy = mat_destroy;
    A->ops->zero = mat_zero;
    A->content = content;
    A->sunctx = ctx;
    return A;
}

/* ---- the linear solver: bordered band LU of the reduced system ------------------------ */

static SUNLinearSolver_Type ls_type(SUNLinearSolver S)
{
    (void)S;
    return SUNLINEARSOLVER_DIRECT;
}
static SUNLinearSolver_ID ls_id(SUNLinearSolver S)
{
    (void)S;
    return SUNLINEARSOLVER_CUSTOM;
}
static int ls_init(SUNLinearSolver S)
{
    (void)S;
    return SUNLS_SUCCESS;
}
static int ls_setup(SUNLinearSolver S, SUNMatrix A)
{
    (void)A;
    rb_integrator *it = S->content;
    return rb_bordered_factor(it->S) == 0 ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
}
static int ls_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype tol)
{
    (void)A;
    (void)tol;
    rb_integrator *it = S->content;
    const rb_dyn *d = it->d;
    const int N = it->N;
    const double *B = N_VGetArrayPointer(b);
    double *X = N_VGetArrayPointer(x);
    rb_dyn_to_band(d, B, it->bq);     /* b_q */
    rb_dyn_to_band(d, B + N, it->bw); /* b_w */
    rb_bordered_matvec(it->T, it->bq, it->tmp);
    for (int i = 0; i < N; i++) it->bw[i] += it->tmp[i];
    if (rb_bordered_solve(it->S, it->bw) != 0) return SUNLS_PACKAGE_FAIL_UNREC;
    for (int i = 0; i < N; i++) it->tmp[i] = it->cj * it->bw[i] - it->bq[i];
    rb_dyn_from_band(d, it->bw, X);
    rb_dyn_from_band(d, it->tmp, X + N);
    return SUNLS_SUCCESS;
}
static int ls_free(SUNLinearSolver S)
{
    if (!S) return 0;
    free(S->ops);
    free(S);
    return 0;
}

/* IDAGetReturnFlagName returns a malloc'ed string: copy it and free it */
static const char *flag_name(int flag, char *buf, size_t n)
{
    char *s = IDAGetReturnFlagName(flag);
    snprintf(buf, n, "%s", s ? s : "IDA_UNKNOWN");
    free(s);
    return buf;
}

static void silent_errors(int code, const char *module, const char *function, char *msg, void *user)
{
    (void)code;
    (void)module;
    rb_integrator *it = user;
    snprintf(it->msg, sizeof it->msg, "%s: %s", function, msg);
}

/* ---- public (internal) interface -------------------------------------------------------- */

static void raw_stats(const rb_integrator *it, rb_sim_stats *st);

void rb_integrator_destroy(rb_integrator *it)
{
    if (!it) return;
    rb_radau_destroy(it->rad);
    if (it->ida) IDAFree(&it->ida);
    if (it->LS) ls_free(it->LS);
    if (it->A) mat_destroy(it->A);
    if (it->y) N_VDestroy(it->y);
    if (it->yp) N_VDestroy(it->yp);
    if (it->ctx) SUNContext_Free(&it->ctx);
    rb_bordered_destroy(it->S);
    rb_bordered_destroy(it->T);
    free(it->bq);
    free(it->bw);
    free(it->tmp);
    rb_dyn_work_destroy(it->ws);
    free(it);
}

/* Absolute tolerances: atol on the coordinates; on the velocities (which only enter the Newton
   convergence test, see ida_error_test_on_q) atol * 1e3 / T with T the beam's time scale
   sqrt(rho A L^4 / EI). Without that, the roundoff of x_w = cj x_q - b_q (amplified by cj ~ 1/h)
   stalls Newton at tiny steps on fine meshes. */
static int ida_tolerances(rb_integrator *it, const rb_dyn *d)
{
    const int N = it->N;
    const rb_sim_options *o = &d->o;
    N_Vector av = N_VClone(it->y);
    if (!av) return IDA_MEM_FAIL;
    const rb_fe *fe = d->fe;
    const double T = sqrt(fe->rhoA * pow(fe->L, 4) / fe->EI);
    double *AV = N_VGetArrayPointer(av);
    for (int i = 0; i < 2 * N; i++) AV[i] = i < N ? o->atol : o->atol * 1e3 / T;
    const int flag = IDASVtolerances(it->ida, o->rtol, av);
    N_VDestroy(av);
    return flag;
}

/* The local error test is applied to the coordinates q only (the velocities are flagged
   "algebraic" for the test, IDASetSuppressAlg): a point-force pluck gives the highest FE modes
   velocity amplitudes above any useful atol but negligible displacements; testing q lets BDF2
   damp them instead of resolving frequencies of 1e5-1e6 rad/s. */
static int ida_error_test_on_q(rb_integrator *it)
{
    const int N = it->N;
    N_Vector id = N_VClone(it->y);
    if (!id) return IDA_MEM_FAIL;
    double *ID = N_VGetArrayPointer(id);
    for (int i = 0; i < 2 * N; i++) ID[i] = i < N ? 1.0 : 0.0;
    int flag = IDASetId(it->ida, id);
    if (!flag) flag = IDASetSuppressAlg(it->ida, SUNTRUE);
    N_VDestroy(id);
    return flag;
}

/* IDA on the residual with our linear solver, tolerances, order limit and step limit */
static int ida_configure(rb_integrator *it, const rb_dyn *d)
{
    int flag = IDASetErrHandlerFn(it->ida, silent_errors, it);
    if (!flag) flag = IDAInit(it->ida, residual, 0.0, it->y, it->yp);
    if (!flag) flag = IDASetUserData(it->ida, it);
    if (!flag) flag = ida_tolerances(it, d);
    if (!flag) flag = IDASetLinearSolver(it->ida, it->LS, it->A);
    if (!flag) flag = IDASetJacFn(it->ida, jacobian);
    /* BDF orders above 2 are not A-stable: the undamped stiff bending and axial modes (eigenvalues
       on the imaginary axis) would force tiny steps. BDF2 is A-stable and damps them. */
    if (!flag) flag = IDASetMaxOrd(it->ida, 2);
    if (!flag) flag = ida_error_test_on_q(it);
    it->max_steps = d->o.max_steps > 0 ? d->o.max_steps : RB_DEFAULT_MAX_STEPS;
    if (!flag) flag = IDASetMaxNumSteps(it->ida, it->max_steps);
    return flag;
}

/* the operations of our SUNLinearSolver (the bordered band LU of the reduced system) */
static void linear_solver_ops(rb_integrator *it)
{
    it->LS->content = it;
    it->LS->ops->gettype = ls_type;
    it->LS->ops->getid = ls_id;
    it->LS->ops->initialize = ls_init;
    it->LS->ops->setup = ls_setup;
    it->LS->ops->solve = ls_solve;
    it->LS->ops->free = ls_free;
}

/* the work space, vectors and IDA objects of the BDF path */
static int ida_allocate(rb_integrator *it, const rb_dyn *d)
{
    const int N = it->N;
    it->S = rb_bordered_create(d->nb, d->kd, d->has_hub);
    it->T = rb_bordered_create(d->nb, d->kd, d->has_hub);
    it->bq = malloc((size_t)N * sizeof(double));
    it->bw = malloc((size_t)N * sizeof(double));
    it->tmp = malloc((size_t)N * sizeof(double));
    it->ws = rb_dyn_work_create(d);
    if (!it->S || !it->T || !it->bq || !it->bw || !it->tmp || !it->ws || SUNContext_Create(NULL, &it->ctx) != 0)
        return -1;
    it->y = N_VNew_Serial(2 * N, it->ctx);
    it->yp = N_VNew_Serial(2 * N, it->ctx);
    it->ida = IDACreate(it->ctx);
    it->A = mat_new(it->ctx, it);
    it->LS = SUNLinSolNewEmpty(it->ctx);
    return it->y && it->yp && it->ida && it->A && it->LS ? 0 : -1;
}

rb_status rb_integrator_create(const rb_dyn *d, const double *q0, const double *w0, const double *a0,
                               rb_integrator **out, rb_error *err)
{
    *out = NULL;
    rb_integrator *it = calloc(1, sizeof *it);
    if (!it) return rb_error_set(err, RB_ERR_NOMEM, "out of memory");
    it->d = d;
    it->N = d->N;
    const int N = d->N;
    if (d->o.method == RB_METHOD_RADAU) {
        rb_status st = rb_radau_create(d, q0, w0, a0, &it->rad, err);
        if (st != RB_OK) {
            rb_integrator_destroy(it);
            return st;
        }
        *out = it;
        return RB_OK;
    }
    if (ida_allocate(it, d)) {
        rb_integrator_destroy(it);
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory (integrator, %d DOFs)", N);
    }
    linear_solver_ops(it);
    double *Y = N_VGetArrayPointer(it->y), *YP = N_VGetArrayPointer(it->yp);
    memcpy(Y, q0, (size_t)N * sizeof *Y);
    memcpy(Y + N, w0, (size_t)N * sizeof *Y);
    memcpy(YP, w0, (size_t)N * sizeof *YP);
    memcpy(YP + N, a0, (size_t)N * sizeof *YP);
    const int flag = ida_configure(it, d);
    if (flag) {
        char name[64];
        rb_status st = rb_error_set(err, RB_ERR_SOLVER, "IDA set-up failed: %s (%s)",
                                    flag_name(flag, name, sizeof name), it->msg);
        rb_integrator_destroy(it);
        return st;
    }
    *out = it;
    return RB_OK;
}

static rb_status stopped(rb_integrator *it, rb_stop_reason why, rb_status st, rb_error *err, double t)
{
    it->reason = why;
    return rb_error_set(err, st, "integration stopped at t = %.9g s: %s", t, it->detail);
}

rb_status rb_integrator_advance(rb_integrator *it, double tout, double tstop, double *t, double **q, double **w,
                                double **a, rb_error *err)
{
    if (it->rad) return rb_radau_advance(it->rad, tout, tstop, t, q, w, a, err);
    sunrealtype tret = 0.0;
    rb_sim_stats st;
    rb_integrator_stats(it, &st);
    const long left = it->max_steps - (st.steps - it->mark);
    double *Y = N_VGetArrayPointer(it->y), *YP = N_VGetArrayPointer(it->yp);
    *q = Y;
    *w = Y + it->N;
    *a = YP + it->N;
    *t = st.t_reached;
    if (left <= 0) {
        snprintf(it->detail, sizeof it->detail, "the step limit solver.max_steps = %ld was reached", it->max_steps);
        return stopped(it, RB_STOP_STEP_LIMIT, RB_ERR_SOLVER, err, st.t_reached);
    }
    IDASetMaxNumSteps(it->ida, left);
    /* always set: IDA 6.4 keeps a stop time once reached (no IDAClearStopTime) */
    IDASetStopTime(it->ida, isfinite(tstop) ? tstop : DBL_MAX);
    int flag = IDASolve(it->ida, tout, &tret, it->y, it->yp, IDA_NORMAL);
    *t = tret;
    if (it->nonfinite) {
        snprintf(it->detail, sizeof it->detail, "non-finite value in the state at t = %.9g s: the motion diverged",
                 it->nonfinite_t);
        return stopped(it, RB_STOP_UNSTABLE, RB_ERR_NONFINITE, err, it->nonfinite_t);
    }
    if (flag == IDA_TOO_MUCH_WORK) {
        snprintf(it->detail, sizeof it->detail, "the step limit solver.max_steps = %ld was reached", it->max_steps);
        return stopped(it, RB_STOP_STEP_LIMIT, RB_ERR_SOLVER, err, tret);
    }
    if (flag < 0) {
        sunrealtype tcur = tret;
        IDAGetCurrentTime(it->ida, &tcur);
        char name[64];
        snprintf(it->detail, sizeof it->detail, "%.40s%s%.150s", flag_name(flag, name, sizeof name),
                 it->msg[0] ? ": " : "", it->msg);
        const int collapse = flag == IDA_ERR_FAIL || flag == IDA_CONV_FAIL || flag == IDA_TOO_MUCH_ACC;
        return stopped(it, collapse ? RB_STOP_STEP_COLLAPSE : RB_STOP_FAILED, RB_ERR_SOLVER, err, tcur);
    }
    for (int i = 0; i < 2 * it->N; i++)
        if (!isfinite(Y[i])) {
            snprintf(it->detail, sizeof it->detail, "non-finite value in the state at t = %.9g s", tret);
            return stopped(it, RB_STOP_UNSTABLE, RB_ERR_NONFINITE, err, tret);
        }
    return RB_OK;
}

void rb_integrator_mark(rb_integrator *it)
{
    if (it->rad) {
        rb_radau_mark(it->rad);
        return;
    }
    rb_sim_stats st;
    rb_integrator_stats(it, &st);
    it->mark = st.steps;
}

rb_status rb_integrator_reinit(rb_integrator *it, double t, const double *a, const rb_dyn_held *u,
                               rb_error *err)
{
    if (it->rad) return rb_radau_reinit(it->rad, t, a, u, err);
    it->held = u ? *u : (rb_dyn_held){0.0, 0.0};
    const int N = it->N;
    double *YP = N_VGetArrayPointer(it->yp);
    for (int i = 0; i < N; i++) YP[N + i] = a[i];
    /* keep the statistics across restarts */
    rb_sim_stats before;
    raw_stats(it, &before);
    it->base.steps += before.steps;
    it->base.residual_evals += before.residual_evals;
    it->base.jacobian_evals += before.jacobian_evals;
    it->base.newton_iters += before.newton_iters;
    it->base.newton_fails += before.newton_fails;
    it->base.error_test_fails += before.error_test_fails;
    it->base.factorizations += before.factorizations;
    it->restarts++;
    int flag = IDAReInit(it->ida, t, it->y, it->yp);
    char name[64];
    if (flag)
        return rb_error_set(err, RB_ERR_SOLVER, "IDA restart at t = %.9g s failed: %s", t,
                            flag_name(flag, name, sizeof name));
    return RB_OK;
}

void rb_integrator_stats(const rb_integrator *it, rb_sim_stats *st)
{
    if (it->rad) {
        rb_radau_stats(it->rad, st);
        return;
    }
    rb_sim_stats now;
    raw_stats(it, &now);
    st->steps = now.steps + it->base.steps;
    st->residual_evals = now.residual_evals + it->base.residual_evals;
    st->jacobian_evals = now.jacobian_evals + it->base.jacobian_evals;
    st->newton_iters = now.newton_iters + it->base.newton_iters;
    st->newton_fails = now.newton_fails + it->base.newton_fails;
    st->error_test_fails = now.error_test_fails + it->base.error_test_fails;
    st->factorizations = now.factorizations + it->base.factorizations;
    st->t_reached = now.t_reached;
    st->stop_reason = it->reason;
    snprintf(st->stop_detail, sizeof st->stop_detail, "%s", it->reason ? it->detail : "");
}

static void raw_stats(const rb_integrator *it, rb_sim_stats *st)
{
    long v = 0;
    IDAGetNumSteps(it->ida, &v);
    st->steps = v;
    IDAGetNumResEvals(it->ida, &v);
    st->residual_evals = v;
    IDAGetNumJacEvals(it->ida, &v);
    st->jacobian_evals = v;
    IDAGetNumNonlinSolvIters(it->ida, &v);
    st->newton_iters = v;
    IDAGetNumNonlinSolvConvFails(it->ida, &v);
    st->newton_fails = v;
    IDAGetNumErrTestFails(it->ida, &v);
    st->error_test_fails = v;
    IDAGetNumLinSolvSetups(it->ida, &v);
    st->factorizations = v;
    sunrealtype t = 0.0;
    IDAGetCurrentTime(it->ida, &t);
    st->t_reached = t;
}
