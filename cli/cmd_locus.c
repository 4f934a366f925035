/*
 * rotbeam locus: closed-loop eigenvalues of the lowest modes against one model key
 * (rb_locus_compute), with the stability boundary located by bisection; table (CSV or .mat)
 * and a root-locus plot.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "atomic_file.h"
#include "cli.h"
#include "cmdline.h"
#include "job.h"
#include "model_args.h"
#include "outputs.h"
#include "plot_locus.h"
#include "table_out.h"
#include "vary_list.h"

static const char usage[] =
    "Usage: rotbeam locus [MODEL.ini] --vary KEY=LIST [options]\n"
    "\n"
    "Root locus of the closed loop (plant + the configured PPF/MEF, linearised about the\n"
    "steady spin as in 'rotbeam stability') as one model key varies: the eigenvalues of\n"
    "the K lowest-frequency non-rigid modes (Im >= 0), tracked from value to value by\n"
    "eigenvector continuity (MAC of the mode shapes), and every value where the loop\n"
    "turns unstable or stable again, located by bisection on the key (relative 1e-7)\n"
    "and printed with the branch that crosses and its frequency there. A digital\n"
    "controller (control.sample_time > 0) is analysed as a sampled-data loop: its\n"
    "eigenvalues z are shown as ln(z)/T, so crossing Re = 0 is crossing |z| = 1.\n"
    "\n"
    "Options (--opt VALUE and --opt=VALUE both work):\n"
    "  --vary KEY=LIST    the key (e.g. mef.g3, motion.speed, ppf.gain,\n"
    "                     control.sample_time) and its values, as for sweep:\n"
    "                     v1,v2,... and inclusive ranges start:step:stop, in\n"
    "                     strictly increasing order\n"
    "  --modes K          branches tracked (default 4, at most 64)\n"
    "  -o, --output FILE  the table: FILE.csv, FILE.mat or - (stdout; the default is no\n"
    "                     table); columns value (the key's value, in its unit),\n"
    "                     branch,re_per_s,im_per_s,frequency_rad_s,damping_ratio,\n"
    "                     unstable,mac (the branch's MAC with the value before; nan\n"
    "                     where matched by eigenvalue)\n"
    "  --plot FILE        the root locus (.png or .svg)\n"
    "  --set SECTION.KEY=VALUE\n"
    "                     override one model key after the file; repeatable\n"
    "  -h, --help         show this help\n"
    "\n"
    "A key that does not change the loop (the same eigenvalues at every value) is an\n"
    "error. Exit status: 0 done; 1 failed; 2 bad command line.\n"
    "\n"
    "Example:\n"
    "  rotbeam locus --set model.type=simplified --set motion.speed=0.3 \\\n"
    "      --set ppf.enabled=true --set mef.enabled=true --set mef.g1=90 \\\n"
    "      --set mef.g2=30 --vary mef.g3=0:2:30 --plot locus.png\n";

static int run(int argc, char **argv);

const cli_command cli_cmd_locus = {"locus", run, "root locus of the closed loop against one key, stability crossings",
                                   usage};

typedef struct locus_args {
    cmdline cmd;
    const char *vary_text, *modes_text, *output, *plot;
    char key[128];
    double *values;
    int n, modes;
    plot_format plot_format;
} locus_args;

static int validate(locus_args *a)
{
    char why[256], expected[400];
    int rc;
    if (!a->vary_text) return cli_usage_error("locus", "the key to vary is missing: give --vary KEY=LIST");
    const char *eq = strchr(a->vary_text, '=');
    if (!eq || eq == a->vary_text || (size_t)(eq - a->vary_text) >= sizeof a->key || !strchr(a->vary_text, '.') ||
        strchr(a->vary_text, '.') > eq)
        return cli_bad_value("locus", "--vary", a->vary_text, "expected SECTION.KEY=LIST, e.g. mef.g3=0:2:30");
    memcpy(a->key, a->vary_text, (size_t)(eq - a->vary_text));
    a->key[eq - a->vary_text] = '\0';
    const int prc = vary_list_parse(eq + 1, 100000, &a->values, &a->n, why, sizeof why);
    if (prc == -2) return cli_fail("out of memory");
    if (prc != 0) {
        snprintf(expected, sizeof expected, "%s (v1,v2,... and ranges start:step:stop, as for sweep)", why);
        return cli_bad_value("locus", "--vary", a->vary_text, expected);
    }
    for (int j = 1; j < a->n; j++)
        if (!(a->values[j] > a->values[j - 1]))
            return cli_bad_value("locus", "--vary", a->vary_text, "the values must increase strictly");
    if (a->n < 2) return cli_bad_value("locus", "--vary", a->vary_text, "a locus needs at least 2 values");
    a->modes = 4;
    if (a->modes_text && args_parse_int(a->modes_text, 1, 64, &a->modes) != 0)
        return cli_bad_value("locus", "--modes", a->modes_text, "expected an integer from 1 to 64");
    if ((rc = cmdline_check_sets(&a->cmd, "mef.g1=90")) >= 0) return rc;
    if (a->output && !*a->output) return cli_bad_value("locus", "-o", a->output, "expected a file name, or - for stdout");
    if (a->plot && (a->plot_format = plot_format_of(a->plot)) == PLOT_FORMAT_UNKNOWN)
        return cli_bad_value("locus", "--plot", a->plot, "expected a file name ending in .png or .svg");
    return -1;
}

/* rb_locus_setup_fn: the model with "KEY=value" applied after the --set list */
static rb_status setup(void *user, double value, rb_params *p, rb_sim_options *o, rb_error *err)
{
    const locus_args *a = user;
    char assignment[200];
    snprintf(assignment, sizeof assignment, "%s=%.17g", a->key, value);
    return job_params_with(&a->cmd, assignment, p, o, err);
}

