#!/usr/bin/env python3
"""atheris target: the TOML case loader (pysph_front.read_case, Case.validate,
load_case) on fuzzed text.

    PYTHONPATH=build-rel .venv-fuzz/bin/python -P tests/fuzz/fuzz_case.py [libFuzzer args] CORPUS...

(tools/fuzz.sh case does this.)  The fuzzed bytes are decoded as UTF-8
(undecodable bytes replaced) and written to a case file, which is read,
validated and built into a Simulation (at most MAX_PARTICLES particles are
built: the block/ball size is estimated first; a larger case is only
validated), then init and one step.  The only exceptions that may escape
are the documented ones: pysph_front.SphError and its subclasses
(CaseError and its four subclasses for the file itself, ParameterError,
ParticleError, UnstableError, ... for what libsph refuses).  Anything else
- a TypeError, KeyError, OverflowError, a numpy error - is a bug and
crashes the fuzzer.

Without atheris, ``check_one(data)`` is the same check: the pytest
tests/python/test_fuzz_case.py replays tests/fuzz/corpus/case and
tests/fuzz/crashes/case through it.
"""
import math
import os
import sys
import tempfile

MAX_PARTICLES = 20000


def _estimate(case):
    """A rough particle count of a validated case's [particles] (None: not
    estimable, e.g. non-numeric values; the loader reports those)."""
    p = case.tables.get("particles", {})
    dim = case.get("domain", "dim", 2)
    try:
        dx = float(p.get("dx", 1.0))
        shape = p.get("shape", "block")
        if shape == "block":
            n = p.get("n", [1])
            return math.prod(max(int(k), 0) for k in n) if n else 0
        r = float(p.get("radius", 1.0))
        if not (dx > 0) or not math.isfinite(r / dx):
            return None
        count = (2 * abs(r) / dx + 1) ** max(1, min(int(dim), 3))
        return 2 * count if shape == "two_drops" else count
    except (TypeError, ValueError, OverflowError, ZeroDivisionError):
        return None


def check_one(data, folder=None):
    """Load one fuzzed case file; raise only SphError subclasses."""
    import pysph_front as sph
    from pysph_front.cases import case as casemod
    from pysph_front.core.keys import lib_keys

    text = data.decode("utf-8", errors="replace")
    own = folder is None
    folder = folder or tempfile.mkdtemp(prefix="sph_fuzz_case_")
    path = os.path.join(folder, "fuzzed.toml")
    try:
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        try:
            case = casemod.read_case(path)
            dim, kernel, eos = (case.unchecked(t, k, d) for t, k, d in (
                ("domain", "dim", 2), ("kernel", "name", "hyperbolic"), ("eos", "name", "vdw")))
            if not isinstance(dim, int) or isinstance(dim, bool) or not 1 <= dim <= 3:
                dim = 2      # load_case reports the bad dim itself below
            if not isinstance(kernel, str) or kernel not in sph.kernels():
                kernel = "hyperbolic"
            if not isinstance(eos, str) or eos not in sph.eos_names():
                eos = "vdw"
            case.validate(lib_keys(dim, kernel, eos))
            est = _estimate(case)
            if est is not None and est > MAX_PARTICLES:
                return "large"
            with sph.load_case(path) as sim:
                sim.init()
                sim.step(1)
        except sph.SphError:
            return "refused"
        return "ran"
    finally:
        try:
            os.unlink(path)
        except OSError:
            pass
        if own:
            os.rmdir(folder)


def main():
    import atheris
    with atheris.instrument_imports():
        import pysph_front  # noqa: F401  (instrumented: coverage of the loader)
        import pysph_front.cases.case  # noqa: F401
        import pysph_front.cases.particles  # noqa: F401
        import pysph_front.cases.schema  # noqa: F401
        import pysph_front.cases.shapes  # noqa: F401
        import pysph_front.cases.lattice  # noqa: F401
        import pysph_front.cases.velocity  # noqa: F401
        import pysph_front.core.keys  # noqa: F401
        import pysph_front.run.load  # noqa: F401
    folder = tempfile.mkdtemp(prefix="sph_fuzz_case_")
    atheris.Setup(sys.argv, lambda data: check_one(data, folder))
    atheris.Fuzz()


if __name__ == "__main__":
    main()
