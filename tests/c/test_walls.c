/*
 * test_walls.c - wall particles through the C API (docs/method.md §13):
 * bad input, the momentum balance of fluid and wall reaction to round-off,
 * walls at rest, bit for bit the same at a fixed thread count, a restart
 * from a snapshot bit for bit, and the viscous no-slip / attraction paths
 * of a van der Waals drop on a wall (which the sanitizer run checks), and a
 * periodic channel over a floor moved by half a period (the same fields).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"
#include "sph/sph.h"

#define DX 0.05
#define NX 30
#define NY 30
#define LAYERS 3

/* Fluid: an NX x NY block from the origin; walls: floor and two side
 * walls, LAYERS rows, up to 10 rows above it.  Returns the number of walls. */
static size_t box(double *fluid, double *walls)
{
    size_t nf = 0, nw = 0;
    for (int j = 0; j < NY; j++)
        for (int i = 0; i < NX; i++) {
            fluid[2 * nf] = (i + 0.5) * DX;
            fluid[2 * nf + 1] = (j + 0.5) * DX;
            nf++;
        }
    for (int j = -LAYERS; j < NY + 10; j++)
        for (int i = -LAYERS; i < NX + LAYERS; i++) {
            if (i >= 0 && i < NX && j >= 0)
                continue;
            walls[2 * nw] = (i + 0.5) * DX;
            walls[2 * nw + 1] = (j + 0.5) * DX;
            nw++;
        }
    return nw;
}

/* A Tait fluid of spacing DX under gravity (y), Wendland C2, artificial
 * viscosity, a fixed step. */
static sph_sim *tait_sim(double threads)
{
    sph_sim *sim = NULL;
    CHECK_OK(sph_sim_create(2, &sim));
    CHECK_OK(sph_set_kernel(sim, "wendland_c2"));
    CHECK_OK(sph_set_eos(sim, "tait"));
    CHECK_OK(sph_set_param(sim, "h", 1.3 * DX));
    CHECK_OK(sph_set_param(sim, "c0", 12.0));
    CHECK_OK(sph_set_param(sim, "g_y", -1.0));
    CHECK_OK(sph_set_param(sim, "av_alpha", 0.1));
    CHECK_OK(sph_set_param(sim, "dt", 5e-4));
    CHECK_OK(sph_set_param(sim, "threads", threads));
    return sim;
}

static sph_sim *tait_box(double threads, double *vel)
{
    static double fluid[2 * NX * NY], walls[2 * 1000], m[1000], T[1000];
    size_t nw = box(fluid, walls);
    for (size_t k = 0; k < 1000; k++) {
        m[k] = DX * DX;
        T[k] = 1.0;
    }
    sph_sim *sim = tait_sim(threads);
    CHECK_OK(sph_add_particles(sim, NX * NY, fluid, vel, m, T));
    CHECK_OK(sph_add_wall_particles(sim, nw, walls, NULL, m, T));
    /* rho0 everywhere: the summation at init is kernel-deficient at the
     * free surface, and a Tait fluid there would start in tension */
    double *rho = malloc(sph_count(sim) * sizeof *rho);
    for (size_t i = 0; i < sph_count(sim); i++)
        rho[i] = 1.0;
    CHECK_OK(sph_set_field(sim, "density", rho, sph_count(sim)));
    free(rho);
    return sim;
}

