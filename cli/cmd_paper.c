/*
 * rotbeam paper: the study of Section 4.2 of Yang, Jiang & Chen (2004) — natural frequencies at
 * rest and at the hub speeds, and per speed case 1 (PPF only, prescribed speed) against case 2
 * (PPF + MEF, hub free), their closed-loop stability, case 2b (the largest stable g3) where
 * case 2 is unstable, and a case "tuned" with the MEF gains of rb_tune — on the paper's Table 1
 * system, or on the user's model (MODEL.ini, --set, --speeds). The study is the library's
 * (rb_paper_*, src/study/); this file parses the command line, runs the study's steps in
 * parallel (OpenMP: the speeds, then the runs), shows the progress, and writes the tables, CSV
 * files, figures and README.txt (paper_report.c), all committed together.
 */
#include <cblas.h> /* openblas_set_num_threads */
#include <errno.h>
#include <math.h>
#include <omp.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "args.h"
#include "atomic_file.h"
#include "cli.h"
#include "cmdline.h"
#include "job.h"
#include "dirs.h"
#include "model_args.h"
#include "outputs.h"
#include "paper_report.h"
#include "plot_common.h"
#include "plot_paper.h"
#include "progress.h"

#define DEFAULT_DIR "out/paper"
#define PAPER_ELEMENTS 10 /* mesh of the paper's study (a node at the patch end L/10) */
#define INSET_END 5.0     /* [s] the second panel of a figure: the transient */

/* The help is longer than the 4095 characters C guarantees for a literal; gcc and clang take
 * any length. */
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Woverlength-strings"
#endif
static const char usage[] =
    "Usage: rotbeam paper [MODEL.ini] [-o DIR] [--set SECTION.KEY=VALUE] [--speeds LIST]\n"
    "                     [--quiet]\n"
    "\n"
    "Regenerates the study of Section 4.2 of Yang, Jiang & Chen (J. Sound Vib. 274,\n"
    "2004) on the paper's Table 1 system, with the simplified model (Eqs. 47-48):\n"
    "\n"
    "  - natural frequencies (5 modes, clamped and free hub) at rest and at the hub\n"
    "    speeds 0.3, 1, 3 and 4.5 rad/s;\n"
    "  - for each speed, case 1 = PPF only with the hub at the prescribed constant\n"
    "    speed, against case 2 = PPF + MEF with the hub free about the constant\n"
    "    reference speed and the MEF gains (g1, g2, g3) of Figs. 3-6: (90, 30, 30),\n"
    "    (80, 25, 30), (70, 25, 25), (15, 15, 10). PPF: xi_f = 0.02, omega_f = 4.30\n"
    "    rad/s, gain 1.0, piezo patch 0 .. L/10;\n"
    "  - the closed-loop eigenvalues of every case (verdict, least damping ratio).\n"
    "    Where the paper's gains make the ideal loop unstable this is said plainly;\n"
    "    case 2 is still run (it diverges: its rows up to the stop are kept), and a\n"
    "    case 2b with the same g1, g2 and g3 = 0.99 x the largest stable g3 is added;\n"
    "  - per speed, a case 'tuned': the MEF gains of 'rotbeam tune' at that speed\n"
    "    (least damping of the 3 lowest modes, 4 starts), compared with the paper's.\n"
    "\n"
    "Every run: 10 mm initial tip deflection (a static pluck), 40 s, output every\n"
    "0.01 s, rtol 1e-6, atol 1e-8, 10 elements (a node at the patch end). A run\n"
    "counts as diverged when the integrator stops or |tip deflection| exceeds the\n"
    "beam length. The frequency table uses 40 elements; frequencies.csv also gives\n"
    "the 10-element values of the simulated model. The simulations run in parallel\n"
    "(OpenMP: OMP_NUM_THREADS sets the number of threads).\n"
    "\n"
    "Your own beam: with MODEL.ini, --set or --speeds the study runs on the model\n"
    "(defaults, the file, then each --set): its beam, hub, mesh.elements (a node at\n"
    "the patch end), damping, ppf.* (PPF on in every case), control.sample_time and\n"
    "delay; case 2 takes mef.g1, g2, g3 at every speed. Always the simplified model\n"
    "and the study's run settings; frequencies on max(40, mesh.elements) elements.\n"
    "\n"
    "Options:\n"
    "  -o, --output DIR   write the files to DIR (default out/paper; made if missing)\n"
    "  --set SECTION.KEY=VALUE\n"
    "                     override one model key after the file; repeatable\n"
    "  --speeds LIST      hub speeds [rad/s] of the study, 1 to 8 (a,b,c or\n"
    "                     start:step:stop; default 0.3,1,3,4.5)\n"
    "  -q, --quiet        no progress bar and no timings on stderr (errors still are)\n"
    "  -h, --help         show this help\n"
    "\n"
    "Files in DIR (all appear together, complete, or none; a column with a unit\n"
    "has a name ending in that unit, docs/columns.md):\n"
    "  frequencies.csv    hub,speed_rad_s,mode,frequency_rad_s,frequency_hz,\n"
    "                     frequency_sim_mesh_rad_s\n"
    "  speed_0.3.csv ...  t_s,tip_case1_mm,tip_case2_mm[,tip_case2b_mm],\n"
    "                     tip_casetuned_mm; the cells of a run after it stopped\n"
    "                     are empty\n"
    "  fig3_speed_0.3.png, fig4_speed_1.png, fig5_speed_3.png, fig6_speed_4.5.png\n"
    "                     (a model: tip_speed_<S>.png) tip deflection, 0-40 s and\n"
    "                     0-5 s panels; case 1 dashed, 2 solid, 2b long dashes,\n"
    "                     tuned dash-dotted, each with markers (for greyscale)\n"
    "  summary.csv        per speed and case: gains, verdict, least damping ratio\n"
    "                     (all modes, and of the 3 lowest), effective hub inertia;\n"
    "                     over 30-40 s max |tip|, mean tip and the oscillation about\n"
    "                     the drift (half the peak-to-peak of tip minus its least-\n"
    "                     squares line); run = complete, diverged or stopped\n"
    "                     (numbers of a stopped run: empty cells); after an\n"
    "                     interrupt also cancelled or not run\n"
    "  README.txt         the set-up and the findings in words\n"
    "\n"
    "SIGINT or SIGTERM (Ctrl-C) stops the study at its next step (the running\n"
    "simulations are cancelled, a tuning stops after its current start)\n"
    "and keeps what was computed under partial names, never over the files of a\n"
    "complete study: frequencies.csv.partial once the frequencies are done; once the\n"
    "simulations have started also summary.csv.partial (every case; run =\n"
    "cancelled, with stopped_at_s the last time kept, or not run),\n"
    "speed_<S>.csv.partial (the rows computed; empty cells for the rest) and the\n"
    "figures as <NAME>.partial.png; README.txt.partial only when every run had\n"
    "finished; the other .partial files of the study's names (an earlier\n"
    "interrupted study's) are removed. One line on stderr says what was kept where.\n"
    "A complete study removes the stale .partial files of its own file names.\n"
    "\n"
    "Exit status: 0 the study completed (unstable cases are a finding); 1 a real\n"
    "error (cannot write, bad model, library failure, a run stopped although its\n"
    "loop is stable); 2 bad command line; 130 SIGINT/SIGTERM (partial results kept).\n"
    "\n"
    "Examples:\n"
    "  rotbeam paper -o out/paper\n"
    "  rotbeam paper examples/paper_case2_4.5.ini --speeds 1,4.5 -o out/mine\n";
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

