"""Tabular Q-learning: the Bellman update by hand, the vectorised learner against the plain loop,
and the expert pre-training (value iteration against Q-learning episodes)."""

import math
from dataclasses import replace

import numpy as np
import pytest

from uavmaneuver.agents.learning import (
    QLearningParams,
    action_rewards,
    pretrain,
    pretrain_q_learning,
    pretrain_value_iteration,
)
from uavmaneuver.agents.online import OnlineQLearner
from uavmaneuver.agents.policies import simulate
from uavmaneuver.agents.reference import plain_online_q_learning
from uavmaneuver.core.streams import stream
from uavmaneuver.physics.channel import expert_rates
from uavmaneuver.physics.environment import Chunk, Environment
from uavmaneuver.physics.geometry import N_ACTIONS, Grid

HOVER, LEFT, RIGHT, FORWARD, BACKWARD = range(5)


# -- parameters ------------------------------------------------------------------

def test_default_parameters_are_the_papers():
    p = QLearningParams()
    assert (p.alpha, p.gamma, p.epsilon) == (0.3, 0.9, 0.9)
    assert p.offgrid_penalty > 0


@pytest.mark.parametrize("name, value, interval", [
    ("alpha", 1.5, r"\[0, 1\]"), ("gamma", -0.1, r"\[0, 1\)"), ("gamma", 1.0, r"\[0, 1\)"), ("epsilon", 2.0, r"\[0, 1\]"),
])
def test_parameters_out_of_range_raise(name, value, interval):
    with pytest.raises(ValueError, match=rf"learning\.{name} must be in {interval}, got {value}"):
        QLearningParams(**{name: value})


def test_negative_decay_or_penalty_raise():
    with pytest.raises(ValueError, match="epsilon_decay_per_slot"):
        QLearningParams(epsilon_decay_per_slot=-1.0)
    with pytest.raises(ValueError, match="offgrid_penalty"):
        QLearningParams(offgrid_penalty=-1.0)


def test_epsilon_decays_exponentially():
    p = QLearningParams(epsilon=0.8, epsilon_decay_per_slot=0.01)
    np.testing.assert_allclose(p.epsilon_at([0, 100, 250]), [0.8, 0.8 * math.exp(-1), 0.8 * math.exp(-2.5)])


def test_epsilon_stops_at_its_floor():
    """max(0.8 e^(-0.01 n), 0.2): the decay until 0.8 e^(-0.01 n) = 0.2 at n = 100 ln 4 = 138.6, then flat."""
    p = QLearningParams(epsilon=0.8, epsilon_decay_per_slot=0.01, epsilon_min=0.2)
    np.testing.assert_allclose(p.epsilon_at([0, 100, 138, 139, 250, 10_000]),
                               [0.8, 0.8 * math.exp(-1), 0.8 * math.exp(-1.38), 0.2, 0.2, 0.2])
    above = QLearningParams(epsilon=0.1, epsilon_min=0.3)  # a floor above the start: constant exploration
    np.testing.assert_array_equal(above.epsilon_at([0, 5000]), [0.3, 0.3])


def test_no_floor_is_the_decay_bit_for_bit():
    """epsilon_min = 0 (the default) changes no bit of the schedule, so no run moves."""
    slots = np.arange(20_000)
    p = QLearningParams(epsilon=0.9, epsilon_decay_per_slot=1e-3)
    assert p.epsilon_min == 0.0
    assert np.array_equal(p.epsilon_at(slots), 0.9 * np.exp(-1e-3 * slots.astype(float)))


def test_the_floor_is_in_the_section_only_when_set():
    """Runs without a floor keep the parameters their jobs and artifacts recorded before it existed."""
    keys = ["alpha", "gamma", "epsilon", "epsilon_decay_per_slot", "offgrid_penalty"]
    assert list(QLearningParams().section()) == keys
    assert QLearningParams(epsilon_min=0.05).section() == {**QLearningParams().section(), "epsilon_min": 0.05}
    assert QLearningParams(**QLearningParams(epsilon_min=0.05).section()) == QLearningParams(epsilon_min=0.05)
    with pytest.raises(ValueError, match=r"learning\.epsilon_min must be in \[0, 1\], got -0.1"):
        QLearningParams(epsilon_min=-0.1)