static void bad_input(void)
{
    double pos[2] = {0.0, 0.0}, m = 1.0, T = 0.2, f[3];
    sph_sim *sim = NULL;
    CHECK(sph_add_wall_particles(NULL, 1, pos, NULL, &m, &T) == SPH_ERR_NULL);
    CHECK_OK(sph_sim_create(2, &sim));
    CHECK(sph_add_wall_particles(sim, 1, NULL, NULL, &m, &T) == SPH_ERR_NULL);
    double nan_pos[2] = {NAN, 0.0};
    CHECK(sph_add_wall_particles(sim, 1, nan_pos, NULL, &m, &T) == SPH_ERR_PARTICLES);
    CHECK(sph_count(sim) == 0);
    CHECK(sph_wall_force(sim, f) == SPH_ERR_STATE);
    CHECK(strstr(sph_last_error(sim), "call sph_init first") != NULL);
    CHECK(sph_set_param(sim, "wall_a", -1.0) == SPH_ERR_RANGE);
    CHECK(sph_set_option(sim, "wall_slip", "sticky") == SPH_ERR_OPTION);
    CHECK_OK(sph_set_param(sim, "h", 1.0));
    CHECK_OK(sph_set_param(sim, "wall_a", 1.0));
    double p2[4] = {0.0, 0.0, 1.0, 0.0}, m2[2] = {1, 1}, T2[2] = {0.2, 0.2};
    CHECK_OK(sph_add_particles(sim, 2, p2, NULL, m2, T2));
    CHECK(sph_init(sim) == SPH_ERR_RANGE); /* wall_a without walls */
    CHECK(strstr(sph_last_error(sim), "'wall_a' = 1 needs wall particles") != NULL);
    double pw[2] = {0.5, -1.0};
    CHECK(sph_add_wall_particles(sim, 1, p2, NULL, &m, &T) == SPH_ERR_PARTICLES); /* coincide */
    CHECK_OK(sph_add_wall_particles(sim, 1, pw, NULL, &m, &T));
    CHECK_OK(sph_set_eos(sim, "tait"));
    CHECK(sph_init(sim) == SPH_ERR_RANGE); /* wall_a with a non-cohesive EOS */
    CHECK(strstr(sph_last_error(sim), "'wall_a' must be 0 with EOS 'tait'") != NULL);
    CHECK_OK(sph_set_param(sim, "wall_a", 0.0));
    CHECK_OK(sph_init(sim));
    CHECK(sph_wall_force(sim, NULL) == SPH_ERR_NULL);
    CHECK(sph_add_wall_particles(sim, 1, pos, NULL, &m, &T) == SPH_ERR_STATE);
    CHECK(strstr(sph_last_error(sim), "sph_add_wall_particles: not allowed after") != NULL);
    sph_sim_destroy(&sim);
}

static void field(sph_sim *sim, const char *name, double *out, int nc)
{
    CHECK_OK(sph_get_field(sim, name, out, sph_count(sim) * (size_t)nc));
}

/* P(t) - P(0) = M g t - sum dt (F_old + F_new) / 2 with leapfrog's
 * average of old and new rates; the walls stay where they are. */
static void momentum_balance(void)
{
    static double vel[2 * NX * NY];
    for (int k = 0; k < NX * NY; k++)
        vel[2 * k] = 0.5;
    sph_sim *sim = tait_box(1, vel);
    CHECK_OK(sph_init(sim));
    sph_diag d0, d;
    memset(&d0, 0, sizeof d0);
    memset(&d, 0, sizeof d);
    d0.size = d.size = sizeof(sph_diag);
    CHECK_OK(sph_diagnostics(sim, &d0));
    double F_old[3], F[3], J[2] = {0.0, 0.0};
    CHECK_OK(sph_wall_force(sim, F_old));
    for (int s = 0; s < 100; s++) {
        int rc = sph_step(sim, 1);
        CHECK_MSG(rc == SPH_OK, "step %d: %s", s, sph_last_error(sim));
        if (rc)
            break;
        CHECK_OK(sph_wall_force(sim, F));
        for (int c = 0; c < 2; c++) {
            J[c] += 0.5 * sph_dt(sim) * (F[c] + F_old[c]);
            F_old[c] = F[c];
        }
    }
    CHECK_OK(sph_diagnostics(sim, &d));
    const double M = NX * NY * DX * DX, t = sph_time(sim);
    CHECK_MSG(fabs(d.momentum[0] - (d0.momentum[0] - J[0])) < 1e-13, "x: %g",
              d.momentum[0] - (d0.momentum[0] - J[0]));
    CHECK_MSG(fabs(d.momentum[1] - (d0.momentum[1] - M * t - J[1])) < 1e-13, "y: %g",
              d.momentum[1] - (d0.momentum[1] - M * t - J[1]));
    CHECK(J[1] < -0.01 * M * t); /* the fluid pressed on the floor */
    size_t n = sph_count(sim);
    double *w = malloc(n * sizeof *w), *x = malloc(2 * n * sizeof *x);
    field(sim, "wall", w, 1);
    field(sim, "position", x, 2);
    size_t below = 0;
    for (size_t i = 0; i < n; i++)
        below += w[i] == 0.0 && x[2 * i + 1] < 0.0;
    CHECK(below == 0); /* no penetration */
    free(w);
    free(x);
    sph_sim_destroy(&sim);
}

