/*
 * rotbeam sweep: a parameter study over the full grid of one or more --vary lists. Every case is
 * the model (file, --set list) with the case's values applied as further --set assignments; the
 * chosen metrics (natural frequencies, stability verdict and least damping, simulation peaks)
 * give one CSV row per case, in grid order. A failing case gives a row with its error message.
 *
 * The cases run in parallel (OpenMP). Finished rows wait in a bounded window and are written in
 * grid order as soon as every earlier case is done, so memory does not grow with the grid.
 */
#include <cblas.h> /* openblas_set_num_threads */
#include <errno.h>
#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "args.h"
#include "atomic_file.h"
#include "cli.h"
#include "csv.h"
#include "model_args.h"
#include "progress.h"

#define MAX_OMEGA 20           /* omega1 .. omega20 */
#define MAX_VALUES ARGS_MAX_SPEEDS /* values one --vary list may produce */
#define MAX_CASES 100000000L   /* cases of the whole grid */
#define MAX_THREADS 4096
#define WINDOW_PER_THREAD 64   /* finished rows that may wait for an earlier case, per thread */
#define LATE_FRACTION 0.75     /* tip_max_late: over the last 25 % of output.duration */

static const char usage[] =
    "Usage: rotbeam sweep [MODEL.ini] --vary KEY=LIST [--vary ...] --metrics LIST [options]\n"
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
    "  --metrics LIST     comma list of:\n"
    "                       omega1 .. omega20  clamped in-plane natural frequencies of\n"
    "                                     the simplified model at motion.speed [rad/s]\n"
    "                       verdict       stability verdict of the closed loop:\n"
    "                                     stable, marginal or unstable\n"
    "                       least_damping damping ratio of the least damped\n"
    "                                     non-rigid eigenvalue\n"
    "                       tip_max       largest |tip deflection| of the simulation [m]\n"
    "                       tip_max_late  the same over the last 25 % of output.duration\n"
    "                       peak_torque   largest |hub torque| of the simulation [N m]\n"
    "  --set SECTION.KEY=VALUE\n"
    "                     override one model key after the file (before the case's\n"
    "                     values); repeatable, applied in order\n"
    "  -o, --output FILE  write the CSV to FILE instead of stdout ('-': stdout); the\n"
    "                     file appears only when complete\n"
    "  --threads N        cases computed at the same time, 1..4096 (default: all cores)\n"
    "  -h, --help         show this help\n"
    "\n"
    "CSV columns: case (from 1, in grid order), the varied keys, the metrics in the\n"
    "order given, and error (empty, or the case's one-line error message; the\n"
    "metrics it could not compute are then empty). The rows do not depend on\n"
    "--threads.\n"
    "\n"
    "Exit status: 0 the study ran (also when cases failed), 1 failed (model file,\n"
    "unknown --vary key, output file), 2 bad command line.\n"
    "\n"
    "Examples:\n"
    "  rotbeam sweep --vary motion.speed=0:0.5:4.5 --metrics omega1,omega2,omega3\n"
    "  rotbeam sweep --set model.type=simplified --set motion.speed=0.3 \\\n"
    "      --set ppf.enabled=true --set mef.enabled=true --set mef.g1=90 \\\n"
    "      --set mef.g2=30 --vary mef.g3=0:5:40 --metrics verdict,least_damping\n";

static int run(int argc, char **argv);

const cli_command cli_cmd_sweep = {
    "sweep", run, "parameter study over a grid of model values, one CSV row per case", usage};

/* ---- the command line ---------------------------------------------------------------------- */

typedef enum metric_kind {
    METRIC_OMEGA,
    METRIC_VERDICT,
    METRIC_LEAST_DAMPING,
    METRIC_TIP_MAX,
    METRIC_TIP_MAX_LATE,
    METRIC_PEAK_TORQUE
} metric_kind;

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
} vary;

typedef struct sweep_args {
    const char *model_path;
    const char **sets;
    int nsets;
    const char **vary_texts;
    int nvary;
    const char *metrics_text;
    const char *output; /* NULL or "-": stdout */
    const char *threads_text;
    /* validated */
    vary *vary;
    metric *metrics;
    int nmetrics;
    int omega_count; /* largest omega K asked for (0: none) */
    int need_stability, need_sim;
    long ncases;
    int threads;
} sweep_args;

static int bad_value(const char *option, const char *value, const char *expected)
{
    return cli_usage_error("sweep", "invalid value '%s' for %s: %s", value, option, expected);
}

