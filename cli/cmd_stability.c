/*
 * rotbeam stability: the eigenvalues of the closed loop (plant + ideal PPF/MEF controllers)
 * linearised about the steady spin (rb_stability), as a table on stdout with a verdict; the exit
 * status says unstable (CLI_EXIT_UNSTABLE). Optionally every eigenvalue as CSV.
 */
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

#define DEFAULT_ROWS 12 /* eigenvalues shown without --all */

static const char usage[] =
    "Usage: rotbeam stability [MODEL.ini] [options]\n"
    "\n"
    "Stability of the controlled beam: the equations of motion with the ideal\n"
    "(continuous) PPF and MEF controllers of the model are linearised about the steady\n"
    "spin at motion.speed (for a spin-up profile: its final speed; straight beam,\n"
    "steady axial stretch) and the eigenvalues of the closed loop are computed.\n"
    "MODEL.ini is read on top of the built-in defaults (see 'rotbeam keys'); options\n"
    "may come before or after it.\n"
    "\n"
    "Options (--opt VALUE and --opt=VALUE both work):\n"
    "  --set SECTION.KEY=VALUE\n"
    "                     override one model key after the file; repeatable, applied\n"
    "                     in order\n"
    "  -o, --output FILE  also write every eigenvalue to the CSV file FILE (it\n"
    "                     appears only when complete); '-': the CSV on stdout\n"
    "                     instead of the table (the exit status gives the verdict)\n"
    "  --all              list every eigenvalue, not only the 12 lowest\n"
    "  --modes K          judge the damping of the K lowest non-rigid modes, 1..1000\n"
    "                     (default 3)\n"
    "  -h, --help         show this help\n"
    "\n"
    "Output on stdout: the operating point, then the eigenvalues lambda with\n"
    "Im >= 0 (one per conjugate pair), sorted by |lambda|: the 12 lowest (and the\n"
    "least damped one if it is above them), or all with --all. Columns: index, Re\n"
    "and Im [1/s], the frequency |lambda| [rad/s] and [Hz], the damping ratio\n"
    "zeta = -Re/|lambda| (negative: a growing mode), a note (the rigid hub mode,\n"
    "the least damped mode). Then lines giving the least damped mode, the least\n"
    "damped of the K lowest non-rigid modes (--modes K, default 3: the measure of\n"
    "tune and paper: every eigenvalue below the middle of the gap between the open\n"
    "loop's modes K and K+1, the rigid hub with MEF and the PPF filter counted as\n"
    "modes; a real eigenvalue has zeta = 1; without structural damping the highest\n"
    "finite-element modes\n"
    "are undamped whatever the controller and decide the first line), the\n"
    "effective hub inertia of the ideal MEF loop (I_h + I_b - (1 + g3) C_v M^-1 C_v^T;\n"
    "negative beyond the g3 limit), a note when control.sample_time > 0 (see below),\n"
    "for an unstable loop\n"
    "with MEF the largest g3 in [0, mef.g3] that keeps it stable (the other gains as\n"
    "given), a line 'judged:' saying which eigenvalues the verdict comes from, and\n"
    "last a line 'verdict: stable', 'verdict: marginal' (eigenvalues on\n"
    "the imaginary axis within 1e-7 |lambda|, e.g. the undamped plant or the rigid\n"
    "hub, none to the right) or 'verdict: unstable'.\n"
    "\n"
    "A digital controller (control.sample_time = T > 0) gets a sampled-data\n"
    "analysis of the loop that 'rotbeam simulate' runs: the plant over one period\n"
    "with the zero-order-hold inputs, the PPF filter discretised as in the\n"
    "simulation, the MEF law at the sampled state and accelerations, control.delay\n"
    "as whole and fractional periods. Its eigenvalues z are shown as\n"
    "lambda = ln(z)/T, so Re lambda < 0 means |z| < 1 and the columns read as for\n"
    "an ideal loop; frequencies above the Nyquist frequency pi/T are folded into\n"
    "[0, pi/T]. A digital loop can be unstable where the ideal one is not (hold\n"
    "and delay lag; with g3, spill-over into the undamped high modes).\n"
    "\n"
    "CSV columns (a header line, then one row per eigenvalue with Im >= 0):\n"
    "  index              as in the table, from 1, by increasing |lambda|\n"
    "  re_per_s, im_per_s the eigenvalue [1/s]\n"
    "  frequency_rad_s    |lambda| [rad/s]; frequency_hz = |lambda| / (2 pi)\n"
    "  damping_ratio      -re_per_s / |lambda|\n"
    "  rigid              1 for the rigid hub rotation (|lambda| ~ 0), else 0\n"
    "\n"
    "Exit status: 0 stable or marginal; 1 failed (model, eigenvalues, output file);\n"
    "2 bad command line; 3 unstable.\n"
    "\n"
    "Examples:\n"
    "  rotbeam stability --set model.type=simplified --set motion.speed=0.3 \\\n"
    "      --set ppf.enabled=true --set mef.enabled=true --set mef.g1=90 \\\n"
    "      --set mef.g2=30 --set mef.g3=30\n"
    "  rotbeam stability case2.ini --all -o eigenvalues.csv\n";

