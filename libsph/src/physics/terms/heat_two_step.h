/*
 * heat_two_step.h - heat conduction in two passes (docs/method.md §4.2): the flux q_a = -kappa sum (m_b/rho_b)(T_b - T_a) g in the
 * gradient pass, q/rho^2 per particle, and de_a -= sum m_b
 * (q_a/rho_a^2 + q_b/rho_b^2) . g in the force pass.
 */
#ifndef SPH_TERM_HEAT_TWO_STEP_H
#define SPH_TERM_HEAT_TWO_STEP_H

#include "physics/pass_ctx.h"

#define heat_two_step_MAX_FIELDS 3
#define heat_two_step_HALO_ARRAYS 3

static inline int heat_two_step_on(const pass_ctx *c) { return c->two_step; }

/* q_b has the same form as q_a */
PAIR_INLINE void heat_two_step_gradient(pass_ctx *c, const pair_geom *p, i_sums *si, const int dim)
{
    const particle_arrays *pa = c->pa;
    double vi = pa->m[p->j] / pa->rho[p->j], vj = pa->m[p->i] / pa->rho[p->i];
    double dT = pa->T[p->j] - pa->T[p->i];
    for (int d = 0; d < dim; d++) {
        si->q[d] -= c->kappa * vi * dT * p->g[d];
        if (p->aj) c->o.q[d][p->j] -= c->kappa * vj * dT * p->g[d];
    }
}

PAIR_INLINE void heat_two_step_gradient_flush(pass_ctx *c, size_t i, const i_sums *si, const int dim)
{
    for (int d = 0; d < dim; d++)
        c->o.q[d][i] += si->q[d];
}

static inline void heat_two_step_fields(const pass_ctx *c, pass_out *o, double **f[], int *n,
                                        int cap)
{
    for (int d = 0; d < c->dim; d++)
        pass_field_push(f, n, cap, &o->q[d]);
}

static inline void heat_two_step_finish(const pass_ctx *c, particle_arrays *pa, size_t i,
                                        double inv_r2, const int dim)
{
    (void)c;
    for (int d = 0; d < dim; d++)
        pa->q[d][i] *= inv_r2;
}

static inline void heat_two_step_halo(const pass_ctx *c, particle_arrays *pa, double *h[],
                                      int *n)
{
    for (int d = 0; d < c->dim; d++)
        h[(*n)++] = pa->q[d];
}

PAIR_INLINE void heat_two_step_heat(pass_ctx *c, const pair_geom *p, force_sums *fs,
                                    const int dim)
{
    const particle_arrays *pa = c->pa;
    double qg = 0.0;
    for (int d = 0; d < dim; d++)
        qg += (pa->q[d][p->i] + pa->q[d][p->j]) * p->g[d];
    fs->heat -= qg;
}

#endif
