"""The shear modulus of a formed drop's particle arrangement, and whether it
explains the drops' n = 2 frequencies (issue 15, Rayleigh in 2D).

libsph's formed drops oscillate faster than Rayleigh's law, more so the
larger the drop (validation.oscillation).  An elastic restoring force of the
particle arrangement would do that: an incompressible elastic disc or sphere
of shear modulus G has an n = 2 mode omega_G = x_2 sqrt(G / rho) / R (x_2 =
2.354 disc, 2.666 sphere; analysis.shear.elastic_drop_omega), which grows
against Rayleigh's omega_R ~ R^-3/2 as R grows.  This module measures G and
tests omega^2 = omega_R^2 + omega_G^2 (and the coupled root of the
elastic-capillary drop) against every measured drop frequency.

G is measured in periodic blocks (cases shear2d / shear3d) in the state of a
formed drop's interior: the drop (the Laplace validation's, from the shared
cache) gives the block its nearest-neighbour spacing, density field and T;
the formed 2D drops are square lattices contracted to the liquid's spacing
(four-fold bond order |psi_4| ~ 0.84 against |psi_6| ~ 0.28 inside), so the
block is that lattice.  The block gets a transverse standing wave, velocity
U e sin(k . x) with k one box wave number (along a lattice axis, or along
the diagonal), and is followed for a few periods.  G and the shear viscosity
eta_s come two ways (analysis.shear): from libsph's stress field (the wave's
shear-stress mode regressed on its displacement and velocity modes:
sigma_ek = k (G X + eta_s X')), and from the damped oscillation of X
(omega^2 + gamma^2 = G k^2 / rho).  A square lattice is not isotropic: the
wave along the diagonal measures C' = (C11 - C12) / 2 (a stretch along one
lattice axis and a compression along the other: the n = 2 deformation of a
drop whose lattice is aligned with the mode's axes, as the formed drops of
square blocks are, kicked along x), the wave along an axis C66.

What could take G to zero at fixed physics (rho, T, h, H, eta, EOS) is
measured on the same block: the resolution (dx smaller at fixed h and H:
more neighbours per h), the kernel support (h and H larger at fixed dx; H
changes the cohesion's range and with it sigma), and an amorphous start
(the lattice jittered by a fraction of dx and relaxed at T before the wave),
particle shifting (docs/method.md §9.4) on during the wave, and amorphous
starts relaxed by shifting (the lattice jittered by 0.3 dx, or by 0.5 dx: a
random point in each cell; shifting A = 12 and eta = 5 during the
relaxation, both set back before the wave).  Thermal fluctuations
(smoothed dissipative particle dynamics, parameter sdpd_kB) are measured on
the same block in validation.sdpd.
"""
import json
import math
import pathlib
import time

import numpy as np

from .. import analysis
from ..analysis import shear as ash
from ..analysis import surface as asf
from ..run.load import load_case
from . import LAW, MEASURED, Result, Row, judged
from . import laplace
from ._surface import figure, formed_drop, g, pm, setup_params

TITLE = "Shear modulus of the drops' particle arrangement and the n = 2 frequencies"
ORDER = 51

