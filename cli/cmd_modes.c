/*
 * rotbeam modes: natural frequencies against hub speed (a Campbell sweep) as CSV, optionally
 * with a Campbell diagram.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "atomic_file.h"
#include "outputs.h"
#include "cli.h"
#include "cmdline.h"
#include "job.h"
#include "csv.h"
#include "model_args.h"
#include "modes_damping.h"
#include "modes_output.h"
#include "plot_campbell.h"
#include "plot_shapes.h"
#include "table_out.h"
#include "progress.h"

#define DEFAULT_SPEEDS "0,0.3,1,3,4.5"
#define DEFAULT_COUNT 5
#define MAX_COUNT 1000
#define MAX_HARMONICS 16

static const char usage[] =
    "Usage: rotbeam modes [MODEL.ini] [options]\n"
    "\n"
    "Natural frequencies of the beam against the hub speed (a Campbell sweep), as CSV on\n"
    "stdout or in a file. MODEL.ini is read on top of the built-in Table 1 system (see\n"
    "'rotbeam keys'); options may come before or after it.\n"
    "\n"
    "Options (--opt VALUE and --opt=VALUE both work):\n"
    "  --speeds LIST       hub speeds [rad/s], each >= 0: a comma list (0,1,4.5), a range\n"
    "                      start:step:stop with the stop included (0:0.1:5; the step\n"
    "                      may be negative: 5:-1:0, as in sweep), or a mix\n"
    "                      (0,1:1:5); at most 100000 speeds. Default: " DEFAULT_SPEEDS "\n"
    "  --count K           modes per speed, 1..1000 (default 5)\n"
    "  --hub H             clamped: the hub turns at the given speed (default)\n"
    "                      free: the hub angle is free (hub inertia), linearised about the spin\n"
    "  --plane P           inplane: bending in the plane of rotation (default)\n"
    "                      flapwise: out-of-plane bending (no spin softening)\n"
    "  --model M           simplified: transverse field only\n"
    "                      full: axial and transverse fields with Coriolis coupling\n"
    "                      linear: no centrifugal stiffening\n"
    "                      Default: model.type (full)\n"
    "  --set SECTION.KEY=VALUE\n"
    "                      override one model key after the file; repeatable, applied in order\n"
    "  -o, --output FILE   write the CSV to FILE instead of stdout ('-': stdout); the file\n"
    "                      appears only when complete (FILE.mat: MATLAB/Octave)\n"
    "  --damping           closed-loop damping of the --count lowest modes against speed\n"
    "                      (as 'stability'; see docs/control-design.md)\n"
    "  --plot FILE         also draw the Campbell diagram; FILE must end in .png or .svg\n"
    "  --units U           rad/s (default), hz or rpm: for --speeds, --poly-speed, --freq-range,\n"
    "                      both plot axes and the CSV columns (speed_U, frequency_U)\n"
    "  --harmonics LIST    the lines omega = n Omega drawn and crossed (n 1..1000, default 1,2)\n"
    "  --crossings FILE    CSV of every crossing of a branch with such a line (speed,\n"
    "                      frequency, mode, branch, n, ambiguous), refined by solving the modes\n"
    "                      at trial speeds (a branch meets a line once at most)\n"
    "  --freq-range A:B    frequency window of the plot [U], 0 <= A < B\n"
    "  --log               logarithmic frequency axis of the plot (needs A > 0)\n"
    "  --shapes FILE       CSV of the mode shapes: deflection (tip = 1) and slope [1/m] per\n"
    "                      speed, mode and node (and station of a beam.properties table)\n"
    "  --plot-shapes FILE  draw the shapes, one panel per branch (.png or .svg)\n"
    "  --polynomials FILE  the ElastoDyn BLADE MODE SHAPES section (BldFl1Sh, BldFl2Sh,\n"
    "                      BldEdgSh) with fit residuals: clamped, simplified, flapwise modes\n"
    "                      1-2 and in-plane mode 1 at --poly-speed (default: highest speed)\n"
    "  --poly-speed W      that speed [U]\n"
    "  -h, --help          show this help\n"
    "\n"
    "CSV columns (one header line, then one row per speed and mode):\n"
    "  speed_rad_s      hub speed Omega [rad/s]\n"
    "  mode             rank of the mode by frequency at this speed, from 1\n"
    "  frequency_rad_s  natural frequency omega [rad/s]; frequency_hz = omega / (2 pi)\n"
    "  lambda           Omega*T, with the time scale T = sqrt(rho A L^4 / (E I))\n"
    "  omega_bar        omega*T\n"
    "  branch           branch number, followed from speed to speed by the MAC\n"
    "  field            transverse or axial (where most of the kinetic energy is)\n"
    "  axial_fraction   share of the kinetic energy in the axial field\n"
    "  mac              MAC with the matched mode at the previous speed (1 at the first)\n"
    "  ambiguous        1 when the branch match is not clear-cut, else 0\n"
    "\n"
    "Exit status: 0 done, 1 failed (model, solver, output file), 2 bad command line.\n"
    "\n"
    "Examples:\n"
    "  rotbeam modes --speeds 0:0.1:5 --plot campbell.png -o campbell.csv\n"
    "  rotbeam modes beam.ini --hub free --set mesh.elements=40 --count 3\n"
    "  rotbeam modes blade.ini --units rpm --speeds 0:0.5:12 --harmonics 1,2,3 --crossings x.csv\n";

static int run(int argc, char **argv);

const cli_command cli_cmd_modes = {
    "modes", run, "natural frequencies against hub speed (Campbell sweep), CSV and plot", usage};

static const char *const hub_names[] = {"clamped", "free"};
static const char *const plane_names[] = {"inplane", "flapwise"};
static const char *const model_names[] = {"simplified", "full", "linear"};

typedef struct modes_args {
    cmdline cmd; /* the model file and the --set list */
    const char *speeds_text;
    const char *count_text;
    const char *hub_text, *plane_text, *model_text;
    const char *output; /* NULL or "-": stdout */
    const char *plot;
    const char *units_text, *harmonics_text, *crossings, *freq_range_text, *shapes, *plot_shapes;
    const char *polynomials, *poly_speed_text;
    int log_frequency;
    /* validated */
    rb_modal_options options;
    double *speeds;      /* rad/s */
    double *speeds_user; /* as given, in the unit */
    int nspeeds;
    plot_format plot_format;
    modes_units units;
    int units_given;
    int harmonics[MAX_HARMONICS], nharmonics;
    double fmin, fmax, poly_speed; /* fmin/fmax in the unit, poly_speed in rad/s */
    int damping;
} modes_args;


