/*
 * test_deterministic.c - option deterministic (docs/method.md §7.6;
 * physics/passes_ordered.h, base/exact_sum.h).
 *
 *   exact sums   exact_sum of values of every magnitude, in any order and
 *                split into parts whose digits are added as doubles (as
 *                the MPI reduce adds them): the same bits; sums known
 *                exactly (integers and dyadic fractions past 2^53, ten
 *                0.1s, cancellations, subnormals) correctly rounded
 *   threads      a viscous, conducting 2D block with the thermostat: on,
 *                1 and 3 threads give every field and diagnostic bit for
 *                bit (off: the thread count changes the last bits); the
 *                same on a floor of wall particles (no-slip, a_w)
 *   order        on: re-sorted every step or every 1000 steps, and pairs
 *                from the cells (skin 0) or the Verlet lists: bit for bit
 *   3D periodic  on: 1 and 2 threads bit for bit
 *   agreement    on against off, four sets of terms (every pair term but
 *                per-particle h's, the walls' included): every field within
 *                1e-12 of its scale after 20 steps (the same sums in
 *                another order: a term whose two sides were not mirror
 *                images would differ at first order)
 *   momentum     on: the total momentum is conserved as off conserves it,
 *                and one pair's two accelerations are exact negatives
 *   refusals     on with smoothing = per_particle: SPH_ERR_OPTION at
 *                sph_init, naming both
 *   off          the default; sph_get_option says off
 *   halo_overlap in one process every halo is a periodic image, filled
 *                when its copy begins: on gives off's bits (its pair
 *                walks, in segments with the backend's progress between
 *                them, and its begun copies change nothing), with and
 *                without deterministic, 1 and 2 threads, every term set
 *                (the MPI suite's overlap cases test it over processes)
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "check.h"
#include "base/exact_sum.h"
#include "sph/sph.h"

/* ---- exact sums ----------------------------------------------------------- */

static uint64_t rng_next(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return *s >> 11;
}

/* The digits of parts added as doubles and the result rounded, as
 * domain/sum_set.c does over MPI processes. */
static double merged(exact_sum *parts, int np)
{
    exact_sum all;
    exact_sum_init(&all);
    for (int p = 0; p < np; p++) {
        exact_sum_normalise(&parts[p]);
        for (int k = parts[p].lo; k <= parts[p].hi; k++) {
            double sum = (double)all.d[k] + (double)parts[p].d[k];
            all.d[k] = (int64_t)sum;
        }
        if (parts[p].hi >= parts[p].lo) {
            all.lo = parts[p].lo < all.lo ? parts[p].lo : all.lo;
            all.hi = parts[p].hi > all.hi ? parts[p].hi : all.hi;
        }
    }
    return exact_sum_value(&all);
}

static double sum_of(const double *x, size_t n)
{
    exact_sum s;
    exact_sum_init(&s);
    for (size_t k = 0; k < n; k++)
        exact_sum_add(&s, x[k]);
    return exact_sum_value(&s);
}

