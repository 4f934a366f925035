/*
 * Lowest eigenpairs of K phi = lambda M phi (symmetric band K, M; K and M positive definite)
 * when many of the modes are wanted: dense LAPACK, twice.
 *
 * Subspace iteration (band_eigen.c) needs p ~ 2 count trial vectors; once p approaches the
 * order n, the vectors K^{-1} M X are dominated by the lowest modes, Y^T M Y loses rank in
 * floating point and the Rayleigh-Ritz step fails. With p > n/2 the whole space is about as
 * cheap, so the problem is solved densely:
 *   inverted  M phi = mu K phi (Cholesky of K): mu_k = 1/lambda_k with absolute error
 *             ~ eps mu_max, i.e. lambda_k relative error ~ eps lambda_k / lambda_1: exact at the
 *             bottom of the spectrum (as good as the subspace iteration, which uses the same
 *             factor of K), poor at the top;
 *   direct    K phi = lambda M phi (Cholesky of M): relative error ~ eps lambda_max / lambda_k,
 *             poor at the bottom, exact at the top.
 * Mode k is taken from the inverted problem when lambda_k <= sqrt(lambda_1 lambda_max), else
 * from the direct one, so no mode is worse than eps sqrt(lambda_max / lambda_1) relative.
 * Memory: two n x n matrices (n <= RB_DENSE_EIGEN_MAX_ORDER).
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "modal/modal_internal.h"

static void band_to_dense(const rb_band *b, double *a)
{
    const int n = b->n;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) a[(size_t)j * n + i] = rb_band_get(b, i, j);
}

static void fix_sign_and_normalise(const rb_band *M, double *x, double *tmp)
{
    const int n = M->n;
    rb_band_matvec(M, x, tmp);
    const double s = 1.0 / sqrt(rb_vec_dot(x, tmp, n));
    int imax = 0;
    for (int i = 1; i < n; i++)
        if (fabs(x[i]) > fabs(x[imax])) imax = i;
    const double sg = x[imax] < 0 ? -s : s;
    for (int i = 0; i < n; i++) x[i] *= sg;
}

/* A phi = w B phi densely (dsygv); A receives the vectors. Returns the LAPACK info. */
static lapack_int dense_solve(const rb_band *A, const rb_band *B, double *a, double *b, double *w)
{
    band_to_dense(A, a);
    band_to_dense(B, b);
    return LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'V', 'U', A->n, a, A->n, b, A->n, w);
}

rb_status rb_dense_eigen_lowest(const rb_band *K, const rb_band *M, int count, double *lambda,
                                double *vecs, rb_error *err)
{
    const int n = K->n;
    if (n > RB_DENSE_EIGEN_MAX_ORDER)
        return rb_error_set(err, RB_ERR_RANGE, "dense eigensolver limited to order %d (model has %d DOFs)",
                            RB_DENSE_EIGEN_MAX_ORDER, n);
    rb_status st = RB_OK;
    double *a = malloc((size_t)n * n * sizeof *a), *b = malloc((size_t)n * n * sizeof *b);
    double *w = malloc((size_t)n * sizeof *w), *tmp = malloc((size_t)n * sizeof *tmp);
    if (!a || !b || !w || !tmp) {
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (dense eigenproblem of order %d)", n);
        goto done;
    }
    /* inverted problem: mu ascending <=> lambda descending */
    lapack_int info = dense_solve(M, K, a, b, w);
    if (info > n) {
        st = RB_EIGEN_INDEFINITE; /* K not positive definite: no message, the caller falls back */
        goto done;
    }
    if (info != 0) {
        st = rb_error_set(err, RB_ERR_LAPACK, "dense eigenproblem failed (dsygv info %d)", (int)info);
        goto done;
    }
    const double lam_max = 1.0 / w[0], lam_1 = 1.0 / w[n - 1], split = sqrt(lam_1 * lam_max);
    int kdirect = count; /* first mode taken from the direct problem */
    for (int k = 0; k < count; k++) {
        const int j = n - 1 - k;
        lambda[k] = 1.0 / w[j];
        if (lambda[k] > split && kdirect == count) kdirect = k;
        if (vecs) memcpy(vecs + (size_t)k * n, a + (size_t)j * n, (size_t)n * sizeof *vecs);
    }
    if (kdirect < count) {
        info = dense_solve(K, M, a, b, w);
        if (info != 0) {
            st = rb_error_set(err, RB_ERR_LAPACK, "dense eigenproblem failed (dsygv info %d)", (int)info);
            goto done;
        }
        for (int k = kdirect; k < count; k++) {
            lambda[k] = w[k];
            if (vecs) memcpy(vecs + (size_t)k * n, a + (size_t)k * n, (size_t)n * sizeof *vecs);
        }
    }
    if (vecs)
        for (int k = 0; k < count; k++) fix_sign_and_normalise(M, vecs + (size_t)k * n, tmp);
done:
    free(a);
    free(b);
    free(w);
    free(tmp);
    return st;
}
