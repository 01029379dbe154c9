"""The Gymnasium environments on other maneuver sets and several altitude levels: the moves are
``scenario.transitions()``'s, the rates the pipeline's at the state (cell, level) flown, moves off
the grid or the levels pay the off-grid penalty, and the observations carry the altitude; bad
sets and levels are refused, naming the keyword, before a scenario is built."""

import copy

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import uavmaneuver.gym  # noqa: E402
from uavmaneuver.agents.learning import QLearningParams  # noqa: E402
from uavmaneuver.agents.runs import run_policy  # noqa: E402
from uavmaneuver.gym import flight  # noqa: E402
from uavmaneuver.physics.channel import ExpertModel, SegmentedChannel  # noqa: E402
from uavmaneuver.physics.environment import Environment  # noqa: E402
from uavmaneuver.physics.maneuvers import maneuver_steps  # noqa: E402

ENV_ID = uavmaneuver.gym.ENV_ID
LEVELS = [100, 110, 120]  # config/test.yaml's H = 100 m and two levels above it


@pytest.fixture(scope="module")
def config(test_yaml_config):
    return test_yaml_config


@pytest.fixture(scope="module")
def layered(config):
    """The test config's main scenario with ``full`` at three levels, built by the environment."""
    return gymnasium.make(ENV_ID, config=config, maneuvers="full", altitudes_m=LEVELS).unwrapped.scenario


def make(config, layered, **kwargs):
    return gymnasium.make(ENV_ID, config=config, scenario=layered, **kwargs)


@pytest.mark.parametrize("maneuvers, levels, n_actions", [("four", None, 5), ("eight", None, 9),
                                                          ("vertical", [100, 130], 7), ("full", LEVELS, 27)])
def test_actions_are_the_sets_moves_in_its_order(config, maneuvers, levels, n_actions):
    env = gymnasium.make(ENV_ID, config=config, maneuvers=maneuvers, altitudes_m=levels)
    assert env.action_space == gymnasium.spaces.Discrete(n_actions)
    assert env.unwrapped.action_names == maneuver_steps(maneuvers)[0] and env.unwrapped.action_names[0] == "hover"
    n_levels = 1 if levels is None else len(levels)
    assert env.unwrapped.scenario.altitudes_m == tuple(float(h) for h in levels or [100])
    assert env.observation_space == gymnasium.spaces.Discrete(n_levels * 400)
    vector = uavmaneuver.gym.UavNomaVectorEnv(2, config=config, maneuvers=maneuvers, altitudes_m=levels)
    assert vector.single_action_space == env.action_space and vector.action_names == env.unwrapped.action_names


def test_the_config_keys_give_what_the_keywords_give(config, layered):
    layered_config = copy.deepcopy(config)
    layered_config["scenario"].update(maneuvers="full", altitudes_m=LEVELS)
    from_config = gymnasium.make(ENV_ID, config=layered_config, observation="flat")
    from_keywords = make(config, layered, observation="flat")
    assert from_config.action_space == gymnasium.spaces.Discrete(27)
    assert from_config.observation_space == from_keywords.observation_space
    (a, info_a), (b, info_b) = from_config.reset(seed=2), from_keywords.reset(seed=2)
    for action in [18, 9, 9, 3, 10]:
        (a, r_a, *_), (b, r_b, *_) = from_config.step(action), from_keywords.step(action)
        assert np.array_equal(a, b) and r_a == r_b
    # the keywords override the config's keys: back to the paper's five moves at its one level
    paper = gymnasium.make(ENV_ID, config=layered_config, maneuvers="four", altitudes_m=[100])
    assert paper.action_space == gymnasium.spaces.Discrete(5) and paper.unwrapped.scenario.n_states == 400


def chunk_rates(scenario, config, seed, states):
    """The pipeline's rate (N,) along the state path `states` (N,): ``Chunk.measure`` of the
    pipeline's environment, on the stream of `seed`."""
    physics = Environment(scenario, SegmentedChannel.from_config(config["channel"]), [seed], config["root_seed"],
                          "paper", config["chunk_slots"])
    rates = [chunk.measure(t, states[chunk.slot0 + t][None])[0] for chunk in physics.chunks()
             for t in range(chunk.n_slots)]
    return np.concatenate(rates)


def fixed_actions(names, n_steps):
    """Up to the top level, "up" there (off the levels), "down" twice and "down" at the bottom,
    a diagonal off the south-west corner, then the 27 moves over and over."""
    start = ["up", "up", "up", "down", "down", "down", "left_backward", "right_forward_up"]
    actions = [names.index(n) for n in start]
    return np.array(actions + [a % len(names) for a in range(n_steps - len(actions))])