/* Splits the command line into modes_args. Returns -1 to go on, else an exit status. */
static int parse(int argc, char **argv, modes_args *a)
{
    const cmdline_option options[] = {
        {"--speeds", .value = &a->speeds_text}, {"--count", .value = &a->count_text},
        {"--hub", .value = &a->hub_text},       {"--plane", .value = &a->plane_text},
        {"--model", .value = &a->model_text},   {"-o", .value = &a->output},
        {"--output", .value = &a->output},      {"--plot", .value = &a->plot},
        {"--damping", .flag = &a->damping},
        {"--units", .value = &a->units_text},   {"--harmonics", .value = &a->harmonics_text},
        {"--crossings", .value = &a->crossings}, {"--freq-range", .value = &a->freq_range_text},
        {"--log", .flag = &a->log_frequency},   {"--shapes", .value = &a->shapes},
        {"--plot-shapes", .value = &a->plot_shapes}, {"--polynomials", .value = &a->polynomials},
        {"--poly-speed", .value = &a->poly_speed_text},
    };
    return cmdline_parse(&a->cmd, &cli_cmd_modes, argc, argv, options, CMDLINE_COUNT(options));
}

/* "1,2,3" into a->harmonics. Returns -1 to go on, else an exit status. */
static int parse_harmonics(modes_args *a)
{
    static const char expected[] = "expected up to 16 integers from 1 to 1000, separated by commas";
    const char *t = a->harmonics_text;
    a->nharmonics = 0;
    if (!t) {
        a->harmonics[0] = 1;
        a->harmonics[1] = 2;
        a->nharmonics = 2;
        return -1;
    }
    for (;;) {
        char item[32];
        size_t n = strcspn(t, ",");
        int h;
        if (n == 0 || n >= sizeof item || a->nharmonics == MAX_HARMONICS)
            return cli_bad_value("modes", "--harmonics", a->harmonics_text, expected);
        memcpy(item, t, n);
        item[n] = 0;
        if (args_parse_int(item, 1, 1000, &h) != 0)
            return cli_bad_value("modes", "--harmonics", a->harmonics_text, expected);
        a->harmonics[a->nharmonics++] = h;
        t += n;
        if (!*t)
            return -1;
        t++; /* the comma: another item must follow */
    }
}

