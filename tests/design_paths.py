"""Every design's flight on the tiny scenario, as the code before the altitude levels flew it.

``tests/data/paths_four.npz`` holds what :func:`design_paths` returned when run by the package at
commit bc43a6f (before the states (cell, level) and the maneuver sets existed):

    PYTHONPATH=<a checkout of bc43a6f>/src python tests/design_paths.py tests/data/paths_four.npz

``tests/test_designs_3d.py`` runs the same function on today's code and asks for the same bytes:
with the paper's maneuvers at its one level, every design flies the path it flew then.
"""

import copy
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from conftest import _CHANNEL, _EXPERTS, _LEARNING, _SCENARIO, HORIZON_SLOTS, ROOT_SEED, SCENARIO_NAME  # noqa: E402

from uavmaneuver.agents.learning import QLearningParams, pretrain, pretrain_rng  # noqa: E402
from uavmaneuver.agents.oracle import expected_rates  # noqa: E402
from uavmaneuver.agents.plugins import run_plugin  # noqa: E402
from uavmaneuver.agents.runs import run_policy  # noqa: E402
from uavmaneuver.physics.channel import ExpertModel, SegmentedChannel  # noqa: E402
from uavmaneuver.physics.scenario import build_scenario  # noqa: E402

SEEDS = [0, 1, 2]
#: The designs and what each starts from: an expert's pre-training (method) or nothing.
DESIGNS = {"rl": None, "enhanced_plos": ("plos", "value_iteration"), "enhanced_los": ("los", "q_learning"),
           "rl_fair": None, "enhanced_fair": ("plos", "value_iteration"), "heuristic": None, "oracle": None,
           "static_best": None, "random": None, "oracle_fair": None}
PRETRAIN = {"episode_slots": 60, "tolerance": 1e-4, "max_episodes": 20000}


def tiny(**space):
    """The tiny scenario of the tests' fixtures (`space`: ``altitudes_m``, ``maneuvers``)."""
    return build_scenario({**copy.deepcopy(_SCENARIO), **space}, HORIZON_SLOTS, ROOT_SEED, SCENARIO_NAME)


def design_paths(sc):
    """{design: cells (S, N) int16 and rates (S, N) float32} of every built-in design and the
    SARSA example on `sc`, and the pre-trained Q-tables, as one flat dict of arrays."""
    channel = SegmentedChannel.from_config(copy.deepcopy(_CHANNEL))
    experts = {k: ExpertModel.from_config(v) for k, v in _EXPERTS.items()}
    params = QLearningParams(**_LEARNING)
    expected, _, fair = expected_rates(sc, channel, np.random.default_rng(3), 32, symmetric=True)
    out, common = {}, {"root_seed": ROOT_SEED, "scenario_name": SCENARIO_NAME, "chunk_slots": 128}
    for design, start in DESIGNS.items():
        q0 = None
        if start is not None:
            reward = "symmetric_rate" if design == "enhanced_fair" else "sum_rate"
            rng = pretrain_rng(ROOT_SEED, SCENARIO_NAME, start[0], design)
            q0, _ = pretrain(sc, channel, experts[start[0]], params, start[1], PRETRAIN, rng, reward)
            out[f"{design}__q0"] = q0
        run = run_policy(design, sc, channel, SEEDS, params=params, q0=q0, expert=experts["plos"],
                         expected=fair if design == "oracle_fair" else expected, **common)
        out[f"{design}__cell"], out[f"{design}__rate"] = run["cell"], run["rate"]
    run = run_plugin("examples.sarsa:Sarsa", {}, sc, channel, SEEDS, name="sarsa", offgrid_penalty=10.0, **common)
    out["sarsa__cell"], out["sarsa__rate"] = run["cell"], run["rate"]
    return out


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # examples.sarsa
    np.savez_compressed(sys.argv[1], **design_paths(tiny()))
