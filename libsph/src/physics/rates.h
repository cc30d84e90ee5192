/*
 * rates.h - every rate of change of the current state (rates.c).
 */
#ifndef SPH_RATES_H
#define SPH_RATES_H

#include "core/sim.h"

/* Build halos and grid, then compute every rate (a, drho, de) and derived
 * quantity of owned particles for the current state. */
int rates_compute(sph_sim *sim);
/* Halos, grid and the density pass only (rho by summation when
 * force_summation, else as the density option says; rhoH): sph_init. */
int rates_density(sph_sim *sim, int force_summation);
/* Re-sort owned particles into cell order for memory locality. */
int rates_resort(sph_sim *sim);

#endif
