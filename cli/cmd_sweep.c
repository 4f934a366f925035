/*
 * rotbeam sweep: a parameter study over the full grid of one or more --vary lists. Every case is
 * the model (file, --set list) with the case's values applied as further --set assignments; the
 * chosen metrics (natural frequencies, stability verdict and least damping, simulation peaks)
 * give one CSV row per case, in grid order. A failing case gives a row with its error message.
 *
 * With --sample N the cases are instead N random draws of the varied keys (a Latin hypercube or
 * plain Monte Carlo), all generated up front from the seed in the main thread, so that the rows
 * depend on the seed only (not on the machine or on --threads).
 *
 * The cases run in blocks of consecutive cases, the cases of a block in parallel (OpenMP); under
 * mpirun the blocks are dealt out to the MPI ranks and rank 0 writes them in order (see "the
 * study" below and sweep_mpi.h), so memory does not grow with the grid and the CSV is the same
 * text whatever the number of threads and ranks. The simulation metrics are the library's rb_run_metrics.
 */
#include <cblas.h> /* openblas_set_num_threads */
#include <errno.h>
#include <signal.h>
#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "args.h"
#include "atomic_file.h"
#include "outputs.h"
#include "cli.h"
#include "cmdline.h"
#include "job.h"
#include "csv.h"
#include "model_args.h"
#include "progress.h"
#include "vary_list.h"
#include "sweep_mpi.h"

#define MAX_OMEGA 20           /* omega1 .. omega20 */
#define MAX_VALUES ARGS_MAX_SPEEDS /* values one --vary list may produce */
#define MAX_CASES 100000000L   /* cases of the whole grid */
#define MAX_SAMPLES RB_SAMPLE_MAX /* --sample N */
#define MAX_THREADS 4096
#define BLOCK_PER_THREAD 32    /* cases of one block, per thread of the widest rank */
#define MIN_BLOCKS_PER_RANK 4  /* under MPI, smaller blocks when a study has fewer */
#define LATE_FRACTION 0.75     /* tip_max_late: over the last 25 % of output.duration */

#if defined(ROTBEAM_HAVE_MPI) && ROTBEAM_HAVE_MPI
#define SWEEP_MPI_BUILD "This build has MPI support.\n"
#else
#define SWEEP_MPI_BUILD "This build has no MPI support (build with libopenmpi-dev installed).\n"
#endif

/* The help is longer than the 4095 characters C guarantees for a literal; gcc and clang take
 * any length. */
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Woverlength-strings"
#endif
static const char usage[] =
    "Usage: rotbeam sweep [MODEL.ini] --vary KEY=LIST [--vary ...] --metrics LIST [options]\n"
    "       rotbeam sweep [MODEL.ini] --sample N [--seed S] [--design lhs|mc]\n"
    "           --vary KEY=DIST [--vary ...] --metrics LIST [options]\n"
    "\n"
    "A parameter study: every combination of the --vary values (the full grid; the\n"
    "last --vary key varies fastest) is one case, the model of MODEL.ini and the\n"
    "--set list with the case's values applied after them as further --set\n"
    "assignments. For each case the chosen metrics are computed, and one CSV row per\n"
    "case is written in grid order. A case that fails (a bad value, a solver error)\n"
    "gives a row with its error message; the study goes on.\n"
    "\n"
    "Options (--opt VALUE and --opt=VALUE both work):\n"
    "  --vary KEY=LIST    a model key (see 'rotbeam keys') and its values: for numeric\n"
    "                     keys a comma list (0.3,1,4.5), a range start:step:stop with\n"
    "                     the stop included (0:2:30; step may be negative), or a mix;\n"
    "                     for boolean, choice and path keys a comma list of words\n"
    "                     (model.type=simplified,full). Repeatable (one per key)\n"
    "  --sample N         instead of the grid, N random cases (1..10000000); every\n"
    "                     --vary is then KEY=DIST for a real-valued key, DIST one of\n"
    "                       uniform(A,B)      A < B, values in [A, B)\n"
    "                       normal(MU,SIGMA)  SIGMA > 0\n"
    "                     (distributions on integer, boolean, choice or path keys are\n"
    "                     refused)\n"
    "  --seed S           the random seed, an integer 0..18446744073709551615\n"
    "                     (default 1); the same seed gives the same cases everywhere\n"
    "  --design lhs|mc    lhs (default): a Latin hypercube, each key's N values one\n"
    "                     in each of N equally probable strata, the strata in\n"
    "                     random order per key; mc: independent draws\n"
    "  --metrics LIST     comma list of:\n"
    "                       omega1 .. omega20  clamped in-plane natural frequencies of\n"
    "                                     the model.type model at motion.speed [rad/s]\n"
    "                       verdict       stability verdict of the closed loop:\n"
    "                                     stable, marginal or unstable\n"
    "                       least_damping damping ratio of the least damped\n"
    "                                     non-rigid eigenvalue (all of them: without\n"
    "                                     structural damping an undamped high mode)\n"
    "                       lowest_damping  the same among the K lowest non-rigid\n"
    "                                     modes (--modes K, default 3; as tune)\n"
    "                       tip_max       largest |tip deflection| of the simulation [m]\n"
    "                       tip_max_late  the same over the last 25 % of output.duration\n"
    "                       tip_max_window  the same over A <= t <= B (--window A:B)\n"
    "                       peak_torque   largest |hub torque| of the simulation [N m]\n"
    "                       settling_time the first time t_s [s] from which |tip\n"
    "                                     deflection| <= F |initial.tip_deflection|\n"
    "                                     at every output sample up to the end,\n"
    "                                     output.duration (F: --settle-fraction);\n"
    "                                     with initial.tip_deflection = 0, F times\n"
    "                                     the largest |tip deflection| of the run.\n"
    "                                     Decided on the output samples: its\n"
    "                                     resolution is output.step. inf when the\n"
    "                                     last sample is still above (not settled)\n"
    "                     (the simulation metrics come from one run of the case, as\n"
    "                     'rotbeam simulate' would do it, sampled every output.step)\n"
    "  --settle-fraction F  the settling threshold of settling_time, 0 < F < 1\n"
    "                     (default 0.05)\n"
    "  --window A:B       the time window of tip_max_window [s], 0 <= A < B; needed\n"
    "                     by that metric. B > output.duration, or no output sample\n"
    "                     inside [A, B], makes that case an error row\n"
    "  --modes K          lowest_damping judges the K lowest non-rigid modes, 1..1000\n"
    "                     (default 3)\n"
    "  --set SECTION.KEY=VALUE\n"
    "                     override one model key after the file (before the case's\n"
    "                     values); repeatable, applied in order\n"
    "  -o, --output FILE  write the CSV to FILE instead of stdout ('-': stdout); the\n"
    "                     file appears only when complete\n"
    "  --threads N        cases computed at the same time (per MPI rank), 1..4096\n"
    "                     (default: OMP_NUM_THREADS, else the cores this process may\n"
    "                     run on; under MPI at most the node's cores divided among\n"
    "                     the node's ranks)\n"
    "  -q, --quiet        no progress bar and no summary line on stderr (errors\n"
    "                     still are)\n"
    "  -h, --help         show this help\n"
    "\n"
    "CSV columns: case (from 1, in grid or sample order), the varied keys (the drawn\n"
    "values with --sample; in the key's unit), the metrics in the order given, each\n"
    "named with its unit (omega1_rad_s, tip_max_m, tip_max_late_m, tip_max_window_m,\n"
    "peak_torque_n_m, settling_time_s; verdict and the damping ratios have none;\n"
    "--metrics takes either name), and error (empty, or the case's one-line error\n"
    "message; the metrics it could not compute are then empty). The rows do not depend on\n"
    "--threads or on the number of MPI ranks.\n"
    "\n"
    "MPI: 'mpirun -np P rotbeam sweep ...' (the same binary and arguments) spreads\n"
    "the cases over P ranks, each computing on its own --threads threads (P ranks x\n"
    "threads in all; with -np 2 on a 2-core machine mpirun binds each rank to one\n"
    "core, so 1 thread each). Rank 0 writes the one CSV, byte for byte the one of the\n"
    "serial run. MPI starts only when a launcher started the process\n"
    "(OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_SIZE set); a build without MPI refuses\n"
    "to run under a launcher. Every rank reads the model file (give a path all\n"
    "nodes see); only rank 0 writes the output and prints. The cases go in blocks\n"
    "of at most 32 x threads consecutive cases (fewer when a rank would get fewer\n"
    "than 4 blocks), block b to rank b mod P, so memory does not grow with the\n"
    "number of cases. As root, OpenMPI needs\n"
    "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 (or\n"
    "--allow-run-as-root); more ranks than cores need --oversubscribe.\n"
    SWEEP_MPI_BUILD
    "\n"
    "On a terminal a progress bar (cases done, rate, time left) is drawn on stderr\n"
    "(under mpirun by rank 0, when the job runs from a terminal);\n"
    "at the end a line on stderr gives the cases, the failed ones, the wall time,\n"
    "the ranks and threads and the rate.\n"
    "\n"
    "SIGINT (Ctrl-C) or SIGTERM (one MPI rank) stops the study: the rows before the\n"
    "first case not finished are kept in FILE.partial (on stdout they are already\n"
    "out), one line says so.\n"
    "\n"
    "Exit status: 0 the study ran (also when cases failed), 1 failed (model file,\n"
    "unknown --vary key, output file), 2 bad command line, 130 interrupted.\n"
    "\n"
    "Examples:\n"
    "  rotbeam sweep --vary motion.speed=0:0.5:4.5 --metrics omega1,omega2,omega3\n"
    "  rotbeam sweep --sample 200 --seed 7 --vary 'beam.length=uniform(0.9,1.1)' \\\n"
    "      --vary 'motion.speed=normal(1,0.1)' --metrics omega1\n"
    "  rotbeam sweep --set model.type=simplified --set motion.speed=0.3 \\\n"
    "      --set ppf.enabled=true --set mef.enabled=true --set mef.g1=90 \\\n"
    "      --set mef.g2=30 --vary mef.g3=0:5:40 --metrics verdict,least_damping\n"
    "  mpirun -np 4 rotbeam sweep --set model.type=simplified \\\n"
    "      --set mesh.elements=10 --set initial.tip_deflection=0.01 \\\n"
    "      --set beam.damping_mass=1 \\\n"
    "      --vary motion.speed=0:0.5:4.5 --metrics tip_max,settling_time -o study.csv\n"
    "  rotbeam sweep --set initial.tip_deflection=0.01 --vary motion.speed=1,3 \\\n"
    "      --metrics tip_max_window --window 2:5 --set output.duration=5\n";
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

