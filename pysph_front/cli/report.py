"""The validation report: run every validation, write report/README.md.

    sph report [--quick] [--out report] [--work runs/report] [--only NAME[,NAME..] ...]
    python -m pysph_front report --quick

Each module of pysph_front.validation (found by ``discover()``) runs its
cases in ``WORK/<module>/`` and returns a Result (rows of the table,
figures, text).  The report folder gets

    README.md      one table of every row (case, quantity, law or claim
                   with its tolerance, our value, error, where the
                   tolerance comes from, verdict: pass / fail / measured),
                   the header's counts of each verdict, the run times and
                   the command that regenerates it, then one section per
                   validation (its text and figures)
    *.png          the figures, copied from the run folders as
                   <module>_<name>.png
    results.json   the same rows and times, for scripts and tests

A validation that raises does not stop the report: its section says what
failed and its row reads "failed", so a broken case is visible, not hidden.
Run outputs (snapshots) stay in WORK, which is not part of the report.

``--only NAME[,NAME..]`` runs the named validations and updates the report
already in the folder when it is of the same mode (its results.json): the
other validations keep their sections, rows, texts and figures, the README
and results.json are written again with every section in report order, and
the header counts and the total run time (the sum of the sections' times)
cover them all.  Without such a report (none, or the other mode) only the
named sections are written, as without --only.  A report written before rows carried verdicts (rows with
an "ok" flag) is not merged: --only then writes the named sections alone.
"""
import dataclasses
import json
import os
import pathlib
import platform
import shutil
import sys
import time
import traceback

from ..validation import BASES, FAIL, MEASURED, PASS, Result, Row, VERDICTS, discover

#: the columns of the report table
COLUMNS = ("case", "quantity", "law or claim, with its tolerance", "ours", "error",
           "tolerance from", "verdict")

#: how the verdict column reads
VERDICT_CELL = {PASS: "pass", FAIL: "**fail**", MEASURED: "measured"}


class UnknownValidation(ValueError):
    """--only named a validation that discover() does not find."""


def module_name(mod):
    """The short name of a validation module ("formation")."""
    return mod.__name__.rsplit(".", 1)[-1]


def _cell(text):
    """A markdown table cell: no newlines, escaped pipes."""
    return " ".join(str(text).split()).replace("|", "\\|")


def format_table(rows):
    """The markdown table of report rows (Row objects or dicts)."""
    lines = ["| " + " | ".join(COLUMNS) + " |",
             "|" + "|".join("---" for _ in COLUMNS) + "|"]
    for r in rows:
        r = r if isinstance(r, dict) else dataclasses.asdict(r)
        cells = [r["case"], r["quantity"], r["law"], r["ours"], r["error"],
                 r["basis"] or "-", VERDICT_CELL[r["verdict"]]]
        lines.append("| " + " | ".join(_cell(c) for c in cells) + " |")
    return "\n".join(lines)


def _fmt_seconds(s):
    if s < 90:
        return f"{s:.0f} s"
    return f"{s / 60:.1f} min"


def run_validation(mod, mode, work, log=print):
    """Run one validation: (Result, seconds).  A failure becomes a Result
    with a failed row and the traceback in its text."""
    name = module_name(mod)
    out_dir = pathlib.Path(work) / name
    out_dir.mkdir(parents=True, exist_ok=True)
    log(f"sph report: {name} ({mode}) ...")
    t0 = time.perf_counter()
    try:
        res = mod.validate(mode, out_dir)
        if not isinstance(res, Result):
            raise TypeError(f"{mod.__name__}.validate returned {type(res).__name__}, "
                            "not a validation.Result")
        res.rows = [_normalised(r) for r in res.rows]
        if not res.rows:
            res.rows = [Row(name, "validation rows", "at least one row", "none",
                            "validate() returned no rows", FAIL, "claim")]
    except Exception as exc:  # one broken validation must not hide the others
        tb = traceback.format_exc()
        res = Result(rows=[Row(name, "validation run", "runs to the end", "failed",
                               f"{type(exc).__name__}: {exc}", FAIL, "claim")],
                     text=f"**The validation failed**:\n\n```\n{tb}```\n")
    seconds = time.perf_counter() - t0
    if not res.seconds:
        res.seconds = seconds
    log(f"sph report: {name} done in {_fmt_seconds(seconds)}, {len(res.rows)} row(s)")
    return res, seconds


def _normalised(row):
    """A Row of plain str cells (validations may hand numpy scalars or
    numbers; results.json and the table want text).  A dict without a
    verdict (or with an unknown one) raises: no row passes by default."""
    if isinstance(row, dict):
        row = Row(**row)
    return Row(*(str(getattr(row, f)) for f in ("case", "quantity", "law", "ours", "error")),
               verdict=str(row.verdict), basis=str(row.basis))


def verdict_counts(rows):
    """{verdict: count} over every verdict (zeros included), and {basis:
    count} of the pass rows."""
    counts = {v: sum(1 for r in rows if r.verdict == v) for v in VERDICTS}
    bases = {b: sum(1 for r in rows if r.verdict == PASS and r.basis == b) for b in BASES}
    return counts, bases


