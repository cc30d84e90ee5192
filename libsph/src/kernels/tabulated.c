/*
 * tabulated.c - a kernel given by samples of f(R) on a uniform grid
 * (sph_kernel_tabulated_new), for users who have a kernel as numbers, not
 * as C functions (pysph_front.register_kernel).  Not a built-in table: it
 * is made at run time, so this file defines no registry entry.
 *
 * Interpolation: the not-a-knot cubic spline through the samples
 * y_i = f(i step), i = 0..N.  With M_i = step^2 f''(R_i), the interior
 * conditions are M_{i-1} + 4 M_i + M_{i+1} = 6 (y_{i-1} - 2 y_i + y_{i+1}),
 * and not-a-knot (f''' continuous across R_1 and R_{N-1}) gives
 * M_0 = 2 M_1 - M_2, M_N = 2 M_{N-1} - M_{N-2}.  On a uniform grid these
 * turn the first and last interior equations into 6 M_1 = r_1 and
 * 6 M_{N-1} = r_{N-1}, and the rest is a (1, 4, 1) tridiagonal system,
 * solved by the Thomas algorithm (diagonally dominant: no pivoting).
 * Not-a-knot needs no end derivatives, so it suits both bell-shaped kernels
 * (f'(0) = 0) and peaked ones (hyperbolic: f'(0) = -6), and it reproduces a
 * C2 piecewise cubic with breakpoints on the grid exactly (cubic_spline,
 * hyperbolic).  Natural end conditions (f'' = 0), GSL's cspline, would not:
 * cubic_spline has f''(0) = -3.
 *
 * Normalisation: the integrals int_0^s f(R) R^(d-1) dR of the spline are
 * computed exactly piece by piece (a polynomial times a monomial; summed
 * with Neumaier compensation), so norm[] makes the interpolated kernel
 * integrate to 1 to round-off.  No GSL call here: nothing can reach GSL's
 * error handler (docs/architecture.md, convention 7).
 *
 * Evaluation is a piece lookup and a Horner cubic through the version-2
 * context slots (the table reaches its data through `user`); libsph
 * samples it once per simulation like any kernel (kernel_sampled.c).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph/sph.h"
#include "sph/sph_plugin.h"
#include "kernels/kernel_registry.h"
#include "base/message.h"

#define PI 3.14159265358979323846

typedef struct tabulated_data {
    double support;
    double step;         /* support / nint                                */
    double inv_step;
    size_t nint;         /* intervals: nsamples - 1                       */
    double *coef;        /* 4 * nint: c0 + c1 t + c2 t^2 + c3 t^3, t in [0, 1] */
    char *name;
    char description[160];
} tabulated_data;

/* The table first, so the pointer handed out is the allocation. */
typedef struct tabulated {
    sph_kernel_type table;
    tabulated_data data;
} tabulated;


/* ---- evaluation ------------------------------------------------------------ */

/* The piece holding R and t in [0, 1] on it, or NULL for R outside
 * [0, support) (NaN included). */
static const double *piece(const sph_kernel_type *self, double R, double *t)
{
    const tabulated_data *d = self->user;
    double x;
    size_t i;
    if (!(R >= 0.0) || !(R < d->support))
        return NULL;
    x = R * d->inv_step;
    i = (size_t)x;
    if (i >= d->nint)      /* R just below the support, rounded up */
        i = d->nint - 1;
    *t = x - (double)i;
    return d->coef + 4 * i;
}

/* f, f', f'': 0 for R >= support, NaN for R < 0 or NaN (not a distance) */
static double tabulated_f(const sph_kernel_type *self, double R)
{
    double t;
    const double *c = piece(self, R, &t);
    if (!c)
        return R >= 0.0 ? 0.0 : NAN;
    return c[0] + t * (c[1] + t * (c[2] + t * c[3]));
}

static double tabulated_df(const sph_kernel_type *self, double R)
{
    const tabulated_data *d = self->user;
    double t;
    const double *c = piece(self, R, &t);
    if (!c)
        return R >= 0.0 ? 0.0 : NAN;
    return (c[1] + t * (2.0 * c[2] + t * 3.0 * c[3])) * d->inv_step;
}

static double tabulated_d2f(const sph_kernel_type *self, double R)
{
    const tabulated_data *d = self->user;
    double t;
    const double *c = piece(self, R, &t);
    if (!c)
        return R >= 0.0 ? 0.0 : NAN;
    return (2.0 * c[2] + 6.0 * t * c[3]) * d->inv_step * d->inv_step;
}

/* ---- construction ---------------------------------------------------------- */

