/*
 * rotbeam simulate: the time-domain response of the beam on its hub (rb_sim) as CSV, one row
 * per output time written as it comes, optionally with a plot of the tip deflection and the hub
 * speed. When the integrator stops early the rows computed so far are kept (FILE.partial) and
 * the exit status is CLI_EXIT_SOLVER.
 */
#include <errno.h>
#include <signal.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "atomic_file.h"
#include "cli.h"
#include "cmdline.h"
#include "job.h"
#include "csv.h"
#include "model_args.h"
#include "outputs.h"
#include "plot_campbell.h"
#include "plot_time.h"
#include "progress.h"
#include "table_out.h"

#define FLUSH_EVERY 0.5   /* s of wall time between flushes of the CSV stream */
#define PROGRESS_AFTER 1.0 /* s of wall time before the progress bar may appear */
/* Above this the dense closed-loop eigenvalue check (O(n^3): seconds at 200 elements, minutes at
 * 1000) would cost more than many runs; the run then goes ahead unchecked. */
#define STABILITY_CHECK_MAX_ELEMENTS 160

/* The help is longer than the 4095 characters C guarantees for a literal; gcc and clang take
 * any length (as cmd_sweep.c). */
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Woverlength-strings"
#endif
static const char usage[] =
    "Usage: rotbeam simulate [MODEL.ini] [options]\n"
    "\n"
    "Time-domain response of the flexible beam on its hub, as CSV on stdout or in a\n"
    "file: one row per output time t = 0, step, 2 step, ..., duration, written as it\n"
    "is computed. MODEL.ini is read on top of the built-in defaults (see 'rotbeam\n"
    "keys'); options may come before or after it.\n"
    "\n"
    "Options (--opt VALUE and --opt=VALUE both work):\n"
    "  --set SECTION.KEY=VALUE\n"
    "                     override one model key after the file; repeatable, applied\n"
    "                     in order\n"
    "  -o, --output FILE  write the CSV to FILE instead of stdout ('-': stdout); FILE\n"
    "                     appears when complete (exit 4); .mat: a variable per column\n"
    "  --plot FILE        also plot the tip deflection and the hub speed against\n"
    "                     time; FILE must end in .png or .svg\n"
    "  -q, --quiet        no progress bar and no summary on stderr (errors still are)\n"
    "  -h, --help         show this help\n"
    "\n"
    "Model keys of the simulation (units, defaults and ranges: 'rotbeam keys'):\n"
    "  model.type         full: axial + transverse + hub\n"
    "                     simplified: transverse + hub\n"
    "                     linear: simplified without the geometric stiffness\n"
    "  motion.profile     constant: prescribed hub speed motion.speed\n"
    "                     spinup: prescribed smooth spin-up to motion.speed in\n"
    "                     motion.spinup_time\n"
    "                     torque: free hub (hub.inertia) driven by motion.torque or\n"
    "                     the table motion.torque_file, starting at motion.speed\n"
    "  motion.speed [rad/s], motion.spinup_time [s], motion.torque [N m]\n"
    "  initial.tip_deflection\n"
    "                     static pluck of the tip at t = 0 [m] (0: undeformed)\n"
    "  solver.rtol, solver.atol, solver.max_steps, method\n"
    "                     integrator tolerances and step limit\n"
    "  output.duration [s], output.step [s]\n"
    "                     end time and output interval\n"
    "  ppf.*, mef.*, control.*\n"
    "                     vibration control: PPF (piezo), MEF (hub motor), sampling\n"
    "  beam.*, hub.*, mesh.elements\n"
    "                     the system itself, as for 'rotbeam modes'\n"
    "\n"
    "CSV columns (a header line, then one row per output time; each name ends in\n"
    "its SI unit, docs/columns.md):\n"
    "  t_s                time [s]\n"
    "  tip_deflection_m   transverse tip deflection v(L) [m], positive in the\n"
    "                     direction of positive rotation\n"
    "  tip_axial_m        axial tip displacement u(L) [m]; 0 for the simplified and\n"
    "                     linear models\n"
    "  hub_angle_rad      [rad]\n"
    "  hub_speed_rad_s    [rad/s]\n"
    "  hub_acceleration_rad_s2  [rad/s^2]\n"
    "  hub_torque_n_m     [N m] applied (torque profile) or needed (prescribed\n"
    "                     motion)\n"
    "  root_shear_n       shear force at the root [N], from the root reactions\n"
    "  root_moment_n_m    bending moment at the root [N m], from the root reactions;\n"
    "                     root_shear R - root_moment is the hub's torque on the beam\n"
    "                     to first order only (1 % off after a 5 cm pluck at\n"
    "                     3 rad/s; the linear model at speed: 90 %, docs/equations.md)\n"
    "  energy_j           Hamiltonian of the system [J]\n"
    "  angular_momentum_kg_m2_s  about the hub axis [kg m^2/s]\n"
    "  ppf_moment_n_m     PPF piezo moment G eta [N m]\n"
    "  filter_state_rad   PPF filter output eta [rad]\n"
    "  mef_torque_n_m     MEF part of hub_torque [N m]\n"
    "  root_torque_n_m    torque of the hub on the beam [N m], exact: the rate of the\n"
    "                     beam's angular momentum about the hub axis (hub_torque -\n"
    "                     I_h hub_acceleration; docs/equations.md)\n"
    "(earlier versions wrote the names without the unit: t, tip_deflection, ...;\n"
    "'rotbeam plot --x/--y' still takes those)\n"
    "\n"
    "With PPF or MEF on (and up to 160 elements), a warning on stderr says when the\n"
    "linearised closed loop is unstable ('rotbeam stability'); the run goes ahead.\n"
    "\n"
    "When the integrator stops early (no convergence, the step limit, a diverging\n"
    "motion), the rows computed up to there are kept: with -o FILE in FILE.partial\n"
    "(FILE itself is not written, an existing FILE stays as it was); on stdout they\n"
    "are already written. A plot of them goes to NAME.partial.png (or .svg) for\n"
    "--plot NAME.png. One line on stderr says when and why the run stopped.\n"
    "SIGINT or SIGTERM: the same, exit status 130.\n"
    "\n"
    "On a terminal a progress bar shows when the run takes more than a second. A\n"
    "summary on stderr (simulated and wall time, integrator statistics) ends a run.\n"
    "\n"
    "Exit status: 0 done; 1 failed (model, output file; no output file is made);\n"
    "2 bad command line; 4 the integrator stopped early (partial results kept);\n"
    "130 SIGINT.\n"
    "\n"
    "Examples:\n"
    "  rotbeam simulate kane.ini --set motion.profile=spinup --set motion.speed=6 \\\n"
    "      --set output.duration=20 -o spinup.csv --plot spinup.png\n"
    "  rotbeam simulate --set initial.tip_deflection=0.01 --set output.duration=2\n";
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

