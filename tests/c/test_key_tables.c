/*
 * test_key_tables.c - the key descriptions without a simulation
 * (sph_param_count/describe, sph_eos_param_count/describe,
 * sph_option_count/describe) list the same keys as the handle's listings,
 * and every bound and flag they state is what sph_set_param and
 * sph_set_option enforce: an open bound is refused and a closed one
 * accepted, an integer key refuses a fraction, a frozen key refuses a change
 * after sph_init and the others accept one, each option accepts each of its
 * choices and starts at the first.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "check.h"
#include "sph/sph.h"

static sph_param_desc param_desc(size_t k)
{
    sph_param_desc d;
    memset(&d, 0, sizeof d);
    d.size = sizeof d;
    CHECK_OK(sph_param_describe(k, &d));
    return d;
}

/* A 2D simulation of 6 x 6 particles, drop2d's set-up, initialised. */
static sph_sim *initialised_sim(void)
{
    sph_sim *sim = NULL;
    CHECK_OK(sph_sim_create(2, &sim));
    double pos[72], m[36], T[36];
    for (int i = 0; i < 36; i++) {
        pos[2 * i] = i % 6;
        pos[2 * i + 1] = i / 6;
        m[i] = 1.0;
        T[i] = 0.2;
    }
    CHECK_OK(sph_set_param(sim, "h", 1.0));
    CHECK_OK(sph_add_particles(sim, 36, pos, NULL, m, T));
    CHECK_OK(sph_init(sim));
    return sim;
}

static void params_match_the_handle(void)
{
    size_t n = sph_param_count();
    CHECK(n > 20);
    for (size_t k = 0; k < n; k++) {
        sph_param_desc d = param_desc(k);
        CHECK_MSG(d.name && strcmp(d.name, sph_param_key(NULL, k)) == 0, "key %zu: %s", k,
                  d.name ? d.name : "(null)");
        double lo, hi, def;
        const char *text;
        CHECK_OK(sph_param_info(NULL, d.name, &lo, &hi, &def, &text));
        CHECK(lo == d.min && hi == d.max && text == d.description);
        CHECK((isnan(def) && isnan(d.def)) || def == d.def);
    }
    CHECK(sph_param_key(NULL, n) == NULL);   /* no EOS keys without a handle */
}

/* What the flags say is what sph_set_param does, before init. */
static void param_bounds_enforced(void)
{
    sph_sim *sim = NULL;
    CHECK_OK(sph_sim_create(3, &sim));
    for (size_t k = 0; k < sph_param_count(); k++) {
        sph_param_desc d = param_desc(k);
        if (isfinite(d.min)) {
            int rc = sph_set_param(sim, d.name, d.min);
            CHECK_MSG((rc == SPH_OK) == !(d.flags & SPH_KEY_MIN_OPEN),
                      "%s = min %g: status %d, flags %u", d.name, d.min, rc, d.flags);
            CHECK_MSG(sph_set_param(sim, d.name, nextafter(d.min, -INFINITY)) ==
                          SPH_ERR_RANGE, "%s below min accepted", d.name);
        }
        if (isfinite(d.max)) {
            int rc = sph_set_param(sim, d.name, d.max);
            CHECK_MSG((rc == SPH_OK) == !(d.flags & SPH_KEY_MAX_OPEN),
                      "%s = max %g: status %d, flags %u", d.name, d.max, rc, d.flags);
            CHECK_MSG(sph_set_param(sim, d.name, nextafter(d.max, INFINITY)) ==
                          SPH_ERR_RANGE, "%s above max accepted", d.name);
        }
        /* a value inside: 1.5 past a finite closed min, else 1.5 */
        double inside = isfinite(d.min) ? d.min + 1.5 : 1.5;
        if (inside < d.max) {
            int rc = sph_set_param(sim, d.name, inside);
            CHECK_MSG((rc == SPH_OK) == !(d.flags & SPH_KEY_INTEGER),
                      "%s = %g: status %d, flags %u", d.name, inside, rc, d.flags);
        }
    }
    sph_sim_destroy(&sim);
}

