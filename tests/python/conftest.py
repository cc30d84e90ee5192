"""Shared fixtures: the repository root and a small drop simulation."""
import os
import pathlib

import numpy as np
import pytest

ROOT = pathlib.Path(os.environ.get("SPH_SOURCE_ROOT",
                                   pathlib.Path(__file__).resolve().parents[2]))

#: the fuzz targets and their inputs (tests/fuzz)
FUZZ = ROOT / "tests" / "fuzz"


def fuzz_inputs(kind):
    """The corpus and crash files of a fuzz target (kind "case", "cli"),
    sorted: what tests/python/test_fuzz_*.py replay."""
    return sorted(p for where in ("corpus", "crashes")
                  for p in (FUZZ / where / kind).glob("*") if p.is_file())


def fuzz_target(name):
    """The fuzz target module tests/fuzz/NAME.py, loaded from its file."""
    import importlib.util
    spec = importlib.util.spec_from_file_location(name, FUZZ / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


# drop2d's physics on a smaller block (docs/cases.md §3.1 starting point)
DROP_PARAMS = dict(h=1.0, H=2.0, eta=1.0, zeta=0.1, kappa=5.0, dt=0.01,
                   thermostat="scaling", thermostat_T=0.2, thermostat_tau=5.0)


@pytest.fixture
def root():
    return ROOT


def make_drop(n=8, dim=2, **params):
    import pysph_front as sph
    sim = sph.Simulation(dim, kernel="hyperbolic", eos="vdw", **{**DROP_PARAMS, **params})
    pos = sph.shapes.block([n] * dim, dx=1.0)
    sim.add_particles(pos, mass=1.0, temperature=0.2)
    return sim


@pytest.fixture
def drop():
    """An initialised 8 x 8 drop2d-like simulation."""
    sim = make_drop()
    sim.init()
    yield sim
    sim.close()


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
