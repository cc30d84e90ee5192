"""Particles from a file: positions, and optionally velocity, mass and
temperature, for a case with ``[particles] shape = "file"`` (or a script).

    data = read_particles("drop.npz", dim=2)      # {"position": (n, 2), ...}
    sim.add_particles(data["position"], data.get("velocity"), ...)

Formats, chosen by the file's extension:

``.npy``
    one array of positions, n x dim (or n in 1D).
``.npz``
    arrays named ``position`` (or the name ``dataset`` gives), ``velocity``,
    ``mass``, ``temperature``: the field names, so ``np.savez(f,
    **sim.fields())`` is read back.
``.csv``
    a header line naming the columns ``x, y, z`` (as many as the dimension),
    optionally ``vx, vy, vz``, ``mass``, ``temperature``; lines starting
    with ``#`` are comments.
``.h5``, ``.hdf5``
    the dataset ``/Particles/position`` (or ``dataset``) and, beside it in
    the same group, ``velocity``, ``mass``, ``temperature``: the layout of a
    libsph snapshot.  A snapshot is read through libsph's own reader, so it
    needs nothing more; any other HDF5 file needs h5py (an optional
    dependency: pysph_front does not need it otherwise).

Only those four fields are read; other arrays, datasets or columns (density,
id, ...) are ignored.  Every array is checked (shape against the dimension
and the number of particles, numbers, finite, mass and temperature > 0) and
a problem raises ParticleError (SnapshotIOError for a file that cannot be
read) naming the file and the array, dataset or column.
"""
import csv
import pathlib

import numpy as np

from ..core.errors import STATUS, ParticleError, SnapshotIOError, SphError

#: the fields a particle file may hold, in the order add_particles takes them
FIELDS = ("position", "velocity", "mass", "temperature")
VECTOR_FIELDS = ("position", "velocity")
#: where a libsph snapshot keeps its positions (base/hdf5_util.h: SNAP_PARTICLES)
SNAPSHOT_POSITION = "/Particles/position"
AXES = "xyz"
CSV_COLUMNS = {"position": tuple(AXES), "velocity": tuple(f"v{a}" for a in AXES),
               "mass": ("mass",), "temperature": ("temperature",)}


def _bad(path, what, problem):
    return ParticleError(STATUS["SPH_ERR_PARTICLES"], f"{path}: {what}: {problem}")


def _unreadable(path, problem):
    return SnapshotIOError(STATUS["SPH_ERR_IO"], f"{path}: {problem}")


def read_particles(path, dim, dataset=None):
    """{field: array} read from ``path`` for a ``dim``-dimensional run:
    ``position`` (n x dim) always, ``velocity`` (n x dim), ``mass`` and
    ``temperature`` (n) where the file holds them.  ``dataset`` names the
    positions in an .npz (default "position") or HDF5 file (default
    "/Particles/position")."""
    path = pathlib.Path(path)
    if dim not in (1, 2, 3):
        raise ValueError(f"dim must be 1, 2 or 3, got {dim!r}")
    reader = READERS.get(path.suffix.lower())
    if reader is None:
        raise _unreadable(path, f"unknown particle file extension '{path.suffix}'; "
                                f"particle files: {', '.join(READERS)}")
    if not path.is_file():
        raise _unreadable(path, "no such file" if not path.exists() else "not a file")
    if dataset is not None and reader in (_read_npy, _read_csv):
        raise _bad(path, f"dataset {dataset!r}",
                   "a dataset name applies to .npz and HDF5 files only")
    raw = reader(path, dim, dataset)
    return _checked(path, raw, dim)


# ---- the formats: each returns {field: (array, label)} ---------------------
def _load_numpy(path, **kw):
    try:
        return np.load(path, allow_pickle=False, **kw)
    except (OSError, ValueError, EOFError) as exc:
        raise _unreadable(path, f"not a readable numpy file ({exc})") from None


def _read_npy(path, dim, dataset):
    array = _load_numpy(path)
    if not isinstance(array, np.ndarray):
        array.close()
        raise _unreadable(path, "an .npz archive, not a single array: name it .npz")
    return {"position": (array, "the array")}


