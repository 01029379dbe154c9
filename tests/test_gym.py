"""The Gymnasium environments: API conformance, and the same physics as the pipeline's runs, bit
for bit, on config/test.yaml (seed s of the environment is seed s of the pipeline)."""

import re
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

from gymnasium.utils.env_checker import check_env  # noqa: E402

import uavmaneuver.gym  # noqa: E402
from uavmaneuver.agents.learning import QLearningParams  # noqa: E402
from uavmaneuver.agents.runs import run_policy  # noqa: E402
from uavmaneuver.core.artifacts import provenance  # noqa: E402
from uavmaneuver.gym import observations  # noqa: E402
from uavmaneuver.physics.channel import ExpertModel, SegmentedChannel  # noqa: E402
from uavmaneuver.physics.geometry import ACTIONS  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
ENV_ID = uavmaneuver.gym.ENV_ID


@pytest.fixture(scope="module")
def config(test_yaml_config):
    return test_yaml_config


@pytest.fixture(scope="module")
def scenario(test_yaml_scenario):
    return test_yaml_scenario


def pipeline_run(policy, config, scenario, seeds):
    """`policy` run as the pipeline's simulate step runs it (seeds, streams, chunks)."""
    return run_policy(policy, scenario, SegmentedChannel.from_config(config["channel"]), np.asarray(seeds),
                      root_seed=config["root_seed"], scenario_name="paper",
                      params=QLearningParams(**config["learning"]),
                      expert=ExpertModel.from_config(config["experts"]["plos"]), chunk_slots=config["chunk_slots"])


def actions_between(scenario, cells):
    """An action taking the UAV along the cell path (N,): hover where it stayed put."""
    nxt, _ = scenario.grid.transitions()
    return np.argmax(nxt[cells[:-1]] == cells[1:, None], axis=1)


def fly_single(env, seed, actions):
    """Rates (N,), LoS counts (N,) and cells (N,) of one episode of `actions` (N - 1,)."""
    cell, info = env.reset(seed=seed)
    rates, los, cells = [info["rate"]], [info["los_users"]], [cell]
    for a in actions:
        cell, reward, terminated, truncated, info = env.step(int(a))
        assert not terminated
        rates.append(info["rate"])
        los.append(info["los_users"])
        cells.append(cell)
    assert truncated
    return np.array(rates), np.array(los), np.array(cells)


@pytest.mark.parametrize("observation", ["cell", "rich", "flat"])
def test_passes_gymnasiums_env_checker(config, scenario, observation):
    env = gymnasium.make(ENV_ID, config=config, scenario=scenario, observation=observation)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    messages = [str(w.message) for w in caught]
    # the rich rate has no upper bound (documented), which Gymnasium's checker flags as "probably too high"
    assert all("maximum value is infinity" in m for m in messages), messages
    assert len(messages) == (observation == "rich")


def test_made_environment_declares_its_episode_length_and_render_modes(config, scenario):
    env = gymnasium.make(ENV_ID, config=config, scenario=scenario)
    assert env.spec.max_episode_steps == scenario.n_slots - 1 == 599
    longer = dict(config, horizon_slots=700)
    assert gymnasium.make(ENV_ID, config=longer).spec.max_episode_steps == 699
    assert env.unwrapped.metadata["render_modes"] == ["rgb_array"]
    with pytest.raises(ValueError, match=r"render_mode must be None or one of \['rgb_array'\], got 'human'"):
        gymnasium.make(ENV_ID, config=config, scenario=scenario, render_mode="human")


def test_flat_observation_is_the_rich_one_and_the_slot_in_the_unit_box(config, scenario):
    flat = gymnasium.make(ENV_ID, config=config, scenario=scenario, observation="flat")
    rich = gymnasium.make(ENV_ID, config=config, scenario=scenario, observation="rich")
    assert flat.observation_space == gymnasium.spaces.Box(0, 1, (4 + 2 * scenario.n_users,), np.float32)
    grid, half = scenario.grid, scenario.grid.area_m / 2
    (obs, info), (obs_r, _) = flat.reset(seed=3), rich.reset(seed=3)
    for slot in range(scenario.n_slots):
        assert flat.observation_space.contains(obs)
        np.testing.assert_allclose(obs[:2], (grid.centres[obs_r["cell"]] + half) / grid.area_m, rtol=1e-6)
        assert obs[2] == np.float32(slot / (scenario.n_slots - 1))
        np.testing.assert_allclose(obs[3] / (1 - obs[3]) * observations.RATE_HALF_BPS, info["rate"], rtol=1e-5)
        np.testing.assert_allclose(obs[4:].reshape(-1, 2), (obs_r["users_xy"] + half) / grid.area_m, rtol=1e-6)
        if slot < scenario.n_slots - 1:
            action = slot % 5
            (obs, _, _, _, info), (obs_r, *_) = flat.step(action), rich.step(action)
    assert obs[2] == 1.0


