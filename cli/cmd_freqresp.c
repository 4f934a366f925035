/*
 * rotbeam freqresp: the frequency response of the linearised plant, open loop or closed by the
 * configured ideal PPF/MEF (rb_freqresp), as a table (CSV or .mat) and a Bode plot.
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
#include "plot_bode.h"
#include "plot_common.h"
#include "table_out.h"

#define MAX_FREQS 1000000

static const char usage[] =
    "Usage: rotbeam freqresp [MODEL.ini] --freqs LIST|A:B:N [options]\n"
    "\n"
    "The frequency response G(jw) of the beam on its free hub, linearised about the\n"
    "steady spin at motion.speed (as 'rotbeam linearize'), from the chosen inputs to\n"
    "the chosen outputs: the open-loop plant, or the loop closed by the configured\n"
    "ideal PPF and/or MEF controllers (--loop closed). One complex band solve per\n"
    "frequency, O(n) in the number of elements. With a digital controller\n"
    "(control.sample_time = T > 0) --loop closed gives the discrete loop's response\n"
    "G(e^{jwT}) from inputs held over each period to the outputs sampled just before\n"
    "each sampling instant, up to the Nyquist frequency pi/T (docs/control-design.md).\n"
    "\n"
    "Inputs:  hub_torque [N m], piezo_moment [N m] (at the patch end, on top of what\n"
    "         the controllers apply)\n"
    "Outputs: tip_deflection [m], piezo_sensor theta(l_p) [rad], root_torque\n"
    "         S0 R - M0 [N m], hub_angle [rad]\n"
    "\n"
    "Options (--opt VALUE and --opt=VALUE both work):\n"
    "  --freqs LIST|A:B:N the frequencies [rad/s]: a comma-separated list (>= 0,\n"
    "                     strictly increasing), or N >= 2 points from A to B\n"
    "                     (0 <= A < B), evenly spaced, or log-spaced with --log\n"
    "                     (then A > 0)\n"
    "  --log              log-spaced A:B:N, and a logarithmic frequency axis\n"
    "  --from LIST        inputs, comma-separated (default: both)\n"
    "  --to LIST          outputs, comma-separated (default: all four)\n"
    "  --loop open|closed open loop (default) or closed by the configured PPF/MEF\n"
    "  -o, --output FILE  the table: FILE.csv, FILE.mat (MATLAB/Octave, one variable\n"
    "                     per column) or - for stdout (the default)\n"
    "  --plot FILE        a Bode plot (.png or .svg): magnitude [dB] and phase\n"
    "                     [deg], one curve per path\n"
    "  --set SECTION.KEY=VALUE\n"
    "                     override one model key after the file; repeatable\n"
    "  -h, --help         show this help\n"
    "\n"
    "Table columns: frequency_rad_s,input,output,magnitude,magnitude_db,phase_deg;\n"
    "one row per frequency and path (frequency first), phase unwrapped along each\n"
    "path, in [-180, 180) at the first frequency. At 0 rad/s the exact DC limit is\n"
    "given: the free hub makes torque -> hub_angle a double integrator (magnitude\n"
    "inf, phase -180); where that limit is not determined the value is nan and a\n"
    "note says so; the full model at speed has no DC limit here (refused). A\n"
    "frequency exactly on an undamped resonance gives magnitude inf, phase nan.\n"
    "\n"
    "Exit status: 0 done; 1 failed (model, computation, output); 2 bad command line.\n"
    "\n"
    "Examples:\n"
    "  rotbeam freqresp --freqs 0.1:1000:400 --log --to tip_deflection,hub_angle \\\n"
    "      -o bode.csv --plot bode.png\n"
    "  rotbeam freqresp --set ppf.enabled=true --loop closed --freqs 1:10:200 \\\n"
    "      --from piezo_moment --to piezo_sensor -o ppf.mat\n";

static int run(int argc, char **argv);

const cli_command cli_cmd_freqresp = {"freqresp", run, "frequency response (Bode) of the open or closed loop, CSV/MAT and plot",
                                      usage};

typedef struct freqresp_args {
    cmdline cmd;
    const char *freqs_text, *from_text, *to_text, *loop_text, *output, *plot;
    int log;
    /* validated */
    double *w;
    int nw;
    int from[2], nfrom, to[4], nto;
    rb_loop loop;
    plot_format plot_format;
} freqresp_args;

