/*
 * passes_ordered.c - the pair passes of option deterministic over the id-
 * ordered rows (passes_ordered.h).
 *
 * The density pass walks each owned particle's row, keeps the partners
 * closer than r_max (r2 computed from x, the same numbers on every part),
 * applies the density terms to the row's particle only and records the
 * pairs in row order in its thread's near and far lists; the gradient and
 * force passes walk those lists with the same one-sided (gather) terms.
 * Each thread owns a block of rows and writes only their particles' sums,
 * so there are no private copies to reduce: the thread count changes no
 * bit.  The closest pair is chosen by (r2, lower id, higher id), which
 * does not depend on the order the pairs come in.
 */
#include "physics/passes_ordered.h"
#include "domain/backend.h"
#include "physics/cell_scan.h"
#include "physics/pass_pairs.h"

/* The closest pair so far and the ids that break a tie. */
typedef struct closest {
    double r2;
    int64_t lo, hi;
    size_t i, j;
} closest;

PAIR_INLINE void closest_offer(closest *b, const particle_arrays *pa, size_t i, size_t j,
                               double r2)
{
    if (r2 > b->r2)
        return;
    const int64_t a = pa->id[i], c = pa->id[j];
    const int64_t lo = a < c ? a : c, hi = a < c ? c : a;
    if (r2 < b->r2 || lo < b->lo || (lo == b->lo && hi < b->hi)) {
        b->r2 = r2;
        b->lo = lo;
        b->hi = hi;
        b->i = i;
        b->j = j;
    }
}

/* Row i: its partners closer than r_max in chunks (kept without a branch,
 * as in the cell scan; their kernels in a vector loop), then the density
 * terms of each, in the row's order, to i's side. */
PAIR_INLINE void row_density(pass_ctx *c, const ordered_rows *o, size_t i, i_sums *si,
                             closest *best, const int dim, const int with_H)
{
    const particle_arrays *pa = c->pa;
    double xi[3];
    for (int d = 0; d < dim; d++)
        xi[d] = pa->x[d][i];
    const uint32_t *row = o->nbr + o->start[i];
    const size_t n = o->start[i + 1] - o->start[i];
    uint32_t js[SCAN_CHUNK];
    double r2[SCAN_CHUNK];
    pair_kernels k[SCAN_CHUNK];
    for (size_t a = 0; a < n; a += SCAN_CHUNK) {
        const size_t b = a + SCAN_CHUNK < n ? a + SCAN_CHUNK : n;
        size_t m = 0;
        for (size_t q = a; q < b; q++) {
            const uint32_t j = row[q];
            double s = 0.0;
            for (int d = 0; d < dim; d++) {
                const double dx = xi[d] - pa->x[d][j];
                s += dx * dx;
            }
            js[m] = j;
            r2[m] = s;
            m += s < c->r2max;
        }
        pair_kernels_chunk(c, r2, m, k, with_H);
        for (size_t q = 0; q < m; q++) {
            density_pair(c, i, js[q], r2[q], &k[q], si, dim, 1);
            closest_offer(best, pa, i, js[q], r2[q]);
        }
    }
}

/* Whether row i has a partner at or above n (a halo the copy before a
 * pass fills last: option halo_overlap). */
static inline int row_remote(const ordered_rows *o, size_t i, size_t n)
{
    for (size_t q = o->start[i]; q < o->start[i + 1]; q++)
        if (o->nbr[q] >= n)
            return 1;
    return 0;
}

/* Rows i0 .. i1 - 1 of the density pass, through private copies of the
 * context and of the thread's lists (as density_share in passes.c); with
 * option halo_overlap a row with a partner above n_local goes whole to the
 * remote lists, so every particle's sum keeps its order. */
PAIR_INLINE void rows_density(pass_ctx *shared, const ordered_rows *o, size_t i0, size_t i1,
                              closest *best, const int dim)
{
    pass_ctx local = *shared, *c = &local;
    pair_list near = *shared->list, far = *shared->far;
    pair_list near_rem = *shared->list_rem, far_rem = *shared->far_rem;
    const int split = c->n_local != SIZE_MAX;
    for (size_t i = i0; i < i1; i++) {
        const int rem = split && row_remote(o, i, c->n_local);
        local.list = rem ? &near_rem : &near;
        local.far = rem ? &far_rem : &far;
        i_sums si = {0};
        if (c->cohesive)
            row_density(c, o, i, &si, best, dim, 1);
        else
            row_density(c, o, i, &si, best, dim, 0);
        density_flush(c, i, &si, dim);
    }
    shared->list_failed = local.list_failed;
    *shared->list = near;
    *shared->far = far;
    *shared->list_rem = near_rem;
    *shared->far_rem = far_rem;
}

#define DEFINE_ORDERED_DENSITY(NAME, DIM)                                                 \
    SPH_PAIR_CLONES static void NAME(pass_ctx *c, const ordered_rows *o, size_t i0,       \
                                     size_t i1, closest *best)                            \
    {                                                                                     \
        rows_density(c, o, i0, i1, best, DIM);                                            \
    }
