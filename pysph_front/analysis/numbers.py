"""Numbers as the printed comparisons and the report's table cells show
them: 'nan' stays visible, deviations are signed."""
import math


def g(x, digits=4):
    """A number with ``digits`` significant digits, 'nan' kept visible."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "nan"
    return f"{x:.{digits}g}"


def pct(x, digits=2):
    """A relative deviation as a signed percentage."""
    if x is None or not math.isfinite(x):
        return "nan"
    return f"{100 * x:+.{digits}f}%"


def pm(x, e, digits=2):
    """'x +- e' with e to ``digits`` significant digits and x to match."""
    if not (math.isfinite(x) and math.isfinite(e)) or e <= 0:
        return g(x)
    dec = max(0, digits - 1 - int(math.floor(math.log10(abs(e)))))
    return f"{x:.{dec}f} ± {e:.{dec}f}"