static int parse(int argc, char **argv, sweep_args *a)
{
    int options_done = 0;

    a->sets = malloc((size_t)argc * sizeof *a->sets);
    a->vary_texts = malloc((size_t)argc * sizeof *a->vary_texts);
    if (!a->sets || !a->vary_texts)
        return cli_fail("out of memory");

    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i], *value = NULL;
        const char **slot = NULL;
        int m = 0;

        if (options_done || arg[0] != '-' || arg[1] == '\0') {
            if (a->model_path)
                return cli_usage_error("sweep", "only one model file may be given ('%s', then '%s')",
                                       a->model_path, arg);
            a->model_path = arg;
            continue;
        }
        if (strcmp(arg, "--") == 0) {
            options_done = 1;
            continue;
        }
        if (strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0) {
            cli_print_usage(&cli_cmd_sweep, stdout);
            return CLI_EXIT_OK;
        }
        {
            const struct {
                const char *name;
                const char **slot;
            } table[] = {
                {"--metrics", &a->metrics_text}, {"-o", &a->output},
                {"--output", &a->output},        {"--threads", &a->threads_text},
            };
            for (size_t k = 0; k < sizeof table / sizeof table[0] && !m; k++)
                if ((m = args_match(argc, argv, &i, table[k].name, &value)) != 0)
                    slot = table[k].slot;
            if (!m && (m = args_match(argc, argv, &i, "--set", &value)) > 0)
                a->sets[a->nsets++] = value;
            else if (!m && (m = args_match(argc, argv, &i, "--vary", &value)) > 0)
                a->vary_texts[a->nvary++] = value;
        }
        if (m < 0)
            return cli_usage_error("sweep", "option %s needs a value", arg);
        if (m == 0)
            return cli_usage_error("sweep", "unknown option '%s'", arg);
        if (slot)
            *slot = value; /* the last of a repeated option wins */
    }
    return -1;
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
 * Parses LIST into v's values: comma items, each a word (numeric = 0) or a finite number or an
 * inclusive range start:step:stop (numeric = 1). Returns 0, or -1 with the reason in why, or -2
 * without memory.
 */
