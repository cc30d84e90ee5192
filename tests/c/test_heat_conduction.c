/*
 * test_heat_conduction.c - conduction alone relaxes a temperature step like
 * the analytic 1D diffusion solution, for the single-step (Cleary-Monaghan)
 * and two-step (Nugent-Posch) heat flux.
 *
 * "Alone": an ideal gas with a tiny gas constant k, so pressure forces
 * (~ k grad T) move nothing while the diffusivity chi = kappa/(rho c_v),
 * c_v = k/(gamma - 1), is chosen freely.  A periodic line of length L holds
 * T1 on [0, L/2) and T2 on [L/2, L); the exact solution sums the erf
 * profiles of both interfaces and their periodic images.
 */
#include <math.h>
#include <stdlib.h>
#include "check.h"
#include "sph/sph.h"

static double exact(double x, double t, double chi, double L, double T1, double T2)
{
    double s = 2.0 * sqrt(chi * t), T = T1;
    for (int img = -2; img <= 2; img++) {
        double a = 0.5 * L + img * L, b = L + img * L;
        T += 0.5 * (T2 - T1) * (erf((x - a) / s) - erf((x - b) / s));
    }
    return T;
}

static double run(const char *form, double *drift_out)
{
    const size_t n = 200;
    const double L = 200.0, dx = L / (double)n, k = 1e-9, gamma = 1.4, chi = 1.0;
    const double cv = k / (gamma - 1.0), rho0 = 1.0 / dx, T1 = 1.0, T2 = 2.0;
    sph_sim *sim;
    CHECK_OK(sph_sim_create(1, &sim));
    CHECK_OK(sph_set_eos(sim, "ideal_gas"));
    CHECK_OK(sph_set_param(sim, "k", k));
    CHECK_OK(sph_set_param(sim, "gamma", gamma));
    CHECK_OK(sph_set_param(sim, "h", 1.2 * dx));
    CHECK_OK(sph_set_param(sim, "kappa", chi * rho0 * cv));
    CHECK_OK(sph_set_param(sim, "dt", 0.05));
    CHECK_OK(sph_set_option(sim, "heat_flux", form));
    CHECK_OK(sph_set_option(sim, "periodic", "x"));
    CHECK_OK(sph_set_param(sim, "box_min_x", 0.0));
    CHECK_OK(sph_set_param(sim, "box_max_x", L));
    double *x = malloc(n * sizeof *x), *m = malloc(n * sizeof *m), *T = malloc(n * sizeof *T),
           *rho = malloc(n * sizeof *rho);
    for (size_t i = 0; i < n; i++) {
        x[i] = (i + 0.5) * dx;
        m[i] = 1.0;
        T[i] = x[i] < 0.5 * L ? T1 : T2;
        rho[i] = rho0;
    }
    CHECK_OK(sph_add_particles(sim, n, x, NULL, m, T));
    CHECK_OK(sph_set_field(sim, "density", rho, n));
    CHECK_OK(sph_init(sim));
    sph_diag d0 = {.size = sizeof d0}, d1 = {.size = sizeof d1};
    CHECK_OK(sph_diagnostics(sim, &d0));
    CHECK_OK(sph_step(sim, 500)); /* t = 25: profile width 2 sqrt(chi t) = 10 dx */
    CHECK_OK(sph_diagnostics(sim, &d1));
    CHECK_OK(sph_get_field(sim, "temperature", T, n));
    CHECK_OK(sph_get_field(sim, "position", x, n));
    double err = 0.0;
    for (size_t i = 0; i < n; i++)
        err = fmax(err, fabs(T[i] - exact(x[i], sph_time(sim), chi, L, T1, T2)) / (T2 - T1));
    *drift_out = fabs(d1.total - d0.total) / fabs(d0.total);
    free(x); free(m); free(T); free(rho);
    sph_sim_destroy(&sim);
    return err;
}

int main(void)
{
    const char *forms[] = {"single_step", "two_step"};
    for (int f = 0; f < 2; f++) {
        double drift, err = run(forms[f], &drift);
        printf("%-11s: max |T - T_exact| / (T2 - T1) = %.4f at t = 25; energy drift %.2e\n",
               forms[f], err, drift);
        /* Measured (n = 200, h = 1.2 dx): 1.4% single_step, 5.4% two_step.
         * The two-step Laplacian (an SPH divergence of an SPH gradient)
         * cannot see the odd-even mode of the particle line, so the noise
         * of the initial jump is never damped: its error shrinks only
         * slowly with resolution (3.5% at n = 400) and grows with h/dx
         * (18% at h = 2 dx), while single_step stays near 1%.  This is the
         * smoother temperature field the seed paper credits to the
         * single-step form. */
        const double bound = f == 0 ? 0.02 : 0.08;
        CHECK_MSG(err < bound, "%s: %.4f above %.2f", forms[f], err, bound);
        CHECK(drift < 1e-10);
    }
    return check_summary();
}
