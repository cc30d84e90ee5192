/*
 * test_drop2d_formation.c (suite slow) - the paper's central claim on the
 * starting point of docs/cases.md §3.1: a 20 x 20 block (dx = 1, T = 0.2,
 * h = 1, H = 2, eta = 1, zeta = 0.1, kappa = 5, scaling thermostat tau = 5,
 * dt = 0.01, t = 150) forms a round drop whose bulk density sits on the vdW binodal at
 * the drop's mean temperature; with the hyperbolic kernel no particle pairs
 * up, with the bell-shaped cubic spline a good fraction does.
 */
#include <math.h>
#include <stdlib.h>
#include "check.h"
#include "sph/sph.h"

enum { NS = 20, N = NS * NS };

typedef struct drop_result {
    double bulk_rho, binodal, mean_T, radius_area, radius_gyr;
    double pair_fraction;  /* nearest neighbour < 0.5 median nn distance */
    double min_ratio;      /* min pair distance / median nn distance     */
} drop_result;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void form(const char *kernel, drop_result *res)
{
    static double pos[2 * N], m[N], T[N], rho[N], Tf[N], nn[N], sorted[N];
    for (int i = 0; i < NS; i++)
        for (int j = 0; j < NS; j++) {
            pos[2 * (i * NS + j)] = i;
            pos[2 * (i * NS + j) + 1] = j;
            m[i * NS + j] = 1.0;
            T[i * NS + j] = 0.2;
        }
    sph_sim *sim;
    CHECK_OK(sph_sim_create(2, &sim));
    CHECK_OK(sph_set_kernel(sim, kernel));
    const char *keys[] = {"h", "H", "eta", "zeta", "kappa", "dt", "thermostat_T", "thermostat_tau"};
    const double vals[] = {1.0, 2.0, 1.0, 0.1, 5.0, 0.01, 0.2, 5.0};
    for (int k = 0; k < 8; k++)
        CHECK_OK(sph_set_param(sim, keys[k], vals[k]));
    CHECK_OK(sph_set_option(sim, "thermostat", "scaling"));
    CHECK_OK(sph_add_particles(sim, N, pos, NULL, m, T));
    CHECK_OK(sph_init(sim));
    CHECK_OK(sph_step(sim, 15000));
    CHECK_OK(sph_get_field(sim, "position", pos, 2 * N));
    CHECK_OK(sph_get_field(sim, "density", rho, N));
    CHECK_OK(sph_get_field(sim, "temperature", Tf, N));
    double cx = 0, cy = 0, mean_T = 0;
    for (int i = 0; i < N; i++) {
        cx += pos[2 * i] / N;
        cy += pos[2 * i + 1] / N;
        mean_T += Tf[i] / N;
    }
    double rg2 = 0;
    for (int i = 0; i < N; i++)
        rg2 += (pow(pos[2 * i] - cx, 2) + pow(pos[2 * i + 1] - cy, 2)) / N;
    res->radius_gyr = sqrt(2.0 * rg2);
    /* bulk: within half the drop radius of the centre (docs/cases.md §4) */
    double bulk = 0;
    int nb = 0;
    for (int i = 0; i < N; i++)
        if (hypot(pos[2 * i] - cx, pos[2 * i + 1] - cy) < 0.5 * res->radius_gyr) {
            bulk += rho[i];
            nb++;
        }
    res->bulk_rho = bulk / nb;
    res->radius_area = sqrt(N / res->bulk_rho / 3.14159265358979323846);
    res->mean_T = mean_T;
    CHECK_OK(sph_vdw_binodal(2.0, 0.5, 1.0, mean_T, &res->binodal, &(double){0}));
    double min_d = HUGE_VAL;
    for (int i = 0; i < N; i++) {
        nn[i] = HUGE_VAL;
        for (int j = 0; j < N; j++)
            if (j != i)
                nn[i] = fmin(nn[i], hypot(pos[2 * i] - pos[2 * j], pos[2 * i + 1] - pos[2 * j + 1]));
        sorted[i] = nn[i];
        min_d = fmin(min_d, nn[i]);
    }
    qsort(sorted, N, sizeof sorted[0], cmp_double);
    double median = 0.5 * (sorted[N / 2 - 1] + sorted[N / 2]);
    int close = 0;
    for (int i = 0; i < N; i++)
        close += nn[i] < 0.5 * median;
    res->pair_fraction = (double)close / N;
    res->min_ratio = min_d / median;
    printf("%-12s: R_area %.3f R_gyr %.3f bulk rho %.4f binodal(T = %.4f) %.4f (%+.2f%%) "
           "paired %.3f min/median nn %.3f\n",
           kernel, res->radius_area, res->radius_gyr, res->bulk_rho, mean_T, res->binodal,
           100 * (res->bulk_rho / res->binodal - 1), res->pair_fraction, res->min_ratio);
    sph_sim_destroy(&sim);
}

int main(void)
{
    drop_result hyp, cub;
    form("hyperbolic", &hyp);
    CHECK_CLOSE(hyp.bulk_rho, hyp.binodal, 0.01, 0);  /* on the binodal to 1% */
    CHECK_CLOSE(hyp.radius_area, 8.2, 0.03, 0);       /* docs/cases.md §3.1: about 8.2 */
    CHECK_CLOSE(hyp.radius_gyr, hyp.radius_area, 0.05, 0); /* round and uniform */
    CHECK(hyp.pair_fraction == 0.0);                  /* no tensile instability */
    form("cubic_spline", &cub);
    CHECK_MSG(cub.pair_fraction > 0.1, "cubic_spline paired fraction %.3f", cub.pair_fraction);
    CHECK(cub.min_ratio < 0.1);
    return check_summary();
}