static int run(int argc, char **argv);

const cli_command cli_cmd_simulate = {
    "simulate", run, "time response to a hub motion (spin-up, torque, pluck), CSV and plot", usage};

#define CSV_HEADER                                                                                 \
    "t_s,tip_deflection_m,tip_axial_m,hub_angle_rad,hub_speed_rad_s,hub_acceleration_rad_s2,"     \
    "hub_torque_n_m,root_shear_n,root_moment_n_m,energy_j,angular_momentum_kg_m2_s,"             \
    "ppf_moment_n_m,filter_state_rad,mef_torque_n_m,root_torque_n_m\n"

typedef struct sim_args {
    cmdline cmd; /* the model file and the --set list */
    const char *output; /* NULL or "-": stdout */
    const char *plot;
    int quiet;
    plot_format plot_format;
} sim_args;

/* What the sample callback needs. */
typedef struct row_writer {
    FILE *out;
    long rows;
    double last_t;        /* t of the last row */
    double step;          /* output interval [s] */
    int write_errno;      /* non-zero: a write failed (the run was stopped) */
    int out_of_memory;    /* the plot data could not be kept (the run was stopped) */
    time_trace *trace;    /* NULL without --plot */
    struct timespec last_flush;
} row_writer;

/* The progress bar, shown only after PROGRESS_AFTER seconds. */
typedef struct sim_progress {
    progress bar;
    int shown; /* allowed at all (terminal, not --quiet, not sharing the terminal with the CSV) */
} sim_progress;

static double seconds_between(const struct timespec *a, const struct timespec *b)
{
    return (double)(b->tv_sec - a->tv_sec) + 1e-9 * (double)(b->tv_nsec - a->tv_nsec);
}



