"""What every user's rate costs a headline city, measured in one run.

    python benchmarks/bench_fairness.py [--config config/config.yaml] [--city 0] [--seeds 16] [--repeats 3]

Runs one headline city (every policy and learning set) without the fairness designs and with them
(the fair learners and oracle, the expected symmetric-rate table and every run's per-user pass),
in turns, and prints the fastest CPU seconds of each, their ratio and where the extra time goes.
CPU time (``time.process_time``), fastest of the repeats, and the two taken in turns: the machine
may be shared, and its speed drifts between minutes.
"""

import time
from dataclasses import replace

from headline_city import headline_city

from uavmaneuver.ensembles.ensemble import run_city


def main():
    args, family, seeds, fair = headline_city(__doc__.splitlines()[0])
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
