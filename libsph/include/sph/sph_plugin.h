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

#define SPH_KERNEL_TABLE_VERSION 2
#define SPH_EOS_TABLE_VERSION 1
#define SPH_EOS_MAX_PARAMS 8

/*
 * W(r, h) = norm[dim-1] / h^dim * f(r / h), zero for r >= support * h.
 *
 * Version 2 appends f_ctx, df_ctx, d2f_ctx: the same functions, given the
 * table itself (so a table built at run time, such as a tabulated kernel,
 * can reach its data through `user`).  libsph calls a _ctx slot where it is
 * non-NULL and the plain slot otherwise; a version-2 table needs f or f_ctx
 * and df or df_ctx.  Version-1 tables (compiled against the older, shorter
 * struct) are still accepted; libsph never reads the _ctx slots of one.
 */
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
    /* version 2: preferred over f, df, d2f where non-NULL */
    double (*f_ctx)(const sph_kernel_type *self, double R);
    double (*df_ctx)(const sph_kernel_type *self, double R);
    double (*d2f_ctx)(const sph_kernel_type *self, double R);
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
 *                below (1/b for vdw); reaching it stops the run.  A value
 *                <= 0 or +inf means no limit; NaN is a failure (sph_init
 *                stops with SPH_ERR_CALLBACK).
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

/*
 * A tabulated kernel: f(R) given by nsamples >= 4 values on the uniform grid
 * R_i = i * support / (nsamples - 1), i = 0 .. nsamples - 1 (so f[0] is
 * f(0) and f[nsamples - 1] is f(support)).  libsph interpolates them by the
 * not-a-knot cubic spline (exact for a cubic on at least 4 samples, and for
 * a C2 piecewise cubic whose breakpoints lie on the grid, such as the
 * cubic_spline and hyperbolic kernels; error O(step^4) otherwise); f' and
 * f'' are the spline's derivatives.
 *
 * Normalisation: the samples give the shape only.  libsph integrates the
 * spline exactly (piecewise polynomial) for dim = 1, 2, 3 and sets
 * norm[d-1] = 1 / (S_d int_0^support f(R) R^(d-1) dR), S_d = 2, 2 pi, 4 pi,
 * so that W integrates to 1 in every dimension; norms_out (may be NULL)
 * receives them.  A non-positive integral in any dimension is refused.
 * norms_expected (may be NULL; an entry <= 0 is not checked) is the
 * normalisation the caller believes the kernel has, e.g. 10/(7 pi) in 2D
 * for the cubic spline: if a computed norm differs from it by more than
 * SPH_KERNEL_TABULATED_NORM_RTOL (relative) the samples do not describe
 * that kernel (wrong scale of R or f, or too few samples) and the call
 * fails with SPH_ERR_TABLE and a message giving both values.
 *
 * Also refused (SPH_ERR_TABLE, message in err): an invalid name (as for
 * sph_kernel_register), support not finite and > 0, nsamples < 4 or above
 * SPH_KERNEL_TABULATED_MAX_SAMPLES, a non-finite sample; SPH_ERR_NULL for
 * NULL name, f or out; SPH_ERR_NOMEM.  On failure *out is NULL.
 *
 * *out is a version-2 table (f_ctx, df_ctx, d2f_ctx; f, df, d2f NULL) owned
 * by the caller: pass it to sph_use_kernel or sph_kernel_register, and free
 * it with sph_kernel_tabulated_free once no simulation uses it.  A
 * registered table must outlive the process and is never freed.  The
 * samples are copied; the table is immutable and may be shared by threads.
 */
#define SPH_KERNEL_TABULATED_NORM_RTOL 1e-3
#define SPH_KERNEL_TABULATED_MAX_SAMPLES 1048576

SPH_API int sph_kernel_tabulated_new(const char *name, double support,
                                     size_t nsamples, const double *f,
                                     const double *norms_expected,
                                     sph_kernel_type **out, double *norms_out,
                                     char *err, size_t errlen);
/* Free a table made by sph_kernel_tabulated_new and set *table to NULL.
 * NULL or *table NULL: SPH_OK.  Refused, and nothing freed: a table not
 * made by sph_kernel_tabulated_new (SPH_ERR_TABLE) and a registered one
 * (SPH_ERR_STATE). */
SPH_API int sph_kernel_tabulated_free(sph_kernel_type **table);

#ifdef __cplusplus
}
#endif
#endif /* SPH_PLUGIN_H */
