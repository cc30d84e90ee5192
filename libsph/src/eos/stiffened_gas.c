/*
 * stiffened_gas.c - the stiffened gas (Harlow & Amsden 1971; Le Metayer,
 * Massoni & Saurel 2004) per unit mass:
 *
 *     p   = (gamma - 1) rho e - gamma p_inf,
 *     e   = cv T + p_inf / rho,
 *  so p   = (gamma - 1) rho cv T - p_inf,
 *     c^2 = gamma (p + p_inf) / rho = gamma (gamma - 1) cv T.
 *
 * The caloric relation is the one the thermal EOS implies: for
 * p(rho, T) = (gamma - 1) rho cv T - p_inf, the identity
 * (de/dv)_T = T (dp/dT)_v - p (v = 1/rho) gives (de/dv)_T = p_inf, so
 * e = cv T + p_inf v up to a constant (the reference energy q of Le Metayer
 * et al., taken as 0).  Inverted: T = (e - p_inf / rho) / cv.  The sound
 * speed is the isentropic one, c^2 = (dp/drho)_s, of this pair; it is
 * evaluated as gamma (gamma - 1) cv T, the same number without the
 * cancellation of p + p_inf.  p_inf = 0 is the ideal gas with k = (gamma -
 * 1) cv.
 *
 * No attraction in the cohesive sense (p_inf is a constant, not a pair
 * force), so no cohesive slot and no density limit.  Every function fails
 * on rho <= 0 or non-finite input or output; pressure with c also fails for
 * T <= 0, where no real sound speed exists.
 */
#include <math.h>
#include <stddef.h>

#include "sph/sph_plugin.h"

enum { SG_GAMMA, SG_PINF, SG_CV, SG_NPARAMS };

static const char *const sg_names[SG_NPARAMS] = {"gamma", "p_inf", "cv"};
/* gamma = 4.4 is the usual value for water (p_inf = 6e8 Pa in SI). */
static const double sg_defaults[SG_NPARAMS] = {4.4, 0.0, 1.0};
/* gamma > 1 strictly, as for the ideal gas. */
static const double sg_min[SG_NPARAMS] = {1.0000001, 0.0, 1e-12};
static const double sg_max[SG_NPARAMS] = {20.0, 1e12, 1e12};

static int sg_density_ok(double rho)
{
    return isfinite(rho) && rho > 0.0;
}

static int sg_pressure(const sph_eos_type *eos, const double *params,
                       size_t n, const double *rho, const double *T,
                       double *p, double *c)
{
    const double gamma = params[SG_GAMMA], p_inf = params[SG_PINF];
    const double cv = params[SG_CV];
    size_t i;
    (void)eos;
    for (i = 0; i < n; i++) {
        double pi;
        if (!sg_density_ok(rho[i]) || !isfinite(T[i]))
            return 1;
        pi = (gamma - 1.0) * rho[i] * cv * T[i] - p_inf;
        if (!isfinite(pi))
            return 1;
        p[i] = pi;
        if (c) {
            double c2 = gamma * (gamma - 1.0) * cv * T[i];
            if (!(c2 > 0.0) || !isfinite(c2))
                return 1;
            c[i] = sqrt(c2);
        }
    }
    return 0;
}

static int sg_temperature(const sph_eos_type *eos, const double *params,
                          size_t n, const double *rho, const double *e,
                          double *T)
{
    const double p_inf = params[SG_PINF], cv = params[SG_CV];
    size_t i;
    (void)eos;
    for (i = 0; i < n; i++) {
        double Ti;
        if (!sg_density_ok(rho[i]) || !isfinite(e[i]))
            return 1;
        Ti = (e[i] - p_inf / rho[i]) / cv;
        if (!isfinite(Ti))
            return 1;
        T[i] = Ti;
    }
    return 0;
}

static int sg_energy(const sph_eos_type *eos, const double *params, size_t n,
                     const double *rho, const double *T, double *e)
{
    const double p_inf = params[SG_PINF], cv = params[SG_CV];
    size_t i;
    (void)eos;
    for (i = 0; i < n; i++) {
        double ei;
        if (!sg_density_ok(rho[i]) || !isfinite(T[i]))
            return 1;
        ei = cv * T[i] + p_inf / rho[i];
        if (!isfinite(ei))
            return 1;
        e[i] = ei;
    }
    return 0;
}

const sph_eos_type sph_eos_stiffened_gas = {
    SPH_EOS_TABLE_VERSION,
    "stiffened_gas",
    "stiffened gas per unit mass: p = (gamma - 1) rho e - gamma p_inf, "
    "e = cv T + p_inf/rho, c^2 = gamma (p + p_inf)/rho; no cohesion",
    SG_NPARAMS,
    sg_names,
    sg_defaults,
    sg_min,
    sg_max,
    sg_pressure,
    sg_temperature,
    sg_energy,
    NULL,
    NULL,
    NULL,
};
