/*
 * vdw.c - the van der Waals fluid in reduced units, per unit mass
 * (docs/method.md §1.2, §3.1):
 *
 *     p = rho k T / (1 - b rho) - a rho^2,      e = k T - a rho.
 *
 * The pressure is split as Nugent & Posch do: the `pressure` slot returns
 * the short-range (repulsive) part rho k T / (1 - b rho), evaluated with the
 * short smoothing length h, and the `cohesive` slot the attractive part
 * -a rhoH^2, evaluated with the long-range density rhoH.  With rhoH = rho the
 * two add up to the unsplit EOS.
 *
 * Every function checks its results: a density at or beyond 1/b (where the
 * repulsive pressure diverges) or a non-finite result is reported as a
 * failure instead of being written into the particle arrays as NaN or Inf.
 */
#include <math.h>
#include <stddef.h>

#include "sph/sph_plugin.h"

enum { VDW_A, VDW_B, VDW_K, VDW_NPARAMS };

static const char *const vdw_names[VDW_NPARAMS] = {"a", "b", "k"};
/* Nugent & Posch's reference constants. */
static const double vdw_defaults[VDW_NPARAMS] = {2.0, 0.5, 1.0};
/* a = 0 and b = 0 are allowed (no attraction / point particles); k > 0
 * because T = (e + a rho) / k divides by it. */
static const double vdw_min[VDW_NPARAMS] = {0.0, 0.0, 1e-12};
static const double vdw_max[VDW_NPARAMS] = {1e6, 1e3, 1e6};

/* A density the EOS is defined at: finite, not negative, below 1/b.  Written
 * as b rho < 1 so that b = 0 (no excluded volume) needs no special case. */
static int vdw_density_ok(double b, double rho)
{
    return isfinite(rho) && rho >= 0.0 && b * rho < 1.0;
}

static int vdw_pressure(const sph_eos_type *eos, const double *params,
                        size_t n, const double *rho, const double *T,
                        double *p, double *c)
{
    const double a = params[VDW_A], b = params[VDW_B], k = params[VDW_K];
    size_t i;
    (void)eos;
    for (i = 0; i < n; i++) {
        double x, pi;
        if (!vdw_density_ok(b, rho[i]) || !isfinite(T[i]))
            return 1;
        x = 1.0 - b * rho[i];
        pi = rho[i] * k * T[i] / x;
        if (!isfinite(pi))
            return 1;
        p[i] = pi;
        if (c) {
            /* Adiabatic sound speed of the full EOS with c_v = k.  Inside
             * the spinodal the attractive term makes c^2 negative; the time
             * step still needs a signal speed there, so fall back to the
             * repulsive part alone (docs/method.md §1.2, §6.3). */
            double rep = 2.0 * k * T[i] / (x * x);
            double c2 = rep - 2.0 * a * rho[i];
            if (!(c2 > 0.0))
                c2 = rep;
            /* rep <= 0 only for T <= 0: no real sound speed exists. */
            if (!(c2 > 0.0) || !isfinite(c2))
                return 1;
            c[i] = sqrt(c2);
        }
    }
    return 0;
}

/* Caloric EOS inverted: T = (e + a rho) / k. */
static int vdw_temperature(const sph_eos_type *eos, const double *params,
                           size_t n, const double *rho, const double *e,
                           double *T)
{
    const double a = params[VDW_A], b = params[VDW_B], k = params[VDW_K];
    size_t i;
    (void)eos;
    for (i = 0; i < n; i++) {
        double Ti;
        if (!vdw_density_ok(b, rho[i]))
            return 1;
        Ti = (e[i] + a * rho[i]) / k;
        if (!isfinite(Ti))
            return 1;
        T[i] = Ti;
    }
    return 0;
}

/* Caloric EOS: e = k T - a rho (c_v = k). */
static int vdw_energy(const sph_eos_type *eos, const double *params,
                      size_t n, const double *rho, const double *T, double *e)
{
    const double a = params[VDW_A], b = params[VDW_B], k = params[VDW_K];
    size_t i;
    (void)eos;
    for (i = 0; i < n; i++) {
        double ei;
        if (!vdw_density_ok(b, rho[i]))
            return 1;
        ei = k * T[i] - a * rho[i];
        if (!isfinite(ei))
            return 1;
        e[i] = ei;
    }
    return 0;
}

/* The attractive part, from the long-range density: -a rhoH^2. */
static int vdw_cohesive(const sph_eos_type *eos, const double *params,
                        size_t n, const double *rhoH, double *p_coh)
{
    const double a = params[VDW_A];
    size_t i;
    (void)eos;
    for (i = 0; i < n; i++) {
        double pc = -a * rhoH[i] * rhoH[i];
        if (!isfinite(pc))
            return 1;
        p_coh[i] = pc;
    }
    return 0;
}

/* The repulsive pressure diverges at rho = 1/b; no limit for b = 0. */
static double vdw_max_density(const sph_eos_type *eos, const double *params)
{
    const double b = params[VDW_B];
    (void)eos;
    return b > 0.0 ? 1.0 / b : HUGE_VAL;
}

const sph_eos_type sph_eos_vdw = {
    SPH_EOS_TABLE_VERSION,
    "vdw",
    "van der Waals fluid per unit mass: p = rho k T/(1 - b rho) - a rho^2, "
    "e = k T - a rho; the attraction -a rho^2 is the long-range (cohesive) "
    "part, evaluated with the long smoothing length H",
    VDW_NPARAMS,
    vdw_names,
    vdw_defaults,
    vdw_min,
    vdw_max,
    vdw_pressure,
    vdw_temperature,
    vdw_energy,
    vdw_cohesive,
    vdw_max_density,
    NULL,
};
