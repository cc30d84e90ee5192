"""tools/bench --mpi and tools/scaling_model.py on a tiny run (suite mpi).

    python test_mpi_bench.py BUILD_DIR

`tools/bench.py --mpi --mpi-sizes drop3d=1000 --mpi-steps 2 --mpi-rounds 2
--build BUILD_DIR --json FILE` in a scratch folder: two rounds of three runs
(1 process x 1 and x 2 threads, 2 processes x 1 thread) of the 10^3 block
and of two independent 1 x 1 copies at once (the machine's ceiling); the
2-process run reports per step and process its particles (adding up to
1000), halos, bytes, MPI calls and imbalance (> 0, >= 1); the summary
holds the medians of both rounds' ratios; then tools/scaling_model.py
calibrates on that JSON and prints its four tables, whose first rows are
100% efficient, and the model's halos of a 2 x 2 x 2 grid of 8000-particle
cubes at w = 4 are the 5 824 the 8-process run of docs/scaling.md counted.
Exit status 0 when every check passes.
"""
import json
import pathlib
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = sys.argv[1]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print(f"FAIL {what}", file=sys.stderr)


with tempfile.TemporaryDirectory() as tmp:
    out = pathlib.Path(tmp) / "bench.json"
    r = subprocess.run([sys.executable, "-P", str(ROOT / "tools" / "bench.py"), "--mpi",
                        "--mpi-sizes", "drop3d=1000", "--mpi-steps", "2", "--mpi-rounds", "2",
                        "--build", BUILD,
                        "--json", str(out)], capture_output=True, text=True, timeout=600,
                       cwd=tmp)
    check(r.returncode == 0, f"bench --mpi: exit {r.returncode}: {r.stderr[-1500:]}")
    print(r.stdout)
    data = json.loads(out.read_text()) if out.exists() else {"mpi": []}
    every = data["mpi"]
    rows = [x for x in every if "copies" not in x]
    ceilings = [x for x in every if "copies" in x]
    check([(x["round"], x["processes"], x["threads"]) for x in rows]
          == [(k, p, t) for k in (0, 1) for p, t in ((1, 1), (1, 2), (2, 1))],
          f"runs {[(x.get('round'), x['processes'], x['threads']) for x in rows]}")
    for x in rows:
        check(x["n"] == 1000 and len(x["steps"]) == 2 and x["s_per_step"] > 0
              and x["cpu_s_per_step"] > 0 and x["mean_neighbours"] > 10, f"row {x}")
    check([x["round"] for x in ceilings] == [0, 1] and all(
        len(x["runs"]) == 2 and x["ceiling"] > 0 and x["mpi_efficiency"] > 0
        and all(len(r["steps"]) == 2 for r in x["runs"]) for x in ceilings),
        f"ceiling rows {ceilings}")
    summary = data.get("mpi_speedups", {}).get("drop3d", {})
    check(summary.get("rounds") == 2 and all(
        summary.get(k) is not None and summary[k] > 0
        for k in ("1x2", "Rx1", "ceiling", "efficiency")), f"summary {summary}")
    two = rows[2] if len(rows) > 2 else {"steps": []}
    for step in two["steps"]:
        per = step["processes"]
        check(len(per) == 2 and sum(p["owned"] for p in per) == 1000, f"owned {per}")
        check(all(p["halos"] > 0 and p["bytes_sent"] > 0 and p["mpi_calls"] > 0
                  for p in per) and step["imbalance"] >= 1.0, f"costs {step}")
    model = subprocess.run([sys.executable, str(ROOT / "tools" / "scaling_model.py"),
                            str(out)], capture_output=True, text=True, timeout=120)
    # four tables, each row's efficiency a positive number and each table's
    # first row 100.0% by construction (not a count of "100.0%" cells: on a
    # loaded machine a calibration with little measured communication puts
    # later rows at 100.0% too - the check once failed so at load 5.7)
    lines = model.stdout.splitlines()
    firsts = [lines[i + 1] for i, line in enumerate(lines[:-1]) if line.startswith("|---|")]
    effs = [float(line.rstrip(" |").rsplit("|", 1)[-1].strip().rstrip("%"))
            for line in lines if line.startswith("| ") and line.rstrip().endswith("% |")]
    check(model.returncode == 0 and len(firsts) == 4
          and all(f.rstrip().endswith("| 100.0% |") for f in firsts)
          and effs and all(e > 0 for e in effs),
          f"scaling_model: exit {model.returncode}: {model.stdout[-800:]} "
          f"{model.stderr[-800:]}")
    sys.path.insert(0, str(ROOT / "tools"))
    import scaling_model
    check(round(scaling_model.halos(8000, 8, 4.0)) == 5824 and
          scaling_model.grid(16) == (2, 2, 4), "the model's halos and grid")

print(f"bench --mpi: {len(failures)} failures")
sys.exit(1 if failures else 0)
