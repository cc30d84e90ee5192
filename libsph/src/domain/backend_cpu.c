/*
 * backend_cpu.c - the backend of one process with OpenMP threads: bulk
 * zeroing and copying split by particle index (each thread a contiguous
 * block of every array, so each writes the cache lines it will read in the
 * next loop over the same block), reductions over a domain of one part
 * (nothing to combine), the periodic images of halos.c as halos.
 */
#include <string.h>
#include "domain/backend.h"
#include "domain/halos.h"
#ifdef _OPENMP
#include <omp.h>
#endif

#define LOOP_MIN_PER_THREAD 4096

static int cpu_thread_count(const sph_sim *sim)
{
#ifdef _OPENMP
    int t = (int)sim->par.threads;
    return t > 0 ? t : omp_get_max_threads();
#else
    (void)sim;
    return 1;
#endif
}

static int cpu_loop_threads(const sph_sim *sim, size_t n)
{
    size_t most = n / LOOP_MIN_PER_THREAD;
    int nt = cpu_thread_count(sim);
    if (most < 1)
        return 1;
    return most < (size_t)nt ? (int)most : nt;
}

static void cpu_run_threads(const sph_sim *sim, int nt, thread_fn fn, void *ctx)
{
    (void)sim;
    if (nt <= 1) {
        fn(ctx, 0, 1);
        return;
    }
#ifdef _OPENMP
#pragma omp parallel num_threads(nt)
    fn(ctx, omp_get_thread_num(), nt);
#else
    for (int t = 0; t < nt; t++)
        fn(ctx, t, nt);
#endif
}

static void cpu_fill(const sph_sim *sim, double *const *dst, double *const *src, int count,
                     size_t n)
{
    const int nt = cpu_loop_threads(sim, n);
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

/* One part: this simulation's values are the domain's. */
static void cpu_reduce(const sph_sim *sim, double *v, int count, reduce_op op)
{
    (void)sim, (void)v, (void)count, (void)op;
}

/* One process: every halo is a periodic image, copied at once. */
static void cpu_copy_end(sph_sim *sim) { (void)sim; }

static size_t cpu_halo_local(const sph_sim *sim) { return sim->n_total; }

static int cpu_balance(sph_sim *sim)
{
    (void)sim;
    return SPH_OK;
}

static int cpu_agree(sph_sim *sim, int rc)
{
    (void)sim;
    return rc;
}

static void cpu_destroy(sph_sim *sim) { (void)sim; }

static int cpu_parts(const sph_sim *sim)
{
    (void)sim;
    return 1;
}

static const backend_ops cpu_ops = {
    .name = "cpu",
    .thread_count = cpu_thread_count,
    .loop_threads = cpu_loop_threads,
    .run_threads = cpu_run_threads,
    .fill = cpu_fill,
    .reduce = cpu_reduce,
    .halo_build = halos_build,
    .halo_refresh = halos_refresh,
    .halo_copy = halos_copy,
    .halo_copy_set = halos_copy_set,
    .halo_copy_begin = halos_copy_set,
    .halo_copy_end = cpu_copy_end,
    .halo_progress = cpu_copy_end,
    .halo_local = cpu_halo_local,
    .balance = cpu_balance,
    .agree = cpu_agree,
    .destroy = cpu_destroy,
    .parts = cpu_parts,
};

const backend_ops *backend_cpu(void) { return &cpu_ops; }
