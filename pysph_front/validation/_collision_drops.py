"""What the collision validation (collision) and the Laplace validation's
drops at the collision settings (laplace.measure_collision) share: how a
collision case's drop is made and relaxed, and where the Laplace
measurement at those settings is found.  Both import it, so neither
imports the other.  A private module (discover() skips names starting
with _).
"""
import numpy as np

from ..cases import shapes
from ..run.load import load_case
from ..run.simulation import Simulation

#: relaxation of the single drop: scaling thermostat to the case T, this tau
RELAX_TAU = 1.0
#: the collision case whose drops the Laplace validation measures at the
#: collision settings
COLLISION_CASE = "collision_headon"
#: the Laplace validation's result file (in its folder of the report) and
#: the entry of the drops at the collision settings (next to the
#: dimensions' "2", "3")
RESULT_FILE = "laplace_{mode}.json"
COLLISION_KEY = "2_collision"
#: sigma (value, error) measured so in the full report: what the collision
#: validation uses when the report has not run the Laplace validation first
#: (None: no full report has measured it)
SIGMA_2D_COLLISION = (1.846, 0.038)      # report/ (full): R = 6.0-20.2, 7 drops


def case_spec(name, **overrides):
    """What a collision case file says: dict with dim, kernel, eos, physics
    (the libsph keys), the [particles] values, t_end, and the lattice start
    (positions, labels) as the file builds it."""
    with load_case(name, **overrides) as sim:
        case = sim.case
        keys = set(sim.param_keys()) | set(sim.option_keys())
        physics = {k: v for values in case.tables.values() for k, v in values.items()
                   if k in keys}
        p = case.tables["particles"]
        if p.get("shape") != "two_drops" or p.get("velocity") != "approaching":
            raise ValueError(f"{name}: a collision case needs shape = 'two_drops' and "
                             "velocity = 'approaching'")
        if physics.get("thermostat", "none") != "none":
            raise ValueError(f"{name}: the collision runs without thermostat")
        n = sim.n
        dx = p.get("dx", 1.0)
        return {"name": case.name, "dim": sim.dim, "kernel": sim.kernel, "eos": sim.eos,
                "physics": physics, "radius": p["radius"], "dx": dx,
                "lattice": p.get("lattice"), "gap": p.get("gap", 2 * dx),
                "offset": p.get("offset", 0.0), "speed": p["speed"],
                "mass": p.get("mass", 1.0), "temperature": p["temperature"],
                "t_end": case.get("run", "t_end"),
                "lattice_pos": sim.field("position"),
                "lattice_labels": np.repeat([0, 1], n // 2)}


def relaxing_simulation(spec):
    """The Simulation that relaxes one drop of the case: a lattice disc of
    the case's radius, dx and lattice with the case's physics and a scaling
    thermostat to the case temperature (tau = RELAX_TAU), initialised at
    t = 0 (the caller runs and closes it).  The Laplace validation's drops
    at the collision settings are made by it too."""
    pos = shapes.ball(spec["dim"], spec["radius"], spec["dx"], spec["lattice"])
    phys = {**spec["physics"], "thermostat": "scaling", "thermostat_T": spec["temperature"],
            "thermostat_tau": RELAX_TAU, "thermostat_every": 1}
    sim = Simulation(spec["dim"], kernel=spec["kernel"], eos=spec["eos"], **phys)
    try:
        sim.add_particles(pos, mass=spec["mass"], temperature=spec["temperature"])
        sim.init()
    except BaseException:
        sim.close()
        raise
    return sim
