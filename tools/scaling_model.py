#!/usr/bin/env python3
"""tools/scaling_model.py - docs/scaling.md's cost model of libsph on MPI,
calibrated on a `tools/bench --mpi --json FILE` run.

    python3 tools/scaling_model.py BENCH.json [--latency 1.5e-6]
                                  [--bandwidth 12.5e9] [--box-test 1e-9]
                                  [--rebuild-every 10]

The time of one step of a 3D run on P processes of n particles each (one
core each):

    T(n, P) = c n I (1 + a h(n, P) / n)                   pair work, halos
            + m (alpha (P - 1) + b h(n, P) / (m beta))    the exchanges
            + n P s / r                                   the halo plans

  c     CPU seconds per particle-step on one core (bench: drop3d, 1 process
        x 1 thread, its mean neighbour count k);
  I     the work imbalance (max over mean; measured, and the balance keeps
        it below imbalance_threshold, 1.1 by default);
  h     the halo particles of a process: a cube of side n^(1/3) spacings
        grown by w spacings towards each neighbouring process (w from the
        2-process run's halos over its face, n^(2/3)), in a processor grid
        of P = px py pz;
  a     the cost of a halo particle against an owned one (from the
        2-process run: the busiest process's CPU time against c n; an upper
        bound, as the CPU time includes OpenMPI polling while it waits);
        c from the bench's independent copies of the 1-process run when
        the file has them (every core busy, as in the 2-process run), and
        c and a are the medians over the bench's rounds;
  m, b  MPI calls and bytes sent per halo particle, per step (measured);
        every call priced as an all-to-all, alpha (P - 1): an upper bound
        (the reductions are log2 P), as OpenMPI's all-to-all algorithms
        post one message per process pair;
  s, r  the halo plan tests every owned particle against every process's
        box (backend_mpi_halo.c refs_of): n P tests of s seconds each, at
        each rebuild of the Verlet lists, every r steps.  s and r are not
        measured: the defaults (1 ns, 10 steps) are stated figures.

Prints the calibration and the weak (n fixed) and strong (N fixed) scaling
tables docs/scaling.md shows.
"""
import argparse
import json
import math
import statistics


