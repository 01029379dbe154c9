"""Ground-user trajectories: waypoint walks, random waypoints, and the scenario's users section."""

import numpy as np
import pytest

from uavmaneuver.physics.geometry import inside_footprints, manhattan_layout, segment_blocked
from uavmaneuver.physics.mobility import random_waypoint_walk, random_waypoints, walk_polyline
from uavmaneuver.physics.scenario import build_scenario, users_in_buildings

SQUARE = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 4.0]])  # legs of 3 m and 4 m: 7 m in total


def point_at(waypoints, s):
    """Position after walking arc length s along the polyline (s clipped to [0, length])."""
    for a, b in zip(waypoints[:-1], waypoints[1:]):
        leg = float(np.linalg.norm(b - a))
        if s <= leg:
            return a + (b - a) * (s / leg)
        s -= leg
    return waypoints[-1]


@pytest.mark.parametrize("at_end, arc", [
    ("reverse", lambda s, L: L - abs(s % (2 * L) - L)),
    ("stop", lambda s, L: min(s, L)),
    ("loop", lambda s, L: s % L),
])
def test_walk_polyline_follows_the_waypoints_at_constant_speed(at_end, arc):
    speed, n = 0.3, 60
    pos = walk_polyline(SQUARE, speed, n, at_end)
    assert pos.shape == (n, 2)
    for i in range(n):
        np.testing.assert_allclose(pos[i], point_at(SQUARE, arc(speed * i, 7.0)), atol=1e-12)


def test_walk_polyline_reverse_turns_back_at_the_end():
    pos = walk_polyline(SQUARE, 1.0, 15, "reverse")
    np.testing.assert_allclose(pos[7], [3.0, 4.0])
    np.testing.assert_allclose(pos[14], [0.0, 0.0])
    np.testing.assert_allclose(pos[10], [3.0, 1.0])
    steps = np.linalg.norm(np.diff(pos, axis=0), axis=1)
    np.testing.assert_allclose(steps[steps > 0], 1.0)  # straight legs, unit speed, no corner cut here


def test_walk_polyline_stop_and_loop():
    stop = walk_polyline(SQUARE, 2.0, 8, "stop")
    np.testing.assert_allclose(stop[4:], np.repeat([[3.0, 4.0]], 4, axis=0))
    loop = walk_polyline(SQUARE, 1.0, 9, "loop")
    np.testing.assert_allclose(loop[7], [0.0, 0.0])
    np.testing.assert_allclose(loop[8], [1.0, 0.0])


def test_walk_polyline_degenerate_paths_stay_put():
    np.testing.assert_allclose(walk_polyline([[1.0, 2.0]], 1.0, 5), np.tile([1.0, 2.0], (5, 1)))
    np.testing.assert_allclose(walk_polyline(SQUARE, 0.0, 4), np.zeros((4, 2)))


def test_walk_polyline_rejects_bad_arguments():
    with pytest.raises(ValueError, match=r"waypoints must have shape \(W, 2\)"):
        walk_polyline([1.0, 2.0], 1.0, 5)
    with pytest.raises(ValueError, match=r"waypoints must have shape \(W, 2\)"):
        walk_polyline(np.zeros((0, 2)), 1.0, 5)
    with pytest.raises(ValueError, match="speed_m_per_slot"):
        walk_polyline(SQUARE, -1.0, 5)
    with pytest.raises(ValueError, match=r"at_end must be one of .*reverse.*stop.*loop.*'bounce'"):
        walk_polyline(SQUARE, 1.0, 5, "bounce")


def city():
    return manhattan_layout(np.random.default_rng(0), 100.0, 15.0, 5.0, 20.0, fill_probability=0.7)