static int run(int argc, char **argv);

const cli_command cli_cmd_paper = {
    "paper", run, "the paper's study: frequencies, PPF vs PPF + MEF at 4 speeds, figures", usage};

typedef struct paper_args {
    cmdline cmd; /* the model file and the --set list */
    const char *dir;
    const char *speeds_text;
    double speeds[RB_PAPER_MAX_SPEEDS];
    int nspeeds; /* 0: no --speeds */
    int quiet;
    model_args model; /* loaded when a model is given */
    int have_model;
    char system[4200];
} paper_args;

typedef int (*file_writer)(FILE *f, void *ctx);

static char *join(const char *dir, const char *name)
{
    size_t nd = strlen(dir), nn = strlen(name);
    int slash = nd > 0 && dir[nd - 1] != '/';
    char *s = malloc(nd + (size_t)slash + nn + 1);
    if (s) {
        memcpy(s, dir, nd);
        if (slash)
            s[nd] = '/';
        memcpy(s + nd + (size_t)slash, name, nn + 1);
    }
    return s;
}

/* DIR/NAME as one of the outputs `o`, with its partial name (NAME.partial, or NAME.partial.png
 * for a figure, as simulate's): kept under it when the study is interrupted, and a stale one of
 * an earlier run removed when the study completes. NULL (reported) when it cannot be opened. */
static atomic_file *open_output(outputs *o, const char *path, int figure)
{
    char *partial = outputs_partial_name(path, figure);
    atomic_file *f = NULL;
    int why;
    if (!partial)
        cli_fail("out of memory");
    else
        f = outputs_open(o, "--dir", path, partial, &why);
    free(partial);
    return f;
}

/* Writes DIR/NAME as one of the outputs `o` (committed with the others). 0, or -1 (reported). */
static int write_file(outputs *o, const char *dir, const char *name, file_writer w, void *ctx)
{
    char *path = join(dir, name);
    atomic_file *f;
    int rc = -1;

    if (!path)
        return cli_fail("out of memory");
    if (!(f = open_output(o, path, 0)))
        rc = -1;
    else if (w(atomic_file_stream(f), ctx) != 0 || ferror(atomic_file_stream(f)))
        cli_fail("cannot write '%s': %s", path, strerror(errno ? errno : EIO));
    else
        rc = 0;
    free(path);
    return rc;
}

