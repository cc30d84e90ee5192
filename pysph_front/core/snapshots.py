"""A run's snapshot series: HDF5 snapshots written by libsph, named by step
(snapshot_0001500.h5), and the XDMF index ParaView opens, rewritten after
every snapshot so an interrupted run still has a valid one."""
import os
import pathlib
import re

from ._native import ffi, lib, text
from .errors import STATUS, RunExistsError, SnapshotIOError, make_error

PATTERN = re.compile(r"snapshot_(\d+)\.h5$")


def snapshot_name(step):
    return f"snapshot_{step:07d}.h5"


def list_snapshots(folder):
    """The snapshots in a folder, sorted by step: [(step, path)]."""
    folder = pathlib.Path(folder)
    found = []
    for p in folder.glob("snapshot_*.h5"):
        m = PATTERN.search(p.name)
        if m:
            found.append((int(m.group(1)), p))
    return sorted(found)


def write_xdmf(xdmf_path, snapshot_paths):
    """Write an XDMF time series over the snapshots (sph_write_xdmf)."""
    keep = [ffi.new("char[]", os.fsencode(p)) for p in snapshot_paths]
    arr = ffi.new("const char *[]", keep) if keep else ffi.NULL
    err = ffi.new("char[]", 1024)
    rc = lib.sph_write_xdmf(os.fsencode(xdmf_path), len(keep), arr, err, 1024)
    if rc != lib.SPH_OK:
        raise make_error(rc, text(err))


class SnapshotSeries:
    """Snapshots of one run in ``folder``, indexed by ``folder/NAME.xdmf``.

    It never deletes: a fresh series (keep_until_step None) needs a folder
    without snapshots, a continued one (a restart in place) adopts the
    snapshots up to keep_until_step and needs none after it.  Making room
    is run_folder's job (remove_run, supersede)."""

    def __init__(self, folder, name, keep_until_step=None):
        self.folder = pathlib.Path(folder)
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:   # a file in the way, no permission, read-only
            raise SnapshotIOError(STATUS["SPH_ERR_IO"],
                                  f"cannot make the output folder {self.folder}: "
                                  f"{exc.strerror or exc}") from None
        self.xdmf = self.folder / f"{name}.xdmf"
        self.paths = []
        others = []
        for step, p in list_snapshots(self.folder):
            if keep_until_step is not None and step <= keep_until_step:
                self.paths.append(p)
            else:
                others.append(p.name)
        if others:
            after = "" if keep_until_step is None else f" after step {keep_until_step}"
            raise RunExistsError(STATUS["SPH_ERR_IO"],
                                 f"{self.folder} holds snapshots{after} of another run "
                                 f"({', '.join(others[:3])}{', ...' if len(others) > 3 else ''})",
                                 folder=self.folder, files=others)
        self.last_step = None

    def write(self, sim):
        path = self.folder / snapshot_name(sim.step_count)
        sim.write(path)
        if path not in self.paths:
            self.paths.append(path)
        self.last_step = sim.step_count
        write_xdmf(self.xdmf, self.paths)
        return path
