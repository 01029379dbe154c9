"""Shared tiny fixtures for the simulation-core tests.

A 60 m x 60 m area split into a 6 x 6 grid of 10 m cells, three boxes (one taller than the UAV),
three users walking fixed waypoints and a horizon of a few hundred slots: every array is small
enough that a test runs in well under a second. The channel numbers are the paper's (Section IV).
"""

import copy
import fcntl
import json
import os
from pathlib import Path

import numpy as np
import pytest

from uavmaneuver.agents.learning import QLearningParams
from uavmaneuver.physics.channel import ExpertModel, SegmentedChannel
from uavmaneuver.physics.scenario import build_scenario
from uavmaneuver.pipeline.validation import layered_config

ROOT_SEED = 20240607
SCENARIO_NAME = "tiny"
HORIZON_SLOTS = 300

_SCENARIO = {
    "area_m": 60.0,
    "grid_cells": 6,
    "step_m": 10.0,
    "uav_height_m": 30.0,
    "uav_start_m": [-25.0, -25.0],
    "buildings": {
        "layout": "explicit",
        "boxes": [
            [-20.0, 0.0, -8.0, 12.0, 40.0],  # taller than the UAV flies
            [5.0, -18.0, 15.0, -6.0, 20.0],
            [10.0, 8.0, 22.0, 20.0, 15.0],
        ],
    },
    "users": {
        "mobility": "waypoints",
        "speed_m_per_slot": 1.0,
        "at_end": "reverse",
        "waypoints": [
            [[-28.0, -28.0], [-28.0, 25.0], [0.0, 25.0]],
            [[0.0, -28.0], [28.0, -28.0], [28.0, 0.0]],
            [[-5.0, -3.0], [3.0, -3.0], [3.0, 5.0]],
        ],
    },
}

_CHANNEL = {
    "tx_power_dbm": 23.0,
    "noise_dbm": -80.0,
    "shadowing_spread": "variance_db2",
    "los": {"beta_db": -30.0, "alpha": 2.0, "shadowing_db": 2.0, "rician_k_db": 15.0},
    "nlos": {"beta_db": -40.0, "alpha": 4.0, "shadowing_db": 5.0, "rician_k_db": None},
}

_EXPERTS = {
    "plos": {"kind": "probabilistic_los", "beta_db": -30.0, "alpha": 2.3, "C": 10.0, "D": 0.6, "eta": 0.1},
    "los": {"kind": "los", "beta_db": -30.0, "alpha": 2.0},
}

_LEARNING = {"alpha": 0.3, "gamma": 0.9, "epsilon": 0.9, "epsilon_decay_per_slot": 0.01, "offgrid_penalty": 10.0}


@pytest.fixture
def scenario_cfg():
    """The tiny ``scenario`` config section (a fresh copy: tests may edit it)."""
    return copy.deepcopy(_SCENARIO)


@pytest.fixture
def channel_cfg():
    """The paper's ``channel`` config section (a fresh copy)."""
    return copy.deepcopy(_CHANNEL)


@pytest.fixture
def tiny_config():
    """A whole pipeline config dict around the tiny scenario (a fresh copy)."""
    return copy.deepcopy({
        "horizon_slots": HORIZON_SLOTS,
        "root_seed": ROOT_SEED,
        "scenario": _SCENARIO,
        "channel": _CHANNEL,
        "experts": _EXPERTS,
        "learning": _LEARNING,
        "learning_sweep": {"paper": {}, "fast": {"alpha": 0.6}, "greedy": {"epsilon": 0.1}},
        "pretrain": {"method": "value_iteration", "episode_slots": 100, "tolerance": 1e-6},
        "seeds": 4,
        "policies": ["rl", "enhanced_plos", "enhanced_los", "heuristic", "oracle", "static_best", "random"],
        "figures": {"durations": [100, 300], "location_slots": [0, 150], "representative_seed": 0},
        "studies": {
            "horizon_slots": 200,
            "user_speed_m_per_slot": [0.5, 2],
            "n_users": [2, 4],
            "density": {
                "fill_probability": [0.5, 1.0],
                "layouts": 2,
                "block_m": 10.0,
                "street_m": 10.0,
                "height_m": 20.0,
                "height_std_m": 5.0,
            },
            "mismatch": {"C": [5, 10], "D": [0.3, 0.6]},
        },
    })


@pytest.fixture(scope="session")
def scenario():
    """The tiny scenario over HORIZON_SLOTS slots (shared: do not modify)."""
    return build_scenario(copy.deepcopy(_SCENARIO), HORIZON_SLOTS, ROOT_SEED, SCENARIO_NAME)


@pytest.fixture(scope="session")
def channel():
    return SegmentedChannel.from_config(copy.deepcopy(_CHANNEL))


@pytest.fixture(scope="session")
def plos_expert():
    return ExpertModel.from_config(_EXPERTS["plos"])


@pytest.fixture(scope="session")
def los_expert():
    return ExpertModel.from_config(_EXPERTS["los"])


@pytest.fixture(scope="session")
def params():
    """Learning parameters (the paper's, with a faster epsilon decay for short horizons)."""
    return QLearningParams(**_LEARNING)


@pytest.fixture(scope="session")
def root_seed():
    return ROOT_SEED