/* ---- the figures -------------------------------------------------------------------------- */

static const paper_style case_style[RB_PAPER_KINDS] = {PAPER_DASHED, PAPER_SOLID, PAPER_OTHER, PAPER_TUNED};
static const char *const case_short[RB_PAPER_KINDS] = {"case 1", "case 2", "case 2b", "tuned"};

static void curve_label(const paper_study *s, const rb_paper_case *c, char *buf, size_t n)
{
    const rb_control_options *co = &c->options.control;
    const char *who = s->is_paper ? "paper" : "model";
    if (c->kind == RB_PAPER_CASE_1)
        snprintf(buf, n, "case 1: PPF only (#gc#df#u = %g, #gw#df#u = %.2f rad/s, gain %.1f), prescribed hub speed",
                 co->ppf_damping, co->ppf_frequency, co->ppf_gain);
    else if (c->kind == RB_PAPER_CASE_2)
        snprintf(buf, n, "case 2: PPF + MEF (%s: g#d1#u = %g, g#d2#u = %g, g#d3#u = %g), free hub%s", who,
                 co->mef_g1, co->mef_g2, co->mef_g3,
                 c->diverged ? " #[0x2014] case 2 diverges (unstable ideal loop)" : "");
    else if (c->kind == RB_PAPER_CASE_2B)
        snprintf(buf, n,
                 "case 2b: PPF + MEF (g#d1#u = %g, g#d2#u = %g, g#d3#u = %.4g = %g #[0x00d7] largest stable "
                 "g#d3#u), free hub",
                 co->mef_g1, co->mef_g2, co->mef_g3, s->o.g3_margin);
    else
        snprintf(buf, n,
                 "tuned: PPF + MEF (rotbeam tune: g#d1#u = %.4g, g#d2#u = %.4g, g#d3#u = %.4g), free hub",
                 co->mef_g1, co->mef_g2, co->mef_g3);
    if (c->cancelled)
        snprintf(buf + strlen(buf), n - strlen(buf), " #[0x2014] cancelled at t = %.3g s (interrupted)", c->t_stop);
}

/* The figure's name: fig3_speed_0.3.png (the paper's figure numbers) or tip_speed_2.png. */
static void figure_name(const paper_study *s, int is, char *buf, size_t n)
{
    char sp[32];
    paper_speed_text(sp, sizeof sp, s->o.speeds[is].speed);
    if (s->o.speeds[is].figure > 0)
        snprintf(buf, n, "fig%d_speed_%s.png", s->o.speeds[is].figure, sp);
    else
        snprintf(buf, n, "tip_speed_%s.png", sp);
}

/* Room for the names of a study's files: frequencies.csv, summary.csv, README.txt and each
   speed's CSV and figure. */
#define STUDY_FILES (3 + 2 * RB_PAPER_MAX_SPEEDS)
#define STUDY_NAME_SIZE 64

/* The names of the study's files in DIR, into names; returns how many. */
static int study_file_names(const paper_study *s, char names[STUDY_FILES][STUDY_NAME_SIZE])
{
    char sp[32];
    int n = 0;
    snprintf(names[n++], STUDY_NAME_SIZE, "frequencies.csv");
    snprintf(names[n++], STUDY_NAME_SIZE, "summary.csv");
    snprintf(names[n++], STUDY_NAME_SIZE, "README.txt");
    for (int is = 0; is < s->o.nspeeds; is++) {
        paper_speed_text(sp, sizeof sp, s->o.speeds[is].speed);
        snprintf(names[n++], STUDY_NAME_SIZE, "speed_%s.csv", sp);
        figure_name(s, is, names[n++], STUDY_NAME_SIZE);
    }
    return n;
}

/* Opens and abandons every file of the study in DIR: a directory that cannot take them (or a
 * name that is a directory, or one of the job's inputs) fails before the study. 0, or -1
 * (reported). */
static int probe_outputs(const char *dir, const job *j, const paper_study *s)
{
    char names[STUDY_FILES][STUDY_NAME_SIZE];
    const int n = study_file_names(s, names);
    outputs o;
    int rc = 0, why;
    outputs_init(&o, "paper");
    for (int k = 0; k < j->out.ninputs; k++)
        outputs_input(&o, j->out.input_what[k], j->out.input[k]);
    for (int k = 0; k < n && rc == 0; k++) {
        char *path = join(dir, names[k]);
        if (!path)
            rc = cli_fail("out of memory");
        else if (!outputs_open(&o, "--dir", path, NULL, &why))
            rc = -1;
        free(path);
    }
    outputs_abort(&o);
    return rc ? -1 : 0;
}

typedef struct figure_data {
    double *t, *mm[RB_PAPER_KINDS];
    long cap;
} figure_data;

