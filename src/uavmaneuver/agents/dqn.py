"""The Q-network learners ``dqn`` and ``enhanced_dqn``: online deep Q-learning within the flight,
for S independent seeds at once.

The tabular learner (:mod:`uavmaneuver.agents.online`) keeps one value per (state, move); with
the 27 moves of ``full`` at several levels the table grows with both, and the paper's closing
remark conjectures that a deep Q-network is then needed. This learner flies the same slots as
the tabular one: in slot n it measures the sum rate at the UAV's state (the CSI every design
gets), stores the previous move's transition with that reward (less ``learning.offgrid_penalty``
for a move off the grid or the levels), takes one minibatch gradient step and picks the next
move epsilon-greedily with the tabular schedule (:meth:`~uavmaneuver.agents.learning.QLearningParams.epsilon_at`).
Its inputs, network, target, loss, optimiser, replay and target period are the registered ones
(docs/preregistration.md, "The paper's extension"; :class:`~uavmaneuver.agents.qnetwork.NetworkParams`).

Random numbers: seed s's generator (the stream named by the design, the scenario or city and the
seed, as every design's) draws the initial weights, then the pre-training's numbers
(``enhanced_dqn`` only), then per slot one uniform for the exploration and 32 for the minibatch;
nothing else, and nothing depends on the other seeds, the batch or the chunking.
"""

import numpy as np

from ..physics.channel import expert_rates
from .learning import QLearningParams, action_rewards
from .qnetwork import Adam, NetworkParams, forward, he_uniform, layer_sizes, td_loss_grad, td_targets

#: Uniforms each slot draws per seed: the exploration's, then the minibatch's.
_EXPLORE = 1
#: The network's numbers (weights, inputs, rewards in the buffer): float32 steps take about half
#: the CPU time of float64 ones (benchmarks/bench_dqn.py), and a Q-network needs no more.
DTYPE = np.float32


class ReplayBuffer:
    """The last `capacity` transitions (x, a, r, x') of S seeds, stored in a ring.

    Every seed adds one transition per slot, so all share the fill level and the write position.
    Inputs x, x' (S, capacity, F), actions (S, capacity) int, rewards (S, capacity) in bps/Hz,
    stored as `dtype`.
    """

    def __init__(self, n_seeds, capacity, n_inputs, dtype=np.float64):
        self.x = np.zeros((n_seeds, capacity, n_inputs), dtype)
        self.next_x = np.zeros_like(self.x)
        self.actions = np.zeros((n_seeds, capacity), dtype=np.intp)
        self.rewards = np.zeros((n_seeds, capacity), dtype)
        self.capacity, self.size, self.position = int(capacity), 0, 0

    def add(self, x, actions, rewards, next_x):
        """Store one transition per seed: x, next_x (S, F), actions (S,), rewards (S,); the
        oldest is overwritten once the buffer is full."""
        j = self.position
        self.x[:, j], self.actions[:, j], self.rewards[:, j], self.next_x[:, j] = x, actions, rewards, next_x
        self.position = (j + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)

    def indices(self, uniforms):
        """Positions (S, B) drawn uniformly among the stored transitions, from uniforms (S, B) in [0, 1)."""
        return np.minimum((uniforms * self.size).astype(np.intp), self.size - 1)

    def sample(self, uniforms):
        """The minibatch at :meth:`indices`: x, next_x (S, B, F), actions and rewards (S, B)
        (gathered by flat position along the seeds' rows: ``take`` is about twice as fast as
        indexing by (row, position) pairs, with the same values)."""
        idx = self.indices(uniforms)
        n_seeds, batch = idx.shape
        flat = (np.arange(n_seeds)[:, None] * self.capacity + idx).ravel()
        f = self.x.shape[2]
        gather = lambda a: a.reshape(n_seeds * self.capacity, -1).take(flat, axis=0)  # noqa: E731
        return (gather(self.x).reshape(n_seeds, batch, f), gather(self.actions).reshape(n_seeds, batch),
                gather(self.rewards).reshape(n_seeds, batch), gather(self.next_x).reshape(n_seeds, batch, f))


