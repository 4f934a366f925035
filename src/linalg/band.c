/* Symmetric band storage and the few operations the FE code needs. */
#include "linalg/band.h"

#include <stdlib.h>
#include <string.h>

static inline size_t idx(const rb_band *b, int i, int j) /* requires i <= j */
{
    return (size_t)(b->kd + i - j) + (size_t)j * (size_t)(b->kd + 1);
}

rb_band *rb_band_create(int n, int kd)
{
    if (n <= 0 || kd < 0) return NULL;
    rb_band *b = malloc(sizeof *b);
    if (!b) return NULL;
    b->n = n;
    b->kd = kd;
    b->ab = calloc((size_t)(kd + 1) * (size_t)n, sizeof *b->ab);
    if (!b->ab) {
        free(b);
        return NULL;
    }
    return b;
}

void rb_band_destroy(rb_band *b)
{
    if (!b) return;
    free(b->ab);
    free(b);
}

rb_band *rb_band_clone(const rb_band *src)
{
    rb_band *b = rb_band_create(src->n, src->kd);
    if (b) memcpy(b->ab, src->ab, (size_t)(src->kd + 1) * (size_t)src->n * sizeof *b->ab);
    return b;
}

double rb_band_get(const rb_band *b, int i, int j)
{
    if (i > j) {
        int t = i;
        i = j;
        j = t;
    }
    if (j - i > b->kd) return 0.0;
    return b->ab[idx(b, i, j)];
}

void rb_band_add(rb_band *b, int i, int j, double v)
{
    if (i > j) {
        int t = i;
        i = j;
        j = t;
    }
    b->ab[idx(b, i, j)] += v;
}

void rb_band_combine(rb_band *dst, double a, const rb_band *A, double c, const rb_band *B)
{
    const size_t len = (size_t)(dst->kd + 1) * (size_t)dst->n;
    for (size_t k = 0; k < len; k++) dst->ab[k] = a * A->ab[k] + c * B->ab[k];
}

void rb_band_matvec(const rb_band *b, const double *x, double *y)
{
    /* column j holds A(i, j), j - kd <= i <= j, at col[i] = ab[kd + i - j + j (kd + 1)]; y[j] is
       first reached at column j (earlier columns only touch rows <= their own index) */
    const int n = b->n, kd = b->kd;
    for (int j = 0; j < n; j++) {
        const double *col = b->ab + (size_t)j * (size_t)(kd + 1) + kd - j;
        const int i0 = j - kd > 0 ? j - kd : 0;
        const double xj = x[j];
        double s = col[j] * xj;
        for (int i = i0; i < j; i++) {
            y[i] += col[i] * xj;
            s += col[i] * x[i];
        }
        y[j] = s;
    }
}

/* Column j of the upper band: A(i, j) for i0 <= i <= j at col[i] (see rb_band_matvec). */
static const double *band_column(const rb_band *b, int j)
{
    return b->ab + (size_t)j * (size_t)(b->kd + 1) + b->kd - j;
}

/* Column j's terms of rb_band_forms3 (rows i0 .. j - 1 above the diagonal) added to acc: the
   diagonal parts of x^T A x, y^T A x, y^T B y, x^T C x, then their off-diagonal parts. */
static inline __attribute__((always_inline)) void forms_column(const rb_band *A, const rb_band *B, const rb_band *C,
                                                                const double *x, const double *y, int j, int i0,
                                                                double acc[8])
{
    const double *a = band_column(A, j), *b = band_column(B, j), *c = band_column(C, j);
    const double xj = x[j], yj = y[j];
    acc[0] += a[j] * xj * xj;
    acc[1] += a[j] * yj * xj;
    acc[2] += b[j] * yj * yj;
    acc[3] += c[j] * xj * xj;
    for (int i = i0; i < j; i++) {
        acc[4] += a[i] * x[i] * xj;
        acc[5] += a[i] * (y[i] * xj + yj * x[i]);
        acc[6] += b[i] * y[i] * yj;
        acc[7] += c[i] * x[i] * xj;
    }
}

/* Columns j0 <= j < n, each with kd entries above the diagonal (j0 >= kd): inlined with kd a
   constant for the usual bandwidths, so the inner loop unrolls. */
static inline __attribute__((always_inline)) void forms_columns(const rb_band *A, const rb_band *B, const rb_band *C,
                                                                 const double *x, const double *y, int kd, int j0,
                                                                 double acc[8])
{
    for (int j = j0; j < A->n; j++)
        forms_column(A, B, C, x, y, j, j - kd, acc);
}

int rb_band_forms3(const rb_band *A, const rb_band *B, const rb_band *C, const double *x, const double *y,
                   double f[4])
{
    if (A->n != B->n || A->n != C->n || A->kd != B->kd || A->kd != C->kd)
        return -1;
    const int n = A->n, kd = A->kd, head = kd < n ? kd : n;
    double acc[8] = {0};
    for (int j = 0; j < head; j++) /* the first columns: fewer than kd entries above */
        forms_column(A, B, C, x, y, j, 0, acc);
    if (kd == 3)
        forms_columns(A, B, C, x, y, 3, head, acc);
    else if (kd == 1)
        forms_columns(A, B, C, x, y, 1, head, acc);
    else
        forms_columns(A, B, C, x, y, kd, head, acc);
    f[0] = acc[0] + 2.0 * acc[4];
    f[1] = acc[1] + acc[5];
    f[2] = acc[2] + 2.0 * acc[6];
    f[3] = acc[3] + 2.0 * acc[7];
    return 0;
}

double rb_band_dot(const rb_band *b, const double *x, const double *y)
{
    const int n = b->n, kd = b->kd;
    double s = 0.0;
    for (int j = 0; j < n; j++) {
        const int i0 = j - kd > 0 ? j - kd : 0;
        for (int i = i0; i <= j; i++) {
            const double a = b->ab[idx(b, i, j)];
            s += a * x[i] * y[j];
            if (i != j) s += a * x[j] * y[i];
        }
    }
    return s;
}

void rb_band_scatter(rb_band *b, int nd, const int *dof, const double *ke)
{
    for (int a = 0; a < nd; a++) {
        if (dof[a] < 0) continue;
        for (int c = 0; c < nd; c++) {
            if (dof[c] < dof[a]) continue; /* upper triangle only, each pair once */
            b->ab[idx(b, dof[a], dof[c])] += ke[nd * a + c];
        }
    }
}

void rb_band_to_general(const rb_band *A, double sigma, const rb_band *B, double *gb)
{
    const int n = A->n, kd = A->kd, ldgb = 3 * kd + 1;
    memset(gb, 0, (size_t)ldgb * (size_t)n * sizeof *gb);
    for (int j = 0; j < n; j++) {
        const int i0 = j - kd > 0 ? j - kd : 0;
        for (int i = i0; i <= j; i++) {
            const double v = A->ab[idx(A, i, j)] - (B ? sigma * B->ab[idx(B, i, j)] : 0.0);
            /* general band: G(i,j) at gb[(kl + ku + i - j) + j*ldgb] with kl = ku = kd */
            gb[(size_t)(2 * kd + i - j) + (size_t)j * ldgb] = v;
            gb[(size_t)(2 * kd + j - i) + (size_t)i * ldgb] = v;
        }
    }
}
