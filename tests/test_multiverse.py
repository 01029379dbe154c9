"""The multiverse: specifications parsed and named once, paired by common random numbers, decided by
the one claims engine; the joint sample, the favourable pick and the robustness wording as
pre-registered (config/README.md, "The multiverse")."""

import copy
import itertools
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from uavmaneuver.analysis.ensemble_claims import evaluate_ensemble_claims
from uavmaneuver.analysis.multiverse import (
    ANALYSIS_KEYS,
    Choices,
    MultiverseUnavailable,
    Specification,
    claims_settings,
    pick_favourable,
    robustness_table,
    same_reading,
    specification_table,
    wording,
)
from uavmaneuver.core.keypaths import key_path_problem, set_key_path, spec_id
from uavmaneuver.core.streams import stream
from uavmaneuver.ensembles.ensemble import run_cities, run_specs
from uavmaneuver.ensembles.specification import CitySpec

ROOT = Path(__file__).resolve().parents[1]
FAMILY = "dense_urban_40m"


@pytest.fixture(scope="module")
def config():
    return yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


@pytest.fixture(scope="module")
def small(config):
    """The main config over 200 slots, 2 seeds, the headline family only, one plug-in-free sweep."""
    cfg = copy.deepcopy(config)
    cfg.update(horizon_slots=200, chunk_slots=64)
    cfg["figures"]["durations"] = [50, 100, 200]
    cfg["learning_sweep"] = {"paper": {}, "alpha0.1": {"alpha": 0.1}}
    cfg["cities"] = {"families": {FAMILY: cfg["cities"]["families"][FAMILY]}, "mc_samples": 4,
                     "pretrain_method": "value_iteration", "block_slots": 10}
    return cfg


# --- the specification ----------------------------------------------------------------------------


def test_spec_names_are_stable_distinct_and_order_free():
    a = [("learning.offgrid_penalty", 10), ("channel.los.rician_k_db", 15)]
    assert spec_id(a) == spec_id(a[::-1]) == spec_id(dict(a))
    assert spec_id(a) != spec_id([("learning.offgrid_penalty", 1), ("channel.los.rician_k_db", 15)])
    assert spec_id([("pretrain.budget_episodes", None)]) != spec_id([("pretrain.budget_episodes", 20)])
    assert spec_id(a).startswith("spec-") and len(spec_id(a)) == 15


def test_every_specification_of_the_config_has_its_own_name(config):
    choices = Choices.from_config(config)
    specs = [choices.preregistered(), *choices.one_at_a_time(), *choices.joint_sample(config["root_seed"])]
    named = {s.readings: s.spec_id for s in specs}
    assert len(set(named.values())) == len(named)


def test_readings_set_the_key_paths_they_name(config):
    spec = CitySpec.from_config(config, FAMILY, [("learning.offgrid_penalty", 1), ("channel.los.rician_k_db", 3),
                                                 ("channel.shadowing_spread", "std_db"),
                                                 ("scenario.users.speed_m_per_slot", 1.0),
                                                 ("pretrain.budget_episodes", 20)])
    assert all(p.offgrid_penalty == 1 for p in spec.learning.values())
    assert spec.channel.los.rician_k_db == 3 and spec.channel.nlos.shadowing_std_db == 5.0  # std read as 5 dB
    assert spec.scenario["users"]["speed_m_per_slot"] == 1.0 and spec.pretrain.budget_episodes == 20
    base = CitySpec.from_config(config, FAMILY)
    assert base.channel.nlos.shadowing_std_db == pytest.approx(np.sqrt(5)) and base.pretrain.budget_episodes is None
    assert base.city_key(3) != spec.city_key(3) and base.city_key(3) == CitySpec.from_config(
        config, FAMILY, [("learning.offgrid_penalty", 1)]).city_key(3)


