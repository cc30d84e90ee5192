"""Drop oscillation (issue 4, item 5; docs/method.md §8.3): the n = 2 mode of a
drop against Rayleigh's law, omega^2 = n (n^2 - 1) sigma / (rho R^3) (2D),
n (n - 1)(n + 2) sigma / (rho R^3) (3D), with sigma from the Laplace law's
planar-limit fit dp = (d - 1) sigma / R through the Laplace validation's
drops (analysis.surface.laplace_fit_planar: a flat interface carries no
jump; the fit the slab section's Kirkwood-Buff sigma is compared with) and
the bulk density - the free-intercept fit's sigma is reported beside it; the damping against the viscous
decay rate of the mode, 2 n (n - 1) nu / R^2 = 4 nu / R^2 (2D) and Lamb's
(n - 1)(2 n + 1) nu / R^2 = 5 nu / R^2 (3D), nu = eta / rho.

Each drop is the Laplace validation's (same physics, same block, formed at
rest; the formed state is shared through a snapshot cache), given the n = 2
potential flow of velocity.oscillation with a surface speed eps omega R
(eps = 0.05: the surface moves by about 5% of R), and followed for a few
periods.  The signed n = 2 amplitude of the drop's second moments
(analysis.surface.mode2_amplitude) is fitted with a damped cosine: the
angular frequency omega (period 2 pi / omega) and the decay rate gamma,
with least-squares uncertainties (inflated for the correlated residuals)
plus the spread over sub-windows of the record (the drop is not a perfect
damped oscillator: it yields slightly and sets).
The ratio omega / omega_Rayleigh is extrapolated linearly in 1/R to R -> oo.

docs/cases.md (an independent implementation with the drop2d parameters): small
2D drops oscillate 25-31% faster than Rayleigh with sigma = 1.96 (R = 8.2:
1.31, R = 12.3: 1.245), because the interface is not thin against R; the
damping is close to 4 nu / R^2.

The large 2D drops (issue 15: R up to ~40) are discs cut from a square
lattice in the formed drops' interior state (_lattice_drops: formed blocks
of those sizes did not settle), checked for settledness before the kick;
on each the elastic-capillary model of the shear_modulus section, omega^2 =
omega_R^2 + omega_G^2 with the periodic block's C' in the same state, is
tested against the measured frequency (disc_rows).

Each drop's record is kept in the report's drop cache (named by a hash of
the formed state and the kick), so a report that adds drops runs only the
new ones.
"""
import math
import pathlib
import time

import numpy as np

from ..analysis import surface as asf
from ..cases import lattice
from . import CLAIM, LAW, Result, Row, judged
from . import _lattice_drops, laplace
from ._surface import bulk_state, figure, formed_drop, g, oscillate, pm, with_stress

TITLE = "Drop oscillation: the n = 2 mode against Rayleigh's law and the viscous damping"
ORDER = 50

CASES = {2: "oscillation2d", 3: "oscillation3d"}
MODE = 2
#: the surface displacement at the turning point, as a fraction of R
EPS = 0.05
#: what the amplitude and the run length are sized with (docs/cases.md's small-
#: drop excess): omega ~ EXPECTED_RATIO x Rayleigh
EXPECTED_RATIO = 1.25
#: block sizes (the formed drops are shared with laplace.BLOCKS where both
#: have them), periods recorded, samples per period; 3D up to issue 15's
#: R ~ 15 (n = 30: 27 000 particles; a formed cube carries no n = 2 shape
#: by its symmetry, so the kick alone sets the mode)
BLOCKS = {"quick": {2: (20, 24, 28), 3: (8,)},
          "full": {2: (20, 30, 40, 50), 3: (10, 12, 14, 16, 20, 30)}}
PERIODS = {"quick": {2: 2.0, 3: 2.0}, "full": {2: 3.0, 3: 2.0}}
SAMPLES_PER_PERIOD = 60
#: docs/cases.md's ratios omega / omega_Rayleigh (sigma = 1.96) at R = 8.2, 12.3
REF_RATIOS_2D = ((8.2, 1.31), (12.3, 1.245))
#: the band of each drop's omega / omega_Rayleigh around 1: the size of the
#: finite-interface correction allowed at these R (issue 15's target for the
#: extrapolated ratio is 3%); docs/cases.md's small 2D drops run 25-31% faster,
#: which is outside it, and the rows say so
PERIOD_TOL = 0.10
#: the band of each drop's decay rate around the viscous rate: the spread of
#: gamma over sub-windows of a record plus the O(gamma / omega)^2 ~ 6%
#: corrections to Lamb's small-viscosity rate (tests/python/test_slow_surface)
DAMPING_TOL = 0.30
#: the large drops (issue 15: up to R ~ 40 in 2D): discs cut from a square
#: lattice in the formed drops' interior state (_lattice_drops; formed blocks
#: of 70 and 90 did not settle), per mode and dim: the disc radii (R = 15
#: overlaps the formed drops, 30 and 40 are the issue's sizes: 1285, 5100,
#: 9070 particles; kicked, they cost t ~ 300, 450, 550 each); their
#: relaxation, the settledness window after it, the periods recorded (of
#: the frequency the elastic-capillary model predicts with the block's G)
DISCS = {"quick": {2: (), 3: ()}, "full": {2: (15.0, 30.0, 40.0), 3: ()}}
#: (measured: settled by t = 150 at R = 15 and 30, core pressures within
#: 2.1%; the R = 40 disc's still spread by 8.8% at t = 170, by 1.3% at 200
#: and 0.6% at 225: docs/cases.md 5.8), per dim and disc radius (the rest
#: DISC_T_RELAX_DEFAULT); stages continue the cached shorter relaxation
DISC_T_RELAX_DEFAULT = {2: 150.0, 3: 50.0}
DISC_T_RELAX = {2: {40.0: (150.0, 225.0)}, 3: {}}
DISC_WINDOW = 20.0
DISC_PERIODS = 2.0
#: issue 15's targets: omega / omega_R extrapolated to 1/R -> 0 within 3% of
#: 1, the damping of the large drops within 10% of the viscous rate
TARGET_RATIO = 0.03
TARGET_DAMPING = 0.10


