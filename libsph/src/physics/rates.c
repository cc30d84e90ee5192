/*
 * rates.c - every rate of change of the current state (docs/method.md
 * §2-4, §9): the driver of the pair passes.
 *
 *   density pass:  rhoH (cohesive EOS), summation density if selected,
 *                  neighbour counts, the closest pair; records the pairs
 *   EOS:           T, p (short range), p_coh, sound speed
 *   gradient pass: continuity, the velocity gradient, the two-step heat
 *                  flux, XSPH (in the density pass when nothing else needs
 *                  this pass: see passes.c)
 *   force pass:    du/dt and de/dt from the short (h) and long (H) sums
 *
 * The terms and the order they run in are physics/terms.h; the loops are
 * physics/passes.c.  Between the passes the driver copies into the halos
 * what the next pass reads of a partner; with option halo_overlap it
 * begins those copies and the gradient and force passes complete them
 * after their pairs among local particles (passes.c).
 */
#include <math.h>
#include "domain/backend.h"
#include "physics/passes.h"
#include "physics/passes_ordered.h"
#include "core/errors.h"
#include "core/params.h"
#include "core/sim.h"
#include "domain/particles.h"
#include "domain/state_check.h"
#include "physics/eos_update.h"
#include "physics/hvar.h"
#include "physics/rates.h"
#include "physics/verlet.h"
#include "physics/virial.h"
#include "physics/walls.h"

/* Halos and the cell lists over owned + halo particles, for the list
 * radius (the interaction radius, times 1 + skin with Verlet lists). */
static int halos_and_grid(sph_sim *sim)
{
    char err[256];
    int rc = sim->backend->halo_build(sim);
    if (rc)
        return rc;
    if (sim->n_total > UINT32_MAX) /* pair lists hold 32-bit indices */
        return sim_fail(sim, SPH_ERR_DOMAIN, "%zu particles with halos exceed 2^32 - 1",
                        sim->n_total);
    sim->grid.threads = sim->backend->loop_threads(sim, sim->n_total);
    rc = grid_build(&sim->grid, sim->dim, sim->n_total, sim->pa.x, sim_list_radius(sim), err,
                    sizeof err);
    if (rc == SPH_ERR_NOMEM)
        return sim_fail(sim, rc, "step %ld: out of memory for the neighbour grid", sim->step);
    if (rc)
        return sim_fail(sim, rc, "step %ld: %s", sim->step, err);
    return SPH_OK;
}

/* What the density pass needs to find the pairs: with Verlet lists, the
 * halos refreshed while the lists hold (physics/verlet.h), else (or when
 * they no longer do) the halos and the grid built anew. */
static int neighbours_found(sph_sim *sim)
{
    if (!verlet_on(sim))
        return halos_and_grid(sim);
    int rc = SPH_OK;
    if (sim->verlet.x0_restored)
        rc = verlet_rebuild_from_x0(sim, halos_and_grid, passes_thread_count);
    else if (verlet_reusable(sim, passes_thread_count(sim)))
        sim->backend->halo_refresh(sim);
    else
        return (rc = halos_and_grid(sim)) ? rc : verlet_built(sim, passes_thread_count(sim));
    /* the lists hold slots of the grid: its sorted positions, now */
    if (rc == SPH_OK)
        grid_refresh_positions(&sim->grid, sim->pa.x);
    return rc;
}

/* The same, and with option deterministic the id-ordered rows of the
 * partners found (physics/passes_ordered.h). */
static int neighbours_update(sph_sim *sim)
{
    int rc = neighbours_found(sim);
    return rc || !sim->opt.deterministic ? rc : ordered_rows_update(sim);
}

int rates_resort(sph_sim *sim)
{
    /* the cells of the current positions (not of the lists' build); the
     * permutation invalidates the lists; between steps every array may
     * move, so the backend's partition first */
    int rc = sim->backend->balance(sim);
    if (rc == SPH_OK)
        rc = halos_and_grid(sim);
    if (rc)
        return rc;
    size_t *perm = sim->grid.tmp_idx; /* grid scratch, free until next build */
    grid_owned_order(&sim->grid, sim->n_owned, perm);
    return particles_permute(sim, perm);
}

/* The pass context, or the reason a pass cannot run. */
static int pass_setup(sph_sim *sim, pass_ctx *c)
{
    passes_ctx_init(c, sim);
    if (c->verlet && !(sim->verlet.valid && sim->verlet.threads == c->nt))
        return sim_fail(sim, SPH_ERR_STATE,
                        "internal error: the Verlet lists are for %d threads, the passes "
                        "run %d", sim->verlet.threads, c->nt);
    if (c->fields_overflow)
        return sim_fail(sim, SPH_ERR_STATE,
                        "internal error: a pair term sums more arrays than its "
                        "_MAX_FIELDS in physics/terms/ declares");
    return SPH_OK;
}

static int list_status(sph_sim *sim, const pass_ctx *c)
{
    if (c->list_failed)
        return sim_fail(sim, SPH_ERR_NOMEM, "step %ld: out of memory for the pair list",
                        sim->step);
    return SPH_OK;
}

int rates_density(sph_sim *sim, int force_summation)
{
    if (hvar_on(sim)) /* its own driver (a smoothing length per particle) */
        return hvar_rates_density(sim, neighbours_update);
    int rc = neighbours_update(sim);
    pass_ctx c;
    if (rc || (rc = pass_setup(sim, &c)))
        return rc;
    walls_halo_kind(sim);
    passes_density(sim, &c, force_summation);
    return list_status(sim, &c);
}

int rates_compute(sph_sim *sim)
{
    if (hvar_on(sim))
        return hvar_rates_compute(sim, neighbours_update);
    int rc = neighbours_update(sim);
    pass_ctx c;
    if (rc || (rc = virial_prepare(sim)) || (rc = pass_setup(sim, &c)))
        return rc;
    particle_arrays *pa = &sim->pa;
    walls_halo_kind(sim);
    passes_density(sim, &c, 0);
    if ((rc = list_status(sim, &c)))
        return rc;
    walls_halo_ghost(sim, &c);
    /* summation density is only known now: check it before the EOS */
    if (c.summation && (rc = state_check(sim, 0)))
        return rc;
    if ((rc = eos_update(sim)))
        return rc;
    /* the check and the EOS read owned particles only: the halos' density
     * fields and temperature travel in one exchange, and with walls the
     * pressure, which a wall particle's extrapolation sums over its fluid
     * partners in the gradient pass (physics/terms/wall_boundary.h) */
    double *dens[4] = {pa->rhoH, pa->T, pa->rho, NULL};
    int nd = c.summation ? 3 : 2;
    if (c.walls)
        dens[nd++] = pa->p;
    if (c.overlap) /* completed inside the gradient pass (option halo_overlap) */
        sim->backend->halo_copy_begin(sim, dens, nd);
    else
        sim->backend->halo_copy_set(sim, dens, nd);

    passes_gradient(sim, &c);
    passes_finish(sim, &c);
    passes_copy_partner_data(sim, &c);
    passes_force(sim, &c);
    sim->vir_valid = c.virial; /* the stress field is of this evaluation */
    walls_take_reaction(sim);
    const size_t no = sim->n_owned;
    for (int d = 0; d < sim->dim; d++)
        if (sim->par.g[d] != 0.0)
            for (size_t i = 0; i < no; i++)
                pa->a[d][i] += sim->par.g[d];
    return SPH_OK;
}
