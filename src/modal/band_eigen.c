/*
 * Lowest eigenpairs of a symmetric banded generalized problem K phi = lambda M phi.
 * Eigenvalues: LAPACK dsbgvx (split Cholesky reduction, band tridiagonalisation, bisection
 * for the selected indices). Eigenvectors: inverse iteration with the band LU of K - lambda M,
 * M-orthogonalised inside clusters. Memory and time are O(n) for a fixed band width.
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "modal/modal_internal.h"

static void m_orthonormalise(const rb_band *M, double *x, const double *prev, int nprev, double *tmp)
{
    const int n = M->n;
    for (int k = 0; k < nprev; k++) {
        const double *p = prev + (size_t)k * n;
        rb_band_matvec(M, p, tmp);
        double d = 0.0;
        for (int i = 0; i < n; i++) d += tmp[i] * x[i];
        for (int i = 0; i < n; i++) x[i] -= d * p[i];
    }
    rb_band_matvec(M, x, tmp);
    double nrm = 0.0;
    for (int i = 0; i < n; i++) nrm += tmp[i] * x[i];
    nrm = sqrt(nrm);
    if (nrm > 0.0)
        for (int i = 0; i < n; i++) x[i] /= nrm;
}

/* Inverse iteration for the eigenvalue lam; cluster = earlier vectors with close eigenvalues. */
static rb_status inverse_iteration(const rb_band *K, const rb_band *M, double lam, double *x,
                                   const double *cluster, int ncluster, double *gb,
                                   lapack_int *ipiv, double *tmp, rb_error *err)
{
    const int n = K->n, kd = K->kd;
    double sigma = lam;
    lapack_int info = 0;
    for (int attempt = 0; attempt < 8; attempt++) {
        rb_band_to_general(K, sigma, M, gb);
        info = LAPACKE_dgbtrf(LAPACK_COL_MAJOR, n, n, kd, kd, gb, 3 * kd + 1, ipiv);
        if (info == 0) break;
        if (info < 0) return rb_error_set(err, RB_ERR_LAPACK, "dgbtrf: illegal argument %d", (int)-info);
        sigma = lam * (1.0 + 1e-12 * (1 << attempt)) + 1e-300; /* exactly singular: nudge the shift */
    }
    if (info != 0) return rb_error_set(err, RB_ERR_LAPACK, "inverse iteration: singular shift at %g", lam);

    for (int i = 0; i < n; i++) x[i] = 1.0 + 0.5 * sin(0.7 * i + 0.3); /* deterministic start */
    for (int it = 0; it < 3; it++) {
        m_orthonormalise(M, x, cluster, ncluster, tmp);
        rb_band_matvec(M, x, tmp);
        memcpy(x, tmp, (size_t)n * sizeof *x);
        info = LAPACKE_dgbtrs(LAPACK_COL_MAJOR, 'N', n, kd, kd, 1, gb, 3 * kd + 1, ipiv, x, n);
        if (info != 0) return rb_error_set(err, RB_ERR_LAPACK, "dgbtrs failed (%d)", (int)info);
        double big = 0.0;
        for (int i = 0; i < n; i++) big = fmax(big, fabs(x[i]));
        if (!(big > 0.0) || !isfinite(big))
            return rb_error_set(err, RB_ERR_NOCONV, "inverse iteration broke down at %g", lam);
        for (int i = 0; i < n; i++) x[i] /= big;
    }
    m_orthonormalise(M, x, cluster, ncluster, tmp);
    /* sign convention: the largest displacement entry is positive */
    int imax = 0;
    for (int i = 1; i < n; i++)
        if (fabs(x[i]) > fabs(x[imax])) imax = i;
    if (x[imax] < 0)
        for (int i = 0; i < n; i++) x[i] = -x[i];
    return RB_OK;
}

/*
 * dsbgvx is backward stable relative to the largest eigenvalue, so the lowest ones carry an
 * absolute error ~ eps * lambda_max (it grows like n^4 for a beam). Each pair is therefore
 * refined: shifted inverse iteration gives the vector, then two steps of unshifted inverse
 * iteration with the Cholesky factor of K and the inverse Rayleigh quotient
 * lambda = x^T M x / x^T M K^{-1} M x, whose error is relative to lambda itself.
 * When K is not positive definite the dsbgvx eigenvalues are kept.
 */