/* The curves of speed is into fig (labels and mm[] of d). */
static int figure_curves(const paper_study *s, int is, figure_data *d, paper_curve *curves,
                         char labels[][320])
{
    int n = 0;
    for (int k = 0; k < RB_PAPER_KINDS; k++) {
        const rb_paper_case *c = PAPER_CASE(s, is, k);
        long rows = 0;
        const double *tip = c->used ? rb_paper_tip(s->lib, is, k, &rows) : NULL;
        if (!tip)
            continue;
        for (long r = 0; r < d->cap; r++)
            d->mm[k][r] = r < rows ? 1e3 * tip[r] : NAN;
        curve_label(s, c, labels[n], 320);
        curves[n] = (paper_curve){d->t, d->mm[k], (size_t)d->cap, case_style[k], labels[n], case_short[k],
                                  c->diverged || c->stopped};
        n++;
    }
    return n;
}

/* DIR/<figure name> (none for a speed without a run: an interrupted study). 0, or -1 (reported). */
static int write_figure(outputs *o, const char *dir, const paper_study *s, int is, figure_data *d)
{
    paper_curve curves[RB_PAPER_KINDS];
    char labels[RB_PAPER_KINDS][320], title[128], subtitle[4400], name[64], why[1200], sp[32], ctl[120];
    paper_figure fig;
    char *path;
    atomic_file *f;
    int n = figure_curves(s, is, d, curves, labels), rc;

    if (n == 0)
        return 0;
    paper_speed_text(sp, sizeof sp, s->o.speeds[is].speed);
    if (s->o.speeds[is].figure > 0)
        snprintf(title, sizeof title, "Fig. %d: tip deflection for hub speed %s rad/s", s->o.speeds[is].figure, sp);
    else
        snprintf(title, sizeof title, "Tip deflection for hub speed %s rad/s", sp);
    if (s->interrupted)
        snprintf(title + strlen(title), sizeof title - strlen(title), " (interrupted: partial results)");
    paper_controllers_text(s, ctl, sizeof ctl);
    snprintf(subtitle, sizeof subtitle, "%s, simplified model (Eqs. 47#[0x2013]48), %d elements, %g mm initial tip "
             "deflection, %s",
             s->system, s->p.elements, 1e3 * s->o.tip_deflection,
             s->o.control.sample_time > 0 ? ctl : "ideal controllers");
    fig = (paper_figure){title, subtitle, s->o.duration, curves, n, INSET_END};
    figure_name(s, is, name, sizeof name);
    if (!(path = join(dir, name)))
        return cli_fail("out of memory");
    if (!(f = open_output(o, path, 1)))
        rc = -1;
    else if (plot_paper(f, &fig, why, sizeof why) != 0)
        rc = cli_fail("%s", why) != 0 ? -1 : -1; /* cli_fail reports; -1 either way */
    else
        rc = 0;
    free(path);
    return rc;
}

/* ---- the study's steps, in parallel --------------------------------------------------------- */

/* rb_progress_fn of the steps without a progress argument (the tuning): SIGINT/SIGTERM cancel. */
static int on_cancel(void *user, double fraction)
{
    (void)user;
    (void)fraction;
    return atomic_file_interrupted() != 0;
}

/* The system and the options: the paper's (no model given) or the model's. 0, or -1 (reported). */
static int setup(paper_study *s, paper_args *a)
{
    rb_error err = {RB_OK, ""};
    rb_status st;
    s->is_paper = !a->have_model;
    s->system = a->system;
    if (s->is_paper) {
        rb_params_default(&s->p);
        s->p.elements = PAPER_ELEMENTS;
        rb_paper_options_default(&s->o, s->p.beam.length);
    } else {
        const rb_control_options *mc = &a->model.options.control;
        s->p = a->model.params;
        rb_paper_options_default(&s->o, s->p.beam.length);
        s->o.control = *mc;
        s->o.control.ppf_enabled = 1;
        s->o.method = a->model.options.method;
        s->o.max_steps = a->model.options.max_steps;
        s->o.freq_elements = s->p.elements > s->o.freq_elements ? s->p.elements : s->o.freq_elements;
        for (int is = 0; is < RB_PAPER_MAX_SPEEDS; is++)
            s->o.speeds[is] = (rb_paper_speed){s->o.speeds[is].speed, mc->mef_g1, mc->mef_g2, mc->mef_g3, 0};
    }
    if (a->nspeeds > 0) {
        s->o.nspeeds = a->nspeeds;
        for (int is = 0; is < a->nspeeds; is++)
            s->o.speeds[is].speed = a->speeds[is];
    }
    if ((st = rb_paper_create(&s->p, &s->o, &s->lib, &err)) != RB_OK)
        return cli_fail_lib(st, &err) ? -1 : -1;
    rb_paper_set_cancel(s->lib, on_cancel, NULL);
    return 0;
}

/* Steps 2 and 3, the speeds in parallel; the first failure (in speed order) is reported. After
 * SIGINT/SIGTERM no further speed starts, and a tuning under way stops after its current start
 * (on_cancel). 0, 1 interrupted, or -1 (reported). */
