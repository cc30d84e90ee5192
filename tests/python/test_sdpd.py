"""SDPD thermal fluctuations (parameter sdpd_kB; physics/terms/sdpd_noise.h,
docs/method.md §9.6; issue 15): the pair noise matched to the Morris
friction by the fluctuation-dissipation theorem.

In a periodic ideal-gas block started at rest (no cohesion):
- the kinetic temperature m <|u - u_mean|^2> / (d k_B) reaches the
  thermodynamic T of the particles (the EOS's, from e) within 5% - an
  amplitude off by a factor sqrt(2) would give 2 T, by 2 gives 4 T -
  without and with heat conduction;
- with heat conduction the random heat flux gives each particle's T the
  canonical variance k_B T^2 / (m c_v) within 10% (without the random heat
  it is 0.07 of that; an amplitude off by sqrt(2) gives 0.5 or 2);
- total momentum stays at round-off (each pair's random force is
  antisymmetric), with either summation order;
- total energy stays within a small part of the kinetic energy the noise
  feeds in (without the Ito term it would grow by all of it);
- the noise is a function of (seed, step, the pair's ids): with option
  deterministic the same bits at 1 and 2 threads, and a run continued from
  a snapshot is the uninterrupted run bit for bit; another seed, another run;
- sdpd_kB = 0 is off (any seed: the same bits as without the key), and the
  option is refused without the Morris friction, naming the key.
"""
import numpy as np
import pytest

from pysph_front import Simulation
from pysph_front.core.errors import SphError

KB = 0.01
T0 = 1.0


def block(n=16, dt=0.005, threads=1, **params):
    """A periodic n x n ideal gas at rest at T0, the Morris viscosity and the
    noise (sdpd_kB = KB unless given), fixed step dt."""
    g = np.arange(n) + 0.5
    pos = np.stack([c.ravel() for c in np.meshgrid(g, g, indexing="ij")], axis=1)
    p = {"h": 1.3, "eta": 0.5, "dt": dt, "viscosity": "morris", "sdpd_kB": KB,
         "threads": threads, "periodic": "xy", "box_min_x": 0.0, "box_max_x": float(n),
         "box_min_y": 0.0, "box_max_y": float(n), **params}
    p = {k: v for k, v in p.items() if v is not None}
    sim = Simulation(2, kernel="quintic_spline", eos="ideal_gas", **p)
    sim.add_particles(pos, np.zeros_like(pos), mass=1.0, temperature=T0)
    sim.init()
    return sim


def kinetic(sim):
    v = sim.field("velocity")
    return 0.5 * float(np.sum(sim.field("mass") * np.sum(v**2, axis=1)))


def energy(sim):
    return kinetic(sim) + float(np.sum(sim.field("mass") * sim.field("internal_energy")))


def momentum(sim):
    return np.sum(sim.field("mass")[:, None] * sim.field("velocity"), axis=0)


CV = 2.5  # the ideal gas's c_v = k / (gamma - 1)


@pytest.mark.parametrize("kappa", [0.0, 1.0])
def test_kinetic_temperature_is_the_thermodynamic_one(kappa):
    with block(kappa=kappa) as sim:
        sim.step(600)  # t = 3: the velocities relax in ~0.5
        tk, tt, var = [], [], []
        for _ in range(40):
            sim.step(50)
            v = sim.field("velocity")
            m = sim.field("mass")
            dv = v - np.average(v, axis=0, weights=m)
            # the mean velocity takes d of the N d degrees of freedom
            tk.append(np.sum(m * np.sum(dv**2, axis=1)) / ((sim.n - 1) * 2 * KB))
            T = sim.field("temperature")
            tt.append(float(np.mean(T)))
            var.append(float(np.var(T)) * CV / (KB * np.mean(T) ** 2))
        ratio = np.mean(tk) / np.mean(tt)
        # measured: 0.988 (kappa 0), 0.981 (kappa 1)
        assert abs(ratio - 1.0) < 0.05, ratio
        if kappa > 0:  # measured: 1.002
            assert abs(np.mean(var) - 1.0) < 0.1, np.mean(var)


@pytest.mark.parametrize("deterministic", [False, True])
def test_momentum_at_round_off(deterministic):
    with block(n=12, deterministic=deterministic) as sim:
        sim.step(400)
        assert kinetic(sim) > 0.3 * sim.n * KB * T0  # the noise acts
        assert np.abs(momentum(sim)).max() < 1e-12


def test_energy_conserved_but_for_the_integrator():
    with block() as sim:
        e0 = energy(sim)
        sim.step(1000)
        k = kinetic(sim)
        assert k > 0.5 * sim.n * KB * T0
        # measured: 0.08 k at dt = 0.005, t = 5 (first order in dt)
        assert abs(energy(sim) - e0) < 0.25 * k, (energy(sim) - e0, k)


def fields(sim):
    order = np.argsort(sim.field("id"))
    return {f: np.asarray(sim.field(f))[order] for f in ("position", "velocity",
                                                           "internal_energy")}


def same(a, b):
    return all(a[f].tobytes() == b[f].tobytes() for f in a)


def test_stream_independent_of_threads_and_continued_by_a_restart(tmp_path):
    with block(n=12, threads=1, deterministic=True) as sim:
        sim.step(40)
        path = tmp_path / "s.h5"
        sim.write(str(path))
        sim.step(40)
        one = fields(sim)
    with block(n=12, threads=2, deterministic=True) as sim:
        sim.step(80)
        assert same(one, fields(sim))
    with Simulation.read(str(path)) as sim:
        assert sim.get("sdpd_kB") == KB
        sim.step(40)
        assert same(one, fields(sim))
    with block(n=12, threads=1, deterministic=True, sdpd_seed=1) as sim:
        sim.step(80)
        assert not same(one, fields(sim))


def test_zero_is_off_whatever_the_seed():
    base = {"sdpd_kB": 0.0}
    with block(n=12, **base) as sim:
        sim.step(20)
        off = fields(sim)
    with block(n=12, sdpd_seed=7, **base) as sim:
        sim.step(20)
        assert same(off, fields(sim))
    with block(n=12, viscosity="morris", eta=0.5, sdpd_kB=None) as sim:  # no key at all
        sim.step(20)
        assert same(off, fields(sim))


def test_refused_without_the_morris_friction():
    with pytest.raises(SphError, match="'sdpd_kB'.*'viscosity' = 'morris'"):
        block(n=8, viscosity="stress")
    with pytest.raises(SphError, match="'sdpd_kB'.*eta"):
        block(n=8, eta=0.0)
    with pytest.raises(SphError, match="sdpd_kB"):
        block(n=8, sdpd_kB=-1.0)
    with pytest.raises(SphError, match="'sdpd_kB'.*'heat_flux' = 'single_step'"):
        block(n=8, kappa=1.0, heat_flux="two_step")
    with block(n=8) as sim:  # set after init: refused at the next step
        sim.set(viscosity="stress")
        with pytest.raises(SphError, match="'sdpd_kB'"):
            sim.step(1)
