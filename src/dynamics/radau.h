/* Radau IIA (order 5) integrator with the bordered-band solvers (radau.c). */
#ifndef RB_DYNAMICS_RADAU_H
#define RB_DYNAMICS_RADAU_H

#include "dynamics/dynamics.h"

typedef struct rb_radau rb_radau;

rb_status rb_radau_create(const rb_dyn *d, const double *q0, const double *w0, const double *a0, rb_radau **out,
                          rb_error *err);
void rb_radau_destroy(rb_radau *r);
/** Integrates to tout without stepping past tstop (>= tout; INFINITY: no limit). Output at tout
    from the collocation polynomial, or the state itself when a step ends there; q, w, a then
    point into the state and may be modified before rb_radau_reinit. */
rb_status rb_radau_advance(rb_radau *r, double tout, double tstop, double *t, double **q, double **w, double **a,
                           rb_error *err);
/** Restart at the current time (reached exactly) with accelerations a and the held inputs u
    (NULL: zero) from now on. */
rb_status rb_radau_reinit(rb_radau *r, double t, const double *a, const rb_dyn_held *u, rb_error *err);
/** Starts a new output interval for the step limit. */
void rb_radau_mark(rb_radau *r);
/** Tests only: fixed steps h (the last one shortened to land on tstop), every step accepted,
    Newton converged to newton_tol (scaled norm). */
void rb_radau_fixed_step(rb_radau *r, double h, double newton_tol);
void rb_radau_stats(const rb_radau *r, rb_sim_stats *st);

#endif
