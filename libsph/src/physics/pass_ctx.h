/*
 * pass_ctx.h - what a pair term sees: the context of one rate evaluation
 * (flags and constants resolved once from the parameters), the geometry of
 * one pair, and the sums of a fixed particle i over a run of its pairs.
 *
 * Notation (docs/method.md): g = grad_a W_ab = W'(r) r_ab / r,
 * u_ab = u_a - u_b.  Pair functions add to i's sums (si) and, when j is
 * owned (p->aj), to j's arrays through c->o; per-particle functions write
 * owned particles' arrays.  Every term is static inline (after SWIFT's
 * hydro_iact.h): the pass engine (passes.c) calls them from its loops, in
 * the order of the tables in terms.h, and the compiler inlines them there.
 */
#ifndef SPH_PASS_CTX_H
#define SPH_PASS_CTX_H

#include <stddef.h>
#include <stdint.h>
#include "core/sim.h"

/* The pair bodies must be inlined into the pair loops (docs/architecture.md,
 * conventions); -O2 alone declines for bodies this size. */
#if defined(__GNUC__)
#define PAIR_INLINE static inline __attribute__((always_inline))
#else
#define PAIR_INLINE static inline
#endif

/* A pair loop whose iterations are independent (no stores but to their own
 * slots), for the compiler to vectorise across the partners. */
#if defined(_OPENMP)
#define SPH_SIMD _Pragma("omp simd")
#elif defined(__GNUC__)
#define SPH_SIMD _Pragma("GCC ivdep")
#else
#define SPH_SIMD
#endif

/* The pair passes compiled for three x86-64 levels (baseline SSE2, AVX2 +
 * FMA, AVX-512), the one for this CPU picked when the library is loaded
 * (GCC's target_clones, an ELF ifunc): wider vectors where the CPU has
 * them, and a library that runs on any x86-64.  Elsewhere (aarch64, clang,
 * AddressSanitizer builds, or -DSPH_NO_CLONES) the baseline only.  The
 * clones differ in vector width, not in results: no contraction into FMA
 * in ISO C mode, and every pair's arithmetic is the same in every lane. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__ELF__) && \
    !defined(__SANITIZE_ADDRESS__) && !defined(SPH_NO_CLONES)
#define SPH_PAIR_CLONES \
    __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")))
#else
#define SPH_PAIR_CLONES
#endif

/* Where a pass accumulates its sums: the particle arrays themselves, or a
 * thread's private copies (reduced in thread order afterwards, so a fixed
 * thread count gives bit-for-bit the same result every run). */
typedef struct pass_out {
    double *rhoH, *nnb, *drho, *rho_sum, *wsum;
    double *gradv[9], *q[3], *a[3], *de, *xs[3];
    double *vir[9];               /* the pair virial (option stress)       */
    double *wall_w, *wall_v[3], *wall_p, *wall_g, *wall_r; /* wall sums  */
    double *shift[3], *shift_r[3], *shift_div; /* particle shifting     */
} pass_out;

