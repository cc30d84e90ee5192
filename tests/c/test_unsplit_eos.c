/*
 * test_unsplit_eos.c - with H = h and summation density the split van der
 * Waals EOS (repulsive part with h, cohesive part with H) reproduces the
 * unsplit EOS exactly (docs/method.md §3.4): the pressure field equals
 * p = rho k T/(1 - b rho) - a rho^2, and the accelerations equal a brute-force
 * evaluation of  -sum_b m_b (p_a/rho_a^2 + p_b/rho_b^2) grad_a W_ab  with
 * the total pressure (no viscosity, no conduction, no motion).
 */
#include <math.h>
#include <stdlib.h>
#include "check.h"
#include "sph/sph.h"

int main(void)
{
    const double a = 2.0, b = 0.5, k = 1.0, h = 1.1;
    for (int dim = 1; dim <= 3; dim++) {
        sph_sim *sim;
        CHECK_OK(sph_sim_create(dim, &sim));
        int ns = dim == 1 ? 20 : dim == 2 ? 9 : 5;
        double spacing = dim == 3 ? 1.0 : 0.8; /* summation rho stays below 1/b */
        size_t n = 1;
        for (int d = 0; d < dim; d++)
            n *= (size_t)ns;
        double *pos = malloc(n * (size_t)dim * sizeof *pos), *m = malloc(n * sizeof *m),
               *T = malloc(n * sizeof *T);
        for (size_t i = 0; i < n; i++) {
            size_t rest = i;
            for (int d = 0; d < dim; d++) {
                /* a slightly irregular lattice: every pair distance differs */
                pos[i * (size_t)dim + (size_t)d] = spacing * (double)(rest % (size_t)ns) +
                                                   0.05 * sin(3.0 * (double)i + d);
                rest /= (size_t)ns;
            }
            m[i] = 1.0 + 0.1 * cos((double)i);
            T[i] = 0.4 + 0.1 * sin((double)i);
        }
        CHECK_OK(sph_set_param(sim, "h", h));
        CHECK_OK(sph_set_param(sim, "H", h));
        CHECK_OK(sph_set_option(sim, "density", "summation"));
        CHECK_OK(sph_add_particles(sim, n, pos, NULL, m, T));
        CHECK_OK(sph_init(sim));
        double *rho = malloc(n * sizeof *rho), *rhoH = malloc(n * sizeof *rhoH),
               *p = malloc(n * sizeof *p), *Tf = malloc(n * sizeof *Tf),
               *acc = malloc(n * (size_t)dim * sizeof *acc);
        CHECK_OK(sph_get_field(sim, "density", rho, n));
        CHECK_OK(sph_get_field(sim, "density_long", rhoH, n));
        CHECK_OK(sph_get_field(sim, "pressure", p, n));
        CHECK_OK(sph_get_field(sim, "temperature", Tf, n));
        CHECK_OK(sph_get_field(sim, "acceleration", acc, n * (size_t)dim));
        const sph_kernel_type *ker = sph_kernel_find("hyperbolic");
        double max_dp = 0, max_da = 0, amax = 0;
        for (size_t i = 0; i < n; i++) {
            CHECK_CLOSE(rhoH[i], rho[i], 1e-14, 0);
            CHECK_CLOSE(Tf[i], T[i], 1e-12, 0);
            double pu = rho[i] * k * T[i] / (1 - b * rho[i]) - a * rho[i] * rho[i];
            max_dp = fmax(max_dp, fabs(p[i] - pu) / fabs(pu));
            for (int d = 0; d < dim; d++) {
                double s = 0;
                for (size_t j = 0; j < n; j++) {
                    if (j == i)
                        continue;
                    double r2 = 0, dx[3];
                    for (int c = 0; c < dim; c++) {
                        dx[c] = pos[i * (size_t)dim + (size_t)c] - pos[j * (size_t)dim + (size_t)c];
                        r2 += dx[c] * dx[c];
                    }
                    double r = sqrt(r2);
                    double dw = sph_kernel_dw(ker, dim, r, h);
                    s -= m[j] * (p[i] / (rho[i] * rho[i]) + p[j] / (rho[j] * rho[j])) * dw * dx[d] / r;
                }
                max_da = fmax(max_da, fabs(acc[i * (size_t)dim + (size_t)d] - s));
                amax = fmax(amax, fabs(s));
            }
        }
        printf("dim %d: max |p - p_unsplit|/|p| = %.2e, max |a - a_unsplit| / max|a| = %.2e\n",
               dim, max_dp, max_da / amax);
        CHECK(max_dp < 1e-12);
        CHECK(max_da / amax < 1e-12);
        free(pos); free(m); free(T); free(rho); free(rhoH); free(p); free(Tf); free(acc);
        sph_sim_destroy(&sim);
    }
    return check_summary();
}
