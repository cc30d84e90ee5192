"""elliptical_drop at PySPH's resolution dx = 0.025 (slow suite): the
semi-major axis within 0.5 dx of the ODE and the first-order convergence of
its error from dx = 0.05 (pysph_front.validation.elliptical_drop)."""
from pysph_front.validation import _analytic
from pysph_front.validation import elliptical_drop as V


def _err(dx, **extra):
    r = _analytic.run(V.CASE, V.T_END, **V.overrides(dx, **extra))
    return V.measure(r.fields["position"], r.initial["position"], r.time)


def test_pysph_resolution_and_order():
    coarse, fine = _err(0.05), _err(0.025)
    assert abs(fine["err_max_y"]) <= V.TOL_PER_DX * 0.025, fine
    assert abs(fine["err_moment"]) <= V.TOL_PER_DX * 0.025, fine
    p = V.order(abs(coarse["err_max_y"]), abs(fine["err_max_y"]))
    assert 0.6 <= p <= 1.5, p       # first order: the artificial viscosity ~ h
