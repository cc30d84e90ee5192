/*
 * sim.h - the private definition of a simulation (the opaque sph_sim).
 *
 * Particle data is a structure of arrays.  Indices [0, n_owned) are the
 * particles this simulation owns and integrates; [n_owned, n_total) are halo
 * copies (periodic images now, other ranks' particles once MPI arrives).
 * Neighbour grid and pair passes run over owned + halo particles and only
 * ever write rates into owned ones, so a pair (owned a, halo b) contributes to
 * a alone and its mirror pair contributes to a's owner on the other side.
 */
#ifndef SPH_SIM_H
#define SPH_SIM_H

#include <stddef.h>
#include <stdint.h>
#include "sph/sph.h"
#include "sph/sph_plugin.h"
#include "grid/neighbours.h"
#include "kernels/kernel_sampled.h"

#define SPH_ERRMSG_LEN 512
#define SPH_MAX_THREADS 256
#define SPH_MIN_PARTICLES_PER_THREAD 500
/* sph_init warns when a particle starts this close (as a fraction) to the
 * EOS density limit: 4% is 1.92 for vdw's 1/b = 2, above the binodal
 * liquid at T >= 0.2 (1.894) and below drop3d's trap at 1.98 */
#define SPH_DENSE_START_FRACTION 0.04
/* The default Verlet skin (a fraction of the interaction radius): the
 * fastest of those measured on the benchmark cases (docs/method.md §7.4) */
#define SPH_DEFAULT_SKIN 0.1

enum density_mode { DENSITY_CONTINUITY = 0, DENSITY_SUMMATION, DENSITY_NORMALIZED };
enum heat_flux_mode { HEAT_SINGLE_STEP = 0, HEAT_TWO_STEP, HEAT_NONE };
enum integrator_kind { INTEGRATOR_LEAPFROG = 0, INTEGRATOR_MIDPOINT };
enum thermostat_kind { THERMOSTAT_NONE = 0, THERMOSTAT_SCALING, THERMOSTAT_ABSOLUTE };
enum temperature_density { TDENS_SHORT = 0, TDENS_LONG };
enum wall_slip { WALL_NO_SLIP = 0, WALL_FREE_SLIP };
/* how the pair work of the stress is split (docs/method.md §2.6) */
enum energy_form { ENERGY_SYMMETRIC = 0, ENERGY_ASYMMETRIC };
/* option smoothing: one h for all, or h_a = h_eta (m_a/rho_a)^(1/d) per
 * particle with the grad-h terms (physics/hvar.h, docs/method.md §14) */
enum smoothing_mode { SMOOTHING_GLOBAL = 0, SMOOTHING_PER_PARTICLE };
/* option viscosity: the stress of the velocity gradient, or Morris et al.'s
 * pairwise form (physics/terms/morris_viscosity.h, docs/method.md §9.5) */
enum viscosity_form { VISCOSITY_STRESS = 0, VISCOSITY_MORRIS };

/* Numeric parameters; each has a row in the key table of params.c. */
typedef struct sim_params {
    double h, H;                 /* H <= 0 before init means "2 h"         */
    double dt;                   /* 0: adaptive                            */
    double cfl, c_visc, c_cond, c_force;
    double dt_min;               /* a step below this is a collapse        */
    double eta, zeta, kappa;
    double g[3];
    double box_min[3], box_max[3];
    double thermostat_T, thermostat_every, thermostat_until, thermostat_tau;
    double artificial_stress, artificial_stress_n, artificial_stress_dx;
    double av_alpha, av_beta;    /* Monaghan artificial viscosity          */
    double xsph;                 /* XSPH epsilon (Monaghan 1989)           */
    double ac_alpha;             /* Price artificial conductivity          */
    double heat_eps;             /* 0.01 in r^2 + heat_eps h^2             */
    double resort_every;         /* steps between physical re-sorts        */
    double imbalance_threshold;  /* MPI: a re-sort repartitions when the
                                    pair work's max / mean reaches this    */
    double skin;                 /* Verlet skin, a fraction of the
                                    interaction radius; 0: no lists kept    */
    double threads;              /* OpenMP threads; 0 = OpenMP's default   */
    double wall_a;               /* wall-fluid attraction a_w (walls)      */
    double shifting, shifting_r, shifting_n, shifting_surface; /* §9.4  */
    double h_eta;                /* h_a = h_eta (m_a/rho_a)^(1/d) (option
                                    smoothing = per_particle)              */
    double sdpd_kB, sdpd_seed;   /* SDPD thermal noise: k_B (0 = off), seed */
} sim_params;

