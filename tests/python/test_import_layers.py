"""pysph_front's import graph, read from the source with ast: no module
imports another in a loop, and each subpackage imports only its own layer
and the layers before it.

The layers (pysph_front/__init__.py, each subpackage's __init__.py):

    core < cases < analysis < plots < run < validation < cli

The top-level modules (__init__: the public names; __main__: python -m
pysph_front) may import any layer.  A module of a subpackage imports its
own subpackage and those before it, never the top-level __init__ (which
imports everything).  Every import statement counts, also one inside a
function: the loops issue 12 names (case_build -> simulation -> runner ->
case_build) ran through such deferred imports.  A computed import
(importlib.import_module) must name a module of the caller's own
subpackage, where the layer holds by construction.
"""
import ast
import re

import pytest

from conftest import ROOT

PACKAGE = "pysph_front"
LAYERS = ("core", "cases", "analysis", "plots", "run", "validation", "cli")
#: the compiled cffi module: built by meson, no .py file; only core loads it
EXTENSION = f"{PACKAGE}._libsph"


def modules(top):
    """{dotted name: (path, is_package)} of every .py file under ``top``."""
    out = {}
    for path in sorted(top.rglob("*.py")):
        parts = [top.name, *path.relative_to(top).with_suffix("").parts]
        is_package = parts[-1] == "__init__"
        out[".".join(parts[:-1] if is_package else parts)] = (path, is_package)
    return out


def _package_of(name, is_package):
    return name if is_package else name.rpartition(".")[0]


def imports(name, path, is_package, known):
    """The modules ``name`` imports (known modules, or EXTENSION): ``from
    X import a`` counts as X.a when that is a module, else as X."""
    tree = ast.parse(path.read_text(), str(path))
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = _package_of(name, is_package).split(".")
                base = base[:len(base) - (node.level - 1)]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            targets = [f"{module}.{a.name}" if f"{module}.{a.name}" in known else module
                       for a in node.names]
        else:
            continue
        for target in targets:
            if target != PACKAGE and not target.startswith(PACKAGE + "."):
                continue
            while target not in known and target != EXTENSION and "." in target:
                target = target.rpartition(".")[0]     # an attribute of a module
            if target != name:
                found.add(target)
    return found


def computed_imports(path):
    """(line, anchor, text) of each importlib.import_module call: anchor
    "__name__" or "__package__" (what the name is relative to), text the
    literal start of the name (None when it is not "." + something)."""
    out = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                and node.func.attr == "import_module"):
            continue
        first = node.args[0] if node.args else None
        anchor, text = None, None
        if isinstance(first, ast.JoinedStr) and first.values:
            head = first.values[0]
            if isinstance(head, ast.FormattedValue) and isinstance(head.value, ast.Name) \
                    and len(first.values) > 1 and isinstance(first.values[1], ast.Constant):
                anchor, text = head.value.id, first.values[1].value     # f"{__name__}.{x}"
            elif isinstance(head, ast.Constant):
                text = head.value                                       # f".{x}", anchor
        elif isinstance(first, ast.Constant):
            text = first.value
        if anchor is None and len(node.args) > 1 and isinstance(node.args[1], ast.Name):
            anchor = node.args[1].id
        out.append((node.lineno, anchor, text if isinstance(text, str) else None))
    return out


def graph(top):
    known = modules(top)
    return known, {name: imports(name, path, is_pkg, known)
                   for name, (path, is_pkg) in known.items()}


def cycles(edges):
    """One import loop per strongly connected component (Tarjan): each a
    list of modules, the first repeated at the end."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(_loop_in(set(component), edges))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return found


def _loop_in(component, edges):
    """A shortest loop through the first module of a component."""
    start = min(component)
    paths, seen = [[start]], {start}
    while paths:
        path = paths.pop(0)
        for w in sorted(edges[path[-1]] & component):
            if w == start:
                return path + [start]
            if w not in seen:
                seen.add(w)
                paths.append(path + [w])
    return sorted(component)


def layer(name):
    """The index in LAYERS of a module's subpackage (None: top level)."""
    parts = name.split(".")
    return LAYERS.index(parts[1]) if len(parts) > 2 or (len(parts) == 2 and parts[1] in LAYERS) \
        else None


