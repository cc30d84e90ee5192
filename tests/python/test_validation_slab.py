"""The slab analysis (pysph_front.analysis.slab) and the slab validation's
rows, fast: the Kirkwood-Buff sum against its binned profile and against a
stress field built by hand, the bulk and escape measures, the verdicts and
the Laplace sigma it compares with; one short slab2d run (periodic in x,
free in y) checks the pieces on libsph's own stress field."""
import json

import numpy as np
import pytest

from pysph_front.analysis import slab
from pysph_front.analysis import surface as asf
from pysph_front.validation import FAIL, PASS
from pysph_front.validation import slab as vslab
from pysph_front.run.load import load_case


def synthetic(n=400, dim=2, seed=5):
    """Particles in a slab |y| < 5 with per-particle m u u + W tensors
    WP (symmetric, random) and the stress field that holds them."""
    rng = np.random.default_rng(seed)
    pos = np.column_stack([rng.uniform(0, 10, n), rng.uniform(-5, 5, n)]
                          + ([rng.uniform(0, 10, n)] if dim == 3 else []))
    m = rng.uniform(0.5, 1.5, n)
    rho = rng.uniform(1.6, 2.0, n)
    WP = np.zeros((n, 3, 3))
    A = rng.normal(size=(n, dim, dim))
    WP[:, :dim, :dim] = A + A.transpose(0, 2, 1)
    stress = -(rho / m)[:, None, None] * WP
    return pos, m, rho, WP, stress.reshape(n, 9)


@pytest.mark.parametrize("dim", [2, 3])
def test_kb_sigma_is_the_virial_sum_and_the_profile_integral(dim):
    pos, m, rho, WP, stress = synthetic(dim=dim)
    area = 10.0 if dim == 2 else 100.0
    tang = WP[:, 0, 0] if dim == 2 else 0.5 * (WP[:, 0, 0] + WP[:, 2, 2])
    want = (WP[:, 1, 1].sum() - tang.sum()) / (2 * area)
    got = slab.kb_sigma(stress, m, rho, area, dim)
    assert got == pytest.approx(want, rel=1e-12)
    prof = slab.profiles(pos, stress, m, rho, rho, area, dim, width=0.7)
    assert prof["integral"] == pytest.approx(2 * got, rel=1e-12)
    assert (prof["number"] * area * 0.7).sum() == pytest.approx(len(pos))


def strained_slab(rows, sigma0=2.1, aniso=-0.0078, nx=20, dx=0.745, dy=0.75):
    """A slab lattice whose bulk carries a tangential stress (p_N - p_T =
    ``aniso`` per volume, as a lattice strained along its period does) and
    whose two outer rows on each side carry the interfaces' tangential
    excess, 2 sigma0 A in all: (pos, mass, rho, stress, area)."""
    x, y = np.meshgrid(np.arange(nx) * dx, np.arange(rows) * dy, indexing="ij")
    pos = np.column_stack([x.ravel(), y.ravel()])
    n, area, V = len(pos), nx * dx, dx * dy
    m, rho = np.ones(n), np.full(n, 1.0 / V)
    WP = np.zeros((n, 3, 3))
    WP[:, 0, 0] = -aniso * V                     # p_N = 0, p_T = -aniso
    j = np.rint(pos[:, 1] / dy).astype(int)
    outer = (j < 2) | (j >= rows - 2)
    WP[outer, 0, 0] -= 2 * sigma0 * area / outer.sum()
    stress = (-(rho / m)[:, None, None] * WP).reshape(n, 9)
    return pos, m, rho, stress, area


