"""Large drops cut from a lattice in the state of a formed drop's interior,
for the oscillation validation's Rayleigh rows at R ~ 30-40 (issue 15).  A
private module (discover() skips names starting with _).

Why not formed blocks at these sizes: a 70 x 70 or 90 x 90 block contracted
into a drop (R ~ 29, 38) is not settled by t = 150 (its bulk pressure varies
across the core), and the same block formed twice gives bulk pressures that
differ beyond their errors (about 0.01 of frozen stress in the cores).  The
formed drops' interiors are square lattices contracted to the liquid's
spacing (shear_modulus: bond order |psi_4| ~ 0.84), so the start here is that
lattice directly: a disc of a square lattice at the interior's
nearest-neighbour spacing, its density field preset to the interior's mean
(the continuity density a formed drop carries, 5% above its number density)
and T set to the interior's, the lattice axes along the mode's axes (as a
formed square block's are), relaxed alone with the case's thermostat.
Measured at R = 15 (relaxed to t = 150, then 20 at rest): the bulk pressure
within 0.2, 0.35, 0.5, 0.65 R the same within 2.1%, R steady to 7e-7.  The
periodic block of shear_modulus.shear_wave in the same state (spacing,
mass, density field, T) gives the moduli the disc's n = 2 mode sees: the
stretch along the lattice axes is C' = (C11 - C12)/2.

``settled_disc`` relaxes (or reads from the cache) and measures how settled
the drop is before the kick: the bulk pressure at several core radii and the
radius drift over a window after the relaxation.
"""
import math

import numpy as np

from ..analysis import surface as asf
from ..cases import shapes
from ..run.load import load_case
from ..run.simulation import Simulation
from ._surface import bulk_state, run_cached, with_stress

#: the core radii (fractions of R) where the bulk pressure is compared
CORE_RADII = (0.2, 0.35, 0.5, 0.65)
#: settled: the bulk pressure the same at CORE_RADII within this fraction of
#: dp, and R constant to this fraction over the window after the relaxation
PRESSURE_UNIFORM = 0.05
RADIUS_STEADY = 1e-3


def disc_start(case, dim, radius, state):
    """A Simulation (not initialised) of a lattice disc / ball of ``radius``
    with the physics of ``case`` (its particles ignored): the lattice
    state['lattice'] (default square / cubic) at state['spacing'], mass
    state['mass'] (default the case's), the density field preset to
    state['rho_field'], T = state['T']."""
    with load_case(case, **{"particles.n": [2] * dim}) as ref:
        params = {k: v for k, v in ref.params().items()
                  if not k.startswith("box_") and not (isinstance(v, float) and math.isnan(v))}
        kernel, eos, mass = ref.kernel, ref.eos, float(ref.field("mass")[0])
    pos = shapes.ball(dim, radius, state["spacing"], state.get("lattice"))
    sim = Simulation(dim, kernel=kernel, eos=eos, **params)
    try:
        sim.add_particles(pos, mass=state.get("mass", mass), temperature=state["T"])
        sim.set_field("density", np.full(len(pos), state["rho_field"]))
    except BaseException:
        sim.close()
        raise
    return sim


def core_pressures(sim, st):
    """The mechanical bulk pressure within each of CORE_RADII x R (libsph's
    stress field; with_stress first)."""
    mass = sim.field("mass")
    w = asf.stress_virials(sim.field("stress"), mass, sim.field("density"), sim.dim)
    vol = mass / sim.field("density_long")
    return [float(asf.bulk_virial_pressure(sim.field("position"), None, vol, f * st["R"],
                                           st["centre"], mass, virials=w)["pressure"])
            for f in CORE_RADII]


def relax_stages(t_relax):
    """t_relax (a time, or increasing times) as a list of stage end times."""
    stages = [float(t) for t in (t_relax if isinstance(t_relax, (tuple, list)) else [t_relax])]
    if any(b <= a for a, b in zip(stages, stages[1:])):
        raise ValueError(f"t_relax stages must increase, got {stages}")
    return stages


def relaxed_disc(case, dim, radius, state, t_relax, cache=None):
    """The disc of disc_start relaxed to t_relax, a time or increasing
    times: each stage continues the one before and is its own entry of
    ``cache`` (its key hashes the state it starts from), so a disc relaxed
    further than before reuses the shorter relaxation instead of repeating
    it.  Returns (sim, the last stage's path or None)."""
    stages = relax_stages(t_relax)
    sim = disc_start(case, dim, radius, state)
    sim, path = run_cached(sim, f"disc{radius:g}", stages[0], cache)
    for t in stages[1:]:
        sim, path = run_cached(sim, f"disc{radius:g}_to{t:g}", t, cache)
    return sim, path


def settled_disc(case, dim, radius, state, t_relax, t_window, cache=None):
    """The disc of relaxed_disc relaxed to t_relax (a time or stages; read
    from ``cache`` where it has them), then followed over t_window at rest:
    (sim at the window's end, bulk state there, settledness dict, the
    start's name for the record cache).  Settledness: the core pressures at
    the window's end, their spread (max - min) / dp, the radius drift
    |R(end) - R(start)| / R, the kinetic energy per particle, and settled
    (both below their bounds)."""
    sim, path = relaxed_disc(case, dim, radius, state, t_relax, cache)
    t_relax = relax_stages(t_relax)[-1]
    try:
        with_stress(sim)
        st0 = bulk_state(sim)
        sim.run_until(sim.time + t_window - 1e-9)
        st = bulk_state(sim)
        p = core_pressures(sim, st)
        ke = float(0.5 * np.sum(sim.field("mass")[:, None] * sim.field("velocity") ** 2)) / sim.n
    except BaseException:
        sim.close()
        raise
    spread = (max(p) - min(p)) / abs(st["dp"]) if st["dp"] else math.inf
    drift = abs(st["R"] - st0["R"]) / st["R"]
    settle = {"core_radii": list(CORE_RADII), "core_pressures": p, "pressure_spread": spread,
              "radius_drift": drift, "kinetic_per_particle": ke, "t_relax": t_relax,
              "t_window": t_window, "dp": st["dp"], "sigma_of_drop": st["dp"] * st["R"] / (dim - 1),
              "settled": bool(spread <= PRESSURE_UNIFORM and drift <= RADIUS_STEADY)}
    name = f"{path.name if path is not None else f'disc{radius:g}'} window {t_window:g}"
    return sim, st, settle, name
