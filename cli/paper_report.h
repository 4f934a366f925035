/*
 * paper_report.h — what `rotbeam paper` prints and writes from a finished rb_paper study: the
 * frequency table, the summary table, the tuning lines, the findings in words, and the CSV
 * and README.txt writers. cmd_paper.c runs the study and commits the files.
 */
#ifndef ROTBEAM_CLI_PAPER_REPORT_H
#define ROTBEAM_CLI_PAPER_REPORT_H

#include <stdio.h>

#include "progress.h"
#include "rotbeam.h"

/** The study as the CLI holds it: the library handle and a copy of its results. */
typedef struct paper_study {
    rb_paper *lib;
    rb_params p;
    rb_paper_options o;
    rb_paper_case cases[RB_PAPER_MAX_SPEEDS * RB_PAPER_KINDS];
    rb_paper_speed_result sr[RB_PAPER_MAX_SPEEDS];
    double fraction[RB_PAPER_MAX_SPEEDS * RB_PAPER_KINDS]; /* progress of each run */
    progress bar;
    int show_progress;
    int is_paper;          /* the paper's own system and gains (no model given) */
    const char *system;    /* "Table 1 system" or "model FILE" */
    int interrupted;       /* SIGINT/SIGTERM: the files written are partial results */
} paper_study;

#define PAPER_CASE(s, is, k) (&(s)->cases[(is) * RB_PAPER_KINDS + (k)])

/** A case's run in words (summary.csv's `run`): "complete", "diverged", "stopped" (although its
 *  loop is not unstable), "cancelled" (by SIGINT/SIGTERM, its rows so far kept) or "not run"
 *  (the study was interrupted before it started). */
const char *paper_run_word(const rb_paper_case *c);
/** Whether the case's run reached the end (the window's numbers exist). */
int paper_run_complete(const rb_paper_case *c);

void paper_print_header(const paper_study *s);
/** "ideal (continuous) controllers" or "digital controllers (sample time T s, delay D s)" */
void paper_controllers_text(const paper_study *s, char *buf, size_t n);
void paper_print_frequencies(const paper_study *s);
void paper_print_summary(const paper_study *s);
void paper_tuning_lines(FILE *f, const paper_study *s);
void paper_findings(FILE *f, const paper_study *s);

/* The file writers (ctx: the paper_study; write_speed: a paper_speed_ctx). 0, or -1. */
int paper_write_frequencies(FILE *f, void *ctx);
int paper_write_summary(FILE *f, void *ctx);
int paper_write_readme(FILE *f, void *ctx);

typedef struct paper_speed_ctx {
    const paper_study *s;
    int ispeed;
} paper_speed_ctx;
int paper_write_speed(FILE *f, void *ctx);

/** k step without binary noise (0.29, not 0.29000000000000004). */
double paper_output_time(const paper_study *s, long k);
/** "0.3", "1", "4.5" */
void paper_speed_text(char *buf, size_t n, double speed);

#endif
