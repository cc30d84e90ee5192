/*
 * sim.c - the simulation handle: create/destroy, kernel and EOS selection,
 * init, stepping and the simple queries.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "domain/backend.h"
#include "domain/sum_set.h"
#include "core/errors.h"
#include "core/params.h"
#include "core/prepare.h"
#include "core/sim.h"
#include "domain/particles.h"
#include "domain/state_check.h"
#include "integration/integrate.h"
#include "physics/hvar.h"
#include "physics/eos_update.h"
#include "physics/rates.h"
#include "physics/virial.h"
#include "eos/eos_registry.h"
#include "kernels/kernel_registry.h"

static void eos_reset_params(sph_sim *sim)
{
    for (int k = 0; k < SPH_EOS_MAX_PARAMS; k++)
        sim->eos_params[k] = k < sim->eos->nparams ? sim->eos->param_defaults[k] : 0.0;
}

SPH_API int sph_sim_create(int dim, sph_sim **out)
{
    if (!out)
        return SPH_ERR_NULL;
    *out = NULL;
    sph_sim *sim = calloc(1, sizeof *sim);
    if (!sim)
        return SPH_ERR_NOMEM;
    *out = sim;
    sim->backend = backend_cpu();
    sim->dim = (dim >= 1 && dim <= 3) ? dim : 1;
    sim->kernel = sph_kernel_find("hyperbolic");
    sim->eos = sph_eos_find("vdw");
    sim->max_density = HUGE_VAL;
    sim->min_pair_distance = HUGE_VAL;
    params_set_defaults(sim);
    if (dim < 1 || dim > 3) {
        sim->failed = 1;
        return sim_fail(sim, SPH_ERR_DIM, "dim must be 1, 2 or 3, got %d", dim);
    }
    if (!sim->kernel || !sim->eos) {
        sim->failed = 1;
        return sim_fail(sim, SPH_ERR_TABLE, "built-in hyperbolic kernel or vdw EOS missing");
    }
    eos_reset_params(sim);
    return SPH_OK;
}

SPH_API void sph_sim_destroy(sph_sim **simp)
{
    if (!simp || !*simp)
        return;
    sph_sim *sim = *simp;
    sim->backend->destroy(sim);
    particles_free(&sim->pa);
    virial_free(sim);
    backup_free(&sim->backup);
    grid_free(&sim->grid);
    thread_buffers_free(sim);
    for (int t = 0; t < SPH_MAX_THREADS; t++) {
        free(sim->pairs[t].ij);
        free(sim->pairs_far[t].ij);
        free(sim->pairs_rem[t].ij);
        free(sim->pairs_far_rem[t].ij);
        free(sim->verlet.cand[t].ij);
    }
    for (int d = 0; d < 3; d++)
        free(sim->verlet.x0[d]);
    free(sim->ordered.start);
    free(sim->ordered.nbr);
    free(sim->ordered.half.ij);
    kernel_sampled_free(&sim->wh);
    kernel_sampled_free(&sim->wH);
    kernel_sampled_free(&sim->hvar.w1);
    free(sim->hvar.cand.ij);
    free(sim->hvar.scratch.ij);
    free(sim->halo_src);
    for (int d = 0; d < 3; d++)
        free(sim->halo_shift[d]);
    free(sim);
    *simp = NULL;
}

SPH_API int sph_sim_dim(const sph_sim *sim) { return sim ? sim->dim : 0; }

static int refuse_after_init(sph_sim *sim, const char *what)
{
    if (sim->initialised)
        return sim_fail(sim, SPH_ERR_STATE, "%s: not allowed after sph_init", what);
    return SPH_OK;
}

SPH_API int sph_use_kernel(sph_sim *sim, const sph_kernel_type *kernel)
{
    int rc = sim_check_usable(sim);
    if (rc || (rc = refuse_after_init(sim, "sph_use_kernel")))
        return rc;
    char err[256];
    rc = kernel_table_check(kernel, err, sizeof err);
    if (rc)
        return sim_fail(sim, rc, "sph_use_kernel: %s", err);
    sim->kernel = kernel;
    sim_clear_error(sim);
    return SPH_OK;
}

SPH_API int sph_set_kernel(sph_sim *sim, const char *name)
{
    int rc = sim_check_usable(sim);
    if (rc || (rc = refuse_after_init(sim, "sph_set_kernel")))
        return rc;
    if (!name)
        return sim_fail(sim, SPH_ERR_NULL, "sph_set_kernel: name is NULL");
    const sph_kernel_type *k = sph_kernel_find(name);
    if (!k) {
        char names[512];
        kernel_names_list(names, sizeof names);
        return sim_fail(sim, SPH_ERR_UNKNOWN_KERNEL, "unknown kernel '%s'; valid kernels: %s",
                        name, names);
    }
    sim->kernel = k;
    sim_clear_error(sim);
    return SPH_OK;
}

SPH_API int sph_use_eos(sph_sim *sim, const sph_eos_type *eos)
{
    int rc = sim_check_usable(sim);
    if (rc || (rc = refuse_after_init(sim, "sph_use_eos")))
        return rc;
    char err[256];
    rc = eos_table_check(eos, err, sizeof err);
    if (rc)
        return sim_fail(sim, rc, "sph_use_eos: %s", err);
    sim->eos = eos;
    eos_reset_params(sim);
    sim_clear_error(sim);
    return SPH_OK;
}

SPH_API int sph_set_eos(sph_sim *sim, const char *name)
{
    int rc = sim_check_usable(sim);
    if (rc || (rc = refuse_after_init(sim, "sph_set_eos")))
        return rc;
    if (!name)
        return sim_fail(sim, SPH_ERR_NULL, "sph_set_eos: name is NULL");
    const sph_eos_type *e = sph_eos_find(name);
    if (!e) {
        char names[512];
        eos_names_list(names, sizeof names);
        return sim_fail(sim, SPH_ERR_UNKNOWN_EOS,
                        "unknown equation of state '%s'; valid EOS: %s", name, names);
    }
    sim->eos = e;
    eos_reset_params(sim);
    sim_clear_error(sim);
    return SPH_OK;
}

SPH_API const char *sph_kernel_name(const sph_sim *sim)
{
    return sim && sim->kernel ? sim->kernel->name : NULL;
}

SPH_API const char *sph_eos_name(const sph_sim *sim)
{
    return sim && sim->eos ? sim->eos->name : NULL;
}

/* c_v = de/dT by a central difference of the caloric EOS (exact for EOSes
 * linear in T such as vdw and the ideal gas) at the first particle (the
 * lowest id, in whichever part of the domain holds it). */
