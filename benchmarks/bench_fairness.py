"""What every user's rate costs a headline city, measured in one run.

    python benchmarks/bench_fairness.py [--config config/config.yaml] [--city 0] [--seeds 16] [--repeats 3]

Runs one headline city (every policy and learning set) without the fairness designs and with them
(the fair learners and oracle, the expected symmetric-rate table and every run's per-user pass),
in turns, and prints the fastest CPU seconds of each, their ratio and where the extra time goes.
CPU time (``time.process_time``), fastest of the repeats, and the two taken in turns: the machine
may be shared, and its speed drifts between minutes.
"""

import argparse
import time
from dataclasses import replace

from uavmaneuver.configuration import city_config
from uavmaneuver.ensemble import run_city
from uavmaneuver.specification import CitySpec
from uavmaneuver.validation import layered_config


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", action="append", default=[], help="config files layered over config/config.yaml")
    parser.add_argument("--city", type=int, default=0)
    parser.add_argument("--seeds", type=int, default=16)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    config = layered_config(*args.config)
    family, seeds = config["cities"]["headline"], list(range(args.seeds))
    fair = CitySpec.from_config(city_config(config, family), family)
    plain = replace(fair, fairness=False)
    run_city(fair, family, args.city, seeds[:2])  # compile the loops first
    best = {"without": (float("inf"), {}), "with": (float("inf"), {})}
    for _ in range(args.repeats):
        for name, spec in (("without", plain), ("with", fair)):
            start = time.process_time()
            _, stages = run_city(spec, family, args.city, seeds)
            took = time.process_time() - start
            if took < best[name][0]:
                best[name] = (took, stages)
    (without, plain_stages), (with_, fair_stages) = best["without"], best["with"]
    print(f"headline city {args.city}, {len(seeds)} seeds, fastest of {args.repeats}: without fairness "
          f"{without:.2f} CPU-s, with it {with_:.2f} CPU-s, ratio {with_ / without:.2f}")
    extra = {stage: s - plain_stages.get(stage, 0.0) for stage, s in fair_stages.items()}
    print("where the difference goes (CPU-s): " + ", ".join(
        f"{stage} {s:+.2f}" for stage, s in sorted(extra.items(), key=lambda item: -abs(item[1]))[:6]))


if __name__ == "__main__":
    main()