CASES = {2: "shear2d", 3: "shear3d"}
MODE_N = 2
#: the formed drop whose interior sets the block's state (a laplace block
#: size, formed and cached by the Laplace validation): per mode and dim
STATE_DROP = {"quick": {2: 24, 3: 8}, "full": {2: 30, 3: 10}}
#: block edge (particles per axis) at the drop's spacing
BLOCK = {"quick": {2: 24, 3: 10}, "full": {2: 24, 3: 10}}
#: wave speed amplitude (strain amplitude k U / omega ~ 1e-2)
SPEED = 0.004
#: time of the wave record and the sampling interval (the diagonal wave's
#: period is ~38 in 2D, ~12 in 3D)
T_WAVE = {"quick": {2: 20.0, 3: 6.0}, "full": {2: 60.0, 3: 20.0}}
DT_SAMPLE = 0.25
#: the amorphous start: jitter (a fraction of dx, uniform in each axis),
#: relaxation time before the wave, seed; the parameters of the relaxation
#: by particle shifting (set back to the case's before the wave)
JITTER = 0.3
RELAX_SHIFTING = {"shifting": 12.0, "eta": 5.0}
T_RELAX = 100.0
SEED = 15
#: the factors varied at fixed physics in 2D (full mode), each a dict of
#: case overrides plus the spacing factor s (dx -> s dx, mass -> s^d m) and
#: the wave's record (the finest block's shorter: its stress fit needs no
#: full period)
FACTORS_2D = (
    ("resolution: dx x 3/4 (h/dx 1.84)", {"s": 0.75}),
    ("resolution: dx x 0.6 (h/dx 2.30)", {"s": 0.6, "t_wave": 30.0}),
    ("kernel support: h = 1.25, H = 2.5 (same dx)", {"kernel.h": 1.25, "kernel.H": 2.5}),
    ("cohesion range: H = 3 (same h, dx)", {"kernel.H": 3.0}),
    (f"amorphous start: lattice jittered by {JITTER} dx, relaxed t = {T_RELAX:g}",
     {"jitter": JITTER}),
    ("particle shifting A = 3 (on during the wave)", {"physics.shifting": 3.0}),
    ("particle shifting A = 12 (on during the wave)", {"physics.shifting": 12.0}),
    (f"amorphous start: jittered by {JITTER} dx, relaxed t = {T_RELAX:g} with shifting "
     "A = 12, eta = 5, then both off", {"jitter": JITTER, "relax": RELAX_SHIFTING}),
    (f"random start: jittered by 0.5 dx, relaxed t = {T_RELAX:g} with shifting A = 12, "
     "eta = 5, then both off", {"jitter": 0.5, "relax": RELAX_SHIFTING}),
)
#: a relaxed packing: its particles moved by less than this (a fraction of
#: dx, rms) over the last quarter of the relaxation
SETTLED = 0.1
#: the G from the stress field and from the wave's frequency agree within this
#: (the Kelvin-Voigt model of the block: the same two numbers, two ways)
TWO_WAYS = 0.10
#: the shear viscosity from the stress field against the input eta
ETA_TOL = 0.10
#: issue 15's target: omega / omega_R extrapolated to 1/R -> 0 within this of 1
TARGET = 0.03
#: the drops' frequencies used when this report has no oscillation results
#: (per dim: sigma, (R, rho, omega, omega_err, block) per drop, and where
#: they come from): 2D the rerun of oscillation.measure('full', dims=(2,))
#: of 2026-12-16 with its rerun Laplace fit (this section's basis since that
#: date; the report's oscillation section is the earlier run), 3D the full
#: report's oscillation section (2026-12-16)
OSC_REPORT = {2: {"sigma": (2.285, 0.130),
                  "drops": ((8.397, 1.8057, 0.1408, 0.0012, 20), (12.602, 1.8038, 0.07177, 0.017, 30),
                            (16.804, 1.8036, 0.05869, 0.0017, 40),
                            (21.007, 1.8032, 0.03598, 0.00016, 50)),
                  "source": "oscillation.measure('full', dims=(2,)) rerun 2026-12-16 with the "
                            "rerun 2D Laplace fit; the report's oscillation section itself is "
                            "the earlier run"},
              3: {"sigma": (2.51, 0.13),
                  "drops": ((5.09, 1.8147, 0.2991, 0.0022, 10), (6.10, 1.8155, 0.220, 0.013, 12)),
                  "source": "the full report's oscillation section (2026-12-16)"}}


# ---- the drop's interior and the block ---------------------------------------------

def interior_state(sim, fraction=0.6):
    """The interior of a formed drop (particles within fraction x R of its
    centre): median nearest-neighbour distance, mean density field, long
    density and temperature, the bond orders |psi_4|, |psi_6| (2D; the
    particle means of |sum over the 4 or 6 nearest neighbours of e^{i m
    theta}| / m), and the drop's R."""
    pos = sim.field("position")
    mass = sim.field("mass")
    rho = sim.field("density")
    dim = pos.shape[1]
    dm = analysis.drop_metrics(pos, mass, rho)
    sel, _ = analysis.largest_drop(pos, dm["median_nn"])
    c = asf.drop_centre(pos[sel], mass[sel])
    r = np.linalg.norm(pos - c, axis=1)
    core = sel & (r <= fraction * dm["radius_area"])
    D = np.linalg.norm(pos[core][:, None, :] - pos[None, sel, :], axis=2)
    order = np.argsort(D, axis=1)[:, 1:7]
    nn = np.take_along_axis(D, order[:, :1], 1)[:, 0]
    out = {"spacing": float(np.median(nn)), "rho_field": float(rho[core].mean()),
           "rho_long": float(sim.field("density_long")[core].mean()),
           "T": float(sim.field("temperature")[core].mean()), "n_core": int(core.sum()),
           "R": float(dm["radius_area"])}
    if dim == 2:
        ps = pos[sel]
        for m in (4, 6):
            v = ps[order[:, :m]] - pos[core][:, None, :]
            th = np.arctan2(v[..., 1], v[..., 0])
            psi = np.exp(1j * m * th).mean(axis=1)
            out[f"psi{m}"] = float(np.abs(psi).mean())
            if m == 4:
                # the local lattice angle theta (psi_4 = |psi_4| e^{4 i theta}):
                # the n = 2 stretch along x is C' where the axes lie along x
                # (cos^2 2 theta = 1) and C66 at 45 degrees, so the drop's
                # uniform-strain modulus is C66 + (C' - C66) <cos^2 2 theta>
                out["aligned"] = float(np.mean(0.5 * (1 + np.real(psi) / np.abs(psi))))
                out["coherence"] = float(np.abs(psi.mean()) / np.abs(psi).mean())
    return out