/* "A:B" into a->fmin, a->fmax. */
static int parse_freq_range(modes_args *a)
{
    const char *t = a->freq_range_text, *colon = t ? strchr(t, ':') : NULL;
    char lo[64];
    a->fmin = a->fmax = NAN;
    if (!t)
        return -1;
    if (!colon || (size_t)(colon - t) >= sizeof lo)
        return cli_bad_value("modes", "--freq-range", t, "expected A:B with 0 <= A < B");
    memcpy(lo, t, (size_t)(colon - t));
    lo[colon - t] = 0;
    if (args_parse_double(lo, &a->fmin) != 0 || args_parse_double(colon + 1, &a->fmax) != 0 ||
        !(a->fmin >= 0 && a->fmin < a->fmax) || !isfinite(a->fmax))
        return cli_bad_value("modes", "--freq-range", t, "expected A:B with 0 <= A < B");
    if (a->log_frequency && !(a->fmin > 0))
        return cli_bad_value("modes", "--freq-range", t, "a logarithmic axis (--log) needs A > 0");
    return -1;
}

/* Units, harmonics, plot window and the polynomial speed. */
static int validate_design(modes_args *a)
{
    int rc;
    if ((rc = parse_harmonics(a)) >= 0 || (rc = parse_freq_range(a)) >= 0)
        return rc;
    if ((a->freq_range_text || a->log_frequency) && !a->plot)
        return cli_usage_error("modes", "%s draws on the Campbell plot: give --plot FILE too",
                               a->freq_range_text ? "--freq-range" : "--log");
    if (a->poly_speed_text && !a->polynomials)
        return cli_usage_error("modes", "--poly-speed is the speed of --polynomials: give --polynomials FILE too");
    double w = -INFINITY;
    for (int i = 0; i < a->nspeeds; i++)
        w = fmax(w, a->speeds_user[i]);
    if (a->poly_speed_text && (args_parse_double(a->poly_speed_text, &w) != 0 || !(w >= 0) || !isfinite(w)))
        return cli_bad_value("modes", "--poly-speed", a->poly_speed_text, "expected a speed >= 0");
    a->poly_speed = w / a->units.per_rad_s;
    return -1;
}

/* The output files must be different names (the same file by another name is atomic_file's). */
static int check_distinct(const modes_args *a)
{
    const char *name[6] = {"-o", "--plot", "--shapes", "--plot-shapes", "--crossings", "--polynomials"};
    const char *path[6] = {a->output && strcmp(a->output, "-") ? a->output : NULL, a->plot, a->shapes,
                           a->plot_shapes, a->crossings, a->polynomials};
    for (int i = 0; i < 6; i++) {
        if (path[i] && !*path[i])
            return cli_bad_value("modes", name[i], path[i], "expected a file name");
        for (int j = 0; j < i; j++)
            if (path[i] && path[j] && strcmp(path[i], path[j]) == 0)
                return cli_usage_error("modes", "%s and %s name the same file '%s'", name[j], name[i], path[i]);
    }
    return -1;
}

