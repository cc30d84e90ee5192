"""Static and oscillating drops for the Laplace and oscillation validations
(a private module: discover() skips names starting with _).

``formed_drop`` forms a drop from a case file at a given block size (and
caches the formed state); ``sample_static`` samples its bulk state;
``bulk_state`` measures one state (radius, bulk density, the mechanical and
the EOS-field pressure of the bulk); ``oscillate`` gives a formed drop the
n-mode velocity field and records its axes.  Formatting helpers at the end.
"""
import math
import time

import numpy as np

from .. import analysis
from ..analysis import surface as asf
from ..cases import velocity
from ..run.load import load_case
from ._format import figure, g, pm  # noqa: F401  (re-exported to the modules)

#: the bulk: particles within this fraction of the radius of the centre
INNER = 0.5
#: the bulk radii whose spread is the systematic error of the choice
INNER_SPREAD = (0.35, 0.45, 0.5, 0.55, 0.65)


def bulk_state(sim, inner=INNER):
    """The state of a drop at rest: dict with R (equimolar radius, N m =
    rho V(R)), rho (bulk mass density: the mean long-range density rhoH of
    the bulk, which on a lattice is within 0.7% (2D) / 0.35% (3D) of the
    number density), rho_field (the bulk mean of libsph's density field),
    dp (the mechanical pressure of the bulk: libsph's stress field, the
    per-particle virial of all pair forces and the kinetic term, summed
    over the bulk and divided by its volume sum m / rhoH; needs
    with_stress), dp_sem (its spread over the
    bulk particles / sqrt(n)), dp_eos (the bulk mean of the pressure field),
    T (mean temperature), centre, n_drop, n_bulk."""
    pos = sim.field("position")
    mass = sim.field("mass")
    rho_f = sim.field("density")
    rhoH = sim.field("density_long")
    dim = pos.shape[1]
    dm = analysis.drop_metrics(pos, mass, rho_f)
    sel, _ = analysis.largest_drop(pos, dm["median_nn"])
    c = asf.drop_centre(pos[sel], mass[sel])
    r = np.linalg.norm(pos - c, axis=1)
    core = sel & (r <= inner * dm["radius_area"])
    rho = float(rhoH[core].mean())
    R = asf.equivalent_radius(int(sel.sum()), float(mass[sel].mean()), rho, dim)
    # libsph's stress field (option stress, docs/method.md §10.1): each
    # particle's m u.u + tr W (W its half of the pair virial of every pair
    # force), recovered from sigma with the volume it was made with
    w = asf.stress_virials(sim.field("stress"), mass, rho_f, dim)
    vir = asf.bulk_virial_pressure(pos, None, mass / rhoH, inner * R, c, mass, virials=w)
    spread = [asf.bulk_virial_pressure(pos, None, mass / rhoH, f * R, c, mass,
                                       virials=w)["pressure"] for f in INNER_SPREAD]
    eos = asf.pressure_jump(pos, sim.field("pressure"), mass, radius=R, inner_fraction=inner)
    return {"time": sim.time, "R": float(R), "rho": rho, "rho_field": float(rho_f[core].mean()),
            "dp": vir["pressure"], "dp_sem": vir["sem"],
            "dp_sys": float(np.std(spread, ddof=1)), "dp_eos": eos["dp"],
            "T": float(sim.field("temperature")[sel].mean()), "centre": c,
            "n_drop": int(sel.sum()), "n_bulk": vir["n"]}


def average_states(states):
    """Time averages of bulk_state samples: the means, and dp_err
    combining the time series' standard error (autocorrelation included),
    the spatial spread of the particles' pressures and the spread over the
    bulk radius (dp_sys)."""
    out = {}
    for key in ("R", "rho", "rho_field", "dp", "dp_eos", "T"):
        out[key] = float(np.mean([s[key] for s in states]))
    dp = np.array([s["dp"] for s in states])
    _, e_time = asf.mean_with_error(dp) if dp.size > 1 else (0.0, 0.0)
    e_space = float(np.mean([s["dp_sem"] for s in states]))
    e_sys = float(np.mean([s["dp_sys"] for s in states]))
    e_time = e_time if np.isfinite(e_time) else 0.0
    out["dp_err"] = float(math.sqrt(e_time**2 + e_space**2 + e_sys**2))
    out["dp_err_parts"] = {"time": e_time, "particles": e_space, "bulk_radius": e_sys}
    out["dp_eos_err"] = float(asf.mean_with_error([s["dp_eos"] for s in states])[1]) \
        if dp.size > 1 else float("nan")
    out["n_drop"] = states[-1]["n_drop"]
    out["n_samples"] = len(states)
    return out


