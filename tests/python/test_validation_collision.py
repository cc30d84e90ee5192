"""pysph_front.analysis.collision on synthetic data whose answer is known:
the dimensionless numbers, the two-drop set-up, the drop count and the
outcome classification (the collision validation builds on these)."""
import numpy as np
import pytest

from pysph_front.analysis import collision as ac
from pysph_front import shapes


def test_dimensionless_numbers():
    assert ac.weber(2.0, 10.0, 3.0, 4.0) == pytest.approx(45.0)
    assert ac.reynolds(2.0, 10.0, 3.0, 0.5) == pytest.approx(120.0)
    assert ac.reynolds(2.0, 10.0, 3.0, 0.0) == float("inf")
    oh = ac.ohnesorge(2.0, 10.0, 4.0, 0.5)
    assert oh == pytest.approx(np.sqrt(ac.weber(2.0, 10.0, 3.0, 4.0))
                               / ac.reynolds(2.0, 10.0, 3.0, 0.5))


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("B", [0.0, 0.5])
def test_collision_pair_geometry(dim, B, rng):
    drop = shapes.ball(dim, 4.0, dx=0.75)
    n = len(drop)
    vel = 0.01 * rng.standard_normal(drop.shape) + 0.3      # drift + noise
    T = 0.2 + 0.01 * rng.random(n)
    D, U, gap = 8.0, 2.0, 5.0
    pos, v, temp, labels = ac.collision_pair(drop + 7.0, vel, T, U, B, D, gap, angle=0.3)
    assert pos.shape == (2 * n, dim) and v.shape == (2 * n, dim)
    assert np.array_equal(labels, np.repeat([0, 1], n))
    assert np.array_equal(temp, np.concatenate([T, T]))
    # zero total momentum, relative speed U along x
    assert np.allclose(v.sum(axis=0), 0.0, atol=1e-12 * 2 * n)
    u0, u1 = v[labels == 0].mean(axis=0), v[labels == 1].mean(axis=0)
    assert u0[0] - u1[0] == pytest.approx(U)
    assert np.allclose((u0 - u1)[1:], 0.0, atol=1e-12)
    # the outermost particles gap apart along x, centres b apart along y
    assert pos[labels == 1, 0].min() - pos[labels == 0, 0].max() == pytest.approx(gap)
    c0, c1 = pos[labels == 0].mean(axis=0), pos[labels == 1].mean(axis=0)
    assert c1[1] - c0[1] == pytest.approx(B * D)
    assert ac.impact_parameter(pos, v, labels, D) == pytest.approx(B, abs=1e-12)
    # the second copy is the first one turned: same set of distances
    d0 = np.sort(np.linalg.norm(pos[labels == 0] - c0, axis=1))
    d1 = np.sort(np.linalg.norm(pos[labels == 1] - c1, axis=1))
    assert np.allclose(d0, d1)


def test_impact_parameter_oblique():
    # centres (0,0) and (3,4), relative velocity along (1,0): b = 4
    pos = np.array([[0.0, 0.0], [3.0, 4.0]])
    vel = np.array([[1.0, 0.0], [-1.0, 0.0]])
    assert ac.impact_parameter(pos, vel, [0, 1], 2.0) == pytest.approx(2.0)
    # relative velocity along the line of centres: head-on
    vel = np.array([[0.3, 0.4], [-0.3, -0.4]])
    assert ac.impact_parameter(pos, vel, [0, 1], 2.0) == pytest.approx(0.0, abs=1e-12)


def test_count_drops_blobs_and_fragments():
    a = shapes.disc(5.0, dx=0.75)
    b = shapes.disc(3.0, dx=0.75, centre=[20.0, 0.0])
    loose = np.array([[0.0, 30.0], [40.0, 40.0], [40.6, 40.0]])   # a monomer, a dimer
    pos = np.concatenate([a, b, loose])
    sizes = ac.drop_sizes(pos)
    assert sizes.tolist()[:2] == [len(a), len(b)]
    assert sorted(sizes.tolist()[2:]) == [1, 2]
    c = ac.count_drops(pos, min_size=5)
    assert c == {"drops": 2, "fragments": 2, "n_in_fragments": 3, "sizes": [len(a), len(b)]}
    # a bridge of particles at the lattice spacing joins the two discs
    bridge = np.stack([np.arange(5.0, 17.1, 0.75), np.zeros(17)], axis=1)
    joined = np.concatenate([a, b, bridge[~np.isin(bridge[:, 0], np.concatenate([a, b])[:, 0])]])
    assert ac.count_drops(joined, min_size=5)["drops"] == 1


