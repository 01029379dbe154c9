"""examples/train_agent.py flies an agent on the streams and parameters the pipeline gives it, so by
default its numbers are the pipeline's run of the same agent, and it says which it used."""

import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("gymnasium")

from examples.train_agent import agent_setup, main  # noqa: E402
from uavmaneuver.agents.plugins import run_plugin  # noqa: E402
from uavmaneuver.agents.runs import run_policy  # noqa: E402
from uavmaneuver.physics.channel import SegmentedChannel  # noqa: E402
from uavmaneuver.pipeline.configuration import learning_params, plugin_policies  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
TEST_YAML = str(ROOT / "config" / "test.yaml")
SEEDS = np.arange(4)


def printed(capsys, *argv):
    main(["--config", TEST_YAML, "--seeds", "4", *argv])
    lines = capsys.readouterr().out.splitlines()
    throughput = re.fullmatch(r"throughput: (\S+) bps/Hz per slot .+", lines[1]).group(1)
    return throughput, lines[4:]


def test_a_plugin_of_the_config_flies_the_pipelines_run_of_it(capsys, test_yaml_config, test_yaml_scenario):
    config = test_yaml_config
    spec = plugin_policies(config)["sarsa"]
    run = run_plugin(spec["entry"], spec["params"], test_yaml_scenario, SegmentedChannel.from_config(config["channel"]),
                     SEEDS, root_seed=config["root_seed"], scenario_name="paper", name="sarsa",
                     offgrid_penalty=config["learning"]["offgrid_penalty"], chunk_slots=config["chunk_slots"])
    throughput, used = printed(capsys, "--agent", "examples.sarsa:Sarsa")
    assert throughput == f"{run['rate'].astype(float).mean(axis=1).mean():.4f}"
    assert used[0] == "random streams: policy name 'sarsa' (the config's policies entry 'sarsa')"
    assert used[1] == ("parameters from the config's policies entry 'sarsa': alpha=0.3, gamma=0.9, epsilon=0.9, "
                       "epsilon_decay_per_slot=0.01")
    # another name flies other streams, so other numbers: the name matters and is reported
    other, used = printed(capsys, "--agent", "examples.sarsa:Sarsa", "--name", "mine")
    assert other != throughput and used[0] == "random streams: policy name 'mine' (--name)"


def test_an_unlisted_agent_takes_the_configs_learning_parameters(capsys, test_yaml_config, test_yaml_scenario):
    config = test_yaml_config
    run = run_policy("rl", test_yaml_scenario, SegmentedChannel.from_config(config["channel"]), SEEDS,
                     root_seed=config["root_seed"], scenario_name="paper", chunk_slots=config["chunk_slots"],
                     params=learning_params(config))
    throughput, used = printed(capsys, "--agent", "examples.q_learning:QLearning", "--name", "rl")
    assert throughput == f"{run['rate'].astype(float).mean(axis=1).mean():.4f}"  # the built-in rl, bit for bit
    assert used[1] == ("parameters from the config's learning section: alpha=0.3, gamma=0.9, epsilon=0.9, "
                       "epsilon_decay_per_slot=0.01, epsilon_min=0")


def test_the_gym_path_keeps_the_exploration_floor(capsys, test_yaml_config, test_yaml_scenario):
    """The Q-learning example flown on the vector env with ``--param epsilon_min=0.3`` is the
    built-in rl with that floor, bit for bit (and not the rl without it)."""
    config = test_yaml_config
    throughput = {}
    for floor in (0.0, 0.3):
        run = run_policy("rl", test_yaml_scenario, SegmentedChannel.from_config(config["channel"]), SEEDS,
                         root_seed=config["root_seed"], scenario_name="paper", chunk_slots=config["chunk_slots"],
                         params=replace(learning_params(config), epsilon_min=floor))
        throughput[floor] = f"{run['rate'].astype(float).mean(axis=1).mean():.4f}"
    flown, used = printed(capsys, "--agent", "examples.q_learning:QLearning", "--name", "rl", "--param",
                          "epsilon_min=0.3")
    assert flown == throughput[0.3] != throughput[0.0]
    assert "epsilon_min=0.3" in used[2], used


def test_names_and_overrides_say_where_they_come_from(test_yaml_config):
    (name, source), params, sources = agent_setup("examples.q_learning:QLearning", test_yaml_config,
                                                  overrides=[("alpha", 0.5)])
    assert (name, source) == ("q_learning", "the entry's module name")
    assert params["alpha"] == 0.5 and sources["alpha"] == "--param"
    assert sources["gamma"] == "the config's learning section" and "offgrid_penalty" not in params
