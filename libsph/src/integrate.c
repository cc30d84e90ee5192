/*
 * integrate.c - time integration (METHOD.md 6-7): kick-drift-kick leapfrog
 * (one rate evaluation per step) and Melean's midpoint scheme (two), the
 * adaptive step, the thermostat and the blow-up check.
 *
 * Invariant between steps: a, drho, de hold the rates the next step starts
 * from (leapfrog: evaluated at x^n with predicted v, e, rho; midpoint: at
 * the state itself), and T, p, p_coh describe the state.  Both are stored in
 * snapshots, so a restart continues bit for bit.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "domain/backend.h"
#include "sim.h"

double timestep_compute(const sph_sim *sim)
{
    const particle_arrays *pa = &sim->pa;
    const sim_params *p = &sim->par;
    double h = p->h, cmax = 0.0, amax2 = 0.0, rho_min = HUGE_VAL;
    const size_t n = sim->n_owned;
    BACKEND_FOR_REDUCE(sim, n, reduction(max : cmax, amax2) reduction(min : rho_min))
    for (size_t i = 0; i < n; i++) {
        double u2 = 0.0, a2 = 0.0;
        for (int d = 0; d < sim->dim; d++) {
            u2 += pa->v[d][i] * pa->v[d][i];
            a2 += pa->a[d][i] * pa->a[d][i];
        }
        double c = pa->cs[i] + sqrt(u2);
        if (c > cmax) cmax = c;
        if (a2 > amax2) amax2 = a2;
        if (pa->rho[i] < rho_min) rho_min = pa->rho[i];
    }
    double maxima[2] = {cmax, amax2};
    sim->backend->reduce(sim, maxima, 2, REDUCE_MAX);
    sim->backend->reduce(sim, &rho_min, 1, REDUCE_MIN);
    cmax = maxima[0];
    amax2 = maxima[1];
    double dt = HUGE_VAL;
    if (cmax > 0) dt = fmin(dt, p->cfl * h / cmax);
    if (p->eta > 0) dt = fmin(dt, p->c_visc * rho_min * h * h / p->eta);
    if (p->kappa > 0 && sim->opt.heat_flux != HEAT_NONE)
        dt = fmin(dt, p->c_cond * rho_min * sim->cv * h * h / p->kappa);
    if (amax2 > 0) dt = fmin(dt, p->c_force * sqrt(h / sqrt(amax2)));
    return dt;
}

static int unstable(sph_sim *sim, size_t i, const char *what, double value, const char *why)
{
    return sim_fail(sim, SPH_ERR_UNSTABLE,
                    "step %ld (time %g): particle %lld: %s = %g %s; the last good state "
                    "(step %ld) is kept",
                    sim->step + 1, sim->time, (long long)sim->pa.id[i], what, value, why,
                    sim->backup.step);
}

/* Whether owned particle i fails a check of state_check (the fast scan). */
static int particle_bad(const sph_sim *sim, size_t i, int check_T)
{
    const particle_arrays *pa = &sim->pa;
    int bad = 0;
    for (int d = 0; d < sim->dim; d++)
        bad |= !isfinite(pa->x[d][i]) | !isfinite(pa->v[d][i]);
    bad |= !isfinite(pa->e[i]) | !(pa->rho[i] > 0) | !isfinite(pa->rho[i]) |
           (pa->rho[i] >= sim->max_density);
    if (check_T)
        bad |= !(pa->T[i] > 0) | !isfinite(pa->T[i]);
    return bad;
}

/* The report for the first failing particle in index order (so the message
 * does not depend on the thread count). */
static int state_report(sph_sim *sim, int check_T)
{
    const particle_arrays *pa = &sim->pa;
    for (size_t i = 0; i < sim->n_owned; i++) {
        for (int d = 0; d < sim->dim; d++) {
            if (!isfinite(pa->x[d][i]))
                return unstable(sim, i, "position", pa->x[d][i], "is not finite");
            if (!isfinite(pa->v[d][i]))
                return unstable(sim, i, "velocity", pa->v[d][i], "is not finite");
        }
        if (!isfinite(pa->e[i]))
            return unstable(sim, i, "internal_energy", pa->e[i], "is not finite");
        if (!(pa->rho[i] > 0) || !isfinite(pa->rho[i]))
            return unstable(sim, i, "density", pa->rho[i], "is not positive and finite");
        if (pa->rho[i] >= sim->max_density) {
            char why[96];
            snprintf(why, sizeof why, "reached the EOS limit %g (1/b for vdw)", sim->max_density);
            return unstable(sim, i, "density", pa->rho[i], why);
        }
        if (check_T && (!(pa->T[i] > 0) || !isfinite(pa->T[i])))
            return unstable(sim, i, "temperature", pa->T[i], "is not positive and finite");
    }
    return SPH_OK;
}

