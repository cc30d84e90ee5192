/*
 * integrate.h - one time step (integrate.c), the adaptive step
 * (timestep.c) and the thermostat (thermostat.c).
 */
#ifndef SPH_INTEGRATE_H
#define SPH_INTEGRATE_H

#include "core/sim.h"

/* One step of the selected integrator with the thermostat after it; on
 * failure the last good state is restored. */
int integrate_step(sph_sim *sim);
/* The adaptive step's limit for the current state. */
double timestep_compute(const sph_sim *sim);
/* The adaptive step fell below dt_min (or is not finite): an
 * SPH_ERR_UNSTABLE naming the particle and the quantity that set it. */
int timestep_collapse(sph_sim *sim, double dt);
/* Scale (or set) T towards thermostat_T when it is due; e and p follow. */
int thermostat_apply(sph_sim *sim);

#endif