# -- the Bellman update by hand ------------------------------------------------------

def act(learner, t, cells, rates, u=None, epsilon=None):
    """Slot t of the compiled online loop with prescribed measured rates: a one-slot, one-user
    chunk whose mean SNR at each seed's cell makes log2(1 + SNR) exactly that rate (shadowing and
    fading are 1). `u` (2, S) and `epsilon` replace the slot's uniforms and epsilon if given."""
    cells = np.asarray(cells)
    n_seeds, n_cells = len(cells), learner.q.shape[1]
    mean_snr = np.zeros((1, 1, n_cells))
    mean_snr[0, 0, cells] = np.exp2(rates) - 1.0
    unit_gain = np.array([[0.0, 1.0, 0.0]] * 2)  # fading (1 + 0 z)^2 + (0 z)^2 = 1
    chunk = Chunk(t, mean_snr, np.ones((1, 1, n_cells), bool), np.zeros((1, 1, 3, n_seeds)),
                  np.ones((2, 1, 1, n_seeds)), unit_gain)
    learner.prepare(t, 1)
    if u is not None:
        learner.uniforms = np.asarray(u, float).reshape(1, 2, n_seeds)
    if epsilon is not None:
        learner.epsilon = np.array([epsilon])
    out = np.empty((1, n_seeds), np.float32), np.empty((1, n_seeds), np.int16), np.empty((1, n_seeds), np.int8)
    nxt = learner.run_chunk(chunk, cells, *out)
    np.testing.assert_allclose(out[0][0], rates, rtol=1e-6)  # the rate served is the one prescribed
    return nxt


def explore(*actions):
    """Uniforms that make each seed explore (with epsilon = 1) and take `actions`."""
    return [[(a + 0.5) / N_ACTIONS for a in actions], [0.5] * len(actions)]


def hand_learner(q0, params, n_seeds=2):
    grid = Grid(30.0, 3)  # cells 0..8, index iy * 3 + ix
    learner = OnlineQLearner(q0, params, grid.transitions())
    learner.start([stream(1, "hand", s) for s in range(n_seeds)])
    return learner


def test_q_update_matches_a_hand_computation():
    alpha, gamma, penalty = 0.5, 0.8, 10.0
    params = QLearningParams(alpha=alpha, gamma=gamma, epsilon=0.0, offgrid_penalty=penalty)
    q0 = np.arange(9 * 5, dtype=float).reshape(9, 5) % 7 - 3.0  # (9, 5), no ties within a row
    learner = hand_learner(q0, params)

    # slot 0: seed 0 in corner cell 0 tries to go left (off the grid), seed 1 in cell 4 goes forward
    nxt = act(learner, 0, np.array([0, 4]), np.array([1.0, 1.0]), u=explore(LEFT, FORWARD), epsilon=1.0)
    np.testing.assert_array_equal(nxt, [0, 7])  # the off-grid move keeps the UAV in place
    np.testing.assert_array_equal(learner.final_tables(), np.stack([q0, q0]))  # nothing learnt yet

    # slot 1: the rates measured at the cells reached reward the slot-0 actions
    r = np.array([2.0, 3.0])
    nxt = act(learner, 1, nxt, r)
    q = learner.final_tables()
    expect0 = q0[0, LEFT] + alpha * (r[0] - penalty + gamma * q0[0].max() - q0[0, LEFT])
    expect1 = q0[4, FORWARD] + alpha * (r[1] + 0.0 + gamma * q0[7].max() - q0[4, FORWARD])
    assert q[0, 0, LEFT] == pytest.approx(expect0, rel=1e-12)
    assert q[1, 4, FORWARD] == pytest.approx(expect1, rel=1e-12)
    changed = np.argwhere(q != np.stack([q0, q0]))
    np.testing.assert_array_equal(changed, [[0, 0, LEFT], [1, 4, FORWARD]])

    # slot 1 was greedy on the updated tables
    greedy0, greedy1 = q[0, 0].argmax(), q[1, 7].argmax()
    grid_next = Grid(30.0, 3).transitions()[0]
    np.testing.assert_array_equal(nxt, [grid_next[0, greedy0], grid_next[7, greedy1]])

    # slot 2: the greedy slot-1 actions get their update in turn
    r2 = np.array([-1.0, 0.5])
    before = q.copy()
    act(learner, 2, nxt, r2)
    q = learner.final_tables()
    off = Grid(30.0, 3).transitions()[1]
    for s, (cell, a, reward) in enumerate([(0, greedy0, r2[0]), (7, greedy1, r2[1])]):
        target = reward - penalty * off[cell, a] + gamma * before[s, nxt[s]].max()
        assert q[s, cell, a] == pytest.approx(before[s, cell, a] + alpha * (target - before[s, cell, a]), rel=1e-12)


