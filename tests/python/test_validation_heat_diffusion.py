"""heat_diffusion (issue 5): the analytic solutions, the temperature
profiles of the case format, and conduction alone in 1D (step, N = 100) and
2D (Gaussian, N = 50^2) for both heat-flux forms (N = 400 / 200^2:
test_slow_heat_diffusion).  Bounds: pysph_front.validation.heat_diffusion
.tolerance, 1.35 x the max-error laws fitted to the convergence runs
(single_step levels off at fixed h/dx; two_step falls as 1/N in 1D)."""
import numpy as np
import pytest

from pysph_front import load_case
from pysph_front.cases import profiles
from pysph_front.core.errors import CaseError
from pysph_front.validation import heat_diffusion as V


def test_exact_solutions():
    x = np.linspace(0, 1, 2001)[:-1]
    # the step: tends to the initial step as t -> 0; heat conserved
    T = V.exact_step(x, 1e-6)
    assert np.mean(np.abs(T - np.where(x < 0.5, 1.0, 2.0))) < 1e-3
    assert np.mean(V.exact_step(x, 50.0)) == pytest.approx(1.5, rel=1e-9)
    # the Gaussian: the integral of T - 1 is conserved (2 pi s0^2 in 2D)
    x2 = x[::5]
    g = np.stack(np.meshgrid(x2, x2, indexing="ij"), axis=-1).reshape(-1, 2)
    for t in (0.0, 3.2, 10.0):
        excess = (V.exact_gaussian(g, t) - 1.0).mean()
        assert excess == pytest.approx(2 * np.pi * V.S0**2, rel=1e-6)
    assert V.exact_gaussian(np.array([[0.5, 0.5]]), 3.2)[0] == pytest.approx(1.5, rel=1e-6)


def test_profiles_and_case_files():
    pos = np.array([[0.2], [0.7]])
    assert profiles.step(pos, 1.0, 2.0, 0.5) == pytest.approx([1.0, 2.0])
    with load_case("heat_diffusion2d") as sim:
        T, p = sim.field("temperature"), sim.field("position")
        assert T.max() == pytest.approx(1 + np.exp(-2 * 0.01**2 / (2 * 0.08**2)))
        assert V.exact_gaussian(p, 0.0) == pytest.approx(T, abs=1e-5)    # (images)
        sim.init()
        assert np.all(sim.field("density") == 1.0)
    with pytest.raises(CaseError, match="choices"):
        load_case("heat_diffusion", **{"particles.temperature_profile": "ramp"})
    with pytest.raises(CaseError, match="not used"):
        load_case("heat_diffusion", **{"particles.temperature_width": 0.1})


@pytest.mark.parametrize("form", V.FORMS)
@pytest.mark.parametrize("kind,N", [("1d", 100), ("2d", 50)])
def test_conduction(kind, N, form):
    r = V.one(kind, N, form)
    assert r.M["linf"] <= V.tolerance(kind, form, N), r.M
    assert r.moved < 1e-3          # conduction alone: nothing moves
    # (chi_eff / chi is checked at the finest resolutions, where only the
    # lattice bias is left: test_slow_heat_diffusion)


def test_sph_run_prints_the_error(capsys):
    with load_case("heat_diffusion") as sim:
        s = sim.run(out=None, progress=False)
    assert s["analytic"]["linf"] <= V.tolerance("1d", "single_step", 100)
    assert "analytic solution" in capsys.readouterr().out
