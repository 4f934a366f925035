/* Band LU with partial pivoting (kl = ku = kd), real and complex: the algorithm of LAPACK's
 * unblocked dgbtf2 / zgbtf2, which dgbtrf / zgbtrf call for kd below their block size, written
 * out. Same storage (ldab >= 3 kd + 1, A(i, j) at ab[2 kd + i - j + j ldab]), the same pivot
 * choice (first largest |a|, for complex |re| + |im| as izamax), the same multipliers (scaled by
 * the reciprocal of the pivot) and the same 1-based ipiv, so rb_gb_lu_solve / rb_zgb_lu_solve and
 * LAPACK's dgbtrs / zgbtrs take the factors unchanged. Why written out: per column dgbtf2 makes
 * four BLAS calls (i?amax, ?swap, ?scal, ?ger) on vectors of length kd ~ 5 (the beam), and that
 * call overhead was ~25x the arithmetic: 60 k instructions per real factorization at n = 16
 * (callgrind), a fifth of the Radau step (bench_sim). */
#include "linalg/band_lu.h"

#include <math.h>

/* LAPACK's fill-in zeroing: the entries of the kd extra super-diagonals (rows 0 .. kd - 1 of the
   storage) that the first columns can reach before any pivoting has written them */
static void zero_fill_real(int n, int kd, double *ab, int ldab)
{
    const int kv = 2 * kd, jmax = kv < n ? kv : n;
    for (int j = kd + 1; j < jmax; j++)
        for (int i = kv - j; i < kd; i++) ab[i + (size_t)j * ldab] = 0.0;
}

int rb_gb_lu_factor(int n, int kd, double *ab, int ldab, lapack_int *ipiv)
{
    if (n < 0 || kd < 0 || ldab < 3 * kd + 1 || !ab || !ipiv) return -1;
    const int kv = 2 * kd;
    const long step = ldab - 1; /* along a row of A in the storage */
    int info = 0, ju = 0;
    zero_fill_real(n, kd, ab, ldab);
    for (int j = 0; j < n; j++) {
        double *col = ab + (size_t)j * ldab + kv; /* col[i] = A(j + i, j) */
        if (j + kv < n)
            for (int i = 0; i < kd; i++) ab[i + (size_t)(j + kv) * ldab] = 0.0;
        const int km = kd < n - 1 - j ? kd : n - 1 - j;
        int p = 0;
        double big = fabs(col[0]);
        for (int i = 1; i <= km; i++)
            if (fabs(col[i]) > big) big = fabs(col[i]), p = i;
        ipiv[j] = (lapack_int)(j + p + 1);
        if (col[p] == 0.0) {
            if (info == 0) info = j + 1;
            continue;
        }
        const int last = j + kd + p < n - 1 ? j + kd + p : n - 1;
        if (last > ju) ju = last;
        if (p != 0)
            for (long c = 0; c <= ju - j; c++) {
                const double t = col[p + c * step];
                col[p + c * step] = col[c * step];
                col[c * step] = t;
            }
        const double r = 1.0 / col[0];
        for (int i = 1; i <= km; i++) col[i] *= r;
        for (long c = 1; c <= ju - j; c++) {
            double *a = col + c * step; /* a[i] = A(j + i, j + c) */
            const double y = a[0];
            if (y != 0.0)
                for (int i = 1; i <= km; i++) a[i] -= col[i] * y;
        }
    }
    return info;
}

static void zero_fill_complex(int n, int kd, double complex *ab, int ldab)
{
    const int kv = 2 * kd, jmax = kv < n ? kv : n;
    for (int j = kd + 1; j < jmax; j++)
        for (int i = kv - j; i < kd; i++) ab[i + (size_t)j * ldab] = 0.0;
}

static double cabs1(double complex z)
{
    return fabs(creal(z)) + fabs(cimag(z));
}

/* 1 / z without the C99 Annex G division (__divdc3); z != 0 and of moderate size (a pivot) */
static double complex reciprocal(double complex z)
{
    return conj(z) * (1.0 / (creal(z) * creal(z) + cimag(z) * cimag(z)));
}

int rb_zgb_lu_factor(int n, int kd, double complex *ab, int ldab, lapack_int *ipiv)
{
    if (n < 0 || kd < 0 || ldab < 3 * kd + 1 || !ab || !ipiv) return -1;
    const int kv = 2 * kd;
    const long step = ldab - 1;
    int info = 0, ju = 0;
    zero_fill_complex(n, kd, ab, ldab);
    for (int j = 0; j < n; j++) {
        double complex *col = ab + (size_t)j * ldab + kv;
        if (j + kv < n)
            for (int i = 0; i < kd; i++) ab[i + (size_t)(j + kv) * ldab] = 0.0;
        const int km = kd < n - 1 - j ? kd : n - 1 - j;
        int p = 0;
        double big = cabs1(col[0]);
        for (int i = 1; i <= km; i++)
            if (cabs1(col[i]) > big) big = cabs1(col[i]), p = i;
        ipiv[j] = (lapack_int)(j + p + 1);
        if (col[p] == 0.0) {
            if (info == 0) info = j + 1;
            continue;
        }
        const int last = j + kd + p < n - 1 ? j + kd + p : n - 1;
        if (last > ju) ju = last;
        if (p != 0)
            for (long c = 0; c <= ju - j; c++) {
                const double complex t = col[p + c * step];
                col[p + c * step] = col[c * step];
                col[c * step] = t;
            }
        const double complex r = reciprocal(col[0]);
        for (int i = 1; i <= km; i++) col[i] *= r;
        for (long c = 1; c <= ju - j; c++) {
            double complex *a = col + c * step;
            const double complex y = a[0];
            if (y != 0.0)
                for (int i = 1; i <= km; i++) a[i] -= col[i] * y;
        }
    }
    return info;
}
