"""Claims 7-10, the regret and thesis rows, the per-city and regime-map tables, on an ensemble whose
designs rank differently early and at the horizon.

Each design is the base level plus a value a over the first 500 slots and z after, so its mean is a
at N = 500 and (a + z) / 2 at the horizon (tests/claim_worlds.py). At the horizon, against the
oracle's 3: heuristic 2.75, los 2.625, fitted 2.5, plos 2.375, static_best 2, random 0.5, and rl
2.5 + u, where u = -1/2 in cities 0-2 and +1/2 in 3-5, plus +-2 by seed. Before the horizon plos
leads (3 against los's 2.5). The regret and thesis rows are selected by their metric: their ids
are not stable.
"""

import numpy as np
import pytest
from claim_worlds import CFG, DURATIONS, G1, S, by_id, by_metric, group, piecewise, seeds, world
from scipy import stats

from uavmaneuver.analysis.ensemble_claims import city_effects_table, evaluate_ensemble_claims, regime_map_table

CITIES = np.arange(10, 16)  # city ids as a batch of cities 10 ... 15 names them
RL_SEEDS = 2.0
RL_OFFSET = group(-0.5, 0.5) + seeds(RL_SEEDS)  # (B, S, 1)


def early_late(early, horizon):
    """Value `early` over the first 500 slots and the late value that makes the horizon mean `horizon`."""
    return piecewise(early, early, early, 2 * horizon - early)


def horizon_world():
    plos = early_late(3.0, 2.375)
    return world({"oracle": 3.0, "heuristic": 2.75, "enhanced_los": early_late(2.5, 2.625), "enhanced_fitted": 2.5,
                  "enhanced_plos": plos, "static_best": 2.0, "random": 0.5, "rl": 2.5 + RL_OFFSET,
                  "sweep.paper": plos,  # the paper's set is enhanced_plos itself
                  # a set that learns fast and fades: 4 over the first 100 slots, 0.25 below plos at the horizon
                  "sweep.tight": piecewise(4.0, 2.25, 2.0, 1.75)}, cities=CITIES)


@pytest.fixture(scope="module")
def summaries():
    return horizon_world()


@pytest.fixture(scope="module")
def claims(summaries):
    return evaluate_ensemble_claims(summaries, DURATIONS, 10, CFG, np.random.default_rng(3))


def test_claim_7_is_read_at_the_horizon(claims):
    row = by_id(claims)["7"]  # plos leads los by 0.5 over the first 500 slots, trails by 0.25 over all
    assert row.value == pytest.approx(-0.25) and row.ci_high < 0 and not row.holds
    assert row.share_of_cities_holding == 0


def test_claim_8_compares_the_horizon_with_every_other_set_at_the_horizon(claims):
    row = by_id(claims)["8"]  # plos 2.375 against tight (4 + 2.25 + 6 + 8.75) / 10 = 2.1
    assert "(tight)" in row.metric and row.value == pytest.approx(0.275)
    assert row.holds and row.share_of_cities_holding == 1


def test_claim_9_is_decided_by_the_lowest_mean_regret(claims):
    # regrets: heuristic 0.25, los 0.375, rl 0.5 (noisy), fitted 0.5, plos 0.625
    row = by_id(claims)["9"]
    assert "(heuristic)" in row.metric and row.value == pytest.approx(0.25)
    assert row.holds  # rl's CI reaches below 0, but rl is not the best causal design


def test_claim_10_is_decided_by_the_lowest_mean_gain(claims):
    # gains over static_best: plos 0.375, rl 0.5 (noisy), fitted 0.5, los 0.625
    row = by_id(claims)["10"]
    assert "(enhanced_plos)" in row.metric and row.value == pytest.approx(0.375) and row.holds


