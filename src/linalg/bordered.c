/* Bordered band matrices: band LU plus a Schur complement for the dense border. */
#include "linalg/bordered.h"

#include "linalg/band_lu.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

rb_bordered *rb_bordered_create(int nb, int kd, int border)
{
    rb_bordered *m = calloc(1, sizeof *m);
    if (!m) return NULL;
    m->nb = nb;
    m->kd = kd;
    m->border = border ? 1 : 0;
    m->ldab = 3 * kd + 1;
    m->ab = calloc((size_t)m->ldab * (size_t)nb, sizeof *m->ab);
    m->ipiv = calloc((size_t)nb, sizeof *m->ipiv);
    if (border) {
        m->col = calloc((size_t)nb, sizeof *m->col);
        m->row = calloc((size_t)nb, sizeof *m->row);
        m->z = calloc((size_t)nb, sizeof *m->z);
    }
    if (!m->ab || !m->ipiv || (border && (!m->col || !m->row || !m->z))) {
        rb_bordered_destroy(m);
        return NULL;
    }
    return m;
}

void rb_bordered_destroy(rb_bordered *m)
{
    if (!m) return;
    free(m->ab);
    free(m->ipiv);
    free(m->col);
    free(m->row);
    free(m->z);
    free(m);
}

void rb_bordered_zero(rb_bordered *m)
{
    memset(m->ab, 0, (size_t)m->ldab * (size_t)m->nb * sizeof *m->ab);
    if (m->border) {
        memset(m->col, 0, (size_t)m->nb * sizeof *m->col);
        memset(m->row, 0, (size_t)m->nb * sizeof *m->row);
    }
    m->corner = 0.0;
    m->factored = 0;
}

void rb_bordered_matvec(const rb_bordered *m, const double *x, double *y)
{
    const int nb = m->nb, kd = m->kd;
    /* by columns: column j's band is contiguous in the storage (a[i] = B(i, j)) */
    for (int i = 0; i < nb; i++) y[i] = 0.0;
    for (int j = 0; j < nb; j++) {
        const int i0 = j - kd > 0 ? j - kd : 0, i1 = j + kd < nb - 1 ? j + kd : nb - 1;
        const double *a = m->ab + (size_t)j * m->ldab + 2 * kd - j, xj = x[j];
        for (int i = i0; i <= i1; i++) y[i] += a[i] * xj;
    }
    if (m->border) {
        double s = m->corner * x[nb];
        for (int i = 0; i < nb; i++) {
            y[i] += m->col[i] * x[nb];
            s += m->row[i] * x[i];
        }
        y[nb] = s;
    }
}

int rb_bordered_factor(rb_bordered *m)
{
    const int nb = m->nb, kd = m->kd;
    m->factored = 0;
    const int info = rb_gb_lu_factor(nb, kd, m->ab, m->ldab, m->ipiv); /* no NaN scan: the caller checks */
    if (info != 0) return info > 0 ? info : -info;
    if (m->border) {
        memcpy(m->z, m->col, (size_t)nb * sizeof *m->z);
        rb_gb_lu_solve(nb, kd, m->ab, m->ldab, m->ipiv, m->z);
        double s = m->corner;
        for (int i = 0; i < nb; i++) s -= m->row[i] * m->z[i];
        if (s == 0.0 || !isfinite(s)) return nb + 1;
        m->schur = s;
    }
    m->factored = 1;
    return 0;
}

/* x := (LU)^-1 x with the factors of rb_gb_lu_factor (band_lu.c, as dgbtrf; kl = ku = kd): L's
   multipliers of column j below its diagonal at rows kv + 1 .. kv + kd (kv = 2 kd) with the row
   interchanges ipiv, U upper band with kv super-diagonals. The same operations as dgbtrs('N')
   for one right-hand side, written out: dgbtrs calls BLAS dger once per column, and at kd ~ 5
   (the beam) that call overhead was most of the solve (bench_sim, n = 16). */
void rb_gb_lu_solve(int n, int kd, const double *ab, int ldab, const lapack_int *ipiv, double *x)
{
    const int kv = 2 * kd;
    for (int j = 0; j < n - 1; j++) {
        const int lm = kd < n - 1 - j ? kd : n - 1 - j, l = (int)ipiv[j] - 1;
        if (l != j) {
            const double t = x[l];
            x[l] = x[j];
            x[j] = t;
        }
        const double xj = x[j], *col = ab + (size_t)j * ldab + kv;
        for (int i = 1; i <= lm; i++) x[j + i] -= col[i] * xj;
    }
    for (int j = n - 1; j >= 0; j--) {
        const double *col = ab + (size_t)j * ldab + kv - j; /* col[i] = U(i, j) */
        const double xj = x[j] * (1.0 / col[j]); /* the division off the chain x[j] -> x[j - 1] */
        x[j] = xj;
        const int i0 = j - kv > 0 ? j - kv : 0;
        for (int i = i0; i < j; i++) x[i] -= col[i] * xj;
    }
}

int rb_bordered_solve(const rb_bordered *m, double *x)
{
    const int nb = m->nb, kd = m->kd;
    if (!m->factored) return -1;
    rb_gb_lu_solve(nb, kd, m->ab, m->ldab, m->ipiv, x);
    if (m->border) {
        double s = x[nb];
        for (int i = 0; i < nb; i++) s -= m->row[i] * x[i];
        const double xh = s / m->schur;
        for (int i = 0; i < nb; i++) x[i] -= m->z[i] * xh;
        x[nb] = xh;
    }
    return 0;
}

void rb_bordered_combine(rb_bordered *m, double c, const rb_bordered *A, const rb_bordered *B,
                         const rb_bordered *M)
{
    const size_t n = (size_t)m->ldab * (size_t)m->nb;
    const double c2 = c * c;
    for (size_t k = 0; k < n; k++) m->ab[k] = A->ab[k] + c * B->ab[k] + c2 * M->ab[k];
    if (m->border) {
        for (int i = 0; i < m->nb; i++) {
            m->col[i] = A->col[i] + c * B->col[i] + c2 * M->col[i];
            m->row[i] = A->row[i] + c * B->row[i] + c2 * M->row[i];
        }
        m->corner = A->corner + c * B->corner + c2 * M->corner;
    }
    m->factored = 0;
}
