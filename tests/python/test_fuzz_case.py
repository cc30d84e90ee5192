"""The case loader's fuzz inputs (tests/fuzz/corpus/case, and every crash
the atheris target tests/fuzz/fuzz_case.py found, tests/fuzz/crashes/case)
replayed through the fuzz target's own check: only pysph_front's documented
exceptions (SphError and subclasses) may escape."""
import importlib.util
import pathlib

import pytest

from conftest import ROOT

FUZZ = ROOT / "tests" / "fuzz"
INPUTS = sorted(p for kind in ("corpus", "crashes") for p in (FUZZ / kind / "case").glob("*")
                if p.is_file())


def _target():
    spec = importlib.util.spec_from_file_location("fuzz_case", FUZZ / "fuzz_case.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_there_are_inputs():
    assert len(INPUTS) >= 5


@pytest.mark.parametrize("path", INPUTS, ids=[p.parent.parent.name[0] + ":" + p.name[:24]
                                              for p in INPUTS])
def test_replay(path, tmp_path):
    assert _target().check_one(path.read_bytes(), str(tmp_path)) in ("ran", "refused", "large")