/* Checks every option value. Returns -1 to go on, else an exit status. */
static int validate(modes_args *a)
{
    char why[256];
    int k, rc;

    rb_modal_options_default(&a->options);
    a->options.count = DEFAULT_COUNT;
    a->units_given = a->units_text != NULL;
    if (modes_units_of(a->units_text ? a->units_text : "rad/s", &a->units) < 0)
        return cli_bad_value("modes", "--units", a->units_text, "expected rad/s, hz or rpm");
    if (args_parse_speeds(a->speeds_text ? a->speeds_text : DEFAULT_SPEEDS, ARGS_MAX_SPEEDS,
                          &a->speeds_user, &a->nspeeds, why, sizeof why) != 0) {
        char expected[400];
        snprintf(expected, sizeof expected,
                 "%s (expected speeds >= 0 [%s] as v1,v2,... or start:step:stop)", why, a->units.name);
        return cli_bad_value("modes", "--speeds", a->speeds_text, expected);
    }
    if (!(a->speeds = malloc((size_t)a->nspeeds * sizeof *a->speeds)))
        return cli_fail("out of memory");
    for (int i = 0; i < a->nspeeds; i++)
        a->speeds[i] = a->speeds_user[i] / a->units.per_rad_s;
    if (a->count_text && args_parse_int(a->count_text, 1, MAX_COUNT, &a->options.count) != 0)
        return cli_bad_value("modes", "--count", a->count_text, "expected an integer from 1 to 1000");
    if (a->hub_text) {
        if ((k = args_parse_choice(a->hub_text, hub_names, 2)) < 0)
            return cli_bad_value("modes", "--hub", a->hub_text, "expected clamped or free");
        a->options.hub = k == 0 ? RB_HUB_CLAMPED : RB_HUB_FREE;
    }
    if (a->plane_text) {
        if ((k = args_parse_choice(a->plane_text, plane_names, 2)) < 0)
            return cli_bad_value("modes", "--plane", a->plane_text, "expected inplane or flapwise");
        a->options.plane = k == 0 ? RB_PLANE_INPLANE : RB_PLANE_FLAPWISE;
    }
    if (a->model_text) {
        if ((k = args_parse_choice(a->model_text, model_names, 3)) < 0)
            return cli_bad_value("modes", "--model", a->model_text, "expected simplified, full or linear");
        a->options.model = k == 0 ? RB_MODEL_SIMPLIFIED : k == 1 ? RB_MODEL_FULL : RB_MODEL_LINEAR;
    }
    if ((rc = cmdline_check_sets(&a->cmd, "beam.length=2")) >= 0)
        return rc;
    if (a->output && !*a->output)
        return cli_bad_value("modes", "-o", a->output, "expected a file name, or - for stdout");
    if (a->plot && (a->plot_format = plot_format_of(a->plot)) == PLOT_FORMAT_UNKNOWN)
        return cli_bad_value("modes", "--plot", a->plot, "expected a file name ending in .png or .svg");
    if (a->plot_shapes && plot_format_of(a->plot_shapes) == PLOT_FORMAT_UNKNOWN)
        return cli_bad_value("modes", "--plot-shapes", a->plot_shapes, "expected a file name ending in .png or .svg");
    if ((rc = validate_design(a)) >= 0)
        return rc;
    return check_distinct(a);
}