def test_an_episode_follows_the_transitions_and_pays_for_leaving_the_levels(config, layered):
    envs = {kind: make(config, layered, observation=kind) for kind in ("cell", "rich", "flat")}
    names, (nxt, off) = envs["cell"].unwrapped.action_names, layered.transitions()
    penalty = config["learning"]["offgrid_penalty"]
    actions = fixed_actions(names, layered.n_slots - 1)
    obs = {kind: env.reset(seed=4)[0] for kind, env in envs.items()}
    states, rewards, offs = [layered.start_cell], [], []
    for t, a in enumerate(actions):
        for kind, env in envs.items():
            obs[kind], reward, _, truncated, info = env.step(int(a))
        states.append(nxt[states[-1], a])
        offs.append(off[states[-2], a])
        rewards.append(reward)
        cell, level = layered.space.cell_level(states[-1])
        assert obs["cell"] == states[-1] and obs["rich"]["cell"] == cell, t
        assert obs["rich"]["altitude_m"][0] == LEVELS[level] and obs["rich"]["altitude_m"].dtype == np.float32
        assert obs["flat"].shape == (5 + 2 * layered.n_users,) and obs["flat"][-1] == np.float32((LEVELS[level] - 100) / 20)
        assert envs["flat"].observation_space.contains(obs["flat"]) and envs["rich"].observation_space.contains(obs["rich"])
    assert truncated
    states = np.array(states)
    assert states[:9].tolist() == [0, 400, 800, 800, 400, 0, 0, 0, 421]  # the top's "up" and the bottom's "down" stay
    assert offs[:8] == [False, False, True, False, False, True, True, False]
    assert set(layered.space.cell_level(states)[1]) == {0, 1, 2}
    rates = chunk_rates(layered, config, 4, states)
    np.testing.assert_array_equal(np.array(rewards), rates[1:] - penalty * np.array(offs))


def actions_between(scenario, states):
    """An action taking the UAV along the state path (N,): the first that leads there (hover if it stays)."""
    nxt, _ = scenario.transitions()
    return np.argmax(nxt[states[:-1]] == states[1:, None], axis=1)


@pytest.mark.parametrize("policy", ["random", "rl"])
def test_a_pipeline_run_on_full_is_reproduced_bit_for_bit(config, layered, policy):
    seeds = [0, 3]
    run = run_policy(policy, layered, SegmentedChannel.from_config(config["channel"]), np.asarray(seeds),
                     root_seed=config["root_seed"], scenario_name="paper", params=QLearningParams(**config["learning"]),
                     expert=ExpertModel.from_config(config["experts"]["plos"]), chunk_slots=config["chunk_slots"])
    env = make(config, layered)
    for i, seed in enumerate(seeds):
        states = layered.space.state(run["cell"][i].astype(int), run["level"][i].astype(int))
        assert len(set(run["level"][i])) > 1  # the run leaves the first level
        state, info = env.reset(seed=seed)
        flown, rates, los = [state], [info["rate"]], [info["los_users"]]
        for a in actions_between(layered, states):
            state, reward, _, _, info = env.step(int(a))
            flown.append(state), rates.append(info["rate"]), los.append(info["los_users"])
            assert reward == info["rate"]  # a move that is flown pays no penalty
        np.testing.assert_array_equal(flown, states)
        np.testing.assert_array_equal(los, run["los_users"][i])
        assert np.array_equal(np.array(rates).astype(np.float32), run["rate"][i])


def test_vector_env_on_full_equals_single_envs(config, layered):
    n_envs, first = 3, 7
    envs = uavmaneuver.gym.UavNomaVectorEnv(n_envs, config=config, scenario=layered, observation="rich")
    singles = [make(config, layered, observation="rich") for _ in range(n_envs)]
    obs, _ = envs.reset(seed=first)
    for i, env in enumerate(singles):
        env.reset(seed=first + i)
    rng, altitudes = np.random.default_rng(5), set()
    for _ in range(120):
        actions = rng.integers(0, 27, n_envs)
        obs, reward, _, _, info = envs.step(actions)
        altitudes |= set(obs["altitude_m"][:, 0].tolist())
        for i, env in enumerate(singles):
            obs_i, reward_i, _, _, info_i = env.step(int(actions[i]))
            assert reward[i] == reward_i and info["rate"][i] == info_i["rate"]
            assert all(np.array_equal(obs[k][i], obs_i[k]) for k in obs_i)
    assert altitudes == set(LEVELS)
    with pytest.raises(ValueError, match=r"actions must lie in 0\.\.26"):
        envs.step(np.full(n_envs, 27))


