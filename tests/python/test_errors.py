"""Every failure is a specific SphError with a helpful message, and the
simulation stays usable afterwards."""
import numpy as np
import pytest

import pysph_front as sph
from pysph_front.core.errors import STATUS
from conftest import make_drop


def still_usable(sim):
    """The sim takes valid particles (if not initialised), inits and steps."""
    if not sim.initialised:
        sim.add_particles(sph.shapes.block([4, 4], centre=[50.0, 50.0]), temperature=0.2)
        sim.init()
    before = sim.step_count
    sim.step(2)
    assert sim.step_count == before + 2


@pytest.fixture
def fresh():
    sim = sph.Simulation(2, h=1.0, H=2.0, dt=0.01)
    yield sim
    sim.close()


def test_error_carries_code_and_libsph_message(fresh):
    with pytest.raises(sph.ParameterError) as info:
        fresh.set(h=-1.0)
    e = info.value
    assert e.code == STATUS["SPH_ERR_RANGE"] == 4 and e.status == "SPH_ERR_RANGE"
    assert "'h'" in e.message and "-1" in e.message
    assert isinstance(e, sph.SphError) and isinstance(e, ValueError)
    assert fresh.get("h") == 1.0              # unchanged
    still_usable(fresh)


@pytest.mark.parametrize("bad,match", [
    (np.zeros((4, 2), dtype=complex), "real numeric"),
    (np.array([["a", "b"]]), "real numeric"),
    (np.array([[0, 0]], dtype=object), "real numeric"),
    (np.zeros((4, 2), dtype=bool), "real numeric"),
    (np.zeros((4, 3)), r"shape \(n, 2\)"),
    (np.zeros(4), r"shape \(n, 2\)"),
    (np.zeros((2, 2, 2)), r"shape \(n, 2\)"),
    ([[0.0, 0.0], [1.0]], "not a regular array"),
])
def test_bad_positions(fresh, bad, match):
    with pytest.raises(sph.ParticleError, match=match):
        fresh.add_particles(bad, temperature=0.2)
    assert fresh.n == 0
    still_usable(fresh)


def test_bad_companions(fresh):
    pos = sph.shapes.block([3, 3])
    cases = [dict(vel=np.zeros((8, 2))), dict(vel=np.zeros((9, 3))),
             dict(mass=np.ones(8)), dict(mass=np.ones((9, 1))),
             dict(temperature=np.full(10, 0.2)), dict(temperature=None),
             dict(mass=np.ones(9, dtype=complex))]
    for kw in cases:
        kw.setdefault("temperature", 0.2)
        with pytest.raises(sph.ParticleError):
            fresh.add_particles(pos, **kw)
        assert fresh.n == 0, kw
    still_usable(fresh)


def test_non_finite_and_non_positive_rejected_by_libsph(fresh):
    pos = sph.shapes.block([3, 3])
    bad = pos.copy()
    bad[4, 1] = np.nan
    for kw in (dict(pos=bad), dict(pos=pos, mass=-1.0), dict(pos=pos, temperature=0.0),
               dict(pos=pos, vel=np.full((9, 2), np.inf))):
        kw.setdefault("temperature", 0.2)
        with pytest.raises(sph.ParticleError) as info:
            fresh.add_particles(**kw)
        assert info.value.code == STATUS["SPH_ERR_PARTICLES"] and info.value.message
        assert fresh.n == 0
    still_usable(fresh)


def test_coincident_rejected_at_add(fresh):
    with pytest.raises(sph.ParticleError, match="coincide"):
        fresh.add_particles([[0.0, 0.0], [0.0, 0.0]], temperature=0.2)
    assert fresh.n == 0


def test_coincident_with_earlier_batch_rejected(fresh):
    fresh.add_particles([[0.0, 0.0], [1.0, 0.0]], temperature=0.2)
    with pytest.raises(sph.ParticleError, match="particles 1 and 2 coincide"):
        fresh.add_particles([[1.0, 0.0]], temperature=0.2)
    assert fresh.n == 2          # the earlier particles are kept, still usable
    fresh.set(h=1.0)
    fresh.init()


@pytest.mark.parametrize("kw,cls,code,words", [
    (dict(kernel="gauss"), sph.ParameterError, "SPH_ERR_UNKNOWN_KERNEL", ["hyperbolic", "lucy"]),
    (dict(eos="redlich"), sph.ParameterError, "SPH_ERR_UNKNOWN_EOS", ["vdw", "ideal_gas"]),
    (dict(etaa=1.0), sph.ParameterError, "SPH_ERR_UNKNOWN_KEY", ["eta", "kappa"]),
    (dict(densityy="summation"), sph.ParameterError, "SPH_ERR_UNKNOWN_KEY", ["density"]),
    (dict(density="sumation"), sph.ParameterError, "SPH_ERR_OPTION", ["summation", "continuity"]),
    (dict(eta=-1.0), sph.ParameterError, "SPH_ERR_RANGE", ["eta"]),
    (dict(eta=True), sph.ParameterError, "SPH_ERR_RANGE", ["number"]),
    (dict(eta=[1.0]), sph.ParameterError, "SPH_ERR_RANGE", ["number"]),
])
def test_bad_configuration(fresh, kw, cls, code, words):
    with pytest.raises(cls) as info:
        fresh.set(**kw)
    assert info.value.status == code
    for w in words:
        assert w in str(info.value), (w, str(info.value))
    assert fresh.kernel == "hyperbolic" and fresh.eos == "vdw"
    still_usable(fresh)


