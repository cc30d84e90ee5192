"""pysph_front.plots: the plots of a run, by plot set.

Layer 4 of 7 (core < cases < analysis < plots < run < validation < cli):
it draws from a simulation, its history and summary, imports core, cases
(a run's set-up, from its case file when the folder does not record it)
and analysis (the exact answers), and runs nothing.

Each case names its set in [output]
``plots`` (true: the default set "drop"; false: none), and each set draws
the analytic answer over the measurement wherever one exists.

    drop             particles.png (3D: a slice), profile.png, history.png
    sod_shock        shock_tube.png (rho, u, p, e against x; exact Riemann solution)
    elliptical_drop  particles.png with the exact ellipse (Monaghan's ODE)
    taylor_green     decay.png (KE, log, with exp(-16 pi^2 nu t / L^2)), velocity.png
    heat_diffusion   temperature.png (T with the analytic profile)

Every set writes history.png too.  A set is a module of this package with
FILES, ``figures(view) -> {file name: Figure}`` and, for the movie
(plots.movie), MOVIE_FIELD or ``movie_profile(view)``.  Figures are
returned before they are written, so a test (or a notebook) can look at
the lines: an analytic curve is a Line2D whose label starts with "exact"
or "analytic".
"""
import dataclasses
import importlib
import pathlib

from ..cases.schema import PLOT_SETS
from ._style import figure as _figure  # noqa: F401  (the report's figures use it)
from .drop import particles_png, profile_png  # noqa: F401  (scripts of before plot sets)
from .history import figure_history, history_png  # noqa: F401

DEFAULT_SET = "drop"


@dataclasses.dataclass
class RunView:
    """What a plot set draws from: the final state, the history, the
    summary dict and the case's set-up (a _setup.Setup or None)."""
    sim: object
    history: object
    summary: dict
    setup: object = None
    title: str = ""


def set_module(name):
    """The module of plot set ``name``."""
    if name not in PLOT_SETS:
        raise ValueError(f"unknown plot set {name!r}; plot sets: {', '.join(PLOT_SETS)}")
    return importlib.import_module(f".{name}", __name__)


def set_name(setup):
    """The plot set a set-up asks for ([output] plots; true, false or
    absent: the default)."""
    value = setup.get("output", "plots", True) if setup is not None else True
    return value if isinstance(value, str) else DEFAULT_SET


def all_files():
    """Every file name a plot set can write (for clearing a folder)."""
    names = {"movie.mp4", "movie.gif"}
    for s in PLOT_SETS:
        names.update(set_module(s).FILES)
    return sorted(names)


def view_of(sim, history, summary, setup=None):
    from ._setup import resolve
    setup = resolve(sim, summary) if setup is None else setup
    case = summary.get("case", "") or (setup.name if setup is not None else "")
    title = (f"{case}: t = {sim.time:.4g} (reduced units), {sim.n} particles, "
             f"{sim.dim}D, kernel {sim.kernel}")
    return RunView(sim, history, summary, setup, title)


def make_figures(sim, history, summary, plot_set=None, setup=None):
    """{file name: Figure} of the run's plot set (default: the one its
    set-up names)."""
    view = view_of(sim, history, summary, setup)
    name = plot_set or set_name(view.setup)
    figs = dict(set_module(name).figures(view))
    if len(history.rows) >= 2:
        figs["history.png"] = figure_history(history, sim, view.title)
    return figs


def plot_state(folder, sim, history, summary, plot_set=None, setup=None):
    """Write the run's plot set into ``folder``; returns the file names."""
    folder = pathlib.Path(folder)
    figs = make_figures(sim, history, summary, plot_set, setup)
    for name, fig in figs.items():
        fig.savefig(folder / name)
    return list(figs)
