"""The report tool (pysph_front.cli.report, `sph report`) on fake validation
modules: the table, the README sections, figures, run times, failures."""
import json
import math
import re
import types

import pytest

from pysph_front import cli
from pysph_front.cli import report
from pysph_front.validation import (FAIL, LAW, MEASURED, PASS, REGRESSION, Result, Row,
                                    discover, judged)


def fake_module(name, rows, figures=(), text="", order=50, fail=None, title=None, seconds=0.0):
    mod = types.ModuleType(f"pysph_front.validation.{name}")
    mod.TITLE = title or f"The {name} validation"
    mod.ORDER = order
    calls = []

    def validate(mode, out_dir):
        calls.append((mode, out_dir))
        if fail:
            raise fail
        figs = []
        for f in figures:
            p = out_dir / f
            p.write_bytes(b"\x89PNG\r\n\x1a\n fake")
            figs.append(p)
        return Result(rows=list(rows), figures=figs, text=text, seconds=seconds)
    mod.validate = validate
    mod.calls = calls
    return mod


def test_format_table_columns_and_escaping():
    rows = [Row("laplace2d", "sigma | slope", "dp = sigma / R", "1.96 +- 0.21", "+2.0%", PASS,
                LAW),
            Row("drop2d", "radius\nfrom area", "about 8.2", "8.18", "-0.2%", FAIL, LAW),
            Row("sod", "L1", "<= 0.04 (1.35 x fitted)", "0.03", "0.7 x", PASS, REGRESSION),
            Row("drop2d", "surface density", "no law", "0.88", "n/a", MEASURED)]
    t = report.format_table(rows).splitlines()
    assert t[0] == ("| case | quantity | law or claim, with its tolerance | ours | error | "
                    "tolerance from | verdict |")
    assert t[1] == "|---|---|---|---|---|---|---|"
    assert t[2] == (r"| laplace2d | sigma \| slope | dp = sigma / R | 1.96 +- 0.21 | +2.0% | "
                    "law | pass |")
    assert t[3] == "| drop2d | radius from area | about 8.2 | 8.18 | -0.2% | law | **fail** |"
    assert t[4] == "| sod | L1 | <= 0.04 (1.35 x fitted) | 0.03 | 0.7 x | regression | pass |"
    assert t[5] == "| drop2d | surface density | no law | 0.88 | n/a | - | measured |"
    # every line has the same number of unescaped separators
    for line in t:
        assert len(re.findall(r"(?<!\\)\|", line)) == 8


def test_format_table_accepts_dicts():
    row = {"case": "c", "quantity": "q", "law": "l", "ours": "1", "error": "0",
           "verdict": "measured", "basis": ""}
    assert report.format_table([row]).splitlines()[2] == "| c | q | l | 1 | 0 | - | measured |"


def test_a_row_without_a_verdict_raises():
    """No default verdict: a row that does not say pass, fail or measured
    cannot be built, as a Row or as the dict a validation may hand."""
    with pytest.raises(TypeError, match="verdict"):
        Row("c", "q", "l", "1", "0")
    for verdict in (True, "ok", "", None, "passed"):
        with pytest.raises(ValueError, match="verdict must be one of pass, fail, measured"):
            Row("c", "q", "l", "1", "0", verdict, LAW)
    with pytest.raises(TypeError, match="verdict"):
        report._normalised({"case": "c", "quantity": "q", "law": "l", "ours": "1", "error": "0"})
    with pytest.raises(TypeError):          # the old 'ok' flag is not a verdict
        report._normalised({"case": "c", "quantity": "q", "law": "l", "ours": "1",
                            "error": "0", "ok": True})
    # a judged row says what its tolerance rests on; a measured one does not
    with pytest.raises(ValueError, match="needs a basis"):
        Row("c", "q", "l", "1", "0", PASS)
    with pytest.raises(ValueError, match="needs a basis"):
        Row("c", "q", "l", "1", "0", FAIL, "fitted")
    with pytest.raises(ValueError, match="no tolerance basis"):
        Row("c", "q", "l", "1", "0", MEASURED, LAW)
    # judged() wants a comparison, not a number or None
    assert judged(True) == PASS and judged(False) == FAIL
    import numpy as np
    assert judged(np.float64(2.0) > 1) == PASS
    for bad in (None, 1, 0.0, "yes"):
        with pytest.raises(TypeError):
            judged(bad)


