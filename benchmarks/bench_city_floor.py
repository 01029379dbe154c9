"""How close a headline city's CPU time is to the floor set by the numbers it must compute.

    python benchmarks/bench_city_floor.py [--config config/config.yaml] [--city 0] [--seeds 16] [--repeats 3]

A city's stored results are defined down to the last bit by elementary functions evaluated on
every (slot, user, cell) or (slot, cell, draw): the expected-rate table takes a base-2 logarithm
per slot, cell and Monte-Carlo draw (twice with the fair oracle's table), the heuristic's map of
the expert model a square root, a hypotenuse, a power, an arctangent and an exponential per
slot, user and cell and a logarithm per slot and cell, and the mean SNR a square root and a power
per slot, user and cell. Any faster code that changes no number still evaluates each of them
once. This benchmark runs the city as the pipeline does (every policy and learning set) and, in
turns with it, only those evaluations on arrays of the same sizes; it prints both and their
ratio, which bounds how much faster the city can get without changing a result. CPU time
(``time.process_time``), fastest of the repeats.
"""

import time

import numpy as np
from headline_city import headline_city

from uavmaneuver.ensembles.ensemble import run_city
from uavmaneuver.physics.cities import build_city

CHUNK_SLOTS = 64  # as the heuristic's map and the expected-rate table work through the horizon


def elementary_evaluations(scenario, spec):
    """Time evaluating once each elementary function a city's numbers need, on arrays of their
    sizes (the arguments are made before the clock starts)."""
    height, expert_alpha, nlos_alpha = scenario.uav_height_m, spec.experts["plos"].alpha, spec.channel.nlos.alpha
    squared = scenario.squared_horizontal_distances(np.arange(scenario.n_slots))  # (N, K, C)
    draws = 1.0 + np.random.default_rng(0).random((CHUNK_SLOTS, spec.mc_samples, squared.shape[2])) * 1e4
    start = time.process_time()
    for lo in range(0, scenario.n_slots, CHUNK_SLOTS):
        chunk = squared[lo:lo + CHUNK_SLOTS]
        horizontal = np.sqrt(chunk)  # the expert's map
        np.power(np.hypot(horizontal, height), -expert_alpha)
        np.exp(np.arctan2(height, horizontal))
        np.log2(chunk[:, 0])  # one logarithm per (slot, cell)
        np.power(np.sqrt(chunk), -nlos_alpha)  # the mean SNR
        for _ in range(2 if spec.fairness else 1):  # the expected sum rate (and symmetric rate) per draw
            np.log2(draws[:len(chunk)])
    return time.process_time() - start


def main():
    args, family, seeds, spec = headline_city(__doc__.splitlines()[0])
    scenario = build_city(spec.family_params, spec.scenario, spec.horizon_slots, spec.root_seed, family, args.city)
    run_city(spec, family, args.city, seeds[:2])  # compile (or load) the loops first
    city, floor = float("inf"), float("inf")
    for _ in range(args.repeats):
        start = time.process_time()
        run_city(spec, family, args.city, seeds)
        city = min(city, time.process_time() - start)
        floor = min(floor, elementary_evaluations(scenario, spec))
    print(f"headline city {args.city}, {len(seeds)} seeds, {scenario.n_slots} slots, fastest of {args.repeats}: "
          f"the city {city:.2f} CPU-s, its elementary-function evaluations alone {floor:.2f} CPU-s "
          f"({floor / city:.0%}); without changing a number it can get at most {city / floor:.2f} times faster")


if __name__ == "__main__":
    main()
