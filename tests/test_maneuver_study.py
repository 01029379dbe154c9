"""The extension's study (``snakemake maneuvers``): its specifications, claims M1-M5 decided on
planted effects with known answers, its tables and the altitude summary of layered runs."""

import numpy as np
import pandas as pd
import pytest

from uavmaneuver.analysis.claims import kind, rule_of, source, unit
from uavmaneuver.analysis.ensemble_claims import COLUMNS
from uavmaneuver.analysis.maneuver_claims import altitude_table, claim_quantities, design_table, maneuver_claims_table
from uavmaneuver.core.streams import stream
from uavmaneuver.ensembles.maneuvers import SETS, maneuver_specs
from uavmaneuver.ensembles.summaries import altitude_blocks, summary_parts
from uavmaneuver.physics.geometry import Grid
from uavmaneuver.physics.maneuvers import StateSpace
from uavmaneuver.pipeline.configuration import check_maneuvers, seed_batches, study_config
from uavmaneuver.pipeline.validation import layered_config

HORIZON, BLOCK = 100, 10
CFG = {"bootstrap_resamples": 200, "moving_average_slots": 20, "final_window_slots": 20}
DESIGNS = ("rl", "enhanced_plos", "oracle", "dqn")


def _batch(throughput, cities=(0, 1, 2, 3)):
    """A merged batch whose designs earn `throughput` (design -> (B, S)) over the horizon."""
    first = next(iter(throughput.values()))
    out = {f"prefix__{d}": np.asarray(v, float)[..., None] for d, v in throughput.items()}
    out.update({f"blocks__{d}": np.zeros((*first.shape, HORIZON // BLOCK), np.float32) for d in throughput})
    out.update(cities=np.asarray(cities), seeds=np.arange(first.shape[1]), policies=np.array(list(throughput)))
    return out


def _world(rng, shift):
    """Two sets' batches over 4 cities x 6 seeds with common noise, `shift` design -> added under full."""
    base = {d: 10.0 + i + rng.normal(0, 0.2, (4, 6)) for i, d in enumerate(DESIGNS)}
    full = {d: v + shift.get(d, 0.0) + rng.normal(0, 0.01, v.shape) for d, v in base.items()}
    return _batch(base), _batch(full)


def _claims(four, full):
    return maneuver_claims_table(four, full, [HORIZON], BLOCK, CFG, stream(3, "claims", "ensemble bootstrap"))


def test_each_claims_quantity_is_its_registered_difference_of_runs():
    rng = np.random.default_rng(0)
    four, full = _world(rng, {"oracle": 0.5, "rl": -1.0, "dqn": 0.3, "enhanced_plos": 0.2})
    q, h4, hf = claim_quantities(four, full), (lambda d: four[f"prefix__{d}"][..., 0]), (lambda d: full[f"prefix__{d}"][..., 0])
    np.testing.assert_allclose(q["M1"], hf("oracle") - h4("oracle"))
    np.testing.assert_allclose(q["M2"], hf("oracle") - hf("rl") - h4("oracle") + h4("rl"))
    np.testing.assert_allclose(q["M3"], hf("dqn") - hf("rl"))
    np.testing.assert_allclose(q["M4"], h4("dqn") / h4("rl") - 1)
    np.testing.assert_allclose(q["M5"], hf("enhanced_plos") - hf("rl") - h4("enhanced_plos") + h4("rl"))


def test_planted_effects_decide_the_claims_as_registered():
    """full: the oracle 0.5 up, rl 1 down, so M1, M2 (regret grows by 1.5), M3 (dqn 1.3 above rl)
    and M5 (the expert's gain grows by 1) hold; dqn under four earns 33% more than rl: M4 is refuted."""
    rng = np.random.default_rng(1)
    four, full = _world(rng, {"oracle": 0.5, "rl": -1.0, "dqn": 0.3})
    table = _claims(four, full).set_index("claim_id")
    assert list(table.reset_index().columns) == list(COLUMNS)
    assert table.verdict.to_dict() == {"M1": "holds", "M2": "holds", "M3": "holds", "M4": "refuted", "M5": "holds"}
    assert table.loc["M2", "value"] == pytest.approx(1.5, abs=0.02)
    assert table.loc["M4", "value"] == pytest.approx(np.mean(four["prefix__dqn"] / four["prefix__rl"] - 1))
    assert (table.n_cities == 4).all() and (table.n_seeds == 6).all()
    assert table.loc["M1", "kind"] == "sanity" and (table.drop(index="M1").kind == "finding").all()


def test_no_effect_decides_no_difference_claim_and_m4_holds_within_its_margin():
    rng = np.random.default_rng(2)
    four, full = _world(rng, {})
    table = _claims(four, full).set_index("claim_id")
    for cid in ("M1", "M2", "M5"):  # no set changes any design: every difference of differences is noise
        assert table.loc[cid, "verdict"] != "holds", cid
    four["prefix__dqn"] = four["prefix__rl"] * (1 + rng.normal(0, 0.001, four["prefix__rl"].shape))
    assert _claims(four, full).set_index("claim_id").loc["M4", "verdict"] == "holds"  # within 1%


def test_the_two_sets_must_hold_the_same_cities():
    rng = np.random.default_rng(3)
    four, full = _world(rng, {})
    full["cities"] = np.array([0, 1, 2, 5])
    with pytest.raises(ValueError, match="differ in cities"):
        _claims(four, full)


def test_the_m_rows_are_ours_with_their_rules_and_units():
    assert {source(c) for c in ("M1", "M5")} == {"ours"} and kind("M1") == "sanity" and kind("M3") == "finding"
    assert rule_of("M4", {}) == (0.01, "below", None) and rule_of("M2", {}) == (0.0, "above", None)
    assert unit("M4") == "ratio" and unit("M3") == "bps/Hz"


def test_the_design_table_pools_throughput_and_regret_against_the_sets_own_oracle():
    rng = np.random.default_rng(4)
    four, full = _world(rng, {"oracle": 0.5})
    table = design_table({"four": four, "full": full}, stream(3, "x"), 100).set_index(["set", "design"])
    rl = table.loc[("full", "rl")]
    assert rl.throughput == pytest.approx(full["prefix__rl"].mean())
    assert rl.regret == pytest.approx((full["prefix__oracle"] - full["prefix__rl"]).mean())
    assert rl.throughput_ci_low < rl.throughput < rl.throughput_ci_high
    assert table.loc[("four", "oracle"), "regret"] == 0 and np.isnan(rl.mean_altitude_m)


def test_altitude_blocks_and_the_altitude_table_read_the_level_of_every_state():
    space = StateSpace(Grid(200.0, 4), (100.0, 110.0, 120.0), "full")
    states = np.array([[0, 16, 32, 33], [5, 5, 20, 20]])  # levels [0, 1, 2, 2] and [0, 0, 1, 1]
    np.testing.assert_array_equal(altitude_blocks(states, space, 2), [[105, 120], [100, 110]])
    batch = {"policies": np.array(["rl"]), "cities": np.array([7]), "seeds": np.array([3]),
             "altitude__rl": altitude_blocks(states, space, 2)[None, :1]}
    table = altitude_table(batch, 2)
    assert table.to_dict("list") == {"city": [7, 7], "seed": [3, 3], "design": ["rl", "rl"], "slot": [0, 2],
                                     "altitude_m": [105.0, 120.0]}


def test_the_study_flies_four_at_one_level_and_full_at_the_registered_levels():
    config = layered_config()
    specs = maneuver_specs(config)
    assert tuple(specs) == SETS
    four, full = specs["four"], specs["full"]
    assert "altitudes_m" not in four.scenario and full.scenario["altitudes_m"] == [100, 110, 120]
    assert full.scenario["maneuvers"] == "full" and four.networks == full.networks == ("dqn", "enhanced_dqn")
    assert list(four.learning) == list(full.learning) == ["paper"] and not four.fairness
    assert "altitude" in summary_parts(full) and "altitude" not in summary_parts(four)
    study = config["maneuvers"]
    assert seed_batches(study["cities"], study["cities_per_job"]) == [(i, i + 1) for i in range(0, 16, 2)]
    assert maneuver_specs(study_config(config)) == specs  # a batch job's config gives the same study


@pytest.mark.parametrize("key, value, message", [
    ("networks", ["enhanced_dqn"], "maneuvers.networks must list dqn"),
    ("networks", ["dqn", "sarsa"], "allowed: dqn, enhanced_dqn"),
    ("seeds", 1, "maneuvers.seeds must be an integer >= 2"),
    ("cities", 2.5, "maneuvers.cities must be an integer"),
    ("altitudes_m", [110, 120], "maneuvers.altitudes_m must start at scenario.uav_height_m"),
    ("altitudes_m", [100, 100], "maneuvers.altitudes_m must be finite, > 0 and strictly increasing"),
])
def test_a_bad_maneuvers_section_is_refused_naming_its_key(key, value, message):
    config = layered_config()
    config["maneuvers"] = {**config["maneuvers"], key: value}
    with pytest.raises(ValueError, match=message):
        check_maneuvers(config)


def test_the_design_table_has_a_row_per_set_and_design():
    rng = np.random.default_rng(5)
    four, full = _world(rng, {})
    table = design_table({"four": four, "full": full}, stream(3, "x"), 50)
    assert isinstance(table, pd.DataFrame) and len(table) == 2 * len(DESIGNS)
