"""pysph_front for the benchmark programs (tools/bench.py and its peers):
one place that decides which build's pysph_front is timed."""
import os
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent


def import_front(build=None, env="LIBSPH_BUILD"):
    """pysph_front: from `build` (or $env, when env is a name) when given,
    else as importable, else from ROOT/build.  Refuses a pysph_front already
    imported from elsewhere than `build` (the timings would be another
    build's)."""
    build = build or (os.environ.get(env) if env else None)
    if build:
        path = str(pathlib.Path(build).resolve())
        if "pysph_front" in sys.modules:
            have = pathlib.Path(sys.modules["pysph_front"].__file__).resolve()
            if not str(have).startswith(path + os.sep):
                raise RuntimeError(f"pysph_front is already imported from {have}, not {path}")
        sys.path.insert(0, path)
    else:
        try:
            import pysph_front  # noqa: F401
        except ImportError:
            sys.path.insert(0, str(ROOT / "build"))
    import pysph_front
    return pysph_front
