#!/usr/bin/env python3
"""Fuzz target: the `sph` command line (pysph_front.cli.main) on argument
lists built from its options, values and junk.

    PYTHONPATH=build-rel .venv-fuzz/bin/python -P tests/fuzz/fuzz_cli.py [libFuzzer args] CORPUS...
    PYTHONPATH=build python3 -P tests/fuzz/fuzz_cli.py --random N [--seed S] [--out DIR]
                                                       [--crashes DIR]

(tools/fuzz.sh cli runs the first, atheris; tools/fuzz.sh --random cli the
second, which needs no atheris: N random argument lists from the
vocabulary below, each input that ends in a way not seen before - exit
status and the first words of its message - written to --out, default
build-fuzz/corpus/cli, as a new corpus file, each finding to --crashes,
default build-fuzz/crashes/cli.  Copy the ones worth keeping to
tests/fuzz/corpus/cli/ or tests/fuzz/crashes/cli/: tests/python/
test_fuzz_cli.py replays them.)

An input is a JSON list of strings (the corpus format,
tests/fuzz/corpus/cli/*.json); other bytes are read as tokens, each byte
picking a word of VOCAB or starting a piece of raw text.  ``check_one``
runs ``cli.main(argv)`` in a scratch folder made by ``prepare`` (tiny
copies of every case name, a run folder with two snapshots), with stdout
and stderr captured, and fails on what a user must never see: an exception
escaping main (argparse's SystemExit counts as its exit status), an exit
status other than 0, 1, 2 or 130, or a traceback on stderr.

The runs stay tiny: every case name finds a 6 x 6 drop; a run still going
after BUDGET seconds is sent SIGINT (so it stops as Ctrl-C stops it: a
final snapshot, exit 130); inputs that would build more than MAX_PARTICLES
particles, that name a path outside the scratch folder (absolute, "..",
"~") or run `sph report` (minutes of validations) are skipped.
"""
import contextlib
import functools
import hashlib
import importlib.util
import io
import json
import os
import pathlib
import re
import shutil
import signal
import sys
import tempfile

MAX_PARTICLES = 5000
BUDGET = 2.0
STATUSES = (0, 1, 2, 130)
SEED_RUN = "runs/seed"

#: the words argument lists are made of: commands, options, values, junk
VOCAB = [
    "run", "list", "info", "plot", "report", "--help", "-h", "--version",
    "tiny", "drop2d", "drop3d", "sod_shock", "cases/tiny.toml", "nope", "missing.toml",
    "--set", "--out", "--steps", "--t-end", "--restart", "--snapshot-every", "--no-plots",
    "--no-progress", "--progress", "--log-every", "--log-steps", "--threads", "--dry-run",
    "--force", "--restart-in-place", "--json", "--movie", "--quick", "--only",
    "auto", "bar", "log", "none", "fancy",
    "0", "1", "2", "3", "5", "-1", "-3", "0.05", "0.01", "1e-9", "1e300", "nan", "inf", "-inf",
    "", "x", "=", "--", "-", "--steps=3", "--t-end=nan", "--set=eta=2",
    "out", "out2", "runs/seed", "runs/seed/snapshot_0000000.h5",
    "runs/seed/snapshot_0000003.h5", "runs/seed/summary.json", "cases",
    "eta=2", "eta=-1", "H=0.5", "h=0", "kernel.h=3", "t_end=nan", "run.t_end=0.02",
    "steps=2", "run.steps=-2", "particles.n=[0,0]", "n=[2,2]", "n=[3]", "n=[100000,100000]",
    "output.snapshot_every=nan", "snapshot_every=0.01", "thermostat=none", "kernel=lucy",
    "kernel=nope", "eos=ideal_gas", "dim=3", "dim=7", "dt=0", "dt=-1", "threads=1",
    "etaa=1", "physics.eta=[1]", "particles.shape=ball", "radius=2", "output.plots=false",
    "description=x", "[run]", "run.=1", ".x=1", "a.b.c=1", "eta", "\u00e9t\u00e9=1",
]

_UNSAFE = re.compile(r"(^|[=\"'\[,\s])(/|~)|\.\.")


