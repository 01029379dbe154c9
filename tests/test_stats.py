"""Known answers and coverage for the statistics behind every verdict (uavmaneuver.analysis.stats)."""

import numpy as np
import pytest
from scipy import stats as st

from uavmaneuver.analysis.stats import (
    NESTED_BOOTSTRAP_SEED,
    bootstrap,
    convergence_slot,
    mean_ci,
    moving_average,
    nested_mean_ci,
    nested_mean_ci_curve,
    percentile_ci,
    share_ci,
)

# -- mean_ci ---------------------------------------------------------------------------------------


def test_mean_ci_hand_computed_t_interval():
    # x = 1..5: mean 3, sample sd sqrt(2.5), se sqrt(0.5) = 0.707107; t(0.975, 4) = 2.776445 (tables)
    mean, low, high, n = mean_ci([1.0, 2.0, 3.0, 4.0, 5.0])
    assert n == 5
    assert mean == pytest.approx(3.0)
    assert low == pytest.approx(3.0 - 2.776445 * 0.7071068, abs=1e-5)  # 1.036757
    assert high == pytest.approx(3.0 + 2.776445 * 0.7071068, abs=1e-5)  # 4.963243


def test_mean_ci_along_an_axis_and_single_seed():
    x = np.array([[1.0, 10.0], [3.0, 10.0]])  # (seeds, slots)
    mean, low, high, n = mean_ci(x, axis=0)
    # two seeds 1 and 3: sd sqrt(2), se 1, t(0.975, 1) = 12.706205
    np.testing.assert_allclose(mean, [2.0, 10.0])
    np.testing.assert_allclose(low, [2.0 - 12.706205, 10.0], atol=1e-5)
    np.testing.assert_allclose(high, [2.0 + 12.706205, 10.0], atol=1e-5)
    assert n == 2
    m1, l1, h1, n1 = mean_ci([4.0])
    assert (m1, n1) == (4.0, 1) and np.isnan(l1) and np.isnan(h1)


def test_mean_ci_covers_the_true_mean_95_percent_of_the_time():
    x = np.random.default_rng(7).normal(5.0, 2.0, (4000, 10))  # (replications, seeds)
    _, low, high, _ = mean_ci(x, axis=1)
    coverage = ((low <= 5.0) & (5.0 <= high)).mean()
    assert 0.935 <= coverage <= 0.965  # binomial sd 0.0034 around 0.95


# -- moving_average --------------------------------------------------------------------------------


def brute_moving_average(x, window):
    """Trailing mean over the last `window` entries, or over all entries so far near the start."""
    return np.array([np.mean(x[max(0, i - window + 1):i + 1]) for i in range(len(x))])


@pytest.mark.parametrize("window", [1, 2, 3, 7, 25, 40])
def test_moving_average_matches_a_brute_force_loop(window):
    x = np.random.default_rng(window).normal(size=25)
    np.testing.assert_allclose(moving_average(x, window), brute_moving_average(x, window), rtol=0, atol=1e-12)


def test_moving_average_first_entries_average_what_exists():
    np.testing.assert_allclose(moving_average([2.0, 4.0, 6.0, 8.0, 10.0], 3), [2.0, 3.0, 4.0, 6.0, 8.0])


def test_moving_average_along_the_slot_axis_of_seed_rows():
    x = np.random.default_rng(3).normal(size=(4, 30))  # (seeds, slots)
    expected = np.stack([brute_moving_average(row, 6) for row in x])
    np.testing.assert_allclose(moving_average(x, 6, axis=1), expected, atol=1e-12)
    np.testing.assert_allclose(moving_average(x.T, 6, axis=0), expected.T, atol=1e-12)


# -- convergence_slot ------------------------------------------------------------------------------


def test_convergence_slot_is_after_the_last_exit_from_the_band():
    curve = np.ones(100)
    curve[:10] = 0.5  # learning
    curve[30] = 1.2  # back in the band at 10, out again at 30: converged only from 31 on
    assert convergence_slot(curve, tolerance=0.05, final_window=20) == 31


