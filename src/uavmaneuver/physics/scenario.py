"""A scenario: city, grid, user trajectories, and every learner-independent array (LoS flags).

Built once per scenario and cached, because the exact LoS test over (slot, user, cell, building)
is the most expensive part of a run and does not depend on what the UAV does.
"""

from dataclasses import dataclass

import numpy as np

from ..core.artifacts import load_npz, save_npz
from ..core.streams import stream
from .geometry import Grid, check_buildings, check_uav_height, inside_footprints, manhattan_layout
from .maneuvers import StateSpace, check_altitudes, scenario_space
from .mobility import random_waypoint_walk, walk_polyline


@dataclass
class Scenario:
    """Everything the environment needs that the UAV's decisions cannot change.

    Attributes
    ----------
    grid : Grid
    uav_height_m : float
    start_cell : int
    buildings : ndarray, shape (B, 5)
    users_xy : ndarray, shape (N, K, 2)
        User positions per slot, metres.
    los : ndarray of bool, shape (N, K, L * C)
        True where user k at slot n sees a UAV in state s = (cell, level), numbered
        ``level * C + cell`` (:mod:`uavmaneuver.physics.maneuvers`); with one level (the paper's)
        the state is the cell.
    altitudes_m : tuple of float, shape (L,), optional
        The altitude levels, m, increasing from ``uav_height_m`` (the default: that one level).
    maneuvers : str, optional
        The maneuver set (:data:`~uavmaneuver.physics.maneuvers.MANEUVERS`), default the paper's ``four``.
    """

    grid: Grid
    uav_height_m: float
    start_cell: int
    buildings: np.ndarray
    users_xy: np.ndarray
    los: np.ndarray
    altitudes_m: tuple | None = None
    maneuvers: str = "four"

    def __post_init__(self):
        space = {"uav_height_m": self.uav_height_m, "altitudes_m": self.altitudes_m, "maneuvers": self.maneuvers}
        self.altitudes_m, self.maneuvers = scenario_space(space)

    @property
    def space(self):
        """The UAV's states and moves, a :class:`~uavmaneuver.physics.maneuvers.StateSpace`."""
        return StateSpace(self.grid, self.altitudes_m, self.maneuvers)

    @property
    def n_states(self):
        """L * C: the UAV's states (cell, level)."""
        return len(self.altitudes_m) * self.grid.n_cells

    def transitions(self):
        """Next state and off flag of every (state, action), two (L * C, A) arrays; with one level
        and ``four``, :meth:`Grid.transitions` exactly."""
        return self.space.transitions()

    @property
    def n_slots(self):
        return self.users_xy.shape[0]

    @property
    def n_users(self):
        return self.users_xy.shape[1]

    def squared_horizontal_distances(self, slots):
        """Squared user-to-cell-centre horizontal distances, shape (len(slots), K, C), m^2.

        Plain squares rather than np.hypot, which is several times slower: at tens to hundreds of
        metres nothing can overflow.
        """
        users = self.users_xy[slots]
        cx, cy = self.grid.centres.T
        dx, dy = users[..., 0, None] - cx, users[..., 1, None] - cy
        return dx * dx + dy * dy

    def horizontal_distances(self, slots):
        """User-to-cell-centre horizontal distances, shape (len(slots), K, C), metres."""
        return np.sqrt(self.squared_horizontal_distances(slots))

    def distances(self, slots):
        """3D user-UAV distances to every state, shape (len(slots), K, L * C), metres (level-major,
        as :attr:`los`); each level's are ``sqrt(horizontal^2 + altitude^2)``."""
        squared = self.squared_horizontal_distances(slots)
        if len(self.altitudes_m) == 1:
            return np.sqrt(squared + self.uav_height_m**2)
        return np.sqrt(np.concatenate([squared + h**2 for h in self.altitudes_m], axis=-1))

    def los_fraction(self):
        """Share of (slot, user, state) links that are LoS."""
        return float(self.los.mean())

    def first_level(self):
        """The scenario at its first level only, the paper's H: LoS flags (N, K, C), the paper's
        maneuvers; itself when it has one level. For what shows the city at H (its figure, the
        notebooks' maps); the designs fly the whole scenario."""
        if len(self.altitudes_m) == 1:
            return self
        return Scenario(self.grid, self.uav_height_m, self.start_cell, self.buildings, self.users_xy,
                        self.los[..., :self.grid.n_cells])

    def save(self, path, meta):
        arrays = {
            "buildings": self.buildings,
            "users_xy": self.users_xy,
            "los": self.los,
            "area_m": np.float64(self.grid.area_m),
            "grid_cells": np.int64(self.grid.n),
            "step_cells": np.int64(self.grid.step_cells),
            "uav_height_m": np.float64(self.uav_height_m),
            "start_cell": np.int64(self.start_cell),
        }
        if len(self.altitudes_m) > 1 or self.maneuvers != "four":  # the paper's files keep their members
            arrays |= {"altitudes_m": np.array(self.altitudes_m), "maneuvers": np.array(self.maneuvers)}
        save_npz(path, arrays, meta)

    @classmethod
    def load(cls, path):
        a, _ = load_npz(path)
        grid = Grid(float(a["area_m"]), int(a["grid_cells"]), int(a["step_cells"]))
        extra = {"altitudes_m": tuple(a["altitudes_m"].tolist()), "maneuvers": str(a["maneuvers"])} if "maneuvers" in a else {}
        return cls(grid, float(a["uav_height_m"]), int(a["start_cell"]), a["buildings"], a["users_xy"], a["los"], **extra)


