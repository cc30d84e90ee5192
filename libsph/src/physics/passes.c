/*
 * passes.c - the pass engine (docs/method.md §2-4 and §9 for the terms):
 *
 *   density pass:  scans the cells; every pair closer than the longest
 *                  interaction radius is recorded (near: r < r_h; far:
 *                  cohesion only) and gets the DENSITY_TERMS (and, when
 *                  the gradient pass is skipped, the FUSED_TERMS)
 *   gradient pass: walks the near list with the GRADIENT_TERMS
 *   force pass:    walks the near list with the FLUX_TERMS, HEAT_TERMS and
 *                  LONG_TERMS, the far list with the LONG_TERMS
 *
 * Every pair is visited once per pass and applied to both particles with
 * opposite signs, so total momentum and energy are conserved to round-off.
 * The engine computes a pair's geometry once and calls each term that is
 * on, in its table's order (terms.h); what a term sums is its own.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "domain/backend.h"
#include "physics/passes.h"
#include "physics/terms.h"
#include "physics/pass_pairs.h"
#include "physics/passes_ordered.h"
#include "domain/particles.h"
#include "physics/walls.h"
#include "physics/shifting.h"
#include "physics/cell_scan.h"
#include "physics/verlet.h"
#include "core/params.h"

/* Threads for one rate evaluation: at least SPH_MIN_PARTICLES_PER_THREAD
 * particles and a few cells per thread, since below that the fork and the
 * barriers cost more than they gain (and on a loaded machine, much more). */
int passes_thread_count(sph_sim *sim)
{
    int nt = sim->backend->thread_count(sim);
    if ((size_t)nt * SPH_MIN_PARTICLES_PER_THREAD > sim->n_total)
        nt = (int)(sim->n_total / SPH_MIN_PARTICLES_PER_THREAD);
    if (nt > 1 && sim->grid.ncells < (size_t)(4 * nt))
        nt = 1;
    if (nt > SPH_MAX_THREADS)
        nt = SPH_MAX_THREADS;
    if (nt > 1 && thread_buffers_reserve(sim, nt, PASS_MAX_FIELDS) != SPH_OK)
        nt = 1; /* out of memory for the copies: run serially */
    return nt < 1 ? 1 : nt;
}

#define TERM_ON_ANY(T) || T##_on(c)

static int pass_fields(pass_ctx *c, pass_kind kind, pass_out *o, double **f[]);