static int estimate_cv(sph_sim *sim)
{
    size_t first = 0;
    for (size_t i = 1; i < sim->n_owned; i++)
        if (sim->pa.id[i] < sim->pa.id[first])
            first = i;
    double id0 = sim->n_owned ? (double)sim->pa.id[first] : HUGE_VAL, cv = 0.0;
    sim->backend->reduce(sim, &id0, 1, REDUCE_MIN);
    if (sim->n_owned && (double)sim->pa.id[first] == id0) {
        double rho[2] = {sim->pa.rho[first], sim->pa.rho[first]};
        double T0 = sim->pa.T[first], dT = 1e-3 * T0;
        double T[2] = {T0 - dT, T0 + dT}, e[2];
        if (sim->eos->energy(sim->eos, sim->eos_params, 2, rho, T, e))
            return sim_fail(sim, SPH_ERR_CALLBACK, "EOS '%s': energy function failed at init",
                            sim->eos->name);
        cv = (e[1] - e[0]) / (2.0 * dT);
        if (!(cv > 0) || !isfinite(cv))
            cv = 1.0; /* only scales the conduction step limit */
    }
    sim->backend->reduce(sim, &cv, 1, REDUCE_SUM); /* one part's value plus zeros */
    sim->cv = cv;
    return SPH_OK;
}

