/*
 * params.c - numeric parameters and choice options by key, validated against
 * one table (docs/architecture.md, convention 8, after zstd's setParameter/getBounds).
 * The keys are the TOML and Python keywords too (docs/cases.md §1).
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include "core/errors.h"
#include "core/params.h"
#include "core/sim.h"
#include "eos/eos_registry.h"

typedef struct param_row {
    const char *key;
    size_t offset;          /* into sim_params */
    double lo, hi;
    int lo_open, hi_open;   /* exclusive bounds */
    int integer;
    int frozen_after_init;  /* changing it would invalidate the set-up */
    double def;
    const char *description;
} param_row;

#define OFF(field) offsetof(sim_params, field)
#define INF HUGE_VAL

static const param_row param_table[] = {
    {"h", OFF(h), 0, INF, 1, 1, 0, 1, NAN, "smoothing length of the short-range pass (required)"},
    {"H", OFF(H), 0, INF, 0, 1, 0, 1, 0, "smoothing length of the cohesive pass; 0 = 2 h"},
    {"dt", OFF(dt), 0, INF, 0, 1, 0, 0, 0, "fixed time step; 0 = adaptive"},
    {"cfl", OFF(cfl), 0, 10, 1, 0, 0, 0, 0.25, "adaptive step: C h / max(c + |u|)"},
    {"c_visc", OFF(c_visc), 0, 10, 1, 0, 0, 0, 0.125, "adaptive step: C rho h^2 / eta"},
    {"c_cond", OFF(c_cond), 0, 10, 1, 0, 0, 0, 0.125, "adaptive step: C rho c_v h^2 / kappa"},
    {"c_force", OFF(c_force), 0, 10, 1, 0, 0, 0, 0.25, "adaptive step: C sqrt(h / |a|max)"},
    {"dt_min", OFF(dt_min), 0, INF, 0, 1, 0, 0, 1e-12, "adaptive steps below this stop the run (collapse)"},
    {"eta", OFF(eta), 0, INF, 0, 1, 0, 0, 0, "shear viscosity"},
    {"zeta", OFF(zeta), 0, INF, 0, 1, 0, 0, 0, "bulk viscosity"},
    {"kappa", OFF(kappa), 0, INF, 0, 1, 0, 0, 0, "thermal conductivity"},
    {"g_x", OFF(g[0]), -INF, INF, 1, 1, 0, 0, 0, "body force per unit mass, x"},
    {"g_y", OFF(g[1]), -INF, INF, 1, 1, 0, 0, 0, "body force per unit mass, y"},
    {"g_z", OFF(g[2]), -INF, INF, 1, 1, 0, 0, 0, "body force per unit mass, z"},
    {"box_min_x", OFF(box_min[0]), -INF, INF, 1, 1, 0, 1, NAN, "periodic box lower bound, x"},
    {"box_min_y", OFF(box_min[1]), -INF, INF, 1, 1, 0, 1, NAN, "periodic box lower bound, y"},
    {"box_min_z", OFF(box_min[2]), -INF, INF, 1, 1, 0, 1, NAN, "periodic box lower bound, z"},
    {"box_max_x", OFF(box_max[0]), -INF, INF, 1, 1, 0, 1, NAN, "periodic box upper bound, x"},
    {"box_max_y", OFF(box_max[1]), -INF, INF, 1, 1, 0, 1, NAN, "periodic box upper bound, y"},
    {"box_max_z", OFF(box_max[2]), -INF, INF, 1, 1, 0, 1, NAN, "periodic box upper bound, z"},
    {"thermostat_T", OFF(thermostat_T), 0, INF, 1, 1, 0, 0, NAN, "thermostat target temperature"},
    {"thermostat_every", OFF(thermostat_every), 1, 1e15, 0, 0, 1, 0, 1, "thermostat period in steps"},
    {"thermostat_until", OFF(thermostat_until), 0, INF, 0, 0, 0, 0, INF, "thermostat acts while time < this"},
    {"thermostat_tau", OFF(thermostat_tau), 0, INF, 0, 1, 0, 0, 0, "scaling relaxation time; 0 = rescale at once"},
    {"artificial_stress", OFF(artificial_stress), 0, 10, 0, 0, 0, 0, 0, "Monaghan artificial stress epsilon; 0 = off"},
    {"artificial_stress_n", OFF(artificial_stress_n), 1, 16, 0, 0, 0, 0, 4, "artificial stress exponent n"},
    {"artificial_stress_dx", OFF(artificial_stress_dx), 0, INF, 0, 1, 0, 1, 0, "artificial stress spacing; 0 = (m/rho)^(1/d) at init"},
    {"av_alpha", OFF(av_alpha), 0, 100, 0, 0, 0, 0, 0, "Monaghan artificial viscosity alpha (linear); 0 = off"},
    {"av_beta", OFF(av_beta), 0, 100, 0, 0, 0, 0, 0, "Monaghan artificial viscosity beta (quadratic); 0 = off"},
    {"xsph", OFF(xsph), 0, 1, 0, 0, 0, 0, 0, "XSPH epsilon: particles drift with v + eps sum m_b/rhobar (v_b - v_a) W; 0 = off"},
    {"ac_alpha", OFF(ac_alpha), 0, 100, 0, 0, 0, 0, 0, "Price (2008) artificial conductivity alpha_u, for shocks; 0 = off"},
    {"heat_eps", OFF(heat_eps), 0, 1, 1, 0, 0, 0, 0.01, "single-step heat flux: r^2 + heat_eps h^2"},
    {"threads", OFF(threads), 0, SPH_MAX_THREADS, 0, 0, 1, 0, 0, "OpenMP threads of the pair passes; 0 = OMP_NUM_THREADS / all cores"},
    {"resort_every", OFF(resort_every), 1, 1e9, 0, 0, 1, 0, 16, "steps between re-sorts of particles by cell"},
    {"imbalance_threshold", OFF(imbalance_threshold), 1, 1e3, 0, 0, 0, 0, 1.1, "MPI: a re-sort repartitions the particles when the pair work's max over mean over the processes reaches this; 1 = at every re-sort (serial runs: no effect)"},
    {"skin", OFF(skin), 0, 1, 0, 0, 0, 0, SPH_DEFAULT_SKIN, "Verlet skin as a fraction of the interaction radius: pair candidates kept until a particle moves half of it; 0 = found from the cells at every evaluation"},
    {"wall_a", OFF(wall_a), 0, INF, 0, 1, 0, 0, 0, "wall-fluid van der Waals attraction a_w through the kernel at H (wall particles, cohesive EOS); 0 = none"},
    {"shifting", OFF(shifting), 0, 100, 0, 0, 0, 0, 0, "particle shifting coefficient A: particles drift with -A h U_max sum V_b (1 + R (W/W(dx))^n) grad W (Lind 2012, Sun 2017); 0 = off"},
    {"shifting_r", OFF(shifting_r), 0, 1, 0, 0, 0, 0, 0.2, "particle shifting anti-clumping factor R"},
    {"shifting_n", OFF(shifting_n), 1, 16, 0, 0, 1, 0, 4, "particle shifting anti-clumping exponent n"},
    {"shifting_surface", OFF(shifting_surface), 0, 1, 0, 0, 0, 0, 0.9, "particle shifting: a free surface where div r < this x dim (no shift along its normal); 0 = no surface treatment"},
    {"h_eta", OFF(h_eta), 0, 10, 1, 0, 0, 1, 1.2, "option smoothing = per_particle: h_a = h_eta (m_a/rho_a)^(1/d), solved with the summation density"},
    {"sdpd_kB", OFF(sdpd_kB), 0, INF, 0, 1, 0, 0, 0, "SDPD thermal fluctuations (Espanol & Revenga 2003): the Boltzmann constant k_B of the pair noise matched to the Morris viscosity; 0 = off"},
    {"sdpd_seed", OFF(sdpd_seed), 0, 9007199254740992.0, 0, 0, 1, 0, 0, "SDPD thermal fluctuations: the seed of the counter-based noise"},
};
#define NPARAM (sizeof param_table / sizeof param_table[0])

