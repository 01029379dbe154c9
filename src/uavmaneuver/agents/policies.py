"""Every maneuver policy behind one interface, and the loop that runs one for a batch of seeds.

A policy answers, slot by slot, where the UAV goes next given where it is and the rate it just
measured; `simulate` feeds it the true channel and records what the figures need.
"""

import numpy as np

from ..core.streams import stream
from ..names import (  # noqa: F401 (interface)
    FAIR_LEARNERS, FAIR_POLICIES, LEARNERS, NETWORK_LEARNERS, POLICIES, REFERENCES,
)
from ..physics.channel import expert_rates
from ..physics.environment import Environment
from ..physics.geometry import Grid
from ..physics.maneuvers import state_transitions
from .oracle import best_static_cell, plan_oracle


def check_policy(name):
    if name not in POLICIES + FAIR_POLICIES + NETWORK_LEARNERS:
        raise ValueError(f"unknown policy {name!r}; allowed: {', '.join(POLICIES + FAIR_POLICIES + NETWORK_LEARNERS)}")
    return name


def toward_table(grid: Grid, n_levels=1, maneuvers="four", block=64):
    """Action that brings the UAV closest to each target state, shape (S, S) int8 with S = L * C
    states (cell, level), level-major (with one level, the cells); hover wins ties.

    Closest in the integer coordinates (ix, iy, level): cells along x and y, levels along the
    altitude, the squared distance exact in integers. Targets are taken `block` at a time, so
    the (S, A, block) temporary stays small whatever the states and moves (a table of every
    (state, action, target) of ``full`` at three levels of 400 cells would take 300 MiB).
    """
    nxt, _ = state_transitions(grid, n_levels, maneuvers)
    states = np.arange(nxt.shape[0])
    cell, level = states % grid.n_cells, states // grid.n_cells
    coords = np.stack([cell % grid.n, cell // grid.n, level])  # (3, S)
    moved = coords[:, nxt][..., None]  # (3, S, A, 1)
    toward = np.empty((len(states), len(states)), dtype=np.int8)
    for lo in range(0, len(states), block):
        target = coords[:, None, None, lo:lo + block]  # (3, 1, 1, B)
        dist2 = ((moved - target) ** 2).sum(axis=0)  # (S, A, B)
        toward[:, lo:lo + block] = dist2.argmin(axis=1)  # argmin keeps the first minimum: hover is action 0
    return toward


class SlotPolicy:
    """A policy that decides slot by slot in numpy (cheap enough: no learning state)."""

    def run_chunk(self, chunk, cells, rate_out, cell_out, los_out):
        for t in range(chunk.n_slots):
            rate_out[t], los_out[t] = chunk.measure(t, cells)
            cell_out[t] = cells
            cells = self.act(t, cells, rate_out[t])
        return cells


def path_snr(chunk, path):
    """Every user's received SNR (T, K, S) and LoS flag (T, K, S) in every slot of `chunk`, with
    the UAV of seed s at cell ``path[t, s]`` in slot t."""
    slots = np.arange(path.shape[0])[:, None, None]
    users = np.arange(chunk.los.shape[1])[None, :, None]
    cells = path[:, None, :]
    los = chunk.los[slots, users, cells]  # (T, K, S)
    return chunk.mean_snr[slots, users, cells] * np.where(los, chunk.factors[1], chunk.factors[0]), los


def measure_path(chunk, path):
    """:meth:`~uavmaneuver.physics.environment.Chunk.measure` of every slot of `chunk` at once, with the
    UAV of seed s at cell ``path[t, s]`` in slot t: rates (T, S) and users in LoS (T, S).

    The same operations on the same numbers in the same order (the sum over users runs along an
    axis that is not the last, as in ``measure``), so the results are equal bit for bit.
    """
    snr, los = path_snr(chunk, path)
    return np.log2(1.0 + snr.sum(axis=1)), los.sum(axis=1)


class OpenLoopPolicy(SlotPolicy):
    """A slot policy whose moves never depend on the rates it measures.

    It flies a chunk's whole path first and measures every slot of it in one vectorised
    expression (:func:`measure_path`) rather than slot by slot: the same records, several times
    faster, since the slot loop is left with nothing but a table look-up per slot.
    """

    def run_chunk(self, chunk, cells, rate_out, cell_out, los_out):
        path, cells = self.fly(cells, chunk.n_slots)
        rate_out[:], los_out[:] = measure_path(chunk, path)
        cell_out[:] = path
        return cells

    def fly(self, cells, n_slots):
        """Cells (T, S) of the next `n_slots` slots from `cells` (S,), and the cells after them."""
        path = np.empty((n_slots, len(cells)), dtype=np.intp)
        for t in range(n_slots):
            path[t] = cells
            cells = self.act(t, cells, None)
        return path, cells


class DeterministicPolicy(OpenLoopPolicy):
    """An open-loop policy without randomness: seeds that start in the same cell fly the same path,
    so each distinct start is flown once, in scalar steps (numpy calls on a few seeds would cost
    more in dispatch than the look-ups themselves)."""

    def fly(self, cells, n_slots):
        starts, seed_start = np.unique(cells, return_inverse=True)
        paths, ends = np.empty((n_slots, len(starts)), dtype=np.intp), np.empty_like(starts)
        for j, cell in enumerate(starts.tolist()):
            for t in range(n_slots):
                paths[t, j] = cell
                cell = int(self.act(t, cell, None))
            ends[j] = cell
        return paths[:, seed_start], ends[seed_start]


class TargetFollower(DeterministicPolicy):
    """Flies toward a per-slot target state (the heuristic, and static_best with a fixed target),
    one move per slot, over the states (cell, level) and moves of `scenario`."""

    def __init__(self, scenario, targets):
        self.targets = np.asarray(targets, dtype=np.intp)  # (N,)
        self.next_cell = scenario.transitions()[0]
        self.toward = toward_table(scenario.grid, len(scenario.altitudes_m), scenario.maneuvers)

    def start(self, rngs):
        pass

    def prepare(self, slot0, n_slots):
        self.slot0 = slot0

    def act(self, t, cells, rates):
        target = self.targets[self.slot0 + t]
        return self.next_cell[cells, self.toward[cells, target]]


class Heuristic(TargetFollower):
    """Paper Section IV: each slot, maximise the probabilistic-LoS sum rate over the grid (P2.n)
    for the current user positions, then take the action that moves toward that cell; with
    several altitude levels the maximum is over cells and levels, each level's model at its own
    altitude (:func:`~uavmaneuver.physics.channel.expert_rates`).

    The targets are computed `chunk_slots` slots at a time; they do not depend on the chunk size,
    and small chunks keep the temporaries in the processor's cache (on a headline city, 16 slots
    took four fifths of the CPU time of 64; 8 and 4 took more again).
    """

    def __init__(self, scenario, snr_scale, expert, chunk_slots=16):
        targets = np.concatenate([
            expert_rates(scenario, snr_scale, expert, np.arange(lo, min(lo + chunk_slots, scenario.n_slots))).argmax(axis=1)
            for lo in range(0, scenario.n_slots, chunk_slots)
        ])
        super().__init__(scenario, targets)


class StaticBest(TargetFollower):
    """Reference: fly to the state (cell, level) with the best expected total rate in hindsight,
    then hover."""

    def __init__(self, scenario, expected):
        super().__init__(scenario, np.full(scenario.n_slots, best_static_cell(expected)))


class Oracle(DeterministicPolicy):
    """Reference: the clairvoyant DP plan on expected rates (see :mod:`uavmaneuver.agents.oracle`)."""

    def __init__(self, scenario, expected):
        self.transitions = scenario.transitions()
        self.plan, _ = plan_oracle(expected, self.transitions)

    def start(self, rngs):
        pass

    def prepare(self, slot0, n_slots):
        self.slot0 = slot0

    def act(self, t, cells, rates):
        return self.transitions[0][cells, self.plan[self.slot0 + t, cells]]


class RandomWalk(OpenLoopPolicy):
    """Reference: a uniformly random action of the maneuver set every slot (moves off the grid or
    the levels keep it in place)."""

    def __init__(self, scenario):
        self.next_cell = scenario.transitions()[0]

    def start(self, rngs):
        self.rngs = rngs

    def prepare(self, slot0, n_slots):
        self.actions = np.stack([g.integers(0, self.next_cell.shape[1], n_slots) for g in self.rngs], axis=1)

    def act(self, t, cells, rates):
        return self.next_cell[cells, self.actions[t]]


def make_policy(name, scenario, channel, *, params=None, q0=None, expert=None, expected=None, episode_slots=None):
    """Build policy `name`; learners need `params` (:class:`~uavmaneuver.agents.learning.QLearningParams`
    or the equivalent dict) and `q0`, the heuristic an `expert`, the clairvoyant references the
    `expected` rate table (N, S) over the scenario's states (the fair oracle: the expected
    symmetric rate's). Every design flies the scenario's states (cell, level) with its maneuver
    set (:meth:`~uavmaneuver.physics.scenario.Scenario.transitions`); `q0` is (S, A). The fair
    learners are the same learner rewarded with the symmetric rate. The Q-network learners need
    `params` too, and ``enhanced_dqn`` its `expert` and the pre-training's `episode_slots`
    (:func:`~uavmaneuver.agents.dqn.network_learner`)."""
    check_policy(name)
    if name in NETWORK_LEARNERS:
        from .dqn import network_learner  # only the Q-network's jobs load it

        return network_learner(name, scenario, channel, params, expert, episode_slots)
    if name in LEARNERS + FAIR_LEARNERS:
        if q0 is None or params is None:
            raise ValueError(f"policy {name!r} needs params and an initial Q-table q0")
        from .learning import QLearningParams
        from .online import OnlineQLearner  # compiled: only the learners' jobs load it

        if not isinstance(params, QLearningParams):
            params = QLearningParams(**params)  # the ``learning`` config section
        reward = "symmetric_rate" if name in FAIR_LEARNERS else "sum_rate"
        return OnlineQLearner(q0, params, scenario.transitions(), reward)
    if name == "heuristic":
        if expert is None:
            raise ValueError("policy 'heuristic' needs the expert model it assumes")
        return Heuristic(scenario, channel.snr_scale, expert)
    if name == "random":
        return RandomWalk(scenario)
    if expected is None:
        raise ValueError(f"policy {name!r} needs the expected-rate table")
    return StaticBest(scenario, expected) if name == "static_best" else Oracle(scenario, expected)


def simulate(policy, env: Environment, policy_key, progress=None):
    """Run `policy` on every seed of `env`; returns per-seed, per-slot records.

    Parameters
    ----------
    policy : object with start(rngs), prepare(slot0, n_slots), run_chunk(chunk, cells, rate_out, cell_out, los_out)
    env : Environment
    policy_key : str
        Names the policy's own random stream (with the scenario and seed).
    progress : callable(slots_done, n_slots), optional

    Returns
    -------
    dict with ``rate`` (S, N) float32 bps/Hz, ``cell`` (S, N) int16 (the UAV's state, level * C +
    cell; with one level its cell), ``los_users`` (S, N) int8
    """
    sc = env.scenario
    n_seeds, n_slots = len(env.seeds), sc.n_slots
    rngs = [stream(env.root_seed, env.scenario_name, policy_key, int(s)) for s in env.seeds]
    policy.start(rngs)
    rate = np.empty((n_slots, n_seeds), dtype=np.float32)
    cell = np.empty((n_slots, n_seeds), dtype=np.int16)
    los_users = np.empty((n_slots, n_seeds), dtype=np.int8)
    cells = np.full(n_seeds, sc.start_cell, dtype=np.intp)
    for chunk in env.chunks():
        policy.prepare(chunk.slot0, chunk.n_slots)
        window = slice(chunk.slot0, chunk.slot0 + chunk.n_slots)
        cells = policy.run_chunk(chunk, cells, rate[window], cell[window], los_users[window])
        if progress is not None:
            progress(chunk.slot0 + chunk.n_slots, n_slots)
    return {"rate": rate.T.copy(), "cell": cell.T.copy(), "los_users": los_users.T.copy()}
