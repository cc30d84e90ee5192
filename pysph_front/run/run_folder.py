"""What a run folder holds, and how an earlier run there makes room for a
new one without being lost or mixed with it.

The files of a run are its snapshots (and the ``.tmp`` a killed write may
leave), its XDMF index, summary.json, history.csv and its plots (the files
any plot set and ``sph plot --movie`` write, and whatever its summary.json
lists).  Nothing else in the folder (subfolders, a user's own files) is
ever touched.

- ``run_files``: the run's files in a folder (empty: no run there);
- ``remove_run``: delete them, for a run that replaces the earlier one on
  request (``run(overwrite=True)``, ``sph run --force``);
- ``supersede``: a restart in place from step N moves the files that
  describe the run beyond N (later snapshots, XDMF, summary, history,
  plots) into a new subfolder ``superseded_NNNNNNN/``, with its own XDMF.
"""
import json
import pathlib
import re

from ..core.snapshots import list_snapshots, write_xdmf

#: files every run writes, besides snapshots and the XDMF index
RECORDS = ("summary.json", "history.csv")
#: a snapshot write that did not finish (libsph writes path.tmp, then renames)
PARTIAL = re.compile(r"snapshot_\d+\.h5\.tmp$")
SUPERSEDED = "superseded_{step:07d}"


def _listed_files(folder):
    """The plain file names summary.json lists as the run's outputs."""
    try:
        summary = json.loads((folder / "summary.json").read_text())
        names = summary["outputs"]["files"]
    except (OSError, ValueError, KeyError, TypeError):
        return set()
    if not isinstance(names, list):
        return set()
    # only names of files in this folder: never a path that leads elsewhere
    return {n for n in names if isinstance(n, str) and n == pathlib.Path(n).name
            and n not in ("", ".", "..")}


def run_files(folder):
    """The files of the run in ``folder`` (sorted paths); empty when the
    folder holds none or does not exist."""
    folder = pathlib.Path(folder)
    if not folder.is_dir():
        return []
    found = {p for _, p in list_snapshots(folder)}
    found |= {p for p in folder.glob("*.xdmf")}
    found |= {p for p in folder.glob("snapshot_*.h5.tmp") if PARTIAL.search(p.name)}
    from ..plots import all_files      # every plot set's files, and the movie
    for name in {*RECORDS, *all_files(), *_listed_files(folder)}:
        found.add(folder / name)
    return sorted(p for p in found if p.is_file())


def remove_run(folder):
    """Delete the run's files in ``folder`` (see run_files); returns their
    names."""
    files = run_files(folder)
    for p in files:
        p.unlink()
    return [p.name for p in files]


def _new_subfolder(folder, step):
    base = SUPERSEDED.format(step=step)
    sub, k = folder / base, 1
    while sub.exists():
        k += 1
        sub = folder / f"{base}_{k}"
    return sub


def supersede(folder, step):
    """Make room in ``folder`` for its run to continue from ``step``: move
    the snapshots after step, the XDMF index, summary.json, history.csv and
    the plots into a new subfolder superseded_<step>/ (``_2``, ``_3``, ...
    when that exists) and write an XDMF there over the snapshots it holds.
    The snapshots up to step stay.  Returns the subfolder (None: nothing
    to move)."""
    folder = pathlib.Path(folder)
    later = [p for s, p in list_snapshots(folder) if s > step]
    keep = {p for s, p in list_snapshots(folder) if s <= step}
    moving = [p for p in run_files(folder) if p not in keep]
    if not moving:
        return None
    sub = _new_subfolder(folder, step)
    sub.mkdir()
    xdmfs = []
    for p in moving:
        target = sub / p.name
        p.rename(target)
        if p.suffix == ".xdmf":
            xdmfs.append(target)
    # the moved index lists the snapshots kept here too: index what moved
    moved_snaps = [sub / p.name for p in later]
    for x in xdmfs:
        if moved_snaps:
            write_xdmf(x, moved_snaps)
        else:
            x.unlink()
    return sub
