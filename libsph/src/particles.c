/*
 * particles.c - structure-of-arrays particle storage: growth, the locality
 * re-sort (a permutation of owned particles), the last-good-state backup and
 * sph_add_particles.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "parallel.h"
#include "sim.h"

/* Every double array of particle_arrays, for growth and freeing. */
static int double_arrays(particle_arrays *pa, double **out[], int max)
{
    int n = 0;
    for (int d = 0; d < 3; d++) {
        out[n++] = &pa->x[d];
        out[n++] = &pa->v[d];
        out[n++] = &pa->a[d];
        out[n++] = &pa->q[d];
        out[n++] = &pa->xs[d];
    }
    double **scalars[] = {&pa->m, &pa->rho, &pa->rhoH, &pa->drho, &pa->e, &pa->de,
                          &pa->T, &pa->p, &pa->pc, &pa->cs, &pa->wsum, &pa->nnb, &pa->R,
                          &pa->pcr};
    for (size_t k = 0; k < sizeof scalars / sizeof scalars[0]; k++)
        out[n++] = scalars[k];
    for (int k = 0; k < 9; k++)
        out[n++] = &pa->S[k];
    (void)max;
    return n;
}

#define MAX_ARRAYS 40

int particles_reserve(sph_sim *sim, size_t cap)
{
    particle_arrays *pa = &sim->pa;
    if (cap <= pa->cap)
        return SPH_OK;
    if (cap > ((size_t)-1) / (16 * sizeof(double)))
        return sim_fail(sim, SPH_ERR_NOMEM, "cannot hold %zu particles", cap);
    double **arr[MAX_ARRAYS];
    int na = double_arrays(pa, arr, MAX_ARRAYS);
    for (int k = 0; k < na; k++) {
        double *p = realloc(*arr[k], cap * sizeof(double));
        if (!p)
            return sim_fail(sim, SPH_ERR_NOMEM, "out of memory for %zu particles", cap);
        /* zero the new tail so no field is ever read uninitialised */
        memset(p + pa->cap, 0, (cap - pa->cap) * sizeof(double));
        *arr[k] = p;
    }
    int64_t *id = realloc(pa->id, cap * sizeof *id);
    if (!id)
        return sim_fail(sim, SPH_ERR_NOMEM, "out of memory for %zu particles", cap);
    memset(id + pa->cap, 0, (cap - pa->cap) * sizeof *id);
    pa->id = id;
    pa->cap = cap;
    return SPH_OK;
}

void particles_free(particle_arrays *pa)
{
    double **arr[MAX_ARRAYS];
    int na = double_arrays(pa, arr, MAX_ARRAYS);
    for (int k = 0; k < na; k++)
        free(*arr[k]);
    free(pa->id);
    memset(pa, 0, sizeof *pa);
}

/* ---- last good state ---------------------------------------------------- */

static int backup_arrays(state_backup *b, double **out[])
{
    int n = 0;
    for (int d = 0; d < 3; d++) {
        out[n++] = &b->x[d];
        out[n++] = &b->v[d];
        out[n++] = &b->a[d];
        out[n++] = &b->xs[d];
    }
    out[n++] = &b->rho;
    out[n++] = &b->drho;
    out[n++] = &b->e;
    out[n++] = &b->de;
    out[n++] = &b->rhoH;
    return n;
}

static int backup_reserve(sph_sim *sim, size_t cap)
{
    state_backup *b = &sim->backup;
    if (cap <= b->cap)
        return SPH_OK;
    double **arr[24];
    int na = backup_arrays(b, arr);
    for (int k = 0; k < na; k++) {
        double *p = realloc(*arr[k], cap * sizeof(double));
        if (!p)
            return sim_fail(sim, SPH_ERR_NOMEM, "out of memory for the state backup");
        *arr[k] = p;
    }
    int64_t *id = realloc(b->id, cap * sizeof *id);
    if (!id)
        return sim_fail(sim, SPH_ERR_NOMEM, "out of memory for the state backup");
    b->id = id;
    b->cap = cap;
    return SPH_OK;
}

void backup_free(state_backup *b)
{
    double **arr[24];
    int na = backup_arrays(b, arr);
    for (int k = 0; k < na; k++)
        free(*arr[k]);
    free(b->id);
    memset(b, 0, sizeof *b);
}

