#!/usr/bin/env python3
"""tools/bench_peer_pysph.py - libsph against PySPH on PySPH's own elliptical_drop
(the `--peer pysph` part of tools/bench.py; a program, never a test).

    python3 tools/bench_peer_pysph.py [--threads 1,2] [--steps S] [--repeats R]
                                      [--json FILE] [--build DIR] [--nx 40]
                                      [--libsph-set KEY=VALUE ...] [--pysph-arg=ARG ...]

Installs PySPH into a private virtual environment (build-bench/pysph-venv,
git-ignored) when it is not importable there, runs PySPH's own example
``pysph.examples.elliptical_drop`` and libsph's case ``elliptical_drop`` at
the same N, kernel and number of steps and the same thread count, and prints
ms/step, us/particle-step, force evaluations per step and the ratio
PySPH/libsph, per step and per force evaluation.  Absolute times on a shared
machine are noisy: compare ratios measured in one run.

Install recipe (ensure_pysph; worked 2026-12 on Debian 12, CPython 3.11.7)
----------------------------------------------------------------------------
    Debian packages: build-essential (gcc, g++: PySPH also compiles its
    generated Cython/C++ at run time), python3-dev, python3-venv
    python3 -m venv build-bench/pysph-venv
    build-bench/pysph-venv/bin/pip install --upgrade pip setuptools wheel
    build-bench/pysph-venv/bin/pip install pysph==1.0b2
It builds PySPH (and compyle, cyarray) from their sdists (no wheels on
PyPI) with the newest build dependencies; no pins were needed: it resolved Cython 3.3.2, numpy 2.4.6,
compyle 0.9.1, cyarray 1.2, mako 1.4.3, setuptools 84.2.1 (pip 26.3), and
took 3 min 24 s wall on 2 shared cores (the issue's estimate: ~7 min).
Should a newer dependency break the build, the second attempt pins exactly
that known-good set (KNOWN_GOOD, passed as a pip constraints file, which pip
also applies to the isolated build environment).  The install log is
build-bench/pysph-install.log.

PySPH's example (pysph 1.0b2, pysph/examples/elliptical_drop.py), defaults
----------------------------------------------------------------------------
    dx = 1/nx = 0.025 (--nx 40), hdx = 1.3 (h = 0.0325), a square lattice
    mgrid[-1.05:1.05:dx]^2 cut to r <= 1: N = 5025 fluid particles (the same
    lattice and count as libsph's case), m = rho0 dx^2, rho = rho0 = 1,
    u = (-100 x, 100 y); kernel Gaussian(dim=2) (support 3h); NNPS
    LinkedListNNPS (no neighbour cache); scheme WCSPHScheme(rho0 = 1,
    c0 = 1400, gamma = 7, alpha = 0.1, beta = 0); integrator EPECIntegrator
    with WCSPHStep; adaptive time step (cfl 0.3, n_damp 50, start dt =
    0.25 hdx dx / (141 + c0) = 5.3e-6), tf = 0.0076.  Equations: Group 0
    TaitEOS (per particle); Group 1, one neighbour loop: ContinuityEquation,
    MomentumEquation (pressure + Monaghan viscosity, and the dt_cfl/dt_force
    reductions of the adaptive step), XSPHCorrection(eps = 0.5).
    Application options used: --max-steps, --disable-output, -q, -d DIR,
    --openmp (with OMP_NUM_THREADS) for threads > 1; also offered: --nx,
    --kernel, --cache-nnps, --nnps, --timestep, --no-adaptive-timestep,
    --omp-schedule (default dynamic,64), --scheme {wcsph,iisph},
    --summation-density, --alpha (pass them with --pysph-arg=...).

Work per step, PySPH's example against libsph's case
----------------------------------------------------------------------------
  * EPEC: two force evaluations per step (evaluate, predict, evaluate,
    correct; measured from PySPH's profile: acceleration_eval calls per
    step), each with an NNPS update; plus one initial evaluation per run
    (cancelled by the timing below).  libsph's case uses leapfrog (KDK): one
    evaluation per step (`integrator = "midpoint"` gives two).
  * Both: XSPH with eps 0.5 (PySPH in its force loop; libsph in its density
    pass, see below).
  * PySPH: adaptive dt (two reductions per evaluation, Python-level time
    step control); libsph's case: fixed dt = 6.08e-6.
  * Both: continuity density (no summation), Tait EOS, Monaghan viscosity
    alpha 0.1, Gaussian kernel, no boundaries, no gravity.
  * libsph, not PySPH: an energy equation (de/dt, the p dV work and T),
    the velocity gradient (stress, zero here: eta = 0), neighbour counts
    and the closest pair, blow-up checks of every particle (four per
    leapfrog step), a spatial re-sort every 16 steps.
  * Loops: PySPH gathers (each unordered pair visited twice, i<-j and
    j<-i, in one fused loop per evaluation); libsph visits each unordered
    pair once per pass and applies it to both particles.  This case is
    inviscid (eta = zeta = 0), so libsph runs two passes per evaluation
    (neighbours, counts, continuity and XSPH; forces and energy) instead of
    its general three (the velocity-gradient pass is skipped).
  * Compilers: PySPH's generated code g++ -O3 (its own flags); libsph as
    the chosen meson build was configured (the project default: -O3 -g).

Timing
----------------------------------------------------------------------------
PySPH: its start-up (imports, particle creation) and its one-time code
generation and compilation (cached in PySPH's ~/.pysph, here
build-bench/pysph-work/home, by running PySPH with HOME pointing there) are
not counted.  One untimed warm-up run per OpenMP setting fills the cache;
then each repeat runs the example twice, with --max-steps s1 and s1 + steps,
and takes the difference of PySPH's own "Run took" time (the wall time of
Solver.solve, written to the run's .info file as cpu_time) divided by the
difference of the steps.  Solver.solve excludes set-up and compilation; the
difference also cancels what solve does once (the initial acceleration
evaluation of EPEC, the first output and NNPS build), so what is left is the
whole cost of a step as PySPH runs it (compiled loops, NNPS updates and its
Python-level integrator and time-step control).  The profile PySPH writes
(profile_info.csv) gives the step count (Integrator.stage1 calls) and the
force evaluations per step (acceleration_eval calls) of each run, so both
are measured, not assumed.  Alongside the wall time, "cpu ms/step" is the
CPU time (user + sys, all threads) per step, from the same difference of
the child's rusage: at 1 thread it is less disturbed by other load on a
shared machine than the wall time (at T threads it adds the threads and
their OpenMP spin-waiting, so only the wall time compares there).
libsph: in this process, per repeat a fresh Simulation from the case, init,
two warm-up steps, then sim.step(steps) timed with perf_counter.
run() alternates the repeats of the two codes (PySPH pair, libsph, PySPH
pair, ...), so that a change of a shared machine's load hits both.
Both: median over repeats; threads = 1: PySPH without --openmp, libsph
threads = 1; threads = T > 1: PySPH --openmp with OMP_NUM_THREADS = T,
libsph threads = T; OPENBLAS/MKL/NUMEXPR/VECLIB threads = 1 for both.
"""
import argparse
import csv
import json
import os
import pathlib
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))       # bench_front, also under python -P
from bench_front import import_front  # noqa: E402
VENV = ROOT / "build-bench" / "pysph-venv"
WORK = ROOT / "build-bench" / "pysph-work"          # HOME (compile cache) and run dirs
INSTALL_LOG = ROOT / "build-bench" / "pysph-install.log"
PYSPH_SPEC = "pysph==1.0b2"
EXAMPLE = "pysph.examples.elliptical_drop"
# the versions of the install that worked (second attempt's constraints)
KNOWN_GOOD = ["pysph==1.0b2", "Cython==3.3.2", "numpy==2.4.6", "compyle==0.9.1",
              "cyarray==1.2", "mako==1.4.3", "MarkupSafe==3.0.4", "pytools==2026.1.1",
              "Beaker==1.14.1", "platformdirs==4.14.10", "siphash24==1.9",
              "typing-extensions==4.16.0", "setuptools==84.2.1", "wheel==0.48.0"]