def test_reward_scale_multiplies_the_reward_only(config, scenario):
    plain = gymnasium.make(ENV_ID, config=config, scenario=scenario)
    scaled = gymnasium.make(ENV_ID, config=config, scenario=scenario, reward_scale=0.25)
    plain.reset(seed=6), scaled.reset(seed=6)
    for action in [1, 3, 3, 2, 0, 4]:  # includes moves off the grid
        (_, r, *_, info), (_, r_scaled, *_, info_scaled) = plain.step(action), scaled.step(action)
        assert r_scaled == 0.25 * r and info_scaled["rate"] == info["rate"]
    for bad in [0, -1.0, float("nan"), "1", True]:
        with pytest.raises(ValueError, match="reward_scale must be a finite number > 0"):
            uavmaneuver.gym.UavNomaEnv(config=config, scenario=scenario, reward_scale=bad)


def test_spaces_and_registration(config, scenario):
    env = gymnasium.make(ENV_ID, config=config, scenario=scenario)
    assert env.action_space == gymnasium.spaces.Discrete(5) and len(ACTIONS) == 5
    assert env.observation_space == gymnasium.spaces.Discrete(scenario.grid.n_cells)
    rich = gymnasium.make(ENV_ID, config=config, scenario=scenario, observation="rich")
    obs, _ = rich.reset(seed=0)
    assert obs["users_xy"].shape == (scenario.n_users, 2) and obs["rate"].shape == (1,)
    np.testing.assert_array_equal(obs["users_xy"], scenario.users_xy[0].astype(np.float32))
    frame = gymnasium.make(ENV_ID, config=config, scenario=scenario, render_mode="rgb_array")
    frame.reset(seed=0)
    assert frame.render().shape == (16 * scenario.grid.n, 16 * scenario.grid.n, 3)
    with pytest.raises(ValueError, match="observation must be one of"):
        gymnasium.make(ENV_ID, config=config, scenario=scenario, observation="pixels")


@pytest.mark.parametrize("policy", ["heuristic", "rl"])
def test_environment_reproduces_a_pipeline_run_bit_for_bit(config, scenario, policy):
    seeds = [0, 3]
    run = pipeline_run(policy, config, scenario, seeds)
    env = gymnasium.make(ENV_ID, config=config, scenario=scenario)
    for i, seed in enumerate(seeds):
        cells = run["cell"][i].astype(np.intp)
        rates, los, flown = fly_single(env, seed, actions_between(scenario, cells))
        np.testing.assert_array_equal(flown, cells)
        np.testing.assert_array_equal(los, run["los_users"][i])
        assert np.array_equal(rates.astype(np.float32), run["rate"][i])  # slot 0 (reset's info) included


def test_reward_is_the_rate_minus_the_penalty_for_trying_to_leave(config, scenario):
    env = gymnasium.make(ENV_ID, config=config, scenario=scenario)
    cell, _ = env.reset(seed=1)
    assert cell == scenario.start_cell == 0  # the south-west corner: left and backward leave the grid
    penalty = config["learning"]["offgrid_penalty"]
    for action, expected_cell, off in [(1, 0, True), (4, 0, True), (3, scenario.grid.n, False), (0, scenario.grid.n, False)]:
        cell, reward, _, _, info = env.step(action)
        assert cell == expected_cell
        assert reward == info["rate"] - penalty * off
        assert info["rate"] == pytest.approx(np.log2(1 + info["snr"].sum()), rel=1e-15)


def test_episode_is_truncated_at_the_horizon(config, scenario):
    env = gymnasium.make(ENV_ID, config=config, scenario=scenario).unwrapped
    _, info = env.reset(seed=2)
    assert info["slot"] == 0 and info["seed"] == 2
    for n in range(1, scenario.n_slots):
        _, _, terminated, truncated, info = env.step(0)
        assert info["slot"] == n and not terminated and truncated == (n == scenario.n_slots - 1)
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(0)


def test_reset_without_a_seed_draws_one_from_the_environments_generator(config, scenario):
    a = gymnasium.make(ENV_ID, config=config, scenario=scenario)
    b = gymnasium.make(ENV_ID, config=config, scenario=scenario)
    a.reset(seed=5), b.reset(seed=5)
    (_, info_a), (_, info_b) = a.reset(), b.reset()
    assert info_a["seed"] == info_b["seed"] != 5
    _, again = a.reset(seed=info_a["seed"])
    assert again["rate"] == info_a["rate"]