def _read_npz(path, dim, dataset):
    name = "position" if dataset is None else dataset
    npz = _load_numpy(path)
    if not hasattr(npz, "files"):
        raise _unreadable(path, "a single array, not an .npz archive: name it .npy")
    with npz:
        if name not in npz.files:
            raise _bad(path, f"array {name!r}",
                       f"missing; arrays: {', '.join(npz.files) or '(none)'}")
        try:
            out = {"position": (npz[name], f"array {name!r}")}
            for field in FIELDS[1:]:
                if field in npz.files:
                    out[field] = (npz[field], f"array {field!r}")
        except ValueError as exc:       # e.g. an object array (needs pickle)
            raise _unreadable(path, f"cannot read its arrays ({exc})") from None
    return out


def _csv_rows(path):
    """(header line number, header cells, [(line number, cells)])."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            lines = [(no, line) for no, line in enumerate(f, 1)
                     if line.strip() and not line.lstrip().startswith("#")]
    except (OSError, UnicodeDecodeError) as exc:
        raise _unreadable(path, f"cannot read it as CSV text ({exc})") from None
    if not lines:
        raise _bad(path, "header", "the file is empty (needs a header line such as 'x,y')")
    parsed = list(csv.reader(line for _, line in lines))
    header = [cell.strip().lower() for cell in parsed[0]]
    return lines[0][0], header, [(no, cells) for (no, _), cells in zip(lines[1:], parsed[1:])]


def _is_number(text):
    try:
        float(text)
    except ValueError:
        return False
    return True


def _read_csv(path, dim, dataset):
    head_line, header, rows = _csv_rows(path)
    known = {c for cols in CSV_COLUMNS.values() for c in cols}
    if all(_is_number(c) for c in header):
        raise _bad(path, f"line {head_line}", "numbers, not a header: a CSV particle file "
                   f"starts with a line naming its columns ({', '.join(AXES[:dim])}, ...)")
    seen = set()
    for name in header:
        if name in seen:
            raise _bad(path, f"column {name!r}", f"appears twice in the header (line {head_line})")
        seen.add(name)
    for axis in AXES[dim:]:
        for field, prefix in (("position", ""), ("velocity", "v")):
            if prefix + axis in seen:
                raise _bad(path, f"column {prefix + axis!r}",
                           f"a {field} component of {AXES.index(axis) + 1}D, but the case is "
                           f"{dim}D ([domain] dim = {dim})")
    wanted = {field: cols[:dim] if field in VECTOR_FIELDS else cols
              for field, cols in CSV_COLUMNS.items()}
    out = {}
    for field, cols in wanted.items():
        present = [c for c in cols if c in seen]
        if not present and field != "position":
            continue
        if len(present) != len(cols):
            missing = [c for c in cols if c not in seen]
            raise _bad(path, f"column{'s' if len(missing) > 1 else ''} {', '.join(missing)}",
                       f"missing ({field} in {dim}D needs the columns {', '.join(cols)}; "
                       f"the header, line {head_line}: {', '.join(header)})")
        out[field] = cols
    table = np.empty((len(rows), len(header)))
    for i, (no, cells) in enumerate(rows):
        if len(cells) != len(header):
            raise _bad(path, f"line {no}", f"{len(cells)} values, but the header (line "
                                           f"{head_line}) has {len(header)} columns")
        for j, cell in enumerate(cells):
            if header[j] not in known:
                continue           # an ignored column need not hold numbers
            try:
                table[i, j] = float(cell)
            except ValueError:
                raise _bad(path, f"line {no}, column {header[j]!r}",
                           f"{cell.strip()!r} is not a number") from None
    index = {name: j for j, name in enumerate(header)}
    return {field: (table[:, [index[c] for c in cols]] if field in VECTOR_FIELDS
                    else table[:, index[cols[0]]], f"column{'s' * (len(cols) > 1)} "
                                                   f"{', '.join(cols)}")
            for field, cols in out.items()}


def _read_hdf5(path, dim, dataset):
    snapshot_error = None
    if dataset in (None, SNAPSHOT_POSITION):
        try:
            return _read_snapshot(path)
        except SphError as exc:       # not a snapshot, or one libsph cannot restore
            snapshot_error = exc.message
    try:
        import h5py
    except ImportError:
        why = (f"not readable as a libsph snapshot ({snapshot_error}); other HDF5 files need "
               "h5py (pip install h5py)" if snapshot_error else
               f"dataset {dataset!r}: reading a named dataset needs h5py (pip install h5py); "
               "a libsph snapshot is read without it (leave out [particles] dataset)")
        raise _unreadable(path, why) from None
    return _read_h5py(h5py, path, dataset or SNAPSHOT_POSITION)


def _read_snapshot(path):
    """The fields of a libsph snapshot, through libsph's reader (checks the
    format and needs no h5py)."""
    from ..core.simulation import SimulationBase
    with SimulationBase.read(path) as sim:
        label = f"dataset {SNAPSHOT_POSITION.rsplit('/', 1)[0]}/%s (a {sim.dim}D libsph snapshot)"
        return {field: (sim.field(field), label % field) for field in FIELDS}


def _read_h5py(h5py, path, name):
    try:
        f = h5py.File(path, "r")
    except OSError as exc:
        raise _unreadable(path, f"not a readable HDF5 file ({exc})") from None
    with f:
        node = f.get(name)
        if node is None:
            names = []
            f.visititems(lambda n, obj: names.append("/" + n)
                         if isinstance(obj, h5py.Dataset) else None)
            raise _bad(path, f"dataset {name!r}",
                       f"missing; datasets: {', '.join(names[:20]) or '(none)'}"
                       f"{' ...' if len(names) > 20 else ''}")
        if not isinstance(node, h5py.Dataset):
            raise _bad(path, f"dataset {name!r}", "a group, not a dataset"
                       + (f" (its positions: {node.name}/position)" if "position" in node else ""))
        out = {"position": (node[()], f"dataset {node.name!r}")}
        group = node.parent
        for field in FIELDS[1:]:
            sibling = group.get(field)
            if isinstance(sibling, h5py.Dataset):
                out[field] = (sibling[()], f"dataset {sibling.name!r}")
    return out


READERS = {".npy": _read_npy, ".npz": _read_npz, ".csv": _read_csv,
           ".h5": _read_hdf5, ".hdf5": _read_hdf5}


# ---- checks common to every format -----------------------------------------
def _as_float(path, label, a):
    a = np.asarray(a)
    if a.dtype.kind not in "biuf":
        raise _bad(path, label, f"holds {a.dtype} values, not numbers")
    return a.astype(np.float64)


def _checked(path, raw, dim):
    out = {}
    n = None
    for field in FIELDS:
        if field not in raw:
            continue
        array, label = raw[field]
        what = f"{label} ({field})" if field not in label else label
        a = _as_float(path, what, array)
        if field in VECTOR_FIELDS:
            if dim == 1 and a.ndim == 1:
                a = a.reshape(-1, 1)
            if a.ndim != 2 or a.shape[1] != dim:
                if a.ndim == 2 and 1 <= a.shape[1] <= 3:
                    raise _bad(path, what, f"{a.shape[1]}D vectors (shape {a.shape}), but the "
                                           f"case is {dim}D ([domain] dim = {dim})")
                raise _bad(path, what, f"shape {a.shape}, must be (n, {dim})")
        elif a.ndim != 1:
            raise _bad(path, what, f"shape {a.shape}, must be (n,): one value per particle")
        if n is None:
            n = a.shape[0]
            if n == 0:
                raise _bad(path, what, "no particles")
        elif a.shape[0] != n:
            raise _bad(path, what, f"{a.shape[0]} rows, but the positions have {n}")
        bad = ~np.isfinite(a) if a.ndim == 1 else ~np.isfinite(a).all(axis=1)
        if bad.any():
            raise _bad(path, what, f"{int(bad.sum())} row(s) with NaN or inf, the first is "
                                   f"row {int(np.argmax(bad))}")
        if field in ("mass", "temperature") and not (a > 0).all():
            first = int(np.argmax(~(a > 0)))
            raise _bad(path, what, f"row {first} is {a[first]:g}; {field} must be > 0")
        out[field] = a
    return out

