/*
 * test_eos.c - the equation-of-state tables, their registry and the vdW
 * binodal.
 *
 * Like GSL's rng/test.c, the generic checks loop over every registered EOS
 * (built-ins and the user tables this test registers), so a new EOS file is
 * tested without touching this one.  Then the specific physics: the vdW
 * binodal against docs/method.md's table (§1.3) and against its own defining conditions
 * (equal pressure, equal chemical potential), the split into short- and
 * long-range pressure, the sound speed as an isentropic derivative, and the
 * ideal gas.
 *
 * The test installs a GSL error handler that counts instead of aborting
 * (the library itself must never touch it) and checks that the library never
 * triggered it.
 */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "check.h"
#include "eos/eos_registry.h"
#include "sph/sph_plugin.h"

#define CHECK_RC(call, want)                                              \
    do {                                                                  \
        int check_rc_ = (call);                                           \
        CHECK_MSG(check_rc_ == (want), "%s returned %d, want %d", #call,  \
                  check_rc_, (int)(want));                                \
    } while (0)

#define NGRID_RHO 9
#define NGRID_T 7
#define NGRID (NGRID_RHO * NGRID_T)

/* ---- GSL error handler: counted, never aborting -------------------------- */

static int gsl_errors;

static void count_gsl_error(const char *reason, const char *file, int line,
                            int gsl_errno)
{
    gsl_errors++;
    fprintf(stderr, "GSL error reached from libsph: %s (%s:%d, %d)\n", reason,
            file, line, gsl_errno);
}

/* ---- a user table: an ideal gas with its own c_v, written the way a user
 * would, to exercise registration and the generic loop ------------------- */

static const char *const ug_names[] = {"r", "cv"};
static const double ug_def[] = {1.0, 2.5};
static const double ug_min[] = {1e-6, 1e-6};
static const double ug_max[] = {1e6, 1e6};

static int ug_pressure(const sph_eos_type *eos, const double *par, size_t n,
                       const double *rho, const double *T, double *p,
                       double *c)
{
    size_t i;
    (void)eos;
    for (i = 0; i < n; i++) {
        p[i] = rho[i] * par[0] * T[i];
        if (c)
            c[i] = sqrt((1.0 + par[0] / par[1]) * par[0] * T[i]);
    }
    return 0;
}

static int ug_temperature(const sph_eos_type *eos, const double *par,
                          size_t n, const double *rho, const double *e,
                          double *T)
{
    size_t i;
    (void)eos;
    (void)rho;
    for (i = 0; i < n; i++)
        T[i] = e[i] / par[1];
    return 0;
}

static int ug_energy(const sph_eos_type *eos, const double *par, size_t n,
                     const double *rho, const double *T, double *e)
{
    size_t i;
    (void)eos;
    (void)rho;
    for (i = 0; i < n; i++)
        e[i] = par[1] * T[i];
    return 0;
}

#define USER_TABLE(NAME)                                                  \
    {SPH_EOS_TABLE_VERSION, NAME, "test gas", 2, ug_names, ug_def, ug_min,   \
     ug_max, ug_pressure, ug_temperature, ug_energy, NULL, NULL, NULL}

static const sph_eos_type user_gas = USER_TABLE("test_user_gas");

/* ---- helpers -------------------------------------------------------------- */

static const double *eos_defaults(const sph_eos_type *e)
{
    return e->param_defaults;
}

/* The vdw parameters in table order, looked up by name (not by position). */
static void vdw_params(const sph_eos_type *vdw, double a, double b, double k,
                       double *par)
{
    par[eos_param_index(vdw, "a")] = a;
    par[eos_param_index(vdw, "b")] = b;
    par[eos_param_index(vdw, "k")] = k;
}

/* Chemical potential per unit mass of the vdW fluid, up to a function of T:
 * f = -kT ln(v - b) - a/v + f0(T), p = -df/dv, mu = f + p v. */
static double vdw_mu(double a, double b, double k, double T, double v)
{
    return -k * T * log(v - b) - 2.0 * a / v + k * T * v / (v - b);
}

/* ---- generic checks over every registered EOS --------------------------- */

