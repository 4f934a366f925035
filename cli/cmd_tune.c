/*
 * rotbeam tune: controller gains that maximise the worst closed-loop damping over a list of hub
 * speeds, subject to stability at every speed (rb_tune, NLopt). The starts run in parallel
 * (OpenMP); each start is deterministic and the best is picked in start order afterwards, so the
 * output does not depend on the number of threads. Prints the tuned gains and, evaluated the same
 * way, the model's own gains; -o writes the model with the tuned gains.
 */
#include <cblas.h> /* openblas_set_num_threads */
#include <errno.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "atomic_file.h"
#include "csv.h"
#include "outputs.h"
#include "cli.h"
#include "cmdline.h"
#include "job.h"
#include "model_args.h"
#include "progress.h"

static const char usage[] =
    "Usage: rotbeam tune [MODEL.ini] --gains LIST --speeds LIST [options]\n"
    "\n"
    "Finds controller gains that maximise the worst damping of the closed loop (the\n"
    "eigenvalues of 'rotbeam stability': ideal, or the sampled-data loop when\n"
    "control.sample_time > 0) over the given hub speeds, subject to\n"
    "stability at every speed and to bounds, with NLopt's derivative-free optimisers\n"
    "from several starts. Tuning a mef.* gain turns MEF on (hub free), ppf.gain PPF.\n"
    "\n"
    "Options (--opt VALUE and --opt=VALUE both work):\n"
    "  --gains LIST        the gains to tune, comma-separated, each once: mef.g1,\n"
    "                      mef.g2, mef.g3, ppf.gain (required)\n"
    "  --speeds LIST       hub speeds [rad/s], >= 0, as for 'rotbeam modes' (required)\n"
    "  --objective O       damping (default): min over the speeds of the least damping\n"
    "                      ratio -Re/|lambda| of the K lowest non-rigid eigenvalues;\n"
    "                      decay: the same with -Re(lambda) [1/s]\n"
    "  --modes K           K, 1..1000 (default 3): the eigenvalues judged are those below\n"
    "                      the middle of the gap between the open loop's modes K and K+1\n"
    "                      (the rigid hub with MEF and the PPF filter count as modes; a\n"
    "                      real eigenvalue has zeta = 1)\n"
    "  --bounds KEY=LO:HI  bounds of a tuned gain (repeatable; LO or HI may be empty\n"
    "                      for the default). Defaults: LO = 0; HI: mef.g1 4 J w1^2,\n"
    "                      mef.g2 4 J w1 (J = I_h + I_b, w1 the first clamped\n"
    "                      frequency, largest over the speeds), mef.g3 0.99 x the\n"
    "                      ideal-loop bound (I_h + I_b)/(C_v M^-1 C_v^T) - 1,\n"
    "                      ppf.gain 0.99\n"
    "  --algorithm A       cobyla (default; stability as a constraint), bobyqa or\n"
    "                      sbplx (stability as a penalty)\n"
    "  --starts N          starts, 1..10000 (default 8): the model's gains clipped to\n"
    "                      the bounds, then a Latin hypercube drawn from the seed\n"
    "  --seed S            seed of the starts, 0..18446744073709551615 (default 1)\n"
    "  --max-evals N       evaluations per start, 1..10000000 (default 1000)\n"
    "  --xtol X            stop a start when the gains move by less than X of their\n"
    "                      bound widths, 0 < X < 1 (default 1e-6)\n"
    "  --threads N         starts run in parallel on N threads (default: OpenMP's);\n"
    "                      the result does not depend on N\n"
    "  --set SECTION.KEY=VALUE\n"
    "                      override one model key after the file; repeatable\n"
    "  -o, --output FILE   write the model with the tuned gains to FILE (a complete\n"
    "                      model file that 'rotbeam stability FILE' reads)\n"
    "  -q, --quiet         no progress bar on stderr (errors still are)\n"
    "  -h, --help          show this help\n"
    "\n"
    "Output: the problem and the bounds, the tuned gains and the objective, then per\n"
    "speed the least damping ratio of the K lowest modes, its frequency and the verdict\n"
    "for the tuned gains and for the model's own gains evaluated the same way. The\n"
    "stability constraint is max Re(lambda)/|lambda| <= 1e-7 over every eigenvalue\n"
    "(the 'unstable' verdict of 'rotbeam stability'); the tuned gains are re-checked.\n"
    "One evaluation is one eigenvalue analysis per speed.\n"
    "\n"
    "Exit status: 0 done; 1 failed (model, no stable gains within the bounds, output\n"
    "file); 2 bad command line.\n"
    "\n"
    "Example:\n"
    "  rotbeam tune examples/paper_case2_4.5.ini --gains mef.g1,mef.g2,mef.g3 \\\n"
    "      --speeds 0.3,1,3,4.5 -o tuned.ini\n";