/* The state an integrator step starts from: the backup pairs with the live
 * arrays one to one (same order as backup_arrays). */
static int state_arrays(particle_arrays *pa, double *out[])
{
    int n = 0;
    for (int d = 0; d < 3; d++) {
        out[n++] = pa->x[d];
        out[n++] = pa->v[d];
        out[n++] = pa->a[d];
        out[n++] = pa->xs[d];
    }
    out[n++] = pa->rho;
    out[n++] = pa->drho;
    out[n++] = pa->e;
    out[n++] = pa->de;
    out[n++] = pa->rhoH;
    return n;
}

int backup_save(sph_sim *sim)
{
    size_t n = sim->n_owned;
    int rc = backup_reserve(sim, n > 0 ? n : 1);
    if (rc)
        return rc;
    double **dst[24];
    double *src[24], *to[24];
    int na = backup_arrays(&sim->backup, dst);
    state_arrays(&sim->pa, src);
    for (int k = 0; k < na; k++)
        to[k] = *dst[k];
    parallel_copy(sim, to, src, na, n);
    memcpy(sim->backup.id, sim->pa.id, n * sizeof(int64_t));
    sim->backup.time = sim->time;
    sim->backup.dt = sim->dt;
    sim->backup.step = sim->step;
    return SPH_OK;
}

void backup_restore(sph_sim *sim)
{
    size_t n = sim->n_owned;
    double **src[24];
    double *dst[24], *from[24];
    int na = backup_arrays(&sim->backup, src);
    state_arrays(&sim->pa, dst);
    for (int k = 0; k < na; k++)
        from[k] = *src[k];
    parallel_copy(sim, dst, from, na, n);
    memcpy(sim->pa.id, sim->backup.id, n * sizeof(int64_t));
    sim->time = sim->backup.time;
    sim->dt = sim->backup.dt;
    sim->step = sim->backup.step;
}

/* ---- locality re-sort --------------------------------------------------- */

int particles_permute(sph_sim *sim, const size_t *perm)
{
    size_t n = sim->n_owned;
    int rc = backup_reserve(sim, n > 0 ? n : 1);
    if (rc)
        return rc;
    double *scratch = sim->backup.rho; /* any n-double scratch array */
    double **arr[MAX_ARRAYS];
    int na = double_arrays(&sim->pa, arr, MAX_ARRAYS);
    for (int k = 0; k < na; k++) {
        double *a = *arr[k];
        PARALLEL_FOR(sim, n)
        for (size_t i = 0; i < n; i++)
            scratch[i] = a[perm[i]];
        parallel_copy(sim, &a, &scratch, 1, n);
    }
    int64_t *ids = sim->backup.id;
    for (size_t i = 0; i < n; i++)
        ids[i] = sim->pa.id[perm[i]];
    memcpy(sim->pa.id, ids, n * sizeof(int64_t));
    return SPH_OK;
}

/* ---- input -------------------------------------------------------------- */

static int check_finite(sph_sim *sim, const char *what, const double *v, size_t n)
{
    for (size_t k = 0; k < n; k++)
        if (!isfinite(v[k]))
            return sim_fail(sim, SPH_ERR_PARTICLES, "%s value %zu is %g (must be finite)", what,
                            k, v[k]);
    return SPH_OK;
}

static int check_positive(sph_sim *sim, const char *what, const double *v, size_t n)
{
    for (size_t k = 0; k < n; k++)
        if (!(v[k] > 0.0) || !isfinite(v[k]))
            return sim_fail(sim, SPH_ERR_PARTICLES, "%s of particle %zu is %g (must be > 0 and finite)",
                            what, k, v[k]);
    return SPH_OK;
}

/* Exact duplicates among the existing and the new positions: sort all
 * points lexicographically (O(N log N), once per call) and compare
 * neighbours in that order. */
typedef struct point_ref {
    double x[3];
    int64_t id;
} point_ref;

static int cmp_point(const void *pa, const void *pb)
{
    const point_ref *a = pa, *b = pb;
    for (int d = 0; d < 3; d++) {
        if (a->x[d] < b->x[d]) return -1;
        if (a->x[d] > b->x[d]) return 1;
    }
    return (a->id > b->id) - (a->id < b->id);
}