def grid(P):
    """P = px py pz with the factors as equal as they go."""
    best = (P, 1, 1)
    for px in range(1, int(round(P ** (1 / 3))) + 2):
        if P % px:
            continue
        for py in range(px, int(math.isqrt(P // px)) + 1):
            if (P // px) % py:
                continue
            pz = P // px // py
            if max(px, py, pz) - min(px, py, pz) < max(best) - min(best):
                best = (px, py, pz)
    return best


def halos(n, P, w):
    """Halo particles of a process holding n particles in a cube of a P-grid
    (mean over the processes: 2 (p - 1) / p neighbours along an axis of p)."""
    side = n ** (1 / 3)
    grown = 1.0
    for p in grid(P):
        grown *= side + w * 2 * (p - 1) / p
    return grown - n


def calibrate(bench):
    """The model's constants from a bench --mpi run's drop3d rows: per round
    (bench_mpi runs several, interleaved) the pair cost c and the halo cost
    a, then their medians over the rounds (a runs's single values drift with
    the host's speed)."""
    rows = [r for r in bench["mpi"] if r["case"] == "drop3d"]
    rounds = sorted({r.get("round", 0) for r in rows})
    per = []
    for k in rounds:
        mine = [r for r in rows if r.get("round", 0) == k]
        one = next((r for r in mine if r.get("processes") == 1 and r["threads"] == 1), None)
        two = next((r for r in mine if r.get("processes", 0) > 1), None)
        copies = next((r for r in mine if "copies" in r), None)
        if one is None or two is None:
            continue
        # CPU seconds (time.process_time): on a machine other work shares,
        # the wall time says how the processes shared the cores they got.
        # With the bench's independent copies (every core busy, no MPI) the
        # pair cost is theirs: a core is slower when its neighbours work too
        # (shared units, memory bandwidth), and that is no halo cost
        if copies:
            c = statistics.median(max(p["cpu_s"] for p in s["processes"])
                                  for run in copies["runs"] for s in run["steps"]) / copies["n"]
        else:
            c = one["cpu_s_per_step"] / one["n"]
        steps = two["steps"]
        procs = [p for s in steps for p in s["processes"]]
        h2 = sum(p["halos"] for p in procs) / len(procs)
        n2 = sum(p["owned"] for p in procs) / len(procs)
        # the busiest process's CPU time per step: an upper bound of its
        # work, as OpenMPI polls while it waits in a call (its wait is CPU
        # time too; the wall time inside MPI calls includes being
        # descheduled, so their difference is no lower bound on a shared
        # machine either)
        compute = statistics.median(max(p["cpu_s"] for p in s["processes"]) for s in steps)
        per.append(dict(
            c=c, a=max(0.0, (compute / c - n2) / h2), h2=h2, w=h2 / two["n"] ** (2 / 3),
            b=sum(p["bytes_sent"] for p in procs) / len(procs) / h2,
            m=sum(p["mpi_calls"] for p in procs) / len(procs),
            comm2=sum(p["comm_seconds"] for p in procs) / len(procs),
            imbalance=max(s["imbalance"] for s in steps),
            t1=one["cpu_s_per_step"], t2=two["cpu_s_per_step"], k=one["mean_neighbours"],
            n1=one["n"], load=one["load"] + two["load"]))
    if not per:
        raise SystemExit("scaling_model: the bench file has no drop3d round with 1 x 1 "
                         "and a run of several processes")
    med = {key: statistics.median(p[key] for p in per)
           for key in ("c", "a", "h2", "w", "b", "m", "comm2", "imbalance", "t1", "t2", "k")}
    med.update(n1=per[0]["n1"], rounds=len(per), load=[x for p in per for x in p["load"]],
               spread={key: [min(p[key] for p in per), max(p[key] for p in per)]
                       for key in ("c", "a")})
    return med


def step_time(n, P, cal, alpha, beta, s, r):
    if P == 1:
        return cal["c"] * n, 0.0, 0.0
    h = halos(n, P, cal["w"])
    work = cal["c"] * n * cal["imbalance"] * (1 + cal["a"] * h / n)
    net = cal["m"] * alpha * (P - 1) + cal["b"] * h / beta
    plan = n * P * s / r
    return work, net, plan


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("bench")
    ap.add_argument("--latency", type=float, default=1.5e-6, help="alpha, s per message")
    ap.add_argument("--bandwidth", type=float, default=12.5e9, help="beta, bytes/s per process")
    ap.add_argument("--box-test", type=float, default=1e-9, help="s, seconds per box test")
    ap.add_argument("--rebuild-every", type=float, default=10, help="r, steps per list rebuild")
    args = ap.parse_args(argv)
    cal = calibrate(json.load(open(args.bench)))
    alpha, beta, s, r = args.latency, args.bandwidth, args.box_test, args.rebuild_every
    print(f"calibration (drop3d, {cal['n1']} particles, medians of {cal['rounds']} round(s)): "
          f"c = {cal['c']:.3g} s per particle-step (range {cal['spread']['c'][0]:.3g}-"
          f"{cal['spread']['c'][1]:.3g}; 1 process alone {cal['t1']:.3f} CPU s/step, "
          f"{cal['k']:.1f} neighbours); a <= {cal['a']:.2f} (range "
          f"{cal['spread']['a'][0]:.2f}-{cal['spread']['a'][1]:.2f}); 2 processes "
          f"{cal['t2']:.3f} CPU s/step, {cal['comm2']:.3f} s in MPI calls; halos "
          f"{cal['h2']:.0f} per process -> w = {cal['w']:.2f} spacings; "
          f"b = {cal['b']:.0f} bytes per halo per step in m = {cal['m']:.0f} calls; imbalance "
          f"{cal['imbalance']:.3f}; load averages {cal['load']}")
    print(f"network: alpha = {alpha:g} s, beta = {beta:g} B/s; halo plans: s = {s:g} s per "
          f"box test, a rebuild every {r:g} steps")

    def rows(title, cases, weak):
        print(f"\n{title}\n")
        print("| P | n per process | halos / n | pair work s | exchanges s | halo plans s "
              "| s per step | efficiency |")
        print("|---|---|---|---|---|---|---|---|")
        base = None
        for P, n in cases:
            work, net, plan = step_time(n, P, cal, alpha, beta, s, r)
            t = work + net + plan
            if base is None:
                base = (P, n, t)
            # weak: the first row's time over this one's; strong: the
            # speed-up over the first row per process added
            eff = base[2] / t if weak else base[2] * base[0] / (t * P)
            h = halos(n, P, cal["w"]) / n if P > 1 else 0.0
            print(f"| {P:g} | {n:.3g} | {h:.3f} | {work:.3g} | {net:.3g} | {plan:.3g} | "
                  f"{t:.3g} | {100 * eff:.1f}% |")

    Ps = [1, 2, 8, 64, 512, 4096, 10000]
    rows("Weak scaling, 1e6 particles per process (3D)", [(P, 1e6) for P in Ps], True)
    rows("Weak scaling, 1e5 particles per process (3D)", [(P, 1e5) for P in Ps], True)
    rows("Strong scaling, 1e8 particles (3D)", [(P, 1e8 / P) for P in Ps], False)
    rows("Strong scaling, 1e10 particles (3D), from 1e3 processes",
         [(P, 1e10 / P) for P in (1000, 2000, 4096, 8000, 10000)], False)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