static int run(int argc, char **argv);

const cli_command cli_cmd_tune = {"tune", run, "controller gains that maximise the closed-loop damping over speeds",
                                  usage};

typedef struct tune_args {
    cmdline cmd; /* the model file and the --set list */
    const char *output;
    const char *gains_text, *speeds_text;
    int quiet; /* -q: no progress bar */
    cmdline_list bounds; /* the --bounds arguments, in order */
    rb_tune_objective objective;
    int modes;
    rb_tune_algorithm algorithm;
    int starts;
    unsigned long long seed;
    int max_evals;
    double xtol;
    int threads; /* 0: OpenMP's default */
    /* parsed */
    int ngains;
    rb_tune_gain gain[RB_TUNE_MAX_GAINS];
    double lo[RB_TUNE_MAX_GAINS], hi[RB_TUNE_MAX_GAINS]; /* NaN: default */
    double *speeds;
    int nspeeds;
} tune_args;


/* Splits the command line into tune_args; the options with a number or a word as their value
 * are checked as they come. Returns -1 to go on, else an exit status. */
static int parse(int argc, char **argv, tune_args *a)
{
    const cmdline_option options[] = {
        {"--bounds", .list = &a->bounds},  {"-o", .value = &a->output},
        {"--output", .value = &a->output}, {"--gains", .value = &a->gains_text},
        {"--speeds", .value = &a->speeds_text},
        {"-q", .flag = &a->quiet},         {"--quiet", .flag = &a->quiet},
    };

    a->cmd.command = &cli_cmd_tune;
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i], *v = NULL;
        int m, rc = cmdline_next(&a->cmd, argc, argv, &i, options, CMDLINE_COUNT(options));
        if (rc != CMDLINE_UNKNOWN) {
            if (rc >= 0)
                return rc;
            continue;
        }
        if ((m = args_match(argc, argv, &i, "--objective", &v)) > 0) {
            static const char *const w[] = {"damping", "decay"};
            int k = args_parse_choice(v, w, 2);
            if (k < 0)
                return cli_bad_value("tune", "--objective", v, "expected damping or decay");
            a->objective = (rb_tune_objective)k;
        } else if (m == 0 && (m = args_match(argc, argv, &i, "--algorithm", &v)) > 0) {
            static const char *const w[] = {"cobyla", "bobyqa", "sbplx"};
            int k = args_parse_choice(v, w, 3);
            if (k < 0)
                return cli_bad_value("tune", "--algorithm", v, "expected cobyla, bobyqa or sbplx");
            a->algorithm = (rb_tune_algorithm)k;
        } else if (m == 0 && (m = args_match(argc, argv, &i, "--modes", &v)) > 0) {
            if (args_parse_int(v, 1, 1000, &a->modes) != 0)
                return cli_bad_value("tune", "--modes", v, "expected an integer 1..1000");
        } else if (m == 0 && (m = args_match(argc, argv, &i, "--starts", &v)) > 0) {
            if (args_parse_int(v, 1, 10000, &a->starts) != 0)
                return cli_bad_value("tune", "--starts", v, "expected an integer 1..10000");
        } else if (m == 0 && (m = args_match(argc, argv, &i, "--max-evals", &v)) > 0) {
            if (args_parse_int(v, 1, 10000000, &a->max_evals) != 0)
                return cli_bad_value("tune", "--max-evals", v, "expected an integer 1..10000000");
        } else if (m == 0 && (m = args_match(argc, argv, &i, "--threads", &v)) > 0) {
            if (args_parse_int(v, 1, 1024, &a->threads) != 0)
                return cli_bad_value("tune", "--threads", v, "expected an integer 1..1024");
        } else if (m == 0 && (m = args_match(argc, argv, &i, "--xtol", &v)) > 0) {
            if (args_parse_double(v, &a->xtol) != 0 || !(a->xtol > 0 && a->xtol < 1))
                return cli_bad_value("tune", "--xtol", v, "expected a number > 0 and < 1");
        } else if (m == 0 && (m = args_match(argc, argv, &i, "--seed", &v)) > 0) {
            if (args_parse_seed(v, &a->seed) != 0)
                return cli_bad_value("tune", "--seed", v, ARGS_SEED_EXPECTED);
        }
        if (m <= 0)
            return cmdline_option_error(&cli_cmd_tune, arg, m);
    }
    return -1;
}

