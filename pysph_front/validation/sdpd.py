"""SDPD thermal fluctuations (parameter sdpd_kB, docs/method.md §9.6) and
what they do to the shear modulus G of a formed drop's particle arrangement
(issue 15, Rayleigh in 2D).

Without thermal motion, the formed 2D drops' particles keep a lattice whose
shear modulus G ~ 0.23 (validation.shear_modulus) adds an elastic term to
the n = 2 frequency.  Rayleigh within 3% at R = 40 spacings needs
G < 0.004.  Smoothed dissipative particle dynamics (Espanol & Revenga 2003)
gives the particles a temperature: a random pair force matched to the Morris
friction, and a random heat flux matched to the conduction, by the
fluctuation-dissipation theorem.  k_B = sdpd_kB sets the size of a particle
(k_B = k m: one molecule; smaller: a parcel of molecules).  With the vdW
liquid's c_v = k, k_B ~ m c_v double counts: the EOS's k T is already the
molecules' kinetic energy.  The useful range is k_B << m c_v, and the runs
below show where the scheme stops.

Two checks of the noise, in a periodic ideal-gas block at rest (16 x 16,
kappa = 1, k_B = 0.01): the kinetic temperature against the thermodynamic
T, and the variance of each particle's T against the canonical
k_B T^2 / (m c_v).  Then the shear2d block at the drop's state (dx =
0.7232, rho = 1.899, T = 0.2, with the Morris viscosity eta = 1 and zeta = 0
in place of the stress form), at rest with the noise, for its
mean-squared displacement MSD(t) (diffusive: MSD doubles from t/2 to t; a
solid: it levels off), and with the diagonal standing wave for G from the
wave's frequency.  (The stress-field estimate of shear_modulus does not
work here: the random pair forces are in the virial stress, and they swamp
the wave's stress.)  The wave's speed is raised with k_B, so that it stays
above the thermal motion of its mode.
"""
import json
import math
import pathlib
import time

import numpy as np

from ..core.errors import UnstableError
from ..run.simulation import Simulation
from . import LAW, MEASURED, Result, Row, judged
from . import shear_modulus as sm
from ._surface import g, pm

TITLE = "SDPD thermal fluctuations and the shear modulus of the drops' arrangement"
ORDER = 52

#: the block at a formed laplace2d drop's interior state (shear_modulus'
#: full-mode state, as in cases/shear2d.toml)
STATE = {"spacing": 0.7232, "rho_field": 1.899, "T": 0.2}
#: the Morris friction the noise is matched to (zeta = 0 there)
MORRIS = {"physics.viscosity": "morris", "physics.zeta": 0.0}
#: k_B values, the wave's speed at each (SPEED up to 1e-3, then ~ sqrt(k_B))
K_B = {"quick": (0.0, 0.01), "full": (0.0, 0.001, 0.01, 0.03)}
SPEED = {0.0: 0.004, 0.001: 0.004, 0.01: 0.01, 0.03: 0.02}
#: larger k_B, run at rest until they fail or reach T_REST: a particle of
#: k_B / (k m) ~ 0.1 molecule^-1 has T fluctuations ~ sqrt(k_B / (m c_v)) T ~
#: 0.3 T, and the Gaussian increments of a step take some T below zero
K_B_LIMIT = (0.1, 1.0)
#: time at rest (MSD) and of the wave's record
#: (the diagonal wave's period is ~38: the quick record holds one)
T_REST = {"quick": 6.0, "full": 20.0}
T_WAVE = {"quick": 40.0, "full": 60.0}
#: the noise checks' tolerances (tests/python/test_sdpd.py asserts the same)
TKIN_TOL = 0.05
VAR_TOL = 0.10
#: G that leaves omega / omega_R within 3% at R = 40 (shear_modulus' text)
G_TARGET = 0.004


def noise_check():
    """The ideal-gas block: T_kin / T, Var(T) C / (k_B T^2), |momentum|."""
    kB, cv, n = 0.01, 2.5, 16
    gr = np.arange(n) + 0.5
    pos = np.stack([c.ravel() for c in np.meshgrid(gr, gr, indexing="ij")], axis=1)
    with Simulation(2, kernel="quintic_spline", eos="ideal_gas", h=1.3, eta=0.5, kappa=1.0,
                    dt=0.005, viscosity="morris", sdpd_kB=kB, threads=1, periodic="xy",
                    box_min_x=0.0, box_max_x=float(n), box_min_y=0.0,
                    box_max_y=float(n)) as sim:
        sim.add_particles(pos, np.zeros_like(pos), mass=1.0, temperature=1.0)
        sim.init()
        sim.step(600)
        tk, tt, var = [], [], []
        for _ in range(60):
            sim.step(50)
            v, m, T = sim.field("velocity"), sim.field("mass"), sim.field("temperature")
            dv = v - np.average(v, axis=0, weights=m)
            tk.append(np.sum(m * np.sum(dv**2, axis=1)) / ((sim.n - 1) * 2 * kB))
            tt.append(float(np.mean(T)))
            var.append(float(np.var(T)) * cv / (kB * np.mean(T) ** 2))
        P = np.sum(sim.field("mass")[:, None] * sim.field("velocity"), axis=0)
    return {"tkin_ratio": float(np.mean(tk) / np.mean(tt)), "var_ratio": float(np.mean(var)),
            "momentum": float(np.abs(P).max())}


