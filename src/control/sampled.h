/*
 * Sampled-data stability of the digital controller (internal; see sampled_stability.c).
 */
#ifndef RB_CONTROL_SAMPLED_H
#define RB_CONTROL_SAMPLED_H

#include "control/linear.h"
#include "rotbeam.h"

/** The sampled-data analyses accept delays of at most RB_SAMPLED_MAX_DELAY - 1 sample periods
    (the delay line has m + 1 stages). */
#define RB_SAMPLED_MAX_DELAY 1000

/* The pieces of the one-period map, in the order rb_sampled_loop_build builds them. */
typedef struct sampled_loop {
    const rb_linear *l;
    const rb_dyn *d;
    int N, n;          /* DOFs, plant states x = [q; w] */
    int it, im, nu;    /* input columns of the hub torque and the piezo moment (-1: off), inputs */
    int nf;            /* PPF filter states of the controller (0 or 2) */
    long m;            /* delay = m T + delta */
    double T, delta;
    int nz;            /* closed-loop states [x; xf; u_{k-1} .. u_{k-m-1}] */
    double *F, *Gm;    /* x' = F x + Gm u about the steady spin */
    double *Phi, *Gam0, *Gam1;
    double *Kx, *Kh;   /* MEF: tau_k = Kx x_k + Kh u_{k-m-1} */
    double *La;        /* MEF: the law's partials by the accelerations (N; zero without MEF) */
    int ne;            /* exogenous inputs (rb_sampled_loop_build's Ee), held over whole periods */
    double *Gx, *Game; /* n x ne: x' += Gx e; x_{k+1} += Game e_k (Int_0^T e^{F s} ds Gx) */
    double Phif[4], Gamf[2];
} sampled_loop;

/**
 * The plant F, Gm, the one-period map Phi, Gam0, Gam1, the PPF filter's Phif, Gamf and the MEF
 * gains Kx, Kh, La of the digital loop of the linearisation l (made with rb_linear_create_ex,
 * sampled != 0) and its digital controller (src/dynamics/digital.c: the same delay split with
 * event tolerance eps, filter and command law as the simulation's); with Ee (N x ne residual
 * columns, row-major; NULL: none) also Gx and Game of exogenous inputs held from t_k to t_{k+1}
 * (no delay). Release s in any case.
 */
rb_status rb_sampled_loop_build(sampled_loop *s, const rb_linear *l, double eps, const double *Ee, int ne,
                                rb_error *err);
void rb_sampled_loop_release(sampled_loop *s);

/** The held inputs with input column k (s->it: the hub torque, s->im: the piezo moment) at 1. */
rb_dyn_held rb_sampled_unit_input(const sampled_loop *s, int k);

/** The closed-loop map Z (nz x nz row-major, zeroed by the caller) of the digital loop's state
    z_k = [x_k; xf_k; u_{k-1}; ...; u_{k-m-1}] (history block j at n + nf + (j - 1) nu). */
rb_status rb_sampled_closed_loop_map(const sampled_loop *s, double *Z, rb_error *err);

/** top-left n x n block P = e^{F tau} and top-right n x nu block Q of exp([F G; 0 0] tau), with
    work arrays aug, ex of (n + nu)^2; returns rb_expm's value */
int rb_sampled_propagate(int n, int nu, const double *F, const double *G, double tau, double *P, double *Q,
                         double *aug, double *ex);

/**
 * The eigenvalues z (real and imaginary parts, *count of them, both arrays malloc'ed, the
 * caller frees) of the one-period map of the digital closed loop of o (control.sample_time > 0
 * with PPF and/or MEF on), linearised about the steady spin at o->speed.
 */
rb_status rb_sampled_eigenvalues(const rb_params *p, const rb_sim_options *o, int *count, double **zre,
                                 double **zim, rb_error *err);

#endif
