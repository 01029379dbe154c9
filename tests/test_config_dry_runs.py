"""Dry runs on fresh copies of the workflow (config/test.yaml): what a dry run plans and imports,
Snakemake's config semantics (layered files, overrides, one results folder per run, the plug-in
list) and bad configs, each rejected before any job, naming the key. Run with::

    python -m pytest tests/test_config_dry_runs.py -q
"""

from __future__ import annotations

import os
import re
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest
import workflow_helpers as wh

from uavmaneuver import names

pytestmark = pytest.mark.workflow

# the default run's figures (the multiverse's come with its own target)
FIGURES = [f for t, f in names.FIGURES.items() if t not in names.MULTIVERSE_FIGURES]
FIGURE_RULES = set(names.FIGURES) - set(names.MULTIVERSE_FIGURES)
TABLE_RULES = {f"aggregate_{t}" for t in names.TABLES} | {f"aggregate_study_{s}" for s in names.STUDIES}
PIPELINE_RULES = {"scenario", "expected_rate", "pretrain", "simulate", "claims", "notebook", "all"} | FIGURE_RULES | TABLE_RULES

run_in = wh.run_in


@pytest.fixture(scope="module")
def source(workflow_snapshot) -> Path:
    """The session's one snapshot of the workflow and package: every copy below is made from it."""
    return workflow_snapshot


@pytest.fixture
def fresh_copy(source, tmp_path) -> Path:
    return wh.copy_workflow(tmp_path / "wf", source)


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
    assert not {"maneuvers_batch", "fig8"} & set(run.counts), "the default run flies the extension's study"
    assert not (workdir / "results").exists(), sorted(wh.result_files(workdir))


def test_dry_run_needs_neither_numba_matplotlib_nor_scipy(fresh_copy, tmp_path):
    """Planning imports no compiled, plotting or statistics code (scipy.stats alone takes seconds
    to import, and every Snakemake start plans, SLURM jobs included): a dry run works where none
    of them can load."""
    blocked = tmp_path / "blocked"
    for module in ("numba", "matplotlib", "scipy"):
        (blocked / module).mkdir(parents=True)
        (blocked / module / "__init__.py").write_text(f"raise ImportError('{module} is blocked by the test')\n")
    env = wh.env_for(fresh_copy)
    env["PYTHONPATH"] = os.pathsep.join([str(blocked), env["PYTHONPATH"]])
    proc = wh.run_snakemake(fresh_copy, "-n", env=env)
    wh.assert_ok(proc, "the dry run without numba, matplotlib and scipy")
    assert "Job stats:" in proc.stdout


#: The time stamp Snakemake prints above each planned job.
STAMP = re.compile(r"\[\w{3} \w{3} +\d+ [\d:]+ \d{4}\]")


def test_a_forked_dry_run_says_what_a_subprocess_says(fresh_copy):
    """``wh.dry_run`` (a process forked from one that imported Snakemake) plans what ``python -m
    snakemake`` plans: the same lines, apart from the dates and the workflow id. Only orders
    may differ: of the two streams' lines (merged as they come), and of the files a reason lists (a set,
    whose order changes from one process to the next)."""
    def lines(text):
        return sorted(sorted(re.split(r"[\s,;]+", line.strip())) for line in text.splitlines()
                      if not line.strip().startswith(("Date:", "Workflow ID:")) and not STAMP.fullmatch(line))

    args = ("-n", "fig2", "--configfile", wh.TEST_CONFIG)
    forked = wh.dry_run(fresh_copy, *args)
    spawned = wh.spawn_snakemake(fresh_copy, *args, timeout=300)
    assert forked.returncode == spawned.returncode == 0, wh.tail(forked.stdout)
    assert "Job stats:" in forked.stdout
    assert lines(forked.stdout) == lines(spawned.stdout)


