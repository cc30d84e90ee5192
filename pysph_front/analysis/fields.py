"""Field and shape metrics for the validation report, on plain arrays.

These complement pysph_front.analysis (the docs/cases.md §4 metrics, left as they
are) where those cannot answer:

- ``reference_spacing``: the spacing (m / rho)^(1/d) of a uniform fluid of
  density rho.  docs/cases.md's clustering metric divides by the *median*
  nearest-neighbour distance; once most particles have paired up (the
  cubic-spline drop) that median is itself a pair distance and the metric
  says little.  ``pairing`` measures nearest-neighbour distances against the
  spacing the bulk density implies instead, and ``drop_pieces`` links
  particles with 1.5 times that spacing, so a paired-up drop still counts
  as one drop.
- ``neighbour_spread``: the roughness of a field (temperature) from particle
  to particle: the rms over particles of v_i minus the mean of v over the
  neighbours of i.
- ``boundary_radii`` / ``roundness``: the outermost particle radius per
  direction bin around the centre, and its relative spread (a square gives
  0.13, a cube 0.11, a disc or sphere of lattice points 0.01-0.02 from the
  lattice steps).
- ``number_density_profile``: the mass per shell area (2D) / volume (3D),
  the density profile across the surface that does not depend on what the
  SPH density of the surface particles says; ``interface`` finds its
  half-density radius and its 10-90 % width.
- ``relative_drift``: max |x(t) - x(0)| / scale of a time series.

Pairs come from pysph_front.analysis.pairs_within (a numpy cell list).
"""
import numpy as np

from . import drops as analysis


def reference_spacing(density, mass=1.0, dim=2):
    """(m / rho)^(1/d): the spacing of a uniform fluid of density rho."""
    return float((np.mean(mass) / float(density)) ** (1.0 / dim))


def pairing(pos, spacing, factor=0.5):
    """Nearest-neighbour distances against a given spacing.

    dict: paired_fraction (the fraction of particles whose nearest
    neighbour is closer than factor x spacing), min_nn_over_spacing,
    median_nn_over_spacing."""
    nn = analysis.nearest_neighbour_distances(pos, rc=2.0 * spacing)
    finite = nn[np.isfinite(nn)]
    if finite.size == 0:
        return {"spacing": spacing, "paired_fraction": 0.0,
                "min_nn_over_spacing": float("nan"), "median_nn_over_spacing": float("nan")}
    return {"spacing": float(spacing),
            "paired_fraction": float(np.count_nonzero(nn < factor * spacing) / len(nn)),
            "min_nn_over_spacing": float(finite.min() / spacing),
            "median_nn_over_spacing": float(np.median(finite) / spacing)}


def drop_pieces(pos, spacing, link_factor=analysis.LINK_FACTOR, min_drop=10):
    """Connected components linked at link_factor x spacing.

    dict: drop_count (components of at least min_drop particles), n_largest,
    n_shed (particles outside the drops: evaporated or shed in small
    clumps), labels (0 = largest component)."""
    pos = np.asarray(pos, dtype=np.float64)
    if len(pos) == 0:
        return {"drop_count": 0, "n_largest": 0, "n_shed": 0, "labels": np.zeros(0, int)}
    labels = analysis.components(pos, link_factor * spacing)
    sizes = np.bincount(labels)
    drops = sizes >= min_drop
    return {"drop_count": int(np.count_nonzero(drops)), "n_largest": int(sizes.max()),
            "n_shed": int(sizes[~drops].sum()), "labels": labels}


