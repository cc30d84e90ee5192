"""Plot sets (issue 11): each case's plots are written and carry the
analytic answer, with the data of the analytic solution at the run's
parameters; history.png's panels; colour bars and tick labels; the movie.

Every case runs tiny and short (a few steps, small n through overrides);
the figures are inspected as matplotlib objects (the Line2D labelled
"exact ..." or "analytic ..."), not as images."""
import json
import math
import shutil

import numpy as np
import pytest

import pysph_front as sph
from pysph_front import cli, plots
from pysph_front.analysis import riemann
from pysph_front.cases.schema import PLOT_SETS
from pysph_front.core.errors import CaseTypeError, SnapshotIOError
from pysph_front.core.history import History
from pysph_front.plots import _setup, movie
from pysph_front.analysis.elliptical_drop import exact_axes
from pysph_front.analysis.heat_diffusion import exact_gaussian, exact_step

# tiny versions of the cases (same physics, a few hundred particles at most)
TINY = {
    "sod_shock": {"particles.dx": 0.0125, "particles.dx_right": 0.1,
                  "particles.mass": 0.0125, "kernel.h": 0.12},
    "sod_shock3d": {"particles.extent": [-0.32, 0.32], "particles.dx": 0.04,
                    "particles.dx_right": 0.08, "particles.mass": 0.04**3, "kernel.h": 0.096,
                    "particles.width": 0.24, "domain.box_max_y": 0.24,
                    "domain.box_max_z": 0.24},
    "elliptical_drop": {"particles.dx": 0.1, "particles.mass": 0.01, "kernel.h": 0.13,
                        "run.dt": 2.4e-5},
    "taylor_green": {"particles.n": [10, 10], "particles.dx": 0.1, "particles.mass": 0.01,
                     "kernel.h": 0.13},
    "heat_diffusion": {"particles.n": [50], "particles.dx": 0.02, "particles.mass": 0.02,
                       "kernel.h": 0.024},
    "heat_diffusion2d": {"particles.n": [16, 16], "particles.dx": 1 / 16,
                         "particles.mass": 1 / 256, "kernel.h": 1.2 / 16},
    "drop2d": {"particles.n": [8, 8]},
    "drop3d": {"particles.n": [4, 4, 4]},
}


def run_tiny(name, out, steps=6, every=0.0, **extra):
    """Run case ``name`` tiny; returns (summary, history, the open sim)."""
    sim = sph.load_case(name, **{**TINY[name], **extra})
    s = sim.run(steps=steps, snapshot_every=every, out=out, progress=False, report=False)
    return s, History.read(out / "history.csv"), sim


def lines(fig, prefix):
    return [ln for ax in fig.axes for ln in ax.get_lines()
            if ln.get_label().startswith(prefix)]


def one_line(fig, prefix):
    found = lines(fig, prefix)
    assert len(found) >= 1, f"no line labelled {prefix!r}"
    return found[0]


def ax_with_ylabel(fig, start):
    found = [ax for ax in fig.axes if ax.get_ylabel().startswith(start)]
    assert found, f"no axes with a y label starting {start!r}"
    return found[0]


def bar_labels(fig):
    """The labels of the colour bars' axes."""
    return [ax.get_ylabel() for ax in fig.axes if ax.get_label() == "<colorbar>"]


# ---- the [output] plots key ------------------------------------------------

def test_plots_key_names_a_set_or_is_a_bool():
    with sph.load_case("drop2d", **{"output.plots": "taylor_green"}) as sim:
        assert plots.set_name(_setup.resolve(sim)) == "taylor_green"
    with sph.load_case("drop2d", **{"output.plots": False}) as sim:
        assert plots.set_name(_setup.resolve(sim)) == plots.DEFAULT_SET
    with pytest.raises(CaseTypeError) as info:
        sph.load_case("drop2d", **{"output.plots": "sod"})
    msg = str(info.value)
    assert "[output] plots" in msg and "'sod'" in msg and "sod_shock" in msg
    with pytest.raises(CaseTypeError):
        sph.load_case("drop2d", **{"output.plots": 3})


