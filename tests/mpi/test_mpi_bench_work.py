"""tools/bench_mpi_work.py on a tiny run (suite mpi).

    python test_mpi_bench_work.py BUILD_DIR

`tools/bench_mpi_work.py --runs drop3d=1000 --steps 1 --build BUILD_DIR
--json FILE`: the 10^3 block under callgrind, once serial and once on 2
processes.  The JSON holds the instructions per step by code (libsph, MPI,
other) of the serial process and of each process; checked: the owned
particles add up to the block, each process runs fewer of libsph's
instructions than the serial process (each has half the particles) and
more than none, the serial process runs no MPI code, and the efficiencies
are serial / (2 x busiest) of those counts.  Skipped (77) without valgrind.
Exit status 0 when every check passes.
"""
import json
import pathlib
import shutil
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


if shutil.which("valgrind") is None:
    print("valgrind is not installed: skipped")
    sys.exit(77)
with tempfile.TemporaryDirectory() as tmp:
    out = pathlib.Path(tmp) / "work.json"
    r = subprocess.run([sys.executable, "-P", str(ROOT / "tools" / "bench_mpi_work.py"),
                        "--runs", "drop3d=1000", "--steps", "1", "--build", BUILD,
                        "--json", str(out)], capture_output=True, text=True, timeout=900,
                       cwd=tmp)
    print(r.stdout)
    check(r.returncode == 0, f"exit {r.returncode}: {r.stderr[-2000:]}")
    rows = json.loads(out.read_text()) if out.exists() else []
    check(len(rows) == 1, f"{len(rows)} runs in the JSON")
    for row in rows:
        s, procs = row["serial"], row["per_process"]
        check(row["processes"] == 2 and len(procs) == 2, f"{len(procs)} processes")
        check(sum(row["owned"]) == row["n"] == 1000, f"owned {row['owned']} of {row['n']}")
        check(s["MPI"] == 0 and s["libsph"] > 0, f"serial split {s}")
        for q, p in enumerate(procs):
            check(0 < p["libsph"] < s["libsph"], f"process {q}: libsph {p['libsph']} against "
                  f"the serial {s['libsph']}")
            check(p["total"] == p["libsph"] + p["MPI"] + p["other"], f"process {q}: parts")
        busiest = max(p["total"] for p in procs)
        check(abs(row["efficiency"] - s["total"] / (2 * busiest)) < 1e-12, "efficiency")
print("ok" if not failures else f"{len(failures)} failures")
sys.exit(1 if failures else 0)
