"""What every plot of a run shares: the figure (matplotlib's object API on
the Agg canvas: no pyplot, no global backend, no display), axis labels with
the quantity and its unit, colour bars that say what they show, tick labels
without offsets, and particle maps with markers about one spacing wide.

Units are libsph's reduced units (the case's a, b, k, m; field_info's
"mass/length^d" written for the run's dimension).
"""
import numpy as np

from .. import analysis
from ..core.tables import field_info

#: the quantity each field is named by on an axis or a colour bar
QUANTITY = {
    "density": "density ρ", "pressure": "pressure p", "temperature": "temperature T",
    "internal_energy": "specific internal energy e", "velocity": "velocity u",
    "speed": "speed |u|", "position": "position", "density_long": "long-range density ρ_H",
    "sound_speed": "sound speed c", "mass": "mass m",
}
#: units of quantities that are not libsph fields
UNITS = {"speed": "length/time", "energy": "energy", "time": "time", "length": "length",
         "vorticity": "1/time"}
_SUPER = {"1": "", "2": "²", "3": "³"}


def figure(w, h):
    """An empty w x h inch figure on its own Agg canvas."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=(w, h), dpi=110, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def unit(name, dim):
    """The reduced unit of a field or quantity, for dimension ``dim``:
    'mass/length²' for density in 2D."""
    u = UNITS.get(name)
    if u is None:
        try:
            u = field_info(name)["units"]
        except Exception:        # not a field: no unit to show
            return ""
    if u == "temperature":   # k T is a specific energy (e = k T for a gas)
        u = "(energy/mass)/k"
    u = u.replace("^d", "^" + str(dim))
    for p, s in _SUPER.items():
        u = u.replace("^" + p, s)
    return "dimensionless" if u == "1" else u


def label(name, dim, quantity=None):
    """'density ρ [mass/length²]': the quantity and its reduced unit."""
    q = quantity or QUANTITY.get(name, name.replace("_", " "))
    u = unit(name, dim)
    return f"{q} [{u}]" if u else q


def plain(ax, x=True, y=True):
    """Tick labels as plain numbers: no offset ('+1.42e3') that would make
    a 4e-5 wiggle look like an oscillation.  (A scale factor such as
    '1e-5' stays: it multiplies, it does not hide the level.)"""
    for on, axis in ((x, ax.xaxis), (y, ax.yaxis)):
        fmt = axis.get_major_formatter()
        if on and hasattr(fmt, "set_useOffset"):
            fmt.set_useOffset(False)


def level_span(ax, values, rel=0.02):
    """y limits spanning at least ``rel`` of the level of ``values``, so
    round-off around a held value (a thermostatted T, a conserved energy)
    is drawn as the flat line it is; the drift panel shows the detail."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return
    lo, hi = float(v.min()), float(v.max())
    level = max(abs(lo), abs(hi))
    need = rel * level
    if level > 0 and hi - lo < need:
        mid = 0.5 * (lo + hi)
        ax.set_ylim(mid - 0.5 * need, mid + 0.5 * need)


def colorbar(fig, mappable, ax, name, dim, quantity=None):
    """A colour bar labelled with the quantity and its unit, plain ticks."""
    cb = fig.colorbar(mappable, ax=ax, shrink=0.85)
    cb.set_label(label(name, dim, quantity))
    if hasattr(cb.formatter, "set_useOffset"):
        cb.formatter.set_useOffset(False)
        cb.update_ticks()
    return cb


def spacing(pos):
    """The median nearest-neighbour distance (1 when undefined)."""
    s = analysis.clustering(np.asarray(pos))["median_nn"] if len(pos) > 1 else np.nan
    return float(s) if np.isfinite(s) else 1.0


def marker_area(xy, dx, panel_inches, limits=None):
    """Marker area (points^2) so a marker spans about one particle spacing
    ``dx`` on a panel about panel_inches wide showing ``limits``
    ((xmin, xmax, ymin, ymax), default: the extent of xy)."""
    if limits is None:
        span = float(max(np.ptp(xy[:, 0]), np.ptp(xy[:, 1]))) if len(xy) else 0.0
    else:
        span = max(limits[1] - limits[0], limits[3] - limits[2])
    span += 2 * dx
    return max(1.0, (dx / span * panel_inches * 0.65 * 72) ** 2)


def slice_3d(pos, centre, dx):
    """The particles of the slab |z - centre_z| < dx (one spacing thick,
    so a 3D drop is cut, not projected): a boolean mask."""
    return np.abs(pos[:, 2] - centre[2]) < dx


def particle_map(fig, ax, pos, values, name, dim, dx=None, centre=None, vmin=None, vmax=None,
                 cmap="viridis", quantity=None, limits=None, bar=True):
    """Particles in the x-y plane coloured by ``values`` (3D: the slice
    through ``centre``), with a labelled colour bar.  Returns (the scatter,
    the colour bar or None, the number of particles drawn)."""
    pos = np.asarray(pos, dtype=float)
    values = np.asarray(values, dtype=float)
    dx = spacing(pos) if dx is None else dx
    if dim == 3:
        c = pos.mean(axis=0) if centre is None else np.asarray(centre, dtype=float)
        keep = slice_3d(pos, c, dx)
        pos, values = pos[keep], values[keep]
    xy = pos[:, :2] if dim >= 2 else np.stack([pos[:, 0], np.zeros(len(pos))], 1)
    sc = ax.scatter(xy[:, 0], xy[:, 1], c=values, s=marker_area(xy, dx, 4.5, limits),
                    cmap=cmap, vmin=vmin, vmax=vmax, linewidths=0)
    ax.set_aspect("equal")
    ax.set_xlabel(label("length", dim, "x"))
    ax.set_ylabel(label("length", dim, "y"))
    if limits is not None:
        ax.set_xlim(limits[0], limits[1])
        ax.set_ylim(limits[2], limits[3])
    plain(ax)
    cb = colorbar(fig, sc, ax, name, dim, quantity) if bar else None
    return sc, cb, len(xy)


def exact_style():
    """How an analytic answer is drawn over the measurement."""
    return {"color": "k", "lw": 1.0, "zorder": 5}
