#!/usr/bin/env python3
"""tools/bench.py - libsph's CPU benchmark (a program, never a test).

    tools/bench [--quick] [--repeats R] [--steps S] [--threads 1,2]
                [--sizes drop2d=1e3,1e4 ...] [--cases drop2d,drop3d,elliptical_drop]
                [--peer pysph] [--peer lammps] [--json FILE]

Runs drop2d (a square block with the default case's physics: hyperbolic
kernel, vdW with cohesion at H = 2h, viscosity, single-step heat flux,
scaling thermostat) at N = 1e3, 1e4, 1e5, 1e6, drop3d (a cube, same
physics) at 1e4, 1e5, and elliptical_drop (cases/elliptical_drop.toml:
PySPH's example at its resolution, Gaussian kernel, Tait EOS, artificial
viscosity), each at every thread count, and prints the median over repeats
of

  us/p-step   wall time of sph_step / (N x steps)
  ns/pair     wall time per step / pair interactions per step.  A pair
              interaction is one unordered pair of particles closer than
              the longest interaction radius (kernel support x max(h, H)),
              counted once per step although the three pair passes
              (density, gradient, force) each visit it
  neigh       2 x pairs / N: mean number of interaction partners
  B/part      growth of the resident memory of a fresh process from before
              the simulation is created to after init and 3 steps, / N
              (measured in a child process per case and N: in this one,
              later cases would reuse memory freed by earlier ones)
  speed-up    time at 1 thread / time at T threads (same N, same run)
  spread      (max - min) / median of the repeats

Every repeat builds a fresh simulation, runs 2 untimed warm-up steps and
times the same --steps steps (default 20: 0.1 time units of drop2d), so
every N is measured in the same physical state (the block has not yet
contracted).  Small N gets more repeats, so that each measurement holds at
least --seconds of timed work.

--peer pysph installs PySPH (PyPI `pysph`, builds from source, ~3.5 minutes)
into a private virtual environment under build-bench/ and times its own
elliptical_drop example at the same N, kernel and steps, in the same run
(tools/bench_peer_pysph.py; see there how start-up and PySPH's code
generation are kept out of its time), and prints the ratio.

--peer lammps installs the PyPI `lammps` wheel (2025.7, SPH package, with
the pip `mpich`: the wheel is built with MPI) into build-bench/lammps-venv
(a minute, no compiling) and times LAMMPS's own SPH shock-tube example
(shock3d.lmp) as a periodic 40 x 20 x 20 box, N = 16 000, Lucy kernel of
support h = 4 (250 partners), sph/rhosum + sph/idealgas, dt 0.05, skin 0.5,
by LAMMPS's own loop time, against libsph on the same case in the same run
(tools/bench_peer_lammps.py, --lammps-steps steps, --repeats repeats);
matched: kernel, summation density, ideal gas gamma 1.4, Monaghan
viscosity (libsph's av_alpha = 0.75 / sqrt(1.4): LAMMPS's sound speed
lacks the factor gamma), periodic box, masses, energies, one force
evaluation per step; not matched: LAMMPS keeps a Verlet list (rebuilt when
needed), libsph searches its cells every step.  T threads are LAMMPS T MPI
ranks (its SPH styles have no OpenMP variant).  It prints us/particle-step
of both, the ratio LAMMPS / libsph, and both codes' kinetic and internal
energies at the end (the same case, not only the same cost).

Absolute times on a shared machine are noisy: compare ratios measured in
one run, on a quiet machine.  OpenBLAS/MKL threads of numpy are pinned to 1
here (they would spin on the cores libsph's threads need); libsph itself
sets no environment.
"""
import os

for _var in ("OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")   # before numpy is imported

import argparse  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import pathlib  # noqa: E402
import platform  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
from bench_front import import_front  # noqa: E402

#: the targets of issue 6
FLAT_WITHIN = 0.25          # drop2d us/p-step, 1e3 .. 1e6, max/min - 1
SPEEDUP_2 = 1.8             # 2 threads vs 1 on the 1e5 cases
PEER_RATIO = 10.0           # PySPH time per step / libsph's
LAMMPS_RATIO = 2.0          # LAMMPS time per particle-step / libsph's (issue 13)
MEMORY_1E6_2D = 2 * 2**30   # bytes for 1e6 particles in 2D