static void check_table_meta(const sph_eos_type *e)
{
    char err[256];
    int i;
    err[0] = '\0';
    CHECK_MSG(eos_table_check(e, err, sizeof err) == 0, "%s: %s", e->name,
              err);
    CHECK(e->nparams >= 0 && e->nparams <= SPH_EOS_MAX_PARAMS);
    for (i = 0; i < e->nparams; i++) {
        CHECK_MSG(e->param_min[i] <= e->param_defaults[i] &&
                      e->param_defaults[i] <= e->param_max[i],
                  "%s: parameter %s", e->name, e->param_names[i]);
        CHECK(eos_param_index(e, e->param_names[i]) == i);
    }
    CHECK(sph_eos_find(e->name) == e);
    CHECK(strcmp(sph_eos_type_name(e), e->name) == 0);
}

/* A grid of states below the table's density limit. */
static void state_grid(const sph_eos_type *e, const double *par, double *rho,
                       double *T)
{
    double rho_top = 3.0;
    int i, j;
    if (e->max_density) {
        double m = e->max_density(e, par);
        if (isfinite(m))
            rho_top = 0.98 * m;
    }
    for (i = 0; i < NGRID_RHO; i++)
        for (j = 0; j < NGRID_T; j++) {
            rho[i * NGRID_T + j] = rho_top * (i + 1) / NGRID_RHO;
            T[i * NGRID_T + j] = 0.05 * pow(2.0, j); /* 0.05 .. 3.2 */
        }
}

/* e(rho, T) -> T(rho, e) -> e(rho, T) returns where it started. */
static void check_round_trip(const sph_eos_type *e, const double *par,
                             const double *rho, const double *T)
{
    double ev[NGRID], T2[NGRID], e2[NGRID], escale = 0.0;
    size_t i;
    CHECK_MSG(e->energy(e, par, NGRID, rho, T, ev) == 0, "%s", e->name);
    CHECK_MSG(e->temperature(e, par, NGRID, rho, ev, T2) == 0, "%s", e->name);
    CHECK_MSG(e->energy(e, par, NGRID, rho, T2, e2) == 0, "%s", e->name);
    /* e may pass through zero (vdw: kT = a rho), so its tolerance is
     * relative to the largest |e| on the grid. */
    for (i = 0; i < NGRID; i++)
        escale = fmax(escale, fabs(ev[i]));
    for (i = 0; i < NGRID; i++) {
        CHECK_CLOSE(T2[i], T[i], 1e-12, 1e-12 * escale);
        CHECK_CLOSE(e2[i], ev[i], 1e-12, 1e-12 * escale);
    }
}

static void check_pressure_sound(const sph_eos_type *e, const double *par,
                                 const double *rho, const double *T)
{
    double p[NGRID], c[NGRID], p2[NGRID], pc[NGRID];
    size_t i;
    CHECK_MSG(e->pressure(e, par, NGRID, rho, T, p, c) == 0, "%s", e->name);
    /* c is optional: the same pressure without it. */
    CHECK_MSG(e->pressure(e, par, NGRID, rho, T, p2, NULL) == 0, "%s",
              e->name);
    for (i = 0; i < NGRID; i++) {
        CHECK_MSG(isfinite(p[i]) && p[i] == p2[i], "%s rho %g T %g", e->name,
                  rho[i], T[i]);
        CHECK_MSG(isfinite(c[i]) && c[i] > 0.0, "%s rho %g T %g: c %g",
                  e->name, rho[i], T[i], c[i]);
    }
    if (e->cohesive) {
        CHECK(e->cohesive(e, par, NGRID, rho, pc) == 0);
        for (i = 0; i < NGRID; i++)
            CHECK(isfinite(pc[i]));
    }
}

static void check_every_eos(void)
{
    size_t i, n = sph_eos_count();
    CHECK(n >= 2);
    for (i = 0; i < n; i++) {
        const sph_eos_type *e = sph_eos_at(i);
        double rho[NGRID], T[NGRID];
        CHECK(e != NULL);
        if (!e)
            continue;
        check_table_meta(e);
        state_grid(e, eos_defaults(e), rho, T);
        check_round_trip(e, eos_defaults(e), rho, T);
        check_pressure_sound(e, eos_defaults(e), rho, T);
    }
    CHECK(sph_eos_at(n) == NULL);
}