static int run(int argc, char **argv);

const cli_command cli_cmd_sweep = {
    "sweep", run, "parameter study over a grid of model values, one CSV row per case", usage};

/* ---- the command line ---------------------------------------------------------------------- */

typedef enum metric_kind {
    METRIC_OMEGA,
    METRIC_VERDICT,
    METRIC_LEAST_DAMPING,
    METRIC_LOWEST_DAMPING,
    METRIC_TIP_MAX,
    METRIC_TIP_MAX_LATE,
    METRIC_PEAK_TORQUE,
    METRIC_SETTLING_TIME,
    METRIC_TIP_MAX_WINDOW
} metric_kind;

/* The unit suffix of a metric's column (docs/columns.md): the column is the metric's name and
   its unit, omega1_rad_s, tip_max_m, ...; --metrics takes both spellings. */
static const char *metric_unit(metric_kind k)
{
    switch (k) {
    case METRIC_OMEGA: return "_rad_s";
    case METRIC_TIP_MAX: case METRIC_TIP_MAX_LATE: case METRIC_TIP_MAX_WINDOW: return "_m";
    case METRIC_PEAK_TORQUE: return "_n_m";
    case METRIC_SETTLING_TIME: return "_s";
    default: return "";
    }
}

typedef struct metric {
    metric_kind kind;
    int mode; /* METRIC_OMEGA: 1..MAX_OMEGA */
    char name[16];
} metric;

typedef struct vary {
    const char *text; /* the argument, KEY=LIST */
    char key[128];    /* "section.key" */
    int n;
    char **values;    /* the value as assigned ("%.17g" for numbers) */
    char **columns;   /* the value as written in the CSV (csv_double for numbers) */
    /* --sample: the distribution and the n drawn values (values and columns stay NULL) */
    rb_dist dist;     /* uniform(a, b) or normal(mu = a, sigma = b) */
    double *draws;
} vary;


typedef struct sweep_args {
    cmdline cmd;             /* the model file and the --set list */
    cmdline_list vary_texts; /* the --vary arguments, in order */
    const char *metrics_text;
    const char *output; /* NULL or "-": stdout */
    const char *threads_text;
    const char *sample_text, *seed_text, *design_text;
    const char *settle_text, *window_text;
    const char *modes_text; /* --modes K */
    int modes;
    /* validated */
    long nsample; /* 0: the grid */
    uint64_t seed;
    int design_mc; /* 0: lhs, 1: mc */
    vary *vary;
    metric *metrics;
    int nmetrics;
    int omega_count; /* largest omega K asked for (0: none) */
    int need_stability, need_sim, need_settle, need_window;
    double settle_fraction;    /* settling_time: F */
    double window_a, window_b; /* tip_max_window: [A, B] */
    long ncases;
    int threads;
    int quiet; /* -q: no progress bar, no summary line */
    int default_threads; /* --threads when not given (set before validate) */
} sweep_args;


static int parse(int argc, char **argv, sweep_args *a)
{
    const cmdline_option options[] = {
        {"--metrics", .value = &a->metrics_text}, {"-o", .value = &a->output},
        {"--output", .value = &a->output},        {"--threads", .value = &a->threads_text},
        {"--sample", .value = &a->sample_text},   {"--seed", .value = &a->seed_text},
        {"--design", .value = &a->design_text},   {"--settle-fraction", .value = &a->settle_text},
        {"--window", .value = &a->window_text},   {"--vary", .list = &a->vary_texts},
        {"-q", .flag = &a->quiet},                {"--quiet", .flag = &a->quiet},
        {"--modes", .value = &a->modes_text},
    };
    return cmdline_parse(&a->cmd, &cli_cmd_sweep, argc, argv, options, CMDLINE_COUNT(options));
}

/* Copies text[0..n-1] without surrounding blanks into a new string (NULL: no memory). */
static char *dup_trimmed(const char *text, size_t n)
{
    char *s;
    while (n > 0 && (*text == ' ' || *text == '\t')) {
        text++;
        n--;
    }
    while (n > 0 && (text[n - 1] == ' ' || text[n - 1] == '\t'))
        n--;
    if (!(s = malloc(n + 1)))
        return NULL;
    memcpy(s, text, n);
    s[n] = '\0';
    return s;
}

