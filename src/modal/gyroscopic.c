/*
 * Full model (Eqs. 44-46) linearised about the steady state at hub speed W: the axial field u
 * keeps its Coriolis coupling 2W C_uv with the in-plane transverse field v.
 *
 * Clamped hub (prescribed speed):
 *   [Mu 0; 0 Mv] q'' + 2W [0 -C_uv; C_vu 0] q' + [Ku - W^2 Mu, 0; 0, K_W] q = 0,  q = [u; v].
 * Free hub: the hub speed perturbation b = alpha' - W is cyclic; with the steady stretch
 * u0 = W^2 (Ku - W^2 Mu)^{-1} Ku2, p = Mu u0 + Ku2, c = Cv^T + C_vu u0 and
 * J0 = I_h + I_b + u0^T Mu u0 + 2 Ku2^T u0, the linearised angular momentum
 * J0 b + 2W p^T u + c^T v' = 0 eliminates b and leaves the gyroscopic system
 *   Mu u'' - 2W (C_uv - p c^T/J0) v' + (Ku - W^2 Mu + 4 W^2 p p^T / J0) u = 0
 *   (Mv - c c^T/J0) v'' + 2W (C_vu - c p^T/J0) u' + K_W v = 0.
 * Flapwise bending has no Coriolis coupling with u (G = 0).
 *
 * With P = diag(K, M) = L L^T and S = [0 K; -K -G], lambda P z = S z; the matrix
 * H = i L^T S^{-1} L is Hermitian with eigenvalues +-1/omega, so the lowest frequencies are the
 * largest eigenvalues and come out with full relative accuracy (zheevd).
 * Dense: O(N^3) with N = 3n; meant for the modest meshes a modal study of the full model needs.
 */
#include <complex.h>
#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "modal/modal_internal.h"

#define RB_GYRO_MAX_DOFS 6000

static void band_to_dense(const rb_band *b, double *a, int lda, int off)
{
    for (int i = 0; i < b->n; i++)
        for (int j = 0; j < b->n; j++) a[(size_t)(off + i) * lda + off + j] = rb_band_get(b, i, j);
}

typedef struct gyro_ws {
    int N, nu, nv;
    double *M, *K, *G; /* N x N row-major */
    double *Cuv;       /* nu x nv row-major */
    double *u0, *p, *c;
    double J0;
    double *Mcopy;     /* M before its factorisation */
} gyro_ws;

static void gyro_free(gyro_ws *w)
{
    free(w->M);
    free(w->K);
    free(w->G);
    free(w->Cuv);
    free(w->u0);
    free(w->p);
    free(w->c);
    free(w->Mcopy);
}

/* dense M = diag(Mu, Mv), K = diag(Ku - W^2 Mu, K_W) and C_uv (in-plane only) */
static void dense_matrices(const rb_fe *fe, rb_plane plane, double W, const rb_band *Kw, gyro_ws *w)
{
    const int nu = w->nu, nv = w->nv, N = w->N;
    band_to_dense(fe->Mu, w->M, N, 0);
    band_to_dense(fe->Mv, w->M, N, nu);
    band_to_dense(fe->Ku, w->K, N, 0);
    band_to_dense(Kw, w->K, N, nu);
    for (int i = 0; i < nu; i++)
        for (int j = 0; j < nu; j++) w->K[(size_t)i * N + j] -= W * W * rb_band_get(fe->Mu, i, j);
    if (plane != RB_PLANE_INPLANE) return;
    for (int e = 0; e < fe->n; e++) {
        int dv[4], du[2];
        rb_fe_element_dofs(e, dv, du);
        for (int a = 0; a < 2; a++)
            for (int b = 0; b < 4; b++)
                if (du[a] >= 0 && dv[b] >= 0) w->Cuv[(size_t)du[a] * nv + dv[b]] += rb_fe_cuv(fe, e)[4 * a + b];
    }
}

/* the free hub: steady stretch u0, p, c, J0, and the elimination of the hub speed from M and K */
static rb_status free_hub_terms(const rb_fe *fe, double W, gyro_ws *w, rb_error *err)
{
    const int nu = w->nu, nv = w->nv, N = w->N;
    /* steady stretch u0: (Ku - W^2 Mu) u0 = W^2 Ku2 */
    double *A = malloc((size_t)nu * nu * sizeof *A);
    lapack_int *ipiv = malloc((size_t)nu * sizeof *ipiv);
    if (!A || !ipiv) {
        free(A);
        free(ipiv);
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory (steady stretch)");
    }
    for (int i = 0; i < nu; i++) {
        w->u0[i] = W * W * fe->Ku2[i];
        for (int j = 0; j < nu; j++) A[(size_t)i * nu + j] = w->K[(size_t)i * N + j];
    }
    lapack_int info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, nu, 1, A, nu, ipiv, w->u0, 1);
    free(A);
    free(ipiv);
    if (info != 0) return rb_error_set(err, RB_ERR_LAPACK, "axial stiffness singular at speed %g rad/s", W);
    double mu0 = 0.0, k0 = 0.0;
    for (int i = 0; i < nu; i++) {
        double s = fe->Ku2[i];
        for (int j = 0; j < nu; j++) s += rb_band_get(fe->Mu, i, j) * w->u0[j];
        w->p[i] = s;
        mu0 += (s - fe->Ku2[i]) * w->u0[i];
        k0 += fe->Ku2[i] * w->u0[i];
    }
    w->J0 = fe->Ih + fe->Ib + mu0 + 2.0 * k0;
    for (int j = 0; j < nv; j++) {
        double s = fe->Cv[j];
        for (int i = 0; i < nu; i++) s += w->Cuv[(size_t)i * nv + j] * w->u0[i];
        w->c[j] = s;
    }
    for (int i = 0; i < nv; i++)
        for (int j = 0; j < nv; j++) w->M[(size_t)(nu + i) * N + nu + j] -= w->c[i] * w->c[j] / w->J0;
    for (int i = 0; i < nu; i++)
        for (int j = 0; j < nu; j++) w->K[(size_t)i * N + j] += 4.0 * W * W * w->p[i] * w->p[j] / w->J0;
    return RB_OK;
}

