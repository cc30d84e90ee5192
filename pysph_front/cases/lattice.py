"""Lattices of particle positions, as plain numpy arrays.

Every function takes the nearest-neighbour spacing ``dx`` and returns an
(n, dim) float64 array.  Number densities (particles per unit area/volume):

    line 1/dx, square 1/dx^2, hex 2/(sqrt(3) dx^2), cubic 1/dx^3,
    fcc sqrt(2)/dx^3

so with particle mass m the lattice density is m times that.
"""
import numpy as np

#: lattice kind -> dimension
KINDS = {"line": 1, "square": 2, "hex": 2, "cubic": 3, "fcc": 3}
#: the default lattice per dimension
DEFAULT = {1: "line", 2: "square", 3: "cubic"}

_SQ3 = np.sqrt(3.0)
# fcc conventional cell (side a = sqrt(2) dx) basis, in units of a
_FCC_BASIS = np.array([[0.0, 0.0, 0.0], [0.5, 0.5, 0.0],
                       [0.5, 0.0, 0.5], [0.0, 0.5, 0.5]])


def check_kind(kind, dim=None):
    if kind not in KINDS:
        raise ValueError(f"unknown lattice '{kind}'; lattices: {', '.join(KINDS)}")
    if dim is not None and KINDS[kind] != dim:
        valid = [k for k, d in KINDS.items() if d == dim]
        raise ValueError(f"lattice '{kind}' is {KINDS[kind]}D, not {dim}D; "
                         f"{dim}D lattices: {', '.join(valid)}")
    return KINDS[kind]


def number_density(kind, dx=1.0):
    """Particles per unit length/area/volume of lattice ``kind``."""
    check_kind(kind)
    return {"line": 1 / dx, "square": 1 / dx**2, "hex": 2 / (_SQ3 * dx**2),
            "cubic": 1 / dx**3, "fcc": np.sqrt(2.0) / dx**3}[kind]


def spacing_for_density(kind, density):
    """The spacing dx whose lattice has the given number density."""
    d = check_kind(kind)
    return (number_density(kind, 1.0) / density) ** (1.0 / d)


def _grid(*ranges):
    """All integer index tuples of the given ranges, as an (n, len) array,
    last index fastest."""
    mesh = np.meshgrid(*[np.asarray(r, dtype=np.float64) for r in ranges], indexing="ij")
    return np.stack([m.ravel() for m in mesh], axis=1)


def _counts(n, dim):
    try:
        n = np.broadcast_to(np.asarray(n, dtype=np.int64), (dim,))
    except (OverflowError, TypeError) as exc:   # e.g. a count beyond int64
        raise ValueError(f"lattice counts must be integers >= 0 below 2^63, got {n!r}: "
                         f"{exc}") from None
    if np.any(n < 0):
        raise ValueError(f"lattice counts must be >= 0, got {tuple(n)}")
    return [int(c) for c in n]


def line(nx, dx=1.0):
    """nx points at spacing dx from the origin."""
    return _grid(range(nx)) * dx


def square(nx, ny, dx=1.0):
    """nx x ny points of a square lattice from the origin."""
    return _grid(range(nx), range(ny)) * dx


def hex(nx, ny, dx=1.0):  # noqa: A001 - the lattice's name
    """ny rows of nx points of a triangular (hexagonal close packed) lattice:
    rows dx*sqrt(3)/2 apart, odd rows shifted by dx/2."""
    ij = _grid(range(nx), range(ny))
    x = (ij[:, 0] + 0.5 * (ij[:, 1] % 2)) * dx
    y = ij[:, 1] * dx * _SQ3 / 2
    return np.stack([x, y], axis=1)


def cubic(nx, ny, nz, dx=1.0):
    """nx x ny x nz points of a simple cubic lattice from the origin."""
    return _grid(range(nx), range(ny), range(nz)) * dx


def fcc(nx, ny, nz, dx=1.0):
    """nx x ny x nz conventional fcc cells (4 points each) with
    nearest-neighbour distance dx (cell side sqrt(2) dx)."""
    a = np.sqrt(2.0) * dx
    cells = _grid(range(nx), range(ny), range(nz))
    pts = (cells[:, None, :] + _FCC_BASIS[None, :, :]).reshape(-1, 3)
    return pts * a


#: more points than this are refused (ValueError) rather than attempted
MAX_POINTS = 10**9


def _check_spacing(dx):
    if not (isinstance(dx, (int, float, np.floating, np.integer)) and 0 < dx < np.inf):
        raise ValueError(f"lattice spacing dx must be finite and > 0, got {dx!r}")


def generate(kind, counts, dx=1.0):
    """Lattice ``kind`` with ``counts`` repetitions per axis (points for
    line/square/hex/cubic, cells for fcc)."""
    d = check_kind(kind)
    c = _counts(counts, d)
    _check_spacing(dx)
    npts = float(np.prod([float(k) for k in c])) * (4 if kind == "fcc" else 1)
    if npts > MAX_POINTS:
        raise ValueError(f"lattice of {npts:.3g} points: more than {MAX_POINTS:.0e}")
    return {"line": line, "square": square, "hex": hex,
            "cubic": cubic, "fcc": fcc}[kind](*c, dx=dx)


def covering(kind, half_width, dx=1.0):
    """Points of lattice ``kind`` covering the cube [-half_width, half_width]^d,
    with one point at the origin (so shapes cut from it are symmetric)."""
    d = check_kind(kind)
    _check_spacing(dx)
    if not 0 <= half_width < np.inf:
        raise ValueError(f"half width must be finite and >= 0, got {half_width!r}")
    # cell size per axis (in units of dx) of each generator step
    step = {"line": [1.0], "square": [1.0, 1.0], "hex": [1.0, _SQ3 / 2],
            "cubic": [1.0] * 3, "fcc": [np.sqrt(2.0)] * 3}[kind]
    m = [int(np.ceil(half_width / (s * dx))) + 1 for s in step]
    # hex: keep the row count's parity so the origin row is unshifted
    if kind == "hex" and m[1] % 2:
        m[1] += 1
    pts = generate(kind, [2 * k + 1 for k in m], dx)
    origin = np.array([k * s * dx for k, s in zip(m, step)])
    pts = pts - origin
    keep = np.all(np.abs(pts) <= half_width + 1e-9 * dx, axis=1)
    return pts[keep]
