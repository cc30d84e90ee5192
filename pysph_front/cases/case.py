"""Case files: finding, reading and checking them.

A case is a TOML file with the tables of cases.schema.  ``read_case`` parses
it into a Case; ``Case.validate`` checks every key and type against the
schema and libsph's key lists, and every error names the file, the line and
the valid keys.  Overrides (``load_case(name, eta=2)``, ``sph run --set
physics.eta=2``) go through the same checks.  ``peek`` reads the values
needed before validation (dim, kernel, eos: they choose the keys), and
``run_settings`` what [run] and [output] say about running.  The particles
are cases.particles' job; building the Simulation is run.load's.
"""
import difflib
import pathlib
import re
import tomllib

from ..core.errors import (STATUS, CaseError, CaseKeyError, CaseNotFoundError, CaseSyntaxError,
                           CaseTypeError)
from . import schema

DEFAULT_CASE = "drop2d"
#: the case files installed with the package (cases/meson.build): this folder
PACKAGE_CASES = pathlib.Path(__file__).resolve().parent


def case_dirs():
    """Folders searched for cases by name: ./cases first, then the cases
    shipped with the package."""
    return [pathlib.Path.cwd() / "cases", PACKAGE_CASES]


def list_cases():
    """{name: path} of every case found by name."""
    found = {}
    for folder in reversed(case_dirs()):
        for p in sorted(folder.glob("*.toml")) if folder.is_dir() else []:
            found[p.stem] = p
    return dict(sorted(found.items()))


def find_case(name_or_path=None):
    """The path of a case: an existing file, or a name from list_cases()."""
    name_or_path = DEFAULT_CASE if name_or_path is None else str(name_or_path)
    p = pathlib.Path(name_or_path)
    if p.is_file():
        return p
    cases = list_cases()
    if p.suffix == "" and p.name == name_or_path and name_or_path in cases:
        return cases[name_or_path]
    raise CaseNotFoundError(
        STATUS["SPH_ERR_IO"],
        f"no case file '{name_or_path}' (not a file, and not a case name); "
        f"cases: {', '.join(cases) or '(none found)'}")


def find_line(text, table, key):
    """The 1-based line where ``key`` of ``[table]`` is set, or None
    (tomllib reports no positions, so scan the text)."""
    current = None
    want = f"{table}.{key}" if table else key
    for no, line in enumerate(text.splitlines(), 1):
        head = re.match(r"\s*\[\s*([A-Za-z0-9_.\-]+)\s*\]", line)
        if head:
            current = head.group(1)
            continue
        m = re.match(r"""\s*(["']?)([A-Za-z0-9_.\-]+)\1\s*=""", line)
        if m:
            full = f"{current}.{m.group(2)}" if current else m.group(2)
            if full == want:
                return no
    return None


def _suggest(word, choices):
    close = difflib.get_close_matches(word, list(choices), n=1)
    return f" (did you mean '{close[0]}'?)" if close else ""


