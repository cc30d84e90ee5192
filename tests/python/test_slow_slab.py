"""The planar slabs in full (pysph_front.validation.slab.measure; cases
slab2d, slab3d): the interfaces' sigma (Kirkwood-Buff less the strained
lattice bulk's share) against the Laplace law's planar limit, the same
sigma from a slab of twice the rows, the liquid density against the
binodal, no vapour.

Measured (session 6; against the Laplace drops of the full report of
2026-12-25 refitted with p0 = 0: 2D 2.105 +- 0.048, 3D 2.209 +- 0.023): 2D
sigma = 2.109 (plain integral 2.024: the bulk's p_N - p_T = -0.0078 x the
thickness), 60 rows 2.109 (plain 1.934); 3D 2.268 +- 0.003 (plain 2.393;
+2.7%), 48
rows 2.299 +- 0.013 (plain 2.484: +1.3% where the plain integral moves by
+3.8%, the thick slab still breathing across).  The runs are
deterministic at a fixed thread count, so the expected failure is strict.
"""
import pytest

from pysph_front.validation import slab

pytestmark = pytest.mark.filterwarnings("ignore::pysph_front.SphWarning")


@pytest.fixture(scope="module", params=[2, 3])
def measured(request):
    return request.param, slab.measure(request.param, "full")


def test_liquid_density_on_the_binodal(measured):
    dim, r = measured
    assert abs(r["bulk_density"] - r["rho_l"]) / r["rho_l"] <= slab.RHO_TOL


def test_no_vapour(measured):
    assert measured[1]["escaped"] == 0


def test_sigma_slab_against_laplace(measured):
    dim, r = measured
    ls = slab.SIGMA_LAPLACE_PLANAR_REPORT[dim][0]
    assert abs(r["sigma"] - ls) / ls <= slab.AGREE


def test_sigma_does_not_depend_on_the_thickness(measured, request):
    dim, r = measured
    if dim == 3:
        request.applymarker(pytest.mark.xfail(
            strict=True, reason="issue 15: the 3D slab of 48 rows gives 2.299 +- 0.013 against "
            "2.268 +- 0.003 at 24 rows (+1.3%; the plain integral +3.8%): formed to t = 20 "
            "only, it still breathes across (bulk p_N -0.045 over t = 20-30)"))
    t = slab.measure(dim, "full", rows=slab.THICK["full"][dim])
    assert abs(t["sigma"] - r["sigma"]) / r["sigma"] <= slab.THICK_TOL
    # the plain integral does: the strained bulk's share grows with the rows
    assert abs(t["sigma_kb"] - r["sigma_kb"]) > 5 * abs(t["sigma"] - r["sigma"])
