"""Known answers, brute-force cross-checks and coverage for the statistics across designs
(uavmaneuver.analysis.design_scores, re-exported by uavmaneuver.stats, and the stratified
bootstrap of uavmaneuver.analysis.design_comparison)."""

import numpy as np
import pytest

import uavmaneuver.stats
from uavmaneuver.analysis import design_scores
from uavmaneuver.analysis.design_comparison import improvement_interval, iqm_interval, profile_bands
from uavmaneuver.analysis.stats import _nested_draws, percentile_ci
from uavmaneuver.stats import iqm, performance_profile, probability_of_improvement

# -- the point statistics --------------------------------------------------------------------------


def test_the_statistics_module_re_exports_the_three_functions():
    for name in ("iqm", "probability_of_improvement", "performance_profile"):
        assert getattr(uavmaneuver.stats, name) is getattr(design_scores, name)


def test_iqm_of_data_with_known_quartiles():
    # 1..8: floor(8 / 4) = 2 cut off each end, the mean of 3, 4, 5, 6
    assert iqm(np.arange(1.0, 9.0)) == 4.5
    # the outer quarters do not move it, however far out they lie
    assert iqm([-1e9, -5.0, 2.0, 3.0, 4.0, 5.0, 50.0, 1e9]) == 3.5
    # 1..9: floor(9 / 4) = 2 off each end, the mean of 3..7
    assert iqm(np.arange(1.0, 10.0)) == 5.0
    # squares of 1..11: floor(11 / 4) = 2 off each end, the mean of 3^2..9^2 = 280 / 7 (cutting 3,
    # as rounding 2.75 would, gives 190 / 5 = 38)
    assert iqm(np.arange(1.0, 12.0) ** 2) == 40.0
    # over every element of a (cities, seeds) array, not along an axis
    shuffled = np.random.default_rng(0).permutation(np.arange(1.0, 9.0)).reshape(2, 4)
    assert iqm(shuffled) == 4.5
    assert iqm([[7.0]]) == 7.0  # fewer than 4 values: none is cut


def test_iqm_is_scipys_trim_mean_of_a_quarter():
    st = pytest.importorskip("scipy.stats")
    g = np.random.default_rng(1)
    for n in range(1, 41):
        x = g.standard_cauchy((n, 1)) if n % 2 else g.normal(size=(1, n))
        assert iqm(x) == pytest.approx(st.trim_mean(x.ravel(), 0.25), rel=1e-12, abs=1e-12), n


def test_the_statistics_refuse_empty_and_non_finite_input():
    for bad in ([], [1.0, np.nan], [np.inf, 1.0]):
        with pytest.raises(ValueError, match="iqm"):
            iqm(bad)
    with pytest.raises(ValueError, match=r"\(cities, seeds\)"):
        probability_of_improvement(np.ones((2, 3)), np.ones((2, 4)))
    with pytest.raises(ValueError, match=r"\(cities, seeds\)"):
        probability_of_improvement(np.ones(3), np.ones(3))


def test_probability_of_improvement_is_one_half_for_exchangeable_designs():
    # Y's runs are X's runs of the same city in another seed order: the two designs are one
    # sample in each city, so every pair (i, j) that X wins is a pair (j, i) it loses, and
    # P(X > Y) is exactly 1/2 (the S ties of equal runs count one half each).
    g = np.random.default_rng(2)
    x = g.normal(size=(7, 5)) + g.normal(size=(7, 1))
    y = np.stack([g.permutation(row) for row in x])
    assert probability_of_improvement(x, y) == 0.5
    assert probability_of_improvement(x, x) == 0.5


def test_probability_of_improvement_of_a_dominating_design_and_of_ties():
    g = np.random.default_rng(3)
    y = g.normal(size=(4, 6))
    x = y.max() + 1 + g.random((4, 6))  # every run of X beats every run of Y
    assert probability_of_improvement(x, y) == 1.0
    assert probability_of_improvement(y, x) == 0.0
    # one city: X = (1, 2), Y = (2, 3): of the four pairs, one tie (2 = 2), three losses
    assert probability_of_improvement([[1.0, 2.0]], [[2.0, 3.0]]) == 0.125
    assert probability_of_improvement(np.full((3, 4), 2.0), np.full((3, 4), 2.0)) == 0.5


def test_probability_of_improvement_compares_runs_within_cities_and_averages_the_cities():
    # City 0: X 3 vs Y 2; city 1: X 1 vs Y 0. X wins in both cities: 1. Pooling the runs across
    # cities would compare city 1's X with city 0's Y and give 3/4.
    assert probability_of_improvement([[3.0], [1.0]], [[2.0], [0.0]]) == 1.0
    # the mean of the cities' own shares of pairs won, and P(Y > X) its complement
    g = np.random.default_rng(4)
    x, y = g.normal(size=(5, 3)), g.normal(size=(5, 3))
    assert probability_of_improvement(x, y) + probability_of_improvement(y, x) == pytest.approx(1.0, abs=1e-15)
    by_city = [np.mean(x[c][:, None] > y[c][None, :]) for c in range(5)]  # no ties in continuous draws
    assert probability_of_improvement(x, y) == pytest.approx(np.mean(by_city), abs=1e-15)


def test_performance_profile_known_answers():
    scores = np.array([[1.0, 2.0], [3.0, 4.0]])
    taus = [0.0, 1.0, 2.5, 4.0, 5.0]
    np.testing.assert_array_equal(performance_profile(scores, taus), [1.0, 0.75, 0.5, 0.0, 0.0])  # strictly above