/*
 * The not-a-knot spline's M_i = step^2 f''(R_i), i = 0..N (N = n - 1 >= 3),
 * into M (n values); work holds n more.
 */
static void spline_second_derivatives(size_t n, const double *y, double *M, double *work)
{
    const size_t N = n - 1;
    size_t i;
    double *cp = work; /* Thomas: modified super-diagonal */
    for (i = 1; i < N; i++)
        M[i] = 6.0 * (y[i - 1] - 2.0 * y[i] + y[i + 1]);   /* r_i for now */
    M[1] /= 6.0;
    M[N - 1] /= 6.0;
    if (N >= 4) {
        /* unknowns M_2 .. M_{N-2}: M_{i-1} + 4 M_i + M_{i+1} = r_i, with
         * the known M_1 and M_{N-1} moved to the right-hand side */
        const size_t lo = 2, hi = N - 2;
        M[lo] -= M[1];
        M[hi] -= M[N - 1];   /* lo == hi (N = 4): both corrections apply */
        cp[lo] = 0.25;
        M[lo] *= 0.25;
        for (i = lo + 1; i <= hi; i++) {
            double denom = 4.0 - cp[i - 1];
            cp[i] = 1.0 / denom;
            M[i] = (M[i] - M[i - 1]) / denom;
        }
        for (i = hi; i > lo; i--)
            M[i - 1] -= cp[i - 1] * M[i];
    }
    M[0] = 2.0 * M[1] - M[2];
    M[N] = 2.0 * M[N - 1] - M[N - 2];
}

/* Neumaier's compensated sum: add x to (*s, *c). */
static void sum_add(double *s, double *c, double x)
{
    double t = *s + x;
    if (fabs(*s) >= fabs(x))
        *c += (*s - t) + x;
    else
        *c += (x - t) + *s;
    *s = t;
}

/* int_0^support f(R) R^(d-1) dR of the spline, exactly per piece, for
 * d = 1, 2, 3 into I[0..2]. */
static void spline_moments(const tabulated_data *d, double I[3])
{
    double s[3] = {0.0, 0.0, 0.0}, c[3] = {0.0, 0.0, 0.0};
    const double h = d->step;
    size_t i, k;
    for (i = 0; i < d->nint; i++) {
        const double *p = d->coef + 4 * i;
        const double Ri = (double)i * h;
        double m[3]; /* int_0^1 p(t) t^k dt */
        for (k = 0; k < 3; k++)
            m[k] = p[0] / (double)(k + 1) + p[1] / (double)(k + 2) + p[2] / (double)(k + 3) +
                   p[3] / (double)(k + 4);
        /* R = Ri + t h, dR = h dt */
        sum_add(&s[0], &c[0], h * m[0]);
        sum_add(&s[1], &c[1], h * (Ri * m[0] + h * m[1]));
        sum_add(&s[2], &c[2], h * (Ri * Ri * m[0] + 2.0 * Ri * h * m[1] + h * h * m[2]));
    }
    for (k = 0; k < 3; k++)
        I[k] = s[k] + c[k];
}

static void tabulated_destroy(tabulated *t)
{
    if (!t)
        return;
    free(t->data.coef);
    free(t->data.name);
    free(t);
}

