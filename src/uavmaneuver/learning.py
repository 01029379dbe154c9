"""Tabular Q-learning over grid cells: the online learner and the expert pre-training.

Paper Section III: state = the UAV's cell, actions = hover/left/right/forward/backward, reward of
action a_n = the sum rate measured at the cell it leads to (minus a penalty for trying to leave the
grid), Bellman update ``Q(s,a) += alpha (r + gamma max_a' Q(s',a') - Q(s,a))`` (eq. 6).
"""

from dataclasses import dataclass

import numpy as np

from .noma import sum_rate

N_ACTIONS = 5


@dataclass(frozen=True)
class QLearningParams:
    """Hyperparameters, named as in the paper; defaults are the paper's values (Section IV).

    epsilon decays as ``epsilon * exp(-epsilon_decay_per_slot * n)``: the paper says only that it
    decreases from 0.9, the rate is our choice (config/README.md).
    """

    alpha: float = 0.3
    gamma: float = 0.9
    epsilon: float = 0.9
    epsilon_decay_per_slot: float = 1e-3
    offgrid_penalty: float = 10.0

    def __post_init__(self):
        for name in ("alpha", "epsilon"):
            if not 0 <= getattr(self, name) <= 1:
                raise ValueError(f"learning.{name} must be in [0, 1], got {getattr(self, name)}")
        if not 0 <= self.gamma < 1:  # gamma = 1 has no fixed point for the pre-training to reach
            raise ValueError(f"learning.gamma must be in [0, 1), got {self.gamma}")
        if self.epsilon_decay_per_slot < 0 or self.offgrid_penalty < 0:
            raise ValueError("learning.epsilon_decay_per_slot and learning.offgrid_penalty must be >= 0")

    def epsilon_at(self, slots):
        return self.epsilon * np.exp(-self.epsilon_decay_per_slot * np.asarray(slots, float))


class OnlineQLearner:
    """Online epsilon-greedy Q-learning for S independent seeds at once (one Q-table per seed).

    Per slot, with the UAV at s_n and the rate r_n just measured there: update the entry of the
    previous action with reward r_n, then pick a_n epsilon-greedily (argmax ties broken at random).
    All per-slot work is a handful of numpy operations on arrays of length S.
    """

    def __init__(self, q0, params, transitions):
        self.q0 = np.asarray(q0, float)  # (C, A)
        self.params = params
        self.next_cell, off = transitions  # (C, A)
        self.penalty = -params.offgrid_penalty * off
        self.draws_per_slot = 2 + N_ACTIONS

    def start(self, rngs):
        n_seeds, (n_cells, _) = len(rngs), self.q0.shape
        self.rngs = rngs
        self.q = np.tile(self.q0, (n_seeds, 1))  # (S * C, A): row = seed * C + cell
        self.row_base = np.arange(n_seeds) * n_cells
        self.seed_index = np.arange(n_seeds)
        self.flat_base = self.row_base * N_ACTIONS  # rows * A + a == cells * A + a + flat_base
        self.next_flat = self.next_cell.ravel()
        self.penalty_flat = self.penalty.ravel()
        self.prev_flat = None
        self.prev_penalty = None

    def prepare(self, slot0, n_slots):
        """Draw this chunk's exploration numbers, seed by seed, so batching cannot change them."""
        u = np.stack([g.random((n_slots, self.draws_per_slot)) for g in self.rngs], axis=1)  # (T, S, 2 + A)
        self.explore = u[:, :, 0] < self.params.epsilon_at(np.arange(slot0, slot0 + n_slots))[:, None]
        self.random_action = (u[:, :, 1] * N_ACTIONS).astype(np.intp)
        self.tie_break = u[:, :, 2:]

    def act(self, t, cells, rates):
        p, q, seeds = self.params, self.q, self.seed_index
        rows = self.row_base + cells
        q_now = np.take(q, rows, axis=0)  # (S, A)
        if self.prev_flat is not None:
            # max via argmax + gather: ~2x faster than .max on short rows
            target = rates + self.prev_penalty + p.gamma * q_now[seeds, q_now.argmax(axis=1)]
            flat_q = q.reshape(-1)
            old = flat_q[self.prev_flat]
            flat_q[self.prev_flat] = old + p.alpha * (target - old)
            q_now = np.take(q, rows, axis=0)  # the update may have touched this row (hover)
        best = q_now[seeds, q_now.argmax(axis=1)]
        greedy = ((q_now == best[:, None]) * self.tie_break[t]).argmax(axis=1)
        flat = cells * N_ACTIONS + np.where(self.explore[t], self.random_action[t], greedy)
        self.prev_flat = flat + self.flat_base
        self.prev_penalty = self.penalty_flat[flat]
        return self.next_flat[flat]

    def final_tables(self):
        return self.q.reshape(len(self.rngs), -1, N_ACTIONS)


# --- expert pre-training (paper Section III-B) ---------------------------------------------------


def expert_rates(scenario, snr_scale, expert, slots):
    """Sum rate the expert model predicts for every cell, shape (len(slots), C)."""
    gain = expert.mean_gain(scenario.horizontal_distances(slots), scenario.uav_height_m)  # (T, K, C)
    return sum_rate(np.moveaxis(snr_scale * gain, 1, -1))


def action_rewards(cell_rates, transitions, offgrid_penalty):
    """Reward of every (cell, action): the rate of the cell it leads to, minus the off-grid penalty."""
    nxt, off = transitions
    return cell_rates[nxt] - offgrid_penalty * off


def pretrain_value_iteration(rewards, transitions, gamma, tolerance=1e-9, max_iterations=100_000):
    """Exact fixed point Q* of the Bellman optimality equation for a static reward table (C, A)."""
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
                        check_every=20, max_episodes=200_000):
    """Q-learning episodes on the expert's static rewards, as the paper's additional training.

    Each episode starts at the UAV's initial cell; actions are drawn uniformly at random (Q-learning
    is off-policy, so any behaviour that keeps visiting every pair converges to Q*). Training stops
    when no entry changed by more than `tolerance` over `check_every` consecutive episodes.

    Returns
    -------
    q : ndarray, shape (C, A)
    episodes : int
    """
    nxt = transitions[0].tolist()
    r = rewards.tolist()
    q = [[0.0] * N_ACTIONS for _ in r]
    alpha, gamma = params.alpha, params.gamma
    snapshot = np.zeros_like(rewards)
    for episode in range(1, max_episodes + 1):
        s = start_cell
        for a in rng.integers(0, N_ACTIONS, size=episode_slots).tolist():
            s2 = nxt[s][a]
            row = q[s]
            row[a] += alpha * (r[s][a] + gamma * max(q[s2]) - row[a])
            s = s2
        if episode % check_every == 0:
            current = np.array(q)
            if np.max(np.abs(current - snapshot)) < tolerance:
                return current, episode
            snapshot = current
    raise RuntimeError(
        f"pre-training did not converge to pretrain.tolerance={tolerance} within {max_episodes} episodes"
    )
