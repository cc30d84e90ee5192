/*
 * artificial_conductivity.h - Price (2008): de_a += sum m_b alpha_u v_sig
 * (e_a - e_b) / rhobar dW/dr with v_sig = sqrt(|p_a - p_b| / rhobar) (p the
 * total pressure); antisymmetric, so it conserves energy (docs/method.md §9.2).
 */
#ifndef SPH_TERM_ARTIFICIAL_CONDUCTIVITY_H
#define SPH_TERM_ARTIFICIAL_CONDUCTIVITY_H

#include <math.h>
#include "physics/pass_ctx.h"

#define artificial_conductivity_HALO_ARRAYS 2

static inline int artificial_conductivity_on(const pass_ctx *c) { return c->ac_alpha > 0; }

/* a partner's p and p_coh (zero without cohesion) */
static inline void artificial_conductivity_halo(const pass_ctx *c, particle_arrays *pa,
                                                double *h[], int *n)
{
    (void)c;
    h[(*n)++] = pa->pc;
    h[(*n)++] = pa->p;
}

PAIR_INLINE void artificial_conductivity_heat(pass_ctx *c, const pair_geom *p, force_sums *fs,
                                              const int dim)
{
    (void)dim;
    const particle_arrays *pa = c->pa;
    const size_t i = p->i, j = p->j;
    double rhobar = 0.5 * (pa->rho[i] + pa->rho[j]);
    double vsig = sqrt(fabs((pa->p[i] + pa->pc[i]) - (pa->p[j] + pa->pc[j])) / rhobar);
    fs->heat += c->ac_alpha * vsig * (pa->e[i] - pa->e[j]) * p->dw / rhobar;
}

#endif
