/*
 * kernel_sampled.h - a kernel table sampled for one dimension and smoothing
 * length, evaluated inline in the pair loops (docs/architecture.md,
 * convention 6: no function-pointer call per pair).
 *
 * f is represented on each interval [R_i, R_i+1] (R_i = i * step) by the cubic
 * Hermite interpolant of f and f' at the ends.  That is exact (to round-off)
 * for piecewise-cubic kernels whose breakpoints fall on the grid (hyperbolic,
 * cubic_spline: breakpoints at R = 1, 2) and O(step^4) otherwise; dW is the
 * exact derivative of the interpolated W, so the pair forces stay the
 * gradient of the energy that the density sums see.
 */
#ifndef SPH_KERNEL_SAMPLED_H
#define SPH_KERNEL_SAMPLED_H

#include <stddef.h>
#include "sph/sph_plugin.h"

/* samples per unit of R = r/h: a power of two so breakpoints at integers
 * and halves fall on the grid exactly */
#define SPH_KERNEL_SAMPLES_PER_UNIT 256

typedef struct kernel_sampled {
    double h;
    double radius;      /* support * h: W = 0 for r >= radius             */
    double radius2;
    double inv_h_step;  /* 1 / (h * step): r -> continuous sample index    */
    double w_scale;     /* norm / h^dim                                    */
    double dw_scale;    /* norm / h^dim * inv_h_step (d/dr of t)           */
    size_t nint;        /* number of intervals                             */
    double nint_d;      /* the same as a double: the hot path converts
                           nothing unsigned (size_t <-> double conversions
                           take several instructions on x86-64; signed
                           ones take one)                                  */
    double *coef;       /* 4 * nint cubic coefficients in t, Horner order  */
} kernel_sampled;

/* Sample kernel k for dimension dim and smoothing length h > 0.
 * Returns SPH_OK or SPH_ERR_NOMEM / SPH_ERR_TABLE (non-finite samples). */
int kernel_sampled_init(kernel_sampled *ks, const sph_kernel_type *k, int dim,
                        double h);
void kernel_sampled_free(kernel_sampled *ks);

/* W(r) and dW/dr for 0 <= r < radius (callers test r2 < radius2 first). */
static inline void kernel_sampled_eval(const kernel_sampled *ks, double r,
                                       double *w, double *dw)
{
    double x = r * ks->inv_h_step;
    if (!(x < ks->nint_d)) { /* also NaN: no cast then */
        *w = 0.0;
        *dw = 0.0;
        return;
    }
    long i = (long)x; /* 0 <= x < nint: exact, and a single instruction */
    double t = x - (double)i;
    const double *c = ks->coef + 4 * i;
    *w = ks->w_scale * (c[0] + t * (c[1] + t * (c[2] + t * c[3])));
    *dw = ks->dw_scale * (c[1] + t * (2.0 * c[2] + t * 3.0 * c[3]));
}

/* W only (density sums). */
static inline double kernel_sampled_w(const kernel_sampled *ks, double r)
{
    double x = r * ks->inv_h_step;
    if (!(x < ks->nint_d))
        return 0.0;
    long i = (long)x;
    double t = x - (double)i;
    const double *c = ks->coef + 4 * i;
    return ks->w_scale * (c[0] + t * (c[1] + t * (c[2] + t * c[3])));
}

#endif
