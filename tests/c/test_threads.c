/*
 * test_threads.c - OpenMP pair passes: a fixed thread count gives bit-for-bit
 * the same run every time; different thread counts agree to round-off (the
 * per-thread sums are reduced in a fixed order, but the order of additions
 * differs between counts).  Two simulations stepped in two threads at once
 * equal the same two run one after the other (one sim per thread is safe).
 * A 10^4-particle block with the thermostat and the adaptive step also
 * splits the per-particle loops (integration, EOS, checks, backups: above
 * 4096 particles per thread), which must not change that.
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

/* The big block: 100 x 100, thermostat, adaptive dt, the midpoint or the
 * leapfrog integrator; positions and temperatures after `steps` steps. */
enum { BS = 100, BN = BS * BS };

static void run_big(int threads, const char *integrator, double *x, double *T)
{
    static double pos[2 * BN], m[BN], T0[BN];
    for (int i = 0; i < BN; i++) {
        pos[2 * i] = 0.9 * (i % BS);
        pos[2 * i + 1] = 0.9 * (i / BS);
        m[i] = 1.0;
        T0[i] = 0.25 + 0.01 * (i % 7);
    }
    sph_sim *sim;
    CHECK_OK(sph_sim_create(2, &sim));
    CHECK_OK(sph_set_param(sim, "h", 1.0));
    CHECK_OK(sph_set_param(sim, "eta", 1.0));
    CHECK_OK(sph_set_param(sim, "kappa", 5.0));
    CHECK_OK(sph_set_param(sim, "dt", 0.0));
    CHECK_OK(sph_set_option(sim, "thermostat", "scaling"));
    CHECK_OK(sph_set_param(sim, "thermostat_T", 0.3));
    CHECK_OK(sph_set_param(sim, "thermostat_tau", 0.05));
    CHECK_OK(sph_set_option(sim, "integrator", integrator));
    CHECK_OK(sph_set_param(sim, "threads", threads));
    CHECK_OK(sph_add_particles(sim, BN, pos, NULL, m, T0));
    CHECK_OK(sph_init(sim));
    CHECK_OK(sph_step(sim, 8));
    CHECK_OK(sph_get_field(sim, "position", x, 2 * BN));
    CHECK_OK(sph_get_field(sim, "temperature", T, BN));
    sph_sim_destroy(&sim);
}

static void check_big(const char *integrator)
{
    static double x1[2 * BN], x2[2 * BN], x2b[2 * BN], T1[BN], T2[BN], T2b[BN];
    run_big(1, integrator, x1, T1);
    run_big(2, integrator, x2, T2);
    run_big(2, integrator, x2b, T2b);
    CHECK(memcmp(x2, x2b, sizeof x2) == 0);
    CHECK(memcmp(T2, T2b, sizeof T2) == 0);
    double dx = 0, dT = 0;
    for (int k = 0; k < 2 * BN; k++)
        dx = fmax(dx, fabs(x1[k] - x2[k]));
    for (int k = 0; k < BN; k++)
        dT = fmax(dT, fabs(T1[k] - T2[k]));
    printf("%s, %d particles: max |x(1) - x(2 threads)| = %.3e, |T(1) - T(2)| = %.3e\n",
           integrator, BN, dx, dT);
    CHECK(dx < 1e-9);
    CHECK(dT < 1e-9);
}

int main(void)
{
    check_big("leapfrog");
    check_big("midpoint");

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
