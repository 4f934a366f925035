/*
 * Bordered band matrices: a general (non-symmetric) band block of order nb with kd sub- and
 * super-diagonals, plus optionally one dense last row and column (the hub DOF):
 *
 *     [ B   c ]      B: nb x nb band (LAPACK dgbtrf storage, kl = ku = kd)
 *     [ r^T d ]      c, r: dense nb-vectors, d: scalar
 *
 * Solved by a Schur complement on the band LU: B z = c once per factorization, then
 * s = d - r^T z, and for each right-hand side B y = b_B, x_h = (b_h - r^T y)/s, x_B = y - z x_h.
 * Cost O(nb kd^2) to factor and O(nb kd) to solve; no dense nb x nb matrix anywhere.
 * Indices are band order; index nb is the border.
 */
#ifndef RB_LINALG_BORDERED_H
#define RB_LINALG_BORDERED_H

#include <lapacke.h>

typedef struct rb_bordered {
    int nb, kd, border;   /**< band order, half band width, 1 if there is a border */
    int ldab;             /**< 3 kd + 1 */
    double *ab;           /**< ldab x nb */
    double *col, *row;    /**< border column c and row r (nb each), NULL without border */
    double corner;        /**< d */
    /* factorization */
    lapack_int *ipiv;
    double *z, schur;
    int factored;
} rb_bordered;

rb_bordered *rb_bordered_create(int nb, int kd, int border);
void rb_bordered_destroy(rb_bordered *m);
void rb_bordered_zero(rb_bordered *m);
/** m(i,j) += v for band indices |i - j| <= kd, i, j < nb. */
static inline void rb_bordered_add(rb_bordered *m, int i, int j, double v)
{
    m->ab[(size_t)(2 * m->kd + i - j) + (size_t)j * m->ldab] += v;
}
/** m = A + c B + c^2 M for bordered matrices of m's shape (m may not alias the operands). */
void rb_bordered_combine(rb_bordered *m, double c, const rb_bordered *A, const rb_bordered *B,
                         const rb_bordered *M);
/** y = m x (length nb + border). */
void rb_bordered_matvec(const rb_bordered *m, const double *x, double *y);
/** Factorizes in place; returns 0 or a LAPACK-style positive index of a zero pivot. */
int rb_bordered_factor(rb_bordered *m);
/** x := A^-1 x for the band LU of rb_gb_lu_factor or dgbtrf (kl = ku = kd, ldab >= 3 kd + 1), one right-hand side. */
void rb_gb_lu_solve(int n, int kd, const double *ab, int ldab, const lapack_int *ipiv, double *x);
/** Solves m x = b in place (x holds b on entry); requires a successful factor. */
int rb_bordered_solve(const rb_bordered *m, double *x);

#endif