def test_convergence_slot_known_answers():
    assert convergence_slot(np.full(50, 3.0), 0.05, 10) == 0  # never outside
    curve = np.full(50, 2.0)
    curve[0] = 1.0
    assert convergence_slot(curve, 0.05, 10) == 1
    ramp = np.minimum(np.arange(100) / 50, 1.0)  # 0.94 at slot 47 (out), 0.96 at slot 48 (in)
    assert convergence_slot(ramp, 0.05, 20) == 48
    # the band is relative to |final|: a negative level works the same way
    assert convergence_slot(-ramp, 0.05, 20) == 48


# -- bootstrap and percentile_ci -------------------------------------------------------------------


def test_bootstrap_draws_one_index_set_per_resample_in_order():
    # the claims table's reproducibility rests on this draw order
    seen = []
    out = bootstrap(lambda s: seen.append(s) or float(s.sum()), 6, 5, np.random.default_rng(11))
    replay = np.random.default_rng(11)
    for s in seen:
        np.testing.assert_array_equal(s, replay.integers(0, 6, 6))
    np.testing.assert_array_equal(out, [s.sum() for s in seen])
    assert out.shape == (5,)


def test_bootstrap_is_paired_across_policies():
    # per-seed values of two policies that differ by exactly 1 on every seed, with a large spread
    # across seeds: resampling the seeds together gives a difference of 1 in every resample, while
    # resampling each policy on its own would spread the difference as widely as the seeds differ
    a = np.random.default_rng(0).normal(0.0, 10.0, 20)  # (seeds,)
    b = a - 1.0
    samples = bootstrap(lambda s: [a[s].mean(), b[s].mean()], 20, 500, np.random.default_rng(1))  # (R, 2)
    assert samples.shape == (500, 2)
    np.testing.assert_allclose(samples[:, 0] - samples[:, 1], 1.0, atol=1e-12)
    assert samples[:, 0].std() > 1.0  # each policy's own bootstrap is wide
    rng = np.random.default_rng(1)
    unpaired = [a[rng.integers(0, 20, 20)].mean() - b[rng.integers(0, 20, 20)].mean() for _ in range(500)]
    assert np.std(unpaired) > 1.0  # what a paired bootstrap must not do


def test_bootstrap_spread_of_a_mean_matches_its_standard_error():
    x = np.random.default_rng(5).normal(0.0, 1.0, 30)
    samples = bootstrap(lambda s: x[s].mean(), 30, 4000, np.random.default_rng(6))
    expected = x.std(ddof=0) / np.sqrt(30)  # the bootstrap sd of a mean, exactly in expectation
    assert samples.std() == pytest.approx(expected, rel=0.05)


def test_bootstrap_and_percentile_ci_agree_with_scipy_paired_percentile_bootstrap():
    # scipy draws the same (resamples, seeds) indices from the generator; its quantile differs
    # from np.percentile only in the last bits
    a = np.random.default_rng(8).normal(size=15)
    b = a + np.random.default_rng(9).normal(0.0, 0.3, 15)
    ours = percentile_ci(bootstrap(lambda s: a[s].mean() - b[s].mean(), 15, 999, np.random.default_rng(4)))
    ref = st.bootstrap((a, b), lambda x, y, axis=-1: x.mean(axis) - y.mean(axis), paired=True, vectorized=True,
                       n_resamples=999, method="percentile", rng=np.random.default_rng(4)).confidence_interval
    np.testing.assert_allclose(ours, (ref.low, ref.high), rtol=1e-12)


def test_percentile_ci_level():
    samples = np.arange(1001.0)  # percentile q of 0..1000 is 10 q
    assert percentile_ci(samples) == pytest.approx((25.0, 975.0))
    assert percentile_ci(samples, level=0.9) == pytest.approx((50.0, 950.0))
    assert percentile_ci(np.random.default_rng(0).permutation(samples), 0.5) == pytest.approx((250.0, 750.0))


# -- nested_mean_ci --------------------------------------------------------------------------------