def disc_t_relax(dim, radius):
    """The relaxation of the lattice disc of ``radius``: a time or stages."""
    return DISC_T_RELAX[dim].get(float(radius), DISC_T_RELAX_DEFAULT[dim])


def viscous_rate(dim, nu, R):
    return float(asf.lamb_damping(MODE, nu, R, dim))


def measure_drop(dim, n, mode, sigma, cache, log=None):
    """Form (or read) the drop of block size n, kick it, record and fit."""
    t_form = laplace.T_FORM[mode][dim]
    sim, sec_form, path = formed_drop(CASES[dim], n, t_form, cache=cache)
    t0 = time.perf_counter()
    try:
        st = bulk_state(with_stress(sim))  # its dp reads the stress field
        out = kick_and_fit(sim, st, sigma, EXPECTED_RATIO, PERIODS[mode][dim], cache,
                           path and pathlib.Path(path).name)
    finally:
        sim.close()
    out.update(n=n, start="block", seconds=time.perf_counter() - t0 + sec_form)
    R = out["R"]
    fit = out["fit"]
    if log:
        log(f"oscillation{dim}d n = {n}: R = {R:.2f}, omega = {fit['omega']:.5f} +- "
            f"{fit['omega_err']:.5f}, ratio {out['ratio']:.3f}, gamma = {fit['gamma']:.4f} "
            f"(viscous {out['gamma_visc']:.4f}), {out['seconds']:.0f} s")
    return out


def disc_modulus(dim, mode, out_dir, cache, log=None):
    """The liquid state of the formed drops' interior (shear_modulus.STATE_DROP's
    drop: its long-range density, density field and T) as a lattice, and
    the moduli of the periodic block in that state (shear_modulus.shear_wave,
    kept in that section's wave cache): dict with state, G (C', the
    diagonal wave: the n = 2 stretch along the lattice axes), G_err, C66
    (the wave along an axis)."""
    from . import shear_modulus as shm
    n_state = shm.STATE_DROP[mode][dim]
    sim, _, _ = formed_drop(CASES[dim], n_state, laplace.T_FORM[mode][dim], cache=cache)
    try:
        interior = shm.interior_state(sim)
        mass = float(sim.field("mass")[0])
    finally:
        sim.close()
    # the liquid's spacing: the lattice whose number density is the interior's
    # long-range density / m (rhoH is within 0.7% of the number density on a
    # lattice), the density field preset to the interior's (rounded as
    # shear_modulus.block_state rounds)
    kind = "square" if dim == 2 else "cubic"
    state = {"spacing": round(lattice.spacing_for_density(kind, interior["rho_long"] / mass), 4),
             "rho_field": round(interior["rho_field"], 3), "T": round(interior["T"], 3),
             "mass": mass, "lattice": kind}
    waves = pathlib.Path(out_dir).parent / "shear_modulus" / "waves"
    m = {o: shm.shear_wave(dim, state, o, shm.T_WAVE[mode][dim], shm.BLOCK[mode][dim],
                           log=log, label="as the drop", cache=waves)
         for o in ("diagonal", "axis")}
    G, G_err = shm.block_G(m["diagonal"])
    return {"state": state, "state_drop": n_state, "G": G, "G_err": G_err,
            "C66": m["axis"]["stress"]["G"]}


