"""Binary drop collisions (collision_headon, collision_offcenter): two equal
2D drops approach at relative speed U with impact parameter B = b/D;
coalescence at low Weber number, separation at high (seed paper;
docs/method.md §8.4; docs/cases.md).

Protocol.  One drop of the case's radius is cut from the case's lattice
and relaxed on its own (scaling thermostat to the case temperature,
tau = RELAX_TAU, for RELAX_T); two copies of it (the second turned by ANGLE
so no two lattice rows meet nose to nose) are placed ``gap`` apart along x
with their centres offset by b along y and given +-U/2
(analysis.collision.collision_pair), then run with the case's physics and
no thermostat, so energy is conserved and the conservation rows are
measured on the collision itself.  Every SAMPLE_DT the drops are counted
(docs/cases.md: connected components, link 1.5 x the median nearest-neighbour
distance, pysph_front.analysis; a drop has at least MIN_DROP particles,
smaller pieces are fragments: evaporated particles).  The outcome
(analysis.collision.classify) is coalescence when the merged drop stays
one, separation when two or more drops leave it.  A separated run stops
early once its drops have been farther apart than the cohesive support
(kappa_s H) for HOLD time units: they no longer attract each other, so the
count cannot change any more.

We = rho D U^2 / sigma, Re = rho D U / eta with rho the relaxed drop's bulk
density, D twice its radius from area; sigma the Laplace validation's
measurement at the collision settings (static drops made as these are:
T = 0.3, temperature_density = long; ``laplace.measure_collision``), from
its result file when the report ran it before this one, else its full
report's value ``laplace.SIGMA_2D_COLLISION``; docs/cases.md's 1.96 +- 0.21
(T = 0.2, short) only when neither is at hand.

quick: the two cases as their files say, plus the off-centre geometry at
the head-on speed (same B, low We: coalescence).  full: also the head-on
geometry at the high speed, the neighbouring speeds of both outcomes (is
the outcome at a threshold?), both cases from the unrelaxed lattice discs
(`sph run` as the files say) and at R = 8.
"""
import json
import math
import pathlib
import time

import numpy as np

from .. import analysis
from ..analysis import collision as ac
from ..core.errors import SphError
from ..core.tables import kernel_info
from ..run.load import load_case
from ..run.simulation import Simulation
from . import CLAIM, LAW, MEASURED, Result, Row, judged
# shared with the other of collision / laplace, and read as this module's names
from ._collision_drops import (COLLISION_KEY, RELAX_TAU, RESULT_FILE, SIGMA_2D_COLLISION,  # noqa: F401
                               case_spec, relaxing_simulation)

TITLE = "Binary drop collisions: coalescence at low We, separation at high We"
ORDER = 60

HEADON, OFFCENTER = "collision_headon", "collision_offcenter"
#: docs/cases.md's 2D surface tension (Laplace fit over R = 8-16, default
#: temperature_density, T = 0.2), used until the Laplace validation offers one
SIGMA_CASES = (1.96, 0.21)
#: how surface_tension names a sigma measured at the collision settings
SIGMA_MEASURED = ("the Laplace validation at the collision settings (T = 0.3, "
                  "temperature_density = long)")
#: relaxation of the single drop: scaling thermostat to the case T
RELAX_T = 30.0      # (tau: _collision_drops.RELAX_TAU)
#: the second drop is turned by this angle (radians)
ANGLE = 0.3
#: drop count every SAMPLE_DT; a drop has at least MIN_DROP particles
SAMPLE_DT = 1.0
MIN_DROP = 5
#: a separated run stops after its drops stayed beyond the cohesive range this long
HOLD = 10.0
#: conservation: momentum to round-off, energy to the integration error
TOL_P = 1e-10
TOL_E = 1e-3


# ---- sigma --------------------------------------------------------------------

