/* SUNDIALS IDA driver with the bordered-band linear solver (integrator.c). */
#ifndef RB_DYNAMICS_INTEGRATOR_H
#define RB_DYNAMICS_INTEGRATOR_H

#include "dynamics/dynamics.h"

typedef struct rb_integrator rb_integrator;

rb_status rb_integrator_create(const rb_dyn *d, const double *q0, const double *w0, const double *a0,
                               rb_integrator **out, rb_error *err);
void rb_integrator_destroy(rb_integrator *it);
/** Integrates to tout; q, w, a point into the integrator's state at the time reached. */
rb_status rb_integrator_advance(rb_integrator *it, double tout, double *t, double **q, double **w,
                                double **a, rb_error *err);
void rb_integrator_stats(const rb_integrator *it, rb_sim_stats *st);

#endif