def measure_disc(dim, radius, mode, sigma, sigma_err, modulus, cache, log=None):
    """A lattice disc of ``radius`` in modulus['state'] (_lattice_drops),
    relaxed and checked for settledness, kicked for DISC_PERIODS periods of
    the frequency the elastic-capillary model predicts with G = C' (its
    lattice axes lie along the mode's), fitted; and the model against the
    measured frequency (shear_modulus.predictions)."""
    from . import shear_modulus as shm
    t0 = time.perf_counter()
    sim, st, settle, name = _lattice_drops.settled_disc(
        CASES[dim], dim, radius, modulus["state"], disc_t_relax(dim, radius), DISC_WINDOW,
        cache)
    try:
        (pre,) = shm.predictions(dim, modulus["G"], modulus["G_err"], sigma, sigma_err,
                                 [(st["R"], st["rho"], 0.0, 0.0)])
        # the relaxation (when it ran now) and the window count with the kick
        out = kick_and_fit(sim, st, sigma, pre["ratio_pred"], DISC_PERIODS, cache, name,
                           setup_seconds=time.perf_counter() - t0)
    finally:
        sim.close()
    f = out["fit"]
    (model,) = shm.predictions(dim, modulus["G"], modulus["G_err"], sigma, sigma_err,
                               [(out["R"], out["rho"], f["omega"], f["omega_err"])])
    # omega^2 - omega_R^2 with the frequency's error and sigma's (omega_R^2 ~ sigma)
    wG2 = f["omega"] ** 2 - out["omega_R"] ** 2
    wG2_err = math.hypot(2 * f["omega"] * f["omega_err"], out["omega_R"] ** 2 * sigma_err / sigma)
    model.update(omega_G2_measured=wG2, omega_G2_measured_err=wG2_err,
                 omega_G2_model=model["omega_G"] ** 2, G=modulus["G"])
    out.update(n=None, start="disc", disc_radius=radius, settle=settle, model=model,
               seconds=time.perf_counter() - t0)
    if log:
        log(f"oscillation{dim}d disc R0 = {radius:g}: R = {out['R']:.2f}, settled "
            f"{settle['settled']} (core pressure spread {settle['pressure_spread']:.3f}, radius "
            f"drift {settle['radius_drift']:.2e}), omega = {f['omega']:.5f} +- "
            f"{f['omega_err']:.5f}, ratio {out['ratio']:.3f} (model {model['ratio_pred']:.3f}), "
            f"gamma = {f['gamma']:.5f} (viscous {out['gamma_visc']:.5f}), {out['seconds']:.0f} s")
    return out


def kick_and_fit(sim, st, sigma, expected_ratio, periods, cache=None, key=None,
                 setup_seconds=0.0):
    """Kick a drop at rest (bulk state ``st``) with the n = 2 flow of surface
    speed EPS x expected_ratio x omega_R x R, record ``periods`` expected
    periods (the record kept in ``cache`` under ``key``, the name of the
    drop's start), and fit a damped cosine: dict (JSON-ready) with R, rho,
    T, N, omega_R, the fit (the spread over sub-windows added to its
    errors), ratio, gamma_visc, the record, and kick_seconds: the wall time
    the record took (plus ``setup_seconds``, the drop's own preparation
    when it ran now), kept in the record when it is cached."""
    dim = sim.dim
    R, rho = st["R"], st["rho"]
    w_R = float(asf.rayleigh_omega(MODE, sigma, rho, R, dim))
    w_est = expected_ratio * w_R
    t_run = periods * 2 * math.pi / w_est
    amp, n_samples = EPS * w_est * R, int(periods * SAMPLES_PER_PERIOD)
    rec_path, rec = _cached_record(cache, key, amp, t_run, n_samples)
    if rec is None:
        t0 = time.perf_counter()
        rec = oscillate(sim, st, MODE, amp, t_run, n_samples=n_samples)
        rec["seconds"] = np.float64(time.perf_counter() - t0 + setup_seconds)
        _store_record(rec_path, rec)
    eta = sim.get("eta")
    fit = asf.fit_damped_cosine(rec["t"], rec["amplitude"])
    # the record is not one damped cosine (the drop yields a little and
    # sets: see the text); the spread of omega and gamma over sub-windows
    # is a systematic error added to the fit's
    t, a = rec["t"], rec["amplitude"]
    T = 2 * math.pi / fit["omega"]
    sub = []
    for lo, hi in ((0.25 * T, t[-1]), (0.0, 0.67 * t[-1]), (0.5 * T, t[-1])):
        k = (t >= lo) & (t <= hi)
        if np.count_nonzero(k) >= 20 and hi - lo >= T:
            f2 = asf.fit_damped_cosine(t[k], a[k], omega_guess=fit["omega"],
                                       gamma_guess=fit["gamma"])
            sub.append((f2["omega"], f2["gamma"]))
    sub = np.array(sub).reshape(-1, 2)
    w_sys = float(np.std(np.concatenate([[fit["omega"]], sub[:, 0]]), ddof=1)) if len(sub) else 0.0
    g_sys = float(np.std(np.concatenate([[fit["gamma"]], sub[:, 1]]), ddof=1)) if len(sub) else 0.0
    fit["omega_err_stat"], fit["gamma_err_stat"] = fit["omega_err"], fit["gamma_err"]
    fit["omega_err_window"], fit["gamma_err_window"] = w_sys, g_sys
    fit["omega_err"] = float(math.hypot(fit["omega_err"], w_sys))
    fit["gamma_err"] = float(math.hypot(fit["gamma_err"], g_sys))
    fit["period_err"] = float(2 * math.pi * fit["omega_err"] / fit["omega"] ** 2)
    nu = eta / rho
    # the kick's own wall time, kept in the record (NaN for a record cached
    # before it was): what a report without the cache spends on it
    kick_s = float(rec["seconds"]) if "seconds" in rec else math.nan
    return {"N": st["n_drop"], "R": R, "rho": rho, "T": st["T"], "omega_R": w_R,
            "amplitude_set": amp, "t_run": t_run, "kick_seconds": kick_s,
            "fit": {k: v for k, v in fit.items() if k != "cov"},
            "ratio": fit["omega"] / w_R, "ratio_err_fit": fit["omega_err"] / w_R,
            "gamma_visc": viscous_rate(dim, nu, R), "nu": nu,
            "record": {k: np.asarray(v).tolist() for k, v in rec.items() if k != "seconds"}}


