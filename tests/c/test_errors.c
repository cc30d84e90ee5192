/*
 * test_errors.c - bad input gets a specific status code and a message that
 * names the parameter, the value and the valid range; nothing already
 * computed is lost; a blown-up run stops with SPH_ERR_UNSTABLE naming step,
 * particle and quantity and keeps the last good state.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"
#include "sph/sph.h"

#define CHECK_ERR(call, code, sim, needle)                                       \
    do {                                                                         \
        int rc_ = (call);                                                        \
        CHECK_MSG(rc_ == (code), "%s returned %d, want %d", #call, rc_, (code)); \
        CHECK_MSG(strstr(sph_last_error(sim), (needle)) != NULL,                \
                  "message '%s' lacks '%s'", sph_last_error(sim), (needle));     \
    } while (0)

static void lattice(int dim, int ns, double dx, double *pos, double *m, double *T, double T0)
{
    size_t n = 1;
    for (int d = 0; d < dim; d++)
        n *= (size_t)ns;
    for (size_t i = 0; i < n; i++) {
        size_t rest = i;
        for (int d = 0; d < dim; d++) {
            pos[i * (size_t)dim + (size_t)d] = dx * (double)(rest % (size_t)ns);
            rest /= (size_t)ns;
        }
        m[i] = 1.0;
        T[i] = T0;
    }
}

static void create_errors(void)
{
    sph_sim *sim = NULL;
    CHECK(sph_sim_create(2, NULL) == SPH_ERR_NULL);
    CHECK(sph_sim_create(4, &sim) == SPH_ERR_DIM);
    CHECK(sim != NULL && strstr(sph_last_error(sim), "got 4") != NULL);
    CHECK(sph_set_param(sim, "h", 1.0) == SPH_ERR_STATE); /* failed handle */
    sph_sim_destroy(&sim);
    CHECK(sim == NULL);
    sph_sim_destroy(&sim); /* NULL-safe */
    sph_sim_destroy(NULL);
    CHECK(sph_sim_create(0, &sim) == SPH_ERR_DIM);
    sph_sim_destroy(&sim);
    CHECK(strcmp(sph_strerror(SPH_ERR_RANGE), "value outside its valid range") == 0);
    CHECK(strcmp(sph_strerror(12345), "unknown status code") == 0);
    CHECK(sph_version_number() == SPH_VERSION_NUMBER);
    CHECK(sph_last_error(NULL) != NULL);
}

static void parameter_errors(void)
{
    sph_sim *sim;
    CHECK_OK(sph_sim_create(2, &sim));
    /* every key: NaN and a value beyond each finite bound are refused */
    for (size_t k = 0;; k++) {
        const char *key = sph_param_key(sim, k);
        if (!key)
            break;
        double lo, hi, def, before, after;
        const char *desc;
        CHECK_OK(sph_param_info(sim, key, &lo, &hi, &def, &desc));
        CHECK_OK(sph_get_param(sim, key, &before));
        CHECK_ERR(sph_set_param(sim, key, NAN), SPH_ERR_RANGE, sim, key);
        if (isfinite(lo))
            CHECK_ERR(sph_set_param(sim, key, lo - 1.0 - fabs(lo)), SPH_ERR_RANGE, sim, "must be");
        if (isfinite(hi))
            CHECK_ERR(sph_set_param(sim, key, hi + 1.0 + fabs(hi)), SPH_ERR_RANGE, sim, "must be");
        CHECK_OK(sph_get_param(sim, key, &after));
        CHECK(memcmp(&before, &after, sizeof before) == 0); /* unchanged, NaN too */
    }
    CHECK_ERR(sph_set_param(sim, "h", -1.0), SPH_ERR_RANGE, sim, "parameter 'h' must be in (0, inf), got -1");
    CHECK_ERR(sph_set_param(sim, "b", -0.5), SPH_ERR_RANGE, sim, "'b'");
    CHECK_ERR(sph_set_param(sim, "thermostat_every", 2.5), SPH_ERR_RANGE, sim, "integer");
    CHECK_ERR(sph_set_param(sim, "hh", 1.0), SPH_ERR_UNKNOWN_KEY, sim, "valid keys: h, H");
    double v;
    CHECK_ERR(sph_get_param(sim, "nope", &v), SPH_ERR_UNKNOWN_KEY, sim, "nope");
    CHECK(sph_get_param(sim, NULL, &v) == SPH_ERR_NULL);
    CHECK(sph_set_param(NULL, "h", 1.0) == SPH_ERR_NULL);
    /* options */
    CHECK_ERR(sph_set_option(sim, "density", "sumation"), SPH_ERR_OPTION, sim,
              "continuity, summation, normalized");
    CHECK_ERR(sph_set_option(sim, "integrator", "rk4"), SPH_ERR_OPTION, sim, "leapfrog, midpoint");
    CHECK_ERR(sph_set_option(sim, "periodic", "xz"), SPH_ERR_OPTION, sim, "dim = 2");
    CHECK_ERR(sph_set_option(sim, "periodic", "xx"), SPH_ERR_OPTION, sim, "distinct");
    CHECK_ERR(sph_set_option(sim, "flux", "none"), SPH_ERR_UNKNOWN_KEY, sim, "valid options");
    CHECK(sph_set_option(sim, "density", NULL) == SPH_ERR_NULL);
    char buf[32];
    CHECK_OK(sph_set_option(sim, "periodic", "yx"));
    CHECK_OK(sph_get_option(sim, "periodic", buf, sizeof buf));
    CHECK(strcmp(buf, "xy") == 0);
    CHECK(sph_get_option(sim, "periodic", buf, 2) == SPH_ERR_SIZE);
    CHECK_OK(sph_set_option(sim, "periodic", "none"));
    /* tables */
    CHECK_ERR(sph_set_kernel(sim, "gauss"), SPH_ERR_UNKNOWN_KERNEL, sim, "hyperbolic");
    CHECK_ERR(sph_set_eos(sim, "vdW"), SPH_ERR_UNKNOWN_EOS, sim, "vdw");
    CHECK(sph_set_kernel(sim, NULL) == SPH_ERR_NULL);
    CHECK(strcmp(sph_kernel_name(sim), "hyperbolic") == 0);
    /* EOS parameters follow the EOS */
    CHECK_OK(sph_set_eos(sim, "ideal_gas"));
    CHECK_ERR(sph_set_param(sim, "a", 2.0), SPH_ERR_UNKNOWN_KEY, sim, "gamma");
    CHECK_OK(sph_set_eos(sim, "vdw"));
    CHECK_OK(sph_get_param(sim, "a", &v));
    CHECK(v == 2.0);
    sph_sim_destroy(&sim);
}

