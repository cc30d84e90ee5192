/*
 * pass_pairs.h - the pair bodies of the pass engine (passes.c): one pair of
 * the density pass, the flushes of a particle's sums, and the chunked
 * walks of the gradient and force passes over a pair list.  Shared by the
 * engine's two drivers: passes.c (half lists, each pair applied to both
 * particles) and passes_ordered.c (option deterministic: full lists in
 * partner-id order, each pair evaluated from both sides, each side keeping
 * its own contribution).  The compile-time flag gather selects the latter:
 * the partner j never gets the mirror term (aj = 0).
 */
#ifndef SPH_PASS_PAIRS_H
#define SPH_PASS_PAIRS_H

#include <math.h>
#include <string.h>
#include "physics/pass_ctx.h"
#include "physics/terms.h"
#include "physics/verlet.h"
#include "domain/backend.h"

/* ---- the pair bodies ------------------------------------------------------ */

PAIR_INLINE double pair_r2(const pass_ctx *c, size_t i, size_t j, double dx[3], const int dim)
{
    double r2 = 0.0;
    for (int d = 0; d < dim; d++) {
        dx[d] = c->pa->x[d][i] - c->pa->x[d][j];
        r2 += dx[d] * dx[d];
    }
    return r2;
}

PAIR_INLINE void pair_list_push(pass_ctx *c, pair_list *l, size_t i, size_t j)
{
    if (l->n == l->cap && pair_list_reserve(l, 1)) {
        c->list_failed = 1;
        return;
    }
    l->ij[2 * l->n] = (uint32_t)i;
    l->ij[2 * l->n + 1] = (uint32_t)j;
    l->n++;
}

