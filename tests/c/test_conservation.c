/*
 * test_conservation.c - an isolated vdW block (no thermostat, no body force)
 * conserves total momentum to round-off (both pair sums are antisymmetric)
 * and total energy up to time-integration error, for both integrators, in
 * 1, 2 and 3D and with periodic boundaries.  Angular momentum is reported:
 * SPH's viscous stress is not exactly torque-free, so it is not asserted.
 */
#include <math.h>
#include <stdlib.h>
#include "check.h"
#include "sph/sph.h"

typedef struct block_case {
    int dim;
    int nside;
    const char *integrator;
    const char *periodic;
    const char *heat_flux;
    double av_alpha;       /* Monaghan artificial viscosity (beta = 2 alpha) and
                              Price artificial conductivity, same alpha */
    double energy_bound;   /* bound on max |E(t) - E(0)| / sum m |e|; measured 1e-7..5e-6 */
    const char *eos;       /* NULL: the default vdw */
} block_case;

static sph_sim *make_block(const block_case *bc)
{
    sph_sim *sim;
    CHECK_OK(sph_sim_create(bc->dim, &sim));
    const int dim = bc->dim, ns = bc->nside;
    size_t n = 1;
    for (int d = 0; d < dim; d++)
        n *= (size_t)ns;
    const double dx = dim == 1 ? 0.6 : dim == 2 ? 0.75 : 0.82;
    double *pos = malloc(n * (size_t)dim * sizeof *pos), *vel = malloc(n * (size_t)dim * sizeof *vel);
    double *m = malloc(n * sizeof *m), *T = malloc(n * sizeof *T);
    for (size_t i = 0; i < n; i++) {
        size_t rest = i;
        for (int d = 0; d < dim; d++) {
            double c = (double)(rest % (size_t)ns);
            rest /= (size_t)ns;
            pos[i * (size_t)dim + (size_t)d] = (c + 0.5) * dx;
        }
        /* a drift, a rotation and a shear wave: all conserved quantities
         * are non-trivial */
        double x = pos[i * (size_t)dim], y = dim > 1 ? pos[i * (size_t)dim + 1] : 0.0;
        for (int d = 0; d < dim; d++)
            vel[i * (size_t)dim + (size_t)d] = 0.05 * (d + 1);
        vel[i * (size_t)dim] += 0.1 * sin(y + 0.3 * x);
        if (dim > 1)
            vel[i * (size_t)dim + 1] += 0.1 * cos(x);
        m[i] = 1.0;
        T[i] = 0.3 + 0.1 * sin(0.7 * x);
    }
    if (bc->eos)
        CHECK_OK(sph_set_eos(sim, bc->eos));
    CHECK_OK(sph_set_param(sim, "h", 1.0));
    CHECK_OK(sph_set_param(sim, "eta", 1.0));
    CHECK_OK(sph_set_param(sim, "zeta", 0.1));
    CHECK_OK(sph_set_param(sim, "kappa", 5.0));
    CHECK_OK(sph_set_param(sim, "dt", 0.005));
    CHECK_OK(sph_set_option(sim, "integrator", bc->integrator));
    CHECK_OK(sph_set_param(sim, "av_alpha", bc->av_alpha));
    CHECK_OK(sph_set_param(sim, "av_beta", 2.0 * bc->av_alpha));
    CHECK_OK(sph_set_param(sim, "ac_alpha", bc->av_alpha));
    CHECK_OK(sph_set_option(sim, "heat_flux", bc->heat_flux));
    CHECK_OK(sph_set_option(sim, "periodic", bc->periodic));
    for (int d = 0; d < dim; d++) {
        char key[16];
        snprintf(key, sizeof key, "box_min_%c", "xyz"[d]);
        CHECK_OK(sph_set_param(sim, key, 0.0));
        snprintf(key, sizeof key, "box_max_%c", "xyz"[d]);
        CHECK_OK(sph_set_param(sim, key, ns * dx));
    }
    CHECK_OK(sph_add_particles(sim, n, pos, vel, m, T));
    CHECK_OK(sph_init(sim));
    free(pos);
    free(vel);
    free(m);
    free(T);
    return sim;
}

static void run(const block_case *bc, long steps)
{
    sph_sim *sim = make_block(bc);
    sph_diag d0 = {.size = sizeof d0}, d = {.size = sizeof d};
    CHECK_OK(sph_diagnostics(sim, &d0));
    size_t n = sph_count(sim);
    double *e = malloc(n * sizeof *e), *m = malloc(n * sizeof *m), *v = malloc(n * (size_t)bc->dim * sizeof *v);
    double max_dp = 0.0, max_dE = 0.0;
    for (long s = 0; s < steps; s += 50) {
        CHECK_OK(sph_step(sim, 50));
        CHECK_OK(sph_diagnostics(sim, &d));
        /* momentum scale: sum m |u| */
        CHECK_OK(sph_get_field(sim, "velocity", v, n * (size_t)bc->dim));
        CHECK_OK(sph_get_field(sim, "mass", m, n));
        CHECK_OK(sph_get_field(sim, "internal_energy", e, n));
        double pscale = 0.0, escale = 0.0;
        for (size_t i = 0; i < n; i++) {
            double u2 = 0;
            for (int k = 0; k < bc->dim; k++)
                u2 += v[i * (size_t)bc->dim + (size_t)k] * v[i * (size_t)bc->dim + (size_t)k];
            pscale += m[i] * sqrt(u2);
            escale += m[i] * fabs(e[i]);
        }
        for (int k = 0; k < 3; k++)
            max_dp = fmax(max_dp, fabs(d.momentum[k] - d0.momentum[k]) / pscale);
        max_dE = fmax(max_dE, fabs(d.total - d0.total) / escale);
    }
    printf("av %.0f dim %d %-9s periodic %-4s heat %-11s N %4zu steps %ld: |dP|/sum m|u| = %.2e, "
           "|dE|/sum m|e| = %.2e, dL_z = %.3e (L_z0 %.3e)\n",
           bc->av_alpha, bc->dim, bc->integrator, bc->periodic, bc->heat_flux, n, steps, max_dp, max_dE,
           d.angular_momentum[2] - d0.angular_momentum[2], d0.angular_momentum[2]);
    CHECK_MSG(max_dp < 1e-12, "momentum drift %.3e", max_dp);
    CHECK_MSG(max_dE < bc->energy_bound, "energy drift %.3e above the bound %.1e", max_dE,
              bc->energy_bound);
    free(e);
    free(m);
    free(v);
    sph_sim_destroy(&sim);
}

int main(void)
{
    const block_case cases[] = {
        {1, 24, "leapfrog", "none", "single_step", 0, 2e-5, NULL},
        {2, 10, "leapfrog", "none", "single_step", 0, 2e-5, NULL},
        {2, 10, "midpoint", "none", "single_step", 0, 2e-5, NULL},
        {2, 10, "leapfrog", "none", "two_step", 0, 2e-5, NULL},
        {2, 10, "leapfrog", "xy", "single_step", 0, 2e-5, NULL},
        {3, 5, "leapfrog", "none", "single_step", 0, 2e-5, NULL},
        {3, 5, "midpoint", "xyz", "two_step", 0, 2e-5, NULL},
        {2, 10, "leapfrog", "none", "single_step", 1.0, 2e-5, NULL},
        {3, 5, "leapfrog", "xyz", "none", 1.0, 2e-5, NULL},
        /* without cohesion: the conductivity reads the halos' p_coh (zero) */
        {2, 10, "leapfrog", "xy", "single_step", 1.0, 2e-5, "ideal_gas"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++)
        run(&cases[k], 400);
    return check_summary();
}
