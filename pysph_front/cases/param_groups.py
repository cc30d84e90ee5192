"""A simulation's parameters and options grouped as a case file groups them
([domain], [kernel], [eos], [physics], [run]), without the ones that do not
apply to it: for `sph info` and `sph run --dry-run`.

Left out: components beyond the dimension (g_z in 2D, box_min_y in 1D),
values never set (NaN: the box limits of an open domain, thermostat_T
without a thermostat), the thermostat's settings when thermostat = none and
the artificial stress's when artificial_stress = 0, h_eta when smoothing = global,
sdpd_seed when sdpd_kB = 0.
"""
import math

from ..core.tables import eos_info
from .schema import TABLES, lib_table

#: parameters that only mean something when another one is on
DEPENDS = {
    "thermostat_T": ("thermostat", "none"), "thermostat_every": ("thermostat", "none"),
    "thermostat_until": ("thermostat", "none"), "thermostat_tau": ("thermostat", "none"),
    "artificial_stress_n": ("artificial_stress", 0.0),
    "artificial_stress_dx": ("artificial_stress", 0.0),
    "h_eta": ("smoothing", "global"),
    "sdpd_seed": ("sdpd_kB", 0.0),
}


def applies(key, value, dim, values):
    """Whether parameter/option ``key`` = ``value`` means something for a
    ``dim``-D simulation whose parameters are ``values``."""
    axis = key[-2:] if len(key) > 2 and key[-2] == "_" else ""
    if axis in ("_y", "_z") and "xyz".index(axis[1]) >= dim:
        return False
    if isinstance(value, float) and math.isnan(value):
        return False
    if key in DEPENDS:
        other, off = DEPENDS[key]
        if values.get(other) == off:
            return False
    return True


def grouped(sim):
    """{table: {key: value}} of sim's parameters and options that apply,
    tables in case-file order (empty ones left out)."""
    values = sim.params()
    eos_params = list(eos_info(sim.eos)["params"])
    out = {t: {} for t in TABLES}
    for key, value in values.items():
        if applies(key, value, sim.dim, values):
            out[lib_table(key, eos_params)][key] = value
    return {t: v for t, v in out.items() if v}


def text(value):
    """A value as a case file would write it."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "inf" if value == math.inf else "-inf" if value == -math.inf else f"{value:.10g}"
    if isinstance(value, str):
        return f'"{value}"'
    return str(value)


def json_value(value):
    """A value JSON can hold (inf as the string "inf")."""
    if isinstance(value, float) and not math.isfinite(value):
        return text(value)
    return value