def _block(dim, state, block, s=1.0, **overrides):
    """The periodic block of case CASES[dim] at the interior state (spacing,
    rho_field, T, and mass where given), its spacing scaled by s (the particle count by 1/s per axis, the mass by
    s^d: the same box, density and physics)."""
    dx = state["spacing"] * s
    n = int(round(block / s))
    L = n * dx
    box = {f"domain.box_{w}_{a}": v for a in "xyz"[:dim] for w, v in (("min", 0.0), ("max", L))}
    # the lattice's density the density field's, unless the state gives the
    # particle mass (a lattice at the liquid's number density, whose density
    # field is preset above it: oscillation's lattice discs)
    spacing_mass = state["mass"] if "mass" in state else state["rho_field"] * dx**dim
    return load_case(CASES[dim], **box, **{"particles.n": [n] * dim, "particles.dx": dx,
                                           "particles.centre": [L / 2] * dim,
                                           "particles.mass": spacing_mass,
                                           "particles.initial_density": state["rho_field"],
                                           "particles.temperature": state["T"],
                                           "physics.thermostat_T": state["T"]},
                     **overrides), L


def block_state(interior):
    """The block's state from a drop's interior, rounded (spacing to 1e-4,
    density field and T to 1e-3: the block matches the drop to that, and
    repeated reports reuse the block runs of the same state)."""
    return {"spacing": round(interior["spacing"], 4), "rho_field": round(interior["rho_field"], 3),
            "T": round(interior["T"], 3)}


def _cached(cache, key):
    """The result stored in ``cache`` (a folder or None) under the hash of
    ``key`` (a JSON-able description of the run: every libsph parameter and
    option, the state and this module's settings): (path, result or None)."""
    if cache is None:
        return None, None
    import hashlib
    h = hashlib.sha1(json.dumps(key, sort_keys=True, default=str).encode()).hexdigest()[:16]
    path = pathlib.Path(cache) / f"wave_{h}.json"
    if path.is_file():
        return path, json.loads(path.read_text())
    return path, None