def surface_tension(mode=None, out_dir=None):
    """(sigma, error, source) for the 2D drops at the collision settings.
    The Laplace validation's measurement at those settings: its result file
    of the same report (out_dir/../laplace/, entry laplace.COLLISION_KEY,
    written when the report ran it before this one) or, without one, the
    full report's value laplace.SIGMA_2D_COLLISION; else docs/cases.md's (other
    settings: see measured_at_settings).  Never starts a Laplace measurement
    itself."""
    if out_dir is not None and mode is not None:
        name = RESULT_FILE.format(mode=mode)
        f = pathlib.Path(out_dir).parent / "laplace" / name
        try:
            entry = json.loads(f.read_text())[COLLISION_KEY]
            fit = entry["fit"]
            sig, err = float(fit["sigma"]), float(fit["sigma_err"])
            R = [p["R"] for p in entry.get("points", [])]
            span = f", R = {min(R):.1f}-{max(R):.1f}" if R else ""
            chi2 = f", χ²/dof = {float(fit['chi2_red']):.2g}" if "chi2_red" in fit else ""
            if math.isfinite(sig) and sig > 0:
                return sig, err, f"{SIGMA_MEASURED} ({f.name}{span}{chi2})"
        except (OSError, KeyError, TypeError, ValueError):
            pass
    if SIGMA_2D_COLLISION is not None:   # None until a full report measured it
        sig, err = (float(x) for x in SIGMA_2D_COLLISION[:2])
        if math.isfinite(sig) and sig > 0:
            return sig, err, (f"{SIGMA_MEASURED} (the full report's value, "
                              "laplace.SIGMA_2D_COLLISION)")
    return SIGMA_CASES[0], SIGMA_CASES[1], ("docs/cases.md (Laplace fit over R = 8-16, default "
                                            "temperature_density, T = 0.2)")


def measured_at_settings(source):
    """Whether surface_tension's sigma was measured at the collision settings."""
    return str(source).startswith(SIGMA_MEASURED)


# ---- set-up -------------------------------------------------------------------


def relax_drop(spec):
    """One drop of the case relaxed with a scaling thermostat: dict with
    pos, vel, T (per particle), radius (from area), rho (bulk density),
    n, T_mean, seconds."""
    t0 = time.perf_counter()
    with relaxing_simulation(spec) as sim:
        sim.run_until(RELAX_T)
        x, v, T = sim.field("position"), sim.field("velocity"), sim.field("temperature")
        m = analysis.drop_metrics(x, sim.field("mass"), sim.field("density"))
    return {"pos": x, "vel": v, "T": T, "radius": m["radius_area"], "rho": m["bulk_density"],
            "n": len(x), "n_drops": m["drop_count"], "T_mean": float(T.mean()),
            "seconds": time.perf_counter() - t0}


# ---- one collision ------------------------------------------------------------

