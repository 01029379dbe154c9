"""The Q-network designs as designs: flown by the runs on any maneuver set, by the city ensemble
only where the config's ``policies`` names them, and checked by the config like the others."""

import copy
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from uavmaneuver.agents.policies import make_policy
from uavmaneuver.agents.runs import run_policy
from uavmaneuver.ensembles.ensemble import run_cities, run_keys
from uavmaneuver.ensembles.specification import CitySpec
from uavmaneuver.names import NETWORK_LEARNERS
from uavmaneuver.pipeline import configuration

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))
from design_paths import tiny  # noqa: E402

FAMILY = "dense_urban_40m"


@pytest.fixture(scope="module")
def layered():
    return tiny(altitudes_m=(30.0, 45.0), maneuvers="full")


def test_both_designs_fly_full_at_two_levels(layered, channel, plos_expert, params, root_seed, scenario_name):
    common = dict(root_seed=root_seed, scenario_name=scenario_name, params=params, chunk_slots=64)
    runs = {"dqn": run_policy("dqn", layered, channel, [0, 1], **common),
            "enhanced_dqn": run_policy("enhanced_dqn", layered, channel, [0, 1], expert=plos_expert,
                                       episode_slots=20, **common)}
    nxt = layered.transitions()[0]
    for name, run in runs.items():
        states = layered.space.state(run["cell"].astype(int), run["level"].astype(int))
        assert states[:, 0].tolist() == [layered.start_cell] * 2
        one_move = (nxt[states[:, :-1]] == states[:, 1:, None]).any(axis=2)
        assert one_move.all(), name  # every slot's state is one of the 27 moves from the last
        assert set(np.unique(run["level"])) == {0, 1}, name  # it climbs and comes down
        assert np.isfinite(run["rate"]).all() and "q_final" not in run
    assert not np.array_equal(runs["dqn"]["cell"], runs["enhanced_dqn"]["cell"])


def test_the_pretrained_design_needs_its_expert(layered, channel, params):
    with pytest.raises(ValueError, match="enhanced_dqn.*expert"):
        make_policy("enhanced_dqn", layered, channel, params=params)
    with pytest.raises(ValueError, match="learning params"):
        make_policy("dqn", layered, channel)


def _config(policies=None):
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    cfg.update(horizon_slots=200, chunk_slots=64)
    cfg["figures"]["durations"] = [50, 200]
    cfg["learning_sweep"] = {"paper": {}}
    cfg["cities"] = {"families": {FAMILY: {"alpha": 0.5, "beta_per_km2": 300, "height_m": 40}}, "mc_samples": 4,
                     "pretrain_method": "value_iteration", "block_slots": 10, "headline": FAMILY}
    cfg["pretrain"]["episode_slots"] = 20
    if policies is not None:
        cfg["policies"] = policies
    return cfg


def test_the_city_ensemble_flies_them_only_where_policies_names_them():
    default = _config()
    assert CitySpec.from_config(default, FAMILY).networks == ()
    assert not set(run_keys(default, FAMILY)) & set(NETWORK_LEARNERS)
    named = _config(default["policies"] + ["enhanced_dqn", "dqn"])
    assert list(run_keys(named, FAMILY))[-2:] == ["enhanced_dqn", "dqn"]
    without, with_networks = run_cities(default, FAMILY, [0], [0, 1]), run_cities(named, FAMILY, [0], [0, 1])
    for key, value in without.items():  # the other designs' records are untouched
        if key != "policies":
            np.testing.assert_array_equal(with_networks[key], value, err_msg=key)
    for name in NETWORK_LEARNERS:
        blocks = with_networks[f"blocks__{name}"]
        assert blocks.shape == without["blocks__rl"].shape and np.isfinite(blocks).all()


def test_the_config_accepts_them_and_names_them_when_a_policy_is_unknown():
    cfg = _config()
    configuration._check_policies({**cfg, "policies": cfg["policies"] + ["dqn", "enhanced_dqn"]})
    studies = copy.deepcopy(cfg["studies"]) | {"policies": ["rl", "dqn"]}
    configuration._check_policies({**cfg, "studies": studies})
    with pytest.raises(ValueError, match="policies: unknown policy 'dqn2'.*enhanced_dqn"):
        configuration._check_policies({**cfg, "policies": cfg["policies"] + ["dqn2"]})