def _cached_record(cache, formed, amplitude, t_run, n_samples):
    """(path, record or None): the record of the kick (amplitude, t_run,
    n_samples) of the drop whose start is named ``formed`` (the name of its
    snapshot, which carries the hash of the whole set-up), stored in
    ``cache``; (None, None) without a cache or name."""
    if cache is None or formed is None:
        return None, None
    import hashlib
    key = f"{formed} {MODE} {amplitude:.12g} {t_run:.12g} {n_samples}"
    path = pathlib.Path(cache) / f"kicked_{hashlib.sha1(key.encode()).hexdigest()[:16]}.npz"
    if path.is_file():
        with np.load(path) as f:
            return path, {k: f[k] for k in f.files}
    return path, None


def _store_record(path, rec):
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        np.savez(path, **{k: np.asarray(v) for k, v in rec.items()})


def sigma_of_laplace(dim, mode, out_dir, cache=None, log=None):
    """(sigma, sigma_err, sigma_free, sigma_free_err, source): the Laplace
    law's planar-limit fit (dp = (d - 1) sigma / R, p0 = 0) through the
    Laplace validation's drops (laplace.sigma_for: this report's, or
    measured now), and the free-intercept fit's sigma for comparison."""
    fit, points, source = laplace.sigma_for(dim, mode, out_dir, cache=cache, log=log)
    planar = asf.laplace_fit_planar([p["R"] for p in points], [p["dp"] for p in points],
                                    [p["dp_err"] for p in points], dim)
    return (planar["sigma"], planar["sigma_err"], fit["sigma"], fit["sigma_err"],
            f"the planar-limit fit dp = {'' if dim == 2 else '2 '}σ/R through the drops of "
            f"{source}")


def measure(mode, out_dir, dims=(2, 3), log=None):
    out_dir = pathlib.Path(out_dir)
    cache = out_dir.parent / "_surface_drops"
    res = {}
    for dim in dims:
        t0 = time.perf_counter()
        sigma, sigma_err, sigma_free, sigma_free_err, source = sigma_of_laplace(
            dim, mode, out_dir, cache=cache, log=log)
        if not (math.isfinite(sigma) and sigma > 0 and math.isfinite(sigma_err)):
            # a failed Laplace fit (quick mode's few small drops): size the
            # runs and compare with docs/cases.md's sigma instead, and say so
            source += (f" gave σ = {g(sigma)}, unusable; docs/cases.md's σ = "
                       f"{laplace.REF_SIGMA_2D[0]} ± {laplace.REF_SIGMA_2D[1]} used instead")
            sigma, sigma_err = laplace.REF_SIGMA_2D[0], laplace.REF_SIGMA_2D[1]
        drops = [measure_drop(dim, n, mode, sigma, cache, log) for n in BLOCKS[mode][dim]]
        modulus = None
        if DISCS[mode][dim]:
            modulus = disc_modulus(dim, mode, out_dir, cache, log)
            drops += [measure_disc(dim, r0, mode, sigma, sigma_err, modulus, cache, log)
                      for r0 in DISCS[mode][dim]]
        R = np.array([d["R"] for d in drops])
        ratio = np.array([d["ratio"] for d in drops])
        # sigma's error scales every ratio alike (omega_R ~ sqrt(sigma)):
        # fit with the frequency errors alone, add it to the intercept after
        rel_sig = 0.5 * sigma_err / sigma
        ext = None
        if len(drops) >= 2:
            ext = asf.extrapolate_inverse_radius(R, ratio, [d["ratio_err_fit"] for d in drops])
            ext = {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in ext.items()}
            ext["y_inf_err_total"] = math.hypot(ext["y_inf_err"], rel_sig * ext["y_inf"])
        for d in drops:
            d["ratio_err"] = math.hypot(d["ratio_err_fit"], rel_sig * d["ratio"])
        res[dim] = {"sigma": sigma, "sigma_err": sigma_err, "sigma_source": source,
                    "sigma_free": sigma_free, "sigma_free_err": sigma_free_err,
                    "drops": drops, "extrapolation": ext, "modulus": modulus,
                    "seconds": time.perf_counter() - t0}
    return res


# ---- report ---------------------------------------------------------------------

