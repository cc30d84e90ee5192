"""From a case file to a Simulation ready to init: ``load_case``.

    sim = load_case("drop2d", eta=2.0, t_end=10)
    sim = load_case("cases/drop2d.toml", **{"physics.eta": 2.0})

Every libsph error while applying the case (a value out of range, an
unknown kernel) is re-raised with the file and line of the key prepended.
The keys a case is checked against come from libsph's key tables
(core.keys.lib_keys), without a simulation.
"""
import numpy as np

from ..cases.case import Case, peek, read_case
from ..cases.initial_density import initial_density
from ..cases.particles import particles
from ..cases.walls import wall_particles
from ..core import run_checks
from ..core.errors import CaseValueError, ParameterError, SphError
from ..core.keys import lib_keys
from ..core.tables import eos_info
from .ranks import block
from .simulation import Simulation


def _located(where, exc):
    """The same exception class with the location prepended (a value out of
    range: a CaseValueError, still a ParameterError)."""
    cls = CaseValueError if exc.status == "SPH_ERR_RANGE" and isinstance(exc, ParameterError) \
        else type(exc)
    return cls(exc.code, f"{where}: {exc.message}")


def load_case(name_or_path=None, comm=None, **overrides):
    """A Simulation built from a case file (by name or path; None = the
    default case), with overrides by key ("eta", "physics.eta", "kernel",
    ...).  Particles are added; call init() or run() next.  The Case is kept
    as ``sim.case``.  comm: an mpi4py communicator (an MPI build): the
    simulation is split over its processes, each adding its block of the
    case's particles (run.ranks.block), so they get a serial run's ids;
    every process of comm must call it alike."""
    case = read_case(name_or_path)
    setup = {}
    for what, table, key, aliases, default, kind in (
            ("dim", "domain", "dim", ("dim",), 2, "int"),
            ("kernel", "kernel", "name", ("kernel",), "hyperbolic", "str"),
            ("eos", "eos", "name", ("eos",), "vdw", "str")):
        value, where = peek(case, overrides, table, key, aliases, default)
        case.check_type(table, key, value, kind, where)
        setup[what] = (value, where)
    try:
        keys = lib_keys(setup["dim"][0], setup["kernel"][0], setup["eos"][0])
    except SphError as exc:
        code = exc.status
        where = {"SPH_ERR_DIM": setup["dim"][1], "SPH_ERR_UNKNOWN_KERNEL": setup["kernel"][1],
                 "SPH_ERR_UNKNOWN_EOS": setup["eos"][1]}.get(code, str(case.path))
        raise _located(where, exc) from None
    case.validate(keys)
    for key, value in overrides.items():
        case.override(key, value, keys)
    run_checks.run_table(case)
    return build(case, keys, comm)


def case_walls(case, sim):
    """(pos, vel, mass, temperature) of the case's [walls] table, or None
    (cases/walls.py); dx, mass and temperature default to the fluid's."""
    if not case.tables.get("walls"):
        return None
    h = sim.get("h")
    H = sim.get("H") or 2.0 * h
    cohesive = eos_info(sim.eos)["cohesive"]
    mass = case.get("particles", "mass", 1.0)
    temperature = case.get("particles", "temperature", 1.0)
    return wall_particles(case, sim.dim, h, H, cohesive, mass, temperature,
                          case.get("particles", "dx", 1.0))


def add_case_walls(case, sim, walls, lo, hi):
    """Add wall particles lo..hi of ``walls`` (case_walls: the case's
    [walls] table; None: none)."""
    if walls is None:
        return
    pos, vel, mass, temperature = walls
    try:
        sim.add_walls(pos[lo:hi], None if vel is None else _share(vel, lo, hi),
                      mass=_share(mass, lo, hi), temperature=_share(temperature, lo, hi))
    except SphError as exc:
        raise _located(case.where("walls"), exc) from None


def build(case: Case, keys, comm=None):
    """The Simulation for a validated case (comm: split over its processes)."""
    dim = case.get("domain", "dim", 2)
    sim = Simulation(dim, kernel=case.get("kernel", "name", "hyperbolic"),
                     eos=case.get("eos", "name", "vdw"), comm=comm)
    try:
        params, options, _ = keys
        for table, values in case.tables.items():
            for key, value in values.items():
                if key in params or key in options:
                    try:
                        sim.set(**{key: value})
                    except SphError as exc:
                        raise _located(case.where(table, key), exc) from None
        run_checks.smoothing_lengths(case, sim, eos_info(sim.eos)["cohesive"])
        pos, vel, mass, temperature = particles(case, dim)
        run_checks.particles_exist(case, pos)
        walls = case_walls(case, sim)
        n, nw = len(pos), 0 if walls is None else len(walls[0])
        # each process a block of the fluid particles followed by the wall
        # particles (the serial order, so the ids are the serial run's)
        lo, hi = block(n + nw, comm)
        lo, hi, wlo, whi = min(lo, n), min(hi, n), max(lo - n, 0), max(hi - n, 0)
        try:
            sim.add_particles(pos[lo:hi], _share(vel, lo, hi), mass=_share(mass, lo, hi),
                              temperature=_share(temperature, lo, hi))
        except SphError as exc:
            raise _located(case.where("particles"), exc) from None
        add_case_walls(case, sim, walls, wlo, whi)
        # a prescribed start (e.g. rho0 at a free surface, where the
        # summation at init would give a kernel-deficient density, or the
        # lattice's density below a summation near 1/b)
        rho0 = initial_density(case, dim, mass)
        if rho0 is not None:
            try:
                sim.set_field("density", _share(rho0, lo, hi))
            except SphError as exc:
                raise _located(case.where("particles", "initial_density"), exc) from None
    except BaseException:
        sim.close()
        raise
    sim.case = case
    return sim


def _share(values, lo, hi):
    """Particles lo..hi of a per-particle array (a scalar: itself)."""
    a = np.asarray(values)
    return values if a.ndim == 0 else a[lo:hi]
