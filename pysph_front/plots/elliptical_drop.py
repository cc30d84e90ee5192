"""The elliptical drop's plots (Monaghan 1994): particles.png, the particles
coloured by pressure with the exact ellipse drawn over them, and a close-up
of the tip of the semi-major axis (where the validation measures max y).

The exact ellipse is validation.elliptical_drop's: x^2/a^2 + a^2 y^2 = R^2
with the semi-minor axis a(t) of Monaghan's ODE, which that module
integrates for the strain rate A(0) = 100; the ODE has no other scale, so
for a case strain rate A0 the axis is a(t A0 / 100).
"""
import numpy as np

from ..analysis.elliptical_drop import exact_axes
from ._style import exact_style, figure, particle_map, spacing

FILES = ("particles.png", "history.png")
MOVIE_FIELD = "pressure"
#: the strain rate exact_axes integrates for
A_REFERENCE = 100.0


def ellipse_setup(setup, dim):
    """(radius, centre, strain rate A0) of a disc under u = (-A0 x, A0 y),
    or None."""
    if setup is None or dim != 2:
        return None
    if setup.get("particles", "shape") not in ("disc", "ball"):
        return None
    if setup.get("particles", "velocity") != "linear":
        return None
    g = setup.get("particles", "gradient")
    if g is None or len(g) != 4 or g[1] != 0 or g[2] != 0 or g[0] != -g[3] or g[3] == 0:
        return None
    centre = setup.get("particles", "centre") or [0.0, 0.0]
    return float(setup.get("particles", "radius")), np.asarray(centre, float), float(g[3])


def exact_ellipse(R, centre, A0, t, npoints=400):
    """(x, y) of the exact ellipse at time t, and the semi-minor axis a."""
    a, _ = exact_axes(t * A0 / A_REFERENCE)
    th = np.linspace(0.0, 2.0 * np.pi, npoints)
    return centre[0] + R * a * np.cos(th), centre[1] + R * np.sin(th) / a, a


def figures(view):
    sim = view.sim
    pos, p = sim.field("position"), sim.field("pressure")
    geo = ellipse_setup(view.setup, sim.dim)
    fig = figure(11, 5.2)
    ax1, ax2 = fig.subplots(1, 2)
    dx = spacing(pos)
    particle_map(fig, ax1, pos, p, "pressure", sim.dim, dx=dx)
    if geo is not None:
        R, c, A0 = geo
        xe, ye, a = exact_ellipse(R, c, A0, sim.time)
        ax1.plot(xe, ye, label=f"exact ellipse (ODE), semi-axes {R * a:.4f}, {R / a:.4f}",
                 **exact_style())
        ax1.legend(fontsize=8, loc="lower right")
        tip = c[1] + R / a
        half = max(0.15 * R, 6 * dx)
        lim = (c[0] - half, c[0] + half, tip - 1.2 * half, tip + 0.4 * half)
        particle_map(fig, ax2, pos, p, "pressure", sim.dim, dx=dx, limits=lim, bar=False)
        ax2.plot(xe, ye, label="exact ellipse (ODE)", **exact_style())
        ymax = float(pos[:, 1].max())
        ax2.axhline(ymax, color="tab:red", ls=":", lw=1.0, label=f"max y {ymax:.4f}")
        ax2.set_title(f"the tip: max y {ymax:.4f} against the exact {tip:.4f} "
                      f"({100 * (ymax / tip - 1):+.2f}%)", fontsize=9)
        ax2.legend(fontsize=8, loc="lower right")
    else:
        ax2.set_visible(False)
        ax1.set_title("(no exact ellipse: the set-up is not a disc under u = (-A x, A y))",
                      fontsize=8)
    if view.title:
        fig.suptitle(view.title)
    return {"particles.png": fig}
