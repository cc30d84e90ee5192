"""The case collision3d: a head-on collision of two 3D drops of 99 873
particles each (199 746 in all) on 2 MPI processes, its outcome against the
expectation and its cost (docs/cases.md §5.18; issue 14).

Why a module of its own (not rows of ``collision`` or ``collision_map``):
it is the one validation that runs under an MPI launcher, as a separate
job of hours, with its own run folder kept between reports; the other
collision modules run serially in the report's process.

The run.  ``mpirun --oversubscribe -np 2 python -m pysph_front run
collision3d --threads 1`` of the pysph_front this report imports (its
folder first on PYTHONPATH), into WORK/collision3d/run_MODE/, its log in
run_MODE.log beside it.  That folder is the cache: a run that ended
(summary.json: finished, unstable, failed) is read, not rerun; one with
snapshots but no end (killed, stopped by Ctrl-C or SIGTERM) is continued
from its last snapshot in place (``--restart SNAP --restart-in-place``);
one that a live process holds (its ``.running`` file, as ``sph sweep``
claims a point: run.sweep) is read as far as it got and left alone.  The
launch needs a pysph_front built with MPI (-Dmpi=enabled), mpi4py and an
``mpirun`` on PATH; without them the outcome row says which is missing and
fails (a claim not tested is not passed), unless the folder already holds a
run made before.

The classification.  The collision map's (run.collision_outcome): the drops
at every snapshot (connected components, link 1.5 median spacings, at least
5 particles), the regime (analysis.collision_regime.classify_regime), We =
rho D U^2 / sigma with rho and D of drop 0 at t = 0 and sigma =
collision_map.SIGMA_3D (laplace3d's: an estimate, other settings).  The
expectation: coalescence, as Ashgriz & Poo's head-on boundaries say below
their We (the reflexive one, 18.7 at B = 0) and as the serial 3D head-on run
of the collision map at R = 4 (collision_map.HEADON_3D) gave.  The row
passes when the run reached t_end, its regime is coalescence and both
expectations say coalescence.

Conservation against the serial collision validation's bounds
(collision.TOL_P, TOL_E): momentum max|P(t) - P(0)| / sum m|u(0)| over the
snapshots, energy max|E(t) - E(0)| / |E(0)| over history.csv.  Timings
(measured rows) from summary.json and its "mpi" record: wall time per step
and particle-steps/s of the run's last piece (a continued run's summary
covers the steps since its restart), halos per process, the share of the
wall time inside the library's MPI calls, the pair-work imbalance over the
run.

quick: drops of radius 3 (--set particles.radius=3: 406 particles, We ~ 1)
to t = 16 (contact at t ~ 4), the same rows: a minute, not hours.
"""
import importlib.util
import json
import math
import os
import pathlib
import shutil
import socket
import subprocess
import sys
import time

import numpy as np

from ..analysis import collision as ac
from ..analysis import collision_regime as cr
from ..core import mpi as core_mpi
from ..core.history import History
from ..core.snapshots import list_snapshots
from ..run import sweep
from ..run.collision_outcome import collision_outcome
from ..run.run_folder import run_files
from ..run.simulation import Simulation
from . import CLAIM, FAIL, LAW, MEASURED, Result, Row, judged
from ._format import figure
from .collision import TOL_E, TOL_P, case_value
from .collision_map import HEADON, HEADON_3D, SIGMA_3D

TITLE = "3D head-on collision of two drops of 1e5 particles on 2 MPI processes"
ORDER = 61

CASE = "collision3d"
PROCESSES = 2
#: the overrides of a mode (quick: tiny drops, 406 particles, contact at
#: t ~ 4 and 12 time units of the merged drop)
SETS = {"full": {}, "quick": {"particles.radius": 3, "run.t_end": 16}}
#: the serial 3D head-on run of the collision map (collision_map.HEADON_3D)
#: as the full report measured it: what the comparison uses when this
#: report's work folder has no such run (regime, We)
SERIAL_3D = ("coalescence", 1.46)
#: the expected regime
EXPECT = cr.COALESCENCE
#: how the text says what the report did with the run folder
ACTIONS = {"kept": "the run folder held the ended run (read, not rerun)",
           "run": "the run was started and ended", "continued":
           "the run was continued from its last snapshot", "not run": "the run was not started",
           "read": "the run folder was read as it stands (not started, not continued)"}
