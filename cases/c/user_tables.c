/*
 * user_tables.c - your own kernel and equation of state from C, through
 * sph_plugin.h, without touching libsph (docs/c-api.md, "Your own kernel or
 * EOS").
 *
 *   cc user_tables.c $(pkg-config --cflags --libs libsph) -o user_tables
 *   ./user_tables [steps]
 *
 * The program
 *   1. registers a kernel written here, Wendland's C2 function with support
 *      2h (sph_kernel_register: process-wide, then found by name);
 *   2. hands one simulation an EOS written here, a van der Waals fluid with
 *      its own parameter names (attraction, covolume, kB) and a temperature
 *      ceiling T_max (sph_use_eos: that simulation only);
 *   3. runs a 12 x 12 block of that fluid (drop2d's physics, 200 steps) and
 *      prints energies and densities;
 *   4. runs the same with the built-in wendland_c2 and vdw tables (the same
 *      formulas: the densities must agree to round-off);
 *   5. builds a tabulated kernel from 201 samples of the same f
 *      (sph_kernel_tabulated_new), prints the normalisation libsph computed
 *      and runs again (agreement to the spline's interpolation error);
 *   6. sets T_max below the temperature, so the EOS's pressure function
 *      refuses (returns non-zero): sph_init stops with SPH_ERR_CALLBACK and
 *      a message naming the EOS.
 * It checks each of these and exits non-zero if one fails.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sph/sph.h>
#include <sph/sph_plugin.h>

#define PI 3.14159265358979323846
#define NSIDE 12
#define N (NSIDE * NSIDE)

/* ---- the kernel: f(R) = (1 - R/2)^4 (2R + 1), support 2 ------------------- */

static double wendland_f(double R)
{
    double u = 1.0 - 0.5 * R;
    return R < 2.0 ? u * u * u * u * (2.0 * R + 1.0) : 0.0;
}

static double wendland_df(double R)
{
    double u = 1.0 - 0.5 * R;
    return R < 2.0 ? -5.0 * R * u * u * u : 0.0;
}

static double wendland_d2f(double R)
{
    double u = 1.0 - 0.5 * R;
    return R < 2.0 ? 5.0 * u * u * (2.0 * R - 1.0) : 0.0;
}

/* Designated initialisers: slots appended in later table versions stay
 * NULL without a warning. */
static const sph_kernel_type user_wendland = {
    .version = SPH_KERNEL_TABLE_VERSION,
    .name = "user_wendland_c2",
    .description = "Wendland C2, support 2h, written in cases/c/user_tables.c",
    .support = 2.0,
    /* S_d int_0^2 f R^(d-1) dR = 4/3, 4 pi/7, 16 pi/21 */
    .norm = {3.0 / 4.0, 7.0 / (4.0 * PI), 21.0 / (16.0 * PI)},
    .f = wendland_f,
    .df = wendland_df,
    .d2f = wendland_d2f,
};

/* ---- the EOS: van der Waals with its own parameter names ------------------ */

enum { ATTRACTION, COVOLUME, KB, T_MAX, NPARAMS };
static const char *const eos_names[NPARAMS] = {"attraction", "covolume", "kB", "T_max"};
static const double eos_defaults[NPARAMS] = {2.0, 0.5, 1.0, 1e6};
static const double eos_min[NPARAMS] = {0.0, 0.0, 1e-12, 0.0};
static const double eos_max[NPARAMS] = {1e6, 1e3, 1e6, 1e12};

/* p = rho kB T / (1 - covolume rho) (the repulsive part; the attraction is
 * the cohesive slot), c^2 of the full EOS.  Refuses T > T_max. */
static int eos_pressure(const sph_eos_type *eos, const double *par, size_t n,
                        const double *rho, const double *T, double *p, double *c)
{
    (void)eos;
    for (size_t i = 0; i < n; i++) {
        double x = 1.0 - par[COVOLUME] * rho[i];
        if (!(x > 0.0) || !(T[i] <= par[T_MAX]))
            return 1;
        p[i] = rho[i] * par[KB] * T[i] / x;
        if (c) {
            double rep = 2.0 * par[KB] * T[i] / (x * x);
            double c2 = rep - 2.0 * par[ATTRACTION] * rho[i];
            c[i] = sqrt(c2 > 0.0 ? c2 : rep);
        }
    }
    return 0;
}

static int eos_temperature(const sph_eos_type *eos, const double *par, size_t n,
                           const double *rho, const double *e, double *T)
{
    (void)eos;
    for (size_t i = 0; i < n; i++)
        T[i] = (e[i] + par[ATTRACTION] * rho[i]) / par[KB];
    return 0;
}

