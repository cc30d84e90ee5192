"""Results are never lost or silently mixed (issue 11): a folder holding a
run is refused unless --force; a restart goes to a new folder, or in place
with the superseded files moved aside; a CASE given with --restart must
describe the snapshot; a snapshot given as CASE is a restart; the plots,
summary and history of a folder describe one run; every XDMF references
only files of its folder."""
import json
import pathlib
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

import pysph_front as sph
from pysph_front import cli

from conftest import make_drop

TINY = ["--set", "particles.n=[6,6]"]


def sph_run(capsys, *args):
    """sph run in this process: (exit status, stdout, stderr)."""
    rc = cli.main(["run", *map(str, args), "--no-progress"])
    out, err = capsys.readouterr()
    return rc, out, err


def tree(folder):
    """{relative path: (bytes, mtime_ns)} of every file under folder."""
    folder = pathlib.Path(folder)
    return {str(p.relative_to(folder)): (p.read_bytes(), p.stat().st_mtime_ns)
            for p in sorted(folder.rglob("*")) if p.is_file()}


def snapshots(folder):
    return sorted(p.name for p in pathlib.Path(folder).glob("snapshot_*.h5"))


def xdmf_references(path):
    """The HDF5 files an XDMF index references (parsed, not grepped)."""
    refs = set()
    for item in ET.parse(path).getroot().iter("DataItem"):
        if item.get("Format") == "HDF":
            refs.add(item.text.strip().split(":")[0])
    return refs


def assert_xdmf_complete(folder):
    """Every XDMF of folder and its subfolders references only files that
    exist there, and every snapshot beside it."""
    found = 0
    for x in pathlib.Path(folder).rglob("*.xdmf"):
        refs = xdmf_references(x)
        assert refs, x
        assert refs == set(snapshots(x.parent)), (x, refs, snapshots(x.parent))
        found += 1
    return found


@pytest.fixture
def run20(tmp_path, capsys):
    """A tiny drop2d run with plots: snapshots at steps 0, 10 and 20."""
    out = tmp_path / "run"
    rc, _, err = sph_run(capsys, *TINY, "--steps", 20, "--snapshot-every", 0.1, "--out", out)
    assert rc == 0, err
    assert snapshots(out) == ["snapshot_0000000.h5", "snapshot_0000010.h5",
                              "snapshot_0000020.h5"]
    assert (out / "particles.png").exists()
    return out


def test_a_folder_holding_a_run_is_refused(run20, capsys):
    before = tree(run20)
    rc, out, err = sph_run(capsys, *TINY, "--steps", 5, "--out", run20)
    assert rc == 2, err
    assert "already holds a run" in err and "--force" in err and "--restart" in err, err
    assert "Traceback" not in err and out == ""
    assert tree(run20) == before


@pytest.mark.parametrize("marker", ["summary.json", "history.csv", "drop2d.xdmf",
                                    "snapshot_0000000.h5", "particles.png", "shock_tube.png"])
def test_any_file_of_a_run_marks_the_folder(tmp_path, capsys, marker):
    out = tmp_path / "old"
    out.mkdir()
    (out / marker).write_text("from an earlier run")
    rc, _, err = sph_run(capsys, *TINY, "--steps", 2, "--out", out, "--no-plots")
    assert rc == 2 and marker in err, err
    assert [p.name for p in out.iterdir()] == [marker]
    assert (out / marker).read_text() == "from an earlier run"


def test_force_replaces_only_the_runs_files(run20, capsys):
    (run20 / "notes.txt").write_text("mine")
    (run20 / "screenshot.png").write_text("mine too")          # not a plot the run made
    (run20 / "restart_0000010").mkdir()
    (run20 / "restart_0000010" / "summary.json").write_text("{}")
    rc, _, err = sph_run(capsys, *TINY, "--steps", 10, "--snapshot-every", 0, "--out", run20,
                         "--no-plots", "--force")
    assert rc == 0, err
    assert snapshots(run20) == ["snapshot_0000000.h5", "snapshot_0000010.h5"]
    # no stale plot beside the new summary (--no-plots drew none)
    assert not any(run20.glob("particles.png")) and not (run20 / "history.png").exists()
    assert (run20 / "notes.txt").read_text() == "mine"
    assert (run20 / "screenshot.png").read_text() == "mine too"
    assert (run20 / "restart_0000010" / "summary.json").read_text() == "{}"
    s = json.loads((run20 / "summary.json").read_text())
    assert s["step"] == 10 and s["outputs"]["files"] == ["drop2d.xdmf", "summary.json",
                                                         "history.csv"]
    steps = [int(line.split(",")[1]) for line in
             (run20 / "history.csv").read_text().splitlines()[1:]]
    assert steps[0] == 0 and steps[-1] == 10
    assert assert_xdmf_complete(run20) == 1