typedef struct pass_ctx {
    pass_out o;
    int dim;
    size_t no;                    /* owned particles: i < no gets rates */
    const kernel_sampled *wh, *wH;
    double r2h, r2H, r2max;
    particle_arrays *pa;
    int cohesive, summation, normalized, continuity, two_step, single_step;
    /* wall particles (physics/terms/wall_*.h): any present, no-slip, the
     * attraction a_w, the body force of the pressure extrapolation */
    int walls, wall_noslip;
    double wall_a, g[3];
    /* eta = zeta = 0: the stress is -p I, one scalar -p/rho^2 per particle
     * (the pressure term) instead of a tensor (the viscous stress term), and
     * the velocity gradient is not needed */
    int isotropic;
    /* continuity density and no term needs the gradient pass (isotropic, no
     * two-step heat flux): the continuity and XSPH sums, which need only x,
     * u, m and the (known) rho, move into the density pass and the gradient
     * pass is skipped - two pair passes, not three */
    int fused_continuity;
    double eta, zeta;
    double kappa, heat_eps_h2;
    double as_eps, as_n, as_inv_wdx;
    double av_alpha, av_beta, h;
    int av;
    int work_asymmetric;          /* option energy_form = asymmetric      */
    double ac_alpha;
    double xsph;
    /* particle shifting (physics/terms/shifting.h): A (0 = off), R,
     * 1/W(dx), the free-surface threshold of div r, U; the exponent n */
    double shift, shift_R, shift_inv_w0, shift_surface, shift_umax;
    int shift_n;
    int morris;                   /* Morris viscosity (option viscosity)   */
    /* SDPD thermal noise (physics/terms/sdpd_noise.h): the step dt of an
     * evaluation that carries it (0: none), k_B, the seed, the step count */
    double sdpd_dt, sdpd_kB, sdpd_cv; /* and c_v, for the heat noise's drift */
    uint64_t sdpd_seed, sdpd_step;
    int virial;                   /* sum the pair virial (option stress)   */
    double min_r2;
    size_t min_i, min_j;
    int nt;                       /* threads of this evaluation            */
    pair_list *list;              /* this thread's near pairs (r < r_h)    */
    pair_list *far;               /* its pairs with r_h <= r < r_H         */
    /* option halo_overlap (passes.c): the pairs with a particle at or
     * above n_local (a halo that the copy before a pass fills last) go to
     * these two lists instead, walked after that copy has completed;
     * n_local = SIZE_MAX when the option is off (no pair goes there) */
    int overlap;
    size_t n_local;
    pair_list *list_rem, *far_rem;
    int verlet;                   /* the density pass walks cand, not cells */
    pair_list *cand;              /* this thread's Verlet candidates       */
    int list_failed;              /* out of memory growing the list        */
    int fields_overflow;          /* a term summed more arrays than its
                                     T_MAX_FIELDS says (a bug in a term)    */
} pass_ctx;

/* The sums of a fixed particle i over a run of its pairs (i, j1), (i, j2),
 * ... - the density pass visits them in a row and records them in a row
 * for the list passes - kept in registers and added to i's arrays once per
 * run, which halves the scattered read-modify-writes of a pass; only j's
 * side is written per pair.  (Each pass reads only its own fields; the
 * compiler drops the others.) */
typedef struct i_sums {
    double rhoH, nnb, drho, rho_sum, wsum, xs[3], gradv[9], q[3], a[3], de;
    double wall_w, wall_v[3], wall_p, wall_g, wall_r;
    double shift[3], shift_r[3], shift_div;
} i_sums;

/* What the density pass's terms read of a pair closer than r_max, computed
 * once per pair by the engine (in vector loops): r, W(r, h) and W'(r, h)
 * (0 beyond r_h) and, with a cohesive EOS, W(r, H). */
typedef struct pair_kernels {
    double r, w, dw, wH;
} pair_kernels;

/* One pair (i, j) with r < r_h, as the engine computed it once for every
 * term: dx = x_i - x_j, w = W(r, h), dw = W'(r, h), f = dw / r, g = f dx,
 * du = u_i - u_j. */
typedef struct pair_geom {
    size_t i, j;
    int aj;                       /* j is owned: it gets the mirror term   */
    double r2, r, dx[3], w, dw, f, g[3], du[3];
    double fH;                    /* W_H'(r) / r, for every pair of the
                                     force pass when the EOS is cohesive   */
} pair_geom;

/* The force pass's per-pair accumulators, per unit partner mass: flux is
 * the momentum flux (S_a/rho_a^2 + S_b/rho_b^2) . g and what acts like it;
 * acc the acceleration; work the energy terms symmetric in a and b (de_b
 * gets the same sign), heat the antisymmetric ones. */
typedef struct force_sums {
    double flux[3], acc[3], work, heat;
} force_sums;

/* The kinds of pair pass, for the field lists of the engine. */
typedef enum pass_kind { PASS_DENSITY, PASS_GRADIENT, PASS_FORCE } pass_kind;

/* Which pairs of its lists a gradient or force pass walks (option
 * halo_overlap): all, those among local particles, or the rest. */
typedef enum pass_phase { PHASE_ALL, PHASE_LOCAL, PHASE_REMOTE } pass_phase;

/* Append field to a pass's list f (capacity cap, n used); a list that would
 * overflow marks *n = cap + 1, which the engine reports. */
static inline void pass_field_push(double **f[], int *n, int cap, double **field)
{
    if (*n < cap)
        f[*n] = field;
    if (*n <= cap)
        (*n)++;
}

#endif
