/*
 * job.h — the run step every command shares, after its command line was parsed and validated:
 * load the model (model file + --set), record the inputs (the model file, the tables it or --set
 * names), open every output (each path checked now, before the work), do the work, then commit
 * all outputs or abandon all.
 *
 *     job j;
 *     if ((rc = job_start(&j, "freqresp", &a->cmd, 1)) < 0 &&          // model loaded, inputs known
 *         (table = job_open(&j, "-o", a->output ? a->output : "-", NULL, &rc)) &&
 *         (!a->plot || (plot = job_open(&j, "--plot", a->plot, NULL, &rc))) &&
 *         (rc = work(&j.m, table, plot)) == 0)
 *         rc = job_commit(&j);                                          // all or none
 *     return job_end(&j, rc);                                           // abandons the rest
 *
 * An output directory (linearize, reduce, paper) is made by job_dir before the work and removed
 * again (when it was made by this run and is empty) when the job does not end with CLI_EXIT_OK.
 * The command's options and messages stay the command's; the job only holds what every command
 * repeated: the model, the outputs and their order of events.
 */
#ifndef ROTBEAM_CLI_JOB_H
#define ROTBEAM_CLI_JOB_H

#include "cmdline.h"
#include "dirs.h"
#include "model_args.h"
#include "outputs.h"

typedef struct job {
    const char *command; /* for messages */
    model_args m;        /* the model of the command line (when loaded) */
    int loaded;
    outputs out;
    made_dirs made;
} job;

/**
 * Starts the job of `command` with the command line c: records the model file and the tables
 * --set names as inputs; with load_model, loads the model (model_args_load) and records the
 * tables it read. Returns -1 to go on, else the exit status (the failure reported). j must be
 * ended with job_end whatever this returns.
 */
int job_start(job *j, const char *command, const cmdline *c, int load_model);

/** Records the tables the model m read as inputs (for a command that loads its model itself). */
void job_inputs_of(job *j, const rb_model *m);

/**
 * For a command that loads one model per value (locus, modes --damping): records as inputs the
 * tables of the model of c with `assignment` ("KEY=VALUE") applied after the --set list. Returns
 * -1 to go on, else CLI_EXIT_FAILURE (the model's mistake reported).
 */
int job_inputs_at(job *j, const cmdline *c, const char *assignment);

/** The model of c with `assignment` ("KEY=VALUE", NULL: none) applied after the --set list. */
rb_status job_load_with(model_args *m, const cmdline *c, const char *assignment, rb_error *err);

/** job_load_with's parameters and options, the model released (no torque table kept: for
 * linearisations, as an rb_locus_setup_fn needs them). */
rb_status job_params_with(const cmdline *c, const char *assignment, rb_params *p, rb_sim_options *o,
                          rb_error *err);

/** Opens an output (outputs_open: checked against the inputs and the other outputs). NULL with
 * the mistake reported and *rc set to its exit status. */
atomic_file *job_open(job *j, const char *option, const char *path, const char *partial, int *rc);

/** Makes the output directory dir and its missing parents (mkdir -p, recorded to be removed
 * when the job fails). Returns -1 to go on, else CLI_EXIT_FAILURE (reported). */
int job_dir(job *j, const char *dir);

/** Commits every output, all or none, then flushes stdout. Returns 0, or CLI_EXIT_FAILURE (reported). */
int job_commit(job *j);

/** Ends the job: abandons the outputs not committed, removes the directories it made unless rc is
 * CLI_EXIT_OK, releases the model. Returns rc (-1, "go on", becomes CLI_EXIT_OK). */
int job_end(job *j, int rc);

#endif
