"""Plug-in agents: loading by entry with clear errors, the adapter behind policies.simulate giving
the built-in policies' flights bit for bit, and the same flights on the Gymnasium vector env."""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from uavmaneuver.agents.learning import QLearningParams
from uavmaneuver.agents.plugins import PluginError, PluginPolicy, agent_streams, check_entry, load_agent
from uavmaneuver.agents.plugins import run_plugin as run_plugin_by_entry
from uavmaneuver.agents.policies import Heuristic, simulate
from uavmaneuver.agents.runs import run_policy
from uavmaneuver.physics.channel import ExpertModel, SegmentedChannel
from uavmaneuver.physics.environment import Environment

ROOT = Path(__file__).resolve().parents[1]
SEEDS = np.array([0, 1, 5])


@pytest.fixture(scope="module")
def config(test_yaml_config):
    return test_yaml_config


@pytest.fixture(scope="module")
def scenario(test_yaml_scenario):
    return test_yaml_scenario


@pytest.fixture(scope="module")
def channel(config):
    return SegmentedChannel.from_config(config["channel"])


@pytest.fixture(autouse=True)
def repository_on_path(monkeypatch):
    monkeypatch.syspath_prepend(str(ROOT))  # examples.* entries import from the repository root


def run_plugin(agent_class, params, config, scenario, channel, policy_key):
    policy = PluginPolicy(agent_class, scenario.grid.transitions(), config["learning"]["offgrid_penalty"], params)
    env = Environment(scenario, channel, SEEDS, config["root_seed"], "paper", config["chunk_slots"])
    return simulate(policy, env, policy_key), policy


def builtin_run(policy, config, scenario, channel):
    return run_policy(policy, scenario, channel, SEEDS, root_seed=config["root_seed"], scenario_name="paper",
                      params=QLearningParams(**config["learning"]),
                      expert=ExpertModel.from_config(config["experts"]["plos"]), chunk_slots=config["chunk_slots"])


class FollowTargets:
    """A deterministic plug-in: the heuristic's per-slot targets, flown toward one cell at a time."""

    def __init__(self, n_cells, n_actions, rngs, targets, toward):
        self.targets, self.toward, self.slot = targets, toward, 0

    def act(self, cells, rewards):
        assert (rewards is None) == (self.slot == 0)
        self.slot += 1
        return self.toward[cells, self.targets[self.slot - 1]]


class Broken:
    def __init__(self, n_cells, n_actions, rngs, reply):
        self.reply = reply

    def act(self, cells, rewards):
        return self.reply


not_a_class = 42


class NoAct:
    pass


def test_entries_load_and_bad_entries_name_themselves():
    assert load_agent("examples.sarsa:Sarsa").__name__ == "Sarsa"
    assert check_entry("examples.sarsa:Sarsa", {"alpha": 0.5}).__name__ == "Sarsa"
    cases = [
        ("examples.sarsa.Sarsa", "expected 'module.path:ClassName'"),
        ("examples.no_such_module:Agent", "cannot import 'examples.no_such_module'"),
        ("examples.sarsa:Nope", "module 'examples.sarsa' has no attribute 'Nope'"),
        ("test_plugins:not_a_class", "not_a_class is a int, not a class"),
        ("test_plugins:NoAct", "class NoAct has no act"),
    ]
    for entry, message in cases:
        with pytest.raises(ValueError, match=f"agent entry '{entry}': {message}"):
            check_entry(entry)
    with pytest.raises(ValueError, match="agent entry 'examples.sarsa:Sarsa'.*unexpected keyword argument 'alhpa'"):
        check_entry("examples.sarsa:Sarsa", {"alhpa": 0.5})


def test_a_deterministic_plugin_flies_the_builtin_heuristic_bit_for_bit(config, scenario, channel):
    heuristic = Heuristic(scenario, channel.snr_scale, ExpertModel.from_config(config["experts"]["plos"]))
    out, policy = run_plugin(FollowTargets, {"targets": heuristic.targets, "toward": heuristic.toward},
                             config, scenario, channel, "follow")
    expected = builtin_run("heuristic", config, scenario, channel)
    for key in ("rate", "cell", "los_users"):
        assert np.array_equal(out[key], expected[key]), key
    assert policy.final_tables() is None


@pytest.mark.parametrize("epsilon_min", [0.0, 0.3])
def test_the_numpy_q_learning_plugin_is_the_builtin_learner(config, scenario, channel, epsilon_min):
    """Also with an exploration floor (``learning.epsilon_min``), which changes the flight."""
    config = {**config, "learning": {**config["learning"], "epsilon_min": epsilon_min}}
    params = {k: config["learning"][k] for k in ("alpha", "gamma", "epsilon", "epsilon_decay_per_slot", "epsilon_min")}
    out, policy = run_plugin(load_agent("examples.q_learning:QLearning"), params, config, scenario, channel, "rl")
    expected = builtin_run("rl", config, scenario, channel)
    for key in ("rate", "cell", "los_users"):
        assert np.array_equal(out[key], expected[key]), key
    assert np.array_equal(policy.final_tables().astype(np.float32), expected["q_final"])
    if epsilon_min:
        unfloored = run_plugin(load_agent("examples.q_learning:QLearning"), {**params, "epsilon_min": 0.0}, config,
                               scenario, channel, "rl")[0]
        assert not np.array_equal(unfloored["cell"], out["cell"])


