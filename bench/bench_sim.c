/*
 * Time-domain benchmark (issue 10): the two integrators (solver.method = radau | bdf) side by side.
 *  1. Cost per step against n (Kane, Ryan & Banerjee spin-up, full model, 20 s, rtol 1e-6,
 *     atol 1e-9): a flat last column means cost linear in n.
 *  2. Work-precision at n = 8, 16, 64: each run as (wall time, max |tip error| over 0..20 s every
 *     0.1 s) against a tight SciPy Radau reference (bench/scipy_reference.py, rtol 1e-8; at
 *     rtol 1e-10 the script ran for over an hour at n = 16 on the shared machine; at n = 64 a
 *     Radau run at rtol 1e-11 instead, and SciPy only down to rtol 1e-6: see reference()), for
 *     Radau, BDF and the SciPy script at several tolerances; then, for every SciPy point, the
 *     fastest rotbeam run at least as accurate and the speed ratio.
 *  3. The same for a torque-driven free hub (Table 1 system, 1 N m, 10 s) and a digital PPF+MEF
 *     loop (1 ms sample time): steps and time of Radau against BDF at equal accuracy, both
 *     against a tight Radau run (rtol 1e-11), which BDF at its tightest confirms to its accuracy.
 *  4. CLI overhead at n = 16, default tolerances: the whole `rotbeam simulate` process against
 *     the library's integration with and without the output rows.
 * Usage: bench_sim [--quick] [--cli (sections 4 and 5 only)] [--python /usr/bin/python3] [--script bench/scipy_reference.py]
 */
#include <cblas.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "kane_case.h"
#include "rotbeam.h"

#define MAXROWS 1024

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

typedef struct series {
    int n;
    double tip[MAXROWS];
} series;

static int record(void *user, const rb_sample *s)
{
    series *sr = user;
    if (sr->n < MAXROWS) sr->tip[sr->n++] = s->tip_deflection;
    return 0;
}

static int ignore(void *user, const rb_sample *s)
{
    (void)user;
    (void)s;
    return 0;
}

/* one run; sr == NULL: no output callback. Returns 0, or 1 after printing why it failed. */
static int run(const rb_params *p, const rb_sim_options *o, series *sr, double *wall, rb_sim_stats *st)
{
    rb_sim *s = NULL;
    rb_error err;
    if (rb_sim_create(p, o, &s, &err) != RB_OK) {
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
        printf("    (run failed: %s)\n", err.message);
        return 1;
    }
    return 0;
}

static double max_diff(const series *a, const series *b)
{
    double m = 0;
    const int n = a->n < b->n ? a->n : b->n;
    if (n < 2) return INFINITY;
    for (int i = 0; i < n; i++) m = fmax(m, fabs(a->tip[i] - b->tip[i]));
    return m;
}

/* runs the SciPy reference and reads its CSV; returns 0 on success */
static int python_run(const char *python, const char *script, int n, double rtol, double atol, series *sr,
                      double *wall, long *steps)
{
    char cmd[1024], out[] = "/tmp/rotbeam_bench_py_XXXXXX";
    const int fd = mkstemp(out);
    if (fd < 0) return 1;
    close(fd);
    snprintf(cmd, sizeof cmd, "OPENBLAS_NUM_THREADS=1 %s %s --elements %d --duration 20 --rtol %g --atol %g --out %s",
             python, script, n, rtol, atol, out);
    FILE *pp = popen(cmd, "r");
    char line[1024] = "";
    if (!pp) return 1;
    if (!fgets(line, sizeof line, pp)) line[0] = 0;
    const int rc = pclose(pp);
    const char *ws = strstr(line, "wall_s=");
    if (rc != 0 || !ws) {
        unlink(out);
        return 1;
    }
    *wall = atof(ws + 7);
    const char *st = strstr(line, "steps=");
    if (steps) *steps = st ? strtol(st + 6, NULL, 10) : 0;
    sr->n = 0;
    FILE *f = fopen(out, "r");
    if (f) {
        char buf[256];
        if (fgets(buf, sizeof buf, f)) /* header */
            while (fgets(buf, sizeof buf, f) && sr->n < MAXROWS) {
                double t, tip, ax;
                if (sscanf(buf, "%lf,%lf,%lf", &t, &tip, &ax) == 3) sr->tip[sr->n++] = tip;
            }
        fclose(f);
    }
    unlink(out);
    return sr->n < 2;
}

