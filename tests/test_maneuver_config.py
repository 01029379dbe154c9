"""The config keys scenario.maneuvers and scenario.altitudes_m: checked before any job, absent
from what the paper's jobs see (so their provenance stays as it was), carried to the scenario and
the cities when set."""

from pathlib import Path

import pytest

from uavmaneuver.names import MAIN_SCENARIO
from uavmaneuver.physics.cities import build_city
from uavmaneuver.physics.maneuvers import scenario_space, without_paper_space
from uavmaneuver.pipeline.configuration import check_config, city_config, scenario_section
from uavmaneuver.pipeline.validation import layered_config

ROOT = Path(__file__).resolve().parents[1]
TEST_CONFIG, FULL = ROOT / "config" / "test.yaml", ROOT / "tests" / "data" / "full_two_levels.yaml"


def test_the_papers_jobs_see_the_scenario_section_they_saw_before_the_keys():
    config = layered_config()
    assert config["scenario"]["maneuvers"] == "four" and config["scenario"]["altitudes_m"] is None
    section, _ = scenario_section(config, MAIN_SCENARIO)
    before = {"area_m", "grid_cells", "step_m", "uav_height_m", "uav_start_m", "buildings", "users"}
    assert set(section) == before
    family = config["cities"]["headline"]
    assert set(city_config(config, family)["scenario"]) == before
    # one level written out is the paper's too
    assert set(without_paper_space({**config["scenario"], "altitudes_m": [100]})) == before


def test_a_layered_config_carries_its_levels_and_moves_to_the_scenario_and_the_cities(monkeypatch):
    monkeypatch.syspath_prepend(str(ROOT))  # the test config's plug-in
    config = layered_config(TEST_CONFIG, FULL)
    check_config(config)
    section, horizon = scenario_section(config, MAIN_SCENARIO)
    assert section["maneuvers"] == "full" and section["altitudes_m"] == [100, 120]
    assert scenario_space(section) == ((100.0, 120.0), "full")
    family = config["cities"]["headline"]
    cities = city_config(config, family)
    assert cities["scenario"]["maneuvers"] == "full"
    city = build_city(cities["cities"]["families"][family], cities["scenario"], 20, 1, family, 0)
    assert city.los.shape == (20, 3, 2 * city.grid.n_cells) and city.transitions()[0].shape[1] == 27


@pytest.mark.parametrize("scenario, message", [
    ({"maneuvers": "six"}, "scenario.maneuvers must be one of four, eight, vertical, full; got 'six'"),
    ({"altitudes_m": [90, 120], "maneuvers": "full"}, "scenario.altitudes_m must start at scenario.uav_height_m = 100"),
    ({"altitudes_m": [100, 120]}, "scenario.maneuvers = four never leaves the first"),
    ({"altitudes_m": [100, 120], "maneuvers": "eight"}, "scenario.maneuvers = eight never leaves the first"),
])
def test_bad_levels_and_moves_stop_the_config_check_naming_the_key(monkeypatch, scenario, message):
    monkeypatch.syspath_prepend(str(ROOT))
    config = layered_config(TEST_CONFIG, {"scenario": scenario})
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        check_config(config)