class Features:
    """The network's inputs (docs/preregistration.md): the UAV's x and y and every user's x and y
    divided by half the area's side, the level mapped to [-1, 1] (0 with one level) and slot n
    of N as ``2 n / N - 1``; F = 2 K + 4 numbers per input."""

    def __init__(self, scenario):
        half = scenario.grid.area_m / 2
        cell, level = scenario.space.cell_level(np.arange(scenario.n_states))
        n_levels = len(scenario.altitudes_m)
        lev = 2.0 * level / (n_levels - 1) - 1.0 if n_levels > 1 else np.zeros(len(level))
        self.uav = np.column_stack([scenario.grid.centres[cell] / half, lev])  # (L * C, 3)
        self.users = scenario.users_xy.reshape(scenario.n_slots, -1) / half  # (N, 2 K)
        self.n_slots = scenario.n_slots
        self.n_inputs = self.uav.shape[1] + self.users.shape[1] + 1

    def __call__(self, states, slot, users_slot=None):
        """Inputs (S, F), float32, of states (S,) at slot `slot`, with the users where they are in slot
        `users_slot` (default `slot`; the pre-training keeps them at slot 0)."""
        users = self.users[slot if users_slot is None else users_slot]
        out = np.empty((len(states), self.n_inputs), DTYPE)
        out[:, :2], out[:, 2:-2], out[:, -2] = self.uav[states, :2], users, self.uav[states, 2]
        out[:, -1] = 2.0 * slot / self.n_slots - 1.0
        return out