def test_interface_sigma_removes_the_strained_bulk():
    # the plain Kirkwood-Buff sum of a slab with a stressed bulk grows with
    # its thickness (slab2d: 2.024, 1.934, 1.846 at 30, 60, 90 rows); the
    # interfaces' excess does not
    got, plain = [], []
    for rows in (30, 60):
        pos, m, rho, stress, area = strained_slab(rows)
        kb = slab.kb_sigma(stress, m, rho, area, 2)
        b = slab.bulk(pos, stress, m, rho, rho, area, 2)
        assert b["p_N"] - b["p_T"] == pytest.approx(-0.0078, rel=1e-9)
        plain.append(kb)
        got.append(slab.interface_sigma(kb, b["p_N"], b["p_T"], m.sum(), b["mass_density"],
                                        area))
    assert got == pytest.approx([2.1, 2.1], rel=1e-9)
    assert plain[1] - plain[0] == pytest.approx(-0.5 * 0.0078 * 30 * 0.75, rel=1e-9)
    # an isotropic bulk: the excess is the plain sum
    pos, m, rho, stress, area = strained_slab(30, aniso=0.0)
    kb = slab.kb_sigma(stress, m, rho, area, 2)
    b = slab.bulk(pos, stress, m, rho, rho, area, 2)
    assert slab.interface_sigma(kb, b["p_N"], b["p_T"], m.sum(), b["mass_density"],
                                area) == pytest.approx(kb, rel=1e-12)


def test_bulk_of_a_uniform_lattice_and_escaped():
    dx = 0.75
    x, y = np.meshgrid(np.arange(20) * dx, np.arange(30) * dx, indexing="ij")
    pos = np.column_stack([x.ravel(), y.ravel()])
    n = len(pos)
    m, rho = np.ones(n), np.full(n, 1.9)
    WP = np.zeros((n, 3, 3))
    WP[:, 0, 0], WP[:, 1, 1] = 0.3, 0.1          # p_T = 0.3 / V, p_N = 0.1 / V
    stress = (-(rho / m)[:, None, None] * WP).reshape(n, 9)
    area = 20 * dx
    b = slab.bulk(pos, stress, m, rho, rho, area, 2)
    assert b["number"] == pytest.approx(1 / dx**2, rel=1e-9)
    assert b["p_T"] == pytest.approx(0.3 / dx**2, rel=1e-9)
    assert b["p_N"] == pytest.approx(0.1 / dx**2, rel=1e-9)
    assert slab.escaped(pos) == 0
    far = np.vstack([pos, [[3.0, 30 * dx + 5.0]]])
    assert slab.escaped(far) == 1


def fake_result(sigma, aniso=0.0, rho=1.8967, escaped=0, rows=30):
    share = 0.5 * aniso * 0.75 * rows
    return {"n": 24 * rows, "rows": rows, "sigma": sigma, "sigma_err": 0.005, "T": 0.2,
            "sigma_kb": sigma + share, "sigma_kb_err": 0.005, "bulk_share": share,
            "times": {"t_form": 60, "t_average": 40, "samples": 21},
            "anisotropy": aniso, "bulk_p_N": 0.0, "bulk_p_T": -aniso, "bulk_thickness": 21.7,
            "bulk_density": rho, "bulk_density_long": 1.80, "bulk_number": 1.79,
            "rho_l": 1.8948, "rho_v": 7.3e-8, "escaped": escaped}


def test_rows_judge_the_targets():
    lap = (2.32, 0.11, "test")
    rows = vslab.rows_for(2, fake_result(2.30), lap, lap_free=(2.5, 0.1, "free"))
    assert rows[2].verdict not in (PASS, FAIL) and rows[2].error == "-8.0%"
    assert rows[1].quantity.startswith("σ (slab) against σ (Laplace") and rows[1].verdict == PASS
    rows = vslab.rows_for(2, fake_result(2.03, aniso=0.02, rho=1.93, escaped=2), lap,
                          fake_result(2.08, aniso=0.02, rows=60))
    got = [r.verdict for r in rows if r.verdict in (PASS, FAIL)]
    assert got == [FAIL, FAIL, FAIL, FAIL]      # sigma, thickness, density, vapour
    rows = vslab.rows_for(2, fake_result(2.30, aniso=-0.008), lap,
                          fake_result(2.31, aniso=-0.008, rows=60))
    assert [r.verdict for r in rows if r.verdict in (PASS, FAIL)] == [PASS] * 4