static int find_gain(const tune_args *a, rb_tune_gain g)
{
    for (int k = 0; k < a->ngains; k++)
        if (a->gain[k] == g)
            return k;
    return -1;
}

static int validate(tune_args *a)
{
    char why[256];
    static const char gains_expected[] =
        "expected a comma list of mef.g1, mef.g2, mef.g3, ppf.gain (each at most once)";
    int rc = cmdline_check_sets(&a->cmd, "motion.speed=0.3");
    if (rc >= 0)
        return rc;
    if (!a->gains_text)
        return cli_usage_error("tune", "--gains is required: a comma list of mef.g1, mef.g2, mef.g3, ppf.gain");
    if (!a->speeds_text)
        return cli_usage_error("tune", "--speeds is required (hub speeds [rad/s], e.g. 0.3,1,3,4.5)");
    {
        const char *p = a->gains_text;
        for (;;) {
            const char *c = strchr(p, ',');
            size_t n = c ? (size_t)(c - p) : strlen(p);
            char name[32];
            int g;
            if (n == 0 || n >= sizeof name)
                return cli_bad_value("tune", "--gains", a->gains_text, gains_expected);
            memcpy(name, p, n);
            name[n] = '\0';
            if ((g = rb_tune_gain_from_name(name)) < 0 || find_gain(a, (rb_tune_gain)g) >= 0 ||
                a->ngains >= RB_TUNE_MAX_GAINS)
                return cli_bad_value("tune", "--gains", a->gains_text, gains_expected);
            a->lo[a->ngains] = a->hi[a->ngains] = NAN;
            a->gain[a->ngains++] = (rb_tune_gain)g;
            if (!c)
                break;
            p = c + 1;
        }
    }
    if (args_parse_speeds(a->speeds_text, ARGS_MAX_SPEEDS, &a->speeds, &a->nspeeds, why, sizeof why) != 0)
        return cli_bad_value("tune", "--speeds", a->speeds_text, why);
    int bounded[RB_TUNE_MAX_GAINS] = {0};
    for (int b = 0; b < a->bounds.n; b++) {
        const char *t = a->bounds.item[b], *eq = strchr(t, '='), *colon = eq ? strchr(eq, ':') : NULL;
        static const char expected[] = "expected KEY=LO:HI with KEY one of the --gains, finite numbers, "
                                       "LO < HI (LO or HI may be empty: the default)";
        char name[32], lo[64], hi[64];
        int g, k;
        if (!eq || !colon || (size_t)(eq - t) >= sizeof name || (size_t)(colon - eq - 1) >= sizeof lo ||
            strlen(colon + 1) >= sizeof hi)
            return cli_bad_value("tune", "--bounds", t, expected);
        memcpy(name, t, (size_t)(eq - t));
        name[eq - t] = '\0';
        memcpy(lo, eq + 1, (size_t)(colon - eq - 1));
        lo[colon - eq - 1] = '\0';
        strcpy(hi, colon + 1);
        if ((g = rb_tune_gain_from_name(name)) < 0 || (k = find_gain(a, (rb_tune_gain)g)) < 0)
            return cli_bad_value("tune", "--bounds", t, expected);
        if (bounded[k]++)
            return cli_bad_value("tune", "--bounds", t, "one --bounds per gain (this gain was given before)");
        if ((*lo && args_parse_double(lo, &a->lo[k]) != 0) || (*hi && args_parse_double(hi, &a->hi[k]) != 0))
            return cli_bad_value("tune", "--bounds", t, expected);
        if (!*lo)
            a->lo[k] = NAN;
        if (!*hi)
            a->hi[k] = NAN;
        if (!isnan(a->lo[k]) && !isnan(a->hi[k]) && !(a->lo[k] < a->hi[k]))
            return cli_bad_value("tune", "--bounds", t, expected);
        if (g == RB_TUNE_PPF_GAIN && a->lo[k] < 0)
            return cli_bad_value("tune", "--bounds", t, "ppf.gain: expected LO >= 0");
    }
    if (a->output && (!*a->output || strcmp(a->output, "-") == 0))
        return cli_bad_value("tune", "-o", a->output, "expected a file name");
    return -1;
}

