"""Laplace law (issue 4, item 4; docs/method.md §8.3): the pressure jump of
static drops is linear in 1/R, dp = (d - 1) sigma / R; sigma from the slope.

Cases laplace2d / laplace3d (one drop each) are run at several sizes by
overriding [particles] n: drop2d's block (dx = 1) / drop3d_large's cube
(dx = 0.825, the liquid's summation density) formed into a drop at rest,
thermostatted to T = 0.2, then
sampled over a window (residual breathing averages out).  dp is the
mechanical pressure of the bulk (the particles within R/2 of the centre),
from the virial of libsph's pair forces - libsph's stress field (option
stress, docs/method.md §10.1), summed by analysis.surface.bulk_virial_pressure
- minus the vacuum outside (0); R is the equimolar radius.  The fit
dp = p0 + (d - 1) sigma / R gives sigma and p0 with least-squares
uncertainties (scaled by the reduced chi^2 where the scatter exceeds the
error bars).  The mean of libsph's pressure field over the bulk is fitted
too and reported next to it.

docs/cases.md's reference (an independent implementation of docs/method.md with the
drop2d parameters): 2D sigma = 1.96 +- 0.21 over R = 8-16; drops with R
below about 1.5 x the cohesive support 2H do not follow 1/R.  The 2D radii
here start at that bound (1.5 x 2H = 6); the 3D radii (full mode) span
R = 5.1-10.2 (six cubes 10^3-20^3), the quick mode's three small cubes
(R = 4.1-6.1) only check that the machinery runs.

At the collision settings (``measure_collision``): the surface tension the
collision validation's Weber numbers use.  The drops are made as the
collision drops are (validation.collision.relaxing_simulation: lattice discs
of the collision case at its dx, its physics - T = 0.3, temperature_density
= long, eta = 0.5 - and the scaling thermostat of its drop relaxation,
tau = 1) at several radii, relaxed longer than the collision's t = 30, then
sampled and fitted as above.
"""
import json
import math
import pathlib
import time

import numpy as np

from ..analysis import surface as asf
from ..core.errors import SphError
from . import CLAIM, FAIL, LAW, MEASURED, Result, Row, judged
# shared with the other of collision / laplace, and read as this module's names
from ._collision_drops import (COLLISION_CASE, COLLISION_KEY, RELAX_TAU, RESULT_FILE,  # noqa: F401
                               SIGMA_2D_COLLISION, case_spec, relaxing_simulation)
from ._surface import figure, formed_drop, g, pm, run_cached, sample_static

TITLE = "Laplace law: the pressure jump of static drops against 1/R, and sigma"
ORDER = 40

CASES = {2: "laplace2d", 3: "laplace3d"}
#: block sizes (edge, particles per axis) per mode and dimension: 2D blocks
#: at dx = 1 give R = 0.42 n, 3D cubes at dx = 0.825 R = 0.51 n (equimolar;
#: 10^3: 5.1, 20^3: 10.2).  At drop3d's dx = 0.81 cubes above 10^3 failed
#: in the first time unit (the summation start 1% below 1/b: the bulk
#: expands and cools through T = 0; see the case files), which had kept the
#: 3D fit to R = 4.1-6.1, none above 1.5 x 2H = 6)
BLOCKS = {"quick": {2: (20, 24, 28), 3: (8, 10, 12)},
          "full": {2: (20, 25, 30, 40, 50), 3: (10, 12, 14, 16, 18, 20)}}
#: formation time per mode and dimension (the 2D 30 x 30 block is round and
#: its bulk pressure steady to 0.2% by t = 150; the 3D 12^3 cube still
#: carries kinetic energy 1.5 (0.9 per mil of its cohesive energy) at t = 30;
#: at dx = 0.825 the 15^3 radius is within 0.4% of the final after t = 10,
#: and at t = 50 the 20^3 drop keeps kinetic energy 4.9 of residual breathing,
#: 6e-4 per particle, which the window below averages)
T_FORM = {"quick": {2: 80.0, 3: 15.0}, "full": {2: 150.0, 3: 50.0}}
#: averaging window and samples after formation (residual breathing)
T_AVERAGE = {"quick": {2: 16.0, 3: 4.0}, "full": {2: 30.0, 3: 10.0}}
SAMPLES = {"quick": {2: 9, 3: 3}, "full": {2: 16, 3: 6}}
#: docs/cases.md's 2D reference: sigma, its uncertainty, the radii it covers
REF_SIGMA_2D = (1.96, 0.21, "R = 8-16")
#: the radii of that reference (with some margin: our 40 x 40 block, R = 16.8)
REF_RMAX = 17.0
#: linear within the errors: reduced chi^2 below this (with the errors of
#: the points, quenched disorder of each drop's particles included)
CHI2_MAX = 3.0