static int same_fields(sph_sim *a, sph_sim *b)
{
    size_t n = sph_count(a);
    double *fa = malloc(2 * n * sizeof *fa), *fb = malloc(2 * n * sizeof *fb);
    int same = 1;
    const char *names[] = {"position", "velocity", "wall_force"};
    for (int k = 0; k < 3; k++) {
        field(a, names[k], fa, 2);
        field(b, names[k], fb, 2);
        same &= memcmp(fa, fb, 2 * n * sizeof *fa) == 0;
    }
    free(fa);
    free(fb);
    return same;
}

static void threads_and_restart(void)
{
    sph_sim *a = tait_box(2, NULL), *b = tait_box(2, NULL);
    CHECK_OK(sph_init(a));
    CHECK_OK(sph_init(b));
    CHECK_OK(sph_step(a, 40));
    CHECK_OK(sph_step(b, 40));
    CHECK(same_fields(a, b)); /* a fixed thread count: bit for bit */
    const char *path = "test_walls_snapshot.h5";
    CHECK_OK(sph_write_snapshot(a, path));
    sph_sim *r = NULL;
    CHECK_OK(sph_read_snapshot(path, &r));
    CHECK_OK(sph_step(a, 20));
    CHECK_OK(sph_step(r, 20));
    CHECK(same_fields(a, r)); /* the walls came back as walls */
    remove(path);
    sph_sim_destroy(&a);
    sph_sim_destroy(&b);
    sph_sim_destroy(&r);
}

/* A vdW drop on an attracting no-slip wall: the viscous ghost-velocity and
 * attraction paths, the wall's reaction finite, the fluid pulled down. */
static void vdw_drop_on_wall(void)
{
    enum { N = 8, W = 24 };
    double pos[2 * N * N], wall[2 * W * 4], m[W * 4], T[W * 4];
    for (int k = 0; k < W * 4; k++) {
        m[k] = 1.0;
        T[k] = 0.2;
    }
    for (int j = 0; j < N; j++)
        for (int i = 0; i < N; i++) {
            pos[2 * (j * N + i)] = (i - N / 2 + 0.5) * 0.75;
            pos[2 * (j * N + i) + 1] = (j + 1.0) * 0.75;
        }
    for (int j = 0; j < 4; j++)
        for (int i = 0; i < W; i++) {
            wall[2 * (j * W + i)] = (i - W / 2 + 0.5) * 0.75;
            wall[2 * (j * W + i) + 1] = -(j + 0.5) * 0.75;
        }
    sph_sim *sim = NULL;
    CHECK_OK(sph_sim_create(2, &sim));
    CHECK_OK(sph_set_param(sim, "h", 1.0));
    CHECK_OK(sph_set_param(sim, "eta", 1.0));
    CHECK_OK(sph_set_param(sim, "kappa", 1.0));
    CHECK_OK(sph_set_param(sim, "dt", 0.01));
    CHECK_OK(sph_set_param(sim, "wall_a", 1.5));
    CHECK_OK(sph_add_particles(sim, N * N, pos, NULL, m, T));
    CHECK_OK(sph_add_wall_particles(sim, W * 4, wall, NULL, m, T));
    double *rho = malloc(sph_count(sim) * sizeof *rho);
    for (size_t i = 0; i < sph_count(sim); i++)
        rho[i] = 1.7;
    CHECK_OK(sph_set_field(sim, "density", rho, sph_count(sim)));
    free(rho);
    CHECK_OK(sph_init(sim));
    sph_diag d;
    memset(&d, 0, sizeof d);
    d.size = sizeof d;
    CHECK_OK(sph_step(sim, 300));
    CHECK_OK(sph_diagnostics(sim, &d));
    double F[3];
    CHECK_OK(sph_wall_force(sim, F));
    CHECK(isfinite(F[0]) && isfinite(F[1]) && F[2] == 0.0);
    CHECK(d.momentum[1] < 0.0); /* the wall pulls the drop down */
    sph_sim_destroy(&sim);
}

