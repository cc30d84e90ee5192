/*
 * neighbours.h - cell lists over owned + halo particles.
 *
 * Cells are cubes of side >= the longest interaction radius (kernel support
 * times max(h, H)), so every interacting pair lies in the same or adjacent
 * cells.  Cells are keyed by their integer coordinates in the particles'
 * bounding box and sorted by a stable radix sort; only occupied cells exist,
 * so a few particles far away cost nothing.  Each occupied cell knows its
 * occupied cells in the forward half of the stencil (1 in 1D, 4 in 2D,
 * 13 in 3D), so a pass visits each unordered pair exactly once.
 */
#ifndef SPH_NEIGHBOURS_H
#define SPH_NEIGHBOURS_H

#include <stddef.h>
#include <stdint.h>

#define SPH_HALF_STENCIL_MAX 13

typedef struct neighbour_grid {
    int dim;
    int threads;             /* OpenMP threads for the build (set by the
                                caller; <= 1: serial); the grid is the same
                                for any count                             */
    double cell_size;
    double origin[3];
    int64_t ncell[3];        /* cells per axis over the bounding box       */
    size_t cap;              /* particle capacity of the arrays below     */
    size_t n;                /* particles in the grid                     */
    size_t *order;           /* particle indices sorted by cell           */
    double *sx[3];           /* sx[d][k] = x[d][order[k]]: positions in
                                cell order, so the candidate scan of the
                                density pass reads contiguous memory      */
    uint64_t *key;           /* cell key of order[k]                      */
    size_t ncells;           /* occupied cells                            */
    size_t cells_cap;
    size_t *cell_start;      /* ncells + 1 offsets into order             */
    int *cell_nnbr;          /* forward neighbours of each cell           */
    size_t *cell_nbr;        /* SPH_HALF_STENCIL_MAX per cell              */
    /* scratch */
    uint64_t *tmp_key;
    size_t *tmp_idx;
    size_t hash_cap;
    size_t *hash;            /* cell index + 1, 0 empty                    */
    size_t *radix_count;     /* threads x RADIX_SIZE histogram scratch     */
    int radix_count_threads; /* threads it has room for                    */
} neighbour_grid;

/* (Re)build over n particles at x[d][i], with cells of side >= radius. */
int grid_build(neighbour_grid *g, int dim, size_t n, double *const x[3],
               double radius, char *err, size_t errlen);
void grid_free(neighbour_grid *g);
/* Cell keys of particles in their stable cell order: perm[k] is the k-th
 * particle of [0, n_owned) in cell order (for the locality re-sort). */
void grid_owned_order(const neighbour_grid *g, size_t n_owned, size_t *perm);

#endif

/*
 * Visit every unordered pair (i, j) with i in cell c and j in the same cell
 * (after i) or in one of c's forward neighbour cells, calling
 * PAIR(ctx, i, j) (a static inline function, so nothing is called through a
 * pointer).  Over all cells that is every unordered pair of adjacent
 * particles exactly once.  Pairs of two halo particles (both indices >=
 * n_owned) are skipped: they contribute to no owned particle.
 */
#define GRID_CELL_PAIRS(g, c, n_owned, PAIR, ctx)                              \
    do {                                                                       \
        const neighbour_grid *g_ = (g);                                        \
        const size_t c_ = (c), no_ = (n_owned);                                \
        const size_t b0_ = g_->cell_start[c_], b1_ = g_->cell_start[c_ + 1];   \
        for (size_t u_ = b0_; u_ < b1_; u_++) {                                \
            const size_t i_ = g_->order[u_];                                   \
            for (size_t w_ = u_ + 1; w_ < b1_; w_++) {                         \
                const size_t j_ = g_->order[w_];                               \
                if (i_ < no_ || j_ < no_)                                      \
                    PAIR(ctx, i_, j_);                                         \
            }                                                                  \
            for (int s_ = 0; s_ < g_->cell_nnbr[c_]; s_++) {                   \
                const size_t nc_ = g_->cell_nbr[c_ * SPH_HALF_STENCIL_MAX + (size_t)s_]; \
                const size_t e0_ = g_->cell_start[nc_], e1_ = g_->cell_start[nc_ + 1]; \
                for (size_t w_ = e0_; w_ < e1_; w_++) {                        \
                    const size_t j_ = g_->order[w_];                           \
                    if (i_ < no_ || j_ < no_)                                  \
                        PAIR(ctx, i_, j_);                                     \
                }                                                              \
            }                                                                  \
        }                                                                      \
    } while (0)

/* Every unordered pair once, serially. */
#define GRID_FOR_EACH_PAIR(g, n_owned, PAIR, ctx)                              \
    do {                                                                       \
        for (size_t cell_ = 0; cell_ < (g)->ncells; cell_++)                   \
            GRID_CELL_PAIRS(g, cell_, n_owned, PAIR, ctx);                     \
    } while (0)