/* Monaghan's artificial stress scales with W(r)/W(dx) for the initial mean
 * spacing dx unless the user fixed it. */
static int prepare_artificial_stress(sph_sim *sim)
{
    if (!(sim->par.artificial_stress > 0))
        return SPH_OK;
    double dx = sim->par.artificial_stress_dx;
    if (dx == 0.0) {
        sum_set s; /* volume, particles */
        sum_set_init(&s, sim, 2);
        for (size_t i = 0; i < sim->n_owned; i++) {
            sum_set_add(&s, 0, sim->pa.m[i] / sim->pa.rho[i]);
            sum_set_add(&s, 1, 1.0);
        }
        double sum[2];
        sum_set_reduce(sim, &s, sum);
        dx = pow(sum[0] / sum[1], 1.0 / sim->dim);
        sim->par.artificial_stress_dx = dx;
    }
    sim->as_wdx = kernel_sampled_w(&sim->wh, dx);
    if (!(sim->as_wdx > 0))
        return sim_fail(sim, SPH_ERR_RANGE,
                        "artificial_stress_dx = %g lies outside the kernel support %g", dx,
                        sim->wh.radius);
    return SPH_OK;
}

/* A start within SPH_DENSE_START_FRACTION of the EOS limit (1/b for vdw)
 * is legal but a trap: the first compression carries a particle past the
 * limit, as drop3d's lattice at dx = 0.81 whose summation density is 1%
 * below 1/b (docs/cases.md §2).  Not an error: sph_last_warning says it. */
static void warn_dense_start(sph_sim *sim)
{
    sim->warnmsg[0] = '\0';
    if (!isfinite(sim->max_density))
        return;
    size_t densest = 0;
    for (size_t i = 1; i < sim->n_owned; i++)
        if (sim->pa.rho[i] > sim->pa.rho[densest])
            densest = i;
    double rho = sim->n_owned ? sim->pa.rho[densest] : 0.0, rho_all = rho;
    sim->backend->reduce(sim, &rho_all, 1, REDUCE_MAX);
    const double limit = (1.0 - SPH_DENSE_START_FRACTION) * sim->max_density;
    if (!(rho_all >= limit))
        return;
    if (rho == rho_all)
        snprintf(sim->warnmsg, sizeof sim->warnmsg,
                 "initial density %g of particle %lld is within %g%% of the EOS limit %g "
                 "(1/b; %.2f%% below it): the first compression can carry particles past it. "
                 "Start at a lower density (initial_density, or the density field before "
                 "sph_init) or space the particles further apart",
                 rho, (long long)sim->pa.id[densest], 100.0 * SPH_DENSE_START_FRACTION,
                 sim->max_density, 100.0 * (1.0 - rho / sim->max_density));
    else
        snprintf(sim->warnmsg, sizeof sim->warnmsg,
                 "an initial density in another part of the domain (%g) is within %g%% of "
                 "the EOS limit %g (1/b)",
                 rho_all, 100.0 * SPH_DENSE_START_FRACTION, sim->max_density);
}

SPH_API const char *sph_last_warning(const sph_sim *sim)
{
    return sim ? sim->warnmsg : "";
}

