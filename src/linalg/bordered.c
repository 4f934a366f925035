/* Bordered band matrices: band LU plus a Schur complement for the dense border. */
#include "linalg/bordered.h"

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
    for (int i = 0; i < nb; i++) {
        const int j0 = i - kd > 0 ? i - kd : 0, j1 = i + kd < nb - 1 ? i + kd : nb - 1;
        double s = 0.0;
        for (int j = j0; j <= j1; j++) s += m->ab[(size_t)(2 * kd + i - j) + (size_t)j * m->ldab] * x[j];
        y[i] = s;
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
    lapack_int info = LAPACKE_dgbtrf(LAPACK_COL_MAJOR, nb, nb, kd, kd, m->ab, m->ldab, m->ipiv);
    if (info != 0) return (int)(info > 0 ? info : -info);
    if (m->border) {
        memcpy(m->z, m->col, (size_t)nb * sizeof *m->z);
        info = LAPACKE_dgbtrs(LAPACK_COL_MAJOR, 'N', nb, kd, kd, 1, m->ab, m->ldab, m->ipiv, m->z, nb);
        if (info != 0) return 1;
        double s = m->corner;
        for (int i = 0; i < nb; i++) s -= m->row[i] * m->z[i];
        if (s == 0.0 || !isfinite(s)) return nb + 1;
        m->schur = s;
    }
    m->factored = 1;
    return 0;
}

int rb_bordered_solve(const rb_bordered *m, double *x)
{
    const int nb = m->nb, kd = m->kd;
    if (!m->factored) return -1;
    if (LAPACKE_dgbtrs(LAPACK_COL_MAJOR, 'N', nb, kd, kd, 1, m->ab, m->ldab, m->ipiv, x, nb) != 0) return -1;
    if (m->border) {
        double s = x[nb];
        for (int i = 0; i < nb; i++) s -= m->row[i] * x[i];
        const double xh = s / m->schur;
        for (int i = 0; i < nb; i++) x[i] -= m->z[i] * xh;
        x[nb] = xh;
    }
    return 0;
}
