/*
 * Sampled-data stability of the digital controller (internal; see sampled_stability.c).
 */
#ifndef RB_CONTROL_SAMPLED_H
#define RB_CONTROL_SAMPLED_H

#include "rotbeam.h"

/**
 * The eigenvalues z (real and imaginary parts, *count of them, both arrays malloc'ed, the
 * caller frees) of the one-period map of the digital closed loop of o (control.sample_time > 0
 * with PPF and/or MEF on), linearised about the steady spin at o->speed.
 */
rb_status rb_sampled_eigenvalues(const rb_params *p, const rb_sim_options *o, int *count, double **zre,
                                 double **zim, rb_error *err);

#endif
