"""Which package code each pipeline step tracks (uavmaneuver.sources), and what the DAG imports."""

import subprocess
import sys
from pathlib import Path

import pytest

from uavmaneuver import names
from uavmaneuver.sources import module_sources, script_sources

REPO = Path(__file__).resolve().parents[1]
SCRIPTS = REPO / "workflow" / "scripts"
COMPILED = {"jit", "draws", "environment", "online", "sightlines"}  # the modules that load numba


def modules(paths):
    return {Path(p).stem for p in paths}


def test_module_sources_follow_module_level_imports_only():
    found = modules(module_sources("runs"))
    assert {"runs", "environment", "policies", "draws", "jit", "streams", "channel", "noma", "__init__"} <= found
    assert not {"online", "learning", "plotting", "claims"} & found  # loaded at run time, for learners only


def test_simulate_tracks_the_learner_only_when_asked():
    plain = modules(script_sources(str(SCRIPTS / "simulate.py")))
    learner = modules(script_sources(str(SCRIPTS / "simulate.py"), "online", "learning"))
    assert "policies" in plain and not {"online", "learning"} & plain
    assert learner - plain == {"online", "learning"}


@pytest.mark.parametrize("name", names.FIGURES.values())
def test_figure_scripts_track_plotting_and_no_simulation_code(name):
    found = modules(script_sources(str(SCRIPTS / "figures" / f"{name}.py")))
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
