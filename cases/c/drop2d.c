/*
 * drop2d.c - the 2D drop formation (docs/cases.md: drop2d) through sph.h alone,
 * as a C user would write it.
 *
 *   cc drop2d.c $(pkg-config --cflags --libs libsph) -o drop2d
 *   ./drop2d [steps] [snapshot.h5]
 *
 * A 20 x 20 square lattice (dx = 1, m = 1) of van der Waals fluid at
 * T = 0.2 pulls itself into a round drop; hyperbolic kernel h = 1, H = 2;
 * eta = 1, zeta = 0.1, kappa = 5; scaling thermostat to 0.2 with tau = 5;
 * dt = 0.01.  15000 steps (t = 150) form the drop; the default 500 steps
 * are a quick look.
 */
#include <stdio.h>
#include <stdlib.h>
#include <sph/sph.h>

#define NSIDE 20

static int fail(sph_sim *sim, int rc, const char *what)
{
    fprintf(stderr, "%s failed: %s (%s)\n", what, sph_strerror(rc), sph_last_error(sim));
    sph_sim_destroy(&sim);
    return 1;
}

int main(int argc, char **argv)
{
    long steps = argc > 1 ? atol(argv[1]) : 500;
    const char *snapshot = argc > 2 ? argv[2] : NULL;
    enum { N = NSIDE * NSIDE };
    static double pos[2 * N], mass[N], temperature[N];
    for (int i = 0; i < NSIDE; i++)
        for (int j = 0; j < NSIDE; j++) {
            int k = i * NSIDE + j;
            pos[2 * k] = i;
            pos[2 * k + 1] = j;
            mass[k] = 1.0;
            temperature[k] = 0.2;
        }

    sph_sim *sim = NULL;
    int rc = sph_sim_create(2, &sim);
    if (rc)
        return fail(sim, rc, "sph_sim_create");
    struct { const char *key; double value; } params[] = {
        {"h", 1.0}, {"H", 2.0}, {"eta", 1.0}, {"zeta", 0.1}, {"kappa", 5.0},
        {"dt", 0.01}, {"thermostat_T", 0.2}, {"thermostat_tau", 5.0},
    };
    for (size_t p = 0; p < sizeof params / sizeof params[0]; p++)
        if ((rc = sph_set_param(sim, params[p].key, params[p].value)))
            return fail(sim, rc, "sph_set_param");
    if ((rc = sph_set_kernel(sim, "hyperbolic")) || (rc = sph_set_eos(sim, "vdw")) ||
        (rc = sph_set_option(sim, "thermostat", "scaling")))
        return fail(sim, rc, "configuration");
    if ((rc = sph_add_particles(sim, N, pos, NULL, mass, temperature)))
        return fail(sim, rc, "sph_add_particles");
    if ((rc = sph_init(sim)))
        return fail(sim, rc, "sph_init");

    printf("libsph %s: drop2d, %zu particles, %ld steps\n", sph_version_string(),
           sph_count(sim), steps);
    for (long done = 0; done < steps;) {
        long chunk = steps - done < 100 ? steps - done : 100;
        if ((rc = sph_step(sim, chunk)))
            return fail(sim, rc, "sph_step");
        done += chunk;
        sph_diag d = {.size = sizeof d};
        if ((rc = sph_diagnostics(sim, &d)))
            return fail(sim, rc, "sph_diagnostics");
        printf("t = %7.2f  E = %.6f  T = %.4f  min pair = %.3f\n", d.time, d.total,
               d.mean_temperature, d.min_pair_distance);
    }
    if (snapshot && (rc = sph_write_snapshot(sim, snapshot)))
        return fail(sim, rc, "sph_write_snapshot");
    sph_sim_destroy(&sim);
    return 0;
}
