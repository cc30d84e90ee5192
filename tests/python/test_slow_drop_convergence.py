"""issue 15: the same physical drop at two resolutions (pysph_front.
validation.drop_convergence.measure_scale with h, H, dx, mass and dt scaled
by s = 1 and 0.8): in 2D laplace2d's 20 x 20 drop and slab2d, in 3D
laplace3d's 12^3 drop and slab3d (12 x 24 x 12 at s = 1).

Measured (2D 2026-12-16, 3D 2026-12-24; one thread): 2D R = 8.397 and
8.400, bulk density 1.8057 and 1.8046, slab sigma 2.024 and 1.629 (0.805 x:
sigma follows the cohesion's range H = 2 s), omega / omega_R = 1.32 and 1.35
at R = 8.4; 3D R = 6.101 at s = 1, bulk density 1.8164, slab sigma 2.268,
omega / omega_R = 1.11.
"""
import pytest

from pysph_front.validation import drop_convergence

pytestmark = pytest.mark.filterwarnings("ignore::pysph_front.SphWarning")


@pytest.fixture(scope="module", params=[2, 3], ids=["2d", "3d"])
def points(request, tmp_path_factory):
    cache = tmp_path_factory.mktemp(f"drops{request.param}d")
    return [drop_convergence.measure_scale(s, "full", cache, dim=request.param)
            for s in (1.0, 0.8)]


def test_radius_and_bulk_density_are_those_of_the_same_drop(points):
    a, b = points
    # the mass and the liquid's density fix R: resolution moves it by the
    # interface's share of the area, here below 0.5%
    assert abs(b["R"] / a["R"] - 1) < 0.005
    assert abs(b["rho"] / a["rho"] - 1) < 0.005
    assert abs(b["rho_field"] / a["rho_field"] - 1) < 0.005


def test_sigma_scales_with_the_cohesion_range(points):
    # a mean-field van der Waals interface: sigma ~ a rho_l^2 x the range H
    a, b = points
    assert abs((b["sigma"] / a["sigma"]) / (b["s"] / a["s"]) - 1) < 0.05
