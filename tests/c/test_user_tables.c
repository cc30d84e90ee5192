/*
 * test_user_tables.c - user tables through sph_plugin.h: the tabulated
 * kernel (sph_kernel_tabulated_new), the version-2 context slots of
 * sph_kernel_type, and failing user EOS functions.
 *
 * Tabulated kernel: from samples of cubic_spline and hyperbolic (C2
 * piecewise cubics with breakpoints on the sample grid) the not-a-knot
 * spline reproduces the built-in's W, W', W'' to round-off; off the grid,
 * and for the truncated Gaussian, to the spline's interpolation error.
 * Normalisation by GSL quadrature (independent of the exact piecewise
 * integration libsph does): int W dV = 1 to 1e-8 in 1D, 2D, 3D.  Bad
 * samples, support, count, name and a norm that disagrees with the
 * caller's are refused with a message.
 *
 * EOS: a function that returns non-zero stops sph_init / sph_step with
 * SPH_ERR_CALLBACK and a message naming the EOS and the function; after a
 * failed step the last good state stays readable and steppable.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include "sph/sph.h"
#include "sph/sph_plugin.h"
#include "check.h"

#define PI 3.14159265358979323846
#define QUAD_LIMIT 1000

#define CHECK_RC(call, want)                                              \
    do {                                                                  \
        int check_rc_ = (call);                                           \
        CHECK_MSG(check_rc_ == (want), "%s returned %d, want %d", #call,  \
                  check_rc_, (int)(want));                                \
    } while (0)

static const double H = 0.7;   /* not 1: every h factor is exercised */

/* ---- helpers --------------------------------------------------------------- */

/* n samples of kernel k's f on [0, support] (the last one the inner limit). */
static void sample_kernel(const sph_kernel_type *k, size_t n, double *f)
{
    for (size_t i = 0; i < n; i++) {
        double R = k->support * (double)i / (double)(n - 1);
        f[i] = k->f(i + 1 < n ? R : nextafter(R, 0.0));
    }
}

static sph_kernel_type *tabulate(const char *name, const sph_kernel_type *k, size_t n,
                                 double norms[3])
{
    static double f[4096];
    sph_kernel_type *t = NULL;
    char err[256] = "x";
    sample_kernel(k, n, f);
    int rc = sph_kernel_tabulated_new(name, k->support, n, f, k->norm, &t, norms, err,
                                      sizeof err);
    CHECK_MSG(rc == SPH_OK && t != NULL, "tabulating %s (%zu samples): %d %s", k->name, n,
              rc, err);
    CHECK(err[0] == '\0');
    return t;
}

typedef struct { const sph_kernel_type *k; int dim; } quad_args;

static double shell_integrand(double r, void *p)
{
    static const double unit_surface[3] = {2.0, 2.0 * PI, 4.0 * PI};
    const quad_args *a = p;
    return unit_surface[a->dim - 1] * pow(r, a->dim - 1) * sph_kernel_w(a->k, a->dim, r, H);
}

/* int W dV by GSL's adaptive Gauss-Kronrod quadrature */
static double integral_of_w(const sph_kernel_type *k, int dim)
{
    gsl_integration_workspace *ws = gsl_integration_workspace_alloc(QUAD_LIMIT);
    quad_args a = {k, dim};
    gsl_function F = {shell_integrand, &a};
    double result = NAN, abserr;
    int rc = gsl_integration_qag(&F, 0.0, k->support * H, 1e-13, 1e-12, QUAD_LIMIT,
                                 GSL_INTEG_GAUSS61, ws, &result, &abserr);
    CHECK_MSG(rc == GSL_SUCCESS, "quadrature of %s in %dD: %s", k->name, dim,
              gsl_strerror(rc));
    gsl_integration_workspace_free(ws);
    return result;
}

