"""Particles from a file ([particles] shape = "file"): every format reaches
the Simulation with its optional fields, and every bad file is a CaseError
naming the case file, the key, the particle file and the problem."""
import subprocess
import sys
import textwrap

import h5py
import numpy as np
import pytest

import pysph_front as sph
from pysph_front.cases.particle_files import read_particles

CASE = """\
[domain]
dim = {dim}

[particles]
shape = "file"
file = "{file}"
{extra}

[kernel]
h = 1.0
H = 2.0

[run]
dt = 0.01
"""


def case_file(folder, file, dim=2, extra="", name="from_file.toml"):
    p = folder / name
    p.write_text(CASE.format(dim=dim, file=file, extra=textwrap.dedent(extra)))
    return p


def sample(n=25, dim=2, seed=3):
    """Positions on a jittered lattice (no coincident particles) and
    distinct per-particle values, so a mix-up of rows or fields shows."""
    rng = np.random.default_rng(seed)
    pos = sph.shapes.block([int(round(n ** (1 / dim)))] * dim, dx=1.0)
    pos = pos + rng.uniform(-0.1, 0.1, pos.shape)
    k = len(pos)
    return {"position": pos, "velocity": rng.uniform(-0.05, 0.05, (k, dim)),
            "mass": rng.uniform(0.9, 1.1, k), "temperature": rng.uniform(0.15, 0.25, k)}


def assert_reached(sim, data, mass=None, temperature=None, velocity=None):
    np.testing.assert_array_equal(sim.field("position"), data["position"].reshape(sim.n, -1))
    for field, given in (("mass", mass), ("temperature", temperature), ("velocity", velocity)):
        want = data[field] if given is None else given
        np.testing.assert_array_equal(sim.field(field), np.broadcast_to(
            want, sim.field(field).shape))


def error_of(path, **overrides):
    with pytest.raises(sph.CaseError) as info:
        sph.load_case(path, **overrides)
    msg = str(info.value)
    assert "\n" not in msg
    return msg


# ---- each format, with its optional fields --------------------------------
def test_npz_with_every_field_reaches_the_simulation(tmp_path):
    data = sample()
    np.savez(tmp_path / "p.npz", **data)
    with sph.load_case(case_file(tmp_path, "p.npz")) as sim:
        assert sim.n == len(data["position"])
        assert_reached(sim, data)
        sim.init()
        sim.step(5)                          # a usable start, not just stored arrays
        assert np.isfinite(sim.field("density")).all()


def test_npz_of_sim_fields_and_named_positions(tmp_path):
    """np.savez(f, **sim.fields()) reads back (the other arrays ignored);
    dataset names the positions array."""
    with sph.Simulation(2, h=1.0, H=2.0) as src:
        src.add_particles(sample()["position"], mass=1.5, temperature=0.3)
        src.init()
        fields = src.fields()
    np.savez(tmp_path / "all.npz", **fields)
    with sph.load_case(case_file(tmp_path, "all.npz")) as sim:
        assert_reached(sim, fields)
    data = sample()
    np.savez(tmp_path / "named.npz", pos=data["position"], temperature=data["temperature"])
    with sph.load_case(case_file(tmp_path, "named.npz", extra='dataset = "pos"')) as sim:
        assert_reached(sim, data, mass=1.0, velocity=0.0)


def test_npy_positions_with_the_case_values(tmp_path):
    data = sample(dim=3, n=27)
    np.save(tmp_path / "p.npy", data["position"])
    path = case_file(tmp_path, "p.npy", dim=3, extra="temperature = 0.2\nmass = 2.0")
    with sph.load_case(path) as sim:
        assert sim.dim == 3
        assert_reached(sim, data, mass=2.0, temperature=0.2, velocity=0.0)


def test_npy_in_1d_takes_a_flat_array(tmp_path):
    x = np.arange(12.0)
    np.save(tmp_path / "x.npy", x)
    with sph.load_case(case_file(tmp_path, "x.npy", dim=1, extra="temperature = 0.2")) as sim:
        np.testing.assert_array_equal(sim.field("position"), x.reshape(-1, 1))