def rows_for(dim, r):
    case = CASES[dim]
    law = ("ω² = 6σ/(ρR³)" if dim == 2 else "ω² = 8σ/(ρR³)")
    visc = "γ = 4ν/R²" if dim == 2 else "γ = 5ν/R² (Lamb)"
    rows = []
    for d in r["drops"]:
        f = d["fit"]
        rows.append(Row(case, f"period, R = {d['R']:.1f} ({d['N']} particles{_start(d)})",
                        f"Rayleigh {law}: T = {2 * math.pi / d['omega_R']:.1f}; ω/ω_R = 1 "
                        f"within {PERIOD_TOL:.0%}", pm(f["period"], f["period_err"]),
                        f"ω/ω_R = {pm(d['ratio'], d['ratio_err'])} ({d['ratio'] - 1:+.0%})",
                        judged(abs(d["ratio"] - 1) <= PERIOD_TOL), LAW))
    for d in r["drops"]:
        f = d["fit"]
        rows.append(Row(case, f"damping rate, R = {d['R']:.1f}{_start(d)}",
                        f"{visc} = {d['gamma_visc']:.4f}; within {DAMPING_TOL:.0%}",
                        pm(f["gamma"], f["gamma_err"]),
                        f"γ/γ_visc = {f['gamma'] / d['gamma_visc']:.2f}",
                        judged(abs(f["gamma"] / d["gamma_visc"] - 1) <= DAMPING_TOL), LAW))
    rows += disc_rows(dim, r)
    ext = r["extrapolation"]
    if ext is not None:
        Rs = [d["R"] for d in r["drops"]]
        y, e = ext["y_inf"], ext["y_inf_err_total"]
        rows.append(Row(case, f"ω/ω_Rayleigh extrapolated to 1/R → 0 (linear in 1/R, "
                        f"R = {min(Rs):.1f}-{max(Rs):.1f})", "1 (Rayleigh, thin interface); "
                        "within 2 standard errors",
                        pm(y, e), f"{y - 1:+.0%} ({(y - 1) / e:+.1f} σ)" if e > 0 else "nan",
                        judged(bool(abs(y - 1) <= 2 * e)), LAW))
        if any(d.get("start") == "disc" for d in r["drops"]):
            rows.append(Row(case, "issue 15's target: ω/ω_R extrapolated to 1/R → 0 (linear in "
                            f"1/R, R = {min(Rs):.1f}-{max(Rs):.1f}, formed drops and lattice "
                            "discs)", f"1 within {TARGET_RATIO:.0%}", pm(y, e), f"{y - 1:+.1%}",
                            judged(bool(abs(y - 1) <= TARGET_RATIO)), LAW))
    if dim == 2:
        for R_ref, ref, d, ours, err, ok in reference_comparisons(r):
            rows.append(Row(case, f"ω/ω_Rayleigh with docs/cases.md's σ = 1.96, R = {d['R']:.1f} "
                            f"(nearest to its R = {R_ref})", f"docs/cases.md: {ref}; within 2 "
                            "standard errors", pm(ours, err),
                            f"{ours - ref:+.3f} ({(ours - ref) / err:+.1f} σ)"
                            if err > 0 else "nan", judged(ok), CLAIM))
    return rows


def _start(d):
    return ", lattice disc" if d.get("start") == "disc" else ""


def disc_rows(dim, r):
    """The large lattice discs' rows: settled before the kick, the elastic
    term omega^2 - omega_R^2 against the block's omega_G^2, the damping
    against issue 15's 10%."""
    case = CASES[dim]
    visc = "4ν/R²" if dim == 2 else "5ν/R² (Lamb)"
    rows = []
    for d in r["drops"]:
        if d.get("start") != "disc":
            continue
        s, m, f = d["settle"], d["model"], d["fit"]
        radii = ", ".join(f"{x:g}" for x in s["core_radii"])
        rows.append(Row(case, f"lattice disc R = {d['R']:.1f} settled before the kick (relaxed "
                        f"t = {s['t_relax']:g}, then at rest for {s['t_window']:g})",
                        f"bulk pressure within {radii} R the same within "
                        f"{_lattice_drops.PRESSURE_UNIFORM:.0%} of dp, R steady to "
                        f"{_lattice_drops.RADIUS_STEADY:g}",
                        f"spread {s['pressure_spread']:.1%}, drift {s['radius_drift']:.1e}",
                        f"dp = {g(s['dp'], 4)} (dp R/(d-1) = {g(s['sigma_of_drop'], 4)})",
                        judged(s["settled"]), LAW))
        rows.append(Row(case, f"ω² − ω_R² at R = {d['R']:.1f} (lattice disc) against the "
                        f"elastic term ω_G² of the block's G = C' = {g(m['G'], 3)}",
                        f"ω² = ω_R² + ω_G²: ω_G² = {g(m['omega_G2_model'], 3)}, ω = "
                        f"{g(m['additive'], 4)} ± {g(m['additive_err'], 2)}; within 2 combined "
                        "standard errors (in ω)",
                        pm(m["omega_G2_measured"], m["omega_G2_measured_err"]),
                        f"ω {m['omega'] / m['additive'] - 1:+.1%} from the model "
                        f"({(m['omega'] - m['additive']) / m['err']:+.1f} σ); G needed "
                        f"{g(m['G_needed'], 3)}", judged(m["ok"]), LAW))
        q = f["gamma"] / d["gamma_visc"]
        rows.append(Row(case, f"issue 15's target: damping rate, R = {d['R']:.1f} (lattice disc)",
                        f"γ = {visc} = {d['gamma_visc']:.5f}; within {TARGET_DAMPING:.0%}",
                        pm(f["gamma"], f["gamma_err"]), f"γ/γ_visc = {q:.2f}",
                        judged(abs(q - 1) <= TARGET_DAMPING), LAW))
    return rows