def test_a_validation_handing_a_row_without_verdict_fails_its_section(tmp_path):
    """A validation whose rows lack verdicts does not pass: its section
    reads as a failed run."""
    mod = fake_module("noverdict", [{"case": "c", "quantity": "q", "law": "l", "ours": "1",
                                     "error": "0"}])
    res, _ = report.run_validation(mod, "quick", tmp_path, log=lambda s: None)
    assert [r.verdict for r in res.rows] == [FAIL] and res.rows[0].ours == "failed"
    assert "verdict" in res.rows[0].error


def test_header_counts_every_verdict(tmp_path):
    rows = [Row("a", "q1", "l", "1", "0", PASS, LAW), Row("a", "q2", "l", "1", "0", PASS, LAW),
            Row("a", "q3", "l", "1", "0", PASS, REGRESSION),
            Row("a", "q4", "l", "1", "0", PASS, "claim"),
            Row("a", "q5", "l", "9", "+800%", FAIL, LAW),
            Row("a", "q6", "l", "3", "n/a", MEASURED), Row("a", "q7", "l", "4", "n/a", MEASURED)]
    text = report.write_report("full", tmp_path / "r", tmp_path / "w",
                               modules=[fake_module("alpha", rows)],
                               log=lambda s: None).read_text()
    assert ("7 rows: 4 pass, 1 fail, 2 measured (the passes: 2 against a physics law, 1 "
            "against a claim of the paper or docs/cases.md, 1 within a regression bound") in text
    assert report.verdict_counts(rows) == (
        {"pass": 4, "fail": 1, "measured": 2}, {"law": 2, "claim": 1, "regression": 1})


def test_only_does_not_merge_a_report_without_verdicts(tmp_path):
    """An older results.json (rows with an 'ok' flag, no verdict) is not
    merged into: its rows would have no verdict."""
    out, work = tmp_path / "r", tmp_path / "w"
    report.write_report("full", out, work, modules=list(_three()), log=lambda s: None)
    data = json.loads((out / "results.json").read_text())
    for v in data["validations"]:
        for r in v["rows"]:
            r["ok"] = r.pop("verdict") != FAIL
            del r["basis"]
    (out / "results.json").write_text(json.dumps(data))
    assert report.previous_sections(out, "full") is None
    a, b, c = _three()
    text = report.write_report("full", out, work, only=["beta"], modules=[a, b, c],
                               log=lambda s: None).read_text()
    assert "## The beta validation" in text and "## The alpha validation" not in text


def test_report_writes_readme_figures_and_json(tmp_path):
    a = fake_module("alpha", [Row("caseA", "x", "x = 1", "1.01", "+1%", PASS, LAW)],
                    figures=["plot.png"], text="Alpha used h = 1.", order=1)
    b = fake_module("beta", [Row("caseB", "y", "y < 2", "3.5", "+75%", FAIL, LAW)],
                    figures=["beta_fig.png"], order=2)
    out, work = tmp_path / "report", tmp_path / "work"
    readme = report.write_report("quick", out, work, modules=[a, b], log=lambda s: None)
    text = readme.read_text()
    assert a.calls[0][0] == "quick" and a.calls[0][1] == work / "alpha"
    assert "    sph report --quick --out " in text          # the command that regenerates it
    assert re.search(r"^    sph report --out \S+ +# the full resolutions", text, re.M)
    assert "| caseA | x | x = 1 | 1.01 | +1% | law | pass |" in text
    assert "| caseB | y | y < 2 | 3.5 | +75% | law | **fail** |" in text
    # one table with both rows before the per-validation sections
    results = text.index("## Results")
    assert text.index("| caseA |", results) < text.index("| caseB |", results) \
        < text.index("## The alpha validation")
    assert "Alpha used h = 1." in text
    assert "## Run times" in text and "| **total** |" in text
    # figures copied with the module prefix (not doubled), linked from the README
    assert (out / "alpha_plot.png").exists() and (out / "beta_fig.png").exists()
    assert "![alpha_plot.png](alpha_plot.png)" in text
    assert "![beta_fig.png](beta_fig.png)" in text
    data = json.loads((out / "results.json").read_text())
    assert data["mode"] == "quick" and data["total_seconds"] >= 0
    assert [v["name"] for v in data["validations"]] == ["alpha", "beta"]
    assert data["validations"][1]["rows"][0]["verdict"] == "fail"
    assert data["validations"][1]["rows"][0]["basis"] == "law"
    assert "2 rows: 1 pass, 1 fail, 0 measured" in text


