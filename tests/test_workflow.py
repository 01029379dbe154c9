"""Workflow integration tests: the Snakemake pipeline on config/test.yaml, end to end.

One full run (module fixture ``full_run``) is shared by the checks of its outputs, the rerun
checks (dry runs with a changed parameter or an edited module) and the reproducibility check.
A second run on a fresh copy is interrupted a few seconds in and then completed
(``interrupted_run``, with ``$UAVMANEUVER_WORKFLOW_RESUME_JOBS`` cores, default 1); its results
must equal the first run's byte for byte. Every run happens in a scratch copy of the workflow made
from one snapshot of the repository (see ``workflow_helpers``), never in the repository. Run with::

    python -m pytest tests/test_workflow.py -q -m workflow
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pandas as pd
import pytest

import uavmaneuver
from uavmaneuver import names

import workflow_helpers as wh

pytestmark = pytest.mark.workflow

FIGURES = list(names.FIGURES.values())
FIGURE_RULES = set(names.FIGURES)
TABLE_RULES = {f"aggregate_{t}" for t in names.TABLES} | {f"aggregate_study_{s}" for s in names.STUDIES}
NOTEBOOKS = list(names.NOTEBOOKS)
CLAIMS_COLUMNS = ["claim_id", "claim", "metric", "definition", "value", "ci_low", "ci_high", "n_seeds", "holds",
                  "source"]
ENSEMBLE_COLUMNS = ["n_cities", "share_of_cities_holding", "share_ci_low", "share_ci_high", "holds_at"]
PIPELINE_RULES = {"scenario", "expected_rate", "pretrain", "simulate", "claims", "notebook", "all"} | FIGURE_RULES | TABLE_RULES
#: Cores of the run that completes the interrupted one: the first run uses -j2, so the comparison
#: also checks that results do not depend on how many jobs run at once.
RESUME_JOBS = int(os.environ.get("UAVMANEUVER_WORKFLOW_RESUME_JOBS", 1))


Run, run_in = wh.Run, wh.run_in


@pytest.fixture(scope="module")
def source(workflow_snapshot) -> Path:
    """The session's one snapshot of the workflow and package: every copy below is made from it."""
    return workflow_snapshot


@pytest.fixture
def fresh_copy(source, tmp_path) -> Path:
    return wh.copy_workflow(tmp_path / "wf", source)


@pytest.fixture(scope="module")
def full_run(pipeline_run) -> Run:
    """`snakemake -j2 --configfile config/test.yaml` on a fresh copy: the whole DAG (shared with the
    report and SLURM tests)."""
    return pipeline_run


@pytest.fixture(scope="module")
def interrupted_run(source, tmp_path_factory):
    """A full run on another fresh copy, interrupted (SIGINT to its process group, as Ctrl-C does)
    once some jobs have finished and a simulation job is known to be running (its log exists, its
    output does not), then completed with ``-j RESUME_JOBS``.

    Returns (the completed run, exit code of the interrupted run, results/ files and leftover
    temporaries right after the interrupt, log of the interrupted run)."""
    workdir = wh.copy_workflow(tmp_path_factory.mktemp("interrupted") / "wf", source)
    log_path = workdir.parent / "interrupted.log"
    proc = wh.start_snakemake(workdir, log_path=log_path)
    try:
        started = wh.wait_for(lambda: (len(wh.result_files(workdir)) >= 2 and wh.running_simulations(workdir))
                              or proc.poll() is not None, timeout=300, poll=0.05)
        assert started and proc.poll() is None, f"the run to interrupt did not get going:\n{log_path.read_text()}"
    finally:
        code = wh.interrupt(proc, signal.SIGINT)
    after = {"files": sorted(wh.result_files(workdir)), "temporaries": wh.leftover_temporaries(workdir)}
    completed = run_in(workdir, jobs=RESUME_JOBS)
    return completed, code, after, log_path.read_text()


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