#: the drops at the collision settings (of _collision_drops.COLLISION_CASE):
#: the lattice-disc radii per mode (the collision drops: 8 and 6), the
#: relaxation (the collision relaxes for 30), averaging window and samples
COLLISION_RADII = {"quick": (6.0, 8.0, 11.0),
                   "full": (6.0, 8.0, 10.0, 12.0, 14.0, 17.0, 20.0)}
COLLISION_T_FORM = {"quick": 30.0, "full": 100.0}
COLLISION_T_AVERAGE = {"quick": 10.0, "full": 30.0}
COLLISION_SAMPLES = {"quick": 6, "full": 16}
#: the row label of those drops
COLLISION_LABEL = "laplace2d at the collision settings (T = 0.3, long)"


def sample_drops(label, sizes, make, t_avg, samples, log=None):
    """Make a drop per size (``make(size)``: the formed simulation), sample
    its bulk state over t_avg and close it: (points, failed).  A drop that
    fails to form (SphError) is recorded in failed, not raised: the others
    stand.  Each point carries its size as "block"."""
    points, failed = [], []
    for n in sizes:
        t1 = time.perf_counter()
        try:
            sim = make(n)
        except SphError as exc:
            failed.append({"block": n, "error": str(exc)})
            continue
        try:
            st, _ = sample_static(sim, t_avg, samples)
        finally:
            sim.close()
        st.update(block=n, seconds=time.perf_counter() - t1)
        points.append(st)
        if log:
            log(f"{label} {n:g}: R = {st['R']:.3f}, dp = {st['dp']:.4f} "
                f"+- {st['dp_err']:.4f} (EOS field {st['dp_eos']:.4f}), "
                f"{st['seconds']:.0f} s")
    return points, failed


def fit_points(points, dim, ref_rmax=None):
    """The Laplace fits of sampled drops: (fit of the mechanical dp, fit of
    the EOS field's dp, fit of the mechanical dp over R <= ref_rmax or
    None), JSON-ready."""
    R = np.array([p["R"] for p in points])
    fit = asf.laplace_fit(R, [p["dp"] for p in points], [p["dp_err"] for p in points], dim)
    fit_ref = None
    if ref_rmax is not None:
        ref = R <= ref_rmax
        if np.count_nonzero(ref) >= 3 and np.count_nonzero(ref) < R.size:
            fit_ref = _clean(asf.laplace_fit(R[ref], [p["dp"] for p, k in zip(points, ref) if k],
                                             [p["dp_err"] for p, k in zip(points, ref) if k], dim))
    eos_err = [p["dp_eos_err"] if math.isfinite(p["dp_eos_err"]) and p["dp_eos_err"] > 0
               else 1e-3 for p in points]
    fit_eos = asf.laplace_fit(R, [p["dp_eos"] for p in points], eos_err, dim)
    return _clean(fit), _clean(fit_eos), fit_ref


def measure(mode, dims=(2, 3), cache=None, log=None):
    """Form the static drops of ``mode`` (cached in ``cache``), sample and
    fit: {dim: dict(points, fit, fit_eos, seconds, times)} (JSON-ready)."""
    out = {}
    for dim in dims:
        t_form, t_avg, samples = T_FORM[mode][dim], T_AVERAGE[mode][dim], SAMPLES[mode][dim]
        t0 = time.perf_counter()
        points, failed = sample_drops(
            f"laplace{dim}d n =", BLOCKS[mode][dim],
            lambda n: formed_drop(CASES[dim], n, t_form, cache=cache)[0], t_avg, samples, log)
        fit, fit_eos, fit_ref = fit_points(points, dim, REF_RMAX if dim == 2 else None)
        out[dim] = {"points": points, "fit": fit, "fit_eos": fit_eos,
                    "fit_ref_range": fit_ref, "failed": failed,
                    "seconds": time.perf_counter() - t0,
                    "times": {"t_form": t_form, "t_average": t_avg, "samples": samples}}
    return out