static rb_status build(const rb_fe *fe, rb_hub_bc hub, rb_plane plane, double W, gyro_ws *w, rb_error *err)
{
    const int nu = fe->nu, nv = fe->nv, N = nu + nv;
    w->N = N;
    w->nu = nu;
    w->nv = nv;
    w->M = calloc((size_t)N * N, sizeof(double));
    w->K = calloc((size_t)N * N, sizeof(double));
    w->G = calloc((size_t)N * N, sizeof(double));
    w->Cuv = calloc((size_t)nu * nv, sizeof(double));
    w->u0 = calloc((size_t)nu, sizeof(double));
    w->p = calloc((size_t)nu, sizeof(double));
    w->c = calloc((size_t)nv, sizeof(double));
    rb_band *Kw = rb_band_create(nv, fe->Kv->kd);
    if (!w->M || !w->K || !w->G || !w->Cuv || !w->u0 || !w->p || !w->c || !Kw) {
        rb_band_destroy(Kw);
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory (full-model modes, %d DOFs)", N);
    }
    rb_modal_speed_stiffness(fe, plane, W, Kw);
    dense_matrices(fe, plane, W, Kw, w);
    rb_band_destroy(Kw);
    if (hub == RB_HUB_FREE) {
        rb_status st = free_hub_terms(fe, W, w, err);
        if (st != RB_OK) return st;
    }
    /* G = [0, -2W (C_uv - p c^T/J0); +2W (C_uv - p c^T/J0)^T, 0] */
    for (int i = 0; i < nu; i++)
        for (int j = 0; j < nv; j++) {
            double g = w->Cuv[(size_t)i * nv + j];
            if (hub == RB_HUB_FREE) g -= w->p[i] * w->c[j] / w->J0;
            g *= 2.0 * W;
            w->G[(size_t)i * N + nu + j] = -g;
            w->G[(size_t)(nu + j) * N + i] = g;
        }
    return RB_OK;
}

