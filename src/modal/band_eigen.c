/*
 * Lowest eigenpairs of a symmetric banded generalized problem K phi = lambda M phi.
 * Main path (K positive definite): subspace iteration with the band Cholesky factor of K,
 * warm-started from the previous solve in a sweep; O(n) time and memory.
 * Fallback (K indefinite, e.g. the unstiffened linear model past its critical speed):
 * LAPACK dsbgvx eigenvalues (O(n) memory, O(n^2) time), then inverse iteration with the
 * band LU of K - lambda M for the vectors, M-orthogonalised inside clusters.
 */
#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "modal/modal_internal.h"

/* sign convention of the mode shapes: the entry of largest magnitude is positive */
static void fix_sign(double *x, int n)
{
    int imax = 0;
    for (int i = 1; i < n; i++)
        if (fabs(x[i]) > fabs(x[imax])) imax = i;
    if (x[imax] < 0)
        for (int i = 0; i < n; i++) x[i] = -x[i];
}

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
    fix_sign(x, n);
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
        fix_sign(x, n);
    }
done:
    if (vecs != vecs_out) free(vecs);
    free(gb);
    free(y);
    free(ipiv);
    rb_band_destroy(C);
    return st;
}

/*
 * Subspace iteration (Bathe) with the band Cholesky factor of K: Y = K^{-1} M X, then
 * Rayleigh-Ritz on span(Y) with the reduced matrices Y^T M X (= Y^T K Y, without forming K Y)
 * and Y^T M Y. Every step is O(n p) for p trial vectors, so the cost grows linearly with the
 * number of elements (LAPACK's band tridiagonalisation inside dsbgvx is O(n^2)). The Ritz
 * values come out with errors relative to themselves, not to the largest eigenvalue.
 * Returns RB_EIGEN_INDEFINITE when K is not positive definite (the caller falls back to dsbgvx).
 */
/* the arrays of one subspace iteration of order n with p trial vectors */
typedef struct subspace_ws {
    int n, p;
    rb_band *C;          /* Cholesky factor of K */
    double *X, *Y, *MX;  /* n x p, column-major */
    double *A, *B;       /* p x p reduced matrices */
    double *th, *old;    /* Ritz values now and one step before */
} subspace_ws;

static void subspace_free(subspace_ws *w)
{
    rb_band_destroy(w->C);
    free(w->X);
    free(w->Y);
    free(w->MX);
    free(w->A);
    free(w->B);
    free(w->th);
    free(w->old);
}

static int subspace_alloc(subspace_ws *w, const rb_band *K, int p)
{
    const int n = K->n;
    w->n = n;
    w->p = p;
    w->C = rb_band_clone(K);
    w->X = malloc((size_t)n * p * sizeof *w->X);
    w->Y = malloc((size_t)n * p * sizeof *w->Y);
    w->MX = malloc((size_t)n * p * sizeof *w->MX);
    w->A = malloc((size_t)p * p * sizeof *w->A);
    w->B = malloc((size_t)p * p * sizeof *w->B);
    w->th = malloc((size_t)p * sizeof *w->th);
    w->old = malloc((size_t)p * sizeof *w->old);
    return w->C && w->X && w->Y && w->MX && w->A && w->B && w->th && w->old ? 0 : -1;
}

