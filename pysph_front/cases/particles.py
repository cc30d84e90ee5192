"""The particles of a case's [particles] table: ``particles(case, dim)``
gives (pos, vel, mass, temperature) from the shape (shapes, lattice), the
velocity field (velocity), the temperature profile (profiles) or a particle
file (particle_files), and rejects every key the chosen shape, velocity and
profile do not use.

    pos, vel, mass, temperature = particles(read_case("drop2d").validate(keys), 2)
"""
import pathlib

import numpy as np

from ..core import run_checks
from ..core.errors import STATUS, CaseError, CaseKeyError, SphError
from . import lattice as _lattice
from . import particle_files, profiles, shapes, velocity

# which [particles] keys each shape / velocity field uses
COMMON = {"lattice", "shape", "dx", "centre", "mass", "temperature", "velocity",
          "temperature_profile", "initial_density"}
SHAPE_KEYS = {"block": {"n"}, "ball": {"radius"}, "two_drops": {"radius", "gap", "offset"},
              "shock_tube": {"extent", "dx_right", "interface", "width"},
              "file": {"file", "dataset"}}
SHAPE_ALIASES = {"disc": "ball", "sphere": "ball", "segment": "ball"}
VELOCITY_KEYS = {"rest": set(), "uniform": {"u"}, "oscillation": {"mode", "amplitude"},
                 "approaching": {"speed"}, "linear": {"gradient"},
                 "taylor_green": {"speed", "wavelength"}}
TEMPERATURE_KEYS = {"uniform": set(), "step": {"temperature_right", "interface"},
                    "gaussian": {"temperature_amplitude", "temperature_width"}}


def _need(case, key, why):
    if not case.has("particles", key):
        raise CaseKeyError(STATUS["SPH_ERR_UNKNOWN_KEY"],
                           f"{case.where('particles')}: [particles] needs '{key}' ({why})")
    return case.get("particles", key)


def _choice(case, key, default, choices):
    value = case.get("particles", key, default)
    if value not in choices:
        raise CaseError(STATUS["SPH_ERR_OPTION"],
                        f"{case.where('particles', key)}: [particles] {key} = {value!r}; "
                        f"choices: {', '.join(choices)}")
    return value


