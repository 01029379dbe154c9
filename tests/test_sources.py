"""Which package code each pipeline step runs and tracks (uavmaneuver.sources), and what the DAG
imports."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import uavmaneuver
from uavmaneuver import names
from uavmaneuver.sources import code_digest, imported_modules, module_name, script_modules, tree_digest

REPO = Path(__file__).resolve().parents[1]
SCRIPTS = REPO / "workflow" / "scripts"
PACKAGE = Path(uavmaneuver.__file__).parent
COMPILED = {"jit", "draws", "environment", "online", "sightlines"}  # the modules that load numba


def modules(dotted):
    """The last part of each dotted module name (``uavmaneuver`` itself as ``__init__``)."""
    return {"__init__" if name == "uavmaneuver" else name.rpartition(".")[2] for name in dotted}


def test_imports_follow_module_level_imports_only():
    found = modules(imported_modules("uavmaneuver.runs"))
    assert {"runs", "environment", "policies", "draws", "jit", "streams", "channel", "noma", "__init__"} <= found
    assert not {"online", "learning", "plotting", "claims"} & found  # loaded at run time, for learners only


def test_a_subpackages_relative_imports_resolve_to_its_parents_modules():
    """``gym/flight.py`` imports ``from ..artifacts import ...``: the subpackage, its ``__init__``
    and the modules two levels up are all found; ``gym/sb3.py``'s ``from .flight import`` too."""
    found = imported_modules("uavmaneuver.gym.sb3")
    assert {"uavmaneuver", "uavmaneuver.gym", "uavmaneuver.gym.flight", "uavmaneuver.gym.uav_noma_vector",
            "uavmaneuver.artifacts", "uavmaneuver.environment", "uavmaneuver.validation"} <= set(found)
    assert "uavmaneuver.online" not in found and found == sorted(found)


def test_simulate_tracks_the_learner_only_when_asked():
    plain = modules(script_modules(SCRIPTS / "simulate.py"))
    learner = modules(script_modules(SCRIPTS / "simulate.py", "online", "learning"))
    assert "policies" in plain and not {"online", "learning"} & plain
    assert learner - plain == {"online", "learning"}


def test_a_module_name_that_is_no_module_is_an_error():
    """A rule asking for a module by a name that resolves to none (a typo, or a module moved
    away) must stop the build, not leave the module untracked."""
    assert module_name("online") == module_name("uavmaneuver.online") == "uavmaneuver.online"
    assert module_name("flight") == "uavmaneuver.gym.flight"  # its last part alone, as it is unique
    with pytest.raises(ValueError, match="'onlin' is not a module of the package"):
        module_name("onlin")


@pytest.mark.parametrize("name", names.FIGURES.values())
def test_figure_scripts_track_plotting_and_no_simulation_code(name):
    found = modules(script_modules(SCRIPTS / "figures" / f"{name}.py"))
    assert "plotting" in found
    assert not (COMPILED | {"policies", "runs", "learning"}) & found, found


def test_every_table_and_figure_has_its_script():
    scripts = {p.stem for p in (SCRIPTS / "figures").glob("*.py")}
    assert scripts == set(names.FIGURES.values())
    for table in names.TABLES:
        assert (SCRIPTS / "tables" / f"{table}.py").is_file(), table


