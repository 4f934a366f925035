/*
 * Symmetric band matrices in LAPACK's upper band storage (column-major, ldab = kd + 1):
 * A(i,j) for max(0, j-kd) <= i <= j is ab[(kd + i - j) + j * (kd + 1)].
 * This is the storage dsbgvx, dpbtrf and friends take directly.
 */
#ifndef RB_LINALG_BAND_H
#define RB_LINALG_BAND_H

#include <stddef.h>

typedef struct rb_band {
    int n;      /**< order */
    int kd;     /**< number of super-diagonals */
    double *ab; /**< (kd+1) * n values */
} rb_band;

/** Allocates a zero n x n band with kd super-diagonals; NULL when out of memory. */
rb_band *rb_band_create(int n, int kd);
void rb_band_destroy(rb_band *b);
/** Copy of b with the same shape; NULL when out of memory. */
rb_band *rb_band_clone(const rb_band *b);

/** A(i,j) (either triangle); 0 outside the band. */
double rb_band_get(const rb_band *b, int i, int j);
/** A(i,j) += v and (symmetrically) A(j,i) += v. |i-j| must be <= kd. */
void rb_band_add(rb_band *b, int i, int j, double v);
/** dst = a*A + b*B for bands of the same shape (dst may alias A or B). */
void rb_band_combine(rb_band *dst, double a, const rb_band *A, double b, const rb_band *B);
/** y = A x. */
void rb_band_matvec(const rb_band *b, const double *x, double *y);
/** x^T y for plain vectors. */
static inline double rb_vec_dot(const double *x, const double *y, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; i++) s += x[i] * y[i];
    return s;
}

/** x^T A y. */
double rb_band_dot(const rb_band *b, const double *x, const double *y);

/**
 * Four quadratic and bilinear forms of three symmetric bands of one shape, in one pass over
 * their upper triangles: f[0] = x^T A x, f[1] = y^T A x, f[2] = y^T B y, f[3] = x^T C x.
 * Returns -1 (f untouched) when the shapes differ.
 */
int rb_band_forms3(const rb_band *A, const rb_band *B, const rb_band *C, const double *x, const double *y,
                   double f[4]);

/**
 * Scatters a symmetric element matrix ke (nd x nd, row-major) into the band. dof[a] is the
 * global index of local DOF a, or -1 for a constrained DOF (dropped).
 */
void rb_band_scatter(rb_band *b, int nd, const int *dof, const double *ke);

/**
 * General band copy of (A - sigma*B) in LAPACK dgbtrf storage (kl = ku = kd,
 * ldab = 3*kd + 1) into gb, which must hold (3kd+1)*n doubles.
 */
void rb_band_to_general(const rb_band *A, double sigma, const rb_band *B, double *gb);

#endif