def test_classify_outcomes():
    t = np.arange(8.0)
    co = ac.classify(t, [2, 2, 1, 1, 1, 1, 1, 1])
    assert co["outcome"] == ac.COALESCENCE and co["n_final"] == 1
    assert co["t_contact"] == 2.0 and co["t_separation"] is None and co["settled"]
    sep = ac.classify(t, [2, 2, 1, 1, 1, 3, 3, 3])
    assert sep["outcome"] == ac.SEPARATION and sep["n_final"] == 3
    assert sep["t_contact"] == 2.0 and sep["t_separation"] == 5.0 and sep["settled"]
    # a short-lived break-up that merges again is coalescence, with 2 changes
    back = ac.classify(t, [2, 1, 1, 2, 1, 1, 1, 1])
    assert back["outcome"] == ac.COALESCENCE and back["n_changes"] == 2
    # separated, merged, separated again: the last break-up counts
    again = ac.classify(t, [2, 1, 2, 2, 1, 2, 2, 2])
    assert again["outcome"] == ac.SEPARATION and again["t_separation"] == 5.0
    never = ac.classify(t, [2] * 8)
    assert never["outcome"] == ac.NO_CONTACT and never["t_contact"] is None
    unsettled = ac.classify(t, [2, 1, 1, 1, 1, 1, 2, 1])
    assert unsettled["outcome"] == ac.COALESCENCE and not unsettled["settled"]
    with pytest.raises(ValueError):
        ac.classify([0.0, 1.0], [1])


def test_principal_extents_and_drift():
    x = np.linspace(-1, 1, 201)
    line = np.stack([x, 2 * x], axis=1)                       # along (1, 2)
    ext = ac.principal_extents(line)
    assert ext[0] == pytest.approx(np.sqrt(5) * x.std()) and ext[1] == pytest.approx(0, abs=1e-9)
    disc = shapes.disc(20.0, dx=0.25)
    assert ac.principal_extents(disc) == pytest.approx([10.0, 10.0], rel=0.01)
    assert ac.drift([1.0, 1.5, 0.0, 1.2], 2.0) == pytest.approx(0.5)
    assert ac.drift([[0.0, 0.0], [3.0, 4.0]], 10.0) == pytest.approx(0.5)


def test_min_gap_between_drops():
    a = shapes.disc(4.0, dx=1.0)
    b = shapes.disc(4.0, dx=1.0, centre=[12.0, 0.0])       # outermost points 4 apart
    dust = np.array([[6.0, 20.0]])
    pos = np.concatenate([a, b, dust])
    assert ac.min_gap(pos, min_size=5, rc=6.0) == pytest.approx(4.0)
    assert ac.min_gap(pos, min_size=5, rc=3.0) == float("inf")       # beyond the search
    assert ac.min_gap(a, min_size=5, rc=6.0) == float("inf")         # one drop only
    # the dust particle is not a drop: its distance does not count
    near = np.concatenate([a, b, np.array([[6.0, 2.5]])])  # 3.2 from both
    assert ac.min_gap(near, min_size=5, rc=6.0) == pytest.approx(4.0)


def test_count_history_runs():
    t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]
    assert ac.count_history(t, [2, 2, 1, 1, 3, 3]) == [(2, 0.0, 1.0), (1, 2.0, 3.0), (3, 4.0, 5.0)]
    assert ac.count_history([0.0], [1]) == [(1, 0.0, 0.0)]
    assert ac.count_history([], []) == []


