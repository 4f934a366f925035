/* The MPI side of rotbeam sweep (see sweep_mpi.h). Without ROTBEAM_HAVE_MPI there is one rank.
 * The MPI calls themselves are in the module rotbeam-mpi.so (mpi_module.h), opened by
 * sweep_comm_start only when an MPI launcher started the process. */
#include <fcntl.h>
#include <limits.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#if defined(ROTBEAM_HAVE_MPI) && ROTBEAM_HAVE_MPI
#define SWEEP_MPI 1
#else
#define SWEEP_MPI 0
#endif

#include "module.h"
#include "mpi_module.h"
#include "sweep_mpi.h"

static const char *const launcher_variables[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"};
/* The variables that give the rank, first match wins. */
static const char *const rank_variables[] = {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"};

const char *sweep_mpi_launcher_variable(void)
{
    for (size_t k = 0; k < sizeof launcher_variables / sizeof launcher_variables[0]; k++)
        if (getenv(launcher_variables[k]))
            return launcher_variables[k];
    return NULL;
}

int sweep_mpi_launcher_rank0(void)
{
    for (size_t k = 0; k < sizeof rank_variables / sizeof rank_variables[0]; k++) {
        const char *r = getenv(rank_variables[k]);
        if (r)
            return strcmp(r, "0") == 0;
    }
    return 1;
}

int sweep_comm_start(sweep_comm *c, char *why, size_t whysz)
{
    const char *var = sweep_mpi_launcher_variable();

    c->active = 0;
    c->rank = 0;
    c->size = 1;
    c->node_size = 1;
    c->saved_fd[0] = c->saved_fd[1] = -1;
    c->mpi = NULL;
    if (!var)
        return 0;
#if SWEEP_MPI
    {
        char err[PATH_MAX + 256];
        if (!(c->mpi = module_symbol("rotbeam-mpi", "rotbeam_mpi_ops", "a sweep under an MPI launcher", err,
                                     sizeof err))) {
            snprintf(why, whysz, "%s", err);
            return -1;
        }
        c->mpi->init(&c->rank, &c->size, &c->node_size);
        c->active = 1;
        return 0;
    }
#else
    snprintf(why, whysz,
             "started by an MPI launcher (%s is set), but this build of rotbeam has no MPI "
             "support: every rank would run the whole study; run it without mpirun, or rebuild "
             "with MPI (libopenmpi-dev, cmake -DROTBEAM_MPI=ON)",
             var);
    return -1;
#endif
}

void sweep_comm_finish(sweep_comm *c)
{
    if (c->active)
        c->mpi->finalize();
    c->active = 0;
}

void sweep_comm_abort(const sweep_comm *c, int code)
{
    if (c->active)
        c->mpi->abort(code);
    exit(code);
}

void sweep_comm_allreduce_max(const sweep_comm *c, int *v, int n)
{
    if (c->active)
        c->mpi->allreduce_max(v, n);
}

void sweep_comm_bcast_int(const sweep_comm *c, int *v)
{
    if (c->active)
        c->mpi->bcast_int(v);
}

long sweep_comm_sum_long(const sweep_comm *c, long v)
{
    if (c->active) {
        long sum = c->mpi->reduce_sum_long(v);
        return c->rank == 0 ? sum : v;
    }
    return v;
}

int sweep_comm_recv(const sweep_comm *c, int source, int tag, char **buf, size_t *cap, size_t *len)
{
    int count;

    *len = 0;
    if (!c->active)
        return 0;
    count = c->mpi->probe(source, tag);
    if ((size_t)count + 1 > *cap) {
        char *b = realloc(*buf, (size_t)count + 1);
        if (!b)
            return -1;
        *buf = b;
        *cap = (size_t)count + 1;
    }
    c->mpi->recv(*buf, count, source, tag);
    (*buf)[count] = '\0';
    *len = (size_t)count;
    return 0;
}

struct sweep_sender {
    const sweep_comm *comm;
    char *text;    /* the block in flight (NULL: none) */
    void *request; /* its MPI request (mpi_module_ops.issend) */
};

sweep_sender *sweep_sender_create(const sweep_comm *c)
{
    sweep_sender *s = calloc(1, sizeof *s);
    if (s)
        s->comm = c;
    return s;
}

static void sender_wait(sweep_sender *s)
{
    if (!s->text)
        return;
    if (s->comm->active)
        s->comm->mpi->wait(s->request);
    s->request = NULL;
    free(s->text);
    s->text = NULL;
}

void sweep_sender_send(sweep_sender *s, char *text, size_t len, int tag)
{
    sender_wait(s);
    s->text = text;
    if (s->comm->active) {
        s->request = s->comm->mpi->issend(text, (int)len, tag);
        return;
    }
    free(s->text); /* one rank: nobody to send to (not reached) */
    s->text = NULL;
}

void sweep_sender_destroy(sweep_sender *s)
{
    if (!s)
        return;
    sender_wait(s);
    free(s);
}

int sweep_comm_block_tag(long b)
{
    return (int)(b % 32768);
}

void sweep_comm_silence(sweep_comm *c, int on)
{
    if (on && c->saved_fd[0] < 0) {
        int null = open("/dev/null", O_WRONLY);
        if (null < 0)
            return;
        fflush(stdout);
        fflush(stderr);
        c->saved_fd[0] = dup(STDOUT_FILENO);
        c->saved_fd[1] = dup(STDERR_FILENO);
        dup2(null, STDOUT_FILENO);
        dup2(null, STDERR_FILENO);
        close(null);
    } else if (!on && c->saved_fd[0] >= 0) {
        fflush(stdout);
        fflush(stderr);
        dup2(c->saved_fd[0], STDOUT_FILENO);
        dup2(c->saved_fd[1], STDERR_FILENO);
        close(c->saved_fd[0]);
        close(c->saved_fd[1]);
        c->saved_fd[0] = c->saved_fd[1] = -1;
    }
}

int sweep_comm_default_threads(const sweep_comm *c)
{
    int threads = omp_get_max_threads();
    if (c->active && c->node_size > 1 && !getenv("OMP_NUM_THREADS")) {
        long online = sysconf(_SC_NPROCESSORS_ONLN);
        long share = online > 0 ? online / c->node_size : 1;
        if (share < 1)
            share = 1;
        if (threads > share)
            threads = (int)share;
    }
    return threads;
}

int sweep_comm_terminal(const sweep_comm *c)
{
    int fd;
    if (!c->active || c->rank != 0)
        return 0;
    if ((fd = open("/dev/tty", O_WRONLY | O_NOCTTY)) < 0)
        return 0;
    close(fd);
    return 1;
}
