/*
 * snapshot_mpi.c - snapshots of a simulation split over MPI processes
 * (compiled only with -Dmpi, which links parallel HDF5): one file in the
 * serial layout (snapshot_layout.c, the description both writers share),
 * particles in global id order, so that sph info, h5py, ParaView and a
 * serial sph_read_snapshot read it unchanged; a restart on any number of
 * processes.
 *
 * Writing is collective, with MPI-IO (H5Pset_fapl_mpio, collective
 * transfers).  Process q writes the contiguous block of rows [n q / P,
 * n (q + 1) / P) of every dataset: one MPI_Alltoallv per dataset first
 * brings it those rows from the processes that own the particles (each
 * process's particles sorted by id, so the rows for each block are one
 * run).  Contiguous blocks are the access MPI-IO serves best, and no
 * process ever holds more than its block and its own particles (the
 * gathered way, snapshot_mpi_gather.c, holds every particle on process 0).
 * The datasets are contiguous and unfiltered, as in a serial file
 * (parallel HDF5 1.10 cannot write filtered datasets).  The attributes
 * are the same calls with the same values on every process (the header's
 * time, dt, step and closest pair, cv and as_wdx are global reductions),
 * as parallel HDF5 requires of metadata.  As a serial snapshot, the file
 * is written as "<path>.tmp", flushed, closed, synced by process 0 and
 * renamed over path: a process killed mid-write leaves the previous
 * snapshot as it was.  The Verlet lists are not kept (per process: a
 * restart finds its pairs anew), nor the stress fields (per process and
 * not gathered, as before).
 *
 * Reading: process q reads rows [n q / P, n (q + 1) / P) of each /State
 * dataset (hyperslabs; independent reads of the file, which needs no
 * MPI-IO), the processes check together that the ids are a permutation,
 * and the partition then moves the particles to their processes; the
 * integrator's state travels with them, so the run goes on from the rates
 * it stopped with.  Both are collective: every process returns the same
 * status and message.
 */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sph/sph_mpi.h"
#include "core/errors.h"
#include "core/sim.h"
#include "domain/backend.h"
#include "domain/backend_mpi.h"
#include "domain/backend_mpi_part.h"
#include "io/snapshot_layout.h"
#include "io/snapshot_mpi.h"
#include "io/snapshot_read.h"

#ifndef H5_HAVE_PARALLEL
#error "the MPI build needs parallel HDF5 (meson.build: hdf5-openmpi)"
#endif

/* The first row of process q's block of n rows over size processes. */
static size_t block_start(size_t n, int q, int size)
{
    return n * (size_t)q / (size_t)size;
}

/* The process whose block holds row v: the last q with block_start(q) <= v. */
static int block_owner(size_t n, size_t v, int size)
{
    int q = 0, hi = size;
    while (hi - q > 1) {
        int mid = q + (hi - q) / 2;
        if (block_start(n, mid, size) <= v)
            q = mid;
        else
            hi = mid;
    }
    return q;
}

/* How this process's particles reach the blocks of rows. */
typedef struct row_exchange {
    MPI_Comm comm;
    int size;
    size_t *order;        /* own particles by increasing id */
    int *cnt;             /* 8 x size: send / receive counts and offsets, in
                             rows, then the same in doubles of one dataset */
    double *rows_in;      /* the global row of each row received */
    size_t n_in;
    double *send, *recv;  /* one dataset's packed rows */
    size_t row0;
} row_exchange;

static void exchange_free(row_exchange *x)
{
    free(x->order), free(x->cnt), free(x->rows_in), free(x->send), free(x->recv);
    memset(x, 0, sizeof *x);
}

static int cmp_pair(const void *a, const void *b)
{
    const int64_t *x = a, *y = b;
    return (x[0] > y[0]) - (x[0] < y[0]);
}

/* The plan: sort the own particles by id, count the rows for each block,
 * and receive the ids of this block's rows (collective). */
