"""What the tables over states (cell, level) cost per altitude level, measured in one run.

    python benchmarks/bench_levels.py [--config config/config.yaml] [--levels 3] [--spacing-m 20] [--repeats 2]

On the config's main scenario (its grid, users and horizon; 10,000 slots x 3 users x 400 cells
by default) builds, for 1, 2, ... `--levels` altitude levels, every table the designs plan or
fly on: the exact LoS flags, the links' mean SNR (the environment's), the expected-rate table
(the oracle's and the best static state's, at the config's Monte-Carlo samples), the heuristic's
expert rates (every slot, the probabilistic-LoS expert) and the oracle's plan with the ``full``
maneuvers. The levels are H, H + spacing, ...: placeholders for timing only, not the levels of
any study. Prints CPU seconds (``time.process_time``, fastest of the repeats) and MiB per table,
and each cost's ratio to one level.
"""

import argparse
import time

import numpy as np

from uavmaneuver.agents.oracle import expected_rates, plan_oracle
from uavmaneuver.names import MAIN_SCENARIO
from uavmaneuver.physics.channel import ExpertModel, SegmentedChannel, expert_rates
from uavmaneuver.physics.environment import Environment
from uavmaneuver.physics.scenario import Scenario, build_scenario, compute_los
from uavmaneuver.pipeline.configuration import scenario_section
from uavmaneuver.pipeline.validation import layered_config


def fastest(repeats, make):
    """(fastest CPU seconds of `repeats` calls of `make`, its last result)."""
    best, out = float("inf"), None
    for _ in range(repeats):
        start = time.process_time()
        out = make()
        best = min(best, time.process_time() - start)
    return best, out


def costs(sc, levels, channel, expert, mc_samples, repeats):
    """CPU seconds and MiB of every table at `levels` (m) over the users and city of `sc`."""
    t_los, los = fastest(repeats, lambda: compute_los(sc.users_xy, sc.grid, sc.buildings, sc.uav_height_m,
                                                        altitudes_m=levels))
    layered = Scenario(sc.grid, sc.uav_height_m, sc.start_cell, sc.buildings, sc.users_xy, los, levels, "full")
    t_snr, env = fastest(repeats, lambda: Environment(layered, channel, [0], 1, MAIN_SCENARIO))
    t_exp, (mean, _) = fastest(repeats, lambda: expected_rates(layered, channel, np.random.default_rng(0), mc_samples,
                                                                mean_snr=env.mean_snr))
    slots = [np.arange(lo, min(lo + 16, sc.n_slots)) for lo in range(0, sc.n_slots, 16)]
    t_heur, _ = fastest(repeats, lambda: [expert_rates(layered, channel.snr_scale, expert, s).argmax(axis=1)
                                          for s in slots])
    t_plan, _ = fastest(repeats, lambda: plan_oracle(mean, layered.transitions()))
    mib = lambda a: a.nbytes / 2**20  # noqa: E731
    return {"LoS flags": (t_los, mib(los)), "mean SNR": (t_snr, mib(env.mean_snr)),
            "expected rates": (t_exp, 2 * mib(mean)), "heuristic's expert rates": (t_heur, 0.0),
            "oracle plan (full)": (t_plan, mean.size / 2**20)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", action="append", default=[])
    parser.add_argument("--levels", type=int, default=3)
    parser.add_argument("--spacing-m", type=float, default=20.0)
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    config = layered_config(*args.config)
    section, horizon = scenario_section(config, MAIN_SCENARIO)
    sc = build_scenario(section, horizon, config["root_seed"], MAIN_SCENARIO)
    channel = SegmentedChannel.from_config(config["channel"])
    expert = ExpertModel.from_config(config["experts"]["plos"])
    costs(sc, (sc.uav_height_m,), channel, expert, 4, 1)  # compile the loops first
    print(f"{MAIN_SCENARIO}: {sc.n_slots} slots x {sc.n_users} users x {sc.grid.n_cells} cells, "
          f"{config['oracle']['mc_samples']} samples; CPU-s (fastest of {args.repeats}) and MiB per table")
    base = None
    for n in range(1, args.levels + 1):
        levels = tuple(sc.uav_height_m + args.spacing_m * j for j in range(n))
        got = costs(sc, levels, channel, expert, int(config["oracle"]["mc_samples"]), args.repeats)
        base = base or got
        total, total1 = sum(t for t, _ in got.values()), sum(t for t, _ in base.values())
        print(f"{n} level(s) {list(levels)}: " + "; ".join(
            f"{k} {t:.2f} s (x{t / base[k][0]:.2f}), {m:.0f} MiB" for k, (t, m) in got.items())
            + f"; all {total:.2f} s (x{total / total1:.2f})")


if __name__ == "__main__":
    main()
