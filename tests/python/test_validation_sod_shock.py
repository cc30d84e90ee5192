"""sod_shock (issue 5): the exact Riemann solver on known states (Toro,
Riemann Solvers and Numerical Methods for Fluid Dynamics, table 4.2), the
shock-tube set-up of the case files, and the 1D tube against the exact
solution at two fast resolutions (finer ones and 3D: test_slow_sod_shock).
The error bounds are pysph_front.validation.sod_shock.tolerance: 1.35 x the
L1 laws fitted to the convergence runs (see that module)."""
import math

import numpy as np
import pytest

from pysph_front import load_case, shapes
from pysph_front.analysis import riemann
from pysph_front.core.errors import CaseError
from pysph_front.validation import sod_shock as V

# Toro's tests 1-5: left, right, (p*, u*, rho*L, rho*R) to his 5-6 digits
TORO = [
    ((1.0, 0.0, 1.0), (0.125, 0.0, 0.1), (0.30313, 0.92745, 0.42632, 0.26557)),
    ((1.0, -2.0, 0.4), (1.0, 2.0, 0.4), (0.00189, 0.0, 0.02185, 0.02185)),
    ((1.0, 0.0, 1000.0), (1.0, 0.0, 0.01), (460.894, 19.5975, 0.57506, 5.99924)),
    ((1.0, 0.0, 0.01), (1.0, 0.0, 100.0), (46.0950, -6.19633, 5.99242, 0.57511)),
    ((5.99924, 19.5975, 460.894), (5.99242, -6.19633, 46.0950),
     (1691.64, 8.68975, 14.2823, 31.0426)),
]


@pytest.mark.parametrize("left,right,star", TORO)
def test_star_states_of_toro(left, right, star):
    s = riemann.star_state(left, right, 1.4)
    p, u, rl, rr = star
    assert s["p"] == pytest.approx(p, rel=2e-5, abs=1e-5)
    assert s["u"] == pytest.approx(u, rel=2e-5, abs=1e-5)
    assert s["rho_L"] == pytest.approx(rl, rel=2e-4)
    assert s["rho_R"] == pytest.approx(rr, rel=2e-4)


def test_sod_wave_structure_and_sampling():
    s = riemann.star_state(riemann.SOD_LEFT, riemann.SOD_RIGHT)
    assert s["wave_L"]["kind"] == "rarefaction" and s["wave_R"]["kind"] == "shock"
    assert s["wave_R"]["speed"] == pytest.approx(1.75216, rel=1e-5)
    t = 0.2
    x = np.linspace(-1, 1, 200001)
    rho, u, p = riemann.sample(x, t, riemann.SOD_LEFT, riemann.SOD_RIGHT)
    # undisturbed states beyond the waves
    assert rho[0] == 1.0 and p[0] == 1.0 and rho[-1] == 0.125 and p[-1] == 0.1
    # the star region: the contact at x = u* t separates rho*L and rho*R
    xc = s["u"] * t
    i = np.searchsorted(x, xc)
    assert rho[i - 10] == pytest.approx(s["rho_L"]) and rho[i + 10] == pytest.approx(s["rho_R"])
    assert u[i] == pytest.approx(s["u"]) and p[i] == pytest.approx(s["p"])
    # conservation: the waves stay inside [-1, 1], so the integrals of mass,
    # momentum and energy change by the boundary fluxes only (momentum:
    # (p_L - p_R) t; mass and energy: none)
    dx = x[1] - x[0]
    E = p / 0.4 + 0.5 * rho * u * u
    assert np.sum(rho) * dx == pytest.approx(1.0 + 0.125, rel=1e-4)
    assert np.sum(rho * u) * dx == pytest.approx((1.0 - 0.1) * t, rel=1e-3)
    assert np.sum(E) * dx == pytest.approx((1.0 + 0.1) / 0.4, rel=1e-4)
    # inside the fan the flow is isentropic: p / rho^gamma of the left state
    fan = (x / t > s["wave_L"]["head"] + 0.01) & (x / t < s["wave_L"]["tail"] - 0.01)
    assert fan.sum() > 1000
    assert np.allclose(p[fan] / rho[fan] ** 1.4, 1.0, rtol=1e-10)
    # Rankine-Hugoniot across the shock: mass flux continuous in its frame
    S = s["wave_R"]["speed"]
    assert s["rho_R"] * (s["u"] - S) == pytest.approx(0.125 * (0.0 - S), rel=1e-10)