static double *param_slot(sph_sim *sim, const param_row *r)
{
    return (double *)((char *)&sim->par + r->offset);
}

void params_set_defaults(sph_sim *sim)
{
    for (size_t k = 0; k < NPARAM; k++)
        *param_slot(sim, &param_table[k]) = param_table[k].def;
    memset(&sim->opt, 0, sizeof sim->opt);
}

static const param_row *param_find(const char *key)
{
    for (size_t k = 0; k < NPARAM; k++)
        if (strcmp(param_table[k].key, key) == 0)
            return &param_table[k];
    return NULL;
}

static void fmt_bound(char *buf, size_t len, double v)
{
    if (isinf(v))
        snprintf(buf, len, "%sinf", v < 0 ? "-" : "");
    else
        snprintf(buf, len, "%g", v);
}

static int in_range(double v, double lo, double hi, int lo_open, int hi_open)
{
    if (isnan(v))
        return 0;
    if (lo_open ? !(v > lo) : !(v >= lo))
        return 0;
    if (hi_open ? !(v < hi) : !(v <= hi))
        return 0;
    return 1;
}

static int range_error(sph_sim *sim, const char *key, double v, double lo,
                       double hi, int lo_open, int hi_open, int integer)
{
    char a[32], b[32];
    fmt_bound(a, sizeof a, lo);
    fmt_bound(b, sizeof b, hi);
    return sim_fail(sim, SPH_ERR_RANGE, "parameter '%s' must be %sin %c%s, %s%c, got %g", key,
                    integer ? "an integer " : "", lo_open ? '(' : '[', a, b,
                    hi_open ? ')' : ']', v);
}

