/*
 * exp(A) = (e^{A / 2^s})^{2^s}, with e^X ~ q(X)^{-1} p(X), the [m/m] Padé approximant, m = 13:
 *     p(X) = sum_j c_j X^j,  q(X) = p(-X),  c_j = (2m - j)! m! / ((2m)! j! (m - j)!),
 * and s the smallest integer with ||A / 2^s||_1 <= theta_13 = 5.371920351148152. p and q share
 * the even part V and the odd part U: p = V + U, q = V - U, evaluated with the powers X^2, X^4,
 * X^6 only (6 matrix products), then one LU solve and s squarings.
 */
#include "linalg/expm.h"

#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PADE_M 13
#define THETA_13 5.371920351148152

/* C = A B (n x n, row-major) */
static void mul(int n, const double *A, const double *B, double *C)
{
    cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.0, A, n, B, n, 0.0, C, n);
}

int rb_expm(int n, const double *A, double *E)
{
    const size_t nn = (size_t)n * n;
    double *X = calloc(nn ? nn : 1, sizeof *X), *X2 = malloc(nn * sizeof *X2), *X4 = malloc(nn * sizeof *X4);
    double *X6 = malloc(nn * sizeof *X6), *U = malloc(nn * sizeof *U), *V = malloc(nn * sizeof *V);
    double *T = malloc(nn * sizeof *T);
    lapack_int *ipiv = malloc((size_t)n * sizeof *ipiv);
    double *D = malloc((size_t)(n ? n : 1) * sizeof *D);
    int info = RB_EXPM_NOMEM;
    if (!X || !X2 || !X4 || !X6 || !U || !V || !T || !ipiv || !D) goto done;

    double c[PADE_M + 1];
    c[0] = 1.0;
    for (int j = 0; j < PADE_M; j++) c[j + 1] = c[j] * (PADE_M - j) / ((double)(2 * PADE_M - j) * (j + 1));

    /* balance: X = D^-1 A D with D diagonal (powers of 2, LAPACK dgebal), then exp(A) = D exp(X) D^-1.
       For the first-order form [0 I; -M^-1 K 0] of a structure the norm falls from ~w_max^2 to
       ~w_max, and with it the number of squarings that amplify the rounding errors. */
    memcpy(X, A, nn * sizeof *X);
    lapack_int ilo, ihi;
    info = (int)LAPACKE_dgebal(LAPACK_ROW_MAJOR, 'S', n, X, n, &ilo, &ihi, D);
    if (info != 0) {
        if (info == LAPACK_WORK_MEMORY_ERROR || info == LAPACK_TRANSPOSE_MEMORY_ERROR) info = RB_EXPM_NOMEM;
        goto done;
    }
    double norm = 0.0; /* 1-norm: largest column sum */
    for (int j = 0; j < n; j++) {
        double sum = 0.0;
        for (int i = 0; i < n; i++) sum += fabs(X[(size_t)i * n + j]);
        if (sum > norm) norm = sum;
    }
    int s = 0;
    if (norm > THETA_13) s = (int)ceil(log2(norm / THETA_13));
    const double scale = ldexp(1.0, -s);
    for (size_t k = 0; k < nn; k++) X[k] *= scale;
    mul(n, X, X, X2);
    mul(n, X2, X2, X4);
    mul(n, X4, X2, X6);

    /* odd part: U = X [X6 (c13 X6 + c11 X4 + c9 X2) + c7 X6 + c5 X4 + c3 X2 + c1 I] */
    for (size_t k = 0; k < nn; k++) T[k] = c[13] * X6[k] + c[11] * X4[k] + c[9] * X2[k];
    mul(n, X6, T, V);
    for (size_t k = 0; k < nn; k++) V[k] += c[7] * X6[k] + c[5] * X4[k] + c[3] * X2[k];
    for (int i = 0; i < n; i++) V[(size_t)i * n + i] += c[1];
    mul(n, X, V, U);
    /* even part: V = X6 (c12 X6 + c10 X4 + c8 X2) + c6 X6 + c4 X4 + c2 X2 + c0 I */
    for (size_t k = 0; k < nn; k++) T[k] = c[12] * X6[k] + c[10] * X4[k] + c[8] * X2[k];
    mul(n, X6, T, V);
    for (size_t k = 0; k < nn; k++) V[k] += c[6] * X6[k] + c[4] * X4[k] + c[2] * X2[k];
    for (int i = 0; i < n; i++) V[(size_t)i * n + i] += c[0];

    /* (V - U) E = (V + U) */
    for (size_t k = 0; k < nn; k++) {
        T[k] = V[k] - U[k];
        E[k] = V[k] + U[k];
    }
    info = (int)LAPACKE_dgesv(LAPACK_ROW_MAJOR, n, n, T, n, ipiv, E, n);
    if (info == LAPACK_WORK_MEMORY_ERROR || info == LAPACK_TRANSPOSE_MEMORY_ERROR) info = RB_EXPM_NOMEM;
    if (info != 0) goto done;
    for (int r = 0; r < s; r++) {
        mul(n, E, E, T);
        memcpy(E, T, nn * sizeof *E);
    }
    for (int i = 0; i < n; i++) /* undo the balancing */
        for (int j = 0; j < n; j++) E[(size_t)i * n + j] *= D[i] / D[j];
done:
    free(X);
    free(X2);
    free(X4);
    free(X6);
    free(U);
    free(V);
    free(T);
    free(ipiv);
    free(D);
    return info;
}
