/* modes_damping.c — closed-loop damping against speed (see modes_damping.h). */
#include "modes_damping.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "job.h"
#include "model_args.h"
#include "plot_locus.h"
#include "table_out.h"

static rb_status at_speed(void *user, double value, rb_params *p, rb_sim_options *o, rb_error *err)
{
    char speed[64];
    snprintf(speed, sizeof speed, "motion.speed=%.17g", value);
    return job_params_with(user, speed, p, o, err);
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
    else if (table_write(file, cols, 5, rows, why, sizeof why) != 0)
        rc = cli_fail("%s", why);
    for (int k = 0; k < 5; k++) free(c[k]);
    return rc;
}

/* The locus over the speeds, written to the table and the plot (NULL: none). 0, or an exit status (reported). */
static int compute_and_write(const cmdline *cmd, const double *speeds, int n, int count, atomic_file *file,
                             atomic_file *pf)
{
    rb_error err = {RB_OK, ""};
    rb_locus *l = NULL;
    char why[512];
    int rc = CLI_EXIT_FAILURE;
    rb_status st = rb_locus_compute(at_speed, (void *)cmd, speeds, n, count, &l, &err);
    if (st != RB_OK) return cli_fail_lib(st, &err);
    if (write_table(l, file) != 0) goto done;
    if (pf && plot_locus_damping(pf, l, "hub speed [rad/s]", "Closed-loop damping of the lowest modes against speed",
                                 why, sizeof why) != 0) {
        cli_fail("%s", why);
        goto done;
    }
    rc = 0;
done:
    rb_locus_destroy(l);
    return rc;
}

int modes_damping_run(const cmdline *cmd, const double *speeds, int n, int count, const char *output,
                      const char *plot)
{
    atomic_file *file = NULL, *pf = NULL;
    char why[512], first[64];
    int rc;
    job j;
    if (plot && plot_check_driver(plot_format_of(plot), why, sizeof why) != 0) return cli_fail("%s", why);
    for (int k = 1; k < n; k++)
        if (!(speeds[k] > speeds[k - 1]))
            return cli_usage_error("modes", "--damping needs strictly increasing speeds (%g after %g)", speeds[k],
                                   speeds[k - 1]);
    if (n < 2) return cli_usage_error("modes", "--damping needs at least 2 speeds");
    if (count > 64) return cli_usage_error("modes", "--damping follows at most 64 modes (--count %d)", count);
    snprintf(first, sizeof first, "motion.speed=%.17g", speeds[0]);
    if ((rc = job_start(&j, "modes", cmd, 0)) < 0 && (rc = job_inputs_at(&j, cmd, first)) < 0 &&
        (file = job_open(&j, "-o", output ? output : "-", NULL, &rc)) &&
        (!plot || (pf = job_open(&j, "--plot", plot, NULL, &rc))) &&
        (rc = compute_and_write(cmd, speeds, n, count, file, pf)) == 0)
        rc = job_commit(&j);
    return job_end(&j, rc);
}