/* All keys, for "valid keys are ..." messages. */
static void key_list(const sph_sim *sim, char *buf, size_t len)
{
    buf[0] = '\0';
    for (size_t k = 0;; k++) {
        const char *key = sph_param_key(sim, k);
        if (!key)
            break;
        if (k)
            strncat(buf, ", ", len - strlen(buf) - 1);
        strncat(buf, key, len - strlen(buf) - 1);
    }
}

SPH_API int sph_set_param(sph_sim *sim, const char *key, double value)
{
    int rc = sim_check_usable(sim);
    if (rc)
        return rc;
    if (!key)
        return sim_fail(sim, SPH_ERR_NULL, "sph_set_param: key is NULL");
    const param_row *r = param_find(key);
    if (r) {
        if (!in_range(value, r->lo, r->hi, r->lo_open, r->hi_open) ||
            (r->integer && value != floor(value)))
            return range_error(sim, key, value, r->lo, r->hi, r->lo_open, r->hi_open,
                               r->integer);
        if (sim->initialised && r->frozen_after_init)
            return sim_fail(sim, SPH_ERR_STATE,
                            "parameter '%s' is fixed once sph_init has run", key);
        double *slot = param_slot(sim, r);
        /* the Verlet lists depend on the skin and on the thread split */
        if (*slot != value && (r->offset == OFF(skin) || r->offset == OFF(threads)))
            sim->verlet.valid = 0;
        *slot = value;
        sim_clear_error(sim);
        return SPH_OK;
    }
    int ei = eos_param_index(sim->eos, key);
    if (ei >= 0) {
        double lo = sim->eos->param_min[ei], hi = sim->eos->param_max[ei];
        if (!in_range(value, lo, hi, 0, 0))
            return range_error(sim, key, value, lo, hi, 0, 0, 0);
        if (sim->initialised)
            return sim_fail(sim, SPH_ERR_STATE,
                            "EOS parameter '%s' is fixed once sph_init has run", key);
        sim->eos_params[ei] = value;
        sim_clear_error(sim);
        return SPH_OK;
    }
    char keys[1024];
    key_list(sim, keys, sizeof keys);
    return sim_fail(sim, SPH_ERR_UNKNOWN_KEY, "unknown parameter '%s'; valid keys: %s", key,
                    keys);
}

SPH_API int sph_get_param(const sph_sim *sim, const char *key, double *value)
{
    int rc = sim_check_usable(sim);
    if (rc)
        return rc;
    sph_sim *s = (sph_sim *)sim; /* only the message changes */
    if (!key || !value)
        return sim_fail(s, SPH_ERR_NULL, "sph_get_param: key and value must not be NULL");
    const param_row *r = param_find(key);
    if (r) {
        *value = *param_slot(s, r);
        return SPH_OK;
    }
    int ei = eos_param_index(sim->eos, key);
    if (ei >= 0) {
        *value = sim->eos_params[ei];
        return SPH_OK;
    }
    char keys[1024];
    key_list(sim, keys, sizeof keys);
    return sim_fail(s, SPH_ERR_UNKNOWN_KEY, "unknown parameter '%s'; valid keys: %s", key,
                    keys);
}