static int run(int argc, char **argv);

const cli_command cli_cmd_stability = {
    "stability", run, "closed-loop eigenvalues about the steady spin, stability verdict", usage};

#define CSV_HEADER "index,re_per_s,im_per_s,frequency_rad_s,frequency_hz,damping_ratio,rigid\n"

typedef struct stability_args {
    cmdline cmd; /* the model file and the --set list */
    const char *output; /* NULL: no CSV */
    int all;
    const char *modes_text; /* --modes K */
    int modes;
} stability_args;

/* What was computed, before anything is printed. */
typedef struct stability_result {
    rb_stability *s;
    int n;
    rb_eigenvalue *ev; /* n */
    int least;         /* rb_stability_least_damped */
    int lowest;        /* rb_stability_least_damped_below(the cut-off of K) */
    int modes;         /* K */
    double cutoff;     /* rb_stability_mode_cutoff(K) [rad/s] */
    rb_verdict verdict;
    double inertia;
    int have_g3;       /* unstable with MEF: the line about the largest stable g3 is printed */
    int g3_status;     /* 0: g3_limit found; 1: unstable already at g3 = 0; 2: mef.g3 <= 0 */
    double g3_limit;
} stability_result;


/* Splits the command line into stability_args. Returns -1 to go on, else an exit status. */
static int parse(int argc, char **argv, stability_args *a)
{
    const cmdline_option options[] = {
        {"--all", .flag = &a->all},
        {"--modes", .value = &a->modes_text},
        {"-o", .value = &a->output},
        {"--output", .value = &a->output},
    };
    return cmdline_parse(&a->cmd, &cli_cmd_stability, argc, argv, options, CMDLINE_COUNT(options));
}

/* Checks every option value. Returns -1 to go on, else an exit status. */
static int validate(stability_args *a)
{
    int rc = cmdline_check_sets(&a->cmd, "motion.speed=0.3");

    if (rc >= 0)
        return rc;
    a->modes = RB_TUNE_DEFAULT_MODES;
    if (a->modes_text && args_parse_int(a->modes_text, 1, 1000, &a->modes) != 0)
        return cli_bad_value("stability", "--modes", a->modes_text, "expected an integer from 1 to 1000");
    if (a->output && !*a->output)
        return cli_bad_value("stability", "-o", a->output, "expected a file name, or - for stdout");
    return -1;
}

/* ---- the computation ------------------------------------------------------------------------ */

static void result_free(stability_result *r)
{
    rb_stability_destroy(r->s);
    free(r->ev);
    memset(r, 0, sizeof *r);
}

/* Everything that can fail, before any output. Returns 0, or an exit status (reported). */
static int compute(const model_args *m, int modes, stability_result *r)
{
    const rb_sim_options *o = &m->options;
    rb_error err = {RB_OK, ""};
    rb_status st;

    memset(r, 0, sizeof *r);
    if ((st = rb_stability_create(&m->params, o, &r->s, &err)) != RB_OK)
        return cli_fail_lib(st, &err);
    r->n = rb_stability_count(r->s);
    r->least = rb_stability_least_damped(r->s);
    r->modes = modes;
    if ((st = rb_stability_mode_cutoff(&m->params, o, modes, &r->cutoff, &err)) != RB_OK)
        return cli_fail_lib(st, &err);
    r->lowest = rb_stability_least_damped_below(r->s, r->cutoff);
    r->verdict = rb_stability_verdict(r->s);
    r->inertia = rb_stability_effective_inertia(r->s);
    if (r->n > 0 && !(r->ev = malloc((size_t)r->n * sizeof *r->ev)))
        return cli_fail("out of memory");
    for (int k = 0; k < r->n; k++)
        if ((st = rb_stability_get(r->s, k, &r->ev[k])) != RB_OK)
            return cli_fail("cannot read eigenvalue %d of %d: %s", k + 1, r->n,
                            rb_status_text(st));

    if (r->verdict == RB_UNSTABLE && o->control.mef_enabled) {
        r->have_g3 = 1;
        if (!(o->control.mef_g3 > 0)) {
            r->g3_status = 2;
        } else {
            st = rb_stability_largest_g3(&m->params, o, o->control.mef_g3, &r->g3_limit, &err);
            if (st == RB_ERR_RANGE)
                r->g3_status = 1; /* unstable already with g3 = 0 (g3_max is valid here) */
            else if (st != RB_OK)
                return cli_fail_lib(st, &err);
        }
    }
    return 0;
}