def test_report_full_mode_command_and_stale_figures(tmp_path):
    out = tmp_path / "report"
    out.mkdir()
    (out / "old_figure.png").write_bytes(b"old")
    a = fake_module("alpha", [Row("c", "q", "l", "1", "0", PASS, LAW)])
    text = report.write_report("full", out, tmp_path / "w", modules=[a],
                               log=lambda s: None).read_text()
    assert not (out / "old_figure.png").exists()
    assert "Mode **full**" in text
    assert re.search(rf"^    sph report --out {re.escape(str(out))} +# this report \(", text, re.M)
    assert re.search(rf"^    sph report --quick --out {re.escape(str(out))} +# small drops", text,
                     re.M)
    assert report.command_line("full", "report") == "sph report"
    assert report.command_line("quick", "report", ["kernels"]) == "sph report --quick --only kernels"


def test_failed_validation_is_reported_not_raised(tmp_path):
    good = fake_module("good", [Row("c", "q", "l", "1", "0", PASS, LAW)], order=1)
    bad = fake_module("bad", [], fail=RuntimeError("boom"), order=2)
    out = tmp_path / "r"
    text = report.write_report("quick", out, tmp_path / "w", modules=[good, bad],
                               log=lambda s: None).read_text()
    assert "| bad | validation run | runs to the end | failed | RuntimeError: boom | claim | **fail** |" in text
    assert "RuntimeError: boom" in text and "Traceback" in text
    assert "| c | q | l | 1 | 0 | law | pass |" in text


def test_only_selects_and_rejects(tmp_path):
    a = fake_module("alpha", [Row("a", "q", "l", "1", "0", PASS, LAW)])
    b = fake_module("beta", [Row("b", "q", "l", "2", "0", PASS, LAW)])
    text = report.write_report("quick", tmp_path / "r", tmp_path / "w", only=["beta"],
                               modules=[a, b], log=lambda s: None).read_text()
    assert "| b |" in text and "| a |" not in text and not a.calls
    with pytest.raises(report.UnknownValidation, match="gamma"):
        report.write_report("quick", tmp_path / "r", tmp_path / "w", only=["gamma"],
                            modules=[a, b], log=lambda s: None)


def _three(order_b=2, **b):
    a = fake_module("alpha", [Row("a", "q", "l", "1", "0", PASS, LAW)], figures=["fa.png"],
                    text="Alpha text.", order=1, seconds=10.0)
    kw = dict(rows=[Row("b", "q", "l", "2", "0", PASS, LAW)], figures=["fb.png", "fb2.png"],
              text="Beta text.", order=order_b, seconds=20.0)
    kw.update(b)
    beta = fake_module("beta", **kw)
    c = fake_module("gamma", [Row("c", "q", "l", "3", "0", FAIL, LAW)], figures=["fc.png"],
                    text="Gamma text.", order=3, seconds=30.0)
    return a, beta, c


def test_only_updates_a_report_of_the_same_mode(tmp_path):
    out, work = tmp_path / "r", tmp_path / "w"
    report.write_report("full", out, work, modules=list(_three()), log=lambda s: None)
    before = (out / "README.md").read_text()
    assert "3 rows: 2 pass, 1 fail, 0 measured" in before
    # beta again, with new rows, text and one figure fewer
    a, b, c = _three(rows=[Row("b", "q", "l", "2.5", "+25%", FAIL, LAW),
                           Row("b", "q2", "l", "7", "0", PASS, LAW)],
                     figures=["fb.png"], text="Beta text, new.", seconds=5.0)
    text = report.write_report("full", out, work, only=["beta"], modules=[a, b, c],
                               log=lambda s: None).read_text()
    assert b.calls and not a.calls and not c.calls
    # every section, in report order, the others as they were
    assert text.index("## The alpha validation") < text.index("## The beta validation") \
        < text.index("## The gamma validation")
    assert "Alpha text." in text and "Gamma text." in text and "Beta text, new." in text
    assert "Beta text." not in text
    assert "| a | q | l | 1 | 0 | law | pass |" in text and "| c | q | l | 3 | 0 | law | **fail** |" in text
    assert "| b | q | l | 2.5 | +25% | law | **fail** |" in text and "| b | q | l | 2 | 0 |" not in text
    # header counts and the total over all sections (10 + 5 + 30 s)
    assert "4 rows: 2 pass, 2 fail, 0 measured" in text
    assert "Total run time 45 s" in text and "| **total** | 45 s |" in text
    assert "| [alpha](#the-alpha-validation) | 10 s |" in text
    # the report is regenerated by the command without --only
    assert re.search(rf"^    sph report --out {re.escape(str(out))} +# this report \(45 s", text,
                     re.M)
    # figures: the kept sections' stay, the re-run section's stale one goes
    assert (out / "alpha_fa.png").exists() and (out / "gamma_fc.png").exists()
    assert (out / "beta_fb.png").exists() and not (out / "beta_fb2.png").exists()
    assert "![alpha_fa.png](alpha_fa.png)" in text and "beta_fb2" not in text
    data = json.loads((out / "results.json").read_text())
    assert [v["name"] for v in data["validations"]] == ["alpha", "beta", "gamma"]
    assert data["total_seconds"] == pytest.approx(45.0) and data["updated"] == ["beta"]
    assert data["validations"][2]["rows"][0]["verdict"] == "fail"
    assert data["validations"][0]["figures"] == ["alpha_fa.png"]
    # updating again with nothing changed gives the same report
    a, b, c = _three(rows=[Row("b", "q", "l", "2.5", "+25%", FAIL, LAW),
                           Row("b", "q2", "l", "7", "0", PASS, LAW)],
                     figures=["fb.png"], text="Beta text, new.", seconds=5.0)
    again = report.write_report("full", out, work, only=["beta"], modules=[a, b, c],
                                log=lambda s: None).read_text()
    assert again == text