static void cost_per_step(int quick)
{
    /* above n = 256 the round-off of the assembled stiffness (growing like n^4) exceeds rtol 1e-6 and
       rb_sim_create refuses the run (fe/roundoff.h): the fine meshes run at rtol 1e-3 */
    printf("1. cost per step, Kane spin-up, full model, 20 s, rtol 1e-6, atol 1e-9 (n > 256: rtol 1e-3, atol 1e-6)\n");
    printf("%6s %6s %8s %8s %8s %8s %8s %10s %10s %14s\n", "method", "n", "rtol", "dofs", "steps", "rejects", "LUs",
           "wall_s", "us/step", "us/(step*n)");
    const int ns[6] = {8, 16, 64, 256, 1024, 2048};
    for (int m = 0; m < 2; m++)
        for (int i = 0; i < 6; i++) {
            if (m == RB_METHOD_BDF && ns[i] > (quick ? 64 : 1024)) continue;
            const rb_params p = kane(ns[i]);
            const double rtol = ns[i] > 256 ? 1e-3 : 1e-6;
            const rb_sim_options o = kane_options((rb_solver_method)m, rtol, rtol * 1e-3);
            double wall;
            rb_sim_stats st;
            if (run(&p, &o, NULL, &wall, &st)) continue;
            printf("%6s %6d %8.0e %8d %8ld %8ld %8ld %10.4f %10.2f %14.4f\n", m ? "bdf" : "radau", ns[i], rtol, 3 * ns[i],
                   st.steps, st.error_test_fails + st.newton_fails, st.factorizations, wall, 1e6 * wall / st.steps,
                   1e6 * wall / st.steps / ns[i]);
            fflush(stdout);
        }
}

typedef struct point {
    double tol, wall, err;
    long steps;
} point;

/* the fastest point of set at least as accurate as err; -1 if none */
static int fastest_within(const point *set, int n, double err)
{
    int best = -1;
    for (int k = 0; k < n; k++)
        if (set[k].err <= err && (best < 0 || set[k].wall < set[best].wall)) best = k;
    return best;
}

static void print_point(const char *name, const point *pt)
{
    printf("  %-8s rtol %-7.1e %10.4f s %12.2e m %9ld steps %9.1f us/step\n", name, pt->tol, pt->wall, pt->err,
           pt->steps, 1e6 * pt->wall / (double)(pt->steps > 0 ? pt->steps : 1));
}

/* The tight reference of the work-precision study: SciPy Radau at rtol 1e-8 up to n = 16; above,
   a Radau run at rtol 1e-11 (the script at n = 64 had not finished rtol 1e-8 after 48 min of CPU
   time, rtol 1e-7 after more than 10 min; at n = 16 the two references agree to 7e-11 m).
   Returns 0 on success. */
static int reference(int n, const char *python, const char *script, series *ref)
{
    double wref = 0;
    if (n > 16) {
        const rb_params p = kane(n);
        const rb_sim_options o = kane_options(RB_METHOD_RADAU, 1e-11, 1e-14);
        rb_sim_stats st;
        if (run(&p, &o, ref, &wref, &st)) return 1;
        printf("\n2. n = %d, work-precision: max |tip error| over 0..20 s (every 0.1 s) against Radau at\n"
               "   rtol 1e-11, atol 1e-14 (%.2f s, %ld steps; SciPy at rtol 1e-8 does not finish in an hour here)\n",
               n, wref, st.steps);
        return 0;
    }
    if (python_run(python, script, n, 1e-8, 1e-11, ref, &wref, NULL)) {
        printf("SciPy comparison at n = %d skipped: could not run %s %s\n", n, python, script);
        return 1;
    }
    printf("\n2. n = %d, work-precision: max |tip error| over 0..20 s (every 0.1 s) against SciPy Radau at\n"
           "   rtol 1e-8, atol 1e-11 (its own time %.2f s)\n",
           n, wref);
    return 0;
}