def collide(spec, drop, speed=None, start="relaxed", t_end=None, label=None, sigma=None):
    """Run one collision; returns a dict with the set-up (U, B, We, Re, D,
    rho), the samples (t, drops, fragments, sizes, extents, energy,
    momentum, T), the outcome (analysis.collision.classify), conservation
    numbers, the positions at every sample (for figures) and the labels.
    start: "relaxed" (two copies of ``drop``) or "lattice" (the case's own
    lattice discs)."""
    speed = spec["speed"] if speed is None else speed
    t_end = spec["t_end"] if t_end is None else t_end
    sigma = surface_tension()[0] if sigma is None else sigma
    D = 2.0 * drop["radius"]
    dim = spec["dim"]
    if start == "relaxed":
        pos, vel, T, labels = ac.collision_pair(drop["pos"], drop["vel"], drop["T"], speed,
                                                spec["offset"] / D, D, spec["gap"], ANGLE)
    elif start == "lattice":
        pos, labels = spec["lattice_pos"], spec["lattice_labels"]
        vel = np.zeros_like(pos)
        vel[labels == 0, 0], vel[labels == 1, 0] = speed / 2, -speed / 2
        T = spec["temperature"]
    else:
        raise ValueError(f"start must be 'relaxed' or 'lattice', got {start!r}")
    B = ac.impact_parameter(pos, vel, labels, D, spec["mass"])
    phys = spec["physics"]
    eta = phys.get("eta", 0.0)
    H = phys.get("H", 2.0 * phys["h"])
    cut = kernel_info(spec["kernel"])["support"] * H      # the cohesive range
    run = {"case": spec["name"], "label": label or spec["name"], "start": start, "U": speed,
           "B": B, "D": D, "rho": drop["rho"], "sigma": sigma, "eta": eta,
           "We": ac.weber(drop["rho"], D, speed, sigma), "Re": ac.reynolds(drop["rho"], D, speed, eta),
           "n": len(pos), "labels": labels, "status": "finished", "t_end": t_end,
           "samples": [], "frames": [], "cut": cut}
    t0 = time.perf_counter()
    with Simulation(dim, kernel=spec["kernel"], eos=spec["eos"], **phys) as sim:
        sim.add_particles(pos, vel, mass=spec["mass"], temperature=T)
        sim.init()
        u0 = sim.field("velocity")
        m0 = sim.field("mass")
        run["p_scale"] = float((m0 * np.linalg.norm(u0, axis=1)).sum())
        apart_since = None
        k = 0
        while True:
            x = sim.field("position")
            d = sim.diagnostics()
            c = ac.count_drops(x, MIN_DROP)
            lab = analysis.components(x, analysis.LINK_FACTOR * analysis.clustering(x)["median_nn"])
            ext = ac.principal_extents(x[lab == 0])
            run["samples"].append({"t": sim.time, "drops": c["drops"], "fragments": c["fragments"],
                                   "n_in_fragments": c["n_in_fragments"], "sizes": c["sizes"],
                                   "extent": float(ext[0]), "extent_minor": float(ext[-1]),
                                   "E": d["total"], "K": d["kinetic"], "P": np.array(d["momentum"]),
                                   "T": d["mean_temperature"]})
            run["frames"].append((sim.time, x))
            if c["drops"] >= 2 and any(s["drops"] == 1 for s in run["samples"]):
                if ac.min_gap(x, MIN_DROP, cut) == math.inf:
                    apart_since = sim.time if apart_since is None else apart_since
                    if sim.time - apart_since >= HOLD - 1e-9:
                        run["status"] = f"stopped at t = {sim.time:.4g}: drops apart for {HOLD:g}"
                        break
                else:
                    apart_since = None
            else:
                apart_since = None
            if sim.time >= t_end - 1e-9:
                break
            k += 1
            try:
                sim.run_until(min(k * SAMPLE_DT, t_end) - 1e-9)
            except SphError as exc:        # UNSTABLE: recorded, not raised
                run["status"] = f"unstable at t = {sim.time:.4g}: {exc}"
                break
        run["steps"] = sim.step_count
    run["seconds"] = time.perf_counter() - t0
    s = run["samples"]
    times = np.array([q["t"] for q in s])
    counts = np.array([q["drops"] for q in s])
    run["outcome"] = ac.classify(times, counts)
    run["history"] = ac.count_history(times, counts)
    E = np.array([q["E"] for q in s])
    run["dE"] = ac.drift(E, abs(E[0]))
    run["dE_K"] = ac.drift(E, s[0]["K"])
    run["dP"] = ac.drift(np.array([q["P"] for q in s]), run["p_scale"])
    run["T0"], run["T1"] = s[0]["T"], s[-1]["T"]
    run["K_lost"] = 1.0 - s[-1]["K"] / s[0]["K"]
    return run


# ---- the runs of a mode -------------------------------------------------------

def plan(mode):
    """[(label, case, overrides, speed or None (the case's), start, t_end
    or None (the case's), expected outcome or None)] of a mode.  The
    expected outcome is the paper's claim the run tests."""
    lo, t_lo = case_value(HEADON, "particles", "speed"), case_value(HEADON, "run", "t_end")
    hi, t_hi = case_value(OFFCENTER, "particles", "speed"), case_value(OFFCENTER, "run", "t_end")
    runs = [("head-on, low We", HEADON, {}, None, "relaxed", None, ac.COALESCENCE),
            ("off-centre, high We", OFFCENTER, {}, None, "relaxed", None, ac.SEPARATION),
            ("off-centre, low We", OFFCENTER, {}, lo, "relaxed", t_lo, ac.COALESCENCE)]
    if mode == "full":
        r6 = {"particles.radius": 6.0, "particles.offset": 5.8}
        runs += [("head-on, high We", HEADON, {}, hi, "relaxed", 1.25 * t_hi, ac.SEPARATION),
                 ("head-on, 1.25 x high U, av_alpha = 0.2", HEADON, {"physics.av_alpha": 0.2},
                  1.25 * hi, "relaxed", 1.25 * t_hi, ac.SEPARATION),
                 ("head-on, 2 x low U", HEADON, {}, 2 * lo, "relaxed", t_lo, ac.COALESCENCE),
                 ("off-centre, 0.5 x high U", OFFCENTER, {}, 0.5 * hi, "relaxed", t_hi,
                  ac.COALESCENCE),
                 ("off-centre, 0.625 x high U", OFFCENTER, {}, 0.625 * hi, "relaxed", t_hi,
                  ac.COALESCENCE),
                 ("off-centre, 0.75 x high U", OFFCENTER, {}, 0.75 * hi, "relaxed", 1.25 * t_hi,
                  ac.SEPARATION),
                 ("head-on, lattice start", HEADON, {}, None, "lattice", None, ac.COALESCENCE),
                 ("off-centre, lattice start", OFFCENTER, {}, None, "lattice", None,
                  ac.SEPARATION),
                 ("head-on, R = 6", HEADON, {"particles.radius": 6.0}, None, "relaxed", None,
                  ac.COALESCENCE),
                 ("off-centre, R = 6", OFFCENTER, r6, None, "relaxed", None, ac.SEPARATION)]
    return runs