# ----------------------------------------------------------------------------------------------
# 3b. Snakemake's own config semantics: layered files, overrides, one results folder per run
# ----------------------------------------------------------------------------------------------


def _dry_run(workdir, *args, configfile=None):
    return wh.dry_run(workdir, "-n", *args, *(["--configfile", configfile] if configfile else []), timeout=300)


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


def test_a_plugins_list_adds_an_agent_to_the_inherited_policies(fresh_copy):
    """`plugins:` in a layered file adds to the policies the config already has (a list in
    `policies` would replace them)."""
    (fresh_copy / "config" / "mine.yaml").write_text(
        "plugins:\n  - {name: greedy_sarsa, entry: 'examples.sarsa:Sarsa', params: {epsilon: 0.1}}\n")
    proc = wh.run_snakemake(fresh_copy, "-n", configfile=[wh.TEST_CONFIG, "config/mine.yaml"])
    wh.assert_ok(proc, "the dry run with a plugins list")
    planned = {Path(o).parts[-3] for o in wh.outputs_of(wh.planned_jobs(proc.stdout), "simulate")}
    assert {"greedy_sarsa", "sarsa", *names.POLICIES} <= planned, planned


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
    proc = _dry_run(fresh_copy, "fig99")
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "unknown target 'fig99'" in out and "fig7" in out and "claims" in out, wh.tail(out)


def test_overriding_a_multiverse_reading_keeps_the_workflow_and_explains_the_multiverse(fresh_copy):
    """A config that changes a key the multiverse reads (here the penalty) runs everything else;
    only the multiverse target stops, naming the key whose pre-registered reading no longer holds."""
    (fresh_copy / "config" / "penalty.yaml").write_text("learning: {offgrid_penalty: 20}\n")
    ok = _dry_run(fresh_copy, configfile="config/penalty.yaml")
    assert ok.returncode == 0, wh.tail(ok.stdout + ok.stderr)
    proc = _dry_run(fresh_copy, "multiverse", configfile="config/penalty.yaml")
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "the multiverse is not defined for this config" in out, wh.tail(out)
    assert "learning.offgrid_penalty" in out, wh.tail(out)
    report = _dry_run(fresh_copy, "paper", configfile="config/penalty.yaml")  # the report, without the multiverse
    assert report.returncode == 0, wh.tail(report.stdout + report.stderr)
    jobs = wh.job_counts(report.stdout)
    assert "paper" in jobs and not any(job.startswith("multiverse") for job in jobs), jobs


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


def _plugins_only(config):
    config["policies"] = [p for p in config["policies"] if isinstance(p, dict)]


def _plugin_twice(config):
    config["policies"].append({"name": "sarsa", "entry": "examples.q_learning:QLearning"})


def _plugin_named_like_a_builtin(config):
    config["policies"].append({"name": "heuristic", "entry": "examples.sarsa:Sarsa"})


def _choice(group, path, readings):
    def edit(config):
        config["multiverse"][group][path] = readings
    return edit


def _family(name):
    def edit(config):
        config["cities"]["families"] = {name: config["cities"]["families"][config["cities"]["headline"]]}
        config["cities"]["headline"] = name
    return edit


