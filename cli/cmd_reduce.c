/*
 * rotbeam reduce: a modal reduced model of the open-loop plant (rb_plant_reduce) as A, B, C, D
 * (CSV files in a directory, or one .mat file), with its frequency-response error against the
 * full model (rb_freqresp) printed per path.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "args.h"
#include "atomic_file.h"
#include "cli.h"
#include "cmdline.h"
#include "csv.h"
#include "model_args.h"
#include "plant_out.h"
#include "outputs.h"
#include "table_out.h"

#define NBAND 200

static const char usage[] =
    "Usage: rotbeam reduce [MODEL.ini] --modes K [options] -o DIR|FILE.mat\n"
    "\n"
    "A modal reduced model of the open-loop plant of 'rotbeam linearize' (same inputs\n"
    "hub_torque, piezo_moment and outputs tip_deflection, piezo_sensor, root_torque):\n"
    "the free hub's rigid-body rotation and the K lowest flexible modes of the\n"
    "undamped plant at motion.speed, states [eta; d eta/dt] (2 (K + 1) of them), the\n"
    "damping and Coriolis terms projected on the modes. Prints the frequency-response\n"
    "error against the full model, per path: max |G_r - G| / max |G| over the band.\n"
    "\n"
    "Options (--opt VALUE and --opt=VALUE both work):\n"
    "  --modes K          the number of flexible modes kept (1 .. DOFs - 1; required)\n"
    "  --static           add the truncated modes' quasi-static response to D\n"
    "                     (static correction: exact DC response of the beam)\n"
    "  --band A:B         the band of the error [rad/s], 0 < A < B (default 0.2:200),\n"
    "                     200 log-spaced frequencies\n"
    "  -o, --output DIR   A.csv, B.csv, C.csv, D.csv in DIR (made if missing; plain\n"
    "                     numbers as for linearize), or FILE.mat: A, B, C, D and the\n"
    "                     names as cell arrays state_names, input_names, output_names\n"
    "  --set SECTION.KEY=VALUE\n"
    "                     override one model key after the file; repeatable\n"
    "  -h, --help         show this help\n"
    "\n"
    "Exit status: 0 done; 1 failed (model, computation, output); 2 bad command line.\n"
    "\n"
    "Example:\n"
    "  rotbeam reduce --modes 4 --static --set motion.speed=2 -o plant4.mat\n";

static int run(int argc, char **argv);

const cli_command cli_cmd_reduce = {"reduce", run, "modal reduced model (A, B, C, D) with its frequency-response error",
                                    usage};

typedef struct reduce_args {
    cmdline cmd;
    const char *modes_text, *band_text, *output;
    int static_correction;
    int modes;
    double band[2];
} reduce_args;

static int validate(reduce_args *a)
{
    int rc;
    if (!a->modes_text) return cli_usage_error("reduce", "the number of modes is missing: give --modes K");
    if (args_parse_int(a->modes_text, 1, 100000, &a->modes) != 0)
        return cli_bad_value("reduce", "--modes", a->modes_text, "expected an integer from 1 (at most the DOFs - 1)");
    a->band[0] = 0.2;
    a->band[1] = 200.0;
    if (a->band_text) {
        const char *c = strchr(a->band_text, ':');
        char lo[64];
        if (!c || (size_t)(c - a->band_text) >= sizeof lo)
            return cli_bad_value("reduce", "--band", a->band_text, "expected A:B with 0 < A < B [rad/s]");
        memcpy(lo, a->band_text, (size_t)(c - a->band_text));
        lo[c - a->band_text] = '\0';
        if (args_parse_double(lo, &a->band[0]) != 0 || args_parse_double(c + 1, &a->band[1]) != 0 ||
            !(a->band[0] > 0 && a->band[1] > a->band[0]))
            return cli_bad_value("reduce", "--band", a->band_text, "expected A:B with 0 < A < B [rad/s]");
    }
    if ((rc = cmdline_check_sets(&a->cmd, "motion.speed=0.3")) >= 0) return rc;
    if (!a->output) return cli_usage_error("reduce", "the output is missing: give -o DIR or -o FILE.mat");
    if (!*a->output || strcmp(a->output, "-") == 0)
        return cli_bad_value("reduce", "-o", a->output, "expected a directory or a file name ending in .mat");
    return -1;
}

/* the error table on stdout: per path max |G_r - G| / max |G| over the band */
static int print_errors(const reduce_args *a, const rb_params *p, const rb_sim_options *o, const rb_plant *pl,
                        rb_error *err)
{
    double w[NBAND], *fre = malloc(sizeof *fre * NBAND * 8), *fim = malloc(sizeof *fim * NBAND * 8);
    double *rre = malloc(sizeof *rre * NBAND * 6), *rim = malloc(sizeof *rim * NBAND * 6);
    rb_freqresp *f = NULL;
    rb_status st = RB_OK;
    if (!fre || !fim || !rre || !rim) {
        st = RB_ERR_NOMEM;
        snprintf(err->message, sizeof err->message, "out of memory");
    }
    for (int k = 0; k < NBAND; k++) w[k] = a->band[0] * pow(a->band[1] / a->band[0], (double)k / (NBAND - 1));
    if (st == RB_OK) st = rb_freqresp_create(p, o, RB_LOOP_OPEN, &f, err);
    if (st == RB_OK) st = rb_freqresp_eval(f, NBAND, w, fre, fim, NULL, NULL, NULL, err);
    if (st == RB_OK) st = rb_plant_freqresp(pl, NBAND, w, rre, rim, err);
    if (st == RB_OK) {
        int nx;
        rb_plant_size(pl, &nx, NULL, NULL);
        printf("reduced model: %d flexible modes + the rigid hub, %d states%s, at %g rad/s\n", a->modes, nx,
               a->static_correction ? ", static correction" : "", o->speed);
        printf("frequency-response error against the full model (%d states), %d log-spaced frequencies %g..%g rad/s:\n",
               rb_freqresp_state_count(f), NBAND, a->band[0], a->band[1]);
        printf("  %-14s %-16s %14s %14s\n", "input", "output", "max |G|", "rel. error");
        double worst = 0.0;
        for (int i = 0; i < 2; i++)
            for (int oo = 0; oo < 3; oo++) {
                double scale = 0.0, e = 0.0;
                for (int k = 0; k < NBAND; k++) {
                    const size_t af = ((size_t)k * 4 + oo) * 2 + i, ar = ((size_t)k * 3 + oo) * 2 + i;
                    scale = fmax(scale, hypot(fre[af], fim[af]));
                    e = fmax(e, hypot(rre[ar] - fre[af], rim[ar] - fim[af]));
                }
                printf("  %-14s %-16s %14.6g %14.3e\n", rb_freqresp_input_name(i), rb_freqresp_output_name(oo), scale,
                       e / scale);
                worst = fmax(worst, e / scale);
            }
        printf("largest relative error: %.3e\n", worst);
    }
    rb_freqresp_destroy(f);
    free(fre);
    free(fim);
    free(rre);
    free(rim);
    return st == RB_OK ? 0 : cli_fail_lib(st, err);
}