static int exchange_plan(sph_sim *sim, size_t n_all, size_t maxc, row_exchange *x)
{
    const mpi_part *p = mpi_part_of(sim);
    const size_t n = sim->n_owned;
    memset(x, 0, sizeof *x);
    x->comm = p->comm;
    x->size = p->size;
    x->row0 = block_start(n_all, p->rank, p->size);
    const size_t nb = block_start(n_all, p->rank + 1, p->size) - x->row0;
    int64_t *pairs = malloc(2 * (n + 1) * sizeof *pairs);
    x->order = malloc((n + 1) * sizeof *x->order);
    x->cnt = calloc(8 * (size_t)p->size, sizeof *x->cnt);
    x->rows_in = malloc((nb + 1) * sizeof *x->rows_in);
    x->send = malloc((n * maxc + 1) * sizeof *x->send);
    x->recv = malloc((nb * maxc + 1) * sizeof *x->recv);
    int rc = pairs && x->order && x->cnt && x->rows_in && x->send && x->recv ? SPH_OK
                                                                             : SPH_ERR_NOMEM;
    /* MPI counts are int */
    if (rc == SPH_OK && (n * maxc > INT_MAX || nb * maxc > INT_MAX))
        rc = sim_fail(sim, SPH_ERR_NOMEM,
                      "sph_write_snapshot_mpi: %zu particles on one process exceed MPI's "
                      "int counts; use more processes", n > nb ? n : nb);
    else if (rc)
        sim_fail(sim, rc, "sph_write_snapshot_mpi: out of memory for %zu particles", n);
    /* every process on, or none (the exchanges below are collective) */
    if ((rc = sim->backend->agree(sim, rc)) == SPH_OK) {
        for (size_t i = 0; i < n; i++)
            pairs[2 * i] = sim->pa.id[i], pairs[2 * i + 1] = (int64_t)i;
        qsort(pairs, n, 2 * sizeof *pairs, cmp_pair);
        int *scnt = x->cnt, *sdis = scnt + x->size, *rcnt = sdis + x->size,
            *rdis = rcnt + x->size;
        int q = 0;
        for (size_t k = 0; k < n; k++) {
            size_t id = (size_t)pairs[2 * k];
            while (q + 1 < x->size && id >= block_start(n_all, q + 1, x->size))
                q++;
            scnt[q]++;
            x->order[k] = (size_t)pairs[2 * k + 1];
            x->send[k] = (double)id; /* ids below 2^53 are exact */
        }
        for (q = 1; q < x->size; q++)
            sdis[q] = sdis[q - 1] + scnt[q - 1];
        MPI_Alltoall(scnt, 1, MPI_INT, rcnt, 1, MPI_INT, x->comm);
        for (q = 0; q < x->size; q++)
            rdis[q] = q ? rdis[q - 1] + rcnt[q - 1] : 0;
        x->n_in = (size_t)rdis[x->size - 1] + (size_t)rcnt[x->size - 1];
        /* ids that are not 0 .. n_all - 1 would leave rows unwritten */
        int off = x->n_in != nb, any_off = 0;
        MPI_Allreduce(&off, &any_off, 1, MPI_INT, MPI_MAX, x->comm);
        if (any_off)
            rc = sim_fail(sim, SPH_ERR_STATE,
                          "sph_write_snapshot_mpi: the ids are not 0..%zu (a block of rows "
                          "does not get its rows)", n_all - 1);
        else
            MPI_Alltoallv(x->send, scnt, sdis, MPI_DOUBLE, x->rows_in, rcnt, rdis, MPI_DOUBLE,
                          x->comm);
    }
    free(pairs);
    return rc;
}

/* snap_sink.fill across processes: this process's particles, packed in id
 * order, to the blocks that hold their rows; this block's rows in place. */
static int fill_exchange(void *ctx, const sph_sim *sim, const snap_item *it, double *block)
{
    row_exchange *x = ctx;
    const int nc = it->comps, sz = x->size;
    const int *rows = x->cnt;
    int *scaled = x->cnt + 4 * sz;
    for (int k = 0; k < 4 * sz; k++)
        scaled[k] = rows[k] * nc;
    for (size_t k = 0; k < sim->n_owned; k++)
        for (int c = 0; c < nc; c++)
            x->send[k * (size_t)nc + (size_t)c] = snap_value(sim, it, x->order[k], c);
    MPI_Alltoallv(x->send, scaled, scaled + sz, MPI_DOUBLE, x->recv, scaled + 2 * sz,
                  scaled + 3 * sz, MPI_DOUBLE, x->comm);
    for (size_t k = 0; k < x->n_in; k++) {
        size_t row = (size_t)x->rows_in[k] - x->row0;
        memcpy(block + row * (size_t)nc, x->recv + k * (size_t)nc, (size_t)nc * sizeof *block);
    }
    return SPH_OK;
}

