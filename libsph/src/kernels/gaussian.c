/*
 * gaussian.c - the Gaussian kernel truncated at R = 3 (support 3h):
 *
 *   f(R) = exp(-R^2)              for 0 <= R < 3, 0 beyond
 *   f'   = -2 R exp(-R^2)
 *   f''  = (4 R^2 - 2) exp(-R^2)  (f''(0) = -2 < 0: bell-shaped)
 *
 * f does not vanish at the cut: it jumps from exp(-9) = 1.234e-4 (1.2e-4 of
 * f(0)) to 0 at R = 3, and f' from -6 exp(-9) to 0.  The sampled table
 * (kernel_sampled.c) takes the inner limit at a node on the support, so its
 * last piece interpolates the inner branch and the jump sits at r = 3h, where
 * the pair loops' r^2 < (3h)^2 test cuts it off.  The jump is a point mass of
 * the gradient that no pair ever sees: a truncated Gaussian is not exactly
 * the gradient of a smooth energy at r = 3h, an error of order exp(-9).
 *
 * Normalisation: alpha is that of the TRUNCATED kernel, so W integrates to 1
 * exactly (not the untruncated pi^(-d/2), which would give 1 - 2.2e-5 in 1D,
 * 1 - 1.2e-4 in 2D and 1 - 4.4e-4 in 3D):
 *   1D: 2 int_0^3 exp(-R^2) dR       = sqrt(pi) erf(3)
 *   2D: 2 pi int_0^3 R exp(-R^2) dR  = pi (1 - exp(-9))
 *   3D: 4 pi int_0^3 R^2 exp(-R^2) dR
 *       = 4 pi [sqrt(pi)/4 erf(3) - 3/2 exp(-9)]
 *       = pi^(3/2) erf(3) - 6 pi exp(-9)
 * using int_0^a R^2 exp(-R^2) dR = sqrt(pi)/4 erf(a) - a/2 exp(-a^2), so
 *   alpha = 1/(sqrt(pi) erf 3)                  = 0.5642020470513833
 *           1/(pi (1 - exp(-9)))                = 0.3183491735929349
 *           1/(pi^(3/2) erf 3 - 6 pi exp(-9))   = 0.1796661482180872
 * erf(3) and exp(-9) are written out below (to 20 digits, from a
 * multiple-precision evaluation) because a static initialiser cannot call
 * erf() or exp().
 */
#include <math.h>

#include "sph/sph_plugin.h"

#define PI 3.14159265358979323846
#define SQRT_PI 1.77245385090551602730
#define ERF_3 0.99997790950300141456
#define EXP_M9 1.2340980408667954950e-4

static double gaussian_f(double R)
{
    return R < 3.0 ? exp(-R * R) : 0.0;
}

static double gaussian_df(double R)
{
    return R < 3.0 ? -2.0 * R * exp(-R * R) : 0.0;
}

static double gaussian_d2f(double R)
{
    return R < 3.0 ? (4.0 * R * R - 2.0) * exp(-R * R) : 0.0;
}

const sph_kernel_type sph_kernel_gaussian = {
    SPH_KERNEL_TABLE_VERSION,
    "gaussian",
    "Gaussian exp(-R^2) truncated at 3h (not zero at the cut), normalised "
    "as truncated",
    3.0,
    { 1.0 / (SQRT_PI * ERF_3), 1.0 / (PI * (1.0 - EXP_M9)),
      1.0 / (PI * SQRT_PI * ERF_3 - 6.0 * PI * EXP_M9) },
    gaussian_f,
    gaussian_df,
    gaussian_d2f,
    NULL,
    NULL, NULL, NULL, /* f_ctx, df_ctx, d2f_ctx (version 2): not needed */
};
