/*
 * heat_single_step.h - heat conduction in one pass (Cleary & Monaghan
 * 1999): de_a += sum m_b 2 kappa (T_a - T_b) r_ab . g / ((r^2 + eps h^2)
 * rho_a rho_b), where 4 k_a k_b / (k_a + k_b) = 2 kappa for a uniform
 * kappa and r_ab . g = f r^2 (docs/method.md §4.1).
 */
#ifndef SPH_TERM_HEAT_SINGLE_STEP_H
#define SPH_TERM_HEAT_SINGLE_STEP_H

#include "physics/pass_ctx.h"

static inline int heat_single_step_on(const pass_ctx *c) { return c->single_step; }

PAIR_INLINE void heat_single_step_heat(pass_ctx *c, const pair_geom *p, force_sums *fs,
                                       const int dim)
{
    (void)dim;
    const particle_arrays *pa = c->pa;
    double hq = 2.0 * c->kappa * (pa->T[p->i] - pa->T[p->j]) * p->f * p->r2 /
                ((p->r2 + c->heat_eps_h2) * pa->rho[p->i] * pa->rho[p->j]);
    fs->heat += hq;
}

#endif
