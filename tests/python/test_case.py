"""Case files: loading, overrides, and errors that name file, line and the
valid keys."""
import textwrap

import numpy as np
import pytest

import pysph_front as sph
from pysph_front.cases import case as casemod
from pysph_front.cases.case import run_settings
from conftest import ROOT

GOOD = """\
description = "a test case"


[domain]
dim = 2

[particles]
n = [6, 6]
dx = 1.0
temperature = 0.2

[kernel]
h = 1.0

[physics]
eta = 1.0
thermostat = "scaling"
thermostat_T = 0.2

[run]
dt = 0.01
steps = 20
"""


def write(tmp_path, text, name="c.toml"):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text))
    return p


def test_default_case_matches_cases_md():
    with sph.load_case() as sim:
        assert sim.case.name == "drop2d" and sim.n == 400 and sim.dim == 2
        assert sim.kernel == "hyperbolic" and sim.eos == "vdw"
        p = sim.params()
        expected = dict(h=1.0, H=2.0, eta=1.0, zeta=0.1, kappa=5.0, thermostat_T=0.2,
                        thermostat_every=1.0, thermostat_tau=5.0, dt=0.01, a=2.0, b=0.5, k=1.0)
        assert {k: p[k] for k in expected} == expected
        assert p["thermostat"] == "scaling"
        np.testing.assert_array_equal(sim.field("mass"), 1.0)
        np.testing.assert_array_equal(sim.field("temperature"), 0.2)
        pos = sim.field("position")
        assert np.ptp(pos, axis=0).tolist() == [19.0, 19.0]
        assert run_settings(sim.case)["t_end"] == 150.0


def test_every_case_file_loads_and_steps():
    cases = casemod.list_cases()
    # the paper's examples and the standard cases are all found (an empty
    # or truncated list must not pass)
    assert {"drop2d", "drop3d", "laplace2d", "oscillation2d", "collision_headon",
            "collision_offcenter", "elliptical_drop", "sod_shock", "taylor_green",
            "heat_diffusion"} <= set(cases), sorted(cases)
    for name, path in cases.items():
        with sph.load_case(path, **{"run.steps": 2}) as sim:
            sim.init()
            sim.step(2)


def test_case_by_path_and_overrides(tmp_path):
    p = write(tmp_path, GOOD)
    with sph.load_case(p, eta=2.0, **{"physics.zeta": 0.3, "kernel": "lucy",
                                      "particles.n": [4, 5], "t_end": 1.0}) as sim:
        assert sim.get("eta") == 2.0 and sim.get("zeta") == 0.3 and sim.kernel == "lucy"
        assert sim.n == 20
        rs = run_settings(sim.case)
        assert rs["t_end"] == 1.0 and rs["steps"] is None      # t_end replaces steps
        assert rs["out"] == "runs/c"
    with sph.load_case(str(p), eos="ideal_gas", gamma=1.4) as sim:
        assert sim.eos == "ideal_gas" and sim.get("gamma") == 1.4


def test_case_run_uses_its_settings(tmp_path):
    with sph.load_case(write(tmp_path, GOOD)) as sim:
        s = sim.run(progress=False, report=False)
        assert s["steps_run"] == 20 and s["case"] == "c"


@pytest.mark.parametrize("edit,cls,words", [
    # unknown key: file, line, valid keys
    (("eta = 1.0", "etaa = 1.0"), sph.CaseKeyError,
     ["c.toml:16", "unknown key 'etaa' in [physics]", "did you mean 'eta'", "kappa"]),
    # a key in the wrong table
    (("eta = 1.0", "eta = 1.0\nh = 1.0"), sph.CaseKeyError,
     ["c.toml:17", "'h' belongs in [kernel]"]),
    # unknown table
    (("[run]", "[runn]"), sph.CaseKeyError, ["c.toml:20", "unknown table [runn]", "[run]"]),
    # wrong types
    (("eta = 1.0", 'eta = "one"'), sph.CaseTypeError,
     ["c.toml:16", "[physics] eta must be a number", "'one'"]),
    (('thermostat = "scaling"', "thermostat = 1"), sph.CaseTypeError,
     ["c.toml:17", "must be a string"]),
    (("n = [6, 6]", "n = [6.5, 6]"), sph.CaseTypeError, ["c.toml:8", "array of integers"]),
    (("dim = 2", "dim = true"), sph.CaseTypeError, ["c.toml:5", "dim must be an integer"]),
    # values libsph refuses, located
    (("eta = 1.0", "eta = -1.0"), sph.ParameterError, ["c.toml:16", "eta"]),
    (('thermostat = "scaling"', 'thermostat = "hot"'), sph.ParameterError,
     ["c.toml:17", "scaling"]),
    (("[kernel]", '[kernel]\nname = "gauss"'), sph.ParameterError,
     ["c.toml:13", "unknown kernel 'gauss'", "hyperbolic"]),
    (("dim = 2", "dim = 5"), sph.ParameterError, ["c.toml:5", "dim"]),
    # [particles] content
    (("dx = 1.0", "dx = 1.0\nradius = 3.0"), sph.CaseKeyError,
     ["c.toml:10", "radius is not used with shape = 'block'"]),
    (("n = [6, 6]", "n = [6, 6, 6]"), sph.CaseError, ["n must have 2 entries"]),
    (("temperature = 0.2", ""), sph.CaseKeyError, ["needs 'temperature'"]),
    (("dx = 1.0", 'dx = 1.0\nlattice = "fcc"'), sph.CaseError, ["'fcc' is 3D"]),
    (("dx = 1.0", 'dx = 1.0\nshape = "star"'), sph.CaseError, ["choices: block"]),
    (("steps = 20", "steps = 20\nt_end = 3.0"), sph.CaseError, ["both t_end and steps"]),
    (('description = "a test case"', 'description = "a test case"\ncolour = 1'), sph.CaseKeyError,
     ["unknown top-level key 'colour'"]),
])
def test_bad_case_files(tmp_path, edit, cls, words):
    text = GOOD.replace(*edit, 1)
    assert text != GOOD
    p = write(tmp_path, text)
    with pytest.raises(cls) as info:
        sph.load_case(p)
    msg = str(info.value)
    for w in words:
        assert w in msg, (w, msg)
    assert str(p) in msg or "c.toml" in msg
    with sph.load_case(write(tmp_path, GOOD, "ok.toml")) as sim:   # still fine
        assert sim.n == 36


