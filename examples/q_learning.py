"""The paper's online Q-learner (built-in policy ``rl``) rewritten as a plug-in, in numpy.

It draws the same random numbers in the same order as :class:`uavmaneuver.agents.online.OnlineQLearner`
(two uniforms per slot and seed: explore-or-not, then the tie-break), so run under the policy key
``"rl"`` it flies exactly the built-in learner's cells: a reference to start your own agent from.
"""

import numpy as np


class QLearning:
    """Epsilon-greedy Q-learning from a zero Q-table, one table per seed (paper eq. 6); epsilon
    decays as ``max(epsilon exp(-epsilon_decay_per_slot n), epsilon_min)``."""

    def __init__(self, n_cells, n_actions, rngs, alpha=0.3, gamma=0.9, epsilon=0.9,
                 epsilon_decay_per_slot=1e-3, epsilon_min=0.0, block_slots=256):
        self.q = np.zeros((len(rngs), n_cells, n_actions))  # (S, C, A)
        self.rngs, self.n_actions, self.block_slots = rngs, n_actions, block_slots
        self.alpha, self.gamma, self.epsilon, self.decay = alpha, gamma, epsilon, epsilon_decay_per_slot
        self.epsilon_min = epsilon_min  # exploration never falls below it (0: the paper's schedule)
        self.seeds = np.arange(len(rngs))
        self.slot, self.prev = 0, None

    def _draws(self):
        """This slot's two uniforms per seed and its epsilon, drawn and computed in blocks."""
        i = self.slot % self.block_slots
        if i == 0:
            self.block = np.stack([g.random((self.block_slots, 2)) for g in self.rngs], axis=1)  # (B, S, 2)
            slots = np.arange(self.slot, self.slot + self.block_slots, dtype=float)
            self.eps = np.maximum(self.epsilon * np.exp(-self.decay * slots), self.epsilon_min)
        return self.block[i, :, 0], self.block[i, :, 1], self.eps[i]

    def act(self, cells, rewards):
        explore_u, tie_u, eps = self._draws()
        if rewards is not None:  # Bellman update of the previous action with the reward it earned
            cells0, actions0 = self.prev
            best = self.q[self.seeds, cells].max(axis=1)
            q0 = self.q[self.seeds, cells0, actions0]
            self.q[self.seeds, cells0, actions0] = q0 + self.alpha * (rewards + self.gamma * best - q0)
        q = self.q[self.seeds, cells]  # (S, A), after the update (it matters when the UAV stayed put)
        ties = q == q.max(axis=1, keepdims=True)
        pick = (tie_u * ties.sum(axis=1)).astype(int)  # the pick-th of the tied greedy actions
        actions = np.argmax(np.cumsum(ties, axis=1) > pick[:, None], axis=1)
        explore = explore_u < eps  # explore: u / eps is uniform in [0, 1)
        actions[explore] = np.minimum((explore_u[explore] / eps * self.n_actions).astype(int), self.n_actions - 1)
        self.prev = cells, actions
        self.slot += 1
        return actions

    def final_tables(self):
        return self.q