static int work_precision(int n, const char *python, const char *script, int quick)
{
    series ref;
    if (reference(n, python, script, &ref)) return 1;
    point rad[33], bdf[7], sci[10];
    int nr = 0, nb = 0, ns = 0;
    const rb_params p = kane(n);
    /* radau on a quarter-decade grid (equal accuracy within a factor 1.8 in tolerance, about 10 %
       in steps), each run the fastest of 3 (the machine may be shared; the runs are deterministic) */
    for (int i = 0; i < 33; i++) {
        const double tol = pow(10.0, -3 - 0.25 * i);
        const rb_sim_options o = kane_options(RB_METHOD_RADAU, tol, tol * 1e-3);
        series sr;
        rb_sim_stats st;
        point *pt = &rad[nr];
        int failed = 0;
        pt->wall = INFINITY;
        for (int rep = 0; rep < 3 && !failed; rep++) {
            double w;
            failed = run(&p, &o, &sr, &w, &st);
            pt->wall = fmin(pt->wall, w);
        }
        if (failed) continue;
        pt->tol = tol;
        pt->err = max_diff(&sr, &ref);
        pt->steps = st.steps;
        print_point("radau", pt);
        nr++;
    }
    for (int i = 0; i < (quick ? 4 : 7); i++) {
        const double tol = pow(10.0, -4 - i);
        const rb_sim_options o = kane_options(RB_METHOD_BDF, tol, tol * 1e-3);
        series sr;
        rb_sim_stats st;
        point *pt = &bdf[nb];
        if (run(&p, &o, &sr, &pt->wall, &st)) continue;
        pt->tol = tol;
        pt->err = max_diff(&sr, &ref);
        pt->steps = st.steps;
        print_point("bdf", pt);
        nb++;
    }
    for (int i = 0; i < (quick ? 4 : 10); i++) {
        const double tol = pow(10.0, -3 - (quick ? 1.0 : 0.5) * i);
        if (n > 16 && tol < 0.99e-6) break; /* the script's time explodes below rtol 1e-6 at n = 64 */
        series sp;
        point *pt = &sci[ns];
        double w2 = INFINITY; /* the faster of 2 runs, as rotbeam's fastest of 3 (shared machine) */
        if (python_run(python, script, n, tol, tol * 1e-3, &sp, &pt->wall, &pt->steps)) continue;
        if (python_run(python, script, n, tol, tol * 1e-3, &sp, &w2, &pt->steps) == 0) pt->wall = fmin(pt->wall, w2);
        pt->tol = tol;
        pt->err = max_diff(&sp, &ref);
        print_point("scipy", pt);
        ns++;
    }
    printf("  at equal accuracy (the fastest run at least as accurate as each SciPy point):\n");
    printf("  %12s %10s %8s %10s %8s %12s %8s %10s %8s\n", "scipy_err_m", "scipy_s", "steps", "radau_s", "steps",
           "radau_err_m", "ratio", "bdf_s", "ratio");
    for (int i = 0; i < ns; i++) {
        const int r = fastest_within(rad, nr, sci[i].err), b = fastest_within(bdf, nb, sci[i].err);
        printf("  %12.2e %10.4f %8ld", sci[i].err, sci[i].wall, sci[i].steps);
        if (r >= 0)
            printf(" %10.4f %8ld %12.2e %7.1fx", rad[r].wall, rad[r].steps, rad[r].err, sci[i].wall / rad[r].wall);
        else printf(" %10s %8s %12s %8s", "-", "-", "-", "-");
        if (b >= 0) printf(" %10.4f %7.1fx\n", bdf[b].wall, sci[i].wall / bdf[b].wall);
        else printf(" %10s %8s\n", "-", "-");
    }
    /* issue 10's target at n = 16: at least 20x at every accuracy from 3e-5 to 2e-8 m */
    double lo = INFINITY, hi = 0.0;
    int in = 0;
    for (int i = 0; i < ns; i++) {
        const int r = fastest_within(rad, nr, sci[i].err);
        if (sci[i].err > 3.5e-5 || sci[i].err < 1.5e-8 || r < 0) continue;
        lo = fmin(lo, sci[i].wall / rad[r].wall);
        hi = fmax(hi, sci[i].wall / rad[r].wall);
        in++;
    }
    if (in) printf("  radau vs SciPy at the %d SciPy points with errors in 1.5e-8 .. 3.5e-5 m: %.1fx .. %.1fx\n", in, lo, hi);
    return 0;
}