def test_python_api_refuses_unless_overwrite(tmp_path):
    out = tmp_path / "api"
    with make_drop(4) as sim:
        sim.run(steps=5, snapshot_every=0, out=out, plots=False, report=False)
    # a plot the summary lists (another case's plot set) belongs to the run
    s = json.loads((out / "summary.json").read_text())
    s["outputs"]["files"].append("energy.png")
    (out / "summary.json").write_text(json.dumps(s))
    (out / "energy.png").write_text("plot")
    (out / "mine.png").write_text("not the run's")
    before = tree(out)
    with make_drop(4) as sim:
        with pytest.raises(sph.RunExistsError) as info:
            sim.run(steps=3, snapshot_every=0, out=out, plots=False, report=False)
        assert isinstance(info.value, FileExistsError) and isinstance(info.value, sph.SphError)
        assert "already holds a run" in str(info.value) and "overwrite=True" in str(info.value)
        assert "summary.json" in info.value.files and pathlib.Path(info.value.folder) == out
        assert sim.step_count == 0            # refused before running
        assert tree(out) == before
        sim.run(steps=3, snapshot_every=0, out=out, plots=False, report=False, overwrite=True)
    assert snapshots(out) == ["snapshot_0000000.h5", "snapshot_0000003.h5"]
    assert not (out / "energy.png").exists() and (out / "mine.png").read_text() == "not the run's"
    assert json.loads((out / "summary.json").read_text())["step"] == 3


def test_restart_continues_in_a_new_folder(run20, capsys):
    before = tree(run20)
    rc, _, err = sph_run(capsys, "--restart", run20 / "snapshot_0000010.h5", "--steps", 20,
                         "--snapshot-every", 0.1, "--no-plots")
    assert rc == 0, err
    new = run20 / "restart_0000010"
    assert f"in {new}/" in err
    assert {k: v for k, v in tree(run20).items() if "/" not in k} == before   # untouched
    assert snapshots(new) == ["snapshot_0000010.h5", "snapshot_0000020.h5",
                              "snapshot_0000030.h5"]
    s = json.loads((new / "summary.json").read_text())
    assert s["step"] == 30 and s["steps_run"] == 20 and s["case"] == "drop2d"
    assert s["restart"]["step"] == 10 and s["restart"]["from"].endswith("snapshot_0000010.h5")
    assert not list(new.glob("*.png"))
    # the history is complete: the earlier run's rows up to step 10, then the new ones
    rows = [line.split(",") for line in (new / "history.csv").read_text().splitlines()[1:]]
    steps = [int(r[1]) for r in rows]
    assert steps[0] == 0 and steps[-1] == 30 and steps == sorted(set(steps))
    old = [line.split(",")[:-1] for line in (run20 / "history.csv").read_text().splitlines()[1:]
           if int(line.split(",")[1]) <= 10]       # (but wall_s: the restart's clock)
    assert [r[:-1] for r in rows[:len(old)]] == old
    assert assert_xdmf_complete(run20) == 2

    # the same restart again finds its folder taken: refused, nothing touched
    before = tree(run20)
    rc, _, err = sph_run(capsys, "--restart", run20 / "snapshot_0000010.h5", "--steps", 5)
    assert rc == 2 and "restart_0000010 already holds a run" in err and "--force" in err, err
    assert tree(run20) == before
    # --out the snapshot's own folder is continuing in place: said so, refused
    rc, _, err = sph_run(capsys, "--restart", run20 / "snapshot_0000010.h5", "--steps", 5,
                         "--out", run20)
    assert rc == 2 and "--restart-in-place" in err, err
    assert tree(run20) == before