static int eos_energy(const sph_eos_type *eos, const double *par, size_t n,
                      const double *rho, const double *T, double *e)
{
    (void)eos;
    for (size_t i = 0; i < n; i++)
        e[i] = par[KB] * T[i] - par[ATTRACTION] * rho[i];
    return 0;
}

static int eos_cohesive(const sph_eos_type *eos, const double *par, size_t n,
                        const double *rhoH, double *p_coh)
{
    (void)eos;
    for (size_t i = 0; i < n; i++)
        p_coh[i] = -par[ATTRACTION] * rhoH[i] * rhoH[i];
    return 0;
}

static double eos_max_density(const sph_eos_type *eos, const double *par)
{
    (void)eos;
    return par[COVOLUME] > 0.0 ? 1.0 / par[COVOLUME] : HUGE_VAL;
}

static const sph_eos_type user_vdw = {
    .version = SPH_EOS_TABLE_VERSION,
    .name = "user_vdw",
    .description = "van der Waals, written in cases/c/user_tables.c, with a T_max",
    .nparams = NPARAMS,
    .param_names = eos_names,
    .param_defaults = eos_defaults,
    .param_min = eos_min,
    .param_max = eos_max,
    .pressure = eos_pressure,
    .temperature = eos_temperature,
    .energy = eos_energy,
    .cohesive = eos_cohesive,
    .max_density = eos_max_density,
};

/* ---- the case ---------------------------------------------------------------- */

static int failures;

static void check(int ok, const char *what)
{
    printf("  [%s] %s\n", ok ? "ok" : "FAILED", what);
    if (!ok)
        failures++;
}

/*
 * drop2d's physics on a 12 x 12 block: kernel by name, EOS by table (eos
 * non-NULL) or by name.  On success rho holds the densities after `steps`
 * steps; on failure the status is returned and the message copied to msg.
 */
static int run_case(const char *kernel, const sph_eos_type *eos, const char *eos_name,
                    double T_max, long steps, double *rho, char *msg, size_t msglen)
{
    static double pos[2 * N], mass[N], temperature[N];
    struct { const char *key; double value; } params[] = {
        {"h", 1.0}, {"H", 2.0}, {"eta", 1.0}, {"zeta", 0.1}, {"kappa", 5.0},
        {"dt", 0.01}, {"thermostat_T", 0.2}, {"thermostat_tau", 5.0},
    };
    sph_sim *sim = NULL;
    int rc;

    for (int i = 0; i < NSIDE; i++)
        for (int j = 0; j < NSIDE; j++) {
            int k = i * NSIDE + j;
            pos[2 * k] = i;
            pos[2 * k + 1] = j;
            mass[k] = 1.0;
            temperature[k] = 0.2;
        }
    rc = sph_sim_create(2, &sim);
    if (!rc)
        rc = sph_set_kernel(sim, kernel);
    if (!rc)
        rc = eos ? sph_use_eos(sim, eos) : sph_set_eos(sim, eos_name);
    if (!rc && eos)   /* EOS parameters by key, after the EOS is chosen */
        rc = sph_set_param(sim, "T_max", T_max);
    for (size_t p = 0; !rc && p < sizeof params / sizeof params[0]; p++)
        rc = sph_set_param(sim, params[p].key, params[p].value);
    if (!rc)
        rc = sph_set_option(sim, "thermostat", "scaling");
    if (!rc)
        rc = sph_add_particles(sim, N, pos, NULL, mass, temperature);
    if (!rc)
        rc = sph_init(sim);
    if (!rc)
        rc = sph_step(sim, steps);
    if (!rc) {
        sph_diag d = {.size = sizeof d};
        rc = sph_diagnostics(sim, &d);
        if (!rc)
            rc = sph_get_field(sim, "density", rho, N);
        if (!rc)
            printf("  %s + %s: t = %.2f  E = %.6f  E_kin = %.6f  T = %.4f\n", kernel,
                   sph_eos_name(sim), d.time, d.total, d.kinetic, d.mean_temperature);
    }
    snprintf(msg, msglen, "%s", rc ? sph_last_error(sim) : "");
    sph_sim_destroy(&sim);
    return rc;
}

static double max_abs_difference(const double *a, const double *b)
{
    double m = 0.0;
    for (int i = 0; i < N; i++)
        m = fmax(m, fabs(a[i] - b[i]));
    return m;
}