static int write_table(const locus_args *a, const rb_locus *l, atomic_file *file)
{
    const int n = rb_locus_point_count(l), K = rb_locus_mode_count(l);
    const size_t rows = (size_t)n * K;
    double *col[8];
    int ok = 1;
    for (int c = 0; c < 8; c++) ok &= (col[c] = malloc(rows * sizeof **col)) != NULL;
    for (size_t r = 0; ok && r < rows; r++) {
        double v, re, im;
        rb_verdict vd;
        rb_locus_get(l, (int)(r / K), (int)(r % K), &v, &re, &im, &vd);
        const double f = hypot(re, im);
        col[0][r] = v;
        col[1][r] = (double)(r % K + 1);
        col[2][r] = re;
        col[3][r] = im;
        col[4][r] = f;
        col[5][r] = f > 0 ? -re / f : NAN;
        col[6][r] = vd == RB_UNSTABLE;
        col[7][r] = rb_locus_mac(l, (int)(r / K), (int)(r % K));
    }
    const table_column cols[8] = {{"value", .num = col[0]}, {"branch", .num = col[1]},
                                  {"re_per_s", .num = col[2]}, {"im_per_s", .num = col[3]},
                                  {"frequency_rad_s", .num = col[4]}, {"damping_ratio", .num = col[5]},
                                  {"unstable", .num = col[6]}, {"mac", .num = col[7]}};
    char why[512];
    int rc = 0;
    if (!ok) rc = cli_fail("out of memory");
    else if (table_write(file, cols, 8, rows, why, sizeof why) != 0)
        rc = cli_fail("%s", why);
    for (int c = 0; c < 8; c++) free(col[c]);
    (void)a;
    return rc;
}

