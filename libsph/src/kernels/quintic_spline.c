/*
 * quintic_spline.c - the quintic B-spline M6 (Morris 1996), support 3h.
 *
 *   f(R) = (3-R)^5 - 6 (2-R)^5 + 15 (1-R)^5   for 0 <= R < 1
 *          (3-R)^5 - 6 (2-R)^5                for 1 <= R < 2
 *          (3-R)^5                            for 2 <= R < 3
 *          0                                  beyond
 *
 * Each piece adds one truncated power c_j (j - R)_+^5, so f is C^4 with
 * breakpoints at R = 1, 2 (on the sampling grid).  f(0) = 66, f'(0) = 0,
 * f''(0) = 20 (27 - 48 + 15) = -120 < 0: bell-shaped.
 *
 *   f'  = -5 (3-R)^4 + 30 (2-R)^4 - 75 (1-R)^4      (truncated the same way)
 *   f'' = 20 (3-R)^3 - 120 (2-R)^3 + 300 (1-R)^3
 *
 * Normalisation.  With I_n(j) = int_0^j R^n (j - R)^5 dR = j^(n+6) n! 5!/(n+6)!
 * (= j^6/6, j^7/42, j^8/168 for n = 0, 1, 2):
 *   1D: 2 [I_0(3) - 6 I_0(2) + 15 I_0(1)] = 2 (729 - 6*64 + 15)/6 = 120
 *       -> alpha = 1/120
 *   2D: 2 pi [I_1(3) - 6 I_1(2) + 15 I_1(1)]
 *       = 2 pi (2187 - 6*128 + 15)/42 = 2 pi * 1434/42 = 478 pi / 7
 *       -> alpha = 7/(478 pi)
 *   3D: 4 pi [I_2(3) - 6 I_2(2) + 15 I_2(1)]
 *       = 4 pi (6561 - 6*256 + 15)/168 = 4 pi * 5040/168 = 120 pi
 *       -> alpha = 1/(120 pi)
 * (The 3D value 3/(359 pi) found in some books is not 1/(120 pi) =
 * 3/(360 pi): with it W integrates to 360/359, not 1.)
 */
#include "sph/sph_plugin.h"

#define PI 3.14159265358979323846

static double pow4(double x)
{
    double x2 = x * x;
    return x2 * x2;
}

static double quintic_spline_f(double R)
{
    double s = 0.0, u;
    if (!(R < 3.0))
        return 0.0;
    u = 3.0 - R;
    s = pow4(u) * u;
    if (R < 2.0) {
        u = 2.0 - R;
        s -= 6.0 * pow4(u) * u;
    }
    if (R < 1.0) {
        u = 1.0 - R;
        s += 15.0 * pow4(u) * u;
    }
    return s;
}

static double quintic_spline_df(double R)
{
    double s;
    if (!(R < 3.0))
        return 0.0;
    s = -5.0 * pow4(3.0 - R);
    if (R < 2.0)
        s += 30.0 * pow4(2.0 - R);
    if (R < 1.0)
        s -= 75.0 * pow4(1.0 - R);
    return s;
}

static double quintic_spline_d2f(double R)
{
    double s, u;
    if (!(R < 3.0))
        return 0.0;
    u = 3.0 - R;
    s = 20.0 * u * u * u;
    if (R < 2.0) {
        u = 2.0 - R;
        s -= 120.0 * u * u * u;
    }
    if (R < 1.0) {
        u = 1.0 - R;
        s += 300.0 * u * u * u;
    }
    return s;
}

const sph_kernel_type sph_kernel_quintic_spline = {
    SPH_KERNEL_TABLE_VERSION,
    "quintic_spline",
    "M6 quintic B-spline (Morris 1996), support 3h, bell-shaped",
    3.0,
    { 1.0 / 120.0, 7.0 / (478.0 * PI), 1.0 / (120.0 * PI) },
    quintic_spline_f,
    quintic_spline_df,
    quintic_spline_d2f,
    NULL,
    NULL, NULL, NULL, /* f_ctx, df_ctx, d2f_ctx (version 2): not needed */
};