/* max over r of |W_t - W_k|, |W_t' - W_k'|, |W_t'' - W_k''|, each relative
 * to the built-in's largest |W|, |W'|, |W''| (r on a fine grid including
 * every breakpoint multiple of 1/8 and points just beside them) */
static void compare_kernels(const sph_kernel_type *t, const sph_kernel_type *k, int dim,
                            double err[3])
{
    double scale[3] = {0, 0, 0}, diff[3] = {0, 0, 0};
    const int M = 4000;
    for (int i = 0; i <= M + 16; i++) {
        double r = i <= M ? k->support * H * i / M
                          : (i - M) * 0.125 * H + (i % 2 ? 1e-9 : -1e-9);
        if (!(r >= 0.0) || !(r < k->support * H))
            continue;
        double a[3] = {sph_kernel_w(t, dim, r, H), sph_kernel_dw(t, dim, r, H),
                       sph_kernel_d2w(t, dim, r, H)};
        double b[3] = {sph_kernel_w(k, dim, r, H), sph_kernel_dw(k, dim, r, H),
                       sph_kernel_d2w(k, dim, r, H)};
        for (int j = 0; j < 3; j++) {
            scale[j] = fmax(scale[j], fabs(b[j]));
            diff[j] = fmax(diff[j], fabs(a[j] - b[j]));
        }
    }
    for (int j = 0; j < 3; j++)
        err[j] = diff[j] / scale[j];
}

/* ---- tabulated kernels ------------------------------------------------------- */

static void check_reproduces(const char *builtin, size_t n, double tol_w, double tol_dw,
                             double tol_d2w, double tol_norm)
{
    const sph_kernel_type *k = sph_kernel_find(builtin);
    double norms[3] = {0, 0, 0}, e[3];
    char name[64];
    snprintf(name, sizeof name, "tab_%s_%zu", builtin, n);
    sph_kernel_type *t = tabulate(name, k, n, norms);
    if (!t)
        return;
    CHECK(strcmp(sph_kernel_type_name(t), name) == 0);
    CHECK(sph_kernel_support(t) == k->support);
    CHECK(t->version == 2 && t->f == NULL && t->f_ctx != NULL && t->d2f_ctx != NULL);
    for (int dim = 1; dim <= 3; dim++) {
        CHECK_MSG(norms[dim - 1] == t->norm[dim - 1], "norms_out is the table's norm");
        CHECK_MSG(fabs(norms[dim - 1] / k->norm[dim - 1] - 1.0) <= tol_norm,
                  "%s %zu %dD: norm %.17g, built-in %.17g", builtin, n, dim, norms[dim - 1],
                  k->norm[dim - 1]);
        double I = integral_of_w(t, dim);
        CHECK_MSG(fabs(I - 1.0) <= 1e-8, "%s %zu %dD: int W dV - 1 = %.3g", builtin, n, dim,
                  I - 1.0);
        compare_kernels(t, k, dim, e);
        CHECK_MSG(e[0] <= tol_w && e[1] <= tol_dw && e[2] <= tol_d2w,
                  "%s from %zu samples, %dD: errors W %.3g, W' %.3g, W'' %.3g (want <= %g, "
                  "%g, %g)",
                  builtin, n, dim, e[0], e[1], e[2], tol_w, tol_dw, tol_d2w);
    }
    CHECK(t->f_ctx(t, k->support) == 0.0 && t->f_ctx(t, 10.0) == 0.0);
    CHECK(isnan(t->f_ctx(t, -0.1)) && isnan(t->df_ctx(t, NAN)));
    CHECK_RC(sph_kernel_tabulated_free(&t), SPH_OK);
    CHECK(t == NULL);
}

