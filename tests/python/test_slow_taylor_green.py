"""taylor_green at Re = 10, N = 64 (slow suite): the decay rate within
1.35 x 60 / N^2 and second-order convergence from N = 32
(pysph_front.validation.taylor_green)."""
from pysph_front.validation import taylor_green as V


def test_decay_rate_re10_fine_and_order():
    coarse, fine = V.decay(32, 0.1, 0.2), V.decay(64, 0.1, 0.2)
    assert abs(fine.err) <= V.TOL_C / 64**2, fine.err
    p = V.order(abs(coarse.err), abs(fine.err))
    assert 1.5 <= p <= 2.5, p
