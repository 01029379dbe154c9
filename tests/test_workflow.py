"""Workflow integration tests: the Snakemake pipeline on config/test.yaml, end to end.

The session's one full run (``pipeline_run``) is shared by the checks of its outputs, the rerun
checks (dry runs with a changed parameter or an edited module, run one after another in its
folder, so this module stays on one test worker), the copies built on it and the reproducibility
check of test_interrupt.py. Dry runs on fresh copies (config semantics, bad configs) are in
test_config_dry_runs.py. Every run happens in a scratch copy of the workflow made from one
snapshot of the repository (see ``workflow_helpers``), never in the repository. Run with::

    python -m pytest tests/test_workflow.py -q -m workflow
"""

from __future__ import annotations

import io
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import workflow_helpers as wh

import uavmaneuver
from uavmaneuver import names

pytestmark = pytest.mark.workflow

# the default run's figures (the multiverse's come with its own target)
FIGURES = [f for t, f in names.FIGURES.items() if t not in names.MULTIVERSE_FIGURES]
FIGURE_RULES = set(names.FIGURES) - set(names.MULTIVERSE_FIGURES)
TABLE_RULES = {f"aggregate_{t}" for t in names.TABLES} | {f"aggregate_study_{s}" for s in names.STUDIES}
NOTEBOOKS = list(names.NOTEBOOKS)
CLAIMS_COLUMNS = ["claim_id", "claim", "metric", "definition", "value", "ci_low", "ci_high", "n_seeds", "holds",
                  "verdict", "source", "kind"]
ENSEMBLE_COLUMNS = ["n_cities", "share_of_cities_holding", "share_ci_low", "share_ci_high",
                    "share_of_cities_in_direction", "direction_ci_low", "direction_ci_high", "share_of_cities_refuted",
                    "refuted_ci_low", "refuted_ci_high"]
PIPELINE_RULES = {"scenario", "expected_rate", "pretrain", "simulate", "claims", "notebook", "all"} | FIGURE_RULES | TABLE_RULES


Run, run_in = wh.Run, wh.run_in


@pytest.fixture(scope="module")
def full_run(pipeline_run) -> Run:
    """`snakemake -j2 --configfile config/test.yaml` on a fresh copy: the whole DAG (shared with the
    report and SLURM tests)."""
    return pipeline_run


# ----------------------------------------------------------------------------------------------
# 1. The whole DAG
# ----------------------------------------------------------------------------------------------