def test_restart_in_place_moves_the_superseded_files(run20, capsys):
    old = tree(run20)
    rc, _, err = sph_run(capsys, "--restart", run20 / "snapshot_0000010.h5", "--steps", 5,
                         "--snapshot-every", 0.1, "--restart-in-place", "--no-plots")
    assert rc == 0, err
    sub = run20 / "superseded_0000010"
    assert "superseded_0000010" in err
    assert snapshots(run20) == ["snapshot_0000000.h5", "snapshot_0000010.h5",
                                "snapshot_0000015.h5"]
    for kept in ("snapshot_0000000.h5", "snapshot_0000010.h5"):
        assert (run20 / kept).read_bytes() == old[kept][0]
    # moved, byte for byte: nothing of the run beyond step 10 is lost
    for moved in ("snapshot_0000020.h5", "summary.json", "history.csv", "particles.png",
                  "history.png", "profile.png"):
        assert (sub / moved).read_bytes() == old[moved][0], moved
    assert snapshots(sub) == ["snapshot_0000020.h5"]
    # the folder's plots are gone with the run they showed (--no-plots drew none)
    assert not list(run20.glob("*.png"))
    s = json.loads((run20 / "summary.json").read_text())
    assert s["step"] == 15 and s["outputs"]["superseded"] == "superseded_0000010"
    steps = [int(line.split(",")[1]) for line in
             (run20 / "history.csv").read_text().splitlines()[1:]]
    assert steps[0] == 0 and steps[-1] == 15 and 20 not in steps
    assert assert_xdmf_complete(run20) == 2

    # again from step 10, with plots: a second subfolder, the plots redrawn
    rc, _, err = sph_run(capsys, "--restart", run20 / "snapshot_0000010.h5", "--steps", 3,
                         "--restart-in-place")
    assert rc == 0, err
    sub2 = run20 / "superseded_0000010_2"
    assert snapshots(sub2) == ["snapshot_0000015.h5"] and (sub2 / "summary.json").exists()
    assert (run20 / "particles.png").exists()
    s = json.loads((run20 / "summary.json").read_text())
    assert s["step"] == 13 and "particles.png" in s["outputs"]["files"]
    assert assert_xdmf_complete(run20) == 3


def test_python_api_restarts(run20, tmp_path):
    snap = run20 / "snapshot_0000010.h5"
    with sph.Simulation.read(snap) as sim:
        with pytest.raises(ValueError, match="overwrite=True"):
            sim.run(steps=2, out=run20, restart_from=snap, overwrite=True, report=False)
        with pytest.raises(sph.RunExistsError):       # without restart_from: another run
            sim.run(steps=2, out=run20, report=False)
        assert sim.step_count == 10
        s = sim.run(steps=2, snapshot_every=0, out=tmp_path / "api", restart_from=snap,
                    plots=False, report=False)
    assert s["restart"] == {"from": str(snap), "step": 10, "time": pytest.approx(0.1)}
    assert snapshots(tmp_path / "api") == ["snapshot_0000010.h5", "snapshot_0000012.h5"]
    steps = [int(line.split(",")[1]) for line in
             (tmp_path / "api" / "history.csv").read_text().splitlines()[1:]]
    assert steps[0] == 0 and steps[-1] == 12
    with sph.Simulation.read(snap) as sim:            # out= its folder: in place
        sim.run(steps=2, snapshot_every=0, out=run20, restart_from=snap, plots=False,
                report=False)
    assert snapshots(run20) == ["snapshot_0000000.h5", "snapshot_0000010.h5",
                                "snapshot_0000012.h5"]
    assert snapshots(run20 / "superseded_0000010") == ["snapshot_0000020.h5"]
    assert assert_xdmf_complete(run20) == 2


def test_restart_flags_are_checked(run20, capsys):
    snap = run20 / "snapshot_0000010.h5"
    before = tree(run20)
    for args, words in (
            (["--restart-in-place", "--steps", 3], "--restart-in-place needs --restart"),
            (["--restart", snap, "--restart-in-place", "--out", run20.parent / "x",
              "--steps", 3], "names another"),
            ([snap, "--restart", snap, "--steps", 3], "is a snapshot")):
        rc, _, err = sph_run(capsys, *args)
        assert rc == 2 and words in err, (args, err)
    with pytest.raises(SystemExit) as info:       # argparse: one or the other
        cli.main(["run", "--restart", str(snap), "--force", "--restart-in-place"])
    assert info.value.code == 2
    assert tree(run20) == before and not (run20.parent / "x").exists()