static rb_status refine_pairs(const rb_band *K, const rb_band *M, int count, double *lambda,
                              double *vecs_out, double *tmp, rb_error *err)
{
    const int n = K->n, kd = K->kd;
    rb_status st = RB_OK;
    double *vecs = vecs_out ? vecs_out : malloc((size_t)count * (size_t)n * sizeof *vecs);
    double *gb = malloc((size_t)(3 * kd + 1) * (size_t)n * sizeof *gb);
    double *y = malloc((size_t)n * sizeof *y);
    lapack_int *ipiv = malloc((size_t)n * sizeof *ipiv);
    rb_band *C = rb_band_clone(K);
    if (!vecs || !gb || !y || !ipiv || !C) {
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (eigenvectors, order %d)", n);
        goto done;
    }
    const int spd = LAPACKE_dpbtrf(LAPACK_COL_MAJOR, 'U', n, kd, C->ab, kd + 1) == 0;
    int c0 = 0; /* first index of the current cluster of close eigenvalues */
    for (int k = 0; k < count && st == RB_OK; k++) {
        if (k > 0 && fabs(lambda[k] - lambda[k - 1]) > 1e-8 * fmax(fabs(lambda[k]), 1e-300)) c0 = k;
        double *x = vecs + (size_t)k * n;
        st = inverse_iteration(K, M, lambda[k], x, vecs + (size_t)c0 * n, k - c0, gb, ipiv, tmp, err);
        for (int it = 0; spd && st == RB_OK && it < 2; it++) {
            rb_band_matvec(M, x, tmp);
            memcpy(y, tmp, (size_t)n * sizeof *y);
            if (LAPACKE_dpbtrs(LAPACK_COL_MAJOR, 'U', n, kd, 1, C->ab, kd + 1, y, n) != 0) break;
            double xmx = 0.0;
            for (int i = 0; i < n; i++) xmx += x[i] * tmp[i];
            const double xmy = rb_band_dot(M, x, y);
            if (xmy > 0.0) lambda[k] = xmx / xmy;
            memcpy(x, y, (size_t)n * sizeof *x);
            m_orthonormalise(M, x, vecs + (size_t)c0 * n, k - c0, tmp);
        }
        int imax = 0;
        for (int i = 1; i < n; i++)
            if (fabs(x[i]) > fabs(x[imax])) imax = i;
        if (x[imax] < 0)
            for (int i = 0; i < n; i++) x[i] = -x[i];
    }
done:
    if (vecs != vecs_out) free(vecs);
    free(gb);
    free(y);
    free(ipiv);
    rb_band_destroy(C);
    return st;
}

rb_status rb_band_eigen_lowest(const rb_band *K, const rb_band *M, int count, double *lambda,
                               double *vecs, rb_error *err)
{
    const int n = K->n, kd = K->kd;
    if (count < 1 || count > n)
        return rb_error_set(err, RB_ERR_RANGE, "%d modes requested, the model has %d DOFs", count, n);
    rb_status st = RB_OK;
    rb_band *ab = rb_band_clone(K), *bb = rb_band_clone(M);
    double *w = malloc((size_t)n * sizeof *w);
    lapack_int *ifail = malloc((size_t)n * sizeof *ifail);
    double q[1];
    if (!ab || !bb || !w || !ifail) {
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (band eigenproblem of order %d)", n);
        goto done;
    }
    lapack_int found = 0;
    lapack_int info = LAPACKE_dsbgvx(LAPACK_COL_MAJOR, 'N', 'I', 'U', n, kd, kd, ab->ab, kd + 1,
                                     bb->ab, kd + 1, q, 1, 0.0, 0.0, 1, count,
                                     2.0 * LAPACKE_dlamch('S'), &found, w, NULL, 1, ifail);
    if (info > n) {
        st = rb_error_set(err, RB_ERR_LAPACK, "mass matrix is not positive definite (dsbgvx info %d)", (int)info);
        goto done;
    }
    if (info != 0 || found != count) {
        st = rb_error_set(err, RB_ERR_LAPACK, "dsbgvx failed (info %d, %d of %d eigenvalues)", (int)info,
                          (int)found, count);
        goto done;
    }
    memcpy(lambda, w, (size_t)count * sizeof *lambda);
    st = refine_pairs(K, M, count, lambda, vecs, w, err);
done:
    rb_band_destroy(ab);
    rb_band_destroy(bb);
    free(w);
    free(ifail);
    return st;
}

void rb_modal_speed_stiffness(const rb_fe *fe, rb_plane plane, double speed, rb_band *out)
{
    const double w2 = speed * speed;
    rb_band_combine(out, 1.0, fe->Kv, w2, fe->Kv2);
    if (plane == RB_PLANE_INPLANE) rb_band_combine(out, 1.0, out, -w2, fe->Mv); /* spin softening, K_v1 = M_v */
}