/* Radau against BDF at equal accuracy, both against a tight Radau run */
static void study(const char *title, const rb_params *p, rb_sim_options o, int quick)
{
    series ref, sr;
    rb_sim_stats st;
    double wref;
    o.method = RB_METHOD_RADAU;
    o.rtol = 1e-11;
    o.atol = 1e-14;
    printf("\n3. %s\n", title);
    if (run(p, &o, &ref, &wref, &st)) return;
    printf("   reference: radau rtol 1e-11, atol 1e-14 (%.3f s, %ld steps)\n", wref, st.steps);
    point rad[7], bdf[6];
    int nr = 0, nb = 0;
    for (int m = 0; m < 2; m++)
        for (int i = 0; i < (m ? (quick ? 3 : 6) : 7); i++) {
            point *pt = m ? &bdf[nb] : &rad[nr];
            o.method = m ? RB_METHOD_BDF : RB_METHOD_RADAU;
            o.rtol = pow(10.0, -4 - i);
            o.atol = o.rtol * 1e-3;
            if (run(p, &o, &sr, &pt->wall, &st)) continue;
            pt->tol = o.rtol;
            pt->err = max_diff(&sr, &ref);
            pt->steps = st.steps;
            print_point(m ? "bdf" : "radau", pt);
            if (m) nb++;
            else nr++;
        }
    printf("  at equal accuracy (the fastest radau run at least as accurate as each bdf point):\n");
    printf("  %12s %10s %10s %8s %10s %10s\n", "bdf_err_m", "bdf_s", "radau_s", "ratio", "step_ratio", "");
    for (int i = 0; i < nb; i++) {
        const int r = fastest_within(rad, nr, bdf[i].err);
        if (r < 0) {
            printf("  %12.2e %10.4f %10s\n", bdf[i].err, bdf[i].wall, "-");
            continue;
        }
        printf("  %12.2e %10.4f %10.4f %7.1fx %9.1fx\n", bdf[i].err, bdf[i].wall, rad[r].wall,
               bdf[i].wall / rad[r].wall, (double)bdf[i].steps / (double)rad[r].steps);
    }
}

static void studies(int quick)
{
    rb_params p;
    rb_params_default(&p); /* Table 1 */
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_FULL;
    o.profile = RB_MOTION_TORQUE;
    o.speed = 0.0;
    o.torque = 1.0;
    o.duration = 10.0;
    o.step = 0.02;
    study("torque-driven free hub: Table 1 system, full model, 1 N m from rest, 10 s", &p, o, quick);
    rb_sim_options_default(&o);
    o.model = RB_MODEL_SIMPLIFIED;
    o.profile = RB_MOTION_CONSTANT;
    o.speed = 4.5;
    o.tip_deflection = 0.01;
    o.duration = 10.0;
    o.step = 0.02;
    o.control.ppf_enabled = 1;
    o.control.mef_enabled = 1;
    o.control.mef_g1 = 15.0;
    o.control.mef_g2 = 15.0;
    o.control.mef_g3 = 10.0;
    o.control.sample_time = 1e-3;
    study("digital PPF + MEF (sample time 1 ms): Table 1 system, simplified model, 4.5 rad/s, 1 cm pluck, 10 s", &p,
          o, quick);
}

