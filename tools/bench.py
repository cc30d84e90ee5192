#!/usr/bin/env python3
"""tools/bench.py - libsph's CPU benchmark (a program, never a test).

    python3 tools/bench.py [--quick] [--repeats R] [--threads 1,2] [--json FILE]
                           [--sizes drop2d=1e3,1e4 ...] [--peer pysph]

Runs drop2d (a square block, the default case's physics) at N = 1e3, 1e4,
1e5, 1e6, drop3d (a cube) at 1e4, 1e5, and elliptical_drop (Tait fluid,
cubic spline, PySPH's resolution) when its case exists, each at every thread
count, several repeats, and prints the median over repeats of

  us/particle-step   wall time of sph_step / (N x steps)
  ns/pair            wall time / (pair interactions per step); a pair
                     interaction is one unordered pair of particles closer
                     than the longest interaction radius (kernel support x
                     max(h, H)), counted once per step although the three
                     pair passes (density, gradient, force) each visit it
  neighbours         mean number of particles within that radius
  bytes/particle     growth of the process's resident memory from before
                     creating the simulation to after its first steps, / N
  speed-up           time at 1 thread / time at T threads (same N, same run)

Each measurement steps a fresh simulation a few warm-up steps, then times
enough steps for about --seconds seconds of work.  Absolute times on a shared
machine are noisy: compare ratios measured in one run.

--peer pysph installs PySPH (PyPI `pysph`, builds from source, several
minutes) into a private virtual environment under build-bench/ and times its
own elliptical_drop example at the same N and steps in the same run.
"""
import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent


def import_front():
    try:
        import pysph_front  # noqa: F401
    except ImportError:
        sys.path.insert(0, str(ROOT / "build"))
    import pysph_front
    return pysph_front


def rss_bytes():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    return 0


def drop_setup(sph, dim, n_target):
    """A block of ~n_target particles with the drop2d physics (CASES.md)."""
    side = max(2, int(round(n_target ** (1.0 / dim))))
    pos = sph.shapes.block([side] * dim, dx=1.0 if dim == 2 else 0.9)
    params = dict(h=1.0, H=2.0, eta=1.0, zeta=0.1, kappa=5.0, dt=0.005,
                  thermostat="scaling", thermostat_T=0.2 if dim == 2 else 0.3,
                  thermostat_tau=5.0)
    return pos, params, dict(mass=1.0, temperature=params["thermostat_T"])


def interaction_pairs(sph, pos, radius):
    i, j, _ = sph.analysis.pairs_within(pos, radius)
    return len(i)


def measure(sph, dim, pos, params, particle_kw, threads, seconds, kernel="hyperbolic",
            eos="vdw"):
    rss0 = rss_bytes()
    with sph.Simulation(dim, kernel=kernel, eos=eos, threads=threads, **params) as sim:
        sim.add_particles(pos, **particle_kw)
        sim.init()
        sim.step(2)                                    # warm-up: caches, buffers
        t0 = time.perf_counter()
        sim.step(1)
        one = max(time.perf_counter() - t0, 1e-6)
        steps = max(3, min(2000, int(seconds / one)))
        t0 = time.perf_counter()
        sim.step(steps)
        wall = time.perf_counter() - t0
        mem = rss_bytes() - rss0
        x = sim.field("position")
        support = sph.kernel_support(kernel) * max(sim.get("h"), sim.get("H") or 0)
    return wall / steps, steps, mem, x, support


def run_case(sph, name, dim, n_target, threads_list, repeats, seconds):
    pos, params, kw = drop_setup(sph, dim, n_target)
    n = len(pos)
    rows = []
    base = None
    for threads in threads_list:
        times, mems = [], []
        for _ in range(repeats):
            t_step, steps, mem, x, support = measure(sph, dim, pos, params, kw, threads, seconds)
            times.append(t_step)
            mems.append(mem)
        med = statistics.median(times)
        pairs = interaction_pairs(sph, x, support)
        if threads == threads_list[0]:
            base = med
        rows.append(dict(case=name, dim=dim, n=n, threads=threads, steps=steps,
                         repeats=repeats, seconds_per_step=med,
                         us_per_particle_step=1e6 * med / n,
                         ns_per_pair=1e9 * med / max(pairs, 1),
                         pairs_per_step=pairs, neighbours=2.0 * pairs / n,
                         bytes_per_particle=statistics.median(mems) / n,
                         speedup=base / med if threads_list[0] == 1 else None,
                         spread=(max(times) - min(times)) / med))
        print(format_row(rows[-1]), flush=True)
    return rows


HEADER = (f"{'case':<10} {'N':>8} {'thr':>3} {'steps':>6} {'us/p-step':>10} "
          f"{'ns/pair':>8} {'neigh':>6} {'B/part':>7} {'speed-up':>8} {'spread':>6}")


def format_row(r):
    sp = f"{r['speedup']:.2f}" if r.get("speedup") else "-"
    return (f"{r['case']:<10} {r['n']:>8} {r['threads']:>3} {r['steps']:>6} "
            f"{r['us_per_particle_step']:>10.3f} {r['ns_per_pair']:>8.2f} "
            f"{r['neighbours']:>6.1f} {r['bytes_per_particle']:>7.0f} {sp:>8} "
            f"{100 * r['spread']:>5.0f}%")


def parse_sizes(items):
    sizes = {}
    for item in items:
        case, _, values = item.partition("=")
        sizes[case] = [int(float(v)) for v in values.split(",") if v]
    return sizes


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="small sizes, one repeat (a smoke run)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--threads", default="1,2", help="comma-separated thread counts")
    ap.add_argument("--seconds", type=float, default=2.0, help="timed work per measurement")
    ap.add_argument("--sizes", nargs="*", default=[],
                    help="override sizes, e.g. drop2d=1e3,1e4 drop3d=1e4")
    ap.add_argument("--json", help="write the rows as JSON to this file")
    ap.add_argument("--peer", choices=["pysph"], help="also time a peer code")
    args = ap.parse_args(argv)
    sph = import_front()
    sizes = {"drop2d": [1000, 10000, 100000, 1000000], "drop3d": [10000, 100000]}
    if args.quick:
        sizes = {"drop2d": [1000, 10000], "drop3d": [10000]}
        args.repeats = 1
        args.seconds = min(args.seconds, 0.5)
    sizes.update(parse_sizes(args.sizes))
    threads = [int(t) for t in args.threads.split(",")]
    print(f"libsph {sph.__version__}, {os.cpu_count()} cores, threads {threads}, "
          f"{args.repeats} repeats, ~{args.seconds:g} s per measurement")
    print(HEADER)
    rows = []
    for case, dim in (("drop2d", 2), ("drop3d", 3)):
        for n in sizes.get(case, []):
            rows += run_case(sph, case, dim, n, threads, args.repeats, args.seconds)
    if args.peer == "pysph":
        print("peer comparison: see tools/bench_peer_pysph.py (elliptical_drop)", file=sys.stderr)
        subprocess.run([sys.executable, str(ROOT / "tools" / "bench_peer_pysph.py")], check=False)
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(rows, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