/* Create, write and close the file tmp collectively (rc: SPH_OK, or
 * SPH_ERR_IO with the reason in why). */
static int write_collective(sph_sim *sim, const char *tmp, size_t n_all, row_exchange *x,
                            double *block, const char **stage_out, char why[SPH_ERRMSG_LEN])
{
    const mpi_part *p = mpi_part_of(sim);
    snap_sink w;
    memset(&w, 0, sizeof w);
    w.n = n_all;
    w.rows.row0 = x->row0;
    w.rows.nrows = x->n_in;
    w.fill = fill_exchange;
    w.ctx = x;
    int rc = SPH_ERR_IO;
    const char *stage = "creating";
    hid_t fapl = h5u_fapl(), fcpl = H5Pcreate(H5P_FILE_CREATE), dxpl = H5Pcreate(H5P_DATASET_XFER);
    w.file = H5I_INVALID_HID;
    /* no modification times: the same state always gives the same data */
    if (fapl >= 0 && fcpl >= 0 && dxpl >= 0 && H5Pset_obj_track_times(fcpl, 0) >= 0 &&
        H5Pset_fapl_mpio(fapl, p->comm, MPI_INFO_NULL) >= 0 &&
        H5Pset_coll_metadata_write(fapl, 1) >= 0 &&
        H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE) >= 0)
        w.file = H5Fcreate(tmp, H5F_ACC_TRUNC, fcpl, fapl);
    if (w.file < 0)
        h5u_error_text(w.why, sizeof w.why);
    w.rows.dxpl = dxpl;
    /* H5Fcreate fails on every process or on none (one MPI_File_open) */
    if (w.file >= 0) {
        stage = "writing";
        rc = snap_write_contents(sim, &w, 0, block);
        if (rc == SPH_OK && H5Fflush(w.file, H5F_SCOPE_GLOBAL) < 0) {
            h5u_error_text(w.why, sizeof w.why);
            stage = "flushing";
            rc = SPH_ERR_IO;
        }
        if (H5Fclose(w.file) < 0 && rc == SPH_OK) {
            h5u_error_text(w.why, sizeof w.why);
            stage = "closing";
            rc = SPH_ERR_IO;
        }
    }
    if (dxpl >= 0)
        H5Pclose(dxpl);
    if (fcpl >= 0)
        H5Pclose(fcpl);
    if (fapl >= 0)
        H5Pclose(fapl);
    *stage_out = stage;
    memcpy(why, w.why, sizeof w.why);
    return rc;
}

int snapshot_mpi_begin(sph_sim *sim, const char *path, const char *who, size_t *n_all)
{
    int rc = sim_check_usable(sim);
    if (rc == SPH_OK && !sim->initialised)
        rc = sim_fail(sim, SPH_ERR_STATE, "call sph_init before writing a snapshot");
    if (rc == SPH_OK && (!path || !path[0]))
        rc = sim_fail(sim, SPH_ERR_NULL, "%s: path is NULL or empty", who);
    double n = (double)sim->n_owned;
    sim->backend->reduce(sim, &n, 1, REDUCE_SUM);
    *n_all = (size_t)n;
    return sim->backend->agree(sim, rc);
}

