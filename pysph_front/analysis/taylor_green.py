"""The Taylor-Green vortex's analytic answer: the kinetic energy decays as
exp(-16 pi^2 nu t / L^2); the rate fitted to a run's history, and the
comparison `sph run taylor_green` prints.  The validation module
(validation.taylor_green) judges it; the plot set (plots.taylor_green)
draws the exact decay.
"""
import math

import numpy as np

from .numbers import pct


def exact_rate(nu, L=1.0):
    return 16.0 * math.pi**2 * nu / L**2


def fit_rate(t, ke):
    """-slope of log KE(t), least squares."""
    t, ke = np.asarray(t), np.asarray(ke)
    return float(-np.polyfit(t, np.log(ke), 1)[0])


def analytic_report(name, sim, history=None):
    """For `sph run taylor_green`: the decay rate fitted to the run's
    kinetic-energy history."""
    nu = sim.get("eta") / sim.get("rho0")
    L = sim.get("box_max_x") - sim.get("box_min_x")
    ex = exact_rate(nu, L)
    out = {"reference": "KE ~ exp(-16 pi^2 nu t / L^2)", "exact_rate": ex}
    rows = history.rows if history is not None else []
    if len(rows) >= 3:
        t = np.array([r["time"] for r in rows])
        ke = np.array([r["kinetic"] for r in rows])
        rate = fit_rate(t, ke)
        out.update(rate=rate, error=rate / ex - 1)
        out["lines"] = [f"kinetic energy decay rate (fit of log KE over t = 0..{t[-1]:.4g}): "
                        f"{rate:.4f} vs exact 16 pi^2 nu / L^2 = {ex:.4f} "
                        f"({pct(rate / ex - 1)})"]
    else:
        out["lines"] = [f"exact decay rate 16 pi^2 nu / L^2 = {ex:.4f} (too few history rows "
                        "to fit)"]
    return out