def counts_sentence(rows):
    """'192 rows: 138 pass, 12 fail, 42 measured' with what the passes
    were judged against."""
    counts, bases = verdict_counts(rows)
    text = (f"{len(rows)} rows: {counts[PASS]} pass, {counts[FAIL]} fail, "
            f"{counts[MEASURED]} measured")
    if counts[PASS]:
        text += (f" (the passes: {bases['law']} against a physics law, {bases['claim']} "
                 f"against a claim of the paper or docs/cases.md, {bases['regression']} within a "
                 "regression bound fitted to libsph's own runs)")
    return text


def copy_figures(name, res, out):
    """Copy the result's PNGs into the report folder: the new names."""
    names = []
    for fig in res.figures:
        src = pathlib.Path(fig)
        if not src.is_file():
            continue
        dst = out / (src.name if src.name.startswith(f"{name}_") else f"{name}_{src.name}")
        if src.resolve() != dst.resolve():
            shutil.copyfile(src, dst)
        names.append(dst.name)
    return names


def command_line(mode, out, only=None):
    """The command that regenerates the report."""
    cmd = "sph report" + (" --quick" if mode == "quick" else "")
    if str(out) != "report":
        cmd += f" --out {out}"
    names = split_only(only)
    if names:
        cmd += f" --only {','.join(names)}"
    return cmd


def _other_mode(command, mode):
    """The command of the other mode, same options."""
    if mode == "quick":
        return command.replace("sph report --quick", "sph report", 1)
    return command.replace("sph report", "sph report --quick", 1)


def _machine():
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:
        cores = os.cpu_count()
    threads = os.environ.get("OMP_NUM_THREADS")
    return (f"{platform.machine()}, {cores} core(s) available"
            + (f", OMP_NUM_THREADS={threads}" if threads else "")
            + f", Python {platform.python_version()}")


def render(sections, mode, command, total_seconds, version=""):
    """README.md text.  sections: [(module name, title, Result, seconds,
    figure names)]."""
    rows = [r for _, _, res, _, _ in sections for r in res.rows]
    out = ["# libsph validation report", "",
           f"Every case of the seed paper (Yang, Liu & Peng 2014) and every law it must "
           f"obey, with our measured value next to it.  Mode **{mode}**"
           + (" (small drops, short runs: a smoke test of the numbers; the full report "
              "quotes the resolutions the case files document)" if mode == "quick" else "")
           + f"; {counts_sentence(rows)}.  **pass** / **fail**: the measured value "
           "against the law or claim at the tolerance its row states; **measured**: a "
           "number reported for information, with no law to compare it with (the sections "
           "below say what disagrees and why).  The column \"tolerance from\" says whether "
           "a pass / fail row is judged by a physics law, a claim of the paper or docs/cases.md, "
           "or a regression bound (a band fitted to libsph's own runs: it guards against "
           "change, not against the law).", "",
           "Regenerate (from the repository root, with pysph_front importable):", "",
           f"    {command:<27s} # this report ({_fmt_seconds(total_seconds)} here)",
           f"    {_other_mode(command, mode):<27s} # "
           + ("the full resolutions (see the run times of a full report)" if mode == "quick"
              else "small drops, short runs: a few minutes"), "",
           f"Total run time {_fmt_seconds(total_seconds)} on {_machine()}"
           + (f"; libsph {version}" if version else "") + ".", "",
           "## Results", "", format_table(rows), "",
           "## Run times", "", "| validation | wall time |", "|---|---|"]
    for name, title, _, secs, _ in sections:
        out.append(f"| [{_cell(name)}](#{_anchor(title)}) | {_fmt_seconds(secs)} |")
    out.append(f"| **total** | {_fmt_seconds(total_seconds)} |")
    out.append("")
    for name, title, res, secs, figs in sections:
        out += [f"## {title}", "", f"*Module `pysph_front.validation.{name}`, "
                f"{_fmt_seconds(secs)}.*", ""]
        if res.text:
            out += [res.text.strip(), ""]
        for f in figs:
            out += [f"![{f}]({f})", ""]
    return "\n".join(out).rstrip() + "\n"


def _anchor(title):
    """The GitHub anchor of a '## title' heading."""
    keep = "".join(c for c in title.lower() if c.isalnum() or c in " -_")
    return keep.replace(" ", "-")


def split_only(only):
    """The module names of --only values: repeated options and/or commas
    ("laplace,collision"), in the order given, without duplicates."""
    names = []
    for item in ([only] if isinstance(only, str) else only or []):
        for name in str(item).split(","):
            name = name.strip()
            if name and name not in names:
                names.append(name)
    return names