#ifdef ROTBEAM_CLI
static void cli_overhead(void)
{
    char model[] = "/tmp/rotbeam_bench_model_XXXXXX", cmd[1024];
    const int fd = mkstemp(model);
    if (fd < 0) return;
    FILE *f = fdopen(fd, "w");
    fprintf(f, "[beam]\ndensity = 3000\nyoungs_modulus = 7e10\narea = 4e-4\nsecond_moment = 2e-7\nlength = 10\n"
               "[hub]\ninertia = 0\nradius = 0\n[mesh]\nelements = 16\n[model]\ntype = full\n"
               "[motion]\nprofile = spinup\nspeed = 6\nspinup_time = 15\n[output]\nduration = 20\nstep = 0.01\n");
    fclose(f);
    printf("\n4. CLI overhead at n = 16, default tolerances (rtol 1e-6, atol 1e-8), 2001 rows every 0.01 s\n");
    for (int m = 0; m < 2; m++) {
        const char *name = m ? "bdf" : "radau";
        snprintf(cmd, sizeof cmd, "%s simulate %s -o %s.csv --quiet --set solver.method=%s", ROTBEAM_CLI, model, model,
                 name);
        double best_cli = INFINITY, best_rows = INFINITY, best_bare = INFINITY;
        for (int rep = 0; rep < 3; rep++) {
            double t0 = now();
            if (system(cmd) != 0) break;
            best_cli = fmin(best_cli, now() - t0);
            rb_params p = kane(16);
            rb_sim_options o = kane_options((rb_solver_method)m, 1e-6, 1e-8);
            o.step = 0.01;
            rb_sim *s = NULL;
            rb_error err;
            if (rb_sim_create(&p, &o, &s, &err) != RB_OK) break;
            t0 = now();
            rb_sim_run(s, ignore, NULL, NULL, NULL, &err);
            best_rows = fmin(best_rows, now() - t0);
            rb_sim_destroy(s);
            o.step = o.duration;
            if (rb_sim_create(&p, &o, &s, &err) != RB_OK) break;
            t0 = now();
            rb_sim_run(s, NULL, NULL, NULL, NULL, &err);
            best_bare = fmin(best_bare, now() - t0);
            rb_sim_destroy(s);
        }
        printf("  %-6s CLI process %.4f s; library with the rows %.4f s, without rows %.4f s: integration %.4f s, "
               "output sampling %.4f s, CLI (start-up, CSV) %.4f s\n",
               name, best_cli, best_rows, best_bare, best_bare, best_rows - best_bare, best_cli - best_rows);
        snprintf(cmd, sizeof cmd, "%s.csv", model);
        unlink(cmd);
    }
    unlink(model);
}
#endif

#ifdef ROTBEAM_CLI
#include <fcntl.h>
#include <sys/wait.h>

#include "csv.h"

/* One CLI run as a child process (fork + exec, no shell, stdout to /dev/null, stderr to `err`):
   its wall time, and the library's own time from its report ("..., 3.4 ms integrating", which
   includes the row callback). 0, or -1 when it failed. */