void passes_ctx_init(pass_ctx *c, sph_sim *sim)
{
    memset(c, 0, sizeof *c);
    c->dim = sim->dim;
    c->no = sim->n_owned;
    c->wh = &sim->wh;
    c->wH = &sim->wH;
    c->r2h = sim->wh.radius2;
    c->cohesive = sim->eos->cohesive != NULL;
    c->r2H = c->cohesive ? sim->wH.radius2 : 0.0;
    c->r2max = fmax(c->r2h, c->r2H);
    c->pa = &sim->pa;
    particle_arrays *pa = &sim->pa;
    c->o.rhoH = pa->rhoH;
    c->o.nnb = pa->nnb;
    c->o.drho = pa->drho;
    c->o.rho_sum = pa->rho_sum;
    c->o.wsum = pa->wsum;
    for (int k = 0; k < 9; k++)
        c->o.gradv[k] = pa->gradv[k];
    for (int d = 0; d < 3; d++) {
        c->o.q[d] = pa->q[d];
        c->o.a[d] = pa->a[d];
        c->o.xs[d] = pa->xs[d];
    }
    c->o.de = pa->de;
    for (int k = 0; k < 9; k++)
        c->o.vir[k] = sim->vir[k];
    c->virial = sim->opt.stress && sim->vir[0] != NULL;
    c->summation = sim->opt.density != DENSITY_CONTINUITY;
    c->normalized = sim->opt.density == DENSITY_NORMALIZED;
    c->continuity = sim->opt.density == DENSITY_CONTINUITY;
    c->eta = sim->par.eta;
    c->zeta = sim->par.zeta;
    c->kappa = sim->par.kappa;
    c->two_step = sim->opt.heat_flux == HEAT_TWO_STEP && c->kappa > 0;
    c->single_step = sim->opt.heat_flux == HEAT_SINGLE_STEP && c->kappa > 0;
    c->heat_eps_h2 = sim->par.heat_eps * sim->par.h * sim->par.h;
    /* Morris viscosity: the stress is -p I and the pair term carries eta */
    c->morris = sim->opt.viscosity == VISCOSITY_MORRIS && sim->par.eta > 0.0;
    c->isotropic = (sim->par.eta == 0.0 && sim->par.zeta == 0.0) || c->morris;
    /* SDPD noise: only in the evaluation the integrator marks (noise_dt) */
    c->sdpd_kB = sim->par.sdpd_kB;
    c->sdpd_dt = c->morris && c->sdpd_kB > 0.0 ? sim->noise_dt : 0.0;
    c->sdpd_seed = (uint64_t)sim->par.sdpd_seed;
    c->sdpd_step = (uint64_t)sim->step;
    c->sdpd_cv = sim->cv;
    c->as_eps = sim->par.artificial_stress;
    c->as_n = sim->par.artificial_stress_n;
    c->as_inv_wdx = sim->as_wdx > 0 ? 1.0 / sim->as_wdx : 0.0;
    c->av_alpha = sim->par.av_alpha;
    c->av_beta = sim->par.av_beta;
    c->av = c->av_alpha > 0 || c->av_beta > 0;
    c->work_asymmetric = sim->opt.energy_form == ENERGY_ASYMMETRIC;
    c->ac_alpha = sim->par.ac_alpha;
    c->xsph = sim->par.xsph;
    walls_ctx_init(c, sim); /* before the switches that read it */
    shifting_ctx_init(c, sim);
    c->fused_continuity = c->continuity && !(0 GRADIENT_ONLY_TERMS(TERM_ON_ANY));
    c->h = sim->par.h;
    c->min_r2 = HUGE_VAL;
    c->min_i = c->min_j = 0;
    c->nt = passes_thread_count(sim);
    c->list = &sim->pairs[0];
    c->far = &sim->pairs_far[0];
    c->verlet = verlet_on(sim);
    c->cand = &sim->verlet.cand[0];
    /* the option's split of the pairs (smoothing = per_particle runs its
     * own passes and exchanges, physics/hvar.c) */
    c->overlap = sim->opt.halo_overlap && sim->opt.smoothing == SMOOTHING_GLOBAL;
    c->n_local = c->overlap ? sim->backend->halo_local(sim) : SIZE_MAX;
    c->list_rem = &sim->pairs_rem[0];
    c->far_rem = &sim->pairs_far_rem[0];
    /* every pass's field list fits (sets c->fields_overflow otherwise, which
     * the driver reports before any pass runs) */
    double **f[PASS_MAX_FIELDS];
    for (int kind = PASS_DENSITY; kind <= PASS_FORCE; kind++)
        pass_fields(c, (pass_kind)kind, &c->o, f);
}


/* ---- the arrays a pass sums ------------------------------------------------ */

