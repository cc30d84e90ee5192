"""tools/bench --deterministic: what option deterministic costs.

    tools/bench --deterministic [--determ-sizes drop2d=400 drop3d=1000 ...]
                                [--determ-ranks 2] [--steps 20] [--repeats 3]
                                [--build DIR] [--json FILE]

For each block (bench's drop_builder: drop2d's and drop3d's physics; by
default drop2d's and drop3d's own sizes, 400 and 1000 particles, and both
at 1e4), the same particles are timed with the option off and on,
alternating within each repeat, first in one process (1 thread), then on
--determ-ranks MPI processes x 1 thread in one mpirun (the pysph_front of
--build must then be built with -Dmpi=enabled; without mpi4py the MPI rows
are skipped, said so).  Each run initialises, steps twice untimed, then
times --steps steps.  Printed and in --json: the median seconds per step
off and on, and the cost: the median over the repeats of on / off (each
pair timed back to back in the same process, under about the same load,
so the ratio holds on a loaded machine where the seconds do not) and its
range.
"""
import json
import os
import pathlib
import statistics
import sys
import time

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))    # (run with python -P: the worker too)
from bench_mpi import block_simulation, launch, worker_block     # noqa: E402
DEFAULT_SIZES = [("drop2d", 400), ("drop3d", 1000), ("drop2d", 10000), ("drop3d", 10000)]


def _worker(case, n_target, steps, repeats):
    """(Under mpirun, or alone.)  Off and on alternately: a JSON line on
    process 0."""
    sph, comm, dim, n, rank, size, mine, params = worker_block(case, n_target)
    max_op = None
    if comm is not None:
        from mpi4py import MPI
        max_op = MPI.MAX
    times = {"off": [], "on": []}
    for _ in range(repeats):
        for mode in ("off", "on"):
            sim = block_simulation(sph, comm, dim, mine, params, deterministic=mode)
            sim.init()
            sim.step(2)
            if comm is not None:
                comm.Barrier()
            t = time.perf_counter()
            sim.step(steps)
            wall = time.perf_counter() - t
            if comm is not None:
                wall = comm.allreduce(wall, op=max_op)
            times[mode].append(wall / steps)
            sim.close()
    if rank == 0:
        print("BENCH_DETERM " + json.dumps({"case": case, "n": n, "processes": size,
                                            "off": times["off"], "on": times["on"]}),
              flush=True)


def _run(case, n, processes, steps, repeats, build, log):
    row, load, proc = launch("bench_determ.py", [case, n, steps, repeats], processes, 1, build,
                             "BENCH_DETERM")
    if row is None:
        log(f"  {case} on {processes} process(es): not timed (exit {proc.returncode}): "
            f"{proc.stderr.strip()[-600:]}")
        return None
    row["load"] = load
    return with_ratios(row)


def with_ratios(row):
    """The medians of a row's times and the cost: the median over the
    repeats of on / off, each pair timed back to back (under a load that
    changes between repeats, a steadier figure than the ratio of the
    medians), and its range."""
    row["off_s_per_step"] = statistics.median(row["off"])
    row["on_s_per_step"] = statistics.median(row["on"])
    pairs = [b / a for a, b in zip(row["off"], row["on"])]
    row["ratios"] = pairs
    row["ratio"] = statistics.median(pairs)
    return row


def parse_sizes(items):
    if not items:
        return list(DEFAULT_SIZES)
    out = []
    for item in items:
        case, _, n = item.partition("=")
        if case not in ("drop2d", "drop3d") or not n:
            raise SystemExit(f"bench --deterministic: --determ-sizes {item!r}: expected "
                             "drop2d=N or drop3d=N")
        out.append((case, int(float(n))))
    return out


def run(args, log=print):
    """The --deterministic benchmark (args: bench's parsed arguments)."""
    sizes = parse_sizes(args.determ_sizes)
    log(f"option deterministic, off and on alternating, {args.repeats} repeats of "
        f"{args.steps} timed steps; 1 process x 1 thread, then {args.determ_ranks} "
        f"processes x 1 thread; {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}")
    rows = []
    for processes in (1, args.determ_ranks):
        for case, n in sizes:
            row = _run(case, n, processes, args.steps, args.repeats, args.build, log)
            if row is None:
                continue
            rows.append(row)
            log(f"  {case} n={row['n']} on {processes} process(es): off "
                f"{row['off_s_per_step'] * 1e3:.2f} ms/step, on "
                f"{row['on_s_per_step'] * 1e3:.2f} ms/step: {row['ratio']:.2f}x "
                f"({min(row['ratios']):.2f}-{max(row['ratios']):.2f} over the repeats; load "
                f"{row['load'][0]:.1f} -> {row['load'][1]:.1f})")
    return rows


if __name__ == "__main__":
    if len(sys.argv) == 6 and sys.argv[1] == "--worker":
        _worker(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]))
    else:
        print("bench_determ.py is run by tools/bench --deterministic (see its docstring)",
              file=sys.stderr)
        sys.exit(2)