static void check_tabulated_shapes(void)
{
    /* 65 samples on [0, 2]: breakpoints R = 1, 2 on the grid, exact */
    check_reproduces("cubic_spline", 65, 1e-13, 1e-12, 1e-10, 1e-13);
    /* the peaked hyperbolic kernel: f'(0) = -6, not 0; not-a-knot keeps it */
    check_reproduces("hyperbolic", 65, 1e-13, 1e-12, 1e-10, 1e-13);
    /* the smallest count, 4 samples: the single cubic through them (a
     * shape check only, it is not the cubic spline) */
    {
        double f[4] = {1.0, 0.5, 0.0, 0.0}, norms[3];
        sph_kernel_type *t = NULL;
        CHECK_RC(sph_kernel_tabulated_new("tab_four", 2.0, 4, f, NULL, &t, norms, NULL, 0),
                 SPH_OK);
        /* the cubic through (0, 1), (2/3, 1/2), (4/3, 0), (2, 0): Lagrange
         * gives p(1) = -1/16 + 9/32 = 7/32 */
        CHECK_CLOSE(t->f_ctx(t, 1.0), 7.0 / 32.0, 1e-14, 0.0);
        CHECK_CLOSE(t->f_ctx(t, 2.0 / 3.0), 0.5, 1e-14, 0.0);
        CHECK_CLOSE(t->f_ctx(t, 4.0 / 3.0), 0.0, 0.0, 1e-14);
        for (int dim = 1; dim <= 3; dim++)
            CHECK(fabs(integral_of_w(t, dim) - 1.0) < 1e-8);
        CHECK_RC(sph_kernel_tabulated_free(&t), SPH_OK);
    }
    /* off the grid (99 intervals: R = 1 falls inside one): the spline of a
     * function whose f''' jumps: errors O(step^3), O(step^2), O(step) for
 * f, f', f'' near it */
    check_reproduces("cubic_spline", 100, 2e-6, 2e-4, 2e-2, 1e-7);
    /* a smooth non-polynomial kernel cut off with a jump: 301 samples on
     * [0, 3]: errors O(step^4), O(step^3), O(step^2) for f, f', f'' */
    check_reproduces("gaussian", 301, 1e-8, 1e-5, 2e-3, 1e-9);
}

/* Refusals: code, *out NULL, a message with the given fragment. */
static void expect_refused(const char *name, double support, size_t n, const double *f,
                           const double *expected, int code, const char *fragment)
{
    char err[512] = "";
    sph_kernel_type *t = (sph_kernel_type *)&err; /* non-NULL: must be cleared */
    int rc = sph_kernel_tabulated_new(name, support, n, f, expected, &t, NULL, err, sizeof err);
    CHECK_MSG(rc == code, "%s: returned %d, want %d (%s)", fragment, rc, code, err);
    CHECK_MSG(t == NULL, "%s: *out not NULL after a refusal", fragment);
    CHECK_MSG(strstr(err, fragment) != NULL, "message '%s' lacks '%s'", err, fragment);
}

