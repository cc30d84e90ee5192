/*
 * sdpd_noise.h - thermal fluctuations of smoothed dissipative particle
 * dynamics (Espanol & Revenga, Phys. Rev. E 67 (2003) 026705), matched to
 * libsph's pair friction, the Morris viscosity (docs/method.md §9.6),
 * parameter sdpd_kB > 0 (0 = off):
 *
 *     F_ab = sqrt(2 k_B T_ab Gamma_ab / dt) xi_ab,
 *     Gamma_ab = -m_a m_b 2 eta (r . grad_a W_ab) / (rho_a rho_b (r^2 + 0.01 h^2)) >= 0,
 *     T_ab = 2 T_a T_b / (T_a + T_b),
 *
 * the random force of the pair on a (-F_ab on b), xi_ab dim independent
 * standard normals.  Gamma_ab is the friction coefficient of the Morris
 * term (F_visc,a = -Gamma_ab u_ab), so the pair obeys the
 * fluctuation-dissipation theorem <F F^T> dt = 2 k_B T Gamma I exactly.
 *
 * xi_ab is a hash of (seed, step, the pair's lower id, its higher id):
 * the same from either side of the pair (the sign taken from which side
 * holds the lower id), so momentum is conserved pair by pair, and
 * independent of threads, MPI decomposition and particle order; a restart
 * continues the stream (the step is in the snapshot).  Only the rate
 * evaluation that advances the velocity by a full step carries it
 * (c->sdpd_dt > 0: leapfrog's one, midpoint's half-step one).
 *
 * Energy: the force's work, -1/2 F . u_ab on each side, comes through the
 * momentum flux like any other; the Ito term, the mean kinetic energy the
 * noise feeds in (d k_B T_ab Gamma_ab (1/m_a + 1/m_b) per unit time), is
 * taken out of e, so E is conserved up to the integrator's error.
 *
 * The heat conduction (single-step form, kappa > 0) is a dissipative pair
 * term too: m_a de_a = Lambda_ab (T_b - T_a), with
 *     Lambda_ab = -m_a m_b 2 kappa (r . grad_a W_ab) / (rho_a rho_b (r^2 + eps h^2)).
 * Its partner (term sdpd_heat) is a random energy exchange q_ab on a (-q_ab
 * on b) with <q q> dt = 2 k_B Lambda_ab T_a T_b, plus the drift
 * k_B Lambda_ab (T_b / C_a - T_a / C_b) (C = m c_v) that the dependence of
 * its amplitude on the energies brings (docs/method.md §9.6).
 */
#ifndef SPH_TERM_SDPD_NOISE_H
#define SPH_TERM_SDPD_NOISE_H

#include <math.h>
#include <stdint.h>
#include "physics/pass_ctx.h"

static inline int sdpd_noise_on(const pass_ctx *c) { return c->sdpd_dt > 0.0; }

/* splitmix64's finaliser (Steele, Lea & Flood 2014): a bijective mix of
 * 64 bits, the counter-based generator of the noise. */