/* Appends one number to v. Returns 0, -1 when too many values, -2 without memory. */
static int add_number(vary *v, double x)
{
    char buf[40];
    if (v->n >= MAX_VALUES)
        return -1;
    snprintf(buf, sizeof buf, "%.17g", x + 0.0);
    if (!(v->values[v->n] = strdup(buf)))
        return -2;
    if (!(v->columns[v->n] = strdup(csv_double(buf, x + 0.0)))) {
        free(v->values[v->n]);
        return -2;
    }
    v->n++;
    return 0;
}

/*
 * Parses LIST into v's values: comma items, each a word (numeric = 0), or for numeric = 1 the
 * number list of vary_list.c (finite numbers and inclusive ranges start:step:stop, the grammar
 * `locus --vary` shares). Returns 0, or -1 with the reason in why, or -2 without memory.
 */
static int parse_list(vary *v, const char *list, int numeric, char *why, size_t whysz)
{
    const char *p = list;

    v->values = calloc(MAX_VALUES, sizeof *v->values);
    v->columns = calloc(MAX_VALUES, sizeof *v->columns);
    if (!v->values || !v->columns)
        return -2;
    if (numeric) {
        double *x;
        int n, rc = vary_list_parse(list, MAX_VALUES, &x, &n, why, whysz);
        for (int k = 0; k < n && rc == 0; k++)
            rc = add_number(v, x[k]);
        free(x);
        return rc;
    }
    for (;;) {
        const char *end = strchr(p, ',');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        char *item = dup_trimmed(p, len);
        int rc = 0;

        if (!item)
            return -2;
        if (!*item) {
            snprintf(why, whysz, "an empty item");
            rc = -1;
        } else if (v->n >= MAX_VALUES) {
            snprintf(why, whysz, "more than %d values", MAX_VALUES);
            rc = -1;
        } else {
            v->values[v->n] = item;
            if (!(v->columns[v->n] = strdup(item)))
                rc = -2;
            v->n++;
            item = NULL;
        }
        free(item);
        if (rc != 0)
            return rc;
        if (!end)
            break;
        p = end + 1;
    }
    return 0;
}

/* The type of model key "section.key" ("real", "choice", ...), or NULL when it is not known. */
static const char *key_type(const char *key)
{
    int n = rb_model_key_count();
    for (int i = 0; i < n; i++) {
        rb_key_info info;
        char name[160];
        if (rb_model_key_info(i, &info) != RB_OK)
            continue;
        snprintf(name, sizeof name, "%s.%s", info.section, info.key);
        if (strcmp(name, key) == 0)
            return info.type;
    }
    return NULL;
}

/* "tip_max_m" -> "tip_max", "omega3_rad_s" -> "omega3": the column name of a metric names it too. */
static void strip_metric_unit(char *item)
{
    static const char *const units[] = {"_rad_s", "_n_m", "_m", "_s"};
    static const char *const with[][5] = {{"omega"}, {"peak_torque"}, {"tip_max", "tip_max_late", "tip_max_window"},
                                          {"settling_time"}};
    const size_t n = strlen(item);
    for (int u = 0; u < 4; u++) {
        const size_t m = strlen(units[u]);
        if (n <= m || strcmp(item + n - m, units[u]) != 0) continue;
        for (int j = 0; j < 5 && with[u][j]; j++) {
            const size_t b = strlen(with[u][j]);
            if (u == 0 ? strncmp(item, "omega", 5) == 0 : b == n - m && strncmp(item, with[u][j], b) == 0) {
                item[n - m] = '\0';
                return;
            }
        }
    }
}

static int parse_metrics(sweep_args *a)
{
    const char *p = a->metrics_text;
    int cap = 1;

    for (const char *q = p; *q; q++)
        cap += *q == ',';
    if (!(a->metrics = calloc((size_t)cap, sizeof *a->metrics)))
        return cli_fail("out of memory");
    for (;;) {
        const char *end = strchr(p, ',');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        char *item = dup_trimmed(p, len);
        metric *m = &a->metrics[a->nmetrics];
        int k;

        if (!item)
            return cli_fail("out of memory");
        strip_metric_unit(item);
        if (strcmp(item, "verdict") == 0) {
            m->kind = METRIC_VERDICT;
            a->need_stability = 1;
        } else if (strcmp(item, "least_damping") == 0) {
            m->kind = METRIC_LEAST_DAMPING;
            a->need_stability = 1;
        } else if (strcmp(item, "lowest_damping") == 0) {
            m->kind = METRIC_LOWEST_DAMPING;
            a->need_stability = 1;
        } else if (strcmp(item, "tip_max") == 0) {
            m->kind = METRIC_TIP_MAX;
            a->need_sim = 1;
        } else if (strcmp(item, "tip_max_late") == 0) {
            m->kind = METRIC_TIP_MAX_LATE;
            a->need_sim = 1;
        } else if (strcmp(item, "peak_torque") == 0) {
            m->kind = METRIC_PEAK_TORQUE;
            a->need_sim = 1;
        } else if (strcmp(item, "settling_time") == 0) {
            m->kind = METRIC_SETTLING_TIME;
            a->need_sim = a->need_settle = 1;
        } else if (strcmp(item, "tip_max_window") == 0) {
            m->kind = METRIC_TIP_MAX_WINDOW;
            a->need_sim = a->need_window = 1;
        } else if (strncmp(item, "omega", 5) == 0 && item[5] != '+' && item[5] != '-' &&
                   args_parse_int(item + 5, 1, MAX_OMEGA, &k) == 0) {
            m->kind = METRIC_OMEGA;
            m->mode = k;
            if (k > a->omega_count)
                a->omega_count = k;
        } else {
            int rc = cli_usage_error("sweep",
                                     "unknown metric '%s' in --metrics; known: omega1 .. omega%d, "
                                     "verdict, least_damping, lowest_damping, tip_max, tip_max_late, tip_max_window, "
                                     "peak_torque, settling_time",
                                     item, MAX_OMEGA);
            free(item);
            return rc;
        }
        snprintf(m->name, sizeof m->name, "%s", item);
        for (int j = 0; j < a->nmetrics; j++) {
            if (strcmp(a->metrics[j].name, m->name) == 0) {
                free(item);
                return cli_bad_value("sweep", "--metrics", a->metrics_text, "a metric is named twice");
            }
        }
        free(item);
        a->nmetrics++;
        if (!end)
            break;
        p = end + 1;
    }
    return -1;
}

/* ---- sampling ------------------------------------------------------------------------------ */

/*
 * Parses DIST ("uniform(A,B)" or "normal(MU,SIGMA)", blanks allowed around the parts) into v.
 * Returns 0, 1 when text is no distribution at all (does not start with a distribution name and
 * a parenthesis), or -1 with the reason in why.
 */
