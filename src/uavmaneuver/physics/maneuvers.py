"""Maneuver sets as data, and the UAV's states (cell, level) with their transition table.

The paper flies the UAV at one altitude with five actions (hover and four horizontal moves); its
closing remark asks what changes if the UAV may move in any direction in 3D. A maneuver set is
a table of moves, each a step ``(dx, dy, dlevel)``: x and y in grid steps (``Grid.step_cells``
cells each), the level in altitude levels. Four sets are defined:

- ``four``: the paper's hover, left, right, forward, backward, in that order (the action indices
  every table of the paper's configuration uses);
- ``eight``: those five and the four diagonals, a diagonal changing x and y by one step each;
- ``vertical``: the paper's five and up and down by one level;
- ``full``: the nine horizontal moves of ``eight`` (hover included) at the same level, then the
  same nine combined with up, then with down: 27.

A state is a pair (cell, level), numbered level-major: ``state = level * C + cell`` with C the
grid's cells, so that with one level the state is the cell and every array indexed by cell is
indexed by state unchanged. A move that would leave the grid or the levels is not flown: the
UAV stays where it is and the move is flagged (the learners' off-grid penalty), as the paper's
grid has always treated a move off its edge.
"""

from dataclasses import dataclass

import numpy as np

from .geometry import ACTION_STEPS, Grid

#: The maneuver sets, by config name.
MANEUVERS = ("four", "eight", "vertical", "full")
_DIAGONALS = (("left_forward", -1, 1), ("right_forward", 1, 1), ("left_backward", -1, -1), ("right_backward", 1, -1))
_VERTICAL = (("up", 1), ("down", -1))


def _four():
    """The paper's five actions as (names, steps (5, 3))."""
    names = ("hover", "left", "right", "forward", "backward")
    return names, np.column_stack([ACTION_STEPS, np.zeros(len(ACTION_STEPS), dtype=ACTION_STEPS.dtype)])


def _eight():
    names, steps = _four()
    diagonal = np.array([(dx, dy, 0) for _, dx, dy in _DIAGONALS], dtype=steps.dtype)
    return names + tuple(n for n, _, _ in _DIAGONALS), np.concatenate([steps, diagonal])


def _vertical():
    names, steps = _four()
    vertical = np.array([(0, 0, dl) for _, dl in _VERTICAL], dtype=steps.dtype)
    return names + tuple(n for n, _ in _VERTICAL), np.concatenate([steps, vertical])


def _full():
    names, steps = _eight()
    blocks, labels = [steps], list(names)
    for word, dl in _VERTICAL:
        blocks.append(steps + np.array([0, 0, dl], dtype=steps.dtype))
        labels += [word if n == "hover" else f"{n}_{word}" for n in names]
    return tuple(labels), np.concatenate(blocks)


_BUILDERS = {"four": _four, "eight": _eight, "vertical": _vertical, "full": _full}


def check_maneuvers(name, key="scenario.maneuvers"):
    """Return `name` if it names a maneuver set, or raise a ValueError naming `key` and the sets."""
    if name not in MANEUVERS:
        raise ValueError(f"{key} must be one of {', '.join(MANEUVERS)}; got {name!r}")
    return name


def maneuver_steps(name):
    """The moves of maneuver set `name`: names (A,) and steps, shape (A, 3), int
    ``(dx, dy, dlevel)``: x and y in grid steps, the level in altitude levels. Action 0 is hover."""
    names, steps = _BUILDERS[check_maneuvers(name, "maneuvers")]()
    steps.setflags(write=False)
    return names, steps


def check_altitudes(altitudes_m, uav_height_m=None, key="scenario.altitudes_m"):
    """The altitude levels as a tuple of floats (L,), m, or a ValueError naming `key`: at least
    one, all > 0, strictly increasing, and, given `uav_height_m`, the first equal to it (the
    paper's H, where the UAV starts and which the levels go up from)."""
    levels = tuple(float(h) for h in np.atleast_1d(np.asarray(altitudes_m, dtype=float)))
    if not levels:
        raise ValueError(f"{key} must list at least one altitude (m); got {list(altitudes_m)}")
    if not all(np.isfinite(levels)) or levels[0] <= 0 or any(b <= a for a, b in zip(levels, levels[1:])):
        raise ValueError(f"{key} must be finite, > 0 and strictly increasing (m); got {list(levels)}")
    if uav_height_m is not None and levels[0] != float(uav_height_m):
        raise ValueError(f"{key} must start at scenario.uav_height_m = {uav_height_m} m (the levels go up "
                         f"from H); got {list(levels)}")
    return levels