def case_value(name, table, key):
    """One value of a case file (validated)."""
    with load_case(name) as sim:
        return sim.case.get(table, key)


def simulate(mode, out_dir=None):
    """Run the collisions of a mode: dict with runs (list of collide()
    dicts, each with 'expect'), drops (the relaxed drops by case set-up),
    sigma (value, error, source), spec (the head-on case), seconds."""
    t0 = time.perf_counter()
    sigma = surface_tension(mode, out_dir)
    specs, drops, runs = {}, {}, []
    for label, case, over, speed, start, t_end, expect in plan(mode):
        key = (case, tuple(sorted(over.items())))
        if key not in specs:
            specs[key] = case_spec(case, **over)
        spec = specs[key]
        dkey = (spec["radius"], spec["dx"], spec["lattice"], spec["temperature"],
                tuple(sorted(spec["physics"].items())))
        if dkey not in drops:
            drops[dkey] = relax_drop(spec)
        run = collide(spec, drops[dkey], speed, start, t_end, label, sigma[0])
        run["expect"] = expect
        run["R"] = drops[dkey]["radius"]
        runs.append(run)
    return {"runs": runs, "drops": list(drops.values()), "sigma": sigma,
            "spec": case_spec(HEADON), "seconds": time.perf_counter() - t0}


# ---- the report ---------------------------------------------------------------

def describe_outcome(run):
    o = run["outcome"]
    last = run["samples"][-1]
    sizes = ", ".join(str(v) for v in last["sizes"])
    frag = f"; {last['n_in_fragments']} particle(s) in {last['fragments']} fragment(s)" \
        if last["fragments"] else ""
    if o["outcome"] == ac.SEPARATION:
        text = f"separation: {o['n_final']} drops ({sizes}) from t = {o['t_separation']:.0f}"
    elif o["outcome"] == ac.COALESCENCE:
        text = f"coalescence: 1 drop ({sizes}) from t = {o['t_contact']:.0f}"
        if o["n_changes"]:
            text += f", broke up and merged again ({o['n_changes']} count changes)"
    else:
        text = f"no coalescence: {o['n_final']} drops ({sizes})"
    if not o["settled"]:
        text += " (count not settled at the end)"
    if not run["status"].startswith(("finished", "stopped")):
        text += f" [{run['status']}]"
    return text + frag


def history_text(run):
    """'2 (t 0-7), 1 (t 8-44), 3 (t 45-60)'."""
    return ", ".join(f"{c} (t {a:.0f}-{b:.0f})" for c, a, b in run["history"])


def _fmt(x, d=3):
    return "nan" if x is None or not math.isfinite(x) else f"{x:.{d}g}"


