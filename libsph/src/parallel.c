/*
 * parallel.c - bulk zeroing and copying of per-particle arrays, split by
 * particle index among threads (each thread a contiguous block of every
 * array, so each writes the cache lines it will read in the next loop over
 * the same block).
 */
#include <string.h>
#include "parallel.h"
#ifdef _OPENMP
#include <omp.h>
#endif

int sim_thread_count(const sph_sim *sim)
{
#ifdef _OPENMP
    int t = (int)sim->par.threads;
    return t > 0 ? t : omp_get_max_threads();
#else
    (void)sim;
    return 1;
#endif
}

/* dst[k][0 .. n-1] = src[k][0 .. n-1], or 0 when src is NULL. */
static void fill_blocks(const sph_sim *sim, double *const *dst, double *const *src, int count,
                        size_t n)
{
    const int nt = loop_threads(sim, n);
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(nt)
#endif
    for (int t = 0; t < nt; t++) {
        size_t i0 = n * (size_t)t / (size_t)nt, i1 = n * (size_t)(t + 1) / (size_t)nt;
        for (int k = 0; k < count; k++) {
            if (src)
                memcpy(dst[k] + i0, src[k] + i0, (i1 - i0) * sizeof(double));
            else
                memset(dst[k] + i0, 0, (i1 - i0) * sizeof(double));
        }
    }
}

void parallel_zero(const sph_sim *sim, double *const *arrays, int count, size_t n)
{
    fill_blocks(sim, arrays, NULL, count, n);
}

void parallel_copy(const sph_sim *sim, double *const *dst, double *const *src, int count,
                   size_t n)
{
    fill_blocks(sim, dst, src, count, n);
}