#: the launchers tried, in order
LAUNCHERS = ("mpirun", "mpiexec")


# ---- the run -----------------------------------------------------------------

def launcher():
    """(the command that starts this pysph_front on PROCESSES processes,
    None), or (None, why it cannot)."""
    if not core_mpi.available():
        return None, ("this pysph_front was built without MPI (build it with -Dmpi=enabled: "
                      "README \"MPI\")")
    if importlib.util.find_spec("mpi4py") is None:
        return None, "mpi4py is not installed (README \"MPI\")"
    run = next((p for p in map(shutil.which, LAUNCHERS) if p), None)
    if run is None:
        return None, f"no MPI launcher ({' or '.join(LAUNCHERS)}) on PATH"
    return [run, "--oversubscribe", "-np", str(PROCESSES), sys.executable, "-P", "-m",
            "pysph_front"], None


def _env():
    """The launch's environment: this pysph_front first on PYTHONPATH (the
    processes import the build the report runs), and as root OpenMPI's
    consent to run (it refuses root without it)."""
    env = dict(os.environ, MPLBACKEND="Agg")
    here = str(pathlib.Path(__file__).resolve().parents[2])    # holds pysph_front/
    env["PYTHONPATH"] = os.pathsep.join([here] + [p for p in [env.get("PYTHONPATH")] if p])
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    return env


def command(mode, folder, prefix, state):
    """The argv of a mode's run (state "new") or of its continuation
    ("partial": from the last snapshot, in place; the snapshot holds the
    particles and parameters, the case file without the mode's --set would
    not describe it, so the end and the snapshot interval are given)."""
    cmd = prefix + ["run"]
    tail = ["--threads", "1", "--no-plots", "--progress", "log", "--log-every", "60"]
    if state == "partial":
        return cmd + ["--restart", str(list_snapshots(folder)[-1][1]), "--restart-in-place",
                      "--t-end", f"{t_end(mode)!r}", "--snapshot-every",
                      f"{case_value(CASE, 'output', 'snapshot_every')!r}"] + tail
    sets = [a for k, v in SETS[mode].items() for a in ("--set", f"{k}={v}")]
    # (files of a run killed before its first snapshot are replaced)
    return cmd + [CASE, *sets, "--out", str(folder)] + tail + \
        (["--force"] if run_files(folder) else [])


def t_end(mode):
    """Where a mode's run ends."""
    return SETS[mode].get("run.t_end") or case_value(CASE, "run", "t_end")


def ensure_run(mode, out_dir):
    """Run, continue or keep the mode's MPI run in out_dir/run_MODE: dict
    with folder, action (kept, run, continued, busy: ..., not run), why
    (when not run), returncode, seconds (of this launch)."""
    folder = pathlib.Path(out_dir) / f"run_{mode}"
    folder.mkdir(parents=True, exist_ok=True)
    info = {"folder": folder, "action": "kept", "why": None, "returncode": None,
            "seconds": 0.0}
    state = sweep.state(folder)
    if state == "ended":
        return info
    holder = sweep._lock(folder)             # pylint: disable=protected-access
    if holder is not None:
        info["action"] = f"busy: run by {holder}"
        return info
    try:
        prefix, why = launcher()
        if prefix is None:
            info.update(action="not run", why=why)
            return info
        t0 = time.perf_counter()
        with open(folder.parent / f"run_{mode}.log", "a") as log:
            log.write(f"# {time.strftime('%Y-%m-%d %H:%M:%S')} on {socket.gethostname()}, "
                      f"load {os.getloadavg()[0]:.1f}\n")
            log.flush()
            proc = subprocess.run(command(mode, folder, prefix, state), stdout=log,
                                  stderr=subprocess.STDOUT, env=_env(), cwd=folder.parent,
                                  check=False)
        info.update(action="continued" if state == "partial" else "run",
                    returncode=proc.returncode, seconds=time.perf_counter() - t0)
    finally:
        (folder / sweep.LOCK_FILE).unlink(missing_ok=True)
    return info