def test_only_keeps_texts_of_an_older_results_json(tmp_path):
    """A results.json without the sections' texts (an older report): the
    kept texts come from its README.md."""
    out, work = tmp_path / "r", tmp_path / "w"
    a, b, c = _three()
    report.write_report("full", out, work, modules=[a, b, c], log=lambda s: None)
    data = json.loads((out / "results.json").read_text())
    for v in data["validations"]:
        del v["text"]
    (out / "results.json").write_text(json.dumps(data))
    texts = report.readme_texts((out / "README.md").read_text())
    assert texts == {"alpha": "Alpha text.", "beta": "Beta text.", "gamma": "Gamma text."}
    a, b, c = _three(text="Beta text, new.")
    text = report.write_report("full", out, work, only=["beta"], modules=[a, b, c],
                               log=lambda s: None).read_text()
    assert "Alpha text.\n\n![alpha_fa.png](alpha_fa.png)" in text
    assert "Gamma text.\n\n![gamma_fc.png](gamma_fc.png)" in text and "Beta text, new." in text
    assert json.loads((out / "results.json").read_text())["validations"][0]["text"] == \
        "Alpha text."


def test_only_with_commas_and_new_sections(tmp_path):
    out, work = tmp_path / "r", tmp_path / "w"
    a, b, c = _three()
    report.write_report("quick", out, work, only=["alpha"], modules=[a, b, c],
                        log=lambda s: None)
    # a report of alpha only, then beta and gamma added to it: all three
    a, b, c = _three()
    text = report.write_report("quick", out, work, only=["gamma,beta"], modules=[a, b, c],
                               log=lambda s: None).read_text()
    assert not a.calls and b.calls and c.calls
    assert text.index("## The alpha validation") < text.index("## The beta validation") \
        < text.index("## The gamma validation")
    assert "3 rows: 2 pass, 1 fail, 0 measured" in text and "Total run time 60 s" in text
    assert report.split_only(["laplace,collision", "kernels", "laplace"]) == \
        ["laplace", "collision", "kernels"]
    assert report.split_only("a, b") == ["a", "b"] and report.split_only(None) == []
    with pytest.raises(report.UnknownValidation, match="delta"):
        report.write_report("quick", out, work, only=["beta,delta"], modules=[a, b, c],
                            log=lambda s: None)


def test_only_replaces_a_report_of_the_other_mode_or_none(tmp_path):
    out, work = tmp_path / "r", tmp_path / "w"
    report.write_report("full", out, work, modules=list(_three()), log=lambda s: None)
    a, b, c = _three()
    text = report.write_report("quick", out, work, only=["beta"], modules=[a, b, c],
                               log=lambda s: None).read_text()
    assert "## The beta validation" in text and "## The alpha validation" not in text
    assert not (out / "alpha_fa.png").exists() and (out / "beta_fb.png").exists()
    assert "sph report --quick --out" in text and "--only beta" in text
    data = json.loads((out / "results.json").read_text())
    assert [v["name"] for v in data["validations"]] == ["beta"] and "updated" not in data
    # an unreadable results.json: as without a report
    (out / "results.json").write_text("{not json")
    a, b, c = _three()
    text = report.write_report("quick", out, work, only=["gamma"], modules=[a, b, c],
                               log=lambda s: None).read_text()
    assert "## The gamma validation" in text and "## The beta validation" not in text
    # without --only the whole report is written again (kept sections ignored)
    a, b, c = _three()
    report.write_report("quick", out, work, modules=[a, b, c], log=lambda s: None)
    assert a.calls and b.calls and c.calls


