"""Drop metrics, defined once (docs/cases.md §4 ('Metrics')), on plain arrays.

- bulk density: mean density of the particles within half the drop radius of
  the centre of mass;
- drop radius from the area (2D) / volume (3D) of the particles' share
  N m / rho_bulk, and from the radius of gyration (R = sqrt(2) Rg in 2D,
  sqrt(5/3) Rg in 3D, sqrt(3) Rg in 1D for a uniform disc/ball/segment);
- clustering: the fraction of particles whose nearest neighbour is closer
  than half the median nearest-neighbour distance, and the minimum pair
  distance over that median;
- drop count: connected components with a link length of 1.5 x the median
  nearest-neighbour distance.

The drop measured is the largest component, so evaporated particles do not
bias the radius.  Pairs are found with a cell list in numpy (no scipy).
"""
import numpy as np

#: R / Rg of a uniform segment, disc and ball
GYRATION_FACTOR = {1: np.sqrt(3.0), 2: np.sqrt(2.0), 3: np.sqrt(5.0 / 3.0)}
#: link length of the drop count, in median nearest-neighbour distances
LINK_FACTOR = 1.5


def pairs_within(pos, rc):
    """All pairs (i, j), i < j, closer than rc, and their distances."""
    pos = np.asarray(pos, dtype=np.float64)
    n, dim = pos.shape
    empty = (np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0))
    if n < 2 or not rc > 0:
        return empty
    cell = np.floor((pos - pos.min(axis=0)) / rc).astype(np.int64)
    ncell = cell.max(axis=0) + 3            # room for the -1/+1 neighbours
    cell += 1
    strides = np.cumprod(np.concatenate([[1], ncell[:-1]]))
    key = cell @ strides
    order = np.argsort(key, kind="stable")
    skey = key[order]
    ii, jj = [], []
    offsets = np.array(np.meshgrid(*[[-1, 0, 1]] * dim, indexing="ij")).reshape(dim, -1).T
    for off in offsets:
        nkey = (cell + off) @ strides
        lo = np.searchsorted(skey, nkey, side="left")
        hi = np.searchsorted(skey, nkey, side="right")
        cnt = hi - lo
        total = int(cnt.sum())
        if total == 0:
            continue
        i = np.repeat(np.arange(n), cnt)
        start = np.repeat(lo - np.concatenate([[0], np.cumsum(cnt)[:-1]]), cnt)
        j = order[start + np.arange(total)]
        keep = i < j
        ii.append(i[keep])
        jj.append(j[keep])
    if not ii:
        return empty
    i = np.concatenate(ii)
    j = np.concatenate(jj)
    d = np.sqrt(np.sum((pos[i] - pos[j]) ** 2, axis=1))
    keep = d < rc
    return i[keep], j[keep], d[keep]


def typical_spacing(pos):
    """(volume of the bounding box / n)^(1/d), a first guess of the spacing."""
    pos = np.asarray(pos, dtype=np.float64)
    n, dim = pos.shape
    ext = np.ptp(pos, axis=0)
    ext = np.where(ext > 0, ext, ext.max() if ext.max() > 0 else 1.0)
    return float((np.prod(ext) / max(n, 1)) ** (1.0 / dim))


def nearest_neighbour_distances(pos, rc=None):
    """Distance of each particle to its nearest neighbour (inf where none
    lies within the search radius, which grows until most particles have
    one)."""
    pos = np.asarray(pos, dtype=np.float64)
    n = len(pos)
    nn = np.full(n, np.inf)
    if n < 2:
        return nn
    rc = 2.0 * typical_spacing(pos) if rc is None else rc
    for _ in range(12):
        i, j, d = pairs_within(pos, rc)
        nn[:] = np.inf
        np.minimum.at(nn, i, d)
        np.minimum.at(nn, j, d)
        if np.count_nonzero(np.isfinite(nn)) >= 0.9 * n:
            break
        rc *= 2.0
    return nn


def clustering(pos):
    """dict: median nearest-neighbour distance, the fraction of particles
    with a neighbour closer than half of it, min pair distance / median."""
    nn = nearest_neighbour_distances(pos)
    finite = nn[np.isfinite(nn)]
    if finite.size == 0:
        return {"median_nn": float("nan"), "clustered_fraction": 0.0,
                "min_pair_over_median": float("nan")}
    med = float(np.median(finite))
    return {"median_nn": med,
            "clustered_fraction": float(np.count_nonzero(nn < 0.5 * med) / len(nn)),
            "min_pair_over_median": float(finite.min() / med)}


