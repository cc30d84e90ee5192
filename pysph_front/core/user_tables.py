"""User-defined equations of state and kernels, from Python.

An EOS is given as vectorised Python functions over numpy arrays; libsph
calls each once per array per rate evaluation (a few calls per step), never
per particle::

    import numpy as np
    import pysph_front as sph

    def pressure(rho, T, a, b, k):          # EOS parameters as keywords
        x = 1.0 - b * rho
        p = rho * k * T / x                  # the short-range part
        rep = 2.0 * k * T / (x * x)
        c2 = rep - 2.0 * a * rho
        return p, np.sqrt(np.where(c2 > 0, c2, rep))   # (p, sound speed)

    sph.register_eos(
        "my_vdw", pressure=pressure,
        temperature=lambda rho, e, a, b, k: (e + a * rho) / k,
        energy=lambda rho, T, a, b, k: k * T - a * rho,
        cohesive=lambda rhoH, a, b, k: -a * rhoH * rhoH,    # optional
        max_density=lambda a, b, k: 1.0 / b,                # optional
        params={"a": (2.0, 0.0, 1e6), "b": (0.5, 0.0, 1e3), "k": (1.0, 1e-12, 1e6)})
    sim = sph.Simulation(2, eos="my_vdw", a=2.5)

A kernel is given by samples of its shape f(R), R = r/h, on [0, support]
(an array, or a vectorised callable that is sampled once); libsph builds a
tabulated kernel (a not-a-knot cubic spline through the samples) and
computes its normalisation in 1D, 2D and 3D so that W integrates to 1::

    info = sph.register_kernel("my_wendland", lambda R: (1 - R / 2) ** 4 * (2 * R + 1),
                               support=2.0, norm=[3 / 4, 7 / (4 * np.pi), None])
    info["norm"]      # what libsph computed

Both registrations last for the process (libsph's registry is append-only)
and are found by name like the built-in tables (``Simulation(kernel=...,
eos=...)``, ``kernels()``, ``eos_names()``); a name cannot be registered
twice.

Errors in a callback are not lost in C: the exception is kept, the callback
returns failure, libsph stops the call with SPH_ERR_CALLBACK ("EOS 'my_vdw':
pressure function failed at step 12 ..."), and the Simulation method that
made the call raises the original exception, chained from that SphError
(``__cause__``).  After a failed step the simulation holds the last good
state and can be read, changed and stepped again.

The arrays a callback receives are read-only views of libsph's memory,
valid during the call only: copy them (``np.array(rho)``) to keep them.  A
callback's results must be finite and have one value per particle (or be
a scalar); anything else is an error raised the same way.
"""
import math
import numbers

import numpy as np

from ._native import ffi, lib, text
from .errors import STATUS, make_error, store_callback_error
from .tables import kernel_info

#: name -> UserEOS / _UserKernel: kept for the process, because libsph's
#: registry keeps pointers into them (the tables must outlive every use)
_EOS = {}
_KERNELS = {}

_DOUBLE = np.dtype(np.float64)


def _view(ptr, n, writable):
    """A numpy view of n doubles at ptr (no copy)."""
    if n == 0:
        return np.empty(0)
    a = np.frombuffer(ffi.buffer(ptr, n * _DOUBLE.itemsize), dtype=_DOUBLE)
    if not writable:
        a.flags.writeable = False
    return a


