/*
 * eos_update.c - thermodynamics of owned particles through the EOS table's
 * array functions (per step one call per quantity - one per thread and
 * quantity for built-in tables - never one per particle).
 *
 * Temperature is read from e with the short-range density by default
 * (docs/method.md §3.3: T = (e + a rho)/k for vdw); the option
 * temperature_density = long reads it with rhoH, which makes cohesion an
 * exact pair potential that cannot heat.
 */
#include <math.h>
#include <string.h>
#include "eos/eos_registry.h"
#include "domain/backend.h"
#include "core/errors.h"
#include "core/sim.h"
#include "domain/state_check.h"
#include "physics/eos_update.h"

static const double *temperature_density_array(const sph_sim *sim)
{
    if (sim->opt.temperature_density == TDENS_LONG && sim->eos->cohesive)
        return sim->pa.rhoH;
    return sim->pa.rho;
}

typedef enum { EOS_TEMPERATURE, EOS_PRESSURE, EOS_COHESIVE, EOS_ENERGY } eos_call;
static const char *const eos_call_names[] = {"temperature", "pressure", "cohesive", "energy"};

/* One EOS array function on owned particles i0 .. i0 + n - 1. */
static int eos_chunk(const sph_sim *sim, eos_call what, size_t i0, size_t n)
{
    const sph_eos_type *eos = sim->eos;
    const double *par = sim->eos_params;
    const particle_arrays *pa = &sim->pa;
    const double *rho_T = temperature_density_array(sim) + i0;
    switch (what) {
    case EOS_TEMPERATURE:
        return eos->temperature(eos, par, n, rho_T, pa->e + i0, pa->T + i0);
    case EOS_PRESSURE:
        return eos->pressure(eos, par, n, pa->rho + i0, pa->T + i0, pa->p + i0, pa->cs + i0);
    case EOS_COHESIVE:
        return eos->cohesive(eos, par, n, pa->rhoH + i0, pa->pc + i0);
    case EOS_ENERGY:
        return eos->energy(eos, par, n, rho_T, pa->T + i0, pa->e + i0);
    }
    return 1;
}

typedef struct eos_job {
    const sph_sim *sim;
    eos_call what;
    int failed[SPH_MAX_THREADS];
} eos_job;

/* Thread t's contiguous share of the owned particles. */
static void eos_share(void *ctx, int t, int nt)
{
    eos_job *job = ctx;
    const size_t n = job->sim->n_owned;
    size_t i0 = n * (size_t)t / (size_t)nt, i1 = n * (size_t)(t + 1) / (size_t)nt;
    job->failed[t] = eos_chunk(job->sim, job->what, i0, i1 - i0) != 0;
}

/* One EOS array function on every owned particle: a built-in table in one
 * contiguous chunk per thread (each particle's result is the same whatever
 * the chunking), a user table in one call (in the calling thread). */
static int eos_call_owned(sph_sim *sim, eos_call what)
{
    const size_t n = sim->n_owned;
    const int nt = eos_is_builtin(sim->eos) ? sim->backend->loop_threads(sim, n) : 1;
    int failed = 0;
    if (nt <= 1) {
        failed = eos_chunk(sim, what, 0, n) != 0;
    } else {
        eos_job job;
        job.sim = sim;
        job.what = what;
        sim->backend->run_threads(sim, nt, eos_share, &job);
        for (int t = 0; t < nt; t++)
            failed |= job.failed[t];
    }
    if (backend_any(sim, failed))
        return sim_fail(sim, SPH_ERR_CALLBACK, "EOS '%s': %s function failed at step %ld (time %g)",
                        sim->eos->name, eos_call_names[what], sim->step, sim->time);
    return SPH_OK;
}

int eos_update(sph_sim *sim)
{
    particle_arrays *pa = &sim->pa;
    const size_t n = sim->n_owned;
    int rc = eos_call_owned(sim, EOS_TEMPERATURE);
    if (rc)
        return rc;
    /* a temperature driven to <= 0 (or NaN) is a blow-up, reported as one
     * (SPH_ERR_UNSTABLE naming step, particle and quantity) before the
     * pressure function fails on it as a bad input */
    int bad = 0;
    BACKEND_FOR_REDUCE(sim, n, reduction(| : bad))
    for (size_t i = 0; i < n; i++)
        bad |= !(pa->T[i] > 0.0 && pa->T[i] < HUGE_VAL);
    if (backend_any(sim, bad))
        return state_check(sim, 1);
    if ((rc = eos_call_owned(sim, EOS_PRESSURE)))
        return rc;
    if (sim->eos->cohesive)
        return eos_call_owned(sim, EOS_COHESIVE);
    memset(pa->pc, 0, n * sizeof *pa->pc);
    return SPH_OK;
}

int eos_energy_from_temperature(sph_sim *sim)
{
    return eos_call_owned(sim, EOS_ENERGY);
}