/* ---- the report ----------------------------------------------------------------------------- */

static int controller_enabled(const rb_sim_options *o)
{
    return o->control.ppf_enabled || o->control.mef_enabled;
}

/* "at 0.3 rad/s (the final speed of the spin-up)" and the hub, into buf. */
static void operating_point(char *buf, size_t n, const rb_sim_options *o)
{
    switch (o->profile) {
    case RB_MOTION_SPINUP:
        snprintf(buf, n, "%g rad/s (the final speed of the spin-up), hub %s", o->speed,
                 o->control.mef_enabled ? "driven by MEF" : "prescribed");
        break;
    case RB_MOTION_TORQUE:
        snprintf(buf, n, "%g rad/s (the initial speed of the torque profile), hub free%s",
                 o->speed, o->control.mef_enabled ? " with MEF" : "");
        break;
    default:
        snprintf(buf, n, "%g rad/s, hub %s", o->speed,
                 o->control.mef_enabled ? "driven by MEF" : "prescribed");
        break;
    }
}

static void print_header(const model_args *m, int n)
{
    const rb_sim_options *o = &m->options;
    const rb_control_options *c = &o->control;
    char op[160];

    operating_point(op, sizeof op, o);
    printf("closed loop linearised about the steady spin at %s\n", op);
    printf("model: %s, %d elements; %d eigenvalues with Im >= 0\n",
           model_args_type_name(o->model), m->params.elements, n);
    if (c->ppf_enabled)
        printf("PPF: gain %g, filter %g rad/s, damping %g, patch 0 .. %g m\n", c->ppf_gain,
               c->ppf_frequency, c->ppf_damping, c->ppf_patch_length);
    else
        printf("PPF: off\n");
    if (c->mef_enabled)
        printf("MEF: g1 = %g N m/rad, g2 = %g N m s/rad, g3 = %g\n", c->mef_g1, c->mef_g2,
               c->mef_g3);
    else
        printf("MEF: off\n");
    const rb_params *p = &m->params;
    if (p->damping_mass != 0 || p->damping_stiffness != 0)
        printf("structural damping: C = %g M + %g K\n", p->damping_mass, p->damping_stiffness);
    putchar('\n');
}

static void print_row(int k, const rb_eigenvalue *e, int least)
{
    const char *note = e->rigid ? "rigid hub" : k == least ? "least damped" : "";
    printf("%5d %14.6g %14.6g %14.6g %12.6g %11.4g  %s\n", k + 1, e->re + 0.0, e->im + 0.0,
           e->frequency, e->frequency / (2 * M_PI), e->damping_ratio + 0.0, note);
}

static void print_table(const stability_result *r, int all)
{
    int shown = all || r->n <= DEFAULT_ROWS ? r->n : DEFAULT_ROWS;

    printf("%5s %14s %14s %14s %12s %11s  %s\n", "#", "Re [1/s]", "Im [1/s]", "freq [rad/s]",
           "freq [Hz]", "zeta", "note");
    for (int k = 0; k < shown; k++)
        print_row(k, &r->ev[k], r->least);
    if (shown < r->n) {
        if (r->least >= shown) {
            printf("%5s\n", "...");
            print_row(r->least, &r->ev[r->least], r->least);
        }
        printf("(the %d lowest of %d eigenvalues%s; --all lists every one)\n", shown, r->n,
               r->least >= shown ? " and the least damped one" : "");
    }
    putchar('\n');
}