def test_random_waypoints_avoid_buildings_and_are_seeded():
    boxes = city()
    pts = random_waypoints(np.random.default_rng(3), 100.0, boxes, 12)
    assert pts.shape == (12, 2)
    assert np.all(np.abs(pts) <= 50.0)
    assert not inside_footprints(pts, boxes).any()
    legs = segment_blocked(np.c_[pts[:-1], np.zeros(11)], np.c_[pts[1:], np.zeros(11)], boxes)
    assert not legs.any()
    np.testing.assert_array_equal(pts, random_waypoints(np.random.default_rng(3), 100.0, boxes, 12))
    assert not np.array_equal(pts, random_waypoints(np.random.default_rng(4), 100.0, boxes, 12))


def test_random_waypoints_on_a_fully_built_area_raise():
    with pytest.raises(ValueError, match="no free ground"):
        random_waypoints(np.random.default_rng(0), 10.0, np.array([[-6.0, -6.0, 6.0, 6.0, 5.0]]), 2, max_tries=50)


def test_random_waypoint_walk_never_enters_a_building():
    boxes = city()
    walk = random_waypoint_walk(np.random.default_rng(8), 100.0, boxes, 1.5, 200)
    assert walk.shape == (200, 2)
    assert np.all(np.abs(walk) <= 50.0 + 1e-9)
    assert not inside_footprints(walk, boxes).any()
    steps = np.linalg.norm(np.diff(walk, axis=0), axis=1)
    assert np.all(steps <= 1.5 + 1e-9)
    assert np.median(steps) == pytest.approx(1.5)  # it keeps walking for the whole horizon


# -- the scenario's users section -----------------------------------------------------------

def test_waypoint_users_in_a_scenario(scenario, scenario_cfg):
    assert scenario.users_xy.shape == (300, 3, 2)
    for k, path in enumerate(scenario_cfg["users"]["waypoints"]):
        np.testing.assert_array_equal(scenario.users_xy[:, k], walk_polyline(path, 1.0, 300, "reverse"))
    assert users_in_buildings(scenario) == 0.0


def test_random_waypoint_users_in_a_scenario(scenario_cfg):
    scenario_cfg["buildings"] = {"layout": "manhattan", "block_m": 10.0, "street_m": 10.0, "height_m": 20.0}
    scenario_cfg["users"] = {"mobility": "random_waypoint", "n_users": 4, "speed_m_per_slot": 1.0}
    sc = build_scenario(scenario_cfg, 80, 5, "rw")
    assert sc.users_xy.shape == (80, 4, 2)
    assert users_in_buildings(sc) == 0.0
    again = build_scenario(scenario_cfg, 80, 5, "rw")
    np.testing.assert_array_equal(sc.users_xy, again.users_xy)
    other = build_scenario(scenario_cfg, 80, 5, "rw2")  # walks are keyed by the scenario name
    assert not np.array_equal(sc.users_xy, other.users_xy)
    # users are independent streams: no two users walk the same path
    assert len({sc.users_xy[:, k].tobytes() for k in range(4)}) == 4


def test_users_leaving_the_area_raise(scenario_cfg):
    scenario_cfg["users"]["waypoints"][1] = [[0.0, -28.0], [35.0, -28.0]]  # x = 35 > 30
    with pytest.raises(ValueError, match=r"scenario\.users.*leave the area \[-30\.0, 30\.0\]"):
        build_scenario(scenario_cfg, 300, 1, "x")


def test_no_users_raise(scenario_cfg):
    scenario_cfg["users"]["waypoints"] = []
    with pytest.raises(ValueError, match=r"scenario\.users\.waypoints.*K >= 1"):
        build_scenario(scenario_cfg, 50, 1, "x")
    scenario_cfg["users"] = {"mobility": "random_waypoint", "n_users": 0, "speed_m_per_slot": 1.0}
    with pytest.raises(ValueError, match=r"scenario\.users\.n_users must be >= 1, got 0"):
        build_scenario(scenario_cfg, 50, 1, "x")


def test_unknown_mobility_names_the_allowed_values(scenario_cfg):
    scenario_cfg["users"]["mobility"] = "levy"
    with pytest.raises(ValueError, match=r"scenario\.users\.mobility.*'waypoints' or 'random_waypoint'.*'levy'"):
        build_scenario(scenario_cfg, 50, 1, "x")
