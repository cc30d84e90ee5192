/*
 * state_check.h - the blow-up check of the particles' state
 * (state_check.c): below the passes, the EOS and the integrators, which
 * all call it.
 */
#ifndef SPH_STATE_CHECK_H
#define SPH_STATE_CHECK_H

#include "core/sim.h"

/* Blow-up check of owned particles: non-finite x, v, rho, e, density at or
 * beyond the EOS limit, and (check_T) non-positive or non-finite T.
 * Returns SPH_ERR_UNSTABLE with a message naming step, particle id and
 * quantity. */
int state_check(sph_sim *sim, int check_T);

#endif
