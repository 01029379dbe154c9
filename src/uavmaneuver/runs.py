"""One pipeline job's worth of simulation: one policy for a batch of seeds."""

import numpy as np

from .environment import Environment
from .geometry import N_ACTIONS
from .names import LEARNERS
from .policies import check_policy, make_policy, simulate


def run_policy(policy, scenario, channel, seeds, *, root_seed, scenario_name, params=None, q0=None,
               expert=None, expected=None, chunk_slots=512, progress=None):
    """Simulate `policy` for `seeds` on `scenario`; returns the arrays a run artifact holds."""
    check_policy(policy)
    if policy == "rl":
        q0 = np.zeros((scenario.grid.n_cells, N_ACTIONS))
    env = Environment(scenario, channel, seeds, root_seed, scenario_name, chunk_slots)
    agent = make_policy(policy, scenario, channel, params=params, q0=q0, expert=expert, expected=expected)
    out = simulate(agent, env, policy, progress=progress)
    out["seeds"] = np.asarray(seeds)
    if policy in LEARNERS:
        out["q_final"] = agent.final_tables().astype(np.float32)
    return out
