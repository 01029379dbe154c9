"""Claims 5 and 6, their parts and ``holds_at``, on ensembles whose gains change sign across durations.

Every expected value below is worked out by hand from the segment values (tests/claim_worlds.py:
P(100) = s1, P(200) = (s1 + s2) / 2, P(500) = (s1 + s2 + 3 s3) / 5, P(1000) = (s1 + ... + 5 s4) / 10);
none is taken from the engine. A pair whose gain is negative in three of the six cities has a
pooled lower bound below 0 whatever the bootstrap draws: about one resample in nine draws five or
six of those cities, far more than the 2.5% below the bound.
"""

import numpy as np
import pytest
from claim_worlds import CFG, DURATIONS, G1, by_id, group, piecewise, seeds, world

from uavmaneuver.analysis.ensemble_claims import evaluate_ensemble_claims

CITIES_3_TO_5 = 0.5


def table(summaries, durations=DURATIONS, seed=11):
    return evaluate_ensemble_claims(summaries, durations, 10, CFG, np.random.default_rng(seed))


# -- claim 5: every RL design beats the heuristic at every duration ----------------------------------
#
# The heuristic collapses late: segments (0, 0, 0, -1), so P = (0, 0, 0, -0.5). Over it:
#   rl   cities 0-2: (-1/2, 1, -3/8, 1/2)   -> P = (-0.5, 0.25, -0.125, 0.1875): fails, holds, fails, holds
#        cities 3-5: (1/2, 1/4, 1/4, 1/4)   -> P = (0.5, 0.375, 0.3, 0.275): holds at every N
#   plos (1/2, 1/2, 1/2, 1/2)               -> P = 0.5 at every N
#   los  (-1, 1/2, 1/2, 1/2)                -> P = (-1, -0.25, 0.2, 0.35): holds from N = 500 on

HEURISTIC = piecewise(0, 0, 0, -1)


@pytest.fixture(scope="module")
def claim5():
    rl = HEURISTIC + piecewise(group(-0.5, 0.5), group(1.0, 0.25), group(-0.375, 0.25), group(0.5, 0.25))
    summaries = world({"heuristic": HEURISTIC, "rl": rl, "enhanced_plos": HEURISTIC + 0.5,
                       "enhanced_los": HEURISTIC + piecewise(-1.0, 0.5, 0.5, 0.5)})
    return by_id(table(summaries))


def test_holds_at_lists_exactly_the_durations_where_every_pair_holds(claim5):
    # rl holds at N = 200 and 1000 only: the list, not "N >= 200"
    assert claim5["5a"].holds_at == "200, 1000"
    assert claim5["5b"].holds_at == "N >= 500"  # los from 500 on, plos everywhere: from the first it holds
    assert claim5["5"].holds_at == "N >= 1,000"  # the one duration where all three designs beat it


def test_a_duration_holds_only_if_every_design_of_the_part_beats_the_reference_there(claim5):
    # at N = 100 and 200 plos beats the heuristic and los does not: 5b does not hold there
    assert "100" not in claim5["5b"].holds_at and "200" not in claim5["5b"].holds_at


def test_a_parts_durations_and_verdicts_are_its_own_designs(claim5):
    # 5a is rl alone: it holds at N = 200, where los (not one of its designs) fails
    five_a = claim5["5a"]
    assert "(rl - heuristic at N=100)" in five_a.metric  # its own lowest pair, not the claim's (los at 100)
    assert five_a.value == pytest.approx(0.0)  # -1/2 in cities 0-2, +1/2 in 3-5
    assert not five_a.holds and five_a.ci_low < 0
    assert five_a.share_of_cities_holding == CITIES_3_TO_5  # rl beats it at every N in cities 3-5