/* ---- vdw ------------------------------------------------------------------ */

/* docs/method.md §1.3: the Nugent & Posch coexistence table (a, b, k = 2, 0.5, 1). */
static void check_binodal_table(void)
{
    static const double T[] = {0.2, 0.4, 0.5, 0.7, 0.9};
    static const double rl_want[] = {1.894, 1.775, 1.707, 1.551, 1.349};
    static const double rv_want[] = {7.8e-8, 8.2e-4, 4.8e-3, 3.7e-2, 0.125};
    /* rho_v is given to two significant digits (three for 0.125). */
    static const double rv_tol[] = {0.5e-9, 0.5e-5, 0.5e-4, 0.5e-3, 0.5e-3};
    size_t i;
    for (i = 0; i < sizeof T / sizeof T[0]; i++) {
        double rl = -1, rv = -1;
        CHECK_RC(sph_vdw_binodal(2.0, 0.5, 1.0, T[i], &rl, &rv), SPH_OK);
        printf("binodal T = %.1f: rho_l = %.5g, rho_v = %.5g\n", T[i], rl,
               rv);
        CHECK_CLOSE(rl, rl_want[i], 1e-3, 0.0);
        CHECK_CLOSE(rv, rv_want[i], 0.0, rv_tol[i]);
    }
}

/* The binodal satisfies its definition: equal pressure and equal chemical
 * potential, each to 1e-9 of the size of the terms that cancel in it. */
static void check_coexistence(double a, double b, double k, double T)
{
    double rl, rv, vl, vv, pl, pv, pscale, ml, mv, mscale;
    int rc = sph_vdw_binodal(a, b, k, T, &rl, &rv);
    CHECK_MSG(rc == SPH_OK, "a %g b %g k %g T %g: rc %d", a, b, k, T, rc);
    if (rc)
        return;
    CHECK(rv > 0.0 && rv < 1.0 / (3.0 * b) && 1.0 / (3.0 * b) < rl &&
          rl < 1.0 / b);
    vl = 1.0 / rl;
    vv = 1.0 / rv;
    pl = k * T / (vl - b) - a / (vl * vl);
    pv = k * T / (vv - b) - a / (vv * vv);
    pscale = k * T / (vl - b) + a / (vl * vl);
    CHECK_MSG(fabs(pl - pv) <= 1e-9 * pscale,
              "a %g b %g k %g T %g: p_l %.17g p_v %.17g", a, b, k, T, pl, pv);
    ml = vdw_mu(a, b, k, T, vl);
    mv = vdw_mu(a, b, k, T, vv);
    mscale = k * T * (fabs(log(vl - b)) + fabs(log(vv - b))) + 2.0 * a / vl +
             k * T * vl / (vl - b);
    CHECK_MSG(fabs(ml - mv) <= 1e-9 * mscale,
              "a %g b %g k %g T %g: mu_l %.17g mu_v %.17g", a, b, k, T, ml,
              mv);
}

static void check_binodal_conditions(void)
{
    /* Constants far from the reference ones, also near the parameter
     * ranges' ends: the construction runs in reduced units. */
    static const double abk[][3] = {
        {2.0, 0.5, 1.0}, {1.0, 0.1, 2.0}, {1e6, 1e3, 1e-12}, {1e-3, 1e-3, 1e6}};
    static const double t[] = {0.03, 0.1, 0.2, 0.4, 0.6, 0.8, 0.9, 0.99,
                               0.998, 0.9995};
    size_t i, j;
    for (i = 0; i < sizeof abk / sizeof abk[0]; i++) {
        double Tc = 8.0 * abk[i][0] / (27.0 * abk[i][2] * abk[i][1]);
        for (j = 0; j < sizeof t / sizeof t[0]; j++)
            check_coexistence(abk[i][0], abk[i][1], abk[i][2], t[j] * Tc);
    }
}

/* Towards Tc both densities meet at rho_c = 1/(3b), their gap closing as
 * 4 rho_c sqrt(1 - T/Tc); the switch to the critical expansion near Tc is
 * seamless; liquid densities rise and vapour densities fall as T drops. */
