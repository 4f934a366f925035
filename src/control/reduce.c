/*
 * Modal reduced model of the open-loop plant (rb_plant_reduce) and the dense frequency response
 * of a (small) state-space model (rb_plant_freqresp).
 *
 * The plant linearised about the steady spin (rb_plant_create, hub free) is, in second-order
 * form, M q'' + B q' + A q = E u with the outputs y = C_q q + C_w q' + C_a q'' + D u (tip and
 * sensor picks; the root torque's reactions by unit perturbations as in plant.c, exact about
 * the steady state). The modes of the undamped pencil
 * sym(A) phi = lambda M phi (LAPACK dsygvd, M-orthonormal) give T = [phi_0 .. phi_K]: phi_0 is
 * the rigid-body rotation of the free hub (lambda = 0: the hub angle does not appear in A), then
 * the K lowest flexible modes. With q = T eta:
 *     eta'' + B_m eta' + A_m eta = E_m u,   B_m = T^T B T, A_m = T^T A T, E_m = T^T E,
 * y = C_q T eta + C_w T eta' + C_a T eta'' + D u with eta'' from the reduced equation, i.e.
 * x_r = [eta; eta'], A_r = [0 I; -A_m  -B_m], B_r = [0; E_m], C_r = [C_q T - C_a T A_m,
 * C_w T - C_a T B_m], D_r = D + C_a T E_m. The static correction adds the truncated flexible modes'
 * quasi-static response to D: D_r += C_q (sum_{k > K} phi_k phi_k^T / lambda_k) E (residual
 * flexibility), which makes the DC response of the beam outputs exact.
 */
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "control/linear.h"
#include "control/plant_internal.h"
#include "core/error.h"

typedef struct modal_basis {
    int N, r;          /* DOFs, basis size K + 1 */
    double *lambda;    /* N eigenvalues */
    double *phi;       /* N x N, column k = mode k (row-major: phi[i * N + k]) */
    double *A, *B, *E; /* dense dR/dq, dR/dw (N x N), inputs (N x 2) */
    double *Cq, *Cw, *Ca; /* NYR x N output coefficients of q, q', q'' */
    double D[6];          /* NYR x 2 */
} modal_basis;

#define NYR 3 /* the outputs of rb_plant_create */

static void basis_free(modal_basis *b)
{
    free(b->lambda);
    free(b->phi);
    free(b->A);
    free(b->B);
    free(b->E);
    free(b->Cq);
    free(b->Cw);
    free(b->Ca);
}

/* tip and sensor picks; the root torque S0 R - M0 by unit perturbations of the reactions */
static void output_rows(const rb_linear *l, int itp, modal_basis *b, double *q, double *w, double *a)
{
    const rb_dyn *d = l->d;
    const int N = l->N;
    b->Cq[0 * N + d->ov + d->nv - 2] = 1.0;
    b->Cq[1 * N + itp] = 1.0;
    memcpy(q, l->q0, (size_t)N * sizeof *q);
    memcpy(w, l->w0, (size_t)N * sizeof *w);
    memset(a, 0, (size_t)N * sizeof *a);
    double S0, M0;
    rb_dyn_root_forces(d, 0.0, q, w, a, NULL, &S0, &M0);
    const double base = S0 * l->fe->R - M0;
    for (int kind = 0; kind < 3; kind++)
        for (int j = 0; j < N; j++) {
            double *z = kind == 0 ? q : kind == 1 ? w : a, *c = kind == 0 ? b->Cq : kind == 1 ? b->Cw : b->Ca;
            const double keep = z[j];
            z[j] = keep + 1.0;
            rb_dyn_root_forces(d, 0.0, q, w, a, NULL, &S0, &M0);
            z[j] = keep;
            c[2 * N + j] = S0 * l->fe->R - M0 - base;
        }
    memset(b->D, 0, sizeof b->D);
    b->D[2 * 2 + 1] = 1.0; /* the piezo moment's root end, taken by the clamp */
}