static void particle_errors(void)
{
    sph_sim *sim;
    CHECK_OK(sph_sim_create(2, &sim));
    CHECK_OK(sph_set_param(sim, "h", 1.0));
    CHECK_ERR(sph_init(sim), SPH_ERR_PARTICLES, sim, "no particles");
    double pos[8] = {0, 0, 1, 0, 0, 1, 1, 1}, m[4] = {1, 1, 1, 1}, T[4] = {0.3, 0.3, 0.3, 0.3};
    double bad[8] = {0, 0, 1, NAN, 0, 1, 1, 1};
    CHECK_ERR(sph_add_particles(sim, 4, bad, NULL, m, T), SPH_ERR_PARTICLES, sim, "position value 3");
    double badm[4] = {1, 0, 1, 1};
    CHECK_ERR(sph_add_particles(sim, 4, pos, NULL, badm, T), SPH_ERR_PARTICLES, sim, "mass of particle 1");
    double badT[4] = {0.3, 0.3, -1, INFINITY};
    CHECK_ERR(sph_add_particles(sim, 4, pos, NULL, m, badT), SPH_ERR_PARTICLES, sim, "temperature");
    CHECK(sph_add_particles(sim, 4, NULL, NULL, m, T) == SPH_ERR_NULL);
    CHECK(sph_count(sim) == 0); /* nothing added by the failed calls */
    CHECK_OK(sph_add_particles(sim, 4, pos, NULL, m, T));
    CHECK_ERR(sph_add_particles(sim, 1, pos + 2, NULL, m, T), SPH_ERR_PARTICLES, sim,
              "particles 1 and 4 coincide"); /* coincides with particle 1 */
    double twins[4] = {5, 5, 5, 5};
    CHECK_ERR(sph_add_particles(sim, 2, twins, NULL, m, T), SPH_ERR_PARTICLES, sim, "coincide");
    CHECK(sph_count(sim) == 4);
    CHECK(sph_step(sim, 1) == SPH_ERR_STATE);
    double out[4];
    CHECK_ERR(sph_get_field(sim, "densty", out, 4), SPH_ERR_UNKNOWN_FIELD, sim, "density_long");
    CHECK_ERR(sph_get_field(sim, "mass", out, 3), SPH_ERR_SIZE, sim, "len = 4");
    sph_sim_destroy(&sim);

    /* too dense a start for the vdw EOS */
    CHECK_OK(sph_sim_create(2, &sim));
    CHECK_OK(sph_set_param(sim, "h", 1.0));
    double p2[18], m2[9], T2[9];
    lattice(2, 3, 0.5, p2, m2, T2, 0.3);
    CHECK_OK(sph_add_particles(sim, 9, p2, NULL, m2, T2));
    CHECK_ERR(sph_init(sim), SPH_ERR_PARTICLES, sim, "EOS limit");
    sph_sim_destroy(&sim);

    /* periodic box shorter than the interaction radius */
    CHECK_OK(sph_sim_create(1, &sim));
    CHECK_OK(sph_set_param(sim, "h", 1.0));
    CHECK_OK(sph_set_option(sim, "periodic", "x"));
    CHECK_OK(sph_set_param(sim, "box_min_x", 0.0));
    CHECK_OK(sph_set_param(sim, "box_max_x", 3.0));
    CHECK_OK(sph_add_particles(sim, 2, (double[]){0.5, 1.5}, NULL, m, T));
    CHECK_ERR(sph_init(sim), SPH_ERR_DOMAIN, sim, "interaction radius 4");
    sph_sim_destroy(&sim);
}

