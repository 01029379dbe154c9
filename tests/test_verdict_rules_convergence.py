"""Claims 1-4 on ensembles whose designs converge at known blocks while the oracle's level drifts,
and the one-city table on per-slot runs that converge at known slots.

A design's rate is 5/8 of the oracle's before its step block t and equal to it from t on. The
oracle's level rises by half over the horizon (the users walk), so only the curve divided by the
oracle's is flat after the step. With a 5-block (50-slot) moving average the divided curve is
1 - (3/8) k / 5, k the pre-step blocks still in the window: outside the 5% band while k >= 1, so a
design converges at block t + 4, slot 10 (t + 4).
"""

import numpy as np
import pytest
from claim_worlds import CFG, G1, N_BLOCKS, WOBBLE, B, S, by_id, summarise
from scipy import stats

from uavmaneuver.analysis.ensemble_claims import (
    ONE_CITY_COLUMNS,
    city_effects_table,
    evaluate_city_claims,
    evaluate_ensemble_claims,
)

LOW = 0.625
DURATIONS = [100, 200, 500, 1000]
#: rl steps up at these blocks: converged at slots 450, 500, ..., 700 (mean 575)
T_RL = np.array([41, 46, 51, 56, 61, 66])
STEPS = {"rl": T_RL, "enhanced_plos": T_RL - 20, "enhanced_los": T_RL + np.where(G1, 5, -10)}
CONVERGED = {p: t + 4 for p, t in STEPS.items()}  # block of each city's convergence slot


def stepping_rates(steps=STEPS):
    block = np.arange(N_BLOCKS)
    oracle = (8 + np.arange(B)[:, None, None] / 4 + np.arange(S)[None, :, None] / 8) * (1 + 0.5 * block / 99)
    rates = {"oracle": oracle, "heuristic": 0.7 * oracle, "static_best": 0.6 * oracle, "random": 0.3 * oracle,
             "enhanced_fitted": 0.9 * oracle}
    for p, t in steps.items():
        rates[p] = oracle * np.where(block < t[:, None, None], LOW, 1.0)
    return rates


# Claim 4: a quarter of the slots have a majority in LoS before convergence; from the convergence
# block on, a design's base share plus a late decline of 0.1 * (1 - block / 99).
# rl: 0.62 in every city and seed; los: 0.85; plos: by city 0.3, 0.85, 0.7, 0.85, 0.4, 0.8, its
# seeds +-0.1 apart in city 2. rl's share has the lowest mean (pooled and in cities 1, 2, 3, 5);
# plos's CI reaches lower, pooled and in city 2, and its mean is lowest in cities 0 and 4.
PLOS_SHARE = np.array([0.3, 0.85, 0.7, 0.85, 0.4, 0.8])[:, None, None] + 0.1 * WOBBLE[None, :, None] * (
    np.arange(B) == 2)[:, None, None]
BASE_SHARE = {"rl": np.full((B, 1, 1), 0.62), "enhanced_plos": PLOS_SHARE, "enhanced_los": np.full((B, 1, 1), 0.85)}


def majority():
    block = np.arange(N_BLOCKS)
    out = {}
    for p, c in CONVERGED.items():
        after = block >= c[:, None, None]  # (B, 1, blocks)
        out[p] = (np.where(after, BASE_SHARE[p] + 0.1 * (1 - block / 99), 0.25) * np.ones((B, S, N_BLOCKS))
                  ).astype(np.float32)  # as a city batch stores it
    return out


@pytest.fixture(scope="module")
def summaries():
    return summarise(stepping_rates(), majority(), DURATIONS)


@pytest.fixture(scope="module")
def claims(summaries):
    return by_id(evaluate_ensemble_claims(summaries, DURATIONS, 10, CFG, np.random.default_rng(5)))


@pytest.fixture(scope="module")
def effects(summaries):
    return city_effects_table(summaries, DURATIONS, 10, CFG, np.random.default_rng(5))


def test_convergence_slots_are_read_on_the_curve_divided_by_the_oracles(claims):
    # raw, the rising curves reach 5% of their final level only near block 76, whatever the design
    assert claims["1"].value == 10 * (T_RL + 4).mean() == 575


def test_claim_1_holds_only_if_its_whole_ci_lies_in_the_band(claims):
    row = claims["1"]
    assert 300 <= row.ci_low < row.value < 600 < row.ci_high  # the cities reach 700
    assert not row.holds
    assert row.share_of_cities_holding == 4 / 6  # slots 450 ... 600 inside [300, 600], 650 and 700 not
    assert row.share_of_cities_in_direction == 4 / 6  # the cities whose slot lies in the band
    assert row.share_of_cities_refuted == 2 / 6  # 650 and 700, every seed alike: wholly above the band
    assert row.verdict == "not shown"  # the pooled CI crosses the band's upper edge: neither inside nor outside