def state_transitions(grid: Grid, n_levels, name="four"):
    """Next state and off-grid flag for every (state, action) of maneuver set `name`.

    Parameters
    ----------
    grid : Grid
    n_levels : int
        Altitude levels L >= 1.
    name : str
        One of :data:`MANEUVERS`.

    Returns
    -------
    nxt : ndarray of int, shape (L * C, A)
        The state each action leads to (``level * C + cell``); the state itself where the move
        is not flown.
    off : ndarray of bool, shape (L * C, A)
        True where the move would leave the grid or the levels.
    """
    _, steps = maneuver_steps(name)
    states = np.arange(int(n_levels) * grid.n_cells)
    cell, level = states % grid.n_cells, states // grid.n_cells
    ix, iy = cell % grid.n, cell // grid.n
    tx = ix[:, None] + grid.step_cells * steps[None, :, 0]
    ty = iy[:, None] + grid.step_cells * steps[None, :, 1]
    tl = level[:, None] + steps[None, :, 2]
    off = (tx < 0) | (tx >= grid.n) | (ty < 0) | (ty >= grid.n) | (tl < 0) | (tl >= n_levels)
    nxt = np.where(off, states[:, None], (tl * grid.n + ty) * grid.n + tx)
    return nxt, off


@dataclass(frozen=True)
class StateSpace:
    """The UAV's states (cell, level) over `grid` at `altitudes_m`, and the moves between them.

    Attributes
    ----------
    grid : Grid
    altitudes_m : tuple of float, shape (L,)
        The altitude of each level, m, increasing; level 0 is the paper's H.
    maneuvers : str
        One of :data:`MANEUVERS`; with several levels, one that moves between them (``vertical``
        or ``full``): the levels of a horizontal set could never be reached.
    """

    grid: Grid
    altitudes_m: tuple
    maneuvers: str = "four"

    def __post_init__(self):
        levels = check_altitudes(self.altitudes_m, key="altitudes_m")
        scenario_space({"uav_height_m": levels[0], "altitudes_m": levels, "maneuvers": self.maneuvers})
        object.__setattr__(self, "altitudes_m", levels)

    @property
    def n_levels(self):
        return len(self.altitudes_m)

    @property
    def n_states(self):
        return self.n_levels * self.grid.n_cells

    @property
    def action_names(self):
        return maneuver_steps(self.maneuvers)[0]

    @property
    def n_actions(self):
        return len(self.action_names)

    def transitions(self):
        """:func:`state_transitions` of this space: next state and off flag, two (L * C, A) arrays."""
        return state_transitions(self.grid, self.n_levels, self.maneuvers)

    def cell_level(self, states):
        """The cell (``0 .. C - 1``) and the level (``0 .. L - 1``) of `states` (any shape)."""
        states = np.asarray(states)
        return states % self.grid.n_cells, states // self.grid.n_cells

    def state(self, cell, level=0):
        """The state index ``level * C + cell`` (broadcasts)."""
        return np.asarray(level) * self.grid.n_cells + np.asarray(cell)

    def state_altitudes(self):
        """The altitude of every state, shape (L * C,), m."""
        return np.repeat(np.asarray(self.altitudes_m), self.grid.n_cells)

    def coordinates(self):
        """Integer coordinates (ix, iy, level) of every state, shape (L * C, 3): the steps of the
        maneuver tables are differences of these (x and y in cells)."""
        cell, level = self.cell_level(np.arange(self.n_states))
        return np.column_stack([cell % self.grid.n, cell // self.grid.n, level])


def scenario_space(cfg):
    """The altitude levels and maneuver set a ``scenario`` config section asks for, checked:
    ``(altitudes_m, maneuvers)``, the levels a tuple (L,) in m (``scenario.altitudes_m``; absent or
    null: the one level ``scenario.uav_height_m``) and the set's name (``scenario.maneuvers``;
    absent: ``four``). A ValueError names the key and the allowed values."""
    maneuvers = check_maneuvers(cfg.get("maneuvers") or "four")
    levels = cfg.get("altitudes_m")
    levels = check_altitudes((cfg["uav_height_m"],) if levels is None else levels, cfg["uav_height_m"])
    if len(levels) > 1 and not maneuver_steps(maneuvers)[1][:, 2].any():
        raise ValueError(f"scenario.altitudes_m lists {len(levels)} levels, but scenario.maneuvers = {maneuvers} "
                         "never leaves the first; use vertical or full, or one level")
    return levels, maneuvers


def without_paper_space(cfg):
    """A copy of the ``scenario`` section `cfg` without ``maneuvers`` and ``altitudes_m`` where they
    say the paper's (``four`` at the one level H): what the paper's jobs depend on, and record in
    their provenance, stays what it was before these keys existed."""
    levels, maneuvers = scenario_space(cfg)
    paper = maneuvers == "four" and len(levels) == 1
    return {k: v for k, v in cfg.items() if not (paper and k in ("maneuvers", "altitudes_m"))}