def test_every_case_chooses_its_set():
    expected = {"sod_shock": "sod_shock", "sod_shock3d": "sod_shock",
                "elliptical_drop": "elliptical_drop", "taylor_green": "taylor_green",
                "heat_diffusion": "heat_diffusion", "heat_diffusion2d": "heat_diffusion",
                "drop2d": "drop", "drop3d": "drop"}
    for name, path in sph.list_cases().items():
        case = sph.read_case(path)
        value = case.unchecked("output", "plots", True)
        chosen = value if isinstance(value, str) else plots.DEFAULT_SET
        assert chosen in PLOT_SETS, name
        if name in expected:
            assert chosen == expected[name], name
    for s in PLOT_SETS:     # the schema's names are the package's modules
        mod = plots.set_module(s)
        assert callable(mod.figures) and "history.png" in mod.FILES
    assert {"shock_tube.png", "decay.png", "temperature.png", "movie.gif"} <= set(
        plots.all_files())


# ---- Sod -----------------------------------------------------------------

@pytest.mark.parametrize("name", ["sod_shock", "sod_shock3d"])
def test_sod_plots_carry_the_exact_riemann_solution(name, tmp_path):
    out = tmp_path / name
    s, hist, sim = run_tiny(name, out)
    with sim:
        assert {"shock_tube.png", "history.png"} <= set(s["outputs"]["files"])
        for f in ("shock_tube.png", "history.png"):
            assert (out / f).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        fig = plots.make_figures(sim, hist, s)["shock_tube.png"]
        t = sim.time
        assert t > 0
        # the states come from the set-up: the tiny tube is Sod's
        exact = {}
        for key, start in (("density", "density"), ("velocity", "velocity"),
                           ("pressure", "pressure"), ("internal_energy", "specific internal")):
            ln = ax_with_ylabel(fig, start).get_lines()
            ex = [a for a in ln if a.get_label().startswith("exact")]
            assert len(ex) == 1, key
            exact[key] = ex[0]
        x = exact["density"].get_xdata()
        rho, u, p = riemann.sample(x, t, riemann.SOD_LEFT, riemann.SOD_RIGHT, 1.4)
        np.testing.assert_allclose(exact["density"].get_ydata(), rho, rtol=1e-12)
        np.testing.assert_allclose(exact["velocity"].get_ydata(), u, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(exact["pressure"].get_ydata(), p, rtol=1e-12)
        np.testing.assert_allclose(exact["internal_energy"].get_ydata(), p / (0.4 * rho),
                                   rtol=1e-12)
        assert rho.max() == 1.0 and rho.min() == 0.125 and 0.2 < rho[len(rho) // 2] < 1
        # the measured particles are drawn too
        sph_line = one_line(fig, "SPH")
        assert len(sph_line.get_xdata()) == sim.n


def test_sph_plot_redraws_the_exact_curve_from_the_recorded_setup(tmp_path):
    out = tmp_path / "sod"
    s, hist, sim = run_tiny("sod_shock", out)
    sim.close()
    assert s["setup"]["particles"]["dx_right"] == 0.1       # the override, recorded
    (out / "shock_tube.png").unlink()
    assert cli.main(["plot", str(out)]) == 0
    assert (out / "shock_tube.png").stat().st_size > 0
    with sph.Simulation.read(sorted(out.glob("snapshot_*.h5"))[-1]) as snap:
        setup = _setup.resolve(snap, json.loads((out / "summary.json").read_text()))
        assert setup.get("particles", "dx_right") == 0.1
        # without the record, the case file (1700 particles) does not
        # describe the 90 of the snapshot: no exact curve rather than a wrong one
        assert _setup.resolve(snap, {"case": "sod_shock"}) is None
        figs = plots.make_figures(snap, hist, {"case": "sod_shock"})
        assert not lines(figs["particles.png"], "exact")


# ---- elliptical drop -----------------------------------------------------------

def test_elliptical_drop_draws_the_exact_ellipse(tmp_path):
    out = tmp_path / "ell"
    s, hist, sim = run_tiny("elliptical_drop", out)
    with sim:
        assert "particles.png" in s["outputs"]["files"] and (out / "particles.png").exists()
        fig = plots.make_figures(sim, hist, s)["particles.png"]
        a, _ = exact_axes(sim.time)
        assert 0.9 < a < 1.0                  # stretched along y already
        for ln in lines(fig, "exact ellipse"):
            x, y = ln.get_xdata(), ln.get_ydata()
            np.testing.assert_allclose((x / a) ** 2 + (a * y) ** 2, 1.0, rtol=1e-12)
        assert len(lines(fig, "exact ellipse")) == 2          # the drop and its tip
        assert any(lb.startswith("pressure p [energy/length²]") for lb in bar_labels(fig))


def test_ellipse_scales_with_the_strain_rate():
    """The axis ODE has no scale but A: a(t; A0) = a(t A0 / 100; 100)."""
    from pysph_front.plots.elliptical_drop import exact_ellipse
    x1, y1, a1 = exact_ellipse(1.0, np.zeros(2), 50.0, 0.0076)
    x2, y2, a2 = exact_ellipse(1.0, np.zeros(2), 100.0, 0.0038)
    assert a1 == pytest.approx(a2, rel=1e-12) and a1 < 1.0
    # and against the ODE integrated directly at A0 = 50 (explicit Euler, fine step)
    A, a, dt = 50.0, 1.0, 1e-7
    for _ in range(76000):
        A, a = A + dt * A * A * (a**4 - 1) / (a**4 + 1), a - dt * a * A
    assert a1 == pytest.approx(a, rel=1e-5)


# ---- Taylor-Green ------------------------------------------------------------------

def test_taylor_green_decay_and_velocity_map(tmp_path):
    out = tmp_path / "tg"
    s, hist, sim = run_tiny("taylor_green", out, steps=40)
    with sim:
        assert {"decay.png", "velocity.png", "history.png"} <= set(s["outputs"]["files"])
        figs = plots.make_figures(sim, hist, s)
        ex = one_line(figs["decay.png"], "exact")
        t, ke = np.array(hist.column("time")), np.array(hist.column("kinetic"))
        assert len(t) >= 3
        # nu = eta / rho0 = 0.01, wavelength 1: rate 16 pi^2 nu
        np.testing.assert_allclose(ex.get_xdata(), t)
        np.testing.assert_allclose(ex.get_ydata(),
                                   ke[0] * np.exp(-16 * math.pi**2 * 0.01 * (t - t[0])),
                                   rtol=1e-12)
        assert figs["decay.png"].axes[0].get_yscale() == "log"
        vel = figs["velocity.png"]
        assert "speed |u| [length/time]" in bar_labels(vel)
        assert vel.axes[0].collections[-1].levels.size == 5       # the exact |u| contours


# ---- heat diffusion -----------------------------------------------------------------

def test_heat_diffusion_1d_analytic_profile(tmp_path):
    out = tmp_path / "heat"
    s, hist, sim = run_tiny("heat_diffusion", out)
    with sim:
        assert "temperature.png" in s["outputs"]["files"]
        fig = plots.make_figures(sim, hist, s)["temperature.png"]
        ex = one_line(fig, "analytic")
        # chi = kappa / (rho cv) = 2.5e-12 / (1 * 1e-9 / 0.4) = 1e-3: the validation's
        np.testing.assert_allclose(ex.get_ydata(), exact_step(ex.get_xdata(), sim.time),
                                   rtol=1e-12)
        assert "χ = 0.001" in ex.get_label()
        assert len(one_line(fig, "SPH").get_xdata()) == sim.n
        initial = one_line(fig, "initial").get_ydata()
        assert set(np.unique(initial)) == {1.0, 2.0}


def test_heat_diffusion_2d_gaussian(tmp_path):
    out = tmp_path / "heat2d"
    s, hist, sim = run_tiny("heat_diffusion2d", out, steps=3)
    with sim:
        fig = plots.make_figures(sim, hist, s)["temperature.png"]
        ex = one_line(fig, "analytic")
        r = ex.get_xdata()
        ray = np.stack([0.5 + r, np.full_like(r, 0.5)], axis=1)
        np.testing.assert_allclose(ex.get_ydata(), exact_gaussian(ray, sim.time), rtol=1e-12)
        assert any(lb.startswith("temperature T") for lb in bar_labels(fig))


# ---- drops and history.png ---------------------------------------------------------

def test_drop2d_particles_profile_history(tmp_path):
    out = tmp_path / "d2"
    s, hist, sim = run_tiny("drop2d", out)
    with sim:
        assert {"particles.png", "profile.png", "history.png"} <= set(s["outputs"]["files"])
        figs = plots.make_figures(sim, hist, s)
        assert bar_labels(figs["particles.png"]) == ["density ρ [mass/length²]",
                                                     "temperature T [(energy/mass)/k]"]
        b = one_line(figs["profile.png"], "binodal liquid density")
        assert b.get_ydata()[0] == pytest.approx(s["binodal"]["rho_liquid"])
        h = figs["history.png"]
        titles = [ax.get_title() for ax in h.axes if ax.get_visible()]
        for want in ("kinetic energy", "potential (cohesive)", "internal energy",
                     "total energy", "drift of the total energy", "mean temperature"):
            assert any(t.startswith(want) for t in titles), want
        # the potential panel is -a sum m rho of the vdW EOS (e = kT - a rho)
        pot = ax_with_ylabel(h, "E_pot").get_lines()[0].get_ydata()
        expect = -sim.get("a") * np.sum(sim.field("mass") * sim.field("density"))
        assert pot[-1] == pytest.approx(expect, rel=1e-9)
        T_ax = ax_with_ylabel(h, "T [")
        target = [c for c in T_ax.collections if c.get_label().startswith("thermostat target")]
        assert len(target) == 1
        assert target[0].get_segments()[0][0][1] == pytest.approx(0.2)


def test_drop3d_particles_are_a_slice(tmp_path):
    out = tmp_path / "d3"
    s, hist, sim = run_tiny("drop3d", out)
    with sim:
        assert {"particles.png", "profile.png"} <= set(s["outputs"]["files"])
        fig = plots.make_figures(sim, hist, s)["particles.png"]
        pos = sim.field("position")
        dx = plots._style.spacing(pos)
        in_slice = np.count_nonzero(np.abs(pos[:, 2] - s["drop"]["centre"][2]) < dx)
        drawn = len(fig.axes[0].collections[0].get_offsets())
        assert drawn == in_slice and 0 < drawn < sim.n
        assert "slice" in fig.axes[0].get_title()


def test_no_offset_tick_labels_and_held_levels_drawn_flat(drop):
    """A total energy of 1000 with 4e-5 noise and a thermostatted T: no
    '+1e3' offset on any axis or colour bar, and the held levels span at
    least 2% of their value (a flat line, not an oscillation)."""
    rng = np.random.default_rng(1)
    t = np.linspace(0, 10, 50)
    noise = 4e-5 * rng.standard_normal(50)
    rows = [{"time": ti, "step": i, "kinetic": 1e-3 * i, "internal": 1000.0 - 1e-3 * i + ni,
             "total": 1000.0 + ni, "mean_temperature": 0.2 + ni}
            for i, (ti, ni) in enumerate(zip(t, noise))]
    fig = plots.figure_history(History(rows), drop)
    fig.canvas.draw()
    for ax in fig.axes:
        if ax.get_visible():
            assert ax.yaxis.get_major_formatter().offset == 0, ax.get_title()
            assert ax.xaxis.get_major_formatter().offset == 0, ax.get_title()
    for start in ("E [", "T ["):
        lo, hi = ax_with_ylabel(fig, start).get_ylim()
        level = 1000.0 if start == "E [" else 0.2
        assert hi - lo >= 0.02 * level * 0.999
    pos = drop.field("position")
    pf = plots.drop.figure_particles(pos, {"density": 1.0 + 1e-6 * rng.standard_normal(len(pos))},
                                     2)
    pf.canvas.draw()
    bars = [ax for ax in pf.axes if ax.get_label() == "<colorbar>"]
    assert bars and all(ax.yaxis.get_major_formatter().offset == 0 for ax in bars)


# ---- the movie -------------------------------------------------------------------------

def test_movie_gif_without_ffmpeg(tmp_path, monkeypatch, capsys):
    from PIL import Image
    out = tmp_path / "m"
    _, _, sim = run_tiny("drop2d", out, steps=6, every=0.02)
    sim.close()
    snaps = sorted(out.glob("snapshot_*.h5"))
    assert len(snaps) == 4
    monkeypatch.setattr(shutil, "which", lambda *a, **k: None)
    assert cli.main(["plot", str(out), "--movie"]) == 0
    assert str(out / "movie.gif") in capsys.readouterr().out
    with Image.open(out / "movie.gif") as im:
        assert im.format == "GIF" and im.n_frames == len(snaps)
    assert not list(out.glob("movie.partial*"))


def test_movie_frames_of_a_1d_case_carry_the_exact_solution(tmp_path, monkeypatch):
    out = tmp_path / "sod"
    _, _, sim = run_tiny("sod_shock", out, steps=4, every=0.02)
    sim.close()
    monkeypatch.setattr(shutil, "which", lambda *a, **k: None)
    path = movie.write_movie(out, progress=False)
    assert path.name == "movie.gif"
    summary = json.loads((out / "summary.json").read_text())
    snaps = sorted(out.glob("snapshot_*.h5"))
    with sph.Simulation.read(snaps[-1]) as snap:
        frames = movie._Frames(plots.set_module("sod_shock"), _setup.resolve(snap, summary),
                               summary)
        frames.scan(snap)
        fig = plots._style.figure(7, 5)
        frames.draw(fig, snap)
        ex = one_line(fig, "exact")
        rho = riemann.sample(ex.get_xdata(), snap.time, riemann.SOD_LEFT, riemann.SOD_RIGHT)[0]
        np.testing.assert_allclose(ex.get_ydata(), rho, rtol=1e-12)


@pytest.mark.skipif(shutil.which("ffmpeg") is None, reason="ffmpeg not installed")
def test_movie_mp4_with_ffmpeg(tmp_path):
    out = tmp_path / "m"
    _, _, sim = run_tiny("drop2d", out, steps=4, every=0.02)
    sim.close()
    path = movie.write_movie(out, progress=False)
    assert path.name == "movie.mp4" and path.read_bytes()[4:8] == b"ftyp"


def test_movie_needs_two_snapshots(tmp_path, capsys):
    out = tmp_path / "one"
    with sph.load_case("drop2d", **TINY["drop2d"]) as sim:
        sim.init()
        out.mkdir()
        sim.write(out / "snapshot_0000000.h5")
    with pytest.raises(SnapshotIOError, match="at least 2 snapshots"):
        movie.write_movie(out, progress=False)
    assert cli.main(["plot", str(out), "--movie"]) == 1
    assert "at least 2 snapshots" in capsys.readouterr().err
    assert not (out / "movie.gif").exists() and not (out / "movie.mp4").exists()
