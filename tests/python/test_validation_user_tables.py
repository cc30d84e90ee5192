"""User tables from Python (issue 5): an EOS given as numpy functions
(pysph_front.register_eos) and a kernel given by samples
(pysph_front.register_kernel).

- the van der Waals EOS written in numpy gives the built-in vdw's fields bit
  for bit over 50 steps (same formulas, same operation order);
- an exception in a callback surfaces from sim.step / sim.init as that
  exception, chained from libsph's SPH_ERR_CALLBACK, and the simulation
  stays readable and steppable;
- the callbacks are called a few times per step, independently of the
  number of particles (vectorised, never per particle);
- a tabulated kernel from samples runs a small drop like the built-in it
  samples, and its normalisation is computed, checked and reported.

Registrations last for the process, so every test uses its own names.
"""
import numpy as np
import pytest

import pysph_front as sph
from conftest import DROP_PARAMS
from pysph_front.core.errors import STATUS, TableError

VDW_PARAMS = {"a": (2.0, 0.0, 1e6), "b": (0.5, 0.0, 1e3), "k": (1.0, 1e-12, 1e6)}


# vdw.c's formulas, in its operation order (so the results are bit-identical)
def vdw_pressure(rho, T, a, b, k):
    x = 1.0 - b * rho
    p = rho * k * T / x
    rep = 2.0 * k * T / (x * x)
    c2 = rep - 2.0 * a * rho
    c2 = np.where(c2 > 0.0, c2, rep)
    return p, np.sqrt(c2)


def vdw_temperature(rho, e, a, b, k):
    return (e + a * rho) / k


def vdw_energy(rho, T, a, b, k):
    return k * T - a * rho


def vdw_cohesive(rhoH, a, b, k):
    return -a * rhoH * rhoH


def vdw_max_density(a, b, k):
    return 1.0 / b if b > 0 else np.inf


def register_vdw(name, **overrides):
    functions = dict(pressure=vdw_pressure, temperature=vdw_temperature, energy=vdw_energy,
                     cohesive=vdw_cohesive, max_density=vdw_max_density)
    functions.update(overrides)
    return sph.register_eos(name, params=VDW_PARAMS, **functions)


def drop(n=8, kernel="hyperbolic", eos="vdw", **params):
    sim = sph.Simulation(2, kernel=kernel, eos=eos, **{**DROP_PARAMS, **params})
    sim.add_particles(sph.shapes.block([n, n], dx=1.0), mass=1.0, temperature=0.2)
    return sim


def cubic_spline_f(R):
    R = np.asarray(R, dtype=float)
    return np.where(R < 1.0, 1.0 + R * R * (-1.5 + 0.75 * R),
                    np.where(R < 2.0, 0.25 * (2.0 - R) ** 3, 0.0))


# ---- EOS ----------------------------------------------------------------------

def test_numpy_vdw_is_bit_identical_to_builtin():
    eos = register_vdw("py_vdw")
    assert "py_vdw" in sph.eos_names()
    info = sph.eos_info("py_vdw")
    assert info["cohesive"] and list(info["params"]) == ["a", "b", "k"]
    assert info["params"]["b"] == {"default": 0.5, "min": 0.0, "max": 1e3}
    with drop(eos="vdw") as ref, drop(eos="py_vdw") as mine:
        assert mine.eos == "py_vdw" and mine.get("a") == 2.0
        ref.init()
        mine.init()
        ref.step(50)
        mine.step(50)
        assert mine.step_count == ref.step_count == 50
        for name in ("position", "velocity", "density", "temperature", "pressure",
                     "internal_energy"):
            if name in sph.field_names():
                np.testing.assert_array_equal(mine.field(name), ref.field(name), err_msg=name)
        assert mine.diagnostics()["total"] == ref.diagnostics()["total"]
    assert eos.calls["pressure"] > 0 and eos.calls["max_density"] >= 1


def test_eos_parameters_by_key():
    register_vdw("py_vdw_params")
    with drop(eos="vdw", a=2.5) as ref, drop(eos="py_vdw_params", a=2.5) as mine:
        assert mine.get("a") == 2.5
        lo, hi, default, _ = mine.param_info("b")
        assert (lo, hi, default) == (0.0, 1e3, 0.5)
        with pytest.raises(sph.ParameterError):
            mine.set(k=-1.0)           # outside the range given at registration
        ref.init()
        mine.init()
        ref.step(5)
        mine.step(5)
        np.testing.assert_array_equal(mine.field("density"), ref.field("density"))