def test_hover_update_is_seen_by_the_next_greedy_choice():
    """After hovering, the entry updated is in the row the UAV acts from next."""
    params = QLearningParams(alpha=0.5, gamma=0.8, epsilon=0.0)
    q0 = np.zeros((9, 5))
    q0[4, RIGHT] = 1.0
    learner = hand_learner(q0, params, n_seeds=1)
    assert act(learner, 0, np.array([4]), np.array([0.0]), u=explore(HOVER), epsilon=1.0)[0] == 4
    nxt = act(learner, 1, np.array([4]), np.array([10.0]))
    # Q(4, hover) = 0 + 0.5 (10 + 0.8 * max_a Q(4, a) - 0), the max taken before the update
    assert learner.final_tables()[0, 4, HOVER] == pytest.approx(0.5 * (10.0 + 0.8 * 1.0), rel=1e-12)
    assert nxt[0] == 4  # hover (5.4) now beats right (1.0)


def test_greedy_ties_are_broken_by_the_tie_break_draws():
    params = QLearningParams(epsilon=0.0)
    q0 = np.zeros((9, 5))
    q0[4] = [1.0, 5.0, 5.0, 0.0, 5.0]  # left, right and backward tie
    learner = hand_learner(q0, params, n_seeds=3)
    u = [[0.5] * 3, [0.1, 0.5, 0.9]]  # floor(u * 3) -> the 0th, 1st, 2nd tied action
    nxt = act(learner, 0, np.array([4, 4, 4]), np.zeros(3), u=u)
    np.testing.assert_array_equal(nxt, [3, 5, 1])  # left: cell 3, right: cell 5, backward: cell 1


def test_ties_are_broken_uniformly():
    params = QLearningParams(epsilon=0.0)
    q0 = np.zeros((9, 5))
    q0[4] = [1.0, 5.0, 5.0, 0.0, 5.0]
    learner = hand_learner(q0, params, n_seeds=6000)
    nxt = act(learner, 0, np.full(6000, 4), np.zeros(6000))
    counts = np.array([np.sum(nxt == c) for c in (3, 5, 1)])
    assert counts.sum() == 6000 and np.all(np.abs(counts / 6000 - 1 / 3) < 0.03)


def test_exploration_follows_epsilon():
    """From a row whose greedy action is hover: explore w.p. epsilon, then any action uniformly."""
    q0 = np.zeros((9, 5))
    q0[4, HOVER] = 1.0
    n = 20_000
    learner = hand_learner(q0, QLearningParams(epsilon=0.5, epsilon_decay_per_slot=0.0), n_seeds=n)
    nxt = act(learner, 0, np.full(n, 4), np.zeros(n))
    share = np.array([np.mean(nxt == c) for c in (4, 3, 5, 7, 1)])  # hover, left, right, forward, backward
    np.testing.assert_allclose(share, [0.5 + 0.1, 0.1, 0.1, 0.1, 0.1], atol=0.012)
    decaying = hand_learner(q0, QLearningParams(epsilon=0.9, epsilon_decay_per_slot=0.01), n_seeds=5000)
    nxt = act(decaying, 1000, np.full(5000, 4), np.zeros(5000))  # epsilon = 0.9 e^-10 = 4e-5
    assert np.sum(nxt != 4) <= 3
    floored = hand_learner(q0, QLearningParams(epsilon=0.9, epsilon_decay_per_slot=0.01, epsilon_min=0.25), n_seeds=n)
    nxt = act(floored, 1000, np.full(n, 4), np.zeros(n))  # the decayed 4e-5 is below the floor: 0.25
    share = np.array([np.mean(nxt == c) for c in (4, 3, 5, 7, 1)])
    np.testing.assert_allclose(share, [0.75 + 0.05, 0.05, 0.05, 0.05, 0.05], atol=0.012)