static void check_binodal_critical(void)
{
    const double a = 2.0, b = 0.5, k = 1.0, Tc = 8.0 * a / (27.0 * k * b);
    const double rc = 1.0 / (3.0 * b);
    double rl, rv, rl2, rv2, prev_l = rc, prev_v = rc;
    double tau;
    int i;
    for (tau = 1e-14; tau < 0.5; tau *= 10.0) {
        CHECK_RC(sph_vdw_binodal(a, b, k, Tc * (1.0 - tau), &rl, &rv), SPH_OK);
        CHECK(rl > rv);
        /* Beyond the expansion's own 0.5 tau: T = Tc (1 - tau) is rounded,
         * which moves tau by ~1e-16 and the gap by ~1e-16 / tau of itself. */
        CHECK_CLOSE((rl - rv) / (4.0 * rc * sqrt(tau)), 1.0,
                    0.5 * tau + 2e-16 / tau, 0.0);
        CHECK_CLOSE(0.5 * (rl + rv) / rc, 1.0, 0.5 * tau + 1e-12, 0.0);
        CHECK(rl > prev_l && rv < prev_v);
        prev_l = rl;
        prev_v = rv;
    }
    CHECK_RC(sph_vdw_binodal(a, b, k, Tc * (1.0 - 1e-12), &rl, &rv), SPH_OK);
    CHECK_CLOSE(rl, rc, 1e-5, 0.0);
    CHECK_CLOSE(rv, rc, 1e-5, 0.0);
    /* Both sides of the expansion's threshold (tau = 1e-3, binodal.c), so
     * close that the physical change, drho/dtau ~ rho_c / sqrt(tau) times
     * 2e-15, is below the tolerance: any jump is the switch's. */
    for (i = -1; i <= 1; i += 2) {
        double tl = 1e-3 * (1.0 + i * 1e-12), th = 1e-3 * (1.0 - i * 1e-12);
        CHECK_RC(sph_vdw_binodal(a, b, k, Tc * (1.0 - tl), &rl, &rv), SPH_OK);
        CHECK_RC(sph_vdw_binodal(a, b, k, Tc * (1.0 - th), &rl2, &rv2), SPH_OK);
        CHECK_CLOSE(rl2, rl, 1e-11, 0.0);
        CHECK_CLOSE(rv2, rv, 1e-11, 0.0);
    }
}

static void check_binodal_errors(void)
{
    const double Tc = 8.0 * 2.0 / (27.0 * 1.0 * 0.5);
    double rl = 42.0, rv = 42.0;
    CHECK_RC(sph_vdw_binodal(2, 0.5, 1, 0.0, &rl, &rv), SPH_ERR_RANGE);
    CHECK_RC(sph_vdw_binodal(2, 0.5, 1, -0.5, &rl, &rv), SPH_ERR_RANGE);
    CHECK_RC(sph_vdw_binodal(2, 0.5, 1, Tc, &rl, &rv), SPH_ERR_RANGE);
    CHECK_RC(sph_vdw_binodal(2, 0.5, 1, 1.5, &rl, &rv), SPH_ERR_RANGE);
    CHECK_RC(sph_vdw_binodal(2, 0.5, 1, NAN, &rl, &rv), SPH_ERR_RANGE);
    CHECK_RC(sph_vdw_binodal(2, 0.5, 1, INFINITY, &rl, &rv), SPH_ERR_RANGE);
    CHECK_RC(sph_vdw_binodal(0, 0.5, 1, 0.5, &rl, &rv), SPH_ERR_RANGE);
    CHECK_RC(sph_vdw_binodal(-2, 0.5, 1, 0.5, &rl, &rv), SPH_ERR_RANGE);
    CHECK_RC(sph_vdw_binodal(2, 0.0, 1, 0.5, &rl, &rv), SPH_ERR_RANGE);
    CHECK_RC(sph_vdw_binodal(2, -0.5, 1, 0.5, &rl, &rv), SPH_ERR_RANGE);
    CHECK_RC(sph_vdw_binodal(2, 0.5, 0, 0.5, &rl, &rv), SPH_ERR_RANGE);
    CHECK_RC(sph_vdw_binodal(2, 0.5, NAN, 0.5, &rl, &rv), SPH_ERR_RANGE);
    CHECK_RC(sph_vdw_binodal(2, 0.5, 1, 0.5, NULL, &rv), SPH_ERR_NULL);
    CHECK_RC(sph_vdw_binodal(2, 0.5, 1, 0.5, &rl, NULL), SPH_ERR_NULL);
    /* Failures leave the outputs alone. */
    CHECK(rl == 42.0 && rv == 42.0);
    /* Far below Tc the vapour density (< 1e-100 / b) is beyond what the
     * construction resolves: reported, not aborted and not made up. */
    CHECK_RC(sph_vdw_binodal(2, 0.5, 1, 0.01, &rl, &rv), SPH_ERR_NUMERIC);
    CHECK(rl == 42.0 && rv == 42.0);
}

