"""The elliptical drop's analytic answer (Monaghan 1994): the semi-axes of
the stretching ellipse from their ODE (RK4), the measured semi-major axis
of the particles against it, and the comparison `sph run elliptical_drop`
prints.  The validation module (validation.elliptical_drop) judges these
numbers; the plot set (plots.elliptical_drop) draws the exact ellipse.
"""
import math

import numpy as np

from ..cases.particles import particles
from .numbers import pct


def initial_positions(sim):
    """The positions a case-built simulation started from (rebuilt from
    its case: the simulation only holds the current ones)."""
    return particles(sim.case, sim.dim)[0]


def exact_axes(t, steps=None):
    """(a, A) at time t: the semi-minor axis and the strain rate, RK4."""
    def f(y):
        A, a = y
        return np.array([A * A * (a**4 - 1) / (a**4 + 1), -a * A])
    y = np.array([100.0, 1.0])
    n = steps or max(200, int(math.ceil(t / 2e-6)))
    dt = t / n
    for _ in range(n):
        k1 = f(y)
        k2 = f(y + 0.5 * dt * k1)
        k3 = f(y + 0.5 * dt * k2)
        k4 = f(y + dt * k3)
        y = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return y[1], y[0]


def semi_major(pos, pos0):
    """(max y, moment-based semi-major axis ratio) of the particles."""
    y, y0 = pos[:, 1] - pos[:, 1].mean(), pos0[:, 1] - pos0[:, 1].mean()
    return float(pos[:, 1].max()), float(math.sqrt(np.mean(y**2) / np.mean(y0**2)))


def measure(pos, pos0, t):
    a, _ = exact_axes(t)
    b = 1.0 / a
    ymax, ratio = semi_major(pos, pos0)
    return {"t": t, "exact": b, "max_y": ymax, "err_max_y": ymax / b - 1,
            "moment": ratio, "err_moment": ratio / b - 1}


def analytic_report(name, sim, history=None):
    """For `sph run elliptical_drop`: the axis at the final time."""
    M = measure(sim.field("position"), initial_positions(sim), sim.time)
    return {"reference": "semi-major axis 1/a(t) of the ODE of Monaghan (1994)", **M,
            "lines": [f"semi-major axis at t = {M['t']:.6g}: exact (ODE) {M['exact']:.5f}; "
                      f"max y {M['max_y']:.5f} ({pct(M['err_max_y'])}); from <y^2> "
                      f"{M['moment']:.5f} ({pct(M['err_moment'])})"]}