FAIR_ENV = {"OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
            "NUMEXPR_NUM_THREADS": "1", "VECLIB_MAXIMUM_THREADS": "1"}
for _k, _v in FAIR_ENV.items():          # before numpy is imported here
    os.environ.setdefault(_k, _v)

# libsph's case at nx = 40 (cases/elliptical_drop.toml): dt 0.0076 / 1250
CASE = "elliptical_drop"
CASE_NX = 40
CASE_DT = 6.08e-6
LIBSPH_EVALS = {"leapfrog": 1, "midpoint": 2}


def log(msg):
    print(f"[bench_peer_pysph] {msg}", file=sys.stderr, flush=True)


# ---- PySPH: install -------------------------------------------------------

def venv_python(venv=VENV):
    return pathlib.Path(venv) / "bin" / "python"


def _importable(python):
    if not pathlib.Path(python).exists():
        return False
    probe = f"import pysph, pysph.solver.application, {EXAMPLE}"
    r = subprocess.run([str(python), "-c", probe], capture_output=True,
                       env=_pysph_env(1), cwd=tempfile.gettempdir())
    return r.returncode == 0


def _pip(python, args, logf):
    cmd = [str(python), "-m", "pip", *args]
    log("$ " + " ".join(cmd))
    logf.write("$ " + " ".join(cmd) + "\n")
    logf.flush()
    with subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          cwd=tempfile.gettempdir()) as proc:
        for line in proc.stdout:
            logf.write(line)
            logf.flush()
            print("  pip: " + line.rstrip(), file=sys.stderr, flush=True)
    return proc.returncode


