"""elliptical_drop: Monaghan's (1994) elliptical drop against the ODE of
its semi-axes (cases/elliptical_drop.toml; issue 5).

A disc of radius 1 of Tait fluid with u = (-100 x, 100 y) stays an ellipse
x^2/a^2 + a^2 y^2 = 1 (area conserved) whose semi-minor axis a(t) and
strain rate A(t) obey (Monaghan 1994; PySPH's exact_solution)

    dA/dt = A^2 (a^4 - 1) / (a^4 + 1),   da/dt = -a A,   A(0) = 100, a(0) = 1,

integrated here with RK4 (converged to 1e-12).  Measured at t = 0.0076:
the semi-major axis as the largest y of the particles (PySPH's measure)
and, independent of the discrete surface, from the second moment:
b = sqrt(<y^2>(t) / <y^2>(0)) (a linear flow maps the initial disc onto
the ellipse, so the ratio is 1/a whatever the lattice).

Error model: the error is first order in dx.  Monaghan's artificial
viscosity (alpha = 0.1, PySPH's value) acts as a viscosity
nu = alpha h c0 / 8 = 0.57 at dx = 0.025 that resists the stretching of
the free surface; it scales with h = 1.3 dx.  Measured (leapfrog, Gaussian
kernel, h = 1.3 dx, PySPH's XSPH eps = 0.5): max-y error -1.98%, -1.03%,
-0.55% at dx = 0.05, 0.025, 0.0125, i.e. -0.40, -0.41, -0.44 dx (order
0.94, 0.90); with alpha = 0 the error is +0.03% at dx = 0.025.  Without
XSPH (before the case matched PySPH's) it was -1.81%, -0.91%, -0.47%
(-0.37 dx).  The tolerance |error| <= 0.5 dx is a regression bound (set
from libsph's run without XSPH, 35% above its constant; 14% above the
finest run now), labelled so in the report.
"""
import numpy as np

# the exact answer is analysis' (the plot set and `sph run` use it too); its
# names are this validation's as well (noqa: they are read as V.name)
from ..analysis.elliptical_drop import exact_axes, measure, semi_major  # noqa: F401
from ..core import tables
from . import LAW, REGRESSION, Result, Row, judged
from ._analytic import figure, g, order, pct, run

TITLE = "Elliptical drop (Monaghan 1994): semi-major axis against the ODE"
ORDER = 60

CASE = "elliptical_drop"
T_END = 0.0076
#: steps at dx = 0.025 (c dt / h = 0.29 at c + |u| = 1550); scaled with dx
STEPS_AT_0025 = 1250
#: regression bound: |error of max y| <= TOL_PER_DX * dx (first order through the
#: artificial viscosity; a band over libsph's own runs: see the docstring), not a law
TOL_PER_DX = 0.5


def overrides(dx, alpha=None):
    """The case at spacing dx (mass, h and the fixed step scaled)."""
    n = int(round(STEPS_AT_0025 * 0.025 / dx))
    o = {"particles.dx": dx, "particles.mass": dx * dx, "kernel.h": 1.3 * dx,
         "run.dt": T_END / n}
    if alpha is not None:
        o["physics.av_alpha"] = alpha
    return o


def xsph_estimate(pos, vel, dx, h, kernel="gaussian", eps=0.5):
    """What XSPH (dx/dt = v + eps sum m_j/rho_ij (v_j - v_i) W_ij) would
    change at t = 0: the relative correction of the topmost particle's
    velocity (rho = rho0 = 1, m = dx^2)."""
    i = int(np.argmax(pos[:, 1]))
    r = np.linalg.norm(pos - pos[i], axis=1)
    near = r < tables.kernel_support(kernel) * h
    w = tables.kernel_w(kernel, 2, r[near], h)
    dv = eps * np.sum((dx * dx) * (vel[near] - vel[i]) * w[:, None], axis=0)
    return float(dv[1] / vel[i, 1])


