"""Lattices, shapes and velocity fields (pure numpy, no libsph needed)."""
import numpy as np
import pytest

from pysph_front import lattice, shapes, velocity


def nn_dist(pos):
    d = np.sqrt(((pos[:, None, :] - pos[None, :, :]) ** 2).sum(-1))
    np.fill_diagonal(d, np.inf)
    return d.min(axis=1)


@pytest.mark.parametrize("kind,counts", [("line", [7]), ("square", [4, 5]),
                                         ("hex", [4, 6]), ("cubic", [3, 4, 2]),
                                         ("fcc", [2, 2, 2])])
def test_spacing_and_count(kind, counts):
    pos = lattice.generate(kind, counts, dx=0.7)
    per_cell = 4 if kind == "fcc" else 1
    assert pos.shape == (per_cell * np.prod(counts), lattice.KINDS[kind])
    assert pos.dtype == np.float64 and pos.flags.c_contiguous
    np.testing.assert_allclose(nn_dist(pos), 0.7, rtol=1e-12)


@pytest.mark.parametrize("kind", list(lattice.KINDS))
def test_number_density(kind):
    dim = lattice.KINDS[kind]
    pos = lattice.covering(kind, 6.0, dx=0.9)
    inner = np.all(np.abs(pos) <= 4.0, axis=1)   # away from the edges
    # count points in a centred cube of half width L (edge effects O(1/L))
    L = 4.0
    dens = inner.sum() / (2 * L) ** dim
    assert dens == pytest.approx(lattice.number_density(kind, 0.9), rel=0.3)
    assert lattice.spacing_for_density(kind, lattice.number_density(kind, 0.9)) == pytest.approx(0.9)


def test_covering_has_origin():
    for kind in lattice.KINDS:
        pos = lattice.covering(kind, 3.0, dx=1.1)
        assert np.min(np.abs(pos).sum(axis=1)) < 1e-12, kind


def test_bad_kind():
    with pytest.raises(ValueError, match="lattices: line, square"):
        lattice.generate("triangle", [3, 3])
    with pytest.raises(ValueError, match="not 3D"):
        shapes.block([3, 3, 3], lattice="hex")


def test_block_centred():
    pos = shapes.block([20, 20], dx=1.0, centre=[1.0, -2.0])
    assert pos.shape == (400, 2)
    np.testing.assert_allclose((pos.min(0) + pos.max(0)) / 2, [1.0, -2.0])
    np.testing.assert_allclose(np.ptp(pos, axis=0), [19.0, 19.0])


@pytest.mark.parametrize("dim,kind", [(2, "square"), (2, "hex"), (3, "cubic"), (3, "fcc")])
def test_ball(dim, kind):
    R, dx = 6.0, 0.8
    pos = shapes.ball(dim, R, dx, kind, centre=np.full(dim, 3.0))
    r = np.sqrt(((pos - 3.0) ** 2).sum(1))
    assert r.max() <= R + 1e-9
    vol = np.pi * R**2 if dim == 2 else 4 / 3 * np.pi * R**3
    assert len(pos) == pytest.approx(vol * lattice.number_density(kind, dx), rel=0.1)
    np.testing.assert_allclose(pos.mean(0), 3.0, atol=1e-9)   # symmetric


def test_two_drops():
    pos, lab = shapes.two_drops(2, 5.0, dx=1.0, gap=2.0, offset=3.0)
    a, b = pos[lab == 0], pos[lab == 1]
    assert len(a) == len(b)
    np.testing.assert_allclose(b.mean(0) - a.mean(0), [12.0, 3.0], atol=1e-9)
    vel = velocity.approaching(lab, 0.5, 2)
    np.testing.assert_allclose(vel.sum(0), 0.0)
    assert np.all(vel[lab == 0, 0] == 0.25) and np.all(vel[lab == 1, 0] == -0.25)


def test_uniform():
    pos = shapes.block([3, 3])
    v = velocity.uniform(pos, [1.0, -2.0])
    assert v.shape == (9, 2) and np.all(v == [1.0, -2.0])
    with pytest.raises(ValueError):
        velocity.uniform(pos, [1.0, 2.0, 3.0])


def _divergence_free(fun, pos, h=1e-5):
    """Finite-difference divergence of the velocity field at pos."""
    dim = pos.shape[1]
    div = np.zeros(len(pos))
    for k in range(dim):
        e = np.zeros(dim)
        e[k] = h
        div += (fun(pos + e)[:, k] - fun(pos - e)[:, k]) / (2 * h)
    return div


@pytest.mark.parametrize("dim,mode", [(2, 2), (2, 3), (3, 2), (3, 3)])
def test_oscillation(dim, mode):
    R = 5.0
    pos = shapes.ball(dim, R, 0.5)
    fun = lambda p: velocity.oscillation(p, mode, 0.1, centre=np.zeros(dim), radius=R)  # noqa: E731
    vel = fun(pos)
    assert vel.shape == pos.shape
    np.testing.assert_allclose(_divergence_free(fun, pos), 0.0, atol=1e-6)
    np.testing.assert_allclose(vel.sum(0), 0.0, atol=1e-9)   # no net momentum
    # radial velocity on the surface: A cos(n theta) in 2D, A P_n(cos) in 3D
    if dim == 2:
        th = np.linspace(0, 2 * np.pi, 9)
        p = R * np.stack([np.cos(th), np.sin(th)], 1)
        ur = (fun(p) * p / R).sum(1)
        np.testing.assert_allclose(ur, 0.1 * np.cos(mode * th), atol=1e-12)
    else:
        p = np.array([[0, 0, R], [R, 0, 0]])
        ur = (fun(p) * p / R).sum(1)
        pn = np.polynomial.legendre.legval([1.0, 0.0], [0] * mode + [1])
        np.testing.assert_allclose(ur, 0.1 * pn, atol=1e-12)


def test_oscillation_n2_2d_closed_form():
    pos = shapes.disc(4.0, 1.0)
    vel = velocity.oscillation(pos, 2, 0.3, centre=[0, 0], radius=4.0)
    np.testing.assert_allclose(vel, 0.3 / 4.0 * pos * [1, -1])