@pytest.mark.parametrize("observation", ["cell", "rich", "flat"])
def test_vector_env_equals_single_envs_bit_for_bit(config, scenario, observation):
    n_envs, first = 3, 10
    envs = gymnasium.make_vec(ENV_ID, num_envs=n_envs, vectorization_mode="vector_entry_point", config=config,
                              scenario=scenario, observation=observation)
    assert isinstance(envs, gymnasium.vector.VectorEnv)
    singles = [gymnasium.make(ENV_ID, config=config, scenario=scenario, observation=observation)
               for _ in range(n_envs)]
    obs, info = envs.reset(seed=first)
    assert info["seed"].tolist() == [first, first + 1, first + 2]
    starts = [env.reset(seed=first + i) for i, env in enumerate(singles)]
    assert np.array_equal(info["rate"], [i["rate"] for _, i in starts])
    rng = np.random.default_rng(0)
    for n in range(1, scenario.n_slots):
        actions = rng.integers(0, 5, n_envs)
        obs, reward, terminated, truncated, info = envs.step(actions)
        for i, env in enumerate(singles):
            obs_i, reward_i, _, truncated_i, info_i = env.step(int(actions[i]))
            assert reward[i] == reward_i and info["rate"][i] == info_i["rate"] and truncated[i] == truncated_i
            assert np.array_equal(info["snr"][i], info_i["snr"]) and info["los_users"][i] == info_i["los_users"]
            if observation == "cell":
                assert obs[i] == obs_i
            elif observation == "flat":
                assert np.array_equal(obs[i], obs_i)
            else:
                assert all(np.array_equal(obs[k][i], obs_i[k]) for k in obs_i)
        assert not terminated.any()
    assert truncated.all()
    # NEXT_STEP autoreset: the following step starts new episodes and ignores its actions
    obs, reward, terminated, truncated, info = envs.step(np.zeros(n_envs, dtype=int))
    if observation == "flat":
        assert (obs[:, 2] == 0).all()
    else:
        cells = obs if observation == "cell" else obs["cell"]
        assert (cells == scenario.start_cell).all()
    assert (reward == 0).all() and not (terminated | truncated).any()
    assert (info["slot"] == 0).all() and np.array_equal(np.diff(info["seed"]), [1, 1])
    with pytest.raises(ValueError, match="actions must be 3 integers"):
        envs.step(np.zeros(2, dtype=int))


def test_missing_default_config_names_the_argument(monkeypatch, tmp_path):
    monkeypatch.setattr(uavmaneuver.pipeline.validation, "PAPER_CONFIG", tmp_path / "config.yaml")
    with pytest.raises(FileNotFoundError, match="config="):
        uavmaneuver.gym.UavNomaEnv()
    with pytest.raises(FileNotFoundError, match=r"config='nowhere.yaml'"):
        uavmaneuver.gym.UavNomaEnv(config="nowhere.yaml")


def test_cached_scenario_file_keeps_its_stream_name(config, scenario, tmp_path):
    path = tmp_path / "scenario.npz"
    scenario.save(path, provenance({"name": "paper"}))
    env = uavmaneuver.gym.UavNomaEnv(config=config, scenario=str(path))
    direct = uavmaneuver.gym.UavNomaEnv(config=config, scenario=scenario)
    assert env.flight.scenario_name == "paper"
    assert env.reset(seed=4)[1]["rate"] == direct.reset(seed=4)[1]["rate"]
    with pytest.raises(ValueError, match="was built as 'paper'"):
        uavmaneuver.gym.UavNomaEnv(config=config, scenario=path, scenario_name="speed0")


def test_the_package_imports_without_gymnasium():
    code = ("import sys, uavmaneuver, uavmaneuver.agents.plugins, uavmaneuver.agents.runs, uavmaneuver.agents.policies; "
            "assert 'gymnasium' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT)


def test_the_readme_examples_run():
    from uavmaneuver.agents.plugins import PluginPolicy
    from uavmaneuver.agents.policies import simulate
    from uavmaneuver.physics.environment import Environment

    section = (ROOT / "README.md").read_text().split("## Bring your own agent")[1].split("\n## ")[0]
    section += (ROOT / "docs" / "agents.md").read_text()  # the environment's example
    namespace = {}
    for block in re.findall(r"```python\n(.*?)```", section, re.S):
        exec(block, namespace)  # noqa: S102 (our own README)
    assert not namespace["truncated"].any() and namespace["cells"].shape == (64,)
    assert namespace["env3d"].action_space.n == 27 and namespace["obs3d"]["altitude_m"].tolist() == [110.0]
    env = namespace["env"].unwrapped
    policy = PluginPolicy(namespace["AlwaysForward"], env.scenario.grid.transitions(), 10.0)
    out = simulate(policy, Environment(env.scenario, env.flight.channel, [0], 7, "paper"), "forward")
    assert out["cell"][0, :3].tolist() == [0, env.scenario.grid.n, 2 * env.scenario.grid.n]
