"""heat_diffusion: conduction alone against the analytic solutions, for
both heat-flux forms (cases/heat_diffusion.toml: 1D step;
cases/heat_diffusion2d.toml: 2D Gaussian; issue 5).

Conduction alone: an ideal gas with k = 1e-9 (pressure forces ~ k grad T
move nothing; max particle displacement ~1e-7 dx) and a free diffusivity
chi = kappa / (rho cv) = 1e-3, the density prescribed at rho = 1.

- 1D, periodic line [0, 1): T = 1 on [0, 0.5), 2 on [0.5, 1); exact: the
  erf profiles of the two interfaces and their periodic images; compared
  at t = 10 (width 2 sqrt(chi t) = 0.2).
- 2D, periodic unit square: T = 1 + exp(-r^2 / (2 s0^2)), s0 = 0.08;
  exact: 1 + (s0^2 / s^2) exp(-r^2 / (2 s^2)), s^2 = s0^2 + 2 chi t, summed
  over the 3 x 3 images; compared at t = 3.2 (variance doubled).

Errors relative to the temperature contrast (1): max and mean |T - T_exact|
over the particles, and the effective diffusivity chi_eff / chi of the
one-parameter least-squares fit of the exact solution to the SPH profile.

Error model (measured with h = 1.2 dx, cubic spline, N = 50 ... 400 in 1D,
25 ... 200 in 2D; max error a + b N^-p fitted to those runs, see LAWS):
- single_step (Cleary & Monaghan): at fixed h/dx SPH's Laplacian on the
  lattice carries an error that does not vanish with dx (it depends on
  h/dx: chi_eff / chi = 1.009 in 1D, 0.980 in 2D at h = 1.2 dx; 0.971 at
  1.5 dx in 1D), so the max error levels off: 1.2e-3 to 1.4e-3 (1D step),
  4.8e-3 + 9.2 / N^2 (2D Gaussian).
- two_step (Nugent & Posch): the SPH divergence of an SPH gradient cannot
  see the odd-even mode of the lattice, so the noise of the initial step is
  never damped: 5e-3 + 1.6 / N (1D step; chi_eff / chi = 1.045); in 2D,
  with a smooth start, 4.8e-3 + 35 / N^2.
The tolerances are 1.35 x these laws (not tuned: the laws are fits to the
convergence runs the validation repeats; the figure shows them).
"""
import numpy as np

# the exact answer is analysis' (the plot set and `sph run` use it too); its
# names are this validation's as well (noqa: they are read as V.name)
from ..analysis.heat_diffusion import CHI, S0, exact_gaussian, exact_step, measure  # noqa: F401
from . import LAW, REGRESSION, Result, Row, judged
from ._analytic import figure, g, pct, run

TITLE = "Heat diffusion (1D step, 2D Gaussian): both heat-flux forms against the analytic solution"
ORDER = 63

FORMS = ("single_step", "two_step")

#: max-error laws (a, b, p): Linf ~ a + b N^-p (fits to the convergence runs)
LAWS = {("1d", "single_step"): (1.4e-3, 0.0, 1.0), ("1d", "two_step"): (5e-3, 1.6, 1.0),
        ("2d", "single_step"): (4.8e-3, 9.2, 2.0), ("2d", "two_step"): (4.8e-3, 35.0, 2.0)}
TOL_FACTOR = 1.35
#: |chi_eff / chi - 1| at the finest resolution: the lattice bias (measured
#: 0.9%, 4.5%, 2.0%, 2.1%), within a few percent
CHI_TOL = 0.05


def law(kind, form, N):
    a, b, p = LAWS[(kind, form)]
    return a + b * N ** (-p)


def law_text(kind, form):
    a, b, p = LAWS[(kind, form)]
    n = "N" if p == 1 else f"N^{p:g}"
    return f"{a:g}" if b == 0 else f"({a:g} + {b:g} / {n})"


def tolerance(kind, form, N):
    return TOL_FACTOR * law(kind, form, N)


CASES = {"1d": ("heat_diffusion", 1, 10.0), "2d": ("heat_diffusion2d", 2, 3.2)}


def overrides(kind, N, form, hdx=1.2):
    dim = CASES[kind][1]
    dx = 1.0 / N
    return {"particles.n": [N] * dim, "particles.dx": dx, "particles.mass": dx**dim,
            "kernel.h": hdx * dx, "physics.heat_flux": form}


def one(kind, N, form, hdx=1.2):
    name, dim, t_end = CASES[kind]
    r = run(name, t_end, **overrides(kind, N, form, hdx))
    r.M = measure(kind, r.fields["position"], r.fields["temperature"], r.time)
    r.moved = float(np.abs(r.fields["position"] - r.initial["position"]).max() * N)
    r.N, r.form, r.hdx = N, form, hdx
    return r


