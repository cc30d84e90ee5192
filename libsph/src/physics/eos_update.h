/*
 * eos_update.h - thermodynamics of owned particles through the EOS table
 * (eos_update.c).
 */
#ifndef SPH_EOS_UPDATE_H
#define SPH_EOS_UPDATE_H

#include "core/sim.h"

/* Derived per-particle thermodynamics of owned particles from rho, rhoH, e:
 * T, p, pc, cs. */
int eos_update(sph_sim *sim);
/* e of owned particles from their T (init, thermostat, sph_set_field),
 * with the density the temperature_density option selects. */
int eos_energy_from_temperature(sph_sim *sim);

#endif
