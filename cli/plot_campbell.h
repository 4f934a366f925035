/*
 * plot_campbell.h — Campbell diagrams (frequency against hub speed) as PNG or SVG with PLplot.
 * The file formats, the driver check and the page set-up are plot_common.h's (included here, so
 * that a command drawing a Campbell diagram needs only this header).
 */
#ifndef ROTBEAM_CLI_PLOT_CAMPBELL_H
#define ROTBEAM_CLI_PLOT_CAMPBELL_H

#include <stddef.h>

#include "atomic_file.h"
#include "plot_common.h" /* plot_format, plot_format_of, plot_check_driver */
#include "rotbeam.h"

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