@pytest.mark.parametrize("table", ["claims", "illustrative"])
def test_claims_tables(full_run, table):
    """claims: decided over the headline family of cities; illustrative: the hand-drawn city."""
    results = full_run.workdir / wh.RESULTS / "claims"
    df = pd.read_csv(results / f"{table}.csv")
    config = wh.load_test_config(full_run.workdir)
    if table == "claims":
        assert list(df.columns) == CLAIMS_COLUMNS + ENSEMBLE_COLUMNS
        assert (df["n_cities"] == config["cities"]["count"]).all(), df["n_cities"].tolist()
        assert (df["n_seeds"] == config["cities"]["seeds"]).all(), df["n_seeds"].tolist()
        shares = df[["share_ci_low", "share_of_cities_holding", "share_ci_high"]].to_numpy()
        assert ((shares[:, 0] <= shares[:, 1]) & (shares[:, 1] <= shares[:, 2])).all(), shares
        # the fitted expert against the paper's two experts: our test of the paper's thesis
        assert df["claim"].str.contains("fitted", case=False).sum() >= 2, df["claim"].tolist()
    else:
        assert list(df.columns) == CLAIMS_COLUMNS + ["holds_at"]
        # 8 claims of the paper and the parts of 5 and 6, 2 summaries against our references, then
        # one regret row per (reference, other policy): oracle vs 6 policies, static_best vs 5, and
        # each plug-in vs both
        n_plugins = sum(isinstance(p, dict) for p in config["policies"])
        assert df["claim_id"].astype(str).tolist() == ["1", "2", "3", "4", "5", "5a", "5b", "6", "6a", "6b",
                                                       *map(str, range(7, 22 + 2 * n_plugins))]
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
    """`snakemake check` against expected/test.csv: the same code on this machine gives the same bytes."""
    copy = wh.copy_finished_run(full_run.workdir, tmp_path / "copy")
    proc = wh.run_snakemake(copy, "check", env=wh.env_for(copy, package_of=full_run.workdir))
    wh.assert_ok(proc, "snakemake check")
    assert (copy / wh.RESULTS / "check.txt").read_text().startswith("identical"), wh.tail(proc.stdout)


def test_the_glance_is_the_claims_tables_paper_rows(full_run):
    from uavmaneuver.digest import glance_markdown

    results = full_run.workdir / wh.RESULTS / "claims"
    assert (results / "glance.md").read_text() == glance_markdown(pd.read_csv(results / "claims.csv"))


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


# ----------------------------------------------------------------------------------------------
# 2, 3. Dry runs
# ----------------------------------------------------------------------------------------------


def test_dry_run_lists_jobs_and_writes_nothing(fresh_copy):
    workdir = fresh_copy
    run = run_in(workdir, "-n")
    wh.assert_ok(run.proc, "the dry run")
    assert PIPELINE_RULES <= set(run.counts), f"planned: {run.counts}"
    assert run.counts["all"] == 1
    assert sum(len(wh.outputs_of(run.jobs, rule)) for rule in FIGURE_RULES) == 3 * len(FIGURES)
    assert not (workdir / "results").exists(), sorted(wh.result_files(workdir))


def test_dry_run_needs_neither_numba_nor_matplotlib(fresh_copy, tmp_path):
    """Planning imports no compiled or plotting code: a dry run works where neither can load."""
    blocked = tmp_path / "blocked"
    for module in ("numba", "matplotlib"):
        (blocked / module).mkdir(parents=True)
        (blocked / module / "__init__.py").write_text(f"raise ImportError('{module} is blocked by the test')\n")
    env = wh.env_for(fresh_copy)
    env["PYTHONPATH"] = os.pathsep.join([str(blocked), env["PYTHONPATH"]])
    proc = wh.run_snakemake(fresh_copy, "-n", env=env)
    wh.assert_ok(proc, "the dry run without numba and matplotlib")
    assert "Job stats:" in proc.stdout


def test_nothing_to_do_after_a_full_run(full_run):
    run = run_in(full_run.workdir, "-n")
    wh.assert_ok(run.proc, "the dry rerun")
    assert wh.NOTHING_TO_DO in run.proc.stdout, wh.tail(run.proc.stdout)
    assert run.counts == {}, run.counts


# ----------------------------------------------------------------------------------------------
# 3b. Snakemake's own config semantics: layered files, overrides, one results folder per run
# ----------------------------------------------------------------------------------------------


def _dry_run(workdir, *args, configfile=None):
    cmd = [sys.executable, "-m", "snakemake", "-n", *args] + (["--configfile", configfile] if configfile else [])
    return subprocess.run(cmd, cwd=workdir, env=wh.env_for(workdir), capture_output=True, text=True, timeout=300)


def test_a_partial_config_layers_over_the_default_and_gets_its_own_folder(fresh_copy):
    (fresh_copy / "config" / "mine.yaml").write_text("seeds: 8\n")
    proc = _dry_run(fresh_copy, configfile="config/mine.yaml")
    assert proc.returncode == 0, wh.tail(proc.stdout + proc.stderr)
    out = proc.stdout + proc.stderr
    planned = wh.outputs_of(wh.planned_jobs(out), "simulate")
    assert planned and all(p.startswith("results/custom-") for p in planned), planned[:3]
    assert any("seeds0-7.npz" in p for p in planned), planned[:3]  # seeds: 8, everything else inherited