#: the full report's Laplace drops (report/README.md of 2026-12-25): R, dp, error
REPORT_DROPS = {2: ((8.397, 0.2692, 0.0077), (10.498, 0.2028, 0.0044), (12.602, 0.1576, 0.0076),
                    (16.805, 0.1164, 0.0045), (21.007, 0.0986, 0.0029)),
                3: ((5.086, 0.9425, 0.0456), (6.101, 0.7136, 0.0355), (7.119, 0.6269, 0.0208),
                    (8.137, 0.5503, 0.0064), (9.156, 0.4671, 0.0079),
                    (10.174, 0.4322, 0.0087))}


@pytest.mark.parametrize("dim", [2, 3])
def test_the_planar_laplace_fit(dim):
    # exact data: sigma back, chi^2 0
    R = np.array([6.0, 9.0, 14.0])
    f = asf.laplace_fit_planar(R, (dim - 1) * 2.1 / R, 0.01, dim)
    assert f["sigma"] == pytest.approx(2.1, rel=1e-12) and f["chi2_red"] < 1e-20
    assert f["sigma_of_R"] == pytest.approx([2.1] * 3, rel=1e-12)
    # the constants the slab falls back on are the report's drops refitted;
    # a free intercept there gives the report's larger sigma and p0 < 0
    R, dp, e = map(np.array, zip(*REPORT_DROPS[dim]))
    f = asf.laplace_fit_planar(R, dp, e, dim)
    want = vslab.SIGMA_LAPLACE_PLANAR_REPORT[dim]
    assert round(f["sigma"], 3) == want[0] and round(f["sigma_err"], 3) == want[1]
    free = asf.laplace_fit(R, dp, e, dim)
    assert round(free["sigma"], 2) == vslab.SIGMA_LAPLACE_REPORT[dim][0] and free["p0"] < 0


def test_laplace_sigma_from_this_report_or_the_last_full_one(tmp_path):
    (tmp_path / "laplace").mkdir()
    pts = [{"R": R, "dp": 2.2 / R, "dp_err": 0.001} for R in (8.0, 12.0, 16.0)]
    (tmp_path / "laplace" / "laplace_quick.json").write_text(
        json.dumps({"2": {"fit": {"sigma": 2.4, "sigma_err": 0.1}, "points": pts}}))
    out = tmp_path / "slab"
    assert vslab.laplace_sigma(2, "quick", out, planar=False)[:2] == (2.4, 0.1)
    assert vslab.laplace_sigma(2, "quick", out)[0] == pytest.approx(2.2, rel=1e-12)
    assert vslab.laplace_sigma(3, "quick", out)[:2] == vslab.SIGMA_LAPLACE_PLANAR_REPORT[3]
    assert vslab.laplace_sigma(2, "full", out)[:2] == vslab.SIGMA_LAPLACE_PLANAR_REPORT[2]
    assert vslab.laplace_sigma(2, "full", out, planar=False)[:2] == vslab.SIGMA_LAPLACE_REPORT[2]


def test_short_slab2d_run():
    with load_case("slab2d", **{"particles.n": [24, 12]}) as sim:
        sim.init()
        sim.step(20)
        s = vslab.slab_sample(sim, 2)
        prof = slab.profiles(sim.field("position"), sim.field("stress"), sim.field("mass"),
                             sim.field("density"), sim.field("density_long"),
                             vslab._area(sim, 2), 2)
        assert prof["integral"] == pytest.approx(2 * s["sigma_kb"], rel=1e-9)
        # sigma is the interfaces' excess: the plain sum less the bulk's share
        share = 0.5 * (s["bulk_p_N"] - s["bulk_p_T"]) * sim.n / (
            vslab._area(sim, 2) * s["bulk_mass_density"])
        assert s["sigma"] == pytest.approx(s["sigma_kb"] - share, rel=1e-12)
        # the lattice starts at the formed drops' number density 1.80
        assert s["bulk_number"] == pytest.approx(1 / 0.745**2, rel=0.02)
        assert s["escaped"] == 0 and s["sigma"] > 0