/* Splits the command line into sim_args. Returns -1 to go on, else an exit status. */
static int parse(int argc, char **argv, sim_args *a)
{
    const cmdline_option options[] = {
        {"-q", .flag = &a->quiet},         {"--quiet", .flag = &a->quiet},
        {"-o", .value = &a->output},       {"--output", .value = &a->output},
        {"--plot", .value = &a->plot},
    };
    return cmdline_parse(&a->cmd, &cli_cmd_simulate, argc, argv, options, CMDLINE_COUNT(options));
}

/* Checks every option value. Returns -1 to go on, else an exit status. */
static int validate(sim_args *a)
{
    int rc = cmdline_check_sets(&a->cmd, "output.duration=20");

    if (rc >= 0)
        return rc;
    if (a->output && !*a->output)
        return cli_bad_value("simulate", "-o", a->output, "expected a file name, or - for stdout");
    if (a->plot && (a->plot_format = plot_format_of(a->plot)) == PLOT_FORMAT_UNKNOWN)
        return cli_bad_value("simulate", "--plot", a->plot, "expected a file name ending in .png or .svg");
    return -1;
}

/* ---- the run ------------------------------------------------------------------------------ */

/* rb_sample_fn: one CSV row; flushed every FLUSH_EVERY seconds. Non-zero stops the run. */
static int on_sample(void *user, const rb_sample *s)
{
    row_writer *w = user;
    const double x[15] = {rb_sim_output_time(s->t, w->step), s->tip_deflection, s->tip_axial, s->hub_angle,
                          s->hub_speed, s->hub_acceleration, s->hub_torque, s->root_shear, s->root_moment,
                          s->energy, s->angular_momentum, s->ppf_moment, s->filter_state, s->mef_torque,
                          s->root_torque};
    struct timespec now;

    if (atomic_file_interrupted())
        return 1;
    errno = 0;
    if (csv_write_row(w->out, x, 15) != 0) {
        w->write_errno = errno ? errno : EIO;
        return 1;
    }
    w->rows++;
    w->last_t = s->t;
    if (w->trace && time_trace_add(w->trace, s->t, s->tip_deflection, s->hub_speed) != 0) {
        w->out_of_memory = 1;
        return 1;
    }
    clock_gettime(CLOCK_MONOTONIC, &now);
    if (seconds_between(&w->last_flush, &now) >= FLUSH_EVERY) {
        errno = 0;
        if (fflush(w->out) != 0) {
            w->write_errno = errno ? errno : EIO;
            return 1;
        }
        w->last_flush = now;
    }
    return 0;
}

/* rb_progress_fn: the fraction t/duration, to the bar once the run has taken a while. */
static int on_progress(void *user, double fraction)
{
    sim_progress *p = user;
    if (atomic_file_interrupted())
        return 1;
    if (p->shown && progress_seconds_since(&p->bar.start) >= PROGRESS_AFTER)
        progress_update(&p->bar, fraction);
    return 0;
}

/* "kane.ini: full model, spin-up to 6 rad/s in 15 s, PPF control, 20 elements" */
static void plot_title(char *buf, size_t n, const char *model_path, const rb_sim_options *o,
                       const rb_params *p)
{
    char motion[128], pluck[64] = "";
    const char *base = model_path ? strrchr(model_path, '/') : NULL;

    base = base ? base + 1 : model_path;
    switch (o->profile) {
    case RB_MOTION_SPINUP:
        snprintf(motion, sizeof motion, "spin-up to %g rad/s in %g s", o->speed, o->spinup_time);
        break;
    case RB_MOTION_TORQUE:
        if (o->torque_t)
            snprintf(motion, sizeof motion, "free hub, torque table (%d points)", o->torque_n);
        else
            snprintf(motion, sizeof motion, "free hub, torque %g N m", o->torque);
        if (o->speed != 0)
            snprintf(motion + strlen(motion), sizeof motion - strlen(motion),
                     " from %g rad/s", o->speed);
        break;
    default:
        snprintf(motion, sizeof motion, "constant hub speed %g rad/s", o->speed);
        break;
    }
    if (o->tip_deflection != 0)
        snprintf(pluck, sizeof pluck, ", tip pluck %g mm", 1e3 * o->tip_deflection);
    snprintf(buf, n, "%s%s%s model, %s%s%s, %d elements", base ? base : "", base ? ": " : "",
             model_args_type_name(o->model), motion, pluck,
             o->control.ppf_enabled && o->control.mef_enabled ? ", PPF + MEF control"
             : o->control.ppf_enabled                         ? ", PPF control"
             : o->control.mef_enabled                         ? ", MEF control"
                                                              : "",
             p->elements);
}

