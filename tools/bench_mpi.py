"""tools/bench --mpi: libsph on MPI processes against one process.

    tools/bench --mpi [--mpi-steps 3] [--mpi-rounds 3]
                      [--mpi-sizes drop3d=1e5 drop2d=1e6]
                      [--mpi-ranks 2] [--build DIR] [--json FILE]

For each size (default: bench's drop3d at 1e5 and drop2d at 1e6 particles,
its drop_builder's blocks and physics) three runs of the same particles:
one process x 1 thread and one process x 2 threads (the serial library,
no MPI), and R processes x 1 thread (`mpirun --oversubscribe -np R`, R = 2
by default; the pysph_front of --build must be built with -Dmpi=enabled).
Each run initialises, steps once untimed, then times --mpi-steps steps one
at a time.  Printed and in --json: the median seconds per step (wall, and
the CPU time of the busiest process) and the speed-up against one process
x 1 thread, and for the MPI run, per step and
process, its particles and halos (other processes' particles and periodic
images), the bytes it sent, its seconds inside the library's MPI calls
(waiting for the others included) and the work imbalance (max over mean
of the pair work, sph_mpi_get_stats).

Then the machine's ceiling: R copies of the one process x 1 thread run,
started at once as independent programs (no MPI, no halos, no messages).
Each copy's median seconds per step against the run alone gives what R
busy cores deliver here, R t_alone / t_copies: the most R processes could
gain, whatever the decomposition (on a virtual machine whose cores share a
physical core's units, or the memory bandwidth, it is well below R).  The
MPI run's speed-up over that ceiling is its parallel efficiency on this
machine.

All of it runs --mpi-rounds times, interleaved, and the summary gives per
block the median over the rounds of each round's own ratios (with their
range): a virtual machine's host changes its speed by up to 2x over
minutes, so ratios are taken between runs of one round only.

The machine's load average is printed before and after each run: on a
machine other work shares, a speed-up says how the processes shared what
they got, not what free cores would give.
"""
import concurrent.futures
import json
import os
import pathlib
import statistics
import subprocess
import sys
import time

HERE = pathlib.Path(__file__).resolve().parent
DEFAULT_SIZES = {"drop3d": 100000, "drop2d": 1000000}


def worker_block(case, n_target):
    """(In a worker, under mpirun or alone.)  bench's block of ~n_target
    particles with its physics (drop_builder): (pysph_front, the
    communicator or None, dim, n, rank, size, this process's share of the
    positions (a contiguous block of the serial order, so a serial run's
    ids), the parameters)."""
    sys.path.insert(0, str(HERE))
    from bench import drop_builder
    import pysph_front as sph
    comm = None
    if "OMPI_COMM_WORLD_SIZE" in os.environ or "PMI_SIZE" in os.environ:
        from mpi4py import MPI
        comm = MPI.COMM_WORLD
    dim = 2 if case == "drop2d" else 3
    n, build = drop_builder(sph, dim, n_target)
    serial = build(1)                            # the particles and physics bench times
    pos = serial.field("position")
    params = {k: serial.get(k) for k in ("h", "H", "eta", "zeta", "kappa", "dt",
                                         "thermostat_T", "thermostat_tau")}
    serial.close()
    rank, size = (0, 1) if comm is None else (comm.Get_rank(), comm.Get_size())
    lo, hi = n * rank // size, n * (rank + 1) // size
    return sph, comm, dim, n, rank, size, pos[lo:hi], params


def block_simulation(sph, comm, dim, mine, params, threads=1, **options):
    """(In a worker.)  The simulation of worker_block's share with bench's
    physics and the given libsph options, particles added, not initialised."""
    sim = sph.Simulation(dim, kernel="hyperbolic", eos="vdw", comm=comm, threads=threads,
                         thermostat="scaling", **options, **params)
    sim.add_particles(mine, mass=1.0, temperature=params["thermostat_T"])
    return sim