def log_peer_rows(peer, rows, log):
    """A peer module's table (its HEADER, format_row, describe) of its rows."""
    log(peer.HEADER)
    for r in rows:
        log(peer.format_row(r))
    for line in peer.describe(rows):
        log(line)


def rss_bytes():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    return 0


def count_pairs(pos, rc, chunk=65536):
    """Unordered pairs closer than rc, counted in chunks of particles (no
    pair list is materialised: 1e6 particles need ~100 MB here)."""
    pos = np.asarray(pos, dtype=np.float64)
    n, dim = pos.shape
    cell = np.floor((pos - pos.min(axis=0)) / rc).astype(np.int64) + 1
    ncell = cell.max(axis=0) + 2
    strides = np.cumprod(np.concatenate([[1], ncell[:-1]]))
    key = cell @ strides
    order = np.argsort(key, kind="stable")
    skey, spos = key[order], pos[order]
    offsets = np.array(np.meshgrid(*[[-1, 0, 1]] * dim, indexing="ij")).reshape(dim, -1).T
    total = 0
    for a in range(0, n, chunk):
        ci, pi = cell[order[a:a + chunk]], spos[a:a + chunk]
        idx = np.arange(a, min(a + chunk, n))
        for off in offsets:
            nkey = (ci + off) @ strides
            lo = np.searchsorted(skey, nkey, side="left")
            cnt = np.searchsorted(skey, nkey, side="right") - lo
            if cnt.sum() == 0:
                continue
            i = np.repeat(np.arange(len(idx)), cnt)
            j = np.repeat(lo - np.concatenate([[0], np.cumsum(cnt)[:-1]]), cnt) \
                + np.arange(int(cnt.sum()))
            keep = idx[i] < j
            d2 = np.sum((pi[i[keep]] - spos[j[keep]]) ** 2, axis=1)
            total += int(np.count_nonzero(d2 < rc * rc))
    return total


# ---- the cases ----------------------------------------------------------------

def drop_builder(sph, dim, n_target):
    """A block of ~n_target particles with the drop2d physics (docs/cases.md)."""
    side = max(2, int(round(n_target ** (1.0 / dim))))
    pos = sph.shapes.block([side] * dim, dx=1.0 if dim == 2 else 0.9)
    T0 = 0.2 if dim == 2 else 0.3
    params = dict(h=1.0, H=2.0, eta=1.0, zeta=0.1, kappa=5.0, dt=0.005,
                  thermostat="scaling", thermostat_T=T0, thermostat_tau=5.0)

    def build(threads):
        sim = sph.Simulation(dim, kernel="hyperbolic", eos="vdw", threads=threads, **params)
        sim.add_particles(pos, mass=1.0, temperature=T0)
        return sim
    return len(pos), build


def case_builder(sph, name):
    """A case file of cases/, as `sph run` builds it."""
    with sph.load_case(name) as probe:
        n = probe.n

    def build(threads):
        return sph.load_case(name, threads=threads)
    return n, build


def cohesive(eos):
    """Whether EOS table `eos` has a cohesive (long-range, H) part."""
    from pysph_front.core._native import ffi, lib
    return lib.sph_eos_find(eos.encode()).cohesive != ffi.NULL


def time_one(sph, build, threads, steps):
    """(seconds per step, positions, interaction radius)."""
    sim = build(threads)
    try:
        sim.init()
        sim.step(2)                                    # warm-up: caches, buffers
        t0 = time.perf_counter()
        sim.step(steps)
        wall = time.perf_counter() - t0
        x = sim.field("position")
        h, H = sim.get("h"), sim.get("H")
        radius = sph.kernel_support(sim.kernel) * (max(h, H or 2 * h) if cohesive(sim.eos) else h)
    finally:
        sim.close()
    return wall / steps, x, radius


def memory_per_particle(case, n_target, build_dir):
    """Bytes per particle of (case, N) at 1 thread, in a fresh child process
    (tools/bench.py --memory-probe)."""
    import subprocess
    cmd = [sys.executable, "-P", str(pathlib.Path(__file__).resolve()), "--memory-probe",
           case, str(n_target)] + (["--build", build_dir] if build_dir else [])
    out = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ))
    try:
        return float(out.stdout.strip().split()[-1])
    except (ValueError, IndexError):
        return float("nan")


