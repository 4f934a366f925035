/* Internal interfaces of the modal solvers (src/modal/). */
#ifndef RB_MODAL_INTERNAL_H
#define RB_MODAL_INTERNAL_H

#include <complex.h>

#include "fe/assembly.h"
#include "linalg/band.h"
#include "rotbeam.h"

/**
 * Lowest `count` eigenpairs of K phi = lambda M phi for symmetric band K, M (M positive
 * definite): eigenvalues by LAPACK dsbgvx (no eigenvector matrix, O(n) memory), then each
 * eigenvector by inverse iteration with a band LU of K - lambda M (O(n) per mode).
 * vecs (count x n, column k at vecs + k*n, M-normalised) may be NULL.
 */
rb_status rb_band_eigen_lowest(const rb_band *K, const rb_band *M, int count, double *lambda,
                               double *vecs, rb_error *err);

/** Transverse stiffness at speed W: Kv + W^2 (Kv2 - Mv) in-plane, Kv + W^2 Kv2 flapwise. */
void rb_modal_speed_stiffness(const rb_fe *fe, rb_plane plane, double speed, rb_band *out);

/**
 * Free hub, simplified model: (K_W, Mv - c c^T / J) with c = Cv^T, J = I_h + I_b, by the secular
 * equation 1 + (mu/J) c^T (K_W - mu Mv)^{-1} c = 0 bracketed by the clamped eigenvalues.
 * shapes (count x (nv+1), [v; alpha]) may be NULL.
 */
rb_status rb_modal_free_hub(const rb_fe *fe, const rb_band *Kw, int count, double *omega,
                            double complex *shapes, rb_error *err);

/**
 * Full model (axial + transverse, Coriolis coupling), clamped or free hub: dense gyroscopic
 * eigenproblem M q'' + G q' + K q = 0 solved through the Hermitian matrix i L^T S^{-1} L.
 * shapes (count x size) and axial (count) may be NULL.
 */
rb_status rb_modal_gyroscopic(const rb_fe *fe, rb_hub_bc hub, rb_plane plane, double speed,
                              int count, double *omega, double *axial, double complex *shapes,
                              rb_error *err);

/** Largest number of modes the plan can return. */
int rb_modal_max_modes(const rb_modal *m);
/** Solves for `count` modes with complex shapes (rb_modal_shape_size entries each). */
rb_status rb_modal_solve_complex(rb_modal *m, double speed, int count, double *omega,
                                 double *axial, double complex *shapes, rb_error *err);
/** MAC of two shapes in the metric blockdiag(Mu, Mv, J) of the plan. */
double rb_modal_mac(const rb_modal *m, const double complex *a, const double complex *b);

#endif
