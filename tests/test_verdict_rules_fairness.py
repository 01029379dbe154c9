"""Fairness claims F1-F3 on synthetic summaries whose designs differ, with answers worked out by hand.

Six cities (two groups of three), six seeds, three users. Each design's users get fixed average
rates (so its worst user and equal-share ratio are known), except where noise is put in on purpose.
A claim over designs or pairs holds when every one of them does, and it is reported by the one
whose interval reaches furthest past the threshold (F1, F3: the highest upper bound; F2: the
lowest lower bound).
"""

import numpy as np
import pytest

from uavmaneuver.analysis.fairness_claims import fairness_claims

B, S = 6, 6
G1 = np.arange(B) >= 3
EVEN = np.arange(B) % 2 == 0
WOBBLE = np.array([1, -1, 1, -1, -1, 1], float)


def users(*rates):
    """(B, S, 3) users' average rates; each rate a scalar or a (B, S) array."""
    return np.stack(np.broadcast_arrays(*[np.broadcast_to(np.asarray(r, float), (B, S)) for r in rates]), axis=-1)


def worst_for_ratio(ratio, others=3.0):
    """The worst user's rate that gives equal-share ratio `ratio` when the other users get `others` in all."""
    return ratio * others / (3 - ratio)  # ratio = w / ((others + w) / 3)


def summaries(designs):
    out = {}
    for p, u in designs.items():
        out[f"users__{p}"] = out[f"users_sic__{p}"] = u
        out[f"prefix__{p}"] = np.stack([u.sum(-1)] * 3, axis=-1)  # the sum rate at every duration
        out[f"symmetric__{p}"] = np.repeat(u.min(-1)[..., None], 4, axis=-1)
    return out


def claims(designs, **cfg):
    cfg = {"fair_equal_share_below": 0.5, "fair_sum_rate_loss_below": 0.1, "bootstrap_resamples": 300, **cfg}
    return {r.claim_id: r for r in fairness_claims(summaries(designs), cfg, np.random.default_rng(7)).itertuples()}


# Every sum-rate design leaves its worst user below half an equal share:
#   rl (1, 2, 0.3): its worst user is the last, ratio 0.3 / 1.1 = 0.273
#   plos (0.25, 1, 2): 0.25 / (3.25 / 3) = 0.231; heuristic (0.4, 1, 2): 0.4 / (3.4 / 3) = 0.353
#   los: ratio 0.45 in even cities, 0.15 in odd ones, +-0.08 by seed: mean 0.3, its CI reaching
#   highest (about 0.42), and in even cities its t CI over seeds reaching above 0.5.
# The fair learners: rl_fair (0.9, 1.735, 0.5), 0.2 more for the worst user, 0.95 of rl's sum rate;
# enhanced_fair 0.92 of plos's sum rate, its worst user 0.3 better in cities 0-2, 0.1 worse in 3-5.
LOS_RATIO = np.where(EVEN, 0.45, 0.15)[:, None] + 0.08 * WOBBLE[None, :]
HOLDING = {
    "rl": users(1.0, 2.0, 0.3), "enhanced_plos": users(0.25, 1.0, 2.0), "heuristic": users(0.4, 1.0, 2.0),
    "enhanced_los": users(1.0, worst_for_ratio(LOS_RATIO), 2.0),
    "rl_fair": users(0.9, 1.735, 0.5),
    "enhanced_fair": users(np.where(G1, 0.15, 0.55)[:, None], np.where(G1, 1.24, 0.94)[:, None],
                           np.where(G1, 1.6, 1.5)[:, None]),
}


@pytest.fixture(scope="module")
def holding():
    return claims(HOLDING)


def test_f1_holds_when_every_sum_rate_design_stays_below_half_an_equal_share(holding):
    assert holding["F1"].holds and holding["F1"].ci_high < 0.5


def test_f1_is_reported_by_the_design_whose_upper_bound_is_highest(holding):
    row = holding["F1"]  # los (mean 0.3) reaches above the heuristic's exact 0.353; plos's 0.231 is lowest
    assert row.metric.endswith(", enhanced_los") and row.value == pytest.approx(0.3)
    assert row.ci_high > 3 * 0.4 / 3.4


def test_f1_holds_in_a_city_only_if_every_design_does(holding):
    # even cities: los's t CI over seeds, 0.45 +- 0.09, reaches above 0.5
    assert holding["F1"].share_of_cities_holding == 0.5


def test_f2_needs_both_pairs_and_is_reported_by_the_lower_one(holding):
    row = holding["F2"]
    assert "enhanced_fair - enhanced_plos" in row.metric and row.value == pytest.approx(0.1)
    assert row.ci_low < 0 and not row.holds
    assert row.share_of_cities_holding == 0.5  # cities 0-2: both pairs gain; 3-5: enhanced_fair loses 0.1


def test_f3_holds_below_a_tenth_and_is_reported_by_the_larger_loss(holding):
    row = holding["F3"]
    assert row.holds and "enhanced_fair / enhanced_plos" in row.metric
    assert row.value == pytest.approx(0.08) and row.share_of_cities_holding == 1


# The heuristic's worst user gets 0.6 of an equal share (0.75, 1, 2); everything else as above but
# exact; enhanced_fair's sum rate is exactly 3/4 of plos's (2.4375 of 3.25): a loss on the threshold.
FAILING = {**HOLDING, "heuristic": users(0.75, 1.0, 2.0), "enhanced_los": users(1.0, 0.5, 2.0),
           "enhanced_fair": users(0.5, 0.8125, 1.125)}


@pytest.fixture(scope="module")
def failing():
    return claims(FAILING, fair_sum_rate_loss_below=0.25)


def test_f1_fails_when_any_sum_rate_design_reaches_half_an_equal_share(failing):
    row = failing["F1"]
    assert not row.holds and row.metric.endswith(", heuristic") and row.value == pytest.approx(0.6)
    assert row.share_of_cities_holding == 0


def test_f3_fails_when_a_loss_lies_on_the_threshold(failing):
    row = failing["F3"]
    assert (row.value, row.ci_high) == (0.25, 0.25) and not row.holds
    assert row.share_of_cities_holding == 0


def test_f2_holds_when_both_pairs_raise_the_worst_user(failing):
    row = failing["F2"]  # rl_fair +0.2, enhanced_fair 0.5 against plos's 0.25
    assert row.holds and "rl_fair - rl" in row.metric and row.value == pytest.approx(0.2)
    assert row.share_of_cities_holding == 1