# ---- what the run shows ------------------------------------------------------

def _read_json(path):
    try:
        return json.loads(pathlib.Path(path).read_text())
    except (OSError, ValueError):
        return None


def serial_reference(out_dir):
    """(regime, We, source) of the serial 3D head-on run at R = 4: the
    collision map's run in this report's work folder when it has one, else
    SERIAL_3D."""
    plan = sweep.Plan(HEADON, HEADON_3D, pathlib.Path(out_dir).parent / "collision_map"
                      / "headon_3d", sigma=SIGMA_3D)
    for r in sweep.collect(plan):
        if r.get("status") == "finished" and r.get("regime"):
            return r["regime"], r.get("We"), f"collision_map's run in {plan.out}"
    return SERIAL_3D[0], SERIAL_3D[1], "the full report's collision_map row"


def frames(folder, keep=4):
    """Momentum at every snapshot and keep slices |z| < 1 (positions x, y
    and the initial drop) at evenly spread snapshots: dict with t, P,
    p_scale, slices [(t, xy, label)], n (particles)."""
    snaps = list_snapshots(folder)
    picks = set(np.linspace(0, len(snaps) - 1, min(keep, len(snaps))).round().astype(int))
    t, P, slices, p_scale = [], [], [], None
    for i, (_, path) in enumerate(snaps):
        with Simulation.read(path) as sim:
            v, m = sim.field("velocity"), sim.field("mass")
            t.append(sim.time)
            P.append((m[:, None] * v).sum(axis=0))
            if p_scale is None:
                p_scale = float((m * np.linalg.norm(v, axis=1)).sum())
            if i in picks:
                x, ids = sim.field("position"), sim.field("id")
                cut = np.abs(x[:, 2] - np.median(x[:, 2])) < 1.0
                slices.append((sim.time, x[cut, :2], (ids[cut] >= len(ids) // 2).astype(int)))
            n = len(m)
    return {"t": np.array(t), "P": np.array(P), "p_scale": p_scale, "slices": slices, "n": n}


def run_wall(folder):
    """The wall time of the run in ``folder`` (s): its summary's, plus
    those of the pieces before its restarts (superseded_*/)."""
    parts = [folder / "summary.json"] + sorted(folder.glob("superseded_*/summary.json"))
    return sum((_read_json(p) or {}).get("wall_time_s") or 0.0 for p in parts)


def measure(mode, info, out_dir):
    """The run's outcome, conservation and timings (dict); "outcome" None
    when the folder holds no snapshot."""
    folder = pathlib.Path(info["folder"])
    res = {"mode": mode, "info": info, "summary": _read_json(folder / "summary.json"),
           "t_end": t_end(mode),
           "serial": serial_reference(out_dir),
           "outcome": None, "restarts": len(list(folder.glob("superseded_*"))),
           "run_wall_s": run_wall(folder)}
    if not list_snapshots(folder):
        return res
    res["outcome"] = collision_outcome(folder, SIGMA_3D)
    f = res["frames"] = frames(folder)
    res["dP"] = ac.drift(f["P"], f["p_scale"]) if len(f["t"]) > 1 else math.nan
    hist = folder / "history.csv"
    if hist.is_file():
        h = History.read(hist)
        E = np.array(h.column("total"))
        res["dE"] = ac.drift(E, abs(E[0])) if len(E) > 1 else math.nan
        res["E_t"] = h.rows[-1]["time"] if h.rows else math.nan
    return res


# ---- the report --------------------------------------------------------------

def _fmt(x, d=3):
    return "nan" if x is None or not math.isfinite(x) else f"{x:.{d}g}"


def ended(m):
    """Whether the run finished at t_end (summary.json)."""
    s = m["summary"] or {}
    return s.get("status") == "finished" and s.get("time", -math.inf) >= m["t_end"] - 1e-9


def status_text(m):
    """What became of the run, for a row that did not finish."""
    s, info = m["summary"] or {}, m["info"]
    co = m["outcome"] or {}
    if info["action"] == "not run":
        return f"not run: {info['why']}"
    if info["returncode"] and not co:
        return f"mpirun exit {info['returncode']} before a snapshot (run_{m['mode']}.log)"
    if not co:
        return f"no snapshot in run_{m['mode']}/ ({action_text(info['action'])})"
    if info["action"].startswith("busy"):
        return f"in progress ({info['action']}), to t = {_fmt(co.get('t_last'))} so far"
    if s.get("status") and s["status"] != "finished":
        return f"{s['status']} at t = {_fmt(s.get('time'))} of {m['t_end']:g}"
    if info["returncode"]:
        return f"mpirun exit {info['returncode']} (run_{m['mode']}.log)"
    return f"no end: to t = {_fmt(co.get('t_last'))} of {m['t_end']:g}"


def expected_by_boundaries(We, B):
    """Ashgriz & Poo's regime at (We, B): coalescence below both the reflexive
    and the stretching boundary."""
    refl, stretch = cr.ashgriz_poo_reflexive(B), cr.ashgriz_poo_stretching(B)
    below = (not math.isfinite(refl) or We < refl) and (not math.isfinite(stretch)
                                                       or We < stretch)
    return cr.COALESCENCE if below else "separation"


def action_text(action):
    """The text's words for what ensure_run did."""
    if action.startswith("busy"):
        return (f"the run is in progress in another process ({action.split(' by ', 1)[-1]}): "
                "read as far as it got")
    return ACTIONS.get(action, action)


def history_text(co):
    return ", ".join(f"{c} (t {a:.0f}-{b:.0f})" for c, a, b in co["history"])


def case_label(mode):
    return f"{CASE} ({PROCESSES} MPI processes" + (", drops of radius 3" if mode == "quick"
                                                   else "") + ")"


def rows_of(m):
    """The report rows of measure()'s dict."""
    case = case_label(m["mode"])
    co, s = m["outcome"], m["summary"] or {}
    serial_regime, serial_we, _ = m["serial"]
    law = (f"coalescence: We below Ashgriz & Poo's head-on boundary (reflexive "
           f"{float(cr.ashgriz_poo_reflexive(0.0)):.3g} at B = 0), as the serial 3D head-on "
           f"run of the collision map (R = 4, We {_fmt(serial_we)}: {serial_regime})")
    if co is None:
        return [Row(case, "outcome (drop count) of the head-on collision", law, "not run",
                    status_text(m), FAIL, CLAIM)]
    boundary = expected_by_boundaries(co["We"], co["B"])
    done = ended(m)
    ok = (done and co["regime"] == EXPECT and boundary == EXPECT and serial_regime == EXPECT)
    ours = (f"{co['regime']} (drop count {history_text(co)}; "
            + (f"contact at t = {_fmt(co['t_contact'])})" if co["t_contact"] is not None
               else "no contact yet)"))
    if not done:
        error = f"not finished: {status_text(m)}"
    elif ok:
        error = "agrees"
    else:
        error = (f"disagrees: ours {co['regime']}, Ashgriz & Poo {boundary}, serial "
                 f"{serial_regime}")
    rows = [Row(case, f"outcome (drop count) at We = {_fmt(co['We'])}, Re = {_fmt(co['Re'])}, "
                f"B = {co['B']:.2f} (U = {co['U']:.3g}, {m['frames']['n']} particles)",
                law, ours, error, judged(ok), CLAIM)]
    d = s.get("drop")
    if d:
        R0 = co["D"] / 2
        rows.append(Row(case, f"the largest drop at t = {_fmt(s.get('time'))}: particles, "
                    "radius from its volume",
                    f"coalescence: one drop of both drops' particles, radius 2^(1/3) R0 = "
                    f"{2 ** (1 / 3) * R0:.4g} (R0 = {R0:.4g}: drop 0 at t = 0)",
                    f"{d['n_drop']} of {d['n_total']} particles, {d['drop_count']} drop(s); "
                    f"radius {d['radius_area']:.4g}",
                    f"{d['radius_area'] / (2 ** (1 / 3) * R0):.4f} x 2^(1/3) R0", MEASURED))
    upto = f"to t = {_fmt(m['frames']['t'][-1])}"
    if math.isfinite(m.get("dP", math.nan)):
        rows.append(Row(case, f"momentum drift max|P(t) - P(0)| / sum m|u(0)|, {upto}",
                        "conserved (antisymmetric pair forces): the serial collisions' bound",
                        f"{m['dP']:.1e}", f"tolerance {TOL_P:.0e}", judged(m["dP"] < TOL_P),
                        LAW))
    if math.isfinite(m.get("dE", math.nan)):
        rows.append(Row(case, "energy drift max|E(t) - E(0)| / |E(0)| (no thermostat), "
                        f"to t = {_fmt(m.get('E_t'))}",
                        "conserved up to the time-integration error: the serial collisions' "
                        "bound", f"{m['dE']:.1e}", f"tolerance {TOL_E:.0e}",
                        judged(m["dE"] < TOL_E), LAW))
    rows += timing_rows(case, s, m["restarts"])
    return rows


def timing_rows(case, s, restarts=0):
    """Measured rows of the run's cost from summary.json (its last piece)."""
    mp, wall, steps = s.get("mpi"), s.get("wall_time_s"), s.get("steps_run")
    if not mp or not wall or not steps:
        return []
    pp = mp["per_process"]
    piece = (f"{steps} steps in {wall:.0f} s" + (f" (the piece after restart {restarts})"
                                                  if restarts else ""))
    law = "cost, no law (the machine's load: the section's text)"
    return [
        Row(case, f"wall time per step; particle-steps/s ({mp['processes']} processes x 1 "
            "thread)", law, f"{wall / steps:.3g} s/step; {s['particle_steps_per_s']:.3g} "
            "particle-steps/s", piece, MEASURED),
        Row(case, "halo particles per process (at the last halo build)", law,
            " / ".join(str(h) for h in pp["halos"]),
            f"at most {max(pp['halos']) / max(min(pp['owned']), 1):.3g} x the owned particles",
            MEASURED),
        Row(case, "wall time inside the library's MPI calls, per process", law,
            " / ".join(f"{100 * c / wall:.0f}%" for c in pp["comm_seconds"]),
            " / ".join(f"{c:.0f} s" for c in pp["comm_seconds"]) + f" of {wall:.0f} s", MEASURED),
        Row(case, "pair-work imbalance max/mean over the run", law,
            f"{mp['run_imbalance']:.3f}",
            f"{mp['partitions']} partitions of {mp['balance_checks']} balances; at the "
            f"balances mean {mp['imbalance_mean']:.3f}, max {mp['imbalance_max']:.3f}",
            MEASURED)]


def count_figure(path, m):
    """The drop count against time and slices |z| < 1 of the run."""
    co, f = m["outcome"], m["frames"]
    fig = figure(3.2 + 2.6 * len(f["slices"]), 3.0)
    axes = np.atleast_1d(fig.subplots(1, 1 + len(f["slices"])))
    ax = axes[0]
    # (between two snapshots the count is not known: the line joins them)
    ax.plot([t for _, a, b in co["history"] for t in (a, b)],
            [c for c, _, _ in co["history"] for _ in (0, 1)], "k-", lw=2)
    ax.set_xlabel("t")
    ax.set_ylabel("drops")
    ax.set_xlim(0, m["t_end"])
    ax.set_ylim(0, max(c for c, _, _ in co["history"]) + 1)
    ax.set_title(f"We = {_fmt(co['We'])}: {co['regime']}", fontsize=9)
    for ax, (t, xy, lab) in zip(axes[1:], f["slices"]):
        for k, colour in ((0, "tab:blue"), (1, "tab:red")):
            ax.scatter(xy[lab == k, 0], xy[lab == k, 1], s=min(8.0, max(0.5, 4e3 / len(xy))),
                       color=colour, lw=0)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(f"t = {t:.3g} (slice |z| < 1)", fontsize=9)
    fig.suptitle(f"{case_label(m['mode'])}: blue / red the particles of each drop", fontsize=9)
    fig.savefig(path)
    return str(path)


def text_of(m):
    co, s, info = m["outcome"], m["summary"] or {}, m["info"]
    serial_regime, serial_we, serial_src = m["serial"]
    sets = " ".join(f"--set {k}={v}" for k, v in SETS[m["mode"]].items())
    lines = [f"The case `{CASE}` (cases/{CASE}.toml, docs/cases.md §5.18): two equal drops "
             "(balls of radius 23.75 on a cubic lattice at dx = 0.825, 99 873 particles each) "
             "collide head-on at U = 0.5 with collision_headon's physics (eta = 0.5, T = 0.3, "
             "temperature_density = long, no thermostat), to t = 30.  The run is "
             f"`mpirun --oversubscribe -np {PROCESSES} sph run {CASE} {sets} --threads 1`"
             .replace("  ", " ") + f" in WORK/collision3d/run_{m['mode']}/ (kept: a later "
             "report reads it; an unfinished one is continued from its last snapshot).",
             "",
             f"This report: {action_text(info['action'])}"
             + (f" ({info['why']})" if info["why"] else "")
             + (f" in {info['seconds'] / 60:.1f} min" if info["seconds"] else "") + "."]
    if co is not None:
        lines[-1] += (f"  {m['frames']['n']} particles; drop count over the snapshots: "
                      f"{history_text(co)}; regime {co['regime']} (run.collision_outcome, the "
                      "collision map's classifier), We = rho D U^2 / sigma = "
                      f"{_fmt(co['rho'])} x {_fmt(co['D'])} x {_fmt(co['U'])}^2 / {SIGMA_3D:g} = "
                      f"{_fmt(co['We'])} (sigma: laplace3d at T = 0.2, an estimate at these "
                      f"settings).  The serial reference: {serial_regime} at We "
                      f"{_fmt(serial_we)} ({serial_src}).")
        if not ended(m):
            lines[-1] += (f"  The run did not reach t = {m['t_end']:g} ({status_text(m)}), so "
                          "the outcome row fails whatever the drops did so far: the claim is "
                          "the drop count to the end.")
    if s.get("mpi"):
        lines += ["", "Timings from the run's summary.json (its \"mpi\" record: "
                  "sph_mpi_get_stats of each process): one wall clock over the whole run, on "
                  "a machine shared with other jobs (its load is in the log's header for a "
                  "run this module started), so they are this run's cost, not the code's "
                  "best; docs/scaling.md has the interleaved ratios.  The run-times table "
                  f"counts the run's wall time, {m['run_wall_s'] / 60:.1f} min over "
                  f"{m['restarts'] + 1} piece(s), and the classification."]
    if m["mode"] == "quick":
        lines += ["", "Quick mode: drops of radius 3 (406 particles, We ~ 1) to t = 16; the "
                  "full mode "
                  "runs the case as its file says (about 3000 steps of 2e5 particles: hours "
                  "on 2 loaded cores)."]
    return "\n".join(lines)


def report(m, out_dir, seconds=0.0):
    """The Result of measure()'s dict; its seconds: the MPI run's wall time
    (every piece) plus ``seconds`` (the report's own work), what
    regenerating the section costs."""
    out_dir = pathlib.Path(out_dir)
    figs = [count_figure(out_dir / "drops.png", m)] if m["outcome"] is not None else []
    return Result(rows=rows_of(m), figures=figs, text=text_of(m),
                  seconds=m["run_wall_s"] + seconds)


def validate(mode, out_dir, launch=True):
    """The section; launch=False reads the run folder as it stands (a report
    written while, or after, a long run was stopped), starting nothing."""
    info = ensure_run(mode, out_dir) if launch else \
        {"folder": pathlib.Path(out_dir) / f"run_{mode}", "action": "read", "why": None,
         "returncode": None, "seconds": 0.0}
    t0 = time.perf_counter()
    m = measure(mode, info, out_dir)
    return report(m, out_dir, time.perf_counter() - t0)
