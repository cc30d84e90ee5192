/*
 * prepare.h - what sph_init and the snapshot reader share (prepare.c).
 */
#ifndef SPH_PREPARE_H
#define SPH_PREPARE_H

#include "core/sim.h"

/* params_finalise, then sample the kernels at h and H and ask the EOS for
 * its density limit. */
int sim_prepare(sph_sim *sim);

#endif