/* With --units hz or rpm: speed_U, mode, frequency_U, then the default columns after frequency_hz. */
static int write_csv_units(FILE *out, const rb_campbell *c, double T, const modes_args *a)
{
    char s[CSV_DOUBLE_SIZE], w[CSV_DOUBLE_SIZE], lam[CSV_DOUBLE_SIZE];
    char wb[CSV_DOUBLE_SIZE], ax[CSV_DOUBLE_SIZE], mac[CSV_DOUBLE_SIZE];
    const modes_units *u = &a->units;
    int ns = rb_campbell_speed_count(c), nm = rb_campbell_mode_count(c);

    if (fprintf(out, "speed_%s,mode,frequency_%s,lambda,omega_bar,branch,field,axial_fraction,mac,ambiguous\n",
                u->column, u->column) < 0)
        return -1;
    for (int is = 0; is < ns; is++)
        for (int im = 0; im < nm; im++) {
            rb_mode_point p;
            if (rb_campbell_get(c, is, im, &p) != RB_OK)
                return -2;
            if (fprintf(out, "%s,%d,%s,%s,%s,%d,%s,%s,%s,%d\n", csv_double(s, a->speeds_user[is]), p.mode,
                        csv_double(w, p.omega * u->per_rad_s), csv_double(lam, p.speed * T),
                        csv_double(wb, p.omega * T), p.branch, p.field == RB_FIELD_AXIAL ? "axial" : "transverse",
                        csv_double(ax, p.axial_fraction), csv_double(mac, p.mac), p.ambiguous ? 1 : 0) < 0)
                return -1;
        }
    return 0;
}

static int write_csv(FILE *out, const rb_campbell *c, double T)
{
    char s[CSV_DOUBLE_SIZE], w[CSV_DOUBLE_SIZE], hz[CSV_DOUBLE_SIZE], lam[CSV_DOUBLE_SIZE];
    char wb[CSV_DOUBLE_SIZE], ax[CSV_DOUBLE_SIZE], mac[CSV_DOUBLE_SIZE];
    int ns = rb_campbell_speed_count(c), nm = rb_campbell_mode_count(c);

    if (fputs("speed_rad_s,mode,frequency_rad_s,frequency_hz,lambda,omega_bar,branch,field,"
              "axial_fraction,mac,ambiguous\n",
              out) < 0)
        return -1;
    for (int is = 0; is < ns; is++) {
        for (int im = 0; im < nm; im++) {
            rb_mode_point p;
            if (rb_campbell_get(c, is, im, &p) != RB_OK)
                return -2;
            if (fprintf(out, "%s,%d,%s,%s,%s,%s,%d,%s,%s,%s,%d\n", csv_double(s, p.speed), p.mode,
                        csv_double(w, p.omega), csv_double(hz, p.omega / (2 * M_PI)),
                        csv_double(lam, p.speed * T), csv_double(wb, p.omega * T), p.branch,
                        p.field == RB_FIELD_AXIAL ? "axial" : "transverse",
                        csv_double(ax, p.axial_fraction), csv_double(mac, p.mac),
                        p.ambiguous ? 1 : 0) < 0)
                return -1;
        }
    }
    return 0;
}

static void plot_title(char *buf, size_t n, const rb_modal_options *o, const rb_params *p)
{
    snprintf(buf, n, "Campbell diagram: %s hub, %s bending, %s model, %d elements",
             o->hub == RB_HUB_FREE ? "free" : "clamped",
             o->plane == RB_PLANE_FLAPWISE ? "flapwise" : "in-plane",
             o->model == RB_MODEL_FULL ? "full" : o->model == RB_MODEL_LINEAR ? "linear" : "simplified",
             p->elements);
}

enum { OUT_CSV, OUT_PLOT, OUT_SHAPES, OUT_PLOT_SHAPES, OUT_CROSSINGS, OUT_POLY, N_OUT };

/* Opens every output file before the work, so that a bad path fails at once; an output that is
 * the model file, one of its tables or another output (by device and inode) is refused (outputs.h). */
static int open_outputs(const modes_args *a, const rb_model *model, job *j, atomic_file **f)
{
    static const char *const option[N_OUT] = {"-o", "--plot", "--shapes", "--plot-shapes",
                                              "--crossings", "--polynomials"};
    const char *path[N_OUT] = {a->output && strcmp(a->output, "-") ? a->output : NULL, a->plot, a->shapes,
                               a->plot_shapes, a->crossings, a->polynomials};
    int rc;
    job_inputs_of(j, model); /* beam.properties (and a torque table) are inputs too */
    for (int i = 0; i < N_OUT; i++)
        if (path[i] && !(f[i] = job_open(j, option[i], path[i], NULL, &rc)))
            return rc;
    return 0;
}

