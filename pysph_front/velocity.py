"""Initial velocity fields, as (n, dim) float64 arrays."""
import numpy as np
from numpy.polynomial import legendre


def uniform(pos, u):
    """The same velocity u (dim components) for every particle."""
    pos = np.asarray(pos, dtype=np.float64)
    u = np.asarray(u, dtype=np.float64)
    if u.shape != (pos.shape[1],):
        raise ValueError(f"u must have {pos.shape[1]} components, got {u.shape}")
    return np.tile(u, (len(pos), 1))


def _radius(rel, dim):
    """The radius of a uniform disc/ball with the points' radius of gyration."""
    rg = np.sqrt(np.mean(np.einsum("ij,ij->i", rel, rel)))
    return rg * {1: np.sqrt(3.0), 2: np.sqrt(2.0), 3: np.sqrt(5.0 / 3.0)}[dim]


def oscillation(pos, mode=2, amplitude=0.1, centre=None, radius=None):
    """The n-mode velocity perturbation of a drop: the potential flow
    u = grad phi of the interior solution of Laplace's equation,

        2D: phi = (A R / n) Re((z / R)^n),           z = x + i y
        3D: phi = (A R / n) (r / R)^n P_n(cos theta)  (axis z)

    so the radial velocity at the surface r = R is A cos(n theta) (2D) or
    A P_n(cos theta) (3D).  centre defaults to the centroid, radius to the
    radius of the uniform drop with the same radius of gyration.  The flow is
    incompressible and, for n >= 2, has zero net momentum on a symmetric
    drop."""
    pos = np.asarray(pos, dtype=np.float64)
    dim = pos.shape[1]
    if dim not in (2, 3):
        raise ValueError("oscillation modes need dim 2 or 3")
    if int(mode) != mode or mode < 1:
        raise ValueError(f"mode must be an integer >= 1, got {mode}")
    n = int(mode)
    c = pos.mean(axis=0) if centre is None else np.asarray(centre, dtype=np.float64)
    rel = pos - c
    R = _radius(rel, dim) if radius is None else float(radius)
    if dim == 2:
        z = (rel[:, 0] + 1j * rel[:, 1]) / R
        w = amplitude * z ** (n - 1)          # dphi/dz = u_x - i u_y
        return np.stack([w.real, -w.imag], axis=1)
    r = np.sqrt(np.einsum("ij,ij->i", rel, rel))
    rho = np.hypot(rel[:, 0], rel[:, 1])
    safe_r = np.where(r > 0, r, 1.0)
    mu = np.where(r > 0, rel[:, 2] / safe_r, 1.0)
    coef = np.zeros(n + 1)
    coef[n] = 1.0
    pn = legendre.legval(mu, coef)
    dpn = legendre.legval(mu, legendre.legder(coef))
    scale = amplitude * (r / R) ** (n - 1)
    u_r = scale * pn
    u_t = -(scale / n) * (rho / safe_r) * dpn      # sin(theta) = rho / r
    e_r = rel / safe_r[:, None]
    safe_rho = np.where(rho > 0, rho, 1.0)
    e_t = np.stack([rel[:, 2] * rel[:, 0] / (safe_r * safe_rho),
                    rel[:, 2] * rel[:, 1] / (safe_r * safe_rho),
                    -rho / safe_r], axis=1)
    e_t[rho == 0] = 0.0
    vel = u_r[:, None] * e_r + u_t[:, None] * e_t
    if n == 1:
        vel[r == 0] = [0.0, 0.0, amplitude]
    return vel


def approaching(labels, speed, dim, axis=0):
    """Two drops (labels 0 and 1, as from shapes.two_drops) moving towards
    each other along ``axis`` at relative speed ``speed``: drop 0 gets
    +speed/2, drop 1 -speed/2 (zero total momentum for equal drops)."""
    labels = np.asarray(labels)
    vel = np.zeros((len(labels), dim))
    vel[labels == 0, axis] = speed / 2
    vel[labels == 1, axis] = -speed / 2
    return vel