def shear_wave(dim, state, orientation, t_wave, block, s=1.0, jitter=0.0, log=None,
               label="", cache=None, relax=None, speed=SPEED, settle=0.0, **overrides):
    """G and eta_s of the block at ``state`` from one standing shear wave
    (orientation "axis": k along y, "diagonal": k along (1, 1)); with jitter
    the lattice is jittered and relaxed for T_RELAX first, with the libsph
    parameters ``relax`` (a dict, e.g. shifting on and a higher eta) during
    the relaxation only, set back to the case's before the wave.  speed:
    the wave's velocity amplitude (SPEED; larger against thermal noise);
    settle: a time the block runs as it is before the wave (thermal noise
    reaching its equilibrium).  With
    ``cache`` (a folder) a run of the same set-up is read back, not
    repeated.  Returns a dict."""
    t0 = time.perf_counter()
    sim, L = _block(dim, state, block, s, **overrides)
    try:
        path, done = _cached(cache, {"params": setup_params(sim), "state": state, "dim": dim,
                                     "orientation": orientation, "t_wave": t_wave,
                                     "block": block, "s": s, "jitter": jitter,
                                     **({"relax": relax} if relax else {}),
                                     **({"settle": settle} if settle else {}),
                                     "settings": [speed, DT_SAMPLE, T_RELAX, SEED]
                                     + (["relax_drift"] if jitter else [])})
    except BaseException:
        sim.close()
        raise
    if done is not None:
        sim.close()
        done["label"] = label
        if log:
            log(f"{CASES[dim]} {orientation} {label}: G = {done['stress']['G']:.4f} (read back)")
        return done
    try:
        if jitter:
            rng = np.random.default_rng(SEED)
            p = sim.field("position")
            sim.set_field("position", p + rng.uniform(-jitter, jitter, p.shape) * state["spacing"] * s)
        sim.init()
        relax_drift = None
        if jitter:
            before = {k: sim.get(k) for k in (relax or {})}
            sim.set(**(relax or {}))
            # how far the particles still move over the last quarter of the
            # relaxation, without a wave: a settled packing does not
            sim.run_until(0.75 * T_RELAX - 1e-9)
            xr = sim.field("position").copy()
            sim.run_until(T_RELAX - 1e-9)
            dr = sim.field("position") - xr
            dr -= L * np.round(dr / L)
            relax_drift = float(np.sqrt(np.mean(np.sum(dr**2, axis=1))))
            sim.set(**before)
        if settle:
            sim.run_until(sim.time + settle - 1e-9)
        x0 = sim.field("position").copy()
        kk = 2 * math.pi / L
        k = np.zeros(dim)
        k[1] = kk
        if orientation == "diagonal":
            k[0] = kk
        kn = float(np.linalg.norm(k))
        e = ash.wave_basis(k, dim)
        sim.set_field("velocity", sim.field("velocity") + speed * np.outer(np.sin(x0 @ k), e))
        rho = float(sim.field("density").mean())
        t_start = sim.time
        rec = []
        for t in np.arange(0.0, t_wave + 1e-9, DT_SAMPLE):
            if t > 0:
                sim.run_until(t_start + t - 1e-9)
            X, V, S = ash.shear_modes(x0, sim.field("position"), sim.field("velocity"),
                                      sim.field("stress"), sim.field("mass"),
                                      sim.field("density"), k, [L] * dim)
            rec.append((sim.time - t_start, X, V, S))
        rec = np.array(rec)
        drift = float(np.sqrt(np.mean(np.sum((sim.field("position") - x0 -
                                                L * np.round((sim.field("position") - x0) / L))
                                               ** 2, axis=1))))
        n, eta = sim.n, sim.get("eta")
    finally:
        sim.close()
    sf = ash.stress_fit(rec[:, 1], rec[:, 2], rec[:, 3], kn)
    wave = None
    try:
        fit = asf.fit_damped_cosine(rec[:, 0], rec[:, 1])
        if fit["omega"] > 2 * math.pi / t_wave and fit["gamma"] > 0:
            wave = {**ash.wave_modulus(fit, rho, kn), "omega": fit["omega"], "gamma": fit["gamma"]}
    except (ValueError, np.linalg.LinAlgError, FloatingPointError):
        wave = None
    out = {"label": label, "orientation": orientation, "N": n, "dx": state["spacing"] * s,
           "h": overrides.get("kernel.h", 1.0), "H": overrides.get("kernel.H", 2.0),
           "jitter": jitter, "k": kn, "rho": rho, "eta": eta, "stress": sf, "wave": wave,
           "X_max": float(np.max(np.abs(rec[:, 1]))), "drift_rms": drift,
           "relax_drift": relax_drift,
           "record": rec.tolist(), "seconds": time.perf_counter() - t0}
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(out, default=float))
    if log:
        w = f", wave G = {wave['G']:.4f}" if wave else ", no oscillation"
        log(f"{CASES[dim]} {orientation} {label}: G = {sf['G']:.4f} (stress, r2 "
            f"{sf['r2']:.6f}), eta_s = {sf['eta_s']:.3f}{w}, drift {drift:.3g}, "
            f"{out['seconds']:.0f} s")
    return out


def block_G(m):
    """The block's G: the stress field's (direct; defined also without
    oscillation) and its uncertainty: the difference to the wave's where
    the wave oscillates, else the regression's error."""
    G = m["stress"]["G"]
    err = abs(G - m["wave"]["G"]) if m["wave"] else m["stress"]["G_err"]
    return G, max(err, m["stress"]["G_err"])


# ---- the drops' frequencies -----------------------------------------------------

def drop_frequencies(dim, mode, out_dir):
    """(sigma, sigma_err, [(R, rho, omega, omega_err, block)], source) of the
    formed drops of the oscillation validation of this report (its json beside out_dir) or,
    without one, OSC_REPORT's."""
    f = pathlib.Path(out_dir).parent / "oscillation" / f"oscillation_{mode}.json"
    try:
        r = json.loads(f.read_text())[str(dim)]
        # the formed drops only: the oscillation section's lattice discs are
        # in another state (the liquid's spacing) and carry their own model rows
        drops = [(d["R"], d["rho"], d["fit"]["omega"], d["fit"]["omega_err"], d["n"])
                 for d in r["drops"] if d.get("start", "block") == "block"]
        return r["sigma"], r["sigma_err"], drops, r.get(
            "note", f"the oscillation validation of this report ({f.name})")
    except (OSError, KeyError, TypeError, ValueError):
        o = OSC_REPORT[dim]
        return o["sigma"][0], o["sigma"][1], list(o["drops"]), o["source"]


