"""The laws of the surface cases, asserted on libsph runs (slow suite):
Laplace (dp linear in 1/R, sigma against docs/cases.md's reference) on 2D drops
formed as drop2d, and Rayleigh (the n = 2 period) with docs/cases.md's expected
excess for drops this small; Rayleigh's law itself and the damping of the
R = 12.6 drop are not met yet (strict expected failures naming issue 15).

The drops are those of pysph_front.validation.laplace / oscillation in full
mode (R = 8.4-21 for Laplace, docs/cases.md used 8-16; 8.4 and 12.6 for the
oscillation), formed once and shared through a snapshot cache.  About 5
minutes on 2 free cores.
"""
import math
import os
import pathlib

import numpy as np
import pytest

from pysph_front.analysis import surface as asf
from pysph_front.validation import laplace, oscillation

#: docs/cases.md (an independent implementation, drop2d parameters)
SIGMA_REF, SIGMA_REF_ERR = 1.96, 0.21
#: its omega / omega_Rayleigh (with SIGMA_REF) at R = 8.2 and 12.3
RATIO_REF = ((8.2, 1.31), (12.3, 1.245))
BLOCKS_LAPLACE = (20, 25, 30, 40, 50)   # R = 8.4, 10.5, 12.6, 16.8, 21.0
BLOCKS_OSC = (20, 30)                   # R = 8.4, 12.6


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    """Where the formed drops are kept: $SPH_SURFACE_CACHE (e.g. a report's
    work/_surface_drops: snapshots are named by a hash of the whole set-up,
    so only identical drops are reused), else a fresh folder."""
    folder = os.environ.get("SPH_SURFACE_CACHE")
    return pathlib.Path(folder) if folder else tmp_path_factory.mktemp("surface_drops")


@pytest.fixture(scope="module")
def laplace2d(cache, monkeypatch_module):
    monkeypatch_module.setitem(laplace.BLOCKS["full"], 2, BLOCKS_LAPLACE)
    return laplace.measure("full", dims=(2,), cache=cache)[2]


@pytest.fixture(scope="module")
def monkeypatch_module():
    mp = pytest.MonkeyPatch()
    yield mp
    mp.undo()


def test_laplace_2d_linear_in_inverse_radius(laplace2d):
    """dp = p0 + sigma / R: a straight line within the errors (each drop's
    error: the quenched spread of its particles' virial pressures, the
    choice of the bulk radius, the time series), sigma > 0, p0 (the
    pressure outside, vacuum) zero within 3 of its standard errors."""
    fit = laplace2d["fit"]
    print({k: fit[k] for k in ("sigma", "sigma_err", "p0", "p0_err", "chi2_red", "r2")})
    for p in laplace2d["points"]:
        print(p["block"], p["R"], p["dp"], p["dp_err"], p["dp_eos"])
    assert not laplace2d["failed"]
    assert fit["chi2_red"] <= laplace.CHI2_MAX
    assert fit["r2"] >= 0.97
    assert fit["sigma"] > 0 and fit["sigma_err"] < 0.15 * fit["sigma"]
    assert abs(fit["p0"]) <= 3 * fit["p0_err"]


def test_laplace_2d_sigma_against_cases(laplace2d):
    """sigma over docs/cases.md's radii agrees with its 1.96 +- 0.21 within two
    combined standard errors."""
    fit = laplace2d["fit"]
    comb = math.hypot(fit["sigma_err"], SIGMA_REF_ERR)
    assert abs(fit["sigma"] - SIGMA_REF) <= 2 * comb, (fit["sigma"], fit["sigma_err"])


def expected_ratio(R, sigma, sigma_err):
    """omega / omega_Rayleigh(sigma) expected at R, and its standard error.

    docs/cases.md's two ratios, linear in 1/R (r = 1.115 + 1.60 / R through
    them), were taken with sigma = 1.96 +- 0.21; Rayleigh's omega goes as
    sqrt(sigma), so with our sigma the same frequencies give r sqrt(1.96 /
    sigma).  Its uncertainty: the two sigmas (delta r / r = delta sigma /
    2 sigma each: 5.4% and ours), nothing for docs/cases.md's frequencies, which
    it quotes without error."""
    (R1, r1), (R2, r2) = RATIO_REF
    slope = (r1 - r2) / (1 / R1 - 1 / R2)
    r_cases = r2 + slope * (1 / R - 1 / R2)
    r = r_cases * math.sqrt(SIGMA_REF / sigma)
    rel = math.hypot(SIGMA_REF_ERR / (2 * SIGMA_REF), sigma_err / (2 * sigma))
    return r, r * rel


@pytest.fixture(scope="module")
def oscillation2d(laplace2d, cache, monkeypatch_module):
    monkeypatch_module.setitem(oscillation.BLOCKS["full"], 2, BLOCKS_OSC)
    fit = laplace2d["fit"]
    return [oscillation.measure_drop(2, n, "full", fit["sigma"], cache) for n in BLOCKS_OSC], fit


