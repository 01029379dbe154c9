"""Uplink NOMA with SIC: per-user rates for every decoding order add up to the sum rate."""

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from uavmaneuver.physics.noma import max_min_rates, sic_rates, sum_rate, symmetric_rate


def test_sum_rate_hand_values():
    assert sum_rate(np.array([1.0, 2.0, 4.0])) == pytest.approx(3.0)
    np.testing.assert_allclose(sum_rate(np.array([[0.0, 0.0], [1.0, 0.0]])), [0.0, 1.0])


def test_sic_rates_hand_values():
    a, b, c = 3.0, 5.0, 7.0
    # user 1 decoded first sees users 0 and 2 as noise, user 0 sees user 2, user 2 sees none
    rates = sic_rates(np.array([a, b, c]), [1, 0, 2])
    np.testing.assert_allclose(rates, [math.log2(1 + a / (1 + c)), math.log2(1 + b / (1 + a + c)), math.log2(1 + c)])


snr_arrays = st.integers(1, 4).flatmap(
    lambda k: hnp.arrays(
        float,
        st.tuples(st.integers(1, 3), st.just(k)),
        elements=st.floats(0.0, 1e6, allow_nan=False, allow_infinity=False),
    )
)


@settings(max_examples=100, deadline=None)
@given(snr=snr_arrays)
def test_sic_rates_add_up_to_sum_rate_for_every_order(snr):
    total = sum_rate(snr)
    k = snr.shape[-1]
    for order in itertools.permutations(range(k)):
        rates = sic_rates(snr, order)
        assert rates.shape == snr.shape
        assert np.all(rates >= 0)
        np.testing.assert_allclose(rates.sum(axis=-1), total, rtol=1e-10, atol=1e-12)
        # the user decoded last sees no interference
        np.testing.assert_allclose(rates[..., order[-1]], np.log2(1 + snr[..., order[-1]]))


def test_sic_rates_add_up_for_six_users_and_every_order():
    snr = np.random.default_rng(0).lognormal(0.0, 3.0, size=(4, 6))
    total = sum_rate(snr)
    for order in itertools.permutations(range(6)):
        rates = sic_rates(snr, order)
        assert np.all(rates >= 0)
        np.testing.assert_allclose(rates.sum(axis=-1), total, rtol=1e-12)


def test_sic_rates_depend_on_the_order():
    snr = np.array([10.0, 1.0])
    assert sic_rates(snr, [0, 1])[0] < sic_rates(snr, [1, 0])[0]


@pytest.mark.parametrize("order", [[0, 0, 1], [0, 1], [0, 1, 2, 3], [1, 2, 3], [-1, 0, 1]])
def test_bad_decoding_order_raises(order):
    with pytest.raises(ValueError, match=r"order must be a permutation of range\(3\)"):
        sic_rates(np.ones(3), order)


def test_no_users_raises():
    with pytest.raises(ValueError, match="order"):
        sic_rates(np.ones((2, 0)), [])


# -- every user's rate: symmetric rate and the max-min point ---------------------------------------

def subset_capacities(snr):
    """f(S) = log2(1 + sum over S of snr) of every non-empty bitmask S, (..., 2^K) (entry 0: f = 0)."""
    k = snr.shape[-1]
    members = (np.arange(1 << k)[:, None] >> np.arange(k)) & 1  # (2^K, K)
    return np.log2(1.0 + snr @ members.T), members


def fujishige_by_enumeration(snr):
    """The lexicographic max-min point of one point's region by enumerating every subset (bitmasks):
    the subset with the smallest contracted f(S) / |S| gets that rate, contract, repeat."""
    f, members = subset_capacities(snr)
    k, full, assigned = snr.shape[-1], (1 << snr.shape[-1]) - 1, 0
    rates = np.zeros(k)
    while assigned != full:
        best, best_mask = np.inf, 0
        for mask in range(1, full + 1):
            if mask & assigned:
                continue
            value = (f[mask | assigned] - f[assigned]) / members[mask].sum()
            if value < best - 1e-12 or (value <= best + 1e-12 and members[mask].sum() > members[best_mask].sum()):
                best, best_mask = min(best, value), mask
        rates[members[best_mask] == 1] = best
        assigned |= best_mask
    return rates


