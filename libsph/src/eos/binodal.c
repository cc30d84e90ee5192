/*
 * binodal.c - liquid-vapour coexistence of the van der Waals fluid by the
 * Maxwell equal-area construction (docs/method.md §1.3).
 *
 * In specific volume v = 1/rho the isotherm is p(v) = kT/(v - b) - a/v^2.
 * Below Tc it has a minimum and a maximum (the spinodal, where
 * kT v^3 = 2a (v - b)^2).  For a pressure P between them, p(v) = P has three
 * roots; the liquid and vapour volumes are the smallest and the largest.
 * Coexistence is the P at which the loop encloses equal areas,
 *
 *     F(P) = int_{v_l}^{v_v} (p(v) - P) dv
 *          = kT ln((v_v - b)/(v_l - b)) + a (1/v_v - 1/v_l) - P (v_v - v_l),
 *
 * which equals mu_l - mu_v, so F = 0 is also equal chemical potential.
 * dF/dP = -(v_v - v_l) < 0: F falls monotonically across the bracket and the
 * root is unique.  It is found with GSL's Brent solver in u = ln P, because
 * at low T the vapour pressure is tiny (~1e-8 at T = 0.2 for the reference
 * constants) and a bracket in P would be dominated by its upper end.
 *
 * The construction runs in reduced units (a = 3, b = 1/3, k T = 8 t / 3 with
 * t = T/Tc, so that Tc = pc = vc = 1): by the law of corresponding states the
 * reduced binodal depends on t alone, and working there keeps the cubic's
 * coefficients O(1) whatever the user's a, b, k.
 *
 * GSL's error handler is never touched: every argument and the bracket are
 * checked here before GSL sees them, and the residual never returns a
 * non-finite value (GSL's Brent calls GSL_ERROR, i.e. abort() under the
 * default handler, on either).
 */
#include <float.h>
#include <math.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_poly.h>
#include <gsl/gsl_roots.h>

#include "sph/sph.h"

/* Below this distance from Tc, tau = 1 - T/Tc, the loop is so flat that the
 * construction loses digits: F scales as (v_v - v_l)^4 while its terms carry
 * rounding of order (v_v - v_l), so the densities come out with a relative
 * error growing like 1e-16 / tau^1.5 (measured against a 60-digit solution:
 * 1e-14 at tau = 1e-2, 1.5e-13 at 1e-3, 5e-11 at 3e-5).  Below it the
 * critical expansion of binodal_critical is used; its first neglected term
 * is below 1e-15 here. */
#define BINODAL_TAU_SERIES 1e-3

/* Lowest pressure of the bracket, in units of k T / b: the vapour volume
 * ~ kT/P enters the cubic's coefficients cubed, which must not overflow.
 * Coexistence below it (vapour density < ~1e-100 / b, i.e. T below about
 * 0.015 Tc) is reported as SPH_ERR_NUMERIC. */
#define BINODAL_P_FLOOR 1e-100

#define BINODAL_MAX_ITER 200

/* One isotherm and its spinodal. */
struct vdw_isotherm {
    double a, b, kT;
    double v1, v2;     /* spinodal volumes: minimum / maximum of p(v) */
    double pmin, pmax; /* p(v1), p(v2) */
};

/* The Brent residual's parameters; failed is set (and 0 returned) when the
 * volumes could not be found, so that GSL never sees a non-finite value. */
struct maxwell {
    const struct vdw_isotherm *iso;
    int failed;
};

static double isotherm_p(const struct vdw_isotherm *w, double v)
{
    return w->kT / (v - w->b) - w->a / (v * v);
}

/* Spinodal: dp/dv = 0  <=>  kT v^3 - 2a v^2 + 4ab v - 2ab^2 = 0.  One root
 * lies in (0, b) and is unphysical; below Tc the other two are v1 < v2. */
static int isotherm_spinodal(struct vdw_isotherm *w)
{
    double x0, x1, x2;
    const double a = w->a, b = w->b, kT = w->kT;
    int n = gsl_poly_solve_cubic(-2.0 * a / kT, 4.0 * a * b / kT,
                                 -2.0 * a * b * b / kT, &x0, &x1, &x2);
    if (n != 3 || !(x1 > b && x2 > x1))
        return -1;
    w->v1 = x1;
    w->v2 = x2;
    w->pmin = isotherm_p(w, x1);
    w->pmax = isotherm_p(w, x2);
    return isfinite(w->pmin) && isfinite(w->pmax) && w->pmax > w->pmin ? 0
                                                                        : -1;
}