SPH_API const char *sph_param_key(const sph_sim *sim, size_t index)
{
    if (index < NPARAM)
        return param_table[index].key;
    index -= NPARAM;
    if (sim && sim->eos && index < (size_t)sim->eos->nparams)
        return sim->eos->param_names[index];
    return NULL;
}

SPH_API int sph_param_info(const sph_sim *sim, const char *key, double *lo,
                           double *hi, double *def, const char **description)
{
    if (!key)
        return SPH_ERR_NULL;
    const param_row *r = param_find(key);
    if (r) {
        if (lo) *lo = r->lo;
        if (hi) *hi = r->hi;
        if (def) *def = r->def;
        if (description) *description = r->description;
        return SPH_OK;
    }
    int ei = sim ? eos_param_index(sim->eos, key) : -1;
    if (ei < 0)
        return SPH_ERR_UNKNOWN_KEY;
    if (lo) *lo = sim->eos->param_min[ei];
    if (hi) *hi = sim->eos->param_max[ei];
    if (def) *def = sim->eos->param_defaults[ei];
    if (description) *description = "equation-of-state parameter";
    return SPH_OK;
}

/* ---- options ------------------------------------------------------------ */

typedef struct option_row {
    const char *key;
    size_t offset;                /* into sim_options (int), or SIZE_MAX */
    const char *const *choices;   /* NULL-terminated, the default first */
    int axes;                     /* also takes distinct axis letters (periodic) */
    int frozen_after_init;
    const char *description;
} option_row;

static const char *const density_choices[] = {"continuity", "summation", "normalized", NULL};
static const char *const heat_choices[] = {"single_step", "two_step", "none", NULL};
static const char *const integrator_choices[] = {"leapfrog", "midpoint", NULL};
static const char *const thermostat_choices[] = {"none", "scaling", "absolute", NULL};
static const char *const tdens_choices[] = {"short", "long", NULL};
static const char *const periodic_choices[] = {"none", NULL};
static const char *const stress_choices[] = {"off", "on", NULL};
static const char *const energy_form_choices[] = {"symmetric", "asymmetric", NULL};
static const char *const wall_slip_choices[] = {"no_slip", "free_slip", NULL};
static const char *const smoothing_choices[] = {"global", "per_particle", NULL};
static const char *const viscosity_choices[] = {"stress", "morris", NULL};
static const char *const deterministic_choices[] = {"off", "on", NULL};
static const char *const halo_overlap_choices[] = {"off", "on", NULL};

