"""CPU seconds per city of the city ensemble, and what batching the multiverse's specifications of
one city build saves, measured in one run.

    python benchmarks/bench_multiverse.py [--config config/config.yaml] [--city 0] [--seeds 16]

Prints the CPU seconds of one headline city (every policy, the learning sweep, three experts), of
the one-at-a-time specifications that share its build run each alone, and of the same
specifications run as one batch (one build, mean SNR, channel draws, expected rates and agents
shared wherever their inputs agree), with the ratio; and an estimate of the whole multiverse's
simulation cost from these. CPU time (``time.process_time``) rather than wall time: the machine
may be shared.
"""

import argparse
import time

from uavmaneuver.analysis.multiverse import Choices, city_groups
from uavmaneuver.ensembles.ensemble import run_cities, run_specs
from uavmaneuver.ensembles.specification import CitySpec
from uavmaneuver.pipeline.validation import layered_config


def cpu(call):
    start = time.process_time()
    call()
    return time.process_time() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", action="append", default=[], help="config files layered over config/config.yaml")
    parser.add_argument("--city", type=int, default=0)
    parser.add_argument("--seeds", type=int, default=16)
    args = parser.parse_args()
    config = layered_config(*args.config)
    family, seeds = config["cities"]["headline"], list(range(args.seeds))
    choices = Choices.from_config(config)
    pre = choices.preregistered().simulation(choices)
    simulated = [s for s in choices.one_at_a_time() if s.simulation(choices) != pre]
    group = max(city_groups(simulated, choices).values(), key=len)  # the specs sharing the headline's build
    specs = {s.spec_id: CitySpec.from_config(config, family, s.simulation(choices)) for s in group}
    run_cities(CitySpec.from_config(config, family), family, [args.city], seeds[:2])  # compile the loops first
    headline = cpu(lambda: run_cities(CitySpec.from_config(config, family), family, [args.city], seeds))
    alone = cpu(lambda: [run_cities(spec, family, [args.city], seeds) for spec in specs.values()])
    batched = cpu(lambda: run_specs(specs, [args.city], seeds))
    print(f"headline city {args.city}, {len(seeds)} seeds: {headline:.1f} CPU-s")
    print(f"{len(specs)} one-at-a-time specifications of its build: alone {alone:.1f} CPU-s, "
          f"batched {batched:.1f} CPU-s, speed-up {alone / batched:.2f}x")
    others = len(simulated) - len(specs)
    one_at_a_time = config["cities"]["count"] * (batched + others * headline)
    joint, fresh = choices.joint, choices.favourable
    joint_cost = joint["cities"] * joint["samples"] * headline * joint["seeds"] / len(seeds)  # upper bound: no sharing
    fresh_cost = fresh["cities"] * headline * fresh["seeds"] / len(seeds)
    print(f"estimate (simulation only): one at a time {one_at_a_time:.0f} CPU-s, joint at most {joint_cost:.0f} "
          f"CPU-s, favourable {fresh_cost:.0f} CPU-s")


if __name__ == "__main__":
    main()