def test_the_vector_env_and_the_adapter_fly_a_plugin_alike(config, scenario, channel):
    gymnasium = pytest.importorskip("gymnasium")
    import uavmaneuver.gym  # noqa: F401
    from examples.sarsa import Sarsa
    from examples.train_agent import fly

    params = {"alpha": 0.5, "epsilon_decay_per_slot": 0.01, "block_slots": 100}
    out, policy = run_plugin(Sarsa, params, config, scenario, channel, "sarsa")
    # the env flies consecutive seeds; the adapter's batch [0, 1, 5] is not, so fly them as two batches
    agent_rates, tables = [], []
    for batch in (SEEDS[:2], SEEDS[2:]):
        envs = gymnasium.make_vec("uavmaneuver/UavNoma-v0", num_envs=len(batch),
                                  vectorization_mode="vector_entry_point", config=config, scenario=scenario)
        agent = Sarsa(scenario.grid.n_cells, 5, agent_streams(config["root_seed"], "paper", "sarsa", batch), **params)
        agent_rates.append(fly(envs, agent, int(batch[0])))
        tables.append(agent.final_tables())
    assert np.array_equal(np.concatenate(agent_rates).astype(np.float32), out["rate"])
    assert np.array_equal(np.concatenate(tables), policy.final_tables())


class Raises:
    """Fails on its third call (slot 2)."""

    def __init__(self, n_cells, n_actions, rngs):
        self.calls = 0

    def act(self, cells, rewards):
        self.calls += 1
        if self.calls == 3:
            raise KeyError("no such cell")
        return np.zeros(len(cells), dtype=int)


@pytest.mark.parametrize("reply, message", [
    (np.zeros(2, dtype=int), r"Broken.act must return 3 integer actions, shape \(3,\); got dtype int64, shape \(2,\)"),
    (np.array([0.0, np.nan, np.nan]), r"Broken.act returned NaN actions for 2 of 3 seeds \(at positions \[1, 2\]\)"),
    (np.array([0.0, 1.5, 2.0]), r"Broken.act returned non-integer actions \(e.g. 1.5\); it must return integers in 0..4"),
    (np.array([0.0, np.inf, 2.0]), r"Broken.act returned non-integer actions \(e.g. inf\)"),
    (np.zeros(3), r"Broken.act returned whole numbers as float64; return integers"),
    (np.array(["a", "b", "c"]), r"Broken.act must return 3 integer actions, shape \(3,\); got dtype <U1"),
    (np.full(3, 5), "Broken.act returned actions 5..5, outside 0..4"),
])
def test_bad_actions_from_a_plugin_raise(config, scenario, channel, reply, message):
    with pytest.raises(PluginError, match="plug-in policy 'Broken', slot 0: ValueError: " + message):
        run_plugin(Broken, {"reply": reply}, config, scenario, channel, "broken")


def test_an_error_inside_act_names_the_policy_its_seeds_and_the_slot(config, scenario, channel):
    with pytest.raises(PluginError, match=r"^plug-in policy 'mine', seeds 0-5, slot 2: KeyError: 'no such cell'$") as err:
        run_plugin_by_entry("test_plugins:Raises", {}, scenario, channel, SEEDS, root_seed=config["root_seed"],
                            scenario_name="paper", name="mine", offgrid_penalty=10.0, chunk_slots=2)
    assert isinstance(err.value.__cause__, KeyError)  # the agent's own traceback is kept


def test_a_module_that_cannot_be_found_says_where_plugins_are_imported_from():
    with pytest.raises(ValueError, match=r"cannot import 'my_agents': No module named 'my_agents'; a plug-in's "
                                         r"module is imported from the workflow's root folder .* or from PYTHONPATH"):
        check_entry("my_agents:Agent")


SARSA = {"name": "greedy_sarsa", "entry": "examples.sarsa:Sarsa", "params": {"epsilon": 0.1}}


def test_a_plugins_list_adds_to_the_inherited_policies():
    from uavmaneuver.pipeline.validation import add_plugins, layered_config

    base = layered_config()["policies"]
    assert all(isinstance(p, str) for p in base) and "rl" in base
    assert layered_config({"plugins": [SARSA]})["policies"] == [*base, SARSA]
    assert "plugins" not in layered_config({"plugins": [SARSA]})
    assert layered_config({"plugins": None})["policies"] == base  # null: a layer removing the list
    config = {"policies": ["rl", {**SARSA, "name": "sarsa"}], "plugins": [SARSA]}  # the old form, and both
    add_plugins(config)
    assert config == {"policies": ["rl", {**SARSA, "name": "sarsa"}, SARSA]}


def test_a_policies_list_of_plugins_only_points_to_the_plugins_list():
    from uavmaneuver.pipeline.validation import add_plugins

    with pytest.raises(ValueError, match=r"^policies: 'greedy_sarsa' replaces the whole list, so no built-in policy "
                                         r"would run; .* under the top-level key 'plugins'"):
        add_plugins({"policies": [SARSA]})


def test_train_agent_script_reports_throughput_and_regret():
    proc = subprocess.run(
        [sys.executable, "examples/train_agent.py", "--config", "config/test.yaml", "--seeds", "4",
         "--agent", "examples.sarsa:Sarsa", "--param", "epsilon_decay_per_slot=0.01"],
        cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[0] == "examples.sarsa:Sarsa on scenario 'paper', seeds 0..3 (4) x 600 slots"
    values = dict(re.fullmatch(r"(.+): (\S+) bps/Hz per slot \(95% CI .+, 4 seeds\)", line).groups() for line in lines[1:4])
    values = {k: float(v) for k, v in values.items()}
    assert set(values) == {"throughput", "oracle throughput", "regret vs oracle"}
    assert values["regret vs oracle"] == pytest.approx(values["oracle throughput"] - values["throughput"], abs=2e-4)
    assert values["regret vs oracle"] > 0
