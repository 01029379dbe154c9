"""Tabular Q-learning over grid cells: the online learner and the expert pre-training.

Paper Section III: state = the UAV's cell, actions = hover/left/right/forward/backward, reward of
action a_n = the sum rate measured at the cell it leads to (minus a penalty for trying to leave the
grid), Bellman update ``Q(s,a) += alpha (r + gamma max_a' Q(s',a') - Q(s,a))`` (eq. 6).
"""

from dataclasses import dataclass

import numpy as np

from .environment import fading
from .jit import njit
from .noma import sum_rate
from .streams import states, uniform_block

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
    The random numbers come in blocks per chunk (the channel's from the environment, the
    exploration uniforms from :meth:`prepare`); the slot loop itself, sequential in time and only
    S wide, runs compiled (:func:`_learn_chunk`), since per-slot numpy calls would cost more in
    dispatch than in arithmetic.
    """

    def __init__(self, q0, params, transitions):
        self.q0 = np.asarray(q0, float)  # (C, A)
        self.params = params
        self.next_cell, off = transitions  # (C, A)
        self.penalty = -params.offgrid_penalty * off

    def start(self, rngs):
        self.streams = states(rngs)  # the compiled draws advance these copies
        self.q = np.tile(self.q0, (len(rngs), 1, 1))  # (S, C, A)
        self.prev = np.full((len(rngs), 2), -1, dtype=np.int64)  # previous (cell, action), -1: none
        self.prev_penalty = np.zeros(len(rngs))

    def prepare(self, slot0, n_slots):
        """Draw this chunk's two uniforms per slot and seed, (T, 2, S), each seed from its own stream.

        The first decides exploration (u < epsilon_n) and, rescaled, the random action; the
        second picks uniformly among the greedy actions that tie.
        """
        self.uniforms = uniform_block(self.streams, 2 * n_slots).reshape(n_slots, 2, -1)
        self.epsilon = self.params.epsilon_at(np.arange(slot0, slot0 + n_slots))

    def run_chunk(self, chunk, cells, rate_out, cell_out, los_out):
        """Serve every slot of `chunk`; fills rate_out, cell_out, los_out (T, S); returns the next cells."""
        cells = cells.astype(np.int64)
        _learn_chunk(self.q, cells, self.prev, self.prev_penalty, chunk.mean_snr, chunk.los, chunk.normals,
                     chunk.shadowing, chunk.coefficients, self.uniforms, self.epsilon, self.next_cell, self.penalty,
                     self.params.alpha, self.params.gamma, rate_out, cell_out, los_out)
        return cells

    def final_tables(self):
        return self.q


@njit(cache=True)
def _learn_chunk(q, cells, prev, prev_penalty, mean_snr, los, normals, shadowing, coefficients, uniforms, epsilon,
                 next_cell, penalty, alpha, gamma, rate_out, cell_out, los_out):  # pragma: no cover (compiled)
    """The online loop over T slots x S seeds (shapes as in :class:`~uavmaneuver.environment.Chunk`).

    Seeds are the inner loop: their slot chains are independent, so the processor overlaps them.
    """
    n_slots, n_users = mean_snr.shape[0], mean_snr.shape[1]
    n_seeds, n_actions = cells.shape[0], q.shape[2]
    for t in range(n_slots):
        eps = epsilon[t]
        for s in range(n_seeds):
            c = cells[s]
            snr, in_los = 0.0, 0
            for k in range(n_users):  # measured sum rate at the UAV's cell
                state = int(los[t, k, c])
                gain = shadowing[state, t, k, s] * fading(coefficients, state, normals[t, k, 1, s], normals[t, k, 2, s])
                snr += mean_snr[t, k, c] * gain
                in_los += state
            r = np.log2(1.0 + snr)
            rate_out[t, s], cell_out[t, s], los_out[t, s] = r, c, in_los
            best = _row_max(q, s, c)
            if prev[s, 0] >= 0:  # Bellman update of the previous action, reward r (eq. 6)
                pc, pa = prev[s, 0], prev[s, 1]
                q[s, pc, pa] += alpha * (r + prev_penalty[s] + gamma * best - q[s, pc, pa])
                if pc == c:  # hovered (or bumped into the edge): the updated entry is in this row
                    best = _row_max(q, s, c)
            u = uniforms[t, 0, s]
            if u < eps:  # explore: u / eps is uniform in [0, 1)
                a = min(int(u / eps * n_actions), n_actions - 1)
            else:  # the pick-th of the tied greedy actions
                ties = 0
                for b in range(n_actions):
                    ties += q[s, c, b] == best
                pick, a = int(uniforms[t, 1, s] * ties), 0
                for b in range(n_actions):
                    if q[s, c, b] == best:
                        if pick == 0:
                            a = b
                            break
                        pick -= 1
            prev[s, 0], prev[s, 1] = c, a
            prev_penalty[s] = penalty[c, a]
            cells[s] = next_cell[c, a]


@njit(cache=True)
def _row_max(q, s, c):  # pragma: no cover (compiled)
    best = q[s, c, 0]
    for a in range(1, q.shape[2]):
        best = max(best, q[s, c, a])
    return best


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