def test_nested_mean_ci_validates_its_input():
    good = np.ones((3, 4))
    for bad in (np.ones(5), np.ones((2, 3, 4)), np.ones((0, 4)), np.ones((3, 0))):
        with pytest.raises(ValueError, match="cities, seeds"):
            nested_mean_ci(bad)
    with_nan = good.copy()
    with_nan[1, 2] = np.nan
    with pytest.raises(ValueError, match="finite"):
        nested_mean_ci(with_nan)
    with pytest.raises(ValueError, match="confidence"):
        nested_mean_ci(good, confidence=95)
    with pytest.raises(ValueError, match="resamples"):
        nested_mean_ci(good, resamples=0)


def test_nested_mean_ci_default_stream_is_fixed():
    v = np.random.default_rng(2).normal(size=(6, 5))
    first = nested_mean_ci(v)
    assert nested_mean_ci(v) == first
    seeded = np.random.Generator(np.random.SFC64(np.random.SeedSequence(NESTED_BOOTSTRAP_SEED)))
    assert nested_mean_ci(v, rng=seeded) == first
    assert nested_mean_ci(v, rng=np.random.default_rng(3)) != first
    mean, low, high = first
    assert mean == pytest.approx(v.mean()) and low < mean < high
    assert all(isinstance(t, float) for t in first)


def test_nested_mean_ci_of_constant_values_is_a_point():
    assert nested_mean_ci(np.full((4, 3), 2.5), resamples=50) == (2.5, 2.5, 2.5)


@pytest.mark.parametrize("n_cities, n_seeds, city_sd, seed_sd", [
    (1, 60, 0.0, 1.0),  # one city: a bootstrap over seeds, not a zero-width interval
    (30, 4, 0.3, 1.0),  # seed noise comparable to the city spread: the second stage shows
    (30, 6, 1.0, 0.2),  # city spread dominates
])
def test_nested_mean_ci_width_is_the_two_stage_bootstrap_variance(n_cities, n_seeds, city_sd, seed_sd):
    # Drawing C cities, then S seeds within each, the resampled mean has variance exactly
    # (B + W / S) / C, B the (ddof 0) variance of the city means and W the mean within-city
    # (ddof 0) variance. A city-only bootstrap would give B / C, a seed-only one W / (S C).
    g = np.random.default_rng(n_cities * 100 + n_seeds)
    v = g.normal(0, city_sd, (n_cities, 1)) + g.normal(0, seed_sd, (n_cities, n_seeds))  # (cities, seeds)
    between = v.mean(axis=1).var()
    within = v.var(axis=1).mean()
    sd = np.sqrt((between + within / n_seeds) / n_cities)
    mean, low, high = nested_mean_ci(v, resamples=20000, rng=np.random.default_rng(1))
    z = st.norm.ppf(0.975)
    assert (high - low) / (2 * z) == pytest.approx(sd, rel=0.04)
    assert (low + high) / 2 == pytest.approx(mean, abs=0.1 * sd)
    if n_cities == 1:
        assert (high - low) / (2 * z) == pytest.approx(v.std() / np.sqrt(n_seeds), rel=0.04)


def test_nested_mean_ci_curve_gives_every_point_the_interval_of_its_own_call():
    # Its docstring's promise, on which the coverage tests below rely: point p of the curve gets
    # the resamples a call of nested_mean_ci on values[:, :, p] draws from the same stream state.
    values = np.random.default_rng(5).normal(3.0, 1.0, (7, 5, 4))  # (cities, seeds, points)
    mean, low, high = nested_mean_ci_curve(values, resamples=300, rng=np.random.default_rng(9))
    for p in range(values.shape[2]):
        one = nested_mean_ci(values[:, :, p], resamples=300, rng=np.random.default_rng(9))
        assert (mean[p], low[p], high[p]) == pytest.approx(one, rel=1e-12)
    assert len(set(low)) == values.shape[2]  # the points are not one interval repeated


