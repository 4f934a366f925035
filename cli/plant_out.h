/*
 * plant_out.h — a state-space plant (rb_plant: A, B, C, D and the names of states, inputs and
 * outputs) as the outputs of a command (linearize, reduce): the CSV files A.csv .. D.csv (plain
 * numbers, no header, one matrix row per line) in a directory, with an optional fifth file of the
 * command's own, or one MAT file (.mat: A, B, C, D, state_names, input_names, output_names).
 * The files are opened through the command's job before the work (the directory made then) and
 * written after it; the job commits them together.
 */
#ifndef ROTBEAM_CLI_PLANT_OUT_H
#define ROTBEAM_CLI_PLANT_OUT_H

#include "job.h"

typedef struct plant_out {
    atomic_file *file[5]; /* A, B, C, D, the extra file; or the MAT file in file[0] */
    int mat;
} plant_out;

/**
 * Opens the outputs at `target` given with `option`: a name ending in .mat is one MAT file;
 * anything else is a directory (made now, with missing parents) for A.csv .. D.csv and, when
 * extra is not NULL, the file `extra` (its stream: po->file[4]). Returns -1 to go on, else the
 * exit status (reported).
 */
int plant_out_open(plant_out *po, job *j, const char *option, const char *target, const char *extra);

/** Writes the matrices (and in a MAT file the names) of pl. Returns 0, or CLI_EXIT_FAILURE
 * (reported); a failed write to a CSV file shows when the job commits. */
int plant_out_write(const plant_out *po, const rb_plant *pl);

#endif
