/*
 * wendland_c2.c - Wendland's C2 function psi_{3,1} (Wendland 1995), support
 * 2h, the form of Dehnen & Aly (2012) with q = R/2:
 *
 *   f(R) = (1 - R/2)^4 (2R + 1)        for 0 <= R < 2, 0 beyond
 *   f'   = -5 R (1 - R/2)^3
 *   f''  = 5 (1 - R/2)^2 (2R - 1)      (f''(0) = -5 < 0: bell-shaped)
 *
 * One polynomial for every dimension.  psi_{3,1} is positive definite in
 * R^d for d <= 3, so it is a valid kernel on the line as well; the table has
 * a single f for all dimensions, so the 1D-optimal psi_{2,1} =
 * (1 - q)^3 (3q + 1) that many references use in 1D is NOT used here, and
 * the 1D norm below belongs to psi_{3,1}.
 *
 * Normalisation, with q = R/2 (dR = 2 dq) and g(q) = (1 - q)^4 (4q + 1),
 * int_0^1 q^n (1 - q)^m dq = n! m!/(n + m + 1)!:
 *   1D: 2 * 2 int g dq        = 4 (1/5 + 4/30)           = 4/3
 *       -> alpha = 3/4
 *   2D: 2 pi * 4 int q g dq   = 8 pi (1/30 + 4*2/210)    = 4 pi/7
 *       -> alpha = 7/(4 pi)
 *   3D: 4 pi * 8 int q^2 g dq = 32 pi (2/210 + 4*6/1680) = 16 pi/21
 *       -> alpha = 21/(16 pi)
 */
#include "sph/sph_plugin.h"

#define PI 3.14159265358979323846

static double wendland_c2_f(double R)
{
    if (R < 2.0) {
        double u = 1.0 - 0.5 * R, u2 = u * u;
        return u2 * u2 * (2.0 * R + 1.0);
    }
    return 0.0;
}

static double wendland_c2_df(double R)
{
    if (R < 2.0) {
        double u = 1.0 - 0.5 * R;
        return -5.0 * R * u * u * u;
    }
    return 0.0;
}

static double wendland_c2_d2f(double R)
{
    if (R < 2.0) {
        double u = 1.0 - 0.5 * R;
        return 5.0 * u * u * (2.0 * R - 1.0);
    }
    return 0.0;
}

const sph_kernel_type sph_kernel_wendland_c2 = {
    SPH_KERNEL_TABLE_VERSION,
    "wendland_c2",
    "Wendland C2 psi_{3,1} = (1 - R/2)^4 (2R + 1) in every dimension, support 2h",
    2.0,
    { 3.0 / 4.0, 7.0 / (4.0 * PI), 21.0 / (16.0 * PI) },
    wendland_c2_f,
    wendland_c2_df,
    wendland_c2_d2f,
    NULL,
    NULL, NULL, NULL, /* f_ctx, df_ctx, d2f_ctx (version 2): not needed */
};