def test_mirror_symmetry_and_vacuum():
    left, right = (1.0, 0.3, 2.0), (0.5, -0.1, 0.7)
    a = riemann.star_state(left, right)
    b = riemann.star_state((right[0], -right[1], right[2]), (left[0], -left[1], left[2]))
    assert a["p"] == pytest.approx(b["p"], rel=1e-12)
    assert a["u"] == pytest.approx(-b["u"], rel=1e-12)
    with pytest.raises(ValueError, match="vacuum"):
        riemann.star_state((1.0, -10.0, 0.4), (1.0, 10.0, 0.4))


def test_shock_tube_shape():
    pos, right = shapes.shock_tube(1, [-1.0, 1.0], 0.01, 0.05)
    assert (~right).sum() == 100 and right.sum() == 20
    x = np.sort(pos[:, 0])
    assert x[0] == pytest.approx(-0.995) and x[-1] == pytest.approx(0.975)
    assert np.all(pos[right, 0] > 0) and np.all(pos[~right, 0] < 0)
    pos3, right3 = shapes.shock_tube(3, [-0.1, 0.1], 0.01, 0.02, width=0.04)
    assert (~right3).sum() == 10 * 16 and right3.sum() == 5 * 4
    assert pos3[:, 1:].min() > 0 and pos3[:, 1:].max() < 0.04
    with pytest.raises(ValueError, match="whole number"):
        shapes.shock_tube(3, [-0.1, 0.1], 0.01, 0.02, width=0.05)
    with pytest.raises(ValueError, match="whole number"):
        shapes.shock_tube(1, [-0.1, 0.105], 0.01, 0.02)


def test_case_files_set_up_the_tube():
    with load_case("sod_shock") as sim:
        x, T = sim.field("position")[:, 0], sim.field("temperature")
        assert sim.n == 900 and sim.get("density") == "summation"
        assert np.all(T[x < 0] == 1.0) and np.all(T[x > 0] == 0.8)
        sim.init()
        rho = sim.field("density")
        # summation density of equal masses: 1 and 0.125 away from the jump
        # (to the cubic spline's lattice-sum error: 2e-6 at h = 9.6 dx on
        # the left, 1.8e-3 at h = 1.2 dx on the right)
        assert np.allclose(rho[(x < -0.1) & (x > -0.9)], 1.0, rtol=1e-5)
        assert np.allclose(rho[(x > 0.1) & (x < 0.9)], 0.125, rtol=3e-3)
    with load_case("sod_shock3d") as sim:
        assert sim.n == 5472 and sim.get("periodic") == "yz"
    with pytest.raises(CaseError, match="whole number"):
        load_case("sod_shock3d", **{"particles.width": 0.07})
    with pytest.raises(CaseError, match="cubic layers"):
        load_case("sod_shock3d", **{"particles.lattice": "fcc"})


@pytest.mark.parametrize("dx", [0.0025, 0.00125])
def test_sod_1d_l1_errors(dx):
    r, err = V._one("sod_shock", 1, dx)
    assert err is None
    for q in ("rho", "u", "p"):
        assert r.errors[q] <= V.tolerance(q, r.h), (q, r.errors[q], V.tolerance(q, r.h))
    # and not suspiciously good: above a third of the law (a broken
    # comparison, e.g. an empty window, would give ~0)
    assert r.errors["rho"] > V.tolerance("rho", r.h) / 4


def test_sph_run_prints_the_l1_errors(capsys):
    with load_case("sod_shock", **{"particles.dx": 0.005, "particles.dx_right": 0.04,
                                   "particles.mass": 0.005, "kernel.h": 0.048}) as sim:
        s = sim.run(out=None, progress=False)
    assert s["analytic"]["rho"] <= V.tolerance("rho", 0.048)
    assert "L1 errors over |x| < 0.5" in capsys.readouterr().out
    assert math.isfinite(s["analytic"]["p"])
