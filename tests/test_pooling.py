"""Pooled intervals named by their quantity, the decision of a claim over several pairs, and the
t interval that keeps its coverage at the regime map's six cities."""

import numpy as np
import pytest

from uavmaneuver.analysis.pooling import Pooling, city_t_interval, conjunction, decide_pairs, quantity_stream
from uavmaneuver.analysis.stats import nested_mean_ci
from uavmaneuver.analysis.verdicts import HOLDS, NOT_SHOWN, REFUTED
from uavmaneuver.core.streams import stream


def test_a_quantitys_stream_depends_on_its_name_and_parent_not_on_the_parents_state():
    parent = stream(7, "claims")
    first = quantity_stream(parent, "gain", "rl", "heuristic", 100).random(4)
    parent.random(1000)  # advancing the parent changes nothing
    assert np.array_equal(quantity_stream(parent, "gain", "rl", "heuristic", 100).random(4), first)
    assert not np.array_equal(quantity_stream(parent, "gain", "rl", "heuristic", 250).random(4), first)
    assert not np.array_equal(quantity_stream(stream(8, "claims"), "gain", "rl", "heuristic", 100).random(4), first)
    # another table's generator of the same root seed (another stream name) gives other resamples
    assert not np.array_equal(quantity_stream(stream(7, "fairness"), "gain", "rl", "heuristic", 100).random(4), first)


def test_one_quantity_gets_one_interval_whatever_else_a_table_pools():
    rng = np.random.default_rng(3)
    values = rng.normal(1.0, 1.0, (5, 4))
    alone = Pooling(stream(1, "claims"), 300).interval(values, "gain", "a", "b")
    other = Pooling(stream(1, "claims"), 300)
    other.interval(rng.normal(size=(5, 4)), "gain", "c", "d")  # another row pooled first
    assert other.interval(values, "gain", "a", "b") == alone
    assert alone == nested_mean_ci(values, 0.95, 300, quantity_stream(stream(1, "claims"), "gain", "a", "b"))


def _pairs(means, n_cities=6, n_seeds=8, spread=0.05, seed=0):
    """(P, B, S) values around `means` (one per pair), little noise: known verdicts."""
    rng = np.random.default_rng(seed)
    return np.asarray(means, float)[:, None, None] + spread * rng.standard_normal((len(means), n_cities, n_seeds))


def test_a_claim_over_pairs_is_refuted_by_one_pair_while_the_lowest_bound_decides():
    values = _pairs([1.0, -1.0, 0.5])
    d = decide_pairs(values, ["a", "b", "c"], [("q", i) for i in range(3)], Pooling(stream(0), 200))
    assert d.pooled[0] == "b" and not d.holds and d.verdict == REFUTED
    assert list(d.city["verdict"]) == [REFUTED] * 6 and not d.city["direction"].any()


def test_a_claim_over_pairs_holds_only_when_every_pair_does():
    d = decide_pairs(_pairs([1.0, 0.3]), ["a", "b"], [("q", 0), ("q", 1)], Pooling(stream(0), 200))
    assert d.holds and d.verdict == HOLDS and d.pooled[0] == "b"
    d = decide_pairs(_pairs([1.0, 0.0], spread=1.0), ["a", "b"], [("q", 0), ("q", 1)], Pooling(stream(0), 200))
    assert not d.holds and d.verdict == NOT_SHOWN


def test_by_mean_the_worst_design_decides_but_any_refuted_pair_refutes():
    # "b" has the lower mean but a wide interval; "c" is narrowly below 0: refuted by c
    rng = np.random.default_rng(1)
    values = np.stack([np.full((6, 8), 2.0) + 0.01 * rng.standard_normal((6, 8)),
                       -1.0 + 3.0 * rng.standard_normal((6, 8)),
                       np.full((6, 8), -0.2) + 0.01 * rng.standard_normal((6, 8))])
    d = decide_pairs(values, ["a", "b", "c"], [("q", i) for i in range(3)], Pooling(stream(0), 200), by="mean")
    assert d.pooled[0] == "b"
    assert not d.holds and d.verdict == REFUTED