@pytest.mark.parametrize("path, value, message", [
    ("learning.no_such_key", 1, "learning.no_such_key"),
    ("nosection.offgrid_penalty", 1, "nosection"),
    ("pretrain.budget_episodes", 0, "pretrain.budget_episodes"),
    ("channel.shadowing_spread", "sigma", "channel.shadowing_spread"),
    ("learning.epsilon_decay_per_slot", -1.0, "learning.epsilon_decay_per_slot"),
])
def test_a_bad_reading_fails_naming_its_key(config, path, value, message):
    with pytest.raises(ValueError, match=message.replace(".", r"\.")) as err:
        CitySpec.from_config(config, FAMILY, [(path, value)])
    assert "\n" not in str(err.value)


def test_choices_are_checked_against_the_config(config):
    bad = copy.deepcopy(config)
    bad["multiverse"]["choices"]["learning.offgrid_penalty"] = [1, 10]
    with pytest.raises(ValueError, match=r"multiverse\.choices\.learning\.offgrid_penalty: the first"):
        Choices.from_config(bad)
    bad = copy.deepcopy(config)
    bad["multiverse"]["analysis"]["figures.moving_average_slots"] = [200, 105]
    with pytest.raises(ValueError, match=r"figures\.moving_average_slots: readings \[105\].*block_slots"):
        Choices.from_config(bad)
    bad = copy.deepcopy(config)
    bad["multiverse"]["joint"]["samples"] = 10_000
    with pytest.raises(ValueError, match=r"multiverse\.joint\.samples"):
        Choices.from_config(bad)


@pytest.fixture(scope="module")
def schema():
    from uavmaneuver.pipeline.validation import read_yaml

    return read_yaml(ROOT / "workflow" / "schemas" / "config.schema.yaml")


def with_choice(config, group, path, readings):
    bad = copy.deepcopy(config)
    bad["multiverse"][group][path] = readings
    return bad


@pytest.mark.parametrize("readings, twice", [([10, 10.0, 1], "10 and 10.0"), ([10, 1, "1"], "1 and '1'"),
                                             ([10, 30, 30.0], "30 and 30.0")])
def test_one_reading_written_twice_is_refused(config, schema, readings, twice):
    """Readings that are one value for the tables (same_reading) cannot be two specifications: an
    error of the section itself, whatever config it stands in."""
    with pytest.raises(ValueError, match="need at least two distinct readings") as err:
        Choices.from_config(with_choice(config, "choices", "learning.offgrid_penalty", readings), schema)
    assert not isinstance(err.value, MultiverseUnavailable) and f"({twice} are one reading)" in str(err.value)


def test_a_typo_in_a_key_path_is_an_error_of_the_section(config, schema):
    bad = with_choice(config, "choices", "learning.alphaa", [0.3, 0.5])
    with pytest.raises(ValueError, match=r"multiverse\.choices\.learning\.alphaa: .*did you mean 'learning\.alpha'") \
            as err:
        Choices.from_config(bad, schema)
    assert not isinstance(err.value, MultiverseUnavailable)


@pytest.mark.parametrize("path, problem", [
    ("channel.los.rician_k_db", None), ("experts.plos.C", None), ("pretrain.budget_episodes", None),
    ("cities.families.any_name.alpha", None),
    ("channel.los.ricianx", "'channel.los.ricianx' is not a known key (did you mean 'channel.los.rician_k_db'?)"),
    ("experts.plos.Cc", "(did you mean 'experts.plos.C'?); allowed under experts.plos: C, D, alpha, beta_db, eta, kind"),
    ("horizon_slots.x", "'horizon_slots.x' is not a known key; horizon_slots has no keys"),
])
def test_key_paths_are_checked_against_the_schema(schema, path, problem):
    found = key_path_problem(schema, path)
    assert found is None if problem is None else problem in found, found


def test_only_three_keys_are_analysis_only(config):
    with pytest.raises(ValueError, match="under these 3 keys only: claims.convergence_tolerance, "
                                         "figures.moving_average_slots, claims.final_window_slots") as err:
        Choices.from_config(with_choice(config, "analysis", "learning.alpha", [0.3, 0.5]))
    assert "multiverse.choices" in str(err.value) and len(ANALYSIS_KEYS) == 3


