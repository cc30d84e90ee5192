/*
 * errors.h - the message on a simulation handle and the entry checks of
 * the public calls (errors.c).
 */
#ifndef SPH_ERRORS_H
#define SPH_ERRORS_H

#include <stddef.h>
#include "core/sim.h"

/* Record a formatted message on sim and return code. */
int sim_fail(sph_sim *sim, int code, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 3, 4)))
#endif
    ;
void sim_clear_error(sph_sim *sim);
/* Common entry checks: sim non-NULL and not a failed handle. */
int sim_check_usable(const sph_sim *sim);

#endif