static int analyse_and_tune(paper_study *s, double *t_stab, double *t_tune)
{
    rb_status st[RB_PAPER_MAX_SPEEDS];
    rb_error err[RB_PAPER_MAX_SPEEDS];
    struct timespec t1;
    int ns = s->o.nspeeds;

    for (int step = 0; step < 2; step++) {
        clock_gettime(CLOCK_MONOTONIC, &t1);
#pragma omp parallel for schedule(dynamic, 1)
        for (int is = 0; is < ns; is++) {
            st[is] = RB_OK;
            if (!atomic_file_interrupted())
                st[is] = step == 0 ? rb_paper_analyse_speed(s->lib, is, &err[is])
                                   : rb_paper_tune_speed(s->lib, is, &err[is]);
        }
        if (atomic_file_interrupted())
            return 1;
        for (int is = 0; is < ns; is++)
            if (st[is] != RB_OK)
                return cli_fail_lib(st[is], &err[is]) ? -1 : -1;
        *(step == 0 ? t_stab : t_tune) = progress_seconds_since(&t1);
    }
    for (int is = 0; is < ns; is++)
        rb_paper_get_speed(s->lib, is, &s->sr[is]);
    for (int is = 0; is < ns; is++)
        for (int k = 0; k < RB_PAPER_KINDS; k++)
            rb_paper_get_case(s->lib, is, (rb_paper_kind)k, PAPER_CASE(s, is, k));
    return 0;
}

typedef struct paper_job {
    paper_study *s;
    int index; /* is * RB_PAPER_KINDS + k */
    rb_status status;
    rb_error err;
} paper_job;

/* Progress of one run into the bar of all runs (called from the worker threads). */
static int on_progress(void *user, double fraction)
{
    paper_job *j = user;
    paper_study *s = j->s;
    if (atomic_file_interrupted())
        return 1; /* SIGINT/SIGTERM: the run stops (RB_ERR_CANCELLED) */
    if (!s->show_progress)
        return 0;
#pragma omp critical(rotbeam_paper_progress)
    {
        double sum = 0;
        int n = 0;
        s->fraction[j->index] = fraction;
        for (int k = 0; k < s->o.nspeeds * RB_PAPER_KINDS; k++) {
            if (s->cases[k].used) {
                sum += s->fraction[k];
                n++;
            }
        }
        progress_update(&s->bar, n ? sum / n : 0.0);
    }
    return 0;
}

/* Step 4: the runs in parallel, the slow ones (case 1: no MEF damping of the high modes) first. */
static void simulate_all(paper_study *s, paper_job *jobs, int *njobs, double *t_sim)
{
    struct timespec t1;
    int n = 0;
    for (int k = 0; k < RB_PAPER_KINDS; k++)
        for (int is = 0; is < s->o.nspeeds; is++)
            if (PAPER_CASE(s, is, k)->used)
                jobs[n++] = (paper_job){s, is * RB_PAPER_KINDS + k, RB_OK, {RB_OK, ""}};
    *njobs = n;
    s->show_progress = s->show_progress && n > 0;
    progress_begin(&s->bar, "paper");
    clock_gettime(CLOCK_MONOTONIC, &t1);
#pragma omp parallel for schedule(dynamic, 1)
    for (int j = 0; j < n; j++) {
        int idx = jobs[j].index;
        if (atomic_file_interrupted()) /* SIGINT/SIGTERM: the runs not started stay "not run" */
            jobs[j].status = RB_ERR_CANCELLED;
        else
            jobs[j].status = rb_paper_simulate_case(s->lib, idx / RB_PAPER_KINDS,
                                                    (rb_paper_kind)(idx % RB_PAPER_KINDS), on_progress, &jobs[j],
                                                    &jobs[j].err);
#pragma omp critical(rotbeam_paper_progress)
        s->fraction[idx] = 1.0;
    }
    *t_sim = progress_seconds_since(&t1);
    progress_end(&s->bar);
    for (int idx = 0; idx < s->o.nspeeds * RB_PAPER_KINDS; idx++)
        rb_paper_get_case(s->lib, idx / RB_PAPER_KINDS, (rb_paper_kind)(idx % RB_PAPER_KINDS), &s->cases[idx]);
}

/* The first run (in case order) that failed for a reason other than a stop. 0, or -1 (reported). */
static int check_runs(const paper_study *s, const paper_job *jobs, int njobs, double *run_sum)
{
    int bad = -1;
    *run_sum = 0;
    for (int j = 0; j < njobs; j++) {
        *run_sum += s->cases[jobs[j].index].wall;
        if (jobs[j].status != RB_OK && (bad < 0 || jobs[j].index < jobs[bad].index))
            bad = j;
    }
    if (bad >= 0)
        return cli_fail_lib(jobs[bad].status, &jobs[bad].err) ? -1 : -1;
    return 0;
}

