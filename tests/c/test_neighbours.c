/*
 * test_neighbours.c - the cell lists find exactly the pairs brute force
 * finds, each unordered pair once, in 1, 2 and 3D, with open boundaries and
 * with periodic images (halos), also when neighbour cells whose bounding
 * box lies beyond the radius are skipped (as the density pass does); the
 * only O(N^2) loop of the project.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <gsl/gsl_rng.h>
#include "check.h"
#include "domain/halos.h"
#include "core/params.h"
#include "core/prepare.h"
#include "core/sim.h"

typedef struct pair_count {
    size_t n_owned;
    double radius2;
    int dim;
    double *const *x;
    const size_t *owner;      /* owner of each particle (identity for owned) */
    unsigned *count;          /* n_owned x n_owned: times (a, b) was seen   */
    size_t visited_bad;       /* halo-halo pairs passed to the body         */
} pair_count;

static inline void count_pair(pair_count *c, size_t i, size_t j)
{
    if (i >= c->n_owned && j >= c->n_owned) {
        c->visited_bad++;
        return;
    }
    double r2 = 0;
    for (int d = 0; d < c->dim; d++) {
        double dx = c->x[d][i] - c->x[d][j];
        r2 += dx * dx;
    }
    if (r2 >= c->radius2)
        return;
    size_t a = c->owner[i], b = c->owner[j];
    /* an owned-halo pair counts for the owned side only */
    if (i < c->n_owned)
        c->count[a * c->n_owned + b]++;
    if (j < c->n_owned)
        c->count[b * c->n_owned + a]++;
}

/* brute force: minimum-image distance along periodic axes */
static double min_image_r2(double *const *x, int dim, size_t a, size_t b, const double *L)
{
    double r2 = 0;
    for (int d = 0; d < dim; d++) {
        double dx = x[d][a] - x[d][b];
        if (L[d] > 0)
            dx -= L[d] * round(dx / L[d]);
        r2 += dx * dx;
    }
    return r2;
}

/* Squared distance from particle i to cell nc's bounding box. */
static double box_gap2(const neighbour_grid *g, size_t nc, double *const *x, size_t i)
{
    double s = 0.0;
    for (int d = 0; d < g->dim; d++) {
        const double lo = g->cell_lo[d][nc], hi = g->cell_hi[d][nc], v = x[d][i];
        const double gap = v > hi ? v - hi : v < lo ? lo - v : 0.0;
        s += gap * gap;
    }
    return s;
}

/* Each cell's box is the tightest around its particles. */
static void check_boxes(const neighbour_grid *g, double *const *x)
{
    size_t bad = 0;
    for (size_t cell = 0; cell < g->ncells; cell++)
        for (int d = 0; d < g->dim; d++) {
            double lo = HUGE_VAL, hi = -HUGE_VAL;
            for (size_t u = g->cell_start[cell]; u < g->cell_start[cell + 1]; u++) {
                lo = fmin(lo, x[d][g->order[u]]);
                hi = fmax(hi, x[d][g->order[u]]);
            }
            bad += lo != g->cell_lo[d][cell] || hi != g->cell_hi[d][cell];
        }
    CHECK_MSG(bad == 0, "%zu cell box bounds are not their particles' extremes", bad);
}

/* Every unordered pair (i, j) with i in a cell and j in the same cell
 * (after i) or in one of its forward neighbour cells, serially - the
 * visiting order of the density pass - skipping halo-halo pairs; with
 * prune, also the neighbour cells whose box is at least the radius away
 * (how many: the result). */
static size_t visit_grid_pairs(const neighbour_grid *g, size_t n_owned, pair_count *c,
                               int prune)
{
    size_t skipped = 0;
    for (size_t cell = 0; cell < g->ncells; cell++) {
        const size_t b0 = g->cell_start[cell], b1 = g->cell_start[cell + 1];
        for (size_t u = b0; u < b1; u++) {
            const size_t i = g->order[u];
            for (size_t w = u + 1; w < b1; w++) {
                const size_t j = g->order[w];
                if (i < n_owned || j < n_owned)
                    count_pair(c, i, j);
            }
            for (int s = 0; s < g->cell_nnbr[cell]; s++) {
                const size_t nc = g->cell_nbr[cell * SPH_HALF_STENCIL_MAX + (size_t)s];
                if (prune && box_gap2(g, nc, c->x, i) >= c->radius2) {
                    skipped++;
                    continue;
                }
                for (size_t w = g->cell_start[nc]; w < g->cell_start[nc + 1]; w++) {
                    const size_t j = g->order[w];
                    if (i < n_owned || j < n_owned)
                        count_pair(c, i, j);
                }
            }
        }
    }
    return skipped;
}

