"""Initial temperature profiles of the case files ([particles]
temperature_profile): a step across x = interface, or a Gaussian bump.

    uniform    T = temperature
    step       T = temperature for x < interface, temperature_right beyond
    gaussian   T = temperature + amplitude exp(-|x - centre|^2 / (2 width^2))

Each returns an (n,) float64 array for positions (n, dim).
"""
import numpy as np

KINDS = ("uniform", "step", "gaussian")


def step(pos, left, right, interface=0.0):
    pos = np.asarray(pos, dtype=np.float64)
    return np.where(pos[:, 0] < interface, float(left), float(right))


def gaussian(pos, base, amplitude, width, centre=None):
    pos = np.asarray(pos, dtype=np.float64)
    if not width > 0:
        raise ValueError(f"temperature_width must be > 0, got {width}")
    c = np.zeros(pos.shape[1]) if centre is None else np.asarray(centre, dtype=np.float64)
    r2 = np.einsum("ij,ij->i", pos - c, pos - c)
    return base + amplitude * np.exp(-r2 / (2.0 * width**2))