def test_csv_with_header_comments_and_ignored_columns(tmp_path):
    data = sample()
    table = np.column_stack([data["position"], data["velocity"], data["mass"],
                             data["temperature"]]).tolist()
    rows = [f"{i}, " + ", ".join(map(repr, row)) for i, row in enumerate(table)]
    (tmp_path / "p.csv").write_text("# exported particles\nid, x, y, vx, vy, mass, temperature\n"
                                    + "\n".join(rows) + "\n\n")
    with sph.load_case(case_file(tmp_path, "p.csv")) as sim:
        assert_reached(sim, data)


def test_csv_3d_positions_only(tmp_path):
    data = sample(dim=3, n=27)
    text = "X,Y,Z\n" + "".join(f"{a!r},{b!r},{c!r}\n" for a, b, c in data["position"].tolist())
    (tmp_path / "p.csv").write_text(text)
    with sph.load_case(case_file(tmp_path, "p.csv", dim=3, extra="temperature = 0.2")) as sim:
        assert_reached(sim, data, mass=1.0, temperature=0.2, velocity=0.0)


def snapshot(tmp_path, dim=2, name="snap.h5"):
    """A libsph snapshot after a few steps (velocities, temperatures
    differ per particle); returns its path and fields."""
    with sph.Simulation(dim, h=1.0, H=2.0, dt=0.01) as src:
        src.add_particles(sample(dim=dim, n=25 if dim == 2 else 27)["position"],
                          mass=1.0, temperature=0.2)
        src.init()
        src.step(10)
        src.write(tmp_path / name)
        return tmp_path / name, src.fields()


@pytest.mark.parametrize("with_h5py", [True, False])
def test_libsph_snapshot_with_and_without_h5py(tmp_path, monkeypatch, with_h5py):
    path, fields = snapshot(tmp_path)
    assert np.ptp(fields["temperature"]) > 0 and np.abs(fields["velocity"]).max() > 0
    if not with_h5py:
        monkeypatch.setitem(sys.modules, "h5py", None)      # import h5py fails
    with sph.load_case(case_file(tmp_path, path.name)) as sim:
        assert_reached(sim, fields)


def test_generic_hdf5_dataset_and_siblings(tmp_path):
    data = sample()
    with h5py.File(tmp_path / "p.hdf5", "w") as f:
        g = f.create_group("run/particles")
        g["coords"] = data["position"]
        g["velocity"] = data["velocity"]
        g["temperature"] = data["temperature"]
        f["mass"] = np.zeros(len(data["mass"]))     # not beside the positions: not read
    path = case_file(tmp_path, "p.hdf5", extra='dataset = "/run/particles/coords"')
    with sph.load_case(path) as sim:
        assert_reached(sim, data, mass=1.0)
    assert set(read_particles(tmp_path / "p.hdf5", 2, "run/particles/coords")) == {
        "position", "velocity", "temperature"}


def test_the_case_values_win_over_the_file(tmp_path):
    data = sample()
    np.savez(tmp_path / "p.npz", **data)
    extra = 'temperature = 0.3\nmass = 2.0\nvelocity = "rest"'
    with sph.load_case(case_file(tmp_path, "p.npz", extra=extra)) as sim:
        assert_reached(sim, data, mass=2.0, temperature=0.3, velocity=0.0)
    extra = 'temperature = 0.2\nvelocity = "uniform"\nu = [0.5, 0.0]'
    with sph.load_case(case_file(tmp_path, "p.npz", extra=extra)) as sim:
        assert_reached(sim, data, temperature=0.2, velocity=[0.5, 0.0])


def test_paths_relative_to_the_case_file_or_to_the_cwd_for_overrides(tmp_path, monkeypatch):
    cases, elsewhere = tmp_path / "cases", tmp_path / "elsewhere"
    cases.mkdir(), elsewhere.mkdir()
    a, b = sample(seed=1), sample(seed=2)
    np.savez(cases / "a.npz", **a)
    np.savez(elsewhere / "b.npz", **b)
    monkeypatch.chdir(elsewhere)
    path = case_file(cases, "a.npz")
    with sph.load_case(path) as sim:
        assert_reached(sim, a)
    with sph.load_case(path, **{"particles.file": "b.npz"}) as sim:
        assert_reached(sim, b)


