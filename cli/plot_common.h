/*
 * plot_common.h — the PLplot plumbing every plot of the tool shares: output formats and driver
 * discovery, and a page opened on the temporary file of an atomic_file with PLplot kept quiet.
 *
 * PLplot pitfalls handled here: it prompts on stdin for a device when the requested driver is
 * missing (so the driver list is checked with plgDevs first), its default background is black
 * (set white), it may print to stdout/stderr (both point at /dev/null while it runs), and on a
 * fatal error it calls exit() (the exit handler reports the error on the real stderr and removes
 * the temporary files first).
 *
 * PLplot keeps global state: call these from one thread only.
 *
 *     if (plot_page_begin(file, PLOT_PAGE_WIDTH, PLOT_PAGE_HEIGHT, err, sizeof err) != 0)
 *         return -1;                        // nothing to clean up
 *     ... pladv(0), plvpor, plline, ...
 *     if (plot_page_end(file, err, sizeof err) != 0)
 *         return -1;                        // PLplot wrote nothing
 */
#ifndef ROTBEAM_CLI_PLOT_COMMON_H
#define ROTBEAM_CLI_PLOT_COMMON_H

#include <stddef.h>

#include "atomic_file.h"

/** The page size the tool's plots use [px for pngcairo; svg takes the same numbers]. */
#define PLOT_PAGE_WIDTH 1200
#define PLOT_PAGE_HEIGHT 800

typedef enum plot_format { PLOT_FORMAT_UNKNOWN = 0, PLOT_FORMAT_PNG, PLOT_FORMAT_SVG } plot_format;

/** The format named by the file name's extension (.png or .svg, any case). No PLplot call. */
plot_format plot_format_of(const char *path);

/**
 * Checks that PLplot has a driver for the format (pngcairo; svgcairo or svg), without ever
 * letting PLplot prompt for one. Returns 0, or -1 with the reason in err.
 */
int plot_check_driver(plot_format format, char *err, size_t errsz);

/**
 * Starts PLplot on the temporary file of `out` (the format comes from the final name,
 * atomic_file_path): stdout/stderr silenced, the exit and abort handlers installed, the driver
 * picked, a page of width x height with a white background, plinit done. Returns 0: the caller
 * draws and then calls plot_page_end. Returns -1 with the reason in err (unknown format, no
 * driver): PLplot is then already shut down again and plot_page_end must not be called.
 */
int plot_page_begin(atomic_file *out, int width, int height, char *err, size_t errsz);

/**
 * Ends the page (plend), restores stdout/stderr and the handlers, and checks that PLplot wrote
 * something into the temporary file of `out`. Returns 0, or -1 with the reason in err. The
 * caller commits or aborts `out`.
 */
int plot_page_end(atomic_file *out, char *err, size_t errsz);

/** Sets colour map 0 to the n colours rgb[k] = {r, g, b} (0..255). */
void plot_set_palette(const int (*rgb)[3], int n);

/** A malloc'd copy of plain text for PLplot ('#', its escape character, doubled); NULL when out
 * of memory. */
char *plot_escape_text(const char *text);

#endif
