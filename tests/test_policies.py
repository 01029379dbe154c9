"""The maneuver policies: heuristic targets against exhaustive search, moving toward a target,
the clairvoyant DP oracle against brute force, and the oracle as an upper bound."""

import itertools
import math

import numpy as np
import pytest

from uavmaneuver.agents.learning import pretrain
from uavmaneuver.agents.oracle import best_static_cell, expected_rates, plan_oracle
from uavmaneuver.agents.policies import POLICIES, Heuristic, check_policy, make_policy, simulate, toward_table
from uavmaneuver.agents.runs import run_policy
from uavmaneuver.physics.environment import Environment
from uavmaneuver.physics.geometry import Grid
from uavmaneuver.physics.scenario import Scenario, build_scenario


def expert_sum_rate(users_xy, cell_xy, height, expert, snr_scale):
    """Sum rate the expert predicts for one cell, by explicit loops over the users."""
    snr = 0.0
    for ux, uy in users_xy:
        d = math.sqrt((ux - cell_xy[0]) ** 2 + (uy - cell_xy[1]) ** 2 + height**2)
        path = 10 ** (expert.beta_db / 10) * d ** (-expert.alpha)
        if expert.kind == "los":
            gain = path
        else:
            theta = math.degrees(math.asin(height / d))
            p = 1.0 / (1.0 + expert.C * math.exp(-expert.D * (theta - expert.C)))
            gain = (p + expert.eta * (1 - p)) * path
        snr += snr_scale * gain
    return math.log2(1.0 + snr)


def path_value(expected, cells):
    """Expected total rate of cell paths (S, N) on the expected-rate table (N, C)."""
    return expected[np.arange(expected.shape[0]), cells].sum(axis=-1)


# -- policy names -------------------------------------------------------------------

def test_unknown_policy_lists_the_allowed_names(scenario, channel):
    with pytest.raises(ValueError, match="unknown policy 'greedy'; allowed: " + ", ".join(POLICIES)):
        make_policy("greedy", scenario, channel)
    with pytest.raises(ValueError, match="allowed: rl, enhanced_plos, enhanced_los, heuristic, oracle, static_best, random"):
        check_policy("RL")
    assert check_policy("oracle") == "oracle"


@pytest.mark.parametrize("name, missing", [("rl", "q0"), ("enhanced_plos", "q0"), ("heuristic", "expert"),
                                           ("oracle", "expected"), ("static_best", "expected")])
def test_policies_without_their_inputs_raise(scenario, channel, name, missing):
    with pytest.raises(ValueError, match=missing if missing != "expected" else "expected-rate table"):
        make_policy(name, scenario, channel)


# -- moving toward a target ---------------------------------------------------------------

@pytest.mark.parametrize("n, step", [(6, 1), (3, 1), (6, 2)])
def test_toward_table_never_moves_away_and_hovers_at_the_target(n, step):
    grid = Grid(10.0 * n, n, step)
    toward = toward_table(grid)
    nxt, _ = grid.transitions()
    centres = grid.centres
    assert toward.shape == (n * n, n * n)
    for c in range(n * n):
        for target in range(n * n):
            a = toward[c, target]
            before = np.linalg.norm(centres[c] - centres[target])
            after = np.linalg.norm(centres[nxt[c, a]] - centres[target])
            assert after <= before + 1e-12
            # it is the best of the five moves, hover preferred on ties
            best = min(np.linalg.norm(centres[nxt[c, b]] - centres[target]) for b in range(5))
            assert after == pytest.approx(best)
            if c == target:
                assert a == 0
            elif step == 1:
                assert after < before - 1e-9  # one cell at a time always gets closer


def test_heuristic_targets_match_exhaustive_search(scenario, channel, plos_expert):
    heuristic = Heuristic(scenario, channel.snr_scale, plos_expert)
    assert heuristic.targets.shape == (scenario.n_slots,)
    centres = scenario.grid.centres
    for n in range(0, scenario.n_slots, 3):
        rates = [expert_sum_rate(scenario.users_xy[n], c, scenario.uav_height_m, plos_expert, channel.snr_scale)
                 for c in centres]
        best = int(np.argmax(rates))
        chosen = int(heuristic.targets[n])
        assert rates[chosen] == pytest.approx(rates[best], rel=1e-12)
        if sorted(rates)[-2] < rates[best] * (1 - 1e-9):
            assert chosen == best
    assert len(np.unique(heuristic.targets)) > 1  # the target follows the users
    small = Heuristic(scenario, channel.snr_scale, plos_expert, chunk_slots=7)
    np.testing.assert_array_equal(small.targets, heuristic.targets)