def predictions(dim, G, G_err, sigma, sigma_err, drops):
    """Per drop (R, rho, omega, omega_err[, block]): omega_R, omega_G, the
    additive and the coupled prediction, the measured omega, the G the
    measured omega needs, and whether the additive law is met within two
    combined standard errors."""
    x2 = ash.elastic_mode_constant(MODE_N, dim)
    out = []
    for R, rho, w, w_err, *_ in drops:
        wR = ash.rayleigh_omega(MODE_N, sigma, rho, R, dim)
        wG = x2 * math.sqrt(max(G, 0.0) / rho) / R
        add = math.hypot(wR, wG)
        coupled = ash.elastic_drop_omega(MODE_N, G, rho, R, sigma, dim) if G > 0 else wR
        # the prediction's error: sigma's and G's through their shares of omega^2
        pred_err = math.hypot(0.5 * wR**2 * sigma_err / sigma, 0.5 * wG**2 * G_err / G
                              if G > 0 else 0.0) / add
        err = math.hypot(w_err, pred_err)
        out.append({"R": R, "rho": rho, "omega": w, "omega_err": w_err, "omega_R": wR,
                    "omega_G": wG, "additive": add, "additive_err": pred_err,
                    "coupled": coupled, "ratio": w / wR, "ratio_pred": add / wR,
                    "G_needed": ash.modulus_for_omega(w, MODE_N, rho, R, sigma, dim),
                    "err": err, "ok": bool(abs(w - add) <= 2 * err)})
    return out


def extrapolate(preds):
    """omega / omega_R of the drops extrapolated linearly in 1/R (as the
    oscillation validation does): (value, error) or None."""
    if len(preds) < 2:
        return None
    R = np.array([p["R"] for p in preds])
    ext = asf.extrapolate_inverse_radius(R, np.array([p["ratio"] for p in preds]),
                                         [p["omega_err"] / p["omega_R"] for p in preds])
    return float(ext["y_inf"]), float(ext["y_inf_err"])


# ---- measure ------------------------------------------------------------------

def measure(mode, out_dir, dims=(2, 3), log=None):
    out_dir = pathlib.Path(out_dir)
    cache = out_dir.parent / "_surface_drops"
    res = {}
    for dim in dims:
        t0 = time.perf_counter()
        n_drop = STATE_DROP[mode][dim]
        sim, _, _ = formed_drop(laplace.CASES[dim], n_drop, laplace.T_FORM[mode][dim], cache=cache)
        try:
            interior = interior_state(sim)
        finally:
            sim.close()
        state = block_state(interior)
        if log:
            log(f"{CASES[dim]}: the interior of laplace{dim}d n = {n_drop}: {interior}")
        tw = T_WAVE[mode][dim]
        waves = out_dir / "waves"
        base = {o: shear_wave(dim, state, o, tw, BLOCK[mode][dim], log=log, label="as the drop",
                              cache=waves)
                for o in ("diagonal", "axis")}
        factors = []
        if dim == 2 and mode == "full":
            for label, ov in FACTORS_2D:
                ov = dict(ov)
                s, jit = ov.pop("s", 1.0), ov.pop("jitter", 0.0)
                t_f, relax = ov.pop("t_wave", tw), ov.pop("relax", None)
                factors.append(shear_wave(dim, state, "diagonal", t_f, BLOCK[mode][dim], s=s,
                                          jitter=jit, log=log, label=label, cache=waves,
                                          relax=relax, **ov))
        G, G_err = block_G(base["diagonal"])
        sigma, sigma_err, drops, source = drop_frequencies(dim, mode, out_dir)
        preds = predictions(dim, G, G_err, sigma, sigma_err, drops)
        oriented = []
        if dim == 2 and not (mode == "quick" and source == OSC_REPORT[dim]["source"]):
            # each drop's own lattice orientations: G = C66 + (C' - C66) <cos^2 2 theta>
            # (not for the full report's drops in quick mode: they are not formed here)
            C66 = base["axis"]["stress"]["G"]
            for d, p in zip(drops, preds):
                sim, _, _ = formed_drop(laplace.CASES[dim], d[4], laplace.T_FORM[mode][dim],
                                        cache=cache)
                try:
                    st_d = interior_state(sim)
                finally:
                    sim.close()
                G_d = C66 + (G - C66) * st_d["aligned"]
                (q,) = predictions(dim, G_d, G_err, sigma, sigma_err, [d])
                oriented.append({**q, "G": G_d, "aligned": st_d["aligned"],
                                 "coherence": st_d["coherence"], "psi4": st_d["psi4"],
                                 "block": d[4]})
        res[dim] = {"state": interior, "block_state": state, "base": base, "factors": factors, "G": G, "G_err": G_err,
                    "sigma": sigma, "sigma_err": sigma_err, "source": source,
                    "predictions": preds, "oriented": oriented,
                    "extrapolation": extrapolate(preds),
                    "seconds": time.perf_counter() - t0}
    return res


