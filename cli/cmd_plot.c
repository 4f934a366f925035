/*
 * rotbeam plot: curves from several CSV files (runs of simulate, sweep, modes, or any CSV with
 * a header) overlaid in one figure; the legend names each curve after its file.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cmdline.h"
#include "outputs.h"
#include "plot_csv.h"
#include "plot_overlay.h"

static const char usage[] =
    "Usage: rotbeam plot FILE.csv [FILE.csv ...] --y COL[,COL...] [--x COL] -o FIG.png|svg\n"
    "\n"
    "Overlays curves from several CSV files in one figure: for every file and every\n"
    "--y column, that column against the --x column. Any CSV with one header line of\n"
    "column names works (the tables of simulate, sweep, modes, locus, ...); '#' comment\n"
    "and blank lines are skipped; only the columns drawn must hold numbers (an empty\n"
    "cell or nan is a gap in the curve). Each curve gets its own colour, line style and\n"
    "marker, so that the curves stay apart in greyscale print; the legend names it after\n"
    "its file (and the column, when there are several --y columns).\n"
    "\n"
    "Options (--opt VALUE and --opt=VALUE both work):\n"
    "  --y COL[,COL...]    the column(s) drawn (required)\n"
    "  --x COL             the abscissa (default: each file's first column)\n"
    "  -o, --output FIG    the figure, .png or .svg (required; never one of the inputs)\n"
    "  --title TEXT        the title (default: the columns and the number of files)\n"
    "  --xlabel TEXT, --ylabel TEXT\n"
    "                      axis labels (default: the column names)\n"
    "  -h, --help          show this help\n"
    "\n"
    "At most 24 curves. A missing column, a cell that is not a number, a row with\n"
    "another number of fields or a file that is not CSV is an error naming the file and\n"
    "line; nothing is written then. Exit status: 0 done; 1 failed (an input file, the\n"
    "figure); 2 bad command line.\n"
    "\n"
    "Column names carry their unit (t_s, tip_deflection_m, docs/columns.md). The\n"
    "names of earlier versions (simulate's t, tip_deflection, hub_speed, ...;\n"
    "stability's re, im) are still accepted for a while, in old and new files.\n"
    "\n"
    "Example:\n"
    "  rotbeam simulate a.ini -o a.csv; rotbeam simulate b.ini -o b.csv\n"
    "  rotbeam plot a.csv b.csv --x t_s --y tip_deflection_m -o tip.png\n";

static int run(int argc, char **argv);

const cli_command cli_cmd_plot = {"plot", run, "overlay columns of several CSV files (runs) in one figure", usage};

#define MAX_FILES PLOT_OVERLAY_MAX_CURVES
#define MAX_Y 8

typedef struct plot_args {
    cmdline cmd;
    const char *y_text, *x, *output, *title, *xlabel, *ylabel;
    const char *file[MAX_FILES];
    int nfiles;
    char ybuf[512];
    const char *y[MAX_Y];
    int ny;
} plot_args;

/* Positional arguments are the files; the options are parsed as by every command. */
static int parse(plot_args *a, int argc, char **argv)
{
    const cmdline_option options[] = {
        {"--y", .value = &a->y_text},       {"--x", .value = &a->x},          {"-o", .value = &a->output},
        {"--output", .value = &a->output},  {"--title", .value = &a->title},  {"--xlabel", .value = &a->xlabel},
        {"--ylabel", .value = &a->ylabel},
    };
    a->cmd.command = &cli_cmd_plot;
    for (int i = 1; i < argc; i++) {
        if (a->cmd.options_done || argv[i][0] != '-' || strcmp(argv[i], "-") == 0) {
            if (strcmp(argv[i], "-") == 0) return cli_usage_error("plot", "the inputs must be files ('-' given)");
            if (a->nfiles == MAX_FILES) return cli_usage_error("plot", "at most %d files", MAX_FILES);
            a->file[a->nfiles++] = argv[i];
            continue;
        }
        if (strcmp(argv[i], "--") == 0) {
            a->cmd.options_done = 1;
            continue;
        }
        const int rc = cmdline_match(&cli_cmd_plot, argc, argv, &i, options, CMDLINE_COUNT(options));
        if (rc == CMDLINE_UNKNOWN) return cli_usage_error("plot", "unknown option '%s'", argv[i]);
        if (rc >= 0) return rc;
    }
    return -1;
}

