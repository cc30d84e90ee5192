/*
 * rates.c - the pair passes that give every rate of change (METHOD.md 2-5).
 *
 *   pass 1 (density):   rhoH = sum m W(H) (cohesive EOS), summation density
 *                       if selected, neighbour counts, closest pair
 *   EOS:                T, p (short range), p_coh, sound speed
 *   pass 2 (gradients): continuity drho/dt, velocity gradient -> stress,
 *                       two-step heat flux vector
 *   pass 3 (forces):    du/dt and de/dt from the short (h) and long (H)
 *                       sums, heat conduction, artificial stress
 *
 * Every pair is visited once per pass and applied to both particles with
 * opposite signs, so total momentum and energy are conserved to round-off.
 * Pass 1 scans the cells and records the pairs (near: r < support x h;
 * far: cohesion only), which passes 2 and 3 walk.  Without viscosity the
 * stress is -p I and, with continuity density and no two-step heat flux,
 * pass 1 also sums continuity and XSPH, and pass 2 is skipped.
 * Notation: g = grad_a W_ab = W'(r) r_ab / r, u_ab = u_a - u_b.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "parallel.h"
#include "sim.h"
#ifdef _OPENMP
#include <omp.h>
#endif

/* Where a pass accumulates its sums: the particle arrays themselves, or a
 * thread's private copies (reduced in thread order afterwards, so a fixed
 * thread count gives bit-for-bit the same result every run). */
/* The pair bodies must be inlined into the cell loops (ARCHITECTURE
 * convention 6); -O2 alone declines for bodies this size. */
#if defined(__GNUC__)
#define PAIR_INLINE static inline __attribute__((always_inline))
#else
#define PAIR_INLINE static inline
#endif

typedef struct pass_out {
    double *rhoH, *nnb, *drho, *wsum;
    double *S[9], *q[3], *a[3], *de, *xs[3];
} pass_out;

typedef struct pass_ctx {
    pass_out o;
    int dim;
    size_t no;                    /* owned particles: i < no gets rates */
    const kernel_sampled *wh, *wH;
    double r2h, r2H, r2max;
    particle_arrays *pa;
    int cohesive, summation, normalized, continuity, two_step, single_step;
    /* eta = zeta = 0: the stress is -p I, one scalar -p/rho^2 per particle
     * (in S[0]) instead of a tensor, and the velocity gradient is not needed */
    int isotropic;
    /* continuity density and no pass needs the velocity gradient
     * (isotropic, no two-step heat flux): the continuity and XSPH sums,
     * which need only x, u, m and the (known) rho, move into the density
     * pass and the gradient pass is skipped - two pair passes, not three */
    int fused_continuity;
    double kappa, heat_eps_h2;
    double as_eps, as_n, as_inv_wdx;
    double av_alpha, av_beta, h; int av;
    double ac_alpha;
    double xsph;
    double min_r2;
    size_t min_i, min_j;
    int nt;                       /* threads of this evaluation            */
    pair_list *list;              /* this thread's near pairs (r < r_h)    */
    pair_list *far;               /* its pairs with r_h <= r < r_H         */
    int list_failed;              /* out of memory growing the list        */
} pass_ctx;

/* The sums of a fixed particle i over a run of its pairs (i, j1), (i, j2),
 * ... - the density pass visits them in a row and records them in a row
 * for the list passes - kept in registers and added to i's arrays once per
 * run, which halves the scattered read-modify-writes of a pass; only j's
 * side is written per pair.  (Each pass reads only its own fields; the
 * compiler drops the others.) */
typedef struct i_sums {
    double rhoH, nnb, drho, wsum, xs[3], S[9], q[3], a[3], de;
} i_sums;

/* Threads for one rate evaluation: at least SPH_MIN_PARTICLES_PER_THREAD
 * particles and a few cells per thread, since below that the fork and the
 * barriers cost more than they gain (and on a loaded machine, much more). */
static int pass_threads(sph_sim *sim)
{
    int nt = sim_thread_count(sim);
    if ((size_t)nt * SPH_MIN_PARTICLES_PER_THREAD > sim->n_total)
        nt = (int)(sim->n_total / SPH_MIN_PARTICLES_PER_THREAD);
    if (nt > 1 && sim->grid.ncells < (size_t)(4 * nt))
        nt = 1;
    if (nt > SPH_MAX_THREADS)
        nt = SPH_MAX_THREADS;
    if (nt > 1 && thread_buffers_reserve(sim, nt) != SPH_OK)
        nt = 1; /* out of memory for the copies: run serially */
    return nt < 1 ? 1 : nt;
}