static int same(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

static void test_exact_sums(void)
{
    enum { N = 3000 };
    static double x[N], y[N];
    uint64_t seed = 12345;
    /* every magnitude, both signs */
    for (size_t k = 0; k < N; k++) {
        double m = (double)(rng_next(&seed) >> 11) / 9007199254740992.0 + 0.5;
        int e = (int)(rng_next(&seed) % 2040) - 1070;
        x[k] = ldexp(rng_next(&seed) & 1 ? -m : m, e);
    }
    const double ref = sum_of(x, N);
    for (size_t k = 0; k < N; k++)
        y[k] = x[N - 1 - k];
    CHECK(same(sum_of(y, N), ref));
    for (size_t k = N - 1; k > 0; k--) { /* shuffled */
        size_t j = rng_next(&seed) % (k + 1);
        double t = y[k];
        y[k] = y[j];
        y[j] = t;
    }
    CHECK(same(sum_of(y, N), ref));
    exact_sum parts[3];
    for (int p = 0; p < 3; p++)
        exact_sum_init(&parts[p]);
    for (size_t k = 0; k < N; k++)
        exact_sum_add(&parts[rng_next(&seed) % 3], y[k]);
    CHECK(same(merged(parts, 3), ref));

    /* integers and dyadic fractions k 2^-30 whose exact sum passes 2^53: the
     * int64 sum converted once is the correctly rounded result */
    int64_t isum = 0;
    for (size_t k = 0; k < 1000; k++) {
        int64_t v = (int64_t)(rng_next(&seed) >> 12) - ((int64_t)1 << 51);
        isum += v;
        x[k] = (double)v;
        y[k] = ldexp((double)v, -30);
    }
    CHECK(same(sum_of(x, 1000), (double)isum));
    CHECK(same(sum_of(y, 1000), ldexp((double)isum, -30)));
    double tenth[10], big[3] = {1e100, 1.0, -1e100}, zero[2] = {0.3, -0.3};
    for (int k = 0; k < 10; k++)
        tenth[k] = 0.1;
    CHECK(same(sum_of(tenth, 10), 1.0)); /* the plain sum: 0.9999999999999999 */
    CHECK(same(sum_of(big, 3), 1.0));
    CHECK(same(sum_of(zero, 2), 0.0));
    double sub[3] = {4.9406564584124654e-324, 4.9406564584124654e-324, -1e-310};
    CHECK(same(sum_of(sub, 3), 2 * 4.9406564584124654e-324 - 1e-310));
    double neg[3] = {-1.0, -ldexp(1.0, -60), -ldexp(1.0, -120)};
    CHECK(same(sum_of(neg, 3), -1.0 - ldexp(1.0, -60)));
    double inf[2] = {INFINITY, 1.0};
    CHECK(sum_of(inf, 2) == INFINITY);
}

/* ---- simulations ---------------------------------------------------------- */

typedef struct run_opts {
    int dim, side, threads, periodic;
    const char *deterministic;
    double resort_every, skin;
    int terms; /* 0: the defaults; 1, 2: the other term sets; 3: walls (2D) */
    const char *halo_overlap; /* NULL: the default */
} run_opts;

typedef struct state {
    size_t n;
    double *f[64];
    size_t len[64];
    sph_diag diag;
    double p0[3];
} state;

static void set_terms(sph_sim *sim, int terms)
{
    CHECK_OK(sph_set_param(sim, "eta", 1.0));
    CHECK_OK(sph_set_param(sim, "zeta", 0.1));
    CHECK_OK(sph_set_param(sim, "kappa", 5.0));
    if (terms == 1) {
        CHECK_OK(sph_set_option(sim, "density", "summation"));
        CHECK_OK(sph_set_option(sim, "heat_flux", "two_step"));
        CHECK_OK(sph_set_option(sim, "stress", "on"));
        CHECK_OK(sph_set_option(sim, "energy_form", "asymmetric"));
        CHECK_OK(sph_set_param(sim, "av_alpha", 0.5));
        CHECK_OK(sph_set_param(sim, "av_beta", 0.5));
        CHECK_OK(sph_set_param(sim, "xsph", 0.3));
        CHECK_OK(sph_set_param(sim, "artificial_stress", 0.2));
    } else if (terms == 2) {
        CHECK_OK(sph_set_option(sim, "viscosity", "morris"));
        CHECK_OK(sph_set_param(sim, "zeta", 0.0));
        CHECK_OK(sph_set_param(sim, "ac_alpha", 1.0));
        CHECK_OK(sph_set_param(sim, "shifting", 0.05));
    } else if (terms == 3) { /* the block on a floor: no-slip, attracting */
        CHECK_OK(sph_set_param(sim, "wall_a", 1.0));
        CHECK_OK(sph_set_param(sim, "av_alpha", 0.5));
    }
}

/* terms 3: a floor of 3 rows of wall particles under the 2D block of side
 * particles, 3 columns wider on each side; returns their count. */
static size_t floor_walls(int side, double *pos)
{
    size_t nw = 0;
    for (int j = 1; j <= 3; j++)
        for (int i = -3; i < side + 3; i++, nw++) {
            pos[2 * nw] = 0.9 * i;
            pos[2 * nw + 1] = -0.9 * j;
        }
    return nw;
}

static void run(const run_opts *o, int steps, state *st)
{
    const int dim = o->dim, side = o->side;
    size_t n = 1;
    for (int d = 0; d < dim; d++)
        n *= (size_t)side;
    double *pos = malloc(n * (size_t)dim * sizeof *pos), *vel = malloc(n * (size_t)dim * sizeof *vel);
    double *m = malloc(n * sizeof *m), *T = malloc(n * sizeof *T);
    for (size_t i = 0; i < n; i++) {
        size_t r = i;
        for (int d = 0; d < dim; d++) {
            pos[i * (size_t)dim + (size_t)d] = 0.9 * (double)(r % (size_t)side);
            r /= (size_t)side;
            vel[i * (size_t)dim + (size_t)d] = 0.05 * sin(1.3 * (double)i + 2.1 * d);
        }
        m[i] = 1.0;
        T[i] = 0.25 + 0.01 * (double)(i % 7);
    }
    sph_sim *sim;
    CHECK_OK(sph_sim_create(dim, &sim));
    CHECK_OK(sph_set_param(sim, "h", 1.0));
    CHECK_OK(sph_set_param(sim, "dt", 0.01));
    CHECK_OK(sph_set_param(sim, "threads", o->threads));
    CHECK_OK(sph_set_option(sim, "thermostat", "scaling"));
    CHECK_OK(sph_set_param(sim, "thermostat_T", 0.3));
    CHECK_OK(sph_set_param(sim, "thermostat_tau", 0.05));
    CHECK_OK(sph_set_param(sim, "resort_every", o->resort_every > 0 ? o->resort_every : 20));
    CHECK_OK(sph_set_param(sim, "skin", o->skin));
    if (o->deterministic)
        CHECK_OK(sph_set_option(sim, "deterministic", o->deterministic));
    if (o->halo_overlap)
        CHECK_OK(sph_set_option(sim, "halo_overlap", o->halo_overlap));
    set_terms(sim, o->terms);
    if (o->periodic) {
        CHECK_OK(sph_set_option(sim, "periodic", dim == 3 ? "xyz" : "xy"));
        const char *lo[] = {"box_min_x", "box_min_y", "box_min_z"};
        const char *hi[] = {"box_max_x", "box_max_y", "box_max_z"};
        for (int d = 0; d < dim; d++) {
            CHECK_OK(sph_set_param(sim, lo[d], -0.45));
            CHECK_OK(sph_set_param(sim, hi[d], 0.9 * side - 0.45));
        }
    }
    CHECK_OK(sph_add_particles(sim, n, pos, vel, m, T));
    size_t nw = 0;
    if (o->terms == 3) {
        double *wp = malloc(2 * 3 * ((size_t)side + 6) * sizeof *wp);
        nw = floor_walls(side, wp);
        CHECK_OK(sph_add_wall_particles(sim, nw, wp, NULL, m, T));
        free(wp);
    }
    CHECK_OK(sph_init(sim));
    memset(st, 0, sizeof *st);
    st->n = n + nw;
    for (size_t i = 0; i < n; i++)
        for (int d = 0; d < dim; d++)
            st->p0[d] += m[i] * vel[i * (size_t)dim + (size_t)d];
    CHECK_OK(sph_step(sim, steps));
    for (size_t f = 0; f < sph_field_count() && f < 64; f++) {
        const sph_field_info *fi = sph_field_at(f);
        size_t len = st->n * (size_t)(fi->components ? fi->components : dim);
        double *v = malloc(len * sizeof *v);
        if (sph_get_field(sim, fi->name, v, len) == SPH_OK) {
            st->f[f] = v;
            st->len[f] = len;
        } else {
            free(v);
        }
    }
    st->diag.size = sizeof st->diag;
    CHECK_OK(sph_diagnostics(sim, &st->diag));
    sph_sim_destroy(&sim);
    free(pos), free(vel), free(m), free(T);
}

static void state_free(state *st)
{
    for (int f = 0; f < 64; f++)
        free(st->f[f]);
}

/* Every field and diagnostic bit for bit; the count of differing values
 * (the first few printed when verbose). */
static size_t bit_differences(const state *a, const state *b, int verbose)
{
    size_t differ = 0;
    for (size_t f = 0; f < sph_field_count() && f < 64; f++) {
        if ((a->f[f] == NULL) != (b->f[f] == NULL)) {
            differ++;
            continue;
        }
        for (size_t k = 0; a->f[f] && k < a->len[f]; k++)
            if (!same(a->f[f][k], b->f[f][k])) {
                if (verbose && differ < 3)
                    fprintf(stderr, "    %s[%zu]: %.17g vs %.17g\n", sph_field_at(f)->name, k,
                            a->f[f][k], b->f[f][k]);
                differ++;
            }
    }
    const sph_diag *x = &a->diag, *y = &b->diag;
    const double dx[] = {x->kinetic, x->internal, x->momentum[0], x->momentum[1],
                         x->angular_momentum[2], x->mean_temperature, x->max_speed,
                         x->min_pair_distance, x->mean_neighbours, x->dt};
    const double dy[] = {y->kinetic, y->internal, y->momentum[0], y->momentum[1],
                         y->angular_momentum[2], y->mean_temperature, y->max_speed,
                         y->min_pair_distance, y->mean_neighbours, y->dt};
    for (size_t k = 0; k < sizeof dx / sizeof dx[0]; k++)
        differ += !same(dx[k], dy[k]);
    return differ;
}

/* The largest difference of any field relative to the field's scale. */
static double worst_relative(const state *a, const state *b, const char **which)
{
    double worst = 0.0;
    for (size_t f = 0; f < sph_field_count() && f < 64; f++) {
        if (!a->f[f] || !b->f[f])
            continue;
        double scale = 1e-8, diff = 0.0;
        for (size_t k = 0; k < a->len[f]; k++) {
            scale = fmax(scale, fabs(b->f[f][k]));
            diff = fmax(diff, fabs(a->f[f][k] - b->f[f][k]));
        }
        if (diff / scale > worst || isnan(diff)) {
            worst = isnan(diff) ? INFINITY : diff / scale;
            *which = sph_field_at(f)->name;
        }
    }
    return worst;
}

/* The values in which run b differs from run a (20 steps each). */
static size_t runs_differ(const run_opts *a, const run_opts *b, int verbose)
{
    state x, y;
    run(a, 20, &x);
    run(b, 20, &y);
    size_t d = bit_differences(&x, &y, verbose);
    state_free(&x), state_free(&y);
    return d;
}

/* Option on: each variant gives its base run's bits.  Off, the thread
 * count does change them (the check would not see an option that did
 * nothing otherwise). */
static void test_threads_and_order(void)
{
    const run_opts base2 = {2, 40, 1, 0, "on", 0, 0.1, 0, NULL},
                   base3 = {3, 10, 1, 1, "on", 0, 0.1, 0, NULL};
    const run_opts basew = {2, 40, 1, 0, "on", 0, 0.1, 3, NULL};
    struct {
        const char *what;
        const run_opts *base;
        run_opts o;
    } v[] = {{"2D, 1 and 3 threads", &base2, base2},
             {"2D, re-sorted every step", &base2, base2},
             {"2D, skin 0 against Verlet lists", &base2, base2},
             {"3D periodic, 1 and 2 threads", &base3, base3},
             {"2D on wall particles, 1 and 3 threads", &basew, basew},
             {"2D on wall particles, re-sorted every step", &basew, basew}};
    v[0].o.threads = 3;
    v[1].o.resort_every = 1;
    v[2].o.skin = 0.0;
    v[3].o.threads = 2;
    v[4].o.threads = 3;
    v[5].o.resort_every = 1;
    for (size_t k = 0; k < sizeof v / sizeof v[0]; k++) {
        size_t d = runs_differ(v[k].base, &v[k].o, 1);
        CHECK_MSG(d == 0, "on: %s: %zu values differ", v[k].what, d);
    }
    run_opts f = base2, f3 = base2;
    f.deterministic = f3.deterministic = NULL;
    f3.threads = 3;
    CHECK_MSG(runs_differ(&f, &f3, 0) > 0, "off: 1 and 3 threads agree bit for bit");
}

static void test_agreement(void)
{
    for (int terms = 0; terms < 4; terms++) {
        state on, off;
        run_opts o = {2, 30, 1, terms == 2, "on", 0, 0.1, terms, NULL};
        run(&o, 20, &on);
        o.deterministic = "off";
        run(&o, 20, &off);
        const char *which = "";
        double w = worst_relative(&on, &off, &which);
        CHECK_MSG(w <= 1e-12, "terms %d: on and off differ by %g (field %s)", terms, w, which);
        printf("terms %d: on against off, worst field %.2e (%s)\n", terms, w, which);
        /* momentum: the pair sums cancel as off's do (the thermostat
         * and the integration are per particle; with walls the fluid's
         * momentum is not conserved, their reaction is) */
        if (terms == 3) {
            state_free(&on), state_free(&off);
            continue;
        }
        double pon = 0.0, poff = 0.0, scale = 0.0;
        for (int dd = 0; dd < 2; dd++) {
            pon = fmax(pon, fabs(on.diag.momentum[dd] - on.p0[dd]));
            poff = fmax(poff, fabs(off.diag.momentum[dd] - off.p0[dd]));
        }
        scale = (double)on.n * 0.05;
        CHECK_MSG(pon <= 1e-12 * scale, "terms %d: momentum drift %g (off: %g)", terms, pon,
                  poff);
        state_free(&on), state_free(&off);
    }
}

/* Two particles, one pair, every term set: the pair evaluated from each
 * side gives accelerations that are exact negatives (equal masses), as the
 * default engine's one evaluation applied with both signs does. */
static void test_mirror_pair(void)
{
    for (int terms = 0; terms < 3; terms++) {
        double pos[4] = {0.0, 0.0, 0.7, 0.3}, vel[4] = {0.05, -0.02, -0.04, 0.03};
        double m[2] = {1.0, 1.0}, T[2] = {0.25, 0.35}, a[4];
        sph_sim *sim;
        CHECK_OK(sph_sim_create(2, &sim));
        CHECK_OK(sph_set_param(sim, "h", 1.0));
        CHECK_OK(sph_set_param(sim, "dt", 0.001));
        CHECK_OK(sph_set_option(sim, "deterministic", "on"));
        set_terms(sim, terms);
        CHECK_OK(sph_add_particles(sim, 2, pos, vel, m, T));
        CHECK_OK(sph_init(sim));
        CHECK_OK(sph_step(sim, 1));
        CHECK_OK(sph_get_field(sim, "acceleration", a, 4));
        CHECK_MSG(same(a[0], -a[2]) && same(a[1], -a[3]),
                  "terms %d: a_0 = (%.17g, %.17g), a_1 = (%.17g, %.17g)", terms, a[0], a[1],
                  a[2], a[3]);
        sph_sim_destroy(&sim);
    }
}

static void test_refusals(void)
{
    double pos[8] = {0, 0, 1, 0, 0, 1, 1, 1}, m[4] = {1, 1, 1, 1}, T[4] = {0.3, 0.3, 0.3, 0.3};
    sph_sim *sim;
    char buf[16];
    CHECK_OK(sph_sim_create(2, &sim));
    CHECK_OK(sph_get_option(sim, "deterministic", buf, sizeof buf));
    CHECK(strcmp(buf, "off") == 0);
    CHECK(sph_set_option(sim, "deterministic", "yes") == SPH_ERR_OPTION);
    CHECK(strstr(sph_last_error(sim), "off, on") != NULL);
    CHECK_OK(sph_set_param(sim, "h", 1.0));
    CHECK_OK(sph_set_option(sim, "deterministic", "on"));
    CHECK_OK(sph_set_option(sim, "density", "summation"));
    CHECK_OK(sph_set_option(sim, "smoothing", "per_particle"));
    CHECK_OK(sph_add_particles(sim, 4, pos, NULL, m, T));
    CHECK(sph_init(sim) == SPH_ERR_OPTION);
    CHECK(strstr(sph_last_error(sim), "'deterministic'") != NULL &&
          strstr(sph_last_error(sim), "'smoothing'") != NULL);
    sph_sim_destroy(&sim);

    /* fixed once sph_init has run (its checks are made there) */
    CHECK_OK(sph_sim_create(2, &sim));
    CHECK_OK(sph_set_param(sim, "h", 1.0));
    CHECK_OK(sph_add_particles(sim, 4, pos, NULL, m, T));
    CHECK_OK(sph_init(sim));
    CHECK(sph_set_option(sim, "deterministic", "on") == SPH_ERR_STATE);
    sph_sim_destroy(&sim);
}

static void test_halo_overlap(void)
{
    const run_opts base[] = {{2, 40, 1, 0, NULL, 0, 0.1, 0, NULL},
                             {2, 40, 2, 1, NULL, 0, 0.1, 1, NULL},
                             {2, 40, 1, 1, "on", 0, 0.1, 2, NULL},
                             {3, 10, 2, 1, "on", 0, 0.1, 1, NULL},
                             {3, 10, 1, 0, NULL, 0, 0.0, 2, NULL}};
    for (size_t k = 0; k < sizeof base / sizeof base[0]; k++) {
        run_opts on = base[k];
        on.halo_overlap = "on";
        size_t d = runs_differ(&base[k], &on, 1);
        CHECK_MSG(d == 0, "halo_overlap on against off, variant %zu: %zu values differ", k, d);
    }
    sph_sim *sim;
    char buf[16];
    CHECK_OK(sph_sim_create(2, &sim));
    CHECK_OK(sph_get_option(sim, "halo_overlap", buf, sizeof buf));
    CHECK(strcmp(buf, "off") == 0);
    sph_sim_destroy(&sim);
}

int main(void)
{
    test_exact_sums();
    test_refusals();
    test_threads_and_order();
    test_agreement();
    test_mirror_pair();
    test_halo_overlap();
    return check_summary();
}
