/*
 * tait.c - the weakly compressible Tait equation (Monaghan 1994; Batchelor
 * 1967) per unit mass:
 *
 *     p   = B ((rho/rho0)^gamma - 1),      B = rho0 c0^2 / gamma,
 *     c^2 = dp/drho = c0^2 (rho/rho0)^(gamma - 1),
 *
 * so p(rho0) = 0 and c(rho0) = c0.  The pressure is barotropic: it does not
 * depend on T.  The caloric part is an isothermal stand-in that only gives
 * the integrator a well-defined temperature,
 *
 *     e = cv T,      T = e / cv,
 *
 * independent of rho (no compression energy is booked in e; since p ignores
 * T this does not feed back on the flow).  gamma = 1 is allowed: then
 * p = c0^2 (rho - rho0) and c = c0.  No attraction, so no cohesive slot, and
 * no density limit.
 *
 * Every function fails on rho <= 0 or non-finite input or output; a state
 * with no positive real sound speed (c^2 underflowing to 0) also fails.
 */
#include <math.h>
#include <stddef.h>

#include "sph/sph_plugin.h"

enum { TAIT_RHO0, TAIT_C0, TAIT_GAMMA, TAIT_CV, TAIT_NPARAMS };

static const char *const tait_names[TAIT_NPARAMS] = {"rho0", "c0", "gamma",
                                                     "cv"};
/* gamma = 7 for water (Monaghan 1994); c0 = 10 a typical "10 x the flow
 * speed" for unit velocities, giving density changes of about 1%. */
static const double tait_defaults[TAIT_NPARAMS] = {1.0, 10.0, 7.0, 1.0};
static const double tait_min[TAIT_NPARAMS] = {1e-12, 1e-12, 1.0, 1e-12};
static const double tait_max[TAIT_NPARAMS] = {1e12, 1e12, 20.0, 1e12};

static int tait_density_ok(double rho)
{
    return isfinite(rho) && rho > 0.0;
}

static int tait_pressure(const sph_eos_type *eos, const double *params,
                         size_t n, const double *rho, const double *T,
                         double *p, double *c)
{
    const double rho0 = params[TAIT_RHO0], c0 = params[TAIT_C0];
    const double gamma = params[TAIT_GAMMA];
    const double B = rho0 * c0 * c0 / gamma;
    size_t i;
    (void)eos;
    for (i = 0; i < n; i++) {
        double lx, pi;
        if (!tait_density_ok(rho[i]) || !isfinite(T[i]))
            return 1;
        lx = log(rho[i] / rho0);
        /* expm1 keeps p accurate near rho0, where (rho/rho0)^gamma - 1
         * cancels: weakly compressible flows live there. */
        pi = B * expm1(gamma * lx);
        if (!isfinite(pi))
            return 1;
        p[i] = pi;
        if (c) {
            double c2 = c0 * c0 * exp((gamma - 1.0) * lx);
            if (!(c2 > 0.0) || !isfinite(c2))
                return 1;
            c[i] = sqrt(c2);
        }
    }
    return 0;
}

static int tait_temperature(const sph_eos_type *eos, const double *params,
                            size_t n, const double *rho, const double *e,
                            double *T)
{
    const double cv = params[TAIT_CV];
    size_t i;
    (void)eos;
    for (i = 0; i < n; i++) {
        double Ti;
        if (!tait_density_ok(rho[i]) || !isfinite(e[i]))
            return 1;
        Ti = e[i] / cv;
        if (!isfinite(Ti))
            return 1;
        T[i] = Ti;
    }
    return 0;
}

static int tait_energy(const sph_eos_type *eos, const double *params,
                       size_t n, const double *rho, const double *T, double *e)
{
    const double cv = params[TAIT_CV];
    size_t i;
    (void)eos;
    for (i = 0; i < n; i++) {
        double ei;
        if (!tait_density_ok(rho[i]) || !isfinite(T[i]))
            return 1;
        ei = cv * T[i];
        if (!isfinite(ei))
            return 1;
        e[i] = ei;
    }
    return 0;
}

const sph_eos_type sph_eos_tait = {
    SPH_EOS_TABLE_VERSION,
    "tait",
    "weakly compressible Tait liquid: p = rho0 c0^2/gamma ((rho/rho0)^gamma "
    "- 1), c^2 = c0^2 (rho/rho0)^(gamma - 1); barotropic, e = cv T",
    TAIT_NPARAMS,
    tait_names,
    tait_defaults,
    tait_min,
    tait_max,
    tait_pressure,
    tait_temperature,
    tait_energy,
    NULL,
    NULL,
    NULL,
};