static void check_tabulated_refusals(void)
{
    const sph_kernel_type *cs = sph_kernel_find("cubic_spline");
    double f[65], bad[65], norms[3] = {-1, -1, -1};
    double twice[3] = {2 * cs->norm[0], 2 * cs->norm[1], 2 * cs->norm[2]};
    double close_enough[3] = {cs->norm[0] * (1 + 1e-5), 0.0, -1.0}; /* 0, < 0: unchecked */
    sph_kernel_type *t = NULL;
    char small[12];

    sample_kernel(cs, 65, f);
    memcpy(bad, f, sizeof bad);
    bad[5] = NAN;
    expect_refused("tab_bad", 2.0, 65, bad, NULL, SPH_ERR_TABLE, "sample 5");
    bad[5] = INFINITY;
    expect_refused("tab_bad", 2.0, 65, bad, NULL, SPH_ERR_TABLE, "sample 5");
    expect_refused("tab_bad", -2.0, 65, f, NULL, SPH_ERR_TABLE, "support");
    expect_refused("tab_bad", 0.0, 65, f, NULL, SPH_ERR_TABLE, "support");
    expect_refused("tab_bad", NAN, 65, f, NULL, SPH_ERR_TABLE, "support");
    expect_refused("tab_bad", INFINITY, 65, f, NULL, SPH_ERR_TABLE, "support");
    expect_refused("tab_bad", 2.0, 3, f, NULL, SPH_ERR_TABLE, "got 3");
    expect_refused("tab_bad", 2.0, 0, f, NULL, SPH_ERR_TABLE, "need 4");
    expect_refused("tab_bad", 2.0, (size_t)SPH_KERNEL_TABULATED_MAX_SAMPLES + 1, f, NULL,
                   SPH_ERR_TABLE, "need 4");
    expect_refused("Bad Name", 2.0, 65, f, NULL, SPH_ERR_TABLE, "invalid");
    expect_refused("", 2.0, 65, f, NULL, SPH_ERR_TABLE, "invalid");
    expect_refused(NULL, 2.0, 65, f, NULL, SPH_ERR_NULL, "name");
    expect_refused("tab_bad", 2.0, 65, NULL, NULL, SPH_ERR_NULL, "sample array");
    for (int i = 0; i < 65; i++)
        bad[i] = -f[i];
    expect_refused("tab_bad", 2.0, 65, bad, NULL, SPH_ERR_TABLE, "positive integral");
    /* samples that do not match the norm the caller expects */
    expect_refused("tab_bad", 2.0, 65, f, twice, SPH_ERR_TABLE, "expected norm");
    for (int i = 0; i < 65; i++)
        bad[i] = 3.0 * f[i];   /* f scaled: the shape is fine, the caller's norm not */
    expect_refused("tab_bad", 2.0, 65, bad, cs->norm, SPH_ERR_TABLE, "in 1D");
    /* ... without expected norms the same samples are fine: norm / 3 */
    CHECK_RC(sph_kernel_tabulated_new("tab_scaled", 2.0, 65, bad, NULL, &t, norms, NULL, 0),
             SPH_OK);
    CHECK_CLOSE(norms[1], cs->norm[1] / 3.0, 1e-13, 0.0);
    CHECK_RC(sph_kernel_tabulated_free(&t), SPH_OK);
    CHECK_RC(sph_kernel_tabulated_new("tab_close", 2.0, 65, f, close_enough, &t, NULL, NULL,
                                      0), SPH_OK);
    CHECK_RC(sph_kernel_tabulated_free(&t), SPH_OK);
    CHECK_RC(sph_kernel_tabulated_new("tab_x", 2.0, 65, f, NULL, NULL, NULL, NULL, 0),
             SPH_ERR_NULL);
    /* a short message buffer is safe and truncated */
    CHECK_RC(sph_kernel_tabulated_new("tab_x", -1.0, 65, f, NULL, &t, NULL, small, sizeof small),
             SPH_ERR_TABLE);
    CHECK(strlen(small) == sizeof small - 1);
    CHECK(sph_kernel_find("tab_bad") == NULL);
}

static double bogus(const sph_kernel_type *self, double R)
{
    (void)self;
    (void)R;
    return 999.0;
}

static double quartic_f(double R) { return R < 1.0 ? pow(1.0 - R, 3) * (1.0 + 3.0 * R) : 0.0; }
static double quartic_df(double R) { return R < 1.0 ? -12.0 * R * (1.0 - R) * (1.0 - R) : 0.0; }

static double quartic_f_ctx(const sph_kernel_type *self, double R)
{
    (void)self;
    return quartic_f(R);
}

static double quartic_df_ctx(const sph_kernel_type *self, double R)
{
    (void)self;
    return quartic_df(R);
}

