"""Surface tension from a planar slab (issue 15; docs/method.md §10.1): the
Kirkwood-Buff integral sigma = 1/2 integral (p_N - p_T) dz over the two
interfaces of a liquid slab, periodic along them and free across, against
the Laplace law's sigma of the same physics; and the slab's coexisting
liquid (and vapour) density against the vdW binodal.

Cases slab2d / slab3d (the laplace2d / laplace3d physics and temperature,
a lattice whose summation density is the drops' density field: see the
case files), run to t_form and sampled over a window: at each sample the
Kirkwood-Buff sum over all particles of libsph's stress field
(analysis.slab.kb_sigma: no bins, no volumes), the middle half's density
(the density field, the long-range density and the number density) and its
p_N and p_T, and the particles separated from the slab (a vapour).

sigma is the interfaces' excess (analysis.slab.interface_sigma): the
Kirkwood-Buff sum less the bulk's p_N - p_T over the equimolar thickness.
The slabs are lattices whose period fixes their tangential spacing, so
their bulk is not isotropic (slab2d: p_N - p_T = -0.0078), and the plain
sum grows with the thickness by that: 2.024, 1.934, 1.846 at 30, 60, 90
rows, where the excess is 2.109, 2.110, 2.106.  A second slab of twice the
rows (THICK) checks that the excess does not depend on the thickness.

sigma(Laplace): the Laplace validation's fit of the same report
(out_dir/../laplace/laplace_<mode>.json, written when it ran before this
one, ORDER 40 < 41) or, without one, the full report's fit of the date in
SIGMA_LAPLACE_REPORT; this module never starts a Laplace measurement.
"""
import json
import math
import pathlib
import time

import numpy as np

from ..analysis import slab as aslab
from ..analysis import surface as asf
from ..core.tables import binodal
from ..run.load import load_case
from . import LAW, MEASURED, Result, Row, judged
from ._collision_drops import RESULT_FILE
from ._surface import figure, g, pm, run_cached, with_stress

TITLE = "Surface tension from a planar slab (Kirkwood-Buff) against the Laplace law"
ORDER = 41

CASES = {2: "slab2d", 3: "slab3d"}
#: rows across the slab per mode (the quick mode's thinner slabs only check
#: the machinery; the full mode's are the case files')
ROWS = {"quick": {2: 20, 3: 10}, "full": {2: 30, 3: 24}}
#: formation (the 2D slab's breathing across is +-0.25 in p_N at t < 30,
#: +-0.03 after) and the averaging window and samples
T_FORM = {"quick": {2: 20.0, 3: 4.0}, "full": {2: 60.0, 3: 20.0}}
T_AVERAGE = {"quick": {2: 10.0, 3: 2.0}, "full": {2: 40.0, 3: 10.0}}
SAMPLES = {"quick": {2: 6, 3: 3}, "full": {2: 21, 3: 6}}
#: sigma(slab) and sigma(Laplace) agree within this (issue 15's target)
AGREE = 0.05
#: the bulk's liquid density against the binodal: the drops' 1% (docs/cases.md §3.1)
RHO_TOL = 0.01
#: the thicker slab (rows) whose interface sigma must agree with the
#: standard one within THICK_TOL (the bulk's share removed); None: not run
THICK = {"quick": {2: 40, 3: None}, "full": {2: 60, 3: 48}}
THICK_TOL = 0.01
#: the full report's Laplace fits (report/README.md, 2026-12-25), used when
#: this report has none: (sigma, error), with a free intercept p0
SIGMA_LAPLACE_REPORT = {2: (2.28, 0.13), 3: (2.46, 0.16)}
#: the same report's drops (its laplace tables: R, dp, dp error) fitted with
#: the planar limit held, dp = (d - 1) sigma / R (analysis.surface.
#: laplace_fit_planar; tests/python/test_validation_slab.py refits them)
SIGMA_LAPLACE_PLANAR_REPORT = {2: (2.105, 0.048), 3: (2.209, 0.023)}