# -- vectorised learner against the plain loop ------------------------------------------

SEEDS = [0, 1, 2, 5]


@pytest.fixture(scope="module")
def env(scenario, channel, root_seed, scenario_name):
    return Environment(scenario, channel, SEEDS, root_seed, scenario_name, chunk_slots=128)


def enhanced_q0(scenario, channel, expert, params):
    q0, _ = pretrain(scenario, channel, expert, params, "value_iteration", {}, None)
    return q0


@pytest.mark.parametrize("init, epsilon_min", [("zero", 0.0), ("pretrained", 0.0), ("zero", 0.2), ("pretrained", 0.2)])
def test_vectorised_learner_equals_the_plain_loop(env, scenario, channel, plos_expert, params, root_seed,
                                                  scenario_name, init, epsilon_min):
    q0 = np.zeros((scenario.grid.n_cells, N_ACTIONS)) if init == "zero" else enhanced_q0(scenario, channel, plos_expert, params)
    if epsilon_min:  # the same flights with an exploration floor, which must change them
        unfloored = simulate(OnlineQLearner(q0, params, scenario.grid.transitions()), env, "rl")["cell"]
        params = replace(params, epsilon_min=epsilon_min)
    learner = OnlineQLearner(q0, params, scenario.grid.transitions())
    out = simulate(learner, env, "rl")
    rate, cell = plain_online_q_learning(scenario, channel, SEEDS, root_seed, scenario_name, q0, params, "rl")
    assert out["rate"].shape == rate.shape == (len(SEEDS), scenario.n_slots)
    np.testing.assert_array_equal(out["cell"], cell)
    np.testing.assert_allclose(out["rate"], rate, rtol=1e-6)
    assert len(np.unique(cell)) > 5  # the UAV actually moves around
    # a different policy key is a different exploration stream: the loop is not trivially equal
    _, other = plain_online_q_learning(scenario, channel, SEEDS, root_seed, scenario_name, q0, params, "other")
    assert not np.array_equal(other, cell)
    if epsilon_min:
        assert not np.array_equal(unfloored, cell)


def test_plain_loop_horizon_argument_gives_a_prefix(scenario, channel, params, root_seed, scenario_name):
    q0 = np.zeros((scenario.grid.n_cells, N_ACTIONS))
    args = (scenario, channel, [3, 4], root_seed, scenario_name, q0, params, "rl")
    full_rate, full_cell = plain_online_q_learning(*args)
    rate, cell = plain_online_q_learning(*args, n_slots=150)
    np.testing.assert_array_equal(cell, full_cell[:, :150])
    np.testing.assert_array_equal(rate, full_rate[:, :150])


# -- expert rewards and pre-training ----------------------------------------------------------

def test_expert_rates_match_a_loop(scenario, channel, plos_expert):
    got = expert_rates(scenario, channel.snr_scale, plos_expert, [0, 17])
    assert got.shape == (2, 36)
    for i, n in enumerate([0, 17]):
        for c, (cx, cy) in enumerate(scenario.grid.centres):
            snr = 0.0
            for ux, uy in scenario.users_xy[n]:
                horizontal = math.hypot(ux - cx, uy - cy)
                d = math.hypot(horizontal, scenario.uav_height_m)
                theta = math.degrees(math.asin(scenario.uav_height_m / d))
                p = 1 / (1 + 10.0 * math.exp(-0.6 * (theta - 10.0)))
                snr += 10**10.3 * (p + 0.1 * (1 - p)) * 1e-3 * d**-2.3
            assert got[i, c] == pytest.approx(math.log2(1 + snr), rel=1e-12)