/* "A:B:N" (text, c1 and c2 at its colons): N points from A to B, evenly or log-spaced; 0, or -1 with the reason */
static int parse_range(const char *text, const char *c1, const char *c2, int logspace, double **out, int *n,
                       char *why, size_t whysz)
{
    char a[64], b[64];
    int count;
    double A, B;
    if (strchr(c2 + 1, ':') || (size_t)(c1 - text) >= sizeof a || (size_t)(c2 - c1 - 1) >= sizeof b) {
        snprintf(why, whysz, "expected A:B:N");
        return -1;
    }
    memcpy(a, text, (size_t)(c1 - text));
    a[c1 - text] = '\0';
    memcpy(b, c1 + 1, (size_t)(c2 - c1 - 1));
    b[c2 - c1 - 1] = '\0';
    if (args_parse_double(a, &A) != 0 || args_parse_double(b, &B) != 0 ||
        args_parse_int(c2 + 1, 2, MAX_FREQS, &count) != 0) {
        snprintf(why, whysz, "expected A:B:N with numbers A < B and an integer N from 2 to %d", MAX_FREQS);
        return -1;
    }
    if (!(A >= 0) || !(B > A) || (logspace && !(A > 0))) {
        snprintf(why, whysz, "A:B:N needs %s < B", logspace ? "0 < A (with --log)" : "0 <= A");
        return -1;
    }
    double *w = malloc((size_t)count * sizeof *w);
    if (!w) {
        snprintf(why, whysz, "out of memory");
        return -1;
    }
    for (int k = 0; k < count; k++) {
        const double t = (double)k / (count - 1);
        w[k] = logspace ? A * pow(B / A, t) : A + (B - A) * t;
    }
    w[count - 1] = B;
    *out = w;
    *n = count;
    return 0;
}

/* The item p[0..len-1] of a comma-separated list into buf[size] as a string; 0, or -1 when it is
   empty or too long. */
static int take_item(const char *p, size_t len, char *buf, size_t size)
{
    if (len == 0 || len >= size) return -1;
    memcpy(buf, p, len);
    buf[len] = '\0';
    return 0;
}

/* The list item p[0..len-1] as the frequency after the m in w; 0, or -1 with the reason */
static int list_item(const char *p, size_t len, const double *w, int m, double *x, char *why, size_t whysz)
{
    char item[64];
    if (take_item(p, len, item, sizeof item) != 0) {
        snprintf(why, whysz, "an empty or overlong item in the list");
        return -1;
    }
    if (args_parse_double(item, x) != 0 || *x < 0) {
        snprintf(why, whysz, "'%s' is not a frequency >= 0", item);
        return -1;
    }
    if (m > 0 && !(*x > w[m - 1])) {
        snprintf(why, whysz, "the list must increase strictly (%s after %g)", item, w[m - 1]);
        return -1;
    }
    return 0;
}

/* "w1,w2,...": strictly increasing frequencies >= 0; 0, or -1 with the reason */
static int parse_list(const char *text, double **out, int *n, char *why, size_t whysz)
{
    int cap = 16, m = 0;
    double *w = malloc((size_t)cap * sizeof *w);
    const char *p = text;
    while (w) {
        const char *e = strchr(p, ',');
        double x;
        if (list_item(p, e ? (size_t)(e - p) : strlen(p), w, m, &x, why, whysz) != 0)
            break;
        if (m == cap) {
            double *g = m < MAX_FREQS ? realloc(w, (size_t)(cap *= 2) * sizeof *w) : NULL;
            if (!g) {
                snprintf(why, whysz, "too many frequencies");
                break;
            }
            w = g;
        }
        w[m++] = x;
        if (!e) {
            *out = w;
            *n = m;
            return 0;
        }
        p = e + 1;
    }
    if (!w) snprintf(why, whysz, "out of memory");
    free(w);
    return -1;
}

/* "A:B:N" (linear or log) or a list; 0, or -1 with the reason */
static int parse_freqs(const char *text, int logspace, double **out, int *n, char *why, size_t whysz)
{
    *out = NULL;
    *n = 0;
    const char *c1 = strchr(text, ':');
    if (!c1) return parse_list(text, out, n, why, whysz);
    const char *c2 = strchr(c1 + 1, ':');
    if (!c2) {
        snprintf(why, whysz, "expected A:B:N");
        return -1;
    }
    return parse_range(text, c1, c2, logspace, out, n, why, whysz);
}