@pytest.mark.parametrize("name, B", [("collision_headon", 0.0), ("collision_offcenter", 0.5)])
def test_collision_case_files(name, B):
    """The case files load, build two equal drops approaching without a
    thermostat, and the validation reads them (no run)."""
    import pysph_front as sph
    from pysph_front.validation import collision as C
    with sph.load_case(name) as sim:
        assert sim.get("thermostat") == "none"
        v = sim.field("velocity")
        n = sim.n
        assert n % 2 == 0 and np.allclose(v.sum(axis=0), 0.0, atol=1e-9)
        assert v[: n // 2, 0].mean() - v[n // 2:, 0].mean() == pytest.approx(
            sim.case.get("particles", "speed"))
    spec = C.case_spec(name)
    assert spec["physics"]["temperature_density"] == "long"
    assert spec["gap"] > 2 * spec["physics"]["H"]          # beyond the cohesive range
    D = 2 * spec["radius"]
    assert spec["offset"] / D == pytest.approx(B, abs=0.03)


def test_surface_tension_source(tmp_path):
    from pysph_front.validation import collision as C
    from pysph_front.validation import laplace as L
    sig, err, src = C.surface_tension("quick", tmp_path / "collision")
    if L.SIGMA_2D_COLLISION is None:   # no full-report value: docs/cases.md's
        assert (sig, err) == C.SIGMA_CASES and "docs/cases.md" in src
        assert not C.measured_at_settings(src)
    else:                              # the full report's value at the collision settings
        assert (sig, err) == tuple(L.SIGMA_2D_COLLISION[:2])
        assert C.measured_at_settings(src) and "SIGMA_2D_COLLISION" in src
    default = (sig, err, src)
    # the T = 0.2 (short) fit of the Laplace validation is not at the collision settings
    (tmp_path / "laplace").mkdir()
    f = tmp_path / "laplace" / "laplace_quick.json"
    f.write_text('{"2": {"fit": {"sigma": 2.2, "sigma_err": 0.1}}}')
    assert C.surface_tension("quick", tmp_path / "collision") == default
    # its fit at the collision settings is
    f.write_text('{"2": {"fit": {"sigma": 2.2, "sigma_err": 0.1}}, '
                 '"2_collision": {"fit": {"sigma": 1.9, "sigma_err": 0.05, "chi2_red": 0.4}, '
                 '"points": [{"R": 6.0}, {"R": 8.0}, {"R": 14.1}]}}')
    sig, err, src = C.surface_tension("quick", tmp_path / "collision")
    assert (sig, err) == (1.9, 0.05) and C.measured_at_settings(src)
    assert "laplace_quick.json" in src and "R = 6.0-14.1" in src and "T = 0.3" in src
    # another mode's file is not read
    assert C.surface_tension("full", tmp_path / "collision") == default


def test_laplace_at_the_collision_settings(tmp_path, monkeypatch):
    """The Laplace validation's drops at the collision settings (tiny and
    short here): made as the collision drops are, cached, fitted, rows."""
    from pysph_front.validation import collision as C
    from pysph_front.validation import laplace as L
    monkeypatch.setitem(L.COLLISION_RADII, "quick", (4.0, 5.0, 6.0))
    monkeypatch.setitem(L.COLLISION_T_FORM, "quick", 1.0)
    monkeypatch.setitem(L.COLLISION_T_AVERAGE, "quick", 0.2)
    monkeypatch.setitem(L.COLLISION_SAMPLES, "quick", 2)
    c = L.measure_collision("quick", cache=tmp_path)
    st = c["settings"]
    spec = C.case_spec(L.COLLISION_CASE)
    assert st["temperature_density"] == "long" and st["thermostat_T"] == spec["temperature"]
    assert st["thermostat_tau"] == C.RELAX_TAU and st["eta"] == spec["physics"]["eta"]
    assert [p["block"] for p in c["points"]] == [4.0, 5.0, 6.0] and not c["failed"]
    assert len(list(tmp_path.glob("formed_2d_collision_r*.h5"))) == 3
    for p in c["points"]:
        assert p["T"] == pytest.approx(spec["temperature"], rel=0.2)
    assert c["fit"] is not None and np.isfinite(c["fit"]["sigma"])
    again = L.measure_collision("quick", cache=tmp_path)          # from the cache
    assert [p["dp"] for p in again["points"]] == [p["dp"] for p in c["points"]]
    rows = L.collision_rows(c, {"sigma": 2.0})
    assert [r.case for r in rows] == [L.COLLISION_LABEL] * 2
    assert "against T = 0.2" in rows[0].error and "χ²/dof" in rows[1].ours
    assert "| 4 |" in L._collision_text("quick", c)
    assert L.collision_rows({**c, "fit": None}, None)[0].verdict == "fail"
