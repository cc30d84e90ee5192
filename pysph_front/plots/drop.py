"""The drop cases' plots (the default set): particles.png (the particles
coloured by density and by temperature; in 3D the slice one spacing thick
through the drop's centre, not a projection that would hide the interior)
and profile.png (density and temperature against the distance from the
drop's centre, with the binodal liquid density of the vdW EOS).
"""
import numpy as np

from .. import analysis
from ._style import figure, label, particle_map, plain, spacing

FILES = ("particles.png", "history.png", "profile.png")
#: the movie's colour
MOVIE_FIELD = "density"


def figure_particles(pos, fields, dim, centre=None, title=""):
    """One panel per entry of fields = {field name: values}."""
    pos = np.asarray(pos, dtype=float)
    fig = figure(5.2 * len(fields), 4.6)
    axes = fig.subplots(1, len(fields), squeeze=False)[0]
    dx = spacing(pos)
    c = pos.mean(axis=0) if centre is None else np.asarray(centre, dtype=float)
    for ax, (name, values) in zip(axes, fields.items()):
        _, _, shown = particle_map(fig, ax, pos, values, name, dim, dx=dx, centre=c)
        if dim == 3:
            z = c[2] if abs(c[2]) > 1e-6 * dx else 0.0     # not '3.5e-18'
            ax.set_title(f"slice |z - {z:.4g}| < {dx:.3g} ({shown} of {len(pos)} "
                         "particles)", fontsize=9)
    if title:
        fig.suptitle(title)
    return fig


def figure_profile(pos, density, temperature, centre, dim, rho_liquid=None, title=""):
    """Density and temperature in shells around the drop's centre."""
    nbins = int(np.clip(np.sqrt(len(pos)) / 2, 5, 40))
    r_mid, rho, _ = analysis.radial_profile(pos, density, centre, nbins)
    _, T, _ = analysis.radial_profile(pos, temperature, centre, nbins)
    fig = figure(10, 4)
    ax1, ax2 = fig.subplots(1, 2)
    ax1.plot(r_mid, rho, "o-", label="SPH (shell means)")
    if rho_liquid is not None:
        ax1.axhline(rho_liquid, color="k", ls="--", lw=1.0,
                    label=f"binodal liquid density {rho_liquid:.4g}")
    ax1.legend(fontsize=8)
    ax1.set_ylabel(label("density", dim))
    ax2.plot(r_mid, T, "o-", color="tab:red")
    ax2.set_ylabel(label("temperature", dim))
    shell = "r (spherical shells)" if dim == 3 else "r"
    for ax in (ax1, ax2):
        ax.set_xlabel(label("length", dim, shell))
        plain(ax)
    if title:
        fig.suptitle(title)
    return fig


def figures(view):
    """{file name: Figure} of the drop set (history.png is the package's)."""
    sim, summary = view.sim, view.summary
    pos = sim.field("position")
    rho, T = sim.field("density"), sim.field("temperature")
    drop = summary.get("drop")
    centre = drop["centre"] if drop else None
    out = {"particles.png": figure_particles(pos, {"density": rho, "temperature": T},
                                             sim.dim, centre, view.title)}
    if drop:
        b = summary.get("binodal") or {}
        out["profile.png"] = figure_profile(pos, rho, T, drop["centre"], sim.dim,
                                            b.get("rho_liquid"), view.title)
    return out


# the plots of pysph_front before plot sets (kept for scripts)
def particles_png(path, pos, fields, title=""):
    pos = np.asarray(pos)
    figure_particles(pos, fields, pos.shape[1], title=title).savefig(path)


def profile_png(path, pos, density, temperature, centre, rho_liquid=None, title=""):
    pos = np.asarray(pos)
    figure_profile(pos, density, temperature, centre, pos.shape[1], rho_liquid,
                   title).savefig(path)