static void ctx_init(pass_ctx *c, sph_sim *sim)
{
    memset(c, 0, sizeof *c);
    c->dim = sim->dim;
    c->no = sim->n_owned;
    c->wh = &sim->wh;
    c->wH = &sim->wH;
    c->r2h = sim->wh.radius2;
    c->cohesive = sim->eos->cohesive != NULL;
    c->r2H = c->cohesive ? sim->wH.radius2 : 0.0;
    c->r2max = fmax(c->r2h, c->r2H);
    c->pa = &sim->pa;
    particle_arrays *pa = &sim->pa;
    c->o.rhoH = pa->rhoH;
    c->o.nnb = pa->nnb;
    c->o.drho = pa->drho;
    c->o.wsum = pa->wsum;
    for (int k = 0; k < 9; k++)
        c->o.S[k] = pa->S[k];
    for (int d = 0; d < 3; d++) {
        c->o.q[d] = pa->q[d];
        c->o.a[d] = pa->a[d];
        c->o.xs[d] = pa->xs[d];
    }
    c->o.de = pa->de;
    c->summation = sim->opt.density != DENSITY_CONTINUITY;
    c->normalized = sim->opt.density == DENSITY_NORMALIZED;
    c->continuity = sim->opt.density == DENSITY_CONTINUITY;
    c->kappa = sim->par.kappa;
    c->two_step = sim->opt.heat_flux == HEAT_TWO_STEP && c->kappa > 0;
    c->single_step = sim->opt.heat_flux == HEAT_SINGLE_STEP && c->kappa > 0;
    c->heat_eps_h2 = sim->par.heat_eps * sim->par.h * sim->par.h;
    c->isotropic = sim->par.eta == 0.0 && sim->par.zeta == 0.0;
    c->as_eps = sim->par.artificial_stress;
    c->as_n = sim->par.artificial_stress_n;
    c->as_inv_wdx = sim->as_wdx > 0 ? 1.0 / sim->as_wdx : 0.0;
    c->av_alpha = sim->par.av_alpha;
    c->av_beta = sim->par.av_beta;
    c->av = c->av_alpha > 0 || c->av_beta > 0;
    c->ac_alpha = sim->par.ac_alpha;
    c->xsph = sim->par.xsph;
    c->fused_continuity = c->continuity && c->isotropic && !c->two_step;
    c->h = sim->par.h;
    c->min_r2 = HUGE_VAL;
    c->min_i = c->min_j = 0;
    c->nt = pass_threads(sim);
    c->list = &sim->pairs[0];
    c->far = &sim->pairs_far[0];
}

PAIR_INLINE double pair_r2(const pass_ctx *c, size_t i, size_t j, double dx[3], const int dim)
{
    double r2 = 0.0;
    for (int d = 0; d < dim; d++) {
        dx[d] = c->pa->x[d][i] - c->pa->x[d][j];
        r2 += dx[d] * dx[d];
    }
    return r2;
}

/* ---- pass 1: densities --------------------------------------------------- */

PAIR_INLINE void pair_list_push(pass_ctx *c, pair_list *l, size_t i, size_t j)
{
    if (l->n == l->cap) {
        size_t cap = l->cap ? 2 * l->cap : 4096;
        uint32_t *ij = realloc(l->ij, 2 * cap * sizeof *ij);
        if (!ij) {
            c->list_failed = 1;
            return;
        }
        l->ij = ij;
        l->cap = cap;
    }
    l->ij[2 * l->n] = (uint32_t)i;
    l->ij[2 * l->n + 1] = (uint32_t)j;
    l->n++;
}

/* XSPH (Monaghan 1989): the drift correction eps m_b/rhobar (u_b - u_a) W
 * of a near pair, W = w at its distance. */
PAIR_INLINE void xsph_pair(pass_ctx *c, size_t i, size_t j, double w, int aj, i_sums *si,
                           const int dim)
{
    const particle_arrays *pa = c->pa;
    double s = c->xsph * w / (0.5 * (pa->rho[i] + pa->rho[j]));
    for (int d = 0; d < dim; d++) {
        double du = pa->v[d][i] - pa->v[d][j];
        si->xs[d] -= s * pa->m[j] * du;
        if (aj) c->o.xs[d][j] += s * pa->m[i] * du;
    }
}

/* A pair closer than the longest interaction radius, at squared distance
 * r2: record it and add its density terms. */
PAIR_INLINE void density_pair(pass_ctx *c, size_t i, size_t j, double r2, i_sums *si,
                              const int dim)
{
    if (r2 < c->min_r2) {
        c->min_r2 = r2;
        c->min_i = i;
        c->min_j = j;
    }
    pair_list_push(c, r2 < c->r2h ? c->list : c->far, i, j);
    particle_arrays *pa = c->pa;
    const int aj = j < c->no;
    double r = sqrt(r2);
    if (c->cohesive && r2 < c->r2H) {
        double w = kernel_sampled_w(c->wH, r);
        si->rhoH += pa->m[j] * w;
        if (aj) c->o.rhoH[j] += pa->m[i] * w;
    }
    if (r2 < c->r2h) {
        si->nnb += 1.0;
        if (aj) c->o.nnb[j] += 1.0;
        if (c->fused_continuity && r2 > 0.0) {
            /* gradient_pair's continuity term, the same operations */
            double dx[3], w, dw, udotg = 0.0;
            pair_r2(c, i, j, dx, dim);
            kernel_sampled_eval(c->wh, r, &w, &dw);
            double f = dw / r;
            for (int d = 0; d < dim; d++)
                udotg += (pa->v[d][i] - pa->v[d][j]) * (f * dx[d]);
            si->drho += pa->m[j] * udotg;
            if (aj) c->o.drho[j] += pa->m[i] * udotg;
            if (c->xsph > 0)
                xsph_pair(c, i, j, w, aj, si, dim);
        }
        if (c->summation) {
            double w = kernel_sampled_w(c->wh, r);
            /* numerator in drho (unused by summation), denominator in wsum */
            si->drho += pa->m[j] * w;
            if (aj) c->o.drho[j] += pa->m[i] * w;
            if (c->normalized) {
                si->wsum += pa->m[j] / pa->rho[j] * w;
                if (aj) c->o.wsum[j] += pa->m[i] / pa->rho[i] * w;
            }
        }
    }
}