def test_a_narrow_refuted_pair_refutes_although_a_wide_pair_decides():
    # "a" straddles 0 widely and has the lowest lower bound; "b" lies narrowly below 0
    rng = np.random.default_rng(2)
    values = np.stack([3.0 * rng.standard_normal((6, 8)), -0.2 + 0.01 * rng.standard_normal((6, 8))])
    d = decide_pairs(values, ["a", "b"], [("q", 0), ("q", 1)], Pooling(stream(0), 200))
    assert d.pooled[0] == "a" and d.low[0] < 0 < d.high[0] and d.high[1] < 0
    assert not d.holds and d.verdict == REFUTED and list(d.verdicts) == [NOT_SHOWN, REFUTED]


def test_a_claim_below_its_threshold_is_decided_by_the_highest_upper_bound():
    values = _pairs([0.3, 0.45, 0.2])
    d = decide_pairs(values, ["a", "b", "c"], [("q", i) for i in range(3)], Pooling(stream(0), 200), 0.5, "below")
    assert d.pooled[0] == "b" and d.holds and d.verdict == HOLDS
    d = decide_pairs(_pairs([0.3, 0.7]), ["a", "b"], [("q", 0), ("q", 1)], Pooling(stream(0), 200), 0.5, "below")
    assert d.verdict == REFUTED


def test_a_conjunction_is_refuted_by_a_refuted_part_city_by_city():
    holds = {"holds": True, "verdict": HOLDS, "city": {"holds": np.array([True, True]),
                                                       "verdict": np.array([HOLDS, HOLDS]),
                                                       "direction": np.array([True, True])}}
    refuted = {"holds": False, "verdict": REFUTED, "city": {"holds": np.array([False, True]),
                                                            "verdict": np.array([REFUTED, HOLDS]),
                                                            "direction": np.array([False, True])}}
    h, word, city = conjunction([holds, refuted])
    assert not h and word == REFUTED
    assert list(city["verdict"]) == [REFUTED, HOLDS] and list(city["holds"]) == [False, True]
    assert list(city["direction"]) == [False, True]  # a city points the claim's way when every part does
    h, word, city = conjunction([refuted, holds])  # the parts in the other order: the same verdicts
    assert not h and word == REFUTED and list(city["verdict"]) == [REFUTED, HOLDS]


def _coverage(interval, n_cities=6, n_seeds=8, reps=1500, seed=11):
    """Share of `reps` hierarchical samples (city effect sd 1, seed noise sd 1, true mean 0)
    whose interval covers the true mean."""
    rng = np.random.default_rng(seed)
    hits = 0
    for _ in range(reps):
        values = rng.standard_normal((n_cities, 1)) + rng.standard_normal((n_cities, n_seeds))
        _, low, high = interval(values, rng)
        hits += low <= 0.0 <= high
    return hits / reps


def test_the_t_interval_of_city_means_covers_at_six_cities_where_the_bootstrap_does_not():
    t_cov = _coverage(lambda x, rng: city_t_interval(x.mean(axis=1)))
    boot_cov = _coverage(lambda x, rng: nested_mean_ci(x, 0.95, 400, rng), reps=600)
    # 1,500 replications: a binomial sd of 0.006 around the nominal 0.95
    assert 0.93 <= t_cov <= 0.97
    assert boot_cov < 0.92  # the percentile bootstrap over 6 clusters undercovers (about 0.88)


def test_the_t_method_pools_city_means():
    values = np.arange(24, dtype=float).reshape(6, 4)
    mean, low, high = Pooling(stream(0), 100, "t").interval(values, "q")
    assert (mean, low, high) == city_t_interval(values.mean(axis=1))
    with pytest.raises(ValueError, match="pooling method"):
        Pooling(stream(0), 100, "normal")
