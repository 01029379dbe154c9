"""Which package code a pipeline step runs, read from its imports, and digests of that code.

Snakemake reruns a job when its script changes, not when a module the script imports does. Each
rule therefore carries a parameter, :func:`code_digest`, a SHA-256 of the package modules its
script imports and of everything those import in turn: editing a module changes the digest of
exactly the jobs that run it, and Snakemake reruns them (their params changed). The digest is of
the modules' dotted names and bytes, never of their paths or times, so the same code keeps the
cache wherever it is installed: an editable checkout, ``pip install .`` into any venv, a checkout
moved or copied together with its ``results/`` and ``.snakemake/``.

Modules are named by their dotted names over the whole package tree, subpackages included
(``uavmaneuver.gym.flight``), and imports are resolved as Python resolves them, relative ones
included: a module moved into a subpackage is found under its new name. Module-level imports are
followed; a function-level import is a choice made at run time (the online learner, loaded only
for learners), which the rule adds by name (:func:`module_name`). :func:`tree_digest` hashes the
whole tree (every module): the artifacts' provenance and the compiled-code cache use it.
"""

import ast
import hashlib
from functools import lru_cache
from pathlib import Path

from .. import PUBLIC_MODULES

PACKAGE = "uavmaneuver"
#: The package's folder (the one holding ``names.py`` and the layers' subpackages).
PACKAGE_ROOT = Path(__file__).resolve().parents[1]


def tree_files(root=PACKAGE_ROOT):
    """Every ``.py`` file under the package folder `root`: {path relative to it (POSIX), path},
    sorted by the relative path."""
    root = Path(root)
    found = {p.relative_to(root).as_posix(): p for p in root.rglob("*.py") if "__pycache__" not in p.parts}
    return dict(sorted(found.items()))


def tree_digest(root=PACKAGE_ROOT):
    """SHA-256 (hex) over the relative paths and bytes of every module of the package tree at
    `root`: changes with any edit of any module, subpackages included, and with nothing else (not
    with where the tree lies or when its files were written)."""
    digest = hashlib.sha256()
    for relative, path in tree_files(root).items():
        _update(digest, relative, path.read_bytes())
    return digest.hexdigest()


def _update(digest, name, data):
    """Feed one named blob into `digest`, lengths first, so no two sequences of blobs collide."""
    name = name.encode()
    digest.update(len(name).to_bytes(8, "big") + name + len(data).to_bytes(8, "big") + data)


@lru_cache(maxsize=None)
def dotted_name(relative):
    """The dotted name of the package file at POSIX path `relative` (from the package folder):
    ``gym/flight.py`` is ``uavmaneuver.gym.flight``, ``gym/__init__.py`` is ``uavmaneuver.gym``."""
    parts = relative.removesuffix(".py").split("/")
    return ".".join([PACKAGE, *(parts[:-1] if parts[-1] == "__init__" else parts)])


def package_modules():
    """The package's modules, dotted name -> file: ``uavmaneuver.gym`` is ``gym/__init__.py``."""
    return {dotted_name(relative): path for relative, path in tree_files().items()}


def module_name(name):
    """The dotted name of the package module `name` names: a dotted name under the package
    (``online``, ``gym.flight``, or with the package's name in front), or, for a module that has
    moved into a subpackage, its last part alone when exactly one module has it. A ValueError
    naming it otherwise, so that no module a rule asks for goes untracked."""
    modules = package_modules()
    full = name if name == PACKAGE or name.startswith(PACKAGE + ".") else f"{PACKAGE}.{name}"
    if full in modules:
        return full
    moved = [m for m in modules if m.endswith("." + name)]
    if len(moved) == 1:
        return moved[0]
    raise ValueError(f"{name!r} is not a module of the package {PACKAGE}"
                     + (f" (several end with it: {', '.join(sorted(moved))})" if moved else ""))


def _imports(tree, package):
    """Dotted names of the package modules the top level of a parsed module imports; `package`:
    the package its relative imports are relative to (None for a file outside the package).
    ``from X import y`` imports module ``X.y`` where there is one, else takes a name from ``X``."""
    modules, found = package_modules(), []
    for node in tree.body:
        if isinstance(node, ast.Import):
            found += [alias.name for alias in node.names]
            continue
        if not isinstance(node, ast.ImportFrom):
            continue
        target = import_target(node, package)
        if target is None:
            continue
        found.append(target)
        found += [f"{target}.{alias.name}" for alias in node.names if f"{target}.{alias.name}" in modules]
    return [_canonical(name) for name in found if name == PACKAGE or name.startswith(PACKAGE + ".")]


def import_target(node, package):
    """The dotted name of the module an ``ast.ImportFrom`` `node` imports from, relative imports
    resolved against `package` (None for a relative import outside any package)."""
    if not node.level:
        return node.module
    if package is None:
        return None
    base = package.split(".")[: len(package.split(".")) - node.level + 1]
    return ".".join(base + ([node.module] if node.module else []))


def _canonical(name):
    """The module a public short name (``uavmaneuver.geometry``) stands for, else `name`."""
    package, _, short = name.rpartition(".")
    return f"{PACKAGE}.{PUBLIC_MODULES[short]}" if package == PACKAGE and short in PUBLIC_MODULES else name


@lru_cache(maxsize=None)
def _module_imports(name):
    """What module `name` imports from the package at its top level (each module parsed once
    while the workflow asks for the code of every rule)."""
    path = package_modules()[name]
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    return tuple(_imports(ast.parse(path.read_bytes()), package))


def imported_modules(*names):
    """Dotted names of the modules `names` and of everything they import from the package, with
    the packages that hold them (importing a module runs its packages' ``__init__``), sorted."""
    modules, seen, todo = package_modules(), set(), list(names)
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        if name not in modules:
            raise ValueError(f"import of {name!r}: not a module of the package {PACKAGE}")
        seen.add(name)
        parts = name.split(".")
        todo += [".".join(parts[:i]) for i in range(1, len(parts))]
        todo += _module_imports(name)
    return sorted(seen)


@lru_cache(maxsize=None)
def script_imports(script):
    """Dotted names of the package modules a file outside the package (a workflow script, a
    notebook) imports at its top level."""
    return tuple(_imports(ast.parse(Path(script).read_bytes()), None))


def script_modules(script, *extra_modules):
    """Every package module a workflow script runs: what its top-level imports reach, plus
    `extra_modules` (those its step imports at run time, named as :func:`module_name` reads them)."""
    return imported_modules(*script_imports(str(script)), *(module_name(m) for m in extra_modules))


@lru_cache(maxsize=None)
def _module_bytes(name):
    return package_modules()[name].read_bytes()


@lru_cache(maxsize=None)
def code_digest(script, *extra_modules, files=()):
    """SHA-256 (hex) of the code a workflow script runs: the dotted names and bytes of
    :func:`script_modules`, then the bytes of `files` (modules loaded from outside the package,
    such as a plug-in agent's), in order. The same code gives the same digest wherever it lies."""
    digest = hashlib.sha256()
    for name in script_modules(script, *extra_modules):
        _update(digest, name, _module_bytes(name))
    for path in files:
        _update(digest, "file", Path(path).read_bytes())
    return digest.hexdigest()
