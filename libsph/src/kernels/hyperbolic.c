/*
 * hyperbolic.c - the hyperbolic-shaped kernel of Yang, Liu & Peng (2014).
 *
 *   f(R) = R^3 - 6R + 6   for 0 <= R < 1
 *          (2 - R)^3      for 1 <= R < 2
 *          0              beyond
 *
 * f'' >= 0 everywhere and f'(0) = -6: unlike bell-shaped kernels its slope
 * is steepest at the origin, so the repulsive pressure force between two
 * approaching particles keeps growing and particles do not pair up under
 * tension (docs/method.md §5.3).  f and f' are continuous at R = 1
 * (f = 1, f' = -3, f'' = 6 from both sides).
 *
 * Normalisation, by integrating f over the line, the plane and space:
 *   1D: 2 (13/4 + 1/4)         = 7          -> alpha = 1/7
 *   2D: 2 pi (6/5 + 3/10)      = 3 pi       -> alpha = 1/(3 pi)
 *   3D: 4 pi (2/3 + 11/30)     = 62 pi / 15 -> alpha = 15/(62 pi)
 */
#include "sph/sph_plugin.h"

#define PI 3.14159265358979323846

static double hyperbolic_f(double R)
{
    if (R < 1.0)
        return (R * R - 6.0) * R + 6.0;
    if (R < 2.0) {
        double u = 2.0 - R;
        return u * u * u;
    }
    return 0.0;
}

/* The outer branch's factor 3 matters: a public implementation drops it,
 * which makes f' jump at R = 1 and breaks energy conservation. */
static double hyperbolic_df(double R)
{
    if (R < 1.0)
        return 3.0 * R * R - 6.0;
    if (R < 2.0) {
        double u = 2.0 - R;
        return -3.0 * u * u;
    }
    return 0.0;
}

static double hyperbolic_d2f(double R)
{
    if (R < 1.0)
        return 6.0 * R;
    if (R < 2.0)
        return 6.0 * (2.0 - R);
    return 0.0;
}

const sph_kernel_type sph_kernel_hyperbolic = {
    SPH_KERNEL_TABLE_VERSION,
    "hyperbolic",
    "hyperbolic-shaped kernel (Yang, Liu & Peng 2014): f'' >= 0, no particle pairing",
    2.0,
    { 1.0 / 7.0, 1.0 / (3.0 * PI), 15.0 / (62.0 * PI) },
    hyperbolic_f,
    hyperbolic_df,
    hyperbolic_d2f,
    NULL,
    NULL, NULL, NULL, /* f_ctx, df_ctx, d2f_ctx (version 2): not needed */
};
