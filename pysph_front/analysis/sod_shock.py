"""The Sod shock tube's analytic answer: L1 errors of density, velocity and
pressure against the exact Riemann solution (analysis.riemann) over the
central window, and the comparison `sph run sod_shock` prints.  The
validation module (validation.sod_shock) judges them.
"""
import numpy as np

from . import riemann

WINDOW = 0.5


def l1_errors(pos, vel, rho, p, mass, t, window=WINDOW):
    """L1 errors of density, velocity (x) and pressure over |x| < window:
    dict, plus the exact profiles at the particles."""
    x = pos[:, 0]
    re, ue, pe = riemann.sample(x, t, riemann.SOD_LEFT, riemann.SOD_RIGHT, 1.4)
    sel = np.abs(x) < window
    w = (mass / rho)[sel]
    W = w.sum()
    return {"rho": float(np.sum(w * np.abs(rho - re)[sel]) / W),
            "u": float(np.sum(w * np.abs(vel[:, 0] - ue)[sel]) / W),
            "p": float(np.sum(w * np.abs(p - pe)[sel]) / W),
            "transverse_u": float(np.abs(vel[sel, 1:]).max()) if vel.shape[1] > 1 else 0.0}


def analytic_report(name, sim, history=None):
    E = l1_errors(sim.field("position"), sim.field("velocity"), sim.field("density"),
                  sim.field("pressure"), sim.field("mass"), sim.time)
    st = riemann.star_state(riemann.SOD_LEFT, riemann.SOD_RIGHT, 1.4)
    return {"reference": "exact Riemann solution (Toro ch. 4)", **E, "t": sim.time,
            "lines": [f"exact Riemann solution at t = {sim.time:.4g}: p* = {st['p']:.5f}, "
                      f"u* = {st['u']:.5f}, shock at x = {st['wave_R']['speed'] * sim.time:.4f}",
                      f"L1 errors over |x| < {WINDOW}: density {E['rho']:.4g}, velocity "
                      f"{E['u']:.4g}, pressure {E['p']:.4g}"]}