#define OOFF(field) offsetof(sim_options, field)
static const option_row option_table[] = {
    {"density", OOFF(density), density_choices, 0, 0,
     "density: continuity equation, summation, or summation normalised by sum m/rho W"},
    {"heat_flux", OOFF(heat_flux), heat_choices, 0, 0,
     "heat conduction: single-step (Cleary & Monaghan) or two-step (flux vector) form, or none"},
    {"integrator", OOFF(integrator), integrator_choices, 0, 0,
     "time integrator: kick-drift-kick leapfrog or the midpoint scheme (two evaluations)"},
    {"thermostat", OOFF(thermostat), thermostat_choices, 0, 0,
     "thermostat: none, scaling towards thermostat_T (tau), or absolute (T set to it)"},
    {"temperature_density", OOFF(temperature_density), tdens_choices, 0, 1,
     "density the temperature is read with: short (rho) or long (rhoH, cohesive EOS only)"},
    {"periodic", (size_t)-1, periodic_choices, 1, 1,
     "periodic axes: none, or distinct axis letters below dim (x, xy, xz, xyz, ...)"},
    {"stress", OOFF(stress), stress_choices, 0, 0,
     "stress field: off, or on (the virial stress of the pair forces, fields stress and "
     "virial_pressure, from the next rate evaluation on)"},
    {"wall_slip", OOFF(wall_slip), wall_slip_choices, 0, 0,
     "wall particles in the viscous stress: no_slip (the ghost velocity 2 u_wall - u_fluid, "
     "Adami et al. 2012) or free_slip (no viscous stress from the wall)"},
    {"smoothing", OOFF(smoothing), smoothing_choices, 0, 1,
     "smoothing length: global (the parameter h for every particle) or per_particle "
     "(h_a = h_eta (m_a/rho_a)^(1/d) with the grad-h terms; needs density = summation)"},
    {"viscosity", OOFF(viscosity), viscosity_choices, 0, 0,
     "shear viscosity eta: stress (the Newtonian stress from the SPH velocity gradient) or "
     "morris (Morris et al. 1997's pairwise Laplacian, which damps particle-scale noise; "
     "zeta = 0, smoothing = global)"},
    {"energy_form", OOFF(energy_form), energy_form_choices, 0, 0,
     "work of the stress in the energy equation: symmetric (each particle of a pair takes "
     "half of the pair's work, the paper's form) or asymmetric (each takes the work of its own "
     "stress: the first law per particle; smoothing = global, viscosity = stress)"},
    {"deterministic", OOFF(deterministic), deterministic_choices, 0, 1,
     "summation order: off (each thread sums its pairs in cell order, reduced in thread "
     "order) or on (every particle sums its own pair terms in its partners' id order, and "
     "global sums are exact: bit-identical results for any thread count, MPI process count "
     "and particle order, at about twice the pair cost; smoothing = global)"},
    {"halo_overlap", OOFF(halo_overlap), halo_overlap_choices, 0, 1,
     "halo exchanges with MPI: off (each copy into the halos completes before the pass that "
     "reads it) or on (the copies before the gradient and force passes are non-blocking, "
     "overlapped with the pairs among this process's own particles; the sums then run in "
     "another order, within rounding; bit-identical to off with deterministic = on; "
     "smoothing = global, per_particle keeps its own exchanges)"},
};
#define NOPTION (sizeof option_table / sizeof option_table[0])

SPH_API const char *sph_option_key(size_t index)
{
    return index < NOPTION ? option_table[index].key : NULL;
}

static const option_row *option_find(const char *key)
{
    for (size_t k = 0; k < NOPTION; k++)
        if (strcmp(option_table[k].key, key) == 0)
            return &option_table[k];
    return NULL;
}

static void choices_list(const char *const *c, char *buf, size_t len)
{
    buf[0] = '\0';
    for (size_t k = 0; c[k]; k++) {
        if (k)
            strncat(buf, ", ", len - strlen(buf) - 1);
        strncat(buf, c[k], len - strlen(buf) - 1);
    }
}

/* "none" or a set of distinct axis letters below dim, e.g. "xz". */
static int parse_periodic(sph_sim *sim, const char *value, unsigned *mask)
{
    *mask = 0;
    if (strcmp(value, "none") == 0 || value[0] == '\0')
        return SPH_OK;
    const char *axes = "xyz";
    for (const char *c = value; *c; c++) {
        const char *pos = strchr(axes, *c);
        int d = pos ? (int)(pos - axes) : -1;
        if (d < 0 || d >= sim->dim || (*mask & (1u << d)))
            return sim_fail(sim, SPH_ERR_OPTION,
                            "option 'periodic' must be 'none' or distinct axis letters of "
                            "'%.*s' (dim = %d), got '%s'",
                            sim->dim, axes, sim->dim, value);
        *mask |= 1u << d;
    }
    return SPH_OK;
}

SPH_API int sph_set_option(sph_sim *sim, const char *key, const char *value)
{
    int rc = sim_check_usable(sim);
    if (rc)
        return rc;
    if (!key || !value)
        return sim_fail(sim, SPH_ERR_NULL, "sph_set_option: key and value must not be NULL");
    const option_row *r = option_find(key);
    if (!r) {
        char keys[256] = "";
        for (size_t k = 0; k < NOPTION; k++) {
            if (k)
                strcat(keys, ", ");
            strcat(keys, option_table[k].key);
        }
        return sim_fail(sim, SPH_ERR_UNKNOWN_KEY, "unknown option '%s'; valid options: %s", key,
                        keys);
    }
    if (sim->initialised && r->frozen_after_init)
        return sim_fail(sim, SPH_ERR_STATE, "option '%s' is fixed once sph_init has run", key);
    if (r->axes) {
        unsigned mask;
        rc = parse_periodic(sim, value, &mask);
        if (rc)
            return rc;
        sim->opt.periodic = mask;
        sim_clear_error(sim);
        return SPH_OK;
    }
    for (int k = 0; r->choices[k]; k++)
        if (strcmp(r->choices[k], value) == 0) {
            *(int *)((char *)&sim->opt + r->offset) = k;
            sim_clear_error(sim);
            return SPH_OK;
        }
    char list[256];
    choices_list(r->choices, list, sizeof list);
    return sim_fail(sim, SPH_ERR_OPTION, "option '%s' must be one of %s, got '%s'", key, list,
                    value);
}

