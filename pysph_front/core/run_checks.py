"""Checks of the values that say how long and how a run goes (end time,
step count, snapshot interval, threads) and of case values whose range
libsph cannot judge alone (a block of no particles, H < h), before anything
runs or is written.

Each failure is a BadValueError (CaseValueError for a case value): one line
naming the value as the user gave it - the command-line option
(``--t-end``), the TOML key with its file and line (``cases/x.toml:40:
run.t_end``, or ``override t_end=nan`` for --set) or the keyword of
Simulation.run (``t_end``) - its value and the valid range.  The ``sph``
command exits 2 on them.
"""
import math
import numbers

from .errors import STATUS, BadValueError, CaseValueError

#: the most steps one run may ask for (a bound the C library's long holds;
#: the messages write it as 1e15)
MAX_STEPS = 10**15


def show(value):
    """A value as the user would have typed it (-1, nan, [0, 0], 'x')."""
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, str):
        return repr(value)
    return str(value)


def fail(name, value, valid, where=None):
    """Raise the BadValueError "[WHERE: ]NAME = VALUE: must be VALID"."""
    cls = CaseValueError if where else BadValueError
    prefix = f"{where}: " if where else ""
    raise cls(STATUS["SPH_ERR_RANGE"], f"{prefix}{name} = {show(value)}: must be {valid}")


def _real(value):
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def end_time(value, name, start=0.0, start_what="the start time", where=None):
    """t_end as a float: finite and not before ``start``."""
    if not (_real(value) and math.isfinite(value) and value >= start):
        fail(name, value, f"a finite time >= {start:g} ({start_what})", where)
    return float(value)


def finite_time(value, name):
    """A time as a float: any finite number."""
    if not (_real(value) and math.isfinite(value)):
        fail(name, value, "a finite time")
    return float(value)


def step_count(value, name, where=None):
    """A step count as an int: a whole number in [0, MAX_STEPS]."""
    whole = (isinstance(value, numbers.Integral) and not isinstance(value, bool)) or \
        (_real(value) and math.isfinite(value) and float(value).is_integer())
    if not (whole and 0 <= value <= MAX_STEPS):
        fail(name, value, "a whole number of steps in [0, 1e15]", where)
    return int(value)


def snapshot_interval(value, name, where=None):
    """The simulation time between snapshots: finite and >= 0."""
    if not (_real(value) and math.isfinite(value) and value >= 0):
        fail(name, value, "a finite time >= 0 (0: the first and last snapshot only)", where)
    return float(value)


def parameter(sim, key, value, name, where=None):
    """A value for libsph parameter ``key`` within its range (sph_param_info),
    checked before it is set so the message names ``name``."""
    lo, hi, _, description = sim.param_info(key)
    if not (_real(value) and lo <= value <= hi):
        fail(name, value, f"in [{lo:g}, {hi:g}] ({description})", where)
    return value


# ---- case values -----------------------------------------------------------

def run_table(case):
    """[run] t_end / steps and [output] snapshot_every of a validated case."""
    for table, key, check in (("run", "t_end", end_time), ("run", "steps", step_count),
                              ("output", "snapshot_every", snapshot_interval)):
        if case.has(table, key):
            check(case.get(table, key), f"{table}.{key}", where=case.where(table, key))


def block_counts(case, n, dim):
    """[particles] n of a block: each count >= 1 (the number of counts is
    cases.particles' check)."""
    if len(n) == dim and not all(k >= 1 for k in n):
        fail("particles.n", n, f"{dim} whole numbers >= 1 (lattice repetitions per axis)",
             case.where("particles", "n"))


def particles_exist(case, pos):
    """A case's [particles] must give at least one particle."""
    if len(pos) == 0:
        shape = case.get("particles", "shape", "block")
        raise CaseValueError(STATUS["SPH_ERR_PARTICLES"],
                             f"{case.where('particles')}: [particles] of shape '{shape}' "
                             "holds no particles: it must hold at least one")


def smoothing_lengths(case, sim, cohesive):
    """kernel.H >= kernel.h when the EOS has a cohesive (long-range) part
    (libsph checks the same at init; here the message has the key's line)."""
    h, H = sim.get("h"), sim.get("H")
    if cohesive and H != 0 and H < h:
        h_at = f" ({case.where('kernel', 'h')})" if case.has("kernel", "h") else ""
        fail("kernel.H", H, f">= kernel.h = {h:g}{h_at}, or 0 for 2 h: the cohesive pass of "
             f"EOS '{sim.eos}' is the long-range one", case.where("kernel", "H"))


# ---- the sph run command line ----------------------------------------------

def cli_targets(args, sim, settings, case, restart=False):
    """(t_end, steps, snapshot_every) of ``sph run``: --t-end / --steps /
    --snapshot-every when given, else the values of ``case``'s [run] and
    [output] (``settings``: cases.case.run_settings(case)), each checked and
    named as the user gave it; an end time must not precede the snapshot's
    on a restart.  t_end and steps are both None when nothing gives one."""
    start, what = sim.time, ("the snapshot's time" if restart else "the start time")
    if args.steps is not None:
        t_end, steps = None, step_count(args.steps, "--steps")
    elif args.t_end is not None:
        t_end, steps = end_time(args.t_end, "--t-end", start, what), None
    elif settings["steps"] is not None:
        t_end, steps = None, step_count(settings["steps"], "run.steps",
                                        where=case.where("run", "steps"))
    elif settings["t_end"] is not None:
        t_end, steps = end_time(settings["t_end"], "run.t_end", start, what,
                                where=case.where("run", "t_end")), None
    else:
        t_end = steps = None
    if args.snapshot_every is not None:
        every = snapshot_interval(args.snapshot_every, "--snapshot-every")
    elif settings["snapshot_every"] is not None:
        every = snapshot_interval(settings["snapshot_every"], "output.snapshot_every",
                                  where=case.where("output", "snapshot_every"))
    else:
        every = None
    return t_end, steps, every