def test_with_the_t_method_claim_1_is_the_t_interval_of_the_city_slots(summaries):
    # a small regime-map level: every city's seeds converge at the same slot, 450, 500, ..., 700
    slots = 10 * (T_RL + 4)
    half = stats.t.ppf(0.975, B - 1) * slots.std(ddof=1) / np.sqrt(B)
    row = by_id(evaluate_ensemble_claims(summaries, DURATIONS, 10, CFG, np.random.default_rng(5), method="t"))["1"]
    assert (row.value, row.ci_low, row.ci_high) == pytest.approx((575, 575 - half, 575 + half))


# Censoring: with a 200-slot final window a curve is seen converging only up to slot 800. rl steps
# up at block 82 in cities 3-5 and los at block 85 in city 0: not converged by 800, censored (their
# slot is the horizon, 1,000). Claim 2 is censored where rl or an enhanced design is (cities 0, 3,
# 4, 5), claim 3 where either expert is (city 0).
LATE = {"rl": np.array([41, 46, 51, 82, 82, 82]), "enhanced_plos": T_RL - 20,
        "enhanced_los": np.array([85, 36, 41, 61, 66, 71])}


def test_slots_not_converged_a_final_window_before_the_horizon_are_censored():
    from uavmaneuver.analysis.ensemble_claims import convergence_tables

    late = summarise(stepping_rates(LATE), None, DURATIONS)
    survival, _ = convergence_tables(late, DURATIONS, 10, CFG, np.random.default_rng(5))
    survival = survival.set_index("policy")
    assert (survival.censoring_slot == 800).all()
    assert survival.censored_share.to_dict() == pytest.approx({"rl": 0.5, "enhanced_plos": 0, "enhanced_los": 1 / 6})
    # los converges by the band's end (600) in cities 1 and 2, by the censoring slot in all but city 0
    assert survival.converged_by_band_share["enhanced_los"] == pytest.approx(2 / 6)
    assert survival.converged_by_censoring_share["enhanced_los"] == pytest.approx(5 / 6)
    assert survival.km_median_slot["rl"] == 550  # 450, 500, 550 converged, three censored at 800
    assert survival.restricted_mean_slot["rl"] == pytest.approx((450 + 500 + 550 + 3 * 800) / 6)
    rows = by_id(evaluate_ensemble_claims(late, DURATIONS, 10, CFG, np.random.default_rng(5)))
    assert rows["1"].value == pytest.approx((450 + 500 + 550 + 3 * 1000) / 6)  # the registered rule keeps the horizon
    shares = {c: rows[c].censored_share for c in "123"}
    assert shares == pytest.approx({"1": 0.5, "2": 4 / 6, "3": 1 / 6})


def test_claim_2_needs_both_enhanced_designs_faster(claims):
    # plos converges 200 slots before rl everywhere; los 100 slots before in cities 0-2, 50 after in 3-5
    row = claims["2"]
    assert row.value == pytest.approx(min(200, (100 * 3 - 50 * 3) / 6)) == 25
    assert row.ci_low < 0 and not row.holds
    assert row.share_of_cities_holding == 0.5


def test_claim_2_in_a_city_is_the_gain_of_its_slower_enhanced_design(effects):
    two = effects[effects.claim_id == "2"]
    assert two.effect.tolist() == [100] * 3 + [-50] * 3  # min(200, 100) and min(200, -50)
    assert (two.ci_low == two.effect).all() and (two.ci_high == two.effect).all()  # every seed alike
    assert two.holds.tolist() == [True] * 3 + [False] * 3


def test_claim_3_reads_los_minus_plos(claims):
    # los - plos: 100 slots in cities 0-2, 250 in 3-5
    row = claims["3"]
    assert row.value == pytest.approx(175) and row.ci_low >= 100 and row.holds
    assert row.share_of_cities_holding == 1


def post_convergence_shares():
    """(design, B, S) share of blocks with a majority in LoS from each city's convergence block on,
    computed directly from the fixture's arrays."""
    m = majority()
    return {p: np.array([m[p][c, :, CONVERGED[p][c]:].mean(axis=-1, dtype=float) for c in range(B)])
            for p in CONVERGED}


def test_claim_4_is_the_lowest_mean_share_from_the_convergence_block_on(claims):
    shares = post_convergence_shares()
    worst = min(shares, key=lambda p: shares[p].mean())
    assert worst == "rl" and f"({worst})" in claims["4"].metric
    assert claims["4"].value == pytest.approx(shares[worst].mean(), rel=1e-9)
    assert claims["4"].holds  # rl's share is the same in every seed: a CI of one point, above 0.5


