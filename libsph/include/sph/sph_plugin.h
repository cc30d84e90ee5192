/*
 * sph_plugin.h - the kernel and equation-of-state function tables, for table
 * authors.  Built-in tables and user tables have the same type.
 *
 * Like GSL's gsl_rng_type, a table is a static const struct of a name,
 * sizes and function pointers; like SQLite's sqlite3_io_methods it starts
 * with a version so that slots can be appended without breaking old tables.
 *
 * libsph never calls a kernel function per pair: it samples f and f' once
 * per simulation into a table (exact for piecewise-cubic kernels) and
 * evaluates that inline.  EOS functions work on whole arrays.
 */
#ifndef SPH_PLUGIN_H
#define SPH_PLUGIN_H

#include "sph.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SPH_KERNEL_TABLE_VERSION 1
#define SPH_EOS_TABLE_VERSION 1
#define SPH_EOS_MAX_PARAMS 8

/* W(r, h) = norm[dim-1] / h^dim * f(r / h), zero for r >= support * h. */
struct sph_kernel_type {
    int version;               /* SPH_KERNEL_TABLE_VERSION                 */
    const char *name;          /* registry key, [a-z0-9_]+                 */
    const char *description;
    double support;            /* kappa_s: f(R) = 0 for R >= support       */
    double norm[3];            /* alpha_d for dim = 1, 2, 3                */
    double (*f)(double R);
    double (*df)(double R);    /* f'(R)                                    */
    double (*d2f)(double R);   /* f''(R); may be NULL (then by differences) */
    const void *user;          /* for the table author; unused by libsph   */
};

/*
 * An EOS per unit mass.  params holds the values of param_names (in that
 * order) as set on the simulation.  Every function works on n particles and
 * returns 0 on success, non-zero on failure (the run then stops with
 * SPH_ERR_CALLBACK and the message names the EOS).
 *
 *   pressure:    p (short-range part) and adiabatic sound speed c from
 *                density rho and temperature T; c may be NULL.
 *   temperature: T from rho and specific internal energy e (caloric EOS).
 *   energy:      e from rho and T.
 *   cohesive:    optional (NULL for none): the long-range pressure from the
 *                long-smoothing-length density rhoH, e.g. -a rhoH^2 for vdw.
 *                The total pressure is pressure + cohesive.
 *   max_density: optional (NULL for none): a density the fluid must stay
 *                below (1/b for vdw); reaching it stops the run.
 */
struct sph_eos_type {
    int version;                         /* SPH_EOS_TABLE_VERSION          */
    const char *name;
    const char *description;
    int nparams;                         /* <= SPH_EOS_MAX_PARAMS          */
    const char *const *param_names;
    const double *param_defaults;
    const double *param_min;             /* valid ranges (inclusive)       */
    const double *param_max;
    int (*pressure)(const sph_eos_type *eos, const double *params, size_t n,
                    const double *rho, const double *T, double *p, double *c);
    int (*temperature)(const sph_eos_type *eos, const double *params, size_t n,
                       const double *rho, const double *e, double *T);
    int (*energy)(const sph_eos_type *eos, const double *params, size_t n,
                  const double *rho, const double *T, double *e);
    int (*cohesive)(const sph_eos_type *eos, const double *params, size_t n,
                    const double *rhoH, double *p_coh);
    double (*max_density)(const sph_eos_type *eos, const double *params);
    void *user;                          /* for the table author           */
};

/* Register a table process-wide so that sph_set_kernel / sph_set_eos find
 * it by name.  The table must stay valid until the process ends.  Checked:
 * version, a unique name, support > 0, finite positive norms, non-NULL
 * f/df; for EOS tables the three required functions and parameter ranges
 * that contain the defaults.  At most 64 user tables of each kind. */
SPH_API int sph_kernel_register(const sph_kernel_type *kernel, char *err,
                                size_t errlen);
SPH_API int sph_eos_register(const sph_eos_type *eos, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif /* SPH_PLUGIN_H */