/* one step: Y = K^{-1} M X, Rayleigh-Ritz on span(Y) (th), X = the new Ritz vectors */
static rb_status ritz_step(subspace_ws *w, const rb_band *M, rb_error *err)
{
    const int n = w->n, p = w->p, kd = w->C->kd;
    double *X = w->X, *Y = w->Y, *MX = w->MX, *A = w->A, *B = w->B;
    for (int j = 0; j < p; j++) {
        rb_band_matvec(M, X + (size_t)j * n, MX + (size_t)j * n);
        memcpy(Y + (size_t)j * n, MX + (size_t)j * n, (size_t)n * sizeof *Y);
    }
    if (LAPACKE_dpbtrs(LAPACK_COL_MAJOR, 'U', n, kd, p, w->C->ab, kd + 1, Y, n) != 0)
        return rb_error_set(err, RB_ERR_LAPACK, "dpbtrs failed in subspace iteration");
    /* A = Y^T M X (= Y^T K Y), B = Y^T M Y (X is reused to hold M Y) */
    for (int j = 0; j < p; j++) rb_band_matvec(M, Y + (size_t)j * n, X + (size_t)j * n);
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, p, p, n, 1.0, Y, n, MX, n, 0.0, A, p);
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, p, p, n, 1.0, Y, n, X, n, 0.0, B, p);
    /* symmetrise A (Y^T M X is symmetric only in exact arithmetic) */
    for (int a = 0; a < p; a++)
        for (int b = a + 1; b < p; b++) {
            const double m = 0.5 * (A[(size_t)a * p + b] + A[(size_t)b * p + a]);
            A[(size_t)a * p + b] = A[(size_t)b * p + a] = m;
        }
    if (LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'V', 'U', p, A, p, B, p, w->th) != 0)
        return rb_error_set(err, RB_ERR_LAPACK, "Rayleigh-Ritz step failed (dsygv)");
    /* X = Y Q (Ritz vectors, M-orthonormal) */
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, p, p, 1.0, Y, n, A, p, 0.0, X, n);
    return RB_OK;
}

/* the Ritz vectors X kept in warm for the next solve (reuse: warm already has the right size) */
static rb_status keep_warm(rb_subspace *warm, const subspace_ws *w, int reuse, rb_error *err)
{
    const int n = w->n, p = w->p;
    if (!reuse) {
        free(warm->X);
        warm->X = malloc((size_t)n * p * sizeof *warm->X);
        warm->n = warm->X ? n : 0;
        warm->p = warm->X ? p : 0;
        if (!warm->X) /* a cold start next time would give other round-off: fail instead */
            return rb_error_set(err, RB_ERR_NOMEM, "out of memory (subspace warm start, order %d)", n);
    }
    memcpy(warm->X, w->X, (size_t)n * p * sizeof *w->X);
    return RB_OK;
}

/*
 * Subspace iteration (Bathe) with the band Cholesky factor of K: Y = K^{-1} M X, then
 * Rayleigh-Ritz on span(Y) with the reduced matrices Y^T M X (= Y^T K Y, without forming K Y)
 * and Y^T M Y. Every step is O(n p) for p trial vectors, so the cost grows linearly with the
 * number of elements (LAPACK's band tridiagonalisation inside dsbgvx is O(n^2)). The Ritz
 * values come out with errors relative to themselves, not to the largest eigenvalue.
 * Returns RB_EIGEN_INDEFINITE when K is not positive definite (the caller falls back to dsbgvx).
 */
static rb_status subspace_lowest(const rb_band *K, const rb_band *M, int count, double *lambda,
                                 double *vecs_out, rb_subspace *warm, rb_error *err)
{
    const int n = K->n, kd = K->kd;
    int p = 2 * count > count + 8 ? 2 * count : count + 8;
    if (p > n) p = n;
    const int reuse = warm && warm->X && warm->n == n && warm->p == p;
    subspace_ws w = {0};
    rb_status st = RB_OK;
    if (subspace_alloc(&w, K, p)) {
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (subspace iteration, order %d)", n);
        goto done;
    }
    if (LAPACKE_dpbtrf(LAPACK_COL_MAJOR, 'U', n, kd, w.C->ab, kd + 1) != 0) {
        st = RB_EIGEN_INDEFINITE; /* not positive definite: no message, the caller falls back */
        goto done;
    }
    if (reuse) /* warm start: the Ritz vectors of the previous solve (e.g. the previous speed) */
        memcpy(w.X, warm->X, (size_t)n * p * sizeof *w.X);
    else /* smooth, linearly independent deterministic start vectors */
        for (int j = 0; j < p; j++)
            for (int i = 0; i < n; i++)
                w.X[(size_t)j * n + i] = sin((j + 0.5) * M_PI * (i + 1.0) / n) + 1e-3 * cos(1.7 * i * (j + 1) + j);
    for (int k = 0; k < p; k++) w.old[k] = 0.0;
    int converged = 0;
    double prev_worst = 1.0;
    for (int it = 0; it < 300 && !converged; it++) {
        st = ritz_step(&w, M, err);
        if (st != RB_OK) break;
        double worst = 0.0;
        for (int k = 0; k < count; k++) worst = fmax(worst, fabs(w.th[k] - w.old[k]) / fabs(w.th[k]));
        /* converged, or stagnating at the round-off floor of the assembled matrices */
        converged = it > 0 && (worst < 1e-13 || (it > 2 && worst < 1e-9 && worst >= 0.5 * prev_worst));
        prev_worst = worst;
        memcpy(w.old, w.th, (size_t)p * sizeof *w.old);
    }
    if (st == RB_OK && !converged)
        st = rb_error_set(err, RB_ERR_NOCONV, "subspace iteration did not converge for %d modes", count);
    if (st != RB_OK) goto done;
    memcpy(lambda, w.th, (size_t)count * sizeof *lambda);
    if (warm) st = keep_warm(warm, &w, reuse, err);
    if (st == RB_OK && vecs_out) {
        memcpy(vecs_out, w.X, (size_t)count * n * sizeof *w.X);
        for (int k = 0; k < count; k++) fix_sign(vecs_out + (size_t)k * n, n);
    }
done:
    subspace_free(&w);
    return st;
}

