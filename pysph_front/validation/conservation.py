"""Conservation: total momentum and energy over runs without thermostat
(docs/method.md §2-3: pairwise antisymmetric force and energy sums, so momentum
is conserved to round-off and E = sum m (|u|^2/2 + e) up to the time
integration error when no thermostat or body force acts).

Self-contained: each case of the report in its no-thermostat form, short
runs:
- formation: drop2d (hyperbolic, single-step heat flux), drop2d_heatflux
  (two-step), drop2d_kernels_cubic, drop2d_kernels_stress, drop3d, all with
  thermostat = none from the lattice start (the contraction heats them);
- oscillation: a disc at liquid density released with an n = 2 velocity
  mode (velocity.oscillation);
- collision: two discs approaching head-on (shapes.two_drops,
  velocity.approaching).
Momentum drift = max_t |P(t) - P(0)| / max_t sum m |u| (the momentum scale
of the run); energy drift = max_t |E(t) - E(0)| / |E(0)|.  The order of
the time integration: the energy drift of drop2d at dt and dt / 2 (leapfrog:
second order, ratio 4).
"""
import time

import numpy as np

from ..analysis import fields as af
from ..cases import shapes, velocity
from ..core.errors import SphError
from ..run.simulation import Simulation
from . import LAW, Result, Row, judged
from ._drop_runs import figure, g, run_case

TITLE = "Conservation: momentum and energy without thermostat"
ORDER = 80

#: tolerances: momentum to round-off; energy to the integration error
TOL_P = 1e-10
TOL_E = 1e-3
DROP_PHYSICS = dict(h=1.0, H=2.0, eta=1.0, zeta=0.1, kappa=5.0, dt=0.01)


class _Run:
    """A CaseRun-like record for the hand-built set-ups."""

    def __init__(self, name):
        self.name, self.history, self.status, self.seconds = name, [], "finished", 0.0

    def column(self, key):
        return np.array([h[key] for h in self.history])

    @property
    def finished(self):
        return self.status == "finished"


def _hand_run(name, pos, vel, t_end, chunks=50, **params):
    run = _Run(name)
    t0 = time.perf_counter()
    with Simulation(pos.shape[1], kernel="hyperbolic", eos="vdw",
                    **{**DROP_PHYSICS, **params}) as sim:
        sim.add_particles(pos, vel, mass=1.0, temperature=0.2)
        sim.init()
        run.n = sim.n

        def rec():
            d = sim.diagnostics()
            u = sim.field("velocity")
            run.history.append({"time": d["time"], "total": d["total"],
                                "momentum": np.array(d["momentum"]),
                                "p_scale": float(np.linalg.norm(u, axis=1).sum())})
        rec()
        for t in np.linspace(0, t_end, chunks + 1)[1:]:
            try:
                sim.run_until(t - 1e-9)
            except SphError as exc:
                run.status = f"unstable at t = {sim.time:.4g}: {exc}"
                break
            rec()
    run.seconds = time.perf_counter() - t0
    return run


def _case_run(name, t_end, **over):
    """A case file without thermostat, recording the momentum scale too."""
    def sample(sim):
        return float(np.linalg.norm(sim.field("velocity") * sim.field("mass")[:, None],
                                    axis=1).sum())
    run = run_case(name, t_end, sample=sample, sample_every=t_end / 50, thermostat="none",
                   **over)
    run.p_scale = max(s for _, s in run.samples)
    return run


def drifts(run):
    """(momentum drift, energy drift, final energy drift) of a run."""
    P = run.column("momentum")
    E = run.column("total")
    scale = getattr(run, "p_scale", None)
    if scale is None:
        scale = float(run.column("p_scale").max())
    dP = af.relative_drift(P, scale)
    dE = af.relative_drift(E, abs(E[0]))
    return dP, dE, float((E[-1] - E[0]) / abs(E[0]))