def ensure_pysph(venv=VENV, spec=PYSPH_SPEC):
    """The python of a virtual environment in which PySPH's elliptical_drop
    example imports: `venv` as it is when it does, else created (if missing)
    and PySPH pip-installed into it (the recipe in the module docstring,
    several minutes: it builds from source).  Progress goes to stderr, pip's
    output also to build-bench/pysph-install.log."""
    venv = pathlib.Path(venv)
    python = venv_python(venv)
    if _importable(python):
        return python
    missing = [t for t in ("cc", "c++") if shutil.which(t) is None]
    if missing:
        raise RuntimeError(f"PySPH needs a C and a C++ compiler ({', '.join(missing)} missing): "
                           "apt-get install build-essential python3-dev")
    if not python.exists():
        log(f"creating the virtual environment {venv}")
        venv.parent.mkdir(parents=True, exist_ok=True)
        r = subprocess.run([sys.executable, "-m", "venv", str(venv)])
        if r.returncode != 0 or not python.exists():
            raise RuntimeError(f"python3 -m venv {venv} failed (Debian: apt-get install "
                               "python3-venv)")
    t0 = time.monotonic()
    INSTALL_LOG.parent.mkdir(parents=True, exist_ok=True)
    log(f"installing {spec} into {venv} (builds from source, several minutes; "
        f"log {INSTALL_LOG})")
    with open(INSTALL_LOG, "a") as logf:
        logf.write(f"\n==== {time.strftime('%Y-%m-%d %H:%M:%S')} ensure_pysph\n")
        _pip(python, ["install", "--upgrade", "pip", "setuptools", "wheel"], logf)
        if _pip(python, ["install", spec], logf) == 0 and _importable(python):
            log(f"PySPH installed in {time.monotonic() - t0:.0f} s")
            return python
        log("plain install failed; retrying with the known-good versions pinned")
        constraints = venv / "known-good-constraints.txt"
        constraints.write_text("\n".join(KNOWN_GOOD) + "\n")
        env_note = f"PIP_CONSTRAINT={constraints}"
        logf.write(env_note + "\n")
        os.environ["PIP_CONSTRAINT"] = str(constraints)     # also the build env's
        try:
            rc = _pip(python, ["install", "-c", str(constraints), spec], logf)
        finally:
            del os.environ["PIP_CONSTRAINT"]
        if rc == 0 and _importable(python):
            log(f"PySPH installed (pinned) in {time.monotonic() - t0:.0f} s")
            return python
    raise RuntimeError(f"installing {spec} failed: see {INSTALL_LOG}")


# ---- PySPH: runs ----------------------------------------------------------

