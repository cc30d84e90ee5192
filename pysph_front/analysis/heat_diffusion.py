"""Heat diffusion's analytic answers: the erf profiles of a periodic
temperature step (1D) and the spreading Gaussian with its periodic images
(2D), the errors of a run against them with the fitted effective
diffusivity, and the comparison `sph run heat_diffusion` prints.  The
validation module (validation.heat_diffusion) judges them; the plot set
(plots.heat_diffusion) draws the profiles.
"""
import math

import numpy as np

#: the diffusivity kappa / (rho cv) of both case files, and the 2D Gaussian's width
CHI = 1e-3
S0 = 0.08
_erf = np.vectorize(math.erf, otypes=[float])


def exact_step(x, t, chi=CHI, L=1.0, T1=1.0, T2=2.0, interface=0.5):
    """The periodic step [0, interface) at T1, [interface, L) at T2."""
    s = 2.0 * math.sqrt(chi * t)
    T = np.full(np.shape(x), T1, dtype=float)
    for img in range(-2, 3):
        a, b = interface + img * L, L + img * L
        T += 0.5 * (T2 - T1) * (_erf((x - a) / s) - _erf((x - b) / s))
    return T


def exact_gaussian(pos, t, chi=CHI, s0=S0, L=1.0, centre=0.5, base=1.0, amp=1.0):
    dim = pos.shape[1]
    s2 = s0**2 + 2.0 * chi * t
    T = np.full(len(pos), base)
    shifts = np.array(np.meshgrid(*[[-1, 0, 1]] * dim, indexing="ij")).reshape(dim, -1).T
    for sh in shifts:
        r2 = np.sum((pos - centre + sh * L) ** 2, axis=1)
        T += amp * (s0**2 / s2) ** (dim / 2) * np.exp(-r2 / (2 * s2))
    return T


def chi_fit(exact, T):
    """chi_eff / chi minimising sum (T - exact(chi'))^2: scan, then a
    parabola through the best three."""
    f = np.linspace(0.9, 1.1, 81)
    cost = np.array([np.sum((T - exact(CHI * x)) ** 2) for x in f])
    i = int(np.clip(np.argmin(cost), 1, len(f) - 2))
    y0, y1, y2 = cost[i - 1: i + 2]
    den = y0 - 2 * y1 + y2
    return float(f[i] + (0.5 * (y0 - y2) / den * (f[1] - f[0]) if den > 0 else 0.0))


def measure(kind, pos, T, t):
    if kind == "1d":
        ex = lambda chi: exact_step(pos[:, 0], t, chi)   # noqa: E731
    else:
        ex = lambda chi: exact_gaussian(pos, t, chi)     # noqa: E731
    d = np.abs(T - ex(CHI))
    return {"linf": float(d.max()), "l1": float(d.mean()), "chi_ratio": chi_fit(ex, T)}


def analytic_report(name, sim, history=None):
    kind = "1d" if sim.dim == 1 else "2d"
    M = measure(kind, sim.field("position"), sim.field("temperature"), sim.time)
    ref = ("erf profiles of the periodic step" if kind == "1d"
           else "spreading Gaussian (periodic images)")
    return {"reference": ref, **M, "t": sim.time,
            "lines": [f"analytic solution ({ref}) at t = {sim.time:.4g}, chi = {CHI:g}: "
                      f"max |T - T_exact| {M['linf']:.3g}, mean {M['l1']:.3g} (contrast 1); "
                      f"fitted chi_eff / chi = {M['chi_ratio']:.4f}"]}