typedef struct sim_options {
    int density, heat_flux, integrator, thermostat, temperature_density;
    unsigned periodic;           /* bit d set: periodic along axis d       */
    int stress;                  /* 1: sum the pair virial (the stress field) */
    int wall_slip;               /* enum wall_slip                         */
    int energy_form;             /* enum energy_form                       */
    int smoothing;               /* enum smoothing_mode                    */
    int viscosity;               /* enum viscosity_form                    */
    int deterministic;           /* 1: pair sums in partner-id order and
                                    exact global sums (physics/
                                    passes_ordered.h): bits independent of
                                    threads, ranks and particle order      */
    int halo_overlap;            /* 1: the halo copies before the gradient
                                    and force passes overlap their pairs
                                    among local particles (physics/
                                    passes.c, docs/scaling.md)             */
} sim_options;

/* Per-particle arrays.  Tensors are stored as dim*dim component arrays
 * (row-major component index i*dim + j). */
typedef struct particle_arrays {
    size_t cap;
    double *x[3], *v[3], *a[3];
    double *xs[3];               /* XSPH drift correction (a rate, like a) */
    double *m, *rho, *rhoH, *drho, *e, *de;
    double *T, *p, *pc, *cs;     /* derived: temperature, short and
                                    cohesive pressure, sound speed          */
    double *gradv[9];            /* velocity gradient (grad u)^{kl}        */
    double *sr2[9];              /* S/rho^2 with S = -p I + sigma (viscous);
                                    the same storage as gradv: a particle's
                                    S is made from its G, read first, and
                                    nothing reads G after                   */
    double *pr2;                 /* -p/rho^2, the stress of the inviscid
                                    (isotropic) case                        */
    double *q[3];                /* two-step heat flux, then q/rho^2       */
    double *rho_sum;             /* summation density: sum m W (numerator) */
    double *wsum;                /* normalised summation denominator       */
    double *R;                   /* artificial stress eps |p|/rho^2 (p < 0) */
    double *nnb;                 /* short-range neighbour count            */
    double *pcr;                 /* p_coh / rhoH^2: the cohesive force of a
                                    pair is (pcr_a + pcr_b) grad W_H, so the
                                    divisions are done once per particle    */
    /* wall particles (docs/method.md §13; physics/terms/wall_*.h) */
    double *wall;                /* 1: a wall particle, 0: fluid           */
    double *wall_w;              /* sum over fluid partners of W(r, h)     */
    double *wall_v[3];           /* sum of u_f W, then the ghost velocity  */
    double *wall_p;              /* sum of p_f W, then the wall pressure   */
    double *wall_g;              /* sum of rho_f g . (x_w - x_f) W         */
    double *wall_r;              /* sum of rho_f W, then the wall density  */
    double *wall_f[3];           /* force of the fluid on the wall particle */
    /* particle shifting (physics/terms/shifting.h): grad C, its
     * anti-clumping part, div r */
    double *shift[3], *shift_r[3], *shift_div;
    /* option smoothing = per_particle (physics/hvar.h) */
    double *hs;                  /* the particle's smoothing length h_a    */
    double *omega;               /* grad-h factor Omega_a (docs/method.md §14) */
    int64_t *id;                 /* order of addition                      */
} particle_arrays;

/* Interacting pairs found by the density pass of one thread, as index
 * pairs in cell-loop order; the gradient and force passes walk these lists
 * instead of the cells.  Two lists per thread: pairs within the short
 * support (kernel support x h: every pass works on them) and pairs beyond
 * it but within the long one (only the cohesive force), so the gradient
 * pass never reads the far pairs and no pass branches on the distance. */
typedef struct pair_list {
    uint32_t *ij;                /* i0, j0, i1, j1, ...                    */
    size_t n, cap;               /* pairs held, capacity in pairs          */
} pair_list;

/* Verlet lists (docs/method.md §7.4): the candidate pairs of each thread
 * closer than the list radius r_max (1 + skin), found from the cells at a
 * build and walked by the density pass until some particle has moved more
 * than half the skin from where it was at the build (x0), or anything else
 * invalidates them (a re-sort, new particles, a parameter, a restore).
 * Between builds the halos stay the same particles (their fields are
 * refreshed from their owners) and owned particles are not wrapped. */
typedef struct verlet_lists {
    pair_list cand[SPH_MAX_THREADS];
    double *x0[3];               /* owned positions at the build           */
    size_t x0_cap;
    size_t n_owned;              /* owned particles at the build           */
    int threads;                 /* pass threads the lists were split for  */
    int valid;                   /* lists and halos match x0               */
    int x0_restored;             /* x0 read from a snapshot, lists not yet
                                    rebuilt from it                        */
    long builds;                 /* builds so far (for benchmarks)         */
    long epoch;                  /* every build, a restored one too (the
                                    ordered rows follow it)                */
} verlet_lists;