def test_bad_constructor():
    for kw in (dict(dim=4), dict(dim=0), dict(dim=2.0), dict(dim=2, kernel="nope"),
               dict(dim=2, h=-2.0)):
        with pytest.raises(sph.ParameterError):
            sph.Simulation(**kw)
    with pytest.raises(sph.ParameterError, match="unknown option 'colour'"):
        sph.Simulation(2).option("colour", "red")


def test_state_errors():
    with make_drop() as sim:
        with pytest.raises(sph.StateError):
            sim.step(1)                           # before init
        sim.init()
        with pytest.raises(sph.StateError, match=r"add_particles\(\): not allowed after init\(\)"):
            sim.add_particles([[100.0, 100.0]], temperature=0.2)
        with pytest.raises(sph.StateError, match="fixed"):
            sim.set(h=1.2)
        with pytest.raises(sph.ParameterError):
            sim.step(-1)
        with pytest.raises(sph.ParameterError, match="unknown field 'rho'.*density"):
            sim.field("rho")
        with pytest.raises(sph.ParameterError, match="cannot be set"):
            sim.set_field("density", np.ones(sim.n))
        with pytest.raises(sph.ParticleError):
            sim.set_field("velocity", np.ones((3, 2)))
        sim.set(eta=0.5)                          # allowed after init
        still_usable(sim)


def test_snapshot_errors(tmp_path, drop):
    with pytest.raises(sph.SnapshotIOError, match="No such file") as info:
        sph.Simulation.read(tmp_path / "missing.h5")
    assert info.value.status == "SPH_ERR_IO" and isinstance(info.value, OSError)
    junk = tmp_path / "junk.h5"
    junk.write_text("not hdf5")
    with pytest.raises(sph.SnapshotIOError) as info:
        sph.Simulation.read(junk)
    assert info.value.status == "SPH_ERR_FORMAT"
    with pytest.raises(sph.SnapshotIOError, match="x.h5"):
        drop.write(tmp_path / "no" / "such" / "x.h5")
    still_usable(drop)


def test_snapshot_read_rejects_an_hdf5_file_that_is_no_snapshot(tmp_path):
    h5py = pytest.importorskip("h5py")      # a test dependency (tools/run_tests.sh)
    with h5py.File(tmp_path / "other.h5", "w") as f:
        f["x"] = np.arange(3)
    with pytest.raises(sph.SnapshotIOError):
        sph.Simulation.read(tmp_path / "other.h5")


def test_kernel_w_errors():
    with pytest.raises(sph.ParameterError, match="hyperbolic"):
        sph.kernel_w("nope", 2, [0.5], 1.0)
    with pytest.raises(sph.ParameterError):
        sph.kernel_w("hyperbolic", 4, [0.5], 1.0)
    with pytest.raises(sph.ParameterError):
        sph.kernel_w("hyperbolic", 2, [0.5], 0.0)
    with pytest.raises(sph.ParameterError, match="vdw"):
        sph.eos_info("nope")


def test_run_arguments(drop):
    with pytest.raises(sph.ParameterError, match="exactly one"):
        drop.run(t_end=1.0, steps=10, progress=False, report=False)
    with pytest.raises(sph.ParameterError, match="exactly one"):
        drop.run(progress=False, report=False)
    with pytest.raises(sph.ParameterError):
        drop.run(steps=-3, progress=False, report=False)
    still_usable(drop)


def test_unstable_run_keeps_last_good_state(tmp_path):
    """A run that blows up raises UnstableError after writing its outputs,
    and the simulation can go on with other parameters."""
    with make_drop(dt=0.5, thermostat="none") as sim:     # absurd step
        with pytest.raises(sph.UnstableError) as info:
            sim.run(steps=200, out=tmp_path, progress=False, report=False, plots=False)
        assert "last good state" in info.value.message
        assert sim.step_count == 2
        assert (tmp_path / "summary.json").exists()
        assert list(tmp_path.glob("snapshot_*.h5"))
        good = sim.fields()
        assert all(np.all(np.isfinite(v)) for v in good.values())
        sim.set(dt=0.001)
        sim.step(1)
