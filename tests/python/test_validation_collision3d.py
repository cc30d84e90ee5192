"""pysph_front.validation.collision3d's verdicts and its run folder logic,
without an MPI run: the outcome row passes only for a run that reached
t_end in coalescence with both expectations saying coalescence; a run not
started (no MPI pysph_front, no mpirun) gives one failing row that says
why; an ended run is read, not rerun; a folder a live process holds is
left alone; an unfinished run is continued from its last snapshot."""
import json
import math
import os
import socket

import numpy as np

from pysph_front.analysis import collision_regime as cr
from pysph_front.validation import FAIL, MEASURED, PASS, collision3d as c3

MPI_STATS = {"processes": 2, "balance_checks": 30, "partitions": 1, "work_imbalance": 1.0,
             "imbalance_mean": 1.001, "imbalance_max": 1.004, "imbalance_after_max": 1.0,
             "run_imbalance": 1.002,
             "per_process": {"owned": [99873, 99873], "halos": [5000, 5100],
                             "comm_seconds": [100.0, 300.0], "bytes_sent": [1e6, 1e6],
                             "mpi_calls": [10, 10], "migrated": [0, 0]}}


def measured(regime="coalescence", status="finished", time=30.0, We=8.8, serial="coalescence",
             action="kept"):
    """measure()'s dict of a synthetic run."""
    history = [(2, 0.0, 6.0), (1, 8.0, time)] if regime == cr.COALESCENCE else \
        [(2, 0.0, 6.0), (1, 8.0, 14.0), (2, 16.0, time)]
    return {"mode": "full", "t_end": 30.0, "restarts": 0, "run_wall_s": 2000.0,
            "info": {"folder": "x", "action": action, "why": None, "returncode": 0,
                     "seconds": 0.0},
            "serial": (serial, 1.46, "test"),
            "summary": {"status": status, "time": time, "wall_time_s": 2000.0,
                        "steps_run": 1000, "particle_steps_per_s": 1e5, "mpi": MPI_STATS,
                        "drop": {"n_drop": 199746, "n_total": 199746, "drop_count": 1,
                                 "radius_area": 29.9}},
            "outcome": {"regime": regime, "We": We, "Re": 87.0, "B": 0.0, "U": 0.5, "D": 47.5,
                        "rho": 1.85, "t_contact": 8.0, "t_last": time, "history": history},
            "frames": {"n": 199746, "t": np.array([0.0, time]),
                       "slices": [(time, np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([0, 1]))]},
            "dP": 1e-15, "dE": 2e-5, "E_t": time}


def by_quantity(rows):
    return {r.quantity.split(" at ")[0].split(",")[0]: r for r in rows}


def test_a_finished_coalescence_passes_and_reports_its_cost():
    rows = c3.rows_of(measured())
    v = by_quantity(rows)
    out = v["outcome (drop count)"]
    assert out.verdict == PASS and out.error == "agrees", out
    assert "2 (t 0-6), 1 (t 8-30)" in out.ours
    assert v["momentum drift max|P(t) - P(0)| / sum m|u(0)|"].verdict == PASS
    assert v["energy drift max|E(t) - E(0)| / |E(0)| (no thermostat)"].verdict == PASS
    cost = [r for r in rows if r.verdict == MEASURED]
    assert len(cost) == 5          # the merged drop and four timings
    mpi = next(r for r in cost if "MPI calls" in r.quantity)
    assert mpi.ours == "5% / 15%"          # 100 s and 300 s of 2000 s
    assert next(r for r in cost if r.quantity.startswith("wall time per step")).ours \
        .startswith("2 s/step")


def test_an_unfinished_run_a_separation_or_another_reference_fails():
    assert c3.rows_of(measured(status="interrupted", time=12.0))[0].verdict == FAIL
    assert "not finished: interrupted at t = 12" in \
        c3.rows_of(measured(status="interrupted", time=12.0))[0].error
    assert c3.rows_of(measured(regime=cr.REFLEXIVE))[0].verdict == FAIL
    assert c3.rows_of(measured(serial=cr.STRETCHING))[0].verdict == FAIL
    # above Ashgriz & Poo's head-on boundary (18.7) coalescence is not expected
    assert c3.rows_of(measured(We=25.0))[0].verdict == FAIL