/* K = LK LK^T and M = LM LM^T in place (upper parts zeroed), a copy of M kept */
static rb_status factor_pencil(gyro_ws *w, double speed, rb_error *err)
{
    const int N = w->N;
    w->Mcopy = malloc((size_t)N * N * sizeof *w->Mcopy);
    if (!w->Mcopy) return rb_error_set(err, RB_ERR_NOMEM, "out of memory (full-model modes)");
    memcpy(w->Mcopy, w->M, (size_t)N * N * sizeof *w->Mcopy);
    if (LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', N, w->K, N) != 0)
        return rb_error_set(err, RB_ERR_LAPACK,
                            "stiffness not positive definite at %g rad/s: the linearised system is unstable", speed);
    if (LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', N, w->M, N) != 0)
        return rb_error_set(err, RB_ERR_LAPACK, "mass matrix not positive definite");
    for (int i = 0; i < N; i++)
        for (int j = i + 1; j < N; j++) w->K[(size_t)i * N + j] = w->M[(size_t)i * N + j] = 0.0;
    return RB_OK;
}

/* H = i Q (2N x 2N), Q = [Q11 Q12; -Q12^T 0], Q11 = -LK^{-1} G LK^{-T}, Q12 = -LK^{-1} LM
   (G overwritten) */
static rb_status hermitian_matrix(gyro_ws *w, double complex *H, rb_error *err)
{
    const int N = w->N, N2 = 2 * N;
    const double *LK = w->K, *LM = w->M;
    cblas_dtrsm(CblasRowMajor, CblasLeft, CblasLower, CblasNoTrans, CblasNonUnit, N, N, 1.0, LK, N, w->G, N);
    cblas_dtrsm(CblasRowMajor, CblasRight, CblasLower, CblasTrans, CblasNonUnit, N, N, -1.0, LK, N, w->G, N);
    double *Q12 = malloc((size_t)N * N * sizeof *Q12);
    if (!Q12) return rb_error_set(err, RB_ERR_NOMEM, "out of memory (full-model modes)");
    memcpy(Q12, LM, (size_t)N * N * sizeof *Q12);
    cblas_dtrsm(CblasRowMajor, CblasLeft, CblasLower, CblasNoTrans, CblasNonUnit, N, N, -1.0, LK, N, Q12, N);
    for (int i = 0; i < N2; i++)
        for (int j = 0; j < N2; j++) {
            double q = 0.0;
            if (i < N && j < N) q = w->G[(size_t)i * N + j];
            else if (i < N) q = Q12[(size_t)i * N + (j - N)];
            else if (j < N) q = -Q12[(size_t)j * N + (i - N)];
            H[(size_t)i * N2 + j] = I * q;
        }
    free(Q12);
    return RB_OK;
}

/* mode k from eigenvector column col of H: q = LK^{-T} w1, its axial mass fraction, and the
   mass-normalised shape (largest entry real positive; free hub: the hub angle appended) */
static void one_mode(const gyro_ws *w, rb_hub_bc hub, double speed, const double complex *H, int col, double om,
                     double complex *q, double *axial, double complex *phi)
{
    const int N = w->N, N2 = 2 * N, nu = w->nu, nv = w->nv;
    const double *LK = w->K;
    for (int i = N - 1; i >= 0; i--) { /* back substitution with the lower factor transposed */
        double complex s = H[(size_t)i * N2 + col];
        for (int j = i + 1; j < N; j++) s -= LK[(size_t)j * N + i] * q[j];
        q[i] = s / LK[(size_t)i * N + i];
    }
    double mt = 0.0, ma = 0.0;
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) {
            double m = w->Mcopy[(size_t)i * N + j];
            if (m == 0.0) continue;
            double re = creal(conj(q[i]) * m * q[j]);
            mt += re;
            if (i < nu && j < nu) ma += re;
        }
    if (axial) *axial = mt > 0 ? ma / mt : 0.0;
    if (!phi) return;
    int imax = 0;
    for (int i = 1; i < N; i++)
        if (cabs(q[i]) > cabs(q[imax])) imax = i;
    double complex ph = conj(q[imax]) / cabs(q[imax]) / sqrt(mt);
    for (int i = 0; i < N; i++) phi[i] = q[i] * ph;
    if (hub == RB_HUB_FREE) {
        double complex pu = 0.0, cv = 0.0;
        for (int i = 0; i < nu; i++) pu += w->p[i] * phi[i];
        for (int j = 0; j < nv; j++) cv += w->c[j] * phi[nu + j];
        phi[N] = -(2.0 * speed * pu / (I * om) + cv) / w->J0;
    }
}

rb_status rb_modal_gyroscopic(const rb_fe *fe, rb_hub_bc hub, rb_plane plane, double speed,
                              int count, double *omega, double *axial, double complex *shapes,
                              rb_error *err)
{
    const int nu = fe->nu, nv = fe->nv, N = nu + nv, N2 = 2 * N;
    if (N > RB_GYRO_MAX_DOFS)
        return rb_error_set(err, RB_ERR_RANGE,
                            "the full-model modal solver is dense: at most %d elements (got %d)",
                            RB_GYRO_MAX_DOFS / 3, fe->n);
    if (count < 1 || count > N)
        return rb_error_set(err, RB_ERR_RANGE, "%d modes requested, the full model has %d", count, N);
    gyro_ws w = {0};
    double *evals = NULL;
    double complex *H = NULL, *q = NULL;
    rb_status st = build(fe, hub, plane, speed, &w, err);
    if (st == RB_OK) st = factor_pencil(&w, speed, err);
    if (st == RB_OK) {
        H = malloc((size_t)N2 * N2 * sizeof *H);
        evals = malloc((size_t)N2 * sizeof *evals);
        q = malloc((size_t)N * sizeof *q);
        if (!H || !evals || !q) st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (full-model modes)");
    }
    if (st == RB_OK) st = hermitian_matrix(&w, H, err);
    if (st == RB_OK) {
        lapack_int info = LAPACKE_zheevd(LAPACK_ROW_MAJOR, 'V', 'L', N2, H, N2, evals);
        if (info != 0) st = rb_error_set(err, RB_ERR_LAPACK, "zheevd failed (%d)", (int)info);
    }
    /* largest eigenvalues = 1/omega for the lowest frequencies; eigenvectors are columns */
    const int size = N + (hub == RB_HUB_FREE ? 1 : 0);
    for (int k = 0; st == RB_OK && k < count; k++) {
        const int col = N2 - 1 - k;
        if (!(evals[col] > 0.0)) {
            st = rb_error_set(err, RB_ERR_LAPACK, "full model: only %d positive frequencies", k);
            break;
        }
        omega[k] = 1.0 / evals[col];
        one_mode(&w, hub, speed, H, col, omega[k], q, axial ? axial + k : NULL,
                 shapes ? shapes + (size_t)k * size : NULL);
    }
    gyro_free(&w);
    free(H);
    free(evals);
    free(q);
    return st;
}
