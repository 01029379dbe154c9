"""Cities of a family as scenarios, and every policy run on a batch of them: each city's results
depend only on its name and seeds (not on the batch), and are the pipeline's own runs, summarised."""

import copy
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import yaml

from uavmaneuver.agents.learning import pretrain, pretrain_rng
from uavmaneuver.agents.policies import make_policy, simulate
from uavmaneuver.agents.runs import run_policy
from uavmaneuver.analysis.aggregate import duration_table
from uavmaneuver.core.artifacts import load_npz, save_npz
from uavmaneuver.core.streams import stream
from uavmaneuver.ensembles.ensemble import SHARED_KEYS, merge_batches, run_cities, run_keys, summarise
from uavmaneuver.names import CITY_LEARNERS, DEFAULT_EXPERT, LEARNERS, POLICIES, REFERENCES
from uavmaneuver.physics.channel import fit_los_probability
from uavmaneuver.physics.cities import build_city, built_share, city_name, city_properties
from uavmaneuver.physics.environment import Environment
from uavmaneuver.physics.geometry import Grid, inside_footprints, line_of_sight
from uavmaneuver.physics.scenario import Scenario, compute_los
from uavmaneuver.pipeline.configuration import channel_model, expert_model, learning_params, learning_section

ROOT = Path(__file__).resolve().parents[1]
FAMILY = "dense_urban_40m"
SEEDS = np.arange(4)
CITIES = [0, 1, 2]


@pytest.fixture(scope="module")
def config():
    """The main config over 200 slots (chunks of 64 slots, so runs cross chunk borders), with the
    headline family and a Rayleigh-height one."""
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    cfg.update(horizon_slots=200, chunk_slots=64)
    cfg["figures"]["durations"] = [50, 100, 200]
    cfg["cities"] = {
        "families": {FAMILY: {"alpha": 0.5, "beta_per_km2": 300, "height_m": 40},
                     "urban": {"alpha": 0.3, "beta_per_km2": 500, "gamma_m": 15, "n_users": 2,
                               "speed_m_per_slot": 0.5, "jitter": 1.0}},
        "mc_samples": 4, "pretrain_method": "value_iteration", "block_slots": 10,
    }
    return cfg


@pytest.fixture(scope="module")
def batch(config):
    """Cities 0, 1, 2 of the headline family, seeds 0-3, in one call."""
    return run_cities(config, FAMILY, CITIES, SEEDS)


def city(config, index, family=FAMILY):
    return build_city(config["cities"]["families"][family], config["scenario"], config["horizon_slots"],
                      config["root_seed"], family, index)


def summary_of(run, config, n_users):
    return summarise(run["rate"], run["los_users"], config["figures"]["durations"], 10, n_users)


def assert_summaries_equal(batch, row, key, summary, seed_rows=slice(None)):
    for name, values in summary.items():
        np.testing.assert_array_equal(batch[f"{name}__{key}"][row][seed_rows], values, err_msg=f"{name}__{key}")


# -- one city ------------------------------------------------------------------------------------

def test_city_names():
    assert city_name(FAMILY, 7) == "dense_urban_40m-07"
    assert city_name("urban", 123) == "urban-123"
    for family, index in (("dense urban", 0), ("a/b", 0), (FAMILY, -1), (FAMILY, 1.5)):
        with pytest.raises(ValueError):
            city_name(family, index)


def test_a_city_is_seeded_by_its_name(config):
    a, b = city(config, 3), city(config, 3)
    for field in ("buildings", "users_xy", "los"):
        np.testing.assert_array_equal(getattr(a, field), getattr(b, field))
    assert not np.array_equal(a.buildings, city(config, 4).buildings)
    assert a.users_xy.shape == (200, 3, 2) and a.los.shape == (200, 3, 400)
    assert a.start_cell == a.grid.cell_of(config["scenario"]["uav_start_m"])
    assert not inside_footprints(a.users_xy, a.buildings).any()
    steps = np.linalg.norm(np.diff(a.users_xy, axis=0), axis=-1)  # shorter only across a corner
    speed = config["scenario"]["users"]["speed_m_per_slot"]
    assert np.all(steps <= speed + 1e-9) and np.median(steps) == pytest.approx(speed)
    np.testing.assert_array_equal(a.buildings[:, 4], 40.0)


