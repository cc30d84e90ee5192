/*
 * lucy.c - Lucy's quartic kernel (Lucy 1977), as used by Nugent & Posch and
 * Melean et al. for van der Waals drops.
 *
 *   f(R) = (1 + 3R)(1 - R)^3   for 0 <= R < 1, 0 beyond (support h)
 *   f'   = -12 R (1 - R)^2
 *   f''  = -12 (1 - R)(1 - 3R)       (f''(0) = -12 < 0: bell-shaped)
 *
 * Normalisation, with u = 1 - R:
 *   1D: 2 int (4 - 3u) u^3                 = 4/5      -> alpha = 5/4
 *   2D: 2 pi int (1 - u)(4 - 3u) u^3       = pi/5     -> alpha = 5/pi
 *   3D: 4 pi int (1 - u)^2 (4 - 3u) u^3    = 16pi/105 -> alpha = 105/(16 pi)
 */
#include "sph/sph_plugin.h"

#define PI 3.14159265358979323846

static double lucy_f(double R)
{
    if (R < 1.0) {
        double u = 1.0 - R;
        return (1.0 + 3.0 * R) * u * u * u;
    }
    return 0.0;
}

static double lucy_df(double R)
{
    if (R < 1.0) {
        double u = 1.0 - R;
        return -12.0 * R * u * u;
    }
    return 0.0;
}

static double lucy_d2f(double R)
{
    if (R < 1.0)
        return -12.0 * (1.0 - R) * (1.0 - 3.0 * R);
    return 0.0;
}

const sph_kernel_type sph_kernel_lucy = {
    SPH_KERNEL_TABLE_VERSION,
    "lucy",
    "Lucy's quartic kernel (Lucy 1977), support h, bell-shaped",
    1.0,
    { 5.0 / 4.0, 5.0 / PI, 105.0 / (16.0 * PI) },
    lucy_f,
    lucy_df,
    lucy_d2f,
    NULL,
    NULL, NULL, NULL, /* f_ctx, df_ctx, d2f_ctx (version 2): not needed */
};
