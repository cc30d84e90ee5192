"""Number formatting (analysis.numbers: the report's table cells) and the
figures shared by the validation modules."""
from ..analysis.numbers import g, pct, pm  # noqa: F401  (re-exported to the modules)
from ..plots import _figure


def figure(w, h):
    """A matplotlib figure of w x h inches (the report's style)."""
    return _figure(w, h)