SPH_API int sph_get_option(const sph_sim *sim, const char *key, char *buf, size_t len)
{
    int rc = sim_check_usable(sim);
    if (rc)
        return rc;
    sph_sim *s = (sph_sim *)sim;
    if (!key || !buf)
        return sim_fail(s, SPH_ERR_NULL, "sph_get_option: key and buf must not be NULL");
    const option_row *r = option_find(key);
    if (!r)
        return sim_fail(s, SPH_ERR_UNKNOWN_KEY, "unknown option '%s'", key);
    char val[8] = "";
    const char *text = val;
    if (r->axes) {
        size_t k = 0;
        for (int d = 0; d < 3; d++)
            if (sim->opt.periodic & (1u << d))
                val[k++] = "xyz"[d];
        val[k] = '\0';
        if (k == 0)
            text = "none";
    } else {
        text = r->choices[*(const int *)((const char *)&sim->opt + r->offset)];
    }
    if (strlen(text) + 1 > len)
        return sim_fail(s, SPH_ERR_SIZE, "sph_get_option: buffer of %zu too small for '%s'",
                        len, text);
    strcpy(buf, text);
    return SPH_OK;
}

/* ---- descriptions without a simulation (zstd's ZSTD_cParam_getBounds) ---- */

/* A description struct starts with its size, set by the caller (as
 * sph_diag): a struct of another version is refused, never half written. */
static int desc_check(const size_t *size, size_t expected)
{
    if (!size)
        return SPH_ERR_NULL;
    return *size == expected ? SPH_OK : SPH_ERR_SIZE;
}

SPH_API size_t sph_param_count(void) { return NPARAM; }

SPH_API int sph_param_describe(size_t index, sph_param_desc *out)
{
    int rc = desc_check(out ? &out->size : NULL, sizeof *out);
    if (rc)
        return rc;
    if (index >= NPARAM)
        return SPH_ERR_RANGE;
    const param_row *r = &param_table[index];
    out->name = r->key;
    out->min = r->lo;
    out->max = r->hi;
    out->def = r->def;
    out->flags = (r->lo_open ? SPH_KEY_MIN_OPEN : 0u) | (r->hi_open ? SPH_KEY_MAX_OPEN : 0u) |
                 (r->integer ? SPH_KEY_INTEGER : 0u) |
                 (r->frozen_after_init ? SPH_KEY_FROZEN : 0u);
    out->description = r->description;
    return SPH_OK;
}

SPH_API size_t sph_eos_param_count(const sph_eos_type *eos)
{
    return eos && eos->nparams > 0 ? (size_t)eos->nparams : 0;
}

SPH_API int sph_eos_param_describe(const sph_eos_type *eos, size_t index, sph_param_desc *out)
{
    int rc = desc_check(out ? &out->size : NULL, sizeof *out);
    if (rc)
        return rc;
    if (!eos)
        return SPH_ERR_NULL;
    if (index >= sph_eos_param_count(eos))
        return SPH_ERR_RANGE;
    out->name = eos->param_names[index];
    out->min = eos->param_min[index];
    out->max = eos->param_max[index];
    out->def = eos->param_defaults[index];
    out->flags = SPH_KEY_FROZEN;  /* closed range, fixed once initialised */
    out->description = "equation-of-state parameter";
    return SPH_OK;
}

SPH_API size_t sph_option_count(void) { return NOPTION; }

SPH_API int sph_option_describe(size_t index, sph_option_desc *out)
{
    int rc = desc_check(out ? &out->size : NULL, sizeof *out);
    if (rc)
        return rc;
    if (index >= NOPTION)
        return SPH_ERR_RANGE;
    const option_row *r = &option_table[index];
    size_t n = 0;
    while (r->choices[n])
        n++;
    out->name = r->key;
    out->choices = r->choices;
    out->nchoices = n;
    out->flags = (r->axes ? SPH_KEY_AXES : 0u) | (r->frozen_after_init ? SPH_KEY_FROZEN : 0u);
    out->description = r->description;
    return SPH_OK;
}

