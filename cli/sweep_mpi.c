/* The MPI side of rotbeam sweep (see sweep_mpi.h). Without ROTBEAM_HAVE_MPI there is one rank. */
#include <fcntl.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#if defined(ROTBEAM_HAVE_MPI) && ROTBEAM_HAVE_MPI
#include <mpi.h>
#define SWEEP_MPI 1
#else
#define SWEEP_MPI 0
#endif

#include "sweep_mpi.h"

static const char *const launcher_variables[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"};
/* The variables that give the rank, first match wins. */
static const char *const rank_variables[] = {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"};

int sweep_mpi_available(void)
{
    return SWEEP_MPI;
}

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
    if (!var)
        return 0;
#if SWEEP_MPI
    {
        int provided = 0;
        MPI_Comm node;
        MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided);
        c->active = 1;
        MPI_Comm_rank(MPI_COMM_WORLD, &c->rank);
        MPI_Comm_size(MPI_COMM_WORLD, &c->size);
        if (MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node) ==
            MPI_SUCCESS) {
            MPI_Comm_size(node, &c->node_size);
            MPI_Comm_free(&node);
        }
        (void)why;
        (void)whysz;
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
#if SWEEP_MPI
    if (c->active)
        MPI_Finalize();
#endif
    c->active = 0;
}

void sweep_comm_abort(const sweep_comm *c, int code)
{
#if SWEEP_MPI
    if (c->active)
        MPI_Abort(MPI_COMM_WORLD, code);
#endif
    (void)c;
    exit(code);
}

void sweep_comm_allreduce_max(const sweep_comm *c, int *v, int n)
{
#if SWEEP_MPI
    if (c->active)
        MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
#endif
    (void)c;
    (void)v;
    (void)n;
}

void sweep_comm_bcast_int(const sweep_comm *c, int *v)
{
#if SWEEP_MPI
    if (c->active)
        MPI_Bcast(v, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
    (void)c;
    (void)v;
}

long sweep_comm_sum_long(const sweep_comm *c, long v)
{
#if SWEEP_MPI
    if (c->active) {
        long sum = 0;
        MPI_Reduce(&v, &sum, 1, MPI_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
        return c->rank == 0 ? sum : v;
    }
#endif
    (void)c;
    return v;
}

int sweep_comm_recv(const sweep_comm *c, int source, int tag, char **buf, size_t *cap, size_t *len)
{
#if SWEEP_MPI
    if (c->active) {
        MPI_Status st;
        int count = 0;
        MPI_Probe(source, tag, MPI_COMM_WORLD, &st);
        MPI_Get_count(&st, MPI_CHAR, &count);
        if ((size_t)count + 1 > *cap) {
            char *b = realloc(*buf, (size_t)count + 1);
            if (!b)
                return -1;
            *buf = b;
            *cap = (size_t)count + 1;
        }
        MPI_Recv(*buf, count, MPI_CHAR, source, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        (*buf)[count] = '\0';
        *len = (size_t)count;
        return 0;
    }
#endif
    (void)c;
    (void)source;
    (void)tag;
    (void)buf;
    (void)cap;
    *len = 0;
    return 0;
}

struct sweep_sender {
    const sweep_comm *comm;
    char *text; /* the block in flight (NULL: none) */
#if SWEEP_MPI
    MPI_Request req;
#endif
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
#if SWEEP_MPI
    MPI_Wait(&s->req, MPI_STATUS_IGNORE);
#endif
    free(s->text);
    s->text = NULL;
}

void sweep_sender_send(sweep_sender *s, char *text, size_t len, int tag)
{
    sender_wait(s);
    s->text = text;
#if SWEEP_MPI
    if (s->comm->active) {
        MPI_Issend(text, (int)len, MPI_CHAR, 0, tag, MPI_COMM_WORLD, &s->req);
        return;
    }
#endif
    (void)len;
    (void)tag;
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