def compute_los(users_xy, grid, buildings, uav_height_m, chunk_slots=32, progress=None, altitudes_m=None):
    """LoS flags of every (slot, user, state) link, shape (N, K, L * C), computed in slot chunks.

    The flags are exactly :func:`~uavmaneuver.physics.geometry.line_of_sight`'s at each level's
    altitude, decided link by link by compiled code (:mod:`uavmaneuver.physics.sightlines`), about
    ten times faster than numpy's batches. `altitudes_m` (L,), m, defaults to ``(uav_height_m,)``:
    the paper's one level, whose table is then (N, K, C); the states are level-major, as in
    :class:`Scenario`. `progress(slots_done, n_slots)`, if given, is called after each chunk.
    """
    from .sightlines import los_flags  # compiled: importing this module needs no numba

    uav_height_m = check_uav_height(uav_height_m)
    levels = check_altitudes((uav_height_m,) if altitudes_m is None else altitudes_m, uav_height_m)
    boxes = np.ascontiguousarray(check_buildings(buildings))
    users_xy = np.ascontiguousarray(users_xy, dtype=float)
    cells = np.ascontiguousarray(grid.centres)
    n, k, c = users_xy.shape[0], users_xy.shape[1], grid.n_cells
    out = np.empty((n, k, len(levels) * c), dtype=bool)
    level_out = out if len(levels) == 1 else np.empty((min(chunk_slots, n), k, c), dtype=bool)
    for lo in range(0, n, chunk_slots):
        hi = min(lo + chunk_slots, n)
        for j, height in enumerate(levels):
            if len(levels) == 1:
                los_flags(users_xy[lo:hi], cells, boxes, height, out[lo:hi])
            else:  # the compiled loop fills a contiguous (T, K, C) block, copied into level j's columns
                los_flags(users_xy[lo:hi], cells, boxes, height, level_out[: hi - lo])
                out[lo:hi, :, j * c:(j + 1) * c] = level_out[: hi - lo]
        if progress is not None:
            progress(hi, n)
    return out


def build_buildings(cfg, root_seed, name):
    """Boxes from ``scenario.buildings``: an explicit list or a seeded Manhattan generator."""
    layout = cfg.get("layout")
    if layout == "explicit":
        return check_buildings(cfg["boxes"])
    if layout == "manhattan":
        rng = stream(root_seed, name, "layout", int(cfg.get("layout_seed", 0)))
        return manhattan_layout(
            rng, cfg["area_m"], cfg["block_m"], cfg["street_m"], cfg["height_m"],
            cfg.get("fill_probability", 1.0), cfg.get("height_std_m", 0.0),
        )
    if layout == "file":
        return load_buildings_csv(cfg["path"])
    raise ValueError(f"scenario.buildings.layout must be 'explicit', 'manhattan' or 'file', got {layout!r}")