/* a comma-separated list of names into indices (each once); 0, or -1 with the bad name in why */
static int parse_names(const char *text, int (*index)(const char *), int max, int *idx, int *n, char *why,
                       size_t whysz)
{
    *n = 0;
    const char *p = text;
    for (;;) {
        const char *e = strchr(p, ',');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        char name[64];
        if (take_item(p, len, name, sizeof name) != 0) {
            snprintf(why, whysz, "an empty or overlong name");
            return -1;
        }
        const int k = index(name);
        if (k < 0) {
            snprintf(why, whysz, "unknown name '%s'", name);
            return -1;
        }
        for (int j = 0; j < *n; j++)
            if (idx[j] == k) {
                snprintf(why, whysz, "'%s' is given twice", name);
                return -1;
            }
        if (*n == max) return -1;
        idx[(*n)++] = k;
        if (!e) return 0;
        p = e + 1;
    }
}

static int parse(int argc, char **argv, freqresp_args *a)
{
    const cmdline_option options[] = {
        {"--freqs", .value = &a->freqs_text}, {"--from", .value = &a->from_text}, {"--to", .value = &a->to_text},
        {"--loop", .value = &a->loop_text},   {"-o", .value = &a->output},        {"--output", .value = &a->output},
        {"--plot", .value = &a->plot},        {"--log", .flag = &a->log},
    };
    return cmdline_parse(&a->cmd, &cli_cmd_freqresp, argc, argv, options, CMDLINE_COUNT(options));
}

static int validate(freqresp_args *a)
{
    static const char *const loops[] = {"open", "closed"};
    char why[256], expected[400];
    int rc, k;

    if (!a->freqs_text) return cli_usage_error("freqresp", "the frequencies are missing: give --freqs LIST|A:B:N");
    if (parse_freqs(a->freqs_text, a->log, &a->w, &a->nw, why, sizeof why) != 0) {
        snprintf(expected, sizeof expected, "%s (frequencies [rad/s] as w1,w2,... or A:B:N)", why);
        return cli_bad_value("freqresp", "--freqs", a->freqs_text, expected);
    }
    if (parse_names(a->from_text ? a->from_text : "hub_torque,piezo_moment", rb_freqresp_input_index, 2, a->from,
                    &a->nfrom, why, sizeof why) != 0) {
        snprintf(expected, sizeof expected, "%s (inputs: hub_torque, piezo_moment)", why);
        return cli_bad_value("freqresp", "--from", a->from_text, expected);
    }
    if (parse_names(a->to_text ? a->to_text : "tip_deflection,piezo_sensor,root_torque,hub_angle",
                    rb_freqresp_output_index, 4, a->to, &a->nto, why, sizeof why) != 0) {
        snprintf(expected, sizeof expected, "%s (outputs: tip_deflection, piezo_sensor, root_torque, hub_angle)",
                 why);
        return cli_bad_value("freqresp", "--to", a->to_text, expected);
    }
    a->loop = RB_LOOP_OPEN;
    if (a->loop_text) {
        if ((k = args_parse_choice(a->loop_text, loops, 2)) < 0)
            return cli_bad_value("freqresp", "--loop", a->loop_text, "expected open or closed");
        a->loop = k == 0 ? RB_LOOP_OPEN : RB_LOOP_CLOSED;
    }
    if ((rc = cmdline_check_sets(&a->cmd, "motion.speed=0.3")) >= 0) return rc;
    if (a->output && !*a->output) return cli_bad_value("freqresp", "-o", a->output, "expected a file name, or - for stdout");
    if (a->plot && (a->plot_format = plot_format_of(a->plot)) == PLOT_FORMAT_UNKNOWN)
        return cli_bad_value("freqresp", "--plot", a->plot, "expected a file name ending in .png or .svg");
    if (a->plot && a->output && strcmp(a->plot, a->output) == 0)
        return cli_usage_error("freqresp", "-o and --plot name the same file '%s'", a->plot);
    return -1;
}

/* the table of the chosen paths, frequency first */
typedef struct fr_table {
    size_t rows;
    double *w, *mag, *db, *ph;
    const char **in, **out;
} fr_table;

static void table_free(fr_table *t)
{
    free(t->w);
    free(t->mag);
    free(t->db);
    free(t->ph);
    free(t->in);
    free(t->out);
}

