/*
 * Benchmark of parameter studies (issue "Parameter studies at scale"): `rotbeam sweep` run as a
 * user runs it, as a child process, timed from spawn to exit.
 *
 *   stability  10 000 Latin-hypercube cases at n = 10 elements: simplified model, PPF + MEF,
 *              motion.speed ~ U(0.3, 4.5), mef.g3 ~ U(0, 30), metrics verdict, least_damping
 *   spin-up    1 000 Latin-hypercube spin-up simulations at n = 16: full model, PPF,
 *              motion.speed ~ U(1, 4.5), motion.spinup_time ~ U(3, 10), 12 s, metrics
 *              tip_max, tip_max_late, peak_torque
 *
 * each on 1 thread, on 2 threads and (when an MPI launcher is found) on 2 MPI ranks of 1 thread,
 * and prints the wall time, cases per second, the speed-up over 1 thread, the peak resident
 * memory of the process tree (wait4's ru_maxrss: the largest of the child and its waited-for
 * descendants) and whether the CSV is byte-identical to the 1-thread run. Last, the memory of
 * the stability study at a tenth of the cases, to show that memory does not grow with the
 * number of cases (rows are streamed out).
 *
 * Usage: bench_sweep [--quick] [--rotbeam PATH] [--mpiexec PATH] [--keep DIR]
 *   --quick     a tenth of the cases (1 000 and 100)
 *   --rotbeam   the CLI to run (default: the one of this build tree)
 *   --mpiexec   the MPI launcher (default: the one CMake found; "" skips the MPI runs)
 *   --keep DIR  write the CSV files to DIR and keep them (default: a temporary directory)
 */
#include <errno.h>
#include <fcntl.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#ifndef ROTBEAM_CLI
#define ROTBEAM_CLI "rotbeam"
#endif
#ifndef ROTBEAM_MPIEXEC
#define ROTBEAM_MPIEXEC ""
#endif

extern char **environ;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

typedef struct run_result {
    int ok;          /* exited with status 0 */
    double wall;     /* [s] */
    long maxrss_kb;  /* peak resident set size of the process tree [KiB] */
} run_result;

