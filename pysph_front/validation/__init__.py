"""The validation report: every case of the paper and every law it must obey.

Each module of this package is one validation (formation, kernels, laplace,
oscillation, collision, ...) and defines

    TITLE = "one line"
    ORDER = 10                        # position in the report
    def validate(mode, out_dir) -> Result

where ``mode`` is "quick" (the whole report in a few minutes: small drops,
short runs) or "full" (the resolutions the report quotes), and ``out_dir``
a folder for the run outputs and figures.

Time budget.  ``sph report --quick`` runs every module in turn and is part
of the ``slow`` test suite, so the quick mode of each module must stay near
**one minute of wall time on 2 cores** (the whole quick report a few
minutes: tests/python/test_slow_report.py checks it); a module that needs
more in quick mode should shrink its drops or shorten its runs there and
say so in its text.  The full mode has no fixed budget: each module states
its resolutions and the report records the run time of every module (the
"Run times" table of report/README.md).  ``discover()`` finds them all, so
adding a validation is adding a module.  ``pysph_front.report`` runs them and
writes report/README.md.
"""
import dataclasses
import importlib
import pathlib
import pkgutil


@dataclasses.dataclass
class Row:
    """One line of the report table."""
    case: str          # e.g. "laplace2d"
    quantity: str      # e.g. "surface tension sigma (slope of dp vs 1/R)"
    law: str           # the law or paper claim, e.g. "dp = sigma / R (linear)"
    ours: str          # our measured value, formatted, with uncertainty
    error: str         # relative error / deviation / verdict, formatted
    ok: bool = True    # within the tolerance the validation justifies


@dataclasses.dataclass
class Result:
    """What one validation contributes to the report."""
    rows: list
    figures: list = dataclasses.field(default_factory=list)   # PNG paths
    text: str = ""     # markdown: parameters, choices, what disagrees and why
    seconds: float = 0.0


def discover():
    """The validation modules, in report order."""
    mods = []
    for info in pkgutil.iter_modules([str(pathlib.Path(__file__).parent)]):
        if info.name.startswith("_"):
            continue
        mod = importlib.import_module(f"{__name__}.{info.name}")
        if hasattr(mod, "validate"):
            mods.append(mod)
    return sorted(mods, key=lambda m: (getattr(m, "ORDER", 100), m.__name__))
