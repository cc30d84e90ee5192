"""libsph's parameter and option keys with their bounds, defaults and
flags, read from the library's own tables without a simulation
(sph_param_describe, sph_eos_param_describe, sph_option_describe: after
zstd's ZSTD_cParam_getBounds).

    [p.name for p in param_table()]        # 'h', 'H', 'dt', ...
    param_table("vdw")[-1]                  # ParamKey(name='k', ...)
    lib_keys(2, "hyperbolic", "vdw")        # what a case's keys are checked against

A case file is checked against these keys before any Simulation exists.
"""
import dataclasses
import numbers

from ._native import ffi, lib, text
from .errors import STATUS, make_error
from .tables import eos_names, kernels


@dataclasses.dataclass(frozen=True)
class ParamKey:
    """A numeric parameter (sph_set_param): its range [min, max] (an end
    marked open excludes that value), default (NaN: none), and whether it
    takes whole numbers only and is fixed once the simulation is
    initialised."""
    name: str
    min: float
    max: float
    default: float
    description: str
    min_open: bool
    max_open: bool
    integer: bool
    frozen: bool


@dataclasses.dataclass(frozen=True)
class OptionKey:
    """A choice (sph_set_option): its values (the first is the default);
    ``axes``: distinct axis letters below dim are also accepted ("x",
    "xz", ...)."""
    name: str
    choices: tuple
    description: str
    frozen: bool
    axes: bool

    @property
    def default(self):
        return self.choices[0]


def _checked(rc):
    if rc != lib.SPH_OK:
        raise make_error(rc, text(lib.sph_strerror(rc)))


def _param(desc):
    f = desc.flags      # the default is field "def", a Python keyword: getattr
    return ParamKey(text(desc.name), desc.min, desc.max, getattr(desc, "def"),
                    text(desc.description),
                    bool(f & lib.SPH_KEY_MIN_OPEN), bool(f & lib.SPH_KEY_MAX_OPEN),
                    bool(f & lib.SPH_KEY_INTEGER), bool(f & lib.SPH_KEY_FROZEN))


def _eos_type(name):
    """The EOS table of registry name ``name`` (the name as C reads it:
    up to a NUL), with libsph's message when there is none."""
    c_name = ffi.new("char[]", str(name).encode())
    eos = lib.sph_eos_find(c_name)
    if eos == ffi.NULL:
        raise make_error(STATUS["SPH_ERR_UNKNOWN_EOS"],
                         f"unknown equation of state '{text(c_name)}'; valid EOS: "
                         + ", ".join(eos_names()))
    return eos


def param_table(eos=None):
    """The parameters, in sph_param_key's order: the general ones, then
    (``eos`` a registry name) that EOS's own."""
    out = []
    desc = ffi.new("sph_param_desc *")
    for i in range(lib.sph_param_count()):
        desc.size = ffi.sizeof("sph_param_desc")
        _checked(lib.sph_param_describe(i, desc))
        out.append(_param(desc))
    if eos is not None:
        table = _eos_type(eos)
        for i in range(lib.sph_eos_param_count(table)):
            desc.size = ffi.sizeof("sph_param_desc")
            _checked(lib.sph_eos_param_describe(table, i, desc))
            out.append(_param(desc))
    return out


def option_table():
    """The options, in sph_option_key's order."""
    out = []
    desc = ffi.new("sph_option_desc *")
    for i in range(lib.sph_option_count()):
        desc.size = ffi.sizeof("sph_option_desc")
        _checked(lib.sph_option_describe(i, desc))
        choices = tuple(text(desc.choices[j]) for j in range(desc.nchoices))
        out.append(OptionKey(text(desc.name), choices, text(desc.description),
                             bool(desc.flags & lib.SPH_KEY_FROZEN),
                             bool(desc.flags & lib.SPH_KEY_AXES)))
    return out


def _check_dim(dim):
    """dim as libsph's sph_sim_create judges it (the same message)."""
    if isinstance(dim, bool) or not isinstance(dim, numbers.Integral):
        raise make_error(STATUS["SPH_ERR_DIM"], f"dim must be 1, 2 or 3, got {dim!r}")
    if not 1 <= dim <= 3:
        raise make_error(STATUS["SPH_ERR_DIM"], f"dim must be 1, 2 or 3, got {int(dim)}")


def _check_kernel(name):
    """A kernel registry name, with sph_set_kernel's message when unknown."""
    c_name = ffi.new("char[]", str(name).encode())
    if lib.sph_kernel_find(c_name) == ffi.NULL:
        raise make_error(STATUS["SPH_ERR_UNKNOWN_KERNEL"],
                         f"unknown kernel '{text(c_name)}'; valid kernels: "
                         + ", ".join(kernels()))


def lib_keys(dim, kernel, eos):
    """(param keys, option keys, EOS param keys) of libsph for that set-up,
    the form cases.schema.valid_keys takes.  A bad dim, kernel or EOS raises
    the SphError libsph gives for it, checked in that order."""
    _check_dim(dim)
    _check_kernel(kernel)
    params = [p.name for p in param_table(eos)]
    eos_own = params[lib.sph_param_count():]
    return params, [o.name for o in option_table()], eos_own
