/*
 * parallel.c - bulk zeroing and copying of per-particle arrays, split by
 * particle index among threads (each thread a contiguous block of every
 * array, so each writes the cache lines it will read in the next loop over
 * the same block).
 */
#include <string.h>
#include "parallel.h"

void parallel_zero(const sph_sim *sim, double *const *arrays, int count, size_t n)
{
    const int nt = loop_threads(sim, n);
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(nt)
#endif
    for (int t = 0; t < nt; t++) {
        size_t i0 = n * (size_t)t / (size_t)nt, i1 = n * (size_t)(t + 1) / (size_t)nt;
        for (int k = 0; k < count; k++)
            memset(arrays[k] + i0, 0, (i1 - i0) * sizeof(double));
    }
}

void parallel_copy(const sph_sim *sim, double *const *dst, double *const *src, int count,
                   size_t n)
{
    const int nt = loop_threads(sim, n);
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(nt)
#endif
    for (int t = 0; t < nt; t++) {
        size_t i0 = n * (size_t)t / (size_t)nt, i1 = n * (size_t)(t + 1) / (size_t)nt;
        for (int k = 0; k < count; k++)
            memcpy(dst[k] + i0, src[k] + i0, (i1 - i0) * sizeof(double));
    }
}
