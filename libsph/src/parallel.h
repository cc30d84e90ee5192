/*
 * parallel.h - OpenMP for the per-particle loops (integration, EOS, blow-up
 * checks, backups).  The pair passes have their own scheme (rates.c: fixed
 * cell partition, per-thread accumulation copies reduced in thread order).
 *
 * A loop marked PARALLEL_FOR writes only entries of its own iteration and
 * reads nothing another iteration writes, so splitting it among threads
 * changes no bit of any result: only the pair passes decide how results
 * depend on the thread count.  Reductions here are min/max (exact in any
 * order); sums stay serial.
 *
 * Below LOOP_MIN_PER_THREAD particles per thread a loop runs on fewer
 * threads (down to one): a team start costs a few microseconds, more than
 * streaming a few thousand doubles.
 */
#ifndef SPH_PARALLEL_H
#define SPH_PARALLEL_H

#include <stddef.h>
#include "sim.h"

#define LOOP_MIN_PER_THREAD 4096

/* Threads for a streaming loop over n items: sim's thread count, fewer
 * when n is small. */
static inline int loop_threads(const sph_sim *sim, size_t n)
{
    size_t most = n / LOOP_MIN_PER_THREAD;
    int nt = sim_thread_count(sim);
    if (most < 1)
        return 1;
    return most < (size_t)nt ? (int)most : nt;
}

#ifdef _OPENMP
#define SPH_PRAGMA(text) _Pragma(#text)
/* Prefix a for loop over particles 0..n-1 of sim (clauses may follow). */
#define PARALLEL_FOR(sim, n) \
    SPH_PRAGMA(omp parallel for schedule(static) num_threads(loop_threads(sim, n)))
#define PARALLEL_FOR_REDUCE(sim, n, clauses) \
    SPH_PRAGMA(omp parallel for schedule(static) num_threads(loop_threads(sim, n)) clauses)
#else
#define PARALLEL_FOR(sim, n)
#define PARALLEL_FOR_REDUCE(sim, n, clauses)
#endif

/* arrays[k][0 .. n-1] = 0 for k < count, split among threads by index. */
void parallel_zero(const sph_sim *sim, double *const *arrays, int count, size_t n);
/* dst[k][0 .. n-1] = src[k][0 .. n-1] for k < count, likewise. */
void parallel_copy(const sph_sim *sim, double *const *dst, double *const *src, int count,
                   size_t n);

#endif
