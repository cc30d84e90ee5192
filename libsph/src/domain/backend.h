/*
 * backend.h - the backend seam (docs/architecture.md, "The backend seam";
 * after libCEED's backends): how loops over owned particles, reductions
 * over the domain, halo exchange and the threads of the pair passes run.
 * A simulation reaches them through sim->backend, one table of functions;
 * backend_cpu() is today's implementation (one process, OpenMP threads).
 * An MPI backend replaces reduce (a communicator's allreduce) and the halo
 * functions (other ranks' particles appended as halos); a GPU backend adds
 * device-resident arrays behind fill and the passes.
 *
 * Reductions: every global quantity - the adaptive step's maxima and
 * minimum, the energy and momentum sums of sph_diagnostics, the
 * thermostat's mean temperature, the blow-up flags, the closest pair - is
 * first reduced over this simulation's own particles (the loops that
 * compute them) and then passed to reduce, which combines the parts of the
 * domain; with one part (the CPU backend) it leaves the values as they are,
 * so no bit of any result depends on it.
 *
 * Loops over owned particles use BACKEND_FOR: a loop so marked writes only
 * entries of its own iteration and reads nothing another iteration writes,
 * so splitting it among threads changes no bit of any result (only the
 * pair passes decide how results depend on the thread count).  Its
 * reductions are min/max/or (exact in any order); sums stay serial.
 */
#ifndef SPH_BACKEND_H
#define SPH_BACKEND_H

#include <stddef.h>
#include "core/sim.h"

typedef enum reduce_op { REDUCE_SUM, REDUCE_MIN, REDUCE_MAX } reduce_op;

/* One share of a job on nt threads: called for t = 0 .. nt - 1, at once. */
typedef void (*thread_fn)(void *ctx, int t, int nt);

struct backend_ops {
    const char *name;
    /* The threads of the pair passes (1 without OpenMP). */
    int (*thread_count)(const sph_sim *sim);
    /* Threads for a streaming loop over n items: thread_count, fewer when
     * n is small (a team start costs more than streaming a few thousand
     * doubles). */
    int (*loop_threads)(const sph_sim *sim, size_t n);
    /* fn(ctx, t, nt) on nt threads; returns when all are done. */
    void (*run_threads)(const sph_sim *sim, int nt, thread_fn fn, void *ctx);
    /* dst[k][0 .. n-1] = src[k][0 .. n-1] for k < count, or 0 when src is
     * NULL, over owned particles. */
    void (*fill)(const sph_sim *sim, double *const *dst, double *const *src, int count,
                 size_t n);
    /* v[0 .. count-1] (each this part's value) become op over every part of
     * the domain. */
    void (*reduce)(const sph_sim *sim, double *v, int count, reduce_op op);
    /* Wrap owned particles into the box and append the halos they need
     * (periodic images; other ranks' particles with MPI). */
    int (*halo_build)(sph_sim *sim);
    /* Refresh the halos of the last halo_build from their owners: x, v, m,
     * rho, e, id (between Verlet list builds, when the halos stay the same
     * particles). */
    void (*halo_refresh)(sph_sim *sim);
    /* Copy one per-particle array from owners into their halos. */
    void (*halo_copy)(sph_sim *sim, double *arr);
    /* The same for count arrays at once: with MPI one exchange (one status
     * check, one message per pair of processes) instead of count, each of
     * whose latency and wait for the slowest process a step pays. */
    void (*halo_copy_set)(sph_sim *sim, double *const *arr, int count);
    /* halo_copy_set in two halves, for pair work to run in between (option
     * halo_overlap, docs/scaling.md): begin fills the halos below
     * halo_local (periodic images: from this part's own particles) and
     * starts the transfer of the rest; end waits for it and fills them.
     * Between the two the caller reads arr only below halo_local and
     * writes none of them; at most one exchange is begun at a time, and
     * end without a begun exchange does nothing.  progress lets a begun
     * transfer advance (called from the pass engine's first thread between
     * blocks of pairs; nothing where begin did the whole copy). */
    void (*halo_copy_begin)(sph_sim *sim, double *const *arr, int count);
    void (*halo_copy_end)(sph_sim *sim);
    void (*halo_progress)(sph_sim *sim);
    /* Halos [n_owned, halo_local) are filled by begin itself, those from
     * halo_local to n_total by end (n_total: every halo is local). */
    size_t (*halo_local)(const sph_sim *sim);
    /* Partition the owned particles over the parts of the domain and move
     * each to its part (sph_init, and each locality re-sort: no step is
     * under way, so every per-particle array travels). */
    int (*balance)(sph_sim *sim);
    /* Every part's status of one collective call: the same code and
     * message on all parts (the first part that says why it failed), rc
     * itself with one part.  Called by every part at the same points. */
    int (*agree)(sph_sim *sim, int rc);
    /* Free backend_data (sph_sim_destroy). */
    void (*destroy)(sph_sim *sim);
    /* The processes the domain is split over (1: this one alone). */
    int (*parts)(const sph_sim *sim);
};

/* Today's backend: one process, OpenMP threads. */
const backend_ops *backend_cpu(void);
/* The MPI backend (domain/backend_mpi.c, only in a -Dmpi build) is made by
 * backend_mpi_attach (domain/backend_mpi.h). */

static inline void backend_zero(const sph_sim *sim, double *const *arrays, int count, size_t n)
{
    sim->backend->fill(sim, arrays, NULL, count, n);
}

static inline void backend_copy(const sph_sim *sim, double *const *dst, double *const *src,
                                int count, size_t n)
{
    sim->backend->fill(sim, dst, src, count, n);
}

/* A blow-up flag of this part, true when any part of the domain has one. */
static inline int backend_any(const sph_sim *sim, int flag)
{
    double v = flag ? 1.0 : 0.0;
    sim->backend->reduce(sim, &v, 1, REDUCE_MAX);
    return v != 0.0;
}

#ifdef _OPENMP
#define SPH_PRAGMA(text) _Pragma(#text)
/* Prefix a for loop over particles 0..n-1 of sim (clauses may follow). */
#define BACKEND_FOR(sim, n) \
    SPH_PRAGMA(omp parallel for schedule(static) num_threads((sim)->backend->loop_threads(sim, n)))
#define BACKEND_FOR_REDUCE(sim, n, clauses)                                          \
    SPH_PRAGMA(omp parallel for schedule(static)                                     \
                   num_threads((sim)->backend->loop_threads(sim, n)) clauses)
#else
#define BACKEND_FOR(sim, n)
#define BACKEND_FOR_REDUCE(sim, n, clauses)
#endif

#endif
