"""Stable-Baselines3 on the environment: the batched adapter gives what SB3's own DummyVecEnv of
single environments gives, SB3's checker passes, and the worked example runs (needs the sb3 extra)."""

import importlib.util
import re
import warnings
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

pytest.importorskip("gymnasium")
pytestmark = pytest.mark.skipif(importlib.util.find_spec("stable_baselines3") is None,
                                reason="needs the sb3 extra: pip install -e '.[sb3]'")

import gymnasium  # noqa: E402

import uavmaneuver.gym  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def sb3():
    """SB3's pieces, imported by the one worker that runs this module: importing them (PyTorch)
    takes about 3 s, which every worker would pay at collection."""
    from stable_baselines3.common.env_checker import check_env
    from stable_baselines3.common.vec_env import DummyVecEnv

    from uavmaneuver.gym.sb3 import Sb3VecEnv

    return SimpleNamespace(check_env=check_env, DummyVecEnv=DummyVecEnv, Sb3VecEnv=Sb3VecEnv)


@pytest.fixture(scope="module")
def config(test_yaml_config):
    return test_yaml_config


@pytest.fixture(scope="module")
def scenario(test_yaml_scenario):
    return test_yaml_scenario


def assert_same(a, b):
    """Observations or info values equal, as arrays, dicts of arrays, or scalars."""
    if isinstance(a, dict):
        assert set(a) == set(b)
        for key in a:
            assert_same(a[key], b[key])
    else:
        assert np.array_equal(np.asarray(a), np.asarray(b)), (a, b)


@pytest.mark.parametrize("observation", ["cell", "flat", "rich"])
def test_adapter_equals_sb3s_dummy_vec_env_of_single_environments(sb3, config, scenario, observation):
    n_envs, kwargs = 3, dict(config=config, scenario=scenario, observation=observation, reward_scale=0.5)
    ours = sb3.Sb3VecEnv(n_envs, **kwargs)
    theirs = sb3.DummyVecEnv([lambda: gymnasium.make(uavmaneuver.gym.ENV_ID, **kwargs) for _ in range(n_envs)])
    assert ours.observation_space == theirs.observation_space and ours.action_space == theirs.action_space
    ours.seed(20), theirs.seed(20)
    assert_same(ours.reset(), theirs.reset())
    for mine, other in zip(ours.reset_infos, theirs.reset_infos):
        assert_same(mine, other)
    assert [i["seed"] for i in ours.reset_infos] == [20, 21, 22]
    rng, ends = np.random.default_rng(1), 0
    for _ in range(2 * (scenario.n_slots - 1) + 3):  # two whole episodes and the start of a third
        actions = rng.integers(0, 5, n_envs)
        ours.step_async(actions), theirs.step_async(actions)
        (obs, rewards, dones, infos), (obs_d, rewards_d, dones_d, infos_d) = ours.step_wait(), theirs.step_wait()
        assert_same(obs, obs_d)
        assert rewards.dtype == rewards_d.dtype == np.float32 and np.array_equal(rewards, rewards_d)
        assert np.array_equal(dones, dones_d)
        for mine, other in zip(infos, infos_d):
            assert_same(mine, other)  # rate, slot, snr, TimeLimit.truncated, terminal_observation
        ends += dones.all()
        if dones.any():  # the next episodes' seeds come from each sub-environment's own generator
            seeds = [i["seed"] for i in ours.reset_infos]
            assert seeds == [i["seed"] for i in theirs.reset_infos] and len(set(seeds)) == n_envs
            assert all(i["TimeLimit.truncated"] for i in infos) and "terminal_observation" in infos[0]
    assert ends == 2


def test_adapter_treats_its_sub_environments_as_one_simulation(sb3, config, scenario):
    envs = sb3.Sb3VecEnv(2, config=config, scenario=scenario)
    assert envs.get_attr("reward_scale") == [1.0, 1.0] and envs.env_is_wrapped(gymnasium.Wrapper) == [False, False]
    envs.set_attr("reward_scale", 2.0)
    assert envs.venv.reward_scale == 2.0
    with pytest.raises(ValueError, match="one batched simulation; pass indices=None"):
        envs.set_attr("reward_scale", 1.0, indices=[0])
    envs.set_options({"x": 1})
    with pytest.raises(ValueError, match="no reset options"):
        envs.reset()


@pytest.mark.parametrize("observation", ["cell", "flat"])
def test_sb3s_checker_gives_no_warning(sb3, config, scenario, observation):
    env = gymnasium.make(uavmaneuver.gym.ENV_ID, config=config, scenario=scenario, observation=observation)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sb3.check_env(env.unwrapped)
    assert not caught, [str(w.message) for w in caught]


def test_the_worked_example_runs_a_short_version(capsys):
    from examples.sb3_dqn import main

    main(["--config", str(ROOT / "config" / "test.yaml"), "--seeds", "2", "--steps", "256", "--train-envs", "2",
          "--ppo-n-steps", "64"])
    lines = capsys.readouterr().out.splitlines()
    oracle = float(re.fullmatch(r"oracle throughput: (\S+) bps/Hz per slot", lines[1]).group(1))
    pattern = r"(.+): throughput (\S+) \[.+\], regret vs oracle (\S+) \[.+\] bps/Hz per slot \(95% CI, 2 seeds\)"
    rows = {m[1]: (float(m[2]), float(m[3])) for m in (re.fullmatch(pattern, line) for line in lines[2:6])}
    assert set(rows) == {"dqn (SB3)", "ppo (SB3)", "rl (pipeline)", "heuristic (pipeline)"}
    for throughput, regret in rows.values():
        assert regret == pytest.approx(oracle - throughput, abs=2e-3) and 0 < throughput < oracle
    assert [line.split(":")[0] for line in lines[6:]] == ["dqn training", "ppo training"]


def test_the_worked_example_trains_on_full_at_three_levels(sb3, config, capsys):
    """``full`` at three levels: 27 actions and the altitude in the flat observation, through the
    example's own training (PPO, a few updates) and evaluation, and DQN's Q-network over 27 actions."""
    from stable_baselines3 import DQN

    from examples.sb3_dqn import evaluate, main, train
    from uavmaneuver.gym.flight import with_space

    full = with_space(config, "full", [100, 110, 120])
    args = SimpleNamespace(train_envs=2, train_seed=1000, steps=128, ppo_n_steps=32, ppo_reward_scale=0.1,
                           ppo_normalise=True)
    model, trained_on = train("ppo", full, args)
    assert model.action_space == gymnasium.spaces.Discrete(27) and model._n_updates > 0
    assert model.observation_space.shape == (5 + 2 * 3,) and not np.isin(trained_on, [0, 1]).any()
    rates = evaluate(model, full, np.arange(2))
    assert rates.shape == (2, 600) and np.isfinite(rates).all() and (rates > 0).all()
    envs = sb3.Sb3VecEnv(2, config=config, maneuvers="full", altitudes_m=[100, 110, 120], observation="flat")
    dqn = DQN("MlpPolicy", envs, learning_starts=16, batch_size=16, seed=0, device="cpu").learn(64)
    assert dqn.q_net.action_space.n == 27 and dqn._n_updates > 0
    with pytest.raises(SystemExit):
        main(["--config", str(ROOT / "config" / "test.yaml"), "--maneuvers", "four", "--altitudes-m", "100", "110"])
    assert "maneuvers='four' with altitudes_m=[100.0, 110.0]" in capsys.readouterr().err