/* the dense second-order plant of rb_plant_create's options and its undamped modes */
static rb_status modes_of(const rb_params *p, const rb_sim_options *o, modal_basis *b, rb_error *err)
{
    rb_sim_options po = *o;
    po.profile = RB_MOTION_TORQUE;
    po.control.ppf_enabled = 0;
    po.control.mef_enabled = 0;
    rb_params pp;
    const double lp = o->control.ppf_patch_length;
    rb_status st = rb_fe_patch_params(p, lp, &pp, err);
    if (st != RB_OK) return st;
    rb_linear *l = NULL;
    st = rb_linear_create(&pp, &po, &l, err);
    if (st != RB_OK) return st;
    const int N = l->N, patch = rb_fe_node_at(l->fe, lp), itp = l->d->ov + 2 * (patch - 1) + 1;
    b->N = N;
    b->lambda = malloc((size_t)N * sizeof *b->lambda);
    b->phi = malloc((size_t)N * N * sizeof *b->phi);
    b->A = malloc((size_t)N * N * sizeof *b->A);
    b->B = malloc((size_t)N * N * sizeof *b->B);
    b->E = calloc((size_t)N * 2, sizeof *b->E);
    b->Cq = calloc((size_t)NYR * N, sizeof *b->Cq);
    b->Cw = calloc((size_t)NYR * N, sizeof *b->Cw);
    b->Ca = calloc((size_t)NYR * N, sizeof *b->Ca);
    double *Mc = malloc((size_t)N * N * sizeof *Mc), *work = malloc((size_t)3 * N * sizeof *work);
    if (!b->lambda || !b->phi || !b->A || !b->B || !b->E || !b->Cq || !b->Cw || !b->Ca || !Mc || !work) {
        free(Mc);
        free(work);
        rb_linear_destroy(l);
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory (reduced model, %d DOFs)", N);
    }
    memcpy(b->A, l->A, (size_t)N * N * sizeof *b->A);
    memcpy(b->B, l->B, (size_t)N * N * sizeof *b->B);
    memcpy(Mc, l->M, (size_t)N * N * sizeof *Mc);
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) b->phi[i * N + j] = 0.5 * (l->A[i * N + j] + l->A[j * N + i]);
    b->E[l->d->oa * 2 + 0] = 1.0;
    b->E[itp * 2 + 1] = 1.0;
    output_rows(l, itp, b, work, work + N, work + 2 * N);
    free(work);
    rb_linear_destroy(l);
    lapack_int info = LAPACKE_dsygvd(LAPACK_ROW_MAJOR, 1, 'V', 'U', N, b->phi, N, Mc, N, b->lambda);
    free(Mc);
    if (info != 0) return rb_error_set(err, RB_ERR_LAPACK, "reduced model: the modal eigenproblem failed (info %d)", (int)info);
    return RB_OK;
}

/* T^T X T (r x r) for a dense N x N X */
static void project(const modal_basis *b, const double *X, double *out)
{
    const int N = b->N, r = b->r;
    double *XT = malloc((size_t)N * r * sizeof *XT);
    if (!XT) return;
    for (int i = 0; i < N; i++)
        for (int k = 0; k < r; k++) {
            double s = 0.0;
            for (int j = 0; j < N; j++) s += X[i * N + j] * b->phi[j * N + k];
            XT[i * r + k] = s;
        }
    for (int a = 0; a < r; a++)
        for (int k = 0; k < r; k++) {
            double s = 0.0;
            for (int i = 0; i < N; i++) s += b->phi[i * N + a] * XT[i * r + k];
            out[a * r + k] = s;
        }
    free(XT);
}

/* the rows of A and B of the modal coordinates eta' = deta/dt (projected Ar, Br, T^T E) and the
   state names */
static void modal_states(const modal_basis *b, const double *Ar, const double *Br, rb_plant *pl)
{
    const int N = b->N, r = b->r, nx = 2 * r;
    for (int a = 0; a < r; a++) {
        pl->A[a * nx + r + a] = 1.0;
        for (int k = 0; k < r; k++) {
            pl->A[(r + a) * nx + k] = -Ar[a * r + k];
            pl->A[(r + a) * nx + r + k] = -Br[a * r + k];
        }
        for (int i = 0; i < 2; i++) {
            double s = 0.0;
            for (int j = 0; j < N; j++) s += b->phi[j * N + a] * b->E[j * 2 + i];
            pl->B[(r + a) * 2 + i] = s;
        }
        snprintf(pl->names[a], 24, a == 0 ? "eta_rigid" : "eta_%d", a);
        snprintf(pl->names[r + a], 24, a == 0 ? "deta_rigid/dt" : "deta_%d/dt", a);
    }
}