static const char *plural(long n, const char *one, const char *many) { return n == 1 ? one : many; }

static void print_summary(const rb_sim_stats *st, double simulated, double duration, int complete,
                          double wall, long rows)
{
    char done[64];
    if (complete)
        snprintf(done, sizeof done, "%g s", duration);
    else
        snprintf(done, sizeof done, "%.6g s of %g s", simulated, duration);
    fprintf(stderr, "rotbeam simulate: %s simulated in %.*f s wall, %ld %s\n", done,
            wall < 10 ? 2 : 1, wall, rows, plural(rows, "row", "rows"));
    fprintf(stderr,
            "rotbeam simulate: %ld %s, %ld %s, %ld %s, %ld Newton %s, %ld Newton %s, "
            "%ld error-test %s, %ld %s, %.1f ms integrating\n",
            st->steps, plural(st->steps, "step", "steps"), st->residual_evals,
            plural(st->residual_evals, "residual", "residuals"), st->jacobian_evals,
            plural(st->jacobian_evals, "Jacobian", "Jacobians"), st->newton_iters,
            plural(st->newton_iters, "iteration", "iterations"), st->newton_fails,
            plural(st->newton_fails, "failure", "failures"), st->error_test_fails,
            plural(st->error_test_fails, "failure", "failures"), st->factorizations,
            plural(st->factorizations, "factorization", "factorizations"), st->wall_ms);
}

/* The reason the run stopped, without the time (the tool's line says where it stopped) and
 * without a final full stop (a '; ' follows): the library's stop detail, or its message. */
static const char *stop_reason(const rb_sim_stats *st, const char *message, char *buf, size_t n)
{
    size_t len;
    snprintf(buf, n, "%s", st->stop_detail[0] ? st->stop_detail : message);
    len = strlen(buf);
    while (len && (buf[len - 1] == '.' || buf[len - 1] == ' ' || buf[len - 1] == '\n'))
        buf[--len] = '\0';
    return buf;
}

/*
 * With a controller enabled: one warning line on stderr when the linearised closed loop is
 * unstable (or cannot be analysed); a note (unless quiet) when the mesh is too fine for the
 * check. The run goes ahead either way.
 */
static void warn_if_unstable(const rb_params *p, const rb_sim_options *o, int quiet)
{
    rb_stability *s = NULL;
    rb_error err = {RB_OK, ""};
    rb_eigenvalue e;
    rb_status st;
    int k;

    if (!o->control.ppf_enabled && !o->control.mef_enabled)
        return;
    if (p->elements > STABILITY_CHECK_MAX_ELEMENTS) {
        if (!quiet) {
            fflush(stdout);
            fprintf(stderr,
                    "rotbeam simulate: note: more than %d elements: the stability of the "
                    "linearised closed loop is not checked (see 'rotbeam stability')\n",
                    STABILITY_CHECK_MAX_ELEMENTS);
        }
        return;
    }
    rb_analysis_options an;
    rb_sim_options_analysis(o, &an);
    if ((st = rb_stability_create(p, &an, &s, &err)) != RB_OK) {
        fflush(stdout);
        fprintf(stderr,
                "rotbeam simulate: warning: the stability of the linearised closed loop could "
                "not be checked: %s; running anyway\n",
                err.message[0] ? err.message : rb_status_text(st));
        return;
    }
    if (rb_stability_verdict(s) == RB_UNSTABLE) {
        /* The eigenvalue furthest to the right: its real part is the growth rate. */
        rb_eigenvalue right = {0};
        char ev[96] = "";
        int found = 0;
        for (k = 0; k < rb_stability_count(s); k++)
            if (rb_stability_get(s, k, &e) == RB_OK && (!found || e.re > right.re)) {
                right = e;
                found = 1;
            }
        if (found && right.im != 0)
            snprintf(ev, sizeof ev, " (rightmost eigenvalue %.4g +/- %.4gi 1/s)", right.re,
                     right.im);
        else if (found)
            snprintf(ev, sizeof ev, " (rightmost eigenvalue %.4g 1/s)", right.re);
        fflush(stdout);
        fprintf(stderr,
                "rotbeam simulate: warning: the linearised closed loop is unstable%s; running "
                "anyway\n",
                ev);
    }
    rb_stability_destroy(s);
}

