/*
 * Linearisation about the steady spin (internal): the dense partial derivatives of the residual
 * R(q, w, a) of src/dynamics at the steady state q0 (steady stretch, straight beam), w0 (hub speed),
 * a0 = 0, for the options given (controllers inside the residual as in an ideal run).
 */
#ifndef RB_CONTROL_LINEAR_H
#define RB_CONTROL_LINEAR_H

#include "dynamics/analysis_options.h"
#include "dynamics/dynamics.h"

typedef struct rb_linear {
    rb_params p;
    rb_sim_options o;
    rb_fe *fe;
    rb_dyn *d;
    int N;
    double *q0, *w0, *a0;
    double *A, *B, *M; /* N x N row-major: dR/dq, dR/dw, dR/da */
    double hub_schur;  /* Schur complement of M on the hub DOF (NaN without hub) */
} rb_linear;

/** o is taken as is except: constant profile at o->speed, no pluck, ideal controllers. */
rb_status rb_linear_create(const rb_params *p, const rb_sim_options *o, rb_linear **out, rb_error *err);
/** The same, but with sampled != 0 a digital controller of o (control.sample_time > 0) is kept:
    the residual then has the open-loop plant with the held inputs (rb_dyn.held_tau,
    held_moment) and no filter DOF (see src/control/sampled_stability.c). */
rb_status rb_linear_create_ex(const rb_params *p, const rb_sim_options *o, int sampled, rb_linear **out,
                              rb_error *err);
void rb_linear_destroy(rb_linear *l);

/** rb_linear_solve_mass could not allocate its work space (LAPACKE's LAPACK_WORK_MEMORY_ERROR). */
#define RB_LINEAR_NOMEM (-1010)

/** X = M^{-1} Y for an N x k row-major Y (in place); returns 0 on success, RB_LINEAR_NOMEM when
    out of memory, otherwise the (nonzero) LAPACK info (> 0: M is singular). */
int rb_linear_solve_mass(const rb_linear *l, double *Y, int k);

/**
 * The first-order form about the steady spin, x = [q; w], for inputs u that enter the residual
 * as E u (E: N x ne row-major; NULL when ne = 0):
 *     x' = F x + G u,   F = [0 I; -M^-1 A  -M^-1 B] (2N x 2N),   G = [0; -M^-1 E] (2N x ne),
 * row-major, in space of the caller (G may be NULL when ne = 0). M^-1 [A B E] comes from one
 * rb_linear_solve_mass; returns its value (0, RB_LINEAR_NOMEM, or the LAPACK info).
 */
int rb_linear_state_space(const rb_linear *l, const double *E, int ne, double *F, double *G);

#endif
