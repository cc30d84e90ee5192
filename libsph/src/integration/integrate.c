/*
 * integrate.c - time integration (docs/method.md §6): kick-drift-kick leapfrog
 * (one rate evaluation per step) and Melean's midpoint scheme (two), and
 * the step that strings an integrator, the checks, the EOS and the
 * thermostat together (the adaptive step: timestep.c; the thermostat:
 * thermostat.c).
 *
 * Invariant between steps: a, drho, de hold the rates the next step starts
 * from (leapfrog: evaluated at x^n with predicted v, e, rho; midpoint: at
 * the state itself), and T, p, p_coh describe the state.  Both are stored in
 * snapshots, so a restart continues bit for bit.
 */
#include <math.h>
#include <string.h>
#include "core/errors.h"
#include "core/params.h"
#include "domain/backend.h"
#include "domain/particles.h"
#include "domain/state_check.h"
#include "integration/integrate.h"
#include "physics/eos_update.h"
#include "physics/rates.h"

/* Rates at the current (predicted) state, with the blow-up checks first so
 * that an EOS never sees an impossible density. */
static int evaluate(sph_sim *sim)
{
    int rc = state_check(sim, 0);
    if (rc)
        return rc;
    rc = rates_compute(sim);
    if (rc)
        return rc;
    return state_check(sim, 1);
}

static int leapfrog_step(sph_sim *sim, double dt)
{
    particle_arrays *pa = &sim->pa;
    const state_backup *b = &sim->backup; /* the state at the step's start */
    const size_t n = sim->n_owned;
    const int dim = sim->dim, cont = sim->opt.density == DENSITY_CONTINUITY;
    const double half = 0.5 * dt;
    /* drift with the half-kicked velocity (plus the XSPH correction, zero
     * when off); rates at x^{n+1} see v, e, rho predicted to the full step
     * with the old rates */
    BACKEND_FOR(sim, n)
    for (size_t i = 0; i < n; i++) {
        for (int d = 0; d < dim; d++) {
            pa->x[d][i] = b->x[d][i] + dt * (b->v[d][i] + half * b->a[d][i] + b->xs[d][i]);
            pa->v[d][i] = b->v[d][i] + dt * b->a[d][i];
        }
        pa->e[i] = b->e[i] + dt * b->de[i];
        if (cont)
            pa->rho[i] = b->rho[i] + dt * b->drho[i];
    }
    /* these rates advance v by dt in all (half now, half in the next step's
     * first kick): they carry the SDPD noise of this step */
    sim->noise_dt = dt;
    int rc = evaluate(sim);
    sim->noise_dt = 0.0;
    if (rc)
        return rc;
    /* second kick: the average of old and new rates */
    BACKEND_FOR(sim, n)
    for (size_t i = 0; i < n; i++) {
        for (int d = 0; d < dim; d++)
            pa->v[d][i] = b->v[d][i] + half * (b->a[d][i] + pa->a[d][i]);
        pa->e[i] = b->e[i] + half * (b->de[i] + pa->de[i]);
        if (cont)
            pa->rho[i] = b->rho[i] + half * (b->drho[i] + pa->drho[i]);
    }
    return SPH_OK;
}

static void advance_from_start(sph_sim *sim, double dt)
{
    particle_arrays *pa = &sim->pa;
    const state_backup *b = &sim->backup;
    const size_t n = sim->n_owned;
    const int cont = sim->opt.density == DENSITY_CONTINUITY;
    /* x uses v (the rate of x) at the evaluation point, which the caller
     * left in pa->v: copy it before overwriting */
    const int dim = sim->dim;
    BACKEND_FOR(sim, n)
    for (size_t i = 0; i < n; i++) {
        for (int d = 0; d < dim; d++) {
            double vmid = pa->v[d][i] + pa->xs[d][i];
            pa->x[d][i] = b->x[d][i] + dt * vmid;
            pa->v[d][i] = b->v[d][i] + dt * pa->a[d][i];
        }
        pa->e[i] = b->e[i] + dt * pa->de[i];
        if (cont)
            pa->rho[i] = b->rho[i] + dt * pa->drho[i];
    }
}

/* Melean, Sigalotti & Hasmy 2004: half step with the rates at the start,
 * rates at the half step, full step from the start with those. */
static int midpoint_step(sph_sim *sim, double dt)
{
    particle_arrays *pa = &sim->pa;
    const state_backup *b = &sim->backup;
    const size_t n = sim->n_owned;
    const int cont = sim->opt.density == DENSITY_CONTINUITY;
    const double half = 0.5 * dt;
    const int dim = sim->dim;
    BACKEND_FOR(sim, n)
    for (size_t i = 0; i < n; i++) {
        for (int d = 0; d < dim; d++) {
            pa->x[d][i] = b->x[d][i] + half * (b->v[d][i] + b->xs[d][i]);
            pa->v[d][i] = b->v[d][i] + half * b->a[d][i];
        }
        pa->e[i] = b->e[i] + half * b->de[i];
        if (cont)
            pa->rho[i] = b->rho[i] + half * b->drho[i];
    }
    /* the half-step rates advance v by the full step: the SDPD noise is in
     * them (the end state's rates only predict the next half step) */
    sim->noise_dt = dt;
    int rc = evaluate(sim);
    sim->noise_dt = 0.0;
    if (rc)
        return rc;
    advance_from_start(sim, dt);
    /* rates at the new state: the next step starts from them */
    return evaluate(sim);
}

/* Every failure below reaches the backend's agree (the parts of an MPI
 * domain settle on one status), first for the set-up of the step (so that
 * either every part has its backup or none goes on), then for the step. */
int integrate_step(sph_sim *sim)
{
    double dt = sim->par.dt > 0 ? sim->par.dt : timestep_compute(sim);
    int rc = params_check_sdpd(sim);
    if (rc == SPH_OK && sim->par.dt <= 0 && !(dt >= sim->par.dt_min && isfinite(dt)))
        rc = timestep_collapse(sim, dt);
    if (rc == SPH_OK && sim->step % (long)sim->par.resort_every == 0)
        rc = rates_resort(sim);
    if (rc == SPH_OK)
        rc = backup_save(sim);
    if ((rc = sim->backend->agree(sim, rc)))
        return rc;
    rc = sim->opt.integrator == INTEGRATOR_MIDPOINT ? midpoint_step(sim, dt)
                                                     : leapfrog_step(sim, dt);
    /* check before the EOS sees the final state: a density at 1/b is a
     * blow-up (SPH_ERR_UNSTABLE), not an EOS failure */
    if (rc == SPH_OK)
        rc = state_check(sim, 0);
    if (rc == SPH_OK)
        rc = eos_update(sim);
    if (rc == SPH_OK)
        rc = state_check(sim, 1);
    if (rc == SPH_OK) {
        sim->time += dt;
        sim->dt = dt;
        sim->step++;
        rc = thermostat_apply(sim);
    }
    rc = sim->backend->agree(sim, rc);
    if (rc) {
        /* keep the last good state readable and steppable, and the message
         * of the failure (not that of re-deriving T and p from that state) */
        char msg[SPH_ERRMSG_LEN];
        memcpy(msg, sim->errmsg, sizeof msg);
        backup_restore(sim);
        eos_update(sim);
        memcpy(sim->errmsg, msg, sizeof msg);
        return rc;
    }
    return SPH_OK;
}