/* How far the study got: what its files can hold. */
typedef enum paper_stage {
    STAGE_NONE,        /* nothing computed */
    STAGE_FREQUENCIES, /* the natural frequencies */
    STAGE_RUNS,        /* stability and tuning of every speed; the runs started */
    STAGE_COMPLETE     /* every run ended */
} paper_stage;

/* Every file of the stage's results into `outs` (committed or kept by the caller): frequencies;
 * then summary, speed_<S>.csv and the figures; README.txt only for a complete study. 0, or -1
 * (reported). */
static int write_files(outputs *outs, const char *dir, paper_study *s, paper_stage stage)
{
    figure_data d = {NULL, {NULL}, (long)floor(s->o.duration / s->o.step + 1e-9) + 2};
    int rc = -1;
    if (!(d.t = malloc((size_t)d.cap * sizeof *d.t)))
        return cli_fail("out of memory");
    for (long r = 0; r < d.cap; r++)
        d.t[r] = paper_output_time(s, r);
    for (int k = 0; k < RB_PAPER_KINDS; k++)
        if (!(d.mm[k] = malloc((size_t)d.cap * sizeof *d.mm[k]))) {
            cli_fail("out of memory");
            goto done;
        }
    if (write_file(outs, dir, "frequencies.csv", paper_write_frequencies, s) != 0)
        goto done;
    if (stage < STAGE_RUNS) {
        rc = 0;
        goto done;
    }
    if (write_file(outs, dir, "summary.csv", paper_write_summary, s) != 0)
        goto done;
    for (int is = 0; is < s->o.nspeeds; is++) {
        char name[64], sp[32];
        paper_speed_ctx x = {s, is};
        paper_speed_text(sp, sizeof sp, s->o.speeds[is].speed);
        snprintf(name, sizeof name, "speed_%s.csv", sp);
        if (write_file(outs, dir, name, paper_write_speed, &x) != 0 || write_figure(outs, dir, s, is, &d) != 0)
            goto done;
    }
    rc = stage == STAGE_COMPLETE ? write_file(outs, dir, "README.txt", paper_write_readme, s) : 0;
done:
    free(d.t);
    for (int k = 0; k < RB_PAPER_KINDS; k++)
        free(d.mm[k]);
    return rc;
}

static void print_file_list(const paper_study *s, const char *dir)
{
    printf("Figures (tip deflection [mm] against time [s]%s):\n", s->is_paper ? ", as Figs. 3-6 of the paper" : "");
    for (int is = 0; is < s->o.nspeeds; is++) {
        char name[64];
        figure_name(s, is, name, sizeof name);
        printf("  %s%s%s\n", dir, dir[strlen(dir) - 1] == '/' ? "" : "/", name);
    }
    printf("Data: frequencies.csv, summary.csv, speed_*.csv and README.txt in %s\n", dir);
    fflush(stdout);
}

/* The run's record: how far the study got (and what it was doing), and the timings [s] of
 * frequencies, stability, tuning, simulations, run time and files, from t0. */
typedef struct paper_times {
    struct timespec t0;
    double freq, stab, tune, sim, run_sum, out;
    int njobs;
    paper_stage stage;
    const char *when; /* the step under way: "during the simulations" */
} paper_times;

/* What an interrupted study keeps, in words (after "interrupted (SIGINT) <when>: "). */
static void kept_words(const paper_study *s, const char *dir, paper_stage stage, char *buf, size_t n)
{
    int runs = 0, finished = 0, cancelled = 0;
    for (int k = 0; k < s->o.nspeeds * RB_PAPER_KINDS; k++) {
        const rb_paper_case *c = &s->cases[k];
        runs += c->used;
        finished += c->used && c->simulated && !c->cancelled;
        cancelled += c->used && c->cancelled;
    }
    if (stage == STAGE_FREQUENCIES)
        snprintf(buf, n, "the natural frequencies kept in %s%sfrequencies.csv.partial", dir,
                 dir[strlen(dir) - 1] == '/' ? "" : "/");
    else if (stage == STAGE_RUNS)
        snprintf(buf, n,
                 "%d of %d runs finished, %d cancelled, %d not run; partial results in %s: "
                 "frequencies.csv.partial, summary.csv.partial, speed_<S>.csv.partial and the figures "
                 "as <NAME>.partial.png",
                 finished, runs, cancelled, runs - finished - cancelled, dir);
    else
        snprintf(buf, n, "every run had finished; the study's files kept in %s as <NAME>.partial "
                 "(<NAME>.partial.png for a figure)", dir);
}

/* Whether `o` holds an output to be kept as `partial`. */
static int holds_partial(const outputs *o, const char *partial)
{
    for (int k = 0; k < o->n; k++)
        if (o->item[k].file && o->item[k].partial && strcmp(o->item[k].partial, partial) == 0)
            return 1;
    return 0;
}

/* Removes from DIR the partial results of the study's file names that `o` will not keep: those
 * of an earlier interrupted study would not go with the ones kept now. */
