"""Fly a plug-in agent on the vector environment and compare it with the clairvoyant oracle.

    python examples/train_agent.py --config config/test.yaml --seeds 4 --agent examples.sarsa:Sarsa

Runs one episode of seeds ``first-seed .. first-seed + seeds - 1`` (the pipeline's seeds, with
the pipeline's channel draws) and prints the agent's average throughput, the oracle's on the same
seeds, and the regret (oracle minus agent, per slot), with 95% t-intervals over seeds; then the
policy name and the parameters it used, and where each came from.

The agent's random streams are the ones the pipeline gives the policy named ``--name``, by
default the name the config's ``policies`` gives this entry, else the entry's module name
(``examples.sarsa:Sarsa`` -> ``sarsa``). Its parameters are, by default, the config entry's
``params`` (what the pipeline passes); for an entry the config does not list, the config's
``learning`` values of the parameters the agent accepts; ``--param`` overrides either. So by
default the numbers are the pipeline's for an entry the config runs, and ``--name rl`` flies
``examples.q_learning:QLearning`` on the built-in learner's streams and learning parameters.
"""

import argparse
import inspect
import os
import sys
from pathlib import Path

import gymnasium
import numpy as np
import yaml

import uavmaneuver.gym  # noqa: F401  (registers uavmaneuver/UavNoma-v0)
from uavmaneuver.agents.oracle import expected_rates
from uavmaneuver.agents.plugins import agent_streams, check_entry, load_agent
from uavmaneuver.agents.runs import run_policy
from uavmaneuver.analysis.stats import mean_ci
from uavmaneuver.core.streams import stream
from uavmaneuver.gym.flight import load_config
from uavmaneuver.pipeline.configuration import plugin_policies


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


def agent_setup(entry, config, name=None, overrides=()):
    """The policy name keying the agent's streams and its parameters, each with where it came from.

    Returns
    -------
    name, name_source : str
    params : dict
        The keyword arguments for the agent.
    sources : dict
        Parameter name -> where its value came from.
    """
    listed = {spec["entry"]: (key, spec["params"]) for key, spec in reversed(plugin_policies(config).items())}
    if entry in listed:
        default_name, params = listed[entry][0], dict(listed[entry][1])
        default_source = origin = f"the config's policies entry {default_name!r}"
    else:
        accepted = inspect.signature(load_agent(entry)).parameters
        params = {k: v for k, v in config["learning"].items() if k in accepted}
        default_name, default_source = entry.partition(":")[0].rsplit(".", 1)[-1], "the entry's module name"
        origin = "the config's learning section"
    sources = dict.fromkeys(params, origin)
    for key, value in overrides:
        params[key], sources[key] = value, "--param"
    return (name, "--name") if name else (default_name, default_source), params, sources


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default=None, help="a whole pipeline config (default: config/config.yaml)")
    parser.add_argument("--seeds", type=int, default=4)
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--agent", default="examples.sarsa:Sarsa", help="module.path:ClassName")
    parser.add_argument("--param", type=parse_param, action="append", default=[], help="agent parameter name=value")
    parser.add_argument("--name", default=None, help="the policy name keying the agent's random streams "
                        "(default: the config's name for this entry, else the entry's module name)")
    args = parser.parse_args(argv)

    # entries import as under `python -m`: from the working directory, and examples.* from the repository
    sys.path[:0] = [os.getcwd(), str(Path(__file__).resolve().parents[1])]
    config = load_config(args.config)
    load_agent(args.agent)  # a bad entry fails here, naming it
    (name_key, name_source), params, sources = agent_setup(args.agent, config, args.name, args.param)
    agent_class = check_entry(args.agent, params)
    envs = gymnasium.make_vec("uavmaneuver/UavNoma-v0", num_envs=args.seeds, config=config,
                              vectorization_mode="vector_entry_point")
    sc, name, root_seed = envs.scenario, envs.flight.scenario_name, int(config["root_seed"])
    seeds = args.first_seed + np.arange(args.seeds)
    agent = agent_class(sc.grid.n_cells, envs.single_action_space.n, agent_streams(root_seed, name, name_key, seeds),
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
    print(f"random streams: policy name {name_key!r} ({name_source})")
    for source in dict.fromkeys(sources.values()):
        chosen = ", ".join(f"{k}={v!r}" for k, v in params.items() if sources[k] == source)
        print(f"parameters from {source}: {chosen}")
    print("any other parameter: the agent's default")


if __name__ == "__main__":
    main()
