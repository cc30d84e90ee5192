/*
 * walls.c - wall particles in the public API (docs/method.md §13): adding
 * them, and the force the fluid exerts on them (the wall's reaction).
 */
#include "core/errors.h"
#include "core/sim.h"
#include "domain/backend.h"
#include "domain/sum_set.h"

SPH_API int sph_add_wall_particles(sph_sim *sim, size_t n, const double *pos,
                                   const double *vel, const double *mass,
                                   const double *temperature)
{
    int rc = sim_check_usable(sim);
    if (rc)
        return rc;
    if (sim->initialised)
        return sim_fail(sim, SPH_ERR_STATE, "sph_add_wall_particles: not allowed after sph_init");
    size_t first = sim->n_owned;
    rc = sph_add_particles(sim, n, pos, vel, mass, temperature);
    if (rc)
        return rc;
    for (size_t i = first; i < sim->n_owned; i++)
        sim->pa.wall[i] = 1.0;
    if (n > 0)
        sim->walls = 1;
    return SPH_OK;
}

SPH_API int sph_wall_force(const sph_sim *sim, double force[3])
{
    int rc = sim_check_usable(sim);
    if (rc)
        return rc;
    sph_sim *s = (sph_sim *)sim; /* only the message changes */
    if (!force)
        return sim_fail(s, SPH_ERR_NULL, "sph_wall_force: force is NULL");
    if (!sim->initialised)
        return sim_fail(s, SPH_ERR_STATE, "sph_wall_force: call sph_init first");
    /* exact with option deterministic (domain/sum_set.h): the same bits on
     * any process count */
    sum_set sum;
    sum_set_init(&sum, sim, 3);
    if (sim->walls)
        for (size_t i = 0; i < sim->n_owned; i++)
            if (sim->pa.wall[i] != 0.0)
                for (int d = 0; d < sim->dim; d++)
                    sum_set_add(&sum, d, sim->pa.wall_f[d][i]);
    sum_set_reduce(sim, &sum, force);
    sim_clear_error(s);
    return SPH_OK;
}
