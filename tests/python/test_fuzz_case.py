"""The case loader's fuzz inputs (tests/fuzz/corpus/case, and every crash
the atheris target tests/fuzz/fuzz_case.py found, tests/fuzz/crashes/case)
replayed through the fuzz target's own check: only pysph_front's documented
exceptions (SphError and subclasses) may escape."""
import pytest

from conftest import fuzz_inputs, fuzz_target

INPUTS = fuzz_inputs("case")


def test_there_are_inputs():
    assert len(INPUTS) >= 5


@pytest.mark.parametrize("path", INPUTS, ids=[p.parent.parent.name[0] + ":" + p.name[:24]
                                              for p in INPUTS])
def test_replay(path, tmp_path):
    outcome = fuzz_target("fuzz_case").check_one(path.read_bytes(), str(tmp_path))
    assert outcome in ("ran", "refused", "large")