def lexicographic_max_min_by_linprog(snr):
    """The lexicographic max-min rates over time sharing between the K! SIC orders, by iterated
    linear programmes: maximise the smallest rate of the users not yet fixed, then fix the users
    that cannot get more than it (each tested by a second programme), repeat."""
    from scipy.optimize import linprog

    k = snr.shape[-1]
    orders = list(itertools.permutations(range(k)))
    vertex = np.array([sic_rates(snr, o) for o in orders]).T  # (K, orders): rates of user k per order
    n = len(orders)
    fixed = {}
    while len(fixed) < k:
        free = [u for u in range(k) if u not in fixed]
        w_eq = [np.ones(n)] + [vertex[u] for u in fixed]  # weights sum to 1, fixed users keep their rate
        b_eq = [1.0] + [fixed[u] for u in fixed]
        # variables (weights, t): maximise t subject to every free user's rate >= t
        res = linprog(np.append(np.zeros(n), -1.0), A_ub=[np.append(-vertex[u], 1.0) for u in free],
                      b_ub=np.zeros(len(free)), A_eq=[np.append(w, 0.0) for w in w_eq], b_eq=b_eq,
                      bounds=[(0, None)] * n + [(None, None)])
        t = -res.fun
        newly = []
        for u in free:  # can user u get more than t while every other free user keeps t?
            others = [v for v in free if v != u]
            best = linprog(-vertex[u], A_ub=[-vertex[v] for v in others] or None, b_ub=[-t] * len(others) or None,
                           A_eq=w_eq, b_eq=b_eq, bounds=[(0, None)] * n)
            if -best.fun <= t + 1e-7:
                newly.append(u)
        for u in newly:
            fixed[u] = t
    return np.array([fixed[u] for u in range(k)])


positive_snr = st.integers(1, 6).flatmap(
    lambda k: hnp.arrays(float, st.tuples(st.integers(1, 4), st.just(k)),
                         elements=st.floats(1e-3, 1e4, allow_nan=False, allow_infinity=False))
)


@settings(max_examples=100, deadline=None)
@given(snr=positive_snr)
def test_max_min_point_lies_in_the_region_and_on_its_dominant_face(snr):
    rates = max_min_rates(snr)
    f, members = subset_capacities(snr)
    assert rates.shape == snr.shape
    load = rates @ members.T  # (..., 2^K): rate of every subset
    assert np.all(load <= f * (1 + 1e-9) + 1e-12)
    np.testing.assert_allclose(rates.sum(axis=-1), sum_rate(snr), rtol=1e-10)
    np.testing.assert_allclose(rates.min(axis=-1), symmetric_rate(snr), rtol=1e-10)


@settings(max_examples=100, deadline=None)
@given(snr=positive_snr)
def test_symmetric_rate_is_the_smallest_subset_capacity_per_user(snr):
    f, members = subset_capacities(snr)
    by_enumeration = (f[..., 1:] / members[1:].sum(axis=1)).min(axis=-1)
    np.testing.assert_allclose(symmetric_rate(snr), by_enumeration, rtol=1e-12)


@settings(max_examples=60, deadline=None)
@given(snr=positive_snr)
def test_max_min_rates_match_fujishige_by_subset_enumeration(snr):
    expected = np.array([fujishige_by_enumeration(point) for point in snr.reshape(-1, snr.shape[-1])])
    np.testing.assert_allclose(max_min_rates(snr).reshape(expected.shape), expected, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("k", [2, 3, 4])
def test_max_min_rates_match_lexicographic_linear_programmes_over_decoding_orders(k):
    rng = np.random.default_rng(k)
    snr = np.concatenate([rng.lognormal(0.0, 2.0, (6, k)), [np.full(k, 3.0)], [np.geomspace(0.01, 100, k)]])
    for point in snr:
        np.testing.assert_allclose(max_min_rates(point), lexicographic_max_min_by_linprog(point), rtol=1e-6,
                                   atol=1e-7)


def test_max_min_rates_known_answers():
    # equal users split the sum rate evenly
    np.testing.assert_allclose(max_min_rates(np.full(3, 5.0)), np.full(3, math.log2(16) / 3))
    # a weak user alone: it gets its single-user capacity, the strong one the rest
    weak, strong = 1.0, 1000.0
    rates = max_min_rates(np.array([strong, weak]))
    np.testing.assert_allclose(rates, [math.log2(1 + weak + strong) - 1.0, 1.0])
    assert symmetric_rate(np.array([strong, weak])) == pytest.approx(1.0)
    # leading axes are kept and each point is independent
    stacked = np.stack([np.full(3, 5.0), [strong, weak, 2.0]])
    np.testing.assert_allclose(max_min_rates(stacked[None])[0, 1], max_min_rates(stacked[1]))


def test_strongest_first_decodes_by_decreasing_snr():
    snr = np.array([[3.0, 7.0, 5.0], [1.0, 1.0, 2.0]])
    np.testing.assert_array_equal(sic_rates(snr, "strongest_first")[0], sic_rates(snr[0], [1, 2, 0]))
    np.testing.assert_array_equal(sic_rates(snr, "strongest_first")[1], sic_rates(snr[1], [2, 0, 1]))
    np.testing.assert_allclose(sic_rates(snr, "strongest_first").sum(-1), sum_rate(snr))
    with pytest.raises(ValueError, match="strongest_first"):
        sic_rates(snr, "weakest_first")
