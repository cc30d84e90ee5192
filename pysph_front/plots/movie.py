"""An animation of a run's snapshots (``sph plot DIR --movie``): MP4
through ffmpeg when it is installed (Debian's ffmpeg package), else an
animated GIF through Pillow (which comes with matplotlib).

Each frame is the plot set's picture of one snapshot: the particles
coloured by the set's field (3D: the slice through the centre), or, for
the 1D cases (and the shock tube in 3D), the profile against x with the
analytic solution at the snapshot's time.  Colour range and axes are fixed
over the whole series (a first pass over the snapshots finds them), so a
change of colour is a change of the field, not of the scale.  The movie is
written under a temporary name and renamed when complete.
"""
import json
import math
import os
import pathlib
import shutil

import numpy as np

from ..core.errors import STATUS, SnapshotIOError
from ..core.history import History
from ..core.simulation import SimulationBase
from ..core.snapshots import list_snapshots
from . import RunView, set_module, set_name
from ._setup import resolve
from ._style import exact_style, figure, label, particle_map, plain, spacing

DPI = 90


def frame_rate(n):
    """Frames per second: a series of n snapshots lasts about 4 to 8 s."""
    return int(min(24, max(2, round(n / 6))))


def _values(sim, name):
    if name == "speed":
        return np.linalg.norm(sim.field("velocity"), axis=1)
    return sim.field(name)


class _Frames:
    """The frames of one plot set over one series."""

    def __init__(self, module, setup, summary):
        self.module, self.setup, self.summary = module, setup, summary
        self.case = summary.get("case", "") or (setup.name if setup is not None else "")
        self.lo = self.hi = None      # value range, then the axes' limits
        self.box = None
        self.dx = None

    def data(self, sim):
        """('profile', dict) or ('map', (positions, values, field))."""
        view = RunView(sim, History(), self.summary, self.setup)
        prof = getattr(self.module, "movie_profile", None)
        p = prof(view) if prof is not None else None
        if p is not None or sim.dim == 1:
            if p is None:
                field = getattr(self.module, "MOVIE_FIELD", "density")
                p = {"x": sim.field("position")[:, 0], "y": _values(sim, field),
                     "name": field, "exact": None}
            return "profile", p
        field = getattr(self.module, "MOVIE_FIELD", "density")
        return "map", (sim.field("position"), _values(sim, field), field)

    def scan(self, sim):
        """Widen the value range and the axes to this snapshot."""
        kind, d = self.data(sim)
        if kind == "profile":
            xs = [d["x"]] + ([d["exact"][0]] if d["exact"] is not None else [])
            ys = [d["y"]] + ([d["exact"][1]] if d["exact"] is not None else [])
            box = [min(a.min() for a in xs), max(a.max() for a in xs),
                   min(a.min() for a in ys), max(a.max() for a in ys)]
        else:
            pos, values, _ = d
            if self.dx is None:
                self.dx = spacing(pos)
            box = [pos[:, 0].min(), pos[:, 0].max(), pos[:, 1].min(), pos[:, 1].max(),
                   values.min(), values.max()]
        self.box = box if self.box is None else \
            [min(a, b) if i % 2 == 0 else max(a, b) for i, (a, b) in enumerate(zip(self.box, box))]

    def limits(self):
        """(xmin, xmax, ymin, ymax) with a margin."""
        x0, x1, y0, y1 = self.box[:4]
        mx, my = 0.05 * (x1 - x0 or 1.0), 0.05 * (y1 - y0 or 1.0)
        return x0 - mx, x1 + mx, y0 - my, y1 + my

    def draw(self, fig, sim):
        fig.clear()
        ax = fig.subplots()
        kind, d = self.data(sim)
        lim = self.limits()
        if kind == "profile":
            ax.plot(d["x"], d["y"], ".", ms=2.5, color="tab:blue", label="SPH")
            if d["exact"] is not None:
                ax.plot(*d["exact"], label="exact", **exact_style())
                ax.legend(fontsize=8, loc="best")
            ax.set_xlim(lim[0], lim[1])
            ax.set_ylim(lim[2], lim[3])
            ax.set_xlabel(label("length", sim.dim, "x"))
            ax.set_ylabel(label(d["name"], sim.dim))
            plain(ax)
        else:
            pos, values, field = d
            vmin, vmax = self.box[4], self.box[5]
            if not vmax > vmin:
                vmin, vmax = vmin - 0.5 * abs(vmin or 1.0), vmax + 0.5 * abs(vmax or 1.0)
            particle_map(fig, ax, pos, values, field, sim.dim, dx=self.dx,
                         centre=pos.mean(axis=0), vmin=vmin, vmax=vmax, limits=lim)
        cut = f", slice |z - z_centre| < {self.dx:.3g}" if kind == "map" and sim.dim == 3 else ""
        ax.set_title(f"{self.case}: t = {sim.time:.4g}, step {sim.step_count}{cut}",
                     fontsize=10)


def _writer(fps):
    from matplotlib import animation
    if shutil.which("ffmpeg"):
        # yuv420p: the pixel format every player decodes
        return animation.FFMpegWriter(fps=fps, codec="libx264",
                                      extra_args=["-pix_fmt", "yuv420p"]), "mp4"
    return animation.PillowWriter(fps=fps), "gif"


def write_movie(folder, plot_set=None, fps=None, progress=True):
    """Write folder/movie.mp4 (ffmpeg) or folder/movie.gif (Pillow) from
    the snapshots of a run folder; returns its path."""
    from tqdm import tqdm
    folder = pathlib.Path(folder)
    snaps = [p for _, p in list_snapshots(folder)]
    if len(snaps) < 2:
        raise SnapshotIOError(STATUS["SPH_ERR_IO"],
                              f"a movie needs at least 2 snapshots in {folder}, "
                              f"found {len(snaps)}")
    summary = {}
    if (folder / "summary.json").exists():
        try:
            summary = json.loads((folder / "summary.json").read_text())
        except ValueError:
            summary = {}
    with SimulationBase.read(snaps[0]) as sim:
        setup = resolve(sim, summary)
    frames = _Frames(set_module(plot_set or set_name(setup)), setup, summary)
    fps = fps or frame_rate(len(snaps))
    if not (isinstance(fps, (int, float)) and math.isfinite(fps) and fps > 0):
        raise ValueError(f"fps must be a number > 0, got {fps!r}")
    writer, ext = _writer(fps)
    path = folder / f"movie.{ext}"
    tmp = folder / f"movie.partial.{ext}"
    bar = tqdm(total=2 * len(snaps), desc="movie", unit="frame", disable=None if progress else True)
    try:
        for p in snaps:                    # pass 1: the ranges
            with SimulationBase.read(p) as sim:
                frames.scan(sim)
            bar.update(1)
        fig = figure(7.0, 5.6)
        with writer.saving(fig, str(tmp), dpi=DPI):
            for p in snaps:                # pass 2: the frames
                with SimulationBase.read(p) as sim:
                    frames.draw(fig, sim)
                writer.grab_frame()
                bar.update(1)
        os.replace(tmp, path)
    finally:
        bar.close()
        if tmp.exists():
            tmp.unlink()
    return path
