"""The Taylor-Green vortex's plots: decay.png, the kinetic energy against
time on a log axis with the exact decay KE(0) exp(-16 pi^2 nu t / L^2)
(analysis.taylor_green.exact_rate: the kinetic energy of the array
decays at twice the velocity's rate nu |k|^2 = 8 pi^2 nu / L^2), and
velocity.png, the particles coloured by speed with the binned velocity as
arrows and the exact speed |u| = U e^(-8 pi^2 nu t / L^2)
(sin^2 kx cos^2 ky + cos^2 kx sin^2 ky)^(1/2) as contour lines.

nu = eta / rho0 (the Tait reference density; other EOS: the mean density),
L the vortices' wavelength (the case's; without a case the periodic box's
side along x), U the case's speed.
"""
import math

import numpy as np

from ..analysis import typical_spacing
from ..analysis.taylor_green import exact_rate
from ._style import colorbar, exact_style, figure, label, marker_area, plain

FILES = ("decay.png", "velocity.png", "history.png")
MOVIE_FIELD = "speed"
ARROWS = 16


def flow(sim, setup=None):
    """dict(nu, L (the wavelength), box, x0, y0, U) of the vortex array, or
    None when the box is not periodic in x (U None without a case)."""
    lo, hi = sim.get("box_min_x"), sim.get("box_max_x")
    if sim.dim != 2 or not (math.isfinite(lo) and math.isfinite(hi)) or hi <= lo:
        return None
    rho0 = sim.get("rho0") if "rho0" in sim.param_keys() else float(np.mean(sim.field("density")))
    out = {"nu": sim.get("eta") / rho0, "L": hi - lo, "box": hi - lo, "x0": lo,
           "y0": sim.get("box_min_y"), "U": None}
    if setup is not None and setup.get("particles", "velocity") == "taylor_green":
        out["U"] = setup.get("particles", "speed")
        out["L"] = setup.get("particles", "wavelength", out["L"])
    return out


def exact_kinetic(t, t0, ke0, nu, L):
    """KE(t) of the decaying array from KE(t0) = ke0."""
    return ke0 * np.exp(-exact_rate(nu, L) * (np.asarray(t, dtype=float) - t0))


def figure_decay(history, f, dim, title=""):
    t = np.array(history.column("time"))
    ke = np.array(history.column("kinetic"))
    fig = figure(7.6, 5.0)
    ax = fig.subplots()
    ax.semilogy(t, ke, "o", ms=3, color="tab:blue", label="SPH kinetic energy")
    if f is not None and len(t):
        rate = exact_rate(f["nu"], f["L"])
        ax.semilogy(t, exact_kinetic(t, t[0], ke[0], f["nu"], f["L"]),
                    label=f"exact: KE(0) exp(-16π²νt/L²), rate {rate:.4g}", **exact_style())
        if len(t) >= 3 and np.all(ke > 0):
            fit = -np.polyfit(t, np.log(ke), 1)[0]
            ax.set_title(f"fitted decay rate {fit:.4g} vs exact {rate:.4g} "
                         f"({100 * (fit / rate - 1):+.1f}%); ν = {f['nu']:.4g}, L = {f['L']:.4g}",
                         fontsize=9)
    ax.set_xlabel(label("time", dim, "t"))
    ax.set_ylabel(label("energy", dim, "kinetic energy E_k"))
    plain(ax, y=False)
    # within a decade the log axis labels its minor ticks: as plain numbers
    from matplotlib.ticker import FuncFormatter
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:.3g}"))
    ax.yaxis.set_minor_formatter(FuncFormatter(lambda v, _: f"{v:.3g}"))
    ax.legend(fontsize=8)
    if title:
        fig.suptitle(title)
    return fig


def exact_speed(x, y, t, f):
    """|u| of the exact field at (x, y), time t (needs U and wavelength)."""
    k = 2.0 * math.pi / f["L"]
    amp = f["U"] * math.exp(-0.5 * exact_rate(f["nu"], f["L"]) * t)
    return amp * np.hypot(np.sin(k * x) * np.cos(k * y), np.cos(k * x) * np.sin(k * y))


def binned_velocity(pos, vel, bins):
    """(x, y, u, v) means over a bins x bins grid (empty cells dropped)."""
    lo, hi = pos.min(axis=0), pos.max(axis=0)
    span = np.where(hi > lo, hi - lo, 1.0)
    idx = np.clip(((pos - lo) / span * bins).astype(int), 0, bins - 1)
    cell = idx[:, 0] * bins + idx[:, 1]
    count = np.bincount(cell, minlength=bins * bins)
    keep = count > 0

    def mean(w):
        return (np.bincount(cell, weights=w, minlength=bins * bins)[keep] / count[keep])
    return mean(pos[:, 0]), mean(pos[:, 1]), mean(vel[:, 0]), mean(vel[:, 1])


def figure_velocity(sim, f, title=""):
    pos, vel = sim.field("position"), sim.field("velocity")
    speed = np.hypot(vel[:, 0], vel[:, 1])
    fig = figure(7.6, 6.2)
    ax = fig.subplots()
    dx = typical_spacing(pos)   # the box is full (a disordered lattice pairs up)
    sc = ax.scatter(pos[:, 0], pos[:, 1], c=speed, s=marker_area(pos, dx, 5.0),
                    cmap="viridis", linewidths=0)
    colorbar(fig, sc, ax, "speed", sim.dim)
    # about 3 x 3 particles per arrow, at most ARROWS x ARROWS arrows
    bins = int(np.clip(np.sqrt(len(pos)) / 3, 2, ARROWS))
    xb, yb, ub, vb = binned_velocity(pos, vel, bins)
    ax.quiver(xb, yb, ub, vb, color="w", edgecolor="k", linewidth=0.4, width=0.005,
              label="SPH velocity (binned)")
    if f is not None and f["U"] is not None:
        g = np.linspace(0.0, 1.0, 101)
        X, Y = np.meshgrid(f["x0"] + f["box"] * g, f["y0"] + f["box"] * g, indexing="xy")
        levels = np.linspace(0.1, 0.9, 5) * f["U"] * math.exp(
            -0.5 * exact_rate(f["nu"], f["L"]) * sim.time)
        ax.contour(X, Y, exact_speed(X, Y, sim.time, f), levels=levels, colors="k",
                   linewidths=0.7)
        ax.set_title("colour: SPH speed; lines: exact |u| at 0.1 ... 0.9 of its maximum",
                     fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel(label("length", sim.dim, "x"))
    ax.set_ylabel(label("length", sim.dim, "y"))
    plain(ax)
    if title:
        fig.suptitle(title)
    return fig


def figures(view):
    f = flow(view.sim, view.setup)
    out = {"velocity.png": figure_velocity(view.sim, f, view.title)}
    if len(view.history.rows) >= 2:
        out["decay.png"] = figure_decay(view.history, f, view.sim.dim, view.title)
    return out
