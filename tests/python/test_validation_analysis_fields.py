"""pysph_front.analysis.fields on synthetic data with known answers."""
import numpy as np
import pytest

from pysph_front.analysis import fields as af
from pysph_front import shapes


def test_reference_spacing():
    assert af.reference_spacing(1 / 0.73**2, 1.0, 2) == pytest.approx(0.73)
    assert af.reference_spacing(1 / 0.81**3, 1.0, 3) == pytest.approx(0.81)
    assert af.reference_spacing(2.0, 4.0, 1) == pytest.approx(2.0)


def test_pairing_counts_squeezed_pairs():
    pos = shapes.block([10, 10], dx=1.0)
    # move 6 particles to 0.3 of their right-hand neighbour: 12 paired
    idx = [0, 20, 40, 60, 80, 2]
    right = [10, 30, 50, 70, 90, 12]
    pos[idx] = pos[right] - [0.3, 0.0]
    p = af.pairing(pos, 1.0)
    assert p["paired_fraction"] == pytest.approx(12 / 100)
    assert p["min_nn_over_spacing"] == pytest.approx(0.3)
    assert p["median_nn_over_spacing"] == pytest.approx(1.0)
    assert af.pairing(shapes.block([6, 6], dx=0.5), 0.5)["paired_fraction"] == 0.0


def test_drop_pieces_two_blocks_and_strays():
    a = shapes.block([6, 6], 1.0)
    b = shapes.block([4, 4], 1.0) + [20.0, 0.0]
    strays = np.array([[0.0, 30.0], [40.0, 40.0], [40.0, 41.0]])   # 1 + a pair
    d = af.drop_pieces(np.concatenate([a, b, strays]), 1.0)
    assert d["drop_count"] == 2 and d["n_largest"] == 36 and d["n_shed"] == 3
    assert np.all(d["labels"][:36] == 0)


def test_drop_of_a_disc():
    dx, R = 0.73, 8.0
    pos = shapes.disc(R, dx) + [3.0, -2.0]
    d = af.drop_of(pos, 1.0, np.full(len(pos), 1 / dx**2))
    np.testing.assert_allclose(d["centre"], [3.0, -2.0], atol=1e-9)
    assert d["bulk_density"] == pytest.approx(1 / dx**2)
    assert d["radius_area"] == pytest.approx(R, rel=0.03)
    assert d["radius_gyration"] == pytest.approx(R, rel=0.03)


def test_neighbour_spread_known_fields():
    pos = shapes.block([12, 12], dx=1.0)
    interior = np.all(np.abs(pos) < 4.0, axis=1)
    # constant: no spread
    rms, dev = af.neighbour_spread(pos, np.full(len(pos), 0.3), 1.5)
    assert rms == pytest.approx(0.0, abs=1e-15)
    # linear: the neighbour mean of a symmetric neighbourhood is the value
    rms, dev = af.neighbour_spread(pos, 0.2 + 0.05 * pos[:, 0] - 0.01 * pos[:, 1], 1.5,
                                   mask=interior)
    assert rms == pytest.approx(0.0, abs=1e-13)
    # checkerboard +-1 with the 8 neighbours within 1.5: 4 of each sign, mean
    # 0, so each deviation is the value itself
    i = (np.floor(pos[:, 0]) + np.floor(pos[:, 1])).astype(int)
    check = np.where(i % 2 == 0, 1.0, -1.0)
    rms, dev = af.neighbour_spread(pos, check, 1.5, mask=interior)
    assert rms == pytest.approx(1.0)
    np.testing.assert_allclose(dev[interior], check[interior])
    # within 1.1 (4 neighbours of the other sign): deviation 2
    assert af.neighbour_spread(pos, check, 1.1, mask=interior)[0] == pytest.approx(2.0)


def test_neighbour_spread_lone_particles_left_out():
    pos = np.array([[0.0, 0.0], [1.0, 0.0], [10.0, 10.0]])
    rms, dev = af.neighbour_spread(pos, np.array([1.0, 3.0, 100.0]), 1.5)
    assert np.isnan(dev[2]) and dev[0] == pytest.approx(-2.0) and dev[1] == pytest.approx(2.0)
    assert rms == pytest.approx(2.0)