def test_action_rewards_hand_values():
    grid = Grid(30.0, 3)
    rates = np.arange(9, dtype=float)
    r = action_rewards(rates, grid.transitions(), 10.0)
    # cell 0 (corner): hover 0, left off (0 - 10), right -> 1, forward -> 3, backward off
    np.testing.assert_array_equal(r[0], [0.0, -10.0, 1.0, 3.0, -10.0])
    np.testing.assert_array_equal(r[4], [4.0, 3.0, 5.0, 7.0, 1.0])


def test_value_iteration_on_a_single_cell_by_hand():
    grid = Grid(10.0, 1)  # every move but hover leaves the grid
    gamma, rate, penalty = 0.9, 2.0, 10.0
    rewards = action_rewards(np.array([rate]), grid.transitions(), penalty)
    q, _ = pretrain_value_iteration(rewards, grid.transitions(), gamma, tolerance=1e-12)
    v = rate / (1 - gamma)
    np.testing.assert_allclose(q[0], [v] + [rate - penalty + gamma * v] * 4, rtol=1e-10)


@pytest.fixture(scope="module")
def expert_problem(scenario, channel, plos_expert, params):
    transitions = scenario.grid.transitions()
    rates = expert_rates(scenario, channel.snr_scale, plos_expert, [0])[0]
    return action_rewards(rates, transitions, params.offgrid_penalty), transitions


def test_value_iteration_satisfies_bellman_optimality(expert_problem, params):
    rewards, transitions = expert_problem
    q, iterations = pretrain_value_iteration(rewards, transitions, params.gamma)
    assert iterations > 10
    residual = rewards + params.gamma * q.max(axis=1)[transitions[0]] - q
    assert np.max(np.abs(residual)) < 1e-8
    # with a positive penalty an off-grid action is worse than hovering at the same cell
    off = transitions[1]
    assert np.all(q[off] < np.broadcast_to(q[:, :1], q.shape)[off])
    assert q.max() == pytest.approx(rewards.max() / (1 - params.gamma), rel=0.05)


def test_q_learning_pretraining_converges_to_value_iteration(expert_problem, params, scenario):
    rewards, transitions = expert_problem
    q_vi, _ = pretrain_value_iteration(rewards, transitions, params.gamma)
    q_ql, episodes = pretrain_q_learning(rewards, transitions, params, scenario.start_cell,
                                         np.random.default_rng(0), episode_slots=100, tolerance=1e-8)
    assert episodes > 20
    assert np.max(np.abs(q_ql - q_vi)) < 1e-6 * np.max(np.abs(q_vi))
    np.testing.assert_array_equal(q_ql.argmax(axis=1), q_vi.argmax(axis=1))


def test_q_learning_pretraining_that_cannot_converge_raises(expert_problem, params, scenario):
    rewards, transitions = expert_problem
    with pytest.raises(RuntimeError, match="tolerance"):
        pretrain_q_learning(rewards, transitions, params, scenario.start_cell, np.random.default_rng(0),
                            episode_slots=10, tolerance=1e-12, max_episodes=40)


def test_pretrain_methods_agree_and_unknown_method_raises(scenario, channel, plos_expert, params):
    q_vi, info_vi = pretrain(scenario, channel, plos_expert, params, "value_iteration", {}, None)
    q_ql, info_ql = pretrain(scenario, channel, plos_expert, params, "q_learning",
                             {"episode_slots": 100, "tolerance": 1e-8}, np.random.default_rng(1))
    assert info_vi["method"] == "value_iteration" and info_ql["method"] == "q_learning"
    assert np.max(np.abs(q_ql - q_vi)) < 1e-6 * np.max(np.abs(q_vi))
    with pytest.raises(ValueError, match=r"pretrain\.method must be one of \('q_learning', 'value_iteration'\), got 'sarsa'"):
        pretrain(scenario, channel, plos_expert, params, "sarsa", {}, None)
