/*
 * xsph.h - XSPH (Monaghan 1989): particles drift with u + xs, the
 * correction xs_a = eps sum_b m_b / rhobar_ab (u_b - u_a) W_ab of the near
 * pairs (docs/method.md §9.3).  A pair term of the gradient pass, or
 * of the density pass when the gradient pass is skipped.
 */
#ifndef SPH_TERM_XSPH_H
#define SPH_TERM_XSPH_H

#include "physics/pass_ctx.h"

#define xsph_MAX_FIELDS 3
#define xsph_OFF_ZERO_ARRAYS 3

static inline int xsph_on(const pass_ctx *c) { return c->xsph > 0; }

PAIR_INLINE void xsph_gradient(pass_ctx *c, const pair_geom *p, i_sums *si, const int dim)
{
    const particle_arrays *pa = c->pa;
    const size_t i = p->i, j = p->j;
    double s = c->xsph * p->w / (0.5 * (pa->rho[i] + pa->rho[j]));
    for (int d = 0; d < dim; d++) {
        si->xs[d] -= s * pa->m[j] * p->du[d];
        if (p->aj) c->o.xs[d][j] += s * pa->m[i] * p->du[d];
    }
}

PAIR_INLINE void xsph_gradient_flush(pass_ctx *c, size_t i, const i_sums *si, const int dim)
{
    for (int d = 0; d < dim; d++)
        c->o.xs[d][i] += si->xs[d];
}

static inline void xsph_fields(const pass_ctx *c, pass_out *o, double **f[], int *n, int cap)
{
    for (int d = 0; d < c->dim; d++)
        pass_field_push(f, n, cap, &o->xs[d]);
}

/* xs is a rate the integrator reads (the drift): zero while the term is off. */
static inline void xsph_off_zero(const pass_ctx *c, particle_arrays *pa, double *r[], int *n)
{
    for (int d = 0; d < c->dim; d++)
        r[(*n)++] = pa->xs[d];
}

#endif