static void run_case(int dim, size_t n, unsigned periodic, gsl_rng *rng)
{
    sph_sim *sim;
    CHECK_OK(sph_sim_create(dim, &sim));
    CHECK_OK(sph_set_param(sim, "h", 0.5));
    CHECK_OK(sph_set_param(sim, "H", 1.0));
    double side = dim == 1 ? 40.0 : dim == 2 ? 12.0 : 6.5, L[3] = {0, 0, 0};
    const char *axes[] = {"none", "x", "y", "xy", "z", "xz", "yz", "xyz"};
    CHECK_OK(sph_set_option(sim, "periodic", axes[periodic]));
    for (int d = 0; d < dim; d++) {
        char key[16];
        snprintf(key, sizeof key, "box_min_%c", "xyz"[d]);
        CHECK_OK(sph_set_param(sim, key, 0.0));
        snprintf(key, sizeof key, "box_max_%c", "xyz"[d]);
        CHECK_OK(sph_set_param(sim, key, side));
        if (periodic & (1u << d))
            L[d] = side;
    }
    double *pos = malloc(n * (size_t)dim * sizeof *pos), *m = malloc(n * sizeof *m),
           *T = malloc(n * sizeof *T);
    for (size_t i = 0; i < n; i++) {
        for (int d = 0; d < dim; d++)
            pos[i * (size_t)dim + (size_t)d] = side * gsl_rng_uniform(rng);
        m[i] = 1.0;
        T[i] = 0.3;
    }
    CHECK_OK(sph_add_particles(sim, n, pos, NULL, m, T));
    CHECK_OK(sim_prepare(sim));
    CHECK_OK(halos_build(sim));
    double radius = 2.0; /* kernel support 2 x H */
    char err[256];
    CHECK_OK(grid_build(&sim->grid, dim, sim->n_total, sim->pa.x, radius, err, sizeof err));
    size_t *owner = malloc(sim->n_total * sizeof *owner);
    for (size_t i = 0; i < sim->n_total; i++)
        owner[i] = i < n ? i : sim->halo_src[i - n];
    check_boxes(&sim->grid, sim->pa.x);
    for (int prune = 0; prune <= 1; prune++) {
        pair_count c = {n, radius * radius, dim, sim->pa.x, owner,
                        calloc(n * n, sizeof(unsigned)), 0};
        size_t skipped = visit_grid_pairs(&sim->grid, n, &c, prune);
        size_t mismatches = 0, pairs = 0;
        for (size_t a = 0; a < n; a++)
            for (size_t b = 0; b < n; b++) {
                if (a == b)
                    continue;
                unsigned want = min_image_r2(sim->pa.x, dim, a, b, L) < radius * radius;
                pairs += want;
                if (c.count[a * n + b] != want)
                    mismatches++;
            }
        CHECK_MSG(mismatches == 0, "dim %d periodic %u prune %d: %zu of %zu pair counts differ",
                  dim, periodic, prune, mismatches, pairs);
        /* the pruned visit must have skipped cells, or it tested nothing */
        CHECK_MSG(!prune || dim == 1 || skipped > 0, "dim %d: no cell was skipped", dim);
        CHECK_MSG(pairs > 10 * n / 2, "dim %d: the test must have many pairs (%zu)", dim, pairs);
        CHECK(c.visited_bad == 0);
        free(c.count);
    }
    free(owner);
    free(pos);
    free(m);
    free(T);
    sph_sim_destroy(&sim);
}

/* A particle far away adds one occupied cell, not a huge dense grid. */
static void far_particle(void)
{
    neighbour_grid g;
    memset(&g, 0, sizeof g);
    double xs[3] = {0.0, 0.5, 1e9}, ys[3] = {0.0, 0.5, -1e9}, zs[3] = {0, 0, 0};
    double *x[3] = {xs, ys, zs};
    char err[256];
    CHECK_OK(grid_build(&g, 2, 3, x, 1.0, err, sizeof err));
    CHECK(g.ncells == 2);
    double bad[3] = {0.0, NAN, 1.0};
    double *xb[3] = {bad, ys, zs};
    CHECK(grid_build(&g, 2, 3, xb, 1.0, err, sizeof err) == SPH_ERR_DOMAIN);
    grid_free(&g);
}

int main(void)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 12345);
    for (int dim = 1; dim <= 3; dim++) {
        size_t n = dim == 1 ? 120 : dim == 2 ? 300 : 400;
        run_case(dim, n, 0, rng);
        run_case(dim, n, 1, rng);                       /* x only   */
        run_case(dim, n, (1u << dim) - 1, rng);         /* all axes */
    }
    far_particle();
    gsl_rng_free(rng);
    return check_summary();
}
