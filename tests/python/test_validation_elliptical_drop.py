"""elliptical_drop (issue 5): the axis ODE, the linear velocity field and
prescribed initial density of the case format, and the drop at dx = 0.05
against the ODE (dx = 0.025 and the convergence order:
test_slow_elliptical_drop).  Bound: |error of max y| <= 0.5 dx, from the
first-order convergence measured at dx = 0.05, 0.025, 0.0125 (-0.37 dx;
pysph_front.validation.elliptical_drop)."""
import numpy as np
import pytest

from pysph_front import load_case, velocity
from pysph_front.core.errors import CaseError
from pysph_front.validation import _analytic
from pysph_front.validation import elliptical_drop as V


def test_axis_ode():
    a, A = V.exact_axes(0.0076)
    assert 1 / a == pytest.approx(1.944517, abs=2e-6)
    # RK4 converged: halving the step changes nothing visible
    assert V.exact_axes(0.0076, steps=2000)[0] == pytest.approx(a, rel=1e-10)
    # short times: a = 1 - A0 t, A = A0 (the stretching starts at 100 / s;
    # dA/dt = 0 at a = 1)
    a1, A1 = V.exact_axes(1e-5)
    assert a1 == pytest.approx(1 - 100 * 1e-5, rel=1e-6) and A1 == pytest.approx(100, rel=1e-6)


def test_linear_velocity_field():
    pos = np.array([[1.0, 2.0], [-0.5, 0.25]])
    v = velocity.linear(pos, [-100.0, 0.0, 0.0, 100.0])
    assert v == pytest.approx(np.array([[-100.0, 200.0], [50.0, 25.0]]))
    v = velocity.linear(pos, [[0.0, 1.0], [-1.0, 0.0]], origin=[1.0, 0.0])  # rotation
    assert v == pytest.approx(np.array([[2.0, 0.0], [0.25, 1.5]]))
    with pytest.raises(ValueError, match="2 x 2"):
        velocity.linear(pos, [1.0, 2.0, 3.0])


def test_case_file_set_up():
    with load_case("elliptical_drop") as sim:
        pos, vel = sim.field("position"), sim.field("velocity")
        assert sim.n == 5025 and sim.kernel == "gaussian"
        assert vel == pytest.approx(np.stack([-100 * pos[:, 0], 100 * pos[:, 1]], axis=1))
        sim.init()
        # initial_density: rho0 everywhere, surface included (summation would
        # give the surface about half)
        assert np.all(sim.field("density") == 1.0)
    with pytest.raises(CaseError, match="2 x 2"):
        load_case("elliptical_drop", **{"particles.gradient": [1.0, 2.0]})


def test_elliptical_drop_coarse():
    dx = 0.05
    r = _analytic.run(V.CASE, V.T_END, **V.overrides(dx))
    M = V.measure(r.fields["position"], r.initial["position"], r.time)
    assert r.time == pytest.approx(V.T_END, rel=1e-9)
    assert abs(M["err_max_y"]) <= V.TOL_PER_DX * dx, M
    assert abs(M["err_moment"]) <= V.TOL_PER_DX * dx, M
    # the area is conserved: the density stays within the weakly
    # compressible ~1% (c0 = 1400, speeds ~200)
    assert np.abs(r.fields["density"] - 1.0).max() < 0.03
