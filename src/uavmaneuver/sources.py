"""Which package source files a pipeline step runs, read from its imports.

Snakemake reruns a job when its script changes, not when a module the script imports does. Each
rule therefore lists, as tracked inputs, the package modules its script imports and everything
those import in turn, so editing a module reruns exactly the jobs that run it. Module-level imports
are followed; a function-level import is a choice made at run time (the online learner, loaded only
for learners), which the rule adds by name.
"""

import ast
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


@lru_cache(maxsize=None)
def module_sources(*modules):
    """Source files of the package modules `modules` and of everything they import from the
    package, sorted; ``__init__.py`` always (every import runs it).

    Cached: the workflow asks once per job while it builds the DAG.
    """
    seen, todo = set(), list(modules)
    while todo:
        name = todo.pop()
        if name in seen or not (_HERE / f"{name}.py").is_file():
            continue  # already seen, or a package attribute (e.g. __version__), not a module
        seen.add(name)
        todo += _package_imports(ast.parse((_HERE / f"{name}.py").read_text()), relative=True)
    seen.add("__init__")
    return tuple(sorted(str(_HERE / f"{m}.py") for m in seen))


@lru_cache(maxsize=None)
def script_sources(script, *extra_modules):
    """Package source files a workflow script runs: what its top-level imports reach, plus
    `extra_modules` (those a step imports at run time)."""
    tree = ast.parse(Path(script).read_text())
    return module_sources(*_package_imports(tree, relative=False), *extra_modules)