class QNetworkLearner:
    """Online deep Q-learning for S seeds at once (one network, target network, Adam and replay
    buffer per seed); the simulate loop's policy interface (start, prepare, run_chunk).

    Parameters
    ----------
    scenario : Scenario
    params : QLearningParams
        The tabular learners' discount, epsilon schedule and off-grid penalty.
    net : NetworkParams, optional
        The registered settings by default.
    pretrain_rates : ndarray, shape (L * C,), optional
        The expert's expected sum rates (bps/Hz) at the users' initial positions: ``enhanced_dqn``
        first trains on them (:meth:`pretrain`); None (``dqn``) starts from the initial weights.
    episode_slots : int
        Slots per pre-training episode (``pretrain.episode_slots``).
    """

    def __init__(self, scenario, params, net=None, pretrain_rates=None, episode_slots=400):
        self.params, self.net = params, net or NetworkParams()
        self.next_state, self.off = scenario.transitions()  # (L * C, A)
        self.penalty = -params.offgrid_penalty * self.off
        self.start_state = scenario.start_cell
        self.features = Features(scenario)
        self.sizes = layer_sizes(self.features.n_inputs, self.next_state.shape[1], self.net.hidden)
        self.pretrain_rates, self.episode_slots = pretrain_rates, int(episode_slots)

    def start(self, rngs):
        """Draw every seed's initial weights (and pre-train them, with an expert), and empty the buffer."""
        self.rngs = rngs
        self.online = he_uniform(rngs, self.sizes, DTYPE)
        if self.pretrain_rates is not None:
            self.pretrain()
        self._reset(len(rngs))
        self.prev = None  # (inputs (S, F), actions (S,), penalties (S,)) of the previous slot

    def _reset(self, n_seeds):
        """A fresh optimiser, an empty buffer and a target network equal to the online one."""
        net = self.net
        self.target = self.online.copy()
        self.adam = Adam(self.online.shape, net.step, net.beta1, net.beta2, net.adam_epsilon, DTYPE)
        self.buffer = ReplayBuffer(n_seeds, net.replay, self.features.n_inputs, DTYPE)

    def learn(self, slot, uniforms):
        """The slot's training: the target network copied every ``target_period`` slots (slot 0
        included), then one minibatch step once the buffer holds a minibatch; `uniforms` (S, B)."""
        if slot % self.net.target_period == 0:
            self.target[:] = self.online
        if self.buffer.size < self.net.batch:
            return
        x, actions, rewards, next_x = self.buffer.sample(uniforms)
        targets = td_targets(self.target, self.sizes, rewards, next_x, self.params.gamma, self.net.reward_scale)
        _, grad = td_loss_grad(self.online, self.sizes, x, actions, targets, self.net.huber_delta)
        self.adam.update(self.online, grad)

    def pretrain(self):
        """``enhanced_dqn``'s training before the flight (docs/preregistration.md): episodes of
        uniformly random moves from the start state, rewarded by the expert's rates at the users'
        initial positions (:func:`~uavmaneuver.agents.learning.action_rewards`, as the tabular
        pre-training), the users kept at their slot-0 positions and the slot input counting the
        episode's slots; one step per slot with the flight's replay, optimiser and target period."""
        n_seeds, n_actions = len(self.rngs), self.next_state.shape[1]
        rewards = action_rewards(self.pretrain_rates, (self.next_state, self.off), self.params.offgrid_penalty)
        self._reset(n_seeds)
        slot = 0
        for _ in range(self.net.pretrain_episodes):
            draws = np.stack([g.random((self.episode_slots, 1 + self.net.batch)) for g in self.rngs], axis=1)
            states = np.full(n_seeds, self.start_state, dtype=np.intp)
            x = self.features(states, 0, 0)
            for n in range(self.episode_slots):
                actions = np.minimum((draws[n, :, 0] * n_actions).astype(np.intp), n_actions - 1)
                nxt = self.next_state[states, actions]
                next_x = self.features(nxt, n + 1, 0)  # the next slot's inputs, computed once
                self.buffer.add(x, actions, rewards[states, actions], next_x)
                self.learn(slot, draws[n, :, 1:])
                states, x, slot = nxt, next_x, slot + 1

    def prepare(self, slot0, n_slots):
        """This chunk's uniforms (T, S, 1 + B), each seed's from its own generator, and epsilons (T,)."""
        self.uniforms = np.stack([g.random((n_slots, _EXPLORE + self.net.batch)) for g in self.rngs], axis=1)
        self.epsilon = self.params.epsilon_at(np.arange(slot0, slot0 + n_slots))
        self.slot0 = slot0

    def act(self, x, uniforms, epsilon):
        """Epsilon-greedy moves (S,) at inputs `x` (S, F): with probability epsilon a uniform
        move (``u / epsilon`` rescaled to the moves), else the network's greedy one."""
        n_actions = self.next_state.shape[1]
        greedy = forward(self.online, self.sizes, x[:, None, :])[0][:, 0].argmax(axis=1)
        explore = uniforms < epsilon
        scaled = np.minimum((uniforms / max(epsilon, 1e-300) * n_actions).astype(np.intp), n_actions - 1)
        return np.where(explore, scaled, greedy)

    def run_chunk(self, chunk, cells, rate_out, cell_out, los_out):
        """Serve every slot of `chunk`; fills rate_out, cell_out, los_out (T, S); returns the next states."""
        states = np.asarray(cells, dtype=np.intp)
        for t in range(chunk.n_slots):
            slot = self.slot0 + t
            rate, los_out[t] = chunk.measure(t, states)
            rate_out[t], cell_out[t] = rate, states
            x = self.features(states, slot)
            if self.prev is not None:  # the previous move's reward: the rate measured where it led
                px, pa, pp = self.prev
                self.buffer.add(px, pa, rate + pp, x)
            u = self.uniforms[t]
            self.learn(slot, u[:, _EXPLORE:])
            actions = self.act(x, u[:, 0], self.epsilon[t])
            self.prev = (x, actions, self.penalty[states, actions])
            states = self.next_state[states, actions]
        return states


def network_learner(name, scenario, channel, params, expert=None, episode_slots=None):
    """The learner of design `name`: ``dqn`` from He-uniform weights, or ``enhanced_dqn``
    pre-trained on `expert`'s expected sum rates at the users' initial positions (the tabular
    pre-training's model, :func:`~uavmaneuver.physics.channel.expert_rates` at slot 0) for
    episodes of `episode_slots` slots. `params` is a QLearningParams or the ``learning`` section."""
    if params is None:
        raise ValueError(f"policy {name!r} needs the learning params")
    params = params if isinstance(params, QLearningParams) else QLearningParams(**params)
    if name == "dqn":
        return QNetworkLearner(scenario, params)
    if expert is None or episode_slots is None:
        raise ValueError(f"policy {name!r} needs its expert and pretrain.episode_slots")
    rates = expert_rates(scenario, channel.snr_scale, expert, [0], "sum_rate")[0]
    return QNetworkLearner(scenario, params, pretrain_rates=rates, episode_slots=episode_slots)