# ---- report -------------------------------------------------------------------

def _G_text(m):
    w = m["wave"]
    flows = m["drift_rms"] > 0.05 * m["dx"]
    return (f"G = {g(m['stress']['G'], 3)} (stress field, r² {m['stress']['r2']:.3f}), "
            + (f"{g(w['G'], 3)} (wave: ω = {g(w['omega'], 3)}, γ = {g(w['gamma'], 3)})"
               if w else "no full period in the record")
            + f"; particles drift {g(m['drift_rms'], 2)} rms"
            + (" (the block yields and rearranges: not an elastic modulus)" if flows else ""))


def rows_for(dim, r):
    case = CASES[dim]
    rows = []
    st = r["state"]
    for o, m in r["base"].items():
        what = "C' = (C11 - C12)/2, wave along the diagonal" if o == "diagonal" else \
            "C66, wave along a lattice axis"
        rows.append(Row(case, f"shear modulus {what}, block at the drop's state (dx = "
                        f"{st['spacing']:.4f}, ρ = {st['rho_field']:.3f}, T = {st['T']:.3f})",
                        "measured (no law: the elasticity of the arrangement)",
                        g(m["stress"]["G"], 4), _G_text(m), MEASURED))
    d = r["base"]["diagonal"]
    if d["wave"]:
        rel = abs(d["stress"]["G"] / d["wave"]["G"] - 1)
        rows.append(Row(case, "G from the stress field against G from the wave's frequency "
                        "(Kelvin-Voigt block)", f"the same within {TWO_WAYS:.0%}",
                        g(d["stress"]["G"], 4), f"{rel:.1%} from {g(d['wave']['G'], 4)}",
                        judged(rel <= TWO_WAYS), LAW))
    eta_s = d["stress"]["eta_s"]
    rows.append(Row(case, "shear viscosity from the stress field (the wave's viscous stress)",
                    f"η = {g(d['eta'])} within {ETA_TOL:.0%}", g(eta_s, 4),
                    f"{eta_s / d['eta'] - 1:+.1%}", judged(abs(eta_s / d["eta"] - 1) <= ETA_TOL),
                    LAW))
    for m in r["factors"]:
        rows.append(Row(case, f"G (diagonal wave), {m['label']}",
                        f"measured; as the drop: {g(r['G'], 4)}", g(m["stress"]["G"], 4),
                        f"{m['stress']['G'] / r['G']:.2f} x the drop's state; " + _G_text(m),
                        MEASURED))
    for p in r["predictions"]:
        rows.append(Row(f"oscillation{dim}d", f"ω at R = {p['R']:.1f}: ω² = ω_R² + ω_G² with the "
                        f"block's G = {g(r['G'], 3)}", f"predicted {g(p['additive'], 4)} ± "
                        f"{g(p['additive_err'], 2)} (ω_R {g(p['omega_R'], 4)}, ω_G "
                        f"{g(p['omega_G'], 4)}; coupled root {g(p['coupled'], 4)}); "
                        "within 2 combined standard errors",
                        f"{g(p['omega'], 4)} ± {g(p['omega_err'], 2)}",
                        f"{p['omega'] / p['additive'] - 1:+.1%} ({(p['omega'] - p['additive']) / p['err']:+.1f} σ)",
                        judged(p["ok"]), LAW))
    for p in r.get("oriented", []):
        rows.append(Row(f"oscillation{dim}d", f"ω at R = {p['R']:.1f} with the drop's own lattice "
                        f"orientations: G = C66 + (C' - C66) <cos² 2θ> = {g(p['G'], 3)} "
                        f"(<cos² 2θ> = {p['aligned']:.2f})",
                        f"predicted {g(p['additive'], 4)} ± {g(p['additive_err'], 2)} "
                        f"(ω_G {g(p['omega_G'], 4)}); within 2 combined standard errors",
                        f"{g(p['omega'], 4)} ± {g(p['omega_err'], 2)}",
                        f"{p['omega'] / p['additive'] - 1:+.1%} ({(p['omega'] - p['additive']) / p['err']:+.1f} σ)",
                        judged(p["ok"]), LAW))
    ext = r["extrapolation"]
    if ext is not None:
        y, e = ext
        rows.append(Row(f"oscillation{dim}d", "issue 15's target: ω/ω_R extrapolated to 1/R → 0 "
                        f"(linear in 1/R, R = {min(p['R'] for p in r['predictions']):.1f}-"
                        f"{max(p['R'] for p in r['predictions']):.1f})",
                        f"1 within {TARGET:.0%}", pm(y, e), f"{y - 1:+.1%}",
                        judged(abs(y - 1) <= TARGET), LAW))
    return rows


