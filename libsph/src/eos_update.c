/*
 * eos_update.c - thermodynamics of owned particles through the EOS table's
 * array functions (one call per quantity per step, never per particle).
 *
 * Temperature is read from e with the short-range density by default
 * (METHOD.md 3: T = (e + a rho)/k for vdw); the option
 * temperature_density = long reads it with rhoH, which makes cohesion an
 * exact pair potential that cannot heat.
 */
#include <math.h>
#include <string.h>
#include "sim.h"

static const double *temperature_density_array(const sph_sim *sim)
{
    if (sim->opt.temperature_density == TDENS_LONG && sim->eos->cohesive)
        return sim->pa.rhoH;
    return sim->pa.rho;
}

static int callback_failed(sph_sim *sim, const char *what)
{
    return sim_fail(sim, SPH_ERR_CALLBACK,
                    "EOS '%s': %s function failed at step %ld (time %g)", sim->eos->name, what,
                    sim->step, sim->time);
}

int eos_update(sph_sim *sim)
{
    const sph_eos_type *eos = sim->eos;
    particle_arrays *pa = &sim->pa;
    size_t n = sim->n_owned;
    if (eos->temperature(eos, sim->eos_params, n, temperature_density_array(sim), pa->e, pa->T))
        return callback_failed(sim, "temperature");
    /* a temperature driven to <= 0 (or NaN) is a blow-up, reported as one
     * (SPH_ERR_UNSTABLE naming step, particle and quantity) before the
     * pressure function fails on it as a bad input */
    for (size_t i = 0; i < n; i++)
        if (!(pa->T[i] > 0.0 && pa->T[i] < HUGE_VAL))
            return state_check(sim, 1);
    if (eos->pressure(eos, sim->eos_params, n, pa->rho, pa->T, pa->p, pa->cs))
        return callback_failed(sim, "pressure");
    if (eos->cohesive) {
        if (eos->cohesive(eos, sim->eos_params, n, pa->rhoH, pa->pc))
            return callback_failed(sim, "cohesive");
    } else {
        memset(pa->pc, 0, n * sizeof *pa->pc);
    }
    return SPH_OK;
}

int eos_energy_from_temperature(sph_sim *sim)
{
    const sph_eos_type *eos = sim->eos;
    if (eos->energy(eos, sim->eos_params, sim->n_owned, temperature_density_array(sim),
                    sim->pa.T, sim->pa.e))
        return callback_failed(sim, "energy");
    return SPH_OK;
}
