/*
 * backend_mpi_halo.c - halos over processes: every particle (and each of
 * its periodic images) within the list radius of another process's box -
 * the bounding box of the particles that process owns now - is appended
 * there as a halo; images within it of this process's own box are this
 * process's periodic images, as in the CPU backend.
 *
 * The boxes are those of the owned particles, not of the partition's
 * cuts, so the halos are right whatever has moved since the last
 * partition: a particle that drifted out of its process's region widens
 * that process's box, and the others send it what it needs.  Every owned
 * particle a then holds every partner b within the list radius: b (or its
 * image) lies within that radius of a, hence of a's box.  A periodic
 * image is made for the same shifts as the CPU backend's (x < lo + w: +L;
 * x >= hi - w: -L, per periodic axis, and their combinations), so the
 * pairs are the serial run's pairs; only the order of their sums differs.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "domain/backend.h"
#include "domain/backend_mpi_halo.h"
#include "domain/halos.h"
#include "domain/particles.h"
#include "core/errors.h"
#include "core/params.h"

/* Doubles a halo's state travels as: x (3), v (3), m, rho, e, id. */
#define STATE_DOUBLES 10

void mpi_halo_free(mpi_halo_plan *pl)
{
    free(pl->send_count);
    free(pl->send_idx);
    free(pl->send_shift);
    free(pl->buf);
    free(pl->recv);
    free(pl->boxes);
    memset(pl, 0, sizeof *pl);
}

static int grow(void **ptr, size_t *cap, size_t need, size_t size)
{
    if (need <= *cap)
        return 0;
    size_t c = need + need / 2 + 64;
    void *q = realloc(*ptr, c * size);
    if (!q)
        return -1;
    *ptr = q;
    *cap = c;
    return 0;
}

/* One candidate send: owned particle i shifted by code (per axis d, digit
 * d of base 3: 0 -> -1, 1 -> 0, 2 -> +1 periods) to process q. */
typedef struct send_ref {
    int q;
    int code;
    size_t i;
} send_ref;

typedef struct ref_list {
    send_ref *r;
    size_t n, cap;
} ref_list;

static int push_ref(ref_list *l, int q, int code, size_t i)
{
    if (grow((void **)&l->r, &l->cap, l->n + 1, sizeof *l->r))
        return -1;
    l->r[l->n++] = (send_ref){q, code, i};
    return 0;
}

static int within(const double *y, const double *box, int dim, double w)
{
    for (int d = 0; d < dim; d++)
        if (!(y[d] >= box[d] - w && y[d] <= box[3 + d] + w))
            return 0;
    return 1;
}

/* The period of axis d (0 when it is not periodic). */
static double period(const sph_sim *sim, int d)
{
    return (sim->opt.periodic & (1u << d)) ? sim->par.box_max[d] - sim->par.box_min[d] : 0.0;
}

/* The candidate sends of owned particle i: its shifts, each to every
 * process whose box it reaches.  Only the shifts its position allows are
 * visited (one, the unshifted, for a particle away from every periodic
 * face), in increasing code order, so the refs come in the order of a
 * scan of all 3^dim codes. */
static int refs_of(const sph_sim *sim, const mpi_part *p, size_t i, double w,
                   const double *per, ref_list *own, ref_list *out)
{
    const int dim = sim->dim;
    int lo[3] = {1, 1, 1}, hi[3] = {1, 1, 1}; /* digit range per axis */
    double x[3] = {0, 0, 0};
    for (int d = 0; d < dim; d++) {
        x[d] = sim->pa.x[d][i];
        if (per[d] > 0) {
            if (x[d] < sim->par.box_min[d] + w)
                hi[d] = 2;
            if (x[d] >= sim->par.box_max[d] - w)
                lo[d] = 0;
        }
    }
    /* digits of axis 0 vary fastest: code = sum digit_d 3^d increases */
    for (int d2 = lo[2]; d2 <= hi[2]; d2++)
        for (int d1 = lo[1]; d1 <= hi[1]; d1++)
            for (int d0 = lo[0]; d0 <= hi[0]; d0++) {
                const int digit[3] = {d0, d1, d2};
                double y[3] = {0, 0, 0};
                int code = 0, zero = 1;
                for (int d = dim - 1; d >= 0; d--) {
                    code = 3 * code + digit[d];
                    zero &= digit[d] == 1;
                    y[d] = x[d] + (digit[d] - 1) * per[d];
                }
                for (int q = 0; q < p->size; q++) {
                    if (q == p->rank && zero)
                        continue;
                    if (!within(y, p->plan.boxes + 6 * q, dim, w))
                        continue;
                    if (push_ref(q == p->rank ? own : out, q, code, i))
                        return -1;
                }
            }
    return 0;
}

