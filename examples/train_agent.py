"""Fly a plug-in agent on the vector environment and compare it with the clairvoyant oracle.

    python examples/train_agent.py --config config/test.yaml --seeds 4 --agent examples.sarsa:Sarsa

Runs one episode of seeds ``first-seed .. first-seed + seeds - 1`` (the pipeline's seeds, with
the pipeline's channel draws) and prints the agent's average throughput, the oracle's on the same
seeds, and the regret (oracle minus agent, per slot), with 95% t-intervals over seeds. The
agent's random streams are the ones the pipeline gives a policy named ``--name``.
"""

import argparse
import os
import sys
from pathlib import Path

import gymnasium
import numpy as np
import yaml

import uavmaneuver.gym  # noqa: F401  (registers uavmaneuver/UavNoma-v0)
from uavmaneuver.gym.flight import load_config
from uavmaneuver.oracle import expected_rates
from uavmaneuver.plugins import agent_streams, check_entry
from uavmaneuver.runs import run_policy
from uavmaneuver.stats import mean_ci
from uavmaneuver.streams import stream


def fly(envs, agent, seed):
    """One episode of every sub-environment of `envs`; the measured rates, shape (S, N), bps/Hz.

    `agent.act` is called once per slot, N times, as in the pipeline: the last call sees the
    reward of the last action flown, and its own action is not flown.
    """
    cells, info = envs.reset(seed=seed)
    rates, rewards, truncated = [info["rate"]], None, False
    while not np.all(truncated):
        cells, rewards, _, truncated, info = envs.step(agent.act(cells, rewards))
        rates.append(info["rate"])
    agent.act(cells, rewards)
    return np.stack(rates, axis=1)


def parse_param(text):
    name, sep, value = text.partition("=")
    if not sep:
        raise argparse.ArgumentTypeError(f"expected name=value, got {text!r}")
    return name, yaml.safe_load(value)  # numbers, booleans and strings, as in a config


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default=None, help="a whole pipeline config (default: config/config.yaml)")
    parser.add_argument("--seeds", type=int, default=4)
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--agent", default="examples.sarsa:Sarsa", help="module.path:ClassName")
    parser.add_argument("--param", type=parse_param, action="append", default=[], help="agent parameter name=value")
    parser.add_argument("--name", default="sarsa", help="the policy name keying the agent's random streams")
    args = parser.parse_args(argv)

    # entries import as under `python -m`: from the working directory, and examples.* from the repository
    sys.path[:0] = [os.getcwd(), str(Path(__file__).resolve().parents[1])]
    config = load_config(args.config)
    params = dict(args.param)
    agent_class = check_entry(args.agent, params)
    envs = gymnasium.make_vec("uavmaneuver/UavNoma-v0", num_envs=args.seeds, config=config,
                              vectorization_mode="vector_entry_point")
    sc, name, root_seed = envs.scenario, envs.flight.scenario_name, int(config["root_seed"])
    seeds = args.first_seed + np.arange(args.seeds)
    agent = agent_class(sc.grid.n_cells, envs.single_action_space.n, agent_streams(root_seed, name, args.name, seeds),
                        **params)
    rate = fly(envs, agent, args.first_seed)  # (S, N)

    expected, _ = expected_rates(sc, envs.flight.channel, stream(root_seed, name, "expected_rate"),
                                 int(config["oracle"]["mc_samples"]))
    oracle = run_policy("oracle", sc, envs.flight.channel, seeds, root_seed=root_seed, scenario_name=name,
                        expected=expected, chunk_slots=int(config.get("chunk_slots", 512)))["rate"]
    print(f"{args.agent} on scenario {name!r}, seeds {seeds[0]}..{seeds[-1]} ({len(seeds)}) x {sc.n_slots} slots")
    for label, per_seed in (("throughput", rate.mean(axis=1)), ("oracle throughput", oracle.mean(axis=1)),
                            ("regret vs oracle", (oracle - rate).mean(axis=1))):
        mean, low, high, n = mean_ci(per_seed)
        print(f"{label}: {mean:.4f} bps/Hz per slot (95% CI {low:.4f} .. {high:.4f}, {n} seeds)")


if __name__ == "__main__":
    main()