def test_family_options(config):
    sc = city(config, 0, family="urban")
    assert sc.n_users == 2
    assert len(np.unique(sc.buildings[:, 4])) == len(sc.buildings)  # Rayleigh heights
    steps = np.linalg.norm(np.diff(sc.users_xy, axis=0), axis=-1)
    assert np.median(steps) == pytest.approx(0.5)  # shorter only where a walk turns at a crossing
    with pytest.raises(ValueError, match="unknown keys"):
        build_city({"alpha": 0.5, "beta_per_km2": 300, "height_m": 40, "hieght": 1}, config["scenario"], 10, 1, FAMILY, 0)


def test_built_share_is_the_union_of_footprints():
    # on a 0.5 m lattice, so that a raster of cell centres measures the union exactly
    boxes = np.array([[-10, -10, 5, 2.5, 20], [0, 0, 12, 8, 30], [20, 20, 40, 40, 10], [-25, 10, -20, 20, 0]])
    area = 60.0
    centres = np.arange(-area / 2 + 0.25, area / 2, 0.5)
    xy = np.stack(np.meshgrid(centres, centres), axis=-1)
    brute = inside_footprints(xy, boxes).mean()  # the third box is clipped, the fourth has no height
    assert built_share(boxes, area) == pytest.approx(brute, abs=1e-12)
    assert built_share(np.zeros((0, 5)), area) == 0.0


def test_city_properties_against_brute_force():
    grid = Grid(60.0, 6)
    boxes = np.array([[-20.0, 0, -8, 12, 40], [5, -18, 15, -6, 20], [10, 8, 22, 20, 15]])
    rng = np.random.default_rng(5)
    users = rng.uniform(-30, 30, size=(7, 2, 2))
    sc = Scenario(grid, 30.0, 0, boxes, users, compute_los(users, grid, boxes, 30.0))
    targets = rng.integers(0, grid.n_cells, 7)
    props = city_properties(sc, targets)
    links = [[[bool(line_of_sight(users[n, k], grid.centres[c], boxes, 30.0)) for c in range(36)] for k in range(2)]
             for n in range(7)]
    links = np.array(links)
    assert props["los_share"] == pytest.approx(links.mean(), abs=1e-15)
    none_seen = [not any(links[n, k, targets[n]] for k in range(2)) for n in range(7)]
    assert props["heuristic_no_los_share"] == pytest.approx(np.mean(none_seen), abs=1e-15)
    assert props["n_boxes"] == 3
    area = sum((x1 - x0) * (y1 - y0) for x0, y0, x1, y1, _ in boxes)  # disjoint boxes
    assert props["built_share"] == pytest.approx(area / 3600)


# -- the batch -----------------------------------------------------------------------------------