def _pysph_env(threads):
    env = dict(os.environ)
    env.update(FAIR_ENV)
    env["OMP_NUM_THREADS"] = str(threads)
    home = WORK / "home"              # PySPH's compile cache: HOME/.pysph, HOME/.compyle
    home.mkdir(parents=True, exist_ok=True)
    env["HOME"] = str(home)
    env.pop("PYTHONPATH", None)
    env["MPLBACKEND"] = "Agg"
    return env


def _read_profile(path):
    """{function: (calls, seconds)} of PySPH's profile_info.csv."""
    out = {}
    if path.exists():
        with open(path) as f:
            for row in csv.DictReader(f):
                out[row["function"]] = (int(row["calls"]), float(row["time"]))
    return out


def _block(text, title):
    m = re.search(re.escape(title) + r"\s*\n-+\n(.*?)\n-+", text, re.S)
    return " ".join(m.group(1).split()) if m else None


def run_pysph(python, threads, max_steps, nx=CASE_NX, extra=(), keep=False):
    """One run of PySPH's example: dict with the wall times, N, the
    profile's step and evaluation counts, kernel, integrator, equations."""
    out = WORK / "runs" / f"t{threads}_s{max_steps}"
    shutil.rmtree(out, ignore_errors=True)          # its log is appended to
    cmd = [str(python), "-m", EXAMPLE, "--max-steps", str(max_steps), "--disable-output",
           "-q", "-d", str(out), "--nx", str(nx), *extra]
    if threads > 1:
        cmd.append("--openmp")
    ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True, env=_pysph_env(threads),
                       cwd=tempfile.gettempdir())
    wall = time.perf_counter() - t0
    ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (ru1.ru_utime - ru0.ru_utime) + (ru1.ru_stime - ru0.ru_stime)
    if r.returncode != 0:
        raise RuntimeError(f"PySPH run failed ({' '.join(cmd)}):\n{r.stdout[-2000:]}"
                           f"\n{r.stderr[-4000:]}")
    info = json.loads((out / "elliptical_drop.info").read_text())
    text = (out / "elliptical_drop.log").read_text()
    prof = _read_profile(out / "profile_info.csv")
    m = re.search(r"Elliptical drop :: (\d+) particles", r.stdout) or \
        re.search(r"fluid: (\d+)", text)
    evals = sum(c for k, (c, _) in prof.items() if re.fullmatch(r"acceleration_eval_\d+", k))
    steps = prof.get("Integrator.stage1", (max_steps, 0))[0]
    eqs = re.findall(r"(\w+)\(dest='fluid'", _block(text, "Using equations:") or "")
    res = dict(run_s=float(info["cpu_time"]), process_s=wall, process_cpu_s=cpu, n=int(m.group(1)) if m else None,
               steps=steps, evaluations=evals,
               initial=prof.get("Integrator.initial_acceleration", (0, 0))[0],
               kernel=_block(text, "Using kernel:"), integrator=_block(text, "Using integrator:"),
               nnps=_block(text, "Using nnps:"), equations=eqs,
               compiled="Compiling code at" in text)
    xsph = re.search(r"XSPHCorrection\([^)]*eps=([0-9.eE+-]+)", text)
    res["xsph_eps"] = float(xsph.group(1)) if xsph else None
    if not keep:
        shutil.rmtree(out, ignore_errors=True)
    return res


def pysph_warmup(python, threads, nx=CASE_NX, extra=()):
    """One untimed 1-step run: fills PySPH's compile cache for this OpenMP
    setting (code generation and compilation, ~15 s, on the first use)."""
    log(f"PySPH, {threads} thread(s): warm-up run (code generation and compilation "
        "on the first use)")
    warm = run_pysph(python, threads, 1, nx, extra)
    if warm["compiled"]:
        log(f"  compiled in ~{warm['process_s']:.0f} s (cached for the next runs)")
    return warm