def test_a_sound_section_that_does_not_fit_the_config_is_unavailable_not_wrong(config, schema):
    """A layered config that changes a pre-registered value, or the curves' resolution, leaves the
    multiverse undefined for it (the rest of the workflow runs); the section is not at fault."""
    changed = copy.deepcopy(config)
    changed["learning"]["offgrid_penalty"] = 20
    with pytest.raises(MultiverseUnavailable, match="offgrid_penalty: the first"):
        Choices.from_config(changed, schema)
    coarse = copy.deepcopy(config)
    coarse["cities"]["block_slots"] = 300
    with pytest.raises(MultiverseUnavailable, match="multiples of cities.block_slots"):
        Choices.from_config(coarse, schema)
    assert Choices.from_config(config, schema) == Choices.from_config(config)


def test_the_designs_have_their_pre_registered_sizes(config):
    choices = Choices.from_config(config)
    one = choices.one_at_a_time()
    sim = [s for s in one if s.simulation(choices) != choices.preregistered().simulation(choices)]
    assert len(one) == 19 and len(sim) == 13  # every non-pre-registered reading; 13 of them simulated
    base = dict(choices.preregistered().readings)
    assert all(sum(not same_reading(v, base[k]) for k, v in s.readings) == 1 for s in one)


def test_joint_sample_is_seeded_without_replacement_and_reproducible(config):
    choices = Choices.from_config(config)
    first, again = choices.joint_sample(20210), choices.joint_sample(20210)
    assert first == again and len(first) == 64
    combos = [s.simulation(choices) for s in first]
    assert len(set(combos)) == 64  # without replacement
    assert first != choices.joint_sample(1)
    # the pre-registered draw: index picks, then one analysis reading per choice, from one stream
    rng = stream(20210, "multiverse", "joint")
    product = list(itertools.product(*choices.simulation.values()))
    picked = rng.choice(len(product), 64, replace=False)
    for spec, i in zip(first, picked):
        assert spec.simulation(choices) == tuple(zip(choices.simulation, product[i]))
        drawn = [v[int(rng.integers(len(v)))] for v in choices.analysis.values()]
        assert [v for _, v in spec.analysis(choices)] == drawn


# --- common random numbers and the shared city build -------------------------------------------


@pytest.fixture(scope="module")
def paired(small):
    specs = {"base": CitySpec.from_config(small, FAMILY), "penalty": CitySpec.from_config(
        small, FAMILY, [("learning.offgrid_penalty", 1)]), "k3": CitySpec.from_config(
        small, FAMILY, [("channel.los.rician_k_db", 3)])}
    return run_specs(specs, [0, 1], [0, 1])


def test_a_learning_choice_leaves_every_other_run_unchanged(paired):
    base, other = paired["base"], paired["penalty"]
    for run in ("heuristic", "oracle", "static_best", "random"):
        for part in ("prefix", "blocks", "majority"):
            np.testing.assert_array_equal(base[f"{part}__{run}"], other[f"{part}__{run}"])
    # the penalty reaches the learners (over 200 slots only some fly differently: a greedy choice
    # changes only where the smaller penalty reorders the actions)
    learners = [k for k in base if k.startswith("blocks__") and ("enhanced" in k or "sweep" in k or k.endswith("rl"))]
    assert any(not np.array_equal(base[k], other[k]) for k in learners)


def test_a_fading_choice_keeps_the_flight_of_a_channel_blind_policy(paired):
    """The heuristic flies the same path whatever the K-factor (same city, same draws, other
    fading): the LoS shares it sees are equal, the rates are not."""
    base, k3 = paired["base"], paired["k3"]
    np.testing.assert_array_equal(base["majority__heuristic"], k3["majority__heuristic"])
    assert not np.array_equal(base["blocks__heuristic"], k3["blocks__heuristic"])


def test_sharing_a_batch_changes_no_result(small, paired):
    """Each specification run alone (nothing shared) equals its run inside the shared batch."""
    for name, readings in (("penalty", [("learning.offgrid_penalty", 1)]), ("k3", [("channel.los.rician_k_db", 3)])):
        alone = run_cities(CitySpec.from_config(small, FAMILY, readings), FAMILY, [0, 1], [0, 1])
        assert set(alone) == set(paired[name])
        for key in alone:
            np.testing.assert_array_equal(alone[key], paired[name][key], err_msg=f"{name} {key}")


