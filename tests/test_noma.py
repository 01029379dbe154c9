"""Uplink NOMA with SIC: per-user rates for every decoding order add up to the sum rate."""

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from uavmaneuver.noma import sic_rates, sum_rate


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
