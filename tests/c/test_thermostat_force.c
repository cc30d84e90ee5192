/*
 * test_thermostat_force.c - the body force adds exactly M g t to the total
 * momentum (internal forces cancel pairwise); the absolute thermostat sets
 * every T to the target, the instant scaling one the mean; with tau > 0 the
 * mean relaxes toward the target; thermostat_until switches it off, after
 * which energy is conserved again.  Also the option temperature_density.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"
#include "sph/sph.h"

enum { NS = 10, N = NS * NS };

static sph_sim *block(void)
{
    static double pos[2 * N], m[N], T[N];
    for (int i = 0; i < N; i++) {
        pos[2 * i] = 0.75 * (i % NS);
        pos[2 * i + 1] = 0.75 * (i / NS);
        m[i] = 1.0 + 0.01 * (i % 3);
        T[i] = 0.3 + 0.05 * sin((double)i);
    }
    sph_sim *sim;
    CHECK_OK(sph_sim_create(2, &sim));
    CHECK_OK(sph_set_param(sim, "h", 1.0));
    CHECK_OK(sph_set_param(sim, "eta", 1.0));
    CHECK_OK(sph_set_param(sim, "kappa", 5.0));
    CHECK_OK(sph_set_param(sim, "dt", 0.01));
    CHECK_OK(sph_add_particles(sim, N, pos, NULL, m, T));
    return sim;
}

static void body_force(void)
{
    sph_sim *sim = block();
    CHECK_OK(sph_set_param(sim, "g_x", 0.5));
    CHECK_OK(sph_set_param(sim, "g_y", -2.0));
    CHECK_OK(sph_init(sim));
    CHECK_OK(sph_step(sim, 200));
    sph_diag d = {.size = sizeof d};
    CHECK_OK(sph_diagnostics(sim, &d));
    double M = 0, m[N];
    CHECK_OK(sph_get_field(sim, "mass", m, N));
    for (int i = 0; i < N; i++)
        M += m[i];
    double t = sph_time(sim);
    CHECK_CLOSE(d.momentum[0], 0.5 * M * t, 1e-12, 0);
    CHECK_CLOSE(d.momentum[1], -2.0 * M * t, 1e-12, 0);
    sph_sim_destroy(&sim);
}

static double mean(const double *v) { double s = 0; for (int i = 0; i < N; i++) s += v[i]; return s / N; }

static void thermostats(void)
{
    double T[N];
    sph_sim *sim = block();
    CHECK_OK(sph_set_option(sim, "thermostat", "absolute"));
    CHECK_OK(sph_set_param(sim, "thermostat_T", 0.25));
    CHECK_OK(sph_init(sim));
    CHECK_OK(sph_step(sim, 3));
    CHECK_OK(sph_get_field(sim, "temperature", T, N));
    for (int i = 0; i < N; i++)
        CHECK_CLOSE(T[i], 0.25, 1e-13, 0);
    sph_sim_destroy(&sim);

    sim = block();
    CHECK_OK(sph_set_option(sim, "thermostat", "scaling"));
    CHECK_OK(sph_set_param(sim, "thermostat_T", 0.25));
    CHECK_OK(sph_init(sim));
    CHECK_OK(sph_step(sim, 3));
    CHECK_OK(sph_get_field(sim, "temperature", T, N));
    CHECK_CLOSE(mean(T), 0.25, 1e-13, 0);
    sph_sim_destroy(&sim);

    /* relaxation: with tau = 1 and every = 1, each step moves <T> by dt/tau
     * of the way; it gets closer but does not jump */
    sim = block();
    CHECK_OK(sph_set_option(sim, "thermostat", "scaling"));
    CHECK_OK(sph_set_param(sim, "thermostat_T", 0.5));
    CHECK_OK(sph_set_param(sim, "thermostat_tau", 1.0));
    CHECK_OK(sph_set_param(sim, "thermostat_until", 0.5));
    CHECK_OK(sph_init(sim));
    CHECK_OK(sph_step(sim, 1));
    CHECK_OK(sph_get_field(sim, "temperature", T, N));
    double first = mean(T);
    CHECK(first > 0.3 && first < 0.35);
    CHECK_OK(sph_step(sim, 60)); /* past thermostat_until = 0.5 */
    sph_diag d0 = {.size = sizeof d0}, d1 = {.size = sizeof d1};
    CHECK_OK(sph_diagnostics(sim, &d0));
    CHECK_OK(sph_step(sim, 100));
    CHECK_OK(sph_diagnostics(sim, &d1));
    printf("after thermostat_until: |dE|/|E| = %.2e over 100 steps\n",
           fabs(d1.total - d0.total) / fabs(d0.total));
    CHECK(fabs(d1.total - d0.total) < 1e-5 * fabs(d0.total));
    sph_sim_destroy(&sim);
}

static void temperature_density_long(void)
{
    sph_sim *sim = block();
    CHECK_OK(sph_set_option(sim, "temperature_density", "long"));
    CHECK_OK(sph_init(sim));
    CHECK(sph_set_option(sim, "temperature_density", "short") == SPH_ERR_STATE);
    double T[N], e[N], rhoH[N];
    CHECK_OK(sph_get_field(sim, "temperature", T, N));
    CHECK_OK(sph_get_field(sim, "internal_energy", e, N));
    CHECK_OK(sph_get_field(sim, "density_long", rhoH, N));
    for (int i = 0; i < N; i++) /* T = (e + a rhoH)/k */
        CHECK_CLOSE(T[i], e[i] + 2.0 * rhoH[i], 1e-12, 1e-14);
    sph_diag d0 = {.size = sizeof d0}, d1 = {.size = sizeof d1};
    CHECK_OK(sph_diagnostics(sim, &d0));
    CHECK_OK(sph_step(sim, 200));
    CHECK_OK(sph_diagnostics(sim, &d1));
    CHECK(fabs(d1.total - d0.total) < 1e-5 * fabs(d0.total));
    sph_sim_destroy(&sim);
}

int main(void)
{
    body_force();
    thermostats();
    temperature_density_long();
    return check_summary();
}
