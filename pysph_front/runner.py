"""Run control: step a Simulation to t_end (or for n steps) with snapshots,
the XDMF index, a history, a progress bar, plots and a summary.

The loop advances in chunks (sph_run_until with a step limit) sized to take
about a fifth of a second, so the progress bar moves, the history has a few
hundred rows and Ctrl-C is answered quickly: the first Ctrl-C stops after
the current chunk, writes a final snapshot and the summary, and returns
with status "interrupted"; SIGTERM does the same.
"""
import math
import pathlib
import time as _time

from .errors import STATUS, SphError, UnstableError, make_error
from .history import History
from .progress import Progress, StopOnInterrupt
from .snapshots import SnapshotSeries, snapshot_name
from . import summary as _summary

CHUNK_SECONDS = 0.2
HISTORY_ROWS = 300


def _targets(sim, t_end, steps):
    case = getattr(sim, "case", None)
    if t_end is None and steps is None and case is not None:
        from .case_build import run_settings
        rs = run_settings(case)
        t_end, steps = rs["t_end"], rs["steps"]
    if (t_end is None) == (steps is None):
        raise make_error(STATUS["SPH_ERR_RANGE"],
                         "run() needs exactly one of t_end= and steps=")
    if steps is not None and (int(steps) != steps or steps < 0):
        raise make_error(STATUS["SPH_ERR_RANGE"], f"steps must be an integer >= 0, got {steps}")
    return t_end, (None if steps is None else int(steps))


def run(sim, t_end=None, steps=None, snapshot_every=None, out=None, progress=True,
        plots=True, report=True, name=None, restart=False):
    """Advance ``sim`` to time ``t_end`` or by ``steps`` steps (exactly one;
    neither: the case's [run] settings when the sim came from load_case).

    snapshot_every: simulation time between snapshots (default: the case's
    [output] value, else a tenth of the run; 0: first and last only).
    out: output folder for snapshots, NAME.xdmf, history.csv, summary.json
    and PNGs (None: write nothing).  A fresh run clears earlier outputs of
    the folder; ``restart=True`` keeps the snapshots up to the current step.
    progress: a progress bar when stderr is a terminal.  plots: write PNGs.
    report: print the summary.  Returns the summary dict.  If the run blows
    up (UnstableError) or an EOS function fails, the outputs of the state
    libsph kept are written first, then the error is raised."""
    t_end, steps = _targets(sim, t_end, steps)
    case = getattr(sim, "case", None)
    name = name or (case.name if case is not None else "run")
    if snapshot_every is None and case is not None:
        snapshot_every = case.get("output", "snapshot_every")
    if not sim.initialised:
        sim.init()
    t0, s0 = sim.time, sim.step_count
    dt0 = sim.dt if sim.dt > 0 else 1.0
    by_steps = steps is not None
    duration = steps * dt0 if by_steps else max(t_end - t0, 0.0)
    est_steps = steps if by_steps else max(1, int(math.ceil(duration / dt0)))
    if snapshot_every is None:
        snapshot_every = duration / 10
    series = None
    history = History()
    if out is not None:
        out = pathlib.Path(out)
        series = SnapshotSeries(out, name, continue_from_step=s0 if restart else None)
        if restart and (out / "history.csv").exists():
            history = History.read(out / "history.csv").until_step(s0)
        if not (restart and series.paths and series.paths[-1].name == snapshot_name(s0)):
            series.write(sim)         # (a restart in place already has it)
    diag = sim.diagnostics()
    history.record(diag)
    e0 = history.rows[0]["total"]
    k_snap = 1
    status = "finished"
    unstable = None
    chunk = max(1, min(10, est_steps))
    max_chunk = max(1, est_steps // HISTORY_ROWS)
    wall0 = _time.perf_counter()
    bar = Progress(est_steps if by_steps else duration, by_steps, enabled=progress)
    try:
        with StopOnInterrupt() as stop:
            while True:
                if by_steps:
                    left = s0 + steps - sim.step_count
                    if left <= 0:
                        break
                elif sim.time >= t_end - 1e-12 * max(1.0, abs(t_end)):
                    break
                if stop.requested:
                    status = "interrupted"
                    break
                next_snap = t0 + k_snap * snapshot_every if snapshot_every > 0 else math.inf
                # aim a hair early: t0 + k dt accumulates round-off, and
                # run_until stops at the first step with time >= target
                target = min(next_snap - 1e-9 * snapshot_every,
                             math.inf if by_steps else t_end - 1e-12 * max(1.0, abs(t_end)))
                n_max = min(chunk, left) if by_steps else chunk
                before, w = sim.step_count, _time.perf_counter()
                try:
                    if math.isinf(target):
                        sim.step(n_max)
                    else:
                        sim.run_until(target, n_max)
                    if sim.step_count == before:   # target already reached
                        sim.step(1)
                except SphError as exc:      # UNSTABLE, or an EOS failing
                    unstable = exc
                    status = "unstable" if isinstance(exc, UnstableError) else "failed"
                    break
                done = sim.step_count - before
                elapsed = _time.perf_counter() - w
                if elapsed > 0:
                    chunk = int(min(max_chunk, max(1, done * CHUNK_SECONDS / elapsed)))
                diag = sim.diagnostics()
                history.record(diag, _time.perf_counter() - wall0)
                if series is not None and sim.time >= next_snap - 1e-9 * snapshot_every:
                    series.write(sim)
                if snapshot_every > 0:
                    while t0 + k_snap * snapshot_every <= sim.time + 1e-9 * snapshot_every:
                        k_snap += 1
                drift = (diag["total"] - e0) / abs(e0) if e0 else math.nan
                bar.update(sim.step_count - s0 if by_steps else min(sim.time - t0, duration),
                           sim.time, sim.step_count, sim.dt, drift)
    finally:
        bar.close()
    wall = _time.perf_counter() - wall0
    outputs = {}
    if series is not None:
        if series.last_step != sim.step_count:
            series.write(sim)
        outputs = {"dir": str(out), "xdmf": series.xdmf.name,
                   "snapshots": [p.name for p in series.paths]}
    s = _summary.summarise(sim, history, wall, sim.step_count - s0, status, name, outputs)
    if out is not None:
        history.write(out / "history.csv")
        files = [series.xdmf.name, "summary.json", "history.csv"]
        if plots:
            files += _plot(out, sim, history, s)
        s["outputs"]["files"] = files
        _summary.write_json(s, out / "summary.json")
    if report:
        print("\n".join(_summary.format_summary(s)), flush=True)
    if unstable is not None:
        raise unstable
    return s


def _plot(out, sim, history, s):
    from .plots import plot_state
    return plot_state(out, sim, history, s)