def test_roundness_circle_square_sphere():
    phi = np.linspace(-np.pi, np.pi, 3600, endpoint=False) + 1e-4
    circle = np.stack([np.cos(phi), np.sin(phi)], 1) * 5.0
    assert af.roundness(circle, [0, 0])["boundary_spread"] < 1e-12
    # the outline of a square: 24 bins of 15 degrees, a corner on a bin edge,
    # so the bins' maxima are 1 / cos 15, 1 / cos 30 and sqrt(2) (times 1/2 of
    # the side), each 8 times: max / min = sqrt(2) cos 15 deg
    s = np.linspace(-1, 1, 2001)
    one = np.ones_like(s)
    square = np.concatenate([np.stack([s, one], 1), np.stack([s, -one], 1),
                             np.stack([one, s], 1), np.stack([-one, s], 1)])
    r = af.roundness(square, [0, 0])
    assert r["boundary_max_over_min"] == pytest.approx(np.sqrt(2) * np.cos(np.pi / 12), rel=1e-3)
    maxima = np.array([1 / np.cos(np.pi / 12), 1 / np.cos(np.pi / 6), np.sqrt(2)])
    assert r["boundary_spread"] == pytest.approx(maxima.std() / maxima.mean(), rel=1e-3)
    # lattice shapes: the values the formation validation quotes
    assert af.roundness(shapes.block([20, 20], 1.0), [0, 0])["boundary_spread"] == \
        pytest.approx(0.127, abs=0.002)
    assert af.roundness(shapes.block([10, 10, 10], 0.81), [0, 0, 0])["boundary_spread"] == \
        pytest.approx(0.109, abs=0.002)
    assert af.roundness(shapes.sphere(5.0, 0.81), [0, 0, 0])["boundary_spread"] < 0.02
    assert af.roundness(shapes.disc(8.2, 0.72), [0, 0])["boundary_spread"] < 0.02
    # every 3D bin reached on a sphere shell
    rng = np.random.default_rng(3)
    v = rng.normal(size=(20000, 3))
    v /= np.linalg.norm(v, axis=1)[:, None]
    br = af.boundary_radii(4.0 * v, [0, 0, 0])
    assert br.shape == (72,) and np.allclose(br, 4.0)


def test_number_density_profile_of_a_uniform_disc():
    # uniform random points in a disc of radius 10, density n / (pi R^2)
    rng = np.random.default_rng(7)
    n, R = 400000, 10.0
    rr = R * np.sqrt(rng.uniform(size=n))
    phi = rng.uniform(0, 2 * np.pi, n)
    pos = np.stack([rr * np.cos(phi), rr * np.sin(phi)], 1)
    r, rho = af.number_density_profile(pos, 1.0, [0, 0], nbins=20, r_max=12.0)
    np.testing.assert_allclose(rho[r < 9.5], n / (np.pi * R**2), rtol=0.05)
    assert np.all(rho[r > 10.5] == 0)
    edges = np.linspace(0, 12.0, 21)
    assert np.sum(rho * np.pi * np.diff(edges**2)) == pytest.approx(n)
    # 3D: mass per shell volume, mass 2
    v = rng.normal(size=(n, 3))
    v *= (6.0 * rng.uniform(size=n) ** (1 / 3) / np.linalg.norm(v, axis=1))[:, None]
    r3, rho3 = af.number_density_profile(v, 2.0, [0, 0, 0], nbins=12, r_max=7.2)
    np.testing.assert_allclose(rho3[(r3 > 1.0) & (r3 < 5.5)], 2.0 * n / (4 / 3 * np.pi * 6.0**3),
                               rtol=0.05)


