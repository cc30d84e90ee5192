"""tools/bench_overlap.py on a tiny run (suite mpi).

    python test_mpi_bench_overlap.py BUILD_DIR

`tools/bench_overlap.py --runs drop3d=1000:2 --steps 2 --build BUILD_DIR
--json FILE`: one run of two simulations (halo_overlap off and on) of the
10^3 block on 2 processes; the JSON holds 2 timed steps of each, positive
times, the ratio of their medians, and the halos of process 0 (> 0).
(What the times are is not checked: no benchmark is a test.)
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
    out = pathlib.Path(tmp) / "overlap.json"
    r = subprocess.run([sys.executable, "-P", str(ROOT / "tools" / "bench_overlap.py"),
                        "--runs", "drop3d=1000:2", "--steps", "2", "--build", BUILD,
                        "--json", str(out)], capture_output=True, text=True, timeout=600,
                       cwd=tmp)
    print(r.stdout)
    check(r.returncode == 0, f"exit {r.returncode}: {r.stderr[-2000:]}")
    rows = json.loads(out.read_text()) if out.exists() else []
    check(len(rows) == 1, f"{len(rows)} runs in the JSON")
    for row in rows:
        check(row["processes"] == 2 and row["n"] == 1000, f"run {row['processes']} x {row['n']}")
        check(row["halos_p0"] > 0, "no halos on process 0")
        for mode in ("off", "on"):
            check(len(row["wall"][mode]) == 2 and min(row["wall"][mode]) > 0,
                  f"{mode}: steps {row['wall'][mode]}")
        check(row["ratio"] > 0 and abs(row["ratio"] - row["off_s"] / row["on_s"]) < 1e-12,
              "the ratio is not off / on")
print("ok" if not failures else f"{len(failures)} failures")
sys.exit(1 if failures else 0)