int main(int argc, char **argv)
{
    long steps = argc > 1 ? atol(argv[1]) : 200;
    static double rho_user[N], rho_builtin[N], rho_tab[N];
    char err[512], line[160];
    int rc;

    printf("libsph %s: user-defined kernel and EOS, %d particles, %ld steps\n",
           sph_version_string(), N, steps);

    /* 1. the kernel, registered: sph_set_kernel finds it by name */
    rc = sph_kernel_register(&user_wendland, err, sizeof err);
    if (rc) {
        fprintf(stderr, "sph_kernel_register: %s (%s)\n", sph_strerror(rc), err);
        return 1;
    }
    printf("kernel %s registered: support %g, norm %.10g %.10g %.10g\n", user_wendland.name,
           user_wendland.support, user_wendland.norm[0], user_wendland.norm[1],
           user_wendland.norm[2]);

    /* 2, 3. user kernel + user EOS */
    printf("run 1: the user tables\n");
    rc = run_case("user_wendland_c2", &user_vdw, NULL, 1e6, steps, rho_user, err, sizeof err);
    check(rc == SPH_OK, "user kernel and user EOS run");
    if (rc)
        printf("    %s: %s\n", sph_strerror(rc), err);

    /* 4. the built-in tables with the same formulas */
    printf("run 2: built-in wendland_c2 + vdw\n");
    rc = run_case("wendland_c2", NULL, "vdw", 0.0, steps, rho_builtin, err, sizeof err);
    check(rc == SPH_OK, "built-in run");
    printf("  max |rho_user - rho_builtin| = %.3g\n", max_abs_difference(rho_user, rho_builtin));
    check(max_abs_difference(rho_user, rho_builtin) < 1e-9, "user tables agree with built-ins");

    /* 5. a tabulated copy of the kernel: 201 samples of f on [0, 2] */
    {
        enum { NS = 201 };
        double f[NS], norms[3];
        sph_kernel_type *tab = NULL;
        for (int i = 0; i < NS; i++)
            f[i] = wendland_f(2.0 * i / (NS - 1));
        /* the norms we expect are checked against those libsph computes */
        rc = sph_kernel_tabulated_new("user_wendland_tab", 2.0, NS, f, user_wendland.norm, &tab,
                                      norms, err, sizeof err);
        check(rc == SPH_OK, "tabulated kernel built");
        if (rc) {
            printf("    %s: %s\n", sph_strerror(rc), err);
        } else {
            printf("run 3: tabulated kernel (%d samples): norm %.10g %.10g %.10g\n", NS,
                   norms[0], norms[1], norms[2]);
            printf("  relative norm error vs analytic: %.2g %.2g %.2g\n",
                   norms[0] / user_wendland.norm[0] - 1, norms[1] / user_wendland.norm[1] - 1,
                   norms[2] / user_wendland.norm[2] - 1);
            rc = sph_kernel_register(tab, err, sizeof err);
            check(rc == SPH_OK, "tabulated kernel registered");
            rc = run_case("user_wendland_tab", &user_vdw, NULL, 1e6, steps, rho_tab, err,
                          sizeof err);
            check(rc == SPH_OK, "tabulated kernel run");
            printf("  max |rho_tab - rho_user| = %.3g\n", max_abs_difference(rho_tab, rho_user));
            check(max_abs_difference(rho_tab, rho_user) < 1e-6,
                  "tabulated kernel agrees to interpolation accuracy");
            /* registered tables live as long as the process: no free */
            check(sph_kernel_tabulated_free(&tab) == SPH_ERR_STATE && tab != NULL,
                  "a registered tabulated kernel is not freed");
        }
    }

    /* 6. the EOS refuses: T = 0.2 > T_max = 0.1 */
    printf("run 4: T_max = 0.1 below T = 0.2: the EOS's pressure function fails\n");
    rc = run_case("user_wendland_c2", &user_vdw, NULL, 0.1, steps, rho_user, err, sizeof err);
    printf("  %s: %s\n", sph_strerror(rc), err);
    snprintf(line, sizeof line, "status SPH_ERR_CALLBACK (%d), got %d", SPH_ERR_CALLBACK, rc);
    check(rc == SPH_ERR_CALLBACK, line);
    check(strstr(err, "EOS 'user_vdw'") != NULL && strstr(err, "pressure") != NULL,
          "the message names the EOS and its function");

    if (failures) {
        printf("user_tables: %d check(s) FAILED\n", failures);
        return 1;
    }
    printf("user_tables: all checks passed\n");
    return 0;
}
