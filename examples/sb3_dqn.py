"""Train Stable-Baselines3's DQN and PPO on the illustrative city, then score them on held-out seeds.

    pip install -e ".[sb3]"
    python examples/sb3_dqn.py --config config/test.yaml
    python examples/sb3_dqn.py --config config/test.yaml --maneuvers full --altitudes-m 100 110 120

Both learn on the flat observation (UAV, users, slot and last rate in [0, 1]) through
:class:`uavmaneuver.gym.sb3.Sb3VecEnv`, on training seeds from ``--train-seed`` upwards (then
seeds drawn by the sub-environments' generators), none of which is an evaluation seed (checked).
DQN sees the rewards in bps/Hz; PPO sees them scaled by ``--ppo-reward-scale`` and normalised by
SB3's ``VecNormalize``, since episode returns in bps/Hz run to thousands (docs/agents.md, "Stable-Baselines3").
Each trained policy then flies, frozen and greedy, the evaluation seeds ``0 .. seeds - 1`` (the
pipeline's seeds) on the pipeline's channel draws; the script prints every policy's throughput
and regret against the clairvoyant oracle on those seeds, beside the pipeline's zero-Q online
learner ``rl`` (which learns during the evaluation episode itself) and the heuristic.
``--maneuvers`` and ``--altitudes-m`` override the config's ``scenario.maneuvers`` and
``scenario.altitudes_m`` for all of them (with ``full``, 27 actions, and the altitude in the
observation).
"""

import argparse
import time

import numpy as np
import torch
from stable_baselines3 import DQN, PPO
from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

from uavmaneuver.agents.oracle import expected_rates
from uavmaneuver.agents.runs import run_policy
from uavmaneuver.analysis.stats import mean_ci
from uavmaneuver.core.streams import stream
from uavmaneuver.gym import UavNomaVectorEnv
from uavmaneuver.gym.flight import load_config, with_space
from uavmaneuver.gym.sb3 import Sb3VecEnv
from uavmaneuver.physics.channel import ExpertModel
from uavmaneuver.physics.maneuvers import MANEUVERS
from uavmaneuver.pipeline.configuration import learning_params


def train(algorithm, config, args):
    """The trained model and the channel seeds its training flew."""
    scale = args.ppo_reward_scale if algorithm == "ppo" else 1.0
    raw = Sb3VecEnv(args.train_envs, config=config, observation="flat", reward_scale=scale)
    raw.seed(args.train_seed)
    envs = VecMonitor(raw)
    if algorithm == "dqn":
        model = DQN("MlpPolicy", envs, seed=args.train_seed, learning_starts=1000, exploration_fraction=0.2,
                    device="cpu")
    else:
        if args.ppo_normalise:
            envs = VecNormalize(envs, norm_obs=False, gamma=0.99)
        model = PPO("MlpPolicy", envs, n_steps=args.ppo_n_steps, seed=args.train_seed, device="cpu")
    model.learn(total_timesteps=args.steps)
    return model, np.concatenate(raw.started_seeds)


def evaluate(model, config, seeds):
    """Rates (S, N) of the frozen greedy `model` flying `seeds` (consecutive), bps/Hz."""
    envs = UavNomaVectorEnv(len(seeds), config=config, observation="flat")
    obs, info = envs.reset(seed=int(seeds[0]))
    rates, truncated = [info["rate"]], np.zeros(len(seeds), dtype=bool)
    while not truncated.all():
        actions, _ = model.predict(obs, deterministic=True)
        obs, _, _, truncated, info = envs.step(actions.astype(np.int64))
        rates.append(info["rate"])
    return np.stack(rates, axis=1)