/* The send slots, grouped by process, and this process's images. */
static int plan_sends(sph_sim *sim, mpi_part *p, double w)
{
    mpi_halo_plan *pl = &p->plan;
    ref_list own = {0}, out = {0};
    int failed = 0;
    double per[3] = {0, 0, 0};
    for (int d = 0; d < sim->dim; d++)
        per[d] = period(sim, d);
    for (size_t i = 0; i < sim->n_owned && !failed; i++)
        failed = refs_of(sim, p, i, w, per, &own, &out) != 0;
    memset(pl->send_count, 0, (size_t)p->size * sizeof(int));
    pl->n_send = 0;
    pl->n_images = 0;
    if (!failed && grow((void **)&pl->send_idx, &pl->send_cap, out.n, sizeof *pl->send_idx))
        failed = 1;
    if (!failed) {
        signed char *sh = realloc(pl->send_shift, 3 * (pl->send_cap ? pl->send_cap : 1));
        if (!sh)
            failed = 1;
        else
            pl->send_shift = sh;
    }
    /* the images as the CPU backend keeps them: halo_src, halo_shift */
    if (!failed && own.n > sim->halo_cap) {
        size_t cap = own.n + own.n / 2 + 16;
        size_t *src = realloc(sim->halo_src, cap * sizeof *src);
        if (src)
            sim->halo_src = src;
        for (int d = 0; d < 3 && src; d++) {
            double *s = realloc(sim->halo_shift[d], cap * sizeof *s);
            if (!s)
                src = NULL;
            else
                sim->halo_shift[d] = s;
        }
        if (src)
            sim->halo_cap = cap;
        else
            failed = 1;
    }
    if (!failed) {
        for (size_t k = 0; k < out.n; k++)
            pl->send_count[out.r[k].q]++;
        pl->send_displ[0] = 0;
        for (int q = 0; q < p->size; q++)
            pl->send_displ[q + 1] = pl->send_displ[q] + pl->send_count[q];
        int *fill = pl->count_scaled; /* scratch: next slot per process */
        memcpy(fill, pl->send_displ, (size_t)p->size * sizeof(int));
        for (size_t k = 0; k < out.n; k++) { /* stable: owned order per process */
            size_t s = (size_t)fill[out.r[k].q]++;
            pl->send_idx[s] = out.r[k].i;
            for (int d = 0, c = out.r[k].code; d < 3; d++, c /= 3)
                pl->send_shift[3 * s + d] = (signed char)(d < sim->dim ? c % 3 - 1 : 0);
        }
        pl->n_send = out.n;
        for (size_t k = 0; k < own.n; k++) {
            sim->halo_src[k] = own.r[k].i;
            for (int d = 0, c = own.r[k].code; d < 3; d++, c /= 3)
                sim->halo_shift[d][k] = d < sim->dim ? (c % 3 - 1) * period(sim, d) : 0.0;
        }
        pl->n_images = own.n;
    }
    free(own.r);
    free(out.r);
    return failed ? sim_fail(sim, SPH_ERR_NOMEM, "out of memory for the halo exchange") : SPH_OK;
}

