"""Bodies of fluid cut from a lattice: blocks, discs/spheres, two drops.

Each returns an (n, dim) float64 array of positions, centred on ``centre``
(the origin by default).
"""
import numpy as np

from . import lattice as _lattice


def _kind(lattice, dim):
    kind = lattice or _lattice.DEFAULT[dim]
    _lattice.check_kind(kind, dim)
    return kind


def _centre(centre, dim):
    c = np.zeros(dim) if centre is None else np.asarray(centre, dtype=np.float64)
    if c.shape != (dim,):
        raise ValueError(f"centre must have {dim} components, got {c.shape}")
    return c


def block(n, dx=1.0, lattice=None, centre=None):
    """A block of ``n = (nx, ny[, nz])`` lattice repetitions (points, or
    fcc cells) at spacing dx, its bounding box centred on ``centre``."""
    n = np.atleast_1d(np.asarray(n))
    dim = n.size
    if dim not in (1, 2, 3):
        raise ValueError(f"block needs 1 to 3 counts, got {n.tolist()}")
    pts = _lattice.generate(_kind(lattice, dim), n, dx)
    if len(pts) == 0:
        return pts
    mid = (pts.min(axis=0) + pts.max(axis=0)) / 2
    return pts - mid + _centre(centre, dim)


def ball(dim, radius, dx=1.0, lattice=None, centre=None):
    """Lattice points within ``radius`` of the centre (a segment, disc or
    sphere), with one lattice point at the centre."""
    if not radius > 0:
        raise ValueError(f"radius must be > 0, got {radius}")
    pts = _lattice.covering(_kind(lattice, dim), radius, dx)
    keep = np.einsum("ij,ij->i", pts, pts) <= radius**2 * (1 + 1e-12)
    return pts[keep] + _centre(centre, dim)


def disc(radius, dx=1.0, lattice="square", centre=None):
    """A 2D disc of lattice points."""
    return ball(2, radius, dx, lattice, centre)


def sphere(radius, dx=1.0, lattice="cubic", centre=None):
    """A 3D ball of lattice points."""
    return ball(3, radius, dx, lattice, centre)


def two_drops(dim, radius, dx=1.0, gap=None, offset=0.0, lattice=None):
    """Two equal drops side by side along x, ``gap`` apart (surface to
    surface; default 2 dx) and displaced by ``offset`` along y (the impact
    parameter b: centres at y = -b/2 and +b/2).  Returns (positions,
    labels) with label 0 for the left drop and 1 for the right one."""
    if dim < 2:
        raise ValueError("two_drops needs dim 2 or 3")
    gap = 2 * dx if gap is None else gap
    one = ball(dim, radius, dx, lattice)
    shift = np.zeros(dim)
    shift[0] = radius + gap / 2
    shift[1] = offset / 2
    pos = np.concatenate([one - shift, one + shift])
    labels = np.repeat([0, 1], len(one))
    return pos, labels
