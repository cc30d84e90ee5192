"""The exact solution of the Riemann problem of the Euler equations for an
ideal gas with constant gamma (Toro, *Riemann Solvers and Numerical Methods
for Fluid Dynamics*, 3rd ed., ch. 4), as used by the sod_shock validation.

    star = riemann.star_state(left, right, gamma)      # p*, u*, rho*L, rho*R, waves
    rho, u, p = riemann.sample(x, t, left, right, gamma, x0=0.0)

``left`` and ``right`` are (rho, u, p) states.  The star pressure solves
f_L(p) + f_R(p) + u_R - u_L = 0 by Newton's method from the two-rarefaction
guess (Toro 4.46), with a bisection fall-back so that it always converges
when no vacuum is generated; a vacuum-generating state (the pressure
positivity condition, Toro 4.40, violated) raises ValueError.  Pure numpy.
"""
import math

import numpy as np


def sound_speed(rho, p, gamma):
    return math.sqrt(gamma * p / rho)


def _f(p, rho, pk, gamma):
    """Toro's f_K(p) (4.6-4.7) and its derivative: the velocity change
    across the K wave as a function of the star pressure."""
    c = sound_speed(rho, pk, gamma)
    if p > pk:                      # shock
        A = 2.0 / ((gamma + 1.0) * rho)
        B = (gamma - 1.0) / (gamma + 1.0) * pk
        s = math.sqrt(A / (p + B))
        return (p - pk) * s, s * (1.0 - 0.5 * (p - pk) / (p + B))
    # rarefaction
    e = (gamma - 1.0) / (2.0 * gamma)
    r = p / pk
    f = 2.0 * c / (gamma - 1.0) * (r ** e - 1.0)
    return f, r ** (-(gamma + 1.0) / (2.0 * gamma)) / (rho * c)


def star_state(left, right, gamma=1.4, tol=1e-13, max_iter=200):
    """The star region and the wave structure: dict with p, u (star
    pressure and velocity), rho_L, rho_R (star densities left and right of
    the contact), and per side 'shock' or 'rarefaction' with the wave
    speeds (shock speed S; rarefaction head and tail speeds)."""
    rl, ul, pl = map(float, left)
    rr, ur, pr = map(float, right)
    if min(rl, rr, pl, pr) <= 0:
        raise ValueError("densities and pressures must be positive")
    cl, cr = sound_speed(rl, pl, gamma), sound_speed(rr, pr, gamma)
    if 2.0 * (cl + cr) / (gamma - 1.0) <= ur - ul:
        raise ValueError("the states generate a vacuum (pressure positivity condition)")

    def F(p):
        fl, dl = _f(p, rl, pl, gamma)
        fr, dr = _f(p, rr, pr, gamma)
        return fl + fr + ur - ul, dl + dr

    # two-rarefaction guess (Toro 4.46): exact when both waves are rarefactions
    z = (gamma - 1.0) / (2.0 * gamma)
    p = ((cl + cr - 0.5 * (gamma - 1.0) * (ur - ul)) / (cl / pl ** z + cr / pr ** z)) ** (1.0 / z)
    p = max(p, 1e-14 * min(pl, pr))
    # F is increasing and concave in p: bracket the root for a safe fall-back
    lo, hi = 0.0, max(pl, pr, p)
    while F(hi)[0] < 0:
        hi *= 2.0
    for _ in range(max_iter):
        val, der = F(p)
        if val < 0:
            lo = max(lo, p)
        else:
            hi = min(hi, p)
        step = p - val / der
        new = step if lo < step < hi else 0.5 * (lo + hi)
        if abs(new - p) <= tol * 0.5 * (new + p):
            p = new
            break
        p = new
    else:
        raise ArithmeticError("the star pressure did not converge")
    fl, _ = _f(p, rl, pl, gamma)
    fr, _ = _f(p, rr, pr, gamma)
    u = 0.5 * (ul + ur) + 0.5 * (fr - fl)
    g1 = (gamma - 1.0) / (gamma + 1.0)
    out = {"p": p, "u": u, "gamma": gamma, "left": (rl, ul, pl), "right": (rr, ur, pr)}
    for side, rk, uk, pk, ck, sgn in (("L", rl, ul, pl, cl, -1.0), ("R", rr, ur, pr, cr, 1.0)):
        if p > pk:
            rho = rk * (p / pk + g1) / (g1 * p / pk + 1.0)
            S = uk + sgn * ck * math.sqrt((gamma + 1.0) / (2.0 * gamma) * p / pk
                                          + (gamma - 1.0) / (2.0 * gamma))
            wave = {"kind": "shock", "speed": S}
        else:
            rho = rk * (p / pk) ** (1.0 / gamma)
            cstar = ck * (p / pk) ** ((gamma - 1.0) / (2.0 * gamma))
            wave = {"kind": "rarefaction", "head": uk + sgn * ck, "tail": u + sgn * cstar}
        out[f"rho_{side}"] = rho
        out[f"wave_{side}"] = wave
    return out


def sample(x, t, left, right, gamma=1.4, x0=0.0, star=None):
    """(rho, u, p) of the exact solution at positions x (array) and time
    t > 0, the initial discontinuity at x0."""
    x = np.asarray(x, dtype=np.float64)
    s = star_state(left, right, gamma) if star is None else star
    rl, ul, pl = s["left"]
    rr, ur, pr = s["right"]
    ps, us = s["p"], s["u"]
    xi = (x - x0) / t
    rho, u, p = np.empty_like(xi), np.empty_like(xi), np.empty_like(xi)
    g = gamma
    for side, rk, uk, pk, sgn in (("L", rl, ul, pl, -1.0), ("R", rr, ur, pr, 1.0)):
        mine = xi < us if side == "L" else xi >= us
        w = s[f"wave_{side}"]
        ck = sound_speed(rk, pk, g)
        # outside the wave: the initial state; inside the star region: star
        if w["kind"] == "shock":
            outside = mine & (sgn * (xi - w["speed"]) > 0)
            fan = np.zeros_like(mine)
        else:
            outside = mine & (sgn * (xi - w["head"]) > 0)
            fan = mine & ~outside & (sgn * (xi - w["tail"]) > 0)
        starreg = mine & ~outside & ~fan
        rho[outside], u[outside], p[outside] = rk, uk, pk
        rho[starreg], u[starreg], p[starreg] = s[f"rho_{side}"], us, ps
        if fan.any():
            # inside the rarefaction fan (Toro 4.56, 4.63)
            q = xi[fan]
            cf = 2.0 / (g + 1.0) - sgn * (g - 1.0) / ((g + 1.0) * ck) * (uk - q)
            cf = np.maximum(cf, 0.0)
            rho[fan] = rk * cf ** (2.0 / (g - 1.0))
            u[fan] = 2.0 / (g + 1.0) * (-sgn * ck + (g - 1.0) / 2.0 * uk + q)
            p[fan] = pk * cf ** (2.0 * g / (g - 1.0))
    return rho, u, p


#: Sod (1978): the classic shock tube, gamma = 1.4
SOD_LEFT = (1.0, 0.0, 1.0)
SOD_RIGHT = (0.125, 0.0, 0.1)