def test_the_whole_claim_is_decided_by_its_lowest_pair_and_fails_where_a_part_fails(claim5):
    for cid in ("5", "5b"):
        row = claim5[cid]
        assert "(enhanced_los - heuristic at N=100)" in row.metric
        assert (row.value, row.ci_low, row.ci_high) == pytest.approx((-1.0, -1.0, -1.0))
        assert not row.holds and row.share_of_cities_holding == 0
    assert claim5["5"].share_of_cities_holding == 0  # 5a holds in 3 cities, 5b in none: the conjunction in none


def test_each_duration_is_compared_with_the_reference_at_the_same_duration(claim5):
    # against the heuristic's horizon average (-0.5) every gain before the horizon would be 0.5 higher:
    # los would beat it from N = 200 on and rl at every N
    assert claim5["5b"].holds_at == "N >= 500" and claim5["5a"].holds_at == "200, 1000"
    assert claim5["5a"].value == pytest.approx(0.0)


# -- claim 6: the enhanced designs beat rl, most for short durations --------------------------------
#
# Over rl (which itself ramps up: segments -1, -1/2, 0, 0):
#   plos (1, 1/2, 1/2, 1/2)                 -> P = (1, 0.75, 0.6, 0.55); shrink P(100) - P(1000) = 0.45
#   los  (2 + e, 3/2, 7/4, 2)               -> P = (2, 1.75, 1.75, 1.875) + (e, e/2, e/5, e/10); shrink 0.125 + 0.9 e
# with e = +-3/2 by seed in cities 3-5 only: there the seeds disagree on 6b (t CI over six seeds
# +-0.99 wide), in cities 0-2 los shrinks by exactly 0.125.

RL_RAMP = piecewise(-1.0, -0.5, 0.0, 0.0)
LOS_NOISE = seeds(1.5, G1)


def claim6_world(durations=DURATIONS):
    return world({"rl": RL_RAMP, "enhanced_plos": RL_RAMP + piecewise(1.0, 0.5, 0.5, 0.5),
                  "enhanced_los": RL_RAMP + piecewise(2.0 + LOS_NOISE, 1.5, 1.75, 2.0)}, durations=durations)


@pytest.fixture(scope="module")
def claim6():
    return by_id(table(claim6_world()))


def test_6a_holds_when_each_enhanced_design_beats_rl_at_every_duration(claim6):
    row = claim6["6a"]
    assert row.holds and row.holds_at == "N >= 100" and row.share_of_cities_holding == 1
    assert "(enhanced_plos - rl at N=1000)" in row.metric and row.value == pytest.approx(0.55)


def test_6b_is_decided_by_the_design_whose_shrink_reaches_lowest(claim6):
    row = claim6["6b"]
    assert "(enhanced_los)" in row.metric and "N=100" in row.metric and "N=1000" in row.metric
    assert row.value == pytest.approx(0.125)  # los's mean shrink; plos shrinks by 0.45
    assert row.ci_low < 0 < row.value and not row.holds  # a positive mean is not enough


def test_6b_holds_per_city_only_where_both_designs_shrink_significantly(claim6):
    # cities 0-2: both shrink exactly (0.45 and 0.125); cities 3-5: los's seeds disagree
    assert claim6["6b"].share_of_cities_holding == CITIES_3_TO_5
    assert claim6["6b"].share_of_cities_in_direction == 1  # los's mean shrink is 0.125 in every city
    assert claim6["6b"].share_of_cities_refuted == 0  # in cities 3-5 it is not shown, not refuted


def test_claim_6_holds_only_where_both_parts_hold(claim6):
    row = claim6["6"]
    assert claim6["6a"].holds and not claim6["6b"].holds and not row.holds
    # its verdict word is its parts' (6a holds, 6b is not shown), not that of its own pairs (6a's)
    assert (claim6["6a"].verdict, claim6["6b"].verdict, row.verdict) == ("holds", "not shown", "not shown")
    assert row.share_of_cities_holding == CITIES_3_TO_5  # 6a in every city, 6b in cities 0-2
    assert "(enhanced_plos - rl at N=1000)" in row.metric and row.value == pytest.approx(0.55)