def test_claims_9_and_10_per_city_follow_each_citys_lowest_mean(claims):
    # in cities 3-5 rl's regret averages 0, below the heuristic's: rl decides there, and fails;
    # in cities 0-2 rl gains 0 over static_best on average, below plos: rl decides, and fails
    rows = by_id(claims)
    assert rows["9"].share_of_cities_holding == 0.5 and rows["10"].share_of_cities_holding == 0.5


@pytest.mark.parametrize("metric, holds", [
    ("regret of heuristic against oracle, bps/Hz", True),
    ("regret of static_best against oracle, bps/Hz", True),
    ("regret of enhanced_los against oracle, bps/Hz", True),
    ("regret of rl against oracle, bps/Hz", False),  # 0.5 on average, its CI below 0
    ("regret of random against static_best, bps/Hz", True),
    ("regret of heuristic against static_best, bps/Hz", False),
])
def test_regret_rows_say_the_reference_does_better(claims, metric, holds):
    row = by_metric(claims, metric)
    assert bool(row.holds) is holds


def test_regret_rows_are_reference_minus_design(claims):
    assert by_metric(claims, "regret of heuristic against oracle, bps/Hz").value == pytest.approx(0.25)
    assert by_metric(claims, "regret of random against static_best, bps/Hz").value == pytest.approx(1.5)


def test_thesis_rows_are_the_fitted_expert_minus_the_generic_one(claims):
    plos = by_metric(claims, "paired gain enhanced_fitted - enhanced_plos over the horizon, bps/Hz")
    los = by_metric(claims, "paired gain enhanced_fitted - enhanced_los over the horizon, bps/Hz")
    assert plos.value == pytest.approx(0.125) and plos.holds
    assert los.value == pytest.approx(-0.125) and not los.holds


def test_a_ci_whose_lower_bound_is_the_threshold_does_not_hold():
    # plos leads los by 1/2 over the first 500 slots and trails by 1/2 after: exactly even at the horizon
    rows = by_id(evaluate_ensemble_claims(world({"enhanced_plos": piecewise(0.5, 0.5, 0.5, -0.5)}), DURATIONS, 10,
                                          CFG, np.random.default_rng(3)))
    assert (rows["7"].value, rows["7"].ci_low, rows["7"].ci_high) == (0, 0, 0)
    assert not rows["7"].holds and rows["7"].share_of_cities_holding == 0


# -- the per-city table ------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def effects(summaries):
    return city_effects_table(summaries, DURATIONS, 10, CFG, np.random.default_rng(3))


def test_city_effects_carry_each_citys_own_deciding_design_and_t_interval(effects, summaries):
    nine = effects[effects.claim_id == "9"].reset_index(drop=True)
    assert nine.city.tolist() == CITIES.tolist()
    half = stats.t.ppf(0.975, S - 1) * RL_SEEDS * np.sqrt(S / (S - 1)) / np.sqrt(S)  # sd of +-RL_SEEDS over S seeds
    for c in range(6):
        if G1[c]:  # rl: regret 0 on average, +-RL_SEEDS by seed
            assert "(rl)" in nine.metric[c] and nine.effect[c] == pytest.approx(0.0, abs=1e-12)
            assert (nine.ci_low[c], nine.ci_high[c]) == pytest.approx((-half, half))
            assert not nine.holds[c]
        else:  # the heuristic, exactly 0.25 in every seed
            assert "(heuristic)" in nine.metric[c] and nine.effect[c] == pytest.approx(0.25)
            assert nine.ci_low[c] == nine.ci_high[c] == pytest.approx(0.25) and nine.holds[c]
    for key in ("los_share", "heuristic_no_los_share", "built_share"):
        assert nine[key].tolist() == summaries[key].tolist()
    assert set(nine.unit) == {"bps/Hz"}


def test_the_share_of_cities_is_the_share_of_city_rows_that_hold(claims, effects):
    share = effects.groupby("claim_id", sort=False).holds.mean()
    for r in claims.itertuples():
        assert r.share_of_cities_holding == pytest.approx(share[r.claim_id]), r.claim_id


