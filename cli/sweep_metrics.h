/*
 * sweep_metrics.h — the simulation metrics of `rotbeam sweep`, accumulated from the output
 * samples of one run (an rb_sample_fn): the largest |tip deflection| over the run, over its last
 * quarter and over a window [A, B], the largest |hub torque|, and the settling time.
 *
 * Settling time: the first output time t_s such that |tip deflection| <= F * ref at every output
 * sample from t_s to the end of the run, where ref is |initial tip deflection| or, when that is
 * 0, the largest |tip deflection| of the run (known only at the end: the candidates for the last
 * sample above the threshold are kept, see sweep_sim_metrics_sample). INFINITY when the last
 * sample is above the threshold. It is decided on the output samples, so its resolution is the
 * output step.
 *
 *     sweep_sim_metrics m;
 *     sweep_sim_metrics_init(&m, late_from, step);
 *     m.want_window = 1; m.window_a = ...;  m.want_settle = 1; m.settle_fraction = ...; ...
 *     rb_sim_run(sim, sweep_sim_metrics_sample, &m, ...);
 *     t = sweep_sim_metrics_settling_time(&m);
 *     sweep_sim_metrics_release(&m);
 */
#ifndef ROTBEAM_CLI_SWEEP_METRICS_H
#define ROTBEAM_CLI_SWEEP_METRICS_H

#include "rotbeam.h"

typedef struct sweep_settle_entry {
    double v;      /* |tip deflection| of a sample */
    double next_t; /* the time of the sample after it (INFINITY: it is the last one so far) */
} sweep_settle_entry;

typedef struct sweep_sim_metrics {
    /* settings */
    double late_from;       /* tip_max_late: samples from this time [s] */
    double tol;             /* time tolerance of the window ends [s] */
    int want_window;        /* tip_max_window over [window_a, window_b] */
    double window_a, window_b;
    int want_settle;        /* settling_time */
    double settle_fraction; /* F, 0 < F < 1 */
    double settle_ref;      /* |initial tip deflection| [m]; 0: F times the run's peak */
    /* results */
    long samples;
    double tip_max, tip_max_late, peak_torque;
    double tip_max_window;
    long window_samples;
    int nomem; /* the settling candidates could not grow: the run was stopped */
    /* settling, fixed threshold: the time from which every sample is below it (NAN: none yet) */
    double settle_at;
    int above; /* the last sample was above the threshold */
    double first_t;
    /* settling, threshold from the peak: samples whose |tip| exceeds every later one's */
    sweep_settle_entry *stack;
    long nstack, capstack;
} sweep_sim_metrics;

/** Clears m: no window, no settling, tip_max_late from late_from; window ends within tol. */
void sweep_sim_metrics_init(sweep_sim_metrics *m, double late_from, double tol);

/** An rb_sample_fn; `user` is a sweep_sim_metrics*. Returns non-zero only without memory. */
int sweep_sim_metrics_sample(void *user, const rb_sample *s);

/** The settling time after the run [s] (INFINITY: not settled at the last sample). */
double sweep_sim_metrics_settling_time(const sweep_sim_metrics *m);

/**
 * t rounded to 15 significant digits when that moves it by at most 1e-9 step (as `rotbeam
 * simulate` prints its times: 253 * 0.01 gives 2.53, not 2.5300000000000002); else t.
 */
double sweep_output_time(double t, double step);

/** Frees the settling candidates. */
void sweep_sim_metrics_release(sweep_sim_metrics *m);

#endif