def memory_probe(sph, case, n_target):
    """The child side: RSS growth per particle of one simulation."""
    if case in ("drop2d", "drop3d"):
        n, build = drop_builder(sph, 2 if case == "drop2d" else 3, n_target)
    else:
        n, build = case_builder(sph, case)
    rss0 = rss_bytes()
    sim = build(1)
    sim.init()
    sim.step(3)
    print(f"{(rss_bytes() - rss0) / n:.1f}")
    sim.close()


def run_case(sph, name, build, n, threads_list, repeats, steps, seconds, log,
             bytes_per_particle=float("nan")):
    rows, base = [], None
    for threads in threads_list:
        times, x, radius = [], None, None
        want = repeats
        while len(times) < want:
            t_step, x, radius = time_one(sph, build, threads, steps)
            times.append(t_step)
            if len(times) == 1:     # small N: more repeats for --seconds of work
                want = max(repeats, min(200, math.ceil(seconds / (t_step * steps))))
        med = statistics.median(times)
        pairs = count_pairs(x, radius)
        if threads == 1:
            base = med
        rows.append(dict(case=name, dim=int(x.shape[1]), n=n, threads=threads, steps=steps,
                         repeats=len(times), seconds_per_step=med,
                         us_per_particle_step=1e6 * med / n,
                         ns_per_pair=1e9 * med / max(pairs, 1),
                         pairs_per_step=pairs, neighbours=2.0 * pairs / n,
                         bytes_per_particle=bytes_per_particle,
                         speedup=base / med if base else None,
                         spread=(max(times) - min(times)) / med))
        log(format_row(rows[-1]))
    return rows


HEADER = (f"{'case':<15} {'N':>8} {'thr':>3} {'steps':>5} {'reps':>4} {'us/p-step':>9} "
          f"{'ns/pair':>8} {'neigh':>6} {'B/part':>7} {'speed-up':>8} {'spread':>6}")


def skin_sweep(sph, skins, repeats, steps, log, n=10000):
    """drop2d and drop3d at N ~ n, 1 thread, at each Verlet skin
    (docs/method.md §7.4), the skins alternating within each repeat: rows of
    medians, and the skin that was fastest per case."""
    rows = []
    for case, dim in (("drop2d", 2), ("drop3d", 3)):
        n_real, build = drop_builder(sph, dim, n)
        per = {k: [] for k in skins}
        for _ in range(repeats):
            for k in skins:
                def built(threads, k=k):
                    sim = build(threads)
                    sim.set(skin=k)
                    return sim
                sec, _, _ = time_one(sph, built, 1, steps)
                per[k].append(1e6 * sec / n_real)
        for k in skins:
            rows.append(dict(case=case, n=n_real, skin=k,
                             us_per_particle_step=statistics.median(per[k])))
            log(f"  {case:<8} N {n_real:>6}  skin {k:<5g} {rows[-1]['us_per_particle_step']:8.3f}"
                " us/p-step")
    return rows


def format_row(r):
    sp = f"{r['speedup']:.2f}" if r.get("speedup") else "-"
    return (f"{r['case']:<15} {r['n']:>8} {r['threads']:>3} {r['steps']:>5} {r['repeats']:>4} "
            f"{r['us_per_particle_step']:>9.3f} {r['ns_per_pair']:>8.2f} "
            f"{r['neighbours']:>6.1f} {r['bytes_per_particle']:>7.0f} {sp:>8} "
            f"{100 * r['spread']:>5.0f}%")


def parse_sizes(items):
    sizes = {}
    for item in items:
        case, _, values = item.partition("=")
        sizes[case] = [int(float(v)) for v in values.split(",") if v]
    return sizes


# ---- verdicts -------------------------------------------------------------------