def _worker(case, n_target, threads, steps):
    """(Under mpirun, or alone.)  One timed run: a JSON line on process 0."""
    sph, comm, dim, n, rank, size, mine, params = worker_block(case, n_target)
    sim = block_simulation(sph, comm, dim, mine, params, threads)
    t = time.perf_counter()
    sim.init()
    init_s = time.perf_counter() - t
    sim.step(1)
    rows = []
    before = sim.mpi_stats()
    for _ in range(steps):
        if comm is not None:
            comm.Barrier()
        t, cpu = time.perf_counter(), time.process_time()
        sim.step(1)
        wall, cpu = time.perf_counter() - t, time.process_time() - cpu
        now = sim.mpi_stats()
        mine = {"owned": now["owned"], "halos": now["halos"],
                "bytes_sent": now["bytes_sent"] - before["bytes_sent"],
                "comm_seconds": now["comm_seconds"] - before["comm_seconds"],
                "mpi_calls": now["mpi_calls"] - before["mpi_calls"], "wall_s": wall,
                "cpu_s": cpu}
        before = now
        every = [mine] if comm is None else comm.gather(mine, root=0)
        if rank == 0:
            rows.append({"imbalance": now["work_imbalance"], "processes": every,
                         "wall_s": max(p["wall_s"] for p in every)})
    neighbours = sim.diagnostics()["mean_neighbours"]    # (collective)
    if rank == 0:
        print("BENCH_MPI " + json.dumps({"case": case, "n": n, "processes": size,
                                         "threads": threads, "init_s": init_s,
                                         "mean_neighbours": neighbours,
                                         "steps": rows}), flush=True)
    sim.close()


def launch(script, args, processes, threads, build, tag, wrapper=()):
    """Run tools/SCRIPT --worker ARGS on `processes` MPI processes (alone
    for 1) with `threads` OpenMP threads, each process's Python started
    through the command `wrapper` (e.g. valgrind ...) when given: (the JSON
    its line `TAG ...` holds, or None; the load average before and after;
    the completed process)."""
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMP_NUM_THREADS=str(threads))
    if build:
        env["PYTHONPATH"] = str(pathlib.Path(build).resolve()) + (
            ":" + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    cmd = list(wrapper) + [sys.executable, "-P", str(HERE / script), "--worker"] + [
        str(a) for a in args]
    if processes > 1:
        cmd = ["mpirun", "--oversubscribe", "-np", str(processes)] + cmd
    load0 = os.getloadavg()[0]
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=3600)
    load = [load0, os.getloadavg()[0]]
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith(tag + " ")]
    if proc.returncode != 0 or not lines:
        return None, load, proc
    return json.loads(lines[0][len(tag) + 1:]), load, proc


def _ceiling(case, n, copies, steps, build, log):
    """`copies` independent 1 process x 1 thread runs of the same block,
    started together: (the copies' rows, or None when one failed)."""
    with concurrent.futures.ThreadPoolExecutor(copies) as pool:
        rows = list(pool.map(lambda _: _run(case, n, 1, 1, steps, build, log), range(copies)))
    return None if None in rows else rows


def _run(case, n, processes, threads, steps, build, log):
    row, load, proc = launch("bench_mpi.py", [case, n, threads, steps], processes, threads,
                             build, "BENCH_MPI")
    if row is None:
        log(f"  {case} {processes} x {threads}: failed (exit {proc.returncode}): "
            f"{proc.stderr[-1500:]}")
        return None
    row["load"] = load
    row["s_per_step"] = statistics.median(s["wall_s"] for s in row["steps"])
    row["cpu_s_per_step"] = statistics.median(
        max(p["cpu_s"] for p in s["processes"]) for s in row["steps"])
    return row


def _round(case, n, ranks, steps, build, log):
    """One round on one block: 1 x 1, 1 x 2, R x 1 and the R copies, back to
    back.  Returns its rows."""
    rows, base = [], None
    for processes, threads in ((1, 1), (1, 2), (ranks, 1)):
        row = _run(case, n, processes, threads, steps, build, log)
        if row is None:
            continue
        rows.append(row)
        base = row["s_per_step"] if (processes, threads) == (1, 1) else base
        speed = f"{base / row['s_per_step']:.2f}x" if base else "-"
        log(f"  {case} n={row['n']}: {processes} process(es) x {threads} thread(s): "
            f"{row['s_per_step']:.3f} s/step ({speed} of 1 x 1; CPU "
            f"{row['cpu_s_per_step']:.3f} s/step), init {row['init_s']:.1f} s, "
            f"load {row['load'][0]:.1f} -> {row['load'][1]:.1f}")
        if processes > 1:
            for k, step in enumerate(row["steps"]):
                per = "; ".join(
                    f"p{q}: {p['owned']} own, {p['halos']} halos, "
                    f"{p['bytes_sent'] / 1e6:.2f} MB in {p['mpi_calls']} calls, "
                    f"{p['comm_seconds']:.3f} s MPI"
                    for q, p in enumerate(step["processes"]))
                log(f"    step {k + 1}: {step['wall_s']:.3f} s, imbalance "
                    f"{step['imbalance']:.3f}; {per}")
    if ranks > 1 and base:
        copies = _ceiling(case, n, ranks, steps, build, log)
        if copies:
            each = statistics.median(c["s_per_step"] for c in copies)
            ceiling = ranks * base / each
            mpi = next((r for r in rows if r.get("processes") == ranks), None)
            rows.append({"case": case, "n": copies[0]["n"], "copies": ranks,
                         "s_per_step_each": each, "ceiling": ceiling,
                         "mpi_efficiency": (base / mpi["s_per_step"] / ceiling
                                            if mpi else None),
                         "runs": copies})
            eff = (f"; the {ranks}-process run reaches {100 * rows[-1]['mpi_efficiency']:.0f}%"
                   f" of it" if mpi else "")
            log(f"  {case} n={copies[0]['n']}: {ranks} independent copies of 1 x 1 at "
                f"once: {each:.3f} s/step each, so {ranks} busy cores give {ceiling:.2f}x "
                f"one (the ceiling){eff}; load {copies[0]['load'][0]:.1f} -> "
                f"{copies[0]['load'][1]:.1f}")
    return rows


