"""Every design on the states (cell, level): with the paper's maneuvers at its one level each flies
the path it flew before the levels existed, bit for bit; with ``full`` at two levels each does
what it says, checked against a brute force."""

import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from uavmaneuver.agents.learning import pretrain
from uavmaneuver.agents.oracle import best_static_cell, expected_rates, plan_oracle
from uavmaneuver.agents.plugins import load_agent, run_plugin
from uavmaneuver.agents.policies import make_policy, simulate, toward_table
from uavmaneuver.agents.reference import plain_online_q_learning
from uavmaneuver.agents.runs import run_policy
from uavmaneuver.core.streams import stream
from uavmaneuver.physics.channel import expert_rates
from uavmaneuver.physics.environment import Environment
from uavmaneuver.physics.geometry import Grid
from uavmaneuver.physics.maneuvers import StateSpace, maneuver_steps

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))
from design_paths import DESIGNS, PRETRAIN, SEEDS, design_paths, tiny  # noqa: E402

LEVELS = (30.0, 45.0)  # the tiny city's 40 m box is below the second level


@pytest.fixture(scope="module")
def layered():
    return tiny(altitudes_m=LEVELS, maneuvers="full")


@pytest.fixture(scope="module")
def expected(layered, channel):
    return expected_rates(layered, channel, np.random.default_rng(3), 32)[0]


def test_four_at_one_level_flies_every_designs_path_of_before_bit_for_bit(monkeypatch):
    monkeypatch.syspath_prepend(str(ROOT))  # examples.sarsa
    before = np.load(Path(__file__).parent / "data" / "paths_four.npz")
    now = design_paths(tiny())
    assert sorted(now) == sorted(before.files) and len(now) == 2 * len(DESIGNS) + 2 + 3  # cells and rates, the SARSA example, three Q-tables
    for key, array in now.items():
        assert array.dtype == before[key].dtype and np.array_equal(array, before[key]), key


def states_of(run, sc):
    """The state path (S, N) of a run artifact's ``cell`` and ``level``."""
    return sc.space.state(run["cell"].astype(int), run["level"].astype(int))


def test_learners_on_full_match_the_plain_loop_over_states(layered, channel, plos_expert, params, root_seed,
                                                           scenario_name):
    q_plos, _ = pretrain(layered, channel, plos_expert, params, "value_iteration", PRETRAIN, None)
    for q0 in (np.zeros((layered.n_states, 27)), q_plos):
        run = run_policy("rl", layered, channel, SEEDS, root_seed=root_seed, scenario_name=scenario_name,
                         params=params, q0=q0, chunk_slots=64) if not q0.any() else None
        learner = make_policy("enhanced_plos", layered, channel, params=params, q0=q0)
        out = simulate(learner, Environment(layered, channel, SEEDS, root_seed, scenario_name, 64), "rl")
        rate, state = plain_online_q_learning(layered, channel, SEEDS, root_seed, scenario_name, q0, params, "rl")
        np.testing.assert_array_equal(out["cell"], state)
        np.testing.assert_allclose(out["rate"], rate, rtol=1e-6)
        assert learner.final_tables().shape == (len(SEEDS), 2 * layered.grid.n_cells, 27)
        assert (state >= layered.grid.n_cells).any() and (state < layered.grid.n_cells).any()  # both levels flown
        if run is not None:  # the run artifact splits the state into its cell and level
            np.testing.assert_array_equal(states_of(run, layered), state)
            assert run["level"].dtype == np.int8 and run["cell"].max() < layered.grid.n_cells


def test_pretraining_on_full_is_the_fixed_point_over_states(layered, channel, plos_expert, params):
    q, _ = pretrain(layered, channel, plos_expert, params, "value_iteration", PRETRAIN, None)
    nxt, off = layered.transitions()
    rates = expert_rates(layered, channel.snr_scale, plos_expert, [0])[0]  # (S,)
    assert q.shape == nxt.shape == (2 * layered.grid.n_cells, 27)
    np.testing.assert_allclose(q, rates[nxt] - params.offgrid_penalty * off + params.gamma * q.max(axis=1)[nxt],
                               atol=1e-8)
    q_learned, _ = pretrain(layered, channel, plos_expert, params, "q_learning",
                            {"episode_slots": 40, "tolerance": 1e-9, "budget_episodes": 400}, np.random.default_rng(1))
    assert q_learned.shape == q.shape and (q_learned != 0).any(axis=0).all()  # episodes try all 27 moves
    assert (q_learned[layered.grid.n_cells:] != 0).any()  # and reach the second level


def brute_force_value(expected, nxt, start):
    """max over every state path from `start` of the expected total, by the Bellman recursion in Python."""
    value = [0.0] * expected.shape[1]
    for n in range(expected.shape[0] - 1, -1, -1):
        value = [expected[n, s] + max(value[t] for t in nxt[s]) for s in range(expected.shape[1])]
    return value[start]