def test_the_default_config_writes_to_the_paper_folder(fresh_copy):
    proc = _dry_run(fresh_copy)
    assert proc.returncode == 0, wh.tail(proc.stdout + proc.stderr)
    planned = wh.outputs_of(wh.planned_jobs(proc.stdout + proc.stderr), "simulate")
    assert planned and all(p.startswith("results/paper/") for p in planned), planned[:3]


@pytest.mark.parametrize("override", [["horizon_slots=4000", "seeds=16"], ["learning={alpha: 0.5}"],
                                      ["run=mine", "figures={durations: [100, 20000]}"]])
def test_config_overrides_work_on_their_own(fresh_copy, override):
    """A shorter horizon drops the durations and slots beyond it; nested values merge."""
    proc = _dry_run(fresh_copy, "--config", *override)
    assert proc.returncode == 0, wh.tail(proc.stdout + proc.stderr)


def test_keys_of_another_building_layout_are_an_error_naming_both(fresh_copy):
    (fresh_copy / "config" / "grid.yaml").write_text(
        "scenario:\n  buildings: {layout: manhattan, block_m: 40, street_m: 10, height_m: 40}\n")
    proc = _dry_run(fresh_copy, configfile="config/grid.yaml")
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "manhattan" in out and "'boxes'" in out and "null" in out, wh.tail(out)
    (fresh_copy / "config" / "grid.yaml").write_text(
        "scenario:\n  buildings: {layout: manhattan, block_m: 40, street_m: 10, height_m: 40, boxes: null}\n")
    proc = _dry_run(fresh_copy, configfile="config/grid.yaml")
    assert proc.returncode == 0, wh.tail(proc.stdout + proc.stderr)


def test_a_key_typo_names_the_key_and_the_closest_one_without_a_schema_dump(fresh_copy):
    (fresh_copy / "config" / "typo.yaml").write_text("learning: {alpah: 0.5}\n")
    proc = _dry_run(fresh_copy, configfile="config/typo.yaml")
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "'learning.alpah'" in out and "'learning.alpha'" in out, wh.tail(out)
    assert "Failed validating" not in out and len(out.splitlines()) < 12, out


def test_an_unknown_target_lists_the_valid_ones(fresh_copy):
    proc = _dry_run(fresh_copy, "fig7")
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "unknown target 'fig7'" in out and "fig6" in out and "claims" in out, wh.tail(out)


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
    claims = {"claims": 1, "claims_illustrative": 1, "aggregate_regime_map": 1, "regime_map": 1, "glance": 1}
    assert run.counts == {"aggregate_convergence": 1, "fig2": 1, "notebook": 1, "all": 1, **claims}, run.counts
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
    references = {"oracle", "static_best"}
    planned = wh.outputs_of(run.jobs, "simulate")
    assert planned == full_run.simulate_outputs(references), planned
    assert {"aggregate_duration", "aggregate_regret", "fig4", "fig6", "claims_illustrative", "all"} <= set(run.counts), \
        run.counts
    assert "claims" not in run.counts and "city_batch" not in run.counts, run.counts  # cities: cities.mc_samples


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
    learners = set(full_run.simulate_outputs(names.LEARNERS))
    assert learners and planned == learners, sorted(planned ^ learners)


def test_editing_pretraining_reruns_pretrain_and_learners_not_references(full_run):
    run = dry_run_after_editing(full_run, "learning")
    for rule in ("scenario", "expected_rate"):
        assert rule not in run.counts, run.counts
    assert run.counts.get("pretrain") == full_run.counts["pretrain"], run.counts
    planned = set(wh.outputs_of(run.jobs, "simulate"))
    assert planned == set(full_run.simulate_outputs(names.LEARNERS)), planned


# ----------------------------------------------------------------------------------------------
# 6. Bad configs fail before any job, naming the key
# ----------------------------------------------------------------------------------------------


def _set(path, value):
    def edit(config):
        node = config
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value
    return edit


def _add_policy(config):
    config["policies"].append("teleport")


def _add_broken_plugin(config):
    config["policies"].append({"name": "mine", "entry": "examples.nowhere:Agent"})


