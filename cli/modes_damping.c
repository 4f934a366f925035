/* modes_damping.c — closed-loop damping against speed (see modes_damping.h). */
#include "modes_damping.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model_args.h"
#include "plot_locus.h"
#include "table_out.h"

static rb_status at_speed(void *user, double value, rb_params *p, rb_sim_options *o, rb_error *err)
{
    const cmdline *cmd = user;
    const char **sets = malloc((size_t)(cmd->sets.n + 1) * sizeof *sets);
    char speed[64];
    if (!sets) {
        err->status = RB_ERR_NOMEM;
        snprintf(err->message, sizeof err->message, "out of memory");
        return RB_ERR_NOMEM;
    }
    for (int k = 0; k < cmd->sets.n; k++) sets[k] = cmd->sets.item[k];
    snprintf(speed, sizeof speed, "motion.speed=%.17g", value);
    sets[cmd->sets.n] = speed;
    model_args m;
    rb_status st = model_args_load(&m, cmd->model_path, sets, cmd->sets.n + 1, err);
    free(sets);
    if (st != RB_OK) return st;
    *p = m.params;
    *o = m.options;
    o->torque_t = o->torque_v = NULL; /* the table belongs to m; a linearisation does not use it */
    o->torque_n = 0;
    model_args_release(&m);
    return RB_OK;
}

static int write_table(const rb_locus *l, atomic_file *file)
{
    const int n = rb_locus_point_count(l), K = rb_locus_mode_count(l);
    const size_t rows = (size_t)n * K;
    double *c[5];
    int ok = 1, rc = 0;
    char why[512];
    for (int k = 0; k < 5; k++) ok &= (c[k] = malloc(rows * sizeof **c)) != NULL;
    for (size_t r = 0; ok && r < rows; r++) {
        double v, re, im;
        rb_locus_get(l, (int)(r / K), (int)(r % K), &v, &re, &im, NULL);
        c[0][r] = v;
        c[1][r] = (double)(r % K + 1);
        c[2][r] = hypot(re, im);
        c[3][r] = -re / hypot(re, im);
        c[4][r] = re;
    }
    const table_column cols[5] = {{"speed_rad_s", .num = c[0]}, {"branch", .num = c[1]},
                                  {"frequency_rad_s", .num = c[2]}, {"damping_ratio", .num = c[3]},
                                  {"re_per_s", .num = c[4]}};
    if (!ok) rc = cli_fail("out of memory");
    else if (file ? table_write(file, cols, 5, rows, why, sizeof why) != 0 : table_write_csv(stdout, cols, 5, rows) != 0)
        rc = file ? cli_fail("%s", why) : cli_fail("cannot write to standard output");
    for (int k = 0; k < 5; k++) free(c[k]);
    return rc;
}

int modes_damping_run(const cmdline *cmd, const double *speeds, int n, int count, const char *output,
                      const char *plot)
{
    rb_error err = {RB_OK, ""};
    rb_locus *l = NULL;
    atomic_file *file = NULL, *pf = NULL;
    char why[512];
    int rc = CLI_EXIT_FAILURE;
    if (plot && plot_check_driver(plot_format_of(plot), why, sizeof why) != 0) return cli_fail("%s", why);
    for (int j = 1; j < n; j++)
        if (!(speeds[j] > speeds[j - 1]))
            return cli_usage_error("modes", "--damping needs strictly increasing speeds (%g after %g)", speeds[j],
                                   speeds[j - 1]);
    if (n < 2) return cli_usage_error("modes", "--damping needs at least 2 speeds");
    if (count > 64) return cli_usage_error("modes", "--damping follows at most 64 modes (--count %d)", count);
    rb_status st = rb_locus_compute(at_speed, (void *)cmd, speeds, n, count, &l, &err);
    if (st != RB_OK) return cli_fail_lib(st, &err);
    if (output && strcmp(output, "-") != 0 && !(file = atomic_file_open(output, why, sizeof why))) {
        cli_fail("%s", why);
        goto done;
    }
    if (plot && !(pf = atomic_file_open(plot, why, sizeof why))) {
        cli_fail("%s", why);
        goto done;
    }
    if (write_table(l, file) != 0) goto done;
    if (pf && plot_locus_damping(pf, l, "hub speed [rad/s]", "Closed-loop damping of the lowest modes against speed",
                                 why, sizeof why) != 0) {
        cli_fail("%s", why);
        goto done;
    }
    if (cli_commit(&pf) == 0 && cli_commit(&file) == 0 && cli_flush_stdout() == 0) rc = CLI_EXIT_OK;
done:
    atomic_file_abort(pf);
    atomic_file_abort(file);
    rb_locus_destroy(l);
    return rc;
}