BAD_CONFIGS = {
    "wrong_type": (_set(["horizon_slots"], "abc"), ["horizon_slots"]),
    "out_of_range": (_set(["learning", "alpha"], 1.5), ["learning", "alpha"]),
    "unknown_policy": (_add_policy, ["policies", "teleport"]),
    "broken_plugin": (_add_broken_plugin, ["plug-in 'mine'", "examples.nowhere:Agent", "PYTHONPATH"]),
    "plugins_only": (_plugins_only, ["policies: 'sarsa'", "'plugins'"]),
    "unknown_top_level_key": (_set(["colour"], "red"), ["colour"]),
    "unknown_nested_key": (_set(["channel", "bandwidth_hz"], 1.0e6), ["bandwidth_hz"]),
    "missing_buildings_file": (_set(["scenario", "buildings"], {"layout": "file", "path": "does/not/exist.csv"}),
                               ["path", "does/not/exist.csv"]),
    "uav_start_off_centre": (_set(["scenario", "uav_start_m"], [-93, -95]), ["uav_start_m"]),
    "no_users": (_set(["scenario", "users", "waypoints"], []), ["waypoints"]),
    # a run name is one plain folder name, and the paper's name is the paper config's alone
    "run_parent_folder": (_set(["run"], ".."), ["config key 'run'", "'..'", "plain folder name"]),
    "run_this_folder": (_set(["run"], "."), ["config key 'run'", "'.'", "plain folder name"]),
    "run_path": (_set(["run"], "a/b"), ["config key 'run'", "'a/b'", "plain folder name"]),
    "run_paper": (_set(["run"], "paper"), ["config key 'run'", "'paper' is reserved", "chunk_slots"]),
    # names that become folders
    "family_path": (_family("../../x"), ["cities.families", "'../../x'"]),
    "learning_set_parent": (_set(["learning_sweep", ".."], {"alpha": 0.5}), ["learning_sweep", "'..'"]),
    # the multiverse section is checked on every run, not only the multiverse's
    "multiverse_typo": (_choice("choices", "learning.alphaa", [0.3, 0.5]),
                        ["multiverse.choices.learning.alphaa", "did you mean 'learning.alpha'"]),
    "multiverse_reading_twice": (_choice("choices", "experts.plos.C", [10, 10.0]),
                                 ["multiverse.choices.experts.plos.C", "distinct readings",
                                  "10 and 10.0 are one reading"]),
    "multiverse_analysis_key": (_choice("analysis", "learning.alpha", [0.3, 0.5]),
                                ["multiverse.analysis.learning.alpha", "these 3 keys only"]),
    "plugin_named_twice": (_plugin_twice, ["2 plug-ins are named 'sarsa'", "examples.q_learning:QLearning"]),
    "plugin_named_like_a_builtin": (_plugin_named_like_a_builtin, ["'heuristic' is a built-in policy's"]),
    "unknown_headline": (_set(["cities", "headline"], "nope"), ["cities.headline", "'nope'", "dense_urban_40m"]),
    # the maneuver set and the altitude levels
    "unknown_maneuvers": (_set(["scenario", "maneuvers"], "six"), ["scenario.maneuvers", "'six'", "'vertical'", "'full'"]),
    "levels_not_from_h": (_set(["scenario", "altitudes_m"], [120, 140]),
                          ["scenario.altitudes_m", "must start at scenario.uav_height_m = 100"]),
    "levels_out_of_reach": (_set(["scenario", "altitudes_m"], [100, 120]),
                            ["scenario.altitudes_m", "scenario.maneuvers = four never leaves the first", "vertical or full"]),
    "levels_not_increasing": (_set(["scenario", "altitudes_m"], [100, 100]), ["scenario.altitudes_m", "strictly increasing"]),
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




@pytest.mark.parametrize("name", ["..", "."])
def test_a_run_named_outside_its_folder_writes_nothing_anywhere(fresh_copy, name):
    """The issue's command, a real run: ``snakemake -j2 fig1 --config run=..`` would have written
    ``results/../figures/`` into the repository root. It stops while the DAG is built, naming the
    key, and no folder appears anywhere in the copy."""
    before = sorted(p.name for p in fresh_copy.iterdir())
    proc = wh.run_snakemake(fresh_copy, "fig1", "--config", f"run={name}")
    assert proc.returncode != 0 and "config key 'run'" in proc.stdout, wh.tail(proc.stdout)
    assert "Job stats:" not in proc.stdout, wh.tail(proc.stdout)
    created = sorted(set(p.name for p in fresh_copy.iterdir()) - set(before) - {".snakemake"})
    assert not created and not (fresh_copy / "results").exists(), created