def pipeline_rates(policy, envs, config, seeds, expected=None):
    """The pipeline's run of a built-in policy on `seeds`: rates (S, N), bps/Hz."""
    return run_policy(policy, envs.scenario, envs.flight.channel, seeds, root_seed=int(config["root_seed"]),
                      scenario_name=envs.flight.scenario_name, params=learning_params(config),
                      expert=ExpertModel.from_config(config["experts"]["plos"]), expected=expected,
                      chunk_slots=int(config.get("chunk_slots", 512)))["rate"].astype(float)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default=None, help="a pipeline config (default: config/config.yaml)")
    parser.add_argument("--seeds", type=int, default=8, help="evaluation seeds 0 .. seeds - 1")
    parser.add_argument("--steps", type=int, default=100_000, help="training steps per algorithm")
    parser.add_argument("--train-envs", type=int, default=8, help="training seeds flown at once")
    parser.add_argument("--train-seed", type=int, default=1_000_000, help="first training seed")
    parser.add_argument("--ppo-reward-scale", type=float, default=0.1)
    parser.add_argument("--ppo-normalise", action=argparse.BooleanOptionalAction, default=True,
                        help="PPO's rewards through SB3's VecNormalize")
    parser.add_argument("--ppo-n-steps", type=int, default=256, help="PPO rollout steps per training seed")
    parser.add_argument("--algorithms", default="dqn,ppo", help="comma-separated: dqn, ppo")
    parser.add_argument("--maneuvers", choices=MANEUVERS, default=None,
                        help="the maneuver set (default: the config's scenario.maneuvers)")
    parser.add_argument("--altitudes-m", type=float, nargs="+", default=None, metavar="H",
                        help="the altitude levels, m, from scenario.uav_height_m up (default: the config's)")
    args = parser.parse_args(argv)
    algorithms = args.algorithms.split(",")
    if not set(algorithms) <= {"dqn", "ppo"} or args.seeds < 2 or args.steps < 1:
        parser.error("--algorithms takes dqn and/or ppo; --seeds must be >= 2, --steps >= 1")
    if args.train_seed < args.seeds:
        parser.error(f"--train-seed must be >= --seeds ({args.seeds}): training seeds are not evaluation seeds")

    torch.set_num_threads(1)  # small networks: a second thread costs more than it gives
    try:
        config = with_space(load_config(args.config), args.maneuvers, args.altitudes_m)
    except ValueError as err:
        parser.error(str(err))
    seeds = np.arange(args.seeds)
    rows, timings = {}, {}
    for algorithm in algorithms:
        start = time.perf_counter()
        model, trained_on = train(algorithm, config, args)
        timings[algorithm] = time.perf_counter() - start
        if np.isin(trained_on, seeds).any():
            raise RuntimeError(f"{algorithm} trained on an evaluation seed: pick another --train-seed")
        rows[f"{algorithm} (SB3)"] = evaluate(model, config, seeds)

    envs = UavNomaVectorEnv(2, config=config)
    expected, _ = expected_rates(envs.scenario, envs.flight.channel,
                                 stream(int(config["root_seed"]), envs.flight.scenario_name, "expected_rate"),
                                 int(config["oracle"]["mc_samples"]))
    oracle = pipeline_rates("oracle", envs, config, seeds, expected)
    for policy in ("rl", "heuristic"):
        rows[f"{policy} (pipeline)"] = pipeline_rates(policy, envs, config, seeds)

    space = "" if envs.scenario.n_states == envs.scenario.grid.n_cells and envs.scenario.maneuvers == "four" else (
        f" (maneuvers {envs.scenario.maneuvers}, altitudes {', '.join(f'{h:g}' for h in envs.scenario.altitudes_m)} m)")
    print(f"scenario {envs.flight.scenario_name!r}{space}, {envs.scenario.n_slots} slots; evaluation seeds 0..{seeds[-1]}; "
          f"training: {args.steps} steps per algorithm on {args.train_envs} seeds at once from seed {args.train_seed}")
    print(f"oracle throughput: {oracle.mean():.3f} bps/Hz per slot")
    for label, rate in rows.items():
        mean, low, high, n = mean_ci(rate.mean(axis=1))
        regret, r_low, r_high, _ = mean_ci((oracle - rate).mean(axis=1))
        print(f"{label}: throughput {mean:.3f} [{low:.3f}, {high:.3f}], regret vs oracle {regret:.3f} "
              f"[{r_low:.3f}, {r_high:.3f}] bps/Hz per slot (95% CI, {n} seeds)")
    for algorithm, seconds in timings.items():
        print(f"{algorithm} training: {seconds:.0f} s")


if __name__ == "__main__":
    main()