class Case:
    """A parsed case: ``tables[table][key]`` holds what the file (and the
    overrides) set; ``where(table, key)`` says where, for messages."""

    def __init__(self, name, path, text, data):
        self.name = name
        self.path = path
        self.text = text
        self.root = {k: v for k, v in data.items() if not isinstance(v, dict)}
        self.tables = {t: {} for t in schema.TABLES}
        self._where = {}
        self._raw = data

    # ---- locations -------------------------------------------------------
    def where(self, table, key=None):
        """"FILE:LINE" of a key (or, key None, of a table's header; table
        None, of a top-level key), or "override KEY=VALUE" for overrides."""
        if (table, key) in self._where:
            return self._where[(table, key)]
        label = str(self.path) if self.path else f"case '{self.name}'"
        line = None
        if self.text and key is not None:
            line = find_line(self.text, table, key)
        elif self.text:
            for no, text in enumerate(self.text.splitlines(), 1):
                if re.match(rf"\s*\[\s*{re.escape(table)}\s*\]", text):
                    line = no
                    break
        return f"{label}:{line}" if line else label

    def get(self, table, key, default=None):
        return self.tables[table].get(key, default)

    def unchecked(self, table, key, default=None):
        """``key`` of ``[table]`` as the file wrote it, before (or without)
        validate; ``default`` when absent or when ``table`` is not a table."""
        values = self._raw.get(table)
        return values.get(key, default) if isinstance(values, dict) else default

    def has(self, table, key):
        return key in self.tables[table]

    # ---- checking ----------------------------------------------------------
    def validate(self, lib_keys):
        """Check the raw data against the schema; fill ``tables``.  lib_keys
        as in schema.valid_keys."""
        for key, value in self._raw.items():
            if isinstance(value, dict):
                if key not in schema.TABLES:
                    raise CaseKeyError(
                        STATUS["SPH_ERR_UNKNOWN_KEY"],
                        f"{self.where(key)}: unknown table [{key}]{_suggest(key, schema.TABLES)}; "
                        f"tables: {', '.join(f'[{t}]' for t in schema.TABLES)}")
                for k, v in value.items():
                    self._set(key, k, v, lib_keys, None)
            elif key in schema.ROOT_KEYS:
                self.check_type("", key, value, schema.ROOT_KEYS[key], None)
            else:
                raise CaseKeyError(
                    STATUS["SPH_ERR_UNKNOWN_KEY"],
                    f"{self.where(None, key)}: unknown top-level key '{key}'; valid: "
                    f"{', '.join(schema.ROOT_KEYS)} and the tables "
                    f"{', '.join(f'[{t}]' for t in schema.TABLES)}")
        if self.has("run", "t_end") and self.has("run", "steps"):
            raise CaseError(STATUS["SPH_ERR_OPTION"],
                            f"{self.where('run', 'steps')}: [run] sets both t_end and steps; "
                            "give one of them")
        return self

    def _set(self, table, key, value, lib_keys, origin):
        valid = schema.valid_keys(table, lib_keys)
        if key not in valid:
            elsewhere = [t for t in schema.TABLES if key in schema.valid_keys(t, lib_keys)]
            hint = f" ('{key}' belongs in [{elsewhere[0]}])" if elsewhere \
                else _suggest(key, valid)
            at = origin or self.where(table, key)
            raise CaseKeyError(
                STATUS["SPH_ERR_UNKNOWN_KEY"],
                f"{at}: unknown key '{key}' in [{table}]{hint}; valid keys in "
                f"[{table}]: {', '.join(sorted(valid, key=str.lower)) or '(none)'}")
        self.check_type(table, key, value, valid[key], origin)
        self.tables[table][key] = value
        if origin:
            self._where[(table, key)] = origin

    def check_type(self, table, key, value, kind, origin):
        """Raise CaseTypeError unless ``value`` is of schema type ``kind``;
        the message names ``origin`` (or the key's file and line)."""
        if not schema.type_ok(kind, value):
            at = origin or self.where(table or None, key)
            name = f"[{table}] {key}" if table else key
            raise CaseTypeError(
                STATUS["SPH_ERR_RANGE"],
                f"{at}: {name} must be {schema.TYPE_WORDS[kind]}, got {value!r}")

    def override(self, key, value, lib_keys):
        """Apply one override; key is "table.key", a key unique to one
        table, or an alias ("kernel", "eos").  Returns (table, key)."""
        origin = f"override {key}={value!r}"
        if key in schema.ALIASES:
            table, k = schema.ALIASES[key]
        elif "." in key:
            table, _, k = key.partition(".")
            if table not in schema.TABLES:
                raise CaseKeyError(STATUS["SPH_ERR_UNKNOWN_KEY"],
                                   f"{origin}: unknown table [{table}]; tables: "
                                   + ", ".join(schema.TABLES))
        else:
            tables = [t for t in schema.TABLES if key in schema.valid_keys(t, lib_keys)]
            if len(tables) != 1:
                every = sorted({k for t in schema.TABLES
                                for k in schema.valid_keys(t, lib_keys)}, key=str.lower)
                why = (f"is in several tables ({', '.join(tables)}): write TABLE.{key}"
                       if tables else f"is not a key of any table{_suggest(key, every)}; "
                       f"keys: {', '.join(every)}")
                raise CaseKeyError(STATUS["SPH_ERR_UNKNOWN_KEY"], f"{origin}: '{key}' {why}")
            table, k = tables[0], key
        self._set(table, k, value, lib_keys, origin)
        if table == "run" and k in ("t_end", "steps"):   # one replaces the other
            self.tables["run"].pop("steps" if k == "t_end" else "t_end", None)
        return table, k


def peek(case, overrides, table, key, aliases, default):
    """(value, where) of a key needed before validation (dim, kernel, eos):
    an override by "table.key" or by one of ``aliases`` first, else the
    file's value, else ``default``."""
    for k in (f"{table}.{key}", *aliases):
        if k in overrides:
            return overrides[k], f"override {k}={overrides[k]!r}"
    return case.unchecked(table, key, default), case.where(table, key)


def run_settings(case):
    """What [run] and [output] say about running: t_end, steps,
    snapshot_every, out, plots."""
    return {
        "t_end": case.get("run", "t_end"),
        "steps": case.get("run", "steps"),
        "snapshot_every": case.get("output", "snapshot_every"),
        "out": case.get("output", "dir", f"runs/{case.name}"),
        "plots": case.get("output", "plots", True),
    }


def read_case(name_or_path=None):
    """Parse a case file (unchecked: call validate)."""
    path = find_case(name_or_path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise CaseNotFoundError(STATUS["SPH_ERR_IO"], f"{path}: {exc.strerror}") from None
    except UnicodeDecodeError as exc:   # a binary file (a snapshot, an image, ...)
        raise CaseSyntaxError(STATUS["SPH_ERR_FORMAT"],
                              f"{path}: not a case file (TOML text): byte {exc.start} is not "
                              "UTF-8") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseSyntaxError(STATUS["SPH_ERR_FORMAT"],
                              f"{path}: not valid TOML: {exc}") from None
    return Case(path.stem, path, text, data)


def parse_value(text):
    """A command-line value as TOML would read it ("1.5" -> 1.5, "true" ->
    True, "[20, 20]" -> list); anything else is a string."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text