class UserEOS:
    """An EOS registered by ``register_eos``.  ``calls`` counts the calls
    per function; ``last_error`` is the last exception a callback raised."""

    _FUNCTIONS = ("pressure", "temperature", "energy", "cohesive", "max_density")

    def __init__(self, name, functions, params, description):
        self.name = name
        self.functions = functions
        self.params = params                   # {name: (default, lo, hi)}
        self.param_names = tuple(params)
        self.calls = dict.fromkeys(self._FUNCTIONS, 0)
        self.last_error = None
        self._build_table(description)

    def __repr__(self):
        return f"<UserEOS {self.name!r} params={list(self.param_names)}>"

    def _build_table(self, description):
        keep = self._keep = []                 # cdata the table points into

        def cstr(s):
            p = ffi.new("char[]", s.encode())
            keep.append(p)
            return p

        t = self.table = ffi.new("sph_eos_type *")
        t.version = lib.SPH_EOS_TABLE_VERSION
        t.name = cstr(self.name)
        t.description = cstr(description)
        t.nparams = len(self.params)
        if self.params:
            names = [cstr(k) for k in self.params]
            columns = list(zip(*self.params.values()))
            arrays = [ffi.new("const char *[]", names)] + [ffi.new("double[]", c) for c in columns]
            keep.extend(arrays)
            t.param_names, t.param_defaults, t.param_min, t.param_max = arrays
        t.pressure = lib._pysph_eos_pressure
        t.temperature = lib._pysph_eos_temperature
        t.energy = lib._pysph_eos_energy
        t.cohesive = lib._pysph_eos_cohesive if self.functions["cohesive"] else ffi.NULL
        t.max_density = lib._pysph_eos_max_density if self.functions["max_density"] else ffi.NULL
        self._handle = ffi.new_handle(self)
        t.user = self._handle

    # ---- called from the C callbacks ---------------------------------------
    def _kwargs(self, params):
        return {k: params[i] for i, k in enumerate(self.param_names)}

    def _result(self, function, what, value, out):
        """Write a callback's result into the C array out (checked)."""
        n = out.shape[0]
        a = np.asarray(value, dtype=_DOUBLE)
        if a.shape not in ((), (n,)):
            raise ValueError(f"EOS '{self.name}': {function} returned {what} of shape "
                             f"{a.shape}, want ({n},) (one value per particle) or a scalar")
        out[...] = a
        bad = ~np.isfinite(out)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise ValueError(f"EOS '{self.name}': {function} returned {int(bad.sum())} "
                             f"non-finite {what} value(s) of {n}, the first at index {i}: "
                             f"{out[i]!r}")

    def _fail(self, exc):
        self.last_error = exc
        store_callback_error(exc)
        return 1


def _from_c(eos):
    return ffi.from_handle(eos.user)


# Each callback catches everything (BaseException: Ctrl-C in a callback
# must also end the run) and reports failure; the exception is raised again
# when the libsph call returns to Python (errors.raise_error).

@ffi.def_extern(error=1)
def _pysph_eos_pressure(eos, params, n, rho, T, p, c):
    obj = _from_c(eos)
    obj.calls["pressure"] += 1
    try:
        res = obj.functions["pressure"](_view(rho, n, False), _view(T, n, False),
                                        **obj._kwargs(params))
        if not (isinstance(res, tuple) and len(res) == 2):
            raise TypeError(f"EOS '{obj.name}': pressure must return a tuple (p, c) of "
                            f"pressure and sound speed, got {type(res).__name__}")
        obj._result("pressure", "p", res[0], _view(p, n, True))
        if c != ffi.NULL:
            obj._result("pressure", "c (sound speed)", res[1], _view(c, n, True))
        return 0
    except BaseException as exc:  # noqa: B036 (re-raised by the caller)
        return obj._fail(exc)


def _one_array(eos, what, label, inputs, out, n, params):
    """The body of a single-output EOS callback: call the user's function on
    views of the input arrays, check its result into `out`; 0, or 1 with the
    exception kept for the caller (see _fail)."""
    obj = _from_c(eos)
    obj.calls[what] += 1
    try:
        res = obj.functions[what](*[_view(a, n, False) for a in inputs], **obj._kwargs(params))
        obj._result(what, label, res, _view(out, n, True))
        return 0
    except BaseException as exc:  # noqa: B036 (re-raised by the caller)
        return obj._fail(exc)


@ffi.def_extern(error=1)
def _pysph_eos_temperature(eos, params, n, rho, e, T):
    return _one_array(eos, "temperature", "T", (rho, e), T, n, params)


@ffi.def_extern(error=1)
def _pysph_eos_energy(eos, params, n, rho, T, e):
    return _one_array(eos, "energy", "e", (rho, T), e, n, params)


@ffi.def_extern(error=1)
def _pysph_eos_cohesive(eos, params, n, rhoH, p_coh):
    return _one_array(eos, "cohesive", "p_coh", (rhoH,), p_coh, n, params)