def collision_drop(radius, t_form, cache=None):
    """A drop of the collision case (COLLISION_CASE) with lattice-disc radius
    ``radius``, made as the collision validation makes its drops
    (_collision_drops.relaxing_simulation) and relaxed to t_form (cached in
    ``cache``): the simulation (the caller closes it)."""
    spec = case_spec(COLLISION_CASE, **{"particles.radius": float(radius)})
    sim = relaxing_simulation(spec)
    return run_cached(sim, f"collision_r{radius:g}", t_form, cache)[0]


def collision_settings():
    """The physics of the drops at the collision settings: dict (the
    relaxation's thermostat included)."""
    spec = case_spec(COLLISION_CASE)
    return {**spec["physics"], "thermostat": "scaling", "thermostat_T": spec["temperature"],
            "thermostat_tau": RELAX_TAU, "dx": spec["dx"],
            "lattice": spec["lattice"], "temperature": spec["temperature"],
            "kernel": spec["kernel"], "case": COLLISION_CASE}


def measure_collision(mode, cache=None, log=None):
    """The 2D drops at the collision settings (COLLISION_RADII of the mode),
    sampled and fitted: dict(points, fit, fit_eos, failed, seconds, times,
    settings) (JSON-ready)."""
    t_form, t_avg = COLLISION_T_FORM[mode], COLLISION_T_AVERAGE[mode]
    samples = COLLISION_SAMPLES[mode]
    t0 = time.perf_counter()
    points, failed = sample_drops("laplace2d (collision settings) disc R =",
                                  COLLISION_RADII[mode],
                                  lambda r: collision_drop(r, t_form, cache), t_avg, samples, log)
    fit, fit_eos = fit_points(points, 2)[:2] if len(points) >= 3 else (None, None)
    return {"points": points, "fit": fit, "fit_eos": fit_eos, "failed": failed,
            "seconds": time.perf_counter() - t0, "settings": collision_settings(),
            "times": {"t_form": t_form, "t_average": t_avg, "samples": samples}}


def _clean(fit):
    return {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in fit.items()}


def sigma_for(dim, mode, out_dir=None, cache=None, log=None):
    """The Laplace fit (sigma, sigma_err, ...) and points for the
    oscillation validation: read from this validation's result file when
    the report has run it in the same mode (out_dir/../laplace/), else
    measured now.  Returns (fit, points, where it came from)."""
    if out_dir is not None:
        f = pathlib.Path(out_dir).parent / "laplace" / RESULT_FILE.format(mode=mode)
        if f.is_file():
            data = json.loads(f.read_text())
            if str(dim) in data:
                return (data[str(dim)]["fit"], data[str(dim)]["points"],
                        f"the Laplace validation ({mode})")
    res = measure(mode, dims=(dim,), cache=cache, log=log)
    return res[dim]["fit"], res[dim]["points"], f"the Laplace fit ({mode}, run here)"


