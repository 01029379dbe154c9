"""`snakemake multiverse` on config/test.yaml (on the session's full run, ``multiverse_run``): the
tables and the figure it writes, with the columns other code reads, and the pre-registered
specification equal to the headline claims table."""

import pandas as pd
import pytest
import workflow_helpers as wh

from uavmaneuver.analysis.claims import series
from uavmaneuver.analysis.multiverse import CLAIM_COLUMNS, ROBUSTNESS_COLUMNS, Choices

pytestmark = pytest.mark.workflow


@pytest.fixture(scope="module")
def results(multiverse_run):
    return multiverse_run.workdir / wh.RESULTS


def test_the_multiverse_runs_only_its_own_jobs_on_a_finished_run(multiverse_run):
    """It reuses the full run's headline batches and claims: nothing of the default DAG reruns (the
    session's run asks for the extension's study too, which has jobs of its own)."""
    jobs = set(wh.job_counts(multiverse_run.proc.stdout))
    assert jobs and all(job.startswith(("multiverse", "maneuvers")) or job == "fig8" for job in jobs), jobs
    assert any(job.startswith("multiverse") for job in jobs), jobs


def test_specifications_have_the_agreed_columns_and_designs(results, test_yaml_config):
    table = pd.read_csv(results / "multiverse" / "specifications.csv", dtype={"claim_id": str})
    choices = Choices.from_config(test_yaml_config)
    assert list(table.columns) == ["spec_id", "design", *choices.keys, *CLAIM_COLUMNS]
    assert set(table.design) == {"preregistered", "one_at_a_time", "joint", "favourable_fresh"}
    per_design = table.groupby("design").spec_id.nunique()
    assert per_design["joint"] == test_yaml_config["multiverse"]["joint"]["samples"]
    assert per_design["one_at_a_time"] == sum(len(v) - 1 for v in {**choices.simulation, **choices.analysis}.values())
    fresh = table[table.design == "favourable_fresh"]
    assert fresh.spec_id.nunique() == 1 and fresh.spec_id.iloc[0] in set(table[table.design == "joint"].spec_id)
    assert set(fresh.n_cities) == {test_yaml_config["multiverse"]["favourable"]["cities"]}


def test_the_preregistered_specification_is_the_headline_table(results):
    claims = pd.read_csv(results / "claims" / "claims.csv", dtype={"claim_id": str})
    claims = claims[claims.claim_id.map(series) == ""].reset_index(drop=True)  # F1-F3: not the multiverse's
    table = pd.read_csv(results / "multiverse" / "specifications.csv", dtype={"claim_id": str})
    pre = table[table.design == "preregistered"].reset_index(drop=True)
    columns = ["claim_id", "source", "value", "ci_low", "ci_high", "holds", "n_cities", "n_seeds",
               "share_of_cities_holding"]
    pd.testing.assert_frame_equal(pre[columns], claims[columns])


def test_robustness_tables_and_figure(results):
    robustness = pd.read_csv(results / "multiverse" / "robustness.csv", dtype={"claim_id": str})
    assert list(robustness.columns)[: len(ROBUSTNESS_COLUMNS)] == list(ROBUSTNESS_COLUMNS)
    text = (results / "multiverse" / "robustness.md").read_text()
    for row in robustness.itertuples():
        assert f"- Claim {row.claim_id} {row.wording}." in text
    for ext in ("pdf", "png", "csv"):
        assert (results / "figures" / f"multiverse.{ext}").stat().st_size > 0


def test_the_joint_inference_tables_follow_the_robustness_tables_own(results, test_yaml_config):
    """robustness.csv ends with the joint null test's columns; every joint specification's city
    effects sit beside its claims job's rows; the decision sensitivity has a share of every choice
    and the residual for every claim."""
    from uavmaneuver.analysis.multiverse_cities import CITY_EFFECT_COLUMNS
    from uavmaneuver.analysis.multiverse_inference import INFERENCE_COLUMNS, RESIDUAL, SENSITIVITY_COLUMNS

    robustness = pd.read_csv(results / "multiverse" / "robustness.csv", dtype={"claim_id": str})
    assert list(robustness.columns) == [*ROBUSTNESS_COLUMNS, "wording", *INFERENCE_COLUMNS]
    assert robustness.joint_null_p.between(0, 1).all()
    assert (robustness.joint_holding_t <= robustness.joint_total).all()
    specs = pd.read_csv(results / "multiverse" / "specifications.csv", dtype={"claim_id": str})
    joint = specs[specs.design == "joint"]
    cities = pd.concat([pd.read_csv(p, dtype={"claim_id": str})
                        for p in sorted((results / "multiverse" / "parts" / "joint").glob("*.cities.csv"))])
    assert tuple(cities.columns) == CITY_EFFECT_COLUMNS
    assert len(cities) == len(joint) * test_yaml_config["multiverse"]["joint"]["cities"]
    assert set(zip(cities.spec_id, cities.claim_id)) == set(zip(joint.spec_id, joint.claim_id))
    sensitivity = pd.read_csv(results / "multiverse" / "decision_sensitivity.csv", dtype={"claim_id": str})
    choices = Choices.from_config(test_yaml_config)
    assert tuple(sensitivity.columns) == SENSITIVITY_COLUMNS
    assert sensitivity.groupby("claim_id", sort=False).choice.apply(list).tolist() == (
        [[*choices.keys, RESIDUAL]] * joint.claim_id.nunique())
    for ext in ("pdf", "png", "csv"):
        assert (results / "figures" / f"decision_sensitivity.{ext}").stat().st_size > 0