def _figure(out_dir, res):
    fig = figure(5.2 * len(res), 4.2)
    axes = fig.subplots(1, len(res), squeeze=False)[0]
    for ax, (dim, r) in zip(axes, sorted(res.items())):
        P = r["predictions"]
        x = [1 / p["R"] for p in P]
        ax.errorbar(x, [p["ratio"] for p in P], [p["omega_err"] / p["omega_R"] for p in P],
                    fmt="o", color="C0", label="measured ω/ω_R")
        ax.plot(x, [p["ratio_pred"] for p in P], "s", mfc="none", color="C3",
                label=f"√(ω_R² + ω_G²)/ω_R, block G = {g(r['G'], 3)}")
        ax.plot(x, [p["coupled"] / p["omega_R"] for p in P], "^", mfc="none", color="C2",
                label="coupled elastic-capillary root")
        if r.get("oriented"):
            ax.plot([1 / p["R"] for p in r["oriented"]], [p["ratio_pred"] for p in r["oriented"]],
                    "D", mfc="none", color="C4", label="each drop's lattice orientations")
        RR = np.linspace(min(p["R"] for p in P) * 0.8, 60 if dim == 2 else 30, 60)
        rho = float(np.mean([p["rho"] for p in P]))
        x2 = ash.elastic_mode_constant(MODE_N, dim)
        wr = np.array([ash.rayleigh_omega(MODE_N, r["sigma"], rho, R, dim) for R in RR])
        ax.plot(1 / RR, np.sqrt(1 + (x2 * math.sqrt(max(r["G"], 0) / rho) / RR / wr) ** 2), "-",
                color="C3", lw=0.8)
        ax.axhline(1, color="grey", ls="--", lw=0.6)
        ax.set_xlim(0, None)
        ax.set_xlabel("1 / R")
        ax.set_ylabel("ω / ω_Rayleigh")
        ax.set_title(f"{CASES[dim]}: the elastic drop against the measured frequencies",
                     fontsize=10)
        ax.legend(fontsize=7)
    p = pathlib.Path(out_dir) / "shear_modulus_frequencies.png"
    fig.savefig(p)
    return [str(p)]