/* ---- the model file of -o ------------------------------------------------------------------------ */

static const char *bool_word(int b) { return b ? "true" : "false"; }

/* "key = value": the shortest number that reads back exactly (1.1, not 1.1000000000000001). */
static void put(FILE *f, const char *key, double x)
{
    char v[CSV_DOUBLE_SIZE];
    fprintf(f, "%s = %s\n", key, csv_double(v, x + 0.0));
}

static void write_model(FILE *f, const tune_args *a, const model_args *m, const rb_sim_options *o)
{
    static const char *const profiles[] = {"constant", "spinup", "torque"};
    const rb_params *p = &m->params;
    const rb_control_options *c = &o->control;
    fprintf(f, "; written by rotbeam %s tune: the model%s%s with the tuned gains", rb_version(),
            a->cmd.model_path ? " " : "", a->cmd.model_path ? a->cmd.model_path : " (built-in defaults)");
    if (a->cmd.sets.n)
        fprintf(f, " and %d --set", a->cmd.sets.n);
    fprintf(f, ";\n; every key written out. Tuned: ");
    for (int k = 0; k < a->ngains; k++)
        fprintf(f, "%s%s", k ? ", " : "", rb_tune_gain_name(a->gain[k]));
    fprintf(f, " (speeds %s)\n", a->speeds_text);
    if (o->torque_t)
        fprintf(f, "; note: the torque table of motion.torque_file is not carried over\n");
    fputs("\n[beam]\n", f);
    if (p->sections.n > 0) { /* the table itself stays in its file; the absolute path points at it */
        fprintf(f, "properties = %s\n", m->properties_path);
    } else {
        put(f, "density", p->beam.density);
        put(f, "youngs_modulus", p->beam.youngs_modulus);
        put(f, "area", p->beam.area);
        put(f, "second_moment", p->beam.second_moment);
    }
    put(f, "length", p->beam.length);
    put(f, "damping_mass", p->damping_mass);
    put(f, "damping_stiffness", p->damping_stiffness);
    fputs("\n[hub]\n", f);
    put(f, "inertia", p->hub.inertia);
    put(f, "radius", p->hub.radius);
    fprintf(f, "\n[mesh]\nelements = %d\nat_stations = %s\n", p->elements, bool_word(p->mesh_at_stations));
    fputs("\n[tip]\n", f);
    put(f, "mass", p->tip.mass);
    put(f, "inertia", p->tip.inertia);
    fprintf(f, "\n[model]\ntype = %s\n", model_args_type_name(o->model));
    fprintf(f, "\n[motion]\nprofile = %s\n", profiles[o->profile]);
    put(f, "speed", o->speed);
    put(f, "spinup_time", o->spinup_time);
    put(f, "torque", o->torque);
    fputs("\n[initial]\n", f);
    put(f, "tip_deflection", o->tip_deflection);
    fputs("\n[solver]\n", f);
    put(f, "rtol", o->rtol);
    put(f, "atol", o->atol);
    fprintf(f, "max_steps = %ld\n", o->max_steps > 0 ? o->max_steps : (long)RB_DEFAULT_MAX_STEPS);
    fprintf(f, "method = %s\n", o->method == RB_METHOD_BDF ? "bdf" : "radau");
    fputs("\n[output]\n", f);
    put(f, "duration", o->duration);
    put(f, "step", o->step);
    fprintf(f, "\n[ppf]\nenabled = %s\n", bool_word(c->ppf_enabled));
    put(f, "gain", c->ppf_gain);
    put(f, "damping", c->ppf_damping);
    put(f, "frequency", c->ppf_frequency);
    put(f, "patch_length", c->ppf_patch_length);
    fprintf(f, "\n[mef]\nenabled = %s\n", bool_word(c->mef_enabled));
    put(f, "g1", c->mef_g1);
    put(f, "g2", c->mef_g2);
    put(f, "g3", c->mef_g3);
    fputs("\n[control]\n", f);
    put(f, "sample_time", c->sample_time);
    put(f, "delay", c->delay);
}

