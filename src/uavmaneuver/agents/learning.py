"""Q-learning's hyperparameters and the enhanced learners' pre-training on an expert model.

Paper Section III-B: before it flies, the enhanced learner trains a Q-table on the rates an expert
channel model predicts at the users' initial positions, and starts online learning from it (the
online learner itself is :mod:`uavmaneuver.agents.online`). numpy only: the workflow checks learning
parameters while it builds the DAG, and pre-training jobs need no compiler.
"""

from dataclasses import dataclass

import numpy as np

from ..core.streams import stream
from ..physics.channel import expert_rates

PRETRAIN_METHODS = ("q_learning", "value_iteration")
#: Marks the pre-training of a fair learner on an expert: ``plos.fair``.
FAIR_SUFFIX = ".fair"


@dataclass(frozen=True)
class QLearningParams:
    """Hyperparameters, named as in the paper; defaults are the paper's values (Section IV).

    epsilon decays as ``max(epsilon * exp(-epsilon_decay_per_slot * n), epsilon_min)``: the paper
    says only that it decreases from 0.9, the rate is our choice (config/README.md). The floor
    ``epsilon_min`` (ours, default 0: no floor, the paper's schedule) keeps the learner exploring;
    the decline experiment sets it (docs/preregistration.md, "The late decline").
    """

    alpha: float = 0.3
    gamma: float = 0.9
    epsilon: float = 0.9
    epsilon_decay_per_slot: float = 1e-3
    offgrid_penalty: float = 10.0
    epsilon_min: float = 0.0

    def __post_init__(self):
        for name in ("alpha", "epsilon", "epsilon_min"):
            if not 0 <= getattr(self, name) <= 1:
                raise ValueError(f"learning.{name} must be in [0, 1], got {getattr(self, name)}")
        if not 0 <= self.gamma < 1:  # gamma = 1 has no fixed point for the pre-training to reach
            raise ValueError(f"learning.gamma must be in [0, 1), got {self.gamma}")
        if self.epsilon_decay_per_slot < 0 or self.offgrid_penalty < 0:
            raise ValueError("learning.epsilon_decay_per_slot and learning.offgrid_penalty must be >= 0")

    def epsilon_at(self, slots):
        """The exploration probability at slot(s) `slots` (array_like of int), same shape.

        With ``epsilon_min = 0`` the maximum returns the decayed value bit for bit (it is >= 0).
        """
        decayed = self.epsilon * np.exp(-self.epsilon_decay_per_slot * np.asarray(slots, float))
        return np.maximum(decayed, self.epsilon_min)

    def section(self):
        """The parameters as the plain dict the config's ``learning`` section holds (what the
        policies take and a job's params and provenance record). ``epsilon_min`` appears only
        when it is set: a floor of 0 is no floor, so every run without one keeps its parameters
        and its provenance as they were before the floor existed."""
        keys = ("alpha", "gamma", "epsilon", "epsilon_decay_per_slot", "offgrid_penalty")
        return {k: getattr(self, k) for k in keys} | ({"epsilon_min": self.epsilon_min} if self.epsilon_min else {})


def action_rewards(cell_rates, transitions, offgrid_penalty):
    """Reward of every (state, action), shape (S, A): the rate (S,) of the state it leads to, minus
    the off-grid penalty where the move would leave the grid or the levels."""
    nxt, off = transitions
    return cell_rates[nxt] - offgrid_penalty * off


def pretrain_value_iteration(rewards, transitions, gamma, tolerance=1e-9, max_iterations=100_000):
    """Exact fixed point Q* of the Bellman optimality equation for a static reward table (S, A)."""
    nxt, _ = transitions
    q = np.zeros_like(rewards)
    for iteration in range(1, max_iterations + 1):
        new = rewards + gamma * q.max(axis=1)[nxt]
        delta = np.max(np.abs(new - q))
        q = new
        if delta < tolerance:
            return q, iteration
    raise RuntimeError(f"value iteration did not converge within {max_iterations} iterations")


