"""Ground-user trajectories: given waypoints walked at constant speed, seeded random waypoints in
the free ground, or seeded walks along the streets of a city.

The UAV never sees these in advance; it learns only the current positions, slot by slot.
"""

import numpy as np

from .geometry import check_buildings, inside_footprints, segment_blocked

END_BEHAVIOURS = ("reverse", "stop", "loop")
#: Weights of going straight and of turning (left or right) at a crossing of the street walk.
STRAIGHT_WEIGHT, TURN_WEIGHT = 2.0, 1.0


def walk_polyline(waypoints, speed_m_per_slot, n_slots, at_end="reverse"):
    """Positions of a walker following `waypoints` at constant speed.

    Parameters
    ----------
    waypoints : ndarray, shape (W, 2), metres
    speed_m_per_slot : float, >= 0
    n_slots : int
    at_end : {"reverse", "stop", "loop"}
        What the walker does at the last waypoint: walk back, stay, or jump back to the first.

    Returns
    -------
    ndarray, shape (n_slots, 2)
    """
    pts = np.asarray(waypoints, float)
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 1:
        raise ValueError(f"waypoints must have shape (W, 2) with W >= 1, got {pts.shape}")
    if speed_m_per_slot < 0:
        raise ValueError(f"speed_m_per_slot must be >= 0, got {speed_m_per_slot}")
    if at_end not in END_BEHAVIOURS:
        raise ValueError(f"at_end must be one of {END_BEHAVIOURS}, got {at_end!r}")
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    total = cum[-1]
    s = speed_m_per_slot * np.arange(n_slots)
    if total == 0:
        return np.repeat(pts[:1], n_slots, axis=0)
    if at_end == "stop":
        s = np.minimum(s, total)
    elif at_end == "loop":
        s = np.mod(s, total)
    else:
        s = total - np.abs(np.mod(s, 2 * total) - total)
    return np.stack([np.interp(s, cum, pts[:, 0]), np.interp(s, cum, pts[:, 1])], axis=1)


def random_waypoints(rng, area_m, buildings, n_waypoints, max_tries=10_000):
    """Waypoints drawn uniformly in the free ground, each leg clear of every building footprint."""
    half = area_m / 2

    def free_point():
        for _ in range(max_tries):
            p = rng.uniform(-half, half, size=2)
            if not inside_footprints(p, buildings):
                return p
        raise ValueError("random_waypoints: found no free ground point; the area is fully built")

    points = [free_point()]
    while len(points) < n_waypoints:
        for _ in range(max_tries):
            p = free_point()
            start, end = np.append(points[-1], 0.0), np.append(p, 0.0)
            if not segment_blocked(start, end, buildings):
                points.append(p)
                break
        else:
            raise ValueError("random_waypoints: no building-free leg found; streets may be disconnected")
    return np.array(points)


def random_waypoint_walk(rng, area_m, buildings, speed_m_per_slot, n_slots, leg_m_estimate=None):
    """A random-waypoint walker (no pauses) that never crosses a building, shape (n_slots, 2)."""
    leg = leg_m_estimate or area_m / 3
    needed = int(np.ceil(speed_m_per_slot * n_slots / max(leg / 4, 1e-9))) + 2
    pts = random_waypoints(rng, area_m, buildings, max(needed, 2))
    return walk_polyline(pts, speed_m_per_slot, n_slots, at_end="stop")


def _gap_midlines(along, across, half):
    """Midpoints of the gaps left in [-half, half] by the intervals `along` (B, 2) of the boxes
    whose `across` interval (B, 2) meets [-half, half]."""
    meets = (across[:, 1] >= -half) & (across[:, 0] <= half) & (along[:, 1] >= -half) & (along[:, 0] <= half)
    iv = np.clip(along[meets], -half, half)
    iv = iv[np.argsort(iv[:, 0])]
    reach = np.concatenate([[-half], np.maximum.accumulate(iv[:, 1])])  # right end of the union so far
    following = np.concatenate([iv[:, 0], [half]])
    gap = following > reach
    return (reach[gap] + following[gap]) / 2


def street_centre_lines(area_m, buildings):
    """Centre lines of the streets that run straight across the whole area.

    A vertical line x = c is a street when it meets no footprint (of height > 0) between the two
    borders. Each maximal free gap in the footprints' x-extents gives one line, through the middle
    of the gap so that it keeps as far from the walls as it can; a gap along the border counts.
    In :func:`~uavmaneuver.physics.geometry.itu_city` and
    :func:`~uavmaneuver.physics.geometry.manhattan_layout` cities these are the lattice's streets; an
    irregular layout may have none (then use :func:`random_waypoint_walk`).

    Returns
    -------
    x_lines, y_lines : ndarray, shape (Vx,) and (Vy,)
        Sorted x of the vertical and y of the horizontal centre lines, metres, strictly inside
        ``(-area_m / 2, area_m / 2)``.
    """
    boxes = check_buildings(buildings)
    boxes = boxes[boxes[:, 4] > 0]
    half = area_m / 2
    return _gap_midlines(boxes[:, [0, 2]], boxes[:, [1, 3]], half), _gap_midlines(boxes[:, [1, 3]], boxes[:, [0, 2]], half)