static int validate(plot_args *a)
{
    if (a->nfiles == 0) return cli_usage_error("plot", "no input file: give one or more FILE.csv");
    if (!a->y_text) return cli_usage_error("plot", "the column to draw is missing: give --y COL[,COL...]");
    if (!a->output) return cli_usage_error("plot", "the figure is missing: give -o FIG.png or -o FIG.svg");
    if (plot_format_of(a->output) == PLOT_FORMAT_UNKNOWN)
        return cli_bad_value("plot", "-o", a->output, "expected a file name ending in .png or .svg");
    if (strlen(a->y_text) >= sizeof a->ybuf) return cli_bad_value("plot", "--y", a->y_text, "too long");
    strcpy(a->ybuf, a->y_text);
    for (char *s = a->ybuf, *comma;; s = comma + 1) {
        if ((comma = strchr(s, ','))) *comma = '\0';
        if (!*s) return cli_bad_value("plot", "--y", a->y_text, "expected column names separated by commas");
        if (a->ny == MAX_Y) return cli_bad_value("plot", "--y", a->y_text, "at most 8 columns");
        a->y[a->ny++] = s;
        if (!comma) break;
    }
    if (a->x && !*a->x) return cli_bad_value("plot", "--x", a->x, "expected a column name");
    if (a->nfiles * a->ny > PLOT_OVERLAY_MAX_CURVES)
        return cli_usage_error("plot", "%d files x %d columns = %d curves: at most %d", a->nfiles, a->ny,
                               a->nfiles * a->ny, PLOT_OVERLAY_MAX_CURVES);
    return -1;
}

/* "run" for "dir/run.csv"; the whole path when two files have the same name. */
static void curve_label(const plot_args *a, int f, int c, char *buf, size_t n)
{
    const char *base = strrchr(a->file[f], '/') ? strrchr(a->file[f], '/') + 1 : a->file[f];
    int same = 0;
    for (int g = 0; g < a->nfiles; g++) {
        const char *b = strrchr(a->file[g], '/') ? strrchr(a->file[g], '/') + 1 : a->file[g];
        same += g != f && strcmp(b, base) == 0;
    }
    const char *name = same ? a->file[f] : base, *dot = strrchr(name, '.');
    const int len = dot && dot != name && !same ? (int)(dot - name) : (int)strlen(name);
    if (a->ny > 1) snprintf(buf, n, "%.*s: %s", len, name, a->y[c]);
    else snprintf(buf, n, "%.*s", len, name);
}

static int draw(const plot_args *a, atomic_file *fig)
{
    plot_csv data[MAX_FILES] = {0};
    plot_curve curve[PLOT_OVERLAY_MAX_CURVES];
    char label[PLOT_OVERLAY_MAX_CURVES][160], why[1024], title[300];
    int rc = 0, nc = 0;
    const char *names[MAX_Y + 1];
    names[0] = a->x; /* NULL: the first column */
    for (int c = 0; c < a->ny; c++) names[c + 1] = a->y[c];
    for (int f = 0; f < a->nfiles && rc == 0; f++) {
        if (plot_csv_read(a->file[f], names, a->ny + 1, &data[f], why, sizeof why) != 0) {
            rc = cli_fail("%s", why);
            break;
        }
        for (int c = 0; c < a->ny; c++, nc++) {
            curve_label(a, f, c, label[nc], sizeof label[nc]);
            curve[nc] = (plot_curve){label[nc], NULL, NULL, data[f].rows};
            double *x = malloc((size_t)data[f].rows * 2 * sizeof *x);
            if (!x) {
                rc = cli_fail("out of memory");
                break;
            }
            for (int r = 0; r < data[f].rows; r++) {
                x[r] = data[f].v[(size_t)r * data[f].ncols];
                x[data[f].rows + r] = data[f].v[(size_t)r * data[f].ncols + c + 1];
            }
            curve[nc].x = x;
            curve[nc].y = x + data[f].rows;
        }
    }
    const char *xname = a->x ? a->x : data[0].first_name;
    if (rc == 0 && !a->title)
        snprintf(title, sizeof title, "%s against %s, %d file%s", a->y_text, xname, a->nfiles, a->nfiles > 1 ? "s" : "");
    if (rc == 0 && plot_overlay(fig, curve, nc, a->xlabel ? a->xlabel : xname, a->ylabel ? a->ylabel : a->y_text,
                                a->title ? a->title : title, why, sizeof why) != 0)
        rc = cli_fail("%s", why);
    for (int k = 0; k < nc; k++) free((void *)curve[k].x);
    for (int f = 0; f < a->nfiles; f++) plot_csv_free(&data[f]);
    return rc;
}

static int compute(const plot_args *a)
{
    outputs out;
    char why[512];
    int rc = CLI_EXIT_FAILURE;
    if (plot_check_driver(plot_format_of(a->output), why, sizeof why) != 0) return cli_fail("%s", why);
    outputs_init(&out, "plot");
    for (int f = 0; f < a->nfiles; f++) outputs_input(&out, "an input CSV file", a->file[f]);
    atomic_file *fig = outputs_open(&out, "-o", a->output, NULL, &rc);
    if (fig && draw(a, fig) == 0) rc = outputs_commit(&out);
    else if (fig) rc = CLI_EXIT_FAILURE;
    outputs_abort(&out);
    return rc;
}

static int run(int argc, char **argv)
{
    plot_args a;
    memset(&a, 0, sizeof a);
    int rc = parse(&a, argc, argv);
    if (rc < 0) rc = validate(&a);
    if (rc < 0) rc = compute(&a);
    return rc;
}