def drop_of(pos, mass, density):
    """The docs/cases.md §4 drop metrics of the given particles taken as one drop
    (no component search): dict centre, bulk_density (mean density within
    half the radius of the centre of mass), radius_area, radius_gyration."""
    pos = np.asarray(pos, dtype=np.float64)
    n, dim = pos.shape
    m = np.broadcast_to(np.asarray(mass, dtype=np.float64), (n,))
    rho = np.asarray(density, dtype=np.float64)
    centre = (m[:, None] * pos).sum(axis=0) / m.sum()
    r2 = np.einsum("ij,ij->i", pos - centre, pos - centre)
    r_gyr = analysis.GYRATION_FACTOR[dim] * float(np.sqrt((m * r2).sum() / m.sum()))
    inner = r2 <= (0.5 * r_gyr) ** 2
    if not inner.any():
        inner = r2 == r2.min()
    rho_bulk = float(rho[inner].mean())
    share = m.sum() / rho_bulk
    r_area = {1: share / 2, 2: np.sqrt(share / np.pi),
              3: (3 * share / (4 * np.pi)) ** (1 / 3)}[dim]
    return {"centre": centre, "bulk_density": rho_bulk, "radius_area": float(r_area),
            "radius_gyration": r_gyr}


def neighbour_spread(pos, values, radius, mask=None):
    """rms over particles of (v_i - mean of v_j over the neighbours j of i,
    |r_ij| < radius, j != i).  mask: which particles i enter the rms (their
    neighbours may be any particle).  Particles without neighbours are left
    out.  Returns (rms, deviations): deviations is nan where left out."""
    pos = np.asarray(pos, dtype=np.float64)
    v = np.asarray(values, dtype=np.float64)
    n = len(pos)
    i, j, _ = analysis.pairs_within(pos, radius)
    count = np.bincount(i, minlength=n) + np.bincount(j, minlength=n)
    total = np.bincount(i, weights=v[j], minlength=n) + np.bincount(j, weights=v[i], minlength=n)
    dev = np.full(n, np.nan)
    has = count > 0
    dev[has] = v[has] - total[has] / count[has]
    use = has if mask is None else has & np.asarray(mask, dtype=bool)
    rms = float(np.sqrt(np.mean(dev[use] ** 2))) if np.any(use) else float("nan")
    return rms, dev


def _direction_bins(d, nbins):
    """Bin index of each unit-ish direction vector d (n x dim): equal-angle
    bins in 2D, equal-area (cos theta, phi) bins in 3D (nbins per axis)."""
    dim = d.shape[1]
    if dim == 2:
        phi = np.arctan2(d[:, 1], d[:, 0])
        return np.clip(((phi + np.pi) / (2 * np.pi) * nbins).astype(int), 0, nbins - 1), nbins
    if dim == 3:
        r = np.linalg.norm(d, axis=1)
        r = np.where(r > 0, r, 1.0)
        cz = np.clip(d[:, 2] / r, -1.0, 1.0)
        phi = np.arctan2(d[:, 1], d[:, 0])
        iz = np.clip(((cz + 1) / 2 * nbins).astype(int), 0, nbins - 1)
        ip = np.clip(((phi + np.pi) / (2 * np.pi) * 2 * nbins).astype(int), 0, 2 * nbins - 1)
        return iz * 2 * nbins + ip, 2 * nbins * nbins
    raise ValueError(f"direction bins need dim 2 or 3, got {dim}")


#: direction bins per axis: 24 angles in 2D; 6 x 12 (cos theta, phi) in 3D,
#: so that each bin holds several surface particles of a drop of ~1000
DEFAULT_BINS = {2: 24, 3: 6}


def boundary_radii(pos, centre, nbins=None):
    """The largest particle distance from ``centre`` in each direction bin
    (nan for an empty bin).  nbins: per axis (default DEFAULT_BINS)."""
    d = np.asarray(pos, dtype=np.float64) - np.asarray(centre, dtype=np.float64)
    r = np.linalg.norm(d, axis=1)
    b, nb = _direction_bins(d, nbins or DEFAULT_BINS.get(d.shape[1], 24))
    out = np.full(nb, -np.inf)
    np.maximum.at(out, b, r)
    out[~np.isfinite(out)] = np.nan
    return out


