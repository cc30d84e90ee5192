/*
 * test_threads_mixed.c - the thread-safety contract of sph.h (issue 7):
 * four simulations with different set-ups (dimension, kernel, EOS, OpenMP
 * threads inside) go through their whole life cycle at once in four POSIX
 * threads - create, configure, add, init, step, write a snapshot, read it
 * back, step the copy, write the XDMF index, look tables up, compute a
 * binodal - and every result is bit for bit the one of the same life cycle
 * run alone, one after the other.  Repeated a few times to give races a
 * chance.
 */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "check.h"
#include "sph/sph.h"

enum { NJOBS = 4, ROUNDS = 3, STEPS = 20, MAXN = 600 };

typedef struct job {
    int id, dim, ns, threads;
    const char *kernel, *eos;
    double x[MAXN * 3];   /* positions after the run, read-back copy */
    double rho_l, rho_v;  /* binodal at T = 0.3 */
    size_t n;
    int rc;
    char err[512];
} job;

static char folder[256];

static int life_cycle(job *j)
{
    sph_sim *sim = NULL, *back = NULL;
    int rc = sph_sim_create(j->dim, &sim);
    if (!rc) rc = sph_set_kernel(sim, j->kernel);
    if (!rc) rc = sph_set_eos(sim, j->eos);
    if (!rc) rc = sph_set_param(sim, "h", 1.0);
    if (!rc) rc = sph_set_param(sim, "eta", 1.0);
    if (!rc) rc = sph_set_param(sim, "kappa", 1.0);
    if (!rc) rc = sph_set_param(sim, "dt", 0.01);
    if (!rc) rc = sph_set_param(sim, "threads", j->threads);
    size_t n = 1;
    for (int d = 0; d < j->dim; d++)
        n *= (size_t)j->ns;
    j->n = n;
    double pos[MAXN * 3], m[MAXN], T[MAXN];
    for (size_t i = 0; i < n; i++) {
        size_t r = i;
        for (int d = 0; d < j->dim; d++) {
            pos[i * (size_t)j->dim + (size_t)d] = 1.05 * (double)(r % (size_t)j->ns);
            r /= (size_t)j->ns;
        }
        m[i] = 1.0;
        T[i] = 0.25 + 0.001 * (double)(i % 7);
    }
    if (!rc) rc = sph_add_particles(sim, n, pos, NULL, m, T);
    if (!rc) rc = sph_init(sim);
    if (!rc) rc = sph_step(sim, STEPS);
    char path[400], xdmf[400];
    snprintf(path, sizeof path, "%s/job%d.h5", folder, j->id);
    snprintf(xdmf, sizeof xdmf, "%s/job%d.xdmf", folder, j->id);
    if (!rc) rc = sph_write_snapshot(sim, path);
    if (!rc) {
        rc = sph_read_snapshot(path, &back);
        if (rc)
            snprintf(j->err, sizeof j->err, "read: %s", back ? sph_last_error(back) : "?");
    }
    if (!rc) rc = sph_step(back, STEPS);
    if (!rc) rc = sph_get_field(back, "position", j->x, n * (size_t)j->dim);
    const char *paths[1] = {path};
    char err[256];
    if (!rc) rc = sph_write_xdmf(xdmf, 1, paths, err, sizeof err);
    if (!rc && (!sph_kernel_find(j->kernel) || !sph_eos_find(j->eos)))
        rc = SPH_ERR_TABLE;
    if (!rc) rc = sph_vdw_binodal(2.0, 0.5, 1.0, 0.3, &j->rho_l, &j->rho_v);
    if (rc && !j->err[0])
        snprintf(j->err, sizeof j->err, "%s", sph_last_error(back ? back : sim));
    sph_sim_destroy(&back);
    sph_sim_destroy(&sim);
    return rc;
}

static void *thread_main(void *arg)
{
    job *j = arg;
    j->rc = life_cycle(j);
    return NULL;
}

static void setup(job *jobs)
{
    const job proto[NJOBS] = {
        {0, 2, 20, 2, "hyperbolic", "vdw", {0}, 0, 0, 0, 0, ""},
        {1, 3, 6, 1, "cubic_spline", "vdw", {0}, 0, 0, 0, 0, ""},
        {2, 1, 40, 1, "wendland_c2", "ideal_gas", {0}, 0, 0, 0, 0, ""},
        {3, 2, 12, 2, "quintic_spline", "vdw", {0}, 0, 0, 0, 0, ""},
    };
    memcpy(jobs, proto, sizeof proto);
}

int main(void)
{
    snprintf(folder, sizeof folder, "%s/sph_threads_XXXXXX",
             getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    if (!mkdtemp(folder)) {
        perror("mkdtemp");
        return 1;
    }
    static job serial[NJOBS], parallel[NJOBS];
    setup(serial);
    for (int k = 0; k < NJOBS; k++) {
        serial[k].rc = life_cycle(&serial[k]);
        CHECK_MSG(serial[k].rc == SPH_OK, "job %d alone: %s", k, serial[k].err);
    }
    for (int round = 0; round < ROUNDS; round++) {
        setup(parallel);
        pthread_t t[NJOBS];
        for (int k = 0; k < NJOBS; k++)
            CHECK(pthread_create(&t[k], NULL, thread_main, &parallel[k]) == 0);
        for (int k = 0; k < NJOBS; k++)
            pthread_join(t[k], NULL);
        for (int k = 0; k < NJOBS; k++) {
            CHECK_MSG(parallel[k].rc == SPH_OK, "job %d in a thread: %s", k, parallel[k].err);
            size_t len = parallel[k].n * (size_t)parallel[k].dim * sizeof(double);
            CHECK_MSG(memcmp(parallel[k].x, serial[k].x, len) == 0,
                      "round %d job %d: positions differ from the serial run", round, k);
            CHECK(parallel[k].rho_l == serial[k].rho_l && parallel[k].rho_v == serial[k].rho_v);
        }
    }
    printf("%d jobs x %d rounds in parallel: bit-identical to the serial runs\n", NJOBS, ROUNDS);
    char cmd[320];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", folder);
    if (system(cmd) != 0)
        fprintf(stderr, "could not remove %s\n", folder);
    return check_summary();
}
