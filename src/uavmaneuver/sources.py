"""Which package source files a pipeline step runs, read from its imports.

Snakemake reruns a job when its script changes, not when a module the script imports does. Each
rule therefore lists, as tracked inputs, the package modules its script imports and everything
those import in turn, so editing a module reruns exactly the jobs that run it. Module-level imports
are followed; a function-level import is a choice made at run time (the online learner, loaded only
for learners), which the rule adds by name.

Paths are relative to the working directory (the workflow's root) whenever the package lies inside
it (an editable install of the checkout, ``pip install -e .``): Snakemake compares the set of input
paths, so a checkout copied or moved together with its ``results/`` and ``.snakemake/`` keeps its
cache. A package installed elsewhere is tracked by its absolute path.
"""

import ast
import os
from functools import lru_cache
from pathlib import Path

PACKAGE = "uavmaneuver"
_HERE = Path(__file__).parent


def _package_imports(tree, relative):
    """Package modules imported at the top level of a parsed module."""
    found = []
    for node in tree.body:
        if isinstance(node, ast.ImportFrom):
            if relative and node.level == 1:
                found += [node.module.split(".")[0]] if node.module else [a.name for a in node.names]
            elif node.level == 0 and node.module and node.module.split(".")[0] == PACKAGE:
                parts = node.module.split(".")
                found += [parts[1]] if len(parts) > 1 else [a.name for a in node.names]
        elif isinstance(node, ast.Import):
            found += [a.name.split(".")[1] for a in node.names if a.name.startswith(PACKAGE + ".")]
    return found


def tracked_path(path, cwd=None):
    """`path` relative to the working directory `cwd` (default: the current one) if it lies
    inside it, else absolute."""
    path = os.path.realpath(path)
    relative = os.path.relpath(path, os.path.realpath(cwd or os.getcwd()))
    return path if relative == os.pardir or relative.startswith(os.pardir + os.sep) else relative


def module_sources(*modules):
    """Source files of the package modules `modules` and of everything they import from the
    package, sorted, as :func:`tracked_path` gives them; ``__init__.py`` always (every import runs it)."""
    return _tracked(os.getcwd(), _module_files(modules))


@lru_cache(maxsize=None)
def _tracked(cwd, files):
    """:func:`tracked_path` of `files`; cached per working directory (the workflow asks once per
    job while it builds the DAG)."""
    return tuple(tracked_path(f, cwd) for f in files)


@lru_cache(maxsize=None)
def _module_files(modules):
    seen, todo = set(), list(modules)
    while todo:
        name = todo.pop()
        if name in seen or not (_HERE / f"{name}.py").is_file():
            continue  # already seen, or a package attribute (e.g. __version__), not a module
        seen.add(name)
        todo += _module_imports(name)
    seen.add("__init__")
    return tuple(sorted(str(_HERE / f"{m}.py") for m in seen))


@lru_cache(maxsize=None)
def _module_imports(name):
    """The package modules module `name` imports at its top level: each module parsed once while
    the workflow asks for the sources of every rule's script."""
    return tuple(_package_imports(ast.parse((_HERE / f"{name}.py").read_text()), relative=True))


def script_sources(script, *extra_modules):
    """Package source files a workflow script runs: what its top-level imports reach, plus
    `extra_modules` (those a step imports at run time)."""
    return module_sources(*_script_imports(str(script)), *extra_modules)


@lru_cache(maxsize=None)
def _script_imports(script):
    return tuple(_package_imports(ast.parse(Path(script).read_text()), relative=False))
