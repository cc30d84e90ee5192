/*
 * terms.h - the pair terms and the tables that say which pass runs which
 * term, in which order (docs/architecture.md, "A new pair term").
 *
 * A term T is one header in terms/ of static inline functions named by the
 * role they play, and one line in each table below whose role it has:
 *
 *   T_on(c)                       whether this evaluation needs the term
 *   density pass (cell scan, every pair with r < r_max):
 *     T_density(c, i, j, aj, r2, k, si) (k: r and the kernels, pass_ctx.h),
 *     T_density_flush(c, i, si),
 *     T_density_init(c, pa, i, w0h, w0H): the self term before the pairs
 *   gradient pass (near pairs, r < r_h; in the density pass when no term
 *   of GRADIENT_ONLY_TERMS is on):
 *     T_gradient(c, p, si, dim), T_gradient_flush(c, i, si, dim)
 *   T_fields(c, o, f, n, cap) and T_MAX_FIELDS: the arrays the term sums
 *     in its pass (threads sum into private copies of them)
 *   (T_HALO_ARRAYS and T_OFF_ZERO_ARRAYS bound the lists of the two below)
 *   T_result(c, pa, i)            per particle after the density pass
 *   T_finish(c, pa, i, inv_r2, dim)  per particle before the force pass
 *   T_halo(c, pa, h, n)           what the force pass reads of a partner
 *   force pass, near pairs: T_flux(c, p, fs, dim) adds to the momentum
 *     flux, T_heat(c, p, fs, dim) to the antisymmetric energy terms;
 *   near and far pairs: T_long(c, p, fs, dim) to acc and work directly,
 *   then T_pair_force(c, p, fs, dim), which reads the pair's finished sums
 *   T_off_zero(c, pa, r, n)       arrays that read 0 while the term is off
 *
 * The engine (passes.c) expands each table into direct calls guarded by
 * T_on, so the hot loops hold no function pointers and the compiler inlines
 * every term; the order of a table is the order of the floating-point sums
 * (changing it changes results in the last bits).
 */
#ifndef SPH_TERMS_H
#define SPH_TERMS_H

#include "physics/terms/artificial_conductivity.h"
#include "physics/terms/artificial_stress.h"
#include "physics/terms/artificial_viscosity.h"
#include "physics/terms/cohesion.h"
#include "physics/terms/continuity.h"
#include "physics/terms/heat_single_step.h"
#include "physics/terms/heat_two_step.h"
#include "physics/terms/morris_viscosity.h"
#include "physics/terms/pressure.h"
#include "physics/terms/sdpd_noise.h"
#include "physics/terms/shifting.h"
#include "physics/terms/summation_density.h"
#include "physics/terms/viscous_stress.h"
#include "physics/terms/virial.h"
#include "physics/terms/wall_attraction.h"
#include "physics/terms/wall_boundary.h"
#include "physics/terms/wall_velocity.h"
#include "physics/terms/work_asymmetric.h"
#include "physics/terms/xsph.h"

/* density pass, every pair within the longest support */
#define DENSITY_TERMS(X) X(cohesion) X(summation_density) X(wall_velocity)
/* per particle after the density pass */
#define DENSITY_RESULT_TERMS(X) X(summation_density) X(wall_velocity)
/* gradient pass, near pairs */
#define GRADIENT_TERMS(X) \
    X(continuity) X(viscous_stress) X(xsph) X(heat_two_step) X(wall_boundary) X(shifting)
/* the gradient-pass terms that need the finished state of the density
 * pass (rho, T, p): while none of them is on (and the density is by
 * continuity) the others run in the density pass instead */
#define GRADIENT_ONLY_TERMS(X) X(viscous_stress) X(heat_two_step) X(wall_boundary) X(shifting)
#define FUSED_TERMS(X) X(continuity) X(xsph)
/* per particle before the force pass */
#define FINISH_TERMS(X) \
    X(pressure) X(viscous_stress) X(heat_two_step) X(artificial_stress) X(cohesion) \
    X(wall_boundary) X(shifting)
/* partner data the force pass reads, copied into halos */
#define HALO_TERMS(X)                                                                  \
    X(pressure) X(viscous_stress) X(heat_two_step) X(cohesion) X(artificial_conductivity) \
    X(artificial_stress) X(artificial_viscosity)
/* force pass, near pairs: momentum flux, then heat */
#define FLUX_TERMS(X) \
    X(pressure) X(viscous_stress) X(artificial_stress) X(artificial_viscosity) \
    X(morris_viscosity) X(sdpd_noise)
/* the same without the two stress terms, whose grad-h forms the walk of
 * option smoothing = per_particle computes itself (physics/hvar_pairs.c):
 * a new flux term goes in both, or is refused with per-particle h in
 * params_finalise (morris_viscosity and sdpd_noise are) */
#define HVAR_FLUX_TERMS(X) X(artificial_stress) X(artificial_viscosity)
#define HEAT_TERMS(X) \
    X(heat_single_step) X(artificial_conductivity) X(heat_two_step) X(wall_boundary) \
    X(work_asymmetric) X(sdpd_heat)
/* force pass, near and far pairs */
#define LONG_TERMS(X) X(cohesion) X(wall_attraction)
/* force pass, every pair, after the others: terms that read the pair's
 * total force (the stress field's virial) */
#define PAIR_FORCE_TERMS(X) X(virial)
/* outputs that must read 0 while their term is off */
#define OFF_ZERO_TERMS(X) X(continuity) X(xsph) X(cohesion)

/* The most arrays a pass sums, from the tables: the density pass's own
 * neighbour count plus its terms and the fused ones; the gradient pass's
 * terms; the force pass's a (3) and de and its pair-force terms. */
#define SPH_PLUS_FIELDS(T) +T##_MAX_FIELDS
enum {
    DENSITY_PASS_MAX_FIELDS = 1 DENSITY_TERMS(SPH_PLUS_FIELDS) FUSED_TERMS(SPH_PLUS_FIELDS),
    GRADIENT_PASS_MAX_FIELDS = 0 GRADIENT_TERMS(SPH_PLUS_FIELDS),
    FORCE_PASS_MAX_FIELDS = 4 PAIR_FORCE_TERMS(SPH_PLUS_FIELDS)
};
#define SPH_MAX2(a, b) ((a) > (b) ? (a) : (b))
#define PASS_MAX_FIELDS \
    SPH_MAX2(SPH_MAX2(DENSITY_PASS_MAX_FIELDS, GRADIENT_PASS_MAX_FIELDS), FORCE_PASS_MAX_FIELDS)

/* The most arrays the halo copy and the off-zero lists hold. */
#define SPH_PLUS_HALO(T) +T##_HALO_ARRAYS
#define SPH_PLUS_OFF_ZERO(T) +T##_OFF_ZERO_ARRAYS
enum {
    HALO_MAX_ARRAYS = 0 HALO_TERMS(SPH_PLUS_HALO),
    OFF_ZERO_MAX_ARRAYS = 0 OFF_ZERO_TERMS(SPH_PLUS_OFF_ZERO)
};

#endif