/* ---- the work ---------------------------------------------------------------------------------- */

typedef struct start_job {
    rb_tune_result r;
    rb_status st;
    rb_error err;
} start_job;

static void print_gain_row(const char *label, const tune_args *a, const double *g)
{
    printf("  %-16s", label);
    for (int k = 0; k < a->ngains; k++)
        printf("  %s = %-12.6g", rb_tune_gain_name(a->gain[k]), g[k]);
    printf("\n");
}

/* The tuner for the model m with the options of a, prepared. */
static rb_status make_tuner(const tune_args *a, const model_args *m, rb_tune **t, rb_error *err)
{
    rb_status st;
    if ((st = rb_tune_create(&m->params, &m->options, t, err)) != RB_OK)
        return st;
    for (int k = 0; k < a->ngains; k++) {
        if ((st = rb_tune_add_gain(*t, a->gain[k], err)) != RB_OK)
            return st;
        if ((!isnan(a->lo[k]) || !isnan(a->hi[k])) &&
            (st = rb_tune_set_bounds(*t, a->gain[k], a->lo[k], a->hi[k], err)) != RB_OK)
            return st;
    }
    if ((st = rb_tune_set_speeds(*t, a->speeds, a->nspeeds, err)) != RB_OK ||
        (st = rb_tune_set_objective(*t, a->objective, a->modes, err)) != RB_OK ||
        (st = rb_tune_set_algorithm(*t, a->algorithm, err)) != RB_OK ||
        (st = rb_tune_set_starts(*t, a->starts, a->seed, err)) != RB_OK ||
        (st = rb_tune_set_stopping(*t, a->xtol, a->max_evals, err)) != RB_OK)
        return st;
    return rb_tune_prepare(*t, err);
}

/* What the tuning found, and both gain sets evaluated the same way. */
typedef struct tune_outcome {
    rb_tune_result best;
    double own[RB_TUNE_MAX_GAINS]; /* the model's own gains */
    rb_tune_eval et, em;           /* tuned, own */
    rb_tune_speed_eval *ev_t, *ev_m; /* per speed */
    double edge, edge_speed;       /* a merger of two judged roots at the optimum */
} tune_outcome;