static inline uint64_t sdpd_mix(uint64_t z)
{
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/* A uniform number in (0, 1] from 53 bits of a mix. */
static inline double sdpd_uniform(uint64_t z)
{
    return ((double)(z >> 11) + 1.0) * 0x1.0p-53;
}

/* The key of a pair's numbers at this step, the pair ordered (lower id,
 * higher id): the same from either side. */
static inline uint64_t sdpd_key(const pass_ctx *c, uint64_t lo, uint64_t hi)
{
    return sdpd_mix(sdpd_mix(sdpd_mix(sdpd_mix(c->sdpd_seed) ^ c->sdpd_step) ^ lo) ^ hi);
}

/* The key of pair (i, j) and the sign of i's side: +1 if i holds the
 * lower id (it gets +F, +q), else -1. */
static inline uint64_t sdpd_pair_key(const pass_ctx *c, size_t i, size_t j, double *sign)
{
    const uint64_t idi = (uint64_t)c->pa->id[i], idj = (uint64_t)c->pa->id[j];
    *sign = idi < idj ? 1.0 : -1.0;
    return sdpd_key(c, idi < idj ? idi : idj, idi < idj ? idj : idi);
}

/* n (<= 3) standard normals, Box-Muller on counters first, first + 1, ...
 * of a pair's key: 0..3 the random force, 4..5 the random heat. */
static inline void sdpd_normals(uint64_t key, uint64_t first, double xi[3], const int n)
{
    const double two_pi = 6.283185307179586476925286766559;
    for (int k = 0; k < n; k += 2) {
        const double u1 = sdpd_uniform(sdpd_mix(key + first + (uint64_t)k));
        const double u2 = sdpd_uniform(sdpd_mix(key + first + (uint64_t)k + 1u));
        const double rr = sqrt(-2.0 * log(u1));
        xi[k] = rr * cos(two_pi * u2);
        if (k + 1 < n)
            xi[k + 1] = rr * sin(two_pi * u2);
    }
}

PAIR_INLINE void sdpd_noise_flux(pass_ctx *c, const pair_geom *p, force_sums *fs,
                                 const int dim)
{
    const particle_arrays *pa = c->pa;
    const size_t i = p->i, j = p->j;
    /* the Morris term's s = -Gamma_ab / (m_a m_b) (<= 0) */
    const double s = 2.0 * c->eta * p->f * p->r2 /
                     (pa->rho[i] * pa->rho[j] * (p->r2 + 0.01 * c->h * c->h));
    if (!(s < 0.0))
        return;
    const double Ti = pa->T[i], Tj = pa->T[j];
    const double Tab = 2.0 * Ti * Tj / (Ti + Tj);
    const double mi = pa->m[i], mj = pa->m[j];
    double xi[3], sign;
    sdpd_normals(sdpd_pair_key(c, i, j, &sign), 0, xi, dim);
    /* F / (m_a m_b), with the sign of the side that holds the lower id */
    const double amp = sign * sqrt(-2.0 * c->sdpd_kB * Tab * s / (mi * mj * c->sdpd_dt));
    for (int k = 0; k < dim; k++)
        fs->flux[k] += amp * xi[k];
    /* the Ito term: m_a de_a + m_b de_b = 2 m_a m_b work (force_pair) must be
     * -dim k_B T_ab Gamma_ab (1/m_a + 1/m_b) */
    fs->work += dim * c->sdpd_kB * Tab * s * (mi + mj) / (2.0 * mi * mj);
}

static inline int sdpd_heat_on(const pass_ctx *c) { return c->sdpd_dt > 0.0 && c->single_step; }

PAIR_INLINE void sdpd_heat_heat(pass_ctx *c, const pair_geom *p, force_sums *fs, const int dim)
{
    (void)dim;
    const particle_arrays *pa = c->pa;
    const size_t i = p->i, j = p->j;
    /* heat_single_step's pair factor: -Lambda_ab / (m_a m_b) (<= 0) */
    const double s = 2.0 * c->kappa * p->f * p->r2 /
                     ((p->r2 + c->heat_eps_h2) * pa->rho[i] * pa->rho[j]);
    if (!(s < 0.0))
        return;
    const double Ti = pa->T[i], Tj = pa->T[j], mi = pa->m[i], mj = pa->m[j];
    double z[3], sign;
    sdpd_normals(sdpd_pair_key(c, i, j, &sign), 4, z, 1);
    /* q_ab / (m_a m_b), the sign of the side that holds the lower id; heat
     * is added to a as m_b heat and taken from b as m_a heat (force_pair) */
    const double q = sign * sqrt(-2.0 * c->sdpd_kB * Ti * Tj * s / (mi * mj * c->sdpd_dt)) * z[0];
    /* the drift k_B Lambda (T_b / C_a - T_a / C_b), C = m c_v */
    const double drift = -c->sdpd_kB * s * (Tj / (mi * c->sdpd_cv) - Ti / (mj * c->sdpd_cv));
    fs->heat += q + drift;
}

#endif
