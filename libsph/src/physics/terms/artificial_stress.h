/*
 * artificial_stress.h - Monaghan's (2000) remedy for the tensile
 * instability: R = eps |p|/rho^2 where the total pressure is negative, and
 * the flux term -(R_a + R_b) (W/W(dx))^n g (docs/method.md §5.4).
 */
#ifndef SPH_TERM_ARTIFICIAL_STRESS_H
#define SPH_TERM_ARTIFICIAL_STRESS_H

#include <math.h>
#include "physics/pass_ctx.h"

#define artificial_stress_HALO_ARRAYS 1

static inline int artificial_stress_on(const pass_ctx *c) { return c->as_eps > 0; }

static inline void artificial_stress_finish(const pass_ctx *c, particle_arrays *pa, size_t i,
                                            double inv_r2, const int dim)
{
    (void)dim;
    double ptot = pa->p[i] + pa->pc[i];
    pa->R[i] = ptot < 0 ? c->as_eps * (-ptot) * inv_r2 : 0.0;
}

static inline void artificial_stress_halo(const pass_ctx *c, particle_arrays *pa, double *h[],
                                          int *n)
{
    (void)c;
    h[(*n)++] = pa->R;
}

PAIR_INLINE void artificial_stress_flux(pass_ctx *c, const pair_geom *p, force_sums *fs,
                                        const int dim)
{
    double fab = pow(p->w * c->as_inv_wdx, c->as_n);
    double rr = (c->pa->R[p->i] + c->pa->R[p->j]) * fab;
    for (int k = 0; k < dim; k++)
        fs->flux[k] -= rr * p->g[k];
}

#endif