/* C and D of the outputs C_q q + C_w w + C_a a + D u with q = T eta and a from the state equations */
static rb_status modal_outputs(const modal_basis *b, const double *Ar, const double *Br, rb_plant *pl,
                               rb_error *err)
{
    const int N = b->N, r = b->r, nx = 2 * r;
    /* T^T-side rows: C_x T for x = q, w, a (NYR x r) */
    double *CT = calloc((size_t)3 * NYR * r, sizeof *CT);
    if (!CT) return rb_error_set(err, RB_ERR_NOMEM, "out of memory (reduced model)");
    const double *Cx[3] = {b->Cq, b->Cw, b->Ca};
    for (int x = 0; x < 3; x++)
        for (int o = 0; o < NYR; o++)
            for (int k = 0; k < r; k++) {
                double s = 0.0;
                for (int j = 0; j < N; j++) s += Cx[x][o * N + j] * b->phi[j * N + k];
                CT[(x * NYR + o) * r + k] = s;
            }
    for (int o = 0; o < NYR; o++) {
        const double *cq = CT + (0 * NYR + o) * r, *cw = CT + (1 * NYR + o) * r, *ca = CT + (2 * NYR + o) * r;
        for (int k = 0; k < r; k++) {
            double sa = 0.0, sb = 0.0;
            for (int a = 0; a < r; a++) {
                sa += ca[a] * Ar[a * r + k];
                sb += ca[a] * Br[a * r + k];
            }
            pl->C[o * nx + k] = cq[k] - sa;
            pl->C[o * nx + r + k] = cw[k] - sb;
        }
        for (int i = 0; i < 2; i++) {
            double s = b->D[o * 2 + i];
            for (int a = 0; a < r; a++) s += ca[a] * pl->B[(r + a) * 2 + i];
            pl->D[o * 2 + i] = s;
        }
    }
    free(CT);
    return RB_OK;
}

/* the static correction of the modes left out: D += C_q phi_k phi_k^T E / lambda_k, k >= r */
static void static_correction_of(const modal_basis *b, rb_plant *pl)
{
    const int N = b->N, r = b->r;
    for (int k = r; k < N; k++) {
        double pe[2] = {0.0, 0.0};
        for (int j = 0; j < N; j++)
            for (int i = 0; i < 2; i++) pe[i] += b->phi[j * N + k] * b->E[j * 2 + i];
        for (int o = 0; o < NYR; o++) {
            double cp = 0.0;
            for (int j = 0; j < N; j++) cp += b->Cq[o * N + j] * b->phi[j * N + k];
            for (int i = 0; i < 2; i++) pl->D[o * 2 + i] += cp * pe[i] / b->lambda[k];
        }
    }
}

static rb_status assemble(const modal_basis *b, int static_correction, rb_plant *pl,
                          rb_error *err)
{
    const int r = b->r, nx = 2 * r;
    pl->nx = nx;
    pl->nu = 2;
    pl->ny = NYR;
    pl->A = calloc((size_t)nx * nx, sizeof *pl->A);
    pl->B = calloc((size_t)nx * 2, sizeof *pl->B);
    pl->C = calloc((size_t)pl->ny * nx, sizeof *pl->C);
    pl->D = malloc((size_t)pl->ny * 2 * sizeof *pl->D);
    pl->names = calloc((size_t)nx, sizeof *pl->names);
    double *Ar = malloc((size_t)r * r * sizeof *Ar), *Br = malloc((size_t)r * r * sizeof *Br);
    rb_status st = RB_OK;
    if (!pl->A || !pl->B || !pl->C || !pl->D || !pl->names || !Ar || !Br) {
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (reduced model)");
    } else {
        project(b, b->A, Ar);
        project(b, b->B, Br);
        modal_states(b, Ar, Br, pl);
        st = modal_outputs(b, Ar, Br, pl, err);
    }
    free(Ar);
    free(Br);
    if (st == RB_OK && static_correction) static_correction_of(b, pl);
    return st;
}