/* Every start (in parallel, a progress bar), then the best in start order. 0, or an exit status
   (reported). */
static int run_starts(const tune_args *a, rb_tune *t, rb_tune_result *best)
{
    start_job *jobs = calloc((size_t)a->starts, sizeof *jobs);
    rb_tune_result *results = malloc((size_t)a->starts * sizeof *results);
    rb_error err = {RB_OK, ""};
    rb_status st = RB_OK;
    int rc = 0, done_starts = 0;
    progress bar;

    if (!jobs || !results) {
        free(jobs);
        free(results);
        return cli_fail("out of memory");
    }
    openblas_set_num_threads(1); /* the parallelism is over the starts */
    if (a->threads > 0)
        omp_set_num_threads(a->threads);
    progress_begin(&bar, "tune");
    if (a->quiet)
        bar.enabled = 0;
#pragma omp parallel for schedule(dynamic, 1)
    for (int k = 0; k < a->starts; k++) {
        jobs[k].err.status = RB_OK;
        jobs[k].err.message[0] = '\0';
        jobs[k].st = rb_tune_run_start(t, k, &jobs[k].r, &jobs[k].err);
#pragma omp critical(rotbeam_tune_progress)
        {
            done_starts++;
            progress_update(&bar, (double)done_starts / a->starts);
        }
    }
    progress_end(&bar);
    for (int k = 0; k < a->starts && !rc; k++) {
        if (jobs[k].st != RB_OK)
            rc = cli_fail_lib(jobs[k].st, &jobs[k].err);
        results[k] = jobs[k].r;
    }
    if (!rc && (st = rb_tune_pick(t, results, a->starts, best, &err)) != RB_OK)
        rc = cli_fail_lib(st, &err);
    free(jobs);
    free(results);
    return rc;
}

/* The value of gain g in the control options c. */
static double gain_of(const rb_control_options *c, rb_tune_gain g)
{
    return g == RB_TUNE_MEF_G1 ? c->mef_g1 : g == RB_TUNE_MEF_G2 ? c->mef_g2 : g == RB_TUNE_MEF_G3 ? c->mef_g3 : c->ppf_gain;
}

/* The tuned and the model's gains evaluated at every speed, and the edge check. 0, or an exit
   status (reported). */
static int evaluate(const tune_args *a, const model_args *m, rb_tune *t, tune_outcome *r)
{
    rb_error err = {RB_OK, ""};
    rb_status st;

    r->ev_t = calloc((size_t)a->nspeeds, sizeof *r->ev_t);
    r->ev_m = calloc((size_t)a->nspeeds, sizeof *r->ev_m);
    if (!r->ev_t || !r->ev_m)
        return cli_fail("out of memory");
    for (int k = 0; k < a->ngains; k++)
        r->own[k] = gain_of(&m->options.control, a->gain[k]);
    r->edge = INFINITY;
    r->edge_speed = NAN;
    if ((st = rb_tune_evaluate(t, r->best.gains, &r->et, r->ev_t, &err)) != RB_OK ||
        (st = rb_tune_evaluate(t, r->own, &r->em, r->ev_m, &err)) != RB_OK ||
        (st = rb_tune_edge(t, r->best.gains, &r->edge, &r->edge_speed, &err)) != RB_OK)
        return cli_fail_lib(st, &err);
    return 0;
}

/* The model's options with the controllers of the tuned gains enabled. */
static rb_sim_options tuned_controllers(const tune_args *a, const model_args *m)
{
    rb_sim_options ot = m->options;
    for (int k = 0; k < a->ngains; k++) {
        if (a->gain[k] != RB_TUNE_PPF_GAIN)
            ot.control.mef_enabled = 1;
        else
            ot.control.ppf_enabled = 1;
    }
    return ot;
}