def _figure(path, res, coll=None):
    fig = figure(5.0 * len(res), 4.2)
    axes = fig.subplots(1, len(res), squeeze=False)[0]
    for ax, (dim, r) in zip(axes, sorted(res.items())):
        pts, fit, fe = r["points"], r["fit"], r["fit_eos"]
        x = 1 / np.array([p["R"] for p in pts])
        k = dim - 1
        if dim == 2 and coll and coll["fit"]:
            cp, cf = coll["points"], coll["fit"]
            cx = 1 / np.array([p["R"] for p in cp])
            ax.errorbar(cx, [p["dp"] for p in cp], [p["dp_err"] for p in cp], fmt="D",
                        color="C2", ms=4, label="mechanical, collision settings "
                                                "(T = 0.3, long; relaxed lattice discs)")
            xc = np.linspace(0, max(x.max(), cx.max()) * 1.1, 50)
            ax.plot(xc, cf["p0"] + cf["sigma"] * xc, color="C2",
                    label=f"fit: σ = {pm(cf['sigma'], cf['sigma_err'])}")
            x = np.concatenate([x, cx])
        xd = 1 / np.array([p["R"] for p in pts])
        ax.errorbar(xd, [p["dp"] for p in pts], [p["dp_err"] for p in pts], fmt="o", color="C0",
                    label="mechanical (pair-force virial)" + (", T = 0.2" if dim == 2 else ""))
        xx = np.linspace(0, x.max() * 1.1, 50)
        ax.plot(xx, fit["p0"] + k * fit["sigma"] * xx, color="C0",
                label=f"fit: σ = {pm(fit['sigma'], fit['sigma_err'])}")
        ax.plot(xd, [p["dp_eos"] - fe["p0"] for p in pts], "s", mfc="none", color="C1",
                label=f"EOS pressure field − p0 ({g(fe['p0'], 3)}): σ = "
                      f"{pm(fe['sigma'], fe['sigma_err'])}")
        ax.plot(xx, k * fe["sigma"] * xx, "--", color="C1", lw=0.8)
        if dim == 2:
            ax.plot(xx, REF_SIGMA_2D[0] * xx, ":", color="k",
                    label=f"docs/cases.md σ = {REF_SIGMA_2D[0]} (p0 = 0)")
        ax.axvline(1 / (1.5 * 4.0), color="grey", lw=0.8, ls="--",
                   label="R = 1.5 x 2H (docs/cases.md: off 1/R beyond)")
        ax.set_xlabel("1 / R")
        ax.set_ylabel("pressure jump dp")
        ax.set_title(f"laplace{dim}d: dp = p0 + {'' if k == 1 else '2 '}σ / R")
        ax.set_xlim(0, None)
        ax.legend(fontsize=7, loc="upper left")
    fig.savefig(path)
    return str(path)


def rows_for(dim, r):
    fit, fe = r["fit"], r["fit_eos"]
    case = CASES[dim]
    law = "dp = p0 + σ/R" if dim == 2 else "dp = p0 + 2σ/R"
    R = [p["R"] for p in r["points"]]
    span = f"R = {min(R):.1f}-{max(R):.1f}, {len(R)} drops"
    linear = fit["chi2_red"] <= CHI2_MAX and fit["sigma"] > 0
    rows = [Row(case, f"surface tension σ (slope of the mechanical dp vs 1/R; {span})",
                f"{law}: σ measured (compared in the rows below)",
                pm(fit["sigma"], fit["sigma_err"]),
                f"relative uncertainty {fit['sigma_err'] / abs(fit['sigma']):.0%}"
                if fit["sigma"] else "nan", MEASURED)]
    if dim == 2:
        ref, ref_err, where = REF_SIGMA_2D
        dev = fit["sigma"] - ref
        comb = math.hypot(fit["sigma_err"], ref_err)
        rows.append(Row(case, "σ against docs/cases.md's reference",
                        f"σ = {ref} ± {ref_err} ({where}, independent implementation); "
                        "within 2 combined standard errors",
                        pm(fit["sigma"], fit["sigma_err"]),
                        f"{dev / ref:+.0%} ({dev / comb:+.1f} combined σ)",
                        judged(abs(dev) <= 2 * comb), CLAIM))
        fr = r.get("fit_ref_range")
        if fr:
            dev = fr["sigma"] - ref
            comb = math.hypot(fr["sigma_err"], ref_err)
            rows.append(Row(case, f"σ over docs/cases.md's radii only (R ≤ {REF_RMAX:g}, "
                            f"{fr['dof'] + 2} drops)",
                            f"σ = {ref} ± {ref_err} ({where}); within 2 combined "
                            "standard errors",
                            pm(fr["sigma"], fr["sigma_err"])
                            + f", p0 = {pm(fr['p0'], fr['p0_err'])}",
                            f"{dev / ref:+.0%} ({dev / comb:+.1f} combined σ)",
                            judged(abs(dev) <= 2 * comb), CLAIM))
    rows.append(Row(case, "linearity of dp in 1/R", f"{law}: a straight line within the "
                    f"errors, χ²/dof ≤ {CHI2_MAX:g} and σ > 0",
                    f"χ²/dof = {g(fit['chi2_red'], 3)}, R² = {g(fit['r2'], 4)}",
                    f"χ²/dof ≤ {CHI2_MAX:g}: {'yes' if linear else 'no'}", judged(linear), LAW))
    rows.append(Row(case, "intercept p0 (dp at 1/R = 0)", "0 (vacuum outside the drop); "
                    "within 3 standard errors",
                    pm(fit["p0"], fit["p0_err"]),
                    f"{fit['p0'] / fit['p0_err']:+.1f} σ from 0" if fit["p0_err"] > 0 else "nan",
                    judged(bool(abs(fit["p0"]) <= 3 * fit["p0_err"])), LAW))
    rows.append(Row(case, "σ from libsph's pressure field (bulk mean) instead",
                    f"{law} fitted to the EOS pressure field: a diagnostic, not the stress the "
                    "particles transmit (see text)",
                    pm(fe["sigma"], fe["sigma_err"]) + f", p0 = {g(fe['p0'], 3)}",
                    f"{(fe['sigma'] - fit['sigma']) / fit['sigma']:+.0%} against the "
                    "mechanical σ (see text)", MEASURED))
    return rows