static int parse_dist(vary *v, const char *text, char *why, size_t whysz)
{
    const char *p = text, *open, *close;
    char *inner, *comma;
    size_t namelen;
    int rc = 0;

    while (*p == ' ' || *p == '\t')
        p++;
    if (!(open = strchr(p, '(')))
        return 1;
    namelen = (size_t)(open - p);
    while (namelen > 0 && (p[namelen - 1] == ' ' || p[namelen - 1] == '\t'))
        namelen--;
    if (namelen == 7 && strncmp(p, "uniform", 7) == 0)
        v->dist.kind = RB_DIST_UNIFORM;
    else if (namelen == 6 && strncmp(p, "normal", 6) == 0)
        v->dist.kind = RB_DIST_NORMAL;
    else {
        snprintf(why, whysz, "unknown distribution '%.*s' (known: uniform(A,B), normal(MU,SIGMA))",
                 (int)namelen, p);
        return -1;
    }
    close = strrchr(open, ')');
    if (!close || close[strspn(close + 1, " \t") + 1] != '\0') {
        snprintf(why, whysz, "the distribution must end with ')'");
        return -1;
    }
    if (!(inner = dup_trimmed(open + 1, (size_t)(close - open - 1)))) {
        snprintf(why, whysz, "out of memory");
        return -1;
    }
    comma = strchr(inner, ',');
    if (!comma || strchr(comma + 1, ',')) {
        snprintf(why, whysz, "%s needs exactly two parameters",
                 v->dist.kind == RB_DIST_UNIFORM ? "uniform(A,B)" : "normal(MU,SIGMA)");
        rc = -1;
    } else {
        char *s1, *s2;
        *comma = '\0';
        s1 = dup_trimmed(inner, strlen(inner));
        s2 = dup_trimmed(comma + 1, strlen(comma + 1));
        if (!s1 || !s2) {
            snprintf(why, whysz, "out of memory");
            rc = -1;
        } else if (args_parse_double(s1, &v->dist.a) != 0 || args_parse_double(s2, &v->dist.b) != 0) {
            snprintf(why, whysz, "the parameters must be finite numbers");
            rc = -1;
        } else {
            rb_error e;
            if (rb_dist_check(&v->dist, &e) != RB_OK) {
                snprintf(why, whysz, "%.200s", e.message);
                rc = -1;
            }
        }
        free(s1);
        free(s2);
    }
    free(inner);
    return rc;
}

/* Does text look like a distribution (uniform or normal, then a parenthesis)? */
static int looks_like_dist(const char *text)
{
    text += strspn(text, " \t");
    if (strncmp(text, "uniform", 7) == 0)
        text += 7;
    else if (strncmp(text, "normal", 6) == 0)
        text += 6;
    else
        return 0;
    return text[strspn(text, " \t")] == '(';
}

/* Draws the n values of every varied key (main thread, before any case runs): key k is stream k
 * of the seed (rb_sample_draw). Returns 0, or -1 without memory. */
static int draw_samples(sweep_args *a)
{
    const long n = a->nsample;
    for (int k = 0; k < a->vary_texts.n; k++) {
        vary *v = &a->vary[k];
        if (!(v->draws = malloc((size_t)n * sizeof *v->draws)))
            return -1;
        v->n = (int)n;
        if (rb_sample_draw(a->design_mc ? RB_DESIGN_MC : RB_DESIGN_LHS, a->seed, k, &v->dist, n, v->draws,
                           NULL) != RB_OK)
            return -1;
    }
    return 0;
}

/* Parses "A:B" (finite, 0 <= A < B). Returns 0 or -1. */
static int parse_window(const char *text, double *a, double *b)
{
    const char *colon = strchr(text, ':');
    char *first;
    int rc;

    if (!colon || strchr(colon + 1, ':'))
        return -1;
    if (!(first = dup_trimmed(text, (size_t)(colon - text))))
        return -1;
    rc = args_parse_double(first, a) != 0 || args_parse_double(colon + 1, b) != 0 ? -1 : 0;
    free(first);
    if (rc == 0 && !(*a >= 0 && *a < *b))
        rc = -1;
    return rc;
}

/* --sample, --seed, --design. Returns -1 to go on, else an exit status. */
static int validate_sampling(sweep_args *a)
{
    if (a->sample_text) {
        int n;
        if (args_parse_int(a->sample_text, 1, MAX_SAMPLES, &n) != 0)
            return cli_bad_value("sweep", "--sample", a->sample_text, "expected an integer from 1 to 10000000");
        a->nsample = n;
    } else if (a->seed_text || a->design_text) {
        return cli_usage_error("sweep", "%s needs --sample N", a->seed_text ? "--seed" : "--design");
    }
    a->seed = 1;
    if (a->seed_text) {
        const char *t = a->seed_text;
        unsigned long long x;
        if (args_parse_seed(t, &x) != 0)
            return cli_bad_value("sweep", "--seed", t, ARGS_SEED_EXPECTED);
        a->seed = (uint64_t)x;
    }
    if (a->design_text) {
        static const char *const designs[] = {"lhs", "mc"};
        int d = args_parse_choice(a->design_text, designs, 2);
        if (d < 0)
            return cli_bad_value("sweep", "--design", a->design_text, "expected lhs or mc");
        a->design_mc = d == 1;
    }
    return -1;
}

/* --settle-fraction, --modes, --window (after the metrics). Returns -1 to go on, else an exit
   status. */
static int validate_metric_options(sweep_args *a)
{
    a->settle_fraction = 0.05;
    if (a->settle_text) {
        if (!a->need_settle)
            return cli_usage_error("sweep", "--settle-fraction needs the metric settling_time");
        if (args_parse_double(a->settle_text, &a->settle_fraction) != 0 ||
            !(a->settle_fraction > 0 && a->settle_fraction < 1))
            return cli_bad_value("sweep", "--settle-fraction", a->settle_text,
                             "expected a number F with 0 < F < 1, e.g. 0.05");
    }
    a->modes = RB_TUNE_DEFAULT_MODES;
    if (a->modes_text && args_parse_int(a->modes_text, 1, 1000, &a->modes) != 0)
        return cli_bad_value("sweep", "--modes", a->modes_text, "expected an integer from 1 to 1000");
    if (a->window_text) {
        if (!a->need_window)
            return cli_usage_error("sweep", "--window needs the metric tip_max_window");
        if (parse_window(a->window_text, &a->window_a, &a->window_b) != 0)
            return cli_bad_value("sweep", "--window", a->window_text,
                             "expected A:B, two finite times in seconds with 0 <= A < B");
    } else if (a->need_window) {
        return cli_usage_error("sweep", "the metric tip_max_window needs --window A:B");
    }
    return -1;
}

/* The --vary argument k: its key (once), its list or (with --sample) its distribution. Returns -1
   to go on, else an exit status. */
static int validate_vary(sweep_args *a, int k)
{
    vary *v = &a->vary[k];
    const char *text = a->vary_texts.item[k], *eq = strchr(text, '=');
    const char *type;
    char why[256] = "";
    char *key;
    int prc;

    v->text = text;
    if (model_args_check_set(text) != 0)
        return cli_bad_value("sweep", "--vary", text, "expected SECTION.KEY=LIST, e.g. motion.speed=0:0.5:3");
    if (!(key = dup_trimmed(text, (size_t)(eq - text))))
        return cli_fail("out of memory");
    snprintf(v->key, sizeof v->key, "%s", key);
    free(key);
    for (int j = 0; j < k; j++)
        if (strcmp(a->vary[j].key, v->key) == 0)
            return cli_bad_value("sweep", "--vary", text, "this key is already varied");
    type = key_type(v->key);
    if (a->nsample > 0) {
        prc = parse_dist(v, eq + 1, why, sizeof why);
        if (prc == 1)
            return cli_bad_value("sweep", "--vary", text,
                             "with --sample, expected KEY=uniform(A,B) or KEY=normal(MU,SIGMA)");
        if (prc != 0)
            return cli_bad_value("sweep", "--vary", text, why);
        if (type && strcmp(type, "real") != 0)
            return cli_usage_error("sweep",
                                   "invalid value '%s' for --vary: %s is a%s %s key; only "
                                   "real keys take a distribution",
                                   text, v->key, strcmp(type, "integer") == 0 ? "n" : "",
                                   type);
        return -1; /* unknown keys are found by check_keys; the draws come after validate_vary */
    }
    if (looks_like_dist(eq + 1))
        return cli_usage_error("sweep", "invalid value '%s' for --vary: a distribution needs "
                               "--sample N", text);
    prc = parse_list(v, eq + 1, type && (strcmp(type, "real") == 0 || strcmp(type, "integer") == 0),
                     why, sizeof why);
    if (prc == -2)
        return cli_fail("out of memory");
    if (prc != 0)
        return cli_bad_value("sweep", "--vary", text, why);
    if (a->ncases > MAX_CASES / v->n)
        return cli_usage_error("sweep", "the grid has more than %ld cases", MAX_CASES);
    a->ncases *= v->n;
    return -1;
}