def argv_of(data):
    """An argument list from fuzzed bytes: a JSON list of strings as it is,
    anything else read byte by byte (below 224: a VOCAB word; above: the
    next up to 31 bytes as raw text)."""
    try:
        value = json.loads(data.decode("utf-8"))
        if isinstance(value, list) and all(isinstance(a, str) for a in value):
            return [a.replace("\x00", "") for a in value]
    except (UnicodeDecodeError, ValueError, RecursionError):
        pass
    argv, i = [], 0
    while i < len(data) and len(argv) < 32:
        b = data[i]
        if b < 224:
            argv.append(VOCAB[b % len(VOCAB)])
            i += 1
        else:
            n = b - 223
            argv.append(data[i + 1:i + 1 + n].decode("utf-8", "replace").replace("\x00", ""))
            i += 1 + n
    return argv


def _tiny_case(name):
    from pysph_front.cases.case import PACKAGE_CASES
    text = (PACKAGE_CASES / "drop2d.toml").read_text()
    text = text.replace("n = [20, 20]", "n = [6, 6]").replace("t_end = 150.0", "t_end = 0.05")
    text = text.replace("snapshot_every = 15.0", "snapshot_every = 0.03")
    assert "n = [6, 6]" in text and "t_end = 0.05" in text, "drop2d.toml changed: update"
    return text.replace('description = "', f'description = "{name}, tiny: ', 1)


def prepare(folder):
    """The scratch folder inputs run in: cases/NAME.toml, a tiny drop for
    every case name the package has (so no name finds a large case) and
    'tiny', and runs/seed/ with the snapshots of steps 0 and 3."""
    from pysph_front import cli
    from pysph_front.cases.case import list_cases
    folder = pathlib.Path(folder)
    (folder / "cases").mkdir(parents=True, exist_ok=True)
    for name in ["tiny", *list_cases()]:
        (folder / "cases" / f"{name}.toml").write_text(_tiny_case(name))
    with _inside(folder), contextlib.redirect_stdout(io.StringIO()), \
            contextlib.redirect_stderr(io.StringIO()) as err:
        rc = cli.main(["run", "tiny", "--steps", "3", "--out", SEED_RUN, "--snapshot-every",
                       "0", "--no-plots", "--progress", "none"])
    if rc != 0:
        raise RuntimeError(f"fuzz_cli: could not make the seed run: {err.getvalue()}")
    return folder


@contextlib.contextmanager
def _inside(folder):
    old = os.getcwd()
    os.chdir(folder)
    try:
        yield
    finally:
        os.chdir(old)


def _skip(argv):
    """Why an input is not run (None: it is)."""
    if any(_UNSAFE.search(a) for a in argv):
        return "outside"
    from pysph_front import cli
    try:
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            args = cli.build_parser().parse_args(argv)
    except SystemExit:
        return None                      # main reports the usage error itself
    if args.command == "report":
        return "report"
    if args.command == "run" and not args.restart and _particles(args) > MAX_PARTICLES:
        return "large"
    return None


def _particles(args):
    """A rough particle count of a run's case with its overrides (0 when
    it cannot be told: main reports the problem)."""
    from pysph_front import SphError, eos_names, kernels
    from pysph_front.cases.case import peek, read_case
    from pysph_front.core.keys import lib_keys
    try:
        case = read_case(args.case)
        overrides = dict(args.set)
        dim = peek(case, overrides, "domain", "dim", ("dim",), 2)[0]
        kernel = peek(case, overrides, "kernel", "name", ("kernel",), "hyperbolic")[0]
        eos = peek(case, overrides, "eos", "name", ("eos",), "vdw")[0]
        if dim not in (1, 2, 3) or kernel not in kernels() or eos not in eos_names():
            return 0                     # refused before any particle is made
        keys = lib_keys(dim, kernel, eos)
        case.validate(keys)
        for key, value in overrides.items():
            case.override(key, value, keys)
    except (SphError, TypeError, ValueError):
        return 0
    est = _fuzz_case()._estimate(case)
    return 0 if est is None else est