static int build_table(const freqresp_args *a, const double *mag, const double *ph, fr_table *t)
{
    const size_t rows = (size_t)a->nw * a->nfrom * a->nto;
    t->rows = rows;
    t->w = malloc(rows * sizeof *t->w);
    t->mag = malloc(rows * sizeof *t->mag);
    t->db = malloc(rows * sizeof *t->db);
    t->ph = malloc(rows * sizeof *t->ph);
    t->in = malloc(rows * sizeof *t->in);
    t->out = malloc(rows * sizeof *t->out);
    if (!t->w || !t->mag || !t->db || !t->ph || !t->in || !t->out) return -1;
    size_t r = 0;
    for (int k = 0; k < a->nw; k++)
        for (int i = 0; i < a->nfrom; i++)
            for (int o = 0; o < a->nto; o++, r++) {
                const size_t at = ((size_t)k * 4 + a->to[o]) * 2 + a->from[i];
                t->w[r] = a->w[k];
                t->mag[r] = mag[at];
                t->db[r] = 20.0 * log10(mag[at]);
                t->ph[r] = ph[at];
                t->in[r] = rb_freqresp_input_name(a->from[i]);
                t->out[r] = rb_freqresp_output_name(a->to[o]);
            }
    return 0;
}

/* The Bode plot of the response into plot. 0, or an exit status (reported). */
static int draw(const freqresp_args *a, const model_args *m, const double *mag, const double *ph, atomic_file *plot)
{
    char title[200], why[512];
    snprintf(title, sizeof title, "Frequency response, %s loop: %s model, %d elements, hub speed %g rad/s",
             rb_loop_name(a->loop), model_args_type_name(m->options.model), m->params.elements, m->options.speed);
    if (plot_bode(plot, a->w, a->nw, mag, ph, a->from, a->nfrom, a->to, a->nto, a->log, title, why, sizeof why) != 0)
        return cli_fail("%s", why);
    return 0;
}

/* The response at every frequency, written to the table (and the plot). 0, or an exit status
   (reported); *undetermined: the values at 0 rad/s the DC limit leaves open. */
static int compute_and_write(const freqresp_args *a, const model_args *m, atomic_file *file, atomic_file *plot,
                             int *undetermined)
{
    rb_freqresp *f = NULL;
    rb_error err = {RB_OK, ""};
    fr_table t = {0};
    char why[512];
    int rc = CLI_EXIT_FAILURE;
    rb_status st;
    const size_t nv = (size_t)a->nw * 8;
    double *mag = malloc(nv * sizeof *mag), *ph = malloc(nv * sizeof *ph);

    if (!mag || !ph)
        cli_fail("out of memory (%d frequencies)", a->nw);
    else if ((st = rb_freqresp_create(&m->params, &m->analysis, a->loop, &f, &err)) != RB_OK ||
             (st = rb_freqresp_eval(f, a->nw, a->w, NULL, NULL, mag, ph, undetermined, &err)) != RB_OK)
        cli_fail_lib(st, &err);
    else if (build_table(a, mag, ph, &t) != 0)
        cli_fail("out of memory");
    else {
        const table_column cols[6] = {{"frequency_rad_s", .num = t.w}, {"input", .text = t.in},
                                      {"output", .text = t.out},       {"magnitude", .num = t.mag},
                                      {"magnitude_db", .num = t.db},   {"phase_deg", .num = t.ph}};
        if (table_write(file, cols, 6, t.rows, why, sizeof why) != 0)
            cli_fail("%s", why);
        else
            rc = plot ? draw(a, m, mag, ph, plot) : 0;
    }
    table_free(&t);
    free(mag);
    free(ph);
    rb_freqresp_destroy(f);
    return rc;
}

/* The model, the outputs (checked before the work), the work, the commit. */
static int execute(freqresp_args *a)
{
    atomic_file *file = NULL, *plot = NULL;
    char why[512];
    int rc, undetermined = 0;
    job j;

    if (a->plot && plot_check_driver(a->plot_format, why, sizeof why) != 0) return cli_fail("%s", why);
    if ((rc = job_start(&j, "freqresp", &a->cmd, 1)) < 0 &&
        (file = job_open(&j, "-o", a->output ? a->output : "-", NULL, &rc)) &&
        (!a->plot || (plot = job_open(&j, "--plot", a->plot, NULL, &rc))) &&
        (rc = compute_and_write(a, &j.m, file, plot, &undetermined)) == 0 && (rc = job_commit(&j)) == 0 &&
        undetermined > 0)
        fprintf(stderr,
                "rotbeam: note: %d value(s) at 0 rad/s are not determined by the DC limit of the free hub "
                "(written as nan)\n",
                undetermined);
    return job_end(&j, rc);
}

static void release(freqresp_args *a)
{
    free(a->w);
    cmdline_free(&a->cmd);
}

CMDLINE_RUN_STEPS(freqresp_args, cmdline_no_init, parse, validate, execute, release)
