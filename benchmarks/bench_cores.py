"""What a second core adds on this machine, measured in one run.

    python benchmarks/bench_cores.py [--config config/config.yaml] [--seeds 4] [--repeats 3]

Runs the same work, one headline city (every policy and learning set, as a city batch runs it),
first in one process alone and then in two processes at once, in turns, and prints the
throughput of two processes relative to one: 2.0 means the second core doubles the work done per
second, 1.0 that it adds nothing. The pipeline's wall-clock times (README, "Performance") scale
with this ratio: with ``-j2`` a run takes its CPU time divided by it, not by two. Wall-clock
seconds, fastest of the repeats for each; the two are taken in turns, since the machine's speed
drifts between minutes.
"""

import argparse
import multiprocessing
import time

from uavmaneuver.ensembles.ensemble import run_city
from uavmaneuver.ensembles.specification import CitySpec
from uavmaneuver.pipeline.configuration import city_config
from uavmaneuver.pipeline.validation import layered_config


def _work(args):
    """One headline city: the wall-clock seconds it took in this process."""
    spec, family, city, seeds = args
    start = time.perf_counter()
    run_city(spec, family, city, seeds)
    return time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", action="append", default=[], help="config files layered over config/config.yaml")
    parser.add_argument("--seeds", type=int, default=4)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    config = layered_config(*args.config)
    family = config["cities"]["headline"]
    spec = CitySpec.from_config(city_config(config, family), family)
    job = (spec, family, 0, list(range(args.seeds)))
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        pool.map(_work, [job, job])  # compile and warm both workers first
        alone, together = float("inf"), float("inf")
        for _ in range(args.repeats):
            start = time.perf_counter()
            pool.apply(_work, (job,))
            alone = min(alone, time.perf_counter() - start)
            start = time.perf_counter()
            pool.map(_work, [job, job], chunksize=1)
            together = min(together, time.perf_counter() - start)
    print(f"one headline city, {args.seeds} seeds, fastest of {args.repeats}: alone {alone:.2f} s, two at once "
          f"{together:.2f} s; two processes do {2 * alone / together:.2f} times the work per second of one")


if __name__ == "__main__":
    main()
