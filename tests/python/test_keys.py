"""libsph's key tables without a simulation (pysph_front.core.keys, over
sph_param_describe / sph_eos_param_describe / sph_option_describe): the
same keys, ranges and defaults a simulation reports, and lib_keys, which a
case file is checked against, with the errors a simulation gives for a bad
dim, kernel or EOS."""
import math

import pytest

import pysph_front as sph
from pysph_front.core.keys import lib_keys, option_table, param_table
from pysph_front.core.simulation import SimulationBase


def _same(a, b):
    return a == b or (math.isnan(a) and math.isnan(b))


@pytest.mark.parametrize("eos", sph.eos_names())
def test_param_table_is_what_a_simulation_reports(eos):
    table = param_table(eos)
    with SimulationBase(2, eos=eos) as sim:
        assert [p.name for p in table] == sim.param_keys()
        for p in table:
            lo, hi, default, description = sim.param_info(p.name)
            assert (p.min, p.max, p.description) == (lo, hi, description), p.name
            assert _same(p.default, default), p.name
    own = list(sph.eos_info(eos)["params"])
    assert [p.name for p in table[len(table) - len(own):]] == own
    assert all(p.frozen for p in table[len(table) - len(own):])     # EOS keys: before init


def test_param_flags():
    by_name = {p.name: p for p in param_table()}
    assert by_name["h"].min_open and by_name["h"].min == 0
    assert by_name["threads"].integer and not by_name["eta"].integer


def test_option_table_is_what_a_simulation_reports():
    table = option_table()
    assert [o.name for o in table] == sph.option_keys() == SimulationBase.option_keys()
    with SimulationBase(2) as sim:
        for o in table:
            assert o.choices and sim.get(o.name) == o.default, o.name
    assert next(o for o in table if o.name == "periodic").axes


def test_lib_keys():
    params, options, eos_own = lib_keys(2, "hyperbolic", "vdw")
    with SimulationBase(2) as sim:
        assert (params, options) == (sim.param_keys(), sim.option_keys())
    assert eos_own == ["a", "b", "k"] and params[-3:] == eos_own


@pytest.mark.parametrize("dim, kernel, eos", [(4, "hyperbolic", "vdw"), (0, "nope", "nope"),
                                              (2.5, "hyperbolic", "vdw"),
                                              (True, "hyperbolic", "vdw"),
                                              (2, "nope", "vdw"), (2, "x\0y", "vdw"),
                                              (2, "hyperbolic", "nope")])
def test_lib_keys_refuses_as_a_simulation_does(dim, kernel, eos):
    with pytest.raises(sph.SphError) as made:
        SimulationBase(dim, kernel=kernel, eos=eos)
    with pytest.raises(type(made.value)) as listed:
        lib_keys(dim, kernel, eos)
    assert (listed.value.status, listed.value.message) == (made.value.status, made.value.message)