/* Freeing, registering, and the version-1 / version-2 slot rules. */
static void check_tables_and_versions(void)
{
    const sph_kernel_type *cs = sph_kernel_find("cubic_spline");
    double f[65];
    char err[256];
    sph_kernel_type *t = NULL, *none = NULL, copy = *cs;
    /* registered tables must outlive the process: static */
    static sph_kernel_type v1 = {
        .version = 1, .name = "test_v1", .support = 1.0,
        .norm = {5.0 / 4.0, 5.0 / PI, 105.0 / (16.0 * PI)},
        .f = quartic_f, .df = quartic_df,
        /* a version-1 table has no _ctx slots: libsph must not read these */
        .f_ctx = bogus, .df_ctx = bogus, .d2f_ctx = bogus,
    };
    static sph_kernel_type v2_ctx, v2_both;
    sph_kernel_type v1_ctx_only = v1, v2_bad;   /* refused: may be local */
    v2_ctx = v2_both = v1;

    /* free: NULL-safe, only our tables, never a registered one */
    CHECK_RC(sph_kernel_tabulated_free(NULL), SPH_OK);
    CHECK_RC(sph_kernel_tabulated_free(&none), SPH_OK);
    sph_kernel_type *p = &copy;
    CHECK_RC(sph_kernel_tabulated_free(&p), SPH_ERR_TABLE);
    CHECK(p == &copy);
    sample_kernel(cs, 65, f);
    CHECK_RC(sph_kernel_tabulated_new("tab_registered", 2.0, 65, f, NULL, &t, NULL, err,
                                      sizeof err), SPH_OK);
    CHECK_RC(sph_kernel_register(t, err, sizeof err), SPH_OK);
    CHECK(sph_kernel_find("tab_registered") == t);
    CHECK_RC(sph_kernel_tabulated_free(&t), SPH_ERR_STATE);
    CHECK(t != NULL && sph_kernel_find("tab_registered") == t);

    /* version 1: plain slots only, whatever lies beyond */
    CHECK_RC(sph_kernel_register(&v1, err, sizeof err), SPH_OK);
    CHECK_CLOSE(sph_kernel_w(&v1, 2, 0.35, 1.0), v1.norm[1] * quartic_f(0.35), 1e-15, 0);
    v1_ctx_only.name = "test_v1_ctx_only";
    v1_ctx_only.f = NULL;
    CHECK_RC(sph_kernel_register(&v1_ctx_only, err, sizeof err), SPH_ERR_TABLE);
    CHECK(strstr(err, "f and df") != NULL);
    /* version 2: the _ctx slots win where set; plain slots may be NULL */
    v2_both.version = 2;
    v2_both.name = "test_v2_both";
    CHECK_RC(sph_kernel_register(&v2_both, err, sizeof err), SPH_OK);
    CHECK(sph_kernel_w(&v2_both, 2, 0.35, 1.0) == v1.norm[1] * 999.0);
    CHECK(sph_kernel_d2w(&v2_both, 2, 0.35, 1.0) == v1.norm[1] * 999.0);
    v2_ctx.version = 2;
    v2_ctx.name = "test_v2_ctx";
    v2_ctx.f = v2_ctx.df = NULL;
    v2_ctx.f_ctx = quartic_f_ctx;
    v2_ctx.df_ctx = quartic_df_ctx;
    v2_ctx.d2f_ctx = NULL;   /* -> differences of df_ctx */
    CHECK_RC(sph_kernel_register(&v2_ctx, err, sizeof err), SPH_OK);
    CHECK_CLOSE(sph_kernel_w(&v2_ctx, 3, 0.35, 1.0), v1.norm[2] * quartic_f(0.35), 1e-15, 0);
    CHECK_CLOSE(sph_kernel_dw(&v2_ctx, 3, 0.35, 1.0), v1.norm[2] * quartic_df(0.35), 1e-15, 0);
    /* f'' = -12 (1 - R)(1 - 3R) */
    CHECK_CLOSE(sph_kernel_d2w(&v2_ctx, 3, 0.35, 1.0),
                v1.norm[2] * -12.0 * (1 - 0.35) * (1 - 3 * 0.35), 1e-8, 1e-10);
    v2_bad = v2_ctx;
    v2_bad.name = "test_v2_none";
    v2_bad.df_ctx = NULL;
    CHECK_RC(sph_kernel_register(&v2_bad, err, sizeof err), SPH_ERR_TABLE);
    CHECK(strstr(err, "df_ctx") != NULL);
    v2_bad.df_ctx = quartic_df_ctx;
    v2_bad.version = SPH_KERNEL_TABLE_VERSION + 1;
    CHECK_RC(sph_kernel_register(&v2_bad, err, sizeof err), SPH_ERR_TABLE);
    CHECK(sph_kernel_find("test_v2_none") == NULL);
}

