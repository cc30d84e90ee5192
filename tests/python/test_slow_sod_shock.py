"""sod_shock, finer (slow suite): 1D at h = 0.006 and 3D at h = 0.024
against the bounds of pysph_front.validation.sod_shock (1.35 x the fitted
L1 laws), the L1 convergence order, and 3D against 1D at equal h."""
import pytest

from pysph_front.validation import sod_shock as V


def test_sod_1d_fine_and_order():
    r1, e1 = V._one("sod_shock", 1, 0.00125)
    r2, e2 = V._one("sod_shock", 1, 0.000625)
    assert e1 is None and e2 is None
    for q in ("rho", "u", "p"):
        assert r2.errors[q] <= V.tolerance(q, r2.h)
        p = V.order(r1.errors[q], r2.errors[q])
        assert 0.6 <= p <= 1.2, (q, p)       # a shock: first order at best


def test_sod_3d_matches_1d_at_equal_h():
    r3, e3 = V._one("sod_shock3d", 3, 0.01)
    r1, e1 = V._one("sod_shock", 1, 0.0025)
    assert e3 is None and e1 is None
    assert r3.h == pytest.approx(r1.h)
    for q in ("rho", "u", "p"):
        assert r3.errors[q] <= V.tolerance(q, r3.h)
    assert 0.8 <= r3.errors["rho"] / r1.errors["rho"] <= 1.25
    # the periodic cross-section keeps the flow one-dimensional
    assert r3.errors["transverse_u"] < 0.05