/* i's density-pass sums into its arrays (owned i only). */
PAIR_INLINE void density_flush(pass_ctx *c, size_t i, const i_sums *si, const int dim)
{
    if (i >= c->no)
        return;
    if (c->cohesive)
        c->o.rhoH[i] += si->rhoH;
    c->o.nnb[i] += si->nnb;
    if (c->summation || c->fused_continuity)
        c->o.drho[i] += si->drho;
    if (c->summation && c->normalized)
        c->o.wsum[i] += si->wsum;
    if (c->fused_continuity && !c->summation && c->xsph > 0)
        for (int d = 0; d < dim; d++)
            c->o.xs[d][i] += si->xs[d];
}

typedef enum pass_kind { PASS_DENSITY, PASS_GRADIENT, PASS_FORCE } pass_kind;
static void run_pass(sph_sim *sim, pass_ctx *c, pass_kind kind);

/* force_summation: compute rho by summation whatever the option (init). */
static void pass_density(sph_sim *sim, pass_ctx *c, int force_summation)
{
    particle_arrays *pa = &sim->pa;
    size_t no = sim->n_owned;
    int saved_sum = c->summation, saved_norm = c->normalized, saved_fused = c->fused_continuity;
    if (force_summation) {
        c->summation = 1;
        c->normalized = 0;
        c->fused_continuity = 0; /* drho holds the summation's numerator */
    }
    double w0h = kernel_sampled_w(&sim->wh, 0.0), w0H = kernel_sampled_w(&sim->wH, 0.0);
    PARALLEL_FOR(sim, no)
    for (size_t i = 0; i < no; i++) {
        pa->rhoH[i] = c->cohesive ? pa->m[i] * w0H : 0.0;
        pa->nnb[i] = 0.0;
        if (c->summation) {
            pa->drho[i] = pa->m[i] * w0h;
            if (c->normalized)
                pa->wsum[i] = pa->m[i] / pa->rho[i] * w0h;
        } else if (c->fused_continuity) {
            pa->drho[i] = 0.0;
            for (int d = 0; d < c->dim; d++)
                pa->xs[d][i] = 0.0;
        }
    }
    run_pass(sim, c, PASS_DENSITY);
    if (c->summation) {
        PARALLEL_FOR(sim, no)
        for (size_t i = 0; i < no; i++) {
            pa->rho[i] = c->normalized ? pa->drho[i] / pa->wsum[i] : pa->drho[i];
            pa->drho[i] = 0.0;
        }
    }
    sim->min_pair_distance = sqrt(c->min_r2);
    if (isfinite(c->min_r2)) {
        sim->min_pair_id[0] = pa->id[c->min_i];
        sim->min_pair_id[1] = pa->id[c->min_j];
    }
    c->summation = saved_sum;
    c->normalized = saved_norm;
    c->fused_continuity = saved_fused;
}

/* ---- pass 2: velocity gradient, continuity, two-step heat flux ---------- */

/* Pairs of the near list only (r < r_h). */
PAIR_INLINE void gradient_pair(pass_ctx *c, size_t i, size_t j, i_sums *si, const int dim)
{
    double dx[3];
    double r2 = pair_r2(c, i, j, dx, dim);
    if (r2 == 0.0)
        return;
    particle_arrays *pa = c->pa;
    const int aj = j < c->no;
    double r = sqrt(r2), w, dw;
    kernel_sampled_eval(c->wh, r, &w, &dw);
    double f = dw / r, g[3], du[3], udotg = 0.0;
    for (int d = 0; d < dim; d++) {
        g[d] = f * dx[d];
        du[d] = pa->v[d][i] - pa->v[d][j];
        udotg += du[d] * g[d];
    }
    if (c->continuity) {
        si->drho += pa->m[j] * udotg;
        if (aj) c->o.drho[j] += pa->m[i] * udotg;
    }
    /* (grad u)_a^{kl} += (m_b/rho_b) (u_b - u_a)^k g_l, the same form for b */
    double vi = pa->m[j] / pa->rho[j], vj = pa->m[i] / pa->rho[i];
    if (!c->isotropic)
        for (int k = 0; k < dim; k++)
            for (int l = 0; l < dim; l++) {
                double t = -du[k] * g[l];
                si->S[k * dim + l] += vi * t;
                if (aj) c->o.S[k * dim + l][j] += vj * t;
            }
    if (c->xsph > 0)
        xsph_pair(c, i, j, w, aj, si, dim);
    if (c->two_step) {
        /* q_a = -kappa sum (m_b/rho_b)(T_b - T_a) g ; q_b has the same form */
        double dT = pa->T[j] - pa->T[i];
        for (int d = 0; d < dim; d++) {
            si->q[d] -= c->kappa * vi * dT * g[d];
            if (aj) c->o.q[d][j] -= c->kappa * vj * dT * g[d];
        }
    }
}