def pysph_sample(python, threads, steps, s1=10, nx=CASE_NX, extra=()):
    """(seconds per step, evaluations per step, the longer run's dict): runs
    with --max-steps s1 and s1 + steps, their "Run took" difference over the
    difference of the steps they took."""
    a = run_pysph(python, threads, s1, nx, extra)
    b = run_pysph(python, threads, s1 + steps, nx, extra)
    dn = b["steps"] - a["steps"]
    if dn <= 0:
        raise RuntimeError(f"PySPH took {a['steps']} and {b['steps']} steps: --steps "
                           "too large for tf = 0.0076?")
    b["timed_steps"] = dn
    b["naive_s"] = b["run_s"] / b["steps"]
    b["cpu_s"] = (b["process_cpu_s"] - a["process_cpu_s"]) / dn
    return (b["run_s"] - a["run_s"]) / dn, (b["evaluations"] - a["evaluations"]) / dn, b


def pysph_row(threads, samples, extra=()):
    per = [t for t, _, _ in samples]
    evals = samples[-1][1]
    b = samples[-1][2]
    med = statistics.median(per)
    return dict(code="pysph", case="elliptical_drop (pysph.examples)", n=b["n"], threads=threads,
                steps=b["timed_steps"], repeats=len(per), seconds_per_step=med,
                ms_per_step=1e3 * med, us_per_particle_step=1e6 * med / b["n"],
                evaluations_per_step=evals,
                ms_per_evaluation=1e3 * med / evals if evals else None,
                spread=(max(per) - min(per)) / med if med > 0 else None,
                samples_ms=[1e3 * t for t in per],
                naive_ms_per_step=1e3 * statistics.median(x[2]["naive_s"] for x in samples),
                cpu_ms_per_step=1e3 * statistics.median(x[2]["cpu_s"] for x in samples),
                kernel=b["kernel"], integrator=b["integrator"], nnps=b["nnps"],
                equations=b["equations"], xsph=b["xsph_eps"],
                timestep="fixed" if "--no-adaptive-timestep" in extra else "adaptive (cfl 0.3)")


def time_pysph(threads, steps, repeats=3, s1=10, nx=CASE_NX, python=None, extra=()):
    """PySPH's per-step cost of its elliptical_drop example (see the module
    docstring, Timing): after a warm-up run, median over repeats of
    (t2 - t1) / (n2 - n1), t the "Run took" time of runs with --max-steps s1
    and s1 + steps, n the steps they took (from PySPH's profile).
    threads = 1: serial build, else --openmp with OMP_NUM_THREADS = threads."""
    python = python or ensure_pysph()
    pysph_warmup(python, threads, nx, extra)
    samples = []
    for k in range(repeats):
        samples.append(pysph_sample(python, threads, steps, s1, nx, extra))
        log(f"  PySPH repeat {k + 1}/{repeats}: {1e3 * samples[-1][0]:.2f} ms/step "
            f"({samples[-1][2]['timed_steps']} steps, {samples[-1][1]:g} evaluations/step)")
    return pysph_row(threads, samples, extra)


# ---- libsph ---------------------------------------------------------------

def libsph_overrides(nx=CASE_NX, sets=()):
    """load_case overrides: PySPH's resolution for nx != 40 (dx = 1/nx,
    h = 1.3 dx, m = dx^2, dt scaled with dx), then `sets` (KEY=VALUE)."""
    over = {}
    if nx != CASE_NX:
        dx = 1.0 / nx
        over.update({"particles.dx": dx, "kernel.h": 1.3 * dx, "particles.mass": dx * dx,
                     "run.dt": CASE_DT * CASE_NX / nx})
    for item in sets:
        key, _, value = item.partition("=")
        try:
            value = float(value) if "." in value or "e" in value.lower() else int(value)
        except ValueError:
            pass
        over[key] = value
    return over


def libsph_sample(sph, threads, steps, over, warmup=2):
    """(seconds per step, facts): a fresh Simulation of the case, init,
    `warmup` steps, then sim.step(steps) timed."""
    sim = sph.load_case(CASE, threads=threads, **over)
    try:
        sim.init()
        sim.step(warmup)
        c0, t0 = time.process_time(), time.perf_counter()
        sim.step(steps)
        t = (time.perf_counter() - t0) / steps
        cpu = (time.process_time() - c0) / steps
        facts = dict(cpu_s=cpu, n=sim.n, kernel=sim.kernel, integrator=sim.get("integrator"),
                     density=sim.get("density"), xsph=sim.get("xsph"), dt=sim.get("dt"),
                     h=sim.get("h"), threads=int(sim.get("threads")))
    finally:
        sim.close()
    return t, facts


