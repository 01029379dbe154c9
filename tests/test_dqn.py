"""The Q-network learner's flight: its replay buffer, inputs, independence of batch and chunking,
and that it learns (online on a tiny scene where one state's rate dominates, and offline from an
expert's rates)."""

import numpy as np
from uavmaneuver.agents.dqn import Features, QNetworkLearner, ReplayBuffer
from uavmaneuver.agents.learning import QLearningParams
from uavmaneuver.agents.policies import simulate
from uavmaneuver.agents.qnetwork import NetworkParams, forward
from uavmaneuver.core.streams import stream
from uavmaneuver.physics.environment import Environment
from uavmaneuver.physics.geometry import Grid
from uavmaneuver.physics.scenario import Scenario

TARGET = 24  # the far corner of the 5 x 5 grid from the start, cell 0: eight moves away


def test_replay_wraps_around_keeping_the_last_transitions():
    buf = ReplayBuffer(2, 5, 3)
    for i in range(7):
        x = np.full((2, 3), float(i))
        buf.add(x, np.array([i, i + 10]), np.array([i, -i], float), x + 0.5)
    assert buf.size == 5 and buf.position == 2
    np.testing.assert_array_equal(buf.actions, [[5, 6, 2, 3, 4], [15, 16, 12, 13, 14]])
    np.testing.assert_array_equal(buf.x[0, :, 0], [5, 6, 2, 3, 4])
    np.testing.assert_array_equal(buf.next_x[1, :, 2], [5.5, 6.5, 2.5, 3.5, 4.5])
    x, a, r, nx = buf.sample(np.array([[0.0, 0.999], [0.5, 0.2]]))
    np.testing.assert_array_equal(a, [[5, 4], [12, 16]])
    np.testing.assert_array_equal(r, [[5, 4], [-2, -6]])


def test_replay_draws_are_uniform_over_what_is_stored():
    buf = ReplayBuffer(1, 100, 1)
    for _ in range(7):
        buf.add(np.zeros((1, 1)), np.zeros(1, int), np.zeros(1), np.zeros((1, 1)))
    idx = buf.indices(np.random.default_rng(0).random((1, 70_000)))
    counts = np.bincount(idx[0], minlength=100)
    assert counts[7:].sum() == 0  # never an empty slot
    assert np.abs(counts[:7] / 10_000 - 1).max() < 0.05  # each of the 7 about 1/7 of the draws


def _tiny(n_slots, n_users=1):
    grid = Grid(50.0, 5, 1)
    users = np.zeros((n_slots, n_users, 2))
    return Scenario(grid, 100.0, 0, np.zeros((0, 5)), users, np.ones((n_slots, n_users, 25), bool))


def _env(scenario, seeds, channel, chunk_slots=512):
    env = Environment(scenario, channel, seeds, 1, "tiny", chunk_slots)
    env.mean_snr[:] = 1e-3
    env.mean_snr[:, :, TARGET] = 1e3  # about 10 bps/Hz there, about 0 elsewhere
    return env


def test_features_are_the_registered_inputs(channel):
    sc = _tiny(10, n_users=2)
    sc.users_xy[:] = [[10.0, -20.0], [25.0, 5.0]]
    x = Features(sc)(np.array([0, 24]), 5)
    centre = sc.grid.centres[[0, 24]] / 25
    np.testing.assert_allclose(x[:, :2], centre, rtol=1e-6)  # float32
    np.testing.assert_allclose(x[:, 2:6], [[0.4, -0.8, 1.0, 0.2]] * 2, rtol=1e-6)
    np.testing.assert_array_equal(x[:, 6], 0)  # one level: 0
    np.testing.assert_allclose(x[:, 7], 2 * 5 / 10 - 1)


def test_a_seeds_flight_does_not_depend_on_its_batch_or_chunks(channel):
    sc, params = _tiny(300), QLearningParams(epsilon_decay_per_slot=1e-2)
    together = simulate(QNetworkLearner(sc, params), _env(sc, [0, 1, 2], channel, 128), "dqn")
    alone = simulate(QNetworkLearner(sc, params), _env(sc, [1], channel, 64), "dqn")
    for key in ("rate", "cell", "los_users"):
        np.testing.assert_array_equal(alone[key][0], together[key][1])
    assert not np.array_equal(together["cell"][0], together["cell"][1])


def test_the_network_learns_to_reach_the_dominant_state_within_the_flight(channel):
    sc = _tiny(2000)
    learner = QNetworkLearner(sc, QLearningParams(epsilon_decay_per_slot=3e-3))
    out = simulate(learner, _env(sc, [0, 1, 2, 3], channel), "dqn")
    at_target = (out["cell"][:, -300:] == TARGET).mean(axis=1)
    assert np.all(at_target > 0.95), at_target  # every seed, with epsilon below 0.006 by then
    assert np.all((out["cell"][:, :100] == TARGET).mean(axis=1) < 0.2)  # and not from the start


def test_pretraining_on_expert_rates_heads_for_their_best_state(channel):
    sc = _tiny(400)
    rates = np.full(25, 0.1)
    rates[TARGET] = 8.0
    net = NetworkParams(pretrain_episodes=40)
    learner = QNetworkLearner(sc, QLearningParams(), net, pretrain_rates=rates, episode_slots=60)
    rngs = [stream(1, "tiny", "enhanced_dqn", s) for s in range(3)]
    learner.start(rngs)
    assert learner.buffer.size == 0 and learner.adam.t == 0  # the flight starts afresh, but for the weights
    state = np.full(3, sc.start_cell)
    for n in range(8):
        q = forward(learner.online, learner.sizes, learner.features(state, n, 0)[:, None])[0][:, 0]
        state = learner.next_state[state, q.argmax(axis=1)]
    np.testing.assert_array_equal(state, TARGET)


def test_stored_transitions_are_the_flown_moves_rewarded_as_the_tabular_learner(channel):
    sc = _tiny(200)
    learner = QNetworkLearner(sc, QLearningParams(epsilon_decay_per_slot=0.0))  # epsilon 0.9: many moves off the edge
    out = simulate(learner, _env(sc, [0, 1], channel), "dqn")
    buf, cell = learner.buffer, out["cell"].astype(int)
    assert buf.size == 199  # one transition per slot after the first
    a = buf.actions[:, :199]
    moved = np.take_along_axis(learner.next_state[cell[:, :-1]], a[..., None], axis=2)[..., 0]
    np.testing.assert_array_equal(moved, cell[:, 1:])
    off = np.take_along_axis(learner.off[cell[:, :-1]], a[..., None], axis=2)[..., 0]
    assert off.any() and not off.all()
    np.testing.assert_allclose(buf.rewards[:, :199], out["rate"][:, 1:] - 10.0 * off, rtol=1e-6, atol=3e-6)  # both float32
    np.testing.assert_array_equal(buf.x[:, 1:199], buf.next_x[:, :198])
