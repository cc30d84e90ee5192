"""issue 15, the n = 2 mode of 3D drops up to R ~ 15 (slow suite): the
oscillation validation's 3D drops, laplace3d's formed cubes of 10^3-16^3 and
20^3 and a 30^3 cube (dx = 0.825, R = 5.1-15.3, up to 27 000 particles),
kicked at rest and recorded for two periods, against Rayleigh's
omega^2 = 8 sigma / (rho R^3) (sigma: the Laplace law's planar-limit fit
through laplace3d's drops, 2.209 +- 0.023) and Lamb's damping 5 nu / R^2.

Measured (one thread; the 30^3 kick on two):

| block | R | omega/omega_R | gamma / (5 nu/R^2) |
|---|---|---|---|
| 10 | 5.09 | 1.019 | 1.01 |
| 12 | 6.10 | 1.099 | 0.91 |
| 14 | 7.12 | 1.142 | 1.15 |
| 16 | 8.14 | 1.245 | 1.11 |
| 20 | 10.18 | 1.257 | 1.32 |
| 30 | 15.27 | 1.548 | 1.63 |

The ratio grows with R, as in 2D: the formed drops respond as elastic
solids (shear_modulus section), so the extrapolation to 1/R -> 0 does not
reach 1 (through all six: 1.71 +- 0.08; issue 15's 3%: missed), and Lamb's
rate within 10% holds only at R = 5-6.  With $SPH_SURFACE_CACHE a report's work/_surface_drops the
formed drops and kicked records are read back (their names carry hashes of
the whole set-up, and the Laplace fit comes from the report's
work/laplace/ when $SPH_SURFACE_CACHE's folder has one); fresh, about
2.5 hours on a free core.
"""
import os
import pathlib

import pytest

from pysph_front.validation import oscillation

pytestmark = pytest.mark.filterwarnings("ignore::pysph_front.SphWarning")

#: issue 15's damping target (10% of Lamb's rate) per block: met (True) or
#: missed, as measured
DAMPING_MET = {10: True, 12: True, 14: False, 16: False, 20: False, 30: False}


@pytest.fixture(scope="module")
def drops(tmp_path_factory):
    folder = os.environ.get("SPH_SURFACE_CACHE")
    cache = pathlib.Path(folder) if folder else tmp_path_factory.mktemp("work") / "_surface_drops"
    res = oscillation.measure("full", cache.parent / "oscillation", dims=(3,))[3]
    return {d["n"]: d for d in res["drops"]}, res


def test_the_3d_drops_reach_the_issue_size(drops):
    by_n, _ = drops
    assert set(by_n) == set(oscillation.BLOCKS["full"][3])
    assert max(d["R"] for d in by_n.values()) >= 14.5          # issue 15: R ~ 15 in 3D


def test_the_smallest_drops_follow_rayleigh(drops):
    """R = 5.1 and 6.1: within the section's 10% of Rayleigh."""
    by_n, _ = drops
    for n in (10, 12):
        assert abs(by_n[n]["ratio"] - 1) <= oscillation.PERIOD_TOL, (n, by_n[n]["ratio"])


def test_the_ratio_grows_with_the_radius(drops):
    """The elastic signature: omega / omega_R rises from R = 5 to R = 15
    (capillarity alone would keep it at 1 or bring it down to 1)."""
    by_n, _ = drops
    assert by_n[30]["ratio"] > by_n[10]["ratio"] + 0.1


_MISSED = ("issue 15 not met at this R: the decay rate is outside 10% of Lamb's 5 nu / R^2 "
           "(the module docstring's table)")


@pytest.mark.parametrize("n", [n if met else pytest.param(
    n, marks=pytest.mark.xfail(strict=True, reason=_MISSED)) for n, met in DAMPING_MET.items()])
def test_damping_against_lamb(drops, n):
    """gamma within issue 15's 10% of 5 nu / R^2 on the drop's record."""
    d = drops[0][n]
    assert abs(d["fit"]["gamma"] / d["gamma_visc"] - 1) <= oscillation.TARGET_DAMPING


@pytest.mark.xfail(strict=True, reason="issue 15 not met: the 3D ratio rises with R (1.02 at "
                   "R = 5.1 to 1.55 at R = 15.3), so its extrapolation to 1/R -> 0 is far from 1")
def test_the_ratio_extrapolates_to_rayleigh(drops):
    _, res = drops
    assert abs(res["extrapolation"]["y_inf"] - 1) <= oscillation.TARGET_RATIO
