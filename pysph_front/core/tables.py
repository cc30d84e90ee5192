"""The registries of libsph: kernels, equations of state, fields; kernel
values and the van der Waals binodal."""
import numpy as np

from ._native import ffi, lib, text
from .errors import STATUS, make_error


def _kernel(name):
    k = lib.sph_kernel_find(name.encode())
    if k == ffi.NULL:
        raise make_error(STATUS["SPH_ERR_UNKNOWN_KERNEL"],
                         f"unknown kernel '{name}'; registered kernels: "
                         + ", ".join(kernels()))
    return k


def kernels():
    """Names of the registered kernels (built-in ones first)."""
    return [text(lib.sph_kernel_type_name(lib.sph_kernel_at(i)))
            for i in range(lib.sph_kernel_count())]


def kernel_info(name):
    """A dict describing kernel ``name``: description, support (kappa_s) and
    the normalisation alpha_d for d = 1, 2, 3."""
    k = _kernel(name)
    return {"name": text(k.name), "description": text(k.description),
            "support": k.support, "norm": [k.norm[0], k.norm[1], k.norm[2]]}


def eos_names():
    """Names of the registered equations of state (built-in ones first)."""
    return [text(lib.sph_eos_type_name(lib.sph_eos_at(i)))
            for i in range(lib.sph_eos_count())]


def eos_info(name):
    """A dict describing EOS ``name``: description and its parameters, each
    with default and valid range."""
    e = lib.sph_eos_find(name.encode())
    if e == ffi.NULL:
        raise make_error(STATUS["SPH_ERR_UNKNOWN_EOS"],
                         f"unknown EOS '{name}'; registered: "
                         + ", ".join(eos_names()))
    params = {}
    for i in range(e.nparams):
        params[text(e.param_names[i])] = {
            "default": e.param_defaults[i],
            "min": e.param_min[i] if e.param_min != ffi.NULL else -np.inf,
            "max": e.param_max[i] if e.param_max != ffi.NULL else np.inf,
        }
    return {"name": text(e.name), "description": text(e.description),
            "params": params, "cohesive": e.cohesive != ffi.NULL}


def _vectorised(cfunc, name, dim, r, h):
    k = _kernel(name)
    if dim not in (1, 2, 3):
        raise make_error(STATUS["SPH_ERR_DIM"], f"dim must be 1, 2 or 3, got {dim}")
    if not h > 0:
        raise make_error(STATUS["SPH_ERR_RANGE"], f"h must be > 0, got {h}")
    r = np.asarray(r, dtype=np.float64)
    out = np.fromiter((cfunc(k, dim, float(x), float(h)) for x in r.ravel()),
                      dtype=np.float64, count=r.size).reshape(r.shape)
    return out[()] if out.ndim == 0 else out


def kernel_w(name, dim, r, h):
    """W(r, h) of kernel ``name`` in ``dim`` dimensions; r may be an array."""
    return _vectorised(lib.sph_kernel_w, name, dim, r, h)


def kernel_dw(name, dim, r, h):
    """dW/dr; r may be an array."""
    return _vectorised(lib.sph_kernel_dw, name, dim, r, h)


def kernel_d2w(name, dim, r, h):
    """d2W/dr2; r may be an array."""
    return _vectorised(lib.sph_kernel_d2w, name, dim, r, h)


def kernel_support(name):
    """kappa_s: W(r, h) = 0 for r >= kappa_s h."""
    return lib.sph_kernel_support(_kernel(name))


def field_names():
    """Names of the per-particle fields (sph_field_at order)."""
    return [text(lib.sph_field_at(i).name) for i in range(lib.sph_field_count())]


def field_info(name):
    """A dict for field ``name``: components (0 = dim, a vector), units,
    description."""
    f = lib.sph_field_find(name.encode())
    if f == ffi.NULL:
        raise make_error(STATUS["SPH_ERR_UNKNOWN_FIELD"],
                         f"unknown field '{name}'; fields: " + ", ".join(field_names()))
    return {"name": text(f.name), "components": f.components,
            "units": text(f.units), "description": text(f.description)}


def option_keys():
    """The option keys (sph_set_option)."""
    keys, i = [], 0
    while (p := lib.sph_option_key(i)) != ffi.NULL:
        keys.append(text(p))
        i += 1
    return keys


def binodal(T, a=2.0, b=0.5, k=1.0):
    """Coexisting (liquid, vapour) densities of the vdW fluid at T."""
    rl = ffi.new("double *")
    rv = ffi.new("double *")
    rc = lib.sph_vdw_binodal(float(a), float(b), float(k), float(T), rl, rv)
    if rc != lib.SPH_OK:
        raise make_error(rc, f"no vdW binodal at T = {T} (a = {a}, b = {b}, "
                         f"k = {k}; needs 0 < T < Tc = {8 * a / (27 * k * b):.4g}): "
                         + text(lib.sph_strerror(rc)))
    return rl[0], rv[0]