def test_summary_names_shapes_and_types(batch, config, tmp_path):
    runs = run_keys(config)
    assert runs == CITY_LEARNERS + REFERENCES + ("sweep.alpha0.1", "sweep.alpha0.6", "sweep.gamma0.5",
                                                 "sweep.gamma0.99", "sweep.epsilon0.5", "sweep.epsilon0.1")
    assert batch["policies"].tolist() == list(runs) and batch["policies"].dtype.kind == "U"
    assert str(batch["family"]) == FAMILY and int(batch["block_slots"]) == 10
    np.testing.assert_array_equal(batch["seeds"], SEEDS)
    np.testing.assert_array_equal(batch["cities"], CITIES)
    for run in runs:
        assert batch[f"prefix__{run}"].shape == (3, 4, 3) and batch[f"prefix__{run}"].dtype == np.float64
        for name in ("blocks", "majority"):
            assert batch[f"{name}__{run}"].shape == (3, 4, 20) and batch[f"{name}__{run}"].dtype == np.float32
    assert np.all((batch["majority__oracle"] >= 0) & (batch["majority__oracle"] <= 1))
    for key in ("built_share", "los_share", "heuristic_no_los_share", "fit_C", "fit_D"):
        assert batch[key].shape == (3,) and batch[key].dtype == np.float64
    assert batch["n_boxes"].dtype == np.int64
    # the pipeline's artifact format keeps every name (dots included) and needs no pickle
    save_npz(tmp_path / "batch.npz", batch, {"family": FAMILY})
    loaded, _ = load_npz(tmp_path / "batch.npz")
    assert set(loaded) == set(batch)
    for key, values in batch.items():
        np.testing.assert_array_equal(loaded[key], values)
        assert loaded[key].dtype == values.dtype


def test_the_main_pipeline_names_do_not_change():
    assert "enhanced_fitted" not in POLICIES and LEARNERS == ("rl", "enhanced_plos", "enhanced_los")
    assert DEFAULT_EXPERT["enhanced_fitted"] == "fitted"


def test_results_do_not_depend_on_the_batch(batch, config):
    """City by city, in another order, or with other seeds beside it: the same bits."""
    alone = run_cities(config, FAMILY, [2, 0], SEEDS)
    merged = merge_batches([alone, run_cities(config, FAMILY, [1], SEEDS)])
    assert set(merged) == set(batch)
    for key, values in batch.items():
        np.testing.assert_array_equal(merged[key], values, err_msg=key)
    other_seeds = run_cities(config, FAMILY, [1], [3, 1])
    for run in run_keys(config):
        for name in ("prefix", "blocks", "majority"):
            key = f"{name}__{run}"
            np.testing.assert_array_equal(other_seeds[key][0], batch[key][1][[3, 1]], err_msg=key)


def test_merge_batches_refuses_what_does_not_fit(batch, config):
    with pytest.raises(ValueError, match="appears in two batches"):
        merge_batches([batch, batch])
    other = copy.copy(batch)
    other["seeds"] = SEEDS + 1
    with pytest.raises(ValueError, match="differ"):
        merge_batches([batch, other])
    with pytest.raises(ValueError):
        merge_batches([])
    assert set(SHARED_KEYS) <= set(batch)


def test_a_city_is_the_pipelines_runs_summarised(batch, config):
    """The heuristic, a learner and a sweep set run as the pipeline runs them (run_policy, with a
    fresh environment each) give the batch's summaries; the prefix means are the duration table's."""
    index, root = 1, config["root_seed"]
    sc, name, channel = city(config, index), city_name(FAMILY, index), channel_model(config)
    common = dict(root_seed=root, scenario_name=name, chunk_slots=config["chunk_slots"])
    plos = expert_model(config, "plos")
    heuristic = run_policy("heuristic", sc, channel, SEEDS, expert=plos, **common)
    assert_summaries_equal(batch, index, "heuristic", summary_of(heuristic, config, 3))
    table = duration_table({"heuristic": heuristic}, config["figures"]["durations"])
    np.testing.assert_allclose(batch["prefix__heuristic"][index].mean(axis=0), table["throughput_bps_hz_mean"], rtol=1e-12)
    for set_name, key in (("paper", "enhanced_plos"), ("alpha0.6", "sweep.alpha0.6"), ("gamma0.5", "sweep.gamma0.5")):
        q0, _ = pretrain(sc, channel, plos, learning_params(config, set_name), "value_iteration", config["pretrain"],
                         pretrain_rng(root, name, "plos", set_name))
        run = run_policy("enhanced_plos", sc, channel, SEEDS, params=learning_section(config, set_name), q0=q0, **common)
        assert_summaries_equal(batch, index, key, summary_of(run, config, 3))
    rates = heuristic["rate"].astype(float)
    blocks = np.array([[rates[s, b * 10:(b + 1) * 10].sum() / 10 for b in range(20)] for s in range(4)])
    np.testing.assert_allclose(batch["blocks__heuristic"][index], blocks, rtol=1e-6)
    majority = (heuristic["los_users"] >= 2).reshape(4, 20, 10).mean(axis=2)
    np.testing.assert_array_equal(batch["majority__heuristic"][index], majority.astype(np.float32))