/* ---- simulations -------------------------------------------------------------- */

#define NS 10
#define NP (NS * NS)

static sph_sim *make_sim(const sph_kernel_type *kernel, const sph_eos_type *eos)
{
    static double pos[2 * NP], mass[NP], temp[NP];
    sph_sim *sim = NULL;
    for (int i = 0; i < NS; i++)
        for (int j = 0; j < NS; j++) {
            pos[2 * (i * NS + j)] = i;
            pos[2 * (i * NS + j) + 1] = j;
            mass[i * NS + j] = 1.0;
            temp[i * NS + j] = 0.2;
        }
    CHECK_OK(sph_sim_create(2, &sim));
    CHECK_OK(sph_use_kernel(sim, kernel));
    CHECK_OK(sph_use_eos(sim, eos));
    CHECK_OK(sph_set_param(sim, "h", 1.0));
    CHECK_OK(sph_set_param(sim, "H", 2.0));
    CHECK_OK(sph_set_param(sim, "dt", 0.01));
    CHECK_OK(sph_set_param(sim, "eta", 1.0));
    CHECK_OK(sph_add_particles(sim, NP, pos, NULL, mass, temp));
    return sim;
}

/* The tabulated cubic spline runs like the built-in one (round-off). */
static void check_tabulated_in_a_run(void)
{
    const sph_kernel_type *cs = sph_kernel_find("cubic_spline");
    const sph_eos_type *vdw = sph_eos_find("vdw");
    double norms[3], a[NP], b[NP], diff = 0.0;
    sph_kernel_type *t = tabulate("tab_run", cs, 65, norms);
    sph_sim *s1 = make_sim(cs, vdw), *s2 = make_sim(t, vdw);
    CHECK(strcmp(sph_kernel_name(s2), "tab_run") == 0);
    CHECK_OK(sph_init(s1));
    CHECK_OK(sph_init(s2));
    CHECK_OK(sph_step(s1, 20));
    CHECK_OK(sph_step(s2, 20));
    CHECK_OK(sph_get_field(s1, "density", a, NP));
    CHECK_OK(sph_get_field(s2, "density", b, NP));
    for (int i = 0; i < NP; i++)
        diff = fmax(diff, fabs(a[i] - b[i]));
    CHECK_MSG(diff < 1e-11, "tabulated vs built-in cubic_spline: max |drho| = %.3g", diff);
    sph_sim_destroy(&s1);
    sph_sim_destroy(&s2);
    CHECK_RC(sph_kernel_tabulated_free(&t), SPH_OK);
}

/* An EOS that is vdw except that one function fails on its k-th call. */
enum { F_PRESSURE, F_TEMPERATURE, F_ENERGY, F_COHESIVE, F_COUNT };
static long calls[F_COUNT], fail_at[F_COUNT];

static int failing(int which)
{
    return ++calls[which] == fail_at[which];
}

static int fail_pressure(const sph_eos_type *e, const double *p, size_t n, const double *rho,
                         const double *T, double *pr, double *c)
{
    return failing(F_PRESSURE) ? 1 : sph_eos_find("vdw")->pressure(e, p, n, rho, T, pr, c);
}