/* counts x per (of the plan's per-process counts) into the scaled arrays */
static void scale_counts(mpi_part *p, int per)
{
    mpi_halo_plan *pl = &p->plan;
    for (int q = 0; q < p->size; q++) {
        pl->count_scaled[q] = pl->send_count[q] * per;
        pl->displ_scaled[q] = pl->send_displ[q] * per;
        pl->rcount_scaled[q] = pl->recv_count[q] * per;
        pl->rdispl_scaled[q] = pl->recv_displ[q] * per;
    }
}

/* The halos' state from their owners (every process, after a sync). */
static void exchange_state(sph_sim *sim, mpi_part *p)
{
    mpi_halo_plan *pl = &p->plan;
    particle_arrays *pa = &sim->pa;
    halos_refresh_images(sim, pl->n_images); /* as the serial halos */
    for (size_t k = 0; k < pl->n_send; k++) {
        size_t i = pl->send_idx[k];
        double *b = pl->buf + STATE_DOUBLES * k;
        for (int d = 0; d < 3; d++) {
            b[d] = pa->x[d][i] + pl->send_shift[3 * k + d] * period(sim, d);
            b[3 + d] = pa->v[d][i];
        }
        b[6] = pa->m[i];
        b[7] = pa->rho[i];
        b[8] = pa->e[i];
        b[9] = (double)pa->id[i];
    }
    scale_counts(p, STATE_DOUBLES);
    double t0 = MPI_Wtime();
    MPI_Alltoallv(pl->buf, pl->count_scaled, pl->displ_scaled, MPI_DOUBLE, pl->recv,
                  pl->rcount_scaled, pl->rdispl_scaled, MPI_DOUBLE, p->comm);
    mpi_cost(sim, t0, (double)(STATE_DOUBLES * pl->n_send * sizeof(double)));
    const size_t h0 = sim->n_owned + pl->n_images;
    for (size_t k = 0; k < pl->n_recv; k++) {
        const double *b = pl->recv + STATE_DOUBLES * k;
        size_t h = h0 + k;
        for (int d = 0; d < 3; d++) {
            pa->x[d][h] = b[d];
            pa->v[d][h] = b[3 + d];
        }
        pa->m[h] = b[6];
        pa->rho[h] = b[7];
        pa->e[h] = b[8];
        pa->id[h] = (int64_t)b[9];
    }
}