/* Checks every option value (the keys' existence is checked later, by the model). */
static int validate(sweep_args *a)
{
    int rc;

    if (a->vary_texts.n == 0)
        return cli_usage_error("sweep", "no --vary KEY=LIST given");
    if (!a->metrics_text)
        return cli_usage_error("sweep", "no --metrics LIST given");
    if ((rc = cmdline_check_sets(&a->cmd, "beam.length=2")) >= 0)
        return rc;
    if (a->output && !*a->output)
        return cli_bad_value("sweep", "-o", a->output, "expected a file name, or - for stdout");
    if (a->threads_text) {
        if (args_parse_int(a->threads_text, 1, MAX_THREADS, &a->threads) != 0)
            return cli_bad_value("sweep", "--threads", a->threads_text, "expected an integer from 1 to 4096");
    } else {
        a->threads = a->default_threads > 0 ? a->default_threads : omp_get_max_threads();
    }
    if ((rc = validate_sampling(a)) >= 0 || (rc = parse_metrics(a)) >= 0 || (rc = validate_metric_options(a)) >= 0)
        return rc;
    if (!(a->vary = calloc((size_t)a->vary_texts.n, sizeof *a->vary)))
        return cli_fail("out of memory");
    a->ncases = 1;
    for (int k = 0; k < a->vary_texts.n; k++)
        if ((rc = validate_vary(a, k)) >= 0)
            return rc;
    if (a->nsample > 0) {
        a->ncases = a->nsample;
        if (draw_samples(a) != 0)
            return cli_fail("out of memory");
    }
    return -1;
}

static void args_free(sweep_args *a)
{
    if (a->vary) {
        for (int k = 0; k < a->vary_texts.n; k++) {
            vary *v = &a->vary[k];
            for (int j = 0; j < v->n; j++) {
                free(v->values ? v->values[j] : NULL);
                free(v->columns ? v->columns[j] : NULL);
            }
            free(v->values);
            free(v->columns);
            free(v->draws);
        }
    }
    free(a->vary);
    free(a->metrics);
    cmdline_free(&a->cmd);
    free(a->vary_texts.item);
}

/* ---- one case ------------------------------------------------------------------------------- */

typedef struct case_result {
    int have_omega, have_stability, have_sim;
    double omega[MAX_OMEGA];
    rb_verdict verdict;
    double least_damping;
    double lowest_damping; /* of the K lowest non-rigid modes (--modes) */
    double tip_max, tip_max_late, peak_torque, settling_time, tip_max_window;
    rb_error err; /* status RB_OK: no error */
} case_result;

/* The assignment "key=value" of grid value (or draw) j of v into a new string (NULL: no
 * memory). */
static char *assignment(const vary *v, int j)
{
    char buf[40];
    const char *value = v->values ? v->values[j] : buf;
    size_t n;
    char *s;

    if (!v->values)
        snprintf(buf, sizeof buf, "%.17g", v->draws[j] + 0.0);
    n = strlen(v->key) + strlen(value) + 2;
    if ((s = malloc(n)))
        snprintf(s, n, "%s=%s", v->key, value);
    return s;
}

/* The grid indices of case c (the last key varies fastest); with --sample, draw c of each key. */
static void case_indices(const sweep_args *a, long c, int *idx)
{
    if (a->nsample > 0) {
        for (int k = 0; k < a->vary_texts.n; k++)
            idx[k] = (int)c;
        return;
    }
    for (int k = a->vary_texts.n - 1; k >= 0; k--) {
        idx[k] = (int)(c % a->vary[k].n);
        c /= a->vary[k].n;
    }
}

static void set_error(case_result *r, rb_status st, const rb_error *err)
{
    r->err.status = st;
    snprintf(r->err.message, sizeof r->err.message, "%s",
             err && err->message[0] ? err->message : rb_status_text(st));
}

/* Computes case c into r. Thread-safe: touches only r (and the library's own handles). */
/* rb_progress_fn: stops a case's simulation after SIGINT/SIGTERM (atomic_file.h). */
static int cancel_on_signal(void *user, double fraction)
{
    (void)user;
    (void)fraction;
    return atomic_file_interrupted() != 0;
}

/* The model of case c: the --set list, then the case's value of every varied key. 0, or -1 with
   the error in r. */
static int load_case(const sweep_args *a, long c, model_args *m, case_result *r)
{
    int nsets = a->cmd.sets.n + a->vary_texts.n, rc = -1;
    int *idx = malloc((size_t)a->vary_texts.n * sizeof *idx);
    const char **sets = malloc((size_t)nsets * sizeof *sets);
    char **owned = calloc((size_t)a->vary_texts.n, sizeof *owned);
    rb_error err = {RB_OK, ""};
    rb_status st;

    if (!idx || !sets || !owned)
        goto nomem;
    case_indices(a, c, idx);
    for (int s = 0; s < a->cmd.sets.n; s++)
        sets[s] = a->cmd.sets.item[s];
    for (int k = 0; k < a->vary_texts.n; k++) {
        if (!(owned[k] = assignment(&a->vary[k], idx[k])))
            goto nomem;
        sets[a->cmd.sets.n + k] = owned[k];
    }
    if ((st = model_args_load(m, a->cmd.model_path, sets, nsets, &err)) != RB_OK)
        set_error(r, st, &err);
    else
        rc = 0;
    goto done;
nomem:
    r->err.status = RB_ERR_NOMEM;
    snprintf(r->err.message, sizeof r->err.message, "out of memory");
done:
    if (owned)
        for (int k = 0; k < a->vary_texts.n; k++)
            free(owned[k]);
    free(owned);
    free(sets);
    free(idx);
    return rc;
}

/* omega1 .. omegaK of the case (model.type, as in 'modes'). 0, or -1 with the error in r. */
static int case_omega(const sweep_args *a, const model_args *m, case_result *r)
{
    rb_error err = {RB_OK, ""};
    rb_status st;
    rb_modal_options o;
    rb_modal *modal = NULL;
    rb_modal_options_default(&o); /* clamped, in-plane */
    o.model = m->options.model; /* model.type, as in 'modes' */
    o.count = a->omega_count;
    st = rb_modal_create(&m->params, &o, &modal, &err);
    if (st == RB_OK)
        st = rb_modal_solve(modal, m->options.speed, r->omega, NULL, NULL, &err);
    rb_modal_destroy(modal);
    if (st != RB_OK) {
        set_error(r, st, &err);
        return -1;
    }
    r->have_omega = 1;
    return 0;
}

