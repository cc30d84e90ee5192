"""Binary drop collisions: set-up, dimensionless numbers and outcome, on
plain arrays (docs/method.md §8.4; docs/cases.md §5.9 ('collision_headon, collision_offcenter')).

- ``weber``, ``reynolds``, ``ohnesorge``: We = rho D U^2 / sigma,
  Re = rho D U / eta, Oh = sqrt(We) / Re;
- ``collision_pair``: two copies of one (relaxed) drop, side by side along
  x with a surface gap, centres offset by b = B D along y, approaching at
  relative speed U (zero total momentum), the second copy turned by an angle
  so that no two lattice rows meet nose to nose;
- ``impact_parameter``: B = b / D measured from the centres of the two drops
  and their relative velocity;
- ``drop_sizes`` / ``count_drops``: the docs/cases.md §4 drop count (connected
  components with a link of 1.5 x the median nearest-neighbour distance,
  pysph_front.analysis) split into drops (at least ``min_size`` particles),
  and small fragments (satellites, evaporated particles);
- ``classify``: the outcome from a drop-count time series: coalescence
  (merged and stays one drop), separation (merged, then two or more drops
  that stay apart), no contact / bouncing (never one drop), with the contact
  and separation times and whether the final count is settled;
- ``min_gap``: the smallest distance between particles of different drops
  (a separated pair of drops no longer interacts once this exceeds the
  cohesive support);
- ``count_history``: a drop-count series as runs of equal counts (for the
  report: "2 (t 0-8), 1 (t 8-45), 3 (t 45-80)");
- ``principal_extents``: the standard deviations of a body along its
  principal axes (how far the merged drop stretches);
- ``drift``: max_t |x(t) - x(0)| / scale of a series (conservation rows).
"""
import numpy as np

from . import drops as analysis

#: outcome names
COALESCENCE = "coalescence"
SEPARATION = "separation"
NO_CONTACT = "no coalescence"


def weber(rho, diameter, speed, sigma):
    """We = rho D U^2 / sigma."""
    return float(rho) * float(diameter) * float(speed) ** 2 / float(sigma)


def reynolds(rho, diameter, speed, eta):
    """Re = rho D U / eta (inf for eta = 0)."""
    return float(rho) * float(diameter) * float(speed) / float(eta) if eta > 0 else float("inf")


def ohnesorge(rho, diameter, sigma, eta):
    """Oh = eta / sqrt(rho sigma D) = sqrt(We) / Re."""
    return float(eta) / np.sqrt(float(rho) * float(sigma) * float(diameter))


def _rotation(dim, angle):
    """Rotation by ``angle`` in the x-y plane (about z in 3D)."""
    c, s = np.cos(angle), np.sin(angle)
    rot = np.eye(dim)
    rot[:2, :2] = [[c, -s], [s, c]]
    return rot


def collision_pair(pos, vel, temperature, speed, B, diameter, gap, angle=0.0):
    """Two copies of one drop for a binary collision.

    pos, vel, temperature: the particles of one drop (its centre of mass and
    mean velocity are removed; the rest, e.g. thermal motion of a relaxed
    drop, is kept).  Copy 0 goes to the left (x < 0) and moves at +U/2
    along x, copy 1 (turned by ``angle`` in the x-y plane) to the right at
    -U/2; their centres are offset by b = B * diameter along y (copy 0 at
    -b/2, copy 1 at +b/2) and their outermost particles are ``gap`` apart
    along x (so the surfaces are gap apart on the line of centres when
    B = 0).  Returns (pos, vel, temperature, labels) with labels 0 and 1."""
    pos = np.asarray(pos, dtype=np.float64)
    n, dim = pos.shape
    if dim < 2:
        raise ValueError("a collision needs dim 2 or 3")
    vel = np.zeros_like(pos) if vel is None else np.asarray(vel, dtype=np.float64)
    temperature = np.broadcast_to(np.asarray(temperature, dtype=np.float64), (n,))
    rel = pos - pos.mean(axis=0)
    v = vel - vel.mean(axis=0)
    rot = _rotation(dim, angle)
    rel1, v1 = rel @ rot.T, v @ rot.T
    b = float(B) * float(diameter)
    shift0 = np.zeros(dim)
    shift1 = np.zeros(dim)
    shift0[0] = -(rel[:, 0].max() + gap / 2)
    shift1[0] = -rel1[:, 0].min() + gap / 2
    shift0[1], shift1[1] = -b / 2, b / 2
    u = np.zeros(dim)
    u[0] = speed / 2
    out_pos = np.concatenate([rel + shift0, rel1 + shift1])
    out_vel = np.concatenate([v + u, v1 - u])
    out_T = np.concatenate([temperature, temperature])
    labels = np.repeat([0, 1], n)
    return out_pos, out_vel, out_T, labels


def impact_parameter(pos, vel, labels, diameter, mass=1.0):
    """B = b / D: the distance between the two drops' centres of mass
    perpendicular to their relative velocity, over the diameter."""
    pos = np.asarray(pos, dtype=np.float64)
    vel = np.asarray(vel, dtype=np.float64)
    labels = np.asarray(labels)
    m = np.broadcast_to(np.asarray(mass, dtype=np.float64), (len(pos),))
    c = [(m[labels == k, None] * pos[labels == k]).sum(0) / m[labels == k].sum() for k in (0, 1)]
    u = [(m[labels == k, None] * vel[labels == k]).sum(0) / m[labels == k].sum() for k in (0, 1)]
    d = c[1] - c[0]
    du = u[1] - u[0]
    speed = np.linalg.norm(du)
    if speed == 0:
        return float(np.linalg.norm(d) / diameter)
    e = du / speed
    perp = d - (d @ e) * e
    return float(np.linalg.norm(perp) / diameter)