/* A frozen key refuses a change after sph_init, the others accept one. */
static void frozen_flag_enforced(void)
{
    sph_sim *sim = initialised_sim();
    for (size_t k = 0; k < sph_param_count(); k++) {
        sph_param_desc d = param_desc(k);
        double v;
        CHECK_OK(sph_get_param(sim, d.name, &v));
        if (isnan(v))
            continue;   /* unset (box bounds, thermostat_T): NaN is out of range */
        int rc = sph_set_param(sim, d.name, v);
        CHECK_MSG(rc == ((d.flags & SPH_KEY_FROZEN) ? SPH_ERR_STATE : SPH_OK),
                  "%s after init: status %d, flags %u", d.name, rc, d.flags);
    }
    const sph_eos_type *vdw = sph_eos_find("vdw");
    CHECK(sph_eos_param_count(vdw) == 3);
    for (size_t k = 0; k < sph_eos_param_count(vdw); k++) {
        sph_param_desc d;
        d.size = sizeof d;
        CHECK_OK(sph_eos_param_describe(vdw, k, &d));
        CHECK(strcmp(d.name, sph_param_key(sim, sph_param_count() + k)) == 0);
        CHECK(d.flags == SPH_KEY_FROZEN && d.min <= d.def && d.def <= d.max);
        double v;
        CHECK_OK(sph_get_param(sim, d.name, &v));
        CHECK(sph_set_param(sim, d.name, v) == SPH_ERR_STATE);
    }
    sph_sim_destroy(&sim);
}

static void options_match_and_enforced(void)
{
    size_t n = sph_option_count();
    sph_sim *sim = NULL;
    CHECK_OK(sph_sim_create(3, &sim));
    for (size_t k = 0; k < n; k++) {
        sph_option_desc d;
        d.size = sizeof d;
        CHECK_OK(sph_option_describe(k, &d));
        CHECK(strcmp(d.name, sph_option_key(k)) == 0);
        CHECK(d.nchoices >= 1 && d.choices[d.nchoices] == NULL && d.description);
        char value[32];
        CHECK_OK(sph_get_option(sim, d.name, value, sizeof value));
        CHECK_MSG(strcmp(value, d.choices[0]) == 0, "%s starts at %s, not %s", d.name, value,
                  d.choices[0]);
        for (size_t c = 0; c < d.nchoices; c++)
            CHECK_OK(sph_set_option(sim, d.name, d.choices[c]));
        if (d.flags & SPH_KEY_AXES) {
            CHECK_OK(sph_set_option(sim, d.name, "xz"));
            CHECK_OK(sph_set_option(sim, d.name, d.choices[0]));
        }
        CHECK(sph_set_option(sim, d.name, "no_such_choice") == SPH_ERR_OPTION);
    }
    CHECK(sph_option_key(n) == NULL);
    sph_sim_destroy(&sim);

    sim = initialised_sim();
    for (size_t k = 0; k < n; k++) {
        sph_option_desc d;
        d.size = sizeof d;
        CHECK_OK(sph_option_describe(k, &d));
        char value[32];
        CHECK_OK(sph_get_option(sim, d.name, value, sizeof value));
        int rc = sph_set_option(sim, d.name, value);
        CHECK_MSG(rc == ((d.flags & SPH_KEY_FROZEN) ? SPH_ERR_STATE : SPH_OK),
                  "option %s after init: status %d", d.name, rc);
    }
    sph_sim_destroy(&sim);
}

static void bad_calls(void)
{
    sph_param_desc d;
    sph_option_desc o;
    d.size = sizeof d - 1;
    o.size = sizeof o + 8;
    CHECK(sph_param_describe(0, &d) == SPH_ERR_SIZE);
    CHECK(sph_option_describe(0, &o) == SPH_ERR_SIZE);
    CHECK(sph_eos_param_describe(sph_eos_find("vdw"), 0, &d) == SPH_ERR_SIZE);
    d.size = sizeof d;
    o.size = sizeof o;
    CHECK(sph_param_describe(sph_param_count(), &d) == SPH_ERR_RANGE);
    CHECK(sph_option_describe(sph_option_count(), &o) == SPH_ERR_RANGE);
    CHECK(sph_eos_param_describe(sph_eos_find("vdw"), 3, &d) == SPH_ERR_RANGE);
    CHECK(sph_param_describe(0, NULL) == SPH_ERR_NULL);
    CHECK(sph_option_describe(0, NULL) == SPH_ERR_NULL);
    CHECK(sph_eos_param_describe(NULL, 0, &d) == SPH_ERR_NULL);
    CHECK(sph_eos_param_count(NULL) == 0);
}

int main(void)
{
    params_match_the_handle();
    param_bounds_enforced();
    frozen_flag_enforced();
    options_match_and_enforced();
    bad_calls();
    return check_summary();
}
