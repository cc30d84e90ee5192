"""tools/bench_overlap.py: option halo_overlap off against on, interleaved.

    python3 tools/bench_overlap.py [--build DIR] [--steps 8]
                                   [--runs drop3d=1e5:2 drop2d=1e5:4 ...]

Each run (CASE=N:P) starts P MPI processes x 1 thread (`mpirun
--oversubscribe`; the pysph_front of --build built with -Dmpi=enabled) on
bench's block of about N particles with its physics (bench_mpi.py's
worker_block), as two simulations of the same particles in the same
processes, one with halo_overlap off and one with it on.  After sph_init
and one untimed step each, they take --steps timed steps in turn, one at a
time, the one that goes first alternating (off, on, on, off, ...), each
step after a barrier; a step's time is its slowest process's.  So both
see the same load, the same cores and the same state within rounding, and
the ratio of the two medians (off / on: above 1, the overlap is faster) is
measured in one run.  Also printed: each one's median seconds in the
library's MPI calls per step (the busiest process's), and the load average
before and after.  The machine's load is not this benchmark's: on a shared
2-core machine the ratio says how the processes fared there.
"""
import argparse
import json
import os
import pathlib
import statistics
import sys
import time

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import bench_mpi  # noqa: E402  (the worker's block and the launcher)

DEFAULT_RUNS = ["drop3d=1e5:2", "drop3d=1e5:4", "drop2d=1e5:2", "drop2d=1e5:4",
                "drop2d=1e6:2"]


def _worker(case, n_target, steps):
    """(Under mpirun.)  The interleaved steps: a JSON line on process 0."""
    from mpi4py import MPI
    sph, comm, dim, n, rank, size, mine, params = bench_mpi.worker_block(case, n_target)
    sims = {}
    for mode in ("off", "on"):
        sim = bench_mpi.block_simulation(sph, comm, dim, mine, params, halo_overlap=mode)
        sim.init()
        sim.step(1)
        sims[mode] = sim
    wall = {"off": [], "on": []}
    comm_s = {"off": [], "on": []}
    for k in range(steps):
        order = ("off", "on") if k % 4 in (0, 3) else ("on", "off")
        for mode in order:
            sim = sims[mode]
            before = sim.mpi_stats()["comm_seconds"]
            comm.Barrier()
            t = time.perf_counter()
            sim.step(1)
            dt = time.perf_counter() - t
            spent = sim.mpi_stats()["comm_seconds"] - before
            wall[mode].append(comm.allreduce(dt, op=MPI.MAX))
            comm_s[mode].append(comm.allreduce(spent, op=MPI.MAX))
    halos = sims["on"].mpi_stats()["halos"]
    if rank == 0:
        print("BENCH_OVERLAP " + json.dumps({"case": case, "n": n, "processes": size,
                                             "halos_p0": halos, "wall": wall,
                                             "comm": comm_s}), flush=True)
    for sim in sims.values():
        sim.close()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=None, help="the -Dmpi=enabled build (PYTHONPATH)")
    ap.add_argument("--steps", type=int, default=8)
    ap.add_argument("--runs", nargs="*", default=DEFAULT_RUNS, help="CASE=N:P ...")
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    print(f"halo_overlap off / on, interleaved, {args.steps} timed steps each; "
          f"{os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}", flush=True)
    rows = []
    for item in args.runs:
        case, _, rest = item.partition("=")
        n, _, procs = rest.partition(":")
        row, load, proc = bench_mpi.launch("bench_overlap.py",
                                           [case, int(float(n)), args.steps],
                                           int(procs), 1, args.build, "BENCH_OVERLAP")
        if row is None:
            print(f"  {item}: failed (exit {proc.returncode}): {proc.stderr[-1500:]}",
                  flush=True)
            continue
        off, on = (statistics.median(row["wall"][m]) for m in ("off", "on"))
        coff, con = (statistics.median(row["comm"][m]) for m in ("off", "on"))
        row.update(load=load, off_s=off, on_s=on, ratio=off / on)
        rows.append(row)
        print(f"  {case} n={row['n']} on {row['processes']} processes ({row['halos_p0']} "
              f"halos on process 0): off {off:.3f} s/step ({coff:.3f} s in MPI), on "
              f"{on:.3f} s/step ({con:.3f} s in MPI): off / on = {off / on:.3f}; load "
              f"{load[0]:.1f} -> {load[1]:.1f}", flush=True)
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(rows, indent=1))
    return rows


if __name__ == "__main__":
    if len(sys.argv) == 5 and sys.argv[1] == "--worker":
        _worker(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]))
    else:
        main()