def test_a_finished_batch_serves_the_runs_it_shares(small, paired):
    """Given the base batch, a penalty specification takes the base's channel-only runs from it
    (a planted offset shows they were taken, not simulated) and simulates its learners."""
    base = CitySpec.from_config(small, FAMILY)
    planted = {**paired["base"], "blocks__oracle": paired["base"]["blocks__oracle"] + 1}
    penalty = CitySpec.from_config(small, FAMILY, [("learning.offgrid_penalty", 1)])
    out = run_specs({"penalty": penalty}, [0, 1], [0, 1], finished=[(base, planted)])["penalty"]
    np.testing.assert_array_equal(out["blocks__oracle"], planted["blocks__oracle"])
    for key in paired["penalty"]:
        if key != "blocks__oracle":
            np.testing.assert_array_equal(out[key], paired["penalty"][key], err_msg=key)


def test_value_iteration_tables_are_shared_where_gamma_and_penalty_agree(small, monkeypatch):
    """No pre-training depends on epsilon, and the exact one only on gamma and the penalty: the
    paper's set and alpha0.1 share a table, and so does a specification that changes epsilon's
    decay, whose results still equal its own run alone; a changed penalty trains its own tables;
    episodes (a budget) are shared between specifications that differ in epsilon only, never
    between sets (each has its own stream)."""
    import uavmaneuver.ensembles.city as ensemble  # the module whose pre-training the runs call

    calls = []
    real = ensemble.pretrain

    def counting(scenario, channel, expert, params, *args, **kwargs):
        calls.append((expert, params))
        return real(scenario, channel, expert, params, *args, **kwargs)

    monkeypatch.setattr(ensemble, "pretrain", counting)
    base = CitySpec.from_config(small, FAMILY)
    decay = CitySpec.from_config(small, FAMILY, [("learning.epsilon_decay_per_slot", 0.002)])
    run_specs({"base": base}, [0], [0])
    alone = len(calls)
    assert alone == 3  # plos (paper and alpha0.1), los, fitted
    calls.clear()
    shared = run_specs({"base": base, "decay": decay}, [0], [0])
    assert len(calls) == alone
    monkeypatch.setattr(ensemble, "pretrain", real)
    own = run_specs({"decay": decay}, [0], [0])["decay"]
    for key in own:
        np.testing.assert_array_equal(own[key], shared["decay"][key], err_msg=key)
    monkeypatch.setattr(ensemble, "pretrain", counting)
    calls.clear()
    run_specs({"base": base, "penalty": CitySpec.from_config(small, FAMILY, [("learning.offgrid_penalty", 1)])},
              [0], [0])
    assert len(calls) == 2 * alone
    budget = CitySpec.from_config(small, FAMILY, [("pretrain.budget_episodes", 2)])
    budget_decay = CitySpec.from_config(small, FAMILY, [("pretrain.budget_episodes", 2),
                                                        ("learning.epsilon_decay_per_slot", 0.002)])
    calls.clear()
    shared = run_specs({"budget": budget, "budget_decay": budget_decay}, [0], [0])
    assert len(calls) == alone + 1  # alpha0.1 trains episodes of its own; epsilon changes none
    monkeypatch.setattr(ensemble, "pretrain", real)
    own = run_specs({"budget_decay": budget_decay}, [0], [0])["budget_decay"]
    for key in own:
        np.testing.assert_array_equal(own[key], shared["budget_decay"][key], err_msg=key)


def test_a_pretraining_budget_runs_exactly_its_episodes(small):
    from uavmaneuver.agents.learning import pretrain
    from uavmaneuver.physics.cities import build_city

    spec = CitySpec.from_config(small, FAMILY, [("pretrain.budget_episodes", 3)])
    sc = build_city(spec.family_params, spec.scenario, spec.horizon_slots, 1, FAMILY, 0)
    params, expert = spec.learning["paper"], spec.experts["plos"]
    q, info = pretrain(sc, spec.channel, expert, params, "value_iteration", spec.pretrain.section(),
                       np.random.default_rng(0))
    assert info == {"method": "q_learning", "episodes": 3}
    # 3 episodes of 400 slots touch at most 1,200 (cell, action) pairs: most of the table stays 0
    assert 0 < np.count_nonzero(q) <= 3 * spec.pretrain.episode_slots