@pytest.fixture(scope="session")
def scenario_name():
    return SCENARIO_NAME


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


# -- the pipeline on config/test.yaml, once per session ----------------------------------------------
#
# The suite runs on both cores (pytest-xdist, ``-n 2`` in pyproject.toml; ``-n 0`` runs it in one
# process). A session fixture of pytest runs once per worker, so the workflow snapshot and the
# pipeline run are made once per test session, by the first worker that asks, and read by the
# others (``_once``). Each module runs on one worker (``--dist loadfile``), so a module fixture is
# computed once, and the dry runs in the shared run's folder (test_workflow.py) run one after another.

#: Heavy modules first, so each starts as early as it can on a worker of its own; then the slowest
#: unit modules (compiling, drawing every figure), so that the last ones to run are short and
#: neither worker waits long for the other at the end.
FIRST = ("test_workflow.py", "test_slurm.py", "test_interrupt.py", "test_paper.py", "test_config_dry_runs.py",
         "test_readme.py", "test_streams.py", "test_plotting.py", "test_ensemble_claims.py", "test_sb3.py")


def pytest_collection_modifyitems(config, items):
    """Put the heavy modules first (``--dist loadfile`` hands out whole modules in this order, so
    tests sharing a module fixture stay on one worker); the order within each module is kept."""
    rank = {name: i for i, name in enumerate(FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(FIRST)))


def _shared_root(tmp_path_factory):
    """The folder every worker of this test session sees (the workers' base temp's parent)."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base


def _once(tmp_path_factory, name, make):
    """``make(folder)`` once per test session, by the first worker that asks; every worker gets
    the JSON it returned (a failure is recorded too, so the others fail at once)."""
    root = _shared_root(tmp_path_factory)
    done, folder = root / f"{name}.json", root / name
    with open(root / f"{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file closes
        if not done.exists():
            try:
                result = {"value": make(folder)}
            except BaseException as exc:
                done.write_text(json.dumps({"error": f"{type(exc).__name__}: {exc}"}))
                raise
            done.write_text(json.dumps(result))
    result = json.loads(done.read_text())
    if "error" in result:
        pytest.fail(f"{name} failed on another worker: {result['error']}")
    return result["value"]


@pytest.fixture(scope="session")
def workflow_snapshot(tmp_path_factory):
    """One snapshot of the workflow and package source; every pipeline run of the session is made
    from it, so all runs see the same code (artifacts record a hash of it)."""
    import workflow_helpers as wh

    return Path(_once(tmp_path_factory, "snapshot", lambda folder: str(wh.snapshot(folder / "wf"))))


def _session_run(tmp_path_factory, name, prepare, *targets):
    """Snakemake `targets` (the default target if none) once per test session, in the workflow copy
    `prepare(folder)` makes, by the first worker that asks; every worker gets the same
    :class:`workflow_helpers.Run`."""
    import subprocess

    import workflow_helpers as wh

    def make(folder):
        workdir = prepare(folder / "wf")
        run = wh.run_in(workdir, *targets)
        (folder / "stdout.txt").write_text(run.proc.stdout)
        return {"workdir": str(workdir), "returncode": run.proc.returncode, "elapsed_s": run.elapsed_s,
                "args": run.proc.args}

    done = _once(tmp_path_factory, name, make)
    stdout = (_shared_root(tmp_path_factory) / name / "stdout.txt").read_text()
    return wh.Run(Path(done["workdir"]), subprocess.CompletedProcess(done["args"], done["returncode"], stdout),
                  done["elapsed_s"])


@pytest.fixture(scope="session")
def pipeline_run(workflow_snapshot, tmp_path_factory):
    """`snakemake -j2 --configfile config/test.yaml` (the whole DAG) on a fresh copy, shared by the
    workflow, report and SLURM tests so the suite runs the DAG from scratch as few times as it can."""
    import workflow_helpers as wh

    run = _session_run(tmp_path_factory, "full", lambda wf: wh.copy_workflow(wf, workflow_snapshot))
    wh.assert_ok(run.proc, "the full run on config/test.yaml")
    return run


@pytest.fixture(scope="session")
def multiverse_run(pipeline_run, tmp_path_factory):
    """`snakemake multiverse maneuvers` on a copy of the session's finished full run (the multiverse
    takes the headline's city batches as its pre-registered runs), shared by the multiverse, the
    extension's and the report tests: the report's multiverse and extension sections read their
    tables."""
    import workflow_helpers as wh

    run = _session_run(tmp_path_factory, "multiverse",
                       lambda wf: wh.copy_finished_run(pipeline_run.workdir, wf), "multiverse", "maneuvers")
    wh.assert_ok(run.proc, "snakemake multiverse maneuvers on the full run of config/test.yaml")
    return run


@pytest.fixture(scope="session")
def test_yaml_config():
    """config/test.yaml layered over config/config.yaml, as the pipeline reads it."""
    return layered_config(Path(__file__).resolve().parents[1] / "config" / "test.yaml")


@pytest.fixture(scope="session")
def test_yaml_scenario(test_yaml_config):
    """The main scenario of the test config, built as its scenario job builds it."""
    c = test_yaml_config
    return build_scenario(c["scenario"], c["horizon_slots"], c["root_seed"], "paper")