rb_status rb_band_eigen_lowest(const rb_band *K, const rb_band *M, int count, double *lambda,
                               double *vecs, rb_subspace *warm, rb_error *err)
{
    const int n = K->n, kd = K->kd;
    if (count < 1 || count > rb_band_eigen_max_count(n))
        return rb_error_set(err, RB_ERR_RANGE, "%d modes requested, at most %d of a model with %d DOFs",
                            count, rb_band_eigen_max_count(n), n);
    const int p = 2 * count > count + 8 ? 2 * count : count + 8;
    rb_status st = 2 * p > n ? rb_dense_eigen_lowest(K, M, count, lambda, vecs, err)
                             : subspace_lowest(K, M, count, lambda, vecs, warm, err);
    if ((st == RB_ERR_LAPACK || st == RB_ERR_NOCONV) && 2 * p <= n) {
        /* many trial vectors lose independence in floating point (Y^T M Y not numerically
           positive definite): solve densely where that is affordable, else say what to do */
        if (n <= RB_DENSE_EIGEN_MAX_ORDER) {
            st = rb_dense_eigen_lowest(K, M, count, lambda, vecs, err);
        } else {
            char why[RB_ERROR_MESSAGE_SIZE] = "";
            if (err) memcpy(why, err->message, sizeof why);
            return rb_error_set(err, st,
                                "%d modes of a model with %d DOFs: the subspace iteration failed (%s); "
                                "ask for fewer modes, or use a mesh of at most %d DOFs (dense solver)",
                                count, n, why, RB_DENSE_EIGEN_MAX_ORDER);
        }
    }
    if (st != RB_EIGEN_INDEFINITE) return st; /* done, or a real failure */
    st = RB_OK; /* K indefinite: band reduction (dsbgvx) and refinement */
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

int rb_band_eigen_max_count(int n)
{
    return n <= RB_DENSE_EIGEN_MAX_ORDER ? n : n / 4 - 1;
}

void rb_subspace_free(rb_subspace *w)
{
    if (!w) return;
    free(w->X);
    w->X = NULL;
    w->n = w->p = 0;
}

void rb_modal_speed_stiffness(const rb_fe *fe, rb_plane plane, double speed, rb_band *out)
{
    const double w2 = speed * speed;
    if (plane == RB_PLANE_INPLANE) {
        rb_band_combine(out, 1.0, fe->Kv, w2, fe->Kv2);
        rb_band_combine(out, 1.0, out, -w2, fe->Kv1); /* spin softening K_v1 (= M_v without rotary inertia) */
    } else {
        rb_band_combine(out, 1.0, fe->Kvf, w2, fe->Kv2);
        if (fe->Kvr) rb_band_combine(out, 1.0, out, -w2, fe->Kvr); /* thin sections tilting in the spin */
    }
}