def speedups(rows, ranks):
    """Per block, the medians over the rounds of each round's own ratios
    against its 1 x 1 run: {case: {"1x2": ..., "Rx1": ..., "ceiling": ...,
    "efficiency": ..., "rounds": k}} (a ratio inside one round is measured
    minutes apart at most; the host's speed drifts by more between rounds)."""
    out = {}
    for case in dict.fromkeys(r["case"] for r in rows):
        per = {}
        for r in rows:
            if r["case"] != case:
                continue
            per.setdefault(r["round"], {})[
                "copies" if "copies" in r else f"{r['processes']}x{r['threads']}"] = r
        ratios = {"1x2": [], "Rx1": [], "ceiling": [], "efficiency": []}
        for rnd in per.values():
            base = rnd.get("1x1")
            if not base:
                continue
            if "1x2" in rnd:
                ratios["1x2"].append(base["s_per_step"] / rnd["1x2"]["s_per_step"])
            if f"{ranks}x1" in rnd:
                ratios["Rx1"].append(base["s_per_step"] / rnd[f"{ranks}x1"]["s_per_step"])
            if "copies" in rnd:
                ratios["ceiling"].append(rnd["copies"]["ceiling"])
                if rnd["copies"]["mpi_efficiency"] is not None:
                    ratios["efficiency"].append(rnd["copies"]["mpi_efficiency"])
        out[case] = {k: (statistics.median(v) if v else None) for k, v in ratios.items()}
        out[case]["spread"] = {k: [min(v), max(v)] for k, v in ratios.items() if v}
        out[case]["rounds"] = len(per)
    return out


def run(args, log=print):
    """The --mpi benchmark (args: bench's parsed arguments).  Returns (the
    rows, the speed-ups' medians over the rounds)."""
    sizes = {} if args.mpi_sizes else dict(DEFAULT_SIZES)
    for item in args.mpi_sizes or []:
        case, _, n = item.partition("=")
        if case not in DEFAULT_SIZES or not n:
            raise SystemExit(f"bench --mpi: --mpi-sizes {item!r}: expected drop2d=N or drop3d=N")
        sizes[case] = int(float(n))
    ranks = args.mpi_ranks
    log(f"MPI: {ranks} processes x 1 thread against 1 process x 1 and x 2 threads, "
        f"{args.mpi_steps} timed steps each, {args.mpi_rounds} round(s); "
        f"{os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}")
    rows = []
    for k in range(args.mpi_rounds):
        log(f"round {k + 1} of {args.mpi_rounds}")
        for case, n in sizes.items():
            for row in _round(case, n, ranks, args.mpi_steps, args.build, log):
                row["round"] = k
                rows.append(row)
    summary = speedups(rows, ranks)
    log("medians over the rounds (each ratio against its own round's 1 x 1; min - max):")
    for case, s in summary.items():
        def fmt(key):
            if s[key] is None:
                return "-"
            lo, hi = s["spread"][key]
            return f"{s[key]:.2f}x ({lo:.2f}-{hi:.2f})" if key != "efficiency" else \
                f"{100 * s[key]:.0f}% ({100 * lo:.0f}-{100 * hi:.0f}%)"
        log(f"  {case}: 1 x 2 threads {fmt('1x2')}; {ranks} x 1 processes {fmt('Rx1')}; "
            f"ceiling ({ranks} independent copies) {fmt('ceiling')}; the processes' share "
            f"of the ceiling {fmt('efficiency')}; {s['rounds']} round(s)")
    return rows, summary


if __name__ == "__main__":
    if len(sys.argv) == 6 and sys.argv[1] == "--worker":
        _worker(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]))
    else:
        print("bench_mpi.py is run by tools/bench --mpi (see its docstring)", file=sys.stderr)
        sys.exit(2)