def validate(mode, out_dir):
    dxs = (0.05, 0.025) if mode == "quick" else (0.05, 0.025, 0.0125)
    runs = {}
    for dx in dxs:
        runs[("alpha0.1", dx)] = run(CASE, T_END, **overrides(dx))
    no_av = 0.05 if mode == "quick" else 0.025
    runs[("alpha0", no_av)] = run(CASE, T_END, **overrides(no_av, 0.0))
    res = {k: measure(r.fields["position"], r.initial["position"], r.time)
           for k, r in runs.items()}
    rows = []
    for dx in dxs:
        M, r = res[("alpha0.1", dx)], runs[("alpha0.1", dx)]
        tol = TOL_PER_DX * dx
        rows.append(Row(CASE, f"semi-major axis, max y, at t = {T_END} (dx = {dx:g}, "
                        f"N = {r.n}, alpha = 0.1)",
                        f"ODE: 1/a = {M['exact']:.5f}; regression: |error| <= "
                        f"{TOL_PER_DX:g} dx = {100 * tol:.2f}% (first order: AV)",
                        f"{M['max_y']:.5f}", pct(M["err_max_y"]),
                        judged(abs(M["err_max_y"]) <= tol), REGRESSION))
        rows.append(Row(CASE, f"semi-major axis from <y^2> (dx = {dx:g})",
                        f"ODE: {M['exact']:.5f}; regression: |error| <= {TOL_PER_DX:g} dx",
                        f"{M['moment']:.5f}", pct(M["err_moment"]),
                        judged(abs(M["err_moment"]) <= tol), REGRESSION))
    e = [abs(res[("alpha0.1", dx)]["err_max_y"]) for dx in dxs]
    for (d1, e1), (d2, e2) in zip(zip(dxs, e), zip(dxs[1:], e[1:])):
        p = order(e1, e2, d1 / d2)
        rows.append(Row(CASE, f"convergence order of the max-y error, dx = {d1:g} -> {d2:g}",
                        "1 (artificial viscosity ~ h); 0.6 to 1.5", g(p, 3), f"{p - 1:+.2f}",
                        judged(0.6 <= p <= 1.5), LAW))
    M0 = res[("alpha0", no_av)]
    rows.append(Row(CASE, f"semi-major axis, max y, without artificial viscosity "
                    f"(dx = {no_av:g})", f"ODE {M0['exact']:.5f}; regression: |error| <= "
                    f"{TOL_PER_DX:g} dx", f"{M0['max_y']:.5f}", pct(M0["err_max_y"]),
                    judged(abs(M0["err_max_y"]) <= TOL_PER_DX * no_av), REGRESSION))
    r25 = runs[("alpha0.1", 0.025)]
    xs = xsph_estimate(r25.initial["position"], r25.initial["velocity"], 0.025, 1.3 * 0.025)
    # figure: the final particles against the exact ellipse, and the errors
    fig = figure(11, 4.6)
    ax, ax2 = fig.subplots(1, 2)
    M = res[("alpha0.1", 0.025)]
    p = r25.fields["position"]
    ax.scatter(p[:, 0], p[:, 1], s=0.3, color="tab:blue", label="particles (dx = 0.025)")
    a, _ = exact_axes(M["t"])
    th = np.linspace(0, 2 * np.pi, 400)
    ax.plot(a * np.cos(th), np.sin(th) / a, "k-", lw=0.8, label="exact ellipse (ODE)")
    ax.set_aspect("equal")
    ax.set_xlim(-1.2, 1.2)
    ax.set_ylim(-2.1, 2.1)
    ax.set_title(f"t = {M['t']:.4g}: max y {M['max_y']:.4f} vs {M['exact']:.4f}", fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    ax2.loglog(dxs, [100 * abs(res[("alpha0.1", d)]["err_max_y"]) for d in dxs], "o-",
               label="|error| of max y, alpha = 0.1")
    ax2.loglog(dxs, [100 * abs(res[("alpha0.1", d)]["err_moment"]) for d in dxs], "s-",
               label="|error| from <y^2>, alpha = 0.1")
    ax2.loglog(dxs, [100 * TOL_PER_DX * d for d in dxs], "k--", lw=0.8, label="tolerance 0.5 dx")
    ax2.loglog([no_av], [100 * abs(M0["err_max_y"])], "r^", label="max y, alpha = 0")
    ax2.set_xlabel("dx")
    ax2.set_ylabel("relative error (%)")
    ax2.legend(fontsize=7)
    ax2.set_title("semi-major axis error at t = 0.0076", fontsize=9)
    path = out_dir / "elliptical_drop.png"
    fig.savefig(path)
    text = [
        "`sph run elliptical_drop` (cases/elliptical_drop.toml): PySPH's set-up of Monaghan's "
        "test - disc R = 1, dx = 0.025, h = 1.3 dx, Gaussian kernel, rho0 = 1, c0 = 1400, "
        "gamma = 7, artificial viscosity alpha = 0.1, beta = 0, continuity density starting at "
        "rho0 - run with leapfrog and a fixed step ending at t = 0.0076 exactly (PySPH: EPEC, "
        "adaptive cfl 0.3).  Reference: RK4 of the axis ODE, semi-major axis "
        f"{exact_axes(T_END)[0] ** -1:.5f} at t = 0.0076.",
        "",
        "| dx | N | steps | max y | error | from <y^2> | error | wall s |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for (kind, dx), r in runs.items():
        M = res[(kind, dx)]
        text.append(f"| {dx:g}{' (alpha = 0)' if kind == 'alpha0' else ''} | {r.n} | {r.steps} "
                    f"| {M['max_y']:.5f} | {pct(M['err_max_y'])} | {M['moment']:.5f} | "
                    f"{pct(M['err_moment'])} | {r.seconds:.1f} |")
    text += [
        "",
        "The error is first order in dx and comes from the artificial viscosity "
        "(nu = alpha h c0 / 8 = 0.57 at dx = 0.025), which resists the stretching of the free "
        "surface; without it the axis is within a few tenths of a percent.",
        "",
        f"**XSPH** (PySPH's default, eps = 0.5) is not in libsph.  In a linear velocity field "
        "its correction vanishes in the bulk (the kernel-weighted mean of a linear field is the "
        "field) but not at the free surface, where the kernel is one-sided: at t = 0 it would "
        f"change the topmost particle's velocity by {pct(xs)} (computed from the initial "
        "state with the same kernel), i.e. slow the surface and lower max y.  Our runs are "
        "without XSPH; if that relative correction held throughout, PySPH's max y would lie "
        "below ours by the same fraction of the displacement b - 1, about "
        f"{100 * abs(xs) * (1 - exact_axes(T_END)[0]):.2f}% of the axis: small against the "
        "artificial-viscosity error above, so the comparison with PySPH stands.",
    ]
    if mode == "quick":
        text.append("\n*Quick mode: dx = 0.05 and 0.025, alpha = 0 at 0.05 (full: down to "
                    "0.0125, alpha = 0 at 0.025).*")
    return Result(rows=rows, figures=[path], text="\n".join(text))
