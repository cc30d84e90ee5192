"""`mpirun -np N sph run CASE` runs a case unchanged (suite mpi).

    python test_mpi_cli.py MPIRUN N [--bits] [CASE [--set KEY=VALUE ...]]

in a scratch folder: the case drop2d shrunk to a 12 x 12 block, 20 steps,
a snapshot every 5 steps, run serially (`sph run`) and under `MPIRUN
--oversubscribe -np N sph run`.  Checks:
  - the MPI run exits 0 and prints its summary once (process 0 alone);
  - its folder holds the serial run's files: the same snapshots, the XDMF
    index, history.csv, summary.json and the PNGs; summary.json's "mpi"
    entry counts N processes holding the 144 particles and one balance at
    sph_init and one per re-sort (steps 0 and 16: resort_every 16), and it
    is printed;
  - every number of summary.json (drop radius, bulk density, energies,
    diagnostics, ...: all but the wall times and paths) and every column of
    history.csv but the wall time equal the serial run's within 1e-12
    relative;
  - a snapshot the N processes wrote is read by a serial `sph info`;
  - a restart from it on another process count (N % 3 + 1) to step 20 gives
    the serial run's summary within 1e-12 relative, and a restart of the
    MPI run's folder in place moves the later files aside, as serially;
  - a folder that holds a run is refused with exit 2 and nothing written,
    the message printed once.
With CASE (e.g. collision3d shrunk to tiny drops, or drop_on_wall2d and
dam_break2d shrunk, whose wall particles are split over the processes as
the fluid's), only the first three checks, on that case.  --bits: option
deterministic on, and every number of summary.json and history.csv (and of
the restarts') equal, not within 1e-12, and every dataset of every
snapshot the same bytes as the serial run's.
Exit status 0 when every check passes.
"""
import csv
import json
import math
import os
import pathlib
import subprocess
import sys
import tempfile

MPIRUN, N = sys.argv[1], int(sys.argv[2])
BITS = sys.argv[3:4] == ["--bits"]
ONLY_CASE = sys.argv[4:] if BITS else sys.argv[3:]
M = N % 3 + 1
RTOL = 1e-12
SKIP = {"wall_time_s", "particle_steps_per_s", "outputs", "restart", "wall_s", "mpi"}
CASE = (ONLY_CASE or ["drop2d", "--set", "particles.n=[12, 12]"]) + [
    "--set", "output.snapshot_every=0.05", "--no-progress"]
if BITS:
    CASE += ["--set", "physics.deterministic=true"]
NAME = CASE[0]
#: compared absolutely: the momenta, zero by the drop's symmetry (their
#: values are the round-off of sums of 144 terms m |v| <= 0.2, ~1e-15), and
#: the energy drift (E - E0) / |E0|, already relative to E0 (a 1e-12 relative
#: tolerance on a drift of 3e-5 would ask E to 3e-17)
ABSOLUTE = {"momentum": 1e-12, "angular_momentum": 1e-12, "drift": 1e-12}
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print(f"FAIL {what}", file=sys.stderr)


def sph(*args, np=None, cwd):
    cmd = [sys.executable, "-P", "-m", "pysph_front", "run", *args]
    if np is not None:
        cmd = [MPIRUN, "--oversubscribe", "-np", str(np)] + cmd
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=600)


def leaves(x, path=""):
    """{path: number} of every number in a JSON tree (but SKIP's keys)."""
    out = {}
    if isinstance(x, dict):
        for k, v in x.items():
            if k not in SKIP:
                out.update(leaves(v, f"{path}.{k}"))
    elif isinstance(x, list):
        for i, v in enumerate(x):
            out.update(leaves(v, f"{path}[{i}]"))
    elif isinstance(x, (int, float)) and not isinstance(x, bool):
        out[path] = float(x)
    else:
        out[path] = x
    return out


def same_numbers(want, got, what):
    a, b = leaves(want), leaves(got)
    check(a.keys() == b.keys(), f"{what}: keys differ: {sorted(a.keys() ^ b.keys())[:6]}")
    worst, where = 0.0, None
    for k in a.keys() & b.keys():
        x, y = a[k], b[k]
        if isinstance(x, float) and isinstance(y, float):
            if math.isnan(x) and math.isnan(y):
                continue
            absolute = ABSOLUTE.get(k.rsplit(".", 1)[-1].split("[")[0])
            d = (abs(x - y) * RTOL / absolute if absolute
                 else abs(x - y) / max(abs(x), abs(y), 1e-300))
            if BITS:
                d = 0.0 if x == y and math.copysign(1, x) == math.copysign(1, y) else math.inf
            if d > worst:
                worst, where = d, k
        else:
            check(x == y, f"{what}: {k}: serial {x!r}, MPI {y!r}")
    check(worst <= RTOL, f"{what}: {where} differs by {worst:.3g} relative")
    return worst