/* The report's first part: the problem (model, objective, algorithm, bounds). */
static void print_problem(const tune_args *a, const model_args *m, const rb_sim_options *ot, const rb_tune *t)
{
    const rb_control_options *c = &ot->control;
    printf("rotbeam tune: %d gain%s at %d speed%s (%s rad/s)\n", a->ngains, a->ngains > 1 ? "s" : "",
           a->nspeeds, a->nspeeds > 1 ? "s" : "", a->speeds_text);
    printf("model: %s, %d elements; PPF %s", model_args_type_name(ot->model), m->params.elements,
           c->ppf_enabled ? "on" : "off");
    if (c->ppf_enabled)
        printf(" (filter %g rad/s, damping %g, patch 0 .. %g m)", c->ppf_frequency, c->ppf_damping,
               c->ppf_patch_length);
    printf("; MEF %s\n", c->mef_enabled ? "on (hub free)" : "off");
    printf("objective: %s = min over the speeds of the least %s of the non-rigid closed-loop\n"
           "  eigenvalues below the cut-off of the open loop's %d lowest modes (rigid hub and PPF filter\n"
           "  counted); constraint: Re(lambda) <= 1e-7 |lambda| for every eigenvalue\n",
           rb_tune_objective_name(a->objective),
           a->objective == RB_TUNE_DECAY ? "decay rate -Re(lambda) [1/s]" : "damping ratio -Re/|lambda|",
           a->modes);
    printf("algorithm: %s, %d start%s (seed %llu), xtol %g, at most %d evaluations per start\n",
           rb_tune_algorithm_name(a->algorithm), a->starts, a->starts > 1 ? "s" : "", a->seed, a->xtol,
           a->max_evals);
    printf("bounds:\n");
    for (int k = 0; k < a->ngains; k++) {
        double lo, hi;
        rb_tune_get_gain(t, k, NULL, &lo, &hi);
        printf("  %-9s %12.6g .. %-12.6g%s\n", rb_tune_gain_name(a->gain[k]), lo, hi,
               isnan(a->lo[k]) && isnan(a->hi[k]) ? "  (default)"
               : isnan(a->lo[k]) || isnan(a->hi[k]) ? "  (one side default)"
                                                    : "");
    }
    printf("\n");
}

/* The report's second part: the gains, the objective per speed, the verdict and the edge check. */
static void print_outcome(const tune_args *a, const tune_outcome *r)
{
    const char *unit = a->objective == RB_TUNE_DECAY ? " 1/s" : "";
    const char *what = a->objective == RB_TUNE_DECAY ? "decay" : "zeta";
    printf("tuned gains (start %d of %d, NLopt %s; %d evaluations in all):\n", r->best.start + 1, a->starts,
           r->best.nlopt_result_name, r->best.evaluations);
    print_gain_row("tuned", a, r->best.gains);
    print_gain_row("model's gains", a, r->own);
    printf("objective (%s): tuned %.6g%s, model's gains %.6g%s\n", rb_tune_objective_name(a->objective),
           r->et.objective, unit, r->em.objective, unit);
    printf("\n");
    printf("  %13s | %-37s | %-37s\n", "", "tuned gains", "model's gains");
    printf("  %13s | %10s %12s %12s  | %10s %12s %12s\n", "speed [rad/s]", what, "at [rad/s]", "verdict", what,
           "at [rad/s]", "verdict");
    for (int s = 0; s < a->nspeeds; s++) {
        const rb_tune_speed_eval *t = &r->ev_t[s], *m = &r->ev_m[s];
        const double ft = a->objective == RB_TUNE_DECAY ? t->decay : t->damping;
        const double fm = a->objective == RB_TUNE_DECAY ? m->decay : m->damping;
        printf("  %13g | %10.4g %12.5g %12s  | %10.4g %12.5g %12s\n", a->speeds[s], ft + 0.0, t->frequency,
               rb_verdict_name(t->verdict), fm + 0.0, m->frequency, rb_verdict_name(m->verdict));
    }
    printf("  (zeta/decay: of the least damped of the %d lowest non-rigid eigenvalues; 'marginal':\n"
           "  eigenvalues on the imaginary axis, e.g. undamped high modes or the rigid hub)\n",
           a->modes);
    printf("verdict with the tuned gains: %s at every speed\n",
           r->et.verdict == RB_STABLE ? "stable" : "not unstable (stable or marginal)");
    if (r->edge < RB_TUNE_EDGE_SEPARATION)
        printf("fragile design: at %g rad/s two judged closed-loop eigenvalues nearly coincide (relative "
               "separation %.3g < %g): the optimum sits where two roots merge, and the damping there changes "
               "like the square root of a gain change\n",
               r->edge_speed, r->edge, RB_TUNE_EDGE_SEPARATION);
    else
        printf("edge check: no two judged eigenvalues closer than %.3g relative (a merger of two roots, "
               "a fragile optimum, is reported below %g)\n",
               r->edge, RB_TUNE_EDGE_SEPARATION);
}