PAIR_INLINE void gradient_flush(pass_ctx *c, size_t i, const i_sums *si, const int dim)
{
    if (i >= c->no)
        return;
    if (c->continuity)
        c->o.drho[i] += si->drho;
    if (!c->isotropic)
        for (int k = 0; k < dim * dim; k++)
            c->o.S[k][i] += si->S[k];
    if (c->xsph > 0)
        for (int d = 0; d < dim; d++)
            c->o.xs[d][i] += si->xs[d];
    if (c->two_step)
        for (int d = 0; d < dim; d++)
            c->o.q[d][i] += si->q[d];
}

/* The per-particle factors the force pass reads besides S: q/rho^2, the
 * artificial stress R, p_coh/rhoH^2. */
static inline void finish_particle(const pass_ctx *c, particle_arrays *pa, size_t i,
                                   double inv_r2, int dim)
{
    if (c->two_step)
        for (int d = 0; d < dim; d++)
            pa->q[d][i] *= inv_r2;
    if (c->as_eps > 0) {
        double ptot = pa->p[i] + pa->pc[i];
        pa->R[i] = ptot < 0 ? c->as_eps * (-ptot) * inv_r2 : 0.0;
    }
    if (c->cohesive)
        pa->pcr[i] = pa->pc[i] / (pa->rhoH[i] * pa->rhoH[i]);
}

/* From the velocity gradient G (held in S) to S/rho^2 with
 * S = -p I + eta (G + G^T) + (zeta - 2 eta/d) tr(G) I; q to q/rho^2. */
static void finish_stress(sph_sim *sim, const pass_ctx *c)
{
    particle_arrays *pa = &sim->pa;
    const int dim = sim->dim;
    const double eta = sim->par.eta, zeta = sim->par.zeta;
    const size_t no = sim->n_owned;
    if (c->isotropic) {
        /* S = -p I / rho^2: the tensor form's diagonal, computed the same way */
        PARALLEL_FOR(sim, no)
        for (size_t i = 0; i < no; i++) {
            double inv_r2 = 1.0 / (pa->rho[i] * pa->rho[i]);
            pa->S[0][i] = -pa->p[i] * inv_r2;
            finish_particle(c, pa, i, inv_r2, dim);
        }
        return;
    }
    PARALLEL_FOR(sim, no)
    for (size_t i = 0; i < no; i++) {
        double G[9], tr = 0.0;
        for (int k = 0; k < dim * dim; k++)
            G[k] = pa->S[k][i];
        for (int k = 0; k < dim; k++)
            tr += G[k * dim + k];
        double inv_r2 = 1.0 / (pa->rho[i] * pa->rho[i]);
        for (int k = 0; k < dim; k++)
            for (int l = 0; l < dim; l++) {
                double s = eta * (G[k * dim + l] + G[l * dim + k]);
                if (k == l)
                    s += (zeta - 2.0 * eta / dim) * tr - pa->p[i];
                pa->S[k * dim + l][i] = s * inv_r2;
            }
        finish_particle(c, pa, i, inv_r2, dim);
    }
}

/* ---- pass 3: momentum and energy ----------------------------------------- */

/* near: the pair is from the near list (r < r_h), else from the far list
 * (r_h <= r < r_H: cohesion only); a compile-time constant. */
