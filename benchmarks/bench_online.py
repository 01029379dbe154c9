"""Throughput of the vectorised online Q-learner against a plain per-seed, per-slot loop, and of
the Gymnasium vector environment.

Runs the learner for 100 seeds x 10,000 slots on the default scenario (config/config.yaml) and,
in the same process, the plain reference loop (uavmaneuver.agents.reference) on a slice of that work,
and one episode of the vector environment (uavmaneuver.gym) for 1024 seeds driven by uniformly
random actions drawn in numpy, then prints one line:

    seed_slots_per_s=<float> plain_loop_seed_slots_per_s=<float> ratio=<float> peak_rss_mib=<float> vector_env_seed_steps_per_s=<float>

Targets: >= 2e6 seed-slots/s on one core, ratio >= 100, peak memory <= 1 GiB, >= 2e6 seed-steps/s
of the vector environment. Rates are per second
of this process's CPU time (one core), each the fastest of --repeat runs with the loops taking
turns, which keeps them robust to other load on a shared machine. They exclude the
scenario build (LoS flags) and the per-scenario mean-SNR table, which no learner pays per run, and
the one-off compilation of the online loop (cached on disk after the first run); the vector
environment's episode includes its reset. The vector environment needs the ``gym`` extra
(``--vector-seeds 0`` skips it).
Usage: python benchmarks/bench_online.py [--seeds 100] [--slots 10000] [--plain-seeds 4] [--plain-slots 5000]
       [--vector-seeds 1024] [--repeat 3]
"""

import argparse
import resource
import time
from pathlib import Path

import numpy as np
import yaml

from uavmaneuver.agents.online import OnlineQLearner
from uavmaneuver.agents.policies import simulate
from uavmaneuver.agents.reference import plain_online_q_learning
from uavmaneuver.physics.environment import Environment
from uavmaneuver.physics.scenario import build_scenario
from uavmaneuver.pipeline.configuration import channel_model, learning_params, scenario_section

ROOT = Path(__file__).resolve().parents[1]


def best_cpu_seconds(runs, repeat):
    """Fastest of `repeat` timings of each run, in CPU seconds of this process.

    The runs take turns, so both loops meet the same spells of load on a shared machine, and
    other load can only slow a run down, which the minimum discards.
    """
    best = [float("inf")] * len(runs)
    for _ in range(repeat):
        for i, run in enumerate(runs):
            t0 = time.process_time()
            run()
            best[i] = min(best[i], time.process_time() - t0)
    return best


def vector_env_episode(config, scenario, n_seeds):
    """A run of one episode (reset, then N - 1 steps) of the vector environment with random actions."""
    try:
        import gymnasium

        import uavmaneuver.gym  # noqa: F401  (registers the environment)
    except ImportError:
        raise SystemExit('the vector environment needs the gym extra: pip install -e ".[gym]" (or --vector-seeds 0)')
    envs = gymnasium.make_vec("uavmaneuver/UavNoma-v0", num_envs=n_seeds, vectorization_mode="vector_entry_point",
                              config=config, scenario=scenario)
    rng = np.random.default_rng(0)

    def run():
        envs.reset(seed=0)
        for _ in range(scenario.n_slots - 1):
            envs.step(rng.integers(0, 5, n_seeds))

    return run


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default=ROOT / "config" / "config.yaml")
    parser.add_argument("--seeds", type=int, default=100)
    parser.add_argument("--slots", type=int, default=10_000)
    parser.add_argument("--plain-seeds", type=int, default=4)
    parser.add_argument("--plain-slots", type=int, default=5_000)
    parser.add_argument("--vector-seeds", type=int, default=1024, help="seeds of the vector environment (0: skip it)")
    parser.add_argument("--repeat", type=int, default=3, help="time each loop this many times, in turns; keep the fastest")
    args = parser.parse_args()

    config = yaml.safe_load(Path(args.config).read_text())
    section, _ = scenario_section(config, "paper")
    t0 = time.perf_counter()
    scenario = build_scenario(section, args.slots, config["root_seed"], "paper")
    channel, params = channel_model(config), learning_params(config)
    env = Environment(scenario, channel, np.arange(args.seeds), config["root_seed"], "paper", config["chunk_slots"])
    print(f"setup (scenario + mean SNR, not timed below): {time.perf_counter() - t0:.1f} s", flush=True)

    q0 = np.zeros((scenario.grid.n_cells, 5))
    warm_up = Environment(scenario, channel, np.arange(1), config["root_seed"], "paper", config["chunk_slots"])
    simulate(OnlineQLearner(q0, params, scenario.grid.transitions()), warm_up, "rl")  # compile (or load) the loop

    def vectorised_run():
        simulate(OnlineQLearner(q0, params, scenario.grid.transitions()), env, "rl")

    def plain_run():
        plain_online_q_learning(scenario, channel, np.arange(args.plain_seeds), config["root_seed"], "paper", q0,
                                params, "rl", n_slots=args.plain_slots)

    runs = [vectorised_run, plain_run]
    if args.vector_seeds:
        runs.append(vector_env_episode(config, scenario, args.vector_seeds))
    vectorised_s, plain_s, *vector_s = best_cpu_seconds(runs, args.repeat)
    vectorised = args.seeds * args.slots / vectorised_s
    plain = args.plain_seeds * args.plain_slots / plain_s
    vector = args.vector_seeds * (args.slots - 1) / vector_s[0] if vector_s else float("nan")

    peak_mib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"seed_slots_per_s={vectorised:.0f} plain_loop_seed_slots_per_s={plain:.0f} "
          f"ratio={vectorised / plain:.1f} peak_rss_mib={peak_mib:.1f} vector_env_seed_steps_per_s={vector:.0f}")


if __name__ == "__main__":
    main()
