"""The MPI decomposition's work, counted in instructions (valgrind callgrind).

    python3 tools/bench_mpi_work.py [--runs drop2d=2e5 drop3d=2e4] [--steps 3]
                                    [--ranks 2] [--build DIR] [--json FILE]

Why: on this virtual machine the two cores' speed changes by up to 2x over
minutes, and two busy cores deliver 1.5-2.0x one (tools/bench --mpi's
ceiling), so the timed speed-up of 2 processes says as much about the host
as about libsph.  Instructions do not depend on the host's speed: this
program runs bench --mpi's worker (the same block, physics and steps) once
as one process and once as R processes under mpirun, each under callgrind
collecting inside sph_step only, and splits every process's instructions
by the code that ran them:

  libsph      the library (pysph_front's extension module): pair passes,
              integration, halo plans and packing, partition bookkeeping
  MPI         libmpi, libopen-pal and OpenMPI's components: message
              transfers, and the polling of a process that waits for
              another (valgrind runs each process slower and unevenly, so
              this part is an upper bound on what the transfers cost)
  other       libc (memcpy, ...), libgomp, the rest

Printed and in --json, per run: the instructions per step of the serial
process and of each of the R processes, and the decomposition's work
efficiency, serial / (R x the busiest process), with MPI counted and with
it left out: the speed-up R processes would give on R cores of constant
speed, and what the library's own extra work (halos, plans) allows.
No hardware counters are needed (the virtual machine exposes none to perf).
A run under callgrind is 50-100x slower than native: drop2d at 2e5 takes
about a minute per process.
"""
import argparse
import json
import os
import pathlib
import re
import shutil
import sys
import tempfile

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import bench_mpi  # noqa: E402

DEFAULT_RUNS = {"drop2d": 200000, "drop3d": 20000}
#: object files whose instructions are the MPI library's
MPI_OBJECTS = re.compile(r"(libmpi|libopen-pal|libopen-rte|libpmix|/openmpi/|mca_)")
#: ... and libsph's (the extension module pysph_front links it into)
LIBSPH_OBJECTS = re.compile(r"(_libsph|libsph)")


def self_cost_by_object(path):
    """{object file: self instructions} from a callgrind output file (its
    name compression: 'ob=(id) name' defines, 'ob=(id)' refers; the cost
    line after 'calls=' is the call's inclusive cost, not self cost),
    checked against the file's own 'totals:' line."""
    names, cost, ob, after_call, totals = {}, {}, "?", False, None
    with open(path, errors="replace") as f:
        for line in f:
            c = line[:1]
            if line.startswith("totals:"):
                totals = int(line.split()[1])
                continue
            if c.isdigit() or c in "+-*":
                if after_call:
                    after_call = False
                    continue
                parts = line.split()
                if len(parts) >= 2:
                    cost[ob] = cost.get(ob, 0) + int(parts[1])
            elif line.startswith("ob="):
                m = re.match(r"ob=\((\d+)\)\s*(.*)", line.rstrip("\n"))
                if m:
                    if m.group(2):
                        names[m.group(1)] = m.group(2)
                    ob = names.get(m.group(1), "?")
                else:
                    ob = line[3:].strip()
            elif line.startswith("cob="):  # defines a name that a later ob= may use
                m = re.match(r"cob=\((\d+)\)\s*(.+)", line.rstrip("\n"))
                if m:
                    names[m.group(1)] = m.group(2)
            elif line.startswith("calls="):
                after_call = True
    if totals is not None and sum(cost.values()) != totals:  # the parse must account for all
        raise SystemExit(f"bench_mpi_work: {path}: the self costs add up to "
                         f"{sum(cost.values())}, callgrind's totals say {totals}")
    return cost


def split(cost):
    """{'libsph', 'MPI', 'other', 'total'} of a self_cost_by_object dict."""
    out = {"libsph": 0, "MPI": 0, "other": 0}
    for ob, n in cost.items():
        key = "MPI" if MPI_OBJECTS.search(ob) else "libsph" if LIBSPH_OBJECTS.search(ob) \
            else "other"
        out[key] += n
    out["total"] = sum(out.values())
    return out


