/*
 * backend_mpi_part.h - one process's part of an MPI domain (compiled only
 * with -Dmpi): its communicator, its halo plan, and the collective
 * protocol every exchange follows (backend_mpi_part.c).
 *
 * The collective protocol.  Every exchange between the processes starts
 * with mpi_sync, one MPI_Allreduce of the same fixed-size message, which
 * carries this process's failure (if any) and, for reduce, the values
 * themselves.  A process that fails between two exchanges goes straight to
 * the backend's agree, whose first act is that same allreduce: so it
 * always meets the others at their next exchange, they learn that it
 * failed (and which process says why), and from then on their exchanges
 * are local no-ops that report failure ("aborted") until they reach agree
 * too.  There the process that says why broadcasts its code and message.
 * Nothing waits for a process that has left, and nobody calls MPI_Abort.
 */
#ifndef SPH_BACKEND_MPI_PART_H
#define SPH_BACKEND_MPI_PART_H

#include <mpi.h>
#include <stddef.h>
#include "core/sim.h"
#include "domain/backend.h"

/* Values per reduce message (longer reductions go in several). */
#define MPI_MSG_VALUES 16
#define MPI_MSG_LEN (2 + MPI_MSG_VALUES)

/* Arrays one begun halo copy takes (more: halo_copy_begin copies them at
 * once, as halo_copy_set). */
#define MPI_PENDING_MAX 32

/* The halos of one build: [n_owned, n_owned + n_images) are periodic
 * images of this process's own particles (sim->halo_src, halo_shift as in
 * the CPU backend), then the particles received from each process q in
 * rank order, recv_count[q] of them.  Send slot k is owned particle
 * send_idx[k] displaced by send_shift[k] periods (-1, 0, 1 per axis, as
 * send_shift[3k + d]); the slots of process q are [send_displ[q],
 * send_displ[q] + send_count[q]). */
typedef struct mpi_halo_plan {
    int *send_count, *send_displ, *recv_count, *recv_displ; /* per process */
    int *count_scaled, *displ_scaled, *rcount_scaled, *rdispl_scaled; /* x doubles */
    size_t *send_idx;
    signed char *send_shift;
    size_t n_send, send_cap;
    size_t n_images, n_recv;
    double *buf;                 /* send packing */
    size_t buf_cap;
    double *recv;                /* receive unpacking */
    size_t recv_cap;
    double *boxes;               /* every process's box: lo[3], hi[3] */
    /* a begun copy (halo_copy_begin .. halo_copy_end): its request, its
     * arrays, whether MPI_Test has seen it complete */
    MPI_Request req;
    int pending, complete, nj;
    double *pend_arr[MPI_PENDING_MAX];
} mpi_halo_plan;

/* What the part's exchanges have cost (sph_mpi_get_stats). */
typedef struct mpi_costs {
    double seconds;              /* wall time in the backend's MPI calls  */
    double bytes;                /* bytes sent                            */
    long calls;                  /* MPI calls                             */
    long migrated;               /* particles sent away by partitions     */
} mpi_costs;

/* Time since t0 (MPI_Wtime) and bytes into the part's costs. */
static inline void mpi_cost(const sph_sim *sim, double t0, double bytes);

/* The load balance over a run (sph_mpi_get_stats): each re-sort measures
 * the pair work of every process and repartitions when its max over mean
 * reaches the parameter imbalance_threshold (and always at the first). */
typedef struct mpi_balance_stats {
    long checks;                 /* balances (sph_init and re-sorts)       */
    long partitions;             /* those that repartitioned               */
    double imbalance_sum;        /* sum of the measured max / mean          */
    double first;                /* the first's (before any pair counted)  */
    double imbalance_max;        /* the largest measured (before a
                                    repartition), after sph_init's          */
    double after_max;            /* the largest right after a repartition  */
    double work;                 /* this process's work summed over the
                                    checks after the first                 */
} mpi_balance_stats;

typedef struct mpi_part {
    MPI_Comm comm;               /* the simulation's own duplicate        */
    int rank, size;
    MPI_Datatype msg_type;       /* MPI_MSG_LEN doubles                   */
    MPI_Op msg_op;
    int aborted;                 /* another process failed: no exchange
                                    until agree                          */
    int abort_root;              /* the process whose message wins        */
    int ids_global;              /* ids numbered over all processes       */
    int set_up;                  /* set-up checked, Zoltan configured     */
    int thread_level;            /* MPI_Query_thread: whether the pass
                                    engine's first thread may call MPI
                                    while the others work                 */
    struct Zoltan_Struct *zz;
    mpi_halo_plan plan;
    mpi_costs costs;
    mpi_balance_stats balance;
} mpi_part;

static inline mpi_part *mpi_part_of(const sph_sim *sim)
{
    return (mpi_part *)sim->backend_data;
}

static inline void mpi_cost(const sph_sim *sim, double t0, double bytes)
{
    mpi_costs *c = &mpi_part_of(sim)->costs;
    c->seconds += MPI_Wtime() - t0;
    c->bytes += bytes;
    c->calls++;
}

/* The check every exchange starts with: rc is this process's status
 * (elsewhere: its message only says that another part failed).  Returns -1
 * when no process failed, else the process whose message wins, and from
 * then on the part is aborted. */
int mpi_sync(const sph_sim *sim, int rc, int elsewhere);
/* The status an aborted part returns from an exchange. */
int mpi_aborted_fail(sph_sim *sim);

/* The protocol's MPI operation (MPI_Op_create): the failure key by min,
 * the values by the message's operation. */
void mpi_msg_combine(void *in, void *inout, int *len, MPI_Datatype *type);
/* The backend's reduce and agree (backend.h). */
void mpi_reduce(const sph_sim *sim, double *v, int count, reduce_op op);
int mpi_agree(sph_sim *sim, int rc);

#endif