PAIR_INLINE void force_pair(pass_ctx *c, size_t i, size_t j, i_sums *si, const int dim,
                            const int near)
{
    double dx[3];
    double r2 = pair_r2(c, i, j, dx, dim);
    if (r2 == 0.0)
        return;
    particle_arrays *pa = c->pa;
    const int aj = j < c->no;
    const double mi = pa->m[i], mj = pa->m[j];
    double r = sqrt(r2), du[3];
    for (int d = 0; d < dim; d++)
        du[d] = pa->v[d][i] - pa->v[d][j];
    /* per unit partner mass: acc; the work terms of de are symmetric in a and
     * b (de_b gets the same sign), the heat terms antisymmetric */
    double acc[3] = {0, 0, 0}, work = 0.0, heat = 0.0;
    if (near) {
        double w, dw;
        kernel_sampled_eval(c->wh, r, &w, &dw);
        double f = dw / r, g[3], Tg[3];
        for (int d = 0; d < dim; d++)
            g[d] = f * dx[d];
        if (c->isotropic) {
            double P = pa->S[0][i] + pa->S[0][j];
            for (int k = 0; k < dim; k++)
                Tg[k] = P * g[k];
        } else {
            for (int k = 0; k < dim; k++) {
                double s = 0.0;
                for (int l = 0; l < dim; l++)
                    s += (pa->S[k * dim + l][i] + pa->S[k * dim + l][j]) * g[l];
                Tg[k] = s;
            }
        }
        if (c->as_eps > 0) {
            double fab = pow(w * c->as_inv_wdx, c->as_n);
            double rr = (pa->R[i] + pa->R[j]) * fab;
            for (int k = 0; k < dim; k++)
                Tg[k] -= rr * g[k];
        }
        if (c->av) {
            /* Monaghan (1992): Pi_ab = (-alpha cbar mu + beta mu^2)/rhobar for
             * approaching pairs, acting like an extra pressure Pi/2 on both */
            double ur = 0.0;
            for (int d = 0; d < dim; d++)
                ur += du[d] * dx[d];
            if (ur < 0.0) {
                double mu = c->h * ur / (r2 + 0.01 * c->h * c->h);
                double cbar = 0.5 * (pa->cs[i] + pa->cs[j]);
                double rhobar = 0.5 * (pa->rho[i] + pa->rho[j]);
                double pi_ab = (-c->av_alpha * cbar * mu + c->av_beta * mu * mu) / rhobar;
                for (int k = 0; k < dim; k++)
                    Tg[k] -= pi_ab * g[k];
            }
        }
        double tu = 0.0;
        for (int k = 0; k < dim; k++) {
            acc[k] += Tg[k];
            tu += du[k] * Tg[k];
        }
        work -= 0.5 * tu;
        if (c->single_step) {
            /* Cleary & Monaghan: 4 k_a k_b/(k_a + k_b) = 2 kappa for uniform
             * kappa; r_ab . g = f r^2 */
            double hq = 2.0 * c->kappa * (pa->T[i] - pa->T[j]) * f * r2 /
                        ((r2 + c->heat_eps_h2) * pa->rho[i] * pa->rho[j]);
            heat += hq;
        }
        if (c->ac_alpha > 0) {
            /* Price (2008): de_a = sum m_b alpha_u v_sig (e_a - e_b)/rhobar dW/dr,
             * v_sig = sqrt(|p_a - p_b| / rhobar); antisymmetric, conserves E */
            double rhobar = 0.5 * (pa->rho[i] + pa->rho[j]);
            double vsig = sqrt(fabs((pa->p[i] + pa->pc[i]) - (pa->p[j] + pa->pc[j])) / rhobar);
            heat += c->ac_alpha * vsig * (pa->e[i] - pa->e[j]) * dw / rhobar;
        }
        if (c->two_step) {
            double qg = 0.0;
            for (int d = 0; d < dim; d++)
                qg += (pa->q[d][i] + pa->q[d][j]) * g[d];
            heat -= qg;
        }
    }
    if (c->cohesive && r2 < c->r2H) {
        double w, dw;
        kernel_sampled_eval(c->wH, r, &w, &dw);
        double f = dw / r;
        double C = pa->pcr[i] + pa->pcr[j];
        double ug = 0.0;
        for (int d = 0; d < dim; d++) {
            double gH = f * dx[d];
            acc[d] -= C * gH;
            ug += du[d] * gH;
        }
        work += 0.5 * C * ug;
    }
    /* a gets +m_b acc, b gets -m_a acc (grad_b W_ba = -g); the energy term is
     * symmetric in a and b */
    for (int d = 0; d < dim; d++)
        si->a[d] += mj * acc[d];
    si->de += mj * (work + heat);
    if (aj) {
        for (int d = 0; d < dim; d++)
            c->o.a[d][j] -= mi * acc[d];
        c->o.de[j] += mi * (work - heat);
    }
}

PAIR_INLINE void force_flush(pass_ctx *c, size_t i, const i_sums *si, const int dim)
{
    if (i >= c->no)
        return;
    for (int d = 0; d < dim; d++)
        c->o.a[d][i] += si->a[d];
    c->o.de[i] += si->de;
}

/* ---- pass execution: serial or OpenMP threads ------------------------------ */

/* The output arrays a pass of this kind writes (pointers into o). */
static int pass_fields(const pass_ctx *c, pass_kind kind, pass_out *o, double **f[])
{
    int n = 0;
    if (kind == PASS_DENSITY) {
        f[n++] = &o->rhoH;
        f[n++] = &o->nnb;
        if (c->summation || c->fused_continuity) f[n++] = &o->drho;
        if (c->normalized) f[n++] = &o->wsum;
        if (c->fused_continuity && c->xsph > 0)
            for (int d = 0; d < c->dim; d++) f[n++] = &o->xs[d];
    } else if (kind == PASS_GRADIENT) {
        if (c->continuity) f[n++] = &o->drho;
        if (!c->isotropic)
            for (int k = 0; k < c->dim * c->dim; k++) f[n++] = &o->S[k];
        if (c->two_step)
            for (int d = 0; d < c->dim; d++) f[n++] = &o->q[d];
        if (c->xsph > 0)
            for (int d = 0; d < c->dim; d++) f[n++] = &o->xs[d];
    } else {
        for (int d = 0; d < c->dim; d++) f[n++] = &o->a[d];
        f[n++] = &o->de;
    }
    return n;
}

/* The pair bodies with the dimension as a compile-time constant: the loops
 * over components unroll. */
