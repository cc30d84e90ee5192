"""Packaging and the quick start, as far as a fast test can check them:
the meson file lists, pyproject, the README's two commands, the scripts, and
that the extension carries libsph inside it (no environment needed)."""
import re
import subprocess
import sys
import tomllib

import pysph_front
from conftest import ROOT

QUICKSTART = "bash tools/quickstart.sh"
RUN_TESTS = "bash tools/run_tests.sh"


def test_meson_installs_every_module():
    """pysph_front/meson.build globs the top-level .py files at configure
    time and enters every subpackage (each folder with an __init__.py),
    whose meson.build globs, installs and copies its own; the globs must
    cover every module."""
    top = ROOT / "pysph_front"
    text = (top / "meson.build").read_text()
    assert "glob(\"*.py\")" in text and "py_sources" in text
    listed = re.findall(r"'(\w+)'", re.search(r"subpackages = \[(.*?)\]", text).group(1))
    packages = {p.parent.name for p in top.glob("*/__init__.py")}
    assert set(listed) == packages and "validation" in packages
    assert {p.parent for p in top.rglob("*.py")} <= {top} | {top / n for n in listed}
    glob = re.search(r"py_glob = '(.*)'\n", text).group(1).replace("\\\\", "\\")
    for folder in [top] + [top / n for n in listed]:
        if folder != top:
            sub = (folder / "meson.build").read_text()
            assert all(w in sub for w in ("py_glob", "install_sources", "fs.copyfile")), folder
        out = subprocess.run([sys.executable, "-c", glob, str(folder)],
                             capture_output=True, text=True, check=True).stdout.split()
        present = {p.name for p in folder.glob("*.py")} - {"_build_cffi.py"}
        assert set(out) == present, folder


def test_pyproject():
    p = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert p["build-system"]["build-backend"] == "mesonpy"
    assert {"meson-python", "cffi"} <= {re.split(r"[<>=]", r)[0] for r in p["build-system"]["requires"]}
    assert p["project"]["scripts"]["sph"] == "pysph_front.cli:main"
    deps = {re.split(r"[<>=]", r)[0] for r in p["project"]["dependencies"]}
    assert {"numpy", "cffi", "matplotlib", "tqdm"} <= deps
    args = p["tool"]["meson-python"]["args"]
    assert "-Dtests=false" in args["setup"] and args["install"] == ["--tags=python-runtime"]


def test_readme_commands_and_ci():
    readme = (ROOT / "README.md").read_text()
    blocks = re.findall(r"^    (bash tools/\S+)\s*$", readme, re.M)
    assert blocks[:2] == [QUICKSTART, RUN_TESTS]
    assert "## Using libsph from C" in readme
    assert "(docs/drop2d.png)" in readme and (ROOT / "docs/drop2d.png").stat().st_size > 10000
    ci = (ROOT / ".ci/run").read_text()
    commands = [ln.strip() for ln in ci.splitlines() if ln.strip() and not ln.startswith("#")]
    assert RUN_TESTS in commands or "exec " + RUN_TESTS in commands
    # after it, only the sanitizer run (issue 7)
    assert commands[-1] in (RUN_TESTS, "exec " + RUN_TESTS, "bash tools/run_sanitizers.sh")


def test_scripts_parse_and_do_what_they_say():
    for script in ("tools/quickstart.sh", "tools/run_tests.sh", "tools/setup_env.sh", ".ci/run",
                   "tools/run_sanitizers.sh", "tools/run_valgrind.sh", "tools/fuzz.sh"):
        subprocess.run(["bash", "-n", str(ROOT / script)], check=True)
    qs = (ROOT / "tools/quickstart.sh").read_text()
    assert "pip install --quiet ." in qs and ".venv/bin/sph run" in qs
    rt = (ROOT / "tools/run_tests.sh").read_text()
    assert "meson test" in rt and "--suite c --suite python" in rt and "--suite slow" in rt
    env = (ROOT / "tools/setup_env.sh").read_text()
    for pkg in ("build-essential", "pkg-config", "libgsl-dev", "libhdf5-dev", "python3-dev",
                "python3-venv", "python3-pip", "git"):
        assert pkg in env, pkg
    r = subprocess.run(["bash", str(ROOT / "tools/run_tests.sh"), "--bogus"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "usage" in r.stderr


def test_extension_links_libsph_statically():
    """The extension needs no libsph.so (so no rpath or LD_LIBRARY_PATH)."""
    ext = next(p for p in (ROOT.__class__(pysph_front.__file__).parent).glob("_libsph*.so"))
    out = subprocess.run(["readelf", "-d", str(ext)], capture_output=True, text=True).stdout
    needed = re.findall(r"\(NEEDED\).*\[(.+?)\]", out)
    assert needed and not any(n.startswith("libsph") for n in needed), needed
    # only system folders (Debian's HDF5 lives in .../hdf5/serial), never the build tree
    for path in re.findall(r"R(?:UN)?PATH\).*\[(.+?)\]", out):
        assert all(d.startswith("/usr/") for d in path.split(":")), path


def test_version_check_at_import():
    code = ("import pysph_front.core._native as n\n"
            "n.lib = type('L', (), {'SPH_VERSION_NUMBER': 100, 'sph_version_number': "
            "staticmethod(lambda: 200)})()\n"
            "try:\n    n.check_version()\nexcept ImportError as e:\n    print(e)\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert "0.1.0" in r.stdout and "0.2.0" in r.stdout and "rebuild" in r.stdout