SPH_API int sph_write_snapshot_mpi(sph_sim *sim, const char *path)
{
    if (!sim)
        return SPH_ERR_NULL;
    if (!backend_is_mpi(sim)) /* one process: the serial snapshot */
        return sph_write_snapshot(sim, path);
    size_t n;
    int rc = snapshot_mpi_begin(sim, path, "sph_write_snapshot_mpi", &n);
    if (rc)
        return rc;
    const size_t maxc = snap_max_comps(sim), plen = strlen(path);
    row_exchange x;
    rc = exchange_plan(sim, n, maxc, &x);
    double *block = malloc((x.n_in * maxc + 1) * sizeof *block);
    char *tmp = malloc(plen + 5);
    if (rc == SPH_OK && (!block || !tmp))
        rc = sim_fail(sim, SPH_ERR_NOMEM, "out of memory writing snapshot '%s'", path);
    if ((rc = sim->backend->agree(sim, rc)) == SPH_OK) {
        memcpy(tmp, path, plen);
        memcpy(tmp + plen, ".tmp", 5);
        char why[SPH_ERRMSG_LEN] = "";
        const char *stage = "";
        h5u_guard guard;
        h5u_lock(&guard);
        rc = write_collective(sim, tmp, n, &x, block, &stage, why);
        h5u_unlock(&guard);
        /* every process's data is in the closed file: process 0 makes it
         * durable and visible, or removes it */
        int any = rc != SPH_OK;
        MPI_Allreduce(MPI_IN_PLACE, &any, 1, MPI_INT, MPI_MAX, x.comm);
        if (rc != SPH_OK)
            sim_fail(sim, rc, "snapshot '%s': %s failed: %s", path, stage, why);
        if (mpi_part_of(sim)->rank == 0) {
            if (!any && h5u_sync_file(tmp) < 0)
                rc = sim_fail(sim, SPH_ERR_IO, "snapshot '%s': syncing failed: %s", path,
                              strerror(errno));
            else if (!any && rename(tmp, path) != 0)
                rc = sim_fail(sim, SPH_ERR_IO,
                              "snapshot '%s': renaming failed: rename from '%s' failed: %s",
                              path, tmp, strerror(errno));
            if (any || rc != SPH_OK)
                remove(tmp);
        }
        rc = sim->backend->agree(sim, rc);
    }
    exchange_free(&x);
    free(block);
    free(tmp);
    if (rc == SPH_OK)
        sim_clear_error(sim);
    return rc;
}

/* Whether the shares' ids together are a permutation of 0..n_all-1 (each
 * share checked its range): every id goes to the process whose block
 * holds its value, which counts repeats.  Returns the number of repeats
 * seen anywhere, -1 when memory ran out on some process (collective). */
static long repeated_ids(const sph_sim *sim, size_t n_all, MPI_Comm comm)
{
    int rank, size;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    const size_t n = sim->n_owned, lo = block_start(n_all, rank, size),
                 nb = block_start(n_all, rank + 1, size) - lo;
    int *cnt = calloc(4 * (size_t)size, sizeof *cnt);
    double *send = malloc((n + 1) * sizeof *send), *recv = NULL;
    size_t *at = calloc((size_t)size, sizeof *at), got = 0;
    unsigned char *seen = calloc(nb + 1, 1);
    long bad = 0, ok = cnt && send && at && seen, all_ok = 0;
    MPI_Allreduce(&ok, &all_ok, 1, MPI_LONG, MPI_MIN, comm);
    if (all_ok) {
        int *scnt = cnt, *sdis = cnt + size, *rcnt = cnt + 2 * size, *rdis = cnt + 3 * size;
        for (size_t i = 0; i < n; i++)
            scnt[block_owner(n_all, (size_t)sim->pa.id[i], size)]++;
        for (int q = 1; q < size; q++)
            sdis[q] = sdis[q - 1] + scnt[q - 1];
        for (size_t i = 0; i < n; i++) {
            int q = block_owner(n_all, (size_t)sim->pa.id[i], size);
            send[(size_t)sdis[q] + at[q]++] = (double)sim->pa.id[i];
        }
        MPI_Alltoall(scnt, 1, MPI_INT, rcnt, 1, MPI_INT, comm);
        for (int q = 0; q < size; q++)
            rdis[q] = (int)got, got += (size_t)rcnt[q];
        recv = malloc((got + 1) * sizeof *recv);
        ok = recv != NULL;
        MPI_Allreduce(&ok, &all_ok, 1, MPI_LONG, MPI_MIN, comm);
    }
    if (all_ok) {
        MPI_Alltoallv(send, cnt, cnt + size, MPI_DOUBLE, recv, cnt + 2 * size, cnt + 3 * size,
                      MPI_DOUBLE, comm);
        /* more (or fewer) ids of this block's values than it has: repeats */
        bad = got > nb ? (long)(got - nb) : (long)(nb - got);
        for (size_t k = 0; k < got; k++) {
            size_t v = (size_t)recv[k] - lo;
            bad += v < nb && seen[v];
            if (v < nb)
                seen[v] = 1;
        }
    }
    long all = 0;
    MPI_Allreduce(&bad, &all, 1, MPI_LONG, MPI_SUM, comm);
    free(cnt), free(send), free(recv), free(at), free(seen);
    return all_ok ? all : -1;
}