def test_full_run_builds_every_target(full_run):
    files = wh.result_files(full_run.workdir)
    expected = [f"{wh.RESULTS}/figures/{fig}.{ext}" for fig in FIGURES for ext in ("pdf", "png", "csv")]
    expected += [f"{wh.RESULTS}/claims/claims.{ext}" for ext in ("csv", "md", "tex")]
    expected += [f"{wh.RESULTS}/notebooks/{nb}.html" for nb in NOTEBOOKS]
    missing = [f for f in expected if f not in files]
    assert not missing, f"missing outputs: {missing}"
    empty = [f for f in expected if files[f].stat().st_size == 0]
    assert not empty, f"empty outputs: {empty}"
    for fig in FIGURES:
        assert files[f"{wh.RESULTS}/figures/{fig}.pdf"].read_bytes()[:5] == b"%PDF-", fig
        assert files[f"{wh.RESULTS}/figures/{fig}.png"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", fig
    assert PIPELINE_RULES <= set(full_run.counts), f"rules run: {full_run.counts}"
    assert "(100%) done" in full_run.proc.stdout
    assert not wh.leftover_temporaries(full_run.workdir)
    elsewhere = [f for f in files if not f.startswith(wh.RESULTS + "/")]
    assert not elsewhere, f"the test run wrote outside its own results folder: {elsewhere[:5]}"


@pytest.mark.parametrize("fig", FIGURES)
def test_figure_csv_is_a_tidy_table(full_run, fig):
    path = full_run.workdir / wh.RESULTS / "figures" / f"{fig}.csv"
    df = pd.read_csv(path)
    assert len(df) > 0 and len(df.columns) > 1, f"{path}: {df.shape}"
    columns = [str(c) for c in df.columns]
    assert not [c for c in columns if c.startswith("Unnamed")], f"{path}: index or blank column in {columns}"
    assert len(set(columns)) == len(columns), f"{path}: repeated columns {columns}"
    assert all(c == c.strip() and c for c in columns), columns
    all_missing = [c for c in df.columns if df[c].isna().all()]
    assert not all_missing, f"{path}: columns without a single value: {all_missing}"
    assert not df.duplicated().any(), f"{path}: repeated rows (not one row per observation)"


def test_decline_tables(full_run):
    """The late decline over the headline cities, every design the batches store, and the
    registered test of its explanation: 3 variants x its designs, 3 predictions x 2 learners."""
    from uavmaneuver.analysis.decline import COLUMNS, MECHANISM_COLUMNS, PREDICTION_COLUMNS

    config = wh.load_test_config(full_run.workdir)
    folder = full_run.workdir / wh.RESULTS / "aggregates"
    decline = pd.read_csv(folder / "decline.csv")
    assert list(decline.columns) == list(COLUMNS)
    assert set(names.CITY_POLICIES + names.FAIR_POLICIES) <= set(decline["policy"]), decline["policy"].tolist()
    assert (decline["n_cities"] == config["cities"]["count"]).all() and (decline["n_seeds"] == config["cities"]["seeds"]).all()
    oracle = decline.set_index("policy").loc["oracle"]
    assert oracle[["beyond_oracle_bps_hz", "beyond_ci_low", "beyond_ci_high"]].tolist() == [0, 0, 0]
    mechanism = pd.read_csv(folder / "decline_mechanism.csv")
    assert list(mechanism.columns) == list(MECHANISM_COLUMNS)
    assert mechanism[["variant", "policy"]].drop_duplicates().shape[0] == len(mechanism) == 3 * 4
    assert set(mechanism["variant"]) == {"preregistered", "users_still", "exploration_floor"}
    assert (mechanism["n_cities"] == 2).all() and (mechanism["n_seeds"] == config["cities"]["seeds"]).all()
    predictions = pd.read_csv(folder / "decline_predictions.csv")
    assert list(predictions.columns) == list(PREDICTION_COLUMNS) and len(predictions) == 6
    assert set(predictions["verdict"]) <= {"holds", "refuted", "not shown"}, predictions["verdict"].tolist()


@pytest.mark.parametrize("table", ["claims", "illustrative"])
def test_claims_tables(full_run, table):
    """claims: decided over the headline family of cities; illustrative: the hand-drawn city."""
    results = full_run.workdir / wh.RESULTS / "claims"
    df = pd.read_csv(results / f"{table}.csv")
    config = wh.load_test_config(full_run.workdir)
    if table == "claims":
        assert list(df.columns) == CLAIMS_COLUMNS + ENSEMBLE_COLUMNS + ["holds_at", "censored_share"]
        assert (df["n_cities"] == config["cities"]["count"]).all(), df["n_cities"].tolist()
        assert (df["n_seeds"] == config["cities"]["seeds"]).all(), df["n_seeds"].tolist()
        shares = df[["share_ci_low", "share_of_cities_holding", "share_ci_high"]].to_numpy()
        assert ((shares[:, 0] <= shares[:, 1]) & (shares[:, 1] <= shares[:, 2])).all(), shares
        # the fitted expert against the paper's two experts: our test of the paper's thesis
        assert df["claim"].str.contains("fitted", case=False).sum() >= 2, df["claim"].tolist()
    else:
        assert list(df.columns) == CLAIMS_COLUMNS + ["holds_at", "censored_share"]
        # 8 claims of the paper and the parts of 5 and 6, 2 summaries against our references, then
        # the regret rows at their fixed ids: the oracle's against every design but the fitted learner,
        # which one city does not run (11-17 without 14), static_best's against the heuristic and the
        # random walk (18, 19), no thesis rows (20, 21: no fitted learner), each plug-in against both (22...)
        n_plugins = sum(isinstance(p, dict) for p in config["policies"])
        assert df["claim_id"].astype(str).tolist() == ["1", "2", "3", "4", "5", "5a", "5b", "6", "6a", "6b",
                                                       *map(str, [7, 8, 9, 10, 11, 12, 13, 15, 16, 17, 18, 19]),
                                                       *map(str, range(22, 22 + 2 * n_plugins))]
        assert (df["n_seeds"] == config["seeds"]).all(), df["n_seeds"].tolist()
    assert df["claim_id"].is_unique
    n_paper = 12  # claims 1-8 and the parts 5a, 5b, 6a, 6b
    assert df["source"].tolist() == ["paper"] * n_paper + ["ours"] * (len(df) - n_paper)  # the paper's claims first
    assert df["claim"].map(lambda s: isinstance(s, str) and s.strip() != "").all()
    assert df["definition"].map(lambda s: isinstance(s, str) and s.strip() != "").all()
    assert set(df["holds"].astype(str)) <= {"True", "False"}, df["holds"].tolist()
    for col in ("value", "ci_low", "ci_high"):
        assert pd.api.types.is_numeric_dtype(df[col]), f"{col}: {df[col].tolist()}"
    both = df.dropna(subset=["ci_low", "ci_high"])
    assert (both["ci_low"] <= both["ci_high"]).all(), both[["claim_id", "ci_low", "ci_high"]]
    for ext in ("md", "tex"):
        assert (results / f"{table}.{ext}").read_text().strip(), f"{table}.{ext} is empty"


def test_a_plugin_agent_shows_up_in_the_figures_and_claims(full_run):
    """config/test.yaml runs examples/sarsa.py as the plug-in policy 'sarsa'."""
    results = full_run.workdir / wh.RESULTS
    for fig in ("fig2_convergence", "fig4_duration", "fig6_regret"):
        assert "sarsa" in set(pd.read_csv(results / "figures" / f"{fig}.csv").policy), fig
    for table in ("claims", "illustrative"):
        claims = pd.read_csv(results / "claims" / f"{table}.csv")
        assert claims.claim.str.contains("sarsa").sum() == 2, (table, claims.claim.tolist())  # regret vs both refs


def test_check_finds_the_committed_numbers_identical(full_run, tmp_path):
    """`snakemake check` against expected/test.csv: the same code on this machine gives the same
    bytes; the verdict is on the terminal when it is computed and again when asked once more
    (check.txt up to date)."""
    copy = wh.copy_finished_run(full_run.workdir, tmp_path / "copy")
    verdict = "identical: this run against expected/test.csv"
    first = wh.run_snakemake(copy, "check")
    wh.assert_ok(first, "snakemake check")
    assert (copy / wh.RESULTS / "check.txt").read_text().startswith(verdict), wh.tail(first.stdout)
    assert verdict in first.stdout, wh.tail(first.stdout)
    again = wh.run_snakemake(copy, "check")
    wh.assert_ok(again, "snakemake check, asked again")
    assert wh.job_counts(again.stdout) == {"check": 1}, wh.tail(again.stdout)  # nothing recomputed
    assert verdict in again.stdout, wh.tail(again.stdout)


def test_the_glance_is_the_claims_tables_paper_rows(full_run):
    from uavmaneuver.report.glance import glance_markdown

    results = full_run.workdir / wh.RESULTS / "claims"
    claims, censoring = (pd.read_csv(results / f"{t}.csv", dtype={"claim_id": str}) for t in ("claims", "censoring"))
    assert (results / "glance.md").read_text() == glance_markdown(claims, censoring=censoring)


def test_artifacts_load_without_pickle_and_carry_provenance(full_run):
    artifacts = [p for f, p in wh.result_files(full_run.workdir).items() if f.endswith(".npz")]
    kinds = {Path(f).parts[2] for f in wh.result_files(full_run.workdir) if f.endswith(".npz")}
    assert {"scenarios", "expected", "pretrain", "runs"} <= kinds, kinds
    source_sha256 = wh.package_source_hash(full_run.workdir)
    for path in artifacts:
        arrays, meta = wh.load_artifact(path)
        assert arrays, f"{path}: no arrays"
        assert meta.get("package_version") == uavmaneuver.__version__, f"{path}: {meta.get('package_version')!r}"
        assert meta.get("source_sha256") == source_sha256, f"{path}: {meta.get('source_sha256')!r}"
        assert "config" in meta, f"{path}: provenance without the config subset: {sorted(meta)}"


def test_a_city_batch_rebuilds_from_its_recorded_provenance(full_run, tmp_path, monkeypatch):
    """The config and job recorded in a city batch are all it depends on: running the ensemble on
    them alone gives the artifact again, byte for byte."""
    from uavmaneuver.core.artifacts import load_npz, save_npz
    from uavmaneuver.ensembles.ensemble import run_cities
    from uavmaneuver.pipeline.configuration import city_families

    monkeypatch.chdir(full_run.workdir)
    monkeypatch.syspath_prepend(str(full_run.workdir))  # the plug-in imports from the workflow's root
    batch = sorted((full_run.workdir / wh.RESULTS / "cities").rglob("*.npz"))[0]
    _, meta = load_npz(batch)
    family = meta["job"]["family"]  # a headline family, or a level of the regime map
    families = city_families(wh.load_test_config(full_run.workdir))
    assert meta["config"]["cities"]["families"] == {family: families[family][0]}, family  # not the city indices
    save_npz(tmp_path / batch.name, run_cities(meta["config"], **meta["job"]), meta)
    assert (tmp_path / batch.name).read_bytes() == batch.read_bytes(), batch


@pytest.mark.parametrize("policy", ["enhanced_plos", "sarsa"])
def test_a_simulation_rebuilds_from_its_recorded_provenance(full_run, tmp_path, monkeypatch, policy):
    """A seed batch's recorded config and job, with the artifacts its job names (scenario, and the
    pre-trained table of an enhanced learner), give the batch again, byte for byte."""
    import numpy as np

    from uavmaneuver.agents.plugins import run_plugin
    from uavmaneuver.agents.runs import run_policy
    from uavmaneuver.core.artifacts import load_npz, save_npz
    from uavmaneuver.physics.channel import ExpertModel, SegmentedChannel
    from uavmaneuver.physics.scenario import Scenario

    monkeypatch.chdir(full_run.workdir)
    monkeypatch.syspath_prepend(str(full_run.workdir))
    results = full_run.workdir / wh.RESULTS
    batch = sorted((results / "runs").glob(f"*/paper/{policy}/*/seeds*.npz"))[-1]
    _, meta = load_npz(batch)
    c, job = meta["config"], meta["job"]
    assert (job["policy"], job["lset"]) == (policy, "paper") and batch.name == f"seeds{job['seeds'][0]}-{job['seeds'][-1]}.npz"
    sc = Scenario.load(results / "scenarios" / f"{job['scenario']}.npz")
    channel, seeds = SegmentedChannel.from_config(c["channel"]), np.asarray(job["seeds"])
    common = {"root_seed": c["root_seed"], "scenario_name": job["scenario"], "chunk_slots": c["chunk_slots"]}
    if "plugin" in c:
        out = run_plugin(c["plugin"]["entry"], c["plugin"]["params"], sc, channel, seeds, name=job["policy"],
                         offgrid_penalty=c["learning"]["offgrid_penalty"], **common)
    else:
        q0 = load_npz(results / "pretrain" / job["scenario"] / job["expert"] / f"{job['lset']}.npz")[0]["q"]
        out = run_policy(job["policy"], sc, channel, seeds, params=c["learning"], q0=q0,
                         expert=ExpertModel.from_config(c["expert"]), expected=None, **common)
    save_npz(tmp_path / batch.name, out, meta)
    assert (tmp_path / batch.name).read_bytes() == batch.read_bytes(), batch


# ----------------------------------------------------------------------------------------------
# 2, 3. Dry runs in the finished run
# ----------------------------------------------------------------------------------------------


def test_nothing_to_do_after_a_full_run(full_run):
    run = run_in(full_run.workdir, "-n")
    wh.assert_ok(run.proc, "the dry rerun")
    assert wh.NOTHING_TO_DO in run.proc.stdout, wh.tail(run.proc.stdout)
    assert run.counts == {}, run.counts


def test_a_copied_checkout_keeps_its_cache(full_run, tmp_path):
    """The finished run copied elsewhere as a folder (results/ and .snakemake/ with it) and
    installed there into a fresh venv (``pip install -e``): Snakemake finds nothing to do, as the
    rules track the package's code by content."""
    copy = wh.copy_finished_run(full_run.workdir, tmp_path / "moved")
    env = wh.install_checkout(copy)
    python = str(copy / ".venv" / "bin" / "python")
    where = subprocess.run([python, "-c", "import uavmaneuver; print(uavmaneuver.__file__)"], cwd=tmp_path, env=env,
                           capture_output=True, text=True, check=True).stdout.strip()
    assert Path(where).is_relative_to(copy / "src"), where  # the copy's own package, not the original's
    proc = wh.run_snakemake(copy, "-n", env=env, python=python)
    wh.assert_ok(proc, "the dry run in the copied checkout")
    assert wh.NOTHING_TO_DO in proc.stdout and wh.job_counts(proc.stdout) == {}, wh.tail(proc.stdout)


def test_a_package_installed_without_e_keeps_the_cache_and_tracks_its_modules(full_run, tmp_path):
    """The finished run with the same package installed as ``pip install .`` installs it (the
    wheel's files in another folder, as a container build or a cluster's shared environment has
    them): nothing to do; and an edit of one installed module plans exactly the jobs that import
    it, as the same edit in the checkout does (``test_editing_claims_code_reruns_only_the_claims``)."""
    copy = wh.copy_finished_run(full_run.workdir, tmp_path / "copy")
    site = tmp_path / "site"
    env = wh.install_package(copy, site)
    where = subprocess.run([sys.executable, "-c", "import uavmaneuver; print(uavmaneuver.__file__)"], cwd=tmp_path,
                           env=env, capture_output=True, text=True, check=True).stdout.strip()
    assert Path(where) == site / "uavmaneuver" / "__init__.py", where  # the installed files, not the checkout's
    proc = wh.run_snakemake(copy, "-n", env=env)
    wh.assert_ok(proc, "the dry run with the package installed without -e")
    assert wh.NOTHING_TO_DO in proc.stdout and wh.job_counts(proc.stdout) == {}, wh.tail(proc.stdout)
    with wh.edited_module(copy, "claims", package=site / "uavmaneuver"):
        edited = wh.run_snakemake(copy, "-n", env=env)
    wh.assert_ok(edited, "the dry run after editing the installed claims.py")
    claims = {"claims": 1, "claims_illustrative": 1, "aggregate_regime_map": 1, "regime_map": 1, "glance": 1,
              "fig10": 1}
    assert wh.job_counts(edited.stdout) == {**claims, "all": 1}, wh.tail(edited.stdout)


# ----------------------------------------------------------------------------------------------
# 4. A changed parameter reruns exactly its dependants
# ----------------------------------------------------------------------------------------------


def dry_run_with(full_run: Run, name: str, edit) -> Run:
    config = wh.load_test_config(full_run.workdir)
    edit(config)
    files = wh.write_config(full_run.workdir, name, config)
    t0 = time.monotonic()
    proc = wh.run_snakemake(full_run.workdir, "-n", configfile=files)
    run = Run(full_run.workdir, proc, time.monotonic() - t0)
    wh.assert_ok(run.proc, f"the dry run with {files}")
    return run


def test_moving_average_reruns_convergence_figure_claims_and_notebook(full_run):
    def edit(config):
        config["figures"]["moving_average_slots"] += 10

    run = dry_run_with(full_run, "moving_average", edit)
    claims = {"claims": 1, "claims_illustrative": 1, "aggregate_regime_map": 1, "regime_map": 1, "glance": 1,
              "fig10": 1}
    ensemble = {"aggregate_ensemble_convergence": 1, "fig2_ensemble": 1}  # the ensemble Fig. 2 smooths too
    decline = {"aggregate_decline": 1, "aggregate_decline_mechanism": 1}  # the decline's curves too, no simulation
    assert run.counts == {"aggregate_convergence": 1, "fig2": 1, "notebook": 1, "all": 1, **claims, **ensemble,
                          **decline}, run.counts
    assert wh.outputs_of(run.jobs, "aggregate_convergence") == [f"{wh.RESULTS}/aggregates/convergence.csv"]
    assert wh.outputs_of(run.jobs, "fig2") == [f"{wh.RESULTS}/figures/fig2_convergence.{e}" for e in ("csv", "pdf", "png")]
    assert wh.outputs_of(run.jobs, "notebook") == [f"{wh.RESULTS}/notebooks/read_results.html"]


def test_mc_samples_reruns_expected_rates_and_references_only(full_run):
    def edit(config):
        config["oracle"]["mc_samples"] += 2

    run = dry_run_with(full_run, "mc_samples", edit)
    for rule in ("scenario", "pretrain"):
        assert rule not in run.counts, run.counts
    assert run.counts.get("expected_rate") == full_run.counts["expected_rate"], run.counts
    references = {"oracle", "static_best", names.FAIR_ORACLE}
    planned = wh.outputs_of(run.jobs, "simulate")
    assert planned == full_run.simulate_outputs(references), planned
    assert {"aggregate_duration", "aggregate_regret", "fig4", "fig6", "claims_illustrative", "all"} <= set(run.counts), \
        run.counts
    assert "claims" not in run.counts and "city_batch" not in run.counts, run.counts  # cities: cities.mc_samples


def test_no_exploration_floor_changes_no_job_and_a_floor_reruns_every_learner(full_run):
    """``learning.epsilon_min: 0`` is the run as it was (every job's params and inputs unchanged);
    a floor reruns every learner's run (and, as any learning key does, the references' simulate
    jobs, whose params carry the learning section), no scenario and no expected-rate table."""
    def none(config):
        config["learning"]["epsilon_min"] = 0

    def floor(config):
        config["learning"]["epsilon_min"] = 0.05

    assert dry_run_with(full_run, "no_floor", none).counts == {}
    run = dry_run_with(full_run, "floor", floor)
    planned = set(wh.outputs_of(run.jobs, "simulate"))
    assert set(full_run.simulate_outputs(names.LEARNERS + names.FAIR_LEARNERS)) <= planned, sorted(planned)
    assert {"scenario", "expected_rate"}.isdisjoint(run.counts) and run.counts["city_batch"] > 0, run.counts


# ----------------------------------------------------------------------------------------------
# 5. An edited module reruns the steps that use it
# ----------------------------------------------------------------------------------------------


def dry_run_after_editing(full_run: Run, module: str) -> Run:
    """Dry run while the copy's ``<module>.py`` is edited (see ``wh.edited_module``)."""
    with wh.edited_module(full_run.workdir, module):
        run = run_in(full_run.workdir, "-n")
    wh.assert_ok(run.proc, f"the dry run after editing {module}.py")
    return run


def test_editing_plotting_reruns_figures_and_notebooks_only(full_run):
    run = dry_run_after_editing(full_run, "plotting")
    expected = {rule: 1 for rule in FIGURE_RULES} | {"notebook": full_run.counts["notebook"], "all": 1}
    assert run.counts == expected, run.counts


def test_editing_the_online_learner_reruns_only_the_learners_jobs(full_run):
    run = dry_run_after_editing(full_run, "online")
    for rule in ("scenario", "expected_rate", "pretrain"):
        assert rule not in run.counts, run.counts
    planned = set(wh.outputs_of(run.jobs, "simulate"))
    learners = set(full_run.simulate_outputs(names.LEARNERS + names.FAIR_LEARNERS))
    assert learners and planned == learners, sorted(planned ^ learners)


def test_editing_pretraining_reruns_pretrain_and_learners_not_references(full_run):
    run = dry_run_after_editing(full_run, "learning")
    for rule in ("scenario", "expected_rate"):
        assert rule not in run.counts, run.counts
    assert run.counts.get("pretrain") == full_run.counts["pretrain"], run.counts
    planned = set(wh.outputs_of(run.jobs, "simulate"))
    assert planned == set(full_run.simulate_outputs(names.LEARNERS + names.FAIR_LEARNERS)), planned


def test_a_module_moved_to_another_subpackage_reruns_exactly_what_editing_its_importer_does(full_run, tmp_path):
    """The online learner moved from ``agents`` to ``physics`` in a copy of the finished run (its own
    imports and its one importer's, ``agents/policies.py``, rewritten): Snakemake plans exactly the
    jobs that editing ``policies`` plans (the moved module's every importer runs ``policies``), and
    the moved code still runs (one learner's simulation, rebuilt, is byte-identical)."""
    copy = wh.copy_finished_run(full_run.workdir, tmp_path / "moved")
    package = wh.package_dir(copy)
    online = (package / "agents" / "online.py").read_text()
    (package / "physics" / "online.py").write_text(online.replace("from ..physics.", "from ."))
    (package / "agents" / "online.py").unlink()
    policies = package / "agents" / "policies.py"
    assert "from .online import" in policies.read_text()
    policies.write_text(policies.read_text().replace("from .online import", "from ..physics.online import"))
    moved = wh.run_snakemake(copy, "-n")
    wh.assert_ok(moved, "the dry run after moving online.py to physics/")
    assert wh.job_counts(moved.stdout) == dry_run_after_editing(full_run, "policies").counts
    target = copy / full_run.simulate_outputs(["rl"])[0]
    before, before_meta = wh.load_artifact(target)
    rebuilt = wh.run_snakemake(copy, str(target.relative_to(copy)), "--forcerun", "simulate", jobs=1)
    wh.assert_ok(rebuilt, f"rebuilding {target} with the moved learner")
    after, after_meta = wh.load_artifact(target)
    assert before.keys() == after.keys() and all(np.array_equal(before[k], after[k]) for k in before)
    assert after_meta.pop("source_sha256") != before_meta.pop("source_sha256")  # the moved tree's own hash
    assert after_meta == before_meta


def test_editing_a_plugins_module_reruns_its_runs_and_the_city_batches(full_run):
    """What the README says: the plug-in's own runs on the illustrative city (no other policy's),
    and every city batch (each runs every policy, the plug-in included), with what reads them."""
    with wh.edited_file(full_run.workdir, full_run.workdir / "examples" / "sarsa.py"):
        run = run_in(full_run.workdir, "-n")
    wh.assert_ok(run.proc, "the dry run after editing examples/sarsa.py")
    planned = wh.outputs_of(run.jobs, "simulate")
    assert planned and planned == full_run.simulate_outputs(["sarsa"]), planned
    assert wh.outputs_of(run.jobs, "city_batch") == wh.outputs_of(full_run.jobs, "city_batch")
    assert not {"scenario", "expected_rate", "pretrain"} & set(run.counts), run.counts


# ----------------------------------------------------------------------------------------------
# 9. The HTML report, and claims code
# ----------------------------------------------------------------------------------------------


def test_html_report_shows_every_figure_with_its_caption(full_run, tmp_path):
    """`snakemake --report` renders every figure tagged for the report, with its caption."""
    report = tmp_path / "report.html"
    proc = wh.run_snakemake(full_run.workdir, "--report", str(report))
    wh.assert_ok(proc, "snakemake --report")
    html = report.read_text(errors="replace")
    missing = [fig for fig in FIGURES if f"{fig}.png" not in html]
    assert not missing, f"figures missing from the report: {missing}"
    assert "Simulation setup: the buildings" in html  # fig1's caption, rendered from the template


def test_editing_claims_code_reruns_only_the_claims(full_run):
    """Report-side code is tracked apart from the simulation side, module by module."""
    run = dry_run_after_editing(full_run, "claims")
    claims = {"claims": 1, "claims_illustrative": 1, "aggregate_regime_map": 1, "regime_map": 1, "glance": 1,
              "fig10": 1}
    assert run.counts == {**claims, "all": 1}, run.counts


def test_target_costs_sum_the_benchmark_records_of_the_jobs_a_target_needs(full_run):
    """``benchmarks/target_costs.py`` (the README's per-target costs): over the whole DAG it sums
    every simulation job's recorded run time; a figure needs a part of them."""
    proc = subprocess.run([sys.executable, str(wh.REPO / "benchmarks" / "target_costs.py"), "fig2", "all",
                           "--configfile", wh.TEST_CONFIG], cwd=full_run.workdir, env=wh.env_for(full_run.workdir),
                          capture_output=True, text=True, timeout=wh.RUN_TIMEOUT_S)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    rows = pd.read_csv(io.StringIO(proc.stdout), sep="\t", index_col="target")
    records = [path for rule in ("scenario", "expected_rate", "pretrain", "simulate", "cities", "decline")
               for path in (full_run.workdir / "benchmarks" / "test" / rule).rglob("*.tsv")]
    assert rows.loc["all", "simulation_jobs"] == len(records) > 0
    total = sum(pd.read_csv(path, sep="\t")["s"].iloc[0] for path in records)
    assert rows.loc["all", "simulation_s"] == pytest.approx(total, abs=0.1)
    assert 0 < rows.loc["fig2", "simulation_jobs"] < rows.loc["all", "simulation_jobs"]
    assert rows.loc["all", "jobs"] == sum(full_run.counts.values())