/* Newton on the cubic g(v) = P v^3 - (P b + kT) v^2 + a v - a b, which
 * removes the cancellation of the closed-form roots (at low T the vapour
 * root ~ kT/P dwarfs the liquid one).  A step that would leave the root's
 * branch [lo, hi] is not taken: near a spinodal end g' -> 0. */
static double polish_root(const struct vdw_isotherm *w, double P, double v,
                          double lo, double hi)
{
    const double a = w->a, b = w->b, c2 = P * b + w->kT;
    int it;
    for (it = 0; it < 8; it++) {
        double g = ((P * v - c2) * v + a) * v - a * b;
        double dg = (3.0 * P * v - 2.0 * c2) * v + a;
        double vn;
        if (dg == 0.0)
            break;
        vn = v - g / dg;
        if (!(vn >= lo && vn <= hi))
            break;
        if (fabs(vn - v) <= 2.0 * DBL_EPSILON * fabs(v)) {
            v = vn;
            break;
        }
        v = vn;
    }
    return v;
}

/* Liquid and vapour volumes on the isotherm at pressure P in [pmin, pmax],
 * P > 0: the smallest and largest roots (all are > b for P > 0) of
 * P v^3 - (P b + kT) v^2 + a v - a b = 0.  At (or within rounding of) a
 * spinodal end two roots merge and the solver may report one real root; the
 * missing branch is then the spinodal volume itself. */
static int phase_volumes(const struct vdw_isotherm *w, double P, double *vl,
                         double *vv)
{
    double x0, x1, x2, l, g;
    int n = gsl_poly_solve_cubic(-(w->b + w->kT / P), w->a / P,
                                 -w->a * w->b / P, &x0, &x1, &x2);
    if (n == 3) {
        l = x0;
        g = x2;
    } else if (x0 <= w->v1) {
        l = x0;
        g = w->v2;
    } else {
        l = w->v1;
        g = x0;
    }
    /* Start each branch inside its range: (b, v1] and [v2, inf). */
    l = fmin(fmax(l, w->b * (1.0 + DBL_EPSILON)), w->v1);
    g = fmax(g, w->v2);
    l = polish_root(w, P, l, w->b, w->v1);
    g = polish_root(w, P, g, w->v2, HUGE_VAL);
    if (!(l > w->b && g > l && isfinite(g)))
        return -1;
    *vl = l;
    *vv = g;
    return 0;
}

/* F(P) of the header comment: positive below coexistence. */
static double equal_area(const struct vdw_isotherm *w, double P, double vl,
                         double vv)
{
    return w->kT * log((vv - w->b) / (vl - w->b)) +
           w->a * (1.0 / vv - 1.0 / vl) - P * (vv - vl);
}

static double maxwell_residual(double u, void *params)
{
    struct maxwell *m = params;
    double P = exp(u), vl, vv, F;
    if (phase_volumes(m->iso, P, &vl, &vv)) {
        m->failed = 1;
        return 0.0;
    }
    F = equal_area(m->iso, P, vl, vv);
    if (!isfinite(F)) {
        m->failed = 1;
        return 0.0;
    }
    return F;
}

/* Brent in u = ln P on [u_lo, u_hi], whose ends have been checked to
 * straddle the root.  Returns 0 and the root, or SPH_ERR_NUMERIC/NOMEM. */
static int solve_log_pressure(struct maxwell *m, double u_lo, double u_hi,
                              double *u_root)
{
    gsl_function fn;
    gsl_root_fsolver *s;
    int iter, converged = 0;
    s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!s)
        return SPH_ERR_NOMEM;
    fn.function = maxwell_residual;
    fn.params = m;
    if (gsl_root_fsolver_set(s, &fn, u_lo, u_hi) == GSL_SUCCESS) {
        for (iter = 0; iter < BINODAL_MAX_ITER && !m->failed; iter++) {
            int status;
            if (gsl_root_fsolver_iterate(s) != GSL_SUCCESS)
                break;
            /* u = ln P: an absolute tolerance in u is a relative one in P,
             * and stays meaningful where u crosses 0 (P = 1). */
            status = gsl_root_test_interval(gsl_root_fsolver_x_lower(s),
                                            gsl_root_fsolver_x_upper(s),
                                            1e-14, 1e-14);
            if (status == GSL_SUCCESS)
                converged = 1;
            if (status != GSL_CONTINUE)
                break;
        }
    }
    *u_root = gsl_root_fsolver_root(s);
    gsl_root_fsolver_free(s);
    return converged && !m->failed ? 0 : SPH_ERR_NUMERIC;
}