def laplace_sigma(dim, mode=None, out_dir=None, planar=True):
    """(sigma, error, source) of the Laplace law for ``dim``: with
    ``planar`` its planar limit held (dp = (d - 1) sigma / R through the
    drops of the Laplace validation: a flat interface has no pressure jump,
    which is what the slab measures), else the validation's fit with a free
    intercept p0."""
    what = "planar-limit fit (p0 = 0)" if planar else "fit (free p0)"
    if out_dir is not None and mode is not None:
        f = pathlib.Path(out_dir).parent / "laplace" / RESULT_FILE.format(mode=mode)
        try:
            res = json.loads(f.read_text())[str(dim)]
            if planar:
                pts = res["points"]
                fit = asf.laplace_fit_planar([p["R"] for p in pts], [p["dp"] for p in pts],
                                             [p["dp_err"] for p in pts], dim)
            else:
                fit = res["fit"]
            sig, err = float(fit["sigma"]), float(fit["sigma_err"])
            if math.isfinite(sig) and sig > 0:
                return sig, err, f"the Laplace {what} of this report ({f.name})"
        except (OSError, KeyError, TypeError, ValueError):
            pass
    sig, err = (SIGMA_LAPLACE_PLANAR_REPORT if planar else SIGMA_LAPLACE_REPORT)[dim]
    return sig, err, f"the full report's Laplace {what} (2026-12-25)"


def slab_sample(sim, dim):
    """One sample of a slab at rest: kb sigma, the bulk, the escaped count."""
    pos, m, rho = sim.field("position"), sim.field("mass"), sim.field("density")
    rhoH, st = sim.field("density_long"), sim.field("stress")
    area = _area(sim, dim)
    b = aslab.bulk(pos, st, m, rho, rhoH, area, dim)
    kb = aslab.kb_sigma(st, m, rho, area, dim)
    sigma = aslab.interface_sigma(kb, b["p_N"], b["p_T"], float(np.sum(m)),
                                  b["mass_density"], area)
    return {"time": sim.time, "sigma": sigma, "sigma_kb": kb,
            "T": float(sim.field("temperature").mean()), "escaped": aslab.escaped(pos),
            **{f"bulk_{k}": v for k, v in b.items()}}


def _area(sim, dim):
    L = [sim.get(f"box_max_{a}") - sim.get(f"box_min_{a}") for a in ("x", "z")[: dim - 1]]
    return float(np.prod(L))


def measure(dim, mode, cache=None, rows=None):
    """Form the slab (ROWS of the mode, or ``rows`` rows across; or read it
    from ``cache``), sample it; dict of the samples' means and errors, the
    last sample's profiles and timings."""
    t0 = time.perf_counter()
    rows = ROWS[mode][dim] if rows is None else int(rows)
    n = [12 if dim == 3 else 24, rows] + ([12] if dim == 3 else [])
    sim = load_case(CASES[dim], **{"particles.n": n})
    try:
        sim, _ = run_cached(sim, f"slab_{rows}", T_FORM[mode][dim], cache)
        with_stress(sim)
        samples = []
        ts = np.linspace(sim.time, sim.time + T_AVERAGE[mode][dim], SAMPLES[mode][dim])
        for t in ts:
            if t > sim.time:
                sim.run_until(t - 1e-9)
            samples.append(slab_sample(sim, dim))
        prof = aslab.profiles(sim.field("position"), sim.field("stress"), sim.field("mass"),
                              sim.field("density"), sim.field("density_long"),
                              _area(sim, dim), dim, width=0.5)
        eos = {k: sim.get(k) for k in ("a", "b", "k")}
        N = sim.n
    finally:
        sim.close()
    out = {"n": N, "rows": rows, "samples": samples, "eos": eos,
           "times": {"t_form": T_FORM[mode][dim], "t_average": T_AVERAGE[mode][dim],
                     "samples": SAMPLES[mode][dim]},
           "profile": {k: (v.tolist() if isinstance(v, np.ndarray) else v)
                       for k, v in prof.items()}}
    for key in ("sigma", "sigma_kb", "T", "bulk_density", "bulk_density_long", "bulk_number",
                "bulk_p_N", "bulk_p_T", "bulk_thickness"):
        x = np.array([s[key] for s in samples])
        mean, err = asf.mean_with_error(x) if x.size > 1 else (float(x[0]), float("nan"))
        out[key] = float(mean)
        out[key + "_err"] = float(err)
    out["anisotropy"] = float(np.mean([s["bulk_p_N"] - s["bulk_p_T"] for s in samples]))
    out["bulk_share"] = out["sigma_kb"] - out["sigma"]
    out["escaped"] = int(max(s["escaped"] for s in samples))
    out["rho_l"], out["rho_v"] = binodal(out["T"], eos["a"], eos["b"], eos["k"])
    out["seconds"] = time.perf_counter() - t0
    return out