#define CALL_DENSITY(T) \
    if (T##_on(c)) T##_density(c, i, j, aj, r2, k, si);
#define CALL_GRADIENT(T) \
    if (T##_on(c)) T##_gradient(c, &p, si, dim);

/* A pair closer than the longest interaction radius, at squared distance
 * r2, its kernels k: record it and add its density-pass terms (gather: to
 * i's side only). */
PAIR_INLINE void density_pair(pass_ctx *c, size_t i, size_t j, double r2,
                              const pair_kernels *k, i_sums *si, const int dim,
                              const int gather)
{
    if (r2 < c->min_r2) {
        c->min_r2 = r2;
        c->min_i = i;
        c->min_j = j;
    }
    /* gather (option deterministic): whole rows change lists, in
     * passes_ordered.c, so that no particle's sum changes order */
    const int rem = !gather && (i >= c->n_local || j >= c->n_local);
    pair_list_push(c, r2 < c->r2h ? (rem ? c->list_rem : c->list) : (rem ? c->far_rem : c->far),
                   i, j);
    const int aj = !gather && j < c->no;
    const double r = k->r;
    DENSITY_TERMS(CALL_DENSITY)
    if (r2 < c->r2h) {
        si->nnb += 1.0;
        if (aj) c->o.nnb[j] += 1.0;
        if (c->fused_continuity && r2 > 0.0) {
            pair_geom p;
            p.i = i;
            p.j = j;
            p.aj = aj;
            p.r2 = pair_r2(c, i, j, p.dx, dim);
            p.r = r;
            /* near_geometry, with the kernel the engine computed already */
            p.w = k->w;
            p.dw = k->dw;
            p.f = p.dw / p.r;
            for (int d = 0; d < dim; d++) {
                p.g[d] = p.f * p.dx[d];
                p.du[d] = c->pa->v[d][i] - c->pa->v[d][j];
            }
            FUSED_TERMS(CALL_GRADIENT)
        }
    }
}

#define CALL_DENSITY_FLUSH(T) \
    if (T##_on(c)) T##_density_flush(c, i, si);
#define CALL_GRADIENT_FLUSH(T) \
    if (T##_on(c)) T##_gradient_flush(c, i, si, dim);

/* i's density-pass sums into its arrays (owned i only). */
PAIR_INLINE void density_flush(pass_ctx *c, size_t i, const i_sums *si, const int dim)
{
    if (i >= c->no)
        return;
    c->o.nnb[i] += si->nnb;
    DENSITY_TERMS(CALL_DENSITY_FLUSH)
    if (c->fused_continuity) {
        FUSED_TERMS(CALL_GRADIENT_FLUSH)
    }
}

PAIR_INLINE void gradient_flush(pass_ctx *c, size_t i, const i_sums *si, const int dim)
{
    if (i >= c->no)
        return;
    GRADIENT_TERMS(CALL_GRADIENT_FLUSH)
}

#define CALL_FORCE(T, ROLE) \
    if (T##_on(c)) T##_##ROLE(c, &p, &fs, dim);
#define CALL_FLUX(T) CALL_FORCE(T, flux)
#define CALL_HEAT(T) CALL_FORCE(T, heat)
#define CALL_LONG(T) CALL_FORCE(T, long)
#define CALL_PAIR_FORCE(T) CALL_FORCE(T, pair_force)

PAIR_INLINE void force_flush(pass_ctx *c, size_t i, const i_sums *si, const int dim)
{
    if (i >= c->no)
        return;
    for (int d = 0; d < dim; d++)
        c->o.a[d][i] += si->a[d];
    c->o.de[i] += si->de;
}

/* The list passes work on chunks of up to PAIR_CHUNK consecutive pairs of
 * their list in two stages (docs/method.md §7.5): first the geometry of
 * every pair (dx, r, the kernel, g, du) in a loop without branches that the
 * compiler vectorises across the pairs, into per-pair slots; then, pair by
 * pair in the list's order, the terms, which read the slots.  Every pair's
 * arithmetic is the same as in a one-pair-at-a-time loop (no contraction:
 * ISO C mode) and the sums are added in the same order, so the results are
 * bit for bit those of a scalar loop. */
#define PAIR_CHUNK 32

typedef struct geom_slots {
    double r2[PAIR_CHUNK], r[PAIR_CHUNK], w[PAIR_CHUNK], dw[PAIR_CHUNK], f[PAIR_CHUNK];
    double fH[PAIR_CHUNK];
    double dx[3][PAIR_CHUNK], g[3][PAIR_CHUNK], du[3][PAIR_CHUNK];
} geom_slots;

/* The slots of pairs (ij[2 (k0 + q)], ij[2 (k0 + q) + 1]), q < m.  near:
 * the kernel at h too; with_H: W_H' / r (compile-time constants).  A
 * coincident pair (r2 = 0, which every pass skips) gets r = 1 in its slot,
 * so the loop has no exit. */
PAIR_INLINE void geometry_chunk(const pass_ctx *c, const uint32_t *ij, size_t k0, size_t m,
                                geom_slots *s, const int dim, const int near,
                                const int with_H)
{
    const particle_arrays *pa = c->pa;
    SPH_SIMD
    for (size_t q = 0; q < m; q++) {
        const size_t i = ij[2 * (k0 + q)], j = ij[2 * (k0 + q) + 1];
        double r2 = 0.0, dx[3];
        for (int d = 0; d < dim; d++) {
            dx[d] = pa->x[d][i] - pa->x[d][j];
            r2 += dx[d] * dx[d];
        }
        const double r = sqrt(r2 == 0.0 ? 1.0 : r2);
        s->r2[q] = r2;
        s->r[q] = r;
        for (int d = 0; d < dim; d++) {
            s->dx[d][q] = dx[d];
            s->du[d][q] = pa->v[d][i] - pa->v[d][j];
        }
        if (near) {
            double w, dw;
            kernel_sampled_eval(c->wh, r, &w, &dw);
            const double f = dw / r;
            s->w[q] = w;
            s->dw[q] = dw;
            s->f[q] = f;
            for (int d = 0; d < dim; d++)
                s->g[d][q] = f * dx[d];
        }
        if (with_H) {
            double wH, dwH;
            kernel_sampled_eval(c->wH, r, &wH, &dwH);
            s->fH[q] = dwH / r;
        }
    }
}

/* Pair q of the slots as the terms see it. */
PAIR_INLINE void slot_pair(const pass_ctx *c, const geom_slots *s, size_t q, size_t i,
                           size_t j, pair_geom *p, const int dim, const int near,
                           const int with_H, const int gather)
{
    p->i = i;
    p->j = j;
    p->aj = !gather && j < c->no;
    p->r2 = s->r2[q];
    p->r = s->r[q];
    for (int d = 0; d < dim; d++) {
        p->dx[d] = s->dx[d][q];
        p->du[d] = s->du[d][q];
    }
    if (near) {
        p->w = s->w[q];
        p->dw = s->dw[q];
        p->f = s->f[q];
        for (int d = 0; d < dim; d++)
            p->g[d] = s->g[d][q];
    }
    p->fH = with_H ? s->fH[q] : 0.0;
}

/* One pair of the force pass.  near: from the near list (r < r_h), else
 * from the far list (r_h <= r < r_H: the long terms only). */
PAIR_INLINE void force_pair(pass_ctx *c, const pair_geom *pg, i_sums *si, const int dim,
                            const int near)
{
    const particle_arrays *pa = c->pa;
    const pair_geom p = *pg;
    const size_t i = p.i, j = p.j;
    const double mi = pa->m[i], mj = pa->m[j];
    force_sums fs = {{0, 0, 0}, {0, 0, 0}, 0.0, 0.0};
    if (near) {
        FLUX_TERMS(CALL_FLUX)
        double tu = 0.0;
        for (int k = 0; k < dim; k++) {
            fs.acc[k] += fs.flux[k];
            tu += p.du[k] * fs.flux[k];
        }
        fs.work -= 0.5 * tu;
        HEAT_TERMS(CALL_HEAT)
    }
    LONG_TERMS(CALL_LONG)
    PAIR_FORCE_TERMS(CALL_PAIR_FORCE)
    /* a gets +m_b acc, b gets -m_a acc (grad_b W_ba = -g); the energy term is
     * symmetric in a and b */
    for (int d = 0; d < dim; d++)
        si->a[d] += mj * fs.acc[d];
    si->de += mj * (fs.work + fs.heat);
    if (p.aj) {
        for (int d = 0; d < dim; d++)
            c->o.a[d][j] -= mi * fs.acc[d];
        c->o.de[j] += mi * (fs.work - fs.heat);
    }
}

PAIR_INLINE void list_flush(pass_ctx *c, size_t i, const i_sums *si, const int dim,
                            const pass_kind kind)
{
    if (kind == PASS_GRADIENT)
        gradient_flush(c, i, si, dim);
    else
        force_flush(c, i, si, dim);
}

/* A list pass (kind: gradient or force; near: the near list) over pairs
 * k0 .. k0 + PAIR_CHUNK - 1 of l (fewer at its end): the geometry of the
 * chunk, then each pair's terms in the list's order.  The pairs of one i
 * come in a row (the density pass records them so): i's sums (*si) are
 * flushed once when its row ends, *cur the i of the open row. */
PAIR_INLINE void list_chunk_H(pass_ctx *c, const pair_list *l, size_t k0, size_t *cur,
                              i_sums *si, const int dim, const pass_kind kind, const int near,
                              const int with_H, const int gather)
{
    const uint32_t *ij = l->ij;
    const size_t m = k0 + PAIR_CHUNK < l->n ? PAIR_CHUNK : l->n - k0;
    geom_slots s;
    geometry_chunk(c, ij, k0, m, &s, dim, near, with_H);
    for (size_t q = 0; q < m; q++) {
        const size_t i = ij[2 * (k0 + q)];
        if (i != *cur) {
            list_flush(c, *cur, si, dim, kind);
            memset(si, 0, sizeof *si);
            *cur = i;
        }
        if (s.r2[q] == 0.0)
            continue;
        pair_geom p;
        slot_pair(c, &s, q, i, ij[2 * (k0 + q) + 1], &p, dim, near, with_H, gather);
        if (kind == PASS_GRADIENT) {
            GRADIENT_TERMS(CALL_GRADIENT)
        } else {
            force_pair(c, &p, si, dim, near);
        }
    }
}

/* The whole list, chunk by chunk.  (A private context copy, as in
 * density_share: these passes change nothing in it but arrays it points
 * to.) */
PAIR_INLINE void list_walk(pass_ctx *shared, const pair_list *l, const int dim,
                           const pass_kind kind, const int near, const int gather)
{
    pass_ctx local = *shared, *c = &local;
    if (l->n == 0)
        return;
    /* the force pass's cohesion reads W_H' / r, computed with the geometry */
    const int with_H = kind == PASS_FORCE && c->cohesive;
    size_t cur = l->ij[0];
    i_sums si = {0};
    for (size_t k0 = 0; k0 < l->n; k0 += PAIR_CHUNK) {
        if (with_H)
            list_chunk_H(c, l, k0, &cur, &si, dim, kind, near, 1, gather);
        else
            list_chunk_H(c, l, k0, &cur, &si, dim, kind, near, 0, gather);
    }
    list_flush(c, cur, &si, dim, kind);
}

/* r and the kernels of m pairs at r2[q] in a vector loop (with_H: W(r, H)
 * too, a compile-time constant). */
PAIR_INLINE void pair_kernels_chunk(const pass_ctx *c, const double *r2, size_t m,
                                    pair_kernels *k, const int with_H)
{
    SPH_SIMD
    for (size_t q = 0; q < m; q++) {
        const double r = sqrt(r2[q]);
        double w, dw;
        kernel_sampled_eval(c->wh, r, &w, &dw);
        k[q].r = r;
        k[q].w = w;
        k[q].dw = dw;
        k[q].wH = with_H ? kernel_sampled_w(c->wH, r) : 0.0;
    }
}


/* The nine list passes of one gather flag (gradient, force on the near
 * pairs, force on the far pairs; dim 1 to 3), compiled for each x86-64
 * level, and their tables by dim - 1: P##gradient, P##force, P##force_far. */
typedef void (*list_pass)(pass_ctx *, const pair_list *);

/* Pairs between two calls of the backend's halo_progress. */
#define WALK_SEGMENT 1024

/* fn over list l; with progress (a simulation whose halo copy is under
 * way, option halo_overlap) in segments of about WALK_SEGMENT pairs, each
 * cut where a particle's row of pairs ends, with halo_progress between
 * them.  A walk flushes a row's sums where its row ends, so the segments
 * change no bit of any sum. */
static inline void passes_walk_local(pass_ctx *c, const pair_list *l, list_pass fn,
                                     sph_sim *progress)
{
    if (!progress) {
        fn(c, l);
        return;
    }
    const uint32_t *ij = l->ij;
    for (size_t k0 = 0; k0 < l->n;) {
        size_t k1 = k0 + WALK_SEGMENT < l->n ? k0 + WALK_SEGMENT : l->n;
        while (k1 < l->n && ij[2 * k1] == ij[2 * (k1 - 1)])
            k1++;
        const pair_list seg = {(uint32_t *)(ij + 2 * k0), k1 - k0, 0};
        fn(c, &seg);
        progress->backend->halo_progress(progress);
        k0 = k1;
    }
}
#define DEFINE_LIST_PASS(NAME, KIND, DIM, NEAR, GATHER)                 \
    SPH_PAIR_CLONES static void NAME(pass_ctx *c, const pair_list *l) \
    {                                                                   \
        list_walk(c, l, DIM, KIND, NEAR, GATHER);                       \
    }
#define DEFINE_LIST_PASSES(P, GATHER)                                               \
    DEFINE_LIST_PASS(P##gradient_1, PASS_GRADIENT, 1, 1, GATHER)                    \
    DEFINE_LIST_PASS(P##gradient_2, PASS_GRADIENT, 2, 1, GATHER)                    \
    DEFINE_LIST_PASS(P##gradient_3, PASS_GRADIENT, 3, 1, GATHER)                    \
    DEFINE_LIST_PASS(P##force_1, PASS_FORCE, 1, 1, GATHER)                          \
    DEFINE_LIST_PASS(P##force_2, PASS_FORCE, 2, 1, GATHER)                          \
    DEFINE_LIST_PASS(P##force_3, PASS_FORCE, 3, 1, GATHER)                          \
    DEFINE_LIST_PASS(P##force_far_1, PASS_FORCE, 1, 0, GATHER)                      \
    DEFINE_LIST_PASS(P##force_far_2, PASS_FORCE, 2, 0, GATHER)                      \
    DEFINE_LIST_PASS(P##force_far_3, PASS_FORCE, 3, 0, GATHER)                      \
    static const list_pass P##gradient[3] = {P##gradient_1, P##gradient_2, P##gradient_3}; \
    static const list_pass P##force[3] = {P##force_1, P##force_2, P##force_3};          \
    static const list_pass P##force_far[3] = {P##force_far_1, P##force_far_2, P##force_far_3};

#endif