/* The state of one run of the command. */
typedef struct sim_run {
    sim_args *a;
    job j;                    /* the model, its inputs and the outputs */
    atomic_file *file, *plot; /* in j; NULL: stdout, no plot */
    FILE *mat_tmp;            /* -o FILE.mat: the CSV rows, turned into MAT variables at the end */
    rb_sim_stats stats;
    rb_error err;
    row_writer w;
    time_trace trace;
    int to_stdout;
    int ran; /* rb_sim_run was called */
} sim_run;

/* Opens (and so checks) every output before the work. Returns -1 to go on, else an exit
 * status. */
static int open_outputs(sim_run *r)
{
    sim_args *a = r->a;
    char *partial;
    int rc = -1;

    r->w.out = stdout;
    if (!r->to_stdout) {
        if (!(partial = outputs_partial_name(a->output, table_is_mat(a->output))))
            return cli_fail("out of memory");
        r->file = outputs_open(&r->j.out, "-o", a->output, partial, &rc);
        free(partial);
        if (!r->file)
            return rc;
        r->w.out = atomic_file_stream(r->file);
        if (table_is_mat(a->output) && !(r->w.out = r->mat_tmp = tmpfile()))
            return cli_fail("cannot make a temporary file for '%s': %s", a->output, strerror(errno));
    }
    if (a->plot) {
        if (!(partial = outputs_partial_name(a->plot, 1)))
            return cli_fail("out of memory");
        r->plot = outputs_open(&r->j.out, "--plot", a->plot, partial, &rc);
        free(partial);
        if (!r->plot)
            return rc;
        time_trace_init(&r->trace, floor(r->j.m.options.duration / r->j.m.options.step + 1e-9) + 2);
        r->w.trace = &r->trace;
    }
    return -1;
}

/* rb_sim_run with the progress bar; SIGINT/SIGTERM stop it (RB_ERR_CANCELLED). */
static rb_status run_simulation(sim_run *r, const struct timespec *start)
{
    rb_sim *sim = NULL;
    sim_progress prog;
    rb_status st;

    if ((st = rb_sim_create(&r->j.m.params, &r->j.m.options, &sim, &r->err)) != RB_OK)
        return st;
    if (fputs(CSV_HEADER, r->w.out) < 0) {
        r->w.write_errno = errno ? errno : EIO;
        rb_sim_destroy(sim);
        return RB_OK;
    }
    progress_begin(&prog.bar, "simulate");
    /* Not over rows that go to the same terminal. */
    prog.shown = !r->a->quiet && !(r->to_stdout && isatty(STDOUT_FILENO));
    r->w.last_flush = *start;
    r->w.step = r->j.m.options.step;
    atomic_file_catch_interrupts(1);
    st = rb_sim_run(sim, on_sample, &r->w, on_progress, &prog, &r->err);
    r->ran = 1;
    progress_end(&prog.bar);
    rb_sim_get_stats(sim, &r->stats);
    rb_sim_destroy(sim);
    if (!r->w.write_errno && (fflush(r->w.out) != 0 || ferror(r->w.out)))
        r->w.write_errno = errno ? errno : EIO;
    if (st == RB_ERR_CANCELLED && atomic_file_interrupted())
        r->stats.t_reached = r->w.last_t;
    return st;
}

/* The run stopped early (the integrator, or a signal): keeps what was computed, under names
 * that say it is incomplete; one line says when and why and where the results are. */