# -- the regime map: each level decided on its own cities --------------------------------------------


def test_regime_map_rows_are_each_levels_own_verdicts():
    flat = world({"enhanced_plos": 0.25, "enhanced_los": 0.0})  # plos beats los by 0.25 everywhere
    levels = {0.2: horizon_world(), 0.5: flat}
    regime = regime_map_table(levels, DURATIONS, 10, CFG, np.random.default_rng(4), level="built_share")
    seven = regime[regime.claim_id == "7"].set_index("built_share")
    assert seven.holds.tolist() == [False, True] and seven.value.tolist() == pytest.approx([-0.25, 0.25])
    for value, s in levels.items():
        rows = regime[regime.built_share == value]
        assert (rows.mean_los_share == np.mean(s["los_share"])).all()
        assert (rows.mean_built_share == np.mean(s["built_share"])).all()
    assert set(regime.claim_id) == {"1", "2", "3", "4", "5", "5a", "5b", "6", "6a", "6b", "7", "8"}


def test_a_regime_map_level_pools_by_the_method_asked_for_it(summaries):
    # the level of few cities takes the t interval of city means, the other the nested bootstrap:
    # rl's regret against the oracle (row 11, noisy by city and seed) gets a different interval at each
    regime = regime_map_table({0.2: summaries, 0.5: summaries}, DURATIONS, 10, CFG, np.random.default_rng(4),
                              level="built_share", source=None, methods={0.2: "t"})
    assert regime.groupby("built_share").ci_method.first().to_dict() == {0.2: "t", 0.5: "nested"}
    t_rows = by_id(regime[regime.built_share == 0.2])
    t_expected = by_id(evaluate_ensemble_claims(summaries, DURATIONS, 10, CFG, np.random.default_rng(4), method="t"))
    nested = by_id(regime[regime.built_share == 0.5])
    assert (t_rows["11"].ci_low, t_rows["11"].ci_high) == (t_expected["11"].ci_low, t_expected["11"].ci_high)
    assert (nested["11"].ci_low, nested["11"].ci_high) != (t_rows["11"].ci_low, t_rows["11"].ci_high)


def test_regime_map_keeps_the_claims_of_the_source_asked_for():
    levels = {0.2: horizon_world()}
    every = regime_map_table(levels, DURATIONS, 10, CFG, np.random.default_rng(4), source=None)
    ours = regime_map_table(levels, DURATIONS, 10, CFG, np.random.default_rng(4), source="ours")
    assert {"7", "9", "10"} <= set(every.claim_id)
    assert {"9", "10"} <= set(ours.claim_id) and not {"1", "7", "8"} & set(ours.claim_id)


def test_the_fairness_tables_sum_rate_regret_is_the_claims_tables_interval_of_the_same_quantity(summaries, claims):
    # one quantity, one interval: "the oracle does better than rl" over the horizon (0.5, noisy by
    # seed and city) is pooled from the same stream in the claims table and as the fairness table's regret
    from uavmaneuver.analysis.fairness import fairness_table

    s = dict(summaries)
    for p in ("oracle", "rl"):
        s[f"users__{p}"] = s[f"users_sic__{p}"] = np.repeat(s[f"prefix__{p}"][..., -1:] / 3, 3, axis=-1)
        s[f"symmetric__{p}"] = s[f"blocks__{p}"] / 3
    fair = fairness_table(s, ["oracle", "rl"], CFG["bootstrap_resamples"], np.random.default_rng(3))
    regret = fair[(fair.policy == "rl") & (fair.metric == "regret_sum_rate")].iloc[0]
    row = by_metric(claims, "regret of rl against oracle, bps/Hz")
    assert regret.value == pytest.approx(0.5) and row.value == pytest.approx(0.5)
    assert row.ci_low < 0 < row.ci_high  # a CI of its own, not a point
    assert (regret.ci_low, regret.ci_high) == (row.ci_low, row.ci_high)