def test_callback_exception_surfaces_chained():
    state = {"fail_after": None}

    def pressure(rho, T, **params):
        if state["fail_after"] is not None:
            state["fail_after"] -= 1
            if state["fail_after"] < 0:
                raise ValueError("pressure refused: my own message")
        return vdw_pressure(rho, T, **params)

    eos = register_vdw("py_vdw_raising", pressure=pressure)
    with drop(eos="py_vdw_raising") as sim:
        sim.init()
        sim.step(3)
        before = sim.field("density")
        state["fail_after"] = 0       # the next call raises
        with pytest.raises(ValueError, match="my own message") as info:
            sim.step(10)
        cause = info.value.__cause__
        assert isinstance(cause, TableError)
        assert cause.code == STATUS["SPH_ERR_CALLBACK"]
        assert "EOS 'py_vdw_raising'" in cause.message and "pressure" in cause.message
        # the first exception is raised; later ones (libsph calls the EOS
        # again to restore the last good state) are only kept as last_error
        assert isinstance(eos.last_error, ValueError)
        # the last good state is kept, readable and steppable
        assert sim.step_count == 3
        np.testing.assert_array_equal(sim.field("density"), before)
        assert all(np.isfinite(v).all() for v in sim.fields().values())
        state["fail_after"] = None
        sim.step(2)
        assert sim.step_count == 5


def test_callback_exception_at_init_and_bad_results():
    def temperature(rho, e, **params):
        raise KeyError("no temperature today")

    register_vdw("py_vdw_bad_t", temperature=temperature)
    with drop(eos="py_vdw_bad_t") as sim:
        with pytest.raises(KeyError, match="no temperature today") as info:
            sim.init()
        assert isinstance(info.value.__cause__, TableError)
        assert not sim.initialised

    # a result of the wrong shape, or not finite: a ValueError that says so
    register_vdw("py_vdw_shape", energy=lambda rho, T, **p: np.zeros(3))
    with drop(eos="py_vdw_shape") as sim:
        with pytest.raises(ValueError, match=r"energy returned e of shape \(3,\)"):
            sim.init()
    register_vdw("py_vdw_nan", cohesive=lambda rhoH, **p: np.full_like(rhoH, np.nan))
    with drop(eos="py_vdw_nan") as sim:
        with pytest.raises(ValueError, match="cohesive returned 64 non-finite"):
            sim.init()
    register_vdw("py_vdw_tuple", pressure=lambda rho, T, **p: rho)
    with drop(eos="py_vdw_tuple") as sim:
        with pytest.raises(TypeError, match=r"tuple \(p, c\)"):
            sim.init()

    def max_density(**p):
        raise ZeroDivisionError("no limit")

    register_vdw("py_vdw_maxrho", max_density=max_density)
    with drop(eos="py_vdw_maxrho") as sim:
        with pytest.raises(ZeroDivisionError) as info:
            sim.init()
        assert "max_density" in info.value.__cause__.message
    # scalars broadcast; a constant max_density may be a number
    register_vdw("py_vdw_scalar", cohesive=lambda rhoH, a, b, k: 0.0, max_density=2.0)
    with drop(eos="py_vdw_scalar") as sim:
        sim.init()
        sim.step(2)


@pytest.mark.parametrize("n", [6, 12])
def test_callbacks_are_vectorised(n):
    """The number of calls depends on the steps, not on the particles."""
    eos = register_vdw(f"py_vdw_count_{n}")
    steps = 20
    with drop(n=n, eos=eos.name) as sim:
        sim.init()
        at_init = dict(eos.calls)
        sim.step(steps)
    per_step = {k: (eos.calls[k] - at_init[k]) / steps for k in eos.calls}
    # leapfrog with the scaling thermostat: a handful per step, whatever n
    assert 1 <= per_step["pressure"] <= 4, per_step
    assert per_step["temperature"] == per_step["pressure"]
    assert per_step["cohesive"] == per_step["pressure"]
    assert at_init["pressure"] <= 4 and at_init["max_density"] == 1
    # the same counts for n = 6 and n = 12 (36 and 144 particles)
    _COUNTS[n] = per_step
    if len(_COUNTS) == 2:
        assert _COUNTS[6] == _COUNTS[12]


_COUNTS = {}