def particles(case, dim):
    """(pos, vel, mass, temperature) of the case's [particles] table."""
    shape = _choice(case, "shape", "block", [*SHAPE_KEYS, *SHAPE_ALIASES])
    shape = SHAPE_ALIASES.get(shape, shape)
    vel_kind = _choice(case, "velocity", "rest", list(VELOCITY_KEYS))
    t_kind = _choice(case, "temperature_profile", "uniform", list(TEMPERATURE_KEYS))
    used = COMMON | SHAPE_KEYS[shape] | VELOCITY_KEYS[vel_kind] | TEMPERATURE_KEYS[t_kind]
    if shape == "file":    # no lattice; centre only for the fields that take one
        used -= {"lattice", "dx"}
        if vel_kind != "linear" and t_kind != "gaussian":
            used.discard("centre")
    for key in case.tables["particles"]:
        if key not in used:
            raise CaseKeyError(
                STATUS["SPH_ERR_UNKNOWN_KEY"],
                f"{case.where('particles', key)}: [particles] {key} is not used with "
                f"shape = '{shape}', velocity = '{vel_kind}' and temperature_profile = "
                f"'{t_kind}' (used: {', '.join(sorted(used))})")
    kind = case.get("particles", "lattice", _lattice.DEFAULT.get(dim))
    dx = case.get("particles", "dx", 1.0)
    centre = case.get("particles", "centre")
    # read first: its errors are CaseErrors already (a ValueError below is not)
    from_file = _file_particles(case, dim) if shape == "file" else {}
    if shape == "block" and case.has("particles", "n"):
        run_checks.block_counts(case, case.get("particles", "n"), dim)
    try:
        labels = None
        if shape == "block":
            n = _need(case, "n", "the lattice count per axis of shape 'block'")
            if len(n) != dim:
                raise ValueError(f"n must have {dim} entries, got {n}")
            pos = shapes.block(n, dx, kind, centre)
        elif shape == "ball":
            pos = shapes.ball(dim, _need(case, "radius", "shape 'ball'"), dx, kind, centre)
        elif shape == "file":
            pos = from_file["position"]
        elif shape == "shock_tube":
            if centre is not None:
                raise ValueError("shape 'shock_tube' is placed by extent and interface, "
                                 "not centre")
            if kind != _lattice.DEFAULT[dim]:
                raise ValueError(f"shape 'shock_tube' is built of {_lattice.DEFAULT[dim]} "
                                 f"layers, not lattice '{kind}'")
            pos, _ = shapes.shock_tube(dim, _need(case, "extent", "shape 'shock_tube'"), dx,
                                       case.get("particles", "dx_right"),
                                       case.get("particles", "interface", 0.0),
                                       case.get("particles", "width"))
        else:
            pos, labels = shapes.two_drops(dim, _need(case, "radius", "shape 'two_drops'"), dx,
                                           case.get("particles", "gap"),
                                           case.get("particles", "offset", 0.0), kind)
            if centre is not None:
                pos = pos + np.asarray(centre, dtype=np.float64)
        if vel_kind == "rest":   # a file's velocities unless the case says rest
            vel = None if case.has("particles", "velocity") else from_file.get("velocity")
        elif vel_kind == "uniform":
            vel = velocity.uniform(pos, _need(case, "u", "velocity 'uniform'"))
        elif vel_kind == "linear":
            vel = velocity.linear(pos, _need(case, "gradient", "velocity 'linear'"), centre)
        elif vel_kind == "taylor_green":
            vel = velocity.taylor_green(pos, _need(case, "speed", "velocity 'taylor_green'"),
                                        _need(case, "wavelength", "velocity 'taylor_green'"))
        elif vel_kind == "oscillation":
            vel = velocity.oscillation(pos, case.get("particles", "mode", 2),
                                       _need(case, "amplitude", "velocity 'oscillation'"))
        else:
            if labels is None:
                raise ValueError("velocity 'approaching' needs shape = 'two_drops'")
            vel = velocity.approaching(labels, _need(case, "speed", "velocity 'approaching'"), dim)
    except ValueError as exc:
        raise CaseError(STATUS["SPH_ERR_OPTION"],
                        f"{case.where('particles')}: [particles]: {exc}") from None
    if "temperature" in from_file and t_kind == "uniform" \
            and not case.has("particles", "temperature"):
        temperature = from_file["temperature"]
    else:
        temperature = _need(case, "temperature", "the initial temperature")
    if t_kind == "step":
        temperature = profiles.step(
            pos, temperature, _need(case, "temperature_right", "temperature_profile 'step'"),
            case.get("particles", "interface", 0.0))
    elif t_kind == "gaussian":
        amplitude = _need(case, "temperature_amplitude", "temperature_profile 'gaussian'")
        width = _need(case, "temperature_width", "temperature_profile 'gaussian'")
        if not width > 0:
            raise CaseError(STATUS["SPH_ERR_RANGE"],
                            f"{case.where('particles', 'temperature_width')}: [particles] "
                            f"temperature_width must be > 0, got {width}")
        temperature = profiles.gaussian(pos, temperature, amplitude, width, centre)
    return pos, vel, case.get("particles", "mass", from_file.get("mass", 1.0)), temperature


def _file_particles(case, dim):
    """{field: array} of [particles] file (particle_files.read_particles).
    A relative path is taken from the case file's folder, or from the
    working folder when it came from an override (--set particles.file=)."""
    name = _need(case, "file", "the particle file of shape 'file'")
    where = case.where("particles", "file")
    path = pathlib.Path(name).expanduser()
    if not path.is_absolute() and case.path is not None and not where.startswith("override "):
        path = pathlib.Path(case.path).parent / path
    try:
        return particle_files.read_particles(path, dim, case.get("particles", "dataset"))
    except SphError as exc:
        key = "" if where.startswith("override ") else f" [particles] file = {name!r}:"
        raise CaseError(exc.code, f"{where}:{key} {exc.message}") from None