static int keep_stopped(sim_run *r, rb_status st)
{
    sim_args *a = r->a;
    char where[1400] = "", why[512], title[256], reason[RB_ERROR_MESSAGE_SIZE];
    char *partial_plot = a->plot ? outputs_partial_name(a->plot, 1) : NULL;
    int sig = atomic_file_interrupted();
    int streamed = r->to_stdout || !atomic_file_replaces(r->file), kept;

    if (r->plot) { /* drawn below under its own partial name, if at all */
        outputs_forget(&r->j.out, r->plot);
        atomic_file_abort(r->plot);
        r->plot = NULL;
    }
    if (r->mat_tmp && table_csv_to_mat(r->mat_tmp, r->file, why, sizeof why) != 0)
        cli_fail("%s", why); /* the partial MAT file is then empty */
    kept = outputs_keep_partial(&r->j.out, where, sizeof where);
    if (r->to_stdout)
        snprintf(where, sizeof where, "partial results on standard output");
    else if (streamed)
        snprintf(where, sizeof where, "partial results written to %s", a->output);
    r->file = NULL;
    if (partial_plot && (kept || streamed) && r->w.rows > 0) {
        atomic_file *plot = atomic_file_open(partial_plot, why, sizeof why);
        plot_time_info info = {title, r->j.m.options.duration, r->j.m.options.atol, 1,
                               r->stats.t_reached};
        plot_title(title, sizeof title, a->cmd.model_path, &r->j.m.options, &r->j.m.params);
        if (!plot || plot_time(plot, &r->trace, &info, why, sizeof why) != 0) {
            atomic_file_abort(plot);
            cli_fail("%s", why);
        } else if (cli_commit(&plot) == 0) {
            snprintf(where + strlen(where), sizeof where - strlen(where), "%s%s",
                     r->to_stdout ? ", plot in " : " and ", partial_plot);
        }
    }
    free(partial_plot);
    fflush(stdout);
    if (sig)
        fprintf(stderr, "rotbeam: simulation interrupted (%s) at t = %.9g s; %s\n",
                sig == SIGINT ? "SIGINT" : "SIGTERM", r->stats.t_reached, where);
    else
        fprintf(stderr, "rotbeam: simulation stopped at t = %.9g s: %s; %s\n",
                r->stats.t_reached,
                r->err.message[0] ? stop_reason(&r->stats, r->err.message, reason, sizeof reason)
                                  : rb_status_text(st),
                where);
    return sig ? CLI_EXIT_INTERRUPTED : CLI_EXIT_SOLVER;
}

/* The run is complete: the plot is drawn, then every output is committed together. */
static int commit_complete(sim_run *r)
{
    char why[512], title[256];
    if (r->plot) {
        plot_time_info info = {title, r->j.m.options.duration, r->j.m.options.atol, 0, NAN};
        plot_title(title, sizeof title, r->a->cmd.model_path, &r->j.m.options, &r->j.m.params);
        if (plot_time(r->plot, &r->trace, &info, why, sizeof why) != 0)
            return cli_fail("%s", why);
    }
    if (r->mat_tmp && table_csv_to_mat(r->mat_tmp, r->file, why, sizeof why) != 0)
        return cli_fail("%s", why);
    /* Everything is written: now the files appear. */
    return outputs_commit(&r->j.out) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAILURE;
}

static int simulate(sim_args *a)
{
    sim_run r;
    struct timespec start;
    char why[512];
    rb_status st;
    int rc, stopped;

    memset(&r, 0, sizeof r);
    r.a = a;
    r.err = (rb_error){RB_OK, ""};
    r.to_stdout = !a->output || strcmp(a->output, "-") == 0;

    /* Fail before the work when the plot cannot be made at all. */
    if (a->plot && plot_check_driver(a->plot_format, why, sizeof why) != 0)
        return cli_fail("%s", why);
    /* options.torque_t/torque_v point into r.j.m.model: it is released only at the end. */
    if ((rc = job_start(&r.j, "simulate", &a->cmd, 1)) >= 0 || (rc = open_outputs(&r)) >= 0)
        goto done;

    warn_if_unstable(&r.j.m.params, &r.j.m.options, a->quiet);
    clock_gettime(CLOCK_MONOTONIC, &start);
    st = run_simulation(&r, &start);
    stopped = st == RB_ERR_SOLVER || st == RB_ERR_NONFINITE ||
              (st == RB_ERR_CANCELLED && atomic_file_interrupted());
    if (!a->quiet && r.ran)
        print_summary(&r.stats, stopped ? r.stats.t_reached : r.w.last_t, r.j.m.options.duration,
                      st == RB_OK, progress_seconds_since(&start), r.w.rows);

    if (r.w.write_errno)
        rc = r.to_stdout ? cli_fail("cannot write to standard output: %s",
                                    strerror(r.w.write_errno))
                         : cli_fail("cannot write '%s': %s", a->output, strerror(r.w.write_errno));
    else if (r.w.out_of_memory)
        rc = cli_fail("out of memory keeping the data for the plot (after %ld rows)", r.w.rows);
    else if (stopped)
        rc = keep_stopped(&r, st);
    else if (st != RB_OK)
        rc = cli_fail_lib(st, &r.err);
    else
        rc = commit_complete(&r);
done:
    job_end(&r.j, rc);
    if (r.mat_tmp)
        fclose(r.mat_tmp);
    time_trace_free(&r.trace);
    return rc;
}

static void release(sim_args *a) { cmdline_free(&a->cmd); }

CMDLINE_RUN_STEPS(sim_args, cmdline_no_init, parse, validate, simulate, release)