static int cli_run(const char *const *args, const char *err, double *wall, double *lib)
{
    char *argv[12] = {(char *)ROTBEAM_CLI}, line[512];
    for (int k = 0; args[k] && k < 10; k++) argv[k + 1] = (char *)args[k];
    const double t0 = now();
    const pid_t pid = fork();
    if (pid == 0) {
        const int e = open(err, O_WRONLY | O_CREAT | O_TRUNC, 0600), o = open("/dev/null", O_WRONLY);
        if (e < 0 || o < 0 || dup2(e, 2) < 0 || dup2(o, 1) < 0) _exit(126);
        execv(ROTBEAM_CLI, argv);
        _exit(127);
    }
    int status = 0;
    if (pid < 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
    *wall = now() - t0;
    *lib = NAN;
    FILE *e = fopen(err, "r");
    while (e && fgets(line, sizeof line, e)) {
        const char *end = strstr(line, " ms integrating"), *num = end;
        while (num && num > line && num[-1] != ' ') num--;
        if (end) *lib = 1e-3 * strtod(num, NULL);
    }
    if (e) fclose(e);
    return 0;
}

/* rb_sample_fn: the CLI's row (cli/cmd_simulate.c) formatted by csv_write_row into `user`. */
static int format_row(void *user, const rb_sample *s)
{
    const double x[15] = {s->t, s->tip_deflection, s->tip_axial, s->hub_angle, s->hub_speed, s->hub_acceleration,
                          s->hub_torque, s->root_shear, s->root_moment, s->energy, s->angular_momentum,
                          s->ppf_moment, s->filter_state, s->mef_torque, s->root_torque};
    return csv_write_row(user, x, 15);
}

/* The library in this process at output step `step`, best of 7: with a callback that does
   nothing (integration and sampling) and with the CLI's row formatting into /dev/null. */
static void library_rows(double step, double *noop, double *csv)
{
    rb_params p = kane(16);
    rb_sim_options o = kane_options(RB_METHOD_RADAU, 1e-6, 1e-8);
    FILE *null = fopen("/dev/null", "w");
    o.step = step;
    *noop = *csv = INFINITY;
    for (int rep = 0; rep < 14 && null; rep++) {
        rb_sim *s = NULL;
        rb_error err;
        if (rb_sim_create(&p, &o, &s, &err) != RB_OK) break;
        const double t0 = now();
        rb_sim_run(s, rep % 2 ? format_row : ignore, rep % 2 ? (void *)null : NULL, NULL, NULL, &err);
        const double t = now() - t0;
        if (rep % 2) *csv = fmin(*csv, t);
        else *noop = fmin(*noop, t);
        rb_sim_destroy(s);
    }
    if (null) fclose(null);
}

/* What the CLI's commit of one output costs: a file of `bytes` written next to `path`, flushed
   and fsynced, renamed over `path`, its directory fsynced (cli/atomic_file.c). Best of 7 [s]. */
static double commit_cost(const char *path, size_t bytes)
{
    char tmp[128], *buf = calloc(bytes, 1);
    double best = INFINITY;
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    for (int rep = 0; rep < 7 && buf; rep++) {
        const int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd < 0) break;
        const double t0 = now();
        const int ok = write(fd, buf, bytes) == (ssize_t)bytes && fsync(fd) == 0;
        close(fd);
        const int dir = open("/tmp", O_RDONLY | O_DIRECTORY);
        if (!ok || rename(tmp, path) != 0 || dir < 0) break;
        (void)fsync(dir);
        close(dir);
        best = fmin(best, now() - t0);
    }
    free(buf);
    unlink(path);
    return best;
}

/*
 * 5. The CLI's own cost (issue 10: start-up, output sampling and CSV formatting together under
 * the integration time of the n = 16 benchmark at default tolerances; issue 13.19: start-up).
 * Each command runs as a child process, the fastest of 7 runs: start-up is `rotbeam version`;
 * `rotbeam simulate` of the n = 16 Kane model at the default tolerances is timed whole, and its
 * own report on stderr gives the library's time (which includes the row callback); the run with
 * output.step = 20 writes 2 rows: its library time is the integration. The parts of the rows'
 * cost come from this process: sampling = the library with a callback that does nothing at r
 * rows less at 2 rows; formatting = the same run with the CLI's csv_write_row into /dev/null less
 * the one doing nothing. The rest (model file and set-up, writing, the durable commit: fsync of
 * the file and of its directory, exit) is the whole less the others; the commit alone is timed
 * below the table. overhead = whole - integration; the target is met when overhead/integration < 1.
 */