def rows_of(result):
    sig, sig_err, source = result["sigma"]
    at = measured_at_settings(source)
    rows = [Row("collision", "surface tension used for We",
                "measured (Laplace law" + (" at the collision settings)" if at else ")"),
                f"{sig:.3g} +- {sig_err:.2g}", f"from {source}; We uncertain by "
                f"{100 * sig_err / sig:.0f}%", MEASURED)]
    for run in result["runs"]:
        case = f"{run['case']} ({run['label']})"
        q = (f"outcome (drops after the collision) at We = {_fmt(run['We'])}, "
             f"Re = {_fmt(run['Re'])}, B = {run['B']:.2f} (U = {run['U']:g})")
        expect = run["expect"]
        got = run["outcome"]["outcome"]
        ours = describe_outcome(run)
        if expect == ac.COALESCENCE:
            law = "coalescence at low We (paper)"
        elif run["B"] == 0:
            law = "reflexive separation at high We, head-on (paper)"
        else:
            law = f"stretching separation at high We, B = {run['B']:.2f} (paper)"
        ok = (got == expect and run["outcome"]["settled"]
              and run["status"].startswith(("finished", "stopped")))
        verdict = "agrees" if ok else f"disagrees: {got} (see the text)"
        rows.append(Row(case, q, law, ours, verdict, judged(ok), CLAIM))
    for run in result["runs"]:
        if run["label"] not in ("head-on, low We", "off-centre, high We"):
            continue
        case = f"{run['case']} ({run['label']})"
        rows.append(Row(case, "momentum drift max|P(t) - P(0)| / sum m|u(0)|",
                        "conserved (antisymmetric pair forces): round-off",
                        f"{run['dP']:.1e}", f"tolerance {TOL_P:.0e}", judged(run["dP"] < TOL_P),
                        LAW))
        rows.append(Row(case, "energy drift max|E(t) - E(0)| / |E(0)| (no thermostat)",
                        "conserved up to the time-integration error",
                        f"{run['dE']:.1e} ({run['dE_K']:.1e} of the initial kinetic energy)",
                        f"tolerance {TOL_E:.0e}", judged(run["dE"] < TOL_E), LAW))
        heated = run["T1"] > run["T0"] and run["K_lost"] > 0
        rows.append(Row(case, "mean temperature before -> after; kinetic energy dissipated",
                        "viscous heating (dissipation >= 0): T rises and the kinetic energy "
                        "falls (no thermostat)",
                        f"{run['T0']:.3f} -> {run['T1']:.3f}; {100 * run['K_lost']:.0f}% of K",
                        "as the law" if heated else "not as the law", judged(heated), LAW))
    return rows


def _figure(w, h):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=(w, h), dpi=110, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def snapshot_figure(path, runs, ncol=6):
    """Side-by-side snapshots of runs (one row each), particles coloured by
    the drop they started in."""
    fig = _figure(2.3 * ncol, 2.5 * len(runs) + 0.3)
    axes = np.atleast_2d(fig.subplots(len(runs), ncol))
    for row, run in zip(axes, runs):
        frames = run["frames"]
        t_last = frames[-1][0]
        t_c = run["outcome"]["t_contact"] or 0.0      # t = 0, then contact to the end
        times = [0.0, *np.linspace(max(t_c - SAMPLE_DT, 0.0), t_last, ncol - 1)]
        picks = [min(frames, key=lambda f: abs(f[0] - t)) for t in times]
        lab = run["labels"]
        pts = []
        for _, x in picks:                      # frame the drops, not the evaporated
            sizes = analysis.components(x, analysis.LINK_FACTOR
                                        * analysis.clustering(x)["median_nn"])
            keep = np.bincount(sizes)[sizes] >= MIN_DROP
            pts.append(x[keep])
        allp = np.concatenate(pts)
        lo, hi = allp.min(axis=0) - 1, allp.max(axis=0) + 1
        half = max(hi - lo) / 2
        mid = (lo + hi) / 2
        for ax, (t, x) in zip(row, picks):
            ax.scatter(x[lab == 0, 0], x[lab == 0, 1], s=1.5, color="tab:blue", lw=0)
            ax.scatter(x[lab == 1, 0], x[lab == 1, 1], s=1.5, color="tab:red", lw=0)
            ax.set_xlim(mid[0] - half, mid[0] + half)
            ax.set_ylim(mid[1] - half, mid[1] + half)
            ax.set_aspect("equal")
            ax.set_xticks([])
            ax.set_yticks([])
            n = next(s["drops"] for s in run["samples"] if s["t"] == t)
            ax.set_title(f"t = {t:.0f}: {n} drop{'s' if n != 1 else ''}", fontsize=8)
        row[0].set_ylabel(f"{run['label']}\nWe = {run['We']:.3g}, B = {run['B']:.2f}",
                          fontsize=8)
    fig.suptitle("binary collisions (blue / red: the particles of each initial drop)",
                 fontsize=9)
    fig.savefig(path)
    return str(path)