def load_buildings_csv(path):
    """Boxes from a CSV file with a header ``xmin,ymin,xmax,ymax,height_m``."""
    try:
        boxes = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except OSError:
        raise ValueError(f"scenario.buildings.path: cannot read buildings file {path!r}") from None
    try:
        return check_buildings(boxes)
    except ValueError as err:
        raise ValueError(f"scenario.buildings.path ({path}): {err}") from None


def build_users(cfg, area_m, buildings, n_slots, root_seed, name):
    """User positions (N, K, 2) from ``scenario.users``."""
    mobility = cfg.get("mobility")
    speed = float(cfg["speed_m_per_slot"])
    if mobility == "waypoints":
        paths = cfg["waypoints"]
        if len(paths) == 0:
            raise ValueError("scenario.users.waypoints: need at least one user (K >= 1)")
        walks = [walk_polyline(p, speed, n_slots, cfg.get("at_end", "reverse")) for p in paths]
    elif mobility == "random_waypoint":
        k = int(cfg["n_users"])
        if k < 1:
            raise ValueError(f"scenario.users.n_users must be >= 1, got {k}")
        walks = [
            random_waypoint_walk(stream(root_seed, name, "users", int(cfg.get("users_seed", 0)), i), area_m, buildings, speed, n_slots)
            for i in range(k)
        ]
    else:
        raise ValueError(f"scenario.users.mobility must be 'waypoints' or 'random_waypoint', got {mobility!r}")
    users = np.stack(walks, axis=1)
    half = area_m / 2
    if np.any(np.abs(users) > half + 1e-9):
        raise ValueError(f"scenario.users: trajectories leave the area [-{half}, {half}] m")
    return users


def build_scenario(cfg, n_slots, root_seed, name, progress=None):
    """Build a :class:`Scenario` from the ``scenario`` config section.

    Parameters
    ----------
    cfg : dict
        ``area_m, grid_cells, step_m, uav_height_m, uav_start_m, buildings, users``; optional
        ``altitudes_m`` and ``maneuvers`` (:func:`~uavmaneuver.physics.maneuvers.scenario_space`).
    n_slots : int
        Horizon N.
    root_seed : int
    name : str
        Scenario name; random layouts and walks are keyed by it.
    progress : callable(slots_done, n_slots), optional
    """
    if int(n_slots) < 1:
        raise ValueError(f"horizon_slots must be >= 1, got {n_slots}")
    altitudes_m, maneuvers = scenario_space(cfg)
    area = float(cfg["area_m"])
    cell_m = area / cfg["grid_cells"]
    step_cells = cfg["step_m"] / cell_m
    if abs(step_cells - round(step_cells)) > 1e-9:
        raise ValueError(f"scenario.step_m ({cfg['step_m']}) must be a whole number of cells ({cell_m} m each)")
    grid = Grid(area, int(cfg["grid_cells"]), int(round(step_cells)))
    start = grid.cell_of(cfg["uav_start_m"], name="scenario.uav_start_m")
    buildings = build_buildings({**cfg["buildings"], "area_m": area}, root_seed, name)
    users = build_users(cfg["users"], area, buildings, int(n_slots), root_seed, name)
    height = float(cfg["uav_height_m"])
    los = compute_los(users, grid, buildings, height, progress=progress, altitudes_m=altitudes_m)
    return Scenario(grid, height, start, buildings, users, los, altitudes_m, maneuvers)


def users_in_buildings(scenario):
    """Fraction of (slot, user) positions inside a building footprint (should be 0 for a sane setup)."""
    return float(inside_footprints(scenario.users_xy, scenario.buildings).mean())