SPH_API int sph_kernel_tabulated_new(const char *name, double support, size_t nsamples,
                                     const double *f, const double *norms_expected,
                                     sph_kernel_type **out, double *norms_out, char *err,
                                     size_t errlen)
{
    static const double surface[3] = {2.0, 2.0 * PI, 4.0 * PI}; /* S_d */
    sph_kernel_type stub = {0};
    tabulated *t;
    double *M, I[3];
    size_t i, N;
    int d, rc;

    if (out)
        *out = NULL;
    if (!name || !f || !out) {
        message_set(err, errlen, "sph_kernel_tabulated_new: %s is NULL",
                    !name ? "name" : !f ? "the sample array f" : "out");
        return SPH_ERR_NULL;
    }
    /* the name first, with the registry's own rules and messages */
    stub.version = SPH_KERNEL_TABLE_VERSION;
    stub.name = name;
    stub.support = 1.0;
    stub.norm[0] = stub.norm[1] = stub.norm[2] = 1.0;
    stub.f_ctx = tabulated_f;
    stub.df_ctx = tabulated_df;
    if ((rc = kernel_table_check(&stub, err, errlen)) != SPH_OK)
        return rc;
    if (!(support > 0.0) || !isfinite(support)) {
        message_set(err, errlen, "kernel '%s': support must be finite and > 0, got %g", name,
                    support);
        return SPH_ERR_TABLE;
    }
    if (nsamples < 4 || nsamples > SPH_KERNEL_TABULATED_MAX_SAMPLES) {
        message_set(err, errlen,
                    "kernel '%s': need 4 to %d samples of f on [0, support] (the cubic spline "
                    "needs 4), got %zu",
                    name, SPH_KERNEL_TABULATED_MAX_SAMPLES, nsamples);
        return SPH_ERR_TABLE;
    }
    for (i = 0; i < nsamples; i++)
        if (!isfinite(f[i])) {
            message_set(err, errlen, "kernel '%s': sample %zu (R = %g) is %g, want a finite value",
                        name, i, support * (double)i / (double)(nsamples - 1), f[i]);
            return SPH_ERR_TABLE;
        }

    N = nsamples - 1;
    t = calloc(1, sizeof *t);
    M = malloc(2 * nsamples * sizeof *M);
    if (t) {
        t->data.coef = malloc(4 * N * sizeof *t->data.coef);
        t->data.name = malloc(strlen(name) + 1);
    }
    if (!t || !M || !t->data.coef || !t->data.name) {
        free(M);
        tabulated_destroy(t);
        message_set(err, errlen, "kernel '%s': out of memory for %zu samples", name, nsamples);
        return SPH_ERR_NOMEM;
    }
    memcpy(t->data.name, name, strlen(name) + 1);
    t->data.support = support;
    t->data.nint = N;
    t->data.step = support / (double)N;
    t->data.inv_step = (double)N / support;
    snprintf(t->data.description, sizeof t->data.description,
             "tabulated: %zu samples of f on [0, %g], not-a-knot cubic spline", nsamples,
             support);

    spline_second_derivatives(nsamples, f, M, M + nsamples);
    for (i = 0; i < N; i++) {
        double *c = t->data.coef + 4 * i;
        c[0] = f[i];
        c[1] = f[i + 1] - f[i] - (2.0 * M[i] + M[i + 1]) / 6.0;
        c[2] = 0.5 * M[i];
        c[3] = (M[i + 1] - M[i]) / 6.0;
    }
    free(M);

    t->table.version = SPH_KERNEL_TABLE_VERSION;
    t->table.name = t->data.name;
    t->table.description = t->data.description;
    t->table.support = support;
    t->table.user = &t->data;
    t->table.f_ctx = tabulated_f;
    t->table.df_ctx = tabulated_df;
    t->table.d2f_ctx = tabulated_d2f;

    spline_moments(&t->data, I);
    for (d = 0; d < 3; d++) {
        double integral = surface[d] * I[d]; /* int f dV over the unit-h ball */
        double norm = 1.0 / integral;
        if (!(integral > 0.0) || !isfinite(norm)) {
            message_set(err, errlen,
                        "kernel '%s': the samples integrate to %g in %dD (int f dV), want > 0: "
                        "a kernel must have a positive integral",
                        name, integral, d + 1);
            tabulated_destroy(t);
            return SPH_ERR_TABLE;
        }
        t->table.norm[d] = norm;
        if (norms_expected && norms_expected[d] > 0.0) {
            double rel = fabs(norm / norms_expected[d] - 1.0);
            if (!(rel <= SPH_KERNEL_TABULATED_NORM_RTOL)) {
                message_set(err, errlen,
                            "kernel '%s': the samples integrate to %.10g in %dD (int f dV), "
                            "so norm = %.10g, but the expected norm is %.10g (relative "
                            "difference %.3g > %g): the samples do not describe that kernel "
                            "(wrong scale of R or f?) or are too few",
                            name, integral, d + 1, norm, norms_expected[d], rel,
                            SPH_KERNEL_TABULATED_NORM_RTOL);
                tabulated_destroy(t);
                return SPH_ERR_TABLE;
            }
        }
    }
    if ((rc = kernel_table_check(&t->table, err, errlen)) != SPH_OK) {
        tabulated_destroy(t);
        return rc;
    }
    if (norms_out)
        for (d = 0; d < 3; d++)
            norms_out[d] = t->table.norm[d];
    message_set(err, errlen, "%s", "");
    *out = &t->table;
    return SPH_OK;
}

SPH_API int sph_kernel_tabulated_free(sph_kernel_type **table)
{
    tabulated *t;
    if (!table || !*table)
        return SPH_OK;
    t = (tabulated *)*table;
    /* ours: built by sph_kernel_tabulated_new, user pointing into itself */
    if ((*table)->version < 2 || (*table)->f_ctx != tabulated_f || (*table)->user != &t->data)
        return SPH_ERR_TABLE;
    if (sph_kernel_find(t->data.name) == *table)
        return SPH_ERR_STATE;
    tabulated_destroy(t);
    *table = NULL;
    return SPH_OK;
}