/* verdict, least_damping, lowest_damping of the case. 0, or -1 with the error in r. */
static int case_stability(const sweep_args *a, const model_args *m, case_result *r)
{
    rb_error err = {RB_OK, ""};
    rb_status st;
    rb_stability *s = NULL;
    if ((st = rb_stability_create(&m->params, &m->analysis, &s, &err)) != RB_OK) {
        set_error(r, st, &err);
        return -1;
    }
    int least = rb_stability_least_damped(s);
    rb_eigenvalue e;
    r->verdict = rb_stability_verdict(s);
    r->least_damping = NAN;
    if (least >= 0 && rb_stability_get(s, least, &e) == RB_OK)
        r->least_damping = e.damping_ratio + 0.0;
    double cutoff = 0.0; /* the K lowest modes: below the open loop's cut-off */
    if ((st = rb_stability_mode_cutoff(&m->params, &m->analysis, a->modes, &cutoff, &err)) != RB_OK) {
        rb_stability_destroy(s);
        set_error(r, st, &err);
        return -1;
    }
    const int lowest = rb_stability_least_damped_below(s, cutoff);
    r->lowest_damping = NAN;
    if (lowest >= 0 && rb_stability_get(s, lowest, &e) == RB_OK)
        r->lowest_damping = e.damping_ratio + 0.0;
    rb_stability_destroy(s);
    r->have_stability = 1;
    return 0;
}

/* The run metrics of the case's simulation (library: rb_run_metrics). 0, or -1 with the error in r. */
static int case_sim(const sweep_args *a, const model_args *m, case_result *r)
{
    rb_error err = {RB_OK, ""};
    rb_status st;
    rb_sim *sim = NULL;
    rb_run_metrics_options po;
    rb_run_metrics *pm = NULL;
    rb_run_summary sum;
    double tol = 1e-9 * m->options.step;

    if (a->need_window && !(a->window_b <= m->options.duration + tol)) {
        r->err.status = RB_ERR_INVALID;
        snprintf(r->err.message, sizeof r->err.message,
                 "tip_max_window: --window %s ends after output.duration = %g s (B must "
                 "be at most output.duration)",
                 a->window_text, m->options.duration);
        return -1;
    }
    rb_run_metrics_options_default(&po);
    po.late_from = LATE_FRACTION * m->options.duration - tol;
    po.time_tol = tol;
    po.window = a->need_window;
    po.window_a = a->window_a;
    po.window_b = a->window_b;
    po.settle = a->need_settle;
    po.settle_fraction = a->settle_fraction;
    po.settle_ref = fabs(m->options.tip_deflection);
    st = rb_run_metrics_create(&po, &pm, &err);
    if (st == RB_OK)
        st = rb_sim_create(&m->params, &m->options, &sim, &err);
    if (st == RB_OK)
        st = rb_sim_run(sim, rb_run_metrics_sample, pm, cancel_on_signal, NULL, &err);
    rb_sim_destroy(sim);
    if (pm && rb_run_metrics_get(pm, &sum, NULL) == RB_ERR_NOMEM) {
        st = RB_ERR_NOMEM;
        snprintf(err.message, sizeof err.message, "out of memory");
    }
    if (st == RB_OK && a->need_window && sum.window_samples == 0) {
        st = RB_ERR_INVALID;
        snprintf(err.message, sizeof err.message,
                 "tip_max_window: no output sample in --window %s (output.step = %g s)",
                 a->window_text, m->options.step);
    }
    if (st != RB_OK) {
        rb_run_metrics_destroy(pm);
        set_error(r, st, &err);
        return -1;
    }
    r->tip_max = sum.tip_max;
    r->tip_max_late = sum.tip_max_late;
    r->peak_torque = sum.peak_torque;
    r->tip_max_window = a->need_window ? sum.tip_max_window : 0;
    r->settling_time = a->need_settle ? rb_sim_output_time(sum.settling_time, m->options.step) : 0;
    rb_run_metrics_destroy(pm);
    r->have_sim = 1;
    return 0;
}

static void compute_case(const sweep_args *a, long c, case_result *r)
{
    model_args m;

    memset(r, 0, sizeof *r);
    memset(&m, 0, sizeof m);
    r->err.status = RB_OK;
    if (load_case(a, c, &m, r) == 0 && (a->omega_count == 0 || case_omega(a, &m, r) == 0) &&
        (!a->need_stability || case_stability(a, &m, r) == 0))
        (void)(!a->need_sim || case_sim(a, &m, r) == 0);
    model_args_release(&m);
}

/* ---- the CSV -------------------------------------------------------------------------------- */

/* Writes s as one CSV field (quoted when it holds a comma, a quote or a line break). */
static void put_field(FILE *out, const char *s)
{
    if (!strpbrk(s, ",\"\r\n")) {
        fputs(s, out);
        return;
    }
    putc('"', out);
    for (; *s; s++) {
        if (*s == '\r' || *s == '\n') {
            putc(' ', out);
            continue;
        }
        if (*s == '"')
            putc('"', out);
        putc(*s, out);
    }
    putc('"', out);
}

static void write_header(FILE *out, const sweep_args *a)
{
    fputs("case", out);
    for (int k = 0; k < a->vary_texts.n; k++) {
        putc(',', out);
        put_field(out, a->vary[k].key);
    }
    for (int j = 0; j < a->nmetrics; j++)
        fprintf(out, ",%s%s", a->metrics[j].name, metric_unit(a->metrics[j].kind));
    fputs(",error\n", out);
}

static void write_row(FILE *out, const sweep_args *a, long c, const case_result *r)
{
    char buf[CSV_DOUBLE_SIZE];
    int idx[64], *ip = a->vary_texts.n <= 64 ? idx : malloc((size_t)a->vary_texts.n * sizeof *ip);

    fprintf(out, "%ld", c + 1);
    if (ip) {
        case_indices(a, c, ip);
        for (int k = 0; k < a->vary_texts.n; k++) {
            putc(',', out);
            const vary *v = &a->vary[k];
            put_field(out, v->columns ? v->columns[ip[k]] : csv_double(buf, v->draws[ip[k]]));
        }
        if (ip != idx)
            free(ip);
    }
    for (int j = 0; j < a->nmetrics; j++) {
        const metric *m = &a->metrics[j];
        const char *text = "";
        switch (m->kind) {
        case METRIC_OMEGA:
            if (r->have_omega)
                text = csv_double(buf, r->omega[m->mode - 1]);
            break;
        case METRIC_VERDICT:
            if (r->have_stability)
                text = rb_verdict_name(r->verdict);
            break;
        case METRIC_LEAST_DAMPING:
            if (r->have_stability)
                text = csv_double(buf, r->least_damping);
            break;
        case METRIC_LOWEST_DAMPING:
            if (r->have_stability)
                text = csv_double(buf, r->lowest_damping);
            break;
        case METRIC_TIP_MAX:
            if (r->have_sim)
                text = csv_double(buf, r->tip_max);
            break;
        case METRIC_TIP_MAX_LATE:
            if (r->have_sim)
                text = csv_double(buf, r->tip_max_late);
            break;
        case METRIC_PEAK_TORQUE:
            if (r->have_sim)
                text = csv_double(buf, r->peak_torque);
            break;
        case METRIC_SETTLING_TIME:
            if (r->have_sim)
                text = csv_double(buf, r->settling_time);
            break;
        case METRIC_TIP_MAX_WINDOW:
            if (r->have_sim)
                text = csv_double(buf, r->tip_max_window);
            break;
        }
        putc(',', out);
        fputs(text, out);
    }
    putc(',', out);
    if (r->err.status != RB_OK)
        put_field(out, r->err.message);
    putc('\n', out);
}