/* sph_init's work; every part of an MPI domain runs it and then agrees. */
static int init_state(sph_sim *sim)
{
    double n_all = (double)sim->n_owned;
    sim->backend->reduce(sim, &n_all, 1, REDUCE_SUM);
    if (n_all == 0)
        return sim_fail(sim, SPH_ERR_PARTICLES,
                        "no particles: call sph_add_particles before sph_init");
    /* every part of the domain runs the wall terms if any part has walls:
     * a part without them meets other parts' walls as halos */
    sim->walls = backend_any(sim, sim->walls);
    int rc = sim_prepare(sim);
    if (rc || (rc = sim->backend->balance(sim)))
        return rc;
    if (hvar_on(sim))
        hvar_start(sim); /* h_a = h, the first guess of the iteration */
    sim->time = 0.0;
    sim->step = 0;
    /* initial density: the user's, or summation (plain, also as the first
     * guess of the normalised form) */
    rc = rates_density(sim, !sim->rho_given);
    if (rc)
        return rc;
    if (!(sim->min_pair_distance > 0))
        return sim_fail(sim, SPH_ERR_PARTICLES, "particles %lld and %lld coincide",
                        (long long)sim->min_pair_id[0], (long long)sim->min_pair_id[1]);
    size_t dense = 0; /* the first particle at the EOS limit, n_owned: none */
    while (dense < sim->n_owned && !(sim->pa.rho[dense] >= sim->max_density))
        dense++;
    if (backend_any(sim, dense < sim->n_owned)) {
        if (dense < sim->n_owned)
            return sim_fail(sim, SPH_ERR_PARTICLES,
                            "initial density %g of particle %lld is at or above the EOS "
                            "limit %g (1/b): space the particles further apart",
                            sim->pa.rho[dense], (long long)sim->pa.id[dense],
                            sim->max_density);
        rc = sim_fail(sim, SPH_ERR_PARTICLES,
                      "an initial density in another part of the domain is at or above "
                      "the EOS limit %g (1/b)", sim->max_density);
        sim->err_elsewhere = 1;
        return rc;
    }
    warn_dense_start(sim);
    if ((rc = prepare_artificial_stress(sim)) || (rc = estimate_cv(sim)) ||
        (rc = eos_energy_from_temperature(sim)))
        return rc;
    if ((rc = rates_compute(sim)) || (rc = state_check(sim, 1)))
        return rc;
    sim->initialised = 1;
    sim->dt = sim->par.dt > 0 ? sim->par.dt : timestep_compute(sim);
    return SPH_OK;
}

SPH_API int sph_init(sph_sim *sim)
{
    int rc = sim_check_usable(sim);
    if (rc || (rc = refuse_after_init(sim, "sph_init")))
        return rc;
    if ((rc = sim->backend->agree(sim, init_state(sim)))) {
        sim->initialised = 0;
        return rc;
    }
    sim_clear_error(sim);
    return SPH_OK;
}

static int require_init(sph_sim *sim, const char *what)
{
    int rc = sim_check_usable(sim);
    if (rc)
        return rc;
    if (!sim->initialised)
        return sim_fail(sim, SPH_ERR_STATE, "%s: call sph_init first", what);
    return SPH_OK;
}

SPH_API int sph_step(sph_sim *sim, long nsteps)
{
    int rc = require_init(sim, "sph_step");
    if (rc == SPH_OK && nsteps < 0)
        rc = sim_fail(sim, SPH_ERR_RANGE, "sph_step: nsteps must be >= 0, got %ld", nsteps);
    if (!sim || (rc = sim->backend->agree(sim, rc))) /* the same answer on every part */
        return rc;
    for (long k = 0; k < nsteps; k++)
        if ((rc = integrate_step(sim)))
            return rc;
    sim_clear_error(sim);
    return SPH_OK;
}

SPH_API int sph_run_until(sph_sim *sim, double t_end, long max_steps)
{
    int rc = require_init(sim, "sph_run_until");
    if (rc == SPH_OK && !isfinite(t_end))
        rc = sim_fail(sim, SPH_ERR_RANGE, "sph_run_until: t_end must be finite, got %g", t_end);
    if (!sim || (rc = sim->backend->agree(sim, rc)))
        return rc;
    for (long k = 0; sim->time < t_end && (max_steps <= 0 || k < max_steps); k++)
        if ((rc = integrate_step(sim)))
            return rc;
    sim_clear_error(sim);
    return SPH_OK;
}

SPH_API double sph_time(const sph_sim *sim) { return sim ? sim->time : NAN; }
SPH_API long sph_step_count(const sph_sim *sim) { return sim ? sim->step : -1; }
SPH_API double sph_dt(const sph_sim *sim) { return sim ? sim->dt : NAN; }