static void remove_other_partials(const outputs *o, const char *dir, const paper_study *s)
{
    char names[STUDY_FILES][STUDY_NAME_SIZE];
    const int n = study_file_names(s, names);
    for (int k = 0; k < n; k++) {
        char *path = join(dir, names[k]);
        size_t len = strlen(names[k]);
        char *partial = path ? outputs_partial_name(path, len > 4 && strcmp(names[k] + len - 4, ".png") == 0) : NULL;
        if (partial && !holds_partial(o, partial))
            (void)unlink(partial);
        free(partial);
        free(path);
    }
}

/* After SIGINT/SIGTERM: the files of what was computed (written here unless `written`) are kept
 * as NAME.partial, never over the files of a complete study, and the other NAME.partial files of
 * the study's names are removed; one line says when the study stopped and what was kept where.
 * Returns CLI_EXIT_INTERRUPTED. */
static int keep_interrupted(job *j, const char *dir, paper_study *s, const paper_times *tm, int written)
{
    char list[4096] = "", words[1400] = "nothing was computed; no file written";
    int sig = atomic_file_interrupted(), opened, kept;

    s->interrupted = 1;
    if (!written && tm->stage > STAGE_NONE && write_files(&j->out, dir, s, tm->stage) != 0) {
        outputs_abort(&j->out);
        snprintf(words, sizeof words, "the partial results could not be written (above)");
    } else if (tm->stage > STAGE_NONE) {
        opened = j->out.n;
        remove_other_partials(&j->out, dir, s);
        kept = outputs_keep_partial(&j->out, list, sizeof list);
        kept_words(s, dir, tm->stage, words, sizeof words);
        if (kept < opened) /* the reason a file was lost */
            snprintf(words + strlen(words), sizeof words - strlen(words), "; but %.1000s", list);
    }
    fflush(stdout);
    fprintf(stderr, "rotbeam: paper interrupted (%s) %s: %s\n", sig == SIGINT ? "SIGINT" : "SIGTERM", tm->when,
            words);
    return CLI_EXIT_INTERRUPTED;
}

static void print_times(const paper_times *t)
{
    fprintf(stderr,
            "rotbeam paper: frequencies %.2f s, stability %.2f s, tuning %.2f s, %d simulations "
            "%.2f s on %d %s (%.2f s of run time), files and figures %.2f s; total %.2f s\n",
            t->freq, t->stab, t->tune, t->njobs, t->sim, omp_get_max_threads(),
            omp_get_max_threads() == 1 ? "thread" : "threads", t->run_sum, t->out, progress_seconds_since(&t->t0));
}

/* Frequencies, stability, tuning and the runs, each step followed by a look for SIGINT/SIGTERM.
 * -1 to go on, else an exit status (reported; CLI_EXIT_INTERRUPTED: not yet, tm->stage says how
 * far the study got). */
static int compute(paper_study *s, paper_times *tm, paper_job *jobs)
{
    rb_error err = {RB_OK, ""};
    rb_status st;
    int rc;

    tm->when = "before the study started";
    if (atomic_file_interrupted())
        return CLI_EXIT_INTERRUPTED;
    tm->when = "during the natural frequencies";
    if ((st = rb_paper_frequencies(s->lib, &err)) != RB_OK)
        return cli_fail_lib(st, &err);
    tm->stage = STAGE_FREQUENCIES;
    paper_print_frequencies(s);
    fflush(stdout); /* what is known comes out before the longer steps (through a pipe too) */
    tm->freq = progress_seconds_since(&tm->t0);
    if (atomic_file_interrupted())
        return CLI_EXIT_INTERRUPTED;
    tm->when = "during the stability analysis and tuning";
    if ((rc = analyse_and_tune(s, &tm->stab, &tm->tune)) != 0)
        return rc > 0 ? CLI_EXIT_INTERRUPTED : CLI_EXIT_FAILURE;
    paper_tuning_lines(stdout, s);
    fflush(stdout);
    tm->stage = STAGE_RUNS;
    tm->when = "during the simulations";
    simulate_all(s, jobs, &tm->njobs, &tm->sim);
    if (atomic_file_interrupted())
        return CLI_EXIT_INTERRUPTED;
    if (check_runs(s, jobs, tm->njobs, &tm->run_sum) != 0)
        return CLI_EXIT_FAILURE;
    tm->stage = STAGE_COMPLETE;
    tm->when = "while writing the files";
    return -1;
}

/* The complete study: the tables on stdout, then every file, committed all together or none
 * (an interrupt while they are written keeps them as NAME.partial). An exit status. */