def pretrain_q_learning(rewards, transitions, params, start_cell, rng, episode_slots, tolerance,
                        check_every=20, max_episodes=200_000, budget_episodes=None):
    """Q-learning episodes on the expert's static rewards, as the paper's additional training.

    Each episode starts at the UAV's initial cell; actions are drawn uniformly at random (Q-learning
    is off-policy, so any behaviour that keeps visiting every pair converges to Q*). Training stops
    when no entry changed by more than `tolerance` over `check_every` consecutive episodes, or,
    with `budget_episodes`, after exactly that many episodes, converged or not (a finite offline
    training budget).

    Returns
    -------
    q : ndarray, shape (S, A)
    episodes : int
    """
    nxt = transitions[0].tolist()
    r = rewards.tolist()
    n_actions = rewards.shape[1]
    q = [[0.0] * n_actions for _ in r]
    alpha, gamma = params.alpha, params.gamma
    snapshot = np.zeros_like(rewards)
    for episode in range(1, (budget_episodes or max_episodes) + 1):
        s = start_cell
        for a in rng.integers(0, n_actions, size=episode_slots).tolist():
            s2 = nxt[s][a]
            row = q[s]
            row[a] += alpha * (r[s][a] + gamma * max(q[s2]) - row[a])
            s = s2
        if budget_episodes is None and episode % check_every == 0:
            current = np.array(q)
            if np.max(np.abs(current - snapshot)) < tolerance:
                return current, episode
            snapshot = current
    if budget_episodes is not None:
        return np.array(q), budget_episodes
    raise RuntimeError(
        f"pre-training did not converge to pretrain.tolerance={tolerance} within {max_episodes} episodes"
    )


def pretrain_method(method, pretrain_cfg):
    """The method :func:`pretrain` runs: an integer ``budget_episodes`` means that many Q-learning
    episodes, whatever `method` says."""
    if method not in PRETRAIN_METHODS:
        raise ValueError(f"pretrain.method must be one of {PRETRAIN_METHODS}, got {method!r}")
    return "q_learning" if pretrain_cfg.get("budget_episodes") is not None else method


def pretrain_inputs(params, method, pretrain_cfg):
    """What the table of :func:`pretrain` depends on besides the scenario, SNR scale, expert and
    reward, so that runs which agree on it can share one table: never epsilon (the episodes
    explore uniformly); the exact fixed point only gamma and the penalty; Q-learning episodes also
    alpha, the episodes' settings and the random stream (`uses_stream`).

    Returns
    -------
    inputs : tuple (hashable)
    uses_stream : bool
    """
    if pretrain_method(method, pretrain_cfg) == "value_iteration":
        return ("value_iteration", params.gamma, params.offgrid_penalty), False
    settings = tuple(sorted(pretrain_cfg.items()))
    return ("q_learning", params.alpha, params.gamma, params.offgrid_penalty, settings), True


def pretrain(scenario, channel, expert, params, method, pretrain_cfg, rng, reward="sum_rate"):
    """The enhanced learners' initial Q-table: trained on the expert's rates at the users' initial
    positions (paper Section III-B), by Q-learning episodes or exactly by value iteration; an
    integer ``pretrain_cfg["budget_episodes"]`` runs exactly that many Q-learning episodes instead,
    whatever `method` says (:func:`pretrain_method`). The fair learner's is trained on the expert's
    symmetric rate (``reward="symmetric_rate"``). Over the scenario's states (cell, level) and
    maneuver set: the expert's rates at every level, each at its altitude.

    Returns
    -------
    q : ndarray, shape (S, A)
    info : dict  (method, iterations or episodes)
    """
    method = pretrain_method(method, pretrain_cfg)
    transitions = scenario.transitions()
    rates = expert_rates(scenario, channel.snr_scale, expert, [0], reward)[0]
    rewards = action_rewards(rates, transitions, params.offgrid_penalty)
    if method == "value_iteration":
        q, iterations = pretrain_value_iteration(rewards, transitions, params.gamma)
        return q, {"method": method, "iterations": iterations}
    budget = pretrain_cfg.get("budget_episodes")
    q, episodes = pretrain_q_learning(
        rewards, transitions, params, scenario.start_cell, rng,
        int(pretrain_cfg["episode_slots"]), float(pretrain_cfg["tolerance"]),
        int(pretrain_cfg.get("check_every", 20)), int(pretrain_cfg.get("max_episodes", 200_000)),
        budget_episodes=None if budget is None else int(budget),
    )
    return q, {"method": method, "episodes": episodes}


def pretrain_rng(root_seed, scenario_name, expert_name, set_name):
    """The pre-training's own stream, named by what it trains for."""
    return stream(root_seed, scenario_name, "pretrain", expert_name, set_name)


def fair_expert_key(expert_name, reward):
    """What names a pre-training's stream and table: the expert, with the reward if it is not the
    sum rate (``plos.fair``), so the fair pre-training draws none of the others' numbers."""
    return expert_name if reward == "sum_rate" else f"{expert_name}{FAIR_SUFFIX}"