/* The outcome of every process's read (the first failing one's code and
 * message on all of them): SPH_OK or that code, with *sim a failed handle
 * carrying the message. */
static int agree_read(MPI_Comm comm, int rc, sph_sim **sim)
{
    int rank, size;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    int key = rc ? rank : size, first = size;
    MPI_Allreduce(&key, &first, 1, MPI_INT, MPI_MIN, comm);
    if (first == size)
        return SPH_OK;
    struct {
        int code;
        char msg[SPH_ERRMSG_LEN];
    } st;
    memset(&st, 0, sizeof st);
    if (rank == first) {
        st.code = rc;
        snprintf(st.msg, sizeof st.msg, "%s",
                 *sim ? (*sim)->errmsg : "sph_read_snapshot_mpi: out of memory");
    }
    MPI_Bcast(&st, (int)sizeof st, MPI_BYTE, first, comm);
    if (*sim && !(*sim)->failed) /* a share read well, another did not */
        sph_sim_destroy(sim);
    if (!*sim && sph_sim_create(1, sim) != SPH_OK && !*sim)
        return st.code;
    (*sim)->failed = 1;
    memcpy((*sim)->errmsg, st.msg, sizeof (*sim)->errmsg);
    return st.code;
}

SPH_API int sph_read_snapshot_mpi(MPI_Comm comm, const char *path, sph_sim **out)
{
    if (!out)
        return SPH_ERR_NULL;
    *out = NULL;
    int running = 0, rank = 0, size = 1;
    MPI_Initialized(&running);
    if (!running || comm == MPI_COMM_NULL)
        return SPH_ERR_STATE;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    sph_sim *sim = NULL;
    /* this process's share of the rows only */
    int rc = snapshot_read_share(path, rank, size, &sim);
    if ((rc = agree_read(comm, rc, &sim))) {
        *out = sim;
        return rc;
    }
    double n_all = (double)sim->n_owned, h_min = sim->hvar.h_min;
    MPI_Allreduce(MPI_IN_PLACE, &n_all, 1, MPI_DOUBLE, MPI_SUM, comm);
    MPI_Allreduce(MPI_IN_PLACE, &h_min, 1, MPI_DOUBLE, MPI_MIN, comm);
    sim->hvar.h_min = h_min; /* the smallest h of them all (smoothing = per_particle) */
    long repeats = repeated_ids(sim, (size_t)n_all, comm);
    if (repeats < 0)
        rc = sim_fail(sim, SPH_ERR_NOMEM, "snapshot '%s': out of memory checking the ids", path);
    else if (repeats > 0)
        rc = sim_fail(sim, SPH_ERR_FORMAT,
                      "snapshot '%s': State/id is not a permutation of 0..%.0f (%ld repeated)",
                      path, n_all - 1, repeats);
    if (rc) { /* the same on every process */
        sim->failed = 1;
        *out = sim;
        return rc;
    }
    sim->verlet.valid = 0; /* the lists: found anew by each process */
    sim->verlet.x0_restored = 0;
    sim->vir_valid = 0;
    *out = sim;
    if ((rc = backend_mpi_attach(sim, comm))) {
        sim->failed = 1;
        return rc;
    }
    mpi_part_of(sim)->ids_global = 1; /* the file's ids are global */
    /* every process runs the wall terms if any share holds wall particles
     * (as sph_init decides): one that read fluid rows only meets the
     * others' walls as halos, and the halo exchanges are collective */
    sim->walls = backend_any(sim, sim->walls);
    rc = sim->backend->agree(sim, sim->backend->balance(sim));
    if (rc)
        sim->failed = 1;
    return rc;
}