def at_rest(kB, t_rest):
    """The shear2d block at rest with the noise: MSD / dx^2 at each time
    unit (unwrapped), and the kinetic temperature of the second half."""
    sim, L = sm._block(2, STATE, 24, **MORRIS, **{"physics.sdpd_kB": kB})
    with sim:
        sim.init()
        xp = sim.field("position").copy()
        disp = np.zeros_like(xp)
        rec, tk = [], []
        for t in np.arange(1.0, t_rest + 1e-9, 1.0):
            sim.run_until(t - 1e-9)
            x = sim.field("position")
            d = x - xp
            d -= L * np.round(d / L)
            disp += d
            xp = x.copy()
            rec.append((float(sim.time), float(np.mean(np.sum(disp**2, axis=1))) /
                        STATE["spacing"] ** 2))
            if kB > 0 and t > t_rest / 2:
                v = sim.field("velocity")
                tk.append(float(np.mean(sim.field("mass") * np.sum(v**2, axis=1))) / (2 * kB)
                          / float(np.mean(sim.field("temperature"))))
    msd = dict(rec)
    t_end = rec[-1][0]
    half = msd[min(msd, key=lambda t: abs(t - t_end / 2))]
    return {"msd": rec, "msd_end": rec[-1][1], "msd_half": half,
            "growth": rec[-1][1] / half if half > 0 else float("nan"),
            "tkin_ratio": float(np.mean(tk)) if tk else None}


def limit(kB, t_rest):
    """The time at which the block at rest with k_B stops (a T below zero),
    or None if it reaches t_rest."""
    try:
        at_rest(kB, t_rest)
        return None, ""
    except UnstableError as e:
        return float(str(e).split("(time ")[1].split(")")[0]), str(e).split(";")[0]


def measure(mode, out_dir, log=None):
    t0 = time.perf_counter()
    check = noise_check()
    limits = [(kB, *limit(kB, T_REST[mode])) for kB in K_B_LIMIT] if mode == "full" else []
    blocks, in_blocks = [], 0.0
    for kB in K_B[mode]:
        t1 = time.perf_counter()
        rest = at_rest(kB, T_REST[mode])
        t_rest = time.perf_counter() - t1
        w = sm.shear_wave(2, STATE, "diagonal", T_WAVE[mode], 24, label=f"k_B = {kB:g}",
                          speed=SPEED[kB], settle=T_REST[mode],
                          cache=pathlib.Path(out_dir) / "waves", log=log,
                          **MORRIS, **{"physics.sdpd_kB": kB})
        blocks.append({"kB": kB, "speed": SPEED[kB], **rest,
                       "G": w["wave"]["G"] if w["wave"] else None,
                       "G_err": w["wave"]["G_err"] if w["wave"] else None,
                       "omega": w["wave"]["omega"] if w["wave"] else None,
                       "gamma": w["wave"]["gamma"] if w["wave"] else None,
                       "G_stress": w["stress"]["G"], "r2": w["stress"]["r2"],
                       "drift_rms": w["drift_rms"],
                       # a wave read back from the cache keeps the time it took
                       "seconds": t_rest + w["seconds"]})
        in_blocks += time.perf_counter() - t1
        if log:
            b = blocks[-1]
            log(f"sdpd k_B = {kB:g}: G (wave) = {b['G']}, MSD {b['msd_end']:.4g} dx^2 "
                f"(x{b['growth']:.2f} from t/2), T_kin/T {b['tkin_ratio']}")
    here = time.perf_counter() - t0
    # the time without the cache: the waves read back count with their own
    return {"check": check, "blocks": blocks, "limits": limits, "seconds": here,
            "runs": here - in_blocks + sum(b["seconds"] for b in blocks)}