def dimension_row(f2, f3):
    """The 3D sigma against the 2D one (fits of the mechanical dp): the same
    vdW fluid and interface, so sigma should hardly depend on dimension:
    judged within two combined standard errors."""
    dev = f3["sigma"] - f2["sigma"]
    comb = math.hypot(f3["sigma_err"], f2["sigma_err"])
    return Row(CASES[3], "σ (3D) against σ (2D, same physics and T)",
               f"about equal: σ_2D = {pm(f2['sigma'], f2['sigma_err'])}; within 2 combined "
               "standard errors",
               pm(f3["sigma"], f3["sigma_err"]),
               f"{dev / f2['sigma']:+.0%} ({dev / comb:+.1f} combined σ)" if comb > 0 else "nan",
               judged(bool(comb > 0 and abs(dev) <= 2 * comb)), CLAIM)


def collision_rows(c, ref=None):
    """The rows of the drops at the collision settings (measure_collision's
    dict); ref: the T = 0.2 2D fit, for comparison."""
    fit = c["fit"]
    R = [p["R"] for p in c["points"]]
    if fit is None:
        return [Row(COLLISION_LABEL, "surface tension σ (slope of the mechanical dp vs 1/R)",
                    "dp = p0 + σ/R: a fit needs at least 3 radii", f"{len(R)} drop(s) formed",
                    "fewer than 3 radii: no fit", FAIL, LAW)]
    span = f"R = {min(R):.1f}-{max(R):.1f}, {len(R)} drops"
    linear = fit["chi2_red"] <= CHI2_MAX and fit["sigma"] > 0
    err = (f"relative uncertainty {fit['sigma_err'] / abs(fit['sigma']):.0%}"
           if fit["sigma"] else "nan")
    if ref is not None and fit["sigma"] > 0:
        err += f"; {(fit['sigma'] - ref['sigma']) / ref['sigma']:+.0%} against T = 0.2, short"
    return [Row(COLLISION_LABEL, "surface tension σ for the collisions' We (slope of the "
                f"mechanical dp vs 1/R; relaxed lattice discs, {span})",
                "dp = p0 + σ/R: σ measured (the collisions' We use it)",
                pm(fit["sigma"], fit["sigma_err"]) + f", p0 = {pm(fit['p0'], fit['p0_err'])}",
                err, MEASURED),
            Row(COLLISION_LABEL, "linearity of dp in 1/R", "dp = p0 + σ/R: a straight line "
                f"within the errors, χ²/dof ≤ {CHI2_MAX:g} and σ > 0",
                f"χ²/dof = {g(fit['chi2_red'], 3)}, R² = {g(fit['r2'], 4)}",
                f"χ²/dof ≤ {CHI2_MAX:g}: {'yes' if linear else 'no'}", judged(linear), LAW)]