def upward(edges):
    """Every import of a subpackage module that is not of its own layer or
    one before it: [(module, imported)]."""
    bad = []
    for name, targets in sorted(edges.items()):
        here = layer(name)
        if here is None:
            continue
        for t in sorted(targets):
            if t == EXTENSION:
                if LAYERS[here] != "core":
                    bad.append((name, t))
            elif layer(t) is None or layer(t) > here:
                bad.append((name, t))
    return bad


def bad_computed(known):
    """Computed imports that do not name a module of the caller's own
    subpackage: [(module, line)]."""
    bad = []
    for name, (path, is_pkg) in sorted(known.items()):
        for line, anchor, text in computed_imports(path):
            if text is None or not text.startswith(".") or text.startswith(".."):
                bad.append((name, line))
                continue
            base = name if anchor == "__name__" else _package_of(name, is_pkg) \
                if anchor == "__package__" else None
            if base is None or base != _package_of(name, is_pkg) or layer(name) is None:
                bad.append((name, line))
    return bad


TOP = ROOT / PACKAGE


def test_the_subpackages_are_the_layers():
    found = {p.parent.name for p in TOP.glob("*/__init__.py")}
    assert found == set(LAYERS)
    meson = (TOP / "meson.build").read_text()
    listed = re.findall(r"'(\w+)'", re.search(r"subpackages = \[(.*?)\]", meson).group(1))
    assert tuple(listed) == LAYERS, "pysph_front/meson.build lists the layers in another order"
    for sub in LAYERS:      # each says where it stands, for readers (docs/architecture.md)
        doc = ast.get_docstring(ast.parse((TOP / sub / "__init__.py").read_text())) or ""
        assert f"Layer {LAYERS.index(sub) + 1} of {len(LAYERS)}" in doc, sub


def test_no_import_loop():
    _, edges = graph(TOP)
    assert len(edges) > 40          # the whole package was read
    loops = cycles(edges)
    assert not loops, "import loops:\n" + "\n".join(" -> ".join(c) for c in loops)


def test_subpackages_import_only_downward():
    _, edges = graph(TOP)
    bad = upward(edges)
    assert not bad, "imports against the layers " + " < ".join(LAYERS) + ":\n" + \
        "\n".join(f"{a} imports {b}" for a, b in bad)


def test_computed_imports_stay_in_their_subpackage():
    known, _ = graph(TOP)
    assert computed_imports(TOP / "plots" / "__init__.py")      # (the checker sees them)
    assert not bad_computed(known)


def _fake(tmp_path, files):
    top = tmp_path / PACKAGE
    for rel, text in files.items():
        (top / rel).parent.mkdir(parents=True, exist_ok=True)
        (top / rel).write_text(text)
    return top


def test_the_checker_finds_a_deferred_loop_and_an_upward_import(tmp_path):
    top = _fake(tmp_path, {
        "__init__.py": "from .run.simulation import Simulation\n",
        "core/__init__.py": "",
        "core/simulation.py": "def run():\n    from ..run import runner\n",
        "core/errors.py": "from .._libsph import ffi\n",
        "run/__init__.py": "",
        "run/runner.py": "from ..core import simulation, errors\n",
        "run/simulation.py": "from ..core.simulation import run\n",
        "cases/__init__.py": "",
        "cases/case.py": "import importlib\nimportlib.import_module('.x', 'pysph_front.plots')\n",
    })
    known, edges = graph(top)
    assert edges["pysph_front.core.simulation"] == {"pysph_front.run.runner"}
    assert edges["pysph_front.run.runner"] == {"pysph_front.core.simulation",
                                               "pysph_front.core.errors"}
    assert cycles(edges) == [["pysph_front.core.simulation", "pysph_front.run.runner",
                              "pysph_front.core.simulation"]]
    assert upward(edges) == [("pysph_front.core.simulation", "pysph_front.run.runner")]
    assert bad_computed(known) == [("pysph_front.cases.case", 2)]


@pytest.mark.parametrize("body", ["from .. import x\n", "from pysph_front import Simulation\n"])
def test_the_checker_refuses_the_top_level_package_below_it(tmp_path, body):
    top = _fake(tmp_path, {"__init__.py": "", "core/__init__.py": "",
                           "core/tables.py": body})
    _, edges = graph(top)
    assert upward(edges) == [("pysph_front.core.tables", "pysph_front")]