def verdicts(rows, peer_rows, lammps_rows=()):
    """The issues' targets, each as (name, measured text, met?)."""
    out = []
    one = [r for r in rows if r["case"] == "drop2d" and r["threads"] == 1]
    if len(one) >= 2:
        c = [r["us_per_particle_step"] for r in one]
        flat = max(c) / min(c) - 1
        out.append((f"drop2d us/p-step flat within {FLAT_WITHIN:.0%}, N = {one[0]['n']}"
                    f"..{one[-1]['n']} (1 thread)",
                    f"{min(c):.3f}..{max(c):.3f} us: max/min - 1 = {flat:.0%}",
                    flat <= FLAT_WITHIN))
    for r in rows:
        if r["case"] == "drop2d" and r["n"] >= 900_000 and r["threads"] == 1:
            mem = r["bytes_per_particle"] * 1e6
            out.append(("1e6 particles in 2D fit in 2 GiB", f"{mem / 2**30:.2f} GiB "
                        f"({r['bytes_per_particle']:.0f} B/particle)", mem <= MEMORY_1E6_2D))
    for r in rows:
        if r["threads"] == 2 and 50_000 <= r["n"] <= 200_000 and r["speedup"]:
            out.append((f"{r['case']} N = {r['n']}: 2 threads >= {SPEEDUP_2}x",
                        f"{r['speedup']:.2f}x", r["speedup"] >= SPEEDUP_2))
    for p in peer_rows:
        if p["code"] == "ratio":
            per_eval = (f", {p['per_evaluation']:.1f}x per force evaluation"
                        if p.get("per_evaluation") else "")
            out.append((f"elliptical_drop vs PySPH, {p['threads']} thread(s): >= {PEER_RATIO:g}x",
                        f"{p['per_step']:.1f}x per step{per_eval}", p["per_step"] >= PEER_RATIO))
    for p in lammps_rows:
        if p["code"] == "ratio":
            out.append((f"shock3d vs LAMMPS, {p['threads']} thread(s)/rank(s): "
                         f">= {LAMMPS_RATIO:g}x", f"{p['per_particle_step']:.2f}x per "
                         "particle-step", p["per_particle_step"] >= LAMMPS_RATIO))
    if lammps_rows:
        import bench_peer_lammps as lmp
        out += lmp.agreement(lammps_rows)   # that both ran the same case
    return out


