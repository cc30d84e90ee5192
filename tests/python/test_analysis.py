"""Drop metrics on synthetic data with known answers (no libsph needed)."""
import numpy as np
import pytest

from pysph_front import analysis, shapes


def brute_pairs(pos, rc):
    d = np.sqrt(((pos[:, None] - pos[None]) ** 2).sum(-1))
    i, j = np.nonzero(np.triu(d < rc, 1))
    return set(zip(i.tolist(), j.tolist()))


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_pairs_match_brute_force(dim):
    rng = np.random.default_rng(1)
    pos = rng.uniform(-5, 5, size=(300, dim))
    i, j, d = analysis.pairs_within(pos, 1.3)
    assert set(zip(i.tolist(), j.tolist())) == brute_pairs(pos, 1.3)
    np.testing.assert_allclose(d, np.sqrt(((pos[i] - pos[j]) ** 2).sum(1)))


def test_disc_metrics():
    dx, R = 0.73, 8.0
    pos = shapes.disc(R, dx)
    n = len(pos)
    rho = np.full(n, 1 / dx**2)
    m = analysis.drop_metrics(pos, 1.0, rho)
    assert m["drop_count"] == 1 and m["n_drop"] == n
    assert m["bulk_density"] == pytest.approx(1 / dx**2)
    assert m["radius_area"] == pytest.approx(R, rel=0.03)
    assert m["radius_gyration"] == pytest.approx(R, rel=0.03)
    assert m["median_nn"] == pytest.approx(dx)
    assert m["clustered_fraction"] == 0.0
    assert m["min_pair_over_median"] == pytest.approx(1.0)
    np.testing.assert_allclose(m["centre"], 0.0, atol=1e-9)


def test_sphere_metrics():
    pos = shapes.sphere(6.0, 0.81)
    m = analysis.drop_metrics(pos, 1.0, np.full(len(pos), 1 / 0.81**3))
    assert m["radius_area"] == pytest.approx(6.0, rel=0.04)
    assert m["radius_gyration"] == pytest.approx(6.0, rel=0.04)


def test_bulk_density_uses_the_centre():
    pos = shapes.disc(10.0, 1.0)
    r = np.sqrt((pos**2).sum(1))
    rho = np.where(r < 6.0, 1.8, 0.5)          # dense core, light rim
    m = analysis.drop_metrics(pos, 1.0, rho)
    assert m["bulk_density"] == pytest.approx(1.8)


def test_clustering_pairs():
    pos = shapes.block([10, 10], dx=1.0)
    pos[:20] += [0.3, 0.0]          # squeeze 10 particles toward neighbours
    pos[:20:2] -= [0.3, 0.0]
    c = analysis.clustering(pos)
    assert c["median_nn"] == pytest.approx(1.0)
    assert c["min_pair_over_median"] == pytest.approx(0.7)
    assert c["clustered_fraction"] == 0.0
    pos[0] = pos[1] + [0.2, 0.0]
    c = analysis.clustering(pos)
    assert c["clustered_fraction"] == pytest.approx(2 / 100)
    assert c["min_pair_over_median"] == pytest.approx(0.2)


def test_drop_count_and_largest_drop():
    pos, lab = shapes.two_drops(2, 5.0, dx=1.0, gap=4.0)
    big = shapes.disc(7.0, 1.0, centre=[0, 40])
    vapour = np.array([[100.0, 100.0], [-100.0, 50.0]])
    allpos = np.concatenate([pos, big, vapour])
    assert analysis.drop_count(allpos) == 5
    assert analysis.drop_count(allpos, min_size=10) == 3
    m = analysis.drop_metrics(allpos, 1.0, np.ones(len(allpos)))
    assert m["n_drop"] == len(big)
    np.testing.assert_allclose(m["centre"], [0, 40], atol=1e-9)
    labels = analysis.components(allpos, 1.5)
    assert np.count_nonzero(labels == 0) == len(big)


def test_radial_profile():
    pos = shapes.disc(10.0, 0.5)
    r = np.sqrt((pos**2).sum(1))
    mid, mean, count = analysis.radial_profile(pos, r, [0, 0], nbins=10, r_max=10.0)
    assert len(mid) == 10 and count.sum() == len(pos)
    np.testing.assert_allclose(mean[1:], mid[1:], atol=0.3)


def test_single_and_empty():
    c = analysis.clustering(np.zeros((1, 2)))
    assert np.isnan(c["median_nn"])
    i, j, d = analysis.pairs_within(np.zeros((0, 3)), 1.0)
    assert len(i) == 0