def history(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [{k: float(v) for k, v in r.items() if k not in SKIP} for r in rows]


def ok(proc, what):
    check(proc.returncode == 0, f"{what}: exit {proc.returncode}: {proc.stderr[-2000:]}")


with tempfile.TemporaryDirectory() as tmp:
    tmp = pathlib.Path(tmp)
    ser = sph(*CASE, "--steps", "20", "--out", "serial", cwd=tmp)
    ok(ser, "serial run")
    par = sph(*CASE, "--steps", "20", "--out", "mpi", np=N, cwd=tmp)
    ok(par, f"mpirun -np {N} sph run")
    done = f"{NAME}: finished"
    check(par.stdout.count(done) == 1, f"the summary printed {par.stdout.count(done)} times")
    want_files = sorted(p.name for p in (tmp / "serial").iterdir())
    got_files = sorted(p.name for p in (tmp / "mpi").iterdir())
    check(want_files == got_files, f"files: serial {want_files}, MPI {got_files}")
    check(any(f.endswith(".png") for f in got_files), f"no PNG in {got_files}")
    s_ser = json.loads((tmp / "serial" / "summary.json").read_text())
    s_par = json.loads((tmp / "mpi" / "summary.json").read_text())
    worst = same_numbers(s_ser, s_par, "summary.json")
    n = 144 if not ONLY_CASE else s_ser["n"]
    check(s_par["n"] == n and s_par["step"] == 20, f"n {s_par['n']}, step {s_par['step']}")
    m = s_par.get("mpi") or {}
    check(m.get("processes") == N and sum(m["per_process"]["owned"]) == n
          and m["balance_checks"] == 1 + len(range(0, 20, 16)) and 1 <= m["run_imbalance"] < 1.5
          and "MPI:" in par.stdout, f"the summary's mpi entry: {m}")
    h_ser, h_par = history(tmp / "serial" / "history.csv"), history(tmp / "mpi" / "history.csv")
    check(len(h_ser) == len(h_par), f"history rows {len(h_ser)} vs {len(h_par)}")
    for r_ser, r_par in zip(h_ser, h_par):
        same_numbers(r_ser, r_par, f"history.csv step {r_ser.get('step')}")
    if BITS:
        import h5py
        import numpy as np
        for snap in sorted((tmp / "serial").glob("snapshot_*.h5")):
            with h5py.File(snap) as a, h5py.File(tmp / "mpi" / snap.name) as b:
                def datasets(f):
                    out = []
                    f.visititems(lambda name, obj: out.append(name)
                                 if isinstance(obj, h5py.Dataset) else None)
                    return set(out)
                # (a serial run keeps its Verlet lists' positions, for a
                # restart on one process; the MPI run's lists are per process)
                only = datasets(a) ^ datasets(b)
                names = sorted(datasets(a) & datasets(b))
                check(names and only <= {"State/verlet_x0"},
                      f"{snap.name}: datasets {names}, in one file only {only}")
                # per-particle rows in id order (a serial run writes its array
                # order, which re-sorts change; MPI gathers in id order)
                def rows(f, name):
                    ids = name.rsplit("/", 1)[0] + "/id"
                    return np.argsort(np.asarray(f[ids]), kind="stable") if ids in f else None
                for name in names:
                    x, y = np.asarray(a[name]), np.asarray(b[name])
                    ra, rb = rows(a, name), rows(b, name)
                    if ra is not None and rb is not None and x.ndim and len(x) == len(ra) \
                            and len(y) == len(rb):
                        x, y = x[ra], y[rb]
                    check(x.shape == y.shape and x.tobytes() == y.tobytes(),
                          f"{snap.name}: {name} differs from the serial run's")
    if ONLY_CASE:
        print(f"mpirun -np {N} sph run {NAME} ({n} particles): summary within {worst:.3g} "
              f"of serial; {len(failures)} failures")
        sys.exit(1 if failures else 0)

    snap = tmp / "mpi" / "snapshot_0000010.h5"
    info = subprocess.run([sys.executable, "-P", "-m", "pysph_front", "info", str(snap)],
                          capture_output=True, text=True, timeout=300)
    ok(info, "serial sph info of the MPI snapshot")
    check("144" in info.stdout, f"sph info: {info.stdout[:300]}")

    rst = sph("--restart", str(snap), "--steps", "10", "--out", "restart", np=M, cwd=tmp)
    ok(rst, f"restart of the {N}-process snapshot on {M}")
    if rst.returncode == 0:
        s_rst = json.loads((tmp / "restart" / "summary.json").read_text())
        check(s_rst["step"] == 20, f"restart ends at step {s_rst['step']}")
        # the restart's own history and count, and its case (the folder's
        # drop2d, without this test's --set)
        later = ("energy", "steps_run", "setup")
        same_numbers({k: v for k, v in s_ser.items() if k not in later},
                     {k: v for k, v in s_rst.items() if k not in later},
                     f"restart on {M} processes")
    inplace = sph("--restart", str(snap), "--restart-in-place", "--steps", "10", np=M, cwd=tmp)
    ok(inplace, "restart in place")
    check((tmp / "mpi" / "superseded_0000010").is_dir() and
          (tmp / "mpi" / "snapshot_0000020.h5").is_file(),
          f"in place: {sorted(p.name for p in (tmp / 'mpi').iterdir())}")

    before = sorted(p.name for p in (tmp / "serial").iterdir())
    again = sph(*CASE, "--steps", "20", "--out", "serial", np=N, cwd=tmp)
    check(again.returncode == 2, f"a folder holding a run: exit {again.returncode}")
    check(again.stderr.count("already holds a run") == 1,
          f"refusal printed {again.stderr.count('already holds a run')} times")
    check(sorted(p.name for p in (tmp / "serial").iterdir()) == before, "files changed")

print(f"mpirun -np {N} sph run: summary within {worst:.3g} of serial; "
      f"{len(failures)} failures")
sys.exit(1 if failures else 0)