/* "mef.g3: stability boundary at 24.7 (unstable above; ...): branch 2 crosses Re = 0 at 4.1 rad/s" */
static void print_crossing(FILE *msg, const locus_args *a, const rb_locus *l, int i)
{
    double x, re, im, T = NAN;
    int above, branch;
    rb_locus_crossing(l, i, &x, &above);
    rb_locus_crossing_mode(l, i, &branch, &re, &im);
    rb_params p;
    rb_sim_options o;
    rb_error err = {RB_OK, ""};
    if (setup((void *)a, x, &p, &o, &err) == RB_OK && o.control.sample_time > 0 &&
        (o.control.ppf_enabled || o.control.mef_enabled))
        T = o.control.sample_time;
    fprintf(msg, "%s: stability boundary at %.9g (unstable %s; bisection to 1e-7 relative)", a->key, x,
            above ? "above" : "below");
    if (branch >= 0 && !isnan(T))
        fprintf(msg, ": branch %d crosses the unit circle |z| = 1 at angle %.6g rad (%.6g rad/s)\n", branch + 1,
                im * T, im);
    else if (branch >= 0)
        fprintf(msg, ": branch %d crosses the imaginary axis at %.6g rad/s%s\n", branch + 1, im,
                im == 0 ? " (a real eigenvalue)" : "");
    else
        fprintf(msg, ": no tracked branch crosses continuously; just past it the rightmost eigenvalue is "
                     "%.6g%+.6gi 1/s (from infinity when it is large: a singular closed-loop mass matrix)\n",
                re, im);
}

/* The locus, written to the table and the plot (either may be NULL), the crossings reported.
   0, or an exit status (reported). */
static int compute_and_write(locus_args *a, atomic_file *file, atomic_file *plot, FILE *msg)
{
    rb_error err = {RB_OK, ""};
    rb_locus *l = NULL;
    char why[512], title[200];
    int rc = CLI_EXIT_FAILURE;
    rb_status st = rb_locus_compute(setup, a, a->values, a->n, a->modes, &l, &err);
    if (st != RB_OK) return cli_fail_lib(st, &err);
    if (file && write_table(a, l, file) != 0) goto done;
    snprintf(title, sizeof title, "Root locus: %s from %g to %g, %d branches", a->key, a->values[0],
             a->values[a->n - 1], a->modes);
    if (plot && plot_locus(plot, l, title, why, sizeof why) != 0) {
        cli_fail("%s", why);
        goto done;
    }
    if (rb_locus_crossing_count(l) == 0)
        fprintf(msg, "%s: no change of stability between %g and %g\n", a->key, a->values[0], a->values[a->n - 1]);
    for (int i = 0; i < rb_locus_crossing_count(l); i++)
        print_crossing(msg, a, l, i);
    rc = 0;
done:
    rb_locus_destroy(l);
    return rc;
}

/* The model at the first value (its tables are inputs), the outputs (checked before the work),
   the work, the commit. */
static int execute(locus_args *a)
{
    atomic_file *file = NULL, *plot = NULL;
    char why[512], first[200];
    int rc;
    job j;
    if (a->plot && plot_check_driver(a->plot_format, why, sizeof why) != 0) return cli_fail("%s", why);
    const int to_stdout = a->output && strcmp(a->output, "-") == 0;
    snprintf(first, sizeof first, "%s=%.17g", a->key, a->values[0]);
    if ((rc = job_start(&j, "locus", &a->cmd, 0)) < 0 && (rc = job_inputs_at(&j, &a->cmd, first)) < 0 &&
        (!a->output || (file = job_open(&j, "-o", a->output, NULL, &rc))) &&
        (!a->plot || (plot = job_open(&j, "--plot", a->plot, NULL, &rc))) &&
        (rc = compute_and_write(a, file, plot, to_stdout ? stderr : stdout)) == 0)
        rc = job_commit(&j);
    return job_end(&j, rc);
}

static int parse(int argc, char **argv, locus_args *a)
{
    const cmdline_option options[] = {
        {"--vary", .value = &a->vary_text}, {"--modes", .value = &a->modes_text}, {"-o", .value = &a->output},
        {"--output", .value = &a->output},  {"--plot", .value = &a->plot},
    };
    return cmdline_parse(&a->cmd, &cli_cmd_locus, argc, argv, options, CMDLINE_COUNT(options));
}

static void release(locus_args *a)
{
    free(a->values);
    cmdline_free(&a->cmd);
}

CMDLINE_RUN_STEPS(locus_args, cmdline_no_init, parse, validate, execute, release)
