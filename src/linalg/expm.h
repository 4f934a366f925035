/*
 * Dense matrix exponential (LAPACK has none): scaling and squaring of the [13/13] Padé
 * approximant (the degree and the scaling threshold theta_13 = 5.37 of Higham, SIAM J. Matrix
 * Anal. Appl. 26 (2005), for double precision). Used by the sampled-data stability analysis,
 * where e^{F T} of the linearised beam is needed over one sample period.
 */
#ifndef RB_LINALG_EXPM_H
#define RB_LINALG_EXPM_H

/* rb_expm could not allocate its work space. */
#define RB_EXPM_NOMEM (-1)

/**
 * E = exp(A) for a row-major n x n matrix A (A and E may not overlap). Returns 0, RB_EXPM_NOMEM,
 * or a positive LAPACK info when the Padé denominator is singular (not for finite A in theory).
 */
int rb_expm(int n, const double *A, double *E);

#endif