def count_figure(path, runs):
    """Drop count and the largest drop's extent against time."""
    fig = _figure(13, 4.0)
    ax1, ax2 = fig.subplots(1, 2)
    import matplotlib
    tab10, tab20 = matplotlib.colormaps["tab10"], matplotlib.colormaps["tab20"]
    for i, run in enumerate(runs):
        t = np.array([s["t"] for s in run["samples"]])
        n = np.array([s["drops"] for s in run["samples"]])
        e = np.array([s["extent"] for s in run["samples"]])
        style = "-" if run["start"] == "relaxed" else ":"
        lbl = f"{run['label']} (We {run['We']:.2g}, B {run['B']:.1f})"
        colour = tab10(i) if i < 10 else tab20((2 * (i - 10) + 1) % 20)
        ax1.step(t, n + 0.02 * i, where="post", ls=style, color=colour, label=lbl)
        ax2.plot(t, e / run["D"], ls=style, color=colour, label=lbl)
    ax1.set_xlabel("t")
    ax1.set_ylabel(f"number of drops (>= {MIN_DROP} particles)")
    ax1.set_title("drop count (link 1.5 x median neighbour distance)")
    ax1.yaxis.get_major_locator().set_params(integer=True)
    ax2.legend(fontsize=6, loc="center left", bbox_to_anchor=(1.01, 0.5))
    ax2.set_xlabel("t")
    ax2.set_ylabel("major-axis sd of the largest drop / D")
    ax2.set_title("stretching of the merged drop")
    fig.savefig(path)
    return str(path)


def text_of(result, mode):
    runs = result["runs"]
    sig, sig_err, source = result["sigma"]
    d0 = result["drops"][0]
    spec = result["spec"]
    phys = ", ".join(f"{k} = {v}" for k, v in sorted(spec["physics"].items()))
    lines = [
        f"Two equal 2D drops (case files `cases/{HEADON}.toml`, `cases/{OFFCENTER}.toml`, "
        "which give every number and its reason).  Each drop is a lattice disc of radius "
        f"{spec['radius']:g} at dx = {spec['dx']:g} "
        f"({d0['n']} particles), relaxed alone with a scaling thermostat to "
        f"T = {spec['temperature']:g} (tau = {RELAX_TAU:g}) for t = {RELAX_T:g}: "
        f"R = {d0['radius']:.3g} (from area), D = {2 * d0['radius']:.3g}, bulk density "
        f"{d0['rho']:.4g}.  Two copies ({ANGLE:g} rad apart in orientation) approach with "
        f"+-U/2 from a gap of {spec['gap']:g} (beyond the cohesive range), "
        f"thermostat off: {phys}.",
        "",
        f"We = rho D U^2 / sigma with sigma = {sig:.3g} +- {sig_err:.2g} from {source}"
        + (": static drops made as these drops are (the case's lattice discs relaxed alone "
           "with its physics and this relaxation's thermostat) at several radii, sigma the "
           "slope of their pressure jump (pair-force virial) against 1/R (see the Laplace "
           f"section).  Its uncertainty scales every We by the same factor "
           f"({100 * sig_err / sig:.0f}%), which moves no verdict: the coalescing and "
           "separating runs are further apart in We than that (see the threshold below)."
           if measured_at_settings(source) else
           ".  Caveat: that sigma belongs to the default temperature_density = short at "
           "T = 0.2; these collisions run with temperature_density = long at T = 0.3, so "
           "every We may be off by the same factor (the Laplace validation measures sigma "
           "at the collision settings: run it first in the same report)."),
        "",
        f"The outcome: drops = connected components of at least {MIN_DROP} particles (link "
        "1.5 x the median nearest-neighbour distance, docs/cases.md); smaller pieces are "
        "fragments (evaporated particles).  Drop count over time (count (t from-to)):",
        "",
        "| run | start | R | We | Re | B | drop count over time | outcome | run |",
        "|---|---|---|---|---|---|---|---|---|"]
    for r in runs:
        lines.append(f"| {r['label']} | {r['start']} | {r['R']:.3g} | {r['We']:.3g} | "
                     f"{r['Re']:.3g} | "
                     f"{r['B']:.2f} | {history_text(r)} | {r['outcome']['outcome']} | "
                     f"{r['steps']} steps, {r['seconds']:.0f} s |")
    lines += ["", "Why these settings (tested, see the case files): with the default "
              "temperature_density the facing surfaces of approaching drops cool to T ~ 0.01 "
              "before contact (they feel the other drop's cohesive density rhoH while T is "
              "read with rho) and are then crushed to the EOS limit 1/b; at T = 0.2, or at "
              "U >= 2.5 without artificial viscosity, the first particles that meet reach 1/b "
              "and the run stops.  So the high-We runs are limited to U = 2, and eta = 0.5 "
              "(not docs/cases.md's 1) gives Re ~ 100 there."]
    lines += ["", _threshold_text(result)]
    lines += ["", "Off-centre collisions at B = 0.5 separate by stretching: the merged body "
              "stretches into a ligament more than D long that breaks, leaving the two drops "
              "and usually a small satellite between them.  Head-on, the merged drop spreads "
              "into a sheet across the approach, retracts and elongates along it."]
    hi = next((r for r in runs if r["label"] == "head-on, high We"), None)
    av = next((r for r in runs if r["case"] == HEADON and "av_alpha" in r["label"]), None)
    if hi is not None:
        lines[-1] += (f"  Head-on at We = {hi['We']:.3g} without artificial viscosity: "
                      f"{hi['outcome']['outcome']} ({history_text(hi)}): the sheet retracts "
                      "and the elongated drop does not pinch off; the cohesive attraction "
                      "(range 2H = 4, half the drop radius) holds it together"
                      + (": its row fails against the paper's claim."
                         if hi["outcome"]["outcome"] != ac.SEPARATION else "."))
    if av is not None:
        lines[-1] += (f"  With artificial viscosity (av_alpha = 0.2, which lets U = "
                      f"{av['U']:g} survive the first contact) at We = {av['We']:.3g}: "
                      f"{av['outcome']['outcome']} ({history_text(av)})"
                      + (": the paper's reflexive separation, at a higher We than in 3D "
                         "experiments on water (about 19 for B = 0, Ashgriz & Poo 1990); "
                         "our 2D drops with a thick interface need more."
                         if av["outcome"]["outcome"] == ac.SEPARATION else "."))
    if mode == "quick":
        lines += ["", "Quick mode: the two cases and the off-centre geometry at the low speed; "
                  "the full mode adds the head-on geometry at the high speed, the speeds "
                  "between the two outcomes, the lattice start (the case files as "
                  "`sph run` runs them) and R = 6."]
    return "\n".join(lines)


