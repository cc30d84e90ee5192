"""The sph command: run, list, info, plot, restart, Ctrl-C, errors."""
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from pysph_front import cli


def sph(*args, cwd=None, check=True):
    r = subprocess.run([sys.executable, "-m", "pysph_front", *map(str, args)], cwd=cwd,
                       capture_output=True, text=True, timeout=600)
    if check and r.returncode != 0:
        raise AssertionError(f"sph {args} exited {r.returncode}:\n{r.stdout}\n{r.stderr}")
    return r


def test_parser():
    p = cli.build_parser()
    a = p.parse_args(["run", "drop2d", "--set", "physics.eta=2", "--set", "thermostat=none",
                      "--set", "n=[10, 10]", "--steps", "5", "--out", "x"])
    assert a.case == "drop2d" and a.steps == 5 and a.out == "x" and a.t_end is None
    assert a.set == [("physics.eta", 2), ("thermostat", "none"), ("n", [10, 10])]
    a = p.parse_args(["run", "--t-end", "2.5", "--restart", "s.h5"])
    assert a.case is None and a.t_end == 2.5 and a.restart == "s.h5"
    for bad in (["run", "--steps", "3", "--t-end", "1"], ["run", "--set", "eta"],
                ["run", "--steps", "x"], ["info"], ["frobnicate"]):
        with pytest.raises(SystemExit) as info:
            p.parse_args(bad)
        assert info.value.code == 2


def test_default_run_writes_everything(tmp_path):
    out = tmp_path / "run"
    r = sph("run", "--steps", "60", "--out", out, "--snapshot-every", "0.2", cwd=tmp_path)
    assert "drop2d: finished" in r.stdout and "bulk density" in r.stdout
    snaps = sorted(p.name for p in out.glob("snapshot_*.h5"))
    assert snaps == ["snapshot_0000000.h5", "snapshot_0000020.h5", "snapshot_0000040.h5",
                     "snapshot_0000060.h5"]
    assert "snapshot_0000060.h5" in (out / "drop2d.xdmf").read_text()
    for f in ("summary.json", "history.csv", "particles.png", "history.png", "profile.png"):
        assert (out / f).stat().st_size > 0, f
    s = json.loads((out / "summary.json").read_text())
    assert s["step"] == 60 and s["n"] == 400 and s["status"] == "finished"
    assert (out / "particles.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

    # info and plot on the result
    r = sph("info", out / "snapshot_0000060.h5")
    assert "400 particles" in r.stdout and "step 60" in r.stdout and "density" in r.stdout
    (out / "particles.png").unlink()
    r = sph("plot", out)
    assert (out / "particles.png").exists() and "particles.png" in r.stdout

    # restart continues in a new folder beside the snapshot, the earlier run untouched
    r = sph("run", "--restart", out / "snapshot_0000040.h5", "--steps", "30",
            "--snapshot-every", "0.2", "--no-plots", cwd=tmp_path)
    snaps = sorted(p.name for p in out.glob("snapshot_*.h5"))
    assert snaps == ["snapshot_0000000.h5", "snapshot_0000020.h5", "snapshot_0000040.h5",
                     "snapshot_0000060.h5"]
    assert json.loads((out / "summary.json").read_text())["step"] == 60
    cont = out / "restart_0000040"
    assert sorted(p.name for p in cont.glob("snapshot_*.h5")) == [
        "snapshot_0000040.h5", "snapshot_0000060.h5", "snapshot_0000070.h5"]
    s = json.loads((cont / "summary.json").read_text())
    assert s["step"] == 70 and s["steps_run"] == 30 and s["case"] == "drop2d"
    xdmf = (cont / "drop2d.xdmf").read_text()
    assert "snapshot_0000040.h5" in xdmf and "snapshot_0000070.h5" in xdmf


def test_restart_is_identical_to_a_straight_run(tmp_path):
    sph("run", "--steps", "40", "--out", tmp_path / "a", "--no-plots", "--snapshot-every", "0")
    sph("run", "--steps", "20", "--out", tmp_path / "b", "--no-plots", "--snapshot-every", "0")
    sph("run", "--restart", tmp_path / "b" / "snapshot_0000020.h5", "--steps", "20",
        "--out", tmp_path / "c", "--no-plots")
    import numpy as np
    import pysph_front as ps
    with ps.Simulation.read(tmp_path / "a" / "snapshot_0000040.h5") as a, \
            ps.Simulation.read(tmp_path / "c" / "snapshot_0000040.h5") as c:
        for name, v in a.fields().items():
            np.testing.assert_array_equal(c.field(name), v, err_msg=name)


def test_set_and_t_end(tmp_path):
    sph("run", "drop2d", "--set", "physics.eta=2.5", "--set", "thermostat=none",
        "--t-end", "0.3", "--out", tmp_path, "--no-plots")
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["params"]["eta"] == 2.5 and s["params"]["thermostat"] == "none"
    assert s["time"] == pytest.approx(0.3) and s["step"] == 30


def test_list():
    r = sph("list")
    for word in ("drop2d", "hyperbolic", "cubic_spline", "vdw", "ideal_gas", "density"):
        assert word in r.stdout, word


def test_errors_exit_1_with_message(tmp_path):
    r = sph("run", "--set", "etaa=1", "--steps", "1", "--out", tmp_path, check=False)
    assert r.returncode == 1 and "sph: error:" in r.stderr and "'eta'" in r.stderr
    assert "Traceback" not in r.stderr
    r = sph("run", "nope", check=False)
    assert r.returncode == 1 and "no case file 'nope'" in r.stderr
    r = sph("info", tmp_path / "missing.h5", check=False)
    assert r.returncode == 1 and "No such file" in r.stderr
    r = sph("plot", tmp_path, check=False)
    assert r.returncode == 1 and "no snapshot" in r.stderr
    r = sph(check=False)
    assert r.returncode == 2
    r = sph("--version")
    assert "pysph_front" in r.stdout


def test_ctrl_c_writes_a_final_snapshot(tmp_path):
    out = tmp_path / "run"
    p = subprocess.Popen([sys.executable, "-m", "pysph_front", "run", "--out", str(out),
                          "--snapshot-every", "1000", "--no-plots"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while not (out / "snapshot_0000000.h5").exists() and time.time() < deadline:
        time.sleep(0.1)
    time.sleep(1.0)
    p.send_signal(signal.SIGINT)
    stdout, stderr = p.communicate(timeout=60)
    assert p.returncode == 130, (stdout, stderr)
    assert "Traceback" not in stderr and "interrupted" in stderr
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "interrupted" and 0 < s["step"] < 15000
    assert (out / f"snapshot_{s['step']:07d}.h5").exists()
    assert f"snapshot_{s['step']:07d}.h5" in (out / "drop2d.xdmf").read_text()


def test_cases_found_from_cwd(tmp_path):
    (tmp_path / "cases").mkdir()
    from pysph_front.cases.case import PACKAGE_CASES
    text = (PACKAGE_CASES / "drop2d.toml").read_text()
    (tmp_path / "cases" / "mine.toml").write_text(text.replace("n = [20, 20]", "n = [5, 5]"))
    r = sph("list", cwd=tmp_path)
    assert "mine" in r.stdout
    sph("run", "mine", "--steps", "3", "--no-plots", cwd=tmp_path)
    s = json.loads((tmp_path / "runs" / "mine" / "summary.json").read_text())
    assert s["n"] == 25 and s["case"] == "mine"