/* A collapsing block with far too large a fixed step must stop with
 * SPH_ERR_UNSTABLE, keep the last good state and be steppable again. */
static void blow_up(void)
{
    sph_sim *sim;
    CHECK_OK(sph_sim_create(2, &sim));
    enum { NS = 10, N = NS * NS };
    double pos[2 * N], m[N], T[N];
    lattice(2, NS, 1.0, pos, m, T, 0.2);
    CHECK_OK(sph_set_param(sim, "h", 1.0));
    CHECK_OK(sph_set_param(sim, "eta", 1.0));
    CHECK_OK(sph_set_param(sim, "dt", 0.6));
    CHECK_OK(sph_add_particles(sim, N, pos, NULL, m, T));
    CHECK_OK(sph_init(sim));
    int rc = SPH_OK;
    long good_step = 0;
    double good_time = 0, x_good[2 * N], x_after[2 * N];
    for (int k = 0; k < 200 && rc == SPH_OK; k++) {
        CHECK_OK(sph_get_field(sim, "position", x_good, 2 * N));
        good_step = sph_step_count(sim);
        good_time = sph_time(sim);
        rc = sph_step(sim, 1);
    }
    CHECK_MSG(rc == SPH_ERR_UNSTABLE, "rc %d: %s", rc, sph_last_error(sim));
    const char *msg = sph_last_error(sim);
    CHECK_MSG(strstr(msg, "step") && strstr(msg, "particle"), "message: %s", msg);
    printf("blow-up message: %s\n", msg);
    CHECK(sph_step_count(sim) == good_step);
    CHECK(sph_time(sim) == good_time);
    CHECK_OK(sph_get_field(sim, "position", x_after, 2 * N));
    CHECK(memcmp(x_good, x_after, sizeof x_good) == 0);
    double rho[N];
    CHECK_OK(sph_get_field(sim, "density", rho, N));
    for (int i = 0; i < N; i++)
        CHECK(isfinite(rho[i]) && rho[i] < 2.0);
    sph_sim_destroy(&sim);
}

/* sph_dependency_version: "MAJOR.MINOR.RELEASE" of HDF5 and GSL, header and
 * library, and the documented errors */
static void dependency_versions(void)
{
    const char *names[] = {"hdf5", "gsl"};
    for (int k = 0; k < 2; k++)
        for (int which = 0; which < 2; which++) {
            char buf[64];
            unsigned major, minor;
            CHECK_OK(sph_dependency_version(names[k], which, buf, sizeof buf));
            CHECK(sscanf(buf, "%u.%u", &major, &minor) == 2);
            CHECK(major >= 1 && strlen(buf) >= 3);
            char tiny[3];
            CHECK(sph_dependency_version(names[k], which, tiny, sizeof tiny) == SPH_ERR_SIZE);
        }
    char buf[64];
    CHECK(sph_dependency_version("zlib", 0, buf, sizeof buf) == SPH_ERR_UNKNOWN_KEY);
    CHECK(sph_dependency_version("gsl", 2, buf, sizeof buf) == SPH_ERR_RANGE);
    CHECK(sph_dependency_version(NULL, 0, buf, sizeof buf) == SPH_ERR_NULL);
    CHECK(sph_dependency_version("gsl", 0, NULL, 8) == SPH_ERR_NULL);
}

int main(void)
{
    create_errors();
    dependency_versions();
    parameter_errors();
    particle_errors();
    blow_up();
    return check_summary();
}