def readme_texts(text):
    """The section texts of a README.md that render() wrote: {module name:
    text}, the text between a section's "*Module ...*" line and its figure
    links (for a results.json written before it held the texts)."""
    import re
    marks = list(re.finditer(r"^## .*\n\n\*Module `pysph_front\.validation\.(\w+)`, "
                             r"[^\n]*\*$", text, re.M))
    texts = {}
    for k, m in enumerate(marks):
        end = marks[k + 1].start() if k + 1 < len(marks) else len(text)
        lines = text[m.end():end].strip().split("\n")
        while lines and (not lines[-1].strip()
                         or re.fullmatch(r"!\[([^\]]*)\]\(\1\)", lines[-1].strip())):
            lines.pop()
        texts[m.group(1)] = "\n".join(lines).strip()
    return texts


def previous_sections(out, mode):
    """The sections of the report already in ``out`` when it is of this mode:
    {name: (title, Result, seconds, figure names)} read from its
    results.json (a section's text from its README.md where results.json
    has none); None when there is none, it is unreadable or of the other
    mode."""
    try:
        data = json.loads((pathlib.Path(out) / "results.json").read_text())
        if data.get("mode") != mode:
            return None
        try:
            old_texts = readme_texts((pathlib.Path(out) / "README.md").read_text())
        except OSError:
            old_texts = {}
        sections = {}
        for v in data["validations"]:
            rows = [_normalised(Row(**r)) for r in v["rows"]]
            secs = float(v.get("seconds") or 0.0)
            text = v["text"] if "text" in v else old_texts.get(v["name"], "")
            res = Result(rows=rows, text=text or "", seconds=secs)
            sections[v["name"]] = (v.get("title", v["name"]), res, secs,
                                   [str(f) for f in v.get("figures", [])])
        return sections
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return None


def write_report(mode="full", out="report", work=None, only=None, modules=None, log=print):
    """Run the validations and write the report folder.  Returns the path of
    README.md.  modules: the validation modules (default: discover());
    only: restrict to these module names (a list; an entry may hold several
    names separated by commas).  With ``only`` and a report of the same mode
    in ``out`` that report is updated: the other validations' sections are
    kept (read from its results.json, their figures left in place) and the
    whole report is written again in report order."""
    out = pathlib.Path(out)
    work = pathlib.Path(work) if work is not None else pathlib.Path("runs") / "report"
    mods = list(discover() if modules is None else modules)
    only = split_only(only)
    previous = None
    if only:
        unknown = [n for n in only if n not in {module_name(m) for m in mods}]
        if unknown:
            raise UnknownValidation(f"no validation named {', '.join(sorted(unknown))}; "
                             f"validations: {', '.join(module_name(m) for m in mods)}")
        previous = previous_sections(out, mode)
    out.mkdir(parents=True, exist_ok=True)
    # the sections of an updated report that stay, and their figures
    kept = {} if previous is None else {
        module_name(m): previous[module_name(m)] for m in mods
        if module_name(m) not in only and module_name(m) in previous}
    keep_figs = {f for _, _, _, figs in kept.values() for f in figs}
    for old in out.glob("*.png"):       # figures of an earlier report (or run again)
        if old.name not in keep_figs:
            old.unlink()
    t0 = time.perf_counter()
    sections = []
    for mod in mods:
        name = module_name(mod)
        title = getattr(mod, "TITLE", name)
        if name in kept:
            _, res, secs, figs = kept[name]
            sections.append((name, title, res, secs,
                             [f for f in figs if (out / f).is_file()]))
            continue
        if only and name not in only:
            continue
        res, secs = run_validation(mod, mode, work, log)
        figs = copy_figures(name, res, out)
        sections.append((name, title, res, res.seconds or secs, figs))
    total = time.perf_counter() - t0
    if kept:                            # an update: the time of every section
        total = sum(s for _, _, _, s, _ in sections)
    try:
        from ..core._native import lib, text
        version = text(lib.sph_version_string())      # pysph_front.__version__
    except Exception:  # the report tool itself needs no compiled libsph
        version = ""
    # an updated report holds every section: the command without --only makes it
    command = command_line(mode, out, None if kept else only)
    readme = out / "README.md"
    readme.write_text(render(sections, mode, command, total, version))
    results = {"mode": mode, "command": command, "total_seconds": total,
               "machine": _machine(), "version": version,
               "validations": [{"name": n, "title": t, "seconds": s, "figures": f,
                                "rows": [dataclasses.asdict(r) for r in res.rows],
                                "text": res.text}
                               for n, t, res, s, f in sections]}
    if kept:
        results["updated"] = [n for n, *_ in sections if n not in kept]
    (out / "results.json").write_text(json.dumps(results, indent=2, default=str) + "\n")
    log(f"sph report: {readme} ({len(sections) - len(kept)} validation(s) run"
        + (f", {len(kept)} kept from the earlier report" if kept else "")
        + f", {_fmt_seconds(total)})")
    return readme


def main(mode="full", out="report", work=None, only=None):
    """Entry point of ``sph report``: exit status 0, or 1 when a validation
    failed to run (the report is written either way)."""
    readme = write_report(mode, out, work, only, log=lambda s: print(s, file=sys.stderr,
                                                                       flush=True))
    data = json.loads((readme.parent / "results.json").read_text())
    failed = [r for v in data["validations"] for r in v["rows"] if r["ours"] == "failed"]
    return 1 if failed else 0