/* With H = h (rhoH = rho) the short-range and cohesive parts add up to the
 * unsplit EOS (7), to round-off. */
static void check_vdw_split(const sph_eos_type *vdw)
{
    double par[3], rho[NGRID], T[NGRID], p[NGRID], pc[NGRID];
    size_t i;
    vdw_params(vdw, 2.0, 0.5, 1.0, par);
    state_grid(vdw, par, rho, T);
    CHECK(vdw->pressure(vdw, par, NGRID, rho, T, p, NULL) == 0);
    CHECK(vdw->cohesive(vdw, par, NGRID, rho, pc) == 0);
    for (i = 0; i < NGRID; i++) {
        double rep = rho[i] * T[i] / (1.0 - 0.5 * rho[i]);
        double full = rep - 2.0 * rho[i] * rho[i];
        CHECK_CLOSE(p[i] + pc[i], full, 0.0,
                    4e-16 * (rep + 2.0 * rho[i] * rho[i]));
        CHECK_CLOSE(p[i], rep, 1e-15, 0.0);
    }
}

/* Full vdW pressure along an isentrope of the fluid with c_v = k:
 * s = k ln T + k ln(v - b), so T (v - b) is constant. */
static double vdw_isentrope_p(double a, double b, double k, double rho0,
                              double T0, double rho)
{
    double T = T0 * (1.0 / rho0 - b) / (1.0 / rho - b);
    return rho * k * T / (1.0 - b * rho) - a * rho * rho;
}

/* c^2 = (dp/drho)_s of the full EOS where that is positive, the
 * short-range part 2kT/(1 - b rho)^2 inside the spinodal. */
static void check_vdw_sound(const sph_eos_type *vdw)
{
    const double a = 2.0, b = 0.5, k = 1.0;
    static const double rho[] = {0.05, 0.3, 1.0, 1.6, 1.9};
    static const double T[] = {0.9, 1.5, 0.3, 0.5, 2.0};
    double par[3], p[5], c[5];
    size_t i;
    vdw_params(vdw, a, b, k, par);
    CHECK(vdw->pressure(vdw, par, 5, rho, T, p, c) == 0);
    for (i = 0; i < 5; i++) {
        double x = 1.0 - b * rho[i];
        /* Fourth-order central difference: near 1/b the isentrope is
         * steep enough for the second-order one to be off by ~1e-7. */
        double h = 1e-5 * rho[i];
        double dpdrho =
            (8.0 * (vdw_isentrope_p(a, b, k, rho[i], T[i], rho[i] + h) -
                    vdw_isentrope_p(a, b, k, rho[i], T[i], rho[i] - h)) -
             (vdw_isentrope_p(a, b, k, rho[i], T[i], rho[i] + 2.0 * h) -
              vdw_isentrope_p(a, b, k, rho[i], T[i], rho[i] - 2.0 * h))) /
            (12.0 * h);
        if (dpdrho > 0.0)
            CHECK_CLOSE(c[i] * c[i], dpdrho, 1e-8, 0.0);
        else
            CHECK_CLOSE(c[i] * c[i], 2.0 * k * T[i] / (x * x), 1e-14, 0.0);
    }
    /* rho = 1, T = 0.3 lies inside the spinodal: the fallback was taken. */
    CHECK(2.0 * k * 0.3 / 0.25 - 2.0 * a * 1.0 < 0.0);
}