/* Option deterministic (physics/passes_ordered.h): every owned particle's
 * candidate partners (owned and halo, closer than the list radius), in the
 * order of their ids, as particle indices: row i is nbr[start[i] ..
 * start[i + 1] - 1].  Built from the Verlet candidates when they are
 * built (epoch), or from the cells at every evaluation without them. */
typedef struct ordered_rows {
    size_t *start;               /* n_owned + 1 offsets                     */
    uint32_t *nbr;
    size_t start_cap, nbr_cap;
    size_t n_owned;              /* owned particles at the build           */
    long epoch;                  /* the Verlet lists' epoch at the build   */
    int valid;
    pair_list half;              /* the half list of a build without Verlet
                                    lists (scratch)                        */
} ordered_rows;

/* A copy of the integrated state, to restore the last good step. */
typedef struct state_backup {
    size_t cap;
    double *x[3], *v[3], *a[3], *xs[3], *rho, *drho, *e, *de, *rhoH;
    double *hs;                  /* per-particle h, the iteration's start  */
    int64_t *id;
    double time, dt;
    long step;
} state_backup;

/* Option smoothing = per_particle (physics/hvar.h): the kernel sampled at
 * h = 1 (W(r, h) = W_1(r/h) / h^d), the h the halos, cells and Verlet
 * lists are built for (h_grid >= every h_a), the smallest h_a (the step
 * size), and the candidate pairs of one evaluation. */
typedef struct hvar_state {
    kernel_sampled w1;
    double h_grid;               /* 0 until the first evaluation           */
    double h_min;
    pair_list cand;              /* pairs closer than support x h_grid     */
    pair_list scratch;           /* slot pairs of a cell scan (skin = 0)   */
    int iterations;              /* Newton iterations of the last density  */
    int nt;                      /* pass threads of the last evaluation    */
    size_t bounds[SPH_MAX_THREADS + 1]; /* their shares of cand            */
} hvar_state;

/* The backend's table of functions (domain/backend.h). */
typedef struct backend_ops backend_ops;

struct sph_sim {
    const backend_ops *backend;
    void *backend_data;          /* the backend's own state (MPI: the
                                    communicator, the halo plan), or NULL  */
    int dim;
    int failed;                  /* created/read with an error: unusable    */
    int initialised;
    const sph_kernel_type *kernel;
    const sph_eos_type *eos;
    double eos_params[SPH_EOS_MAX_PARAMS];
    sim_params par;
    sim_options opt;

    size_t n_owned, n_total;
    particle_arrays pa;
    /* halo bookkeeping: halo k (index n_owned + k) copies owned src[k],
     * displaced by shift */
    size_t halo_cap;
    size_t *halo_src;
    double *halo_shift[3];

    kernel_sampled wh, wH;       /* kernel sampled at h and at H           */
    neighbour_grid grid;
    state_backup backup;

    double time, dt;
    long step;
    /* the step of the rate evaluation in progress that carries the SDPD
     * noise (set by the integrator around it), 0 in every other one */
    double noise_dt;
    double min_pair_distance;
    int64_t min_pair_id[2];      /* ids of the closest pair                */
    double max_density;          /* from the EOS, +inf if none             */
    double as_wdx;               /* artificial stress: W(dx, h)            */
    double cv;                   /* de/dT of the EOS at the initial state  */
    int rho_given;               /* initial density set by the user        */
    int walls;                   /* some particle is a wall particle       */
    /* option stress (physics/virial.c): the pair virial of each owned
     * particle, 1/2 sum_b r_ab (x) F_ab, dim*dim arrays (row-major),
     * allocated when the option is first on; vir_valid: they hold the sums
     * of the last rate evaluation, in the particles' current order */
    double *vir[9];
    size_t vir_cap;
    int vir_valid;
    char warnmsg[SPH_ERRMSG_LEN]; /* sph_last_warning: set by sph_init   */

    /* per-thread accumulation copies (threads 1..n-1), reduced in order */
    double *thread_buf[SPH_MAX_THREADS];
    int thread_buf_count;
    size_t thread_buf_len;
    pair_list pairs[SPH_MAX_THREADS];     /* near pairs, one list per thread */
    pair_list pairs_far[SPH_MAX_THREADS]; /* long-support-only pairs         */
    /* option halo_overlap: the pairs that read a halo the exchange before
     * a pass fills last (physics/passes.c), walked after it completes */
    pair_list pairs_rem[SPH_MAX_THREADS], pairs_far_rem[SPH_MAX_THREADS];
    verlet_lists verlet;
    ordered_rows ordered;
    hvar_state hvar;

    char errmsg[SPH_ERRMSG_LEN];
    int err_elsewhere;           /* errmsg only says that another part of
                                    the domain failed (MPI: the backend's
                                    agree prefers a part that says why)    */
};

#endif