#define gradient_pair_1(c, i, j, si) gradient_pair(c, i, j, si, 1)
#define gradient_pair_2(c, i, j, si) gradient_pair(c, i, j, si, 2)
#define gradient_pair_3(c, i, j, si) gradient_pair(c, i, j, si, 3)
#define force_pair_1(c, i, j, si) force_pair(c, i, j, si, 1, 1)
#define force_pair_2(c, i, j, si) force_pair(c, i, j, si, 2, 1)
#define force_pair_3(c, i, j, si) force_pair(c, i, j, si, 3, 1)
#define force_far_pair_1(c, i, j, si) force_pair(c, i, j, si, 1, 0)
#define force_far_pair_2(c, i, j, si) force_pair(c, i, j, si, 2, 0)
#define force_far_pair_3(c, i, j, si) force_pair(c, i, j, si, 3, 0)

/* The density pass over cells c0 .. c1 - 1: for each particle, the
 * candidates of its own cell (after it) and of the forward neighbour cells
 * (GRID_CELL_PAIRS' order) are scanned in chunks of contiguous sorted
 * positions; the scan keeps the slots closer than r_max without a branch
 * (most candidates are beyond r_max, and a data-dependent branch there
 * mispredicts), then density_pair runs on the kept ones in the same order. */
#define SCAN_CHUNK 64

PAIR_INLINE size_t scan_candidates(const neighbour_grid *g, const double xi[3], size_t w0,
                                   size_t w1, double r2max, uint32_t *slot, double *r2,
                                   const int dim)
{
    size_t n = 0;
    for (size_t w = w0; w < w1; w++) {
        double s = 0.0;
        for (int d = 0; d < dim; d++) {
            double dx = xi[d] - g->sx[d][w];
            s += dx * dx;
        }
        slot[n] = (uint32_t)w;
        r2[n] = s;
        n += s < r2max;
    }
    return n;
}

PAIR_INLINE void density_range(const neighbour_grid *g, pass_ctx *c, size_t i,
                               const double xi[3], size_t w0, size_t w1, i_sums *si,
                               const int dim)
{
    uint32_t slot[SCAN_CHUNK];
    double r2[SCAN_CHUNK];
    for (size_t a = w0; a < w1; a += SCAN_CHUNK) {
        size_t b = a + SCAN_CHUNK < w1 ? a + SCAN_CHUNK : w1;
        size_t n = scan_candidates(g, xi, a, b, c->r2max, slot, r2, dim);
        for (size_t k = 0; k < n; k++) {
            size_t j = g->order[slot[k]];
            if (i < c->no || j < c->no) /* halo-halo pairs serve no owned particle */
                density_pair(c, i, j, r2[k], si, dim);
        }
    }
}

PAIR_INLINE void density_cells(const neighbour_grid *g, pass_ctx *shared, size_t c0,
                               size_t c1, const int dim)
{
    /* A private copy whose address never escapes (every use is inlined):
     * the compiler may keep its fields in registers, where a store through
     * a double * could otherwise alias c->min_r2 or any other double of
     * the context and force reloads in the inner loops. */
    pass_ctx local = *shared, *c = &local;
    /* The same for the two lists this thread pushes to: the lists of all
     * threads lie side by side in sph_sim, and pushing through them there
     * would bounce their cache lines between the cores on every pair
     * (false sharing: it made the density pass as slow on 2 threads as on
     * 1). */
    pair_list near = *shared->list, far = *shared->far;
    local.list = &near;
    local.far = &far;
    for (size_t cell = c0; cell < c1; cell++) {
        const size_t b0 = g->cell_start[cell], b1 = g->cell_start[cell + 1];
        const size_t *nbr = g->cell_nbr + cell * SPH_HALF_STENCIL_MAX;
        for (size_t u = b0; u < b1; u++) {
            const size_t i = g->order[u];
            double xi[3];
            for (int d = 0; d < dim; d++)
                xi[d] = g->sx[d][u];
            i_sums si = {0};
            density_range(g, c, i, xi, u + 1, b1, &si, dim);
            for (int s = 0; s < g->cell_nnbr[cell]; s++)
                density_range(g, c, i, xi, g->cell_start[nbr[s]], g->cell_start[nbr[s] + 1],
                              &si, dim);
            density_flush(c, i, &si, dim);
        }
    }
    shared->min_r2 = local.min_r2;      /* what the pass changes besides arrays */
    shared->min_i = local.min_i;
    shared->min_j = local.min_j;
    shared->list_failed = local.list_failed;
    *shared->list = near;
    *shared->far = far;
}

#define DEFINE_DENSITY_PASS(NAME, DIM)                                           \
    static void NAME(const neighbour_grid *g, pass_ctx *c, size_t c0, size_t c1) \
    {                                                                            \
        density_cells(g, c, c0, c1, DIM);                                        \
    }
DEFINE_DENSITY_PASS(density_cells_1, 1)
DEFINE_DENSITY_PASS(density_cells_2, 2)
DEFINE_DENSITY_PASS(density_cells_3, 3)

/* A list pass: runs of pairs sharing i (the density pass records each
 * particle's pairs in a row), i's sums flushed once per run.  (A private
 * context copy, as in density_cells: these passes change nothing in it but
 * arrays it points to.) */