def machine():
    info = {"machine": platform.machine(), "cores": len(os.sched_getaffinity(0)),
            "python": platform.python_version()}
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                info["cpu"] = line.split(":", 1)[1].strip()
            elif line.startswith("cpu MHz"):
                info["mhz"] = float(line.split(":", 1)[1])
            if "cpu" in info and "mhz" in info:
                break
    except OSError:
        pass
    info["load_before"] = os.getloadavg()[0]
    return info


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true",
                    help="small sizes, few repeats: a smoke run of a minute")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--steps", type=int, default=20, help="timed steps per repeat")
    ap.add_argument("--threads", default="1,2", help="comma-separated thread counts")
    ap.add_argument("--seconds", type=float, default=1.0,
                    help="least timed work per measurement (more repeats for small N)")
    ap.add_argument("--sizes", nargs="*", default=[],
                    help="override sizes, e.g. drop2d=1e3,1e4 drop3d=1e4")
    ap.add_argument("--cases", default="drop2d,drop3d,elliptical_drop")
    ap.add_argument("--build", help="libsph build folder holding pysph_front (default: "
                    "an installed pysph_front, else build/)")
    ap.add_argument("--json", help="write the rows, verdicts and machine as JSON here")
    ap.add_argument("--peer", choices=["pysph", "lammps"], action="append", default=[],
                    help="also time a peer code (repeatable)")
    ap.add_argument("--memory-probe", nargs=2, metavar=("CASE", "N"), help=argparse.SUPPRESS)
    ap.add_argument("--peer-steps", type=int, default=200,
                    help="timed steps of the PySPH comparison (at most 1090)")
    ap.add_argument("--lammps-steps", type=int, default=50,
                    help="timed steps of the LAMMPS comparison (per repeat)")
    ap.add_argument("--skins", help="comma-separated Verlet skins to time on drop2d and "
                    "drop3d at N 1e4, 1 thread (e.g. 0,0.05,0.1,0.2)")
    ap.add_argument("--mpi", action="store_true",
                    help="time MPI processes against one process instead (tools/bench_mpi.py)")
    ap.add_argument("--mpi-steps", type=int, default=3, help="--mpi: timed steps per run")
    ap.add_argument("--mpi-sizes", nargs="*", help="--mpi: drop3d=N drop2d=N (1e5, 1e6)")
    ap.add_argument("--mpi-ranks", type=int, default=2, help="--mpi: MPI processes")
    ap.add_argument("--mpi-rounds", type=int, default=3,
                    help="--mpi: rounds of all runs, interleaved (medians of their ratios)")
    ap.add_argument("--deterministic", action="store_true",
                    help="time option deterministic off against on instead "
                         "(tools/bench_determ.py)")
    ap.add_argument("--determ-sizes", nargs="*",
                    help="--deterministic: drop2d=N drop3d=N ... (400, 1000, 1e4 each)")
    ap.add_argument("--determ-ranks", type=int, default=2,
                    help="--deterministic: MPI processes of the second set of runs")
    args = ap.parse_args(argv)
    if args.deterministic:
        import bench_determ
        rows = bench_determ.run(args)
        if args.json:
            pathlib.Path(args.json).write_text(json.dumps(
                {"machine": machine(), "args": vars(args), "deterministic": rows},
                indent=2) + "\n")
        return 0
    if args.mpi:
        import bench_mpi
        mpi_rows, speedups = bench_mpi.run(args)
        if args.json:
            pathlib.Path(args.json).write_text(json.dumps(
                {"machine": machine(), "args": vars(args), "mpi": mpi_rows,
                 "mpi_speedups": speedups}, indent=2) + "\n")
        return 0
    sph = import_front(args.build, env=None)
    if args.memory_probe:
        memory_probe(sph, args.memory_probe[0], int(float(args.memory_probe[1])))
        return 0
    sizes = {"drop2d": [1000, 10000, 100000, 1000000], "drop3d": [10000, 100000]}
    if args.quick:
        sizes = {"drop2d": [1000, 10000], "drop3d": [10000]}
        args.repeats, args.steps, args.seconds = 1, 5, 0.2
    sizes.update(parse_sizes(args.sizes))
    threads = [int(t) for t in args.threads.split(",")]
    cases = [c for c in args.cases.split(",") if c]
    mach = machine()

    def log(s):
        print(s, flush=True)
    log(f"libsph {sph.__version__}; {mach.get('cpu', '?')}, {mach['cores']} cores; threads "
        f"{threads}; {args.steps} timed steps per repeat, >= {args.repeats} repeats; "
        f"load {mach['load_before']:.2f}")
    log(HEADER)
    rows = []
    t0 = time.perf_counter()
    for case in cases:
        if case in ("drop2d", "drop3d"):
            for n in sizes.get(case, []):
                n_real, build = drop_builder(sph, 2 if case == "drop2d" else 3, n)
                rows += run_case(sph, case, build, n_real, threads, args.repeats, args.steps,
                                 args.seconds, log, memory_per_particle(case, n, args.build))
        else:
            n_real, build = case_builder(sph, case)
            rows += run_case(sph, case, build, n_real, threads, args.repeats, args.steps,
                             args.seconds, log, memory_per_particle(case, n_real, args.build))
    peer_rows = []
    if "pysph" in args.peer:
        import bench_peer_pysph as peer
        python = peer.ensure_pysph()
        log("")
        log(f"elliptical_drop against PySPH's own example, {args.peer_steps} steps "
            f"(tools/bench_peer_pysph.py):")
        peer_rows = peer.run(threads, steps=args.peer_steps, repeats=args.repeats,
                             build=args.build, python=python)
        log_peer_rows(peer, peer_rows, log)
    lammps_rows = []
    if "lammps" in args.peer:
        import bench_peer_lammps as lmp
        info = lmp.ensure_lammps()
        log("")
        log(f"shock3d against LAMMPS {info['version']}'s SPH package (MPI "
            f"{'yes' if info['mpi'] else 'no'}), {args.lammps_steps} steps "
            "(tools/bench_peer_lammps.py):")
        lammps_rows = lmp.run(threads, steps=args.lammps_steps, repeats=args.repeats,
                              build=args.build, info=info)
        log_peer_rows(lmp, lammps_rows, log)
    skin_rows = []
    if args.skins:
        log("")
        log("Verlet skin (fraction of the interaction radius), 1 thread, medians:")
        skin_rows = skin_sweep(sph, [float(k) for k in args.skins.split(",")], args.repeats,
                               args.steps, log)
    log("")
    met = verdicts(rows, peer_rows, lammps_rows)
    for name, value, ok in met:
        log(f"{'MET ' if ok else 'MISS'}  {name}: {value}")
    log(f"bench: {time.perf_counter() - t0:.0f} s")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(
            {"machine": mach, "args": vars(args), "rows": rows, "peer": peer_rows,
             "peer_lammps": lammps_rows, "skins": skin_rows,
             "targets": [dict(name=n, value=v, met=ok) for n, v, ok in met]}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