/* Runs argv (argv[0] looked up in PATH when it has no slash), stdout and stderr to /dev/null. */
static run_result run(char *const argv[])
{
    run_result r = {0, 0.0, 0};
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    const double t0 = now();
    pid_t pid;
    const int e = posix_spawnp(&pid, argv[0], &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (e != 0) {
        fprintf(stderr, "bench_sweep: cannot run %s: %s\n", argv[0], strerror(e));
        return r;
    }
    int status = 0;
    struct rusage ru;
    while (wait4(pid, &status, 0, &ru) < 0)
        if (errno != EINTR) return r;
    r.wall = now() - t0;
    r.maxrss_kb = ru.ru_maxrss;
    r.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    return r;
}

/* 1 when the two files have the same bytes. */
static int same_file(const char *a, const char *b)
{
    FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
    int same = fa && fb;
    while (same) {
        const int ca = getc(fa), cb = getc(fb);
        if (ca != cb) same = 0;
        if (ca == EOF || cb == EOF) break;
    }
    if (fa) fclose(fa);
    if (fb) fclose(fb);
    return same;
}

/* Rows of a CSV after the header, and how many of them end in a non-empty error field. */
static void count_rows(const char *path, long *rows, long *errors)
{
    *rows = 0;
    *errors = 0;
    FILE *f = fopen(path, "r");
    if (!f) return;
    char line[8192];
    int first = 1;
    while (fgets(line, sizeof line, f)) {
        if (first) {
            first = 0;
            continue;
        }
        (*rows)++;
        size_t n = strlen(line);
        while (n && (line[n - 1] == '\n' || line[n - 1] == '\r')) line[--n] = '\0';
        if (n && line[n - 1] != ',') (*errors)++;
    }
    fclose(f);
}

enum { MAX_ARGS = 64 };

typedef struct study {
    const char *name;
    const char *args[MAX_ARGS]; /* the sweep arguments after "sweep", NULL-terminated */
} study;

/* argv: [launcher...] rotbeam sweep <study args> --sample N --threads T -o out */
static run_result run_study(const char *rotbeam, const char *mpiexec, int ranks, const study *s, long cases,
                            int threads, const char *out)
{
    char *argv[MAX_ARGS + 24];
    int k = 0;
    char np[16], ncases[32], nthreads[16];
    snprintf(np, sizeof np, "%d", ranks);
    snprintf(ncases, sizeof ncases, "%ld", cases);
    snprintf(nthreads, sizeof nthreads, "%d", threads);
    if (ranks > 0) {
        argv[k++] = (char *)mpiexec;
        argv[k++] = "-np";
        argv[k++] = np;
    }
    argv[k++] = (char *)rotbeam;
    argv[k++] = "sweep";
    for (int i = 0; s->args[i]; i++) argv[k++] = (char *)s->args[i];
    argv[k++] = "--sample";
    argv[k++] = ncases;
    argv[k++] = "--threads";
    argv[k++] = nthreads;
    argv[k++] = "-o";
    argv[k++] = (char *)out;
    argv[k] = NULL;
    return run(argv);
}

static void report(const char *label, long cases, const run_result *r, double t1, int identical, long rows,
                   long errors)
{
    if (!r->ok) {
        printf("  %-22s FAILED (non-zero exit)\n", label);
        return;
    }
    printf("  %-22s %9.2f %11.1f %8.2fx %10.1f %10s %6ld/%ld\n", label, r->wall, cases / r->wall, t1 / r->wall,
           r->maxrss_kb / 1024.0, identical < 0 ? "(ref)" : identical ? "yes" : "NO", errors, rows);
}

int main(int argc, char **argv)
{
    const char *rotbeam = ROTBEAM_CLI, *mpiexec = ROTBEAM_MPIEXEC, *keep = NULL;
    int quick = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--quick")) quick = 1;
        else if (!strcmp(argv[i], "--rotbeam") && i + 1 < argc) rotbeam = argv[++i];
        else if (!strcmp(argv[i], "--mpiexec") && i + 1 < argc) mpiexec = argv[++i];
        else if (!strcmp(argv[i], "--keep") && i + 1 < argc) keep = argv[++i];
        else {
            fprintf(stderr, "usage: bench_sweep [--quick] [--rotbeam PATH] [--mpiexec PATH] [--keep DIR]\n");
            return 2;
        }
    }
    char tmpl[] = "/tmp/bench_sweep.XXXXXX";
    const char *dir = keep;
    if (!dir) {
        dir = mkdtemp(tmpl);
        if (!dir) {
            perror("bench_sweep: mkdtemp");
            return 1;
        }
    } else {
        mkdir(dir, 0777);
    }
    /* OpenMPI refuses root without these (CI and containers run as root). */
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
    setenv("OPENBLAS_NUM_THREADS", "1", 0);
    const int have_mpi = mpiexec && *mpiexec;

    const study stab = {"stability",
                        {"--set", "mesh.elements=10", "--set", "model.type=simplified", "--set", "ppf.enabled=true",
                         "--set", "mef.enabled=true", "--set", "mef.g1=90", "--set", "mef.g2=30", "--seed", "11",
                         "--vary", "motion.speed=uniform(0.3,4.5)", "--vary", "mef.g3=uniform(0,30)", "--metrics",
                         "verdict,least_damping", NULL}};
    const study spin = {"spin-up",
                        {"--set", "mesh.elements=16", "--set", "model.type=full", "--set", "motion.profile=spinup",
                         "--set", "ppf.enabled=true", "--set", "output.duration=12", "--set", "output.step=0.05",
                         "--seed", "12", "--vary", "motion.speed=uniform(1,4.5)", "--vary",
                         "motion.spinup_time=uniform(3,10)", "--metrics", "tip_max,tip_max_late,peak_torque", NULL}};
    const study *studies[2] = {&stab, &spin};
    const long ncases[2] = {quick ? 1000 : 10000, quick ? 100 : 1000};

    printf("rotbeam sweep benchmark (%s), %s\n", rotbeam, have_mpi ? mpiexec : "no MPI launcher");
    printf("  %-22s %9s %11s %9s %10s %10s %s\n", "run", "wall_s", "cases/s", "speedup", "maxrss_MB", "identical",
           "errors/rows");
    for (int si = 0; si < 2; si++) {
        const study *s = studies[si];
        const long n = ncases[si];
        printf("%s: %ld cases\n", s->name, n);
        char ref[4096], out[4096];
        snprintf(ref, sizeof ref, "%s/%s_t1.csv", dir, s->name);
        long rows, errors;
        const run_result r1 = run_study(rotbeam, mpiexec, 0, s, n, 1, ref);
        count_rows(ref, &rows, &errors);
        report("1 thread", n, &r1, r1.wall, -1, rows, errors);
        if (!r1.ok) continue;

        snprintf(out, sizeof out, "%s/%s_t2.csv", dir, s->name);
        const run_result r2 = run_study(rotbeam, mpiexec, 0, s, n, 2, out);
        count_rows(out, &rows, &errors);
        report("2 threads", n, &r2, r1.wall, same_file(ref, out), rows, errors);

        if (have_mpi) {
            snprintf(out, sizeof out, "%s/%s_mpi2.csv", dir, s->name);
            const run_result rm = run_study(rotbeam, mpiexec, 2, s, n, 1, out);
            count_rows(out, &rows, &errors);
            report("2 MPI ranks x 1 thread", n, &rm, r1.wall, same_file(ref, out), rows, errors);
        }
        if (si == 0) {
            snprintf(out, sizeof out, "%s/%s_small.csv", dir, s->name);
            const run_result rs = run_study(rotbeam, mpiexec, 0, s, n / 10, 1, out);
            if (rs.ok)
                printf("  memory: %ld cases %.1f MB, %ld cases %.1f MB (ratio %.2f)\n", n / 10,
                       rs.maxrss_kb / 1024.0, n, r1.maxrss_kb / 1024.0, (double)r1.maxrss_kb / rs.maxrss_kb);
        }
    }
    if (!keep) {
        const char *names[] = {"stability_t1", "stability_t2", "stability_mpi2", "stability_small",
                               "spin-up_t1", "spin-up_t2", "spin-up_mpi2"};
        for (size_t i = 0; i < sizeof names / sizeof *names; i++) {
            char p[4096];
            snprintf(p, sizeof p, "%s/%s.csv", dir, names[i]);
            unlink(p);
        }
        rmdir(dir);
    }
    return 0;
}
