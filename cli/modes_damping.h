/*
 * modes_damping.h — `rotbeam modes --damping`: the closed-loop damping ratios of the lowest modes
 * (plant + the model's PPF/MEF, as 'rotbeam stability') against the hub speed, a Campbell-like
 * table and plot (rb_locus_create over motion.speed).
 */
#ifndef ROTBEAM_CLI_MODES_DAMPING_H
#define ROTBEAM_CLI_MODES_DAMPING_H

#include "cmdline.h"

/** Runs it for the model of cmd at the speeds (strictly increasing), count branches; output NULL
 *  or "-": stdout. Returns the exit status. */
int modes_damping_run(const cmdline *cmd, const double *speeds, int n, int count, const char *output,
                      const char *plot);

#endif
