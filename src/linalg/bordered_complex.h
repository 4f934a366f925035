/*
 * Complex bordered band matrices (the complex twin of bordered.h): a complex band block of order
 * nb with kd sub- and super-diagonals (LAPACK zgbtrf storage, ldab = 3 kd + 1) plus optionally one
 * dense last row and column (the hub DOF). Built as c0 S0 + c1 S1 + c2 S2 from three real
 * bordered matrices of the same shape: the Newton matrix A + c B + c^2 M of the complex pair of
 * Radau IIA stages (dynamics/radau.c) and the pencil K - w^2 M + j w C of the frequency response
 * (control/freqresp.c). Factored by a complex band LU (band_lu.c, as zgbtrf) with a Schur
 * complement for the border: B z = c once per factorization, s = d - r^T z, then per right-hand
 * side B y = b_B, x_h = (b_h - r^T y) / s, x_B = y - z x_h. O(nb kd^2) to factor, O(nb kd) per
 * solve; no dense nb x nb storage.
 */
#ifndef RB_LINALG_BORDERED_COMPLEX_H
#define RB_LINALG_BORDERED_COMPLEX_H

#include <complex.h>

#include "linalg/bordered.h"

typedef struct rb_zbordered {
    int nb, kd, border, ldab;
    double complex *ab;        /**< ldab x nb, same layout as rb_bordered */
    double complex *col, *row; /**< border column and row (nb each), NULL without border */
    double complex corner;
    lapack_int *ipiv;
    double complex *z, schur;
    int factored;
} rb_zbordered;

/** NULL when out of memory or nb < 1, kd < 0. */
rb_zbordered *rb_zbordered_create(int nb, int kd, int border);
void rb_zbordered_destroy(rb_zbordered *m);
/** m = c0 S0 + c1 S1 + c2 S2 for real bordered matrices of m's shape (unfactored). */
void rb_zbordered_combine(rb_zbordered *m, double complex c0, const rb_bordered *S0, double complex c1,
                          const rb_bordered *S1, double complex c2, const rb_bordered *S2);
/** Factorizes in place; 0, or a positive index of a zero pivot (nb + 1: zero Schur complement). */
int rb_zbordered_factor(rb_zbordered *m);
/** Solves m X = B in place for nrhs columns of length nb + border, column k at x + k ldx;
    requires a successful factor. */
int rb_zbordered_solve(const rb_zbordered *m, double complex *x, int nrhs, int ldx);
/** x := A^-1 x for the complex band LU of zgbtrf (as rb_gb_lu_solve). */
void rb_zgb_lu_solve(int n, int kd, const double complex *ab, int ldab, const lapack_int *ipiv, double complex *x);

#endif