@functools.lru_cache(maxsize=1)
def _fuzz_case():
    """tests/fuzz/fuzz_case.py (its particle estimate), loaded by path."""
    path = pathlib.Path(__file__).resolve().with_name("fuzz_case.py")
    spec = importlib.util.spec_from_file_location("fuzz_case", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def check_one(argv, folder):
    """Run one argument list in ``folder`` (made by prepare); returns
    "ran STATUS" or "skipped WHY".  Raises AssertionError on a finding."""
    return _run(argv, folder)[0]


def _run(argv, folder):
    """(check_one's result, what sph wrote to stderr)."""
    why = _skip(argv)
    if why is not None:
        return f"skipped {why}", ""
    from pysph_front import cli
    out, err = io.StringIO(), io.StringIO()
    old_alarm = signal.signal(signal.SIGALRM, lambda *_: signal.raise_signal(signal.SIGINT))
    escaped = None
    try:
        with _inside(folder), contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            signal.setitimer(signal.ITIMER_REAL, BUDGET)
            try:
                rc = cli.main(argv)
            except SystemExit as exc:
                rc = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
            except KeyboardInterrupt:    # the budget's SIGINT after main had returned
                rc = 130
            except BaseException as exc:  # noqa: B902 - anything else is the finding
                escaped = exc
                rc = None
            finally:
                signal.setitimer(signal.ITIMER_REAL, 0)
    except KeyboardInterrupt:
        rc = 130
    finally:
        signal.signal(signal.SIGALRM, old_alarm)
    if escaped is not None:
        raise AssertionError(f"sph {argv!r}: {type(escaped).__name__} escaped main: "
                             f"{escaped}\n{err.getvalue()}") from escaped
    assert rc in STATUSES, f"sph {argv!r}: exit status {rc!r}\n{err.getvalue()}"
    assert "Traceback" not in err.getvalue(), f"sph {argv!r}: traceback\n{err.getvalue()}"
    return f"ran {rc}", err.getvalue()


def random_inputs(n, seed, out_dir, crash_dir):
    """--random: n random argument lists; an input with a new outcome goes
    to out_dir, a finding to crash_dir (named by the SHA-1 of the input,
    as libFuzzer names them).  Returns the number of findings."""
    import random
    rng = random.Random(seed)
    template = prepare(tempfile.mkdtemp(prefix="sph_fuzz_cli_"))
    seen, kept, found = set(), 0, 0
    for _ in range(n):
        argv = [rng.choice(VOCAB) for _ in range(rng.randint(0, 8))]
        if rng.random() < 0.7:
            argv.insert(0, "run")
        data = (json.dumps(argv) + "\n").encode()
        work = pathlib.Path(tempfile.mkdtemp(prefix="sph_fuzz_cli_"))
        shutil.copytree(template, work, dirs_exist_ok=True)
        try:
            result = _signature(argv, work)
        except AssertionError as exc:
            found += 1
            result, keep = None, pathlib.Path(crash_dir)
            print(f"fuzz_cli: finding: {exc}", file=sys.stderr)
        else:
            keep = pathlib.Path(out_dir) if result not in seen else None
            seen.add(result)
            kept += keep is not None
        finally:
            shutil.rmtree(work, ignore_errors=True)
        if keep is not None:
            keep.mkdir(parents=True, exist_ok=True)
            (keep / hashlib.sha1(data).hexdigest()).with_suffix(".json").write_bytes(data)
    shutil.rmtree(template, ignore_errors=True)
    print(f"fuzz_cli: {n} inputs, {len(seen)} outcomes, {kept} new in {out_dir}, "
          f"{found} findings in {crash_dir}")
    return found


def _signature(argv, folder):
    """What an input led to: the outcome and the last line of stderr (the
    error, after argparse's usage lines) with its values blanked, so that
    new kinds of messages count as new."""
    result, err = _run(argv, folder)
    last = (err.splitlines() or [""])[-1]
    return result, re.sub(r"[-+\w.]*\d[-+\w.]*|'[^']*'", "#", last)[:60]


def main():
    args = sys.argv[1:]
    if args[:1] == ["--random"]:
        n = int(args[1])
        seed = int(args[args.index("--seed") + 1]) if "--seed" in args else 1
        out = args[args.index("--out") + 1] if "--out" in args else "build-fuzz/corpus/cli"
        crashes = args[args.index("--crashes") + 1] if "--crashes" in args \
            else "build-fuzz/crashes/cli"
        sys.exit(1 if random_inputs(n, seed, out, crashes) else 0)
    import atheris
    with atheris.instrument_imports():
        import pysph_front  # noqa: F401  (instrumented: coverage of the front end)
        import pysph_front.cli  # noqa: F401
        import pysph_front.core.run_checks  # noqa: F401
        import pysph_front.cases.case  # noqa: F401
        import pysph_front.run.load  # noqa: F401
        import pysph_front.run.progress  # noqa: F401
    template = prepare(tempfile.mkdtemp(prefix="sph_fuzz_cli_"))
    work = pathlib.Path(tempfile.mkdtemp(prefix="sph_fuzz_cli_"))

    def one(data):
        shutil.rmtree(work, ignore_errors=True)
        shutil.copytree(template, work)
        check_one(argv_of(data), work)

    atheris.Setup(sys.argv, one)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