def formed_drop(case, n, t_form, cache=None, **overrides):
    """The drop of case ``case`` with [particles] n = ``n`` (a block edge,
    repeated per axis), formed at rest (any initial velocity of the case
    zeroed) to t_form.  With ``cache`` (a folder) the formed state is read
    from / written to a snapshot there named by a hash of the set-up
    (every libsph parameter and option, the initial positions, masses and
    temperatures, t_form), so the Laplace and oscillation validations form
    each drop once and a changed case never reuses a stale drop.  Returns
    (sim, seconds, path or None); the caller closes sim."""
    t0 = time.perf_counter()
    sim = load_case(case, **{"particles.n": [int(n)] * _case_dim(case)}, **overrides)
    try:
        sim.set_field("velocity", np.zeros((sim.n, sim.dim)))
    except BaseException:
        sim.close()
        raise
    sim, path = run_cached(sim, f"n{n}", t_form, cache)
    return sim, time.perf_counter() - t0, path


#: parameters that only exist for an option which is off at these values: left
#: out of the cache keys then, so that the runs cached before the option came
#: (the same physics) still match
OFF_KEYS = {"sdpd_seed": ("sdpd_kB", 0.0), "sdpd_kB": ("sdpd_kB", 0.0),
            # off, the serial run's bits (on: another order of an MPI run's sums)
            "halo_overlap": ("halo_overlap", "off")}


def setup_params(sim):
    """sim's parameters and options for a cache key: sim.params() without
    the OFF_KEYS whose option is off."""
    p = sim.params()
    return {k: v for k, v in p.items() if not (k in OFF_KEYS and p.get(OFF_KEYS[k][0]) ==
                                                OFF_KEYS[k][1])}


def run_cached(sim, tag, t_form, cache=None):
    """Run ``sim`` (set up; initialised or not) to t_form, or read the state
    it reaches there from the snapshot in ``cache`` (a folder or None) named
    ``formed_<dim>d_<tag>_<hash>.h5``, the hash over every libsph parameter
    and option, the positions, masses and temperatures and t_form (written
    after a run).  Closes ``sim`` on failure or when the cache has the
    state; returns (the simulation at t_form, path or None)."""
    import hashlib
    import json
    import pathlib
    from ..run.simulation import Simulation
    path = None
    try:
        if cache is not None:
            h = hashlib.sha1(json.dumps(setup_params(sim), sort_keys=True, default=str).encode())
            for f in ("position", "mass", "temperature"):
                h.update(np.ascontiguousarray(sim.field(f)).tobytes())
            h.update(f"{t_form:.9g}".encode())
            path = pathlib.Path(cache) / f"formed_{sim.dim}d_{tag}_{h.hexdigest()[:12]}.h5"
            if path.is_file():
                sim.close()
                return Simulation.read(path), path
        if not sim.initialised:
            sim.init()
        sim.run_until(t_form - 1e-9)
        if path is not None:
            path.parent.mkdir(parents=True, exist_ok=True)
            sim.write(path)
    except BaseException:
        sim.close()
        raise
    return sim, path


def _case_dim(case):
    from ..cases.case import read_case
    return int(read_case(case).unchecked("domain", "dim", 2))


def with_stress(sim):
    """Switch libsph's stress field on (option stress; it changes no
    result) and give it values at the current state: one rate evaluation
    there (set_field recomputes the rates), so a drop formed here and one
    read back from the cache continue the same way."""
    sim.set(stress="on")
    sim.set_field("velocity", sim.field("velocity"))
    return sim


def sample_static(sim, t_average, samples):
    """bulk_state at ``samples`` times over the next t_average (the drop's
    residual breathing averages out), the stress field on from the first
    (with_stress); returns (averaged state, samples)."""
    with_stress(sim)
    states = []
    ts = np.linspace(sim.time, sim.time + t_average, samples) if samples > 1 else [sim.time]
    for t in ts:
        if t > sim.time:
            sim.run_until(t - 1e-9)
        states.append(bulk_state(sim))
    return average_states(states), states


def oscillate(sim, state, mode, amplitude, t_run, n_samples=200, axis=None):
    """Add the n-mode potential flow (velocity.oscillation, surface radial
    speed ``amplitude`` on the axis) to a relaxed drop about its centre and
    radius, run t_run, and record the drop's axes: dict of arrays t (from
    the kick), amplitude (signed n = 2 amplitude eps R along ``axis``:
    x in 2D, z in 3D - the axes of velocity.oscillation), frame_axes
    (n, dim), principal (n, dim: longest first), deformation."""
    dim = sim.dim
    axis = (0 if dim == 2 else 2) if axis is None else axis
    pos = sim.field("position")
    v = velocity.oscillation(pos, mode, amplitude, centre=state["centre"], radius=state["R"])
    sim.set_field("velocity", sim.field("velocity") + v)
    t_kick = sim.time
    mass = sim.field("mass")

    def record():
        p = sim.field("position")
        ax, _ = asf.drop_axes(p, mass)
        return (sim.time - t_kick, asf.mode2_amplitude(p, mass, axis), asf.frame_axes(p, mass), ax)

    rows = [record()]
    for t in np.linspace(t_kick, t_kick + t_run, n_samples + 1)[1:]:
        sim.run_until(t - 1e-9)
        rows.append(record())
    t, a, fa, pa = zip(*rows)
    pa = np.array(pa)
    return {"t": np.array(t), "amplitude": np.array(a), "frame_axes": np.array(fa),
            "principal": pa, "deformation": asf.deformation(pa)}