def _report(d, fit):
    r_exp, e_exp = expected_ratio(d["R"], fit["sigma"], fit["sigma_err"])
    print(f"R = {d['R']:.2f}: omega = {d['fit']['omega']:.5f} +- {d['fit']['omega_err']:.5f}, "
          f"ratio {d['ratio']:.3f}, expected {r_exp:.3f} +- {e_exp:.3f}, gamma "
          f"{d['fit']['gamma']:.4f} (viscous {d['gamma_visc']:.4f}), fit residual / "
          f"amplitude {d['fit']['rms'] / d['fit']['amplitude']:.3f}")
    return r_exp, e_exp


# The R = 12.6 drop's record is not one damped cosine (the drop yields and
# sets), and its frequency moves with round-off: it ran at 1.42 x Rayleigh
# (a strict xfail) until the Verlet lists (issue 13: another order of the
# pair sums) and the stress field's rate evaluation before the record
# (issue 15), and at 1.22 x since (expected 1.17 +- 0.07): it passes, which
# says as much about that sensitivity as about the drop.
@pytest.mark.parametrize("k", [0, 1])
def test_rayleigh_2d_period_against_cases(oscillation2d, k):
    """The n = 2 angular frequency of each drop (R = 8.4, 12.6) against
    docs/cases.md's small-drop excess over Rayleigh (expected_ratio: its ratios
    brought to our sigma, 1.21 +- 0.07 at R = 8.4 and 1.15 +- 0.07 at
    R = 12.6 for sigma = 2.28 +- 0.13) within two standard errors (its and
    the frequency fit's, sub-window spread included), as the report's
    docs/cases.md rows; and the drop is faster than Rayleigh."""
    drops, fit = oscillation2d
    d = drops[k]
    r_exp, e_exp = _report(d, fit)
    assert d["fit"]["converged"]
    assert d["ratio"] > 1.0
    e = math.hypot(e_exp, d["ratio_err_fit"])
    assert abs(d["ratio"] - r_exp) <= 2 * e, (d["R"], d["ratio"], r_exp, e)


@pytest.mark.xfail(strict=True, reason="2D Rayleigh not met: the formed 2D drops oscillate "
                   "13-53% faster than omega_Rayleigh (planar-limit sigma), an elastic response "
                   "of the particle packing (a square lattice: C' = 0.24 measured in a periodic "
                   "block, with each drop's lattice orientations omega^2 = omega_R^2 + "
                   "omega_G^2 explains R = 8.4 to 16.8: the report's shear_modulus section); "
                   "nothing measured at fixed "
                   "physics takes G to zero, particle shifting (G unchanged at A = 3, 12) and "
                   "amorphous starts relaxed by shifting (G = 0.21, 0.29) included (issue 15)")
@pytest.mark.parametrize("k", range(len(BLOCKS_OSC)))
def test_rayleigh_2d_law(oscillation2d, k):
    """Rayleigh's law itself, omega^2 = 6 sigma / (rho R^3), for each drop at
    the report's tolerance (oscillation.PERIOD_TOL)."""
    drops, fit = oscillation2d
    d = drops[k]
    _report(d, fit)
    assert abs(d["ratio"] - 1) <= oscillation.PERIOD_TOL, (d["R"], d["ratio"])


@pytest.mark.parametrize("k", [0, pytest.param(1, marks=pytest.mark.xfail(
    strict=True, reason="the R = 12.6 drop decays at 2.7 x 4 nu / R^2 (its record is not "
    "one damped cosine: the drop yields and sets); issue 15 is to bring the damping within "
    "10% of the viscous rate"))])
def test_rayleigh_2d_damping(oscillation2d, k):
    """The decay rate of the n = 2 mode against the viscous 4 nu / R^2
    (docs/cases.md §3.3: 'close to') at the report's tolerance, oscillation.DAMPING_TOL
    = 30%: the size of the sub-window spread of gamma plus the
    O(gamma/omega)^2 ~ 6% corrections to Lamb's small-viscosity rate at
    this R.  Every drop decays (gamma > 0)."""
    drops, fit = oscillation2d
    d = drops[k]
    _report(d, fit)
    assert d["fit"]["gamma"] > 0
    assert abs(d["fit"]["gamma"] / d["gamma_visc"] - 1) <= oscillation.DAMPING_TOL, d["R"]


def test_expected_ratio_reproduces_cases():
    r, e = expected_ratio(8.2, SIGMA_REF, 0.0)
    assert r == pytest.approx(1.31) and e == pytest.approx(1.31 * SIGMA_REF_ERR / (2 * 1.96))
    assert expected_ratio(12.3, SIGMA_REF, 0.0)[0] == pytest.approx(1.245)
    assert np.isfinite(asf.rayleigh_omega(2, 2.0, 1.8, 10.0, 2))
