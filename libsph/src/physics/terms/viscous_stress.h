/*
 * viscous_stress.h - the Newtonian stress S = -p I + eta (G + G^T) +
 * (zeta - 2 eta / d) tr(G) I with the velocity gradient G (docs/method.md §2.2): G in the gradient pass, S/rho^2 per particle, the momentum
 * flux (S_a/rho_a^2 + S_b/rho_b^2) . g in the force pass.
 */
#ifndef SPH_TERM_VISCOUS_STRESS_H
#define SPH_TERM_VISCOUS_STRESS_H

#include "physics/pass_ctx.h"

#define viscous_stress_MAX_FIELDS 9
#define viscous_stress_HALO_ARRAYS 9

static inline int viscous_stress_on(const pass_ctx *c) { return !c->isotropic; }

/* (grad u)_a^{kl} += (m_b/rho_b) (u_b - u_a)^k g_l, the same form for b */
PAIR_INLINE void viscous_stress_gradient(pass_ctx *c, const pair_geom *p, i_sums *si, const int dim)
{
    const particle_arrays *pa = c->pa;
    double vi = pa->m[p->j] / pa->rho[p->j], vj = pa->m[p->i] / pa->rho[p->i];
    for (int k = 0; k < dim; k++)
        for (int l = 0; l < dim; l++) {
            double t = -p->du[k] * p->g[l];
            si->gradv[k * dim + l] += vi * t;
            if (p->aj) c->o.gradv[k * dim + l][p->j] += vj * t;
        }
}

PAIR_INLINE void viscous_stress_gradient_flush(pass_ctx *c, size_t i, const i_sums *si, const int dim)
{
    for (int k = 0; k < dim * dim; k++)
        c->o.gradv[k][i] += si->gradv[k];
}

static inline void viscous_stress_fields(const pass_ctx *c, pass_out *o, double **f[], int *n,
                                         int cap)
{
    for (int k = 0; k < c->dim * c->dim; k++)
        pass_field_push(f, n, cap, &o->gradv[k]);
}

/* S/rho^2 from G */
static inline void viscous_stress_finish(const pass_ctx *c, particle_arrays *pa, size_t i,
                                         double inv_r2, const int dim)
{
    const double eta = c->eta, zeta = c->zeta;
    double G[9], tr = 0.0;
    for (int k = 0; k < dim * dim; k++)
        G[k] = pa->gradv[k][i];
    for (int k = 0; k < dim; k++)
        tr += G[k * dim + k];
    for (int k = 0; k < dim; k++)
        for (int l = 0; l < dim; l++) {
            double s = eta * (G[k * dim + l] + G[l * dim + k]);
            if (k == l)
                s += (zeta - 2.0 * eta / dim) * tr - pa->p[i];
            pa->sr2[k * dim + l][i] = s * inv_r2;
        }
}

static inline void viscous_stress_halo(const pass_ctx *c, particle_arrays *pa, double *h[],
                                       int *n)
{
    for (int k = 0; k < c->dim * c->dim; k++)
        h[(*n)++] = pa->sr2[k];
}

PAIR_INLINE void viscous_stress_flux(pass_ctx *c, const pair_geom *p, force_sums *fs,
                                     const int dim)
{
    const particle_arrays *pa = c->pa;
    for (int k = 0; k < dim; k++) {
        double s = 0.0;
        for (int l = 0; l < dim; l++)
            s += (pa->sr2[k * dim + l][p->i] + pa->sr2[k * dim + l][p->j]) * p->g[l];
        fs->flux[k] += s;
    }
}

#endif