def test_one_level_observes_no_altitude(config, test_yaml_scenario):
    rich = gymnasium.make(ENV_ID, config=config, scenario=test_yaml_scenario, observation="rich")
    assert set(rich.observation_space.spaces) == {"cell", "users_xy", "rate"}
    assert set(rich.reset(seed=0)[0]) == {"cell", "users_xy", "rate"}
    eight = gymnasium.make(ENV_ID, config=config, maneuvers="eight", observation="flat")
    assert eight.observation_space.shape == (4 + 2 * test_yaml_scenario.n_users,)


@pytest.fixture
def no_build(monkeypatch):
    """Building a scenario (the LoS tables: the expensive part) fails the test."""
    def refuse(*args, **kwargs):
        raise AssertionError("a scenario was built before the keywords were checked")

    monkeypatch.setattr(flight, "build_scenario", refuse)


@pytest.mark.parametrize("kwargs, message", [
    (dict(maneuvers="six"), "maneuvers must be one of four, eight, vertical, full; got 'six'"),
    (dict(maneuvers="four", altitudes_m=LEVELS), r"maneuvers='four' with altitudes_m=\[100.0, 110.0, 120.0\]: "
                                                 r"scenario.altitudes_m lists 3 levels, but scenario.maneuvers = four never"),
    (dict(maneuvers="eight", altitudes_m=LEVELS), "scenario.maneuvers = eight never leaves the first"),
    (dict(altitudes_m=LEVELS), "maneuvers='four' with altitudes_m"),  # the config's four
    (dict(maneuvers="full", altitudes_m=[100, 120, 110]), "altitudes_m must be finite, > 0 and strictly increasing"),
    (dict(maneuvers="full", altitudes_m=[-100, 100]), "altitudes_m must be finite, > 0 and strictly increasing"),
    (dict(maneuvers="full", altitudes_m=[110, 120]), "altitudes_m must start at scenario.uav_height_m = 100 m"),
    (dict(maneuvers="full", altitudes_m=[]), "altitudes_m must list at least one altitude"),
    (dict(maneuvers="full", altitudes_m=["high"]), "altitudes_m must be a list of altitudes"),
])
def test_bad_sets_and_levels_are_refused_before_any_scenario_is_built(config, no_build, kwargs, message):
    with pytest.raises(ValueError, match=message):
        gymnasium.make(ENV_ID, config=config, **kwargs)
    with pytest.raises(ValueError, match=message):
        uavmaneuver.gym.UavNomaVectorEnv(2, config=config, **kwargs)


def test_bad_config_keys_are_refused_naming_the_key(config, no_build):
    bad = copy.deepcopy(config)
    bad["scenario"].update(maneuvers="four", altitudes_m=LEVELS)
    with pytest.raises(ValueError, match="scenario.altitudes_m lists 3 levels, but scenario.maneuvers = four"):
        gymnasium.make(ENV_ID, config=bad)
    bad["scenario"].update(maneuvers="sideways")
    with pytest.raises(ValueError, match="scenario.maneuvers must be one of four, eight, vertical, full"):
        gymnasium.make(ENV_ID, config=bad)


def test_keywords_must_agree_with_a_scenario_given(config, layered):
    with pytest.raises(ValueError, match=r"altitudes_m=\[100.0, 110.0\], but the scenario given was built with "
                                         r"altitudes_m = \[100.0, 110.0, 120.0\]"):
        make(config, layered, altitudes_m=[100, 110])
    with pytest.raises(ValueError, match="maneuvers='vertical', but the scenario given was built with maneuvers = 'full'"):
        make(config, layered, maneuvers="vertical")
    with pytest.raises(ValueError, match="maneuvers must be one of four, eight, vertical, full; got 'six'"):
        make(config, layered, maneuvers="six")
    assert make(config, layered, maneuvers="full", altitudes_m=np.array(LEVELS)).action_space.n == 27


def test_the_frame_shows_the_uavs_cell_at_any_level(config, layered):
    env = make(config, layered, render_mode="rgb_array")
    env.reset(seed=0)
    env.step(env.unwrapped.action_names.index("right_forward_up"))  # to cell 21 at the second level
    frame = env.render()[::-1][::16, ::16]  # one pixel per cell, row iy = 0 first
    assert frame.shape == (20, 20, 3) and frame[1, 1].tolist() == [220, 40, 40]
    assert (frame.reshape(-1, 3) == [220, 40, 40]).all(axis=1).sum() == 1
