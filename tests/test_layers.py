"""The package's layers are its subpackages: every import, at module level or inside a function,
runs from a layer to itself or to one below it, so that no subpackage depends on one above it and
no two close a cycle. ``names`` and ``units`` sit at the top (importable from every layer) and
import nothing of the package."""

import ast
from pathlib import Path

import pytest

import uavmaneuver
from uavmaneuver.core.sources import dotted_name, import_target

PACKAGE = Path(uavmaneuver.__file__).parent
#: The layers, lowest first: each may import itself, those before it and the top modules.
LAYERS = ["core", "physics", "agents", "pipeline", "ensembles", "analysis", "report", "gym"]
TOP = {"uavmaneuver", "uavmaneuver.names", "uavmaneuver.units"}


def dotted(path):
    """The dotted name of the package file `path`."""
    return dotted_name(path.relative_to(PACKAGE).as_posix())


def package_imports(path, source=None):
    """Every package module or package the file `path` (its text: `source`, else read) imports,
    anywhere in it (dotted names, relative imports resolved; ``from X import y`` counts as ``X``)."""
    name = dotted(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = []
    for node in ast.walk(ast.parse(path.read_text() if source is None else source)):
        if isinstance(node, ast.Import):
            found += [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            found.append(import_target(node, package))
    return sorted({f for f in found if f.split(".")[0] == "uavmaneuver"})


def layer(name):
    """The layer of dotted module name `name`: its index in LAYERS, or -1 for the top modules."""
    if name in TOP:
        return -1
    sub = name.split(".")[1]
    public = uavmaneuver.PUBLIC_MODULES.get(sub)
    sub = public.split(".")[0] if public else sub
    assert sub in LAYERS, f"{name}: {sub!r} is neither a layer ({', '.join(LAYERS)}) nor a top module"
    return LAYERS.index(sub)


MODULES = sorted(PACKAGE.rglob("*.py"))


def test_every_module_sits_in_a_layer_or_at_the_top():
    assert {dotted(p) for p in MODULES if dotted(p).count(".") == 1 and p.name != "__init__.py"} <= TOP
    assert {p.parent.name for p in MODULES if p.parent != PACKAGE} == set(LAYERS)
    assert len(MODULES) > 50


def upward_imports(path, source=None):
    """What the file `path` imports from above its own layer (a top module: anything but the
    package's ``__init__``), each as "name (layer)"."""
    here = layer(dotted(path))
    return [f"{target} ({'layer ' + LAYERS[layer(target)] if layer(target) >= 0 else 'the top'})"
            for target in package_imports(path, source)
            if layer(target) > here or (here == -1 and target not in ("uavmaneuver", dotted(path)))]


@pytest.mark.parametrize("path", MODULES, ids=lambda p: dotted(p))
def test_imports_run_only_downward(path):
    where = "the top" if layer(dotted(path)) == -1 else f"layer {LAYERS[layer(dotted(path))]}"
    assert not upward_imports(path), f"{dotted(path)} ({where}) imports from above: {upward_imports(path)}"


def test_no_cycle_between_subpackages():
    """The subpackage graph (an edge for each import between two layers) is acyclic: a
    topological sort of it consumes every layer."""
    edges = {sub: set() for sub in LAYERS}
    for path in MODULES:
        here = layer(dotted(path))
        for target in package_imports(path):
            there = layer(target)
            if -1 not in (here, there) and there != here:
                edges[LAYERS[here]].add(LAYERS[there])
    done = []
    while len(done) < len(LAYERS):
        ready = [sub for sub in LAYERS if sub not in done and edges[sub] <= set(done)]
        assert ready, f"a cycle among {sorted(set(LAYERS) - set(done))}: {edges}"
        done += ready


def test_the_rule_catches_an_upward_import_and_a_top_module_importing_a_layer():
    """The rule above on planted sources: physics importing the report layer (inside a function,
    too), and ``names`` importing a layer."""
    planted = "def f():\n    from ..report.tables import format_number\n"
    assert upward_imports(PACKAGE / "physics" / "geometry.py", planted) == ["uavmaneuver.report.tables (layer report)"]
    assert upward_imports(PACKAGE / "names.py", "from .core import streams\n") == ["uavmaneuver.core (layer core)"]
    assert upward_imports(PACKAGE / "report" / "tables.py", "from ..physics.noma import sum_rate\n") == []