#define DEFINE_LIST_PASS(NAME, PAIR, FLUSH, DIM)                                 \
    static void NAME(pass_ctx *shared, const pair_list *l)                       \
    {                                                                            \
        pass_ctx local = *shared, *c = &local;                                   \
        const uint32_t *ij = l->ij;                                              \
        const size_t n = l->n;                                                   \
        size_t k = 0;                                                            \
        while (k < n) {                                                          \
            const size_t i = ij[2 * k];                                          \
            i_sums si = {0};                                                     \
            do {                                                                 \
                PAIR(c, i, ij[2 * k + 1], &si);                                  \
                k++;                                                             \
            } while (k < n && ij[2 * k] == i);                                   \
            FLUSH(c, i, &si, DIM);                                               \
        }                                                                        \
    }
DEFINE_LIST_PASS(gradient_list_1, gradient_pair_1, gradient_flush, 1)
DEFINE_LIST_PASS(gradient_list_2, gradient_pair_2, gradient_flush, 2)
DEFINE_LIST_PASS(gradient_list_3, gradient_pair_3, gradient_flush, 3)
DEFINE_LIST_PASS(force_list_1, force_pair_1, force_flush, 1)
DEFINE_LIST_PASS(force_list_2, force_pair_2, force_flush, 2)
DEFINE_LIST_PASS(force_list_3, force_pair_3, force_flush, 3)
DEFINE_LIST_PASS(force_far_list_1, force_far_pair_1, force_flush, 1)
DEFINE_LIST_PASS(force_far_list_2, force_far_pair_2, force_flush, 2)
DEFINE_LIST_PASS(force_far_list_3, force_far_pair_3, force_flush, 3)

typedef void (*list_pass)(pass_ctx *, const pair_list *);
typedef void (*cell_range_pass)(const neighbour_grid *, pass_ctx *, size_t, size_t);
static const cell_range_pass density_passes[3] = {density_cells_1, density_cells_2,
                                                  density_cells_3};
static const list_pass gradient_passes[3] = {gradient_list_1, gradient_list_2, gradient_list_3};
static const list_pass force_passes[3] = {force_list_1, force_list_2, force_list_3};
static const list_pass force_far_passes[3] = {force_far_list_1, force_far_list_2,
                                              force_far_list_3};

/* The density pass walks cells c0..c1 and records the interacting pairs;
 * the later passes walk that record (the same pairs in the same order). */
static void serial_pass(const neighbour_grid *g, pass_ctx *c, pass_kind kind, size_t c0,
                        size_t c1)
{
    const int d = c->dim - 1;
    if (kind == PASS_DENSITY) {
        c->list->n = 0;
        c->far->n = 0;
        density_passes[d](g, c, c0, c1);
    } else if (kind == PASS_GRADIENT) {
        gradient_passes[d](c, c->list);          /* the far pairs have no gradient */
    } else {
        force_passes[d](c, c->list);
        force_far_passes[d](c, c->far);
    }
}

int sim_thread_count(const sph_sim *sim)
{
#ifdef _OPENMP
    int t = (int)sim->par.threads;
    return t > 0 ? t : omp_get_max_threads();
#else
    (void)sim;
    return 1;
#endif
}

static void run_pass(sph_sim *sim, pass_ctx *c, pass_kind kind)
{
    const neighbour_grid *g = &sim->grid;
    const int nt = c->nt;
    if (nt <= 1) {
        c->list = &sim->pairs[0];
        c->far = &sim->pairs_far[0];
        serial_pass(g, c, kind, 0, g->ncells);
        return;
    }
#ifdef _OPENMP
    double **fields[24];
    int nf = pass_fields(c, kind, &c->o, fields);
    const size_t no = sim->n_owned;
    double min_r2[SPH_MAX_THREADS];
    size_t min_i[SPH_MAX_THREADS], min_j[SPH_MAX_THREADS];
#pragma omp parallel num_threads(nt)
    {
        int t = omp_get_thread_num();
        pass_ctx lc = *c;
        lc.list = &sim->pairs[t];
        lc.far = &sim->pairs_far[t];
        if (t > 0) {
            double **mine[24];
            pass_fields(&lc, kind, &lc.o, mine);
            for (int k = 0; k < nf; k++) {
                *mine[k] = sim->thread_buf[t - 1] + (size_t)k * no;
                memset(*mine[k], 0, no * sizeof(double));
            }
        }
        /* contiguous blocks of cells per thread: a fixed partition */
        size_t per = (g->ncells + (size_t)nt - 1) / (size_t)nt;
        size_t c0 = (size_t)t * per, c1 = c0 + per < g->ncells ? c0 + per : g->ncells;
        if (kind == PASS_DENSITY)
            lc.list->n = lc.far->n = 0;
        if (c0 < c1)
            serial_pass(g, &lc, kind, c0, c1);
        min_r2[t] = lc.min_r2;
        min_i[t] = lc.min_i;
        min_j[t] = lc.min_j;
        if (lc.list_failed) {
#pragma omp atomic write
            c->list_failed = 1;
        }
#pragma omp barrier
        /* reduce in thread order, in parallel over particles */
#pragma omp for schedule(static)
        for (size_t i = 0; i < no; i++)
            for (int tt = 1; tt < nt; tt++)
                for (int k = 0; k < nf; k++)
                    (*fields[k])[i] += sim->thread_buf[tt - 1][(size_t)k * no + i];
    }
    for (int t = 0; t < nt; t++)
        if (min_r2[t] < c->min_r2) {
            c->min_r2 = min_r2[t];
            c->min_i = min_i[t];
            c->min_j = min_j[t];
        }
#endif
}

