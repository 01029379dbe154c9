"""Which package code each pipeline step runs and tracks (uavmaneuver.core.sources), and what the DAG
imports."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import uavmaneuver
from uavmaneuver import names
from uavmaneuver.report.figure_names import INFERENCE_FIGURES, MANEUVER_FIGURES
from uavmaneuver.core.sources import code_digest, imported_modules, module_name, script_modules, tree_digest

REPO = Path(__file__).resolve().parents[1]
SCRIPTS = REPO / "workflow" / "scripts"
PACKAGE = Path(uavmaneuver.__file__).parent
#: Where each module of the tests below lives, relative to the package folder.
FILES = {"online": "agents/online", "plotting": "report/plotting", "ensemble_claims": "analysis/ensemble_claims",
         "gym/flight": "gym/flight"}
COMPILED = {"jit", "draws", "environment", "online", "sightlines"}  # the modules that load numba


def modules(dotted):
    """The last part of each dotted module name (``uavmaneuver`` itself as ``__init__``)."""
    return {"__init__" if name == "uavmaneuver" else name.rpartition(".")[2] for name in dotted}


def test_imports_follow_module_level_imports_only():
    found = modules(imported_modules("uavmaneuver.agents.runs"))
    assert {"runs", "environment", "policies", "draws", "jit", "streams", "channel", "noma", "__init__"} <= found
    assert not {"online", "learning", "plotting", "claims"} & found  # loaded at run time, for learners only


def test_a_subpackages_relative_imports_resolve_to_its_parents_modules():
    """``gym/flight.py`` imports ``from ..artifacts import ...``: the subpackage, its ``__init__``
    and the modules two levels up are all found; ``gym/sb3.py``'s ``from .flight import`` too."""
    found = imported_modules("uavmaneuver.gym.sb3")
    assert {"uavmaneuver", "uavmaneuver.gym", "uavmaneuver.gym.flight", "uavmaneuver.gym.uav_noma_vector",
            "uavmaneuver.core.artifacts", "uavmaneuver.physics.environment", "uavmaneuver.pipeline.validation"} <= set(found)
    assert "uavmaneuver.agents.online" not in found and found == sorted(found)


def test_simulate_tracks_the_learner_only_when_asked():
    plain = modules(script_modules(SCRIPTS / "simulate.py"))
    learner = modules(script_modules(SCRIPTS / "simulate.py", "online", "learning"))
    assert "policies" in plain and not {"online", "learning"} & plain
    assert learner - plain == {"online", "learning"}


def test_a_module_name_that_is_no_module_is_an_error():
    """A rule asking for a module by a name that resolves to none (a typo, or a module moved
    away) must stop the build, not leave the module untracked."""
    assert module_name("online") == module_name("uavmaneuver.agents.online") == "uavmaneuver.agents.online"
    assert module_name("flight") == "uavmaneuver.gym.flight"  # its last part alone, as it is unique
    with pytest.raises(ValueError, match="'onlin' is not a module of the package"):
        module_name("onlin")


@pytest.mark.parametrize("name", [*names.FIGURES.values(), *INFERENCE_FIGURES.values(), *MANEUVER_FIGURES.values()])
def test_figure_scripts_track_plotting_and_no_simulation_code(name):
    found = modules(script_modules(SCRIPTS / "figures" / f"{name}.py"))
    assert "plotting" in found
    assert not (COMPILED | {"policies", "runs", "learning"}) & found, found


def test_every_table_and_figure_has_its_script():
    scripts = {p.stem for p in (SCRIPTS / "figures").glob("*.py")}
    assert scripts == {*names.FIGURES.values(), *INFERENCE_FIGURES.values(), *MANEUVER_FIGURES.values()}
    for table in names.TABLES:
        assert (SCRIPTS / "tables" / f"{table}.py").is_file(), table


