"""issue 15, Rayleigh in 2D on large drops (slow suite): the oscillation
validation's lattice discs (validation._lattice_drops: a square lattice at
the liquid's spacing in the formed drops' interior state, the density field
preset, relaxed with the thermostat), settled before the kick, their n = 2
frequency against Rayleigh's law and against the elastic-capillary model
omega^2 = omega_R^2 + omega_G^2 with the periodic block's C' in the same
state (validation.shear_modulus.shear_wave), the damping against issue 15's
10% of 4 nu / R^2.

sigma is the Laplace law's planar-limit fit through the full mode's 2D drops,
as the report's oscillation section takes it (2.105 +- 0.049).  Measured
(one thread, deterministic):

| R | N | core pressure spread | R drift | omega/omega_R | model | G needed | gamma/visc |
|---|---|---|---|---|---|---|---|
| 14.98 | 1281 | 2.1% | 7e-7 | 1.994 +- 0.009 | 2.082 | 0.453 | 0.60 |
| 29.90 | 5100 | 2.1% | 3e-5 | 2.682 +- 0.021 | 2.766 | 0.472 | 0.59 |
| 39.86 | 9057 | 0.8% | 2e-5 | 3.056 +- 0.044 | 3.141 | 0.477 | 0.60 |

(the block's C' = 0.507 from the stress field, 0.537 from the wave).  The
ratio extrapolated linearly in 1/R through the three discs is 3.53 +- 0.16,
not 1: the elastic term omega_G ~ 1/R outgrows omega_R ~ R^-3/2.  The R = 40
disc is relaxed in two stages (t = 150, then 225: at 150 its core pressure
still spread by 8.8%).  With $SPH_SURFACE_CACHE a report's work/_surface_drops
the formed drops, relaxed discs and kicked records are read back (their
names carry hashes of the whole set-up); fresh, about 1.5 hours on a free
core.
"""
import os
import pathlib

import numpy as np
import pytest

from pysph_front.analysis import surface as asf
from pysph_front.validation import laplace, oscillation

pytestmark = pytest.mark.filterwarnings("ignore::pysph_front.SphWarning")

RADII = (15.0, 30.0, 40.0)


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    folder = os.environ.get("SPH_SURFACE_CACHE")
    return pathlib.Path(folder) if folder else tmp_path_factory.mktemp("work") / "_surface_drops"


@pytest.fixture(scope="module")
def sigma(cache):
    pts = laplace.measure("full", dims=(2,), cache=cache)[2]["points"]
    f = asf.laplace_fit_planar([p["R"] for p in pts], [p["dp"] for p in pts],
                               [p["dp_err"] for p in pts], 2)
    return f["sigma"], f["sigma_err"]


@pytest.fixture(scope="module")
def discs(sigma, cache):
    modulus = oscillation.disc_modulus(2, "full", cache.parent / "oscillation", cache)
    return {r0: oscillation.measure_disc(2, r0, "full", sigma[0], sigma[1], modulus, cache)
            for r0 in RADII}


def _print(d):
    s, m, f = d["settle"], d["model"], d["fit"]
    print(f"R = {d['R']:.2f}: core pressures {np.round(s['core_pressures'], 4)}, spread "
          f"{s['pressure_spread']:.3f}, drift {s['radius_drift']:.2e}; omega = {f['omega']:.5f} "
          f"+- {f['omega_err']:.5f}, ratio {d['ratio']:.3f}, model {m['ratio_pred']:.3f}; gamma "
          f"{f['gamma']:.5f} (viscous {d['gamma_visc']:.5f})")


def test_the_measured_discs_are_in_the_full_mode():
    assert set(RADII) <= set(oscillation.DISCS["full"][2])
    assert max(oscillation.DISCS["full"][2]) >= 40          # the size issue 15 names


@pytest.mark.parametrize("r0", RADII)
def test_the_disc_is_settled_before_the_kick(discs, r0):
    """The bulk pressure the same within 5% of dp at 0.2-0.65 R and R steady
    to 1e-3 over the window after the relaxation (a formed 70 or 90 block
    was not, at t = 150)."""
    d = discs[r0]
    _print(d)
    assert d["settle"]["settled"], d["settle"]
    assert abs(d["fit"]["offset"]) < 1e-3 * d["R"]           # no set: it does not yield


@pytest.mark.parametrize("r0", RADII)
def test_the_frequency_is_the_elastic_capillary_one(discs, r0):
    """omega^2 = omega_R^2 + omega_G^2 with the block's C' within two combined
    standard errors (the frequency's and the model's: sigma's and G's, the
    last the difference of G from the stress field and from the wave)."""
    d = discs[r0]
    _print(d)
    assert d["model"]["ok"], d["model"]
    assert d["model"]["omega_G2_measured"] > 0.5 * d["model"]["omega_G2_model"]


#: issue 15's targets on the discs, each missed with its measured cause
MISSED = {
    "rayleigh": "issue 15 not met: the lattice disc is an elastic solid; its n = 2 mode runs at "
                "sqrt(omega_R^2 + omega_G^2) with the lattice's C' = 0.51 (omega/omega_R = 1.99 "
                "at R = 15, 2.68 at R = 30, 3.06 at R = 40; the model 2.08, 2.77, 3.14), and "
                "the elastic term grows against capillarity with R",
    "damping": "issue 15 not met: the discs decay at 0.60, 0.59, 0.60 x 4 nu/R^2 (R = 15, 30, "
               "40); the block in the same state has a shear viscosity 0.78 eta in the mode's "
               "strain (shear_modulus.shear_wave's stress fit), which accounts for part of it"}


@pytest.mark.parametrize("target", [pytest.param(k, marks=pytest.mark.xfail(strict=True, reason=v))
                                    for k, v in MISSED.items()])
@pytest.mark.parametrize("r0", RADII)
def test_issue_targets_on_the_large_disc(discs, r0, target):
    """omega / omega_R within 3% of 1 (the law at this R; issue 15's target
    for the extrapolation), gamma within 10% of 4 nu / R^2."""
    d = discs[r0]
    _print(d)
    if target == "rayleigh":
        assert abs(d["ratio"] - 1) <= oscillation.TARGET_RATIO, d["ratio"]
    else:
        assert abs(d["fit"]["gamma"] / d["gamma_visc"] - 1) <= oscillation.TARGET_DAMPING


@pytest.mark.xfail(strict=True, reason="issue 15 not met: through R = 15, 30 and 40 the ratio "
                   "extrapolates to 3.53 at 1/R -> 0 (the elastic term of the lattice's C')")
def test_the_ratio_extrapolates_to_rayleigh(discs):
    R = [discs[r0]["R"] for r0 in RADII]
    ext = asf.extrapolate_inverse_radius(R, [discs[r0]["ratio"] for r0 in RADII],
                                         [discs[r0]["ratio_err_fit"] for r0 in RADII])
    print(f"extrapolated {ext['y_inf']:.3f} +- {ext['y_inf_err']:.3f}")
    assert abs(ext["y_inf"] - 1) <= oscillation.TARGET_RATIO
