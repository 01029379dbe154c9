"""Tabular SARSA through the plug-in interface (:class:`uavmaneuver.agents.plugins.Agent`).

On-policy twin of the paper's Q-learner: the update bootstraps on the action actually chosen next,
``Q(s, a) += alpha (r + gamma Q(s', a') - Q(s, a))``, with epsilon-greedy exploration decaying as
``epsilon exp(-epsilon_decay_per_slot n)``. Defaults are the paper's learning parameters.
"""

import numpy as np


class Sarsa:
    """One zero-initialised Q-table per seed, all seeds updated at once."""

    def __init__(self, n_cells, n_actions, rngs, alpha=0.3, gamma=0.9, epsilon=0.9,
                 epsilon_decay_per_slot=1e-3, block_slots=256):
        self.q = np.zeros((len(rngs), n_cells, n_actions))  # (S, C, A)
        self.rngs, self.n_actions, self.block_slots = rngs, n_actions, block_slots
        self.alpha, self.gamma, self.epsilon, self.decay = alpha, gamma, epsilon, epsilon_decay_per_slot
        self.seeds = np.arange(len(rngs))
        self.slot, self.prev = 0, None

    def _uniforms(self):
        """Two uniforms per seed for this slot: explore-or-not, then the tie-break among greedy actions.
        Drawn in blocks, since one call per seed and slot would cost more than the learning."""
        i = self.slot % self.block_slots
        if i == 0:
            self.block = np.stack([g.random((self.block_slots, 2)) for g in self.rngs], axis=1)  # (B, S, 2)
        return self.block[i, :, 0], self.block[i, :, 1]

    def act(self, cells, rewards):
        explore_u, tie_u = self._uniforms()
        eps = self.epsilon * np.exp(-self.decay * self.slot)
        q = self.q[self.seeds, cells]  # (S, A)
        ties = q == q.max(axis=1, keepdims=True)
        pick = (tie_u * ties.sum(axis=1)).astype(int)  # uniform among the tied greedy actions
        greedy = np.argmax(np.cumsum(ties, axis=1) > pick[:, None], axis=1)
        actions, explore = greedy, explore_u < eps  # explore: u / eps is uniform in [0, 1)
        actions[explore] = np.minimum((explore_u[explore] / eps * self.n_actions).astype(int), self.n_actions - 1)
        if rewards is not None:  # SARSA: the target uses Q of the action just chosen
            cells0, actions0 = self.prev
            target = rewards + self.gamma * q[self.seeds, actions]
            self.q[self.seeds, cells0, actions0] += self.alpha * (target - self.q[self.seeds, cells0, actions0])
        self.prev = cells, actions
        self.slot += 1
        return actions

    def final_tables(self):
        return self.q
