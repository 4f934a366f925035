/*
 * plot_campbell.h — Campbell diagrams (frequency against hub speed) as PNG or SVG with PLplot.
 * PLplot keeps global state, so every PLplot call of the tool lives in plot_campbell.c.
 */
#ifndef ROTBEAM_CLI_PLOT_CAMPBELL_H
#define ROTBEAM_CLI_PLOT_CAMPBELL_H

#include <stddef.h>

#include "atomic_file.h"
#include "rotbeam.h"

typedef enum plot_format { PLOT_FORMAT_UNKNOWN = 0, PLOT_FORMAT_PNG, PLOT_FORMAT_SVG } plot_format;

/** The format named by the file name's extension (.png or .svg, any case). No PLplot call. */
plot_format plot_format_of(const char *path);

/**
 * Checks that PLplot has a driver for the format (pngcairo; svgcairo or svg), without ever
 * letting PLplot prompt for one. Returns 0, or -1 with the reason in err.
 */
int plot_check_driver(plot_format format, char *err, size_t errsz);

/**
 * Draws the Campbell diagram of c into the temporary file of `out`; the format comes from the
 * final name (atomic_file_path), and the caller commits or aborts `out`. One line with markers
 * per branch, the lines omega = Omega and omega = 2 Omega dashed and labelled, ambiguous branch
 * matches marked. `title` is plain text. PLplot's own messages are kept off stdout/stderr.
 * Returns 0, or -1 with the reason in err.
 */
int plot_campbell(atomic_file *out, const rb_campbell *c, const char *title, char *err,
                  size_t errsz);

#endif