def validate(mode, out_dir):
    quick = mode == "quick"
    Ns = {"1d": (50, 100, 200) if quick else (50, 100, 200, 400),
          "2d": (25, 50, 100) if quick else (25, 50, 100, 200)}
    runs = {(kind, form, N): one(kind, N, form)
            for kind in ("1d", "2d") for form in FORMS for N in Ns[kind]}
    hdx = {h: one("1d", 100, "single_step", h) for h in (1.5, 2.0)}
    rows = []
    for (kind, form, N), r in runs.items():
        tol = tolerance(kind, form, N)
        what = "1D step, t = 10" if kind == "1d" else "2D Gaussian, t = 3.2"
        rows.append(Row(CASES[kind][0], f"{form}: max |T - T_exact| / contrast ({what}, "
                        f"N = {N}{'^2' if kind == '2d' else ''})",
                        f"analytic; regression: <= {tol:.2g} (1.35 x the fitted error law "
                        f"{law_text(kind, form)})",
                        g(r.M["linf"], 3), f"{r.M['linf'] / tol:.2f} x tolerance",
                        judged(r.M["linf"] <= tol), REGRESSION))
    for kind in ("1d", "2d"):
        for form in FORMS:
            N = Ns[kind][-1]
            c = runs[(kind, form, N)].M["chi_ratio"]
            rows.append(Row(CASES[kind][0], f"{form}: fitted diffusivity chi_eff / chi "
                            f"(N = {N}{'^2' if kind == '2d' else ''})",
                            f"1; lattice bias at h = 1.2 dx within {100 * CHI_TOL:.0f}%",
                            f"{c:.4f}", pct(c - 1), judged(abs(c - 1) <= CHI_TOL), LAW))
    path = out_dir / "heat_diffusion.png"
    _figure(path, runs, Ns)
    text = ["`sph run heat_diffusion` (1D step) / `sph run heat_diffusion2d` (2D Gaussian); the "
            "form by `--set physics.heat_flux=two_step`.  Ideal gas k = 1e-9, chi = 1e-3, "
            "cubic spline h = 1.2 dx, adaptive step 0.125 h^2 / chi.", "",
            "| case | form | N | steps | max err | mean err | chi_eff / chi | max move / dx |",
            "|---|---|---|---|---|---|---|---|"]
    for (kind, form, N), r in runs.items():
        text.append(f"| {kind} | {form} | {N} | {r.steps} | {r.M['linf']:.3g} | "
                    f"{r.M['l1']:.3g} | {r.M['chi_ratio']:.4f} | {r.moved:.1e} |")
    text += ["", "h / dx at N = 100 (1D step, single_step): " + ", ".join(
        f"h = {h:g} dx: max err {r.M['linf']:.3g}, chi_eff / chi {r.M['chi_ratio']:.4f}"
        for h, r in [(1.2, runs[("1d", "single_step", 100)])] + list(hdx.items())) + ".", "",
        "single_step: the error levels off with N at fixed h / dx (SPH's discretisation of the "
        "Laplacian on the lattice, which depends on h / dx, not on dx): converging it needs "
        "h / dx to grow with N.  two_step: in 1D first order, limited by the undamped "
        "odd-even noise of the initial step (visible in the figure), then the same kind of "
        "plateau; in 2D, from the smooth Gaussian, second order down to the plateau."]
    if quick:
        text.append("\n*Quick mode: 1D N <= 200, 2D N <= 100 (full: 400 and 200).*")
    return Result(rows=rows, figures=[path], text="\n".join(text))


def _figure(path, runs, Ns):
    fig = figure(14, 4.2)
    a1, a2, a3 = fig.subplots(1, 3)
    for form in FORMS:
        r = runs[("1d", form, 100)]
        x = r.fields["position"][:, 0]
        o = np.argsort(x)
        a1.plot(x[o], r.fields["temperature"][o], ".-", ms=2, lw=0.5, label=f"{form}, N = 100")
    xs = np.linspace(0, 1, 1001)
    a1.plot(xs, exact_step(xs, r.time), "k-", lw=0.8, label="exact")
    a1.set_xlabel("x")
    a1.set_ylabel("T")
    a1.set_title("1D step at t = 10", fontsize=9)
    a1.legend(fontsize=7)
    for form in FORMS:
        r = runs[("2d", form, 50)]
        p = r.fields["position"]
        cut = np.abs(p[:, 1] - 0.5) < 0.6 / 50
        o = np.argsort(p[cut, 0])
        a2.plot(p[cut, 0][o], r.fields["temperature"][cut][o], ".-", ms=3, lw=0.5,
                label=f"{form}, N = 50^2")
    line = np.stack([xs, np.full_like(xs, 0.5 + 0.5 / 50)], axis=1)
    a2.plot(xs, exact_gaussian(line, r.time), "k-", lw=0.8, label="exact")
    a2.set_xlabel("x (row next to y = 0.5)")
    a2.set_title("2D Gaussian at t = 3.2", fontsize=9)
    a2.legend(fontsize=7)
    for kind, ls in (("1d", "o-"), ("2d", "s--")):
        for form in FORMS:
            a3.loglog(Ns[kind], [runs[(kind, form, N)].M["linf"] for N in Ns[kind]], ls,
                      label=f"{kind} {form}")
    for kind, form in LAWS:
        n = np.geomspace(min(Ns[kind]), max(Ns[kind]), 30)
        a3.loglog(n, [tolerance(kind, form, x) for x in n], ":", lw=0.8, color="0.4")
    a3.set_xlabel("N (per axis); dotted: tolerances")
    a3.set_ylabel("max |T - T_exact|")
    a3.set_title("convergence (h = 1.2 dx)", fontsize=9)
    a3.legend(fontsize=7)
    fig.savefig(path)
