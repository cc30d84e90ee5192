/*
 * cubic_spline.c - the M4 cubic B-spline (Monaghan & Lattanzio 1985).
 *
 *   f(R) = 1 - 1.5 R^2 + 0.75 R^3   for 0 <= R < 1
 *          0.25 (2 - R)^3           for 1 <= R < 2
 *          0                        beyond
 *
 * The bell-shaped reference: f'(0) = 0 and f''(0) = -3 < 0, which is what
 * lets particles pair up under tension (tensile instability).
 *
 * Normalisation:
 *   1D: 2 (11/16 + 1/16)      = 3/2   -> alpha = 2/3
 *   2D: 2 pi (11/40 + 3/40)   = 7pi/10 -> alpha = 10/(7 pi)
 *   3D: 4 pi (19/120 + 11/120) = pi   -> alpha = 1/pi
 */
#include "sph/sph_plugin.h"

#define PI 3.14159265358979323846

static double cubic_spline_f(double R)
{
    if (R < 1.0)
        return 1.0 + R * R * (-1.5 + 0.75 * R);
    if (R < 2.0) {
        double u = 2.0 - R;
        return 0.25 * u * u * u;
    }
    return 0.0;
}

static double cubic_spline_df(double R)
{
    if (R < 1.0)
        return R * (-3.0 + 2.25 * R);
    if (R < 2.0) {
        double u = 2.0 - R;
        return -0.75 * u * u;
    }
    return 0.0;
}

static double cubic_spline_d2f(double R)
{
    if (R < 1.0)
        return -3.0 + 4.5 * R;
    if (R < 2.0)
        return 1.5 * (2.0 - R);
    return 0.0;
}

const sph_kernel_type sph_kernel_cubic_spline = {
    SPH_KERNEL_TABLE_VERSION,
    "cubic_spline",
    "M4 cubic B-spline (Monaghan & Lattanzio 1985), bell-shaped",
    2.0,
    { 2.0 / 3.0, 10.0 / (7.0 * PI), 1.0 / PI },
    cubic_spline_f,
    cubic_spline_df,
    cubic_spline_d2f,
    NULL,
    NULL, NULL, NULL, /* f_ctx, df_ctx, d2f_ctx (version 2): not needed */
};