def _text(mode, res):
    lines = [__doc__.split("\n\n")[2].replace("\n", " "), ""]
    for dim, r in sorted(res.items()):
        st = r["state"]
        orders = (f", bond orders |ψ4| = {st['psi4']:.2f}, |ψ6| = {st['psi6']:.2f}"
                  if "psi4" in st else "")
        lines.append(f"**{CASES[dim]}** ({mode}; {r['seconds']:.0f} s): the interior of the formed "
                     f"laplace{dim}d drop (R = {st['R']:.1f}, {st['n_core']} particles within 0.6 R): "
                     f"nearest neighbour {st['spacing']:.4f}, density field {st['rho_field']:.4f}, "
                     f"long density {st['rho_long']:.4f}, T = {st['T']:.3f}{orders}.  Drops' "
                     f"frequencies and σ = {pm(r['sigma'], r['sigma_err'])} from {r['source']}.")
        lines.append("")
        lines.append("| block | N | dx | h | H | wave | G (stress) | G (wave) | η_s (stress) "
                     "| r² | max X | rms drift |")
        lines.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
        for m in list(r["base"].values()) + r["factors"]:
            w = m["wave"]
            lines.append(f"| {m['label']} | {m['N']} | {m['dx']:.4f} | {g(m['h'])} | {g(m['H'])} "
                         f"| {m['orientation']} | {g(m['stress']['G'], 4)} "
                         f"| {g(w['G'], 4) if w else '-'} | {g(m['stress']['eta_s'], 3)} "
                         f"| {m['stress']['r2']:.5f} | {g(m['X_max'], 3)} | {g(m['drift_rms'], 3)} |")
        if r.get("oriented"):
            lines.append("")
            lines.append("Each 2D drop's own lattice (its interior within 0.6 R: |ψ4|, the "
                         "coherence |<ψ4>| / <|ψ4|> of the local orientations, <cos² 2θ> with θ "
                         "the local lattice angle to the mode's x axis) and the uniform-strain "
                         "modulus G = C66 + (C' - C66) <cos² 2θ> it gives:")
            lines.append("")
            lines.append("| block | R | |ψ4| | coherence | <cos² 2θ> | G | predicted ω/ω_R "
                         "| measured ω/ω_R | G the drop needs |")
            lines.append("|---|---|---|---|---|---|---|---|---|")
            for p in r["oriented"]:
                lines.append(f"| {p['block']} | {p['R']:.1f} | {p['psi4']:.2f} | {p['coherence']:.2f} "
                             f"| {p['aligned']:.2f} | {g(p['G'], 3)} | {p['ratio_pred']:.3f} "
                             f"| {p['ratio']:.3f} | {g(p['G_needed'], 3)} |")
        clean = [m for m in r["factors"] if m.get("relax_drift") is None]
        if clean:
            ratios = ", ".join(f"{m['label']}: {m['stress']['G'] / r['G']:.2f}" for m in clean)
            soft = [m for m in clean if m["stress"]["G"] < 0.5 * r["G"]]
            lines.append("")
            lines.append(f"G at fixed physics against the drop's state ({g(r['G'], 4)}): {ratios}. "
                         + ("None of these takes G towards zero: each leaves it above half the "
                            "drop's state's, or raises it."
                            if not soft else
                            "Softer by more than half: " + ", ".join(m["label"] for m in soft) + "."))
        shifted = [m for m in clean if "shifting" in m["label"]]
        if shifted:
            lines.append("")
            lines.append("Particle shifting on during the wave leaves G as it is ("
                         + ", ".join(f"{m['label']}: {g(m['stress']['G'], 6)}" for m in shifted)
                         + f", against {g(r['G'], 6)}): the shift is A h U grad C, and a "
                         "uniformly strained lattice has grad C = 0 at every particle (each sees "
                         "the same centrosymmetric neighbourhood), so the strain the wave puts "
                         "in is not relaxed; shifting only moves particles where the "
                         "concentration varies.")
        for m in r["factors"]:
            if m.get("relax_drift") is not None:
                rel = m["relax_drift"] / m["dx"]
                lines.append("")
                if rel > SETTLED:
                    lines.append(
                        f"The amorphous start ({m['label']}): over the last quarter of the "
                        f"relaxation, without a wave, the particles still move by "
                        f"{g(m['relax_drift'], 3)} rms ({g(rel, 2)} dx), "
                        f"and by {g(m['drift_rms'], 3)} during the wave's record: the "
                        "jittered packing keeps rearranging, so its regression "
                        f"(G = {g(m['stress']['G'], 3)}, r² = {m['stress']['r2']:.2f}) is "
                        "not an elastic modulus; no steady amorphous packing was reached.")
                else:
                    w = m["wave"]
                    lines.append(
                        f"The {m['label']} settles under shifting: over the last "
                        f"quarter of the relaxation its particles move by {g(m['relax_drift'], 3)} "
                        f"rms ({g(rel, 2)} dx); without it they creep during the wave "
                        f"({g(m['drift_rms'], 3)} rms over the record, the rows' 'yields'), but "
                        f"the stress follows the displacement (r² = {m['stress']['r2']:.3f}): G = "
                        f"{g(m['stress']['G'], 3)} (stress), "
                        + (f"{g(w['G'], 3)} (wave)" if w else "no full period (wave)")
                        + f": {m['stress']['G'] / r['G']:.2f} x the lattice's, not zero.")
        lines.append("")
        lines.append("| R | ω measured | ω_R | ω_G | √(ω_R² + ω_G²) | coupled root | ω/ω_R "
                     "| predicted ω/ω_R | G the drop needs |")
        lines.append("|---|---|---|---|---|---|---|---|---|")
        for p in r["predictions"]:
            lines.append(f"| {p['R']:.1f} | {pm(p['omega'], p['omega_err'])} | {p['omega_R']:.4f} "
                         f"| {p['omega_G']:.4f} | {p['additive']:.4f} | {p['coupled']:.4f} "
                         f"| {p['ratio']:.3f} | {p['ratio_pred']:.3f} | {g(p['G_needed'], 3)} |")
        lines.append("")
    return "\n".join(lines)


def validate(mode, out_dir):
    t0 = time.perf_counter()
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    res = measure(mode, out_dir)
    slim = {str(d): {k: v for k, v in r.items() if k not in ("base", "factors")} |
            {"blocks": [{k: v for k, v in m.items() if k != "record"}
                        for m in list(r["base"].values()) + r["factors"]]}
            for d, r in res.items()}
    (out_dir / f"shear_modulus_{mode}.json").write_text(json.dumps(slim, indent=1, default=float))
    rows = [row for dim in sorted(res) for row in rows_for(dim, res[dim])]
    # the runs' own times (a wave read back from the cache keeps the time it
    # took), so the report's run time is that of a report without the cache
    here = time.perf_counter() - t0
    runs = sum(m["seconds"] for r in res.values() for m in list(r["base"].values()) + r["factors"])
    text = _text(mode, res) + (f"\n\nRun time: {runs / 60:.1f} min of block runs ({here:.0f} s "
                               "in this report, the rest read back from the runs' cache).")
    return Result(rows=rows, figures=_figure(out_dir, res), text=text, seconds=max(here, runs))

