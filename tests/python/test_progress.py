"""Progress and logs that fit how runs are started (issue 11): a progress
bar in a terminal; when stdout is not a terminal (nohup, CI, `| tee`), a
thermo-like log line at the start, every N s of wall time or N steps, and
at the end."""
import io
import os
import pty
import re
import select
import subprocess
import sys
import time

import pytest

from pysph_front import cli
from pysph_front.run.progress import LogLines, Progress, ProgressSettings

from conftest import ROOT

COLUMNS = ["step", "t", "dt", "dE/E0", "mean T", "p-steps/s", "elapsed", "ETA"]
ROW = re.compile(r"^\s+(\d+)\s+(\S+)\s+(\S+)\s+([+-]\S+)\s+(\S+)\s+(\S+)"
                 r"\s+(\d+:\d\d:\d\d)\s+(\S+)$")


class Clock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


def first(step=0, time=0.0):
    return {"step": step, "time": time, "dt": 0.01, "mean_temperature": 0.2, "drift": 0.0}


def rows(text):
    return [ROW.match(ln) for ln in text.splitlines()[1:]]


def test_log_lines_every_n_seconds():
    clock, out = Clock(), io.StringIO()
    log = LogLines(1000, True, 400, ProgressSettings("log", every_seconds=10), out,
                   first(), clock)
    for step in range(10, 360, 10):          # 1 s of wall time per 10 steps
        clock.now += 1.0
        log.update(step, step * 0.01, step, 0.01, -1e-5 * step, 0.21)
    log.close()
    lines = out.getvalue().splitlines()
    for word in COLUMNS:
        assert word in lines[0], word
    got = rows(out.getvalue())
    assert all(got), lines
    # the start, every 10 s (steps 100, 200, 300) and the last state (350)
    assert [int(m.group(1)) for m in got] == [0, 100, 200, 300, 350]
    m = got[1]
    assert m.group(2) == "1" and m.group(4) == "-1.00e-03" and m.group(5) == "0.2100"
    assert float(m.group(6)) == pytest.approx(400 * 100 / 10.0)     # particle-steps/s
    assert m.group(7) == "0:00:10" and m.group(8) == "0:01:30"      # 900 steps left at 10/s
    assert got[0].group(6) == "-" and got[0].group(8) == "-"


def test_log_lines_every_n_steps_land_on_multiples():
    clock, out = Clock(), io.StringIO()
    log = LogLines(100, True, 10, ProgressSettings("log", every_steps=25), out,
                   first(step=3, time=0.03), clock)
    step = 3
    while step < 100:
        n = log.limit(step, 40)           # the runner's chunk, cut at the next multiple
        step = min(step + n, 100)
        clock.now += 0.5
        log.update(step - 3, step * 0.01, step, 0.01, 0.0, 0.2)
    log.close()
    assert [int(m.group(1)) for m in rows(out.getvalue())] == [3, 25, 50, 75, 100]


class FakeStream(io.StringIO):
    def __init__(self, tty):
        super().__init__()
        self.tty = tty

    def isatty(self):
        return self.tty


def test_mode_follows_stdout():
    for tty, expected in ((True, "bar"), (False, "log")):
        out, err = FakeStream(tty), FakeStream(tty)
        p = Progress(10, True, True, stream=err, n=4, first=first(), stdout=out)
        assert p.mode == expected
        p.update(10, 0.1, 10, 0.01, 0.0, 0.2)
        p.close()
        if expected == "log":
            assert out.getvalue().startswith(LogLines.HEADER) and err.getvalue() == ""
        else:
            assert out.getvalue() == "" and "100%" in err.getvalue() and \
                "step=10" in err.getvalue()
    for setting, expected in ((False, None), ("none", None), ("log", "log"),
                              (ProgressSettings("bar"), "bar")):
        p = Progress(10, True, setting, stream=FakeStream(False), first=first(),
                     stdout=FakeStream(True))
        assert p.mode == expected, setting
        p.close()


@pytest.fixture
def tiny(tmp_path):
    (tmp_path / "cases").mkdir()
    text = (ROOT / "cases" / "drop2d.toml").read_text().replace("n = [20, 20]", "n = [6, 6]")
    (tmp_path / "cases" / "tiny.toml").write_text(text)
    return tmp_path


def test_log_lines_when_stdout_is_a_pipe(tiny):
    r = subprocess.run([sys.executable, "-m", "pysph_front", "run", "tiny", "--steps", "30",
                        "--log-steps", "10", "--no-plots"], cwd=tiny, capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0] == LogLines.HEADER
    assert [int(ROW.match(ln).group(1)) for ln in lines[1:5]] == [0, 10, 20, 30]
    assert lines[5].startswith("tiny: finished")
    assert "it/s" not in r.stderr and "|" not in r.stderr      # no bar


def test_in_process_log_lines(tiny, capsys, monkeypatch):
    monkeypatch.chdir(tiny)
    assert cli.main(["run", "tiny", "--steps", "20", "--log-steps", "5", "--no-plots"]) == 0
    out = capsys.readouterr().out
    assert [int(m.group(1)) for m in rows(out) if m] == [0, 5, 10, 15, 20]


def test_bar_in_a_terminal(tiny):
    master, slave = pty.openpty()
    p = subprocess.Popen([sys.executable, "-m", "pysph_front", "run", "tiny", "--steps", "40",
                          "--no-plots"], cwd=tiny, stdin=slave, stdout=slave, stderr=slave)
    os.close(slave)
    chunks, deadline = [], time.time() + 300
    while time.time() < deadline:
        ready, _, _ = select.select([master], [], [], 1.0)
        if ready:
            try:
                data = os.read(master, 65536)
            except OSError:           # the child closed the terminal
                break
            if not data:
                break
            chunks.append(data)
        elif p.poll() is not None:
            break
    p.wait(timeout=60)
    os.close(master)
    text = b"".join(chunks).decode("utf-8", "replace")
    assert p.returncode == 0, text
    assert "100%|" in text and "step=40" in text, text         # tqdm's bar and postfix
    assert LogLines.HEADER not in text
