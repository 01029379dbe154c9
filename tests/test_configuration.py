"""From the pipeline config to package objects: named sets, study scenarios, seed batches, and the
errors a bad config produces."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from uavmaneuver.agents.learning import QLearningParams
from uavmaneuver.physics.channel import ExpertModel, SegmentedChannel
from uavmaneuver.physics.scenario import build_scenario
from uavmaneuver.pipeline.configuration import (
    channel_model,
    check_config,
    expert_model,
    expert_sections,
    learning_params,
    scenario_section,
    seed_batches,
    study_scenarios,
)
from uavmaneuver.pipeline.validation import RUN_NAME, differences, layered_config, run_name


def test_learning_params_paper_set_and_overrides(tiny_config):
    paper = learning_params(tiny_config)
    assert paper == QLearningParams(**tiny_config["learning"])
    fast = learning_params(tiny_config, "fast")
    assert fast.alpha == 0.6
    assert (fast.gamma, fast.epsilon, fast.offgrid_penalty) == (paper.gamma, paper.epsilon, paper.offgrid_penalty)
    assert learning_params(tiny_config, "greedy").epsilon == 0.1


def allowed_names(err):
    return str(err.value).split("allowed: ", 1)[1].split(", ")


def test_unknown_learning_set_lists_the_allowed_names(tiny_config):
    with pytest.raises(ValueError, match=r"unknown learning set 'slow'; allowed: paper, ") as err:
        learning_params(tiny_config, "slow")
    assert allowed_names(err) == ["paper", "fast", "greedy"]  # each name once
    del tiny_config["learning_sweep"]
    assert learning_params(tiny_config) == QLearningParams(**tiny_config["learning"])
    with pytest.raises(ValueError, match=r"unknown learning set 'fast'; allowed: paper"):
        learning_params(tiny_config, "fast")


def test_bad_learning_value_names_the_key(tiny_config):
    tiny_config["learning"]["gamma"] = 1.5
    with pytest.raises(ValueError, match=r"learning\.gamma must be in \[0, 1\)"):
        learning_params(tiny_config)


def test_channel_model_from_config(tiny_config):
    ch = channel_model(tiny_config)
    assert isinstance(ch, SegmentedChannel)
    assert (ch.los.beta_db, ch.los.alpha, ch.nlos.beta_db, ch.nlos.alpha) == (-30.0, 2.0, -40.0, 4.0)
    assert ch.nlos.rician_k_db is None and ch.los.rician_k_db == 15.0


def test_experts_and_the_mismatch_grid(tiny_config):
    plos = expert_model(tiny_config, "plos")
    assert plos == ExpertModel("probabilistic_los", -30.0, 2.3, 10.0, 0.6, 0.1)
    assert expert_model(tiny_config, "los") == ExpertModel("los", -30.0, 2.0)
    names = set(expert_sections(tiny_config))
    assert names == {"plos", "los", "plosC5D0.3", "plosC5D0.6", "plosC10D0.3", "plosC10D0.6"}
    mismatch = expert_model(tiny_config, "plosC5D0.3")
    assert (mismatch.C, mismatch.D, mismatch.eta, mismatch.alpha) == (5.0, 0.3, 0.1, 2.3)


def test_unknown_expert_lists_the_allowed_names(tiny_config):
    with pytest.raises(ValueError, match=r"unknown expert 'nlos'; allowed: ") as err:
        expert_model(tiny_config, "nlos")
    assert allowed_names(err) == ["plos", "los", "plosC5D0.3", "plosC5D0.6", "plosC10D0.3", "plosC10D0.6"]


def test_study_scenario_names(tiny_config):
    assert study_scenarios(tiny_config) == {
        "speed": ["speed0.5", "speed2"],
        "users": ["users2", "users4"],
        "density": ["density0.5layout0", "density0.5layout1", "density1layout0", "density1layout1"],
    }
    assert study_scenarios({"scenario": {}}) == {}


def test_scenario_section_of_the_main_scenario_is_a_copy(tiny_config):
    section, horizon = scenario_section(tiny_config, "paper")
    assert horizon == 300 and section == tiny_config["scenario"]
    section["users"]["speed_m_per_slot"] = 99.0
    assert tiny_config["scenario"]["users"]["speed_m_per_slot"] == 1.0


def test_scenario_sections_of_the_studies(tiny_config):
    speed, horizon = scenario_section(tiny_config, "speed0.5")
    assert horizon == 200 and speed["users"]["speed_m_per_slot"] == 0.5
    assert speed["users"]["waypoints"] == tiny_config["scenario"]["users"]["waypoints"]
    users, _ = scenario_section(tiny_config, "users4")
    assert users["users"] == {"mobility": "random_waypoint", "n_users": 4, "speed_m_per_slot": 1.0}
    dense, _ = scenario_section(tiny_config, "density0.5layout1")
    assert dense["buildings"]["layout"] == "manhattan"
    assert dense["buildings"]["fill_probability"] == 0.5 and dense["buildings"]["layout_seed"] == 1
    assert dense["users"]["n_users"] == 3  # as many users as the main scenario
    assert tiny_config["scenario"]["buildings"]["layout"] == "explicit"  # the config is untouched


def test_every_study_scenario_builds(tiny_config):
    names = ["paper"] + [n for group in study_scenarios(tiny_config).values() for n in group]
    layouts = {}
    for name in names:
        section, horizon = scenario_section(tiny_config, name)
        sc = build_scenario(section, min(horizon, 40), tiny_config["root_seed"], name)
        assert sc.users_xy.shape[0] == min(horizon, 40)
        layouts[name] = sc.buildings
    assert layouts["users2"].shape == layouts["paper"].shape
    # the density layouts are seeded by their name: two layouts of the same density differ
    assert not np.array_equal(layouts["density0.5layout0"], layouts["density0.5layout1"])
    assert len(layouts["density1layout0"]) == 9  # 60 m / (10 m block + 10 m street) = 3 x 3 blocks


def test_unknown_scenario_lists_the_allowed_names(tiny_config):
    with pytest.raises(ValueError, match=r"unknown scenario 'speed3'; allowed: ") as err:
        scenario_section(tiny_config, "speed3")
    assert allowed_names(err) == ["paper", "speed0.5", "speed2", "users2", "users4", "density0.5layout0",
                                  "density0.5layout1", "density1layout0", "density1layout1"]


@pytest.mark.parametrize("n, per_job, expected", [
    (10, 4, [(0, 3), (4, 7), (8, 9)]),
    (8, 4, [(0, 3), (4, 7)]),
    (3, 10, [(0, 2)]),
    (1, 1, [(0, 0)]),
])
def test_seed_batches_cover_every_seed_once(n, per_job, expected):
    batches = seed_batches(n, per_job)
    assert batches == expected
    seeds = np.concatenate([np.arange(first, last + 1) for first, last in batches])
    np.testing.assert_array_equal(seeds, np.arange(n))
    assert all(last - first + 1 <= per_job for first, last in batches)


# -- scenario config errors ----------------------------------------------------------------

def test_uav_start_off_a_cell_centre_raises(scenario_cfg):
    scenario_cfg["uav_start_m"] = [0.0, 0.0]  # a cell corner of the 6 x 6 grid of 10 m cells
    with pytest.raises(ValueError, match=r"scenario\.uav_start_m \[0\.0, 0\.0\] is not a cell centre of the 6 x 6 grid"):
        build_scenario(scenario_cfg, 10, 1, "x")
    scenario_cfg["uav_start_m"] = [-35.0, -25.0]  # outside the area
    with pytest.raises(ValueError, match=r"scenario\.uav_start_m.*not a cell centre"):
        build_scenario(scenario_cfg, 10, 1, "x")


def test_start_cell_is_read_from_uav_start(scenario_cfg):
    scenario_cfg["uav_start_m"] = [15.0, -5.0]  # ix = 4, iy = 2
    assert build_scenario(scenario_cfg, 10, 1, "x").start_cell == 2 * 6 + 4


def test_step_not_a_whole_number_of_cells_raises(scenario_cfg):
    scenario_cfg["step_m"] = 15.0
    with pytest.raises(ValueError, match=r"scenario\.step_m \(15\.0\) must be a whole number of cells \(10\.0 m each\)"):
        build_scenario(scenario_cfg, 10, 1, "x")
    scenario_cfg["step_m"] = 20.0
    assert build_scenario(scenario_cfg, 10, 1, "x").grid.step_cells == 2


def test_bad_horizon_raises(scenario_cfg):
    with pytest.raises(ValueError, match="horizon_slots must be >= 1"):
        build_scenario(scenario_cfg, 0, 1, "x")


def test_unknown_building_layout_names_the_allowed_values(scenario_cfg):
    scenario_cfg["buildings"]["layout"] = "random"
    with pytest.raises(ValueError, match=r"scenario\.buildings\.layout must be .*'explicit'.*'manhattan'.*got 'random'"):
        build_scenario(scenario_cfg, 10, 1, "x")


@pytest.mark.parametrize("boxes, message", [
    ([[0.0, 0.0, 5.0, 5.0]], r"buildings must have shape \(B, 5\)"),
    ([[0.0, 0.0, 5.0, 5.0, -1.0]], r"height_m \(column 5\) must be >= 0"),
    ([[5.0, 0.0, 0.0, 5.0, 10.0]], r"xmin <= xmax"),
])
def test_malformed_explicit_buildings_raise(scenario_cfg, boxes, message):
    scenario_cfg["buildings"]["boxes"] = boxes
    with pytest.raises(ValueError, match=message):
        build_scenario(scenario_cfg, 10, 1, "x")


# -- whole-config checks -------------------------------------------------------------------

ROOT = Path(__file__).resolve().parents[1]


def test_check_config_accepts_the_tiny_config(tiny_config):
    check_config(tiny_config)


def test_check_config_rejects_waypoints_outside_the_area(tiny_config):
    # outside the area even if the walk would not get there within the horizon
    tiny_config["scenario"]["users"]["waypoints"][2] = [[0.0, 0.0], [0.0, 29.0], [40.0, 29.0]]
    with pytest.raises(ValueError, match=r"scenario\.users\.waypoints\[2\]: points must lie in \[-30\.0, 30\.0\] m"):
        check_config(tiny_config)


@pytest.mark.parametrize("edit, message", [
    (lambda c: c["scenario"].update(uav_start_m=[0.0, 5.0]), r"scenario\.uav_start_m .* is not a cell centre"),
    (lambda c: c["scenario"]["buildings"].update(boxes=[[0, 0, 1, 1]]), r"scenario\.buildings\.boxes: buildings must have shape \(B, 5\)"),
    (lambda c: c["scenario"]["buildings"].update(boxes=[[0, 0, 1, 1, -3]]), r"scenario\.buildings\.boxes: .*height_m"),
    (lambda c: c["scenario"]["users"].update(waypoints=[]), r"scenario\.users\.waypoints: need at least one user \(K >= 1\)"),
    (lambda c: c["channel"].update(shadowing_spread="db"), r"channel\.shadowing_spread must be 'variance_db2' or 'std_db'"),
    (lambda c: c["policies"].append("greedy"), r"unknown policy 'greedy'; allowed: rl, enhanced_plos"),
    (lambda c: c["experts"]["los"].update(kind="nlos"), r"experts\.\*\.kind must be 'probabilistic_los' or 'los', got 'nlos'"),
    (lambda c: c["learning_sweep"].update(fast={"alpha": 3.0}), r"learning\.alpha must be in \[0, 1\], got 3\.0"),
    (lambda c: c["scenario"].update(step_m=25.0), r"scenario\.step_m \(25\.0\) must be a whole number of cells"),
])
def test_check_config_names_the_offending_key(tiny_config, edit, message):
    edit(tiny_config)
    with pytest.raises(ValueError, match=message):
        check_config(tiny_config)


@pytest.mark.parametrize("name", ["config.yaml", "test.yaml"])
def test_shipped_configs_pass_the_checks_and_every_scenario_resolves(name):
    path = ROOT / "config" / name
    if not path.is_file():
        pytest.skip(f"{path} not present")
    config = layered_config(path)  # test.yaml layers over config.yaml, as in the pipeline
    check_config(config)
    names = ["paper"] + [n for group in study_scenarios(config).values() for n in group]
    for scenario_name in names:
        section, horizon = scenario_section(config, scenario_name)
        assert horizon >= 1
        sc = build_scenario(section, 5, config["root_seed"], scenario_name)
        assert sc.users_xy.shape[0] == 5
    for set_name in config.get("learning_sweep", {}):
        learning_params(config, set_name)


# -- the run's name -------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def paper_config():
    return yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


@pytest.mark.parametrize("name", ["mine", "test", "run-2.b_c", "7", "custom-1234abcd"])
def test_a_plain_folder_name_is_a_run_name(paper_config, name):
    assert run_name({**paper_config, "seeds": 8, "run": name}, paper_config) == name


@pytest.mark.parametrize("name", ["..", ".", "a/b", "../x", ".hidden", "-x", "a b", "/abs", "x\\y"])
def test_a_run_name_that_is_not_one_plain_folder_name_is_refused(paper_config, name):
    with pytest.raises(ValueError, match=r"config key 'run': .* is not a plain folder name") as err:
        run_name({**paper_config, "run": name}, paper_config)
    assert repr(name) in str(err.value) and "\n" not in str(err.value)


def test_the_schema_allows_the_run_names_the_check_allows():
    schema = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
    assert schema["properties"]["run"]["pattern"] == f"^{RUN_NAME}$"


def test_the_paper_run_name_is_the_paper_configs_alone(paper_config):
    """No other config may write into results/paper/: naming it is refused, with what differs."""
    assert run_name(dict(paper_config), paper_config) == "paper"
    assert run_name({**paper_config, "run": "paper"}, paper_config) == "paper"
    other = {**paper_config, "seeds": 8, "learning": {**paper_config["learning"], "alpha": 0.5}}
    assert run_name(other, paper_config).startswith("custom-")
    with pytest.raises(ValueError, match=r"'paper' is reserved .* changes learning\.alpha, seeds;"):
        run_name({**other, "run": "paper"}, paper_config)


def test_differences_names_every_changed_key_path():
    old = {"a": 1, "b": {"c": [1, 2], "d": 2}, "e": 3}
    assert differences(old, {"a": 1.0, "b": {"c": [1, 2, 3], "f": 0}, "g": None}) == ["b.c", "b.d", "b.f", "e", "g"]
    assert differences(old, old) == []


def test_two_plugins_with_one_name_are_told_so(tiny_config):
    """Neither is a built-in: the error says the name is given twice, with both entries."""
    sarsa = {"name": "mine", "entry": "examples.sarsa:Sarsa"}
    tiny_config["policies"] += [sarsa, {**sarsa, "entry": "examples.q_learning:QLearning"}]
    with pytest.raises(ValueError) as err:
        check_config(tiny_config)
    assert str(err.value) == ("policies (with plugins): 2 plug-ins are named 'mine' (entries 'examples.sarsa:Sarsa', "
                              "'examples.q_learning:QLearning'); give each a name of its own")


def test_a_plugin_named_like_a_builtin_is_told_so(tiny_config):
    tiny_config["policies"].append({"name": "oracle", "entry": "examples.sarsa:Sarsa"})
    with pytest.raises(ValueError, match=r"plug-in name 'oracle' is a built-in policy's; give the plug-in a name"):
        check_config(tiny_config)


@pytest.mark.parametrize("families", [{"dense": {"alpha": 0.5, "beta_per_km2": 300}}, {"urban": None}])
def test_a_headline_that_is_no_family_names_the_key(tiny_config, families):
    """Was a bare KeyError while the DAG was built."""
    tiny_config["cities"] = {"families": families, "headline": "urban"}
    with pytest.raises(ValueError, match=r"cities\.headline: 'urban' is not a family of cities\.families; families: "):
        check_config(tiny_config)


def test_a_config_file_that_is_no_mapping_names_the_file(tmp_path):
    (tmp_path / "list.yaml").write_text("- seeds\n- 8\n")
    with pytest.raises(ValueError, match=r"config file '.*list\.yaml': not a mapping of config keys \(a list\)"):
        layered_config(tmp_path / "list.yaml")