/* Outside the EOS's domain the functions fail instead of writing NaN/Inf. */
static void check_vdw_domain(const sph_eos_type *vdw)
{
    double par[3], p[2] = {7.0, 7.0}, c[2], e[2], Tout[2];
    const double T[2] = {1.0, 1.0};
    const double at_limit[2] = {1.0, 2.0}, beyond[2] = {1.0, 2.5};
    const double bad_rho[2] = {1.0, NAN}, bad_T[2] = {1.0, NAN};
    const double neg_rho[2] = {1.0, -0.1}, zeroT[2] = {1.0, 0.0};
    const double ok_rho[2] = {0.5, 1.0};
    vdw_params(vdw, 2.0, 0.5, 1.0, par);
    CHECK(vdw->max_density(vdw, par) == 2.0);
    CHECK(vdw->pressure(vdw, par, 2, at_limit, T, p, c) != 0);
    CHECK(vdw->pressure(vdw, par, 2, at_limit, T, p, NULL) != 0);
    CHECK(vdw->pressure(vdw, par, 2, beyond, T, p, c) != 0);
    CHECK(vdw->pressure(vdw, par, 2, bad_rho, T, p, c) != 0);
    CHECK(vdw->pressure(vdw, par, 2, neg_rho, T, p, c) != 0);
    CHECK(vdw->pressure(vdw, par, 2, ok_rho, bad_T, p, c) != 0);
    /* T = 0 has no sound speed, but a pressure (zero) if c is not asked. */
    CHECK(vdw->pressure(vdw, par, 2, ok_rho, zeroT, p, c) != 0);
    CHECK(vdw->pressure(vdw, par, 2, ok_rho, zeroT, p, NULL) == 0 &&
          p[1] == 0.0);
    CHECK(vdw->energy(vdw, par, 2, beyond, T, e) != 0);
    CHECK(vdw->energy(vdw, par, 2, ok_rho, bad_T, e) != 0);
    CHECK(vdw->temperature(vdw, par, 2, at_limit, T, Tout) != 0);
    CHECK(vdw->temperature(vdw, par, 2, ok_rho, bad_T, Tout) != 0);
    /* b = 0: no excluded volume, no density limit. */
    vdw_params(vdw, 2.0, 0.0, 1.0, par);
    CHECK(isinf(vdw->max_density(vdw, par)));
    CHECK(vdw->pressure(vdw, par, 2, beyond, T, p, c) == 0);
    CHECK_CLOSE(p[1], 2.5, 1e-15, 0.0);
}

static void check_vdw(void)
{
    const sph_eos_type *vdw = sph_eos_find("vdw");
    CHECK(vdw != NULL);
    if (!vdw)
        return;
    CHECK(vdw->nparams == 3 && eos_param_index(vdw, "a") >= 0 &&
          eos_param_index(vdw, "b") >= 0 && eos_param_index(vdw, "k") >= 0);
    CHECK(vdw->cohesive != NULL && vdw->max_density != NULL);
    CHECK(vdw->param_defaults[eos_param_index(vdw, "a")] == 2.0);
    CHECK(vdw->param_defaults[eos_param_index(vdw, "b")] == 0.5);
    CHECK(vdw->param_defaults[eos_param_index(vdw, "k")] == 1.0);
    check_binodal_table();
    check_binodal_conditions();
    check_binodal_critical();
    check_binodal_errors();
    check_vdw_split(vdw);
    check_vdw_sound(vdw);
    check_vdw_domain(vdw);
}

/* ---- ideal gas ------------------------------------------------------------ */

static void check_ideal_gas(void)
{
    const sph_eos_type *ig = sph_eos_find("ideal_gas");
    double par[2], rho[NGRID], T[NGRID], e[NGRID], p[NGRID], c[NGRID];
    size_t i;
    CHECK(ig != NULL);
    if (!ig)
        return;
    CHECK(ig->cohesive == NULL && ig->max_density == NULL);
    par[eos_param_index(ig, "gamma")] = 5.0 / 3.0;
    par[eos_param_index(ig, "k")] = 0.7;
    state_grid(ig, par, rho, T);
    CHECK(ig->energy(ig, par, NGRID, rho, T, e) == 0);
    CHECK(ig->pressure(ig, par, NGRID, rho, T, p, c) == 0);
    for (i = 0; i < NGRID; i++) {
        CHECK_CLOSE(p[i], (5.0 / 3.0 - 1.0) * rho[i] * e[i], 1e-14, 0.0);
        CHECK_CLOSE(p[i], rho[i] * 0.7 * T[i], 1e-15, 0.0);
        CHECK_CLOSE(c[i] * c[i], 5.0 / 3.0 * 0.7 * T[i], 1e-14, 0.0);
    }
}

