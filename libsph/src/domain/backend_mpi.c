/*
 * backend_mpi.c - the MPI backend's table and the life cycle of a part:
 * attach (the communicator's duplicate, the message type and operation of
 * the protocol, Zoltan) and destroy.  Threads and fills are the CPU
 * backend's, per process.
 */
#include <stdlib.h>
#include <string.h>
#include <zoltan.h>
#include "domain/backend.h"
#include "domain/backend_mpi.h"
#include "domain/backend_mpi_balance.h"
#include "domain/backend_mpi_halo.h"
#include "domain/backend_mpi_part.h"
#include "core/errors.h"

static int mpi_parts(const sph_sim *sim) { return mpi_part_of(sim)->size; }

static void mpi_destroy(sph_sim *sim)
{
    mpi_part *p = mpi_part_of(sim);
    if (!p)
        return;
    mpi_halo_free(&p->plan);
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) {
        if (p->zz)
            Zoltan_Destroy(&p->zz);
        if (p->msg_op != MPI_OP_NULL)
            MPI_Op_free(&p->msg_op);
        if (p->msg_type != MPI_DATATYPE_NULL)
            MPI_Type_free(&p->msg_type);
        if (p->comm != MPI_COMM_NULL)
            MPI_Comm_free(&p->comm);
    }
    free(p);
    sim->backend_data = NULL;
}

/* Threads and fills are per process: the CPU backend's. */
static int mpi_thread_count(const sph_sim *sim) { return backend_cpu()->thread_count(sim); }

static int mpi_loop_threads(const sph_sim *sim, size_t n)
{
    return backend_cpu()->loop_threads(sim, n);
}

static void mpi_run_threads(const sph_sim *sim, int nt, thread_fn fn, void *ctx)
{
    backend_cpu()->run_threads(sim, nt, fn, ctx);
}

static void mpi_fill(const sph_sim *sim, double *const *dst, double *const *src, int count,
                     size_t n)
{
    backend_cpu()->fill(sim, dst, src, count, n);
}

static const backend_ops mpi_ops = {
    .name = "mpi",
    .thread_count = mpi_thread_count,
    .loop_threads = mpi_loop_threads,
    .run_threads = mpi_run_threads,
    .fill = mpi_fill,
    .reduce = mpi_reduce,
    .halo_build = mpi_halo_build,
    .halo_refresh = mpi_halo_refresh,
    .halo_copy = mpi_halo_copy,
    .halo_copy_set = mpi_halo_copy_set,
    .halo_copy_begin = mpi_halo_copy_begin,
    .halo_copy_end = mpi_halo_copy_end,
    .halo_progress = mpi_halo_progress,
    .halo_local = mpi_halo_local,
    .balance = mpi_balance,
    .agree = mpi_agree,
    .destroy = mpi_destroy,
    .parts = mpi_parts,
};

int backend_is_mpi(const sph_sim *sim) { return sim && sim->backend == &mpi_ops; }

int backend_mpi_attach(sph_sim *sim, MPI_Comm comm)
{
    mpi_part *p = calloc(1, sizeof *p);
    if (!p)
        return sim_fail(sim, SPH_ERR_NOMEM, "out of memory for the MPI backend");
    p->comm = MPI_COMM_NULL;
    p->msg_type = MPI_DATATYPE_NULL;
    p->msg_op = MPI_OP_NULL;
    sim->backend_data = p;
    sim->backend = &mpi_ops;
    if (MPI_Comm_dup(comm, &p->comm) != MPI_SUCCESS)
        return sim_fail(sim, SPH_ERR_STATE, "sph_sim_create_mpi: MPI_Comm_dup failed");
    MPI_Query_thread(&p->thread_level);
    p->plan.req = MPI_REQUEST_NULL;
    MPI_Comm_rank(p->comm, &p->rank);
    MPI_Comm_size(p->comm, &p->size);
    MPI_Type_contiguous(MPI_MSG_LEN, MPI_DOUBLE, &p->msg_type);
    MPI_Type_commit(&p->msg_type);
    MPI_Op_create(mpi_msg_combine, 1, &p->msg_op);
    const size_t np = (size_t)p->size;
    mpi_halo_plan *pl = &p->plan;
    pl->send_count = calloc(8 * (np + 1), sizeof(int)); /* the eight arrays */
    pl->boxes = malloc(6 * np * sizeof(double));
    int ok = pl->send_count && pl->boxes;
    /* Zoltan's set-up (its Initialize may be called again: it only checks
     * that MPI is running) */
    float version;
    if (ok && Zoltan_Initialize(0, NULL, &version) == ZOLTAN_OK)
        p->zz = Zoltan_Create(p->comm);
    ok = ok && p->zz;
    /* every process's outcome, before any process uses the part */
    int all_ok = ok;
    MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, p->comm);
    if (!ok)
        return sim_fail(sim, SPH_ERR_NOMEM, "sph_sim_create_mpi: out of memory (or Zoltan "
                        "failed to start) on process %d", p->rank);
    if (!all_ok)
        return sim_fail(sim, SPH_ERR_NOMEM, "sph_sim_create_mpi: another process could not "
                        "set up its part");
    int **arrays[] = {&pl->send_displ, &pl->recv_count, &pl->recv_displ, &pl->count_scaled,
                      &pl->displ_scaled, &pl->rcount_scaled, &pl->rdispl_scaled};
    for (size_t k = 0; k < sizeof arrays / sizeof arrays[0]; k++)
        *arrays[k] = pl->send_count + (k + 1) * (np + 1);
    return SPH_OK;
}
