/*
 * ideal_gas.c - the calorically perfect ideal gas per unit mass:
 *
 *     p = rho k T,     e = k T / (gamma - 1),     c^2 = gamma k T.
 *
 * No attraction, so no cohesive slot (the long-range pass is skipped) and
 * no density limit.  A reference for tests and for gas-phase cases.
 */
#include <math.h>
#include <stddef.h>

#include "sph/sph_plugin.h"

enum { IG_GAMMA, IG_K, IG_NPARAMS };

static const char *const ig_names[IG_NPARAMS] = {"gamma", "k"};
static const double ig_defaults[IG_NPARAMS] = {1.4, 1.0};
/* gamma > 1 strictly: e = k T / (gamma - 1) divides by gamma - 1. */
static const double ig_min[IG_NPARAMS] = {1.0000001, 1e-12};
static const double ig_max[IG_NPARAMS] = {10.0, 1e6};

static int ig_pressure(const sph_eos_type *eos, const double *params,
                       size_t n, const double *rho, const double *T,
                       double *p, double *c)
{
    const double gamma = params[IG_GAMMA], k = params[IG_K];
    size_t i;
    (void)eos;
    for (i = 0; i < n; i++) {
        double pi = rho[i] * k * T[i];
        if (!isfinite(pi))
            return 1;
        p[i] = pi;
        if (c) {
            double c2 = gamma * k * T[i];
            /* T <= 0 has no real sound speed. */
            if (!(c2 > 0.0) || !isfinite(c2))
                return 1;
            c[i] = sqrt(c2);
        }
    }
    return 0;
}

static int ig_temperature(const sph_eos_type *eos, const double *params,
                          size_t n, const double *rho, const double *e,
                          double *T)
{
    const double gamma = params[IG_GAMMA], k = params[IG_K];
    size_t i;
    (void)eos;
    (void)rho; /* the caloric EOS of an ideal gas does not depend on rho */
    for (i = 0; i < n; i++) {
        double Ti = (gamma - 1.0) * e[i] / k;
        if (!isfinite(Ti))
            return 1;
        T[i] = Ti;
    }
    return 0;
}

static int ig_energy(const sph_eos_type *eos, const double *params, size_t n,
                     const double *rho, const double *T, double *e)
{
    const double gamma = params[IG_GAMMA], k = params[IG_K];
    size_t i;
    (void)eos;
    (void)rho;
    for (i = 0; i < n; i++) {
        double ei = k * T[i] / (gamma - 1.0);
        if (!isfinite(ei))
            return 1;
        e[i] = ei;
    }
    return 0;
}

const sph_eos_type sph_eos_ideal_gas = {
    SPH_EOS_TABLE_VERSION,
    "ideal_gas",
    "ideal gas per unit mass: p = rho k T, e = k T/(gamma - 1), "
    "c^2 = gamma k T; no cohesion",
    IG_NPARAMS,
    ig_names,
    ig_defaults,
    ig_min,
    ig_max,
    ig_pressure,
    ig_temperature,
    ig_energy,
    NULL,
    NULL,
    NULL,
};
