"""What a plot set knows of a run's set-up: the case's resolved tables
(overrides included), from which the analytic answers take their
parameters (the Sod states, the heat-diffusion profile, the strain rate of
the elliptical drop, the box of the Taylor-Green vortex).

A simulation built from a case carries it (``sim.case``); a run folder
records it in summary.json ("setup"); failing both (an older folder) the
case file named in summary.json is read, and trusted only when it builds
as many particles as the snapshot holds.
"""
from ..core.errors import SphError


class Setup:
    """A case's name and its tables: ``get(table, key, default)``."""

    def __init__(self, name, tables):
        self.name = name
        self.tables = {t: dict(v) for t, v in (tables or {}).items()}

    def get(self, table, key, default=None):
        return self.tables.get(table, {}).get(key, default)

    def has(self, table, key):
        return key in self.tables.get(table, {})


def from_case_file(name, sim):
    """The Setup of case file ``name`` if it describes ``sim`` (same
    dimension and particle count), else None."""
    from ..cases.case import list_cases, read_case
    from ..cases.particles import particles
    from ..core.keys import lib_keys
    if name not in list_cases():
        return None
    try:
        case = read_case(name).validate(lib_keys(sim.dim, sim.kernel, sim.eos))
        if case.get("domain", "dim", 2) != sim.dim:
            return None
        if len(particles(case, sim.dim)[0]) != sim.n:
            return None
    except (SphError, ValueError, OSError):
        return None
    return Setup(case.name, case.tables)


def resolve(sim, summary=None):
    """The Setup of the run ``sim`` belongs to, or None when unknown."""
    case = getattr(sim, "case", None)
    if case is not None:
        return Setup(case.name, case.tables)
    summary = summary or {}
    if isinstance(summary.get("setup"), dict):
        return Setup(summary.get("case", ""), summary["setup"])
    name = summary.get("case")
    return from_case_file(name, sim) if isinstance(name, str) and name else None
