"""The oscillation validation's pieces around its runs (issue 15): sigma from
the Laplace law's planar limit, the kicked-record cache, the lattice-disc
start in the formed drops' state, and the large discs' rows."""
import json

import numpy as np
import pytest

from pysph_front.cases import lattice
from pysph_front.validation import _lattice_drops, oscillation


def test_sigma_is_the_planar_fit_and_the_free_fit_is_kept(tmp_path):
    """dp = sigma / R exactly with sigma = 2.1 through the origin; the free
    fit's sigma stored beside it (2.3) is returned for comparison only."""
    R = np.array([8.0, 12.0, 16.0, 20.0])
    pts = [{"R": float(r), "dp": 2.1 / r, "dp_err": 0.01} for r in R]
    (tmp_path / "laplace").mkdir()
    (tmp_path / "laplace" / "laplace_full.json").write_text(json.dumps(
        {"2": {"fit": {"sigma": 2.3, "sigma_err": 0.1}, "points": pts}}))
    s, e, s_free, e_free, source = oscillation.sigma_of_laplace(2, "full", tmp_path / "oscillation")
    assert s == pytest.approx(2.1, rel=1e-12) and e > 0
    assert (s_free, e_free) == (2.3, 0.1)
    assert "planar-limit" in source and "Laplace validation (full)" in source


def test_kicked_record_is_read_back_only_for_the_same_kick(tmp_path):
    rec = {"t": np.linspace(0, 1, 5), "amplitude": np.arange(5.0),
           "principal": np.ones((5, 2))}
    path, got = oscillation._cached_record(tmp_path, "formed_2d_n20_abc.h5", 0.1, 50.0, 100)
    assert got is None
    oscillation._store_record(path, rec)
    _, got = oscillation._cached_record(tmp_path, "formed_2d_n20_abc.h5", 0.1, 50.0, 100)
    assert set(got) == set(rec) and all(np.array_equal(got[k], rec[k]) for k in rec)
    for other in (("formed_2d_n20_abd.h5", 0.1, 50.0, 100), ("formed_2d_n20_abc.h5", 0.11, 50.0, 100),
                  ("formed_2d_n20_abc.h5", 0.1, 50.0, 101)):
        assert oscillation._cached_record(tmp_path, *other)[1] is None
    assert oscillation._cached_record(None, "x", 0.1, 50.0, 100) == (None, None)


def test_disc_start_is_the_lattice_at_the_state():
    """A square-lattice disc at the state's spacing (a lattice point at the
    centre), mass and T of the state, the density field preset."""
    state = {"spacing": 0.7446, "rho_field": 1.899, "T": 0.2, "mass": 1.0, "lattice": "square"}
    with _lattice_drops.disc_start("oscillation2d", 2, 6.0, state) as sim:
        pos = sim.field("position")
        assert np.all(np.linalg.norm(pos, axis=1) <= 6.0 + 1e-9)
        assert np.any(np.all(np.abs(pos) < 1e-12, axis=1))
        # the disc fills pi R^2 at the lattice's number density, to its rim
        n_expected = np.pi * 36 * lattice.number_density("square", 0.7446)
        assert abs(sim.n - n_expected) < 2 * np.pi * 6.0 / 0.7446
        assert np.all(sim.field("density") == 1.899)
        assert np.all(sim.field("mass") == 1.0) and np.all(sim.field("temperature") == 0.2)
        assert sim.get("eta") == 1.0 and sim.get("thermostat_T") == pytest.approx(0.2)


def test_relaxation_in_stages_continues_the_cached_shorter_one(tmp_path):
    """A disc relaxed to (1, 2) is the disc relaxed to 1, continued: the
    first stage is the cache entry a relaxation to 1 alone makes (read back,
    not run again), the second its own entry; the state at t = 2 is the
    uninterrupted run's to round-off (a snapshot restart); stages that do
    not increase are refused, naming them."""
    state = {"spacing": 0.7446, "rho_field": 1.899, "T": 0.2, "mass": 1.0, "lattice": "square"}
    sim1, path1 = _lattice_drops.relaxed_disc("oscillation2d", 2, 3.0, state, 1.0, tmp_path)
    sim1.close()
    stamp = path1.stat().st_mtime_ns
    sim2, path2 = _lattice_drops.relaxed_disc("oscillation2d", 2, 3.0, state, (1.0, 2.0), tmp_path)
    with sim2:
        assert path1.stat().st_mtime_ns == stamp and path2 != path1 and path2.is_file()
        assert "disc3_to2" in path2.name and sim2.time == pytest.approx(2.0, abs=0.02)
        staged = {f: sim2.field(f) for f in ("position", "velocity", "temperature")}
    with _lattice_drops.disc_start("oscillation2d", 2, 3.0, state) as direct:
        direct.init()
        direct.run_until(2.0 - 1e-9)
        for f, a in staged.items():
            b = direct.field(f)
            assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(b)), f
    with pytest.raises(ValueError, match=r"t_relax stages must increase.*\[2.0, 1.0\]"):
        _lattice_drops.relaxed_disc("oscillation2d", 2, 3.0, state, (2.0, 1.0), tmp_path)