/* ---- registry ------------------------------------------------------------- */

static void check_registry_lookup(void)
{
    char buf[256], tiny[6];
    CHECK(sph_eos_count() >= 2);
    CHECK(sph_eos_at(0) == sph_eos_find("vdw"));       /* the default first */
    CHECK(sph_eos_at(1) == sph_eos_find("ideal_gas"));
    CHECK(sph_eos_find("no_such_eos") == NULL);
    CHECK(sph_eos_find("") == NULL);
    CHECK(sph_eos_find(NULL) == NULL);
    CHECK(sph_eos_find("VDW") == NULL);
    CHECK(sph_eos_type_name(NULL) == NULL);
    CHECK(strcmp(sph_eos_type_name(sph_eos_find("vdw")), "vdw") == 0);
    CHECK(eos_param_index(sph_eos_find("vdw"), "b") >= 0);
    CHECK(eos_param_index(sph_eos_find("vdw"), "gamma") == -1);
    CHECK(eos_param_index(sph_eos_find("vdw"), NULL) == -1);
    CHECK(eos_param_index(NULL, "a") == -1);
    eos_names_list(buf, sizeof buf);
    CHECK_MSG(strncmp(buf, "vdw, ideal_gas", 14) == 0, "names: %s", buf);
    /* Truncated, still terminated. */
    eos_names_list(tiny, sizeof tiny);
    CHECK(strlen(tiny) == sizeof tiny - 1 && strncmp(tiny, "vdw, ", 5) == 0);
    eos_names_list(NULL, 10);
    eos_names_list(tiny, 0);
}

static void check_register_user(void)
{
    char err[256], buf[512];
    size_t n = sph_eos_count();
    CHECK_RC(sph_eos_register(&user_gas, err, sizeof err), SPH_OK);
    CHECK(sph_eos_count() == n + 1);
    CHECK(sph_eos_find("test_user_gas") == &user_gas);
    CHECK(sph_eos_at(n) == &user_gas);
    eos_names_list(buf, sizeof buf);
    CHECK_MSG(strstr(buf, "test_user_gas") != NULL, "names: %s", buf);
    /* Twice, and under a built-in's name: refused, with a message. */
    err[0] = '\0';
    CHECK_RC(sph_eos_register(&user_gas, err, sizeof err), SPH_ERR_TABLE);
    CHECK_MSG(strstr(err, "test_user_gas") != NULL, "err: %s", err);
    {
        static const sph_eos_type fake_vdw = USER_TABLE("vdw");
        CHECK_RC(sph_eos_register(&fake_vdw, err, sizeof err), SPH_ERR_TABLE);
        CHECK(sph_eos_find("vdw") != &fake_vdw);
    }
    CHECK(sph_eos_count() == n + 1);
}

/* Each way a table can be broken is refused, and leaves the registry as it
 * was. */
static void check_register_bad(void)
{
    static const char *const dup_names[] = {"r", "r"};
    static const char *const null_name[] = {"r", NULL};
    static const double bad_def[] = {1.0, 1e9};
    static const double nan_def[] = {1.0, NAN};
    static sph_eos_type bad[13]; /* static: a broken registry may keep them */
    char err[256], small[8];
    size_t n = sph_eos_count(), i;
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        static const sph_eos_type good = USER_TABLE("test_bad");
        bad[i] = good;
    }
    bad[0].version = 0;
    bad[1].version = SPH_EOS_TABLE_VERSION + 1;
    bad[2].name = NULL;
    bad[3].name = "Bad Name";
    bad[4].name = "";
    bad[5].nparams = SPH_EOS_MAX_PARAMS + 1;
    bad[6].nparams = -1;
    bad[7].pressure = NULL;
    bad[8].temperature = NULL;
    bad[9].param_defaults = bad_def;
    bad[10].param_defaults = nan_def;
    bad[11].param_names = dup_names;
    bad[12].param_names = null_name;
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err[0] = '\0';
        CHECK_MSG(sph_eos_register(&bad[i], err, sizeof err) == SPH_ERR_TABLE,
                  "bad table %d", (int)i);
        CHECK_MSG(err[0] != '\0', "bad table %d: no message", (int)i);
        CHECK(eos_table_check(&bad[i], NULL, 0) == SPH_ERR_TABLE);
    }
    CHECK_RC(sph_eos_register(NULL, err, sizeof err), SPH_ERR_NULL);
    /* No buffer, or a short one: still refused, nothing overrun. */
    CHECK_RC(sph_eos_register(&bad[7], NULL, 0), SPH_ERR_TABLE);
    CHECK_RC(sph_eos_register(&bad[7], small, sizeof small), SPH_ERR_TABLE);
    CHECK(strlen(small) == sizeof small - 1);
    CHECK(sph_eos_count() == n);
    CHECK(sph_eos_find("test_bad") == NULL);
}