def rows_for(dim, r, lap, thick=None, lap_free=None):
    """The rows of one slab ``r`` (measure's dict) against the Laplace law's
    planar limit ``lap`` (sigma, error, source) and, for information, its
    fit with a free intercept ``lap_free``; ``thick``: the thicker slab's
    dict."""
    case = CASES[dim]
    sig, err = r["sigma"], r["sigma_err"]
    ls, le, src = lap
    rel = (sig - ls) / ls
    comb = math.hypot(err if math.isfinite(err) else 0.0, le)
    rows = [Row(case, f"surface tension σ (Kirkwood-Buff, {r['n']} particles, "
                f"{r['times']['samples']} samples over t = {r['times']['t_average']:g})",
                "σ = 1/2 ∫ (p_N - p_T) dz over the two interfaces, less the bulk's "
                "(p_N - p_T) x the equimolar thickness / 2: measured",
                pm(sig, err), f"T = {r['T']:.4f}; the plain integral {pm(r['sigma_kb'], r['sigma_kb_err'])}",
                MEASURED),
            Row(case, "σ (slab) against σ (Laplace, same physics and T, planar limit)",
                f"{src}: {pm(ls, le)}; within {AGREE:.0%}", pm(sig, err),
                f"{rel:+.1%} ({(sig - ls) / comb:+.1f} combined σ)"
                + ("" if abs(rel) <= AGREE else "; see text"),
                judged(abs(rel) <= AGREE), LAW)]
    if lap_free is not None:
        fs, fe, fsrc = lap_free
        rows.append(Row(case, "σ (slab) against the Laplace fit with a free intercept p0",
                        f"{fsrc}: {pm(fs, fe)} (its p0 ≠ 0 takes the small drops' larger "
                        "dp R: see text)", pm(sig, err), f"{(sig - fs) / fs:+.1%}", MEASURED))
    rows.append(Row(case, "the bulk's anisotropy p_N - p_T in the middle half (a lattice "
                    "strained along the period) and its share of the plain integral",
                    "measured; removed from σ",
                    f"{r['anisotropy']:+.4f} (p_N = {r['bulk_p_N']:+.4f}, p_T = "
                    f"{r['bulk_p_T']:+.4f})", f"share {r['bulk_share']:+.4f} "
                    f"({r['bulk_share'] / sig:+.1%} of σ)", MEASURED))
    if thick is not None:
        d = (thick["sigma"] - sig) / sig
        rows.append(Row(case, f"σ of a slab of {thick['rows']} rows against {r['rows']} rows "
                        "(the bulk's share removed)",
                        f"the same within {THICK_TOL:.0%} (the interfaces' tension does not "
                        "depend on the thickness)",
                        f"{pm(thick['sigma'], thick['sigma_err'])}; plain integral "
                        f"{pm(thick['sigma_kb'], thick['sigma_kb_err'])}",
                        f"{d:+.2%} (plain integral "
                        f"{(thick['sigma_kb'] - r['sigma_kb']) / r['sigma_kb']:+.1%})",
                        judged(abs(d) <= THICK_TOL), LAW))
    rl = r["rho_l"]
    d = (r["bulk_density"] - rl) / rl
    rows.append(Row(case, "liquid density (density field, middle half) against the binodal",
                    f"binodal ρ_l(T = {r['T']:.4f}) = {rl:.4f}; within {RHO_TOL:.0%}",
                    f"{r['bulk_density']:.4f}", f"{d:+.2%}", judged(abs(d) <= RHO_TOL), LAW))
    rows.append(Row(case, "number and long-range density of the middle half",
                    "measured (the density field carries the summation start's kernel bias)",
                    f"number {r['bulk_number']:.4f}, ρH {r['bulk_density_long']:.4f}",
                    f"{(r['bulk_number'] - rl) / rl:+.1%} / {(r['bulk_density_long'] - rl) / rl:+.1%}"
                    " against ρ_l", MEASURED))
    rv = r["rho_v"]
    rows.append(Row(case, "vapour: particles away from the slab (more than 3 apart)",
                    f"binodal ρ_v = {rv:.2g}: {rv * 2 * r['bulk_thickness']:.1g} expected per unit "
                    "area in a vapour twice the slab's thickness; 0 particles",
                    str(r["escaped"]), "-", judged(r["escaped"] == 0), LAW))
    return rows