def test_performance_profile_is_non_increasing_and_ends_at_zero():
    g = np.random.default_rng(5)
    scores = np.round(g.normal(1.0, 0.2, (8, 6)), 2)  # rounded: ties
    taus = np.linspace(scores.min(), scores.max(), 101)
    profile = performance_profile(scores, taus)
    assert np.all(np.diff(profile) <= 0)
    assert profile[-1] == 0.0 and profile[0] == 1 - np.mean(scores == scores.min())
    brute = [(scores > t).mean() for t in taus]
    np.testing.assert_allclose(profile, brute, atol=1e-15)


# -- the stratified bootstrap ---------------------------------------------------------------------


def resampled(values, rng, resamples):
    """Every nested resample of a (cities, seeds) array, drawn as _nested_draws draws them."""
    out = []
    for _, cities, seeds in _nested_draws(rng, *values.shape, resamples):
        out.extend(values[cities[..., None], seeds])  # each (cities, seeds)
    return out


def test_iqm_interval_is_the_percentile_interval_of_the_resamples_iqms():
    g = np.random.default_rng(6)
    scores = g.normal(1.0, 0.1, (6, 5)) + g.normal(0, 0.1, (6, 1))
    value, low, high = iqm_interval(scores, 300, np.random.default_rng(7))
    brute = [iqm(r) for r in resampled(scores, np.random.default_rng(7), 300)]
    assert value == iqm(scores)
    assert (low, high) == pytest.approx(percentile_ci(brute), abs=1e-14)


def test_improvement_interval_resamples_x_and_y_with_the_same_seeds():
    # Brute force: each resample's (city, seed) draws applied to X and to Y alike, then P(X > Y)
    # of the drawn samples; the quadratic form w^T M w must give the same value per resample.
    g = np.random.default_rng(8)
    common = g.normal(size=(5, 4))  # what a city and seed give both designs (the channel draws)
    x, y = common + 0.3 * g.normal(size=(5, 4)), common + 0.3 * g.normal(size=(5, 4)) + 0.1
    p, low, high = improvement_interval(x, y, 400, np.random.default_rng(9))
    draws = _nested_draws(np.random.default_rng(9), *x.shape, 400)
    brute = [probability_of_improvement(x[c[:, None], s], y[c[:, None], s]) for _, cities, seeds in draws
             for c, s in zip(cities, seeds)]
    assert p == probability_of_improvement(x, y)
    assert (low, high) == pytest.approx(percentile_ci(brute), abs=1e-14)


def test_profile_bands_are_the_percentile_bands_of_the_resamples_profiles():
    g = np.random.default_rng(10)
    scores = g.normal(1.0, 0.2, (6, 4))
    taus = np.linspace(scores.min(), scores.max(), 11)
    share, low, high = profile_bands(scores, taus, 200, np.random.default_rng(11))
    brute = np.array([performance_profile(r, taus) for r in resampled(scores, np.random.default_rng(11), 200)])
    np.testing.assert_array_equal(share, performance_profile(scores, taus))
    np.testing.assert_allclose(low, np.percentile(brute, 2.5, axis=0), atol=1e-14)
    np.testing.assert_allclose(high, np.percentile(brute, 97.5, axis=0), atol=1e-14)
    assert high[-1] == low[-1] == 0.0 and np.all(low <= share) and np.all(share <= high)


def test_iqm_interval_covers_the_truth_at_its_nominal_rate():
    # City effects N(0, 1) and seed noise N(0, 1), 20 cities of 6 seeds: every run is symmetric
    # about 0, so the IQM of a sample estimates 0. Seeds of a city are not independent: an
    # interval that resampled seeds alone would cover about 0.6 of the time.
    g, hits, replications = np.random.default_rng(12), 0, 300
    for r in range(replications):
        scores = g.normal(size=(20, 1)) + g.normal(size=(20, 6))
        _, low, high = iqm_interval(scores, 300, np.random.default_rng([12, r]))
        hits += low <= 0 <= high
    assert 0.91 <= hits / replications <= 0.99  # measured 0.94 to 0.97 on other seeds


def test_improvement_interval_covers_the_truth_at_its_nominal_rate():
    # Per city, X = a + e and Y = a + d + e', with e, e' N(0, 1) and a city shift d ~ N(0.5, 1.5^2):
    # the city's P(X > Y) is Phi(-d / sqrt(2)), whose mean over cities is Phi(-0.5 / sqrt(2 + 1.5^2)).
    norm = pytest.importorskip("scipy.stats").norm
    truth = norm.cdf(-0.5 / np.sqrt(2 + 1.5 ** 2))
    g, hits, replications = np.random.default_rng(13), 0, 200
    for r in range(replications):
        a, d = g.normal(size=(20, 1)), g.normal(0.5, 1.5, (20, 1))
        x, y = a + g.normal(size=(20, 8)), a + d + g.normal(size=(20, 8))
        _, low, high = improvement_interval(x, y, 300, np.random.default_rng([13, r]))
        hits += low <= truth <= high
    # measured 0.935 to 0.985 on other seeds: the second stage adds the seed noise once more, a
    # little conservative; seeds resampled without cities would cover about half of the time
    assert 0.91 <= hits / replications <= 1.0