static void print_summary(const model_args *m, const stability_result *r)
{
    const rb_sim_options *o = &m->options;

    if (r->least >= 0) {
        const rb_eigenvalue *e = &r->ev[r->least];
        printf("least damped: #%d, %.6g rad/s (%.6g Hz), zeta = %.4g, Re = %.6g 1/s\n",
               r->least + 1, e->frequency, e->frequency / (2 * M_PI), e->damping_ratio + 0.0,
               e->re + 0.0);
    } else {
        printf("least damped: none (no eigenvalue apart from the rigid hub mode)\n");
    }
    if (r->lowest >= 0) {
        const rb_eigenvalue *e = &r->ev[r->lowest];
        printf("least damped of the %d lowest modes (--modes; the measure of tune and paper; eigenvalues "
               "below %.6g rad/s, the middle of the open loop's gap after its mode %d): #%d, "
               "%.6g rad/s, zeta = %.4g, Re = %.6g 1/s\n",
               r->modes, r->cutoff, r->modes, r->lowest + 1, e->frequency, e->damping_ratio + 0.0, e->re + 0.0);
    }

    if (isfinite(r->inertia) && o->control.mef_enabled)
        printf("effective hub inertia of the ideal MEF loop: %.6g kg m^2\n", r->inertia);
    else if (isfinite(r->inertia))
        printf("effective hub inertia: %.6g kg m^2 (free hub, no MEF)\n", r->inertia);
    else
        printf("effective hub inertia: none (hub prescribed)\n");

    if (o->control.sample_time > 0 && controller_enabled(o))
        printf("note: digital controller, sampled-data analysis (control.sample_time = %g s, "
               "control.delay = %g s): eigenvalues z of the one-period map shown as "
               "lambda = ln(z)/T, frequencies folded into [0, %.6g rad/s]\n",
               o->control.sample_time, o->control.delay, M_PI / o->control.sample_time);

    if (r->have_g3) {
        if (r->g3_status == 0)
            printf("largest stable g3 for these gains: %.6g (searched in [0, %g])\n", r->g3_limit,
                   o->control.mef_g3);
        else if (r->g3_status == 1)
            printf("largest stable g3 for these gains: none (unstable already with g3 = 0)\n");
        else
            printf("largest stable g3 for these gains: none (mef.g3 = %g is not above 0)\n",
                   o->control.mef_g3);
    }
    printf("judged: the verdict from all %d eigenvalues%s\n", r->n,
           r->verdict != RB_STABLE && r->lowest >= 0 && r->ev[r->lowest].damping_ratio > 1e-7 &&
                   r->least != r->lowest
               ? "; the lowest modes are damped, the verdict comes from higher ones (undamped "
                 "finite-element modes: add structural damping to have them judged)"
               : "");
    printf("verdict: %s\n", rb_verdict_name(r->verdict));
}

static int write_csv(FILE *out, const stability_result *r)
{
    char re[CSV_DOUBLE_SIZE], im[CSV_DOUBLE_SIZE], w[CSV_DOUBLE_SIZE], hz[CSV_DOUBLE_SIZE];
    char z[CSV_DOUBLE_SIZE];

    if (fputs(CSV_HEADER, out) < 0)
        return -1;
    for (int k = 0; k < r->n; k++) {
        const rb_eigenvalue *e = &r->ev[k];
        if (fprintf(out, "%d,%s,%s,%s,%s,%s,%d\n", k + 1, csv_double(re, e->re + 0.0),
                    csv_double(im, e->im + 0.0), csv_double(w, e->frequency),
                    csv_double(hz, e->frequency / (2 * M_PI)),
                    csv_double(z, e->damping_ratio + 0.0), e->rigid ? 1 : 0) < 0)
            return -1;
    }
    return 0;
}

/* The model, the output (checked before the work), the eigenvalues, the report, the commit. */
static int stability(const stability_args *a)
{
    stability_result r;
    atomic_file *file = NULL;
    int rc, csv_on_stdout = a->output && strcmp(a->output, "-") == 0;
    job j;

    memset(&r, 0, sizeof r);
    if ((rc = job_start(&j, "stability", &a->cmd, 1)) < 0 &&
        (!a->output || (file = job_open(&j, "-o", a->output, NULL, &rc))) && (rc = compute(&j.m, a->modes, &r)) == 0) {
        if (!csv_on_stdout) {
            print_header(&j.m, r.n);
            print_table(&r, a->all);
            print_summary(&j.m, &r);
            rc = cli_flush_stdout();
        }
        /* A failed write sets the stream's error flag, which the commit reports. */
        if (rc == 0 && file)
            (void)write_csv(atomic_file_stream(file), &r);
        if (rc == 0 && file)
            rc = job_commit(&j);
        if (rc == 0)
            rc = r.verdict == RB_UNSTABLE ? CLI_EXIT_UNSTABLE : CLI_EXIT_OK;
    }
    result_free(&r);
    return job_end(&j, rc);
}

static void release(stability_args *a) { cmdline_free(&a->cmd); }

CMDLINE_RUN_STEPS(stability_args, cmdline_no_init, parse, validate, stability, release)