def test_register_eos_refusals():
    with pytest.raises(TableError, match="already registered"):
        register_vdw("vdw")                           # a built-in's name
    register_vdw("py_vdw_once")
    with pytest.raises(TableError, match="already registered"):
        register_vdw("py_vdw_once")
    with pytest.raises(TableError, match="invalid"):
        register_vdw("Bad Name")
    with pytest.raises(TableError, match="outside"):
        sph.register_eos("py_bad_range", vdw_pressure, vdw_temperature, vdw_energy,
                         params={"a": (5.0, 0.0, 1.0)})
    with pytest.raises(TableError, match="required"):
        sph.register_eos("py_no_energy", vdw_pressure, vdw_temperature, None)
    with pytest.raises(TableError, match="function"):
        sph.register_eos("py_not_callable", vdw_pressure, vdw_temperature, 3)
    with pytest.raises(TableError, match=r"\(default, min, max\)"):
        sph.register_eos("py_bad_spec", vdw_pressure, vdw_temperature, vdw_energy,
                         params={"a": (1.0, 2.0)})


# ---- kernels --------------------------------------------------------------------

def test_tabulated_kernel_from_samples_runs_a_drop():
    samples = cubic_spline_f(np.linspace(0.0, 2.0, 65))
    exact = sph.kernel_info("cubic_spline")["norm"]
    info = sph.register_kernel("py_tab_cubic", samples, support=2.0, norm=exact)
    assert info["nsamples"] == 65 and info["support"] == 2.0
    np.testing.assert_allclose(info["norm"], exact, rtol=1e-13)
    assert "py_tab_cubic" in sph.kernels()
    r = np.linspace(0.0, 2.0, 401)
    np.testing.assert_allclose(sph.kernel_w("py_tab_cubic", 2, r, 1.0),
                               sph.kernel_w("cubic_spline", 2, r, 1.0), rtol=0, atol=1e-15)
    with drop(kernel="cubic_spline") as ref, drop(kernel="py_tab_cubic") as tab:
        assert tab.kernel == "py_tab_cubic"
        ref.init()
        tab.init()
        ref.step(20)
        tab.step(20)
        np.testing.assert_allclose(tab.field("density"), ref.field("density"), rtol=1e-11)
        np.testing.assert_allclose(tab.field("position"), ref.field("position"), rtol=1e-11)


def test_tabulated_kernel_from_a_function():
    wendland = sph.kernel_info("wendland_c2")
    info = sph.register_kernel("py_tab_wendland", lambda R: (1 - R / 2) ** 4 * (2 * R + 1),
                               support=2.0, nsamples=201,
                               norm=[wendland["norm"][0], None, wendland["norm"][2]])
    np.testing.assert_allclose(info["norm"], wendland["norm"], rtol=1e-8)
    r = np.linspace(0.0, 2.0, 333)
    np.testing.assert_allclose(sph.kernel_w("py_tab_wendland", 3, r, 1.0),
                               sph.kernel_w("wendland_c2", 3, r, 1.0), rtol=0, atol=1e-8)
    with drop(kernel="py_tab_wendland") as sim:
        sim.init()
        sim.step(10)
        assert np.isfinite(sim.field("density")).all()


def test_register_kernel_refusals():
    f = cubic_spline_f(np.linspace(0.0, 2.0, 65))
    bad = f.copy()
    bad[7] = np.nan
    with pytest.raises(TableError, match="sample 7"):
        sph.register_kernel("py_tab_nan", bad, support=2.0)
    with pytest.raises(TableError, match="support"):
        sph.register_kernel("py_tab_neg", f, support=-2.0)
    with pytest.raises(TableError, match="got 3"):
        sph.register_kernel("py_tab_short", f[:3], support=2.0)
    with pytest.raises(TableError, match="got 0"):
        sph.register_kernel("py_tab_empty", [], support=2.0)
    with pytest.raises(TableError, match="nsamples >= 4"):
        sph.register_kernel("py_tab_fn_short", cubic_spline_f, support=2.0, nsamples=2)
    with pytest.raises(TableError, match="expected norm"):
        sph.register_kernel("py_tab_wrong_norm", 2 * f, support=2.0,
                            norm=sph.kernel_info("cubic_spline")["norm"])
    with pytest.raises(TableError, match="positive integral"):
        sph.register_kernel("py_tab_negative", -f, support=2.0)
    with pytest.raises(TableError, match="one-dimensional"):
        sph.register_kernel("py_tab_2d", np.ones((4, 4)), support=2.0)
    with pytest.raises(TableError, match="already registered"):
        sph.register_kernel("hyperbolic", f, support=2.0)
    sph.register_kernel("py_tab_once", f, support=2.0)
    with pytest.raises(TableError, match="already registered"):
        sph.register_kernel("py_tab_once", f, support=2.0)
    for name in ("py_tab_nan", "py_tab_neg", "py_tab_wrong_norm"):
        assert name not in sph.kernels()