static int load_params(modes_args *a, rb_model **model, rb_params *params)
{
    rb_error err = {RB_OK, ""};
    rb_status st;
    if ((st = rb_model_create(model, &err)) != RB_OK)
        return cli_fail_lib(st, &err);
    if (a->cmd.model_path && (st = rb_model_read_ini(*model, a->cmd.model_path, &err)) != RB_OK)
        return cli_fail_lib(st, &err);
    for (int s = 0; s < a->cmd.sets.n; s++)
        if ((st = rb_model_set(*model, a->cmd.sets.item[s], &err)) != RB_OK)
            return cli_fail_lib(st, &err);
    if ((st = rb_model_params(*model, params, &err)) != RB_OK)
        return cli_fail_lib(st, &err);
    if (!a->model_text && (st = model_args_modal_model(*model, &a->options.model, &err)) != RB_OK)
        return cli_fail_lib(st, &err); /* the modal model follows model.type unless --model is given */
    return 0;
}

/* A write error on f (or stdout when f is NULL) after a writer returned w. */
static int write_failed(int w, atomic_file *f)
{
    if (w == -2)
        return cli_fail("cannot read the computed modes");
    if (w != 0 || (!f && (fflush(stdout) != 0 || ferror(stdout)))) {
        if (f)
            return cli_fail("cannot write '%s': %s", atomic_file_path(f), strerror(errno));
        return cli_fail("cannot write to standard output: %s", strerror(errno));
    }
    return 0;
}

/* Crossings (CSV and plot marks) and polynomials: computed after the sweep. */
static int write_design(const modes_args *a, const rb_params *params, const rb_campbell *c, atomic_file **f,
                        rb_crossings **crossings)
{
    rb_error err = {RB_OK, ""};
    rb_status st;
    if ((a->crossings || a->plot) &&
        (st = rb_campbell_crossings(c, a->harmonics, a->nharmonics, crossings, &err)) != RB_OK)
        return cli_fail_lib(st, &err);
    if (f[OUT_CROSSINGS] &&
        write_failed(modes_write_crossings(atomic_file_stream(f[OUT_CROSSINGS]), *crossings, &a->units),
                     f[OUT_CROSSINGS]))
        return CLI_EXIT_FAILURE;
    if (f[OUT_POLY]) {
        rb_elastodyn_shapes e;
        if ((st = rb_elastodyn_fit(params, a->poly_speed, &e, &err)) != RB_OK)
            return cli_fail_lib(st, &err);
        if (write_failed(modes_write_polynomials(atomic_file_stream(f[OUT_POLY]), &e, a->poly_speed, &a->units,
                                                 params->elements),
                         f[OUT_POLY]))
            return CLI_EXIT_FAILURE;
    }
    return 0;
}

static int draw_plots(const modes_args *a, const rb_params *params, const rb_campbell *c, const rb_crossings *x,
                      atomic_file **f)
{
    char why[512], title[160];
    plot_title(title, sizeof title, &a->options, params);
    if (f[OUT_PLOT]) {
        plot_campbell_options o;
        plot_campbell_options_default(&o);
        o.harmonics = a->harmonics;
        o.nharmonics = a->nharmonics;
        o.per_rad_s = a->units.per_rad_s;
        o.unit = a->units.name;
        o.fmin = a->fmin;
        o.fmax = a->fmax;
        o.log_frequency = a->log_frequency;
        o.crossings = x;
        if (plot_campbell_ex(f[OUT_PLOT], c, title, &o, why, sizeof why) != 0)
            return cli_fail("%s", why);
    }
    if (f[OUT_PLOT_SHAPES] && plot_shapes(f[OUT_PLOT_SHAPES], c, &a->units, title, why, sizeof why) != 0)
        return cli_fail("%s", why);
    return 0;
}

