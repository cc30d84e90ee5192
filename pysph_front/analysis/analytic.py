"""The analytic comparison printed at the end of `sph run NAME` for the
classic cases with a known solution (issue 5): the case name picks a
module of this package whose ``analytic_report(name, sim, history)``
returns a dict with the reference, the errors and "lines" to print.  Cases
not listed (the drop cases) get none.
"""
from . import elliptical_drop, heat_diffusion, sod_shock, taylor_green

#: case name -> its module of pysph_front.analysis
CASES = {
    "elliptical_drop": elliptical_drop,
    "sod_shock": sod_shock,
    "sod_shock3d": sod_shock,
    "taylor_green": taylor_green,
    "heat_diffusion": heat_diffusion,
    "heat_diffusion2d": heat_diffusion,
}


def report(name, sim, history=None):
    """The analytic comparison of case ``name`` at the simulation's current
    state, or None when the case has none (or the simulation did not come
    from that case file)."""
    module = CASES.get(name)
    if module is None or getattr(sim, "case", None) is None or sim.case.name != name:
        return None
    try:
        return module.analytic_report(name, sim, history)
    except Exception as exc:   # a changed set-up must not lose the run's summary
        return {"error": f"{type(exc).__name__}: {exc}",
                "lines": [f"(no analytic comparison: {type(exc).__name__}: {exc})"]}
