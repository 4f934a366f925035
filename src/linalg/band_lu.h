/*
 * Band LU factorization with partial pivoting, kl = ku = kd, in LAPACK's dgbtrf / zgbtrf
 * storage (ldab >= 3 kd + 1, A(i, j) at ab[2 kd + i - j + j ldab], the top kd rows for fill-in)
 * and with its 1-based pivots: the algorithm of LAPACK's unblocked dgbtf2 / zgbtf2 written out
 * for the small kd of the beam (band_lu.c says why).
 */
#ifndef RB_LINALG_BAND_LU_H
#define RB_LINALG_BAND_LU_H

#include <complex.h>
#include <lapacke.h>

/** Factors ab in place. Returns 0; j + 1 > 0 when U(j, j) is exactly zero (the first such j;
    the factorization is completed, as LAPACK's info); -1 on a bad argument (NULL, ldab too small). */
int rb_gb_lu_factor(int n, int kd, double *ab, int ldab, lapack_int *ipiv);

/** The complex twin of rb_gb_lu_factor (zgbtf2's pivot choice: largest |re| + |im|). */
int rb_zgb_lu_factor(int n, int kd, double complex *ab, int ldab, lapack_int *ipiv);

#endif
