"""Binary drop collisions (issue 4, item 6; docs/method.md §8.4), the quick
runs of pysph_front.validation.collision: the head-on case file coalesces
at its low We, the off-centre one (B = 0.5) separates at its high We, the
off-centre geometry at the low speed coalesces, and the collisions (no
thermostat) conserve momentum to round-off and energy to the integration
error."""
import json

import pytest

from pysph_front.analysis import collision as ac
from pysph_front.validation import collision as C


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    return C.simulate("quick", tmp_path_factory.mktemp("collision"))


def _run(result, label):
    return next(r for r in result["runs"] if r["label"] == label)


def test_low_we_coalesces(result):
    for label in ("head-on, low We", "off-centre, low We"):
        r = _run(result, label)
        o = r["outcome"]
        assert o["outcome"] == ac.COALESCENCE, (label, C.history_text(r))
        assert o["settled"] and o["n_changes"] == 0, C.history_text(r)
        assert r["samples"][-1]["sizes"][0] >= 0.98 * r["n"]   # one drop holds (almost) all
        assert r["We"] < 10
    assert _run(result, "head-on, low We")["B"] == pytest.approx(0.0, abs=1e-6)


def test_high_we_separates(result):
    r = _run(result, "off-centre, high We")
    o = r["outcome"]
    print(json.dumps({"We": r["We"], "Re": r["Re"], "B": r["B"],
                      "history": C.history_text(r), "seconds": r["seconds"]}))
    assert o["outcome"] == ac.SEPARATION, C.history_text(r)
    assert o["n_final"] >= 2 and o["settled"]
    sizes = r["samples"][-1]["sizes"]
    assert sizes[1] >= 0.3 * r["n"]          # two big drops, not a drop and debris
    assert r["We"] > 30
    assert r["B"] == pytest.approx(0.5, abs=0.05)


def test_conservation_without_thermostat(result):
    for r in result["runs"]:
        assert r["status"].startswith(("finished", "stopped")), r["status"]
        assert r["dP"] < C.TOL_P
        assert r["dE"] < C.TOL_E
        assert r["T1"] > r["T0"]               # the kinetic energy lost became heat


def test_report_rows_and_figures(result, tmp_path):
    res = C.report(result, tmp_path)
    bad = [row for row in res.rows if row.verdict == "fail"]
    assert not bad, bad
    assert all(row.verdict in ("pass", "measured") for row in res.rows)
    assert len(res.figures) == 2
    for f in res.figures:
        with open(f, "rb") as fh:
            assert fh.read(8) == b"\x89PNG\r\n\x1a\n"
    print(f"quick collision runs: {result['seconds']:.0f} s")