# ---- errors ------------------------------------------------------------------
def test_missing_file_and_unknown_extension(tmp_path):
    msg = error_of(case_file(tmp_path, "nothing.npz"))
    assert "from_file.toml:6: [particles] file = 'nothing.npz'" in msg
    assert "nothing.npz: no such file" in msg
    (tmp_path / "p.txt").write_text("x,y\n0,0\n")
    msg = error_of(case_file(tmp_path, "p.txt"))
    assert "unknown particle file extension '.txt'" in msg and ".npz" in msg and ".csv" in msg


@pytest.mark.parametrize("array, problem", [
    (np.zeros((4, 3)), "3D vectors (shape (4, 3)), but the case is 2D ([domain] dim = 2)"),
    (np.zeros((4, 2, 1)), "shape (4, 2, 1), must be (n, 2)"),
    (np.zeros((0, 2)), "no particles"),
    (np.array([[0.0, 0.0], [1.0, np.nan], [2.0, 0.0]]), "1 row(s) with NaN or inf, the first "
                                                        "is row 1"),
    (np.array(["a", "b"]), "holds <U1 values, not numbers"),
])
def test_bad_npy_arrays(tmp_path, array, problem):
    np.save(tmp_path / "p.npy", array)
    msg = error_of(case_file(tmp_path, "p.npy", extra="temperature = 0.2"))
    assert "[particles] file = 'p.npy'" in msg and "p.npy: the array (position): " + problem in msg


@pytest.mark.parametrize("change, problem", [
    ({"velocity": np.full((25, 2), np.inf)}, "array 'velocity': 25 row(s) with NaN or inf"),
    ({"velocity": np.zeros((25, 3))}, "array 'velocity': 3D vectors"),
    ({"mass": np.ones(24)}, "array 'mass': 24 rows, but the positions have 25"),
    ({"mass": np.ones((25, 1))}, "array 'mass': shape (25, 1), must be (n,)"),
    ({"temperature": np.r_[0.2 * np.ones(24), -1.0]},
     "array 'temperature': row 24 is -1; temperature must be > 0"),
])
def test_bad_optional_fields(tmp_path, change, problem):
    np.savez(tmp_path / "p.npz", **{**sample(), **change})
    assert problem in error_of(case_file(tmp_path, "p.npz"))


def test_npz_without_the_positions_and_a_dataset_for_npy(tmp_path):
    np.savez(tmp_path / "p.npz", pos=np.zeros((3, 2)), T=np.ones(3))
    msg = error_of(case_file(tmp_path, "p.npz", extra="temperature = 0.2"))
    assert "array 'position': missing; arrays: pos, T" in msg
    np.save(tmp_path / "p.npy", np.zeros((3, 2)))
    msg = error_of(case_file(tmp_path, "p.npy", extra='temperature = 0.2\ndataset = "pos"'))
    assert "dataset 'pos': a dataset name applies to .npz and HDF5 files only" in msg


@pytest.mark.parametrize("text, problem", [
    ("x,vx\n0,0\n", "column y: missing (position in 2D needs the columns x, y; the header, line 1: x, vx)"),
    ("x,y,vx\n0,0,0\n", "column vy: missing (velocity in 2D needs the columns vx, vy"),
    ("x,y,z\n0,0,0\n", "column 'z': a position component of 3D, but the case is 2D"),
    ("x,y\n0,0\n1,oops\n", "line 3, column 'y': 'oops' is not a number"),
    ("x,y\n0,0\n1,0,7\n", "line 3: 3 values, but the header (line 1) has 2 columns"),
    ("x,y,x\n0,0,0\n", "column 'x': appears twice in the header (line 1)"),
    ("0,0\n1,0\n", "line 1: numbers, not a header"),
    ("# only a comment\n\n", "header: the file is empty"),
    ("x,y\n0,0\nnan,1\n", "columns x, y (position): 1 row(s) with NaN or inf, the first is row 1"),
])
def test_bad_csv(tmp_path, text, problem):
    (tmp_path / "p.csv").write_text(text)
    msg = error_of(case_file(tmp_path, "p.csv", extra="temperature = 0.2"))
    assert "[particles] file = 'p.csv'" in msg and problem in msg