/* Registration from several threads at once, while others look tables up:
 * nothing lost, nothing doubled. */
#define NTHREADS 4
#define PER_THREAD 4

static char thread_names[NTHREADS * PER_THREAD][24];
static sph_eos_type thread_tables[NTHREADS * PER_THREAD];

static void *register_some(void *arg)
{
    int t = *(const int *)arg, i;
    for (i = 0; i < PER_THREAD; i++) {
        size_t j = sph_eos_count();
        if (sph_eos_register(&thread_tables[t * PER_THREAD + i], NULL, 0))
            return arg; /* non-NULL: failure */
        while (j--)
            (void)sph_eos_type_name(sph_eos_at(j));
    }
    return NULL;
}

static void check_register_threads(void)
{
    pthread_t th[NTHREADS];
    int ids[NTHREADS], i, started = 0;
    size_t n = sph_eos_count();
    for (i = 0; i < NTHREADS * PER_THREAD; i++) {
        static const sph_eos_type good = USER_TABLE("unset");
        snprintf(thread_names[i], sizeof thread_names[i], "test_thread_%d", i);
        thread_tables[i] = good;
        thread_tables[i].name = thread_names[i];
    }
    for (i = 0; i < NTHREADS; i++) {
        ids[i] = i;
        if (pthread_create(&th[i], NULL, register_some, &ids[i]) == 0)
            started++;
    }
    CHECK(started == NTHREADS);
    for (i = 0; i < started; i++) {
        void *ret;
        pthread_join(th[i], &ret);
        CHECK(ret == NULL);
    }
    CHECK(sph_eos_count() == n + (size_t)started * PER_THREAD);
    for (i = 0; i < started * PER_THREAD; i++)
        CHECK(sph_eos_find(thread_names[i]) == &thread_tables[i]);
}

/* At most 64 user tables: the 65th is refused.  nbuiltin is the count
 * before this test registered anything. */
static void check_register_full(size_t nbuiltin)
{
    static char names[64][24];
    static sph_eos_type tables[64];
    static const sph_eos_type good = USER_TABLE("unset");
    char err[256];
    int i, rc = SPH_OK;
    for (i = 0; i < 64 && rc == SPH_OK; i++) {
        snprintf(names[i], sizeof names[i], "test_fill_%d", i);
        tables[i] = good;
        tables[i].name = names[i];
        rc = sph_eos_register(&tables[i], err, sizeof err);
    }
    CHECK_MSG(rc == SPH_ERR_TABLE, "rc %d", rc);
    CHECK_MSG(strstr(err, "64") != NULL, "err: %s", err);
    CHECK(sph_eos_count() == nbuiltin + 64);
}

int main(void)
{
    size_t nbuiltin = sph_eos_count();
    gsl_set_error_handler(count_gsl_error);
    check_registry_lookup();
    check_register_user();
    check_register_bad();
    /* Runs over the built-ins and the user table just registered. */
    check_every_eos();
    check_vdw();
    check_ideal_gas();
    check_register_threads();
    check_every_eos();
    check_register_full(nbuiltin);
    CHECK_MSG(gsl_errors == 0, "libsph reached GSL's error handler %d times",
              gsl_errors);
    return check_summary();
}
