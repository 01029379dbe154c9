"""The compiled LoS table gives exactly the flags of the numpy slab test, grazing cases included."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from uavmaneuver.names import MAIN_SCENARIO
from uavmaneuver.physics.geometry import line_of_sight
from uavmaneuver.physics.scenario import build_scenario, compute_los
from uavmaneuver.physics.sightlines import los_flags
from uavmaneuver.pipeline.configuration import scenario_section
from uavmaneuver.pipeline.validation import layered_config

TEST_CONFIG = Path(__file__).resolve().parents[1] / "config" / "test.yaml"


def compiled(users_xy, cells_xy, boxes, uav_height_m):
    """The compiled flags of users (N, K, 2) against UAV positions (C, 2)."""
    users_xy, cells_xy = np.asarray(users_xy, float), np.asarray(cells_xy, float)
    out = np.empty(users_xy.shape[:2] + cells_xy.shape[:1], dtype=bool)
    los_flags(users_xy, cells_xy, np.asarray(boxes, float).reshape(-1, 5), float(uav_height_m), out)
    return out


def numpy_flags(users_xy, cells_xy, boxes, uav_height_m):
    return line_of_sight(np.asarray(users_xy, float)[:, :, None], np.asarray(cells_xy, float)[None, None],
                         boxes, uav_height_m)


def lattice_city(rng, n_boxes, uav_height_m):
    """Boxes with corners on a half-metre lattice (walls, corners and end points coincide often),
    heights from zero to above the UAV, some at exact fractions of its altitude."""
    lo = rng.integers(-20, 16, size=(n_boxes, 2)) / 2
    size = rng.integers(0, 12, size=(n_boxes, 2)) / 2
    height = rng.choice([0.0, 0.25, 0.5, 1.0, 1.5], size=n_boxes) * uav_height_m
    floats = rng.random(n_boxes) < 0.3
    height[floats] = rng.uniform(0.0, 1.2 * uav_height_m, size=floats.sum())
    return np.column_stack([lo, lo + size, height])


def lattice_case(seed):
    """Users (N, K, 2) and UAV positions (C, 2) on the half-metre lattice of a random city: a user on
    a footprint's corner, one in a footprint, UAVs straight above users, and segments parallel to
    the x and the y axis."""
    rng = np.random.default_rng(seed)
    height = float(rng.choice([10.0, 20.0, 30.0]))
    boxes = lattice_city(rng, rng.integers(1, 9), height)
    users = rng.integers(-24, 25, size=(5, 3, 2)) / 2
    users[0, 0] = boxes[0, :2]
    users[0, 1] = (boxes[0, :2] + boxes[0, 2:4]) / 2
    cells = np.concatenate([rng.integers(-24, 25, size=(40, 2)) / 2, users[1]])
    cells[:5, 0] = users[2, 0, 0]
    cells[5:10, 1] = users[2, 1, 1]
    return users, cells, boxes, height


@pytest.mark.parametrize("seed", range(60))
def test_compiled_flags_equal_numpy_on_lattice_cities(seed):
    case = lattice_case(seed)
    np.testing.assert_array_equal(compiled(*case), numpy_flags(*case))


def test_lattice_cities_exercise_both_outcomes():
    assert 0.2 < np.mean([numpy_flags(*lattice_case(seed)).mean() for seed in range(60)]) < 0.9


GRAZING = [  # (user, uav, height, box, line of sight), from tests/test_geometry.py's edge cases
    ((-10, 0), (10, 20), 20.0, [0, 0, 10, 10, 10], False),  # touches the roof corner only
    ((-10, 0), (10, 20), 20.001, [0, 0, 10, 10, 10], True),
    ((-10, 0), (10, 20), 16.0, [0, 0, 10, 10, 10], False),  # grazes the vertical corner edge
    ((-10, 5), (10, 5), 20.0, [0, 0, 10, 10, 10], False),  # grazes the top edge
    ((-10, 10), (20, 10), 12.0, [0, 0, 10, 10, 10], False),  # slides along the wall plane
    ((-10, 10.001), (20, 10.001), 12.0, [0, 0, 10, 10, 10], True),
    ((5, 5), (30, 30), 20.0, [0, 0, 10, 10, 0], False),  # on a zero-height footprint
    ((0, 5), (-30, 5), 20.0, [0, 0, 10, 10, 0], False),  # on its border
    ((-0.01, 5), (5, 5), 20.0, [0, 0, 10, 10, 0], True),
    ((0, 5), (-30, 5), 30.0, [0, 0, 10, 10, 20], False),  # touching a wall, UAV on the near side
    ((-100, 5), (5, 5), 30.0, [0, 0, 10, 10, 40], False),  # UAV below the roof above the box
    ((-1, 5), (5, 5), 50.0, [0, 0, 10, 10, 8], True),
    ((5, 5), (5, 5), 50.0, [0, 0, 10, 10, 8], False),  # UAV straight above a user on a roof
    ((5, -1), (5, 5), 50.0, [0, 0, 10, 10, 8], True),  # vertical xy slab: moving in y only
]


@pytest.mark.parametrize("user, uav, height, box, expected", GRAZING)
def test_grazing_cases(user, uav, height, box, expected):
    flag = compiled([[user]], [uav], [box], height)[0, 0, 0]
    assert flag == bool(line_of_sight(np.array(user, float), np.array(uav, float), [box], height)) == expected


@settings(max_examples=200, deadline=None)
@given(
    boxes=st.lists(st.tuples(st.floats(-10, 10), st.floats(-10, 10), st.floats(0, 15), st.floats(0, 15),
                             st.floats(0, 60)), min_size=1, max_size=4),
    user=st.tuples(st.floats(-30, 30), st.floats(-30, 30)),
    uavs=st.lists(st.tuples(st.floats(-30, 30), st.floats(-30, 30)), min_size=1, max_size=6),
    height=st.floats(1, 60),
)
def test_compiled_flags_equal_numpy_property(boxes, user, uavs, height):
    boxes = np.array([[x, y, x + w, y + d, h] for x, y, w, d, h in boxes])
    uavs = np.array(uavs + [(user[0], uavs[0][1]), (uavs[0][0], user[1])])  # plus two axis-parallel segments
    users = np.array([[user]])
    np.testing.assert_array_equal(compiled(users, uavs, boxes, height), numpy_flags(users, uavs, boxes, height))


def test_no_buildings_means_line_of_sight_everywhere():
    assert compiled(np.zeros((2, 3, 2)), np.ones((4, 2)), np.zeros((0, 5)), 10.0).all()


# -- the scenario's table ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def test_config_scenario():
    """The main scenario of config/test.yaml (600 slots, 15 buildings, a 20 x 20 grid)."""
    config = layered_config(TEST_CONFIG)
    section, horizon = scenario_section(config, MAIN_SCENARIO)
    return build_scenario(section, horizon, config["root_seed"], MAIN_SCENARIO)


@pytest.mark.parametrize("which", ["tiny", "test.yaml"])
def test_scenario_table_equals_numpy_line_of_sight(which, scenario, test_config_scenario):
    sc = scenario if which == "tiny" else test_config_scenario
    expected = numpy_flags(sc.users_xy, sc.grid.centres, sc.buildings, sc.uav_height_m)
    np.testing.assert_array_equal(sc.los, expected)
    assert 0.05 < sc.los.mean() < 0.95


def test_compute_los_reports_progress_per_chunk_and_checks_its_inputs(scenario):
    calls = []
    args = (scenario.users_xy[:70], scenario.grid, scenario.buildings, scenario.uav_height_m)
    np.testing.assert_array_equal(compute_los(*args, chunk_slots=32, progress=lambda *a: calls.append(a)),
                                  scenario.los[:70])
    assert calls == [(32, 70), (64, 70), (70, 70)]
    with pytest.raises(ValueError, match="uav_height_m"):
        compute_los(scenario.users_xy, scenario.grid, scenario.buildings, 0.0)
    with pytest.raises(ValueError, match="xmin <= xmax"):
        compute_los(scenario.users_xy, scenario.grid, [[2, 0, 1, 1, 5]], 10.0)


def test_importing_the_scenario_module_loads_no_compiler():
    code = "import sys, uavmaneuver.physics.scenario; print('numba' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