int state_check(sph_sim *sim, int check_T)
{
    const size_t n = sim->n_owned;
    int bad = 0;
    BACKEND_FOR_REDUCE(sim, n, reduction(| : bad))
    for (size_t i = 0; i < n; i++)
        bad |= particle_bad(sim, i, check_T);
    /* the report names this part's first failing particle (with MPI: none
     * where only another part failed, which then stops with its own) */
    if (!backend_any(sim, bad))
        return SPH_OK;
    int rc = bad ? state_report(sim, check_T) : SPH_OK;
    return rc ? rc : sim_fail(sim, SPH_ERR_UNSTABLE, "step %ld (time %g): another part of the "
                              "domain became unstable; the last good state (step %ld) is kept",
                              sim->step + 1, sim->time, sim->backup.step);
}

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
    int rc = evaluate(sim);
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
    int rc = evaluate(sim);
    if (rc)
        return rc;
    advance_from_start(sim, dt);
    /* rates at the new state: the next step starts from them */
    return evaluate(sim);
}

static int thermostat_apply(sph_sim *sim)
{
    const sim_params *p = &sim->par;
    if (sim->opt.thermostat == THERMOSTAT_NONE || !(sim->time < p->thermostat_until))
        return SPH_OK;
    long every = (long)p->thermostat_every;
    if (sim->step % every != 0)
        return SPH_OK;
    particle_arrays *pa = &sim->pa;
    const size_t n = sim->n_owned;
    if (sim->opt.thermostat == THERMOSTAT_ABSOLUTE) {
        for (size_t i = 0; i < n; i++)
            pa->T[i] = p->thermostat_T;
    } else {
        double sum[2] = {0.0, (double)n}; /* sum of T, particles */
        for (size_t i = 0; i < n; i++)
            sum[0] += pa->T[i];
        sim->backend->reduce(sim, sum, 2, REDUCE_SUM);
        double mean = sum[0] / sum[1];
        double lambda = p->thermostat_T / mean;
        if (p->thermostat_tau > 0)
            lambda = 1.0 + (lambda - 1.0) * fmin(1.0, (double)every * sim->dt / p->thermostat_tau);
        BACKEND_FOR(sim, n)
        for (size_t i = 0; i < n; i++)
            pa->T[i] *= lambda;
    }
    /* e follows T through the caloric EOS; p follows e */
    int rc = eos_energy_from_temperature(sim);
    return rc ? rc : eos_update(sim);
}

/* The adaptive step fell below dt_min (or is not finite): name the particle
 * whose own limit is the smallest and the quantity that sets it.  Only on
 * this failure path, so timestep_compute stays one plain loop. */
static int timestep_collapse(sph_sim *sim, double dt)
{
    const particle_arrays *pa = &sim->pa;
    const sim_params *p = &sim->par;
    const double h = p->h;
    double best = HUGE_VAL, value = NAN;
    const char *what = NULL;
    size_t who = 0;
    for (size_t i = 0; i < sim->n_owned; i++) {
        double u2 = 0.0, a2 = 0.0;
        for (int d = 0; d < sim->dim; d++) {
            u2 += pa->v[d][i] * pa->v[d][i];
            a2 += pa->a[d][i] * pa->a[d][i];
        }
        double c = pa->cs[i] + sqrt(u2), t;
        if (c > 0 && (t = p->cfl * h / c) < best)
            best = t, what = "signal speed c + |u|", value = c, who = i;
        if (p->eta > 0 && (t = p->c_visc * pa->rho[i] * h * h / p->eta) < best)
            best = t, what = "density (viscous step limit)", value = pa->rho[i], who = i;
        if (p->kappa > 0 && sim->opt.heat_flux != HEAT_NONE &&
            (t = p->c_cond * pa->rho[i] * sim->cv * h * h / p->kappa) < best)
            best = t, what = "density (conduction step limit)", value = pa->rho[i], who = i;
        if (a2 > 0 && (t = p->c_force * sqrt(h / sqrt(a2))) < best)
            best = t, what = "acceleration |a|", value = sqrt(a2), who = i;
    }
    if (!what)
        return sim_fail(sim, SPH_ERR_UNSTABLE,
                        "step %ld (time %g): the adaptive time step %g fell below dt_min = %g "
                        "(no particle limits it: set dt); the state is unchanged",
                        sim->step + 1, sim->time, dt, sim->par.dt_min);
    return sim_fail(sim, SPH_ERR_UNSTABLE,
                    "step %ld (time %g): the adaptive time step %g fell below dt_min = %g: "
                    "particle %lld: %s = %g sets it; the state is unchanged",
                    sim->step + 1, sim->time, dt, sim->par.dt_min, (long long)pa->id[who],
                    what, value);
}

int integrate_step(sph_sim *sim)
{
    double dt = sim->par.dt > 0 ? sim->par.dt : timestep_compute(sim);
    if (sim->par.dt <= 0 && !(dt >= sim->par.dt_min && isfinite(dt)))
        return timestep_collapse(sim, dt);
    if (sim->step % (long)sim->par.resort_every == 0) {
        int rc = rates_resort(sim);
        if (rc)
            return rc;
    }
    int rc = backup_save(sim);
    if (rc)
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