static int finish_study(job *j, const char *dir, paper_study *s, paper_times *tm, int quiet)
{
    struct timespec t1;
    int incomplete = 0;

    clock_gettime(CLOCK_MONOTONIC, &t1);
    paper_print_summary(s);
    paper_findings(stdout, s);
    printf("\n");
    fflush(stdout);
    if (write_files(&j->out, dir, s, STAGE_COMPLETE) != 0)
        return CLI_EXIT_FAILURE;
    if (atomic_file_interrupted())
        return keep_interrupted(j, dir, s, tm, 1);
    if (outputs_commit(&j->out) != 0) /* also removes stale NAME.partial files of the study */
        return CLI_EXIT_FAILURE;
    tm->out = progress_seconds_since(&t1);
    print_file_list(s, dir);
    if (!quiet)
        print_times(tm);
    for (int k = 0; k < s->o.nspeeds * RB_PAPER_KINDS; k++)
        incomplete |= s->cases[k].used && s->cases[k].stopped;
    if (incomplete)
        return cli_fail("the study is incomplete: a run stopped although its loop is not unstable (see summary.csv)");
    return CLI_EXIT_OK;
}

static int study_run(paper_args *a)
{
    paper_study *s = calloc(1, sizeof *s);
    paper_job *jobs = calloc(RB_PAPER_MAX_SPEEDS * RB_PAPER_KINDS, sizeof *jobs);
    paper_times tm = {0};
    char why[1200];
    int rc = CLI_EXIT_FAILURE;
    job j;

    (void)job_start(&j, "paper", &a->cmd, 0); /* the model is a->model (execute) */
    if (a->have_model)
        job_inputs_of(&j, a->model.model);
    /* From here SIGINT/SIGTERM stop the study at its next step or progress callback, and what
     * it computed is kept (keep_interrupted); a second one ends the process. */
    atomic_file_catch_interrupts(1);
    clock_gettime(CLOCK_MONOTONIC, &tm.t0);
    if (!s || !jobs) {
        cli_fail("out of memory");
        goto done;
    }
    /* Fail before the work when a figure cannot be made at all, or DIR or one of its files cannot be. */
    if (plot_check_driver(PLOT_FORMAT_PNG, why, sizeof why) != 0) {
        cli_fail("%s", why);
        goto done;
    }
    if (job_dir(&j, a->dir) >= 0 || setup(s, a) != 0 || probe_outputs(a->dir, &j, s) != 0)
        goto done;
    openblas_set_num_threads(1); /* the parallelism is over the speeds and the runs */
    s->show_progress = !a->quiet;
    paper_print_header(s);
    if ((rc = compute(s, &tm, jobs)) == CLI_EXIT_INTERRUPTED)
        rc = keep_interrupted(&j, a->dir, s, &tm, 0);
    else if (rc < 0)
        rc = finish_study(&j, a->dir, s, &tm, a->quiet);
done:
    job_end(&j, rc);
    if (s)
        rb_paper_destroy(s->lib);
    free(s);
    free(jobs);
    return rc;
}

/* ---- the command line --------------------------------------------------------------------- */

static void init(paper_args *a) { a->dir = DEFAULT_DIR; }

static int parse(int argc, char **argv, paper_args *a)
{
    const cmdline_option options[] = {
        {"-q", .flag = &a->quiet},       {"--quiet", .flag = &a->quiet}, {"-o", .value = &a->dir},
        {"--output", .value = &a->dir}, {"--speeds", .value = &a->speeds_text},
    };
    return cmdline_parse(&a->cmd, &cli_cmd_paper, argc, argv, options, CMDLINE_COUNT(options));
}

static int validate(paper_args *a)
{
    int rc = cmdline_check_sets(&a->cmd, "mesh.elements=20");
    if (rc >= 0)
        return rc;
    if (!*a->dir)
        return cli_usage_error("paper", "invalid value '' for -o: expected a directory");
    if (a->speeds_text) {
        double *v = NULL;
        char why[256];
        if (args_parse_speeds(a->speeds_text, RB_PAPER_MAX_SPEEDS, &v, &a->nspeeds, why, sizeof why) != 0)
            return cli_bad_value("paper", "--speeds", a->speeds_text, why);
        memcpy(a->speeds, v, (size_t)a->nspeeds * sizeof *v);
        free(v);
    }
    return -1;
}

/* Loads the model when one is given (MODEL.ini, --set or --speeds), then runs the study. */
static int execute(paper_args *a)
{
    a->have_model = a->cmd.model_path || a->cmd.sets.n > 0 || a->speeds_text;
    snprintf(a->system, sizeof a->system, "Table 1 system");
    if (a->have_model) {
        rb_error err = {RB_OK, ""};
        rb_status st = model_args_load(&a->model, a->cmd.model_path, a->cmd.sets.item, a->cmd.sets.n, &err);
        if (st != RB_OK)
            return cli_fail_lib(st, &err);
        snprintf(a->system, sizeof a->system, "model %.4000s", a->cmd.model_path ? a->cmd.model_path : "(built-in defaults)");
    }
    return study_run(a);
}

static void release(paper_args *a)
{
    if (a->have_model)
        model_args_release(&a->model);
    cmdline_free(&a->cmd);
}

CMDLINE_RUN_STEPS(paper_args, init, parse, validate, execute, release)
