/*
 * pressure.h - the inviscid momentum flux (eta = zeta = 0): the stress is
 * -p I, so one scalar -p/rho^2 per particle replaces the tensor and the
 * pair flux is (pr2_a + pr2_b) g (docs/method.md §2.3).
 */
#ifndef SPH_TERM_PRESSURE_H
#define SPH_TERM_PRESSURE_H

#include "physics/pass_ctx.h"

#define pressure_HALO_ARRAYS 1

static inline int pressure_on(const pass_ctx *c) { return c->isotropic; }

static inline void pressure_finish(const pass_ctx *c, particle_arrays *pa, size_t i,
                                   double inv_r2, const int dim)
{
    (void)c, (void)dim;
    pa->pr2[i] = -pa->p[i] * inv_r2;
}

static inline void pressure_halo(const pass_ctx *c, particle_arrays *pa, double *h[], int *n)
{
    (void)c;
    h[(*n)++] = pa->pr2;
}

PAIR_INLINE void pressure_flux(pass_ctx *c, const pair_geom *p, force_sums *fs, const int dim)
{
    double P = c->pa->pr2[p->i] + c->pa->pr2[p->j];
    for (int k = 0; k < dim; k++)
        fs->flux[k] += P * p->g[k];
}

#endif