static void cli_process_overhead(void)
{
    char model[] = "/tmp/rotbeam_bench_cli_XXXXXX", csv[64], err[64];
    const int fd = mkstemp(model);
    if (fd < 0) return;
    FILE *f = fdopen(fd, "w");
    fprintf(f, "[beam]\ndensity = 3000\nyoungs_modulus = 7e10\narea = 4e-4\nsecond_moment = 2e-7\nlength = 10\n"
               "[hub]\ninertia = 0\nradius = 0\n[mesh]\nelements = 16\n[model]\ntype = full\n"
               "[motion]\nprofile = spinup\nspeed = 6\nspinup_time = 15\n[output]\nduration = 20\n");
    fclose(f);
    snprintf(csv, sizeof csv, "%s.csv", model);
    snprintf(err, sizeof err, "%s.err", model);
    const char *const runs[][10] = {
        {"version", NULL},
        {"keys", NULL},
        {"simulate", model, "-o", csv, "--set", "output.step=20", NULL},
        {"simulate", model, "-o", csv, "--set", "output.step=0.1", NULL},
        {"simulate", model, "-o", csv, "--set", "output.step=0.01", NULL},
    };
    const char *names[] = {"rotbeam version", "rotbeam keys", "simulate, 2 rows (step 20 s)",
                           "simulate, 201 rows (step 0.1 s)", "simulate, 2001 rows (step 0.01 s, the default)"};
    const double steps[] = {0, 0, 20, 0.1, 0.01};
    double wall[5], lib[5], noop[5], fmt[5];
    printf("\n5. The CLI as a process (n = 16, default tolerances and method; fastest of 7 runs, fork + exec)\n");
    for (int r = 0; r < 5; r++) {
        wall[r] = lib[r] = INFINITY;
        for (int rep = 0; rep < 7; rep++) {
            double w, l;
            if (cli_run(runs[r], err, &w, &l) != 0) {
                printf("  %s: failed\n", names[r]);
                break;
            }
            wall[r] = fmin(wall[r], w);
            lib[r] = fmin(lib[r], l);
        }
        if (r >= 2) library_rows(steps[r], &noop[r], &fmt[r]);
    }
    const double integration = lib[2], startup = wall[0];
    for (int r = 0; r < 2; r++) printf("  %-46s %7.1f ms\n", names[r], 1e3 * wall[r]);
    printf("  %-46s %6s %7s %8s %8s %8s %7s %8s %6s %6s\n", "", "whole", "integr.", "start-up", "sampling",
           "format.", "rest", "overhead", "ratio", "parts");
    for (int r = 2; r < 5; r++) {
        const double overhead = wall[r] - integration, sampling = noop[r] - noop[2], format = fmt[r] - noop[r];
        const double rest = overhead - startup - sampling - format, parts = startup + sampling + format;
        printf("  %-46s %6.1f %7.1f %8.1f %8.1f %8.1f %7.1f %8.1f %5.2fx %5.2fx%s\n", names[r], 1e3 * wall[r],
               1e3 * integration, 1e3 * startup, 1e3 * sampling, 1e3 * format, 1e3 * rest, 1e3 * overhead,
               overhead / integration, parts / integration, parts < integration ? " (met)" : " (NOT met)");
    }
    printf("  (ms; integration: the CLI's library time at 2 rows; rest: model file, set-up, writing, commit, exit;\n"
           "   ratio: overhead / integration; parts: (start-up + sampling + formatting) / integration, the issue's\n"
           "   target (< 1); the benchmark case writes a row every 0.1 s, the CLI's default output.step is 0.01 s)\n");
    printf("  the commit of one output (write, fsync, rename, fsync of the directory): %.2f ms (2001-row size)\n",
           1e3 * commit_cost(csv, 2001 * 300));
    unlink(csv);
    unlink(err);
    unlink(model);
}
#endif

int main(int argc, char **argv)
{
    int quick = 0, cli_only = 0;
    const char *python = "/usr/bin/python3", *script = "bench/scipy_reference.py";
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--quick")) quick = 1;
        else if (!strcmp(argv[i], "--cli")) cli_only = 1; /* sections 4 and 5 only */
        else if (!strcmp(argv[i], "--python") && i + 1 < argc) python = argv[++i];
        else if (!strcmp(argv[i], "--script") && i + 1 < argc) script = argv[++i];
    }
    openblas_set_num_threads(1);
    printf("rotbeam %s time-domain benchmark: Kane et al. spin-up to 6 rad/s in 15 s, 20 s, full model\n",
           rb_version());
    if (!cli_only) {
        cost_per_step(quick);
        const int ns[3] = {8, 16, 64};
        for (int i = 0; i < (quick ? 2 : 3); i++) work_precision(ns[i], python, script, quick);
        studies(quick);
    }
#ifdef ROTBEAM_CLI
    cli_overhead();
    cli_process_overhead();
#endif
    return 0;
}
