"""Maneuver sets as data and the transition table over states (cell, level)."""

import itertools

import numpy as np
import pytest

from uavmaneuver.physics.geometry import ACTIONS, Grid
from uavmaneuver.physics.maneuvers import (
    MANEUVERS,
    StateSpace,
    check_altitudes,
    check_maneuvers,
    maneuver_steps,
    state_transitions,
)

GRIDS = [Grid(200.0, 10), Grid(200.0, 5), Grid(120.0, 6, step_cells=2), Grid(50.0, 1)]


@pytest.mark.parametrize("grid", GRIDS, ids=lambda g: f"n{g.n}s{g.step_cells}")
def test_four_at_one_level_is_the_grids_own_table_bit_for_bit(grid):
    nxt, off = state_transitions(grid, 1, "four")
    old_nxt, old_off = grid.transitions()
    assert nxt.dtype == old_nxt.dtype and off.dtype == old_off.dtype
    assert nxt.shape == old_nxt.shape and np.array_equal(nxt, old_nxt) and np.array_equal(off, old_off)


def test_four_keeps_the_papers_action_order():
    names, steps = maneuver_steps("four")
    assert names == ACTIONS
    assert steps.tolist() == [[0, 0, 0], [-1, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0]]


def test_the_sets_have_the_sizes_and_moves_the_issue_names():
    sizes = {name: len(maneuver_steps(name)[1]) for name in MANEUVERS}
    assert sizes == {"four": 5, "eight": 9, "vertical": 7, "full": 27}
    horizontal = {(dx, dy) for dx, dy in itertools.product((-1, 0, 1), repeat=2)}
    eight = maneuver_steps("eight")[1]
    assert {tuple(s[:2]) for s in eight} == horizontal and not eight[:, 2].any()
    full = maneuver_steps("full")[1]
    assert {tuple(s) for s in full} == {(dx, dy, dl) for (dx, dy), dl in itertools.product(horizontal, (-1, 0, 1))}
    assert np.array_equal(full[:9], eight)  # the first nine are eight's, at the same level
    vertical = maneuver_steps("vertical")[1]
    assert np.array_equal(vertical[:5], maneuver_steps("four")[1])
    assert vertical[5:].tolist() == [[0, 0, 1], [0, 0, -1]]
    for name in MANEUVERS:  # hover first, every move distinct, names distinct
        names, steps = maneuver_steps(name)
        assert not steps[0].any() and len({tuple(s) for s in steps}) == len(steps) == len(set(names))


def brute_force_transitions(grid, altitudes, name):
    """The table from coordinates, move by move, in plain Python."""
    _, steps = maneuver_steps(name)
    n, c = grid.n, grid.n_cells
    nxt, off = [], []
    for state in range(len(altitudes) * c):
        level, cell = divmod(state, c)
        iy, ix = divmod(cell, n)
        row_n, row_o = [], []
        for dx, dy, dl in steps.tolist():
            x, y, lv = ix + grid.step_cells * dx, iy + grid.step_cells * dy, level + dl
            inside = 0 <= x < n and 0 <= y < n and 0 <= lv < len(altitudes)
            row_n.append(lv * c + y * n + x if inside else state)
            row_o.append(not inside)
        nxt.append(row_n)
        off.append(row_o)
    return np.array(nxt), np.array(off)


@pytest.mark.parametrize("name", MANEUVERS)
@pytest.mark.parametrize("levels", [(100.0,), (100.0, 130.0), (100.0, 120.0, 160.0)])
@pytest.mark.parametrize("grid", GRIDS[:3], ids=lambda g: f"n{g.n}s{g.step_cells}")
def test_transitions_match_a_move_by_move_brute_force(grid, levels, name):
    nxt, off = state_transitions(grid, len(levels), name)
    want_n, want_o = brute_force_transitions(grid, levels, name)
    assert nxt.shape == (len(levels) * grid.n_cells, len(maneuver_steps(name)[0]))
    assert np.array_equal(nxt, want_n) and np.array_equal(off, want_o)


def test_moves_change_the_coordinates_by_their_steps_or_stay_flagged():
    space = StateSpace(Grid(200.0, 4), (100.0, 150.0, 200.0), "full")
    nxt, off = space.transitions()
    coords, steps = space.coordinates(), maneuver_steps("full")[1]
    moved = coords[nxt] - coords[:, None, :]  # (S, A, 3)
    assert np.array_equal(moved[~off], np.broadcast_to(steps, moved.shape)[~off])
    assert not moved[off].any()
    top = space.state(np.arange(16), 2)  # at the top level every move up is flagged
    ups = steps[:, 2] == 1
    assert off[np.ix_(top, np.flatnonzero(ups))].all()
    assert not off[space.state(5, 1)].any()  # an inner cell of the middle level: every move flies


def test_state_numbering_is_level_major():
    space = StateSpace(Grid(200.0, 3), (100.0, 140.0), "vertical")
    assert space.n_states == 18 and space.n_levels == 2 and space.n_actions == 7
    cell, level = space.cell_level(np.arange(18))
    assert np.array_equal(space.state(cell, level), np.arange(18))
    assert np.array_equal(space.state_altitudes(), np.repeat([100.0, 140.0], 9))
    assert space.state(4, 1) == 13


def test_bad_sets_and_levels_are_refused_with_the_key():
    with pytest.raises(ValueError, match="scenario.maneuvers must be one of four, eight, vertical, full"):
        check_maneuvers("six")
    with pytest.raises(ValueError, match="scenario.altitudes_m must start at scenario.uav_height_m = 100"):
        check_altitudes([120.0, 140.0], 100.0)
    with pytest.raises(ValueError, match="strictly increasing"):
        check_altitudes([100.0, 100.0], 100.0)
    with pytest.raises(ValueError, match="at least one"):
        check_altitudes([], 100.0)
    assert check_altitudes([100, 130], 100.0) == (100.0, 130.0)
    for horizontal in ("four", "eight"):  # levels it could never reach
        with pytest.raises(ValueError, match=f"scenario.maneuvers = {horizontal} never leaves the first"):
            StateSpace(Grid(200.0, 4), (100.0, 150.0), horizontal)
    assert StateSpace(Grid(200.0, 4), (100.0,), "full").n_actions == 27  # one level: moves up and down are flagged
