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


def shock_tube(dim, extent, dx, dx_right=None, interface=0.0, width=None):
    """A shock tube along x: simple-lattice layers at spacing ``dx`` on
    ``[extent[0], interface)`` and ``dx_right`` (default dx) on
    ``[interface, extent[1])``, the first layer of each side half a spacing
    from the interface.  In 2D / 3D the cross-section is the square (side
    ``width``, from 0) of the transverse axes, filled at each side's spacing
    with points at (j + 1/2) spacing: with periodic = "y" / "yz" and box
    bounds [0, width] it repeats seamlessly, so ``width`` must be a whole
    number of both spacings.  Equal-mass particles give the two sides the
    density ratio (dx_right / dx)^dim.  Returns (positions, is_right)."""
    if dim not in (1, 2, 3):
        raise ValueError(f"shock_tube needs dim 1 to 3, got {dim}")
    extent = np.asarray(extent, dtype=np.float64)
    if extent.shape != (2,) or not extent[0] < interface < extent[1]:
        raise ValueError(f"extent must be [x_min, x_max] around the interface {interface}, "
                         f"got {extent.tolist()}")
    dx_right = dx if dx_right is None else dx_right
    if not (dx > 0 and dx_right > 0):
        raise ValueError(f"spacings must be > 0, got dx = {dx}, dx_right = {dx_right}")
    if dim > 1:
        if width is None or not width > 0:
            raise ValueError("shock_tube in 2D / 3D needs the cross-section width > 0")
    sides = []
    for d, lo, hi, sign in ((dx, extent[0], interface, -1.0),
                            (dx_right, interface, extent[1], 1.0)):
        nx = int(round((hi - lo) / d))
        if not np.isclose(nx * d, hi - lo, rtol=1e-9, atol=0.0):
            raise ValueError(f"the side [{lo:g}, {hi:g}] is not a whole number of spacings {d:g}")
        x = interface + sign * (np.arange(nx) + 0.5) * d
        if dim == 1:
            sides.append(x[:, None])
            continue
        nt = int(round(width / d))
        if nt < 1 or not np.isclose(nt * d, width, rtol=1e-9, atol=0.0):
            raise ValueError(f"width {width:g} is not a whole number of the spacing {d:g}")
        t = (np.arange(nt) + 0.5) * d
        mesh = np.meshgrid(x, *[t] * (dim - 1), indexing="ij")
        sides.append(np.stack([m.ravel() for m in mesh], axis=1))
    pos = np.concatenate(sides)
    return pos, np.repeat([False, True], [len(sides[0]), len(sides[1])])
