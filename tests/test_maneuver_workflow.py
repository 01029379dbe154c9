"""The test run with the paper's extension switched on (the full maneuver set at two altitude
levels, ``tests/data/full_two_levels.yaml``): the scenario, the main scenario's designs and a city
batch run through the workflow, on states (cell, level) and 27 moves. The whole ``all`` target
runs too (``snakemake -j2 all --configfile config/test.yaml tests/data/full_two_levels.yaml``);
these targets are the part that carries the levels."""

import shutil
from pathlib import Path

import numpy as np
import pytest
import workflow_helpers as wh

from uavmaneuver.core.artifacts import load_npz

pytestmark = pytest.mark.workflow
FULL = Path(__file__).parent / "data" / "full_two_levels.yaml"


def test_the_full_maneuvers_at_two_levels_run_through_the_workflow(workflow_snapshot, tmp_path):
    workdir = wh.copy_workflow(tmp_path / "wf", workflow_snapshot)
    shutil.copy(FULL, workdir / "config" / FULL.name)
    family = wh.load_test_config(workdir)["cities"]["headline"]
    batch = f"results/test-full/cities/{family}/cities0-1.npz"
    proc = wh.run_snakemake(workdir, "fig2", "fig3", batch, configfile=[wh.TEST_CONFIG, f"config/{FULL.name}"])
    wh.assert_ok(proc, "the run with full maneuvers at two levels")
    scenario, _ = load_npz(workdir / "results/test-full/scenarios/paper.npz")
    n_cells = scenario["grid_cells"] ** 2
    assert scenario["los"].shape[2] == 2 * n_cells and scenario["altitudes_m"].tolist() == [100.0, 120.0]
    runs = sorted((workdir / "results/test-full/runs/paper/paper").rglob("*.npz"))
    assert runs
    for path in runs:
        run, _ = load_npz(path)
        assert run["cell"].max() < n_cells and set(np.unique(run["level"])) <= {0, 1}, path
        if "q_final" in run:
            assert run["q_final"].shape[1:] == (2 * n_cells, 27), path
    assert any((load_npz(p)[0]["level"] == 1).any() for p in runs)  # some design climbs
    assert (workdir / batch).is_file()
