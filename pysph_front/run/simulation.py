"""Simulation: the public simulation object, ``pysph_front.Simulation``.

It is core's SimulationBase (set-up, stepping, fields, snapshots) with
``run()``: stepping to an end time with snapshots, history, progress, plots
and a summary (runner.run).  That run needs the case, plot and summary
layers, which themselves build on core, so the class that offers it is
defined here, above them, and core stays free of upward imports.
"""
from ..core.simulation import SimulationBase
from .runner import run as _run


class Simulation(SimulationBase):
    """A libsph simulation in ``dim`` dimensions.

    kernel, eos: registry names (see ``kernels()``, ``eos_names()``).
    params: parameter and option keys (docs/cases.md vocabulary), as in ``set``.
    """

    def run(self, t_end=None, steps=None, snapshot_every=None, out=None,
            progress=True, **kwargs):
        """Run with snapshots, history, plots and a summary: see
        pysph_front.run.runner.run.  Returns the summary dict."""
        return _run(self, t_end=t_end, steps=steps, snapshot_every=snapshot_every,
                    out=out, progress=progress, **kwargs)
