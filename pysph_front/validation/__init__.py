"""pysph_front.validation: the validation report: every case of the paper
and every law it must obey.

Layer 6 of 7 (core < cases < analysis < plots < run < validation < cli):
each module runs simulations (run), measures them (analysis) and draws its
figures (plots); only the report tool (cli.report) imports this package.

Each module of this package is one validation (formation, kernels, laplace,
oscillation, collision, ...) and defines

    TITLE = "one line"
    ORDER = 10                        # position in the report
    def validate(mode, out_dir) -> Result

where ``mode`` is "quick" (the whole report in a few minutes: small drops,
short runs) or "full" (the resolutions the report quotes), and ``out_dir``
a folder for the run outputs and figures.

Verdicts.  Every Row carries one: PASS or FAIL, computed from the measured
value against the law or claim *and the tolerance its law column states*
(``judged(...)``), with the basis of that tolerance (LAW, CLAIM or
REGRESSION: a band fitted to libsph's own runs is a regression bound and is
labelled so); or MEASURED, a number reported for information with no law
to compare it with.  There is no default: a row without a verdict raises.
Where libsph does not meet a law the row fails and the module's text says
why; a tolerance is never widened after a run.

Time budget.  ``sph report --quick`` runs every module in turn and is part
of the ``slow`` test suite, so the quick mode of each module must stay near
**one minute of wall time on 2 cores** (the whole quick report a few
minutes; the report records each module's wall time); a module that needs
more in quick mode should shrink its drops or shorten its runs there and
say so in its text.  The full mode has no fixed budget: each module states
its resolutions and the report records the run time of every module (the
"Run times" table of report/README.md).  ``discover()`` finds them all, so
adding a validation is adding a module.  ``pysph_front.cli.report`` runs them and
writes report/README.md.
"""
import dataclasses
import importlib
import pathlib
import pkgutil

import numpy as np


#: the verdicts of a row: the measured value against the stated law and
#: tolerance (pass / fail), or a number reported for information with no law
#: to compare it with (measured).  There is no default: a row must say.
PASS, FAIL, MEASURED = "pass", "fail", "measured"
VERDICTS = (PASS, FAIL, MEASURED)

#: where a pass / fail row's tolerance comes from: a physics law (with the
#: band the validation justifies), a claim of the paper or of docs/cases.md's
#: reference runs, or a regression bound fitted to libsph's own runs (which
#: guards against change, not against the law).  A measured row has none.
LAW, CLAIM, REGRESSION = "law", "claim", "regression"
BASES = (LAW, CLAIM, REGRESSION)


def judged(ok):
    """PASS or FAIL from a comparison's outcome (a bool or numpy bool; None
    or anything else is a programming error, not a verdict)."""
    if not isinstance(ok, (bool, np.bool_)):
        raise TypeError(f"a verdict needs a bool comparison, got {ok!r}")
    return PASS if ok else FAIL


@dataclasses.dataclass
class Row:
    """One line of the report table.

    verdict: PASS / FAIL (``judged(measured within the stated tolerance)``)
    or MEASURED; basis: for PASS / FAIL, where the tolerance comes from
    (LAW, CLAIM or REGRESSION), "" for MEASURED.  Both are required: a row
    built without a verdict raises, so nothing passes without a comparison.
    """
    case: str          # e.g. "laplace2d"
    quantity: str      # e.g. "surface tension sigma (slope of dp vs 1/R)"
    law: str           # the law or claim with its tolerance, e.g. "8.2 within 3%"
    ours: str          # our measured value, formatted, with uncertainty
    error: str         # relative error / deviation, formatted
    verdict: str       # PASS, FAIL or MEASURED
    basis: str = ""    # LAW, CLAIM or REGRESSION for PASS / FAIL rows

    def __post_init__(self):
        if self.verdict not in VERDICTS:
            raise ValueError(f"row {self.case!r} / {self.quantity!r}: verdict must be one of "
                             f"{', '.join(VERDICTS)}, got {self.verdict!r}")
        if self.verdict == MEASURED:
            if self.basis:
                raise ValueError(f"row {self.case!r} / {self.quantity!r}: a measured row has "
                                 f"no tolerance basis, got {self.basis!r}")
        elif self.basis not in BASES:
            raise ValueError(f"row {self.case!r} / {self.quantity!r}: a {self.verdict} row "
                             f"needs a basis, one of {', '.join(BASES)}, got {self.basis!r}")

    @property
    def failed(self):
        return self.verdict == FAIL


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
