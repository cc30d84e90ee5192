"""Convergence of the 3D drop (issue 15): module drop_convergence's
measurement on laplace3d's drop and slab3d's slab, h, H and dx scaled
together by s (the particle count by s^-3, the mass by s^3, the time step by
s): radius R, bulk density, sigma and the n = 2 frequency omega against s,
with the order p and the limit q0 of q(s) = q0 + C s^p through the three
points.

Each resolution is laplace3d's drop (a 12^3 block: at s = 1 dx = 0.825,
R = 6.1, T = 0.2, laplace3d's physics; s = 1, 0.8 and 2/3 make block edges
of 12, 15 and 18) formed at rest to t = 50 (laplace3d's own
t_end), sampled at rest over t = 10 (R, bulk density:
validation._surface.bulk_state), then kicked with the n = 2 potential flow
(eps = 0.05 of R) and recorded for two expected periods (omega from a
damped cosine, as validation.oscillation does).  sigma comes from slab3d at
the same s (12 x 24 x 12 at s = 1, periodic in x and z; Kirkwood-Buff from
libsph's stress field, validation.slab's sampling and times), the drop's
own physics.

As in 2D, H is the range of the cohesion, a physical length: sigma is
expected to fall in proportion to s rather than converge to a non-zero
value, and omega_Rayleigh ~ sigma^(1/2) with it.  The rows give the fitted
limits and orders as measured.
"""
from . import drop_convergence as _dc

TITLE = "Convergence of the 3D drop: R, bulk density, sigma and omega at three resolutions"
ORDER = 53


def validate(mode, out_dir):
    return _dc.validate(mode, out_dir, dim=3, doc=__doc__)