def test_cli_only_comma_separated_updates(tmp_path, monkeypatch):
    mods = list(_three())
    monkeypatch.setattr(report, "discover", lambda: mods)
    out, work = tmp_path / "rep", tmp_path / "w"
    assert cli.main(["report", "--quick", "--out", str(out), "--work", str(work)]) == 0
    mods[:] = list(_three())
    assert cli.main(["report", "--quick", "--out", str(out), "--work", str(work),
                     "--only", "alpha,beta"]) == 0
    assert mods[0].calls and mods[1].calls and not mods[2].calls
    text = (out / "README.md").read_text()
    assert "Gamma text." in text and (out / "gamma_fc.png").exists()


def test_main_exit_status(tmp_path, monkeypatch):
    bad = fake_module("bad", [], fail=ValueError("no"))
    monkeypatch.setattr(report, "discover", lambda: [bad])
    assert report.main("quick", tmp_path / "r", tmp_path / "w") == 1
    good = fake_module("good", [Row("c", "q", "l", "1", "0", PASS, LAW)])
    monkeypatch.setattr(report, "discover", lambda: [good])
    assert report.main("quick", tmp_path / "r", tmp_path / "w") == 0


def test_cli_report(tmp_path, monkeypatch, capsys):
    good = fake_module("good", [Row("c", "q", "l", "1", "0", PASS, LAW)], figures=["f.png"])
    monkeypatch.setattr(report, "discover", lambda: [good])
    out = tmp_path / "rep"
    assert cli.main(["report", "--quick", "--out", str(out), "--work", str(tmp_path / "w")]) == 0
    assert (out / "README.md").exists() and (out / "good_f.png").exists()
    assert "sph report: good" in capsys.readouterr().err
    assert cli.main(["report", "--only", "nope", "--out", str(out)]) == 2
    assert "no validation named nope" in capsys.readouterr().err
    args = cli.build_parser().parse_args(["report"])
    assert args.out == "report" and not args.quick and args.work is None


def test_rows_are_normalised(tmp_path):
    import numpy as np
    mod = fake_module("num", [Row("c", "q", "l", 1.25, np.float64(0.5), judged(np.bool_(False)), LAW),
                              {"case": "d", "quantity": "q", "law": "l", "ours": "2",
                               "error": "0", "verdict": "pass", "basis": "law"}])
    out = tmp_path / "r"
    text = report.write_report("quick", out, tmp_path / "w", modules=[mod],
                               log=lambda s: None).read_text()
    assert "| c | q | l | 1.25 | 0.5 | law | **fail** |" in text and "| d | q | l | 2 | 0 | law | pass |" in text
    rows = json.loads((out / "results.json").read_text())["validations"][0]["rows"]
    assert rows[0]["verdict"] == "fail" and rows[0]["ours"] == "1.25"


def test_a_validation_without_rows_shows(tmp_path):
    res, _ = report.run_validation(fake_module("empty", []), "quick", tmp_path,
                                   log=lambda s: None)
    assert [(r.case, r.ours, r.verdict) for r in res.rows] == [("empty", "none", FAIL)]


def test_rows_of_a_bad_result_type(tmp_path):
    mod = fake_module("odd", [])
    mod.validate = lambda mode, out_dir: {"rows": []}
    res, _ = report.run_validation(mod, "quick", tmp_path, log=lambda s: None)
    assert res.rows[0].ours == "failed" and "TypeError" in res.rows[0].error


def test_discover_finds_the_validations():
    mods = discover()
    names = [report.module_name(m) for m in mods]
    for name in ("formation", "kernels", "heatflux", "conservation"):
        assert name in names
    assert all(callable(m.validate) and isinstance(m.TITLE, str) for m in mods)
    orders = [getattr(m, "ORDER", 100) for m in mods]
    assert orders == sorted(orders)
    assert "_drop_runs" not in names


def test_fmt_helpers():
    from pysph_front.validation._drop_runs import g, pct
    assert g(8.18412) == "8.184" and g(float("nan")) == "nan" and g(None) == "nan"
    assert pct(0.0034) == "+0.34%" and pct(-0.071) == "-7.10%" and pct(math.inf) == "nan"