/* -o: the model with the tuned gains, committed. 0, or an exit status (reported). */
static int write_tuned(const tune_args *a, job *j, atomic_file *file, rb_sim_options ot, const double *gains)
{
    int rc;
    for (int k = 0; k < a->ngains; k++) {
        switch (a->gain[k]) {
        case RB_TUNE_MEF_G1: ot.control.mef_g1 = gains[k]; break;
        case RB_TUNE_MEF_G2: ot.control.mef_g2 = gains[k]; break;
        case RB_TUNE_MEF_G3: ot.control.mef_g3 = gains[k]; break;
        case RB_TUNE_PPF_GAIN: ot.control.ppf_gain = gains[k]; break;
        }
    }
    write_model(atomic_file_stream(file), a, &j->m, &ot);
    if ((rc = job_commit(j)) == 0)
        printf("wrote %s\n", a->output);
    return rc;
}

/* The model, the output (checked before the work), the starts, the evaluation, the report, -o. */
static int tune(tune_args *a)
{
    rb_error err = {RB_OK, ""};
    rb_status st;
    rb_tune *t = NULL;
    atomic_file *file = NULL;
    tune_outcome r;
    int rc;
    job j;

    memset(&r, 0, sizeof r);
    if ((rc = job_start(&j, "tune", &a->cmd, 1)) < 0 &&
        (!a->output || (file = job_open(&j, "-o", a->output, NULL, &rc)))) {
        if ((st = make_tuner(a, &j.m, &t, &err)) != RB_OK)
            rc = cli_fail_lib(st, &err);
        else if ((rc = run_starts(a, t, &r.best)) == 0 && (rc = evaluate(a, &j.m, t, &r)) == 0) {
            const rb_sim_options ot = tuned_controllers(a, &j.m);
            print_problem(a, &j.m, &ot, t);
            print_outcome(a, &r);
            rc = file ? write_tuned(a, &j, file, ot, r.best.gains) : 0;
            if (rc == 0)
                rc = cli_flush_stdout();
        }
    }
    free(r.ev_t);
    free(r.ev_m);
    rb_tune_destroy(t);
    return job_end(&j, rc);
}

static void init(tune_args *a)
{
    a->objective = RB_TUNE_DAMPING;
    a->modes = RB_TUNE_DEFAULT_MODES;
    a->algorithm = RB_TUNE_COBYLA;
    a->starts = RB_TUNE_DEFAULT_STARTS;
    a->seed = RB_TUNE_DEFAULT_SEED;
    a->max_evals = RB_TUNE_DEFAULT_MAX_EVALS;
    a->xtol = RB_TUNE_DEFAULT_XTOL_REL;
}

static void release(tune_args *a)
{
    cmdline_free(&a->cmd);
    free(a->bounds.item);
    free(a->speeds);
}

CMDLINE_RUN_STEPS(tune_args, init, parse, validate, tune, release)
