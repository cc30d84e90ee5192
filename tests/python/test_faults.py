"""Faults in the Python front end and the sph command (issue 7): a blown-up
run writes its last good state and says where it blew up; an output folder
that cannot be made, a full disk, SIGTERM and SIGKILL lose no snapshot and
the run restarts from the last one."""
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import textwrap
import time

import pytest

import pysph_front as sph
from pysph_front.core.snapshots import list_snapshots

from conftest import make_drop

PY = [sys.executable, "-P", "-m", "pysph_front"]


def sph_cmd(*args, check=False, timeout=600):
    return subprocess.run([*PY, *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, check=check)


def test_unstable_run_writes_the_last_good_state(tmp_path):
    out = tmp_path / "blow"
    with make_drop(10, dt=0.6) as sim:
        with pytest.raises(sph.UnstableError) as info:
            sim.run(steps=200, out=out, plots=False, report=False)
        msg = str(info.value)
        assert "step " in msg and "particle " in msg and " = " in msg, msg
        good = sim.step_count
        assert f"step {good + 1} " in msg, msg
    snaps = list_snapshots(out)
    assert snaps and snaps[-1][0] == good
    with sph.Simulation.read(snaps[-1][1]) as back:
        assert back.step_count == good
        back.set(dt=0.01)          # steppable with a sensible step
        back.step(2)
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "unstable" and s["step"] == good


def test_time_step_collapse_names_particle_and_quantity():
    with make_drop(6, dt=0.0) as sim:
        sim.init()
        sim.step(2)
        sim.set(dt_min=10.0)
        with pytest.raises(sph.UnstableError) as info:
            sim.step(1)
        msg = str(info.value)
        assert "dt_min" in msg and "particle " in msg and "sets it" in msg, msg
        assert sim.step_count == 2


def test_unmakeable_output_folder_is_a_clear_error(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    with make_drop(4) as sim:
        with pytest.raises(sph.SnapshotIOError) as info:
            sim.run(steps=5, out=blocker / "run", plots=False, report=False)
        assert "a_file/run" in str(info.value)
    r = sph_cmd("run", "--steps", 5, "--out", blocker / "run", "--no-plots")
    assert r.returncode == 1, r.stderr
    assert "sph: error:" in r.stderr and "a_file/run" in r.stderr and "Traceback" not in r.stderr
    assert blocker.read_text() == "not a folder"


FULL_DISK_CHECK = textwrap.dedent("""
    import json, subprocess, sys
    import pysph_front as sph
    from pysph_front.core.snapshots import list_snapshots
    full, elsewhere = sys.argv[1], sys.argv[2]
    snaps = list_snapshots(full)
    steps = []
    for step, path in snaps:
        with sph.Simulation.read(path) as s:
            steps.append(s.step_count)
    r = subprocess.run([sys.executable, "-P", "-m", "pysph_front", "run", "--restart",
                        str(snaps[-1][1]), "--steps", "5", "--out", elsewhere, "--no-plots"],
                       capture_output=True, text=True)
    print(json.dumps({"names": [s for s, _ in snaps], "steps": steps,
                      "tmp": [p for p in __import__("os").listdir(full) if p.endswith(".tmp")],
                      "restart": r.returncode, "restart_err": r.stderr[-500:]}))
""")


@pytest.mark.skipif(shutil.which("unshare") is None, reason="no unshare(1)")
def test_full_disk_keeps_every_snapshot(tmp_path):
    """sph run on a 700 kB tmpfs (a private mount namespace: root only)."""
    full, elsewhere = tmp_path / "full", tmp_path / "elsewhere"
    full.mkdir()
    (tmp_path / "check.py").write_text(FULL_DISK_CHECK)
    script = ('mount -t tmpfs -o size=700k sph_full "$1" || { echo "MOUNT FAILED"; exit 0; }; '
              f'{" ".join(PY)} run --steps 2000 --snapshot-every 0.2 --out "$1" --no-plots '
              '--no-progress; echo "EXIT=$?"; '
              f'{sys.executable} -P "$3" "$1" "$2"')
    r = subprocess.run(["unshare", "-m", "--propagation", "private", "sh", "-c", script, "sh",
                        str(full), str(elsewhere), str(tmp_path / "check.py")],
                       capture_output=True, text=True, timeout=600)
    if "MOUNT FAILED" in r.stdout or r.returncode != 0 and "unshare" in r.stderr:
        pytest.skip(f"cannot mount a tmpfs in a private namespace: {r.stderr.strip()[:200]}")
    assert "EXIT=1" in r.stdout, (r.stdout, r.stderr)
    assert "sph: error:" in r.stderr and "No space left on device" in r.stderr, r.stderr
    assert "Traceback" not in r.stderr, r.stderr
    res = json.loads(r.stdout.strip().splitlines()[-1])
    assert len(res["names"]) >= 2 and res["names"] == res["steps"], res
    assert res["tmp"] == [], res
    assert res["restart"] == 0, res["restart_err"]


def _wait_for(path, timeout=120):
    deadline = time.time() + timeout
    while not path.exists() and time.time() < deadline:
        time.sleep(0.05)
    assert path.exists(), f"{path} never appeared"


def test_sigterm_writes_a_final_snapshot_and_restarts(tmp_path):
    out = tmp_path / "run"
    p = subprocess.Popen([*PY, "run", "--out", str(out), "--snapshot-every", "1000",
                          "--no-plots"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    _wait_for(out / "snapshot_0000000.h5")
    time.sleep(1.0)
    p.send_signal(signal.SIGTERM)
    stdout, stderr = p.communicate(timeout=120)
    assert p.returncode == 130, (stdout, stderr)
    assert "Traceback" not in stderr and "SIGTERM" in stderr, stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "interrupted" and 0 < s["step"] < 15000
    final = out / f"snapshot_{s['step']:07d}.h5"
    with sph.Simulation.read(final) as back:
        assert back.step_count == s["step"]
    r = sph_cmd("run", "--restart", final, "--steps", 5, "--no-plots")
    assert r.returncode == 0, r.stderr
    assert (out / f"restart_{s['step']:07d}" / f"snapshot_{s['step'] + 5:07d}.h5").exists()


def test_sigkill_mid_run_leaves_a_restartable_snapshot(tmp_path):
    """SIGKILL at random moments of a run writing a snapshot every 5 steps:
    the newest snapshot always reads back and the run resumes from it."""
    rng = random.Random(os.getpid())
    for k in range(3):
        out = tmp_path / f"run{k}"
        p = subprocess.Popen([*PY, "run", "--out", str(out), "--snapshot-every", "0.05",
                              "--no-plots", "--no-progress"], stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
        _wait_for(out / "snapshot_0000005.h5")
        time.sleep(rng.uniform(0.0, 1.0))
        p.kill()
        p.wait(timeout=60)
        snaps = list_snapshots(out)
        step, newest = snaps[-1]
        with sph.Simulation.read(newest) as back:
            assert back.step_count == step
        r = sph_cmd("run", "--restart", newest, "--steps", 5, "--out", tmp_path / f"resumed{k}",
                    "--no-plots")
        assert r.returncode == 0, r.stderr
        assert (tmp_path / f"resumed{k}" / f"snapshot_{step + 5:07d}.h5").exists()