def test_building_the_dag_imports_no_numba_no_matplotlib_and_no_scipy():
    """What the workflow imports while it plans (every package import of the Snakefile and its rule
    files, read from them): none of the heavy libraries, which only jobs load."""
    rules = [REPO / "Snakefile", *sorted((REPO / "workflow" / "rules").glob("*.smk"))]
    imports = sorted({line.strip() for path in rules for line in path.read_text().splitlines()
                      if line.startswith(("from uavmaneuver", "import uavmaneuver"))})
    assert len(imports) >= 5, imports
    code = "; ".join(["import sys", *imports]) + ("; print(sorted({m.split('.')[0] for m in sys.modules} & "
                                                  "{'numba', 'llvmlite', 'matplotlib', 'scipy'}))")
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
    code = ("import json, sys; from uavmaneuver.core.sources import code_digest, tree_digest, script_modules; "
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
    (first / "agents" / "online.py").touch()  # a newer time, the same bytes
    assert ask(tmp_path / "a")[:2] == ask(tmp_path / "b")[:2] == here


@pytest.mark.parametrize("module", ["online", "plotting", "ensemble_claims", "gym/flight"])
def test_an_edited_module_changes_the_digests_of_exactly_the_steps_that_import_it(tmp_path, module):
    base = ask(copy_package(tmp_path / "base").parent)
    package = copy_package(tmp_path / "edited")
    with open(package / f"{FILES[module]}.py", "a") as f:
        f.write("\n# an edit\n")
    tree, codes, imported = ask(package.parent)
    assert tree != base[0]  # every edit changes the tree's digest, a subpackage's too
    dotted = "uavmaneuver." + FILES[module].replace("/", ".")
    assert [a != b for a, b in zip(codes, base[1])] == [dotted in names for names in imported]
    assert any(dotted in names for names in imported) == (module != "gym/flight")  # no step runs the gym


def test_a_module_moved_into_another_subpackage_reruns_exactly_the_steps_that_import_it(tmp_path):
    """The online learner moved from ``agents`` to ``physics`` in a copy (its own and its importers'
    imports rewritten, nothing else): the digests of exactly the steps that run it change (its
    dotted name is part of their code), every other step keeps its digest, and the moved module is
    found both by its new name and by the short name a rule asks for."""
    base = ask(copy_package(tmp_path / "base").parent)
    package = copy_package(tmp_path / "moved")
    source = (package / "agents" / "online.py").read_text()
    (package / "physics" / "online.py").write_text(source.replace("from ..physics.", "from ."))
    (package / "agents" / "online.py").unlink()
    edited = {"uavmaneuver.agents.online"}  # the moved module and every module whose imports name it
    for path in package.rglob("*.py"):
        text = path.read_text()
        if "from .online import" in text:
            path.write_text(text.replace("from .online import", "from ..physics.online import"))
            edited.add("uavmaneuver." + path.relative_to(package).with_suffix("").as_posix().replace("/", "."))
    assert edited == {"uavmaneuver.agents.online", "uavmaneuver.agents.policies"}
    script = tmp_path / "script.py"
    script.write_text("from uavmaneuver.physics.online import run_online\n")
    tree, codes, imported = ask(package.parent, STEPS + [(str(script), [])])
    assert tree != base[0]
    assert [a != b for a, b in zip(codes, base[1])] == [bool(edited & set(m)) for m in base[2]]
    assert codes[2] == base[1][2] and codes[0] != base[1][0]  # a figure keeps its digest, a learner's does not
    assert {"uavmaneuver.physics.online", "uavmaneuver.physics", "uavmaneuver.core.streams"} <= set(imported[-1])
    assert "uavmaneuver.physics.online" in imported[0] and "uavmaneuver.agents.online" not in imported[0]


def test_the_provenance_hash_and_the_compiled_code_cache_cover_the_whole_tree():
    """One digest of every module, subpackages included, names both (uavmaneuver.core.sources)."""
    from uavmaneuver.core.artifacts import source_hash

    assert source_hash() == tree_digest()
    code = "import numba, uavmaneuver.core.jit; print(numba.config.CACHE_DIR)"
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