def _collision_text(mode, c):
    st = c["settings"]
    fit = c["fit"] or {"sigma": math.nan, "sigma_err": math.nan, "p0": math.nan,
                       "p0_err": math.nan, "chi2_red": math.nan}
    lines = [
        f"**At the collision settings** (the surface tension of the collision section's Weber "
        f"numbers; {mode}; {c['seconds']:.0f} s): drops made as the collision drops are "
        f"(`collision.relaxing_simulation`): lattice discs of case `{st['case']}` "
        f"({st['lattice']} lattice, dx = {st['dx']:g}) of the radii below, relaxed alone with "
        f"its physics ({st['kernel']} h = {st['h']:g}, H = {st['H']:g}, eta = {st['eta']:g}, "
        f"zeta = {st['zeta']:g}, kappa = {st['kappa']:g}, temperature_density = "
        f"{st['temperature_density']}, dt = {st['dt']:g}) and the scaling thermostat of the "
        f"collision's drop relaxation (T = {st['thermostat_T']:g}, tau = "
        f"{st['thermostat_tau']:g}) to t = {c['times']['t_form']:g} (the collision relaxes "
        f"for 30), then sampled over t = {c['times']['t_average']:g} "
        f"({c['times']['samples']} samples) and fitted as above: σ = "
        f"{pm(fit['sigma'], fit['sigma_err'])}, p0 = {pm(fit['p0'], fit['p0_err'])}, "
        f"χ²/dof = {g(fit['chi2_red'], 3)}.",
        "",
        "| disc radius | N | R (equimolar) | rho bulk | density field | T | dp mechanical "
        "| dp fit | dp EOS field |",
        "|---|---|---|---|---|---|---|---|---|"]
    for p in c["points"]:
        lines.append(f"| {p['block']:g} | {p['n_drop']} | {p['R']:.3f} | {p['rho']:.4f} "
                     f"| {p['rho_field']:.4f} | {p['T']:.4f} | {pm(p['dp'], p['dp_err'])} "
                     f"| {fit['p0'] + fit['sigma'] / p['R']:.4f} | {p['dp_eos']:.4f} |")
    for f in c.get("failed", []):
        lines.append(f"- disc radius {f['block']:g}: failed ({f['error']})")
    res = np.asarray(c["fit"]["residuals"]) if c["fit"] else np.zeros(0)
    if res.size and c["fit"]["chi2_red"] > CHI2_MAX:
        rel = res / np.array([p["dp"] for p in c["points"]])
        lines += ["", f"The points scatter about the line by {np.sqrt(np.mean(rel ** 2)):.1%} "
                  "of dp (rms; residual signs "
                  + " ".join("+" if r > 0 else "-" for r in res)
                  + "), more than their error bars: these drops are relaxed lattice discs, "
                  "crystals whose particles are alike, so the spread within a drop (its error "
                  "bar) is small, while (most likely) the surface a disc cut from the lattice "
                  "gets differs from radius to radius.  That scatter is no trend in 1/R; the "
                  "error of σ is scaled by sqrt(χ²/dof)."]
    lines.append("")
    return "\n".join(lines)


def _cusp_clause(res):
    """How far the density field starts above the bulk's long-range density,
    from the drops measured: '5.0-5.3% above the number density'."""
    q = [p["rho_field"] / p["rho"] - 1 for r in res.values() for p in r["points"]]
    if not q:
        return "above the number density"
    return f"{min(q):.1%}-{max(q):.1%} above the number density (the bulk rhoH)"


def _eos_example(res):
    """' (in the R = 8.4 drop it reads 1.15 where the forces transmit 0.27)'
    from the smallest 2D drop measured, or ''."""
    pts = res.get(2, {}).get("points") or []
    if not pts:
        return ""
    p = min(pts, key=lambda p: p["R"])
    return (f" (in the R = {p['R']:.1f} drop it reads {p['dp_eos']:.2f} where the forces "
            f"transmit {p['dp']:.2f})")