/* The model, the outputs (the directory made, every file checked before the work), the reduced
   plant and its error table, the commit. */
static int reduce(const reduce_args *a)
{
    rb_plant *pl = NULL;
    rb_error err = {RB_OK, ""};
    rb_status st;
    plant_out po;
    int rc;
    job j;

    if ((rc = job_start(&j, "reduce", &a->cmd, 1)) < 0 && (rc = plant_out_open(&po, &j, "-o", a->output, NULL)) < 0) {
        if ((st = rb_plant_reduce(&j.m.params, &j.m.options, a->modes, a->static_correction, &pl, &err)) != RB_OK)
            rc = cli_fail_lib(st, &err);
        else if ((rc = print_errors(a, &j.m.params, &j.m.options, pl, &err)) == 0 && (rc = plant_out_write(&po, pl)) == 0)
            rc = job_commit(&j);
    }
    rb_plant_destroy(pl);
    return job_end(&j, rc);
}

static int parse(int argc, char **argv, reduce_args *a)
{
    const cmdline_option options[] = {
        {"--modes", .value = &a->modes_text}, {"--band", .value = &a->band_text}, {"-o", .value = &a->output},
        {"--output", .value = &a->output},    {"--static", .flag = &a->static_correction},
    };
    return cmdline_parse(&a->cmd, &cli_cmd_reduce, argc, argv, options, CMDLINE_COUNT(options));
}

static void release(reduce_args *a) { cmdline_free(&a->cmd); }

CMDLINE_RUN_STEPS(reduce_args, cmdline_no_init, parse, validate, reduce, release)
