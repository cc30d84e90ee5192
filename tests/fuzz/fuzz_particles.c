/*
 * fuzz_particles.c - libFuzzer target: particle input, then init and a few
 * steps.
 *
 * The input picks the dimension, the smoothing lengths, a fixed or adaptive
 * step, an optional periodic box, and the particles: positions, velocities,
 * masses and temperatures as raw doubles (NaN, inf, denormals, 1e308) or
 * small lattice-like values, possibly repeated (coincident particles), and
 * a count that is the input's own, a few thousand copies of a pattern, or
 * one above the 2^40 limit (which must be refused before any array is
 * read).  Then sph_init and up to 3 steps.  Every call must return a status
 * and the simulation must stay consistent: after a failed sph_add_particles
 * the count is unchanged, after a failed step the last good step is kept.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "fuzz_input.h"
#include "sph/sph.h"

#define MAX_PATTERN 64
#define MAX_COPIES 64

static double coordinate(fuzz_input *in)
{
    unsigned sel = fi_u8(in);
    if ((sel & 15u) == 0)
        return fi_raw_double(in);
    if ((sel & 15u) == 1)
        return fi_double(in);
    return (double)(int8_t)fi_u8(in) * 0.25 * (double)((sel >> 4) + 1);
}

static double positive(fuzz_input *in, double typical)
{
    unsigned sel = fi_u8(in);
    if ((sel & 15u) == 0)
        return fi_double(in);
    return typical * (0.5 + (double)(sel >> 4) / 8.0);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_input in = {data, size, 0};
    unsigned head = fi_u8(&in);
    int dim = (int)(head % 3u) + 1;
    unsigned mode = fi_u8(&in);
    sph_sim *sim = NULL;
    if (sph_sim_create(dim, &sim) != SPH_OK) {
        sph_sim_destroy(&sim);
        return 0;
    }
    double h = 0.5 + (double)(fi_u8(&in) % 8u) * 0.25;
    sph_set_param(sim, "h", h);
    if (mode & 1u)
        sph_set_param(sim, "H", h * (1.0 + (double)(fi_u8(&in) % 4u) * 0.5));
    if (mode & 2u)
        sph_set_param(sim, "dt", (double)(fi_u8(&in) % 64u + 1u) * 0.005);
    if (mode & 4u) {
        sph_set_param(sim, "eta", 1.0);
        sph_set_param(sim, "kappa", 1.0);
    }
    if (mode & 8u) { /* periodic along x */
        sph_set_option(sim, "periodic", "x");
        sph_set_param(sim, "box_min_x", -(double)(fi_u8(&in) % 16u));
        sph_set_param(sim, "box_max_x", (double)(fi_u8(&in) % 16u));
    }
    if (mode & 16u)
        sph_set_option(sim, "density", (mode & 32u) ? "summation" : "normalized");
    if (mode & 64u)
        sph_set_option(sim, "integrator", "midpoint");

    /* a pattern of up to MAX_PATTERN particles */
    size_t np = fi_u8(&in) % (MAX_PATTERN + 1u);
    size_t copies = (mode & 128u) ? fi_u8(&in) % (MAX_COPIES + 1u) : 1u;
    int velocities = (int)(fi_u8(&in) & 1u);
    const size_t d = (size_t)dim;
    double ppos[MAX_PATTERN * 3], pvel[MAX_PATTERN * 3], pm[MAX_PATTERN], pT[MAX_PATTERN];
    for (size_t i = 0; i < np; i++) {
        for (size_t c = 0; c < d; c++) {
            ppos[i * d + c] = coordinate(&in);
            pvel[i * d + c] = velocities ? coordinate(&in) * 0.1 : 0.0;
        }
        pm[i] = positive(&in, 1.0);
        pT[i] = positive(&in, 0.2);
    }
    size_t n = np * (copies ? copies : 1);
    double *pos = malloc((n ? n : 1) * d * sizeof *pos);
    double *vel = malloc((n ? n : 1) * d * sizeof *vel);
    double *m = malloc((n ? n : 1) * sizeof *m);
    double *T = malloc((n ? n : 1) * sizeof *T);
    if (!pos || !vel || !m || !T)
        goto out;
    /* copies shifted along x by a fuzzed spacing; 0 makes them coincide */
    double shift = (double)(fi_u8(&in) % 8u) * 2.0;
    for (size_t k = 0; k < n; k++) {
        size_t i = k % (np ? np : 1), copy = k / (np ? np : 1);
        for (size_t c = 0; c < d; c++) {
            pos[k * d + c] = ppos[i * d + c] + (c == 0 ? shift * (double)copy : 0.0);
            vel[k * d + c] = pvel[i * d + c];
        }
        m[k] = pm[i];
        T[k] = pT[i];
    }
    unsigned how = fi_u8(&in);
    int rc;
    if ((how & 7u) == 7u) {
        /* a count beyond the limit: refused before the arrays are read */
        rc = sph_add_particles(sim, ((size_t)1 << 40) + 1 + (how >> 3), pos, vel, m, T);
        if (rc == SPH_OK || sph_count(sim) != 0)
            abort();
    } else if ((how & 7u) == 6u && n > 1) {
        /* two calls: the second may coincide with the first */
        size_t half = n / 2;
        if (sph_add_particles(sim, half, pos, velocities ? vel : NULL, m, T) != SPH_OK &&
            sph_count(sim) != 0)
            abort();
        size_t before = sph_count(sim);
        if (sph_add_particles(sim, n - half, pos + half * d, velocities ? vel + half * d : NULL,
                              m + half, T + half) != SPH_OK &&
            sph_count(sim) != before)
            abort();
    } else {
        rc = sph_add_particles(sim, n, pos, velocities ? vel : NULL, m, T);
        if (rc != SPH_OK && sph_count(sim) != 0)
            abort(); /* nothing added by a failed call */
    }
    if (sph_init(sim) == SPH_OK) {
        long steps = (long)(fi_u8(&in) % 4u);
        for (long s = 0; s < steps; s++) {
            long before = sph_step_count(sim);
            double t = sph_time(sim);
            if (sph_step(sim, 1) != SPH_OK) {
                if (sph_step_count(sim) != before || sph_time(sim) != t)
                    abort(); /* the last good step is kept */
                break;
            }
        }
        size_t cnt = sph_count(sim);
        double *rho = malloc((cnt ? cnt : 1) * sizeof *rho);
        if (rho && sph_get_field(sim, "density", rho, cnt) != SPH_OK)
            abort();
        free(rho);
        sph_diag diag;
        diag.size = sizeof diag;
        sph_diagnostics(sim, &diag);
    }
    if (strlen(sph_last_error(sim)) >= 4096)
        abort();
out:
    free(pos);
    free(vel);
    free(m);
    free(T);
    sph_sim_destroy(&sim);
    return 0;
}
