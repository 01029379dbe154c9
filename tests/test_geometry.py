"""Line of sight against a brute-force point sampler, its edge cases, and the UAV grid."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from uavmaneuver.physics.geometry import (
    ACTION_STEPS,
    ACTIONS,
    Grid,
    check_buildings,
    inside_footprints,
    line_of_sight,
    manhattan_layout,
    segment_blocked,
)
from uavmaneuver.physics.scenario import compute_los

N_SAMPLES = 20_000
#: hover, left (-x), right (+x), forward (+y), backward (-y), as in the paper
STEPS = [(0, 0), (-1, 0), (1, 0), (0, 1), (0, -1)]


# -- brute force ---------------------------------------------------------------

def max_depth(start, end, boxes, n_samples=N_SAMPLES):
    """Deepest penetration of `n_samples + 1` evenly spaced segment points into any closed box.

    Depth of a point in a box is the smallest distance to one of its six faces, negative outside
    (then its magnitude is at most the Euclidean distance to the box). A point is in the closed box
    exactly when its depth is >= 0.
    """
    t = np.linspace(0.0, 1.0, n_samples + 1)[:, None]
    p = np.asarray(start, float) + t * (np.asarray(end, float) - np.asarray(start, float))  # (P, 3)
    best = -np.inf
    for xmin, ymin, xmax, ymax, h in boxes:
        depth = np.minimum.reduce([
            p[:, 0] - xmin, xmax - p[:, 0], p[:, 1] - ymin, ymax - p[:, 1], p[:, 2], h - p[:, 2],
        ])
        best = max(best, float(depth.max()))
    return best


def agrees_with_sampling(blocked, start, end, boxes, n_samples=N_SAMPLES):
    """True if the exact answer `blocked` is consistent with the sampled segment.

    A sample strictly inside a box (deeper than rounding) proves the segment blocked. An exactly
    blocked segment must come within half a sample spacing of a box, since the point where it
    touches is at most that far from the nearest sample.
    """
    depth = max_depth(start, end, boxes, n_samples)
    length = float(np.linalg.norm(np.subtract(end, start)))
    margin = 0.5 * length / n_samples + 1e-9
    if blocked:
        return depth >= -margin
    return depth < 1e-9


def random_city(rng, n_boxes):
    """Boxes on an integer lattice (so walls, roofs and end points often coincide) plus some floats."""
    lo = rng.integers(-20, 15, size=(n_boxes, 2))
    size = rng.integers(0, 12, size=(n_boxes, 2))
    height = rng.choice([0.0, 5.0, 10.0, 20.0, 30.0, 45.0], size=n_boxes)
    boxes = np.column_stack([lo, lo + size, height]).astype(float)
    jitter = rng.random(n_boxes) < 0.3
    boxes[jitter, :4] += rng.uniform(-0.5, 0.5, size=(jitter.sum(), 4)) * [1, 1, 0, 0]
    boxes[:, 2] = np.maximum(boxes[:, 2], boxes[:, 0])
    boxes[:, 3] = np.maximum(boxes[:, 3], boxes[:, 1])
    return boxes


def test_line_of_sight_matches_dense_sampling_on_random_cities():
    rng = np.random.default_rng(2024)
    n_blocked = n_clear = 0
    for _ in range(150):
        boxes = random_city(rng, rng.integers(1, 5))
        user = rng.integers(-25, 26, size=2).astype(float)
        if rng.random() < 0.5:
            user += rng.uniform(-0.5, 0.5, size=2)
        uav = rng.integers(-25, 26, size=2).astype(float)
        height = float(rng.choice([10.0, 20.0, 30.0, 40.0]))
        blocked = not bool(line_of_sight(user, uav, boxes, height))
        start, end = np.append(user, 0.0), np.append(uav, height)
        assert agrees_with_sampling(blocked, start, end, boxes), (boxes, user, uav, height, blocked)
        n_blocked += blocked
        n_clear += not blocked
    assert n_blocked > 20 and n_clear > 20  # both outcomes are exercised


def test_segment_blocked_matches_dense_sampling_for_general_3d_segments():
    rng = np.random.default_rng(77)
    outcomes = []
    for _ in range(150):
        boxes = random_city(rng, rng.integers(1, 5))
        start = np.append(rng.integers(-25, 26, size=2), rng.choice([0.0, 5.0, 20.0])).astype(float)
        end = np.append(rng.integers(-25, 26, size=2), rng.choice([0.0, 10.0, 30.0, 50.0])).astype(float)
        blocked = bool(segment_blocked(start, end, boxes))
        assert agrees_with_sampling(blocked, start, end, boxes), (boxes, start, end, blocked)
        outcomes.append(blocked)
    assert 20 < sum(outcomes) < 130


@settings(max_examples=150, deadline=None)
@given(
    box=st.tuples(
        st.floats(-10, 10), st.floats(-10, 10), st.floats(0, 15), st.floats(0, 15), st.floats(0, 40),
    ),
    user=st.tuples(st.floats(-30, 30), st.floats(-30, 30)),
    uav=st.tuples(st.floats(-30, 30), st.floats(-30, 30)),
    height=st.floats(1, 60),
)
def test_line_of_sight_matches_sampling_property(box, user, uav, height):
    xmin, ymin, w, d, h = box
    boxes = np.array([[xmin, ymin, xmin + w, ymin + d, h]])
    blocked = not bool(line_of_sight(np.array(user), np.array(uav), boxes, height))
    assert agrees_with_sampling(blocked, (*user, 0.0), (*uav, height), boxes, n_samples=4000)
    # the general 3D segment test gives the same answer on a ground-to-UAV segment
    assert bool(segment_blocked((*user, 0.0), (*uav, height), boxes)) == blocked


# -- edge cases ------------------------------------------------------------------

BOX = np.array([[0.0, 0.0, 10.0, 10.0, 10.0]])  # a 10 m cube at the origin corner


def los(user, uav, height, boxes=BOX):
    return bool(line_of_sight(np.array(user, float), np.array(uav, float), boxes, height))


def test_segment_touching_only_the_top_corner_counts_as_blocked():
    # xy path (-10, 0) -> (10, 20) touches the footprint only at its corner (0, 10), at t = 0.5,
    # where the segment is at z = H / 2: exactly the roof corner for H = 20.
    assert not los((-10, 0), (10, 20), 20.0)
    assert los((-10, 0), (10, 20), 20.001)  # slightly higher passes over the corner
    assert not los((-10, 0), (10, 20), 19.0)  # lower hits the vertical corner edge


def test_segment_grazing_the_vertical_corner_edge_counts_as_blocked():
    # same xy path; with H = 25 the corner is passed at z = 12.5, above the 10 m roof
    assert los((-10, 0), (10, 20), 25.0)
    # H = 16 -> touches the vertical edge x = 0, y = 10 at z = 8, inside [0, 10]
    assert not los((-10, 0), (10, 20), 16.0)
    # moving the path 1 mm off the corner clears it at any height
    assert los((-10, 0.001), (10, 20.001), 16.0)


def test_segment_grazing_the_top_edge_counts_as_blocked():
    # xy path along y = 5 crosses x = 0 at t = 0.5, at z = H / 2 = 10 = roof height: touches the
    # top edge (0, 5, 10) and is above the roof afterwards.
    assert not los((-10, 5), (10, 5), 20.0)
    assert los((-10, 5), (10, 5), 20.002)


def test_segment_sliding_along_a_wall_plane_counts_as_blocked():
    # the xy path runs in the plane y = 10 of the box's wall, below the roof over x in [0, 10]
    assert not los((-10, 10), (20, 10), 12.0)
    assert los((-10, 10.001), (20, 10.001), 12.0)


def test_uav_straight_above_a_roof():
    tall = np.array([[0.0, 0.0, 10.0, 10.0, 20.0]])
    uav = (5.0, 5.0)
    # far user: the segment enters the footprint at t = 100 / 105, at z = 47.6 m above the 20 m roof
    assert los((-100.0, 5.0), uav, 50.0, tall)
    # user right next to the wall: the segment crosses the wall at z = 50 / 6 = 8.3 m
    assert not los((-1.0, 5.0), uav, 50.0, tall)
    # the crossing height is H * 1 / (1 + 5) for a user 1 m away: it clears a roof below that
    low = np.array([[0.0, 0.0, 10.0, 10.0, 8.0]])
    assert los((-1.0, 5.0), uav, 50.0, low)


def test_uav_lower_than_roof_straight_above_the_box_is_blocked():
    # a UAV "inside" a 40 m building at 30 m altitude: any user sees a blocked link
    tall = np.array([[0.0, 0.0, 10.0, 10.0, 40.0]])
    assert not los((-100.0, 5.0), (5.0, 5.0), 30.0, tall)


def test_zero_height_box_blocks_only_users_on_its_footprint():
    flat = np.array([[0.0, 0.0, 10.0, 10.0, 0.0]])
    assert not los((5.0, 5.0), (30.0, 30.0), 20.0, flat)  # user on the footprint
    assert not los((0.0, 5.0), (-30.0, 5.0), 20.0, flat)  # on its border (closed box)
    assert los((-0.01, 5.0), (5.0, 5.0), 20.0, flat)  # next to it, even with the UAV above it
    assert los((-5.0, -5.0), (15.0, 15.0), 20.0, flat)  # segment passes over it


def test_user_touching_a_wall_is_blocked():
    tall = np.array([[0.0, 0.0, 10.0, 10.0, 20.0]])
    # UAV on the far side of the building
    assert not los((0.0, 5.0), (30.0, 5.0), 30.0, tall)
    # the user's own position lies on the closed box, so the segment touches it whatever the side
    assert not los((0.0, 5.0), (-30.0, 5.0), 30.0, tall)
    # 1 cm away from the wall with the UAV on the near side: clear
    assert los((-0.01, 5.0), (-30.0, 5.0), 30.0, tall)
    # ... and on the far side still blocked
    assert not los((-0.01, 5.0), (30.0, 5.0), 30.0, tall)


def test_no_buildings_means_line_of_sight_everywhere():
    out = line_of_sight(np.zeros((4, 2)), np.ones((4, 2)), np.zeros((0, 5)), 10.0)
    assert out.shape == (4,) and out.all()
    assert line_of_sight(np.zeros(2), np.ones(2), [], 10.0)


def test_uav_height_must_be_positive():
    with pytest.raises(ValueError, match="uav_height_m"):
        line_of_sight(np.zeros(2), np.ones(2), BOX, 0.0)


# -- broadcasting ------------------------------------------------------------------

def test_line_of_sight_broadcasts_users_against_cells():
    rng = np.random.default_rng(5)
    boxes = random_city(rng, 4)
    users = rng.uniform(-25, 25, size=(7, 2))
    cells = rng.uniform(-25, 25, size=(9, 2))
    grid = line_of_sight(users[:, None, :], cells[None, :, :], boxes, 25.0)
    assert grid.shape == (7, 9) and grid.dtype == bool
    loop = np.array([[line_of_sight(u, c, boxes, 25.0) for c in cells] for u in users])
    np.testing.assert_array_equal(grid, loop)
    assert 0 < grid.sum() < grid.size
    # a leading batch axis on one side only, and the reversed roles
    batched = line_of_sight(users[None, :, None, :], cells[None, None, :, :], boxes, 25.0)
    assert batched.shape == (1, 7, 9)
    np.testing.assert_array_equal(batched[0], grid)
    assert line_of_sight(users[0], cells, boxes, 25.0).shape == (9,)
    assert np.ndim(line_of_sight(users[0], cells[0], boxes, 25.0)) == 0


def test_segment_blocked_broadcasts_and_agrees_with_line_of_sight():
    rng = np.random.default_rng(6)
    boxes = random_city(rng, 4)
    users = rng.uniform(-25, 25, size=(5, 2))
    cells = rng.uniform(-25, 25, size=(8, 2))
    height = 22.0
    start = np.concatenate([users, np.zeros((5, 1))], axis=1)[:, None, :]  # (5, 1, 3)
    end = np.concatenate([cells, np.full((8, 1), height)], axis=1)[None, :, :]  # (1, 8, 3)
    blocked = segment_blocked(start, end, boxes)
    assert blocked.shape == (5, 8)
    np.testing.assert_array_equal(blocked, ~line_of_sight(users[:, None], cells[None], boxes, height))
    # direction does not matter
    np.testing.assert_array_equal(segment_blocked(end, start, boxes), blocked)


def test_horizontal_segment_at_roof_height_and_above():
    boxes = np.array([[0.0, 0.0, 10.0, 10.0, 10.0]])
    assert segment_blocked((-5, 5, 10.0), (15, 5, 10.0), boxes)  # slides over the roof: touches
    assert not segment_blocked((-5, 5, 10.01), (15, 5, 10.01), boxes)
    assert segment_blocked((-5, 5, 0.0), (15, 5, 0.0), boxes)  # on the ground, through the box
    assert not segment_blocked((-5, 5, 0.0), (-1, 5, 0.0), boxes)  # stops short of the wall
    assert segment_blocked((-5, 5, 0.0), (0, 5, 0.0), boxes)  # ends on the wall


# -- buildings validation and footprints ---------------------------------------------

@pytest.mark.parametrize("bad", [
    [[0, 0, 1, 1]],
    [0, 0, 1, 1, 5],
    np.zeros((2, 6)),
    np.zeros((1, 5, 1)),
])
def test_check_buildings_rejects_wrong_shapes(bad):
    with pytest.raises(ValueError, match=r"buildings must have shape \(B, 5\).*xmin, ymin, xmax, ymax, height_m"):
        check_buildings(bad)


def test_check_buildings_rejects_negative_height():
    with pytest.raises(ValueError, match=r"height_m.*>= 0"):
        check_buildings([[0, 0, 1, 1, -2]])
    with pytest.raises(ValueError, match="height_m"):
        line_of_sight(np.zeros(2), np.ones(2), [[0, 0, 1, 1, -2]], 10.0)


def test_check_buildings_rejects_inverted_boxes():
    with pytest.raises(ValueError, match="xmin <= xmax"):
        check_buildings([[2, 0, 1, 1, 5]])
    with pytest.raises(ValueError, match="ymin <= ymax"):
        check_buildings([[0, 2, 1, 1, 5]])
    with pytest.raises(ValueError, match="xmin <= xmax"):
        segment_blocked(np.zeros(3), np.ones(3), [[2, 0, 1, 1, 5]])


def test_check_buildings_rejects_non_finite_values():
    with pytest.raises(ValueError, match="finite"):
        check_buildings([[0, 0, np.nan, 1, 5]])


def test_check_buildings_returns_float_array():
    out = check_buildings([[0, 0, 1, 1, 5]])
    assert out.dtype == float and out.shape == (1, 5)
    assert check_buildings([]).shape == (0, 5)


def test_inside_footprints_closed_and_ignores_flat_boxes():
    boxes = np.array([[0.0, 0.0, 10.0, 10.0, 5.0], [20.0, 20.0, 30.0, 30.0, 0.0]])
    pts = np.array([[5, 5], [0, 10], [10.0001, 5], [25, 25], [-1, -1]], float)
    np.testing.assert_array_equal(inside_footprints(pts, boxes), [True, True, False, False, False])
    assert inside_footprints(pts[None], boxes).shape == (1, 5)


# -- grid ---------------------------------------------------------------------------

def test_grid_centres_and_cell_of_round_trip():
    grid = Grid(60.0, 6)
    c = grid.centres
    assert c.shape == (36, 2)
    np.testing.assert_allclose(c[0], [-25, -25])
    np.testing.assert_allclose(c[1], [-15, -25])  # index = iy * n + ix: x varies fastest
    np.testing.assert_allclose(c[6], [-25, -15])
    np.testing.assert_allclose(c[35], [25, 25])
    for i, xy in enumerate(c):
        assert grid.cell_of(xy) == i
    for bad in ([0.0, 0.0], [-25.0, -24.0], [35.0, 25.0], [-35.0, -25.0]):
        with pytest.raises(ValueError, match="not a cell centre"):
            grid.cell_of(bad, name="uav_start_m")


def test_grid_rejects_bad_sizes():
    with pytest.raises(ValueError, match="area_m"):
        Grid(0.0, 3)
    with pytest.raises(ValueError, match="grid_cells"):
        Grid(10.0, 0)
    with pytest.raises(ValueError, match="grid_cells"):
        Grid(10.0, 2.5)
    with pytest.raises(ValueError, match="step"):
        Grid(10.0, 3, 0)


@pytest.mark.parametrize("n, step", [(3, 1), (6, 1), (6, 2), (5, 3)])
def test_transitions_move_by_the_action_or_stay_off_grid(n, step):
    grid = Grid(10.0 * n, n, step)
    nxt, off = grid.transitions()
    assert nxt.shape == off.shape == (n * n, len(ACTIONS))
    assert ACTIONS == ("hover", "left", "right", "forward", "backward")
    centres = grid.centres
    for c in range(n * n):
        for a, (dx, dy) in enumerate(STEPS):
            target = centres[c] + grid.cell_m * step * np.array([dx, dy])
            inside = np.all(np.abs(target) < grid.area_m / 2)
            assert off[c, a] == (not inside)
            expected = grid.cell_of(target) if inside else c
            assert nxt[c, a] == expected
    assert not off[:, 0].any() and (nxt[:, 0] == np.arange(n * n)).all()
    np.testing.assert_array_equal(ACTION_STEPS, STEPS)


# -- manhattan layout -------------------------------------------------------------------

def test_manhattan_layout_blocks_are_separated_by_streets():
    rng = np.random.default_rng(1)
    boxes = manhattan_layout(rng, 200.0, 30.0, 10.0, 40.0)
    assert boxes.shape == (25, 5)  # floor(200 / 40) = 5 blocks per axis, all filled
    np.testing.assert_allclose(boxes[:, 2] - boxes[:, 0], 30.0)
    np.testing.assert_allclose(boxes[:, 4], 40.0)
    assert boxes[:, :4].min() >= -100 and boxes[:, :4].max() <= 100
    xs = np.unique(boxes[:, 0])
    np.testing.assert_allclose(np.diff(xs), 40.0)
    # half a street at each border, centred
    np.testing.assert_allclose(xs[0] + 100.0, 100.0 - (xs[-1] + 30.0))
    np.testing.assert_allclose(xs[0], -95.0)


def test_manhattan_layout_fill_and_heights_are_seeded():
    a = manhattan_layout(np.random.default_rng(3), 200.0, 30.0, 10.0, 40.0, 0.5, 10.0)
    b = manhattan_layout(np.random.default_rng(3), 200.0, 30.0, 10.0, 40.0, 0.5, 10.0)
    np.testing.assert_array_equal(a, b)
    assert 0 < len(a) < 25
    assert a[:, 4].min() >= 1.0 and a[:, 4].std() > 0
    assert len(manhattan_layout(np.random.default_rng(3), 200.0, 30.0, 10.0, 40.0, 0.0)) == 0


def test_manhattan_layout_rejects_bad_arguments():
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError, match="fill_probability"):
        manhattan_layout(rng, 100.0, 10.0, 5.0, 20.0, fill_probability=1.5)
    with pytest.raises(ValueError, match="block_m"):
        manhattan_layout(rng, 100.0, 0.0, 5.0, 20.0)
    with pytest.raises(ValueError, match="does not fit"):
        manhattan_layout(rng, 10.0, 20.0, 5.0, 20.0)


# -- the scenario's LoS table -------------------------------------------------------------

def test_scenario_los_table_matches_pointwise_line_of_sight(scenario):
    assert scenario.los.shape == (scenario.n_slots, scenario.n_users, scenario.grid.n_cells)
    assert 0.2 < scenario.los_fraction() < 0.95  # the boxes block a real share of the links
    centres = scenario.grid.centres
    rng = np.random.default_rng(0)
    for n in rng.integers(0, scenario.n_slots, size=25):
        for k in range(scenario.n_users):
            for c in range(scenario.grid.n_cells):
                start = np.append(scenario.users_xy[n, k], 0.0)
                end = np.append(centres[c], scenario.uav_height_m)
                assert scenario.los[n, k, c] == (not segment_blocked(start, end, scenario.buildings))


def test_compute_los_does_not_depend_on_the_chunk_size(scenario):
    args = (scenario.users_xy, scenario.grid, scenario.buildings, scenario.uav_height_m)
    np.testing.assert_array_equal(compute_los(*args, chunk_slots=7), scenario.los)
    np.testing.assert_array_equal(compute_los(*args, chunk_slots=1000), scenario.los)


def test_fast_and_general_slab_paths_agree():
    """A batch with one axis-parallel segment takes the general path; alone, each oblique segment
    takes the fast path. Both must classify every segment the same, grazing cases included."""
    rng = np.random.default_rng(11)
    boxes = np.array([[-20, -20, 0, 10, 40], [5, -10, 25, 30, 15], [-40, 20, -30, 40, 60]], float)
    users = rng.integers(-50, 51, size=(400, 2)).astype(float)  # integer grid: many exact touches
    uavs = rng.integers(-50, 51, size=(400, 2)).astype(float)
    uavs[0, 0] = users[0, 0]  # one segment parallel to the y axis forces the general path
    batch = line_of_sight(users, uavs, boxes, 50.0)
    oblique = (users[:, 0] != uavs[:, 0]) & (users[:, 1] != uavs[:, 1])
    singles = np.array([line_of_sight(u, q, boxes, 50.0) for u, q in zip(users[oblique], uavs[oblique])])
    assert np.array_equal(batch[oblique], singles)