def _text(mode, res):
    lines = [
        "Static drops (cases `laplace2d`, `laplace3d`; one drop per case file, the block "
        "size overridden per drop): drop2d's square block at dx = 1 (rho = 1) contracted into "
        "a drop / drop3d_large's cube at dx = 0.825 (its summation density is the liquid's, "
        "1.883; at drop3d's 0.81 it is 1% below 1/b and cubes above 10^3 expand, cool through "
        "T = 0 and fail) rounded, thermostatted to T = 0.2 (scaling, "
        "tau = 5), then sampled over a window; drop2d's physics (hyperbolic h = 1, H = 2, "
        "eta = 1, zeta = 0.1, kappa = 5, dt = 0.01). Formed drops, not lattice discs cut at "
        "the liquid density: those stay crystalline and deform plastically (see the "
        "oscillation section).",
        "",
        "**The pressure jump.** dp is the mechanical pressure of the bulk (the particles "
        "within R/2 of the centre): the virial of libsph's pair forces (libsph's stress "
        "field, option stress: short-range repulsion, long-range cohesion and the viscous "
        "stress, with the kinetic part) per particle volume m/rhoH, i.e. the force per "
        "area the particles transmit, minus the pressure outside (vacuum: 0; the binodal "
        "vapour pressure at T = 0.2 is 1.6e-8). The bulk mean of libsph's `pressure` field, "
        "p(rho, T) - a rhoH^2, is not that stress: rho is continuity density started from "
        "the summation with the hyperbolic kernel's cusp, " + _cusp_clause(res) + ", so "
        "the field overstates the repulsion by about p_rep (1 - (rhoH/rho)^2) = 7.6 x 0.1 "
        "~ 0.75-0.9" + _eos_example(res) + ". It "
        "is fitted too (a p0 absorbs most of that offset) and shown in the figure.  R is the "
        "equimolar radius (N m = rho pi R^2 / 4/3 pi R^3 rho, rho the bulk rhoH).",
        "",
        "Uncertainties: each drop's dp carries the spread of its particles' pressures over "
        "sqrt(n) (the particles are frozen in place, so this quenched disorder does not "
        "average out in time), the spread of dp over bulk radii 0.35-0.65 R (where the bulk "
        "ends) and the standard error of the time series; the fit's parameter errors are "
        "scaled by the reduced chi^2 where that exceeds 1.",
        "",
    ]
    for dim, r in sorted(res.items()):
        fit = r["fit"]
        lines.append(f"**{CASES[dim]}** ({mode}; formed to t = {r['times']['t_form']:g}, "
                     f"average over t = {r['times']['t_average']:g}, "
                     f"{r['times']['samples']} samples; {r['seconds']:.0f} s):")
        lines.append("")
        lines.append("| block | N | R (equimolar) | rho bulk | density field | T | dp mechanical "
                     "| dp fit | dp EOS field |")
        lines.append("|---|---|---|---|---|---|---|---|---|")
        for p in r["points"]:
            lines.append(f"| {p['block']} | {p['n_drop']} | {p['R']:.3f} | {p['rho']:.4f} "
                         f"| {p['rho_field']:.4f} | {p['T']:.4f} | {pm(p['dp'], p['dp_err'])} "
                         f"| {fit['p0'] + (dim - 1) * fit['sigma'] / p['R']:.4f} "
                         f"| {p['dp_eos']:.4f} |")
        for f in r.get("failed", []):
            lines.append(f"- block {f['block']}: failed ({f['error']})")
        lines.append("")
    return "\n".join(lines)


def validate(mode, out_dir):
    t0 = time.perf_counter()
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    cache = out_dir.parent / "_surface_drops"
    res = measure(mode, cache=cache)
    coll = measure_collision(mode, cache=cache)
    data = {str(k): v for k, v in res.items()}
    data[COLLISION_KEY] = coll
    (out_dir / RESULT_FILE.format(mode=mode)).write_text(
        json.dumps(data, indent=1, default=float))
    rows = [row for dim in sorted(res) for row in rows_for(dim, res[dim])]
    if 2 in res and 3 in res:
        rows.append(dimension_row(res[2]["fit"], res[3]["fit"]))
    rows += collision_rows(coll, res[2]["fit"] if 2 in res else None)
    fig = _figure(out_dir / "laplace_dp_vs_inverse_radius.png", res, coll)
    return Result(rows=rows, figures=[fig], text=_text(mode, res) + "\n" + _collision_text(mode, coll),
                  seconds=time.perf_counter() - t0)