/* ---- whole-set validation before init ----------------------------------- */

double sim_interaction_radius(const sph_sim *sim)
{
    const sim_params *p = &sim->par;
    /* per-particle h: the grid's h, which no particle's h exceeds */
    const double h = sim->opt.smoothing == SMOOTHING_PER_PARTICLE && sim->hvar.h_grid > 0
                         ? sim->hvar.h_grid
                         : p->h;
    return sim->kernel->support * fmax(h, sim->eos->cohesive ? p->H : h);
}

double sim_list_radius(const sph_sim *sim)
{
    return sim_interaction_radius(sim) * (1.0 + sim->par.skin);
}

/* The SDPD noise is the fluctuation partner of the Morris pair friction
 * (docs/method.md §9.6): it needs that friction, and the pair terms of one
 * h without wall particles (whose pairs it does not treat).  Checked at
 * sph_init and before every step (sdpd_kB may be set after init). */
int params_check_sdpd(sph_sim *sim)
{
    const sim_params *p = &sim->par;
    if (p->sdpd_kB > 0 && (sim->opt.viscosity != VISCOSITY_MORRIS || !(p->eta > 0)))
        return sim_fail(sim, SPH_ERR_OPTION,
                        "parameter 'sdpd_kB' = %g needs option 'viscosity' = 'morris' and "
                        "parameter 'eta' > 0 (the noise is matched to the Morris friction), "
                        "got '%s' and eta = %g; set sdpd_kB = 0 otherwise",
                        p->sdpd_kB, sim->opt.viscosity == VISCOSITY_STRESS ? "stress" : "morris",
                        p->eta);
    if (p->sdpd_kB > 0 && p->kappa > 0 && sim->opt.heat_flux == HEAT_TWO_STEP)
        return sim_fail(sim, SPH_ERR_OPTION,
                        "parameter 'sdpd_kB' = %g has a random heat flux for option "
                        "'heat_flux' = 'single_step' only (kappa = %g); use it, or kappa = 0",
                        p->sdpd_kB, p->kappa);
    if (p->sdpd_kB > 0 && sim->walls)
        return sim_fail(sim, SPH_ERR_OPTION,
                        "parameter 'sdpd_kB' = %g does not take wall particles "
                        "(sph_add_wall_particles); set it to 0 with walls", p->sdpd_kB);
    return SPH_OK;
}