BAD_CONFIGS = {
    "wrong_type": (_set(["horizon_slots"], "abc"), ["horizon_slots"]),
    "out_of_range": (_set(["learning", "alpha"], 1.5), ["learning", "alpha"]),
    "unknown_policy": (_add_policy, ["policies", "teleport"]),
    "broken_plugin": (_add_broken_plugin, ["plug-in 'mine'", "examples.nowhere:Agent"]),
    "unknown_top_level_key": (_set(["colour"], "red"), ["colour"]),
    "unknown_nested_key": (_set(["channel", "bandwidth_hz"], 1.0e6), ["bandwidth_hz"]),
    "missing_buildings_file": (_set(["scenario", "buildings"], {"layout": "file", "path": "does/not/exist.csv"}),
                               ["path", "does/not/exist.csv"]),
    "uav_start_off_centre": (_set(["scenario", "uav_start_m"], [-93, -95]), ["uav_start_m"]),
    "no_users": (_set(["scenario", "users", "waypoints"], []), ["waypoints"]),
}


def _run_bad_config(workdir, case, *args):
    edit, _ = BAD_CONFIGS[case]
    config = wh.load_test_config(workdir)
    edit(config)
    return wh.run_snakemake(workdir, *args, configfile=wh.write_config(workdir, case, config))


def _assert_rejected(case, proc):
    assert proc.returncode != 0, f"{case}: accepted:\n{wh.tail(proc.stdout)}"
    for key in BAD_CONFIGS[case][1]:
        assert key in proc.stdout, f"{case}: {key!r} not named in the error:\n{wh.tail(proc.stdout)}"
    assert "Job stats:" not in proc.stdout, f"{case}: jobs were planned:\n{wh.tail(proc.stdout)}"


@pytest.fixture(scope="module")
def bad_config_dry_runs(source, tmp_path_factory):
    """Every bad config as a dry run, each in its own copy, two at a time."""
    def dry_run(case):
        return _run_bad_config(wh.copy_workflow(tmp_path_factory.mktemp(f"bad_{case}") / "wf", source), case, "-n")

    with ThreadPoolExecutor(max_workers=2) as pool:
        return dict(zip(BAD_CONFIGS, pool.map(dry_run, BAD_CONFIGS)))


@pytest.mark.parametrize("case", BAD_CONFIGS)
def test_bad_config_is_rejected_while_the_dag_is_built(bad_config_dry_runs, case):
    """A dry run: the config is checked before Snakemake plans a single job."""
    _assert_rejected(case, bad_config_dry_runs[case])


def test_a_rejected_config_writes_nothing(fresh_copy):
    """The same check in a real run: it stops before any job, so results/ is never created."""
    _assert_rejected("out_of_range", _run_bad_config(fresh_copy, "out_of_range"))
    assert not (fresh_copy / "results").exists(), sorted(wh.result_files(fresh_copy))


# ----------------------------------------------------------------------------------------------
# 7, 8. Interrupt safety and reproducibility
# ----------------------------------------------------------------------------------------------


def test_interrupted_run_resumes_cleanly(interrupted_run):
    completed, code, after, log = interrupted_run
    assert code != 0, f"the run finished before it could be interrupted:\n{wh.tail(log)}"
    assert "100%) done" not in log
    assert after["files"], "the interrupted run had not written anything yet"
    wh.assert_ok(completed.proc, "the run completing the interrupted one")
    assert not wh.leftover_temporaries(completed.workdir), wh.leftover_temporaries(completed.workdir)
    for path in [p for f, p in wh.result_files(completed.workdir).items() if f.endswith(".npz")]:
        wh.load_artifact(path)  # raises on a truncated or corrupt file
    assert wh.NOTHING_TO_DO in wh.run_snakemake(completed.workdir, "-n").stdout


def test_interrupt_leaves_no_temporaries(interrupted_run):
    """Right after the interrupt (before the rerun), no partial file is left under results/."""
    _, _, after, log = interrupted_run
    assert not after["temporaries"], f"left behind by the interrupt: {after['temporaries']}\n{wh.tail(log, 30)}"


def test_reproducible_across_runs_and_cores(full_run, interrupted_run):
    """-j2 in one go, and -j2 interrupted then completed with -j RESUME_JOBS, give the same bytes
    for every file under results/, the notebook HTML included (its cell ids are numbered, not
    random, and it records no timings)."""
    completed = interrupted_run[0]
    wh.assert_ok(completed.proc, "the second run")
    first, second = wh.result_files(full_run.workdir), wh.result_files(completed.workdir)
    assert sorted(first) == sorted(second), sorted(set(first) ^ set(second))
    differ = [f for f in first if first[f].read_bytes() != second[f].read_bytes()]
    assert not differ, f"differ between the two runs: {differ}"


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
    claims = {"claims": 1, "claims_illustrative": 1, "aggregate_regime_map": 1, "regime_map": 1, "glance": 1}
    assert run.counts == {**claims, "all": 1}, run.counts
