/*
 * params.h - numeric parameters and options by key, the whole-set check
 * before init and the interaction radius (params.c).
 */
#ifndef SPH_PARAMS_H
#define SPH_PARAMS_H

#include "core/sim.h"

void params_set_defaults(sph_sim *sim);
/* The longest interaction radius: kernel support x max(h, H), H only with
 * a cohesive EOS (H resolved: after params_finalise). */
double sim_interaction_radius(const sph_sim *sim);
/* The radius the halos and the cells are built for: the interaction
 * radius, times 1 + skin when Verlet lists are kept. */
double sim_list_radius(const sph_sim *sim);
/* Resolve defaults that depend on others (H = 2h) and validate the set as a
 * whole before init. */
int params_finalise(sph_sim *sim);
/* parameter sdpd_kB's requirements (sph_init and every step) */
int params_check_sdpd(sph_sim *sim);

#endif
