"""The analytic comparison printed at the end of `sph run NAME` for the
classic cases with a known solution (issue 5): the case name picks a
validation module whose ``analytic_report(name, sim, history)`` returns a
dict with the reference, the errors and "lines" to print.  Cases not
listed (the drop cases) get none.
"""
import importlib

#: case name -> module of pysph_front.validation
CASES = {
    "elliptical_drop": "elliptical_drop",
    "sod_shock": "sod_shock",
    "sod_shock3d": "sod_shock",
    "taylor_green": "taylor_green",
    "heat_diffusion": "heat_diffusion",
    "heat_diffusion2d": "heat_diffusion",
}


def report(name, sim, history=None):
    """The analytic comparison of case ``name`` at the simulation's current
    state, or None when the case has none (or the simulation did not come
    from that case file)."""
    module = CASES.get(name)
    if module is None or getattr(sim, "case", None) is None or sim.case.name != name:
        return None
    mod = importlib.import_module(f".validation.{module}", __package__)
    try:
        return mod.analytic_report(name, sim, history)
    except Exception as exc:   # a changed set-up must not lose the run's summary
        return {"error": f"{type(exc).__name__}: {exc}",
                "lines": [f"(no analytic comparison: {type(exc).__name__}: {exc})"]}
