"""One pipeline job's worth of work: pre-train a Q-table, or run one policy for a seed batch."""

import numpy as np

from .environment import Environment
from .learning import (
    action_rewards,
    expert_rates,
    pretrain_q_learning,
    pretrain_value_iteration,
)
from .policies import LEARNERS, check_policy, make_policy, simulate
from .streams import stream

PRETRAIN_METHODS = ("q_learning", "value_iteration")

#: The expert each policy uses by default ("none": it uses no expert model).
DEFAULT_EXPERT = {
    "rl": "none",
    "enhanced_plos": "plos",
    "enhanced_los": "los",
    "heuristic": "plos",
    "oracle": "none",
    "static_best": "none",
    "random": "none",
}


def pretrain(scenario, channel, expert, params, method, pretrain_cfg, rng):
    """The enhanced learners' initial Q-table: trained on the expert's rates at the users' initial
    positions (paper Section III-B), by Q-learning episodes or exactly by value iteration.

    Returns
    -------
    q : ndarray, shape (C, A)
    info : dict  (method, iterations or episodes)
    """
    if method not in PRETRAIN_METHODS:
        raise ValueError(f"pretrain.method must be one of {PRETRAIN_METHODS}, got {method!r}")
    transitions = scenario.grid.transitions()
    rates = expert_rates(scenario, channel.snr_scale, expert, [0])[0]
    rewards = action_rewards(rates, transitions, params.offgrid_penalty)
    if method == "value_iteration":
        q, iterations = pretrain_value_iteration(rewards, transitions, params.gamma)
        return q, {"method": method, "iterations": iterations}
    q, episodes = pretrain_q_learning(
        rewards, transitions, params, scenario.start_cell, rng,
        int(pretrain_cfg["episode_slots"]), float(pretrain_cfg["tolerance"]),
        int(pretrain_cfg.get("check_every", 20)), int(pretrain_cfg.get("max_episodes", 200_000)),
    )
    return q, {"method": method, "episodes": episodes}


def run_policy(policy, scenario, channel, seeds, *, root_seed, scenario_name, params=None, q0=None,
               expert=None, expected=None, chunk_slots=512, progress=None):
    """Simulate `policy` for `seeds` on `scenario`; returns the arrays a run artifact holds."""
    check_policy(policy)
    if policy == "rl":
        q0 = np.zeros((scenario.grid.n_cells, 5))
    env = Environment(scenario, channel, seeds, root_seed, scenario_name, chunk_slots)
    agent = make_policy(policy, scenario, channel, params=params, q0=q0, expert=expert, expected=expected)
    out = simulate(agent, env, policy, progress=progress)
    out["seeds"] = np.asarray(seeds)
    if policy in LEARNERS:
        out["q_final"] = agent.final_tables().astype(np.float32)
    return out


def load_runs(paths):
    """Concatenate run artifacts of one policy along the seed axis, sorted by seed."""
    from .artifacts import load_npz

    parts = [load_npz(p)[0] for p in paths]
    seeds = np.concatenate([p["seeds"] for p in parts])
    order = np.argsort(seeds, kind="stable")
    keys = ("rate", "cell", "los_users")
    return {"seeds": seeds[order], **{k: np.concatenate([p[k] for p in parts])[order] for k in keys}}


def pretrain_rng(root_seed, scenario_name, expert_name, set_name):
    return stream(root_seed, scenario_name, "pretrain", expert_name, set_name)