def libsph_row(sph, steps, samples):
    per = [t for t, _ in samples]
    f = samples[-1][1]
    med = statistics.median(per)
    evals = LIBSPH_EVALS.get(f["integrator"])
    return dict(code="libsph", case=f"{CASE} (cases/{CASE}.toml)", n=f["n"], threads=f["threads"],
                steps=steps, repeats=len(per), seconds_per_step=med, ms_per_step=1e3 * med,
                us_per_particle_step=1e6 * med / f["n"], evaluations_per_step=evals,
                ms_per_evaluation=1e3 * med / evals if evals else None,
                spread=(max(per) - min(per)) / med if med > 0 else None,
                samples_ms=[1e3 * t for t in per],
                cpu_ms_per_step=1e3 * statistics.median(x[1]["cpu_s"] for x in samples),
                kernel=f["kernel"], integrator=f["integrator"], density=f["density"],
                xsph=f["xsph"], dt=f["dt"], h=f["h"],
                timestep="fixed" if f["dt"] > 0 else "adaptive",
                version=getattr(sph, "__version__", None),
                module=str(pathlib.Path(sph.__file__).parent))


def time_libsph(threads, steps, repeats=3, nx=CASE_NX, sets=(), build=None, warmup=2):
    """libsph's per-step cost of cases/elliptical_drop.toml: median over
    repeats of the wall time of sim.step(steps) / steps, after init and
    `warmup` steps, a fresh Simulation each repeat."""
    sph = import_front(build)
    over = libsph_overrides(nx, sets)
    samples = []
    for k in range(repeats):
        samples.append(libsph_sample(sph, threads, steps, over, warmup))
        log(f"  libsph {threads} thread(s), repeat {k + 1}/{repeats}: "
            f"{1e3 * samples[-1][0]:.3f} ms/step")
    return libsph_row(sph, steps, samples)


# ---- both -----------------------------------------------------------------

def ratio_row(p, lib):
    return dict(code="ratio", threads=p["threads"], n=lib["n"],
                per_step=p["seconds_per_step"] / lib["seconds_per_step"],
                per_particle_step=p["us_per_particle_step"] / lib["us_per_particle_step"],
                cpu_per_step=p["cpu_ms_per_step"] / lib["cpu_ms_per_step"],
                per_evaluation=(p["ms_per_evaluation"] / lib["ms_per_evaluation"]
                                if p["ms_per_evaluation"] and lib["ms_per_evaluation"] else None))


def run(threads_list=(1, 2), steps=200, repeats=3, nx=CASE_NX, sets=(), build=None,
        python=None, pysph_extra=(), s1=10):
    """Rows (dicts) for every thread count: PySPH's, libsph's, and a ratio row
    (code "ratio": PySPH / libsph per step, per particle-step and per force
    evaluation).  The repeats of the two codes alternate (PySPH pair, libsph,
    PySPH pair, ...), so that a change of the machine's load hits both."""
    python = python or ensure_pysph()
    sph = import_front(build)
    over = libsph_overrides(nx, sets)
    rows = []
    for threads in threads_list:
        pysph_warmup(python, threads, nx, pysph_extra)
        ps, ls = [], []
        for k in range(repeats):
            ps.append(pysph_sample(python, threads, steps, s1, nx, pysph_extra))
            ls.append(libsph_sample(sph, threads, steps, over))
            log(f"  {threads} thread(s), repeat {k + 1}/{repeats}: PySPH "
                f"{1e3 * ps[-1][0]:.2f} ms/step ({ps[-1][1]:g} evaluations/step), libsph "
                f"{1e3 * ls[-1][0]:.3f} ms/step")
        p, lib = pysph_row(threads, ps, pysph_extra), libsph_row(sph, steps, ls)
        if p["n"] != lib["n"]:
            log(f"WARNING: N differs: PySPH {p['n']}, libsph {lib['n']} (compare us/particle-step)")
        if "gaussian" not in str(p["kernel"]).lower() or lib["kernel"] != "gaussian":
            log(f"WARNING: kernels differ: PySPH {p['kernel']}, libsph {lib['kernel']}")
        rows += [p, lib, ratio_row(p, lib)]
    return rows