def drop_sizes(pos, link=None):
    """Sizes (particle counts) of the connected components, largest first;
    link defaults to 1.5 x the median nearest-neighbour distance."""
    pos = np.asarray(pos, dtype=np.float64)
    if len(pos) == 0:
        return np.zeros(0, dtype=np.int64)
    if link is None:
        med = analysis.clustering(pos)["median_nn"]
        if not np.isfinite(med):
            return np.ones(len(pos), dtype=np.int64)
        link = analysis.LINK_FACTOR * med
    labels = analysis.components(pos, link)
    return np.sort(np.bincount(labels))[::-1]


def count_drops(pos, min_size, link=None):
    """dict: drops (components of at least min_size particles), fragments
    (smaller components: satellites, evaporated particles), n_in_fragments,
    sizes (of the drops, largest first)."""
    sizes = drop_sizes(pos, link)
    big = sizes[sizes >= min_size]
    small = sizes[sizes < min_size]
    return {"drops": int(big.size), "fragments": int(small.size),
            "n_in_fragments": int(small.sum()), "sizes": big.tolist()}


def min_gap(pos, min_size, rc, link=None):
    """The smallest distance between two particles of different drops
    (components of at least min_size particles), searched up to rc: inf
    when no such pair is closer than rc or there are fewer than two drops."""
    pos = np.asarray(pos, dtype=np.float64)
    if len(pos) < 2:
        return float("inf")
    if link is None:
        med = analysis.clustering(pos)["median_nn"]
        if not np.isfinite(med):
            return float("inf")
        link = analysis.LINK_FACTOR * med
    labels = analysis.components(pos, link)
    sizes = np.bincount(labels)
    big = sizes[labels] >= min_size
    if np.count_nonzero(sizes >= min_size) < 2:
        return float("inf")
    sub, lab = pos[big], labels[big]
    i, j, d = analysis.pairs_within(sub, rc)
    cross = lab[i] != lab[j]
    return float(d[cross].min()) if np.any(cross) else float("inf")


def count_history(times, counts):
    """Runs of equal counts: [(count, t_first, t_last), ...] in time order."""
    times = np.asarray(times, dtype=np.float64)
    counts = np.asarray(counts, dtype=np.int64)
    out = []
    for t, c in zip(times, counts):
        if out and out[-1][0] == c:
            out[-1][2] = float(t)
        else:
            out.append([int(c), float(t), float(t)])
    return [tuple(r) for r in out]


def classify(times, counts, settle=3):
    """The outcome of a collision from its drop-count series.

    times, counts: the number of drops (count_drops(...)["drops"]) at
    increasing times, starting before contact.  Contact is the first time
    the count is 1.  The final count is the last value; it is settled when
    the last ``settle`` samples agree.  Separation time: the first time
    after contact from which the count stays at the final value (>= 2).

    Returns a dict: outcome (COALESCENCE, SEPARATION or NO_CONTACT),
    n_final, settled, t_contact, t_separation (None when not separated),
    n_changes (how often the count changed after contact)."""
    times = np.asarray(times, dtype=np.float64)
    counts = np.asarray(counts, dtype=np.int64)
    if times.shape != counts.shape or counts.size == 0:
        raise ValueError("times and counts must be non-empty and of equal length")
    n_final = int(counts[-1])
    k = min(settle, counts.size)
    settled = bool(np.all(counts[-k:] == n_final))
    merged = np.flatnonzero(counts == 1)
    out = {"n_final": n_final, "settled": settled, "t_contact": None,
           "t_separation": None, "n_changes": 0}
    if merged.size == 0:
        out["outcome"] = NO_CONTACT
        return out
    i0 = int(merged[0])
    out["t_contact"] = float(times[i0])
    after = counts[i0:]
    out["n_changes"] = int(np.count_nonzero(np.diff(after)))
    if n_final == 1:
        out["outcome"] = COALESCENCE
        return out
    out["outcome"] = SEPARATION
    differs = np.flatnonzero(after != n_final)
    j = i0 + (int(differs[-1]) + 1 if differs.size else 0)
    out["t_separation"] = float(times[j])
    return out


def principal_extents(pos, mass=1.0):
    """Standard deviations of the positions along the principal axes,
    largest first (a disc of radius R: R/2 on each axis)."""
    pos = np.asarray(pos, dtype=np.float64)
    m = np.broadcast_to(np.asarray(mass, dtype=np.float64), (len(pos),))
    c = (m[:, None] * pos).sum(0) / m.sum()
    rel = pos - c
    cov = (m[:, None, None] * rel[:, :, None] * rel[:, None, :]).sum(0) / m.sum()
    ev = np.linalg.eigvalsh(cov)[::-1]
    return np.sqrt(np.clip(ev, 0.0, None))


def drift(series, scale):
    """max_t |x(t) - x(0)| / scale of a series of scalars or vectors."""
    a = np.asarray(series, dtype=np.float64)
    if a.ndim == 1:
        a = a[:, None]
    dev = np.linalg.norm(a - a[0], axis=1)
    return float(dev.max() / scale) if scale else float("nan")
