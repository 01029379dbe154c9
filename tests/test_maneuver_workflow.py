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

from uavmaneuver.analysis.ensemble_claims import COLUMNS
from uavmaneuver.analysis.multiverse_jobs import unpack
from uavmaneuver.core.artifacts import load_npz, read_table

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


def test_the_maneuvers_target_decides_m1_to_m5_on_runs_the_city_ensemble_shares(multiverse_run, test_yaml_config):
    """`snakemake maneuvers` on the test config (the session's run asks for it beside the
    multiverse): claims M1-M5 with the claims table's columns, every design under both sets, fig8;
    and the four set's runs are the city ensemble's own (the same cities and seeds fly the same
    numbers in both batches), so the study is paired with the headline."""
    results = multiverse_run.workdir / wh.RESULTS
    family, study = test_yaml_config["cities"]["headline"], test_yaml_config["maneuvers"]
    claims = read_table(results / "maneuvers/claims.csv", dtype={"claim_id": str})
    assert list(claims.columns) == list(COLUMNS) and claims.claim_id.tolist() == ["M1", "M2", "M3", "M4", "M5"]
    assert (claims.n_cities == study["cities"]).all() and (claims.n_seeds == study["seeds"]).all()
    designs = read_table(results / "maneuvers/designs.csv")
    assert set(designs.set) == {"four", "full"} and {"dqn", "oracle", "rl"} <= set(designs.design)
    for ext in ("pdf", "png", "csv"):
        assert (results / f"figures/fig8_maneuvers.{ext}").is_file()
    batch = unpack(load_npz(results / f"maneuvers/batches/cities0-{study['cities'] - 1}.npz")[0])
    ensemble = load_npz(results / f"cities/{family}/cities0-1.npz")[0]
    seeds = study["seeds"]
    for design in ("rl", "enhanced_plos", "heuristic", "oracle"):
        np.testing.assert_array_equal(batch["four"][f"prefix__{design}"], ensemble[f"prefix__{design}"][:, :seeds])
    levels = batch["full"]["altitude__rl"]
    assert levels.min() >= study["altitudes_m"][0] and levels.max() <= study["altitudes_m"][-1]
