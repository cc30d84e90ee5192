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


def linear(pos, gradient, origin=None):
    """The linear field u = G (x - origin): ``gradient`` is G, dim x dim
    (nested or flat row-major); e.g. the elliptical drop's u = (-100 x,
    100 y) is G = [[-100, 0], [0, 100]].  origin defaults to 0."""
    pos = np.asarray(pos, dtype=np.float64)
    dim = pos.shape[1]
    G = np.asarray(gradient, dtype=np.float64)
    if G.size != dim * dim:
        raise ValueError(f"gradient must have {dim} x {dim} = {dim * dim} entries, got {G.size}")
    G = G.reshape(dim, dim)
    o = np.zeros(dim) if origin is None else np.asarray(origin, dtype=np.float64)
    return (pos - o) @ G.T


def taylor_green(pos, speed, wavelength, origin=None):
    """The 2D Taylor-Green vortex array u = U sin(k x) cos(k y),
    v = -U cos(k x) sin(k y), k = 2 pi / wavelength, x and y measured from
    origin (default 0): divergence-free, a steady Euler flow whose kinetic
    energy decays as exp(-2 nu |k|^2 t) = exp(-16 pi^2 nu t / L^2) with
    viscosity (|k|^2 = 2 k^2).  The periodic box is [0, L]^2 from origin."""
    pos = np.asarray(pos, dtype=np.float64)
    if pos.shape[1] != 2:
        raise ValueError("the Taylor-Green vortex is 2D")
    if not wavelength > 0:
        raise ValueError(f"wavelength must be > 0, got {wavelength}")
    o = np.zeros(2) if origin is None else np.asarray(origin, dtype=np.float64)
    k = 2.0 * np.pi / wavelength
    x, y = (pos - o).T
    return np.stack([speed * np.sin(k * x) * np.cos(k * y),
                     -speed * np.cos(k * x) * np.sin(k * y)], axis=1)