def test_smoothed_profile_of_a_uniform_disc_and_ball():
    rng = np.random.default_rng(8)
    n, R = 200000, 10.0
    rr = R * np.sqrt(rng.uniform(size=n))
    phi = rng.uniform(0, 2 * np.pi, n)
    pos = np.stack([rr * np.cos(phi), rr * np.sin(phi)], 1)
    r, rho = af.number_density_profile(pos, 1.0, [0, 0], nbins=40, r_max=14.0, sigma=0.5)
    np.testing.assert_allclose(rho[(r > 1.0) & (r < 8.5)], n / (np.pi * R**2), rtol=0.03)
    assert np.all(rho[r > 13.0] < 1e-6 * rho.max())
    # the edge smoothed by sigma: the half-density point stays at R
    i = af.interface(r, rho, n / (np.pi * R**2), 0.0)
    assert i["r_half"] == pytest.approx(R, abs=0.1)
    assert i["width"] == pytest.approx(2 * 1.2816 * 0.5, rel=0.15)   # 10-90 of a Gaussian edge
    v = rng.normal(size=(n, 3))
    v *= (6.0 * rng.uniform(size=n) ** (1 / 3) / np.linalg.norm(v, axis=1))[:, None]
    r3, rho3 = af.number_density_profile(v, 1.0, [0, 0, 0], nbins=30, r_max=8.0, sigma=0.4)
    np.testing.assert_allclose(rho3[(r3 > 1.0) & (r3 < 5.0)], n / (4 / 3 * np.pi * 6.0**3),
                               rtol=0.04)


def test_interface_of_a_tanh_profile():
    r = np.linspace(0, 20, 2001)
    R0, w, rho_l, rho_v = 8.0, 0.7, 1.9, 0.1
    prof = rho_v + (rho_l - rho_v) * 0.5 * (1 - np.tanh((r - R0) / w))
    i = af.interface(r, prof, rho_l, rho_v)
    assert i["r_half"] == pytest.approx(R0, abs=1e-3)
    assert i["width"] == pytest.approx(2 * w * np.arctanh(0.8), rel=1e-3)
    assert np.isnan(af.interface(r, np.full_like(r, 1.9), 1.9, 0.0)["r_half"])


def test_relative_drift():
    assert af.relative_drift([1.0, 1.5, 0.2], 2.0) == pytest.approx(0.4)
    P = np.array([[0.0, 0.0], [3.0, 4.0], [1.0, 0.0]])
    assert af.relative_drift(P, 10.0) == pytest.approx(0.5)
    assert np.isnan(af.relative_drift([1.0, 2.0], 0.0))


def test_kernels_state_of_a_paired_disc():
    """The kernels validation's metrics on a synthetic drop: a lattice disc
    at the liquid's spacing, then with a third of its particles paired."""
    from pysph_front.validation import kernels
    dx = kernels.LIQUID_SPACING
    pos = shapes.disc(8.0, dx)
    n = len(pos)
    rho, T, m = np.full(n, 1 / dx**2), np.full(n, 0.2), np.ones(n)
    s = kernels._state(pos, rho, m, T)
    assert s["clustered_fraction"] == 0 and s["paired_fraction"] == 0
    assert s["drop_count"] == 1 and s["n_shed"] == 0 and s["n_largest"] == n
    assert s["spacing"] == pytest.approx(dx)
    assert s["bulk_over_liquid"] == pytest.approx(1 / dx**2 / 1.894, rel=2e-3)
    # move every third particle onto 0.2 dx of its right-hand neighbour
    paired = pos.copy()
    moved = 0
    for i in range(0, n, 3):
        j = np.nonzero(np.all(np.isclose(pos, pos[i] + [dx, 0.0]), axis=1))[0]
        if j.size and j[0] % 3:
            paired[i] = pos[j[0]] - [0.2 * dx, 0.0]
            moved += 1
    s = kernels._state(paired, rho, m, T)
    assert s["paired_fraction"] == pytest.approx(2 * moved / n)
    assert s["min_nn_over_spacing"] == pytest.approx(0.2)
    assert s["drop_count"] == 1 and s["n_shed"] == 0
    # a far particle is shed
    far = np.concatenate([pos, [[40.0, 0.0]]])
    s = kernels._state(far, np.append(rho, rho[0]), np.ones(n + 1), np.full(n + 1, 0.2))
    assert s["n_shed"] == 1 and s["drop_count"] == 1