def nested_coverage(n_cities, n_seeds, replications, seed, true_mean=3.0):
    """Coverage of the true mean by the nested bootstrap CI and by the naive pooled t interval.

    City effects N(0, 1), seed noise N(0, 0.3): most of the spread is between cities. The
    replications are the points of one nested_mean_ci_curve call (each the interval of its own
    nested_mean_ci call, test above): one matrix product instead of a call per replication.
    """
    g = np.random.default_rng(seed)
    data = (true_mean + g.normal(0.0, 1.0, (replications, n_cities, 1))
            + g.normal(0.0, 0.3, (replications, n_cities, n_seeds)))  # (replications, cities, seeds)
    boot = np.random.Generator(np.random.SFC64(seed))
    _, low, high = nested_mean_ci_curve(np.moveaxis(data, 0, -1), resamples=2000, rng=boot)
    nested = float(((low <= true_mean) & (true_mean <= high)).mean())
    _, low, high, _ = mean_ci(data.reshape(replications, -1), axis=1)  # all cities * seeds as one sample
    naive = float(((low <= true_mean) & (true_mean <= high)).mean())
    return nested, naive


def test_nested_mean_ci_covers_the_ensemble_mean():
    # 50 cities: the percentile interval's small-sample shortfall (factor sqrt((C-1)/C) on the
    # width, a normal instead of a t quantile) predicts 0.943; 1500 runs have a binomial sd of
    # 0.006 (seeds 20240600-09 measured 0.931 to 0.949). With 20 cities the prediction, 0.929, is
    # too close to 0.92 for a stable test (next test).
    nested, naive = nested_coverage(50, 8, replications=1500, seed=20240607)
    assert 0.92 <= nested <= 0.98
    assert naive < 0.7  # treating seeds of one city as independent: about 0.5


def test_nested_mean_ci_with_20_cities_and_the_naive_interval():
    # With 20 cities the same theory predicts 0.929 (4000 runs measured 0.935): slightly short of
    # 0.95, as documented; the pooled interval is far off.
    nested, naive = nested_coverage(20, 8, replications=500, seed=20240608)
    assert 0.895 <= nested <= 0.965  # 0.929 +- 3 binomial sd
    assert naive < 0.7


# -- share_ci --------------------------------------------------------------------------------------


@pytest.mark.parametrize("k, n, low, high", [
    (8, 10, 0.490162, 0.943318),  # Wilson by hand: centre 0.716746, half-width 0.226584
    (0, 10, 0.0, 0.277533),
    (10, 10, 0.722467, 1.0),
    (1, 1, 0.206549, 1.0),  # 1 / (1 + z^2)
    (5, 20, 0.111862, 0.468701),
])
def test_share_ci_wilson_known_values(k, n, low, high):
    share, lo, hi = share_ci(k, n)
    assert share == k / n
    assert lo == pytest.approx(low, abs=1e-6)
    assert hi == pytest.approx(high, abs=1e-6)


@pytest.mark.parametrize("k, n", [(0, 3), (2, 3), (7, 12), (19, 20), (33, 40)])
@pytest.mark.parametrize("confidence", [0.9, 0.95, 0.99])
def test_share_ci_agrees_with_scipy_wilson(k, n, confidence):
    ref = st.binomtest(k, n).proportion_ci(confidence_level=confidence, method="wilson")
    _, lo, hi = share_ci(k, n, confidence)
    assert lo == pytest.approx(ref.low, abs=1e-12)
    assert hi == pytest.approx(ref.high, abs=1e-12)


def test_share_ci_validates_its_input():
    for k, n in ((1, 0), (-1, 5), (6, 5), (1.5, 5), (1, 2.5)):
        with pytest.raises(ValueError):
            share_ci(k, n)
    with pytest.raises(ValueError, match="confidence"):
        share_ci(1, 2, confidence=1.0)


# -- jain_index ------------------------------------------------------------------------------------

def test_jain_index_known_answers():
    from uavmaneuver.analysis.stats import jain_index

    assert jain_index(np.full(4, 2.5)) == pytest.approx(1.0)
    for k in (2, 3, 6):
        alone = np.zeros(k)
        alone[1] = 3.0
        assert jain_index(alone) == pytest.approx(1 / k)
    assert jain_index(np.array([1.0, 3.0])) == pytest.approx(16 / 20)
    x = np.array([[1.0, 1.0], [1.0, 0.0]])
    np.testing.assert_allclose(jain_index(x, axis=0), [1.0, 0.5])
    np.testing.assert_allclose(jain_index(x), [1.0, 0.5])