def _figure(path, res):
    fig = figure(5.5 * len(res), 6.5)
    axes = fig.subplots(2, len(res), squeeze=False, sharex="col")
    for col, (dim, r) in enumerate(sorted(res.items())):
        p = r["profile"]
        z = np.array(p["z"])
        ax = axes[0][col]
        ax.plot(z, p["number"], label="number density")
        ax.plot(z, p["density"], label="density field")
        ax.plot(z, p["density_long"], label="ρH")
        ax.axhline(r["rho_l"], color="k", lw=0.8, ls="--", label="binodal ρ_l")
        ax.set_ylabel("density")
        ax.set_title(f"{CASES[dim]} (t = {r['samples'][-1]['time']:g})")
        ax.legend(fontsize=7)
        ax = axes[1][col]
        ax.plot(z, p["p_N"], label="p_N")
        ax.plot(z, p["p_T"], label="p_T")
        ax.plot(z, np.array(p["p_N"]) - np.array(p["p_T"]), label="p_N - p_T")
        ax.set_xlabel("distance from the slab's centre")
        ax.set_ylabel("pressure")
        ax.legend(fontsize=7)
    fig.savefig(path)
    return path


def _text(mode, res, laps, thick=None, frees=None):
    thick, frees = thick or {}, frees or {}
    lines = [
        "Planar slabs (cases `slab2d`, `slab3d`): the Laplace drops' physics and temperature "
        "(hyperbolic h = 1, H = 2, eta = 1, zeta = 0.1, kappa = 5, scaling thermostat to "
        "T = 0.2, tau = 5, dt = 0.01), periodic along the interfaces and free across (vacuum), "
        "started on a lattice whose summation density is the drops' density field (2D: "
        "square, dx = 0.745; 3D: cubic, dx = 0.825), so the continuity density carries the "
        "same kernel bias as the drops'. The Kirkwood-Buff integral of libsph's stress "
        "field (option stress, docs/method.md §10.1) over the whole slab is "
        "(1/2A) Σ_a [(m u_N² + W_NN) - (m u_T² + W_TT)]_a, no bins and no volumes; σ is "
        "the interfaces' excess, that integral less the bulk's share 1/2 (p_N - p_T)_bulk L "
        "(L the equimolar thickness): the slabs are lattices (SPH particles carry no thermal "
        "motion) whose period fixes the tangential spacing, so their bulk keeps a tangential "
        "stress and the plain integral grows with the thickness by it (slab2d at 30, 60, 90 "
        "rows: 2.024, 1.934, 1.846; the excess 2.109, 2.110, 2.106). Errors: the standard "
        "error of the time series (autocorrelation included).", ""]
    for dim, r in sorted(res.items()):
        ls, le, src = laps[dim]
        t = thick.get(dim)
        lines.append(f"**{CASES[dim]}** ({mode}; {r['n']} particles, formed to t = "
                     f"{r['times']['t_form']:g}, averaged over t = {r['times']['t_average']:g}, "
                     f"{r['times']['samples']} samples; {r['seconds']:.0f} s): σ = "
                     f"{pm(r['sigma'], r['sigma_err'])} (plain integral "
                     f"{pm(r['sigma_kb'], r['sigma_kb_err'])}, the bulk's share "
                     f"{r['bulk_share']:+.4f}) against σ(Laplace) = {pm(ls, le)} "
                     f"({src}): {(r['sigma'] - ls) / ls:+.1%}. Bulk (middle half): p_N = "
                     f"{r['bulk_p_N']:+.4f}, p_T = {r['bulk_p_T']:+.4f}, density field "
                     f"{r['bulk_density']:.4f}, ρH {r['bulk_density_long']:.4f}, number "
                     f"density {r['bulk_number']:.4f} (binodal {r['rho_l']:.4f} at T = "
                     f"{r['T']:.4f}); particles off the slab: {r['escaped']}."
                     + (f" The slab of {t['rows']} rows ({t['n']} particles, {t['seconds']:.0f} s): "
                        f"σ = {pm(t['sigma'], t['sigma_err'])}, plain integral "
                        f"{pm(t['sigma_kb'], t['sigma_kb_err'])}." if t else ""))
        lines.append("")
    lines.append(
        "**Which Laplace σ.** The slab measures a flat interface, the Laplace law's 1/R → 0 "
        "limit, where the pressure jump is 0 (the liquid at coexistence has the vapour's "
        "pressure, 1.6e-8). A free intercept p0 is not that limit: the drops' σ(R) = dp R / "
        "(d - 1) is larger at the smallest radii (full report of 2026-12-16, 2D: 2.30 at "
        "R = 8.4, 2.14 at 10.5, then 1.99, 2.06, 2.04 at R = 12.6-21; 3D: 2.44 at R = 5.1, "
        "then 2.15-2.24 at R = 6.1-10.2: the smallest drops, R about 2 x the cohesive "
        "support 2H = 4 in 2D, 1.3 x in 3D), and a line through them takes that excess as a slope and a "
        "negative p0 (2D -0.015 +- 0.008, 3D -0.071 +- 0.029), raising σ by 10% (2D) and 14% "
        "(3D). Without the two smallest 2D drops (R ≥ 12.6, three drops) the free intercept is 0 "
        "(+0.0035 +- 0.013) and the forms agree: σ = 1.98 +- 0.23 (free p0), 2.04 +- 0.03 "
        "(p0 = 0), 2.12 +- 0.21 (σ(R) = σ_inf + c/R, a Tolman-like curvature term); over all "
        "five drops that last form gives 1.86 +- 0.09, taking the small drops' excess as a "
        "slope the other way: the drops alone fix the 1/R → 0 value only within the spread of "
        "these forms, and holding the planar limit (p0 = 0, what the slab is) is the "
        "best-determined of them. The drops' own measure of pressure, (p_N + p_T)/2 of the per-particle stress, "
        "reads +0.003 in the bulk of slab2d (60 rows), a planar liquid: 0 within its "
        "strain, not -0.015. The comparison is therefore against the planar-limit fit dp = (d - 1) σ / R "
        "(analysis.surface.laplace_fit_planar), and the free fit is shown beside it."
        + "".join(f" {CASES[d]}: {(res[d]['sigma'] - frees[d][0]) / frees[d][0]:+.1%} from the "
                  f"free fit {pm(frees[d][0], frees[d][1])}." for d in sorted(res) if d in frees))
    lines.append("")
    return "\n".join(lines)


def validate(mode, out_dir):
    t0 = time.perf_counter()
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    cache = out_dir.parent / "_surface_drops"
    res = {dim: measure(dim, mode, cache) for dim in (2, 3)}
    thick = {dim: measure(dim, mode, cache, rows=THICK[mode][dim]) for dim in res
             if THICK[mode][dim]}
    laps = {dim: laplace_sigma(dim, mode, out_dir) for dim in res}
    frees = {dim: laplace_sigma(dim, mode, out_dir, planar=False) for dim in res}
    (out_dir / f"slab_{mode}.json").write_text(json.dumps(
        {str(k): {**v, "thick": thick.get(k)} for k, v in res.items()}, indent=1, default=float))
    rows = [row for dim in sorted(res)
            for row in rows_for(dim, res[dim], laps[dim], thick.get(dim), frees[dim])]
    fig = _figure(out_dir / "slab_profiles.png", res)
    return Result(rows=rows, figures=[fig], text=_text(mode, res, laps, thick, frees),
                  seconds=time.perf_counter() - t0)