/* Reduced coexistence volumes at reduced temperature 0 < t < 1, by the
 * equal-area construction. */
static int binodal_equal_area(double t, double *vl, double *vv)
{
    struct vdw_isotherm w;
    struct maxwell m;
    double P_lo, u_lo, u_hi, F_lo, F_hi, u;
    int rc;
    w.a = 3.0;
    w.b = 1.0 / 3.0;
    w.kT = 8.0 * t / 3.0;
    if (isotherm_spinodal(&w))
        return SPH_ERR_NUMERIC;
    /* The coexistence pressure is positive: below a negative spinodal
     * minimum the bracket starts at the floor instead. */
    P_lo = fmax(w.pmin, BINODAL_P_FLOOR * w.kT / w.b);
    if (!(w.pmax > P_lo))
        return SPH_ERR_NUMERIC;
    u_lo = log(P_lo);
    u_hi = log(w.pmax);
    m.iso = &w;
    m.failed = 0;
    F_lo = maxwell_residual(u_lo, &m);
    F_hi = maxwell_residual(u_hi, &m);
    /* gsl_root_fsolver_set calls GSL_ERROR on a bracket that does not
     * straddle the root: check the signs here.  F_lo <= 0 means the vapour
     * pressure is below the floor. */
    if (m.failed || !(F_hi < 0.0))
        return SPH_ERR_NUMERIC;
    if (F_lo == 0.0) {
        u = u_lo;
    } else if (F_lo > 0.0) {
        rc = solve_log_pressure(&m, u_lo, u_hi, &u);
        if (rc)
            return rc;
    } else {
        return SPH_ERR_NUMERIC;
    }
    return phase_volumes(&w, exp(u), vl, vv) ? SPH_ERR_NUMERIC : 0;
}

/* Reduced densities close to Tc, tau = 1 - t -> 0: the expansion of the
 * equal-area conditions about the critical point,
 *     rho_{l,v} = 1 + E(tau) +- O(tau),
 *     E = (2/5) tau + (128/875) tau^2 + (136/3125) tau^3 + e4 tau^4,
 *     O = 2 tau^(1/2) - (13/25) tau^(3/2) - (1359/17500) tau^(5/2)
 *         + o7 tau^(7/2).
 * The rational coefficients were identified (to 10 digits or more) and e4,
 * o7 extrapolated from 60-digit solutions of the equal-p, equal-mu
 * conditions at tau = 1e-12 .. 4e-5; the leading terms are the textbook
 * 1 +- 2 tau^(1/2).  Against those solutions the expansion is good to 1e-15
 * for tau < 1e-3. */
static void binodal_critical(double tau, double *rl, double *rv)
{
    const double e4 = -1.7592282e-3, o7 = -8.2267755e-3;
    double s = sqrt(tau);
    double even = tau * (0.4 + tau * (128.0 / 875.0 +
                                      tau * (136.0 / 3125.0 + tau * e4)));
    double odd = s * (2.0 + tau * (-0.52 + tau * (-1359.0 / 17500.0 +
                                                  tau * o7)));
    *rl = 1.0 + even + odd;
    *rv = 1.0 + even - odd;
}

SPH_API int sph_vdw_binodal(double a, double b, double k, double T,
                            double *rho_liquid, double *rho_vapour)
{
    double Tc, t, tau, rl, rv, rho_c;
    if (!rho_liquid || !rho_vapour)
        return SPH_ERR_NULL;
    /* Written so that NaN fails too. */
    if (!(a > 0.0 && b > 0.0 && k > 0.0 && T > 0.0) || !isfinite(a) ||
        !isfinite(b) || !isfinite(k) || !isfinite(T))
        return SPH_ERR_RANGE;
    Tc = 8.0 * a / (27.0 * k * b);
    t = T / Tc;
    if (!(isfinite(Tc) && Tc > 0.0 && t > 0.0 && t < 1.0))
        return SPH_ERR_RANGE;
    tau = 1.0 - t;
    if (tau < BINODAL_TAU_SERIES) {
        binodal_critical(tau, &rl, &rv);
    } else {
        double vl, vv;
        int rc = binodal_equal_area(t, &vl, &vv);
        if (rc)
            return rc;
        rl = 1.0 / vl;
        rv = 1.0 / vv;
    }
    rho_c = 1.0 / (3.0 * b);
    *rho_liquid = rl * rho_c;
    *rho_vapour = rv * rho_c;
    return SPH_OK;
}