def counted_run(case, n, processes, steps, build, folder):
    """bench --mpi's worker on `processes` processes (alone for 1), each under
    callgrind collecting in sph_step: ([split() per process, by rank], the
    worker's JSON row)."""
    tag = f"{case}-{processes}"
    rank = "%q{OMPI_COMM_WORLD_RANK}" if processes > 1 else "0"  # (valgrind expands %q)
    out = pathlib.Path(folder) / f"cg.{tag}.{rank}"
    wrapper = ["valgrind", "--tool=callgrind", "--collect-atstart=no",
               "--toggle-collect=sph_step", f"--callgrind-out-file={out}"]
    row, _, proc = bench_mpi.launch("bench_mpi.py", [case, n, 1, steps], processes, 1, build,
                                    "BENCH_MPI", wrapper=wrapper)
    if row is None:
        raise SystemExit(f"bench_mpi_work: {case} on {processes} process(es) failed "
                         f"(exit {proc.returncode}): {proc.stderr[-2000:]}")
    files = sorted(pathlib.Path(folder).glob(f"cg.{tag}.*"),
                   key=lambda p: int(p.name.rsplit(".", 1)[1]))
    if len(files) != processes:
        raise SystemExit(f"bench_mpi_work: {len(files)} callgrind files for {processes} "
                         f"process(es) in {folder}")
    return [split(self_cost_by_object(f)) for f in files], row


def measure(case, n, ranks, steps, build, log=print):
    """The serial and the R-process counts of one block: a JSON-ready dict."""
    calls = steps + 1  # the worker's untimed first step is collected too
    with tempfile.TemporaryDirectory() as tmp:
        (serial,), srow = counted_run(case, n, 1, steps, build, tmp)
        procs, prow = counted_run(case, n, ranks, steps, build, tmp)
    per = lambda s: {k: v / calls for k, v in s.items()}  # noqa: E731
    serial, procs = per(serial), [per(p) for p in procs]
    busiest = max(p["total"] for p in procs)
    busiest_work = max(p["total"] - p["MPI"] for p in procs)
    res = {"case": case, "n": srow["n"], "processes": ranks, "steps_counted": calls,
           "serial": serial, "per_process": procs,
           "halos": [p["halos"] for p in prow["steps"][-1]["processes"]],
           "owned": [p["owned"] for p in prow["steps"][-1]["processes"]],
           "efficiency": serial["total"] / (ranks * busiest),
           "efficiency_without_mpi": serial["total"] / (ranks * busiest_work),
           "libsph_per_process_over_share": max(p["libsph"] for p in procs)
           / (serial["libsph"] / ranks)}
    g = lambda x: f"{x / 1e6:.1f}M"  # noqa: E731
    log(f"{case} n={res['n']}: serial {g(serial['total'])} instructions/step "
        f"(libsph {g(serial['libsph'])}, other {g(serial['other'])})")
    for q, p in enumerate(procs):
        log(f"  process {q} of {ranks}: {res['owned'][q]} own, {res['halos'][q]} halos: "
            f"{g(p['total'])} (libsph {g(p['libsph'])}, MPI {g(p['MPI'])}, other "
            f"{g(p['other'])})")
    log(f"  work efficiency serial / ({ranks} x busiest): {res['efficiency']:.1%} with MPI, "
        f"{res['efficiency_without_mpi']:.1%} without; libsph's instructions on the busiest "
        f"process {res['libsph_per_process_over_share']:.3f}x its 1/{ranks} share")
    return res


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", nargs="*", help="drop2d=N drop3d=N (default 2e5 and 2e4)")
    ap.add_argument("--steps", type=int, default=3, help="steps counted after the first")
    ap.add_argument("--ranks", type=int, default=2, help="MPI processes")
    ap.add_argument("--build", help="build folder whose pysph_front has -Dmpi=enabled")
    ap.add_argument("--json", help="write the results here")
    args = ap.parse_args(argv)
    if shutil.which("valgrind") is None:
        raise SystemExit("bench_mpi_work: valgrind is not installed (apt-get install valgrind)")
    if args.steps < 1 or args.ranks < 2:
        raise SystemExit(f"bench_mpi_work: --steps {args.steps} must be >= 1 and --ranks "
                         f"{args.ranks} >= 2")
    runs = dict(DEFAULT_RUNS) if not args.runs else {}
    for item in args.runs or []:
        case, _, n = item.partition("=")
        if case not in DEFAULT_RUNS or not n:
            raise SystemExit(f"bench_mpi_work: --runs {item!r}: expected drop2d=N or drop3d=N")
        runs[case] = int(float(n))
    print(f"instructions per step under callgrind (inside sph_step), 1 process against "
          f"{args.ranks}; load {os.getloadavg()[0]:.1f} (counts do not depend on it)",
          flush=True)
    rows = [measure(c, n, args.ranks, args.steps, args.build,
                    log=lambda s: print(s, flush=True)) for c, n in runs.items()]
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(rows, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