HEADER = (f"{'code':<7} {'N':>6} {'thr':>3} {'steps':>5} {'ms/step':>9} {'us/p-step':>10} "
          f"{'evals':>5} {'ms/eval':>8} {'cpu ms/step':>11} {'spread':>6}")


def format_row(r):
    if r["code"] == "ratio":
        pe = f"{r['per_evaluation']:.1f}x" if r["per_evaluation"] else "-"
        return (f"{'ratio':<7} {'':>6} {r['threads']:>3} {'':>5} {r['per_step']:>8.1f}x "
                f"{r['per_particle_step']:>9.1f}x {'':>5} {pe:>8} {r['cpu_per_step']:>10.1f}x"
                f"   PySPH / libsph")
    ev = f"{r['evaluations_per_step']:g}" if r["evaluations_per_step"] else "?"
    me = f"{r['ms_per_evaluation']:.3f}" if r["ms_per_evaluation"] else "-"
    sp = f"{100 * r['spread']:.0f}%" if r.get("spread") is not None else "-"
    return (f"{r['code']:<7} {r['n']:>6} {r['threads']:>3} {r['steps']:>5} "
            f"{r['ms_per_step']:>9.3f} {r['us_per_particle_step']:>10.3f} {ev:>5} {me:>8} "
            f"{r['cpu_ms_per_step']:>11.3f} {sp:>6}")


def describe(rows):
    p = next((r for r in rows if r["code"] == "pysph"), None)
    lib = next((r for r in rows if r["code"] == "libsph"), None)
    lines = []
    if p:
        lines.append(f"PySPH : {p['kernel']}, {p['integrator']}, {p['nnps']}, "
                     f"{' + '.join(p['equations'])}, dt {p['timestep']}")
    if lib:
        lines.append(f"libsph: {lib['kernel']}, {lib['integrator']}, density {lib['density']}, "
                     f"xsph {lib['xsph']:g}, dt {lib['dt']:g} ({lib['module']})")
    return lines


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--threads", default="1,2", help="comma-separated thread counts")
    ap.add_argument("--steps", type=int, default=200,
                    help="timed steps (both codes; PySPH: the difference of its two runs)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--json", help="write the rows as JSON to this file")
    ap.add_argument("--build", help="libsph build dir with pysph_front (default: $LIBSPH_BUILD, "
                    "an importable pysph_front, else build/)")
    ap.add_argument("--venv", default=str(VENV), help="PySPH's virtual environment")
    ap.add_argument("--nx", type=int, default=CASE_NX,
                    help="PySPH's --nx: dx = 1/nx (40: dx 0.025, N 5025), libsph matched")
    ap.add_argument("--libsph-set", nargs="*", default=[], metavar="KEY=VALUE",
                    help="extra libsph case overrides, e.g. xsph=0.5 integrator=midpoint")
    ap.add_argument("--pysph-arg", action="append", default=[], metavar="ARG",
                    help="an extra argument to PySPH's example, e.g. --pysph-arg=--cache-nnps "
                    "(repeatable)")
    args = ap.parse_args(argv)
    threads = [int(t) for t in args.threads.split(",") if t]
    if 10 + args.steps > 1100:
        ap.error("--steps: at most 1090 (PySPH's run ends at tf = 0.0076, ~1200 steps)")
    python = ensure_pysph(args.venv)
    print(f"elliptical_drop, PySPH vs libsph: {os.cpu_count()} cores, threads {threads}, "
          f"{args.steps} steps, {args.repeats} repeats (medians; a shared machine is noisy)",
          flush=True)
    rows = run(threads, args.steps, args.repeats, nx=args.nx, sets=args.libsph_set,
               build=args.build, python=python,
               pysph_extra=args.pysph_arg)
    print(HEADER, flush=True)
    for r in rows:
        print(format_row(r), flush=True)
    for line in describe(rows):
        print(line, flush=True)
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(rows, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
