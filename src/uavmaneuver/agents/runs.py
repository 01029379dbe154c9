"""One pipeline job's worth of simulation: one policy for a batch of seeds."""

import numpy as np

from ..physics.environment import Environment
from .per_user import user_rates
from .policies import check_policy, make_policy, simulate


def run_policy(policy, scenario, channel, seeds, *, root_seed, scenario_name, params=None, q0=None,
               expert=None, expected=None, chunk_slots=512, progress=None, episode_slots=None):
    """Simulate `policy` for `seeds` on `scenario`; returns the arrays a run artifact holds
    (`episode_slots`: the pre-training episodes' length of ``enhanced_dqn``)."""
    check_policy(policy)
    if policy in ("rl", "rl_fair"):
        q0 = np.zeros(scenario.transitions()[0].shape)  # (S, A): the zero-initialised learners
    agent = make_policy(policy, scenario, channel, params=params, q0=q0, expert=expert, expected=expected,
                        episode_slots=episode_slots)
    return run_agent(agent, policy, scenario, channel, seeds, root_seed=root_seed, scenario_name=scenario_name,
                     chunk_slots=chunk_slots, progress=progress)


def run_agent(agent, policy_key, scenario, channel, seeds, *, root_seed, scenario_name, chunk_slots=512,
              progress=None):
    """Simulate a built policy object (built-in or plug-in) for `seeds`, its own draws from the
    stream `policy_key`; the arrays a run artifact holds: :func:`~uavmaneuver.agents.policies.simulate`'s
    (with several altitude levels its states split into ``cell`` (S, N) int16 and ``level`` (S, N)
    int8), every user's rates (:func:`~uavmaneuver.agents.per_user.user_rates`), and ``q_final`` when the agent
    has final tables."""
    env = Environment(scenario, channel, seeds, root_seed, scenario_name, chunk_slots)
    out = simulate(agent, env, policy_key, progress=progress)
    out.update(user_rates(env, out["cell"]))
    if len(scenario.altitudes_m) > 1:  # the state (cell, level) as two records: ``cell`` stays a cell
        cell, level = scenario.space.cell_level(out["cell"])
        out["cell"], out["level"] = cell.astype(np.int16), level.astype(np.int8)
    out["seeds"] = np.asarray(seeds)
    final = getattr(agent, "final_tables", None)
    if final is not None and (tables := final()) is not None:
        out["q_final"] = np.asarray(tables, dtype=np.float32)
    return out
