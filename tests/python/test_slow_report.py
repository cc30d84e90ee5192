"""`sph report --quick` end to end: every discovered validation runs, the
report folder has README.md with one table, the figures and the run times,
and every row of the table has a measured number and a verdict, counted in
the header.  The run time is printed (and recorded in the report's "Run
times" table), not asserted: a loaded machine says nothing about
correctness."""
import json
import math
import os
import re
import subprocess
import sys
import time

from pysph_front.validation import discover

NUMBER = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")


def measured(text):
    """Whether a table cell holds a finite measured number."""
    if not text or text.strip().lower() in ("failed", "n/a", "nan", "-", "—"):
        return False
    nums = [float(m.group(0)) for m in NUMBER.finditer(text)]
    return any(math.isfinite(x) for x in nums) and "nan" not in text.lower().split()


def test_sph_report_quick(tmp_path):
    out, work = tmp_path / "report", tmp_path / "work"
    env = {**os.environ, "MPLBACKEND": "Agg"}
    t0 = time.perf_counter()
    cpu0 = os.times()
    proc = subprocess.run([sys.executable, "-P", "-m", "pysph_front", "report", "--quick",
                           "--out", str(out), "--work", str(work)],
                          capture_output=True, text=True, env=env, cwd=tmp_path)
    wall = time.perf_counter() - t0
    cpu1 = os.times()
    cpu = (cpu1.children_user - cpu0.children_user) + (cpu1.children_system
                                                       - cpu0.children_system)
    print(proc.stderr[-4000:])
    print(f"sph report --quick: wall {wall:.0f} s, CPU {cpu:.0f} s")
    assert proc.returncode == 0, proc.stderr[-4000:]
    readme = (out / "README.md").read_text()
    data = json.loads((out / "results.json").read_text())
    assert data["mode"] == "quick" and data["command"].startswith("sph report --quick")
    names = [v["name"] for v in data["validations"]]
    assert names == [m.__name__.rsplit(".", 1)[-1] for m in discover()]
    rows = [r for v in data["validations"] for r in v["rows"]]
    assert rows
    # collision3d runs under mpirun: where this pysph_front cannot start
    # it (built without MPI, no mpi4py or no mpirun) its one row says
    # "not run" and fails, and only then
    from pysph_front.validation import collision3d
    not_run = [r for r in rows if r["ours"] == "not run"]
    if collision3d.launcher()[0] is None:
        assert [(r["case"].split(" ")[0], r["verdict"]) for r in not_run] == \
            [("collision3d", "fail")], not_run
    else:
        assert not not_run, not_run
    empty = [f"{r['case']}: {r['quantity']} = {r['ours']!r}" for r in rows
             if not measured(r["ours"]) and r not in not_run]
    assert not empty, "rows without a measured number:\n" + "\n".join(empty)
    # one table with every row, the run times, the command, the figures
    assert readme.count("| case | quantity | law or claim, with its tolerance | ours | error | "
                        "tolerance from | verdict |") == 1
    # every row carries a verdict, and the header counts them
    from pysph_front.validation import BASES, VERDICTS
    assert all(r["verdict"] in VERDICTS for r in rows), [r for r in rows
                                                         if r["verdict"] not in VERDICTS]
    assert all((r["basis"] in BASES) == (r["verdict"] != "measured") for r in rows)
    n = {v: sum(r["verdict"] == v for r in rows) for v in VERDICTS}
    assert (f"{len(rows)} rows: {n['pass']} pass, {n['fail']} fail, {n['measured']} measured"
            in readme)
    assert "## Run times" in readme and "sph report --quick" in readme
    for v in data["validations"]:
        assert v["seconds"] > 0
        for f in v["figures"]:
            assert (out / f).stat().st_size > 1000 and f"]({f})" in readme
    figures = {f for v in data["validations"] for f in v["figures"]}
    assert {"formation_profiles.png", "kernels_side_by_side.png",
            "heatflux_smoothness.png", "conservation_drift.png"} <= figures
    # the physics this report's own validations assert
    by = {(r["case"], r["quantity"]): r for r in rows}
    verdict = [r for (c, q), r in by.items() if q.startswith("pairing: hyperbolic vs")]
    assert verdict and verdict[0]["verdict"] == "pass", verdict
    momentum = [r for (c, q), r in by.items() if q.startswith("momentum drift")]
    assert momentum and all(r["verdict"] == "pass" for r in momentum), momentum