def test_oracle_and_static_best_plan_over_cells_and_levels(layered, channel, expected, root_seed, scenario_name):
    nxt, _ = layered.transitions()
    c = layered.grid.n_cells
    # a table in which the second level pays (in the tiny city the first one mostly does)
    table = expected + np.where(np.arange(2 * c) >= c, 5.0, 0.0) + 0.1 * np.random.default_rng(8).random(expected.shape)
    plan, value = plan_oracle(table[:40], (nxt, None))
    for start in (layered.start_cell, c + 7):
        assert value[start] == pytest.approx(brute_force_value(table[:40], nxt.tolist(), start), rel=1e-12)
    env = Environment(layered, channel, SEEDS[:1], root_seed, scenario_name)
    path = simulate(make_policy("oracle", layered, channel, expected=table), env, "oracle")["cell"][0]
    assert all(b in nxt[a] for a, b in zip(path[:-1], path[1:]))  # one move per slot
    _, full_value = plan_oracle(table, (nxt, None))
    assert table[np.arange(layered.n_slots), path].sum() == pytest.approx(full_value[layered.start_cell], rel=1e-12)
    assert (path >= c).mean() > 0.5  # it climbs to the level that pays
    best = best_static_cell(table)
    assert best == int(np.argmax(table.sum(axis=0))) and c <= best < layered.n_states
    static = simulate(make_policy("static_best", layered, channel, expected=table), env, "static_best")["cell"][0]
    arrived = int(np.argmax(static == best))
    assert 0 < arrived <= 6 and (static[arrived:] == best).all()  # flies there, then hovers
    assert all(b in nxt[a] for a, b in zip(static[:-1], static[1:]))


def test_heuristic_maximises_its_model_over_cells_and_levels(layered, channel, plos_expert, root_seed, scenario_name):
    # an expert without path loss: its model prefers the higher level (a larger elevation), so a
    # maximum over the first level only would differ
    expert = replace(plos_expert, alpha=0.0)
    policy = make_policy("heuristic", layered, channel, expert=expert)
    want = expert_rates(layered, channel.snr_scale, expert, np.arange(layered.n_slots)).argmax(axis=1)
    np.testing.assert_array_equal(policy.targets, want)
    assert (want >= layered.grid.n_cells).all()
    path = simulate(policy, Environment(layered, channel, SEEDS[:1], root_seed, scenario_name), "heuristic")["cell"][0]
    nxt, _ = layered.transitions()
    toward = toward_table(layered.grid, 2, "full")
    np.testing.assert_array_equal(path[1:], nxt[path[:-1], toward[path[:-1], want[:-1]]])
    assert (path >= layered.grid.n_cells).mean() > 0.9


def test_random_walk_draws_among_the_27_moves(layered, channel, root_seed, scenario_name):
    run = run_policy("random", layered, channel, SEEDS, root_seed=root_seed, scenario_name=scenario_name)
    nxt, _ = layered.transitions()
    for i, seed in enumerate(SEEDS):
        actions = stream(root_seed, scenario_name, "random", seed).integers(0, 27, layered.n_slots)
        state = states_of(run, layered)[i]
        np.testing.assert_array_equal(state[1:], nxt[state[:-1], actions[:-1]])
    assert set(np.unique(run["level"])) == {0, 1}


@pytest.mark.parametrize("name, levels", [("full", 3), ("vertical", 3), ("eight", 1), ("four", 1)])
def test_toward_reaches_every_target_in_as_many_moves_as_it_needs(name, levels):
    space = StateSpace(Grid(40.0, 4), tuple(10.0 * (j + 1) for j in range(levels)), name)
    nxt, _ = space.transitions()
    toward, coords = toward_table(space.grid, levels, name), space.coordinates()
    steps = maneuver_steps(name)[1]
    for start in range(space.n_states):
        for target in range(space.n_states):
            gap = np.abs(coords[target] - coords[start])
            need = gap.max() if len(steps) == 27 else (max(gap[0], gap[1]) + gap[2] if name == "eight" else gap.sum())
            s = start
            for _ in range(need):
                s = nxt[s, toward[s, target]]
            assert s == target and toward[target, target] == 0


def test_sarsa_example_flies_full_with_grown_tables(monkeypatch, layered, channel, root_seed, scenario_name):
    monkeypatch.syspath_prepend(str(ROOT))
    seen = {}
    sarsa = load_agent("examples.sarsa:Sarsa")

    class Spy(sarsa):
        def __init__(self, n_cells, n_actions, rngs, **params):
            seen.update(n_cells=n_cells, n_actions=n_actions)
            super().__init__(n_cells, n_actions, rngs, **params)

    monkeypatch.setattr(sys.modules["examples.sarsa"], "Spy", Spy, raising=False)
    run = run_plugin("examples.sarsa:Spy", {}, layered, channel, SEEDS, root_seed=root_seed,
                     scenario_name=scenario_name, name="sarsa", offgrid_penalty=10.0)
    assert seen == {"n_cells": 2 * layered.grid.n_cells, "n_actions": 27}
    assert run["q_final"].shape == (len(SEEDS), 2 * layered.grid.n_cells, 27)
    assert set(np.unique(run["level"])) == {0, 1}
    nxt, _ = layered.transitions()
    state = states_of(run, layered)
    assert all(b in nxt[a] for a, b in zip(state[0, :-1], state[0, 1:]))


def test_the_fair_oracles_table_and_the_fair_learner_span_the_states(layered, channel, root_seed, scenario_name,
                                                                     params):
    flat = tiny()
    c = flat.grid.n_cells
    _, _, fair = expected_rates(layered, channel, np.random.default_rng(3), 16, symmetric=True)
    _, _, flat_fair = expected_rates(flat, channel, np.random.default_rng(3), 16, symmetric=True)
    assert fair.shape == (layered.n_slots, 2 * c) and np.array_equal(fair[:, :c], flat_fair)
    path = simulate(make_policy("oracle_fair", layered, channel, expected=fair),
                    Environment(layered, channel, SEEDS[:1], root_seed, scenario_name), "oracle_fair")["cell"][0]
    _, value = plan_oracle(fair, layered.transitions())
    assert fair[np.arange(layered.n_slots), path].sum() == pytest.approx(value[layered.start_cell], rel=1e-12)
    run = run_policy("rl_fair", layered, channel, SEEDS, root_seed=root_seed, scenario_name=scenario_name,
                     params=params)
    assert run["q_final"].shape == (len(SEEDS), 2 * c, 27) and set(np.unique(run["level"])) == {0, 1}