# --- analysis-only choices: recomputed from stored curves, known answers ------------------------


def synthetic(block_slots=10, n_blocks=100):
    """Two cities x two seeds whose learner curves reach 0.97 of the oracle at block 30 and 1.0 at
    block 60: a tolerance of 0.05 sees convergence at block 30, one of 0.02 only at block 60."""
    level = np.where(np.arange(n_blocks) < 30, 0.5, np.where(np.arange(n_blocks) < 60, 0.97, 1.0))
    blocks = np.broadcast_to(level, (2, 2, n_blocks)).astype(np.float32)
    s = {}
    durations = [100, 500, 1000]
    for p in ("rl", "enhanced_plos", "enhanced_los", "enhanced_fitted", "heuristic", "oracle", "static_best",
              "random", "sweep.alpha0.1"):
        s[f"blocks__{p}"] = np.ones((2, 2, n_blocks), np.float32) if p == "oracle" else blocks.copy()
        s[f"majority__{p}"] = np.full((2, 2, n_blocks), 0.6, np.float32)
        s[f"prefix__{p}"] = np.ones((2, 2, 3)) * (2.0 if p == "oracle" else 1.0)
    s.update(cities=np.arange(2), seeds=np.arange(2), durations=np.array(durations), block_slots=np.int64(block_slots),
             los_share=np.ones(2), heuristic_no_los_share=np.zeros(2), built_share=np.ones(2) / 2)
    return s


def test_a_changed_tolerance_moves_the_convergence_slot_by_hand(config):
    choices = Choices.from_config(config)
    s = synthetic()
    base = {**dict(choices.preregistered().readings), "figures.moving_average_slots": 10,
            "claims.final_window_slots": 100}  # one-block average, final level over the last 10 blocks
    specs = [Specification("one_at_a_time", tuple({**base, "claims.convergence_tolerance": value}.items()))
             for value in (0.05, 0.02)]
    cfg = {"claims": {**config["claims"], "bootstrap_resamples": 20}, "figures": {"moving_average_slots": 200}}
    table = specification_table(specs, lambda spec: s, choices, cfg, lambda: np.random.default_rng(0))
    rl = table[table["claim_id"] == "1"]["value"].tolist()
    assert rl == [300.0, 600.0]  # block 30 at 5%, block 60 at 2%, in slots of 10-slot blocks


def test_claims_settings_take_the_analysis_readings(config):
    choices = Choices.from_config(config)
    spec = Specification("joint", (("figures.moving_average_slots", 500), ("claims.final_window_slots", 2000)))
    cfg = claims_settings(config, spec, choices)
    assert cfg["moving_average_slots"] == 500 and cfg["final_window_slots"] == 2000
    assert cfg["convergence_tolerance"] == config["claims"]["convergence_tolerance"]


def test_the_preregistered_specification_is_the_headline_table(config):
    """Its rows are the claims engine's on the same summaries with the headline's bootstrap stream."""
    choices = Choices.from_config(config)
    s = synthetic()
    cfg = {"claims": {**config["claims"], "bootstrap_resamples": 20}, "figures": config["figures"]}
    headline = evaluate_ensemble_claims(s, [100, 500, 1000], 10, {**cfg["claims"], "moving_average_slots": 200},
                                        stream(1, "claims", "ensemble bootstrap"))
    rows = specification_table([choices.preregistered()], lambda spec: s, choices, cfg,
                               lambda: stream(1, "claims", "ensemble bootstrap"))
    cols = ["value", "ci_low", "ci_high", "holds", "n_cities", "n_seeds", "share_of_cities_holding"]
    pd.testing.assert_frame_equal(rows[cols].reset_index(drop=True), headline[cols].reset_index(drop=True))


# --- the favourable pick and the wording -----------------------------------------------------------


def rows(spec, holds, shares):
    return pd.DataFrame({"spec_id": spec, "design": "joint", "claim_id": [str(i) for i in range(1, 10)],
                         "holds": holds, "share_of_cities_holding": shares})