def test_heuristic_flies_toward_each_slots_target(scenario, channel, plos_expert, root_seed, scenario_name):
    out = run_policy("heuristic", scenario, channel, [0, 1], root_seed=root_seed, scenario_name=scenario_name,
                     expert=plos_expert, chunk_slots=128)
    targets = Heuristic(scenario, channel.snr_scale, plos_expert).targets
    centres = scenario.grid.centres
    cells = out["cell"][0].astype(int)
    np.testing.assert_array_equal(out["cell"][0], out["cell"][1])  # it ignores the fading
    assert cells[0] == scenario.start_cell
    for n in range(scenario.n_slots - 1):
        here, there, goal = centres[cells[n]], centres[cells[n + 1]], centres[targets[n]]
        if cells[n] == targets[n]:
            assert cells[n + 1] == cells[n]
        else:
            assert np.linalg.norm(there - goal) < np.linalg.norm(here - goal)
            assert np.linalg.norm(there - here) == pytest.approx(scenario.grid.cell_m)
    assert (cells == targets).mean() > 0.5  # it reaches the targets and tracks them


def test_static_best_flies_to_the_best_cell_and_hovers(scenario, channel, root_seed, scenario_name):
    expected, _ = expected_rates(scenario, channel, np.random.default_rng(0), n_samples=32)
    best = best_static_cell(expected)
    assert best == int(np.argmax([expected[:, c].sum() for c in range(expected.shape[1])]))
    out = run_policy("static_best", scenario, channel, [0], root_seed=root_seed, scenario_name=scenario_name,
                     expected=expected)
    cells = out["cell"][0]
    grid = scenario.grid
    hops = abs(best % grid.n - scenario.start_cell % grid.n) + abs(best // grid.n - scenario.start_cell // grid.n)
    assert np.all(cells[hops:] == best)
    assert np.all(cells[:hops] != best)


def test_random_walk_takes_uniform_valid_moves(scenario, channel, root_seed, scenario_name):
    out = run_policy("random", scenario, channel, np.arange(8), root_seed=root_seed, scenario_name=scenario_name)
    nxt, _ = scenario.grid.transitions()
    cells = out["cell"].astype(int)
    moves = []
    for s in range(8):
        for n in range(scenario.n_slots - 1):
            options = np.flatnonzero(nxt[cells[s, n]] == cells[s, n + 1])
            assert options.size > 0  # every step is one of the five moves
            if nxt[cells[s, n]].tolist().count(cells[s, n]) == 1:  # interior cell: the move is known
                moves.append(options[0])
    counts = np.bincount(moves, minlength=5) / len(moves)
    assert np.all(np.abs(counts - 0.2) < 0.03)
    assert len({cells[s].tobytes() for s in range(8)}) == 8  # seeds explore differently


# -- the clairvoyant DP oracle ----------------------------------------------------------------

def brute_force_best(expected, nxt, start):
    """Best expected total over every action sequence from `start` (the last action is irrelevant)."""
    n_slots = expected.shape[0]
    best = -np.inf
    for actions in itertools.product(range(5), repeat=n_slots - 1):
        c, total = start, expected[0, start]
        for n, a in enumerate(actions, start=1):
            c = nxt[c, a]
            total += expected[n, c]
        best = max(best, total)
    return best


def follow(plan, nxt, start):
    cells = [start]
    for n in range(plan.shape[0] - 1):
        cells.append(int(nxt[cells[-1], plan[n, cells[-1]]]))
    return np.array(cells)


def test_plan_oracle_equals_brute_force_on_a_random_table():
    grid = Grid(30.0, 3)
    transitions = grid.transitions()
    expected = np.random.default_rng(11).random((5, 9)) * 10
    plan, value = plan_oracle(expected, transitions)
    assert plan.shape == (5, 9) and value.shape == (9,)
    for start in range(9):
        assert value[start] == pytest.approx(brute_force_best(expected, transitions[0], start), rel=1e-12)
        assert path_value(expected, follow(plan, transitions[0], start)) == pytest.approx(value[start], rel=1e-12)


@pytest.fixture(scope="module")
def small_scenario():
    cfg = {
        "area_m": 30.0, "grid_cells": 3, "step_m": 10.0, "uav_height_m": 20.0, "uav_start_m": [-10.0, -10.0],
        "buildings": {"layout": "explicit", "boxes": [[-3.0, -3.0, 3.0, 3.0, 25.0]]},
        "users": {"mobility": "waypoints", "speed_m_per_slot": 4.0,
                  "waypoints": [[[-14.0, 12.0], [14.0, 12.0]], [[12.0, -14.0], [12.0, 14.0]]]},
    }
    return build_scenario(cfg, 5, 3, "small")


def test_plan_oracle_equals_brute_force_on_a_small_scenario(small_scenario, channel):
    sc = small_scenario
    assert 0 < sc.los_fraction() < 1
    expected, _ = expected_rates(sc, channel, np.random.default_rng(2), n_samples=256)
    transitions = sc.grid.transitions()
    plan, value = plan_oracle(expected, transitions)
    for start in range(9):
        assert value[start] == pytest.approx(brute_force_best(expected, transitions[0], start), rel=1e-12)
    # the oracle policy in the simulator follows that plan
    env = Environment(sc, channel, [0], 3, "small")
    out = simulate(make_policy("oracle", sc, channel, expected=expected), env, "oracle")
    np.testing.assert_array_equal(out["cell"][0], follow(plan, transitions[0], sc.start_cell))
    assert path_value(expected, out["cell"][0]) == pytest.approx(value[sc.start_cell], rel=1e-12)


@pytest.fixture(scope="module")
def expected_table(scenario, channel):
    return expected_rates(scenario, channel, np.random.default_rng(5), n_samples=64)


@pytest.fixture(scope="module")
def short_scenario(scenario):
    """The first 60 slots of the tiny scenario."""
    return Scenario(scenario.grid, scenario.uav_height_m, scenario.start_cell, scenario.buildings,
                    scenario.users_xy[:60], scenario.los[:60])


def test_oracle_bounds_every_causal_policy(scenario, channel, plos_expert, params, root_seed, scenario_name,
                                           expected_table):
    expected, _ = expected_table
    seeds = np.arange(4)
    kwargs = dict(root_seed=root_seed, scenario_name=scenario_name, params=params, expert=plos_expert,
                  expected=expected, chunk_slots=128)
    q0, _ = pretrain(scenario, channel, plos_expert, params, "value_iteration", {}, None)
    oracle = run_policy("oracle", scenario, channel, seeds, **kwargs)
    _, value = plan_oracle(expected, scenario.grid.transitions())
    bound = path_value(expected, oracle["cell"].astype(int))
    np.testing.assert_allclose(bound, value[scenario.start_cell], rtol=1e-12)
    for name in ("rl", "enhanced_plos", "heuristic", "static_best", "random"):
        out = run_policy(name, scenario, channel, seeds, **{**kwargs, "q0": q0})
        values = path_value(expected, out["cell"].astype(int))
        assert np.all(values <= bound + 1e-9 * abs(bound)), name
    # the bound is not trivially loose: the heuristic gets within a few percent of it here
    heuristic = run_policy("heuristic", scenario, channel, seeds, **kwargs)
    assert path_value(expected, heuristic["cell"].astype(int))[0] > 0.9 * bound[0]


def test_expected_rates_standard_error_shrinks_like_one_over_sqrt_m(short_scenario, channel):
    scenario = short_scenario
    small_mean, small_se = expected_rates(scenario, channel, np.random.default_rng(1), n_samples=64)
    big_mean, big_se = expected_rates(scenario, channel, np.random.default_rng(2), n_samples=1024)
    assert small_mean.shape == small_se.shape == (scenario.n_slots, scenario.grid.n_cells)
    ratio = np.median(small_se) / np.median(big_se)
    assert 3.2 < ratio < 4.8  # sqrt(1024 / 64) = 4
    z = np.abs(small_mean - big_mean) / np.hypot(small_se, big_se)
    assert z.max() < 5.0
    assert np.all(small_se > 0)


def test_expected_rates_match_the_environments_average(short_scenario, channel, root_seed, scenario_name):
    """The oracle's table is the mean of the rates the environment actually serves."""
    scenario = short_scenario
    big_mean, _ = expected_rates(scenario, channel, np.random.default_rng(3), n_samples=2048)
    env = Environment(scenario, channel, np.arange(300), root_seed, scenario_name, chunk_slots=25)
    cells = [0, 14, 35]
    for chunk in env.chunks():
        for t in range(0, chunk.n_slots, 3):
            for c in cells:
                r, _ = chunk.measure(t, np.full(300, c))
                se = r.std(ddof=1) / math.sqrt(r.size)
                assert abs(r.mean() - big_mean[chunk.slot0 + t, c]) < 5 * se + 1e-3, (chunk.slot0 + t, c)