def test_claim_4_holds_in_a_city_where_its_lowest_mean_design_is_above_one_half(claims, effects):
    shares = post_convergence_shares()
    four = effects[effects.claim_id == "4"].reset_index(drop=True)
    t = stats.t.ppf(0.975, S - 1)
    for c in range(B):
        worst = min(shares, key=lambda p: shares[p][c].mean())
        values = shares[worst][c]
        low = values.mean() - t * values.std(ddof=1) / np.sqrt(S)
        assert f"({worst})" in four.metric[c], (c, four.metric[c])
        assert four.effect[c] == pytest.approx(values.mean(), rel=1e-9)
        assert bool(four.holds[c]) is bool(low > 0.5), c
    # plos is the worst design in cities 0 and 4 (0.3 and 0.4), rl (0.62 + its decline) elsewhere
    assert four.holds.tolist() == [False, True, True, True, False, True]
    assert claims["4"].share_of_cities_holding == 4 / 6


# -- one city, per-slot runs: the illustrative table ------------------------------------------------
#
# Per slot, with a 50-slot moving average, a design stepping up from 5/8 to 1 at slot T is outside
# the 5% band while 7 or more pre-step slots are in the window ((3/8) 7 / 50 = 0.0525), so it
# converges at slot T + 43. The steps sit inside 10-slot blocks, where a block average would blur them.

ONE_STEP = {"rl": 232, "enhanced_plos": 111, "enhanced_los": 173}


def one_city_runs(n_slots=1000):
    slot = np.arange(n_slots)
    oracle = 10 + np.arange(S)[:, None] / 8 + 0 * slot  # (S, N)
    rates = {"oracle": oracle, "heuristic": 0.7 * oracle, "static_best": 0.8 * oracle, "random": 0.3 * oracle}
    rates.update({p: oracle * np.where(slot < t, LOW, 1.0) for p, t in ONE_STEP.items()})
    los_users = np.full((S, n_slots), 3, np.int8)
    runs = {p: {"rate": r.astype(np.float32), "los_users": los_users} for p, r in rates.items()}
    tight = {"rate": (rates["enhanced_plos"] - 0.25).astype(np.float32), "los_users": los_users}
    return runs, {"paper": runs["enhanced_plos"], "tight": tight}


@pytest.fixture(scope="module")
def one_city():
    runs, sweep = one_city_runs()
    table = evaluate_city_claims(runs, sweep, DURATIONS, CFG, np.random.default_rng(2), 3)
    return table, by_id(table)


# Claim 4's context: the references' shares of all slots with a majority in LoS, beside the
# learners'. The oracle keeps a majority in every slot of the first 10 blocks and in 5/8 of the
# rest (mean 0.6625, its first block 1); the best static cell in 7/16 of every block (0.4375):
# the oracle's share is above one half, the static cell's wholly below it.
def test_claim_4s_references_are_context_judged_against_one_half_over_every_block(summaries):
    from uavmaneuver.analysis.ensemble_claims import claims_and_pairs

    block = np.arange(N_BLOCKS)
    s = dict(summaries)
    s["majority__oracle"] = np.broadcast_to(np.where(block < 10, 1.0, 0.625), (B, S, N_BLOCKS)).astype(np.float32)
    s["majority__static_best"] = np.full((B, S, N_BLOCKS), 0.4375, np.float32)
    claims, pairs = claims_and_pairs(s, DURATIONS, 10, CFG, np.random.default_rng(5))
    rows = pairs[pairs.claim_id == "4"].set_index("pair")
    context = rows[rows.role == "context"]
    assert list(context.index) == ["oracle (every slot)", "static_best (every slot)", "heuristic (every slot)"]
    assert context.value.tolist() == pytest.approx([0.6625, 0.4375, 1.0])
    assert context.verdict.tolist() == ["holds", "refuted", "holds"]
    assert set(rows.role) == {"deciding", "pair", "context"} and (rows.role == "deciding").sum() == 1
    assert by_id(claims)["4"].value == pytest.approx(by_id(evaluate_ensemble_claims(
        summaries, DURATIONS, 10, CFG, np.random.default_rng(5)))["4"].value)  # the context decides nothing



def test_one_city_convergence_is_read_at_slot_resolution(one_city):
    _, rows = one_city
    assert rows["1"].value == ONE_STEP["rl"] + 43 == 275  # not a multiple of 10
    assert rows["2"].value == min(275 - (111 + 43), 275 - (173 + 43)) == 59
    assert rows["3"].value == (173 + 43) - (111 + 43) == 62
    assert not rows["1"].holds and rows["2"].holds and rows["3"].holds


def test_one_city_claim_8_compares_the_paper_set_with_the_others_only(one_city):
    table, rows = one_city
    assert tuple(table.columns) == ONE_CITY_COLUMNS
    assert rows["8"].holds and "(tight)" in rows["8"].metric and rows["8"].value == pytest.approx(0.25)
