/*
 * continuity.h - the continuity equation, drho_a/dt = sum_b m_b u_ab . g
 * (docs/method.md §2.1): a pair term of the gradient pass, or of the
 * density pass when no other term needs the gradient pass.
 */
#ifndef SPH_TERM_CONTINUITY_H
#define SPH_TERM_CONTINUITY_H

#include "physics/pass_ctx.h"

#define continuity_MAX_FIELDS 1
#define continuity_OFF_ZERO_ARRAYS 1

static inline int continuity_on(const pass_ctx *c) { return c->continuity; }

PAIR_INLINE void continuity_gradient(pass_ctx *c, const pair_geom *p, i_sums *si, const int dim)
{
    const particle_arrays *pa = c->pa;
    double udotg = 0.0;
    for (int d = 0; d < dim; d++)
        udotg += p->du[d] * p->g[d];
    si->drho += pa->m[p->j] * udotg;
    if (p->aj) c->o.drho[p->j] += pa->m[p->i] * udotg;
}

PAIR_INLINE void continuity_gradient_flush(pass_ctx *c, size_t i, const i_sums *si, const int dim)
{
    (void)dim;
    c->o.drho[i] += si->drho;
}

static inline void continuity_fields(const pass_ctx *c, pass_out *o, double **f[], int *n,
                                     int cap)
{
    (void)c;
    pass_field_push(f, n, cap, &o->drho);
}

/* drho is a rate the integrator reads: zero while the term is off. */
static inline void continuity_off_zero(const pass_ctx *c, particle_arrays *pa, double *r[], int *n)
{
    (void)c;
    r[(*n)++] = pa->drho;
}

#endif