def test_favourable_pick_counts_claims_then_shares_then_name():
    most = rows("spec-b", [1, 1, 1, 0, 0, 0, 0, 0, 0], [0.1] * 9)
    fewer = rows("spec-a", [1, 1, 0, 0, 0, 0, 0, 0, 1], [0.9] * 9)  # claim 9 is not one of the paper's 1-8
    assert pick_favourable(pd.concat([most, fewer])) == "spec-b"
    tie = rows("spec-c", [0, 1, 1, 1, 0, 0, 0, 0, 0], [0.2] * 9)
    assert pick_favourable(pd.concat([most, tie])) == "spec-c"  # same count, larger shares
    same = rows("spec-a", [1, 1, 1, 0, 0, 0, 0, 0, 0], [0.1] * 9)
    assert pick_favourable(pd.concat([most, same])) == "spec-a"  # a full tie: the first name


@pytest.mark.parametrize("verdicts, flipped, expected", [
    ([True, True, True], [], "holds under every reading"),
    ([False, False, False], [], "fails under every reading"),
    ([True, False, True], ["learning.offgrid_penalty"], "depends on `learning.offgrid_penalty`"),
    ([False, False, True], [], "depends on combinations of choices"),
])
def test_robustness_wording(verdicts, flipped, expected):
    assert wording(verdicts, flipped) == expected


def test_robustness_table_finds_the_flipping_choice():
    choices = Choices.parse({"choices": {"a.x": [1, 2], "a.y": ["p", "q"]}, "analysis": {}, "joint": {},
                             "favourable": {}})

    def row(design, x, y, verdict, spec):
        return {"spec_id": spec, "design": design, "a.x": x, "a.y": y, "claim_id": "1", "holds": verdict == "holds",
                "verdict": verdict, "share_of_cities_holding": 1.0}

    table = pd.DataFrame([row("preregistered", 1, "p", "holds", "s0"), row("one_at_a_time", 2, "p", "refuted", "s1"),
                          row("one_at_a_time", 1, "q", "holds", "s2"), row("joint", 2, "q", "holds", "s3"),
                          row("joint", 2, "p", "refuted", "s1"), row("favourable_fresh", 2, "q", "not shown", "s3")])
    r = robustness_table(table, choices).iloc[0]
    assert r.flipped_by == "a.x" and r.joint_holding == 1 and r.joint_total == 2
    assert (r.joint_refuted, r.joint_not_shown) == (1, 0)
    assert r.verdict_preregistered == "holds" and r.verdict_favourable_fresh == "not shown"
    assert r.favourable_spec_id == "s3" and not r.holds_favourable_fresh
    assert r.wording == "depends on `a.x`" and 0 < r.joint_share_ci_low < 0.5 < r.joint_share_ci_high < 1


def test_set_key_path_leaves_the_config_alone(config):
    out = set_key_path(config, "learning.offgrid_penalty", 1)
    assert out["learning"]["offgrid_penalty"] == 1 and config["learning"]["offgrid_penalty"] == 10


READINGS = st.recursive(st.none() | st.booleans() | st.integers(-5, 5) | st.floats(-5, 5, allow_nan=False)
                        | st.sampled_from(["std_db", "1", "2.0", "x"]),
                        lambda inner: st.lists(inner, max_size=3), max_leaves=6)


@given(READINGS, READINGS)
def test_same_reading_is_symmetric_and_never_stricter_than_equality(a, b):
    """What ``==`` finds equal, same_reading does: readings distinct for it (as a checked choice's
    are) are distinct for ``==``, so the grouping by ``==`` and the tables agree."""
    assert same_reading(a, b) == same_reading(b, a)
    if a == b:
        assert same_reading(a, b)


@pytest.mark.parametrize("a, b, same", [(10, 10.0, True), (10, "10", True), (0.5, "0.5", True), (None, np.nan, True),
                                        (np.int64(3), 3.0, True), ([1, 2], [1.0, 2], True), (True, 1, True),
                                        ("std_db", "variance_db2", False), (None, 0, False), (1, 2, False),
                                        ("x", 5, False), (5, [5], False)])
def test_same_reading_known_answers(a, b, same):
    assert same_reading(a, b) is same
