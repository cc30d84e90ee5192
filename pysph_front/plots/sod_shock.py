"""The shock tube's plots (sod_shock, sod_shock3d): shock_tube.png, the
density, velocity, pressure and specific internal energy of every particle
against x, with the exact Riemann solution (pysph_front.analysis.riemann) drawn over
them.

The exact solution's states come from the case's set-up, so an override
(another temperature_right, dx_right) moves the exact curve with the run:
rho = m / dx^dim on each side (equal masses, the lattice spacing of each
side), p = rho k T (ideal gas), u from the velocity set-up, the
discontinuity at the case's interface.
"""
import numpy as np

from ..analysis import riemann
from ._style import exact_style, figure, label, plain

FILES = ("shock_tube.png", "history.png")
QUANTITIES = ("density", "velocity", "pressure", "internal_energy")


def states(setup, sim):
    """dict(left=(rho, u, p), right=(rho, u, p), gamma, x0) of the case's
    initial discontinuity, or None when the run is not an ideal-gas shock
    tube whose states the set-up determines."""
    if setup is None or sim.eos != "ideal_gas" or setup.get("particles", "shape") != "shock_tube":
        return None
    dim = sim.dim
    m = setup.get("particles", "mass", 1.0)
    dx = setup.get("particles", "dx", 1.0)
    dxr = setup.get("particles", "dx_right", dx)
    TL = setup.get("particles", "temperature")
    if TL is None:
        return None
    TR = setup.get("particles", "temperature_right", TL) \
        if setup.get("particles", "temperature_profile") == "step" else TL
    velocity = setup.get("particles", "velocity", "rest")
    if velocity == "rest":
        u = 0.0
    elif velocity == "uniform":
        u = float(setup.get("particles", "u")[0])
    else:
        return None
    k = sim.get("k")
    rl, rr = m / dx**dim, m / dxr**dim
    return {"left": (rl, u, rl * k * TL), "right": (rr, u, rr * k * TR),
            "gamma": sim.get("gamma"), "x0": setup.get("particles", "interface", 0.0),
            "extent": setup.get("particles", "extent")}


def free_ends(st, t):
    """The stretches of the tube the free ends' expansion has reached by
    time t (their rarefactions run inward at the sound speed), where the
    run is not the Riemann problem: [(x_from, x_to)], or [] without an
    extent or periodic ends."""
    if not st.get("extent") or t <= 0:
        return []
    (x0, x1), g = st["extent"], st["gamma"]
    cl = riemann.sound_speed(st["left"][0], st["left"][2], g)
    cr = riemann.sound_speed(st["right"][0], st["right"][2], g)
    return [(-np.inf, x0 + cl * t), (x1 - cr * t, np.inf)]


def exact(st, x, t):
    """{quantity: values} of the exact solution at x, time t (t = 0: the
    initial discontinuity)."""
    x = np.asarray(x, dtype=float)
    g = st["gamma"]
    if t > 0:
        rho, u, p = riemann.sample(x, t, st["left"], st["right"], g, st["x0"])
    else:
        left = x < st["x0"]
        rho, u, p = (np.where(left, a, b) for a, b in zip(st["left"], st["right"]))
    return {"density": rho, "velocity": u, "pressure": p,
            "internal_energy": p / ((g - 1.0) * rho)}


def measured(sim):
    x = sim.field("position")[:, 0]
    return x, {"density": sim.field("density"), "velocity": sim.field("velocity")[:, 0],
               "pressure": sim.field("pressure"),
               "internal_energy": sim.field("internal_energy")}


def figure_tube(sim, st, title=""):
    x, q = measured(sim)
    order = np.argsort(x, kind="stable")
    fig = figure(11, 7.5)
    axes = fig.subplots(2, 2).ravel()
    xs = np.linspace(x.min(), x.max(), 2001) if len(x) else np.zeros(0)
    ex = exact(st, xs, sim.time) if st is not None else None
    names = {"velocity": "velocity u_x"}
    for ax, key in zip(axes, QUANTITIES):
        ax.plot(x[order], q[key][order], ".", ms=2.5 if sim.dim == 1 else 1.0,
                color="tab:blue", label=f"SPH ({sim.n} particles)")
        if ex is not None:
            ax.plot(xs, ex[key], label="exact (Riemann solution)", **exact_style())
            for k, (a, b) in enumerate(free_ends(st, sim.time)):
                ax.axvspan(max(a, xs[0]), min(b, xs[-1]), color="0.85", zorder=0,
                           label=None if k else "free ends: expansion, not the Riemann problem")
        ax.set_xlabel(label("length", sim.dim, "x"))
        ax.set_ylabel(label(key, sim.dim, names.get(key)))
        plain(ax)
    axes[0].legend(fontsize=8)
    if st is None:
        axes[0].set_title("(no exact solution: the set-up is not an ideal-gas shock tube)",
                          fontsize=8)
    if title:
        fig.suptitle(title)
    return fig


def figures(view):
    return {"shock_tube.png": figure_tube(view.sim, states(view.setup, view.sim), view.title)}


def movie_profile(view):
    """The movie's frame: density against x with the exact solution."""
    x, q = measured(view.sim)
    st = states(view.setup, view.sim)
    ex = None
    if st is not None and len(x):
        xs = np.linspace(x.min(), x.max(), 1001)
        ex = (xs, exact(st, xs, view.sim.time)["density"])
    return {"x": x, "y": q["density"], "name": "density", "exact": ex}
