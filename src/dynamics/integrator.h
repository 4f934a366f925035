/* The time integrator: SUNDIALS IDA (integrator.c) or Radau IIA (radau.c), by solver.method. */
#ifndef RB_DYNAMICS_INTEGRATOR_H
#define RB_DYNAMICS_INTEGRATOR_H

#include "dynamics/dynamics.h"

typedef struct rb_integrator rb_integrator;

rb_status rb_integrator_create(const rb_dyn *d, const double *q0, const double *w0, const double *a0,
                               rb_integrator **out, rb_error *err);
void rb_integrator_destroy(rb_integrator *it);
/** Integrates to tout without stepping past tstop (>= tout; INFINITY: no limit; tstop = tout:
    lands exactly there); q, w, a point into the integrator's state at the time reached and may be
    modified before a reinit. On failure the stop reason is in the statistics. */
rb_status rb_integrator_advance(rb_integrator *it, double tout, double tstop, double *t, double **q, double **w,
                                double **a, rb_error *err);
/** Starts a new output interval (solver.max_steps counts the steps of one). */
void rb_integrator_mark(rb_integrator *it);
/** Restarts at time t from the current q, w with accelerations a after a jump in the inputs:
    the held inputs u (NULL: zero; the run starts with nothing held) apply from now on. */
rb_status rb_integrator_reinit(rb_integrator *it, double t, const double *a, const rb_dyn_held *u,
                               rb_error *err);
void rb_integrator_stats(const rb_integrator *it, rb_sim_stats *st);

#endif
