"""heat_diffusion, finer (slow suite): 1D N = 400 and 2D N = 200^2, both
heat-flux forms, against the bounds of pysph_front.validation
.heat_diffusion (1.35 x the fitted max-error laws)."""
import pytest

from pysph_front.validation import heat_diffusion as V


@pytest.mark.parametrize("form", V.FORMS)
@pytest.mark.parametrize("kind,N", [("1d", 400), ("2d", 200)])
def test_conduction_fine(kind, N, form):
    r = V.one(kind, N, form)
    assert r.M["linf"] <= V.tolerance(kind, form, N), r.M
    # only the lattice bias of SPH's Laplacian at h = 1.2 dx is left
    assert abs(r.M["chi_ratio"] - 1) <= V.CHI_TOL, r.M