def rows_for(r):
    c = r["check"]
    rows = [Row("sdpd_block", "kinetic temperature m <|u - ū|²> / (d k_B) of a periodic "
                "ideal-gas block with the noise (k_B = 0.01, κ = 1)",
                f"the thermodynamic T within {TKIN_TOL:.0%} (the FDT)",
                f"{c['tkin_ratio']:.4f} T", f"{c['tkin_ratio'] - 1:+.1%}",
                judged(abs(c["tkin_ratio"] - 1) <= TKIN_TOL), LAW),
            Row("sdpd_block", "variance of each particle's T with the random heat flux",
                f"k_B T² / (m c_v) within {VAR_TOL:.0%} (canonical)",
                f"{c['var_ratio']:.4f} x", f"{c['var_ratio'] - 1:+.1%}",
                judged(abs(c["var_ratio"] - 1) <= VAR_TOL), LAW),
            Row("sdpd_block", "total momentum (pair forces antisymmetric)", "round-off (1e-12)",
                g(c["momentum"], 2), "", judged(c["momentum"] < 1e-12), LAW)]
    base = r["blocks"][0]
    for b in r["blocks"]:
        tk = f", T_kin/T = {b['tkin_ratio']:.3f}" if b["tkin_ratio"] is not None else ""
        G = pm(b["G"], b["G_err"]) if b["G"] is not None else "no oscillation"
        rows.append(Row("shear2d", f"G (diagonal wave) with SDPD noise k_B = {b['kB']:g} "
                        f"(Morris friction; wave speed {b['speed']:g})",
                        f"measured; k_B = 0: {g(base['G'], 4) if base['G'] else '-'}", G,
                        f"MSD {g(b['msd_end'], 3)} dx² at t = {b['msd'][-1][0]:g} at rest, "
                        f"x{b['growth']:.2f} from t/2 (diffusive: 2){tk}", MEASURED))
    for kB, t_fail, what in r.get("limits", []):
        rows.append(Row("shear2d", f"the block at rest with SDPD noise k_B = {kB:g}",
                        "measured: runs (T > 0) to the end", "stops" if t_fail else "runs",
                        f"at t = {g(t_fail, 3)}: {what}" if t_fail else "", MEASURED))
    soft = [b for b in r["blocks"] if b["kB"] > 0]
    if soft:
        best = min(soft, key=lambda b: b["G"] if b["G"] is not None else math.inf)
        rows.append(Row("shear2d", "issue 15: SDPD noise takes G to zero at fixed physics "
                        f"(k_B up to {max(b['kB'] for b in soft):g})",
                        f"G < {G_TARGET:g} (Rayleigh within 3% at R = 40)",
                        g(best["G"], 4) if best["G"] is not None else "no oscillation",
                        f"at k_B = {best['kB']:g}" + "".join(
                            f"; k_B = {b['kB']:g}: no oscillation (overdamped or lost in the "
                            "noise: not a measured G)" for b in soft if b["G"] is None)
                        + "; larger k_B stop (T < 0); no drop was run with the noise",
                        judged(best["G"] is not None and best["G"] < G_TARGET), LAW))
    return rows


def _text(mode, r):
    lines = [__doc__.split("\n\n")[1].replace("\n", " "), "",
             __doc__.split("\n\n")[2].replace("\n", " "), ""]
    lines.append("T_kin/T is below 1 in the vdW block (0.88-0.90 with its kappa = 5; 0.99 "
                 "with kappa = 0): the default temperature_density = short reads T with rho "
                 "while cohesion changes e with rhoH, and the conduction turns the "
                 "temperature differences that makes into heat the noise does not give back "
                 "(docs/method.md §9.6).")
    lines.append("")
    lines.append(f"Run time ({mode}): {r['runs'] / 60:.1f} min of runs ({r['seconds']:.0f} s "
                 "in this report, the rest read back from the runs' cache).")
    lines.append("")
    lines.append(f"The wave starts after the block has run for t = {T_REST[mode]:g} with the "
                 "noise (the thermal motion at its equilibrium); one realisation per k_B, "
                 "its fit's error as given.  "
                 "Without an oscillation in the record the wave is overdamped (for eta = 1 "
                 "that needs G below ~0.03 at this k) or lost in the thermal motion of its "
                 "mode.")
    lines.append("")
    lines.append(f"| k_B | wave speed | G (wave) | ω | γ | MSD/dx² at rest, t/2 | at t "
                 f"| growth | T_kin/T | MSD/dx² over the wave's record (t = {T_WAVE[mode]:g}) |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|")
    for b in r["blocks"]:
        f = (lambda v, n=4: g(v, n) if v is not None else "-")
        Gt = pm(b["G"], b["G_err"]) if b["G"] is not None else "-"
        lines.append(f"| {b['kB']:g} | {b['speed']:g} | {Gt} | {f(b['omega'])} "
                     f"| {f(b['gamma'])} | {g(b['msd_half'], 3)} | {g(b['msd_end'], 3)} "
                     f"| {b['growth']:.2f} | {f(b['tkin_ratio'], 3)} "
                     f"| {g((b['drift_rms'] / STATE['spacing']) ** 2, 3)} |")
    return "\n".join(lines)


def validate(mode, out_dir):
    t0 = time.perf_counter()
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    r = measure(mode, out_dir)
    (out_dir / f"sdpd_{mode}.json").write_text(json.dumps(r, indent=1, default=float))
    return Result(rows=rows_for(r), text=_text(mode, r),
                  seconds=max(time.perf_counter() - t0, r["runs"]))