def test_enhanced_fitted_starts_from_the_fitted_expert(batch, config):
    index, root = 2, config["root_seed"]
    sc, name, channel = city(config, index), city_name(FAMILY, index), channel_model(config)
    fit_c, fit_d = fit_los_probability(sc.buildings, sc.uav_height_m, sc.grid.area_m, stream(root, name, "fit"))
    assert (batch["fit_C"][index], batch["fit_D"][index]) == (fit_c, fit_d)
    plos = expert_model(config, "plos")
    fitted = replace(plos, C=fit_c, D=fit_d)
    assert not math.isclose(fit_d, plos.D)
    params = learning_params(config)
    q_fit, _ = pretrain(sc, channel, fitted, params, "value_iteration", config["pretrain"],
                        pretrain_rng(root, name, "fitted", "paper"))
    q_plos, _ = pretrain(sc, channel, plos, params, "value_iteration", config["pretrain"],
                         pretrain_rng(root, name, "plos", "paper"))
    assert not np.allclose(q_fit, q_plos)
    env = Environment(sc, channel, SEEDS, root, name, config["chunk_slots"])
    agent = make_policy("enhanced_plos", sc, channel, params=learning_section(config), q0=q_fit)
    assert_summaries_equal(batch, index, "enhanced_fitted", summary_of(simulate(agent, env, "enhanced_fitted"), config, 3))
    assert not np.array_equal(batch["blocks__enhanced_fitted"][index], batch["blocks__enhanced_plos"][index])


def test_one_environment_serves_every_policy(config):
    """Each run draws the channel streams from their start: reusing an Environment is a fresh one."""
    sc, name, channel = city(config, 0), city_name(FAMILY, 0), channel_model(config)
    shared = Environment(sc, channel, SEEDS, config["root_seed"], name, config["chunk_slots"])
    plos = expert_model(config, "plos")

    def run(policy, env):
        q0 = np.zeros((sc.grid.n_cells, 5)) if policy == "rl" else None
        agent = make_policy(policy, sc, channel, params=learning_section(config), q0=q0, expert=plos)
        return simulate(agent, env, policy)

    first = [run(p, shared) for p in ("heuristic", "rl", "random")]
    again = [run(p, shared) for p in ("random", "heuristic", "rl")]
    for policy, a, b in zip(("heuristic", "rl", "random"), first, again[1:] + again[:1]):
        fresh = run(policy, Environment(sc, channel, SEEDS, config["root_seed"], name, config["chunk_slots"]))
        for key in ("rate", "cell", "los_users"):
            np.testing.assert_array_equal(a[key], fresh[key], err_msg=f"{policy} {key}")
            np.testing.assert_array_equal(b[key], fresh[key], err_msg=f"{policy} {key}")


def test_summarise_checks_blocks_and_durations():
    rate, los = np.ones((2, 30), np.float32), np.zeros((2, 30), np.int8)
    with pytest.raises(ValueError, match="block_slots"):
        summarise(rate, los, [10], 7, 3)
    with pytest.raises(ValueError, match="durations"):
        summarise(rate, los, [31], 10, 3)
    out = summarise(rate, los + 2, [10, 30], 10, 3)
    np.testing.assert_array_equal(out["prefix"], 1.0)
    np.testing.assert_array_equal(out["majority"], 1.0)