static int check_coincident(sph_sim *sim, size_t n, const double *pos)
{
    const size_t dim = (size_t)sim->dim, old = sim->n_owned, total = old + n;
    point_ref *pts = malloc(total * sizeof *pts);
    if (!pts)
        return sim_fail(sim, SPH_ERR_NOMEM, "out of memory checking %zu positions", total);
    for (size_t i = 0; i < total; i++) {
        for (size_t d = 0; d < 3; d++)
            pts[i].x[d] = d >= dim ? 0.0 : i < old ? sim->pa.x[d][i] : pos[(i - old) * dim + d];
        pts[i].id = i < old ? sim->pa.id[i] : (int64_t)i;
    }
    qsort(pts, total, sizeof *pts, cmp_point);
    int rc = SPH_OK;
    for (size_t k = 1; k < total && rc == SPH_OK; k++)
        if (pts[k].x[0] == pts[k - 1].x[0] && pts[k].x[1] == pts[k - 1].x[1] &&
            pts[k].x[2] == pts[k - 1].x[2])
            rc = sim_fail(sim, SPH_ERR_PARTICLES,
                          "particles %lld and %lld coincide (same position); nothing was added",
                          (long long)pts[k - 1].id, (long long)pts[k].id);
    free(pts);
    return rc;
}

SPH_API int sph_add_particles(sph_sim *sim, size_t n, const double *pos,
                              const double *vel, const double *mass,
                              const double *temperature)
{
    int rc = sim_check_usable(sim);
    if (rc)
        return rc;
    if (sim->initialised)
        return sim_fail(sim, SPH_ERR_STATE, "sph_add_particles: not allowed after sph_init");
    if (n == 0)
        return SPH_OK;
    if (!pos || !mass || !temperature)
        return sim_fail(sim, SPH_ERR_NULL,
                        "sph_add_particles: pos, mass and temperature must not be NULL");
    const size_t dim = (size_t)sim->dim;
    if (n > ((size_t)1 << 40))
        return sim_fail(sim, SPH_ERR_PARTICLES, "sph_add_particles: n = %zu exceeds 2^40", n);
    if ((rc = check_finite(sim, "position", pos, n * dim)) ||
        (vel && (rc = check_finite(sim, "velocity", vel, n * dim))) ||
        (rc = check_positive(sim, "mass", mass, n)) ||
        (rc = check_positive(sim, "temperature", temperature, n)))
        return rc;
    if ((rc = check_coincident(sim, n, pos)))
        return rc;
    size_t first = sim->n_owned;
    rc = particles_reserve(sim, first + n);
    if (rc)
        return rc;
    particle_arrays *pa = &sim->pa;
    for (size_t k = 0; k < n; k++) {
        size_t i = first + k;
        for (size_t d = 0; d < 3; d++) {
            pa->x[d][i] = d < dim ? pos[k * dim + d] : 0.0;
            pa->v[d][i] = (d < dim && vel) ? vel[k * dim + d] : 0.0;
        }
        pa->m[i] = mass[k];
        pa->T[i] = temperature[k];
        pa->rho[i] = 0.0; /* 0: computed by summation at sph_init */
        pa->id[i] = (int64_t)i;
    }
    sim->n_owned = sim->n_total = first + n;
    sim_clear_error(sim);
    return SPH_OK;
}

SPH_API size_t sph_count(const sph_sim *sim)
{
    return sim ? sim->n_owned : 0;
}

/* ---- thread accumulation copies ----------------------------------------- */

int thread_buffers_reserve(sph_sim *sim, int nthreads)
{
    if (nthreads > SPH_MAX_THREADS)
        return SPH_ERR_RANGE;
    size_t len = SPH_PASS_MAX_FIELDS * (sim->n_owned > 0 ? sim->n_owned : 1);
    if (len > sim->thread_buf_len)
        thread_buffers_free(sim);
    for (int t = sim->thread_buf_count; t < nthreads - 1; t++) {
        sim->thread_buf[t] = malloc(len * sizeof(double));
        if (!sim->thread_buf[t])
            return SPH_ERR_NOMEM;
        sim->thread_buf_count = t + 1;
        sim->thread_buf_len = len;
    }
    return SPH_OK;
}

void thread_buffers_free(sph_sim *sim)
{
    for (int t = 0; t < sim->thread_buf_count; t++)
        free(sim->thread_buf[t]);
    sim->thread_buf_count = 0;
    sim->thread_buf_len = 0;
}