def _threshold_text(result):
    """Where, at B = 0.5, coalescence turns into separation (relaxed runs of
    the case's radius)."""
    R = result["runs"][0]["R"]
    off = [r for r in result["runs"] if r["case"] == OFFCENTER and r["start"] == "relaxed"
           and abs(r["R"] - R) < 1e-9]
    co = [r["We"] for r in off if r["outcome"]["outcome"] == ac.COALESCENCE]
    se = [r["We"] for r in off if r["outcome"]["outcome"] == ac.SEPARATION]
    if co and se and max(co) < min(se) and len(co) + len(se) > 2:
        hi = max(se)
        lo = min(co)
        return (f"Robustness: at B = 0.5 (R = {R:.3g}) the outcome changes between We = "
                f"{max(co):.3g} (coalescence) and We = {min(se):.3g} (separation); the "
                f"high-We case (We = {hi:.3g}) lies a factor {hi / min(se):.2g} above the "
                f"lowest separating We, the lowest-We run (We = {lo:.3g}) a factor "
                f"{max(co) / lo:.2g} below the highest coalescing one.")
    return (f"At B = 0.5 (R = {R:.3g}): coalescence at We = "
            f"{', '.join(f'{w:.3g}' for w in sorted(co)) or '-'}, separation at We = "
            f"{', '.join(f'{w:.3g}' for w in sorted(se)) or '-'}"
            + ("" if not (co and se) or max(co) < min(se) else
               " (the two overlap: not a clean threshold)")
            + ("; the full mode brackets the threshold." if len(co) + len(se) <= 2 else "."))


def report(result, out_dir, mode="quick"):
    """The Result of simulate()'s runs: rows, figures, text."""
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    runs = result["runs"]
    by = {r["label"]: r for r in runs}
    low = by.get("off-centre, low We", runs[0])
    pair = [by["head-on, low We"], low, by["off-centre, high We"]]
    pair += [r for r in runs if r["case"] == HEADON and "av_alpha" in r["label"]]
    figs = [snapshot_figure(out_dir / "snapshots.png", pair),
            count_figure(out_dir / "drop_count.png", runs)]
    return Result(rows=rows_of(result), figures=figs, text=text_of(result, mode),
                  seconds=result["seconds"])


def validate(mode, out_dir):
    return report(simulate(mode, out_dir), out_dir, mode)
