/* Complex bordered band matrices: band LU (band_lu.c, as zgbtrf), the band substitution and a Schur complement for the border. */
#include "linalg/bordered_complex.h"

#include "linalg/band_lu.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

rb_zbordered *rb_zbordered_create(int nb, int kd, int border)
{
    if (nb < 1 || kd < 0) return NULL;
    rb_zbordered *m = calloc(1, sizeof *m);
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
        rb_zbordered_destroy(m);
        return NULL;
    }
    return m;
}

void rb_zbordered_destroy(rb_zbordered *m)
{
    if (!m) return;
    free(m->ab);
    free(m->ipiv);
    free(m->col);
    free(m->row);
    free(m->z);
    free(m);
}

void rb_zbordered_combine(rb_zbordered *m, double complex c0, const rb_bordered *S0, double complex c1,
                          const rb_bordered *S1, double complex c2, const rb_bordered *S2)
{
    const int nb = m->nb, kd = m->kd, ld = m->ldab;
    /* only rows kd .. 3kd of each column hold the matrix; rows 0 .. kd-1 are LU fill-in space */
    for (int j = 0; j < nb; j++) {
        double complex *dst = m->ab + (size_t)j * ld;
        const double *a = S0->ab + (size_t)j * ld, *b = S1->ab + (size_t)j * ld, *c = S2->ab + (size_t)j * ld;
        for (int i = 0; i < kd; i++) dst[i] = 0.0;
        for (int i = kd; i < ld; i++) dst[i] = c0 * a[i] + c1 * b[i] + c2 * c[i];
    }
    if (m->border) {
        for (int i = 0; i < nb; i++) {
            m->col[i] = c0 * S0->col[i] + c1 * S1->col[i] + c2 * S2->col[i];
            m->row[i] = c0 * S0->row[i] + c1 * S1->row[i] + c2 * S2->row[i];
        }
        m->corner = c0 * S0->corner + c1 * S1->corner + c2 * S2->corner;
    }
    m->factored = 0;
}

int rb_zbordered_factor(rb_zbordered *m)
{
    const int nb = m->nb, kd = m->kd;
    m->factored = 0;
    const int info = rb_zgb_lu_factor(nb, kd, m->ab, m->ldab, m->ipiv); /* no NaN scan: the callers check */
    if (info != 0) return info > 0 ? info : -info;
    if (m->border) {
        memcpy(m->z, m->col, (size_t)nb * sizeof *m->z);
        rb_zgb_lu_solve(nb, kd, m->ab, m->ldab, m->ipiv, m->z);
        double complex s = m->corner;
        for (int i = 0; i < nb; i++) s -= m->row[i] * m->z[i];
        if (s == 0.0 || !isfinite(creal(s)) || !isfinite(cimag(s))) return nb + 1;
        m->schur = s;
    }
    m->factored = 1;
    return 0;
}

/* complex twin of rb_gb_lu_solve (bordered.c): the operations of zgbtrs('N') for one
   right-hand side with the factors of zgbtrf */
void rb_zgb_lu_solve(int n, int kd, const double complex *ab, int ldab, const lapack_int *ipiv, double complex *x)
{
    const int kv = 2 * kd;
    for (int j = 0; j < n - 1; j++) {
        const int lm = kd < n - 1 - j ? kd : n - 1 - j, l = (int)ipiv[j] - 1;
        if (l != j) {
            const double complex t = x[l];
            x[l] = x[j];
            x[j] = t;
        }
        const double complex xj = x[j], *col = ab + (size_t)j * ldab + kv;
        for (int i = 1; i <= lm; i++) x[j + i] -= col[i] * xj;
    }
    for (int j = n - 1; j >= 0; j--) {
        const double complex *col = ab + (size_t)j * ldab + kv - j; /* col[i] = U(i, j) */
        const double complex d = col[j]; /* x_j / d without the C99 Annex G division (__divdc3) */
        const double complex xj = x[j] * conj(d) * (1.0 / (creal(d) * creal(d) + cimag(d) * cimag(d)));
        x[j] = xj;
        const int i0 = j - kv > 0 ? j - kv : 0;
        for (int i = i0; i < j; i++) x[i] -= col[i] * xj;
    }
}

int rb_zbordered_solve(const rb_zbordered *m, double complex *x, int nrhs, int ldx)
{
    const int nb = m->nb, kd = m->kd;
    if (!m->factored || nrhs < 1 || ldx < nb + m->border) return -1;
    for (int k = 0; k < nrhs; k++) rb_zgb_lu_solve(nb, kd, m->ab, m->ldab, m->ipiv, x + (size_t)k * ldx);
    if (!m->border) return 0;
    for (int k = 0; k < nrhs; k++) {
        double complex *xk = x + (size_t)k * ldx, s = xk[nb];
        for (int i = 0; i < nb; i++) s -= m->row[i] * xk[i];
        const double complex xh = s / m->schur;
        for (int i = 0; i < nb; i++) xk[i] -= m->z[i] * xh;
        xk[nb] = xh;
    }
    return 0;
}