def _discs_paragraph(dim, r):
    """What the large lattice discs are and what they show, from the data."""
    m = r["modulus"]
    st = m["state"]
    discs = [d for d in r["drops"] if d.get("start") == "disc"]
    parts = []
    for d in discs:
        s, q = d["settle"], d["model"]
        parts.append(f"R = {d['R']:.1f} ({d['N']} particles): core pressure "
                     + "/".join(f"{p:.4f}" for p in s["core_pressures"])
                     + f" (spread {s['pressure_spread']:.1%}), radius drift "
                     f"{s['radius_drift']:.1e}, dp R/(d-1) = {s['sigma_of_drop']:.3f}; ω/ω_R = "
                     f"{pm(d['ratio'], d['ratio_err'])} against the model's "
                     f"{q['ratio_pred']:.3f}, ω² − ω_R² = "
                     f"{pm(q['omega_G2_measured'], q['omega_G2_measured_err'])} against ω_G² = "
                     f"{g(q['omega_G2_model'], 3)} (the G the frequency needs: "
                     f"{g(q['G_needed'], 3)}); γ/γ_visc = "
                     f"{d['fit']['gamma'] / d['gamma_visc']:.2f}")
    return (f"**Large drops: lattice discs ({CASES[dim]}).** Formed blocks of 70 and 90 "
            "(R ~ 29, 38) were not settled by t = 150 when tried (their bulk pressure varied "
            "across the core), so the large drops start as the formed drops' interior does: a "
            f"{st['lattice']} lattice (`_lattice_drops`) at the liquid's spacing dx = "
            f"{st['spacing']:.4f} (number density = the long-range density "
            f"{st['spacing'] ** -dim * st['mass']:.4f} of the interior of the formed block "
            f"{m['state_drop']}), mass {g(st['mass'])}, the density field preset to the "
            f"interior's {st['rho_field']:.3f}, T = {st['T']:g}, the lattice axes along the "
            "mode's, cut to a disc, relaxed with the case's thermostat to t = "
            + ", ".join(f"{d['settle']['t_relax']:g} (R = {d['R']:.0f})" for d in discs)
            + f" and held at rest for {DISC_WINDOW:g} more, over which its "
            "settledness is measured (bulk pressure within "
            + ", ".join(f"{x:g}" for x in _lattice_drops.CORE_RADII)
            + " R; the radius drift), then kicked and recorded for "
            f"{DISC_PERIODS:g} periods of the frequency the elastic-capillary model predicts. "
            f"The periodic block in the same state (shear_modulus.shear_wave) has C' = "
            f"{g(m['G'], 4)} (the n = 2 stretch along the lattice axes: the model's G) and "
            f"C66 = {g(m['C66'], 4)}. " + "; ".join(parts) + ".")


def _agreement_text(r):
    """'matched at R = 8.4 (1.32 +- 0.02), not at R = 12.6 (1.54 +- 0.08)'."""
    parts = {True: [], False: []}
    for _, _, d, ours, err, ok in reference_comparisons(r):
        parts[ok].append(f"R = {d['R']:.1f} ({pm(ours, err)})")
    text = []
    if parts[True]:
        text.append("matched at " + ", ".join(parts[True]))
    if parts[False]:
        text.append("not matched at " + ", ".join(parts[False]) + " (its row fails)")
    return ", ".join(text)


def reference_comparisons(r):
    """docs/cases.md's 2D ratios against the drop nearest in radius, with its
    sigma (1.96) in Rayleigh's law so the two frequencies compare: [(R_ref,
    ref, drop, our ratio, its error, within 2 standard errors)]."""
    out = []
    k = math.sqrt(r["sigma"] / laplace.REF_SIGMA_2D[0])
    for R_ref, ref in REF_RATIOS_2D:
        d = min(r["drops"], key=lambda d: abs(d["R"] - R_ref))
        ours, err = d["ratio"] * k, d["ratio_err_fit"] * k
        out.append((R_ref, ref, d, ours, err, bool(abs(ours - ref) <= 2 * err)))
    return out


