"""Censored convergence slots: the censoring rule, the Kaplan-Meier median and the restricted
mean on known answers, and the censoring-aware readings of claims 1-3."""

import numpy as np
import pytest

from uavmaneuver.analysis.convergence_claims import Convergence, censoring_readings, km_median, survival_table


def conv(points, censoring=9000, band=(2000, 6000), draws=None):
    """A Convergence of (3, B) slots with identity resamples (each resample draws every city once)
    unless `draws` (R, B) is given; its seed bootstrap is the point itself."""
    points = np.asarray(points, float)
    n = points.shape[1]
    draws = np.tile(np.arange(n), (5, 1)) if draws is None else np.asarray(draws)
    return Convergence(points, np.repeat(points[None], len(draws), axis=0), draws, censoring, band)


def test_a_slot_is_censored_only_past_the_horizon_minus_the_final_window():
    c = conv([[8990, 9000, 9010, 9990], [0, 0, 0, 0], [0, 0, 0, 0]])
    assert c.censored[0].tolist() == [False, False, True, True]


def test_km_median_is_the_ceil_half_order_statistic_or_not_reached():
    assert km_median([300, 100, 200], [False, False, False]) == 200
    assert km_median([300, 100, 200, 400], [False] * 4) == 200  # KM: the smallest t with S(t) <= 1/2
    assert km_median([100, 9500, 9800, 200], [False, True, True, False]) == 200  # half converged by 200
    assert km_median([100, 9500, 9800, 9900], [False, True, True, True]) == np.inf  # not reached
    rows = np.array([[100, 200, 300], [9100, 9200, 100]])  # leading axes: many resamples at once
    assert km_median(rows, rows > 9000).tolist() == [200, np.inf]


def test_the_survival_table_counts_censored_cities_and_restricts_the_mean():
    table = survival_table(conv([[1000, 3000, 9500, 9900], [1000, 1000, 1000, 5000], [2000, 2000, 7000, 8000]]))
    rl = table.set_index("policy").loc["rl"]
    assert rl.censored_share == 0.5 and rl.km_median_slot == 3000
    assert rl.converged_by_band_share == 0.5 and rl.converged_by_censoring_share == 0.5
    assert rl.restricted_mean_slot == (1000 + 3000 + 9000 + 9000) / 4  # censored cities count at 9,000
    assert rl.restricted_mean_ci_low == rl.restricted_mean_ci_high == rl.restricted_mean_slot  # identity draws
    los = table.set_index("policy").loc["enhanced_los"]
    assert los.censored_share == 0 and los.converged_by_band_share == 0.5 and los.km_median_slot == 2000


def test_the_censoring_aware_readings_decide_on_the_median_and_restricted_means():
    # rl: half the cities censored, median 3000 inside the band; both enhanced designs faster
    c = conv([[1000, 3000, 9500, 9900], [500, 1000, 8000, 8500], [800, 900, 8000, 8500]])
    readings = censoring_readings(c).set_index("claim_id")
    assert readings.verdict["1"] == "holds" and readings.value["1"] == 3000
    assert readings.censored_share["1"] == 0.5
    # restricted: rl (1000, 3000, 9000, 9000) - plos (500, 1000, 8000, 8500): mean 1000; - los
    # (800, 900, 8000, 8500): mean 950, the smaller of the two
    assert readings.value["2"] == pytest.approx(950) and readings.verdict["2"] == "holds"
    # identity resamples: the interval of "both designs" is the smaller gain's, 950, not the larger's
    assert (readings.ci_low["2"], readings.ci_high["2"]) == pytest.approx((950, 950))
    # los - plos: (300, -100, 0, 0) / 4 = 50 with identity resamples: a point above 0
    assert readings.value["3"] == pytest.approx(50) and readings.verdict["3"] == "holds"
    assert (readings.censoring_slot == 9000).all() and (readings.n_cities == 4).all()


def test_a_median_not_reached_refutes_the_band_reading():
    c = conv([[9500, 9600, 9700, 100], [100] * 4, [100] * 4])
    readings = censoring_readings(c).set_index("claim_id")
    assert readings.value["1"] == np.inf and readings.verdict["1"] == "refuted"


def test_resampled_medians_give_an_interval_and_infinite_bounds_stay_infinite():
    points = [[1000, 2000, 3000, 9500], [100] * 4, [100] * 4]
    draws = np.array([[0, 1, 2, 3], [3, 3, 3, 0], [0, 0, 1, 1], [2, 2, 2, 2], [0, 1, 3, 3]])
    readings = censoring_readings(conv(points, draws=draws)).set_index("claim_id")
    assert readings.ci_low["1"] == 1000 and readings.ci_high["1"] == np.inf
    assert readings.verdict["1"] == "not shown"