static int fail_temperature(const sph_eos_type *e, const double *p, size_t n,
                            const double *rho, const double *en, double *T)
{
    return failing(F_TEMPERATURE) ? 1 : sph_eos_find("vdw")->temperature(e, p, n, rho, en, T);
}

static int fail_energy(const sph_eos_type *e, const double *p, size_t n, const double *rho,
                       const double *T, double *en)
{
    return failing(F_ENERGY) ? 1 : sph_eos_find("vdw")->energy(e, p, n, rho, T, en);
}

static int fail_cohesive(const sph_eos_type *e, const double *p, size_t n, const double *rhoH,
                         double *pc)
{
    return failing(F_COHESIVE) ? 1 : sph_eos_find("vdw")->cohesive(e, p, n, rhoH, pc);
}

static double nan_max_density(const sph_eos_type *e, const double *p)
{
    (void)e;
    (void)p;
    return NAN;
}

static sph_eos_type failing_eos(void)
{
    sph_eos_type e = *sph_eos_find("vdw");
    e.name = "test_failing_vdw";
    e.pressure = fail_pressure;
    e.temperature = fail_temperature;
    e.energy = fail_energy;
    e.cohesive = fail_cohesive;
    memset(calls, 0, sizeof calls);
    memset(fail_at, 0, sizeof fail_at);
    return e;
}

static void expect_message(const sph_sim *sim, const char *function)
{
    const char *msg = sph_last_error(sim);
    CHECK_MSG(strstr(msg, "EOS 'test_failing_vdw'") && strstr(msg, function),
              "message '%s' should name the EOS and '%s'", msg, function);
}

static void check_eos_failures(void)
{
    const sph_kernel_type *k = sph_kernel_find("hyperbolic");
    static const char *const names[F_COUNT] = {"pressure", "temperature", "energy",
                                               "cohesive"};
    double rho[NP];

    /* each function failing at sph_init */
    for (int f = 0; f < F_COUNT; f++) {
        sph_eos_type e = failing_eos();
        fail_at[f] = 1;
        sph_sim *sim = make_sim(k, &e);
        CHECK_RC(sph_init(sim), SPH_ERR_CALLBACK);
        expect_message(sim, names[f]);
        sph_sim_destroy(&sim);
    }

    /* pressure failing in the 4th step: the state of step 3 is kept */
    {
        sph_eos_type e = failing_eos();
        sph_sim *sim = make_sim(k, &e);
        CHECK_OK(sph_init(sim));
        CHECK_OK(sph_step(sim, 3));
        fail_at[F_PRESSURE] = calls[F_PRESSURE] + 1;
        CHECK_RC(sph_step(sim, 10), SPH_ERR_CALLBACK);
        expect_message(sim, "pressure");
        CHECK(strstr(sph_last_error(sim), "step") != NULL);
        CHECK(sph_step_count(sim) == 3);
        CHECK_OK(sph_get_field(sim, "density", rho, NP));
        CHECK(isfinite(rho[0]) && rho[0] > 0.0);
        /* the EOS recovers: the simulation steps on */
        CHECK_OK(sph_step(sim, 2));
        CHECK(sph_step_count(sim) == 5);
        sph_sim_destroy(&sim);
    }

    /* a max_density slot returning NaN is a failure, not "no limit" */
    {
        sph_eos_type e = failing_eos();
        e.max_density = nan_max_density;
        sph_sim *sim = make_sim(k, &e);
        CHECK_RC(sph_init(sim), SPH_ERR_CALLBACK);
        expect_message(sim, "max_density");
        sph_sim_destroy(&sim);
    }
}

int main(void)
{
    gsl_set_error_handler_off();   /* the test's own quadrature; libsph never does */
    check_tabulated_shapes();
    check_tabulated_refusals();
    check_tables_and_versions();
    check_tabulated_in_a_run();
    check_eos_failures();
    return check_summary();
}