@ffi.def_extern(error=math.nan)
def _pysph_eos_max_density(eos, params):
    obj = _from_c(eos)
    obj.calls["max_density"] += 1
    try:
        value = float(obj.functions["max_density"](**obj._kwargs(params)))
        if math.isnan(value):
            raise ValueError(f"EOS '{obj.name}': max_density returned NaN")
        return value
    except BaseException as exc:  # noqa: B036
        obj._fail(exc)
        return math.nan      # libsph: NaN is a failed max_density (SPH_ERR_CALLBACK)


def _param_spec(name, key, spec):
    """(default, lo, hi) from a number or a 3-sequence."""
    if not (isinstance(key, str) and key.isidentifier()):
        raise make_error(STATUS["SPH_ERR_TABLE"],
                         f"EOS '{name}': parameter names must be identifiers, got {key!r}")
    if isinstance(spec, numbers.Real):
        spec = (spec, -math.inf, math.inf)
    try:
        default, lo, hi = (float(x) for x in spec)
    except (TypeError, ValueError):
        raise make_error(STATUS["SPH_ERR_TABLE"],
                         f"EOS '{name}': parameter '{key}' must be a default value or "
                         f"(default, min, max), got {spec!r}") from None
    return default, lo, hi


def register_eos(name, pressure, temperature, energy, cohesive=None, max_density=None,
                 params=None, description=None):
    """Register an equation of state (per unit mass) given as Python
    functions over numpy arrays, so that ``Simulation(eos=name)`` finds it.

    Each function gets the EOS parameters as keyword arguments and works on
    whole arrays (one call per array, never per particle):

    - ``pressure(rho, T, **params) -> (p, c)``: the (short-range) pressure
      and the adiabatic sound speed;
    - ``temperature(rho, e, **params) -> T`` from the specific internal energy;
    - ``energy(rho, T, **params) -> e``;
    - ``cohesive(rhoH, **params) -> p_coh`` (optional): the long-range
      pressure from the long-smoothing-length density, e.g. ``-a rhoH**2``;
      the total pressure is p + p_coh;
    - ``max_density(**params) -> float`` (optional; a number is taken as a
      constant): a density the fluid must stay below (1/b for vdW).

    ``params``: ``{name: (default, min, max)}`` (or ``{name: default}``,
    unbounded), at most SPH_EOS_MAX_PARAMS; set them like any parameter
    (``Simulation(..., a=2.5)``, ``sim.set(a=2.5)``).  Returns the UserEOS
    (``calls`` counts the calls).  Raises TableError for a table libsph
    refuses (bad name, name taken, default outside its range)."""
    if not isinstance(name, str):
        raise make_error(STATUS["SPH_ERR_TABLE"], f"EOS name must be a string, got {name!r}")
    if name in _EOS:
        raise make_error(STATUS["SPH_ERR_TABLE"],
                         f"EOS '{name}' is already registered from Python (registrations "
                         "last for the process: use another name)")
    functions = {"pressure": pressure, "temperature": temperature, "energy": energy,
                 "cohesive": cohesive, "max_density": max_density}
    if isinstance(max_density, numbers.Real):
        constant = float(max_density)
        functions["max_density"] = lambda **_: constant
    for key, fn in functions.items():
        if fn is not None and not callable(fn):
            raise make_error(STATUS["SPH_ERR_TABLE"],
                             f"EOS '{name}': {key} must be a function, got {fn!r}")
        if fn is None and key in ("pressure", "temperature", "energy"):
            raise make_error(STATUS["SPH_ERR_TABLE"], f"EOS '{name}': {key} is required")
    params = dict(params or {})
    if len(params) > lib.SPH_EOS_MAX_PARAMS:
        raise make_error(STATUS["SPH_ERR_TABLE"],
                         f"EOS '{name}': {len(params)} parameters, at most "
                         f"{lib.SPH_EOS_MAX_PARAMS}")
    params = {k: _param_spec(name, k, v) for k, v in params.items()}
    if description is None:
        description = f"user EOS '{name}' (Python functions, pysph_front.register_eos)"
    eos = UserEOS(name, functions, params, description)
    err = ffi.new("char[]", 512)
    rc = lib.sph_eos_register(eos.table, err, 512)
    if rc != lib.SPH_OK:
        raise make_error(rc, text(err))
    _EOS[name] = eos
    return eos