rb_status rb_plant_reduce(const rb_params *p, const rb_analysis_options *a, int modes, int static_correction,
                          rb_plant **out, rb_error *err)
{
    if (out) *out = NULL;
    if (!p || !a || !out) return rb_error_set(err, RB_ERR_INVALID, "rb_plant_reduce: NULL argument");
    modal_basis b = {0};
    rb_sim_options so;
    rb_status st = rb_analysis_sim_options(a, &so, err);
    const rb_sim_options *o = &so;
    if (st == RB_OK) st = modes_of(p, o, &b, err);
    if (st == RB_OK && !(modes >= 1 && modes <= b.N - 1))
        st = rb_error_set(err, RB_ERR_RANGE, "--modes %d: accepted 1 .. %d (the flexible modes of the %d-DOF model)",
                          modes, b.N - 1, b.N);
    /* the rigid-body mode first: lambda_0 = 0 to round-off against the first flexible one */
    if (st == RB_OK && !(fabs(b.lambda[0]) <= 1e-8 * fabs(b.lambda[1])))
        st = rb_error_set(err, RB_ERR_LAPACK, "reduced model: no rigid-body mode (lambda_0 = %g, lambda_1 = %g)",
                          b.lambda[0], b.lambda[1]);
    if (st == RB_OK && !(b.lambda[1] > 0))
        st = rb_error_set(err, RB_ERR_UNSUPPORTED,
                          "reduced model: the linearised plant has a non-positive flexible stiffness (lambda_1 = %g): "
                          "it is unstable at this speed, no modal model",
                          b.lambda[1]);
    rb_plant *pl = NULL;
    if (st == RB_OK) {
        b.r = modes + 1;
        pl = calloc(1, sizeof *pl);
        st = pl ? assemble(&b, static_correction, pl, err) : rb_error_set(err, RB_ERR_NOMEM, "out of memory");
    }
    basis_free(&b);
    if (st != RB_OK) {
        rb_plant_destroy(pl);
        return st;
    }
    *out = pl;
    return RB_OK;
}

rb_status rb_plant_freqresp(const rb_plant *pl, int n, const double *omega, double *re, double *im, rb_error *err)
{
    if (!pl || !omega || n < 1) return rb_error_set(err, RB_ERR_INVALID, "rb_plant_freqresp: no frequencies");
    const int nx = pl->nx, nu = pl->nu, ny = pl->ny;
    double complex *Z = malloc((size_t)nx * nx * sizeof *Z), *X = malloc((size_t)nx * nu * sizeof *X);
    lapack_int *piv = malloc((size_t)nx * sizeof *piv);
    rb_status st = RB_OK;
    if (!Z || !X || !piv) st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (frequency response, %d states)", nx);
    for (int k = 0; k < n && st == RB_OK; k++) {
        for (int i = 0; i < nx; i++) {
            for (int j = 0; j < nx; j++) Z[i * nx + j] = (i == j ? I * omega[k] : 0.0) - pl->A[i * nx + j];
            for (int j = 0; j < nu; j++) X[i * nu + j] = pl->B[i * nu + j];
        }
        const lapack_int info = LAPACKE_zgesv(LAPACK_ROW_MAJOR, nx, nu, Z, nx, piv, X, nu);
        for (int o = 0; o < ny; o++)
            for (int i = 0; i < nu; i++) {
                double complex y = pl->D[o * nu + i];
                for (int j = 0; j < nx && info == 0; j++) y += pl->C[o * nx + j] * X[j * nu + i];
                const size_t at = ((size_t)k * ny + o) * nu + i;
                if (re) re[at] = info == 0 ? creal(y) : INFINITY;
                if (im) im[at] = info == 0 ? cimag(y) : 0.0;
            }
    }
    free(Z);
    free(X);
    free(piv);
    return st;
}