def test_boundaries():
    assert c3.expected_by_boundaries(8.8, 0.0) == cr.COALESCENCE
    assert c3.expected_by_boundaries(20.0, 0.0) != cr.COALESCENCE
    assert math.isclose(float(cr.ashgriz_poo_reflexive(0.0)), 18.67, abs_tol=0.01)


def test_not_run_without_mpi_says_why_and_fails(tmp_path, monkeypatch):
    monkeypatch.setattr(c3, "launcher", lambda: (None, "this pysph_front was built without MPI"))
    res = c3.validate("quick", tmp_path / "collision3d")
    assert len(res.rows) == 1
    row = res.rows[0]
    assert row.verdict == FAIL and row.ours == "not run"
    assert "built without MPI" in row.error
    assert "not started" in res.text
    assert not (tmp_path / "collision3d" / "run_quick" / ".running").exists()


def test_an_ended_run_is_read_not_rerun(tmp_path, monkeypatch):
    folder = tmp_path / "run_full"
    folder.mkdir()
    (folder / "summary.json").write_text(json.dumps({"status": "finished", "time": 30.0}))

    def no_launch():
        raise AssertionError("an ended run must not be launched again")
    monkeypatch.setattr(c3, "launcher", no_launch)
    assert c3.ensure_run("full", tmp_path)["action"] == "kept"


def test_a_folder_held_by_a_live_process_is_left_alone(tmp_path, monkeypatch):
    folder = tmp_path / "run_full"
    folder.mkdir()
    (folder / ".running").write_text(f"{socket.gethostname()} {os.getpid()}")
    monkeypatch.setattr(c3, "launcher", lambda: (["mpirun"], None))
    info = c3.ensure_run("full", tmp_path)
    assert info["action"].startswith("busy") and (folder / ".running").exists()
    assert "in progress" in c3.status_text({**measured(), "info": info, "summary": None})


def test_commands(tmp_path):
    folder = tmp_path / "run_quick"
    folder.mkdir()
    new = c3.command("quick", folder, ["mpirun", "-np", "2", "py"], "new")
    assert new[:4] == ["mpirun", "-np", "2", "py"]
    assert new[4:6] == ["run", "collision3d"]
    assert "particles.radius=3" in new and "--out" in new and "--restart" not in new
    (folder / "snapshot_0000000.h5").write_bytes(b"")
    (folder / "snapshot_0000400.h5").write_bytes(b"")
    more = c3.command("quick", folder, ["mpirun"], "partial")
    i = more.index("--restart")
    assert more[i + 1].endswith("snapshot_0000400.h5") and "--restart-in-place" in more
    # the snapshot, not the case file (without the mode's --set), says what runs
    assert "collision3d" not in more and more[more.index("--t-end") + 1] == "16"


def test_the_section_counts_the_run_and_draws_its_drops(tmp_path):
    res = c3.report(measured(), tmp_path, seconds=5.0)
    assert res.seconds == 2005.0          # the run's 2000 s and the report's 5 s
    assert (tmp_path / "drops.png").stat().st_size > 1000
    assert "regime coalescence" in res.text and "33.3 min over 1 piece(s)" in res.text


def test_reading_without_launching(tmp_path, monkeypatch):
    def no_launch():
        raise AssertionError("launch=False starts nothing")
    monkeypatch.setattr(c3, "launcher", no_launch)
    res = c3.validate("quick", tmp_path, launch=False)
    assert [(r.ours, r.verdict) for r in res.rows] == [("not run", FAIL)]
    assert "no snapshot in run_quick/" in res.rows[0].error
    assert "not started, not continued" in res.text
