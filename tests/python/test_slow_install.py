"""The quick start for real: tools/quickstart.sh in a copy of the
repository (Debian packages are only installed where missing), then the
installed `sph` and `import pysph_front` from another folder with no
PYTHONPATH: the installed package finds libsph by itself."""
import json
import os
import shutil
import subprocess

from conftest import ROOT


def repo_copy(dest):
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT,
                           capture_output=True, text=True, check=True).stdout.split("\n")
    for f in filter(None, files):
        src = ROOT / f
        if src.is_file():
            (dest / f).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / f)
    return dest


def clean_env():
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "SPH_SOURCE_ROOT", "MPLBACKEND", "VIRTUAL_ENV")}
    return env


def test_quickstart_and_installed_package(tmp_path):
    repo = repo_copy(tmp_path / "repo")
    r = subprocess.run(["bash", "tools/quickstart.sh", "--steps", "200", "--no-progress"],
                       cwd=repo, env=clean_env(), capture_output=True, text=True, timeout=1500)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert "Outputs are in runs/drop2d/" in r.stdout
    out = repo / "runs" / "drop2d"
    for f in ("drop2d.xdmf", "summary.json", "particles.png", "snapshot_0000200.h5"):
        assert (out / f).exists(), f
    assert json.loads((out / "summary.json").read_text())["step"] == 200

    venv = repo / ".venv"
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    code = ("import pysph_front, pathlib; "
            "print(pathlib.Path(pysph_front.__file__).parent); print(pysph_front.kernels())")
    r = subprocess.run([str(venv / "bin/python"), "-c", code], cwd=elsewhere, env=clean_env(),
                       capture_output=True, text=True, check=True)
    pkg = r.stdout.split("\n")[0]
    assert "site-packages" in pkg and "hyperbolic" in r.stdout
    r = subprocess.run([str(venv / "bin/sph"), "run", "--steps", "20", "--no-plots",
                        "--no-progress"], cwd=elsewhere, env=clean_env(),
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (elsewhere / "runs/drop2d/snapshot_0000020.h5").exists()
    r = subprocess.run([str(venv / "bin/sph"), "info",
                        str(elsewhere / "runs/drop2d/snapshot_0000020.h5")],
                       env=clean_env(), capture_output=True, text=True, check=True)
    assert "400 particles" in r.stdout
    # the wheel holds the Python package only: no C library, headers or tests
    site = venv / "lib"
    names = {p.name for p in site.rglob("*")}
    assert not {"libsph.a", "sph.h", "libsph.pc"} & names
    assert not any(n.startswith("libsph.so") for n in names)