/* ---- driver -------------------------------------------------------------- */

static double interaction_radius(const sph_sim *sim)
{
    return sqrt(fmax(sim->wh.radius2, sim->eos->cohesive ? sim->wH.radius2 : 0.0));
}

/* Halos and the cell lists over owned + halo particles. */
static int neighbours_update(sph_sim *sim)
{
    char err[256];
    int rc = halos_build(sim);
    if (rc)
        return rc;
    if (sim->n_total > UINT32_MAX) /* pair lists hold 32-bit indices */
        return sim_fail(sim, SPH_ERR_DOMAIN, "%zu particles with halos exceed 2^32 - 1",
                        sim->n_total);
    sim->grid.threads = loop_threads(sim, sim->n_total);
    rc = grid_build(&sim->grid, sim->dim, sim->n_total, sim->pa.x, interaction_radius(sim),
                    err, sizeof err);
    if (rc == SPH_ERR_NOMEM)
        return sim_fail(sim, rc, "step %ld: out of memory for the neighbour grid", sim->step);
    if (rc)
        return sim_fail(sim, rc, "step %ld: %s", sim->step, err);
    return SPH_OK;
}

int rates_resort(sph_sim *sim)
{
    int rc = neighbours_update(sim);
    if (rc)
        return rc;
    size_t *perm = sim->grid.tmp_idx; /* grid scratch, free until next build */
    grid_owned_order(&sim->grid, sim->n_owned, perm);
    return particles_permute(sim, perm);
}

int rates_density(sph_sim *sim, int force_summation)
{
    int rc = neighbours_update(sim);
    if (rc)
        return rc;
    pass_ctx c;
    ctx_init(&c, sim);
    pass_density(sim, &c, force_summation);
    if (c.list_failed)
        return sim_fail(sim, SPH_ERR_NOMEM, "out of memory for the pair list");
    return SPH_OK;
}

int rates_compute(sph_sim *sim)
{
    int rc = neighbours_update(sim);
    if (rc)
        return rc;
    particle_arrays *pa = &sim->pa;
    const size_t no = sim->n_owned;
    const int dim = sim->dim;
    pass_ctx c;
    ctx_init(&c, sim);

    pass_density(sim, &c, 0);
    if (c.list_failed)
        return sim_fail(sim, SPH_ERR_NOMEM, "step %ld: out of memory for the pair list",
                        sim->step);
    if (c.summation)
        halos_copy(sim, pa->rho);
    halos_copy(sim, pa->rhoH);
    /* summation density is only known now: check it before the EOS */
    if (c.summation && (rc = state_check(sim, 0)))
        return rc;
    rc = eos_update(sim);
    if (rc)
        return rc;
    halos_copy(sim, pa->T);

    double *zero[16];
    int nz = 0;
    if (!c.isotropic)
        for (int k = 0; k < dim * dim; k++)
            zero[nz++] = pa->S[k];
    for (int d = 0; d < dim; d++) {
        zero[nz++] = pa->q[d];
        if (!c.fused_continuity) /* else summed by the density pass */
            zero[nz++] = pa->xs[d];
    }
    if (c.continuity && !c.fused_continuity)
        zero[nz++] = pa->drho;
    parallel_zero(sim, zero, nz, no);
    if (!c.fused_continuity)
        run_pass(sim, &c, PASS_GRADIENT);
    finish_stress(sim, &c);
    for (int k = 0; k < (c.isotropic ? 1 : dim * dim); k++)
        halos_copy(sim, pa->S[k]);
    if (c.two_step)
        for (int d = 0; d < dim; d++)
            halos_copy(sim, pa->q[d]);
    if (c.cohesive)
        halos_copy(sim, pa->pcr);
    if (c.ac_alpha > 0) /* a partner's p_coh (zero without cohesion): conductivity only */
        halos_copy(sim, pa->pc);
    if (c.as_eps > 0)
        halos_copy(sim, pa->R);
    if (c.av)
        halos_copy(sim, pa->cs);
    if (c.ac_alpha > 0)
        halos_copy(sim, pa->p);

    nz = 0;
    for (int d = 0; d < dim; d++)
        zero[nz++] = pa->a[d];
    zero[nz++] = pa->de;
    parallel_zero(sim, zero, nz, no);
    run_pass(sim, &c, PASS_FORCE);
    for (int d = 0; d < dim; d++)
        if (sim->par.g[d] != 0.0)
            for (size_t i = 0; i < no; i++)
                pa->a[d][i] += sim->par.g[d];
    return SPH_OK;
}