def _figures(out_dir, res):
    out_dir = pathlib.Path(out_dir)
    figs = []
    fig = figure(5.2 * len(res), 4.2)
    axes = fig.subplots(1, len(res), squeeze=False)[0]
    for ax, (dim, r) in zip(axes, sorted(res.items())):
        for k, d in enumerate(r["drops"]):
            t = np.array(d["record"]["t"])
            a = np.array(d["record"]["amplitude"])
            f = d["fit"]
            ax.plot(t, a / d["R"], ".", ms=2.5, color=f"C{k}",
                    label=f"R = {d['R']:.1f}: T = {pm(f['period'], f['period_err'])}, "
                          f"γ = {g(f['gamma'], 3)}")
            tt = np.linspace(t[0], t[-1], 600)
            ax.plot(tt, asf.damped_cosine(tt, f["amplitude"], f["gamma"], f["omega"], f["phase"],
                                          f["offset"]) / d["R"], "-", lw=0.8, color=f"C{k}")
        ax.axhline(0, color="grey", lw=0.5)
        ax.set_xlabel("t after the kick")
        ax.set_ylabel("(a_x - a_y) / 2R" if dim == 2 else "2/3 (a_z - a_xy) / R")
        ax.set_title(f"oscillation{dim}d: n = 2 amplitude of the axes, fits", fontsize=10)
        ax.legend(fontsize=7)
    p = out_dir / "oscillation_axes.png"
    fig.savefig(p)
    figs.append(str(p))

    fig = figure(5.2 * len(res), 4.2)
    axes = fig.subplots(1, len(res), squeeze=False)[0]
    for ax, (dim, r) in zip(axes, sorted(res.items())):
        x = np.array([1 / d["R"] for d in r["drops"]])
        y = np.array([d["ratio"] for d in r["drops"]])
        ax.errorbar(x, y, [d["ratio_err_fit"] for d in r["drops"]], fmt="o", color="C0",
                    label=f"ω/ω_Rayleigh (σ = {pm(r['sigma'], r['sigma_err'])})")
        gam = np.array([d["fit"]["gamma"] / d["gamma_visc"] for d in r["drops"]])
        ax.plot(x, gam, "s", mfc="none", color="C2", label="γ / viscous rate")
        ext = r["extrapolation"]
        xx = np.linspace(0, x.max() * 1.15, 50)
        if ext is not None:
            ax.plot(xx, ext["intercept"] + ext["slope"] * xx, color="C0",
                    label=f"linear in 1/R: {pm(ext['y_inf'], ext['y_inf_err_total'])} at 1/R = 0")
        if dim == 2:
            ax.plot([1 / R for R, _ in REF_RATIOS_2D], [v for _, v in REF_RATIOS_2D], "kx",
                    label="docs/cases.md (σ = 1.96)")
        ax.axhline(1, color="grey", lw=0.6, ls="--")
        ax.set_xlim(0, None)
        ax.set_xlabel("1 / R")
        ax.set_ylabel("ratio")
        ax.set_title(f"oscillation{dim}d: ω and γ against the laws", fontsize=10)
        ax.legend(fontsize=7)
    p = out_dir / "oscillation_ratio_vs_inverse_radius.png"
    fig.savefig(p)
    figs.append(str(p))
    return figs


def _rescaled(res):
    """The earlier preparations' ratios (measured with sigma = 2.3) brought to
    this section's 2D sigma (ratio ~ sigma^-1/2): a clause, or '' without
    a 2D result."""
    r2 = res.get(2)
    if not r2 or not (r2["sigma"] > 0):
        return ""
    k = math.sqrt(2.3 / r2["sigma"])
    return (f"; with this section's σ = {r2['sigma']:.2f} they are {k:.3f} times larger: "
            f"{0.94 * k:.2f} and {1.5 * k:.2f}")


def _cases_paragraph(r):
    """The 2D drops against docs/cases.md's small-drop excess and the trend in R,
    worded from the measurements."""
    drops = r["drops"]
    ext = r["extrapolation"]
    worst = max(drops, key=lambda d: d["fit"]["omega_err_window"] / d["fit"]["omega"])
    trend = ""
    if ext is not None:
        grows = ext["slope"] < 0        # the ratio against 1/R: falling = growing with R
        trend = (f"; the ratio {'grows' if grows else 'falls'} with R (slope in 1/R "
                 f"{pm(ext['slope'], ext['slope_err'])}), "
                 + ("not towards 1 as an interface-width effect would: an elastic restoring "
                    "force of the frozen packing (shear modulus G: ω_G² ~ G/(ρR²) against "
                    "ω_R² ~ σ/(ρR³)) grows relative to capillarity with R, which is what the "
                    "trend looks like (the shear_modulus section tests it)"
                    if grows else "as an interface-width effect would")
                 + f"; the linear extrapolation in 1/R has χ²/dof = {ext['chi2_red']:.1f}"
                 + (" - the line does not describe the points" if ext["chi2_red"] > 3 else ""))
    return ("**Against docs/cases.md.** ω/ω_R over R = "
            + ", ".join(f"{d['R']:.1f}: {d['ratio']:.2f}" for d in drops)
            + f" (σ = {r['sigma']:.2f}). docs/cases.md's small-drop excess (1.31 at R = 8.2, "
            "1.245 at 12.3 with σ = 1.96), with the same σ: " + _agreement_text(r)
            + trend + f". The record least like one damped cosine (largest spread of ω over "
            f"sub-windows): R = {worst['R']:.1f}, "
            f"{worst['fit']['omega_err_window'] / worst['fit']['omega']:.1%} of ω.")


