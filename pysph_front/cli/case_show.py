"""The fully resolved set-up of a run, for `sph run --dry-run`: every
parameter and option libsph will use (param_groups: those that apply), the
case's own keys, and the run settings, each with its value and where it
came from - "default", the case file and line, "--set KEY=VALUE", a
command-line option (--t-end, --threads, ...) or "snapshot" (a restart).
"""
from ..cases import param_groups
from ..cases.schema import TABLES


def source(case, table, key, snapshot=False):
    """Where ``table.key`` got its value: "--set ..." for an override, the
    file and line for a case-file key (unless the value came from the
    snapshot of a restart), else "snapshot" or "default"."""
    if case is not None and case.has(table, key):
        where = case.where(table, key)
        if where.startswith("override "):
            return "--set " + where[len("override "):]
        if not snapshot:     # "FILE:LINE", the file by name (the title has its path)
            path = str(case.path) if case.path else None
            return case.path.name + where[len(path):] if path and \
                where.startswith(path) else where
    return "snapshot" if snapshot else "default"


def rows(sim, case, settings, snapshot=False, options=None):
    """[(table, key, value, source)] in case-file order: the case's own keys
    (dim, the kernel and EOS names, [particles]), libsph's parameters and
    options, then ``settings`` ({(table, key): (value, source)}: the run
    settings as the command line resolved them).  ``options``: {key:
    source} of libsph keys a command-line option set (--threads)."""
    options = options or {}
    front = {"domain": {"dim": sim.dim}, "kernel": {"name": sim.kernel},
             "eos": {"name": sim.eos}}
    if case is not None and not snapshot:
        front["particles"] = dict(case.tables["particles"])
    groups = param_groups.grouped(sim)
    out = []
    for table in TABLES:
        for key, value in front.get(table, {}).items():
            out.append((table, key, value, source(case, table, key, snapshot)))
        for key, value in groups.get(table, {}).items():
            out.append((table, key, value, options.get(key) or source(case, table, key,
                                                                      snapshot)))
        for (t, key), (value, src) in settings.items():
            if t == table:
                out.append((table, key, value, src))
    return out


def text_lines(title, table_rows):
    """"[table]" groups of "  key = value    source" lines under ``title``."""
    lines = [title]
    width = max((len(k) + len(param_groups.text(v)) for _, k, v, _ in table_rows), default=0)
    current = None
    for table, key, value, src in table_rows:
        if table != current:
            lines.append(f"[{table}]")
            current = table
        item = f"{key} = {param_groups.text(value)}"
        lines.append(f"  {item:<{width + 3}}  {src}")
    return lines
