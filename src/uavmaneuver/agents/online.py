"""The online Q-learner (paper Section III-A), for S independent seeds at once.

State = the UAV's cell, actions = hover/left/right/forward/backward, reward of action a_n = the
sum rate measured at the cell it leads to (minus a penalty for trying to leave the grid), or, for the
fairness-aware learners, the slot's symmetric rate (:func:`~uavmaneuver.physics.noma.symmetric_rate`), Bellman
update ``Q(s,a) += alpha (r + gamma max_a' Q(s',a') - Q(s,a))`` (eq. 6). Its slot loop is compiled;
only the learners' simulation jobs import this module.
"""

import numpy as np

from ..core.draws import uniform_block
from ..core.jit import njit
from ..core.streams import states
from ..names import REWARDS
from ..physics.environment import fading
from ..physics.symmetric import symmetric_point


class OnlineQLearner:
    """Online epsilon-greedy Q-learning for S independent seeds at once (one Q-table per seed).

    Per slot, with the UAV at s_n and the rate r_n just measured there: update the entry of the
    previous action with reward r_n, then pick a_n epsilon-greedily (argmax ties broken at random).
    The random numbers come in blocks per chunk (the channel's from the environment, the
    exploration uniforms from :meth:`prepare`); the slot loop itself, sequential in time and only
    S wide, runs compiled (:func:`_learn_chunk`), since per-slot numpy calls would cost more in
    dispatch than in arithmetic.
    """

    def __init__(self, q0, params, transitions, reward="sum_rate"):
        if reward not in REWARDS:
            raise ValueError(f"reward must be one of {', '.join(REWARDS)}, got {reward!r}")
        self.symmetric = reward == "symmetric_rate"  # else the sum rate, which rate_out records either way
        self.q0 = np.asarray(q0, float)  # (S, A) over states (cell, level) and the maneuver set's moves
        self.params = params
        self.next_cell, off = transitions  # (S, A)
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
                     self.params.alpha, self.params.gamma, rate_out, cell_out, los_out, self.symmetric)
        return cells

    def final_tables(self):
        return self.q


@njit(cache=True)
def _learn_chunk(q, cells, prev, prev_penalty, mean_snr, los, normals, shadowing, coefficients, uniforms, epsilon,
                 next_cell, penalty, alpha, gamma, rate_out, cell_out, los_out, symmetric):  # pragma: no cover
    """The online loop over T slots x S seeds (shapes as in :class:`~uavmaneuver.physics.environment.Chunk`).

    Seeds are the inner loop: their slot chains are independent, so the processor overlaps them.
    The reward is the measured sum rate, or with `symmetric` the slot's symmetric rate; rate_out
    records the sum rate in both cases.
    """
    n_slots, n_users = mean_snr.shape[0], mean_snr.shape[1]
    n_seeds, n_actions = cells.shape[0], q.shape[2]
    user_snr = np.empty(n_users)
    for t in range(n_slots):
        eps = epsilon[t]
        for s in range(n_seeds):
            c = cells[s]
            snr, in_los = 0.0, 0
            for k in range(n_users):  # measured sum rate at the UAV's cell
                state = int(los[t, k, c])
                gain = shadowing[state, t, k, s] * fading(coefficients, state, normals[t, k, 1, s], normals[t, k, 2, s])
                user_snr[k] = mean_snr[t, k, c] * gain
                snr += user_snr[k]
                in_los += state
            r = np.log2(1.0 + snr)
            rate_out[t, s], cell_out[t, s], los_out[t, s] = r, c, in_los
            if symmetric:
                r = symmetric_point(user_snr)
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

