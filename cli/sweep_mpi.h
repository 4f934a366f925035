/*
 * sweep_mpi.h — the MPI side of `rotbeam sweep`, behind a small interface that also builds
 * without MPI (then there is always one rank and nothing here calls MPI).
 *
 * MPI is started only when the process was started by an MPI launcher (one of the environment
 * variables OMPI_COMM_WORLD_SIZE, PMIX_RANK, PMI_SIZE is set), with MPI_THREAD_FUNNELED: only
 * the main thread calls MPI, the OpenMP threads compute. A plain `rotbeam sweep` never touches
 * MPI. Every function here is called by the main thread only, outside OpenMP parallel regions.
 *
 *     sweep_comm c;
 *     if (sweep_comm_start(&c, why, sizeof why) != 0) ...   (launched, but no MPI in this build)
 *     ... sweep_comm_allreduce_max(&c, v, 3); sweep_comm_recv(&c, ...); ...
 *     sweep_comm_finish(&c);
 */
#ifndef ROTBEAM_CLI_SWEEP_MPI_H
#define ROTBEAM_CLI_SWEEP_MPI_H

#include <stddef.h>

typedef struct sweep_comm {
    int active;    /* MPI was initialised here (and must be finalised) */
    int rank;      /* 0 .. size - 1 (0 without MPI) */
    int size;      /* ranks of MPI_COMM_WORLD (1 without MPI) */
    int node_size; /* ranks sharing this node (MPI_COMM_TYPE_SHARED; 1 without MPI) */
    int saved_fd[2]; /* stdout, stderr while silenced (-1: not silenced) */
    const struct mpi_module_ops *mpi; /* the MPI module's calls (mpi_module.h) when active */
} sweep_comm;

/** The name of the first MPI launcher variable set in the environment, or NULL. */
const char *sweep_mpi_launcher_variable(void);

/** 1 when the launcher's variables name this process rank 0, or name no rank at all. */
int sweep_mpi_launcher_rank0(void);

/**
 * Fills c; starts MPI when the process was started by a launcher. Returns 0, or -1 (c is then
 * one inactive rank) with the reason in why when a launcher started a build without MPI.
 */
int sweep_comm_start(sweep_comm *c, char *why, size_t whysz);

/** Finalises MPI when sweep_comm_start started it. */
void sweep_comm_finish(sweep_comm *c);

/** Ends every rank at once with exit status code (exit() with one rank). Does not return. */
void sweep_comm_abort(const sweep_comm *c, int code);

/** Element-wise maximum of v[0..n-1] over all ranks, in place on every rank. */
void sweep_comm_allreduce_max(const sweep_comm *c, int *v, int n);

/** Rank 0's *v on every rank. */
void sweep_comm_bcast_int(const sweep_comm *c, int *v);

/** The sum of v over all ranks, on rank 0 (other ranks get their own v back). */
long sweep_comm_sum_long(const sweep_comm *c, long v);

/**
 * Receives the message with tag from rank source into *buf (grown as needed, *cap its size;
 * free() it at the end) and sets *len. Returns 0, or -1 without memory.
 */
int sweep_comm_recv(const sweep_comm *c, int source, int tag, char **buf, size_t *cap, size_t *len);

/**
 * A worker's outgoing blocks: at most one synchronous send (MPI_Issend) in flight; sending the
 * next block first waits for the previous one to be received, so at most two blocks of text
 * (the one in flight and the one being computed) live on a worker.
 */
typedef struct sweep_sender sweep_sender;

/** NULL without memory. */
sweep_sender *sweep_sender_create(const sweep_comm *c);

/**
 * Waits for the previous send, frees its text, then starts sending text[0..len-1] (taking
 * ownership of text, a malloc'd buffer) to rank 0 with tag.
 */
void sweep_sender_send(sweep_sender *s, char *text, size_t len, int tag);

/** Waits for the last send and frees everything. NULL is a no-op. */
void sweep_sender_destroy(sweep_sender *s);

/** The tag of block b (tags are bounded: MPI only guarantees 0 .. 32767). */
int sweep_comm_block_tag(long b);

/**
 * Points standard output and standard error at /dev/null (on) or back (off): the ranks other
 * than 0 parse the same command line as rank 0 but stay silent. The descriptors keep their
 * numbers, so a sanitizer report after `off` is still seen.
 */
void sweep_comm_silence(sweep_comm *c, int on);

/**
 * 1 when rank 0 of an MPI job should draw its progress bar although its stderr is no terminal:
 * mpirun passes the ranks' stderr on through a pipe, so the job's controlling terminal (when
 * /dev/tty opens) stands in for "stderr is a terminal". 0 without MPI or on other ranks.
 */
int sweep_comm_terminal(const sweep_comm *c);

/**
 * The default number of OpenMP threads of this rank: omp_get_max_threads() (OMP_NUM_THREADS or
 * the cores of the affinity mask, which mpirun narrows when it binds ranks to cores); under MPI,
 * without OMP_NUM_THREADS, at most the node's cores shared out among the node's ranks, so that
 * unbound ranks do not oversubscribe the node.
 */
int sweep_comm_default_threads(const sweep_comm *c);

#endif