class _UserKernel:
    """A tabulated kernel made by register_kernel (kept for the process)."""

    def __init__(self, name, table, samples):
        self.name = name
        self.table = table
        self.samples = samples


def register_kernel(name, f, support, nsamples=1025, norm=None):
    """Register a tabulated kernel with shape f(R), R = r/h, zero for
    R >= support, so that ``Simulation(kernel=name)`` finds it.

    ``f``: the samples on the uniform grid ``np.linspace(0, support, n)``
    (an array of n >= 4 values: f(0) first, the limit at the support last),
    or a vectorised callable, sampled once at nsamples points (the last one
    just inside the support).  libsph interpolates them by a not-a-knot
    cubic spline (exact for C2 piecewise cubics with breakpoints on the grid;
    error O(step^4) otherwise) and normalises: the table's norm[d-1] makes W
    integrate to 1 in d = 1, 2, 3 dimensions.

    ``norm``: optional expected normalisations [1D, 2D, 3D] (None or 0 for
    a dimension not to check); if the computed one differs by more than
    SPH_KERNEL_TABULATED_NORM_RTOL (1e-3) the samples do not describe that
    kernel and TableError is raised with both values.

    Returns ``kernel_info(name)`` (with "norm", the computed
    normalisations) plus "nsamples"."""
    if not isinstance(name, str):
        raise make_error(STATUS["SPH_ERR_TABLE"], f"kernel name must be a string, got {name!r}")
    if name in _KERNELS:
        raise make_error(STATUS["SPH_ERR_TABLE"],
                         f"kernel '{name}' is already registered from Python (registrations "
                         "last for the process: use another name)")
    try:
        support = float(support)
    except (TypeError, ValueError):
        raise make_error(STATUS["SPH_ERR_TABLE"],
                         f"kernel '{name}': support must be a number, got {support!r}") from None
    if callable(f):
        n = int(nsamples)
        if n < 4:
            raise make_error(STATUS["SPH_ERR_TABLE"],
                             f"kernel '{name}': need nsamples >= 4, got {nsamples}")
        R = np.linspace(0.0, support, n)
        if math.isfinite(support) and support > 0:
            R[-1] = np.nextafter(support, 0.0)   # the limit from inside
        samples = f(R)
    else:
        samples = f
    samples = np.ascontiguousarray(samples, dtype=_DOUBLE)
    if samples.ndim != 1:
        raise make_error(STATUS["SPH_ERR_TABLE"],
                         f"kernel '{name}': samples must be one-dimensional, got shape "
                         f"{samples.shape}")
    expected = ffi.NULL
    if norm is not None:
        values = [0.0 if v is None else float(v) for v in norm]
        if len(values) != 3:
            raise make_error(STATUS["SPH_ERR_TABLE"],
                             f"kernel '{name}': norm must give 3 values (1D, 2D, 3D; None to "
                             f"skip one), got {norm!r}")
        expected = ffi.new("double[3]", values)
    out = ffi.new("sph_kernel_type **")
    norms = ffi.new("double[3]")
    err = ffi.new("char[]", 512)
    # (no samples: a valid pointer all the same, so the message is about the count)
    ptr = ffi.cast("double *", ffi.from_buffer(samples)) if samples.size else ffi.new("double[1]")
    rc = lib.sph_kernel_tabulated_new(name.encode(), support, samples.size, ptr, expected,
                                      out, norms, err, 512)
    if rc == lib.SPH_OK:
        rc = lib.sph_kernel_register(out[0], err, 512)
        if rc != lib.SPH_OK:
            lib.sph_kernel_tabulated_free(out)
    if rc != lib.SPH_OK:
        raise make_error(rc, text(err))
    _KERNELS[name] = _UserKernel(name, out[0], samples)
    info = kernel_info(name)
    info["nsamples"] = int(samples.size)
    return info