static int parse_list(vary *v, const char *list, int numeric, char *why, size_t whysz)
{
    const char *p = list;

    v->values = calloc(MAX_VALUES, sizeof *v->values);
    v->columns = calloc(MAX_VALUES, sizeof *v->columns);
    if (!v->values || !v->columns)
        return -2;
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
        } else if (!numeric) {
            if (v->n >= MAX_VALUES) {
                snprintf(why, whysz, "more than %d values", MAX_VALUES);
                rc = -1;
            } else {
                v->values[v->n] = item;
                if (!(v->columns[v->n] = strdup(item)))
                    rc = -2;
                v->n++;
                item = NULL;
            }
        } else {
            char *c1 = strchr(item, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
            double start, step, stop;
            if (!c1) {
                if (args_parse_double(item, &start) != 0) {
                    snprintf(why, whysz, "'%s' is not a finite number", item);
                    rc = -1;
                } else {
                    rc = add_number(v, start);
                }
            } else if (!c2 || strchr(c2 + 1, ':')) {
                snprintf(why, whysz, "'%s' is not a range start:step:stop", item);
                rc = -1;
            } else {
                *c1 = *c2 = '\0';
                if (args_parse_double(item, &start) != 0 || args_parse_double(c1 + 1, &step) != 0 ||
                    args_parse_double(c2 + 1, &stop) != 0) {
                    snprintf(why, whysz, "a range needs three finite numbers start:step:stop");
                    rc = -1;
                } else if (step == 0 || (step > 0 && start > stop) || (step < 0 && start < stop)) {
                    snprintf(why, whysz,
                             "the range %g:%g:%g does not reach its stop (step must be non-zero "
                             "and point from start to stop)",
                             start, step, stop);
                    rc = -1;
                } else {
                    double span = (stop - start) / step;
                    if (!(span < MAX_VALUES)) {
                        snprintf(why, whysz, "more than %d values", MAX_VALUES);
                        rc = -1;
                    }
                    long count = (long)floor(span + 1e-9) + 1;
                    for (long k = 0; k < count && rc == 0; k++) {
                        double x = start + (double)k * step;
                        if (k == count - 1 && fabs(x - stop) <= 1e-9 * fabs(step))
                            x = stop;
                        rc = add_number(v, x);
                        if (rc == -1)
                            snprintf(why, whysz, "more than %d values", MAX_VALUES);
                    }
                }
            }
        }
        if (rc == -1 && v->n >= MAX_VALUES && !why[0])
            snprintf(why, whysz, "more than %d values", MAX_VALUES);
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
        if (strcmp(item, "verdict") == 0) {
            m->kind = METRIC_VERDICT;
            a->need_stability = 1;
        } else if (strcmp(item, "least_damping") == 0) {
            m->kind = METRIC_LEAST_DAMPING;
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
        } else if (strncmp(item, "omega", 5) == 0 && item[5] != '+' && item[5] != '-' &&
                   args_parse_int(item + 5, 1, MAX_OMEGA, &k) == 0) {
            m->kind = METRIC_OMEGA;
            m->mode = k;
            if (k > a->omega_count)
                a->omega_count = k;
        } else {
            int rc = cli_usage_error("sweep",
                                     "unknown metric '%s' in --metrics; known: omega1 .. omega%d, "
                                     "verdict, least_damping, tip_max, tip_max_late, peak_torque",
                                     item, MAX_OMEGA);
            free(item);
            return rc;
        }
        snprintf(m->name, sizeof m->name, "%s", item);
        for (int j = 0; j < a->nmetrics; j++) {
            if (strcmp(a->metrics[j].name, m->name) == 0) {
                free(item);
                return bad_value("--metrics", a->metrics_text, "a metric is named twice");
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

/* Checks every option value (the keys' existence is checked later, by the model). */
static int validate(sweep_args *a)
{
    int rc;

    if (a->nvary == 0)
        return cli_usage_error("sweep", "no --vary KEY=LIST given");
    if (!a->metrics_text)
        return cli_usage_error("sweep", "no --metrics LIST given");
    for (int s = 0; s < a->nsets; s++)
        if (model_args_check_set(a->sets[s]) != 0)
            return bad_value("--set", a->sets[s], "expected SECTION.KEY=VALUE, e.g. beam.length=2");
    if (a->output && !*a->output)
        return bad_value("-o", a->output, "expected a file name, or - for stdout");
    if (a->threads_text) {
        if (args_parse_int(a->threads_text, 1, MAX_THREADS, &a->threads) != 0)
            return bad_value("--threads", a->threads_text, "expected an integer from 1 to 4096");
    } else {
        a->threads = omp_get_max_threads();
    }
    if ((rc = parse_metrics(a)) >= 0)
        return rc;

    if (!(a->vary = calloc((size_t)a->nvary, sizeof *a->vary)))
        return cli_fail("out of memory");
    a->ncases = 1;
    for (int k = 0; k < a->nvary; k++) {
        vary *v = &a->vary[k];
        const char *text = a->vary_texts[k], *eq = strchr(text, '=');
        const char *type;
        char why[256] = "";
        char *key;
        int prc;

        v->text = text;
        if (model_args_check_set(text) != 0)
            return bad_value("--vary", text, "expected SECTION.KEY=LIST, e.g. motion.speed=0:0.5:3");
        if (!(key = dup_trimmed(text, (size_t)(eq - text))))
            return cli_fail("out of memory");
        snprintf(v->key, sizeof v->key, "%s", key);
        free(key);
        for (int j = 0; j < k; j++)
            if (strcmp(a->vary[j].key, v->key) == 0)
                return bad_value("--vary", text, "this key is already varied");
        type = key_type(v->key);
        prc = parse_list(v, eq + 1, type && (strcmp(type, "real") == 0 || strcmp(type, "integer") == 0),
                         why, sizeof why);
        if (prc == -2)
            return cli_fail("out of memory");
        if (prc != 0)
            return bad_value("--vary", text, why);
        if (a->ncases > MAX_CASES / v->n)
            return cli_usage_error("sweep", "the grid has more than %ld cases", MAX_CASES);
        a->ncases *= v->n;
    }
    return -1;
}

static void args_free(sweep_args *a)
{
    if (a->vary) {
        for (int k = 0; k < a->nvary; k++) {
            vary *v = &a->vary[k];
            for (int j = 0; j < v->n; j++) {
                free(v->values ? v->values[j] : NULL);
                free(v->columns ? v->columns[j] : NULL);
            }
            free(v->values);
            free(v->columns);
        }
    }
    free(a->vary);
    free(a->metrics);
    free(a->sets);
    free(a->vary_texts);
}

/* ---- one case ------------------------------------------------------------------------------- */

typedef struct case_result {
    int have_omega, have_stability, have_sim;
    double omega[MAX_OMEGA];
    rb_verdict verdict;
    double least_damping;
    double tip_max, tip_max_late, peak_torque;
    rb_error err; /* status RB_OK: no error */
} case_result;

typedef struct sim_peaks {
    double late_from; /* [s] */
    double tip_max, tip_max_late, peak_torque;
} sim_peaks;

static int on_sample(void *user, const rb_sample *s)
{
    sim_peaks *p = user;
    double tip = fabs(s->tip_deflection), torque = fabs(s->hub_torque);
    p->tip_max = fmax(p->tip_max, tip);
    if (s->t >= p->late_from)
        p->tip_max_late = fmax(p->tip_max_late, tip);
    p->peak_torque = fmax(p->peak_torque, torque);
    return 0;
}

/* The assignment "key=value" of grid value j of v into a new string (NULL: no memory). */
static char *assignment(const vary *v, int j)
{
    size_t n = strlen(v->key) + strlen(v->values[j]) + 2;
    char *s = malloc(n);
    if (s)
        snprintf(s, n, "%s=%s", v->key, v->values[j]);
    return s;
}

/* The grid indices of case c (the last key varies fastest). */
static void case_indices(const sweep_args *a, long c, int *idx)
{
    for (int k = a->nvary - 1; k >= 0; k--) {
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
static void compute_case(const sweep_args *a, long c, case_result *r)
{
    int nsets = a->nsets + a->nvary, *idx = malloc((size_t)a->nvary * sizeof *idx);
    const char **sets = malloc((size_t)nsets * sizeof *sets);
    char **owned = calloc((size_t)a->nvary, sizeof *owned);
    rb_error err = {RB_OK, ""};
    model_args m;
    rb_status st;

    memset(r, 0, sizeof *r);
    memset(&m, 0, sizeof m);
    r->err.status = RB_OK;
    if (!idx || !sets || !owned) {
        r->err.status = RB_ERR_NOMEM;
        snprintf(r->err.message, sizeof r->err.message, "out of memory");
        goto done;
    }
    case_indices(a, c, idx);
    for (int s = 0; s < a->nsets; s++)
        sets[s] = a->sets[s];
    for (int k = 0; k < a->nvary; k++) {
        if (!(owned[k] = assignment(&a->vary[k], idx[k]))) {
            r->err.status = RB_ERR_NOMEM;
            snprintf(r->err.message, sizeof r->err.message, "out of memory");
            goto done;
        }
        sets[a->nsets + k] = owned[k];
    }
    if ((st = model_args_load(&m, a->model_path, sets, nsets, &err)) != RB_OK) {
        set_error(r, st, &err);
        goto done;
    }

    if (a->omega_count > 0) {
        rb_modal_options o;
        rb_modal *modal = NULL;
        rb_modal_options_default(&o); /* clamped, in-plane, simplified */
        o.count = a->omega_count;
        st = rb_modal_create(&m.params, &o, &modal, &err);
        if (st == RB_OK)
            st = rb_modal_solve(modal, m.options.speed, r->omega, NULL, NULL, &err);
        rb_modal_destroy(modal);
        if (st != RB_OK) {
            set_error(r, st, &err);
            goto done;
        }
        r->have_omega = 1;
    }
    if (a->need_stability) {
        rb_stability *s = NULL;
        if ((st = rb_stability_compute(&m.params, &m.options, &s, &err)) != RB_OK) {
            set_error(r, st, &err);
            goto done;
        }
        int least = rb_stability_least_damped(s);
        rb_eigenvalue e;
        r->verdict = rb_stability_verdict(s);
        r->least_damping = NAN;
        if (least >= 0 && rb_stability_get(s, least, &e) == RB_OK)
            r->least_damping = e.damping_ratio + 0.0;
        rb_stability_destroy(s);
        r->have_stability = 1;
    }
    if (a->need_sim) {
        rb_sim *sim = NULL;
        sim_peaks p = {LATE_FRACTION * m.options.duration - 1e-9 * m.options.step, 0, 0, 0};
        st = rb_sim_create(&m.params, &m.options, &sim, &err);
        if (st == RB_OK)
            st = rb_sim_run(sim, on_sample, &p, NULL, NULL, &err);
        rb_sim_destroy(sim);
        if (st != RB_OK) {
            set_error(r, st, &err);
            goto done;
        }
        r->tip_max = p.tip_max;
        r->tip_max_late = p.tip_max_late;
        r->peak_torque = p.peak_torque;
        r->have_sim = 1;
    }

done:
    model_args_release(&m);
    if (owned)
        for (int k = 0; k < a->nvary; k++)
            free(owned[k]);
    free(owned);
    free(sets);
    free(idx);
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
    for (int k = 0; k < a->nvary; k++) {
        putc(',', out);
        put_field(out, a->vary[k].key);
    }
    for (int j = 0; j < a->nmetrics; j++)
        fprintf(out, ",%s", a->metrics[j].name);
    fputs(",error\n", out);
}

static void write_row(FILE *out, const sweep_args *a, long c, const case_result *r)
{
    char buf[CSV_DOUBLE_SIZE];
    int idx[64], *ip = a->nvary <= 64 ? idx : malloc((size_t)a->nvary * sizeof *ip);

    fprintf(out, "%ld", c + 1);
    if (ip) {
        case_indices(a, c, ip);
        for (int k = 0; k < a->nvary; k++) {
            putc(',', out);
            put_field(out, a->vary[k].columns[ip[k]]);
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

/* The finished rows waiting for the earlier cases: slot c % window holds case c. */
typedef struct window {
    long size;
    case_result *rows;
    unsigned char *done;
    long next; /* the first case not yet written */
    long finished;
} window;

/* Checks every varied key with one assignment on a scratch model. Returns 0 or an exit status. */
static int check_keys(const sweep_args *a)
{
    rb_model *scratch = NULL;
    rb_error err = {RB_OK, ""};
    rb_status st = rb_model_create(&scratch, &err);
    int rc = 0;

    if (st != RB_OK)
        return cli_fail_lib(st, &err);
    for (int k = 0; k < a->nvary && rc == 0; k++) {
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

static int sweep(sweep_args *a)
{
    atomic_file *file = NULL;
    FILE *out = stdout;
    window w;
    progress bar;
    char why[512];
    int rc, write_failed = 0;

    memset(&w, 0, sizeof w);
    /* The model file and --set list once, so that their mistakes are the study's, not each case's. */
    {
        rb_error err = {RB_OK, ""};
        rb_model *model = NULL;
        rb_status st = rb_model_create(&model, &err);
        if (st == RB_OK && a->model_path)
            st = rb_model_read_ini(model, a->model_path, &err);
        for (int s = 0; st == RB_OK && s < a->nsets; s++)
            st = rb_model_set(model, a->sets[s], &err);
        rb_model_destroy(model);
        if (st != RB_OK)
            return cli_fail_lib(st, &err);
    }
    if ((rc = check_keys(a)) != 0)
        return rc;

    if (a->output && strcmp(a->output, "-") != 0) {
        if (!(file = atomic_file_open(a->output, why, sizeof why)))
            return cli_fail("%s", why);
        out = atomic_file_stream(file);
    }

    w.size = (long)a->threads * WINDOW_PER_THREAD;
    if (w.size > a->ncases)
        w.size = a->ncases;
    w.rows = calloc((size_t)w.size, sizeof *w.rows);
    w.done = calloc((size_t)w.size, 1);
    if (!w.rows || !w.done) {
        rc = cli_fail("out of memory");
        goto done;
    }

    openblas_set_num_threads(1); /* the parallelism is over the cases */
    write_header(out, a);
    progress_begin(&bar, "sweep");

#pragma omp parallel for schedule(dynamic) num_threads(a->threads)
    for (long c = 0; c < a->ncases; c++) {
        case_result r;
        int room = 0;

        /* Wait for room in the window. The earlier cases are all handed out already (dynamic
         * schedules in order) and none of them waits, so this ends. */
        for (;;) {
            long next;
#pragma omp atomic read
            next = w.next;
            if ((room = c < next + w.size) != 0)
                break;
            nanosleep(&(struct timespec){0, 1000000}, NULL);
        }
        compute_case(a, c, &r);
#pragma omp critical(rotbeam_sweep_window)
        {
            w.rows[c % w.size] = r;
            w.done[c % w.size] = 1;
            w.finished++;
            while (w.next < a->ncases && w.done[w.next % w.size]) {
                write_row(out, a, w.next, &w.rows[w.next % w.size]);
                w.done[w.next % w.size] = 0;
#pragma omp atomic update
                w.next++;
            }
            progress_update(&bar, (double)w.finished / (double)a->ncases);
        }
    }
    progress_end(&bar);

    if (ferror(out) || (!file && fflush(stdout) != 0))
        write_failed = 1;
    if (file) {
        rc = atomic_file_commit(file, why, sizeof why);
        file = NULL;
        rc = rc != 0 ? cli_fail("%s", why) : CLI_EXIT_OK;
    } else if (write_failed) {
        rc = cli_fail("cannot write to standard output: %s", strerror(errno ? errno : EIO));
    } else {
        rc = CLI_EXIT_OK;
    }

done:
    atomic_file_abort(file);
    free(w.rows);
    free(w.done);
    return rc;
}

static int run(int argc, char **argv)
{
    sweep_args a;
    int rc;

    memset(&a, 0, sizeof a);
    rc = parse(argc, argv, &a);
    if (rc < 0)
        rc = validate(&a);
    if (rc < 0)
        rc = sweep(&a);
    args_free(&a);
    return rc;
}
