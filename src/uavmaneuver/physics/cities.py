"""One city of a family of ITU-R P.1410 cities, as a :class:`~uavmaneuver.physics.scenario.Scenario`.

A family is a set of generator parameters (config ``cities.families.<family>``); its cities are
numbered, and city ``index`` is named ``<family>-<index>``. Every random stream of a city (layout,
users, channel, policies, fits) is keyed by that name, so the same (family, index) gives the same
city and the same draws whatever else runs in the process, and in whatever batch.
"""

import re

import numpy as np

from ..core.streams import stream
from .geometry import Grid, inside_footprints, itu_city
from .maneuvers import scenario_space
from .mobility import street_walk
from .scenario import Scenario, compute_los

_NAME = re.compile(r"[A-Za-z0-9._-]+")
#: Keys of a family's section (``cities.families.<family>``) that :func:`build_city` reads.
FAMILY_KEYS = ("alpha", "beta_per_km2", "height_m", "gamma_m", "jitter", "n_users", "speed_m_per_slot")


def city_name(family, index):
    """Name of city `index` (>= 0) of `family`, e.g. ``dense_urban_40m-07``; it keys the city's
    random streams and may serve as a file name (only ``[A-Za-z0-9._-]``)."""
    if not _NAME.fullmatch(str(family)):
        raise ValueError(f"city family name {family!r} may contain only letters, digits and . _ -")
    if int(index) != index or index < 0:
        raise ValueError(f"city index must be an integer >= 0, got {index!r}")
    return f"{family}-{int(index):02d}"


def build_city(family_cfg, scenario_cfg, n_slots, root_seed, family, index, progress=None):
    """Draw city `index` of `family`: buildings, street walks and the LoS flags of every link.

    Parameters
    ----------
    family_cfg : dict
        ``alpha`` (built-up share), ``beta_per_km2`` and exactly one of ``height_m`` (fixed
        heights, m) and ``gamma_m`` (Rayleigh scale, m), as in
        :func:`~uavmaneuver.physics.geometry.itu_city`; optional ``jitter`` (itu_city's default),
        ``n_users`` (K, default 3) and ``speed_m_per_slot`` (default the main scenario's).
    scenario_cfg : dict
        The main ``scenario`` section: ``area_m``, ``grid_cells``, ``step_m``, ``uav_height_m``,
        ``uav_start_m``, ``users.speed_m_per_slot`` and optionally ``altitudes_m`` and ``maneuvers``
        (the UAV's states and moves; its buildings and walks are not used).
    n_slots : int
        Horizon N.
    root_seed : int
    family : str
    index : int
    progress : callable(slots_done, n_slots), optional
        Passed to :func:`~uavmaneuver.physics.scenario.compute_los`.

    Returns
    -------
    Scenario
        ``users_xy`` (N, K, 2) m on seeded :func:`~uavmaneuver.physics.mobility.street_walk` walks
        (stream ``(name, "users", k)``), buildings from stream ``(name, "layout")``.
    """
    unknown = set(family_cfg) - set(FAMILY_KEYS)
    if unknown:
        raise ValueError(f"cities.families.{family}: unknown keys {sorted(unknown)}; allowed: {', '.join(FAMILY_KEYS)}")
    name = city_name(family, index)
    n_slots = int(n_slots)
    if n_slots < 1:
        raise ValueError(f"horizon_slots must be >= 1, got {n_slots}")
    area = float(scenario_cfg["area_m"])
    grid = Grid(area, int(scenario_cfg["grid_cells"]), _step_cells(scenario_cfg))
    start = grid.cell_of(scenario_cfg["uav_start_m"], name="scenario.uav_start_m")
    shape = {k: family_cfg[k] for k in ("height_m", "gamma_m", "jitter") if k in family_cfg}
    buildings = itu_city(stream(root_seed, name, "layout"), area, float(family_cfg["alpha"]),
                         float(family_cfg["beta_per_km2"]), **shape)
    speed = float(family_cfg.get("speed_m_per_slot", scenario_cfg["users"]["speed_m_per_slot"]))
    n_users = int(family_cfg.get("n_users", 3))
    if n_users < 1:
        raise ValueError(f"cities.families.{family}.n_users must be >= 1, got {n_users}")
    users = np.stack([street_walk(stream(root_seed, name, "users", k), area, buildings, speed, n_slots)
                      for k in range(n_users)], axis=1)  # (N, K, 2)
    height = float(scenario_cfg["uav_height_m"])
    altitudes_m, maneuvers = scenario_space(scenario_cfg)
    los = compute_los(users, grid, buildings, height, progress=progress, altitudes_m=altitudes_m)
    return Scenario(grid, height, start, buildings, users, los, altitudes_m, maneuvers)


def _step_cells(scenario_cfg):
    """The UAV's step in cells; raises unless ``step_m`` is a whole number of cells."""
    cell_m = float(scenario_cfg["area_m"]) / scenario_cfg["grid_cells"]
    cells = scenario_cfg["step_m"] / cell_m
    if abs(cells - round(cells)) > 1e-9:
        raise ValueError(f"scenario.step_m ({scenario_cfg['step_m']}) must be a whole number of cells ({cell_m} m each)")
    return int(round(cells))


def built_share(buildings, area_m):
    """Share of the square of side `area_m` (centred at the origin) covered by footprints of
    height > 0: the exact area of their union, overlaps counted once.

    The box edges cut the square into rectangles each wholly inside or outside the union, so
    testing their centres gives the union exactly.
    """
    half = area_m / 2
    boxes = np.asarray(buildings, float).reshape(-1, 5)
    boxes = boxes[boxes[:, 4] > 0]
    xs = np.unique(np.clip(np.concatenate([[-half, half], boxes[:, 0], boxes[:, 2]]), -half, half))
    ys = np.unique(np.clip(np.concatenate([[-half, half], boxes[:, 1], boxes[:, 3]]), -half, half))
    mx, my = np.meshgrid((xs[1:] + xs[:-1]) / 2, (ys[1:] + ys[:-1]) / 2, indexing="ij")
    covered = inside_footprints(np.stack([mx, my], axis=-1), boxes)  # (X - 1, Y - 1)
    return float((np.outer(np.diff(xs), np.diff(ys)) * covered).sum() / area_m**2)


def city_properties(scenario, heuristic_targets):
    """What sets a city apart, measured on it (reported next to every verdict).

    Parameters
    ----------
    scenario : Scenario
    heuristic_targets : ndarray of int, shape (N,)
        The heuristic's target cell per slot.

    Returns
    -------
    dict
        ``built_share`` (union of footprints / area), ``n_boxes`` (boxes, whole and clipped),
        ``los_share`` (mean LoS flag over (slot, user, cell) links) and ``heuristic_no_los_share``
        (share of slots in which no user sees a UAV over the heuristic's target cell).
    """
    targets = np.asarray(heuristic_targets, dtype=np.intp)
    seen = scenario.los[np.arange(scenario.n_slots), :, targets]  # (N, K)
    return {
        "built_share": built_share(scenario.buildings, scenario.grid.area_m),
        "n_boxes": len(scenario.buildings),
        "los_share": float(scenario.los.mean()),
        "heuristic_no_los_share": float((~seen.any(axis=1)).mean()),
    }
