/*
 * Time-domain benchmark (issue "Time-domain dynamics"): the Kane, Ryan & Banerjee spin-up,
 * 20 s, full model, rtol = 1e-6, atol = 1e-9.
 *  1. rotbeam at n = 8, 16, 64, 256, 1024 elements: wall time, steps, Jacobians, cost per step
 *     and per step and element (linear growth means the last column stays flat);
 *  2. side by side at n = 16: the dense NumPy/SciPy implementation (bench/scipy_reference.py,
 *     solve_ivp Radau with a dense analytic Jacobian, Debian's python3-scipy) against rotbeam,
 *     both compared with a tight-tolerance rotbeam reference (rtol 1e-10) so the ratio is quoted
 *     at equal (or better) accuracy.
 * Usage: bench_sim [--quick] [--python /usr/bin/python3] [--script bench/scipy_reference.py]
 */
#include <cblas.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rotbeam.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

typedef struct series {
    int n;
    double tip[256]; /* every 0.1 s over 20 s: 201 values */
} series;

static int record(void *user, const rb_sample *s)
{
    series *sr = user;
    if (sr->n < 256) sr->tip[sr->n++] = s->tip_deflection;
    return 0;
}

static rb_params kane(int n)
{
    rb_params p;
    rb_params_default(&p);
    p.beam.length = 10.0;
    p.beam.density = 3000.0;
    p.beam.area = 4e-4;       /* rho A = 1.2 kg/m, EA = 2.8e7 N */
    p.beam.youngs_modulus = 7e10;
    p.beam.second_moment = 2e-7; /* EI = 1.4e4 N m^2 */
    p.hub.radius = 0.0;
    p.elements = n;
    return p;
}

static int run(int n, double rtol, double atol, series *sr, double *wall, rb_sim_stats *st)
{
    rb_params p = kane(n);
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_FULL;
    o.profile = RB_MOTION_SPINUP;
    o.speed = 6.0;
    o.spinup_time = 15.0;
    o.duration = 20.0;
    o.step = 0.1;
    o.rtol = rtol;
    o.atol = atol;
    rb_sim *s = NULL;
    rb_error err;
    if (rb_sim_create(&p, &o, &s, &err) != RB_OK) {
        fprintf(stderr, "bench_sim: %s\n", err.message);
        return 1;
    }
    if (sr) sr->n = 0;
    const double t0 = now();
    rb_status rs = rb_sim_run(s, sr ? record : NULL, sr, NULL, NULL, &err);
    *wall = now() - t0;
    rb_sim_get_stats(s, st);
    rb_sim_destroy(s);
    if (rs != RB_OK) {
        fprintf(stderr, "bench_sim: %s\n", err.message);
        return 1;
    }
    return 0;
}

static double max_diff(const series *a, const series *b)
{
    double m = 0;
    const int n = a->n < b->n ? a->n : b->n;
    for (int i = 0; i < n; i++) m = fmax(m, fabs(a->tip[i] - b->tip[i]));
    return m;
}

int main(int argc, char **argv)
{
    int quick = 0;
    const char *python = "/usr/bin/python3", *script = "bench/scipy_reference.py";
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--quick")) quick = 1;
        else if (!strcmp(argv[i], "--python") && i + 1 < argc) python = argv[++i];
        else if (!strcmp(argv[i], "--script") && i + 1 < argc) script = argv[++i];
    }
    openblas_set_num_threads(1);
    printf("rotbeam %s time-domain benchmark: Kane et al. spin-up to 6 rad/s in 15 s, 20 s, full model\n",
           rb_version());
    printf("%6s %8s %8s %8s %10s %12s %16s\n", "n", "dofs", "steps", "jacs", "wall_s", "us/step", "us/(step*elem)");
    const int ns[5] = {8, 16, 64, 256, 1024};
    for (int i = 0; i < (quick ? 3 : 5); i++) {
        double wall;
        rb_sim_stats st;
        if (run(ns[i], 1e-6, 1e-9, NULL, &wall, &st)) return 1;
        printf("%6d %8d %8ld %8ld %10.4f %12.2f %16.4f\n", ns[i], 3 * ns[i], st.steps, st.jacobian_evals, wall,
               1e6 * wall / st.steps, 1e6 * wall / st.steps / ns[i]);
        fflush(stdout);
    }

    /* side by side at n = 16 */
    series ref, rb6, rb7, py;
    double wref, w6, w7, wpy = NAN;
    rb_sim_stats st;
    if (run(16, 1e-10, 1e-13, &ref, &wref, &st)) return 1;
    if (run(16, 1e-6, 1e-9, &rb6, &w6, &st)) return 1;
    if (run(16, 1e-7, 1e-10, &rb7, &w7, &st)) return 1;
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "%s %s --elements 16 --duration 20 --rtol 1e-6 --atol 1e-9 --out /tmp/rotbeam_bench_py.csv",
             python, script);
    FILE *pp = popen(cmd, "r");
    char line[1024] = "";
    if (pp) {
        if (!fgets(line, sizeof line, pp)) line[0] = 0;
        pclose(pp);
    }
    const char *ws = strstr(line, "wall_s=");
    if (ws) wpy = atof(ws + 7);
    py.n = 0;
    FILE *f = fopen("/tmp/rotbeam_bench_py.csv", "r");
    if (f) {
        char buf[256];
        if (fgets(buf, sizeof buf, f)) /* header */
            while (fgets(buf, sizeof buf, f) && py.n < 256) {
                double t, tip, ax;
                if (sscanf(buf, "%lf,%lf,%lf", &t, &tip, &ax) == 3) py.tip[py.n++] = tip;
            }
        fclose(f);
    }
    if (!isfinite(wpy) || py.n < 2) {
        printf("SciPy comparison skipped: could not run '%s'\n", cmd);
        return 0;
    }
    const double e6 = max_diff(&rb6, &ref), e7 = max_diff(&rb7, &ref), epy = max_diff(&py, &ref);
    printf("\nn = 16, max |tip deflection error| over 0..20 s against rotbeam at rtol 1e-10:\n");
    printf("  %-34s %10.4f s   error %.2e m\n", "rotbeam, rtol 1e-6", w6, e6);
    printf("  %-34s %10.4f s   error %.2e m\n", "rotbeam, rtol 1e-7", w7, e7);
    printf("  %-34s %10.4f s   error %.2e m\n", "SciPy solve_ivp Radau, rtol 1e-6", wpy, epy);
    const double wrb = e6 <= epy ? w6 : w7;
    const double erb = e6 <= epy ? e6 : e7;
    printf("ratio at equal or better accuracy (rotbeam error %.2e <= SciPy %.2e: %s): %.0fx\n", erb, epy,
           erb <= epy ? "yes" : "no", wpy / wrb);
    return 0;
}