def roundness(pos, centre, nbins=None):
    """dict: boundary_spread (std / mean of the boundary radii: 0 for a
    perfect circle or sphere; with the default bins 0.13 for a square
    lattice block, 0.11 for a cube, 0.014 for a lattice disc of radius 8 at
    dx 0.72, 0.016 for a lattice sphere of radius 5 at dx 0.81),
    boundary_max_over_min."""
    br = boundary_radii(pos, centre, nbins)
    br = br[np.isfinite(br)]
    if br.size < 2:
        return {"boundary_spread": float("nan"), "boundary_max_over_min": float("nan")}
    return {"boundary_spread": float(br.std() / br.mean()),
            "boundary_max_over_min": float(br.max() / br.min())}


def number_density_profile(pos, mass, centre, nbins=20, r_max=None, sigma=None):
    """(r_mid, mass density) in radial shells: the mass of the particles in
    each shell over its area (2D) or volume (3D, 1D: length).

    sigma: smooth over radius instead of binning: each particle's mass is
    spread in r as a Gaussian of width sigma (mirrored at r = 0), and the
    density at r is that mass per unit r over the shell measure
    S_d r^(d-1), smoothed the same way.  A particle lattice packs a drop in rings, which makes a
    binned profile jump from bin to bin; sigma of about one spacing smooths
    the rings out (and widens the interface by about sigma)."""
    pos = np.asarray(pos, dtype=np.float64)
    dim = pos.shape[1]
    r = np.linalg.norm(pos - np.asarray(centre, dtype=np.float64), axis=1)
    r_max = float(r.max()) * 1.05 if r_max is None else float(r_max)
    edges = np.linspace(0.0, r_max, nbins + 1)
    mid = (edges[:-1] + edges[1:]) / 2
    m = np.broadcast_to(np.asarray(mass, dtype=np.float64), r.shape)
    unit = {1: 2.0, 2: np.pi, 3: 4.0 * np.pi / 3.0}[dim]
    if sigma is None:
        mass_in, _ = np.histogram(r, bins=edges, weights=m)
        shell = unit * (edges[1:] ** dim - edges[:-1] ** dim)
        return mid, mass_in / shell
    def smooth(at, weights):
        g = np.exp(-0.5 * ((mid[:, None] - at) / sigma) ** 2) \
            + np.exp(-0.5 * ((mid[:, None] + at) / sigma) ** 2)
        return (g * weights).sum(axis=1) / (np.sqrt(2 * np.pi) * sigma)
    # the same smoothing of the shell measure S_d s^(d-1): a uniform density
    # then comes out exact up to within a few sigma of its edge
    s = np.linspace(0.0, r_max + 8 * sigma, 4001)
    ds = np.full_like(s, s[1] - s[0])
    ds[[0, -1]] /= 2
    measure = smooth(s, dim * unit * s ** (dim - 1) * ds)
    return mid, smooth(r, m) / measure


def _crossing(r, y, level):
    """The outermost r where y falls through ``level`` (linear
    interpolation between bins), nan if it never does."""
    above = y >= level
    idx = np.nonzero(above[:-1] & ~above[1:])[0]
    if idx.size == 0:
        return float("nan")
    k = idx[-1]
    y0, y1 = y[k], y[k + 1]
    return float(r[k] + (y0 - level) / (y0 - y1) * (r[k + 1] - r[k]))


def interface(r, profile, rho_in, rho_out=0.0):
    """Half-density radius and 10-90 % width of a falling radial profile
    between rho_in (inside) and rho_out (outside).  dict: r_half, width."""
    r = np.asarray(r, dtype=np.float64)
    y = np.asarray(profile, dtype=np.float64)
    ok = np.isfinite(y)
    r, y = r[ok], y[ok]
    lev = lambda f: rho_out + f * (rho_in - rho_out)   # noqa: E731
    r90, r50, r10 = (_crossing(r, y, lev(f)) for f in (0.9, 0.5, 0.1))
    return {"r_half": r50, "width": r10 - r90}


def relative_drift(series, scale):
    """max over t of |x(t) - x(0)| / scale (x scalar or vector per row)."""
    x = np.asarray(series, dtype=np.float64)
    if x.ndim == 1:
        x = x[:, None]
    if len(x) == 0 or not scale > 0:
        return float("nan")
    return float(np.max(np.linalg.norm(x - x[0], axis=1)) / scale)