def test_invalid_toml(tmp_path):
    p = write(tmp_path, GOOD.replace("eta = 1.0", "eta = = 1.0"))
    with pytest.raises(sph.CaseSyntaxError, match=r"c.toml: not valid TOML.*line 16"):
        sph.load_case(p)


def test_missing_case(tmp_path):
    with pytest.raises(sph.CaseNotFoundError, match="no case file 'nope'.*drop2d") as info:
        sph.load_case("nope")
    assert isinstance(info.value, FileNotFoundError)
    with pytest.raises(sph.CaseNotFoundError):
        sph.load_case(tmp_path / "missing.toml")


@pytest.mark.parametrize("key,value,cls,words", [
    ("etaa", 1.0, sph.CaseKeyError, ["override etaa", "not a key of any table", "'eta'"]),
    ("physics.h", 1.0, sph.CaseKeyError, ["belongs in [kernel]"]),
    ("phys.eta", 1.0, sph.CaseKeyError, ["unknown table [phys]"]),
    ("name", "x", sph.CaseKeyError, ["several tables", "TABLE.name"]),
    ("eta", "fast", sph.CaseTypeError, ["eta must be a number"]),
    ("eta", -2.0, sph.ParameterError, ["override eta=-2.0"]),
])
def test_bad_overrides(tmp_path, key, value, cls, words):
    with pytest.raises(cls) as info:
        sph.load_case(write(tmp_path, GOOD), **{key: value})
    for w in words:
        assert w in str(info.value), (w, str(info.value))


def test_find_line():
    text = 'a = 1\n[physics]\n  eta = 2  # x\n"kappa" = 3\n[run]\neta = 4\n'
    assert casemod.find_line(text, None, "a") == 1
    assert casemod.find_line(text, "physics", "eta") == 3
    assert casemod.find_line(text, "physics", "kappa") == 4
    assert casemod.find_line(text, "run", "eta") == 6
    assert casemod.find_line(text, "run", "kappa") is None


def test_parse_value():
    pv = casemod.parse_value
    assert pv("1.5") == 1.5 and pv("3") == 3 and pv("true") is True
    assert pv("[20, 20]") == [20, 20] and pv('"x"') == "x" and pv("scaling") == "scaling"


def test_case_shapes(tmp_path):
    disc = GOOD.replace("n = [6, 6]", 'shape = "disc"\nradius = 3.0')
    with sph.load_case(write(tmp_path, disc)) as sim:
        r = np.sqrt((sim.field("position") ** 2).sum(1))
        assert r.max() <= 3.0 and sim.n == 29
    osc = disc.replace("dx = 1.0", 'dx = 1.0\nvelocity = "oscillation"\namplitude = 0.1')
    with sph.load_case(write(tmp_path, osc)) as sim:
        v = sim.field("velocity")
        assert np.abs(v).max() > 0 and np.allclose(v.sum(0), 0, atol=1e-12)
    two = GOOD.replace("n = [6, 6]", 'shape = "two_drops"\nradius = 3.0\noffset = 2.0\n'
                                      'velocity = "approaching"\nspeed = 0.4')
    with sph.load_case(write(tmp_path, two)) as sim:
        v = sim.field("velocity")
        assert sorted(set(v[:, 0])) == [-0.2, 0.2]
    uni = GOOD.replace("dx = 1.0", 'dx = 1.0\nvelocity = "uniform"\nu = [0.1, 0.0]')
    with sph.load_case(write(tmp_path, uni)) as sim:
        np.testing.assert_array_equal(sim.field("velocity"), [[0.1, 0.0]] * 36)


def test_packaged_cases_are_the_repository_cases():
    cases = casemod.list_cases()
    assert "drop2d" in cases
    for p in (ROOT / "cases").glob("*.toml"):
        assert (casemod.PACKAGE_CASES / p.name).read_text() == p.read_text(), p.name