DEFINE_ORDERED_DENSITY(ordered_density_1, 1)
DEFINE_ORDERED_DENSITY(ordered_density_2, 2)
DEFINE_ORDERED_DENSITY(ordered_density_3, 3)

DEFINE_LIST_PASSES(gather_, 1) /* each side keeps its own contribution */

typedef void (*ordered_density_fn)(pass_ctx *, const ordered_rows *, size_t, size_t, closest *);
static const ordered_density_fn density_fns[3] = {ordered_density_1, ordered_density_2,
                                                  ordered_density_3};

typedef struct ordered_job {
    sph_sim *sim;
    pass_ctx *c;
    pass_kind kind;
    pass_phase phase;
    size_t row0[SPH_MAX_THREADS + 1]; /* thread t's rows: row0[t] .. row0[t+1]-1 */
    closest best[SPH_MAX_THREADS];
    int list_failed[SPH_MAX_THREADS];
} ordered_job;

static void ordered_share(void *ctx, int t, int nt)
{
    (void)nt;
    ordered_job *job = ctx;
    sph_sim *sim = job->sim;
    pass_ctx lc = *job->c;
    lc.list = &sim->pairs[t];
    lc.far = &sim->pairs_far[t];
    lc.list_rem = &sim->pairs_rem[t];
    lc.far_rem = &sim->pairs_far_rem[t];
    sph_sim *progress = t == 0 && job->phase == PHASE_LOCAL ? sim : NULL;
    const int d = lc.dim - 1;
    closest *best = &job->best[t];
    best->r2 = HUGE_VAL;
    best->lo = best->hi = INT64_MAX;
    best->i = best->j = 0;
    if (job->kind == PASS_DENSITY) {
        lc.list->n = lc.far->n = lc.list_rem->n = lc.far_rem->n = 0;
        density_fns[d](&lc, &sim->ordered, job->row0[t], job->row0[t + 1], best);
    } else if (job->kind == PASS_GRADIENT) {
        if (job->phase != PHASE_REMOTE)
            passes_walk_local(&lc, lc.list, gather_gradient[d], progress);
        if (job->phase != PHASE_LOCAL)
            gather_gradient[d](&lc, lc.list_rem);
    } else {
        if (job->phase != PHASE_REMOTE) {
            passes_walk_local(&lc, lc.list, gather_force[d], progress);
            passes_walk_local(&lc, lc.far, gather_force_far[d], progress);
        }
        if (job->phase != PHASE_LOCAL) {
            gather_force[d](&lc, lc.list_rem);
            gather_force_far[d](&lc, lc.far_rem);
        }
    }
    job->list_failed[t] = lc.list_failed;
}

/* Blocks of rows with about the same number of candidates each. */
static void split_rows(const ordered_rows *o, size_t no, int nt, size_t *row0)
{
    const size_t total = o->start[no];
    row0[0] = 0;
    for (int t = 1; t < nt; t++) {
        const size_t want = total / (size_t)nt * (size_t)t;
        size_t lo = row0[t - 1], hi = no;
        while (lo < hi) { /* the first row that starts at or after want */
            const size_t mid = lo + (hi - lo) / 2;
            if (o->start[mid] < want)
                lo = mid + 1;
            else
                hi = mid;
        }
        row0[t] = lo;
    }
    row0[nt] = no;
}

void passes_ordered_run(sph_sim *sim, pass_ctx *c, pass_kind kind)
{
    ordered_job job;
    const int nt = c->nt;
    job.sim = sim;
    job.c = c;
    job.kind = kind;
    split_rows(&sim->ordered, sim->n_owned, nt, job.row0);
    /* option halo_overlap: the rows of local partners while the halo copy
     * is under way, then the others (each thread writes its rows' sums
     * only, so the phases need no copies) */
    const int split = c->overlap && kind != PASS_DENSITY;
    job.phase = split ? PHASE_LOCAL : PHASE_ALL;
    for (int phase = 0; phase < 1 + split; phase++) {
        if (phase == 1) {
            sim->backend->halo_copy_end(sim);
            job.phase = PHASE_REMOTE;
        }
        if (nt > 1)
            sim->backend->run_threads(sim, nt, ordered_share, &job);
        else
            ordered_share(&job, 0, 1);
    }
    if (kind != PASS_DENSITY)
        return;
    closest all = job.best[0];
    for (int t = 0; t < nt; t++) {
        const closest *b = &job.best[t];
        if (b->r2 < all.r2 || (b->r2 == all.r2 && (b->lo < all.lo ||
                                                   (b->lo == all.lo && b->hi < all.hi))))
            all = *b;
        c->list_failed |= job.list_failed[t];
    }
    c->min_r2 = all.r2;
    c->min_i = all.i;
    c->min_j = all.j;
}
