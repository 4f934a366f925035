/*
 * outputs.h — the outputs of one command as one object: every output path is opened (and so
 * checked) when the command starts, before any work; an output that is one of the command's
 * inputs or another of its outputs (the same file by device and inode, whatever the spelling:
 * "-o ./p.svg --plot p.svg", "simulate m.ini -o m.ini") is refused; the outputs are written;
 * then all are committed or all abandoned. A complete FILE removes a stale FILE.partial of an
 * earlier run.
 *
 *     outputs out;
 *     outputs_init(&out, "simulate");
 *     outputs_input(&out, "the model file", a->cmd.model_path);
 *     if (!(csv = outputs_open(&out, "-o", a->output, partial_name, &rc)) ...) goto done;
 *     ... write to atomic_file_stream(csv), plot into plot ...
 *     rc = outputs_commit(&out);        // reports a failure; none of the files then appears
 *   done:
 *     outputs_abort(&out);              // whatever was not committed
 *
 * What a path names (stdout, a device, a FIFO, a symbolic link, a file) is atomic_file's
 * business (atomic_file.h). Streams written through (stdout, devices, FIFOs) cannot be taken
 * back: they are finished after the files are flushed and before any file is renamed.
 */
#ifndef ROTBEAM_CLI_OUTPUTS_H
#define ROTBEAM_CLI_OUTPUTS_H

#include "atomic_file.h"
#include "rotbeam.h"

#define OUTPUTS_MAX 32 /* paper: 2 files, 2 per speed (8 speeds), README.txt */

typedef struct outputs_item {
    atomic_file *file; /* NULL once committed or abandoned */
    const char *option;
    char *partial;     /* the name of its partial results (malloc'd), or NULL */
} outputs_item;

typedef struct outputs {
    const char *command; /* for messages */
    outputs_item item[OUTPUTS_MAX];
    int n;
    const char *input[OUTPUTS_MAX], *input_what[OUTPUTS_MAX];
    int ninputs;
    char *owned[OUTPUTS_MAX]; /* input paths copied by outputs_input_sets */
    int nowned;
} outputs;

void outputs_init(outputs *o, const char *command);

/** Records an input of the command (NULL path: none), described as `what` ("the model file").
 * The outputs opened later are checked against it. */
void outputs_input(outputs *o, const char *what, const char *path);

/** Records the tables named by --set motion.torque_file=PATH in sets[0..n-1] as inputs (the
 * path as --set takes it: relative to the current directory, blanks around it removed). */
void outputs_input_sets(outputs *o, const char *const *sets, int n);

/** Records the tables the loaded model m read as inputs: the torque table of motion.torque_file
 * and the property table of beam.properties, wherever they were named (the model file, whose
 * relative names start from its directory, or --set). m NULL: nothing. */
void outputs_input_tables(outputs *o, const rb_model *m);

/**
 * Opens the output `path` given with `option` (atomic_file_open), checked against the inputs
 * and the outputs opened before. `partial`: the name its partial results would get (copied), or
 * NULL. Returns the file, or NULL with the mistake reported and *rc set (CLI_EXIT_USAGE for an
 * output that is an input or another output, CLI_EXIT_FAILURE when it cannot be written).
 */
atomic_file *outputs_open(outputs *o, const char *option, const char *path, const char *partial,
                          int *rc);

/** Commits every open output, all or none (see above). Returns 0, or CLI_EXIT_FAILURE with the
 * reason reported. */
int outputs_commit(outputs *o);

/**
 * Keeps the partial results of every file output that has a partial name (renamed to it);
 * the others are abandoned. Appends "partial results in NAME[, NAME2]" (or the reason one was
 * lost) to where. Returns the number of files kept.
 */
int outputs_keep_partial(outputs *o, char *where, size_t wheresz);

/** Abandons every output not committed (temporary files removed). */
void outputs_abort(outputs *o);

/** Forgets f (committed or aborted by the caller). */
void outputs_forget(outputs *o, const atomic_file *f);

/** "NAME.partial.png" for "NAME.png" (keep_extension) or "NAME.png.partial"; malloc'd. */
char *outputs_partial_name(const char *path, int keep_extension);

#endif
