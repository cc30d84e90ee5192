/*
 * test_threads.c - OpenMP pair passes: a fixed thread count gives bit-for-bit
 * the same run every time; different thread counts agree to round-off (the
 * per-thread sums are reduced in a fixed order, but the order of additions
 * differs between counts).  Two simulations stepped in two threads at once
 * equal the same two run one after the other (one sim per thread is safe).
 */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"
#include "sph/sph.h"

/* 1600 particles: enough for 3 threads (libsph runs serially below 500
 * particles per thread) */
enum { NS = 40, N = NS * NS, STEPS = 60 };

static sph_sim *make(int threads)
{
    static double pos[2 * N], m[N], T[N];
    for (int i = 0; i < N; i++) {
        pos[2 * i] = 0.9 * (i % NS);
        pos[2 * i + 1] = 0.9 * (i / NS);
        m[i] = 1.0;
        T[i] = 0.25;
    }
    sph_sim *sim;
    CHECK_OK(sph_sim_create(2, &sim));
    CHECK_OK(sph_set_param(sim, "h", 1.0));
    CHECK_OK(sph_set_param(sim, "eta", 1.0));
    CHECK_OK(sph_set_param(sim, "zeta", 0.1));
    CHECK_OK(sph_set_param(sim, "kappa", 5.0));
    CHECK_OK(sph_set_param(sim, "dt", 0.01));
    CHECK_OK(sph_set_param(sim, "threads", threads));
    CHECK_OK(sph_add_particles(sim, N, pos, NULL, m, T));
    CHECK_OK(sph_init(sim));
    return sim;
}

static void run_positions(int threads, double *x)
{
    sph_sim *sim = make(threads);
    CHECK_OK(sph_step(sim, STEPS));
    CHECK_OK(sph_get_field(sim, "position", x, 2 * N));
    sph_sim_destroy(&sim);
}

static void *stepper(void *arg)
{
    sph_sim *sim = arg;
    int rc = sph_step(sim, STEPS);
    return rc == SPH_OK ? sim : NULL;
}

int main(void)
{
    static double x1[2 * N], x2a[2 * N], x2b[2 * N], x3[2 * N];
    run_positions(1, x1);
    run_positions(2, x2a);
    run_positions(2, x2b);
    run_positions(3, x3);
    CHECK(memcmp(x2a, x2b, sizeof x2a) == 0);
    double d12 = 0, d13 = 0;
    for (int k = 0; k < 2 * N; k++) {
        d12 = fmax(d12, fabs(x1[k] - x2a[k]));
        d13 = fmax(d13, fabs(x1[k] - x3[k]));
    }
    printf("max |x(1 thread) - x(2 threads)| = %.3e, 3 threads: %.3e\n", d12, d13);
    CHECK(d12 < 1e-9);
    CHECK(d13 < 1e-9);

    /* two simulations at once in two POSIX threads */
    sph_sim *a = make(1), *b = make(1);
    pthread_t ta, tb;
    CHECK(pthread_create(&ta, NULL, stepper, a) == 0);
    CHECK(pthread_create(&tb, NULL, stepper, b) == 0);
    void *ra, *rb;
    pthread_join(ta, &ra);
    pthread_join(tb, &rb);
    CHECK(ra == a && rb == b);
    static double xa[2 * N], xb[2 * N];
    CHECK_OK(sph_get_field(a, "position", xa, 2 * N));
    CHECK_OK(sph_get_field(b, "position", xb, 2 * N));
    CHECK(memcmp(xa, x1, sizeof xa) == 0);
    CHECK(memcmp(xb, x1, sizeof xb) == 0);
    sph_sim_destroy(&a);
    sph_sim_destroy(&b);
    return check_summary();
}
