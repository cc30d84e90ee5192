"""The ``sph`` command (also ``python -m pysph_front``).

    sph run [CASE] [--set KEY=VALUE ...] [--out DIR] [--steps N | --t-end T]
            [--restart SNAP] [--snapshot-every T] [--no-progress] [--no-plots]
    sph list                 cases, kernels, equations of state, fields
    sph info SNAPSHOT        what a snapshot holds
    sph plot RUN_DIR         redraw a run's PNGs
    sph report [--quick] [--out DIR] [--work DIR] [--only NAME[,NAME..] ...]
                             run every validation, write DIR/README.md

Exit status: 0 done, 1 error (the message names the cause), 2 bad usage,
130 interrupted by Ctrl-C or SIGTERM (after writing a final snapshot).
"""
import argparse
import json
import pathlib
import sys


def _key_value(text):
    from .case import parse_value
    key, sep, value = text.partition("=")
    if not sep or not key.strip():
        raise argparse.ArgumentTypeError(f"expected KEY=VALUE, got '{text}'")
    return key.strip(), parse_value(value.strip())


def build_parser():
    p = argparse.ArgumentParser(
        prog="sph", description="SPH simulations of van der Waals liquid drops (libsph).")
    p.add_argument("--version", action="store_true", help="print the versions and exit")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    r = sub.add_parser("run", help="run a case (default: drop2d)",
                       description="Run a case: snapshots, XDMF, summary.json and PNGs "
                                   "go to --out (default runs/CASE).")
    r.add_argument("case", nargs="?", metavar="CASE",
                   help="case name (see `sph list`) or TOML file; default drop2d")
    r.add_argument("--set", action="append", default=[], type=_key_value, metavar="KEY=VALUE",
                   help="override a case key: TABLE.KEY=VALUE or KEY=VALUE (repeatable)")
    r.add_argument("--out", metavar="DIR", help="output folder")
    g = r.add_mutually_exclusive_group()
    g.add_argument("--steps", type=int, metavar="N", help="run N steps")
    g.add_argument("--t-end", type=float, metavar="T", help="run until time T")
    r.add_argument("--restart", metavar="SNAP",
                   help="continue from a snapshot (outputs go to its folder unless --out)")
    r.add_argument("--snapshot-every", type=float, metavar="T",
                   help="simulation time between snapshots (0: first and last only)")
    r.add_argument("--no-progress", action="store_true", help="no progress bar")
    r.add_argument("--no-plots", action="store_true", help="no PNG plots")
    sub.add_parser("list", help="list cases, kernels, equations of state and fields")
    i = sub.add_parser("info", help="describe a snapshot")
    i.add_argument("snapshot", metavar="SNAPSHOT")
    pl = sub.add_parser("plot", help="redraw the PNGs of a run folder")
    pl.add_argument("run_dir", metavar="RUN_DIR")
    rp = sub.add_parser("report", help="run the validations and write the report",
                        description="Run every validation (pysph_front.validation) and write "
                                    "OUT/README.md: one table of the measured values against "
                                    "the laws and the paper's claims, the figures (PNG), the "
                                    "run times.  Run outputs go to --work.")
    rp.add_argument("--quick", action="store_true",
                    help="small drops and short runs: a few minutes in all")
    rp.add_argument("--out", default="report", metavar="DIR",
                    help="report folder (default report)")
    rp.add_argument("--work", metavar="DIR",
                    help="folder for the validations' runs (default runs/report)")
    rp.add_argument("--only", action="append", metavar="NAME[,NAME..]",
                    help="run only these validations (repeatable or comma-separated; see "
                         "pysph_front/validation) and update the report of the same mode "
                         "in --out: the other sections are kept")
    return p


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    from .errors import SphError
    if args.version:
        import pysph_front
        print(f"sph (pysph_front) {pysph_front.__version__}")
        return 0
    if args.command is None:
        parser.print_help()
        return 2
    try:
        return COMMANDS[args.command](args)
    except SphError as exc:
        print(f"sph: error: {exc}", file=sys.stderr)
        return 1
    except OSError as exc:   # writing history.csv, summary.json, plots: disk full, ...
        print(f"sph: error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("sph: aborted", file=sys.stderr)
        return 130


def cmd_run(args):
    from .case import read_case
    from .case_build import lib_keys, load_case, run_settings
    from .simulation import Simulation
    overrides = dict(args.set)
    if args.restart:
        sim = Simulation.read(args.restart)
        try:
            case = read_case(args.case or _case_of_run(pathlib.Path(args.restart).parent))
            keys = lib_keys(sim.dim, sim.kernel, sim.eos)
            case.validate(keys)
            params, options, _ = keys
            for key, value in overrides.items():
                table, k = case.override(key, value, keys)
                if k in params or k in options:
                    sim.set(**{k: value})
                elif table not in ("run", "output"):
                    from .errors import STATUS, CaseError
                    raise CaseError(STATUS["SPH_ERR_STATE"],
                                    f"override {key}: [{table}] cannot change on a restart "
                                    "(the snapshot holds the particles and set-up)")
        except BaseException:
            sim.close()
            raise
        sim.case = case
        out = args.out or str(pathlib.Path(args.restart).parent)
    else:
        sim = load_case(args.case, **overrides)
        out = args.out or run_settings(sim.case)["out"]
    settings = run_settings(sim.case)
    if args.steps is not None:
        t_end, steps = None, args.steps
    elif args.t_end is not None:
        t_end, steps = args.t_end, None
    else:
        t_end, steps = settings["t_end"], settings["steps"]
    every = settings["snapshot_every"] if args.snapshot_every is None else args.snapshot_every
    with sim:
        s = sim.run(t_end=t_end, steps=steps, snapshot_every=every, out=out,
                    progress=not args.no_progress,
                    plots=settings["plots"] and not args.no_plots,
                    restart=bool(args.restart))
    if s["status"] == "interrupted":
        print(f"sph: interrupted; final snapshot {out}/{s['outputs']['snapshots'][-1]}",
              file=sys.stderr)
        return 130
    return 0


def _case_of_run(folder):
    """The case a run folder came from (its summary.json), if still known."""
    from .case import list_cases
    try:
        name = json.loads((folder / "summary.json").read_text())["case"]
    except (OSError, ValueError, KeyError):
        return None
    return name if name in list_cases() else None


def cmd_list(args):
    from . import tables
    from .case import list_cases, read_case
    print("cases (sph run NAME):")
    for name, path in list_cases().items():
        try:
            desc = read_case(path).root.get("description", "")
        except Exception as exc:  # a broken case file should not hide the others
            desc = f"(unreadable: {exc})"
        print(f"  {name:18s} {desc}  [{path}]")
    print("kernels ([kernel] name):")
    for k in tables.kernels():
        info = tables.kernel_info(k)
        print(f"  {k:18s} {info['description']} (support {info['support']:g} h)")
    print("equations of state ([eos] name):")
    for e in tables.eos_names():
        info = tables.eos_info(e)
        params = ", ".join(f"{p} = {v['default']:g}" for p, v in info["params"].items())
        print(f"  {e:18s} {info['description']} ({params})")
    print("fields (Simulation.field):")
    for f in tables.field_names():
        info = tables.field_info(f)
        comps = "vector" if info["components"] == 0 else f"{info['components']} value(s)"
        print(f"  {f:18s} {info['description']} [{info['units']}, {comps}]")
    return 0


def cmd_info(args):
    import numpy as np
    from .simulation import Simulation
    from .tables import field_names
    with Simulation.read(args.snapshot) as sim:
        print(f"{args.snapshot}: {sim.dim}D, {sim.n} particles, t = {sim.time:.6g}, "
              f"step {sim.step_count}, dt = {sim.dt:.4g}")
        print(f"  kernel {sim.kernel}, EOS {sim.eos}")
        params = sim.params()
        print("  parameters: " + ", ".join(
            f"{k} = {v:g}" if isinstance(v, float) else f"{k} = {v}" for k, v in params.items()))
        d = sim.diagnostics()
        print(f"  energy: kinetic {d['kinetic']:.6g}, internal {d['internal']:.6g}, "
              f"total {d['total']:.6g}; mean T {d['mean_temperature']:.4g}, "
              f"max speed {d['max_speed']:.4g}")
        print("  fields (min / mean / max):")
        for name in field_names():
            a = np.asarray(sim.field(name), dtype=float)
            if a.size:
                print(f"    {name:18s} {a.min():.4g} / {a.mean():.4g} / {a.max():.4g}"
                      + (f"  shape {a.shape}" if a.ndim > 1 else ""))
    return 0


def cmd_plot(args):
    from .history import History
    from .plots import plot_state
    from .simulation import Simulation
    from .snapshots import list_snapshots
    from .summary import drop_report
    folder = pathlib.Path(args.run_dir)
    snaps = list_snapshots(folder)
    if not snaps:
        from .errors import STATUS, SnapshotIOError
        raise SnapshotIOError(STATUS["SPH_ERR_IO"], f"no snapshot_*.h5 in {folder}")
    summary = {}
    if (folder / "summary.json").exists():
        summary = json.loads((folder / "summary.json").read_text())
    history = History.read(folder / "history.csv") if (folder / "history.csv").exists() \
        else History()
    with Simulation.read(snaps[-1][1]) as sim:
        if "drop" not in summary:
            summary.update(drop_report(sim))
        summary.setdefault("case", folder.name)
        names = plot_state(folder, sim, history, summary)
    for n in names:
        print(folder / n)
    return 0


def cmd_report(args):
    from .report import UnknownValidation, main as report_main
    try:
        return report_main("quick" if args.quick else "full", args.out, args.work, args.only)
    except UnknownValidation as exc:
        print(f"sph: error: {exc}", file=sys.stderr)
        return 2


COMMANDS = {"run": cmd_run, "list": cmd_list, "info": cmd_info, "plot": cmd_plot,
            "report": cmd_report}
