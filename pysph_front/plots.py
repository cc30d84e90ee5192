"""PNG plots of a run: the final particles coloured by density and by
temperature, the energy and temperature histories, and radial profiles.

Uses matplotlib's object API with the Agg canvas (no pyplot, no global
backend change, no display needed)."""
import numpy as np

from . import analysis


def _figure(w, h):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=(w, h), dpi=110, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _marker_area(pos, spacing, panel_inches):
    """Marker area (points^2) so a marker spans about one particle spacing
    on a panel about panel_inches wide."""
    span = float(max(np.ptp(pos[:, 0]), np.ptp(pos[:, 1]))) + 2 * spacing
    return max(1.0, (spacing / span * panel_inches * 0.65 * 72) ** 2)


def particles_png(path, pos, fields, title=""):
    """Scatter plots of positions (x-y; 3D projected, sorted by z), one panel
    per entry of fields = {label: values}."""
    pos = np.asarray(pos)
    fig = _figure(5.2 * len(fields), 4.6)
    axes = fig.subplots(1, len(fields), squeeze=False)[0]
    order = np.argsort(pos[:, 2]) if pos.shape[1] == 3 else np.arange(len(pos))
    xy = pos[order, :2] if pos.shape[1] >= 2 else np.stack([pos[:, 0], np.zeros(len(pos))], 1)
    spacing = analysis.clustering(pos)["median_nn"]
    spacing = spacing if np.isfinite(spacing) else 1.0
    area = _marker_area(xy, spacing, 5.2)
    for ax, (label, values) in zip(axes, fields.items()):
        sc = ax.scatter(xy[:, 0], xy[:, 1], c=np.asarray(values)[order],
                        s=area, cmap="viridis", linewidths=0)
        ax.set_aspect("equal")
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        ax.set_title(label)
        fig.colorbar(sc, ax=ax, shrink=0.85)
    if title:
        fig.suptitle(title)
    fig.savefig(path)


def history_png(path, history, title=""):
    """Energies (kinetic, internal, total) and mean temperature against time."""
    t = np.array(history.column("time"))
    fig = _figure(10, 4)
    ax1, ax2 = fig.subplots(1, 2)
    for key in ("kinetic", "internal", "total"):
        ax1.plot(t, history.column(key), label=key)
    ax1.set_xlabel("t")
    ax1.set_ylabel("energy")
    ax1.legend()
    ax2.plot(t, history.column("mean_temperature"), color="tab:red")
    ax2.set_xlabel("t")
    ax2.set_ylabel("mean temperature")
    if title:
        fig.suptitle(title)
    fig.savefig(path)


def profile_png(path, pos, density, temperature, centre, rho_liquid=None, title=""):
    """Density and temperature against distance from the drop centre."""
    nbins = int(np.clip(np.sqrt(len(pos)) / 2, 5, 40))
    r_mid, rho, _ = analysis.radial_profile(pos, density, centre, nbins)
    _, T, _ = analysis.radial_profile(pos, temperature, centre, nbins)
    fig = _figure(10, 4)
    ax1, ax2 = fig.subplots(1, 2)
    ax1.plot(r_mid, rho, "o-")
    if rho_liquid is not None:
        ax1.axhline(rho_liquid, color="grey", ls="--", label="binodal liquid")
        ax1.legend()
    ax1.set_xlabel("r")
    ax1.set_ylabel("density")
    ax2.plot(r_mid, T, "o-", color="tab:red")
    ax2.set_xlabel("r")
    ax2.set_ylabel("temperature")
    if title:
        fig.suptitle(title)
    fig.savefig(path)


def plot_state(folder, sim, history, summary):
    """Write particles.png, history.png and profile.png into folder; returns
    their file names."""
    import pathlib
    folder = pathlib.Path(folder)
    title = f"{summary.get('case', '')}: t = {sim.time:.4g}, {sim.n} particles, {sim.kernel}"
    pos = sim.field("position")
    rho, T = sim.field("density"), sim.field("temperature")
    particles_png(folder / "particles.png", pos, {"density": rho, "temperature": T}, title)
    names = ["particles.png"]
    if len(history.rows) >= 2:
        history_png(folder / "history.png", history, summary.get("case", ""))
        names.append("history.png")
    drop = summary.get("drop")
    if drop:
        b = summary.get("binodal") or {}
        profile_png(folder / "profile.png", pos, rho, T, drop["centre"],
                    b.get("rho_liquid"), title)
        names.append("profile.png")
    return names
