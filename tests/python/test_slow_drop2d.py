"""The default case in full (15 000 steps), against docs/cases.md's numbers for
drop2d: a round drop of radius about 8.2 whose bulk density is within 1% of
the binodal liquid density at T = 0.2, with no clustering, and no pair
closer than 0.8 of the median neighbour spacing (not met yet: strict xfail).
Its run time is a benchmark figure (the summary's wall_time_s, printed), not
an assertion."""
import json

import pytest

import pysph_front as sph

#: docs/cases.md §3.1's reference run: no pair closer than this fraction of the median
#: nearest-neighbour spacing
REF_MIN_PAIR = 0.8


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("drop2d")
    with sph.load_case("drop2d") as sim:
        s = sim.run(out=out, progress=False)
    print(json.dumps({k: s[k] for k in ("wall_time_s", "particle_steps_per_s")}))
    return s, out


def test_drop2d_default(run):
    s, out = run
    d, b = s["drop"], s["binodal"]
    assert s["status"] == "finished" and s["step"] == 15000 and s["time"] == pytest.approx(150)
    assert d["drop_count"] == 1 and d["n_drop"] == 400
    assert d["radius_area"] == pytest.approx(8.2, abs=0.25)
    assert d["radius_gyration"] == pytest.approx(d["radius_area"], rel=0.05)
    assert s["mean_temperature"] == pytest.approx(0.2, abs=0.005)
    assert abs(b["bulk_over_liquid"] - 1) < 0.01
    assert d["clustered_fraction"] == 0.0
    for f in ("drop2d.xdmf", "summary.json", "particles.png", "history.png", "profile.png"):
        assert (out / f).exists()
    assert len(list(out.glob("snapshot_*.h5"))) == 11


@pytest.mark.xfail(strict=True, reason="docs/cases.md's closest pair >= 0.8 median spacing: libsph "
                   "gives 0.75 (a surface pair; below the outermost layer 0.94). Issue 16 "
                   "(particle shifting with its free-surface treatment) is to close it.")
def test_drop2d_closest_pair(run):
    s, _ = run
    assert s["drop"]["min_pair_over_median"] >= REF_MIN_PAIR, s["drop"]["min_pair_over_median"]