def components(pos, link):
    """Connected-component labels (0 = largest) of particles linked when
    closer than ``link``."""
    pos = np.asarray(pos, dtype=np.float64)
    n = len(pos)
    label = np.arange(n)
    i, j, _ = pairs_within(pos, link)
    while True:                       # min-label propagation + pointer jumping
        old = label.copy()
        m = np.minimum(label[i], label[j])
        np.minimum.at(label, i, m)
        np.minimum.at(label, j, m)
        label = label[label]
        if np.array_equal(label, old):
            break
    _, inv, counts = np.unique(label, return_inverse=True, return_counts=True)
    rank = np.empty_like(counts)
    rank[np.argsort(-counts, kind="stable")] = np.arange(len(counts))
    return rank[inv]


def drop_count(pos, min_size=1):
    """Number of drops (components of at least min_size particles)."""
    med = clustering(pos)["median_nn"]
    if not np.isfinite(med):
        return len(pos)
    labels = components(pos, LINK_FACTOR * med)
    return int(np.count_nonzero(np.bincount(labels) >= min_size))


def largest_drop(pos, median_nn=None):
    """(mask of the particles of the largest drop, number of drops)."""
    pos = np.asarray(pos, dtype=np.float64)
    med = clustering(pos)["median_nn"] if median_nn is None else median_nn
    if not np.isfinite(med):
        return np.ones(len(pos), dtype=bool), min(len(pos), 1)
    labels = components(pos, LINK_FACTOR * med)
    return labels == 0, int(labels.max()) + 1


def drop_metrics(pos, mass, density):
    """Metrics of the largest drop: dict with centre, bulk_density,
    radius_area, radius_gyration, n_drop, drop_count and the clustering
    metrics (over all particles)."""
    pos = np.asarray(pos, dtype=np.float64)
    n, dim = pos.shape
    mass = np.broadcast_to(np.asarray(mass, dtype=np.float64), (n,))
    density = np.asarray(density, dtype=np.float64)
    clus = clustering(pos)
    sel, ncomp = largest_drop(pos, clus["median_nn"])
    p, m, rho = pos[sel], mass[sel], density[sel]
    centre = (m[:, None] * p).sum(axis=0) / m.sum()
    r2 = np.einsum("ij,ij->i", p - centre, p - centre)
    rg = float(np.sqrt((m * r2).sum() / m.sum()))
    r_gyr = GYRATION_FACTOR[dim] * rg
    inner = r2 <= (0.5 * r_gyr) ** 2
    if np.count_nonzero(inner) == 0:
        inner = r2 == r2.min()
    rho_bulk = float(rho[inner].mean())
    share = m.sum() / rho_bulk                       # length, area or volume
    r_area = {1: share / 2, 2: np.sqrt(share / np.pi),
              3: (3 * share / (4 * np.pi)) ** (1 / 3)}[dim]
    return {"centre": centre.tolist(), "bulk_density": rho_bulk,
            "n_bulk": int(np.count_nonzero(inner)),
            "radius_area": float(r_area), "radius_gyration": float(r_gyr),
            "n_drop": int(sel.sum()), "n_total": int(n), "drop_count": ncomp,
            **clus}


def radial_profile(pos, values, centre, nbins=20, r_max=None):
    """Mean of ``values`` in radial shells around ``centre``: (r_mid, mean,
    count) arrays; empty shells give nan."""
    pos = np.asarray(pos, dtype=np.float64)
    r = np.sqrt(np.sum((pos - np.asarray(centre)) ** 2, axis=1))
    r_max = float(r.max()) if r_max is None else r_max
    edges = np.linspace(0.0, r_max if r_max > 0 else 1.0, nbins + 1)
    idx = np.clip(np.digitize(r, edges) - 1, 0, nbins - 1)
    count = np.bincount(idx, minlength=nbins)
    total = np.bincount(idx, weights=np.asarray(values, dtype=np.float64), minlength=nbins)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(count > 0, total / np.maximum(count, 1), np.nan)
    return (edges[:-1] + edges[1:]) / 2, mean, count