/* ---- the study ------------------------------------------------------------------------------ */

/*
 * The distribution. The cases are cut into blocks of `block` consecutive cases; block b belongs
 * to rank b % P. Every rank computes its blocks in order, the cases of a block in parallel
 * (OpenMP), and formats the block's rows. Rank 0 writes the blocks in order: its own as it
 * computes them, the others' as it receives them (one message of text per block). A worker sends
 * a block only after its previous one was received (MPI_Issend, then MPI_Wait before the next),
 * so every rank holds O(block) rows and text whatever the number of cases. With one rank (no
 * MPI) this is the serial study, and the rows are the same text in the same order either way.
 */

/* Checks every varied key with one assignment on a scratch model. Returns 0 or an exit status. */
static int check_keys(const sweep_args *a)
{
    rb_model *scratch = NULL;
    rb_error err = {RB_OK, ""};
    rb_status st = rb_model_create(&scratch, &err);
    int rc = 0;

    if (st != RB_OK)
        return cli_fail_lib(st, &err);
    for (int k = 0; k < a->vary_texts.n && rc == 0; k++) {
        char *s = assignment(&a->vary[k], 0);
        if (!s) {
            rc = cli_fail("out of memory");
            break;
        }
        st = rb_model_set(scratch, s, &err);
        free(s);
        if (st == RB_ERR_UNKNOWN_KEY || st == RB_ERR_NOMEM)
            rc = cli_fail("--vary %s: %s", a->vary[k].text, err.message);
        /* other failures are the value's: they belong to the cases */
    }
    rb_model_destroy(scratch);
    return rc;
}

/* Rank 0 before the study: the model file and --set list once (their mistakes are the study's,
 * not each case's), the varied keys, the output file. Returns -1 (go on) or an exit status. */
static int prepare(const sweep_args *a, job *j, atomic_file **file, FILE **out)
{
    int rc;
    {
        rb_error err = {RB_OK, ""};
        rb_model *model = NULL;
        rb_status st = rb_model_create(&model, &err);
        if (st == RB_OK && a->cmd.model_path)
            st = rb_model_read_ini(model, a->cmd.model_path, &err);
        for (int s = 0; st == RB_OK && s < a->cmd.sets.n; s++)
            st = rb_model_set(model, a->cmd.sets.item[s], &err);
        if (st == RB_OK)
            job_inputs_of(j, model); /* the tables the model file names are inputs too */
        rb_model_destroy(model);
        if (st != RB_OK)
            return cli_fail_lib(st, &err);
    }
    if ((rc = check_keys(a)) != 0)
        return rc;
    *out = stdout;
    if (a->output && strcmp(a->output, "-") != 0) {
        char *partial = outputs_partial_name(a->output, 0);
        if (!partial)
            return cli_fail("out of memory");
        *file = job_open(j, "-o", a->output, partial, &rc);
        free(partial);
        if (!*file)
            return rc;
        *out = atomic_file_stream(*file);
    }
    return -1;
}

/* After SIGINT/SIGTERM (one rank): the rows written so far are kept as FILE.partial (on stdout
 * they are already out); one line says so. Returns CLI_EXIT_INTERRUPTED. */
static int keep_interrupted(const sweep_args *a, outputs *outs, atomic_file *file, FILE *out,
                            long written)
{
    char where[1200] = "";
    int sig = atomic_file_interrupted();
    (void)out;
    if (!file) {
        snprintf(where, sizeof where, "partial results on standard output");
    } else if (atomic_file_replaces(file)) {
        outputs_keep_partial(outs, where, sizeof where);
    } else {
        snprintf(where, sizeof where, "partial results written to %s", a->output);
        (void)outputs_commit(outs);
    }
    fflush(stdout);
    fprintf(stderr, "rotbeam: sweep interrupted (%s) after %ld of %ld cases; %s\n",
            sig == SIGINT ? "SIGINT" : "SIGTERM", written, a->ncases, where);
    return CLI_EXIT_INTERRUPTED;
}

/* What rank 0 shows while the study runs. */
typedef struct study_progress {
    progress bar;
    long done, total;
} study_progress;

/* Computes cases first .. first + count - 1 into rows[] on the rank's threads; counts them on
 * sp (rank 0) as they finish. Returns the number of failed cases. */
static long compute_block(const sweep_args *a, long first, long count, case_result *rows,
                          study_progress *sp)
{
    long failed = 0;

#pragma omp parallel for schedule(dynamic) num_threads(a->threads) reduction(+ : failed)
    for (long i = 0; i < count; i++) {
        if (atomic_file_interrupted()) { /* not started: marked, never written */
            memset(&rows[i], 0, sizeof rows[i]);
            rows[i].err.status = RB_ERR_CANCELLED;
            continue;
        }
        compute_case(a, first + i, &rows[i]);
        failed += rows[i].err.status != RB_OK;
        if (sp) {
#pragma omp critical(rotbeam_sweep_progress)
            progress_update_count(&sp->bar, ++sp->done, sp->total, "cases");
        }
    }
    return failed;
}

/* The rows of a block as one malloc'd text (NULL without memory). */
static char *format_block(const sweep_args *a, long first, long count, const case_result *rows,
                          size_t *len)
{
    char *text = NULL;
    FILE *f = open_memstream(&text, len);
    if (!f)
        return NULL;
    for (long i = 0; i < count; i++)
        write_row(f, a, first + i, &rows[i]);
    if (fclose(f) != 0) {
        free(text);
        return NULL;
    }
    return text;
}


/* One rank's study: its outputs (rank 0), its rows and messages. */
typedef struct sweep_state {
    job j;             /* rank 0: the inputs and the output */
    atomic_file *file; /* rank 0, -o FILE */
    FILE *out;         /* rank 0: where the rows go */
    study_progress sp;
    sweep_sender *sender; /* the other ranks */
    case_result *rows;
    char *inbox;
    size_t inbox_cap;
    long block, nblocks, failed, written;
    int v[4]; /* rank 0's status, the worst status, the largest and (negated) smallest thread count */
    int root;
} sweep_state;

/* The start, agreed on by all ranks before any case runs. Returns -1 to go on, else the exit
   status (reported by rank 0). */
static int agree_start(sweep_args *a, const sweep_comm *comm, sweep_state *st, int status)
{
    if (status < 0 && st->root)
        status = prepare(a, &st->j, &st->file, &st->out);
    if (status < 0 && (!(st->rows = calloc((size_t)a->threads * BLOCK_PER_THREAD, sizeof *st->rows)) ||
                       (!st->root && !(st->sender = sweep_sender_create(comm)))))
        status = cli_fail("out of memory");
    st->v[0] = st->root ? status : -1;
    st->v[1] = status;
    st->v[2] = status < 0 ? a->threads : 0;
    st->v[3] = status < 0 ? -a->threads : -MAX_THREADS;
    sweep_comm_allreduce_max(comm, st->v, 4);
    if (st->v[1] < 0)
        return -1;
    if (st->root && st->v[0] < 0)
        cli_fail("another MPI rank could not start the study (exit status %d); nothing "
                 "was written", st->v[1]);
    return st->v[0] >= 0 ? st->v[0] : CLI_EXIT_FAILURE;
}

/* One block size for all ranks: BLOCK_PER_THREAD cases per thread of the widest rank (the
 * narrower ranks grow their rows to it); on several ranks smaller, down to one case per
 * thread, so that a small study still gives every rank MIN_BLOCKS_PER_RANK blocks. */
