"""The sph command line's fuzz inputs (tests/fuzz/corpus/cli, and every
finding of tests/fuzz/fuzz_cli.py kept in tests/fuzz/crashes/cli) replayed
through the fuzz target's own check: no exception escapes cli.main, no
traceback, exit status 0, 1, 2 or 130.  Each input runs in its own copy of
the target's scratch folder (tiny cases, a seed run)."""
import json
import shutil

import pytest

from conftest import ROOT, fuzz_inputs, fuzz_target

INPUTS = fuzz_inputs("cli")
TARGET = fuzz_target("fuzz_cli")


@pytest.fixture(scope="module")
def template(tmp_path_factory):
    return TARGET.prepare(tmp_path_factory.mktemp("fuzz_cli_template"))


def test_there_are_inputs():
    assert len(INPUTS) >= 30
    for p in INPUTS:
        assert isinstance(json.loads(p.read_text()), list), p


@pytest.mark.parametrize("path", INPUTS, ids=[p.parent.parent.name[0] + ":" + p.stem[:32]
                                              for p in INPUTS])
def test_replay(path, template, tmp_path):
    work = tmp_path / "work"
    shutil.copytree(template, work)
    result = TARGET.check_one(TARGET.argv_of(path.read_bytes()), work)
    assert result in {f"ran {rc}" for rc in TARGET.STATUSES} | \
        {"skipped outside", "skipped report", "skipped large"}, result


def test_the_check_finds_what_it_must():
    """The check itself: a traceback, an escaped exception or an odd exit
    status is a finding (so the replay above can fail)."""
    from pysph_front import cli

    def run_with(command, tmp):
        saved = dict(cli.COMMANDS)
        cli.COMMANDS["list"] = command
        try:
            return TARGET.check_one(["list"], tmp)
        finally:
            cli.COMMANDS.clear()
            cli.COMMANDS.update(saved)

    def escapes(args):
        raise KeyError("boom")

    def odd_status(args):
        return 7

    for command, words in ((escapes, "KeyError escaped main"), (odd_status, "exit status 7")):
        with pytest.raises(AssertionError, match=words):
            run_with(command, ROOT)
    assert TARGET.argv_of(b'["run", "--steps", "3"]') == ["run", "--steps", "3"]
    assert TARGET.argv_of(bytes([0, 1, 2])) == TARGET.VOCAB[:3]
    assert TARGET.check_one(["info", "/etc/passwd"], ROOT) == "skipped outside"