def test_6b_compares_the_shortest_with_the_longest_duration_whatever_their_order():
    # the durations listed out of order (the horizon last, as the config requires)
    durations = [500, 100, 200, 1000]
    row = by_id(table(claim6_world(durations), durations))["6b"]
    assert "N=100" in row.metric and "N=1000" in row.metric
    assert row.value == pytest.approx(0.125) and not row.holds
    assert by_id(table(claim6_world(durations), durations))["6a"].holds_at == "N >= 100"


# -- the deciding pair: the lowest CI bound, not the lowest mean ------------------------------------
#
# Every pair's mean gain over the heuristic is 0.5 except plos at the horizon (segments 1/2, 1/2,
# 1/2, 0: P(1000) = 0.25, exactly, in every city and seed). los's first segment carries a city
# term (+-1) and a seed term (+-3/2): its gain at N = 100 has mean 0.5 and a CI far below 0, pooled
# and in every city. The lowest mean (0.25) would hold; the lowest bound (los at 100) does not.

CITY_SIGN = np.where(np.arange(6) % 2, -1.0, 1.0)[:, None, None]


@pytest.fixture(scope="module")
def noisy():
    los = piecewise(0.5 + CITY_SIGN + seeds(1.5), 0.5, 0.5, 0.5)
    plos = piecewise(0.5, 0.5, 0.5, 0.0)
    wide = piecewise(*[0.5 + CITY_SIGN + seeds(1.5)] * 4)  # the paper's set minus this one: mean 0.5, noisy
    return by_id(table(world({"heuristic": 0.0, "rl": 0.5, "enhanced_plos": plos, "enhanced_los": los,
                              "sweep.tight": plos - 0.25, "sweep.wide": plos - wide})))


def test_claims_over_all_pairs_are_decided_by_the_lowest_ci_bound(noisy):
    for cid in ("5", "5b"):
        row = noisy[cid]
        assert "(enhanced_los - heuristic at N=100)" in row.metric, row.metric
        assert row.value == pytest.approx(0.5) and row.ci_low < 0 and not row.holds


def test_a_city_is_decided_by_its_own_lowest_ci_bound(noisy):
    # in even cities los's gain at N = 100 is 1.5 +- 1.5 over seeds: its t CI reaches below 0, so
    # the claim fails there too, although its lowest mean (plos at the horizon, 0.25) is positive
    assert noisy["5"].share_of_cities_holding == 0 and noisy["5b"].share_of_cities_holding == 0


def test_a_part_without_noisy_pairs_holds(noisy):
    assert noisy["5a"].holds and noisy["5a"].holds_at == "N >= 100" and noisy["5a"].share_of_cities_holding == 1
    assert noisy["5a"].value == pytest.approx(0.5)


def test_claim_8_is_decided_by_the_set_whose_ci_reaches_lowest(noisy):
    row = noisy["8"]
    assert "(wide)" in row.metric and row.value == pytest.approx(0.5)
    assert row.ci_low < 0 and not row.holds and row.share_of_cities_holding == 0


def test_a_gain_at_a_duration_is_pooled_from_the_stream_named_by_its_pair_and_duration(noisy):
    # one quantity, one stream: los - heuristic over the first 100 slots, named by both designs and N
    from uavmaneuver.analysis.pooling import quantity_stream
    from uavmaneuver.analysis.stats import nested_mean_ci

    s = world({"heuristic": 0.0, "enhanced_los": piecewise(0.5 + CITY_SIGN + seeds(1.5), 0.5, 0.5, 0.5)})
    gain = s["prefix__enhanced_los"][..., 0] - s["prefix__heuristic"][..., 0]
    stream = quantity_stream(np.random.default_rng(11), "gain", "enhanced_los", "heuristic", 100)
    _, low, high = nested_mean_ci(gain, 0.95, CFG["bootstrap_resamples"], stream)
    row = noisy["5"]
    assert "(enhanced_los - heuristic at N=100)" in row.metric
    assert (row.ci_low, row.ci_high) == pytest.approx((low, high), abs=1e-12)