#define PUSH_FIELDS(T) \
    if (T##_on(c)) T##_fields(c, o, f, &n, PASS_MAX_FIELDS);

/* The output arrays a pass of this kind writes (pointers into o); more
 * than PASS_MAX_FIELDS sets c->fields_overflow. */
static int pass_fields(pass_ctx *c, pass_kind kind, pass_out *o, double **f[])
{
    int n = 0;
    if (kind == PASS_DENSITY) {
        pass_field_push(f, &n, PASS_MAX_FIELDS, &o->nnb);
        DENSITY_TERMS(PUSH_FIELDS)
        if (c->fused_continuity) {
            FUSED_TERMS(PUSH_FIELDS)
        }
    } else if (kind == PASS_GRADIENT) {
        GRADIENT_TERMS(PUSH_FIELDS)
    } else {
        for (int d = 0; d < c->dim; d++)
            pass_field_push(f, &n, PASS_MAX_FIELDS, &o->a[d]);
        pass_field_push(f, &n, PASS_MAX_FIELDS, &o->de);
        PAIR_FORCE_TERMS(PUSH_FIELDS)
    }
    if (n > PASS_MAX_FIELDS) {
        c->fields_overflow = 1;
        return 0;
    }
    return n;
}

/* ---- pass execution: serial or OpenMP threads ------------------------------ */

/* The pair bodies with the dimension as a compile-time constant: the loops
 * over components unroll. */

/* The kept pairs (i, j[q]) at r2[q], q < m, in order: their kernels, then
 * density_pair on each. */
PAIR_INLINE void density_kept_k(pass_ctx *c, size_t i, const uint32_t *j, const double *r2,
                                size_t m, i_sums *si, const int dim, const int with_H)
{
    pair_kernels k[SCAN_CHUNK];
    pair_kernels_chunk(c, r2, m, k, with_H);
    for (size_t q = 0; q < m; q++)
        density_pair(c, i, j[q], r2[q], &k[q], si, dim, 0);
}

PAIR_INLINE void density_kept(pass_ctx *c, size_t i, const uint32_t *j, const double *r2,
                              size_t m, i_sums *si, const int dim)
{
    if (c->cohesive)
        density_kept_k(c, i, j, r2, m, si, dim, 1);
    else
        density_kept_k(c, i, j, r2, m, si, dim, 0);
}

/* The density pass over cells c0 .. c1 - 1 (when no Verlet lists are kept):
 * for each particle, its candidates (cell_scan.h) closer than r_max, then
 * density_pair on the kept ones in the scan's order. */
PAIR_INLINE void density_range(const neighbour_grid *g, pass_ctx *c, size_t i,
                               const double xi[3], size_t w0, size_t w1, i_sums *si,
                               const int dim)
{
    uint32_t slot[SCAN_CHUNK], js[SCAN_CHUNK];
    double r2[SCAN_CHUNK], r2s[SCAN_CHUNK];
    for (size_t a = w0; a < w1; a += SCAN_CHUNK) {
        size_t b = a + SCAN_CHUNK < w1 ? a + SCAN_CHUNK : w1;
        size_t n = scan_candidates(g, xi, a, b, c->r2max, slot, r2, dim);
        size_t m = 0;
        for (size_t k = 0; k < n; k++) {
            const size_t j = g->order[slot[k]];
            js[m] = (uint32_t)j;
            r2s[m] = r2[k];
            m += i < c->no || j < c->no; /* halo-halo pairs serve no owned particle */
        }
        density_kept(c, i, js, r2s, m, si, dim);
    }
}

PAIR_INLINE void density_cells(const neighbour_grid *g, pass_ctx *c, size_t c0, size_t c1,
                               const int dim)
{
    for (size_t cell = c0; cell < c1; cell++) {
        const size_t b0 = g->cell_start[cell], b1 = g->cell_start[cell + 1];
        const size_t *nbr = g->cell_nbr + cell * SPH_HALF_STENCIL_MAX;
        for (size_t u = b0; u < b1; u++) {
            const size_t i = g->order[u];
            double xi[3];
            for (int d = 0; d < dim; d++)
                xi[d] = g->sx[d][u];
            i_sums si = {0};
            density_range(g, c, i, xi, u + 1, b1, &si, dim);
            for (int s = 0; s < g->cell_nnbr[cell]; s++)
                if (cell_gap2(g, nbr[s], xi, dim) < c->r2max)
                    density_range(g, c, i, xi, g->cell_start[nbr[s]],
                                  g->cell_start[nbr[s] + 1], &si, dim);
            density_flush(c, i, &si, dim);
        }
    }
}

/* The density pass over this thread's Verlet candidates (physics/verlet.h),
 * in chunks of the list: the pairs closer than r_max are kept without a
 * branch (as in the cell scan), their kernels computed in a vector loop,
 * then density_pair on each in the list's order; the pairs of one i come
 * in a row, and i's sums are flushed when its row ends. */
PAIR_INLINE void density_candidates_k(const neighbour_grid *g, pass_ctx *c,
                                      const pair_list *l, const int dim, const int with_H)
{
    const uint32_t *uw = l->ij; /* slot pairs of the grid (verlet.h) */
    const size_t n = l->n;
    uint32_t ki[SCAN_CHUNK], kj[SCAN_CHUNK];
    double r2[SCAN_CHUNK];
    pair_kernels k[SCAN_CHUNK];
    if (n == 0)
        return;
    size_t cur = g->order[uw[0]];
    i_sums si = {0};
    for (size_t a = 0; a < n; a += SCAN_CHUNK) {
        const size_t b = a + SCAN_CHUNK < n ? a + SCAN_CHUNK : n;
        size_t m = 0;
        for (size_t q = a; q < b; q++) {
            const uint32_t u = uw[2 * q], w = uw[2 * q + 1];
            double s = 0.0;
            for (int d = 0; d < dim; d++) {
                const double dx = g->sx[d][u] - g->sx[d][w];
                s += dx * dx;
            }
            ki[m] = (uint32_t)g->order[u];
            kj[m] = (uint32_t)g->order[w];
            r2[m] = s;
            m += s < c->r2max;
        }
        pair_kernels_chunk(c, r2, m, k, with_H);
        for (size_t q = 0; q < m; q++) {
            if (ki[q] != cur) {
                density_flush(c, cur, &si, dim);
                memset(&si, 0, sizeof si);
                cur = ki[q];
            }
            density_pair(c, ki[q], kj[q], r2[q], &k[q], &si, dim, 0);
        }
    }
    density_flush(c, cur, &si, dim);
}

PAIR_INLINE void density_candidates(const neighbour_grid *g, pass_ctx *c, const pair_list *l,
                                    const int dim)
{
    if (c->cohesive)
        density_candidates_k(g, c, l, dim, 1);
    else
        density_candidates_k(g, c, l, dim, 0);
}

/* One thread's density pass, on the cells c0 .. c1 - 1 or on its Verlet
 * candidates. */
PAIR_INLINE void density_share(const neighbour_grid *g, pass_ctx *shared, size_t c0,
                               size_t c1, const int dim)
{
    /* A private copy whose address never escapes (every use is inlined):
     * the compiler may keep its fields in registers, where a store through
     * a double * could otherwise alias c->min_r2 or any other double of
     * the context and force reloads in the inner loops. */
    pass_ctx local = *shared, *c = &local;
    /* The same for the two lists this thread pushes to: the lists of all
     * threads lie side by side in sph_sim, and pushing through them there
     * would bounce their cache lines between the cores on every pair
     * (false sharing: it made the density pass as slow on 2 threads as on
     * 1). */
    pair_list near = *shared->list, far = *shared->far;
    pair_list near_rem = *shared->list_rem, far_rem = *shared->far_rem;
    local.list = &near;
    local.far = &far;
    local.list_rem = &near_rem;
    local.far_rem = &far_rem;
    if (c->verlet)
        density_candidates(g, c, c->cand, dim);
    else
        density_cells(g, c, c0, c1, dim);
    shared->min_r2 = local.min_r2;      /* what the pass changes besides arrays */
    shared->min_i = local.min_i;
    shared->min_j = local.min_j;
    shared->list_failed = local.list_failed;
    *shared->list = near;
    *shared->far = far;
    *shared->list_rem = near_rem;
    *shared->far_rem = far_rem;
}

#define DEFINE_DENSITY_PASS(NAME, DIM)                                                   \
    SPH_PAIR_CLONES static void NAME(const neighbour_grid *g, pass_ctx *c, size_t c0, size_t c1) \
    {                                                                            \
        density_share(g, c, c0, c1, DIM);                                        \
    }
DEFINE_DENSITY_PASS(density_cells_1, 1)
DEFINE_DENSITY_PASS(density_cells_2, 2)
DEFINE_DENSITY_PASS(density_cells_3, 3)

DEFINE_LIST_PASSES(half_, 0) /* each pair applied to both particles */

typedef void (*cell_range_pass)(const neighbour_grid *, pass_ctx *, size_t, size_t);
static const cell_range_pass density_passes[3] = {density_cells_1, density_cells_2,
                                                  density_cells_3};

/* The density pass walks cells c0..c1 and records the interacting pairs;
 * the later passes walk that record (the same pairs in the same order):
 * with option halo_overlap the pairs among local particles (phase
 * PHASE_LOCAL), the rest after the halo copy has completed (PHASE_REMOTE),
 * else both lists (PHASE_ALL: the second is empty). */
static void serial_pass(const neighbour_grid *g, pass_ctx *c, pass_kind kind, size_t c0,
                        size_t c1, pass_phase phase, sph_sim *progress)
{
    const int d = c->dim - 1;
    if (kind == PASS_DENSITY) {
        c->list->n = c->far->n = 0;
        c->list_rem->n = c->far_rem->n = 0;
        density_passes[d](g, c, c0, c1);
        return;
    }
    if (phase != PHASE_REMOTE) {
        if (kind == PASS_GRADIENT) { /* the far pairs have no gradient */
            passes_walk_local(c, c->list, half_gradient[d], progress);
        } else {
            passes_walk_local(c, c->list, half_force[d], progress);
            passes_walk_local(c, c->far, half_force_far[d], progress);
        }
    }
    if (phase != PHASE_LOCAL) {
        if (kind == PASS_GRADIENT) {
            half_gradient[d](c, c->list_rem);
        } else {
            half_force[d](c, c->list_rem);
            half_force_far[d](c, c->far_rem);
        }
    }
}

/* A pass on nt threads: each thread a contiguous block of cells (a fixed
 * partition), summing into the shared arrays (thread 0) or its private
 * copies (the others), which are then added in thread order. */
typedef struct pass_job {
    sph_sim *sim;
    pass_ctx *c;
    pass_kind kind;
    pass_phase phase;
    int nf;
    double **fields[PASS_MAX_FIELDS];
    double min_r2[SPH_MAX_THREADS];
    size_t min_i[SPH_MAX_THREADS], min_j[SPH_MAX_THREADS];
    int list_failed[SPH_MAX_THREADS];
} pass_job;

static void pass_share(void *ctx, int t, int nt)
{
    pass_job *job = ctx;
    sph_sim *sim = job->sim;
    const neighbour_grid *g = &sim->grid;
    const size_t no = sim->n_owned;
    pass_ctx lc = *job->c;
    lc.list = &sim->pairs[t];
    lc.far = &sim->pairs_far[t];
    lc.cand = &sim->verlet.cand[t];
    lc.list_rem = &sim->pairs_rem[t];
    lc.far_rem = &sim->pairs_far_rem[t];
    if (t > 0) {
        double **mine[PASS_MAX_FIELDS];
        pass_fields(&lc, job->kind, &lc.o, mine);
        for (int k = 0; k < job->nf; k++) {
            *mine[k] = sim->thread_buf[t - 1] + (size_t)k * no;
            if (job->phase != PHASE_REMOTE) /* which adds to the local phase's */
                memset(*mine[k], 0, no * sizeof(double));
        }
    }
    size_t per = (g->ncells + (size_t)nt - 1) / (size_t)nt;
    size_t c0 = (size_t)t * per, c1 = c0 + per < g->ncells ? c0 + per : g->ncells;
    if (job->kind == PASS_DENSITY)
        lc.list->n = lc.far->n = lc.list_rem->n = lc.far_rem->n = 0;
    if (c0 < c1)
        serial_pass(g, &lc, job->kind, c0, c1, job->phase,
                    t == 0 && job->phase == PHASE_LOCAL ? sim : NULL);
    job->min_r2[t] = lc.min_r2;
    job->min_i[t] = lc.min_i;
    job->min_j[t] = lc.min_j;
    job->list_failed[t] = lc.list_failed;
}

/* The copies into the shared arrays, in thread order, in parallel over
 * particles (a block of particles per thread). */
static void pass_reduce_share(void *ctx, int t, int nt)
{
    pass_job *job = ctx;
    double *arrays[PASS_MAX_FIELDS];
    for (int k = 0; k < job->nf; k++)
        arrays[k] = *job->fields[k];
    thread_buffers_add(job->sim, arrays, job->nf, job->c->nt, t, nt);
}

/* A pass.  With option halo_overlap a list pass runs in two phases: the
 * pairs among local particles while the halo copy begun before it is under
 * way, then (the copy completed) the others, on the same threads' sums,
 * which are reduced once at the end. */
static void run_pass(sph_sim *sim, pass_ctx *c, pass_kind kind)
{
    const neighbour_grid *g = &sim->grid;
    const int nt = c->nt;
    const int split = c->overlap && kind != PASS_DENSITY;
    if (sim->opt.deterministic) { /* the id-ordered rows (passes_ordered.h) */
        passes_ordered_run(sim, c, kind);
        return;
    }
    if (nt <= 1) {
        c->list = &sim->pairs[0];
        c->far = &sim->pairs_far[0];
        c->list_rem = &sim->pairs_rem[0];
        c->far_rem = &sim->pairs_far_rem[0];
        c->cand = &sim->verlet.cand[0];
        if (!split) {
            serial_pass(g, c, kind, 0, g->ncells, PHASE_ALL, NULL);
            return;
        }
        serial_pass(g, c, kind, 0, g->ncells, PHASE_LOCAL, sim);
        sim->backend->halo_copy_end(sim);
        serial_pass(g, c, kind, 0, g->ncells, PHASE_REMOTE, NULL);
        return;
    }
    pass_job job;
    job.sim = sim;
    job.c = c;
    job.kind = kind;
    job.nf = pass_fields(c, kind, &c->o, job.fields);
    if (c->fields_overflow) { /* (reported before any pass runs) */
        sim->backend->halo_copy_end(sim);
        return;
    }
    job.phase = split ? PHASE_LOCAL : PHASE_ALL;
    sim->backend->run_threads(sim, nt, pass_share, &job);
    if (split) {
        sim->backend->halo_copy_end(sim);
        job.phase = PHASE_REMOTE;
        sim->backend->run_threads(sim, nt, pass_share, &job);
    }
    sim->backend->run_threads(sim, nt, pass_reduce_share, &job);
    for (int t = 0; t < nt; t++) {
        if (job.min_r2[t] < c->min_r2) {
            c->min_r2 = job.min_r2[t];
            c->min_i = job.min_i[t];
            c->min_j = job.min_j[t];
        }
        c->list_failed |= job.list_failed[t];
    }
}

/* ---- the passes and the per-particle steps between them ------------------- */

#define PUSH_OFF_ZERO(T) \
    if (!T##_on(c)) T##_off_zero(c, pa, zero, &nz);
#define CALL_DENSITY_INIT(T) \
    if (T##_on(c)) T##_density_init(c, pa, i, w0h, w0H);
#define CALL_RESULT(T) \
    if (T##_on(c)) T##_result(c, pa, i);

void passes_density(sph_sim *sim, pass_ctx *c, int force_summation)
{
    particle_arrays *pa = &sim->pa;
    size_t no = sim->n_owned;
    int saved_sum = c->summation, saved_norm = c->normalized, saved_fused = c->fused_continuity;
    if (force_summation) {
        c->summation = 1;
        c->normalized = 0;
        c->fused_continuity = 0;
    }
    double *zero[OFF_ZERO_MAX_ARRAYS + FUSED_TERMS(SPH_PLUS_FIELDS)];
    int nz = 0;
    OFF_ZERO_TERMS(PUSH_OFF_ZERO)
    if (c->fused_continuity) {
        /* the fused terms' sums start at zero (no self term) */
        double **f[PASS_MAX_FIELDS];
        int n = 0;
        pass_out *o = &c->o;
        FUSED_TERMS(PUSH_FIELDS)
        for (int k = 0; k < n; k++)
            zero[nz++] = *f[k];
    }
    backend_zero(sim, zero, nz, no);
    double w0h = kernel_sampled_w(&sim->wh, 0.0), w0H = kernel_sampled_w(&sim->wH, 0.0);
    BACKEND_FOR(sim, no)
    for (size_t i = 0; i < no; i++) {
        pa->nnb[i] = 0.0;
        DENSITY_TERMS(CALL_DENSITY_INIT)
    }
    run_pass(sim, c, PASS_DENSITY);
    BACKEND_FOR(sim, no)
    for (size_t i = 0; i < no; i++) {
        DENSITY_RESULT_TERMS(CALL_RESULT)
    }
    /* the closest pair of the whole domain (its ids: this part's pair) */
    double min_r2 = c->min_r2;
    sim->backend->reduce(sim, &min_r2, 1, REDUCE_MIN);
    sim->min_pair_distance = sqrt(min_r2);
    /* its ids (lower first) from the parts that hold it, the lowest on a tie */
    double ids[2] = {HUGE_VAL, HUGE_VAL};
    if (isfinite(c->min_r2) && c->min_r2 == min_r2) {
        ids[0] = (double)pa->id[c->min_i];
        ids[1] = (double)pa->id[c->min_j];
        if (ids[1] < ids[0])
            ids[0] = ids[1], ids[1] = (double)pa->id[c->min_i];
    }
    if (sim->opt.deterministic) {
        /* one pair's ids: the lowest lower id, then the lowest higher id
         * of the parts that hold it (not two parts' pairs mixed) */
        const double mine = ids[0];
        sim->backend->reduce(sim, ids, 1, REDUCE_MIN);
        if (ids[0] != mine)
            ids[1] = HUGE_VAL;
        sim->backend->reduce(sim, ids + 1, 1, REDUCE_MIN);
    } else {
        sim->backend->reduce(sim, ids, 2, REDUCE_MIN);
    }
    if (isfinite(ids[0])) {
        sim->min_pair_id[0] = (int64_t)ids[0];
        sim->min_pair_id[1] = (int64_t)ids[1];
    }
    c->summation = saved_sum;
    c->normalized = saved_norm;
    c->fused_continuity = saved_fused;
}

void passes_gradient(sph_sim *sim, pass_ctx *c)
{
    /* nothing to do when the fused terms rode in the density pass or no
     * gradient term is on (an inviscid summation-density run): a walk over
     * the near pairs that evaluates the kernel and sums nothing */
    if (c->fused_continuity || !(0 GRADIENT_TERMS(TERM_ON_ANY))) {
        sim->backend->halo_copy_end(sim); /* (option halo_overlap) */
        return;
    }
    double **f[PASS_MAX_FIELDS], *zero[PASS_MAX_FIELDS];
    int nf = pass_fields(c, PASS_GRADIENT, &c->o, f);
    for (int k = 0; k < nf; k++)
        zero[k] = *f[k];
    backend_zero(sim, zero, nf, sim->n_owned);
    run_pass(sim, c, PASS_GRADIENT);
}

#define CALL_FINISH(T) \
    if (T##_on(c)) T##_finish(c, pa, i, inv_r2, dim);

void passes_finish(sph_sim *sim, const pass_ctx *c)
{
    particle_arrays *pa = &sim->pa;
    const int dim = sim->dim;
    const size_t no = sim->n_owned;
    BACKEND_FOR(sim, no)
    for (size_t i = 0; i < no; i++) {
        double inv_r2 = 1.0 / (pa->rho[i] * pa->rho[i]);
        FINISH_TERMS(CALL_FINISH)
    }
}

#define PUSH_HALO(T) \
    if (T##_on(c)) T##_halo(c, pa, h, &n);

void passes_copy_partner_data(sph_sim *sim, const pass_ctx *c)
{
    particle_arrays *pa = &sim->pa;
    double *h[HALO_MAX_ARRAYS];
    int n = 0;
    HALO_TERMS(PUSH_HALO)
    /* one exchange for all; with option halo_overlap completed inside the
     * force pass */
    if (c->overlap)
        sim->backend->halo_copy_begin(sim, h, n);
    else
        sim->backend->halo_copy_set(sim, h, n);
}

void passes_force(sph_sim *sim, pass_ctx *c)
{
    double **f[PASS_MAX_FIELDS], *zero[PASS_MAX_FIELDS];
    int nf = pass_fields(c, PASS_FORCE, &c->o, f);
    for (int k = 0; k < nf; k++)
        zero[k] = *f[k];
    backend_zero(sim, zero, nf, sim->n_owned);
    run_pass(sim, c, PASS_FORCE);
}
