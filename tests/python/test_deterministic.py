"""Option deterministic from Python and case files (docs/method.md §7.6):
``deterministic = true`` in [physics] (a TOML bool, or "on"), the same bits
at 1 and 2 threads (also with wall particles), and the refusal of
per-particle h as an exception naming both options.
The bit-identity across MPI process counts is the mpi suite's
(tests/mpi/test_mpi.c, mode deterministic)."""
import numpy as np
import pytest

from pysph_front import Simulation
from pysph_front.core.errors import SphError
from pysph_front.run.load import load_case

FIELDS = ("position", "velocity", "density", "temperature", "acceleration", "energy_rate")


def drop2d(threads, case="drop2d", **over):
    """drop2d (20 x 20; or another case) for 10 steps: its fields in id order."""
    sim = load_case(case, **over)
    with sim:
        sim.set(threads=threads)
        sim.init()
        sim.step(10)
        order = np.argsort(sim.field("id"))
        return sim.get("deterministic"), {f: np.asarray(sim.field(f))[order] for f in FIELDS}


def test_case_key_takes_a_toml_bool_and_fixes_the_bits():
    mode, one = drop2d(1, **{"physics.deterministic": True})
    assert mode == "on"
    _, two = drop2d(2, **{"physics.deterministic": "on"})
    for f in FIELDS:
        assert one[f].tobytes() == two[f].tobytes(), f
    mode, off = drop2d(1, **{"physics.deterministic": False})
    assert mode == "off"
    for f in FIELDS:  # the same physics, summed in another order
        scale = max(np.abs(off[f]).max(), 1e-8)
        assert np.abs(one[f] - off[f]).max() <= 1e-12 * scale, f


def test_default_is_off_and_set_maps_bools():
    with Simulation(2) as sim:
        assert sim.get("deterministic") == "off"
        sim.set(deterministic=True)
        assert sim.get("deterministic") == "on"
        sim.option("deterministic", False)
        assert sim.get("deterministic") == "off"
        with pytest.raises(SphError, match="off, on"):
            sim.set(deterministic="yes")


def test_refused_with_per_particle_h():
    pos = np.stack(np.meshgrid(np.arange(6.0), np.arange(6.0)), -1).reshape(-1, 2)
    with Simulation(2, h=1.0, density="summation", smoothing="per_particle",
                    deterministic=True) as sim:
        sim.add_particles(pos, temperature=0.3)
        with pytest.raises(SphError, match="'deterministic'.*'smoothing'"):
            sim.init()


def test_walls_the_same_bits_at_1_and_2_threads():
    # 1 103 particles: 2 threads run (SPH_MIN_PARTICLES_PER_THREAD is 500)
    small = {"particles.radius": 10.0, "walls.extent": [31.0]}
    _, one = drop2d(1, "drop_on_wall2d", **small, **{"physics.deterministic": True})
    _, two = drop2d(2, "drop_on_wall2d", **small, **{"physics.deterministic": True})
    _, off = drop2d(1, "drop_on_wall2d", **small)
    for f in FIELDS:
        assert one[f].tobytes() == two[f].tobytes(), f
        scale = max(np.abs(off[f]).max(), 1e-8)
        assert np.abs(one[f] - off[f]).max() <= 1e-12 * scale, f