def _text(mode, res):
    lines = [
        "Drops: the Laplace validation's (formed at rest, then kicked with the n = 2 potential "
        f"flow of `velocity.oscillation`, surface speed eps ω R, eps = {EPS}); recorded "
        f"{SAMPLES_PER_PERIOD} times per expected period; the signed n = 2 amplitude of the "
        "second moments (2D (a_x - a_y)/2, 3D 2/3 (a_z - a_x,y) with a_i = sqrt((d+2) <x_i^2>)) "
        "fitted with A exp(-γt) cos(ωt + φ) + c by least squares (uncertainties inflated by the "
        "residuals' autocorrelation time). ω_R from Rayleigh's law with σ from the Laplace "
        "law's planar limit, dp = (d - 1)σ/R fitted through the Laplace section's drops with "
        "p0 = 0 (`analysis.surface.laplace_fit_planar`: a flat interface carries no pressure "
        "jump; it is the fit the slab section's Kirkwood-Buff σ is compared with), and ρ, R "
        "the bulk density and equimolar radius of the drop (ρ R^d fixed by the mass). The "
        "free-intercept fit's σ is given beside it in each table heading; with it every ratio "
        "would be sqrt(σ_planar/σ_free) times this section's. "
        "The ratio's error bar in the figure is the frequency fit's; σ's uncertainty (a common "
        "scale of every ratio, δratio/ratio = δσ/2σ) is added to the extrapolated value and the "
        "table. ν = η/ρ.",
        "",
        "**What the record shows and what was tried.** The drop is not a perfect damped "
        "oscillator: libsph's drops at T = 0.2 have no particle diffusion (temperature is "
        "internal energy), so the formed drop is a frozen, disordered packing that yields a "
        "little in the first swing and then oscillates about a slightly set shape (the fitted "
        "offset c). The spread of ω and γ over sub-windows of the record (from T/4, from "
        "T/2, the first two thirds) is added to their errors. Other preparations, measured "
        "while choosing this one (their ratios with the σ = 2.3 of that time" + _rescaled(res)
        + "): (1) a disc cut from a hex lattice at the liquid "
        "density (R = 8.05, kicked after relaxing for t = 30) stays a crystal: ω = 0.113 ± "
        "0.002, ω/ω_R = 0.94, damping 1.25 x viscous and a permanent set of 0.5% of R; "
        "(2) the kick given to the block at t = 0 together with the formation (what `sph run "
        "oscillation2d` does): the drop forms elongated (set 0.65% of R) and its remaining "
        "small oscillation (0.1% of R) runs at ω = 0.172, ω/ω_R = 1.5 - an elastic response "
        "about the set shape; (3) the formed drop at eps = 0.02, 0.05, 0.1, 0.2 (R = 8.4): "
        "ω = 0.128, 0.128, 0.130, 0.120, so eps = 0.05 is in the amplitude-independent range.",
        "",
    ]
    r2 = res.get(2)
    if r2 and len(r2["drops"]) >= 3:
        lines += [_cases_paragraph(r2), ""]
    for dim, r in sorted(res.items()):
        if r.get("modulus"):
            lines += [_discs_paragraph(dim, r), ""]
    for dim, r in sorted(res.items()):
        free = (f"; the free-intercept fit's σ = {pm(r['sigma_free'], r['sigma_free_err'])}"
                if "sigma_free" in r else "")
        lines.append(f"**{CASES[dim]}** ({mode}; σ = {pm(r['sigma'], r['sigma_err'])} from "
                     f"{r['sigma_source']}{free}; {r['seconds']:.0f} s):")
        lines.append("")
        lines.append("| block | N | R | ρ | T | ω | ω_R | ω/ω_R | γ | γ_visc | γ/γ_visc "
                     "| offset c/R | run t |")
        lines.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        for d in r["drops"]:
            f = d["fit"]
            block = d["n"] if d.get("start", "block") == "block" else f"disc {d['disc_radius']:g}"
            lines.append(f"| {block} | {d['N']} | {d['R']:.2f} | {d['rho']:.4f} | {d['T']:.3f} "
                         f"| {pm(f['omega'], f['omega_err'])} | {d['omega_R']:.5f} "
                         f"| {pm(d['ratio'], d['ratio_err'])} | {pm(f['gamma'], f['gamma_err'])} "
                         f"| {d['gamma_visc']:.4f} | {f['gamma'] / d['gamma_visc']:.2f} "
                         f"| {f['offset'] / d['R']:+.4f} | {d['t_run']:.0f} |")
        lines.append("")
    return "\n".join(lines)


def validate(mode, out_dir):
    t0 = time.perf_counter()
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    res = measure(mode, out_dir)
    import json
    (out_dir / f"oscillation_{mode}.json").write_text(
        json.dumps({str(k): v for k, v in res.items()}, indent=1, default=float))
    rows = [row for dim in sorted(res) for row in rows_for(dim, res[dim])]
    # the records' own times (one read back from the cache keeps the time it
    # took: the kick, and a lattice disc's relaxation), so the run time is
    # that of a report without them (the formed drops are the Laplace
    # section's)
    here = time.perf_counter() - t0
    kicks = [d.get("kick_seconds", math.nan) for r in res.values() for d in r["drops"]]
    runs = sum(k for k in kicks if math.isfinite(k))
    untimed = sum(1 for k in kicks if not math.isfinite(k))
    text = _text(mode, res) + (
        f"\n\nRun time: {runs / 60:.1f} min of runs (the kicks, and the lattice discs' "
        f"relaxations; {here:.0f} s in this report, the "
        "rest read back from the runs' cache" + (f"; {untimed} record(s) cached without their "
                                                  "time" if untimed else "") + ").")
    return Result(rows=rows, figures=_figures(out_dir, res), text=text, seconds=max(here, runs))