def test_building_the_dag_imports_no_numba_and_no_matplotlib():
    """What the workflow imports while it plans (config checks, names, code tracking)."""
    code = ("import sys; import uavmaneuver.configuration, uavmaneuver.names, uavmaneuver.sources; "
            "print(sorted(m for m in ('numba', 'matplotlib', 'llvmlite') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout


# -- digests of the code ----------------------------------------------------------------------


def copy_package(dest):
    shutil.copytree(PACKAGE, dest / "uavmaneuver", ignore=shutil.ignore_patterns("__pycache__"))
    return dest / "uavmaneuver"


#: (script, modules it loads at run time) of a few steps: a learner's and a reference's
#: simulation, a figure, the claims.
STEPS = [(str(SCRIPTS / "simulate.py"), ["online", "learning"]), (str(SCRIPTS / "simulate.py"), []),
         (str(SCRIPTS / "figures" / "fig2_convergence.py"), []), (str(SCRIPTS / "claims.py"), [])]


def ask(package_parent, steps=STEPS):
    """What the package copy under `package_parent` says, in a fresh process (each copy resolves
    its own tree): its tree digest, and the code digest and modules of each of `steps`."""
    code = ("import json, sys; from uavmaneuver.sources import code_digest, tree_digest, script_modules; "
            "steps = json.loads(sys.argv[1]); print(json.dumps([tree_digest(), "
            "[code_digest(s, *m) for s, m in steps], [script_modules(s, *m) for s, m in steps]]))")
    out = subprocess.run([sys.executable, "-c", code, json.dumps(steps)], capture_output=True, text=True,
                         check=True, env={"PYTHONPATH": str(package_parent), "PATH": ""})
    return json.loads(out.stdout)


def test_the_same_code_anywhere_has_the_same_digests(tmp_path):
    """Two copies of the package in other folders (as two installs are), one with a file written
    later: the same digests as this one's, which is what keeps the cache across installs."""
    here = [tree_digest(), [code_digest(s, *m) for s, m in STEPS]]
    first = copy_package(tmp_path / "a")
    copy_package(tmp_path / "b")
    (first / "online.py").touch()  # a newer time, the same bytes
    assert ask(tmp_path / "a")[:2] == ask(tmp_path / "b")[:2] == here


@pytest.mark.parametrize("module", ["online", "plotting", "ensemble_claims", "gym/flight"])
def test_an_edited_module_changes_the_digests_of_exactly_the_steps_that_import_it(tmp_path, module):
    base = ask(copy_package(tmp_path / "base").parent)
    package = copy_package(tmp_path / "edited")
    with open(package / f"{module}.py", "a") as f:
        f.write("\n# an edit\n")
    tree, codes, imported = ask(package.parent)
    assert tree != base[0]  # every edit changes the tree's digest, a subpackage's too
    dotted = "uavmaneuver." + module.replace("/", ".")
    assert [a != b for a, b in zip(codes, base[1])] == [dotted in names for names in imported]
    assert any(dotted in names for names in imported) == (module != "gym/flight")  # no step runs the gym


def test_a_module_moved_into_a_subpackage_is_still_found(tmp_path):
    """The online learner moved into a subpackage ``agents`` (its importers updated): a script
    importing it under its new name, and a rule asking for it by its old short name, both reach it."""
    package = copy_package(tmp_path)
    (package / "agents").mkdir()
    (package / "agents" / "__init__.py").write_text('"""Agents."""\n')
    moved = (package / "online.py").read_text().replace("from .", "from ..")
    (package / "agents" / "online.py").write_text(moved)
    (package / "online.py").unlink()
    for path in package.glob("*.py"):
        path.write_text(path.read_text().replace("from .online import", "from .agents.online import"))
    script = tmp_path / "script.py"
    script.write_text("from uavmaneuver.agents.online import run_online\n")
    _, _, (by_import, by_name) = ask(tmp_path, [(str(script), []), (str(SCRIPTS / "simulate.py"), ["online"])])
    assert {"uavmaneuver.agents.online", "uavmaneuver.agents", "uavmaneuver"} <= set(by_import)
    assert "uavmaneuver.streams" in by_import  # what the moved module imports from two levels up
    assert "uavmaneuver.agents.online" in by_name


def test_the_provenance_hash_and_the_compiled_code_cache_cover_the_whole_tree():
    """One digest of every module, subpackages included, names both (uavmaneuver.sources)."""
    from uavmaneuver.artifacts import source_hash

    assert source_hash() == tree_digest()
    code = "import numba, uavmaneuver.jit; print(numba.config.CACHE_DIR)"
    cache = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert cache.strip().endswith(f"uavmaneuver-{tree_digest()[:16]}"), cache


def test_tree_digest_known_answer(tmp_path):
    """The digest of a two-file tree, spelled out: each relative path and content, lengths first."""
    import hashlib

    (tmp_path / "sub").mkdir()
    (tmp_path / "a.py").write_bytes(b"x = 1\n")
    (tmp_path / "sub" / "b.py").write_bytes(b"y")
    (tmp_path / "sub" / "notes.txt").write_bytes(b"not a module")
    expected = hashlib.sha256()
    for name, data in ((b"a.py", b"x = 1\n"), (b"sub/b.py", b"y")):
        expected.update(len(name).to_bytes(8, "big") + name + len(data).to_bytes(8, "big") + data)
    assert tree_digest(tmp_path) == expected.hexdigest()