int params_finalise(sph_sim *sim)
{
    sim_params *p = &sim->par;
    if (isnan(p->h))
        return sim_fail(sim, SPH_ERR_RANGE, "parameter 'h' must be set (> 0) before sph_init");
    if (p->H == 0.0)
        p->H = 2.0 * p->h;
    /* the cohesive pass is the long-range one (docs/method.md §3): an H
     * below h is a typo (h and H swapped), not a model; without cohesion H
     * is not used */
    if (sim->eos->cohesive && p->H < p->h)
        return sim_fail(sim, SPH_ERR_RANGE,
                        "parameter 'H' must be in [h, inf) = [%g, inf) (or 0 for 2 h) when "
                        "the EOS has a cohesive part, got %g",
                        p->h, p->H);
    if (sim->opt.thermostat != THERMOSTAT_NONE && isnan(p->thermostat_T))
        return sim_fail(sim, SPH_ERR_RANGE,
                        "parameter 'thermostat_T' must be set (> 0) when option 'thermostat' "
                        "is not 'none'");
    /* the wall attraction acts through the kernel at H between wall and
     * fluid particles (physics/terms/wall_attraction.h) */
    if (p->wall_a > 0 && !sim->eos->cohesive)
        return sim_fail(sim, SPH_ERR_RANGE,
                        "parameter 'wall_a' must be 0 with EOS '%s', which has no cohesive "
                        "part (the wall attraction uses the long-range kernel at H), got %g",
                        sim->eos->name, p->wall_a);
    if (p->wall_a > 0 && !sim->walls)
        return sim_fail(sim, SPH_ERR_RANGE,
                        "parameter 'wall_a' = %g needs wall particles "
                        "(sph_add_wall_particles); set it to 0 without walls", p->wall_a);
    /* the grad-h terms are derived for the density by summation, with which
     * h_a is solved (docs/method.md §14); the wall terms read one h */
    if (sim->opt.smoothing == SMOOTHING_PER_PARTICLE && sim->opt.density != DENSITY_SUMMATION)
        return sim_fail(sim, SPH_ERR_OPTION,
                        "option 'smoothing' = 'per_particle' needs option 'density' = "
                        "'summation' (h_a and rho_a are solved together), got '%s'",
                        sim->opt.density == DENSITY_CONTINUITY ? "continuity" : "normalized");
    if (sim->opt.viscosity == VISCOSITY_MORRIS && p->zeta != 0.0)
        return sim_fail(sim, SPH_ERR_OPTION,
                        "option 'viscosity' = 'morris' is a shear viscosity only: parameter "
                        "'zeta' = %g must be 0 (or use viscosity = 'stress')", p->zeta);
    if (sim->opt.viscosity == VISCOSITY_MORRIS && sim->opt.smoothing == SMOOTHING_PER_PARTICLE)
        return sim_fail(sim, SPH_ERR_OPTION,
                        "option 'viscosity' = 'morris' needs option 'smoothing' = 'global'");
    int rc = params_check_sdpd(sim);
    if (rc)
        return rc;
    /* shifting's scale is the one h (docs/method.md §9.4) */
    if (p->shifting > 0 && sim->opt.smoothing == SMOOTHING_PER_PARTICLE)
        return sim_fail(sim, SPH_ERR_OPTION,
                        "parameter 'shifting' = %g needs option 'smoothing' = 'global'; set "
                        "it to 0 with per-particle h", p->shifting);
    /* the asymmetric split reads one stress per particle and one kernel
     * gradient per pair: not the grad-h pair of h_a and h_b, nor Morris's
     * viscous force, which is no stress */
    if (sim->opt.energy_form == ENERGY_ASYMMETRIC &&
        (sim->opt.smoothing != SMOOTHING_GLOBAL || sim->opt.viscosity != VISCOSITY_STRESS))
        return sim_fail(sim, SPH_ERR_OPTION,
                        "option 'energy_form' = 'asymmetric' needs option 'smoothing' = "
                        "'global' and option 'viscosity' = 'stress', got '%s' and '%s'",
                        sim->opt.smoothing == SMOOTHING_GLOBAL ? "global" : "per_particle",
                        sim->opt.viscosity == VISCOSITY_STRESS ? "stress" : "morris");
    if (sim->opt.smoothing == SMOOTHING_PER_PARTICLE && sim->walls)
        return sim_fail(sim, SPH_ERR_OPTION,
                        "option 'smoothing' = 'per_particle' does not take wall particles "
                        "(the wall boundary extrapolates with one h); use 'global'");
    /* the ordered engine (physics/passes_ordered.c) drives the three pair
     * passes of one h; per-particle h has its own walk (physics/hvar*.c).
     * Wall particles need nothing of their own there: each wall term adds
     * a wall particle's sums from the wall's side of a pair too (the side
     * the ordered rows evaluate), and gives each side its own share */
    if (sim->opt.deterministic && sim->opt.smoothing == SMOOTHING_PER_PARTICLE)
        return sim_fail(sim, SPH_ERR_OPTION,
                        "option 'deterministic' = 'on' needs option 'smoothing' = 'global' "
                        "(the per-particle h walk sums in cell order), got 'per_particle'");
    double support = sim_interaction_radius(sim);
    for (int d = 0; d < sim->dim; d++) {
        if (!(sim->opt.periodic & (1u << d)))
            continue;
        const char ax = "xyz"[d];
        if (isnan(p->box_min[d]) || isnan(p->box_max[d]))
            return sim_fail(sim, SPH_ERR_RANGE,
                            "periodic along %c needs box_min_%c and box_max_%c", ax, ax, ax);
        double L = p->box_max[d] - p->box_min[d];
        if (!(L > support))
            return sim_fail(sim, SPH_ERR_DOMAIN,
                            "periodic box length along %c is %g; it must exceed the "
                            "interaction radius %g (kernel support x max(h, H))",
                            ax, L, support);
    }
    return SPH_OK;
}
