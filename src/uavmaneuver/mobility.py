"""Ground-user trajectories: given waypoints walked at constant speed, or seeded random waypoints.

The UAV never sees these in advance; it learns only the current positions, slot by slot.
"""

import numpy as np

from .geometry import inside_footprints, segment_blocked

END_BEHAVIOURS = ("reverse", "stop", "loop")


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