/* A channel periodic along x over a floor of 3 wall layers (Tait, under
 * gravity), started as itself and moved by half a period: the same flow,
 * so the same fields to round-off.  A wall particle next to a periodic
 * face extrapolates its pressure from fluid images (halos), whose pressure
 * must be their owners' of this evaluation, copied before the gradient
 * pass (physics/rates.c); a stale one shows here at the 1e-3 level. */
enum { CH_NX = 20, CH_NY = 6, CH_N = CH_NX * (CH_NY + LAYERS) };

static sph_sim *channel(double shift)
{
    static double pos[2 * CH_N], vel[2 * CH_N], m[CH_N], T[CH_N], rho[CH_N];
    const double L = CH_NX * DX;
    size_t k = 0;
    for (int j = -LAYERS; j < CH_NY; j++) /* walls first in this loop, added last */
        for (int i = 0; i < CH_NX; i++, k++) {
            const size_t q = (k + CH_N - CH_NX * LAYERS) % CH_N; /* fluid rows first */
            pos[2 * q] = fmod((i + 0.5) * DX + shift, L);
            pos[2 * q + 1] = (j + 0.5) * DX;
            vel[2 * q] = j < 0 ? 0.0 : 0.05 * sin(1.3 * (double)q);
            vel[2 * q + 1] = j < 0 ? 0.0 : 0.05 * cos(0.7 * (double)q);
            m[q] = DX * DX;
            T[q] = 1000.0;
            rho[q] = 1.0;
        }
    sph_sim *sim = tait_sim(1);
    CHECK_OK(sph_set_option(sim, "periodic", "x"));
    CHECK_OK(sph_set_param(sim, "box_min_x", 0.0));
    CHECK_OK(sph_set_param(sim, "box_max_x", L));
    const size_t nf = CH_NX * CH_NY;
    CHECK_OK(sph_add_particles(sim, nf, pos, vel, m, T));
    CHECK_OK(sph_add_wall_particles(sim, CH_N - nf, pos + 2 * nf, vel + 2 * nf, m + nf,
                                    T + nf));
    CHECK_OK(sph_set_field(sim, "density", rho, CH_N));
    CHECK_OK(sph_init(sim));
    return sim;
}

/* field name (nc components) of every particle in id order */
static void by_id(sph_sim *sim, const char *name, int nc, double *out)
{
    static double id[CH_N], v[3 * CH_N];
    field(sim, "id", id, 1);
    field(sim, name, v, nc);
    for (size_t i = 0; i < CH_N; i++)
        for (int c = 0; c < nc; c++)
            out[(size_t)id[i] * (size_t)nc + (size_t)c] = v[i * (size_t)nc + (size_t)c];
}

static void periodic_walls(void)
{
    const double L = CH_NX * DX;
    sph_sim *a = channel(0.0), *b = channel(0.5 * L);
    CHECK_OK(sph_step(a, 20));
    CHECK_OK(sph_step(b, 20));
    static double fa[2 * CH_N], fb[2 * CH_N];
    const char *names[] = {"position", "velocity", "density", "wall_pressure"};
    const int nc[] = {2, 2, 1, 1};
    for (int k = 0; k < 4; k++) {
        by_id(a, names[k], nc[k], fa);
        by_id(b, names[k], nc[k], fb);
        double scale = 1e-300, diff = 0.0;
        for (size_t i = 0; i < CH_N * (size_t)nc[k]; i++) {
            double d = fb[i] - fa[i];
            if (k == 0 && i % 2 == 0) /* x: moved by L/2, wrapped */
                d = fmod(d - 0.5 * L + 1.5 * L, L) - 0.5 * L;
            scale = fmax(scale, fabs(fa[i]));
            diff = fmax(diff, fabs(d));
        }
        CHECK_MSG(diff <= 1e-10 * scale, "%s: moved by L/2 differs by %g of %g", names[k], diff,
                  scale);
        printf("periodic channel moved by L/2: %s within %.2g of its largest\n", names[k],
               diff / scale);
    }
    sph_sim_destroy(&a);
    sph_sim_destroy(&b);
}

int main(void)
{
    bad_input();
    momentum_balance();
    threads_and_restart();
    vdw_drop_on_wall();
    periodic_walls();
    return check_summary();
}