def test_bad_hdf5(tmp_path, monkeypatch):
    with h5py.File(tmp_path / "p.h5", "w") as f:
        f["run/pos"] = np.zeros((3, 2))
    msg = error_of(case_file(tmp_path, "p.h5", extra="temperature = 0.2"))
    assert "dataset '/Particles/position': missing; datasets: /run/pos" in msg
    msg = error_of(case_file(tmp_path, "p.h5", extra='temperature = 0.2\ndataset = "run"'))
    assert "dataset 'run': a group, not a dataset" in msg
    (tmp_path / "text.h5").write_text("not HDF5")
    assert "not a readable HDF5 file" in error_of(case_file(tmp_path, "text.h5"))
    monkeypatch.setitem(sys.modules, "h5py", None)
    msg = error_of(case_file(tmp_path, "p.h5", extra="temperature = 0.2"))
    assert "not readable as a libsph snapshot (" in msg and "need h5py (pip install h5py)" in msg
    msg = error_of(case_file(tmp_path, "p.h5", extra='temperature = 0.2\ndataset = "run/pos"'))
    assert "dataset 'run/pos': reading a named dataset needs h5py (pip install h5py)" in msg


def test_snapshot_of_another_dimension(tmp_path):
    path, _ = snapshot(tmp_path, dim=2)
    msg = error_of(case_file(tmp_path, path.name, dim=3))
    assert "a 2D libsph snapshot" in msg and "2D vectors (shape (25, 2)), but the case is 3D" in msg


def test_case_keys_that_do_not_fit_shape_file(tmp_path):
    np.save(tmp_path / "p.npy", np.zeros((3, 2)))
    p = tmp_path / "nofile.toml"
    p.write_text('[particles]\nshape = "file"\ntemperature = 0.2\n')
    with pytest.raises(sph.CaseKeyError, match=r"\[particles\] needs 'file'"):
        sph.load_case(p)
    msg = error_of(case_file(tmp_path, "p.npy", extra="temperature = 0.2\ndx = 0.5"))
    assert "[particles] dx is not used with shape = 'file'" in msg
    msg = error_of(case_file(tmp_path, "p.npy", extra="temperature = 0.2\ncentre = [1, 1]"))
    assert "[particles] centre is not used with shape = 'file'" in msg
    msg = error_of(case_file(tmp_path, "p.npy"))
    assert "[particles] needs 'temperature'" in msg
    block = case_file(tmp_path, "p.npy", extra="n = [2, 2]\ntemperature = 0.2")
    with pytest.raises(sph.CaseKeyError, match="file is not used with shape = 'block'"):
        sph.load_case(block, **{"particles.shape": "block"})


def test_cli_reports_a_bad_file_like_any_bad_case(tmp_path):
    """One line, no traceback, nothing written, and the exit status of
    every other case error (a misspelt key: the CLI's own tests fix it)."""
    def run(case):
        return subprocess.run([sys.executable, "-m", "pysph_front", "run", str(case),
                               "--steps", "2", "--out", str(tmp_path / "out")],
                              capture_output=True, text=True)
    np.save(tmp_path / "p.npy", np.zeros((4, 3)))
    r = run(case_file(tmp_path, "p.npy", extra="temperature = 0.2"))
    assert r.returncode != 0 and "Traceback" not in r.stderr, r.stderr
    assert r.stderr.count("\n") == 1 and "the array (position): 3D vectors" in r.stderr
    assert not (tmp_path / "out").exists()
    typo = run(case_file(tmp_path, "p.npy", extra="temperature = 0.2\ntemprature = 0.2",
                         name="typo.toml"))
    assert "temprature" in typo.stderr and typo.returncode == r.returncode