def validate(mode, out_dir):
    quick = mode == "quick"
    t_form = 10.0 if quick else 50.0
    runs = []
    for label, case, over, t in (
            ("drop2d", "drop2d", {}, t_form),
            ("drop2d_heatflux (two-step)", "drop2d_heatflux", {}, t_form),
            ("drop2d_kernels_cubic", "drop2d_kernels_cubic", {}, t_form),
            ("drop2d_kernels_stress", "drop2d_kernels_stress", {}, t_form),
            ("drop3d", "drop3d", {}, 4.0 if quick else 20.0)):
        runs.append((label, f"`sph run {case} --set thermostat=none`", _case_run(case, t, **over)))
    # oscillation: a disc at liquid density, n = 2 mode
    # (dx = 0.76, not the liquid's 0.727: the initial summation density of the
    # hyperbolic kernel over-estimates by 6% at h/dx = 1.3 and would start at
    # 1/b; at 0.76 it starts at 1.84)
    disc = shapes.disc(6.0, 0.76)
    runs.append(("oscillation (n = 2, R = 6)", "disc R = 6, dx = 0.76, velocity.oscillation "
                 "amplitude 0.1", _hand_run("oscillation", disc, velocity.oscillation(disc, 2, 0.1),
                                            10.0 if quick else 50.0)))
    pos, labels = shapes.two_drops(2, 4.0, 0.76, gap=1.5)
    runs.append(("collision (head-on, R = 4, U = 1)", "two discs R = 4, dx = 0.76, "
                 "velocity.approaching speed 1", _hand_run(
                     "collision", pos, velocity.approaching(labels, 1.0, 2),
                     10.0 if quick else 30.0)))
    # order of the time integration
    t_ord = 2.0 if quick else 5.0
    order = []
    for dt in (0.01, 0.005):
        r = _case_run("drop2d", t_ord, dt=dt)
        order.append((dt, drifts(r)[1], r))
    ratio = order[0][1] / order[1][1]

    rows = []
    text = ["Every run starts like its case and runs with `thermostat = none`; the drifts are "
            "maxima over the run, sampled 50 times.", "",
            "| run | set-up | t | particles | momentum drift | max energy drift | final "
            "energy drift | status | time |", "|---|---|---|---|---|---|---|---|---|"]
    for label, setup, run in runs:
        dP, dE, dEf = drifts(run)
        t = run.history[-1]["time"]
        tail = "" if run.finished else f" ({run.status.split(':')[0]})"
        rows.append(Row(label, f"momentum drift max|P - P0| / sum m|u|, t <= {t:g}{tail}",
                        f"conserved to round-off (< {TOL_P:g})", f"{dP:.2e}",
                        f"{dP:.1e}", judged(dP < TOL_P), LAW))
        rows.append(Row(label, f"energy drift max|E - E0| / |E0|, t <= {t:g}{tail}",
                        f"conserved up to the time-integration error (< {TOL_E:g})",
                        f"{dE:.2e}", f"{dE:.1e}", judged(dE < TOL_E and run.finished), LAW))
        n = getattr(run, "n", None)
        text.append(f"| {label} | {setup} | {t:g} | {n} | {dP:.2e} | {dE:.2e} | {dEf:+.2e} | "
                    f"{run.status.split(':')[0]} | {run.seconds:.0f} s |")
    rows.append(Row("drop2d", f"energy drift at dt = 0.01 over dt = 0.005 (t <= {t_ord:g})",
                    "4 (leapfrog: second order); 2.5 to 6", g(ratio, 3),
                    f"{ratio / 4 - 1:+.0%}", judged(2.5 < ratio < 6.0), LAW))
    text += ["", f"Order of the integration: drop2d without thermostat to t = {t_ord:g}: max "
             f"energy drift {order[0][1]:.3e} at dt = 0.01, {order[1][1]:.3e} at dt = 0.005 "
             f"(ratio {ratio:.2f}; 4 for a second-order scheme)."]

    fig = figure(12, 4.2)
    a1, a2 = fig.subplots(1, 2)
    for label, _, run in runs:
        t = run.column("time")
        E = run.column("total")
        a1.semilogy(t[1:], np.abs(E[1:] - E[0]) / abs(E[0]) + 1e-17, label=label)
        P = run.column("momentum")
        scale = getattr(run, "p_scale", None) or float(run.column("p_scale").max())
        a2.semilogy(t[1:], np.linalg.norm(P[1:] - P[0], axis=1) / scale + 1e-20, label=label)
    a1.set_xlabel("t")
    a1.set_ylabel("|E - E0| / |E0|")
    a1.set_title("energy, no thermostat")
    a1.legend(fontsize=7)
    a2.set_xlabel("t")
    a2.set_ylabel("|P - P0| / sum m|u|")
    a2.set_title("momentum, no thermostat")
    path = out_dir / "conservation_drift.png"
    fig.savefig(path)
    return Result(rows=rows, figures=[path], text="\n".join(text))