static int compute_and_write(modes_args *a)
{
    rb_model *model = NULL;
    rb_campbell *campbell = NULL;
    rb_crossings *crossings = NULL;
    atomic_file *f[N_OUT] = {0};
    job j;
    FILE *mat_tmp = NULL;
    rb_params params;
    rb_error err = {RB_OK, ""};
    rb_status st;
    progress bar;
    char why[512];
    int rc = CLI_EXIT_FAILURE, w;
    const int keep = a->shapes || a->plot_shapes;

    /* Fail before the work when a plot cannot be made at all. */
    if (a->plot && plot_check_driver(a->plot_format, why, sizeof why) != 0)
        return cli_fail("%s", why);
    if (a->plot_shapes && plot_check_driver(plot_format_of(a->plot_shapes), why, sizeof why) != 0)
        return cli_fail("%s", why);
    (void)job_start(&j, "modes", &a->cmd, 0); /* the model is loaded here: modes needs no run options */
    if (load_params(a, &model, &params) != 0 || (rc = open_outputs(a, model, &j, f)) != 0) {
        rc = rc ? rc : CLI_EXIT_FAILURE;
        goto done;
    }
    rc = CLI_EXIT_FAILURE;

    progress_begin(&bar, "modes");
    st = (keep ? rb_campbell_create_shapes : rb_campbell_create)(&params, &a->options, a->speeds, a->nspeeds,
                                                                   progress_callback, &bar, &campbell, &err);
    progress_end(&bar);
    if (st != RB_OK) {
        cli_fail_lib(st, &err);
        goto done;
    }

    FILE *out = f[OUT_CSV] ? atomic_file_stream(f[OUT_CSV]) : stdout;
    /* FILE.mat: the CSV goes to a temporary stream and becomes MAT variables below */
    if (f[OUT_CSV] && table_is_mat(a->output) && !(out = mat_tmp = tmpfile())) {
        cli_fail("cannot write '%s': no temporary file for the table", a->output);
        goto done;
    }
    const double T = rb_params_time_scale(&params);
    w = a->units_given && a->units.per_rad_s != 1.0 ? write_csv_units(out, campbell, T, a) : write_csv(out, campbell, T);
    if (write_failed(w, f[OUT_CSV]))
        goto done;
    if (mat_tmp && table_csv_to_mat(mat_tmp, f[OUT_CSV], why, sizeof why) != 0) {
        cli_fail("%s", why);
        goto done;
    }
    if (f[OUT_SHAPES] &&
        write_failed(modes_write_shapes(atomic_file_stream(f[OUT_SHAPES]), campbell, &a->units,
                                        params.sections.n > 0 ? params.sections.station : NULL, params.sections.n),
                     f[OUT_SHAPES]))
        goto done;
    if (write_design(a, &params, campbell, f, &crossings) != 0 || draw_plots(a, &params, campbell, crossings, f) != 0)
        goto done;
    /* Everything is written: now the files appear, all together or none. */
    rc = job_commit(&j) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAILURE;
done:
    job_end(&j, rc);
    rb_crossings_destroy(crossings);
    if (mat_tmp)
        fclose(mat_tmp);
    rb_campbell_destroy(campbell);
    rb_model_destroy(model);
    return rc;
}

/* --damping (the closed-loop damping of modes_damping.c) or the Campbell diagram */
static int execute(modes_args *a)
{
    if (a->damping && (a->hub_text || a->plane_text || a->model_text))
        return cli_usage_error("modes", "--damping takes the model from the model file and --set (model.type, "
                                        "ppf.*, mef.*): not with --hub, --plane or --model");
    if (a->damping)
        return modes_damping_run(&a->cmd, a->speeds, a->nspeeds, a->options.count, a->output, a->plot);
    return compute_and_write(a);
}

static void release(modes_args *a)
{
    free(a->speeds);
    free(a->speeds_user);
    cmdline_free(&a->cmd);
}

CMDLINE_RUN_STEPS(modes_args, cmdline_no_init, parse, validate, execute, release)