def test_disc_relaxation_per_radius():
    assert oscillation.disc_t_relax(2, 40.0) == (150.0, 225.0)
    assert oscillation.disc_t_relax(2, 15.0) == 150.0 == oscillation.disc_t_relax(2, 30)


def _disc(settled=True, ok=False, gamma_ratio=0.6):
    return {"start": "disc", "disc_radius": 30.0, "R": 29.9, "N": 5100, "n": None,
            "gamma_visc": 0.001, "ratio": 2.7, "ratio_err": 0.05, "ratio_err_fit": 0.05,
            "omega_R": 0.016,
            "fit": {"omega": 0.043, "omega_err": 0.0005, "gamma": 0.001 * gamma_ratio,
                    "gamma_err": 1e-5, "period": 146.0, "period_err": 1.0, "offset": 0.0,
                    "omega_err_window": 1e-4},
            "settle": {"core_radii": [0.2, 0.35, 0.5, 0.65],
                       "core_pressures": [0.063, 0.062, 0.062, 0.062],
                       "pressure_spread": 0.02 if settled else 0.2, "radius_drift": 1e-6,
                       "t_relax": 150.0, "t_window": 20.0, "dp": 0.062,
                       "sigma_of_drop": 1.85, "settled": settled},
            "model": {"G": 0.507, "omega_G2_model": 0.0017, "additive": 0.0445,
                      "additive_err": 0.001, "omega": 0.043, "err": 0.0011,
                      "omega_G2_measured": 0.0016, "omega_G2_measured_err": 5e-5,
                      "G_needed": 0.47, "ratio_pred": 2.78, "ok": ok}}


@pytest.mark.parametrize("settled,ok,gamma_ratio", [(True, True, 0.95), (False, False, 0.6)])
def test_disc_rows_follow_the_measurements(settled, ok, gamma_ratio):
    """Each large disc gives three rows: settled, the elastic-capillary model,
    the damping within issue 15's 10% - judged from its numbers."""
    r = {"drops": [_disc(settled, ok, gamma_ratio)]}
    rows = oscillation.disc_rows(2, r)
    assert len(rows) == 3
    want = ["pass" if settled else "fail", "pass" if ok else "fail",
            "pass" if abs(gamma_ratio - 1) <= oscillation.TARGET_DAMPING else "fail"]
    assert [row.verdict for row in rows] == want
    assert "settled" in rows[0].quantity and "ω_G²" in rows[1].quantity
    assert "10%" in rows[2].law


def test_formed_drops_give_no_disc_rows():
    assert oscillation.disc_rows(2, {"drops": [{"start": "block"}, {"n": 20}]}) == []


def test_a_kicked_record_keeps_its_run_time(tmp_path):
    """The kick's wall time (and the drop's preparation passed in) is stored
    with the record, and a record read back reports that time, not the
    read's: the section's run time is that of a report without the cache."""
    from pysph_front.validation._surface import bulk_state, with_stress
    state = {"spacing": 0.7446, "rho_field": 1.899, "T": 0.2, "mass": 1.0, "lattice": "square"}
    outs = []
    for _ in range(2):
        sim, _ = _lattice_drops.relaxed_disc("oscillation2d", 2, 3.0, state, 1.0, tmp_path)
        with sim:
            st = bulk_state(with_stress(sim))
            outs.append(oscillation.kick_and_fit(sim, st, 2.0, 1.25, 1.0, tmp_path, "disc3",
                                                 setup_seconds=100.0))
    first, again = outs
    assert 100.0 < first["kick_seconds"] < 100.0 + 600
    assert again["kick_seconds"] == first["kick_seconds"]
    assert again["fit"] == first["fit"] and "seconds" not in first["record"]
    assert len(list(tmp_path.glob("kicked_*.npz"))) == 1
