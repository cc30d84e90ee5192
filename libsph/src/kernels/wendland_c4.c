/*
 * wendland_c4.c - Wendland's C4 function psi_{3,2} (Wendland 1995), support
 * 2h, the form of Dehnen & Aly (2012) with q = R/2:
 *
 *   f(R) = (1 - R/2)^6 (35/12 R^2 + 3R + 1)    for 0 <= R < 2, 0 beyond
 *          [= (1 - q)^6 (35/3 q^2 + 6q + 1)]
 *   f'   = -(7/3) R (1 - R/2)^5 (5R + 2)
 *   f''  = (7/6) (1 - R/2)^4 (35 R^2 - 8R - 4)   (f''(0) = -14/3 < 0)
 *
 * One polynomial for every dimension.  psi_{3,2} is positive definite in
 * R^d for d <= 3, so it is a valid kernel on the line as well; the table has
 * a single f for all dimensions, so the 1D-optimal psi_{2,2} =
 * (1 - q)^5 (8q^2 + 5q + 1) is NOT used here, and the 1D norm below belongs
 * to psi_{3,2}.
 *
 * Normalisation, with q = R/2 (dR = 2 dq), g(q) = (1 - q)^6 (35/3 q^2 + 6q
 * + 1) and B(n, m) = int_0^1 q^n (1 - q)^m dq = n! m!/(n + m + 1)!:
 *   1D: 2 * 2 int g
 *       = 4 (35/3 B(2,6) + 6 B(1,6) + B(0,6))
 *       = 4 (35/756 + 6/56 + 1/7)        = 4 * 8/27   = 32/27
 *       -> alpha = 27/32
 *   2D: 2 pi * 4 int q g
 *       = 8 pi (35/3 B(3,6) + 6 B(2,6) + B(1,6))
 *       = 8 pi (35/2520 + 6/252 + 1/56)  = 8 pi/18   = 4 pi/9
 *       -> alpha = 9/(4 pi)
 *   3D: 4 pi * 8 int q^2 g
 *       = 32 pi (35/3 B(4,6) + 6 B(3,6) + B(2,6))
 *       = 32 pi (35/6930 + 6/840 + 1/252) = 32 pi * 8/495 = 256 pi/495
 *       -> alpha = 495/(256 pi)
 */
#include "sph/sph_plugin.h"

#define PI 3.14159265358979323846

static double wendland_c4_f(double R)
{
    if (R < 2.0) {
        double u = 1.0 - 0.5 * R, u2 = u * u;
        return u2 * u2 * u2 * ((35.0 / 12.0 * R + 3.0) * R + 1.0);
    }
    return 0.0;
}

static double wendland_c4_df(double R)
{
    if (R < 2.0) {
        double u = 1.0 - 0.5 * R, u2 = u * u;
        return -7.0 / 3.0 * R * u2 * u2 * u * (5.0 * R + 2.0);
    }
    return 0.0;
}

static double wendland_c4_d2f(double R)
{
    if (R < 2.0) {
        double u = 1.0 - 0.5 * R, u2 = u * u;
        return 7.0 / 6.0 * u2 * u2 * ((35.0 * R - 8.0) * R - 4.0);
    }
    return 0.0;
}

const sph_kernel_type sph_kernel_wendland_c4 = {
    SPH_KERNEL_TABLE_VERSION,
    "wendland_c4",
    "Wendland C4 psi_{3,2} = (1 - R/2)^6 (35/12 R^2 + 3R + 1) in every "
    "dimension, support 2h",
    2.0,
    { 27.0 / 32.0, 9.0 / (4.0 * PI), 495.0 / (256.0 * PI) },
    wendland_c4_f,
    wendland_c4_df,
    wendland_c4_d2f,
    NULL,
    NULL, NULL, NULL, /* f_ctx, df_ctx, d2f_ctx (version 2): not needed */
};