static void choose_blocks(const sweep_args *a, const sweep_comm *comm, sweep_state *st)
{
    long block = (long)st->v[2] * BLOCK_PER_THREAD;
    if (comm->size > 1) {
        long even = (a->ncases + (long)MIN_BLOCKS_PER_RANK * comm->size - 1) /
                    ((long)MIN_BLOCKS_PER_RANK * comm->size);
        if (even < block)
            block = even > st->v[2] ? even : st->v[2];
    }
    if (block > (long)a->threads * BLOCK_PER_THREAD) {
        case_result *r = realloc(st->rows, (size_t)block * sizeof *st->rows);
        if (!r) {
            cli_fail("out of memory");
            sweep_comm_abort(comm, CLI_EXIT_FAILURE);
        }
        st->rows = r;
    }
    st->block = block;
    st->nblocks = (a->ncases + block - 1) / block;
}

/* Block b on its owner: computed; on rank 0 its rows written (up to the first case an interrupt
   cancelled), elsewhere sent to rank 0. */
static void own_block(const sweep_args *a, const sweep_comm *comm, sweep_state *st, long first, long count,
                      int tag)
{
    st->failed += compute_block(a, first, count, st->rows, st->root ? &st->sp : NULL);
    if (st->root) {
        for (long i = 0; i < count; i++) {
            if (st->rows[i].err.status == RB_ERR_CANCELLED && atomic_file_interrupted()) {
                st->written = first + i; /* the rows before the first cancelled case */
                break;
            }
            write_row(st->out, a, first + i, &st->rows[i]);
            st->written = first + i + 1;
        }
        return;
    }
    size_t len = 0;
    char *text = format_block(a, first, count, st->rows, &len);
    if (!text) {
        fprintf(stderr, "rotbeam: rank %d: out of memory\n", comm->rank);
        sweep_comm_abort(comm, CLI_EXIT_FAILURE);
    }
    sweep_sender_send(st->sender, text, len, tag);
}

/* Every block, in order: computed by its owner, written by rank 0 (received from the owner). */
static void run_blocks(const sweep_args *a, const sweep_comm *comm, sweep_state *st)
{
    openblas_set_num_threads(1); /* the parallelism is over the cases */
    st->sp.done = 0;
    st->sp.total = a->ncases;
    if (st->root) {
        write_header(st->out, a);
        progress_begin(&st->sp.bar, "sweep");
        if (sweep_comm_terminal(comm))
            st->sp.bar.enabled = 1; /* mpirun forwards rank 0's stderr to the terminal */
        if (a->quiet)
            st->sp.bar.enabled = 0;
    }
    for (long b = 0; b < st->nblocks && !atomic_file_interrupted(); b++) {
        long first = b * st->block, count = a->ncases - first < st->block ? a->ncases - first : st->block;
        int owner = (int)(b % comm->size), tag = sweep_comm_block_tag(b);
        size_t len = 0;
        if (owner == comm->rank) {
            own_block(a, comm, st, first, count, tag);
        } else if (st->root) {
            if (sweep_comm_recv(comm, owner, tag, &st->inbox, &st->inbox_cap, &len) != 0) {
                atomic_file_abort(st->file);
                cli_fail("out of memory");
                sweep_comm_abort(comm, CLI_EXIT_FAILURE);
            }
            fwrite(st->inbox, 1, len, st->out);
            st->sp.done += count;
            progress_update_count(&st->sp.bar, st->sp.done, st->sp.total, "cases");
        }
    }
    sweep_sender_destroy(st->sender); /* waits for the last block to be received */
    st->sender = NULL;
    st->failed = sweep_comm_sum_long(comm, st->failed);
}

/* Rank 0 after the study: the output committed, the summary line. Returns the exit status. */
static int finish_root(const sweep_args *a, const sweep_comm *comm, sweep_state *st, const struct timespec *t0)
{
    const int *v = st->v;
    int rc = CLI_EXIT_OK, write_failed = 0;
    double wall = progress_seconds_since(t0);

    progress_end(&st->sp.bar);
    if (ferror(st->out) || (!st->file && fflush(stdout) != 0))
        write_failed = 1;
    if (st->file) {
        rc = outputs_commit(&st->j.out);
        st->file = NULL;
    } else if (write_failed) {
        rc = cli_fail("cannot write to standard output: %s", strerror(errno ? errno : EIO));
    }
    if (rc == CLI_EXIT_OK && !a->quiet) {
        char threads[32];
        if (-v[3] == v[2])
            snprintf(threads, sizeof threads, "%d thread%s", v[2], v[2] == 1 ? "" : "s");
        else
            snprintf(threads, sizeof threads, "%d to %d threads", -v[3], v[2]);
        fprintf(stderr,
                "rotbeam sweep: %ld case%s (%ld failed) in %.3f s wall, %d MPI rank%s x %s, "
                "%.4g cases/s\n",
                a->ncases, a->ncases == 1 ? "" : "s", st->failed, wall, comm->size, comm->size == 1 ? "" : "s",
                threads, wall > 0 ? (double)a->ncases / wall : 0.0);
    }
    return rc;
}

/* Every rank calls this (also when its command line was wrong, status >= 0): the start is agreed
 * on before any case runs, so that no rank waits for one that has stopped. */
static int sweep(sweep_args *a, const sweep_comm *comm, int status)
{
    sweep_state st;
    struct timespec t0;
    int rc;

    memset(&st, 0, sizeof st);
    st.root = comm->rank == 0;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    (void)job_start(&st.j, "sweep", &a->cmd, 0); /* the model of each case is loaded by the case */
    /* From the start, so that a signal during the set-up also keeps the (empty) FILE.partial
     * instead of killing the process; with MPI ranks the launcher's signal handling stays. */
    if (comm->size == 1)
        atomic_file_catch_interrupts(1);
    if ((rc = agree_start(a, comm, &st, status)) < 0) {
        choose_blocks(a, comm, &st);
        run_blocks(a, comm, &st);
        rc = CLI_EXIT_OK;
        if (st.root && atomic_file_interrupted()) {
            progress_end(&st.sp.bar);
            rc = keep_interrupted(a, &st.j.out, st.file, st.out, st.written);
            st.file = NULL;
        } else if (st.root) {
            rc = finish_root(a, comm, &st, &t0);
        }
        sweep_comm_bcast_int(comm, &rc); /* every rank exits with rank 0's status */
    }
    sweep_sender_destroy(st.sender);
    job_end(&st.j, rc);
    free(st.rows);
    free(st.inbox);
    return rc;
}

static int run(int argc, char **argv)
{
    sweep_args a;
    sweep_comm comm;
    char why[512];
    int rc;

    if (sweep_comm_start(&comm, why, sizeof why) != 0) {
        if (sweep_mpi_launcher_rank0())
            cli_fail("sweep: %s", why);
        return CLI_EXIT_FAILURE;
    }
    memset(&a, 0, sizeof a);
    a.default_threads = sweep_comm_default_threads(&comm);
    if (comm.rank != 0) /* the same command line as rank 0: its mistakes are told once */
        sweep_comm_silence(&comm, 1);
    rc = parse(argc, argv, &a);
    if (rc < 0)
        rc = validate(&a);
    sweep_comm_silence(&comm, 0);
    rc = sweep(&a, &comm, rc);
    args_free(&a);
    sweep_comm_finish(&comm);
    return rc;
}
