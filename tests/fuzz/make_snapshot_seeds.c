/*
 * make_snapshot_seeds.c - writes the seed snapshots of the snapshot fuzz
 * target into a folder (tools/fuzz.sh --seeds): small, valid snapshots that
 * between them use every dimension, both integrators, the density options,
 * a periodic box, a thermostat, another kernel and another EOS.
 *
 *     make_snapshot_seeds DIR
 */
#include <stdio.h>
#include <stdlib.h>
#include "sph/sph.h"

static int seed(const char *dir, const char *name, int dim, int ns, const char *kernel,
                const char *eos, const char *const *opts, int nopts, int steps)
{
    sph_sim *sim = NULL;
    int rc = sph_sim_create(dim, &sim);
    if (rc == SPH_OK && kernel)
        rc = sph_set_kernel(sim, kernel);
    if (rc == SPH_OK && eos)
        rc = sph_set_eos(sim, eos);
    if (rc == SPH_OK)
        rc = sph_set_param(sim, "h", 1.0);
    for (int k = 0; rc == SPH_OK && k < nopts; k += 2) {
        char *end;
        double v = strtod(opts[k + 1], &end);
        rc = *end ? sph_set_option(sim, opts[k], opts[k + 1])
                  : sph_set_param(sim, opts[k], v);
    }
    double pos[27 * 3], m[27], T[27];
    size_t n = 0;
    for (int i = 0; i < (dim > 2 ? ns : 1); i++)
        for (int j = 0; j < (dim > 1 ? ns : 1); j++)
            for (int k = 0; k < ns; k++) {
                double c[3] = {k, j, i};
                for (int d = 0; d < dim; d++)
                    pos[n * (size_t)dim + (size_t)d] = c[d] * 1.1;
                m[n] = 1.0;
                T[n] = 0.2 + 0.01 * (double)n;
                n++;
            }
    if (rc == SPH_OK)
        rc = sph_add_particles(sim, n, pos, NULL, m, T);
    if (rc == SPH_OK)
        rc = sph_init(sim);
    if (rc == SPH_OK)
        rc = sph_step(sim, steps);
    char path[1024];
    snprintf(path, sizeof path, "%s/%s.h5", dir, name);
    if (rc == SPH_OK)
        rc = sph_write_snapshot(sim, path);
    if (rc != SPH_OK)
        fprintf(stderr, "%s: %s\n", name, sph_last_error(sim));
    sph_sim_destroy(&sim);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: make_snapshot_seeds DIR\n");
        return 2;
    }
    const char *d = argv[1];
    const char *thermo[] = {"thermostat", "scaling", "thermostat_T", "0.2", "eta", "1",
                            "kappa", "5", "dt", "0.01"};
    const char *periodic[] = {"periodic", "x", "box_min_x", "-0.55", "box_max_x", "5.5",
                              "density", "summation", "integrator", "midpoint"};
    const char *norm[] = {"density", "normalized", "heat_flux", "two_step", "zeta", "0.1",
                          "artificial_stress", "0.2", "av_alpha", "0.5"};
    int rc = 0;
    rc |= seed(d, "dim1", 1, 5, NULL, NULL, periodic, 10, 2);
    rc |= seed(d, "dim2_thermostat", 2, 3, NULL, NULL, thermo, 10, 3);
    rc |= seed(d, "dim2_normalized", 2, 3, "cubic_spline", NULL, norm, 10, 1);
    rc |= seed(d, "dim3", 3, 2, "wendland_c2", "ideal_gas", NULL, 0, 1);
    rc |= seed(d, "dim2_fresh", 2, 2, NULL, NULL, NULL, 0, 0);
    return rc ? 1 : 0;
}