def _street_start(rng, stops, n_x, n_y, half):
    """A walk's start on the street network of `stops` (per axis, the border ends and the
    crossings; `n_x`, `n_y` streets, area [-half, half]^2 m), drawing an integer, a uniform and an
    integer from `rng`: (start point (2,) m, the first node ahead [i, j], the axis walked along,
    the sign of the direction)."""
    line = int(rng.integers(n_x + n_y))
    axis = 1 if line < n_x else 0  # walking along a vertical line moves in y
    across = line + 1 if axis == 1 else line - n_x + 1
    along = rng.uniform(-half, half)
    sign = 1 if rng.integers(2) else -1
    if sign > 0:
        ahead = int(np.searchsorted(stops[axis], along, side="right"))
    else:
        ahead = int(np.searchsorted(stops[axis], along, side="left")) - 1
    if ahead < 0:  # started on the border facing out
        sign, ahead = 1, int(np.searchsorted(stops[axis], along, side="right"))
    node = [0, 0]
    node[axis], node[1 - axis] = ahead, across
    start = np.empty(2)
    start[axis], start[1 - axis] = along, stops[1 - axis][across]
    return start, node, axis, sign


def _street_options(stops, node, axis, sign):
    """(axis, sign, weight) of every street leaving `node` for a walker arriving along `axis` in
    direction `sign`: straight ahead, a turn, or back (weight 0)."""
    options = []
    for a in (0, 1):
        if not 0 < node[1 - a] < len(stops[1 - a]) - 1:
            continue  # no street along axis a through this node
        for s in (1, -1):
            if 0 <= node[a] + s < len(stops[a]):
                back = (a, s) == (axis, -sign)
                options.append((a, s, 0.0 if back else STRAIGHT_WEIGHT if a == axis else TURN_WEIGHT))
    return options


def street_waypoints(rng, area_m, buildings, length_m):
    """Turning points of a seeded walk of at least `length_m` metres along the street centre lines.

    The walker starts at a uniform random point of the street network (see
    :func:`street_centre_lines`), heading either way. At each crossing it goes straight, left or
    right with weights 2 : 1 : 1 (the Manhattan mobility model of ETSI TR 101 112, UMTS 30.03),
    renormalised over the streets that are there; it turns back only where a street ends at the
    border. Every leg lies on a centre line, so none crosses a building, and walkers keep to the
    middle of the street rather than brushing walls or cutting across open squares as
    :func:`random_waypoints` may.

    Parameters
    ----------
    rng : numpy.random.Generator
        Consumes two integers and one uniform for the start, then one uniform per crossing.
    area_m : float
    buildings : ndarray, shape (B, 5)
    length_m : float
        Path length to cover, m.

    Returns
    -------
    ndarray, shape (W, 2)
        Start point, then the crossings and border ends passed, metres.
    """
    x_lines, y_lines = street_centre_lines(area_m, buildings)
    lines = (x_lines, y_lines)
    if len(x_lines) + len(y_lines) == 0:
        raise ValueError(
            "street_waypoints: no street crosses the area (every straight line from border to border "
            "meets a building); use random_waypoint_walk for irregular layouts"
        )
    half = area_m / 2
    # Stops along each axis: the border ends and the crossings with the other axis's streets. A node
    # (i, j) indexes stops[0] x stops[1]; moving along axis a needs the other index on a street.
    stops = [np.concatenate([[-half], lines[a], [half]]) for a in (0, 1)]
    start, node, axis, sign = _street_start(rng, stops, len(x_lines), len(y_lines), half)
    points = [start, np.array([stops[0][node[0]], stops[1][node[1]]])]
    walked = float(np.linalg.norm(points[1] - points[0]))
    while walked < length_m:
        options = _street_options(stops, node, axis, sign)
        cum = np.cumsum([w for *_, w in options])
        u = rng.random()
        if cum[-1] > 0:
            axis, sign, _ = options[int(np.searchsorted(cum, u * cum[-1], side="right"))]
        else:
            sign = -sign  # a street ending at the border: turn back
        node[axis] += sign
        points.append(np.array([stops[0][node[0]], stops[1][node[1]]]))
        walked += abs(stops[axis][node[axis]] - stops[axis][node[axis] - sign])
    return np.array(points)


def street_walk(rng, area_m, buildings, speed_m_per_slot, n_slots):
    """Positions (n_slots, 2) of a walker on the city's streets (:func:`street_waypoints`) at
    constant speed; it keeps walking for the whole horizon."""
    if speed_m_per_slot < 0:
        raise ValueError(f"speed_m_per_slot must be >= 0, got {speed_m_per_slot}")
    pts = street_waypoints(rng, area_m, buildings, speed_m_per_slot * max(n_slots - 1, 0))
    return walk_polyline(pts, speed_m_per_slot, n_slots, at_end="stop")