int mpi_halo_build(sph_sim *sim)
{
    mpi_part *p = mpi_part_of(sim);
    mpi_halo_plan *pl = &p->plan;
    if (p->aborted)
        return mpi_aborted_fail(sim);
    halos_wrap_owned(sim);
    sim->n_total = sim->n_owned;
    double box[6] = {HUGE_VAL, HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (int d = 0; d < sim->dim; d++)
        for (size_t i = 0; i < sim->n_owned; i++) {
            double x = sim->pa.x[d][i];
            box[d] = x < box[d] ? x : box[d];
            box[3 + d] = x > box[3 + d] ? x : box[3 + d];
        }
    if (mpi_sync(sim, SPH_OK, 0) >= 0)
        return mpi_aborted_fail(sim);
    double t0 = MPI_Wtime();
    MPI_Allgather(box, 6, MPI_DOUBLE, pl->boxes, 6, MPI_DOUBLE, p->comm);
    mpi_cost(sim, t0, sizeof box);
    int rc = plan_sends(sim, p, sim_list_radius(sim));
    t0 = MPI_Wtime();
    MPI_Alltoall(pl->send_count, 1, MPI_INT, pl->recv_count, 1, MPI_INT, p->comm);
    mpi_cost(sim, t0, (double)p->size * sizeof(int));
    pl->recv_displ[0] = 0;
    for (int q = 0; q < p->size; q++)
        pl->recv_displ[q + 1] = pl->recv_displ[q] + pl->recv_count[q];
    pl->n_recv = (size_t)pl->recv_displ[p->size];
    if (rc == SPH_OK) {
        const size_t nh = pl->n_images + pl->n_recv;
        if (grow((void **)&pl->buf, &pl->buf_cap, STATE_DOUBLES * (pl->n_send + 1),
                 sizeof(double)) ||
            grow((void **)&pl->recv, &pl->recv_cap, STATE_DOUBLES * (pl->n_recv + 1),
                 sizeof(double)))
            rc = sim_fail(sim, SPH_ERR_NOMEM, "out of memory for the halo exchange");
        else
            rc = particles_reserve(sim, sim->n_owned + nh);
    }
    /* a process short of memory tells the others before the exchange */
    if (mpi_sync(sim, rc, 0) >= 0)
        return rc ? rc : mpi_aborted_fail(sim);
    exchange_state(sim, p);
    sim->n_total = sim->n_owned + pl->n_images + pl->n_recv;
    return SPH_OK;
}

void mpi_halo_refresh(sph_sim *sim)
{
    mpi_part *p = mpi_part_of(sim);
    if (mpi_sync(sim, SPH_OK, 0) >= 0)
        return;
    exchange_state(sim, p);
}

void mpi_halo_copy(sph_sim *sim, double *arr)
{
    mpi_part *p = mpi_part_of(sim);
    mpi_halo_plan *pl = &p->plan;
    if (mpi_sync(sim, SPH_OK, 0) >= 0)
        return;
    for (size_t k = 0; k < pl->n_images; k++)
        arr[sim->n_owned + k] = arr[sim->halo_src[k]];
    for (size_t k = 0; k < pl->n_send; k++)
        pl->buf[k] = arr[pl->send_idx[k]];
    scale_counts(p, 1);
    double t0 = MPI_Wtime();
    MPI_Alltoallv(pl->buf, pl->count_scaled, pl->displ_scaled, MPI_DOUBLE,
                  arr + sim->n_owned + pl->n_images, pl->rcount_scaled, pl->rdispl_scaled,
                  MPI_DOUBLE, p->comm);
    mpi_cost(sim, t0, (double)(pl->n_send * sizeof(double)));
}

/* Arrays arr[0 .. nj-1] (nj <= STATE_DOUBLES, what the buffers of the
 * state exchange hold per halo) in one message per pair of processes,
 * interleaved per halo. */
static void copy_group(sph_sim *sim, mpi_part *p, double *const *arr, int nj)
{
    mpi_halo_plan *pl = &p->plan;
    const size_t no = sim->n_owned, h0 = no + pl->n_images;
    for (int j = 0; j < nj; j++)
        for (size_t k = 0; k < pl->n_images; k++)
            arr[j][no + k] = arr[j][sim->halo_src[k]];
    for (size_t k = 0; k < pl->n_send; k++)
        for (int j = 0; j < nj; j++)
            pl->buf[(size_t)nj * k + (size_t)j] = arr[j][pl->send_idx[k]];
    scale_counts(p, nj);
    double t0 = MPI_Wtime();
    MPI_Alltoallv(pl->buf, pl->count_scaled, pl->displ_scaled, MPI_DOUBLE, pl->recv,
                  pl->rcount_scaled, pl->rdispl_scaled, MPI_DOUBLE, p->comm);
    mpi_cost(sim, t0, (double)((size_t)nj * pl->n_send * sizeof(double)));
    for (size_t k = 0; k < pl->n_recv; k++)
        for (int j = 0; j < nj; j++)
            arr[j][h0 + k] = pl->recv[(size_t)nj * k + (size_t)j];
}

void mpi_halo_copy_set(sph_sim *sim, double *const *arr, int count)
{
    if (count == 1) { /* straight into the halos, no unpacking */
        mpi_halo_copy(sim, arr[0]);
        return;
    }
    if (count <= 0 || mpi_sync(sim, SPH_OK, 0) >= 0)
        return;
    for (int j0 = 0; j0 < count; j0 += STATE_DOUBLES)
        copy_group(sim, mpi_part_of(sim), arr + j0,
                   count - j0 < STATE_DOUBLES ? count - j0 : STATE_DOUBLES);
}

/* ---- a copy in two halves (option halo_overlap) ---------------------------
 *
 * begin: the status check, the periodic images (from owned particles), the
 * arrays packed per halo, MPI_Ialltoallv posted; end: MPI_Wait and the
 * unpacking into the halos from halo_local on.  Between them the caller's
 * pair work touches only particles below halo_local, and progress
 * (MPI_Test, from the pass engine's first thread) lets OpenMPI's
 * non-blocking collective move its messages along meanwhile: without it
 * the transfer would wait for the first MPI call, the end. */

size_t mpi_halo_local(const sph_sim *sim)
{
    return sim->n_owned + mpi_part_of(sim)->plan.n_images;
}

void mpi_halo_copy_begin(sph_sim *sim, double *const *arr, int count)
{
    mpi_part *p = mpi_part_of(sim);
    mpi_halo_plan *pl = &p->plan;
    const size_t nj = count > 0 ? (size_t)count : 0;
    /* more arrays than the plan keeps, or no room for one message of all:
     * the copy at once (which needs no more than the state's buffers) */
    if (count > MPI_PENDING_MAX || count <= 0 ||
        grow((void **)&pl->buf, &pl->buf_cap, nj * (pl->n_send + 1), sizeof(double)) ||
        grow((void **)&pl->recv, &pl->recv_cap, nj * (pl->n_recv + 1), sizeof(double))) {
        mpi_halo_copy_set(sim, arr, count);
        return;
    }
    if (mpi_sync(sim, SPH_OK, 0) >= 0)
        return;
    const size_t no = sim->n_owned;
    for (size_t j = 0; j < nj; j++)
        for (size_t k = 0; k < pl->n_images; k++)
            arr[j][no + k] = arr[j][sim->halo_src[k]];
    for (size_t k = 0; k < pl->n_send; k++)
        for (size_t j = 0; j < nj; j++)
            pl->buf[nj * k + j] = arr[j][pl->send_idx[k]];
    scale_counts(p, count); /* kept until the end: MPI reads them meanwhile */
    for (size_t j = 0; j < nj; j++)
        pl->pend_arr[j] = arr[j];
    pl->nj = count;
    double t0 = MPI_Wtime();
    MPI_Ialltoallv(pl->buf, pl->count_scaled, pl->displ_scaled, MPI_DOUBLE, pl->recv,
                   pl->rcount_scaled, pl->rdispl_scaled, MPI_DOUBLE, p->comm, &pl->req);
    mpi_cost(sim, t0, (double)(nj * pl->n_send * sizeof(double)));
    pl->pending = 1;
    pl->complete = 0;
}

void mpi_halo_progress(sph_sim *sim)
{
    mpi_part *p = mpi_part_of(sim);
    mpi_halo_plan *pl = &p->plan;
    if (!pl->pending || pl->complete)
        return;
    /* the first thread of a team calls MPI only where MPI allows it */
    int main_thread = 0;
    MPI_Is_thread_main(&main_thread);
    if (!main_thread || (p->thread_level < MPI_THREAD_FUNNELED &&
                         sim->backend->thread_count(sim) > 1))
        return;
    double t0 = MPI_Wtime();
    MPI_Test(&pl->req, &pl->complete, MPI_STATUS_IGNORE);
    p->costs.seconds += MPI_Wtime() - t0; /* its time; the calls count the
                                             begin and the end */
}

void mpi_halo_copy_end(sph_sim *sim)
{
    mpi_part *p = mpi_part_of(sim);
    mpi_halo_plan *pl = &p->plan;
    if (!pl->pending)
        return;
    double t0 = MPI_Wtime();
    if (!pl->complete)
        MPI_Wait(&pl->req, MPI_STATUS_IGNORE);
    mpi_cost(sim, t0, 0.0);
    pl->pending = 0;
    const size_t nj = (size_t)pl->nj, h0 = sim->n_owned + pl->n_images;
    for (size_t k = 0; k < pl->n_recv; k++)
        for (size_t j = 0; j < nj; j++)
            pl->pend_arr[j][h0 + k] = pl->recv[nj * k + j];
}