def _case_file(tmp_path, name, old=None, new=None):
    """drop2d on a 6 x 6 block, with one line changed."""
    text = pathlib.Path(sph.find_case("drop2d")).read_text().replace("n = [20, 20]",
                                                                      "n = [6, 6]")
    if old is not None:
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    return path


def test_case_given_with_restart_must_match_the_snapshot(run20, tmp_path, capsys):
    snap = run20 / "snapshot_0000010.h5"
    before = tree(run20)
    cubic = _case_file(tmp_path, "cubic", 'name = "hyperbolic"', 'name = "cubic_spline"')
    gas = _case_file(tmp_path, "gas", 'name = "vdw"', 'name = "ideal_gas"')
    for case, words in (("drop3d", "dimension: snapshot 2, case 3"),
                        ("drop2d", "particle count: snapshot 36, case 400"),
                        (cubic, "kernel: snapshot 'hyperbolic', case 'cubic_spline'"),
                        (gas, "EOS: snapshot 'vdw', case 'ideal_gas'")):
        rc, _, err = sph_run(capsys, case, "--restart", snap, "--steps", 3)
        assert rc == 2 and "does not describe the snapshot" in err and words in err, err
        assert tree(run20) == before
    # a case that describes it is used: its name labels the continuation
    mine = _case_file(tmp_path, "mine")
    rc, _, err = sph_run(capsys, mine, "--restart", snap, "--steps", 3, "--no-plots")
    assert rc == 0, err
    s = json.loads((run20 / "restart_0000010" / "summary.json").read_text())
    assert s["case"] == "mine" and s["n"] == 36 and s["step"] == 13
    assert (run20 / "restart_0000010" / "mine.xdmf").exists()


def test_a_snapshot_of_unknown_case_is_not_relabelled(run20, tmp_path, capsys):
    lone = tmp_path / "lone"
    lone.mkdir()
    shutil.copy(run20 / "snapshot_0000010.h5", lone)
    rc, _, err = sph_run(capsys, "--restart", lone / "snapshot_0000010.h5")
    assert rc == 2 and "--steps N or --t-end T" in err, err
    assert list(lone.iterdir()) == [lone / "snapshot_0000010.h5"]
    rc, _, err = sph_run(capsys, "--restart", lone / "snapshot_0000010.h5", "--steps", 3,
                         "--no-plots")
    assert rc == 0 and "records no case" in err, err
    s = json.loads((lone / "restart_0000010" / "summary.json").read_text())
    assert s["case"] == "run" and s["step"] == 13


def test_a_snapshot_given_as_case_is_a_restart(run20, tmp_path):
    """End to end (a process of its own): never a UnicodeDecodeError."""
    copy = tmp_path / "state.dat"                  # an HDF5 file by content, not by name
    shutil.copy(run20 / "snapshot_0000020.h5", copy)
    junk = tmp_path / "junk.toml"
    junk.write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe binary")
    def sph_process(*args):
        return subprocess.run([sys.executable, "-P", "-m", "pysph_front", "run",
                               *map(str, args)], capture_output=True, text=True, timeout=120)
    r = sph_process(run20 / "snapshot_0000020.h5", "--steps", 3, "--no-plots", "--no-progress")
    assert r.returncode == 0, r.stderr
    assert "is a snapshot" in r.stderr and "--restart" in r.stderr
    assert snapshots(run20 / "restart_0000020") == ["snapshot_0000020.h5",
                                                    "snapshot_0000023.h5"]
    r = sph_process(copy, "--steps", 2, "--no-plots", "--no-progress")
    assert r.returncode == 0 and (tmp_path / "restart_0000020" / "summary.json").exists(), \
        r.stderr
    r = sph_process(junk, "--steps", 2)
    assert r.returncode == 1 and "not a case file" in r.stderr, r.stderr
    assert "Traceback" not in r.stderr and "UnicodeDecodeError" not in r.stderr
